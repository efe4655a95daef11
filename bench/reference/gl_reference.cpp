// tessera-gl-reference: renders the benchmark scenes (docs/benchmarks.md)
// through OpenGL on Mesa's llvmpipe, headless, and times them by their rules
// (2 warm-up frames, then at least N frames and S seconds; median ms), so
// Tessera's `bench` figures and images can be compared frame for frame.
// Options and output match Tessera's; threads come from LP_NUM_THREADS.
#include <GL/glcorearb.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "crate.hpp"
#include "egl_context.hpp"
#include "png_writer.hpp"
#include "scenes.hpp"

namespace {

using namespace tessera::glref;

constexpr const char* kUsage =
    "usage: tessera-gl-reference [--scene NAME[,NAME...]] [--frames N] [--min-seconds S]\n"
    "                            [--png-dir DIR] [--csv] [--list]\n"
    "\n"
    "Renders the benchmark scenes (docs/benchmarks.md) with OpenGL on Mesa's\n"
    "llvmpipe through headless EGL and prints the median time per frame.\n"
    "Set the rasterizer threads with LP_NUM_THREADS=N.\n"
    "\n"
    "options:\n"
    "  --scene NAMES      comma-separated scenes to run (default: all)\n"
    "  --frames N         timed frames at least, 1..1000000 (default: 10, or\n"
    "                     fewer, 3 at least, where 10 would take over 20 s)\n"
    "  --min-seconds S    timed seconds at least, 0..3600 (default: 1)\n"
    "  --png-dir DIR      write DIR/<scene>.png of each scene's last frame\n"
    "  --csv              print scene,threads,ms_per_frame,rate,unit rows\n"
    "  --list             print the scene names, one per line\n"
    "  -h, --help         show this help\n";

[[noreturn]] void fail(const std::string& message, int code = 2) {
  std::fprintf(stderr, "tessera-gl-reference: %s\n", message.c_str());
  std::exit(code);
}

struct Options {
  std::vector<const SceneDesc*> scenes;
  uint32_t min_frames = 10;
  bool frames_given = false;  // --frames makes min_frames a hard minimum
  double min_seconds = 1.0;
  std::string png_dir;
  bool csv = false;
  bool list = false;
};

const SceneDesc* find_scene(const std::string& name) {
  for (const SceneDesc& s : scenes()) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

std::string known_scene_names() {
  std::string names;
  for (const SceneDesc& s : scenes()) names += (names.empty() ? "" : ", ") + std::string(s.name);
  return names;
}

Options parse_options(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--scene") {
      const std::string v = value();
      size_t start = 0;
      while (start <= v.size()) {
        const size_t comma = std::min(v.find(',', start), v.size());
        const std::string name = v.substr(start, comma - start);
        const SceneDesc* s = find_scene(name);
        if (s == nullptr) fail("unknown scene '" + name + "'; known scenes: " + known_scene_names());
        opt.scenes.push_back(s);
        start = comma + 1;
      }
    } else if (a == "--frames") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-' || v[0] == '+' || n < 1 || n > 1000000)
        fail("--frames takes a whole number from 1 to 1000000, not '" + v + "'");
      opt.min_frames = uint32_t(n);
      opt.frames_given = true;
    } else if (a == "--min-seconds") {
      const std::string v = value();
      char* end = nullptr;
      const double s = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(s) || s < 0 || s > 3600)
        fail("--min-seconds takes a number of seconds from 0 to 3600, not '" + v + "'");
      opt.min_seconds = s;
    } else if (a == "--png-dir") {
      opt.png_dir = value();
      if (opt.png_dir.empty()) fail("the --png-dir directory name is empty");
    } else if (a == "--csv") {
      opt.csv = true;
    } else if (a == "--list") {
      opt.list = true;
    } else {
      fail("unknown option '" + a + "' (see 'tessera-gl-reference --help')");
    }
  }
  if (opt.scenes.empty()) {
    for (const SceneDesc& s : scenes()) opt.scenes.push_back(&s);
  }
  return opt;
}

