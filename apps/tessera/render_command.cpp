// `tessera render [FILE]`: a glTF or OBJ scene, or the built-in one, to
// PNG, one still or a numbered sequence of an animation or an orbit. Its
// options are the shared render options (scene_setup.hpp) and the output's.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_options.hpp"
#include "scene_setup.hpp"
#include "tessera/animation.hpp"
#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/post.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::app {

namespace {

// --frames A-B (or A alone): the frames of a sequence.
struct Frames {
  uint32_t first = 0, last = 0;
};

bool parse_frames(const std::string& v, Frames* out) {
  const size_t dash = v.find('-');
  Frames f;
  const bool ok = dash == std::string::npos
                      ? parse_uint(v, 10000000, &f.first) && (f.last = f.first, true)
                      : parse_uint(v.substr(0, dash), 10000000, &f.first) &&
                            parse_uint(v.substr(dash + 1), 10000000, &f.last) && f.last >= f.first;
  if (ok) *out = f;
  return ok;
}

// What the command line asked for.
struct RenderRequest {
  SceneSetup setup = default_scene_setup();
  std::string path;    // empty: the built-in scene
  std::string output;  // empty: the scene's name .png
  bool stats = false;
  bool sequence = false;
  Frames frames;
  float fps = 24.0f;
};

// The file name for frame `frame` of a sequence.
std::string frame_path(const std::string& pattern, uint32_t frame) {
  const size_t hash = pattern.find('#');
  if (hash != std::string::npos) {
    size_t n = 0;
    while (hash + n < pattern.size() && pattern[hash + n] == '#') ++n;
    std::string num = std::to_string(frame);
    if (num.size() < n) num.insert(0, n - num.size(), '0');
    return pattern.substr(0, hash) + num + pattern.substr(hash + n);
  }
  char num[16];
  std::snprintf(num, sizeof num, "_%04u", frame);
  const std::filesystem::path p(pattern);
  return (p.parent_path() / (p.stem().string() + num + p.extension().string())).string();
}

void progress(uint32_t done, uint32_t total, double ms_per_frame) {
  constexpr int kWidth = 30;
  const int filled = int(uint64_t(done) * kWidth / std::max(total, 1u));
  std::string bar(size_t(filled), '=');
  if (filled < kWidth) bar += '>', bar.append(size_t(kWidth - filled - 1), ' ');
  std::fprintf(stderr, "\r[%s] %u/%u frames, %.1f ms a frame", bar.c_str(), done, total, ms_per_frame);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

int render(RenderRequest& request) {
  SceneSetup& setup = request.setup;
  const std::string& path = request.path;
  std::string output = request.output;
  const bool stats = request.stats, sequence = request.sequence;
  const uint32_t first = request.frames.first, last = request.frames.last;
  const float fps = request.fps;
  scene::Model model_storage;
  scene::Environment environment;
  load_scene_setup(path, &setup, &model_storage, &environment);
  const scene::Model* model = &model_storage;
  scene::RenderOptions& options = setup.options;
  scene::FrameOptions& frame = setup.frame;
  const DeviceDesc& dev_desc = setup.device;
  const bool builtin = setup.is_builtin;
  if (output.empty()) output = builtin ? "tessera.png" : std::filesystem::path(path).stem().string() + ".png";

  auto device = Device::create(dev_desc);
  if (!device) fail(device.error().message);
  auto renderer = scene::SceneRenderer::create(*device, *model, options);
  if (!renderer) fail(renderer.error().message);

  const bool animated = frame.animation >= 0;
  const float start_time = frame.time, start_yaw = frame.yaw;
  if (sequence) frame.framing_time = start_time + float(first) / fps;  // one camera for the whole sequence
  const uint32_t total = last - first + 1;
  const bool bar = sequence && total > 1 && isatty(2);
  double total_ms = 0;
  std::string written;
  for (uint32_t f = first; f <= last; ++f) {
    if (sequence) {
      frame.time = start_time + float(f) / fps;
      if (!animated && frame.camera < 0) frame.yaw = start_yaw + 360.0f * float(f - first) / float(total);
    }
    device->reset_stats();
    const auto t0 = std::chrono::steady_clock::now();
    if (Status s = renderer->render(frame); !s) fail(s.error().message);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    auto image = renderer->image();
    if (!image) fail(image.error().message);
    written = sequence ? frame_path(output, f) : output;
    if (Status s = save_png(*image, written); !s) fail(s.error().message);
    if (bar) progress(f - first + 1, total, total_ms / double(f - first + 1));
  }
  if (sequence) {
    std::printf("wrote %u frames, %s to %s (%ux%u, %u threads, %.2f ms a frame)\n", total,
                frame_path(output, first).c_str(), written.c_str(), options.width, options.height,
                device->thread_count(), total_ms / total);
  } else {
    std::printf("wrote %s (%ux%u, %llu triangles, %u threads, %s, %.2f ms)\n", written.c_str(), options.width,
                options.height, (unsigned long long)renderer->triangles(), device->thread_count(),
                to_string(device->simd_target()), total_ms);
  }
  if (stats) {
    const FrameStats st = device->stats();
    std::printf("primitives in %llu, culled %llu, clipped %llu; vertices shaded %llu; fragments shaded %llu;"
                " pixels written %llu; texels fetched %llu; front end %.2f ms, back end %.2f ms\n",
                (unsigned long long)st.primitives_in, (unsigned long long)st.primitives_culled,
                (unsigned long long)st.primitives_clipped, (unsigned long long)st.vertices_shaded,
                (unsigned long long)st.fragments_shaded, (unsigned long long)st.pixels_written,
                (unsigned long long)st.texels_fetched, st.front_end_ms, st.back_end_ms);
  }
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto request = std::make_shared<RenderRequest>();
  CLI::App* cmd = app.add_subcommand("render", "render a glTF or OBJ file, or the built-in scene, to PNG");
  cmd->footer(
      "Renders a glTF 2.0 (.gltf, .glb) or OBJ (.obj with its .mtl) scene to PNG;\n"
      "without FILE, the built-in scene: the shading ladder side by side.\n"
      "'tessera render --classic --help' tells of the classic scene.");
  cmd->add_option("FILE", request->path, "the scene (default: the built-in scene)")->type_name("");
  add_checked<std::string>(
      *cmd, "-o,--output", "FILE",
      "where to write the PNG (default: the scene's name .png,\n"
      "tessera.png for the built-in scene); with --frames, a run\n"
      "of # in it becomes the frame number (walk_####.png), else\n"
      "_NNNN goes before the extension",
      "a file name", [](const std::string& v, std::string* out) { return !v.empty() && (*out = v, true); },
      &request->output);
  add_checked<Frames>(*cmd, "--frames", "A-B",
                      "render frames A to B: frame i at time T + i / fps; a file\n"
                      "without animation orbits once around it over the frames",
                      "A-B, whole numbers with A <= B", parse_frames, [request](const Frames& f) {
                        request->frames = f;
                        request->sequence = true;
                      });
  add_checked<float>(
      *cmd, "--fps", "F", "frames per second of the sequence (default: 24)", "a positive number",
      [](const std::string& v, float* fps) { return parse_float(v, 0.001f, 100000.0f, fps); }, &request->fps);
  cmd->add_flag("--stats", request->stats, "print the last frame's pipeline statistics");
  // Only for --help: main.cpp gives `render --classic` a parser of its own.
  cmd->add_flag("--classic")->description("render the classic scene instead (its own options)");
  add_scene_options(*cmd, &request->setup);
  return [request, cmd] {
    refuse_extras(*cmd, "tessera render --help");
    note_given_options(*cmd, &request->setup);
    return render(*request);
  };
}

}  // namespace tessera::app
