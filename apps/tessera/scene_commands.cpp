// `tessera render FILE`: glTF and OBJ scenes from the command line, one
// still or a numbered sequence of an animation or an orbit.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "scene_setup.hpp"
#include "tessera/animation.hpp"
#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/post.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::app {

namespace {

constexpr const char* kRenderFileUsage =
    "usage: tessera render FILE [-o OUT.png] [--size WxH] [--camera N] [--orbit YAW,PITCH[,DISTANCE]]\n"
    "                      [--target X,Y,Z] [--animation N|none] [--time T] [--frames A-B] [--fps F]\n"
    "                      [--filter FILTER] [--msaa N] [--threads N] [--background COLOUR]\n"
    "                      [--shading MODE] [--env FILE|sky|none] [--exposure EV] [--tone-map CURVE]\n"
    "                      [--shadows on|off] [--wireframe] [--affine] [--scene N] [--simd TARGET]\n"
    "                      [--stats]\n"
    "\n"
    "Renders a glTF 2.0 (.gltf, .glb) or OBJ (.obj with its .mtl) scene to PNG;\n"
    "without FILE, the built-in scene: the shading ladder side by side.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE     where to write the PNG (default: the scene's name .png);\n"
    "                        with --frames, a run of # in it becomes the frame number\n"
    "                        (walk_####.png), else _NNNN goes before the extension\n"
    "  --frames A-B          render frames A to B: frame i at time T + i / fps; a file\n"
    "                        without animation orbits once around it over the frames\n"
    "  --fps F               frames per second of the sequence (default: 24)\n"
    "  --stats               print the last frame's pipeline statistics\n"
    "  -h, --help            show this help\n";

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

}  // namespace

int render_file(const std::string& path, int argc, char** argv) {
  SceneSetup setup = default_scene_setup();
  std::string output;
  bool stats = false, sequence = false;
  uint32_t first = 0, last = 0;
  float fps = 24.0f;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kRenderFileUsage, stdout);
      std::fputs(kSceneOptionsHelp, stdout);
      return 0;
    } else if (parse_scene_option(argc, argv, &i, &setup)) {
      continue;
    } else if (a == "-o" || a == "--output") {
      output = value();
      if (output.empty()) fail("the output file name is empty");
    } else if (a == "--frames") {
      const std::string v = value();
      const size_t dash = v.find('-');
      const bool ok = dash == std::string::npos
                          ? parse_uint(v.c_str(), 10000000, &first) && (last = first, true)
                          : parse_uint(v.substr(0, dash).c_str(), 10000000, &first) &&
                                parse_uint(v.substr(dash + 1).c_str(), 10000000, &last) && last >= first;
      if (!ok) fail("--frames takes A-B, whole numbers with A <= B, not '" + v + "'");
      sequence = true;
    } else if (a == "--fps") {
      const std::string v = value();
      if (!parse_float(v, 0.001f, 100000.0f, &fps)) fail("--fps takes a positive number, not '" + v + "'");
    } else if (a == "--stats") {
      stats = true;
    } else {
      fail("unknown option '" + a + "' for render (see 'tessera render FILE --help')");
    }
  }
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

}  // namespace tessera::app