void check_gl(const char* where) {
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", unsigned(err));
    fail(std::string("OpenGL error ") + code + " " + where, 1);
  }
}

bool has_gl_extension(const char* name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const char* ext = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
    if (ext != nullptr && std::strcmp(ext, name) == 0) return true;
  }
  return false;
}

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec4 aColor;
layout(location = 2) in vec2 aUv;
uniform mat4 uMvp;
out vec4 vColor;
out vec2 vUv;
void main() {
  gl_Position = uMvp * vec4(aPos, 1.0);
  vColor = aColor;
  vUv = aUv;
}
)";

const char* fragment_shader(Shading shading) {
  switch (shading) {
    case Shading::kColor:
      return "#version 330 core\nin vec4 vColor;\nin vec2 vUv;\nout vec4 fragColor;\n"
             "void main() { fragColor = vColor; }\n";
    case Shading::kTextureTimesColor:
      return "#version 330 core\nin vec4 vColor;\nin vec2 vUv;\nuniform sampler2D uTex;\n"
             "out vec4 fragColor;\nvoid main() { fragColor = texture(uTex, vUv) * vColor; }\n";
    case Shading::kTexture:
      return "#version 330 core\nin vec4 vColor;\nin vec2 vUv;\nuniform sampler2D uTex;\n"
             "out vec4 fragColor;\nvoid main() { fragColor = texture(uTex, vUv); }\n";
  }
  return nullptr;
}

GLuint compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    fail(std::string("shader compilation failed: ") + log, 1);
  }
  return shader;
}

GLuint link_program(Shading shading) {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_shader(shading));
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    fail(std::string("program link failed: ") + log, 1);
  }
  return program;
}

// The 1920 x 1080 target: RGBA8 colour (UNORM, not sRGB) and 24-bit depth
// with 8-bit stencil, both renderbuffers.
struct Framebuffer {
  GLuint fbo = 0, color = 0, depth = 0;

  void create() {
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kWidth, kHeight);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, kWidth, kHeight);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      fail("the RGBA8 + DEPTH24_STENCIL8 framebuffer is incomplete", 1);
    glViewport(0, 0, kWidth, kHeight);
    check_gl("creating the framebuffer");
  }

  // Row 0 at the top: glReadPixels returns the bottom row first.
  std::vector<uint8_t> read_top_down() const {
    const size_t row_bytes = size_t(kWidth) * 4;
    std::vector<uint8_t> bottom_up(row_bytes * kHeight), top_down(row_bytes * kHeight);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    check_gl("reading the image back");
    for (int y = 0; y < kHeight; ++y) {
      std::memcpy(&top_down[size_t(y) * row_bytes], &bottom_up[size_t(kHeight - 1 - y) * row_bytes],
                  row_bytes);
    }
    return top_down;
  }
};

// The crate with its full chain of spec-computed levels; scenes without
// mipmaps use a non-mipmapped min filter, which reads level 0 only.
GLuint create_crate_texture() {
  const std::vector<TextureLevel> chain = make_crate_mip_chain();
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (size_t level = 0; level < chain.size(); ++level) {
    glTexImage2D(GL_TEXTURE_2D, GLint(level), GL_RGBA8, chain[level].width, chain[level].height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, chain[level].rgba.data());
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(chain.size() - 1));
  check_gl("creating the crate texture");
  return tex;
}

// Everything one scene draws with, created before timing.
struct SceneObjects {
  GLuint vao = 0, vbo = 0, ibo = 0, program = 0, sampler = 0;
  GLsizei index_count = 0;

  void destroy() {
    glDeleteVertexArrays(1, &vao);
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ibo);
    glDeleteProgram(program);
    glDeleteSamplers(1, &sampler);
  }
};

SceneObjects prepare_scene(const SceneDesc& desc, GLuint crate) {
  SceneObjects obj;
  const Mesh mesh = desc.build();
  obj.index_count = GLsizei(mesh.indices.size());

  glGenVertexArrays(1, &obj.vao);
  glBindVertexArray(obj.vao);
  glGenBuffers(1, &obj.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, obj.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &obj.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, obj.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, pos)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, color)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<const void*>(offsetof(Vertex, uv)));

  obj.program = link_program(desc.shading);
  glUseProgram(obj.program);
  const Mat4 mvp = desc.mvp();
  glUniformMatrix4fv(glGetUniformLocation(obj.program, "uMvp"), 1, GL_FALSE, mvp.data());

  if (desc.shading != Shading::kColor) {
    glUniform1i(glGetUniformLocation(obj.program, "uTex"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, crate);
    glGenSamplers(1, &obj.sampler);
    const GLint min_filter = desc.filter == Filter::kNearest    ? GL_NEAREST
                             : desc.filter == Filter::kBilinear ? GL_LINEAR
                                                                : GL_LINEAR_MIPMAP_LINEAR;
    const GLint mag_filter = desc.filter == Filter::kNearest ? GL_NEAREST : GL_LINEAR;
    glSamplerParameteri(obj.sampler, GL_TEXTURE_MIN_FILTER, min_filter);
    glSamplerParameteri(obj.sampler, GL_TEXTURE_MAG_FILTER, mag_filter);
    glSamplerParameteri(obj.sampler, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glSamplerParameteri(obj.sampler, GL_TEXTURE_WRAP_T, GL_REPEAT);
    if (desc.max_anisotropy > 1) {
      glSamplerParameterf(obj.sampler, GL_TEXTURE_MAX_ANISOTROPY, desc.max_anisotropy);
    }
    glBindSampler(0, obj.sampler);
  }

  // Depth test off means no depth read or write at all (GL skips both).
  if (desc.depth_test) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glDepthMask(GL_TRUE);
  if (desc.blend) {
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  } else {
    glDisable(GL_BLEND);
  }
  if (desc.cull_back) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
  } else {
    glDisable(GL_CULL_FACE);
  }
  check_gl((std::string("preparing ") + desc.name).c_str());
  return obj;
}

// One frame: clear, the scene's draw, and wait until every pixel is written.
void render_frame(const SceneObjects& obj) {
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glDrawElements(GL_TRIANGLES, obj.index_count, GL_UNSIGNED_INT, nullptr);
  glFinish();
}

// The timing rules ask for 10 timed frames, but llvmpipe's anisotropic filter
// takes about 10 s a frame here, which would make a full run take minutes.
// Unless --frames is given, a scene stops short of 10 once it has 3 frames
// (a median that one outlier cannot move) and has run for this long, or
// for --min-seconds where that is longer. Every faster scene is unaffected.
constexpr double kSceneBudgetSeconds = 20.0;
constexpr size_t kBudgetMinFrames = 3;

struct Timing {
  double median_ms = 0;
  size_t frames = 0;
  bool budget_cut = false;  // fewer than the frame minimum, by the budget above
};

Timing time_scene(const SceneObjects& obj, const Options& opt) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < 2; ++i) render_frame(obj);
  std::vector<double> ms;
  const double budget = std::max(kSceneBudgetSeconds, opt.min_seconds);
  const Clock::time_point start = Clock::now();
  for (;;) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const bool enough_frames = ms.size() >= opt.min_frames ||
                               (!opt.frames_given && ms.size() >= kBudgetMinFrames && elapsed >= budget);
    if (enough_frames && elapsed >= opt.min_seconds) break;
    const Clock::time_point t0 = Clock::now();
    render_frame(obj);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  const size_t n = ms.size();
  return {.median_ms = n % 2 ? ms[n / 2] : (ms[n / 2 - 1] + ms[n / 2]) / 2,
          .frames = n,
          .budget_cut = n < opt.min_frames};
}

const char* unit_name(RateUnit unit) {
  switch (unit) {
    case RateUnit::kMpixels:
      return "Mpixels/s";
    case RateUnit::kMtriangles:
      return "Mtriangles/s";
    case RateUnit::kFrames:
      return "frames/s";
  }
  return "";
}

// Mpixels/s and Mtriangles/s are work per frame over the median time;
// frames/s is 1000 / (ms per frame).
double rate(const SceneDesc& desc, double ms) {
  if (desc.unit == RateUnit::kFrames) return 1000.0 / ms;
  return desc.work_per_frame / (ms * 1000.0);
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_options(argc, argv);
  if (opt.list) {
    for (const SceneDesc& s : scenes()) std::printf("%s\n", s.name);
    return 0;
  }
  if (!opt.png_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(opt.png_dir, ec);
    if (ec) fail("cannot create directory '" + opt.png_dir + "': " + ec.message(), 1);
  }

  EglContext egl;
  if (std::string err = egl.create(); !err.empty()) fail(err, 1);

  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* lp_threads_env = std::getenv("LP_NUM_THREADS");
  const std::string threads = lp_threads_env != nullptr && *lp_threads_env ? lp_threads_env : "default";
  // CSV output stays machine-readable on stdout; the context goes to stderr.
  std::FILE* info = opt.csv ? stderr : stdout;
  std::fprintf(info, "renderer: %s\nversion: %s\nLP_NUM_THREADS: %s\n", renderer ? renderer : "?",
               version ? version : "?",
               threads == "default" ? "unset (llvmpipe default: one rasterizer thread per core)"
                                    : threads.c_str());
  if (renderer == nullptr || std::strstr(renderer, "llvmpipe") == nullptr) {
    std::fprintf(stderr, "tessera-gl-reference: warning: the renderer is not llvmpipe\n");
  }

  const bool anisotropic = has_gl_extension("GL_EXT_texture_filter_anisotropic") ||
                           has_gl_extension("GL_ARB_texture_filter_anisotropic");
  GLfloat max_anisotropy = 1;
  if (anisotropic) glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &max_anisotropy);

  Framebuffer target;
  target.create();
  glDisable(GL_DITHER);  // on by default; UNORM8 conversion must round, not dither
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0, 0, 0, 1);
  glClearDepth(1.0);
  glClearStencil(0);
  const GLuint crate = create_crate_texture();

  if (opt.csv) std::printf("scene,threads,ms_per_frame,rate,unit\n");
  int status = 0;
  for (const SceneDesc* desc : opt.scenes) {
    if (desc->max_anisotropy > max_anisotropy) {
      std::fprintf(stderr, "tessera-gl-reference: %s skipped: this driver's largest anisotropy is %.0f\n",
                   desc->name, double(max_anisotropy));
      status = 1;
      continue;
    }
    SceneObjects obj = prepare_scene(*desc, crate);
    const Timing t = time_scene(obj, opt);
    check_gl((std::string("rendering ") + desc->name).c_str());
    const double r = rate(*desc, t.median_ms);
    if (opt.csv) {
      std::printf("%s,%s,%.3f,%.2f,%s\n", desc->name, threads.c_str(), t.median_ms, r, unit_name(desc->unit));
    } else {
      std::printf("%-20s %9.3f ms/frame %10.2f %-12s (%zu frames%s)\n", desc->name, t.median_ms, r,
                  unit_name(desc->unit), t.frames, t.budget_cut ? ", fewer by the time budget" : "");
    }
    if (opt.csv && t.budget_cut) {
      std::fprintf(stderr, "tessera-gl-reference: %s: median of %zu frames (%.0f s budget)\n", desc->name,
                   t.frames, kSceneBudgetSeconds);
    }
    std::fflush(stdout);
    if (!opt.png_dir.empty()) {
      const std::string path =
          (std::filesystem::path(opt.png_dir) / (std::string(desc->name) + ".png")).string();
      if (std::string err = write_png_rgba8(path, kWidth, kHeight, target.read_top_down()); !err.empty())
        fail(err, 1);
    }
    obj.destroy();
  }
  return status;
}
