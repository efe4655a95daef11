// The tessera command: render (a scene file or the built-in scene to PNG),
// view (the same in a window), bench and info, each a subcommand here.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "cli_util.hpp"
#include "classic_scene.hpp"
#include "filters.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"

namespace {

constexpr const char* kUsage =
    "usage: tessera <command> [options]\n"
    "\n"
    "Tessera renders 3D scenes on the CPU.\n"
    "\n"
    "commands:\n"
    "  render    render a glTF or OBJ file, or the built-in scene, to PNG\n"
    "  view      show a glTF or OBJ file, or the built-in scene, in a window\n"
    "  bench     time the reference benchmark scenes (fill rate, triangle rate)\n"
    "  info      what a glTF or OBJ file holds, or the SIMD targets here\n"
    "\n"
    "Run 'tessera <command> --help' for the options of a command.\n";

constexpr const char* kBenchUsage =
    "usage: tessera bench [--scene NAME[,NAME...]] [--threads N] [--frames N]\n"
    "                     [--min-seconds S] [--png-dir DIR] [--csv] [--list] [--simd TARGET]\n"
    "                     [--tile N]\n"
    "\n"
    "Renders the reference scenes (defined exactly so other renderers can draw the\n"
    "same frames): 2 warm-up frames, then at least --frames frames (default 10) and\n"
    "--min-seconds seconds (default 1); prints the median time per frame and the\n"
    "rate: Mpixels/s for fill scenes, Mtriangles/s for many_tris, frames/s others.\n"
    "\n"
    "options:\n"
    "  --scene LIST     comma-separated scene names (default: every available one)\n"
    "  --threads N      threads doing rendering work in total, the calling thread\n"
    "                   included; 0 means one per core (default: 0)\n"
    "  --frames N       timed frames at least (default: 10)\n"
    "  --min-seconds S  timed seconds at least (default: 1)\n"
    "  --png-dir DIR    write each scene's last frame to DIR/<scene>.png\n"
    "  --csv            print scene,threads,ms_per_frame,rate,unit only\n"
    "  --list           list the scenes and whether each is available\n"
    "  --simd TARGET    best, avx512, avx2, sse4 or neon (default: best)\n"
    "  --tile N         tile size, 16..128 in steps of 16, or 0 to choose from\n"
    "                   the formats (default: 0)\n"
    "  -h, --help       show this help\n";

constexpr const char* kRenderUsage =
    "usage: tessera render [FILE] [options]  (a glTF or OBJ scene, or without FILE the built-in\n"
    "                                       shading ladder: tessera render FILE --help)\n"
    "       tessera render --classic [-o FILE] [--size WxH] [--format FORMAT] [--msaa N]\n"
    "                      [--threads N] [--filter FILTER] [--affine] [--simd TARGET] [--tile N]\n"
    "                      [--frames N] [--stats]\n"
    "\n"
    "With --classic, renders the classic built-in scene (a lit, textured floor to the\n"
    "horizon, a cube, spheres and a torus in perspective, in fog) straight into a\n"
    "colour target of any format, without the scene renderer.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE  where to write the PNG (default: tessera.png)\n"
    "  --size WxH         image size in pixels, 1..16384 each (default: 1920x1080)\n"
    "  --format FORMAT    the colour target: rgba8, bgra8, srgb, rgb565 (8-bit PNG)\n"
    "                     or rgba16f, rgba32f (16-bit PNG, clamped to [0, 1])\n"
    "                     (default: rgba8)\n"
    "  --msaa N           samples per pixel: 1, 2, 4 or 8, resolved into the\n"
    "                     image (default: 1)\n"
    "  --filter FILTER    the floor texture's filter: nearest, bilinear, trilinear,\n"
    "                     aniso2, aniso4, aniso8 or aniso16 (default: trilinear)\n"
    "  --affine           interpolate without perspective, as early software\n"
    "                     renderers did: the floor texture swims and bends\n"
    "  --threads N        threads doing rendering work in total, the calling\n"
    "                     thread included; 0 means one per core (default: 0)\n"
    "  --simd TARGET      best, avx512, avx2, sse4 or neon (default: best); the\n"
    "                     image is the same for every target\n"
    "  --tile N           tile size in pixels, 16..128 in steps of 16, or 0 to\n"
    "                     choose from the formats (default: 0)\n"
    "  --frames N         render the frame N times (default: 1) and report the\n"
    "                     median time of one frame; every frame is identical\n"
    "  --stats            print the last frame's pipeline statistics\n"
    "  -h, --help         show this help\n";

using tessera::app::fail;
using tessera::app::parse_simd;
using tessera::app::parse_uint;

const char* unit_name(tessera::bench::RateUnit u) {
  switch (u) {
    case tessera::bench::RateUnit::kMpixels: return "Mpixels/s";
    case tessera::bench::RateUnit::kMtriangles: return "Mtriangles/s";
    case tessera::bench::RateUnit::kFrames: return "frames/s";
  }
  return "";
}

int cmd_bench(int argc, char** argv) {
  using tessera::bench::bench_scenes;
  std::vector<std::string> names;
  tessera::DeviceDesc dev_desc;
  uint32_t frames = 10;
  double min_seconds = 1.0;
  std::string png_dir;
  bool csv = false, list = false;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kBenchUsage, stdout);
      return 0;
    } else if (a == "--scene") {
      std::string v = value();
      size_t start = 0;
      while (start <= v.size()) {
        size_t comma = v.find(',', start);
        std::string n = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!n.empty()) names.push_back(n);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
    } else if (a == "--threads") {
      std::string v = value();
      if (!parse_uint(v.c_str(), 256, &dev_desc.threads))
        fail("--threads takes a whole number from 0 to 256, not '" + v + "'");
    } else if (a == "--frames") {
      std::string v = value();
      if (!parse_uint(v.c_str(), 1000000, &frames) || frames == 0)
        fail("--frames takes a whole number from 1 to 1000000, not '" + v + "'");
    } else if (a == "--min-seconds") {
      std::string v = value();
      char* end = nullptr;
      min_seconds = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(min_seconds >= 0 && min_seconds <= 3600))
        fail("--min-seconds takes a number of seconds from 0 to 3600, not '" + v + "'");
    } else if (a == "--png-dir") {
      png_dir = value();
    } else if (a == "--csv") {
      csv = true;
    } else if (a == "--list") {
      list = true;
    } else if (a == "--simd") {
      std::string v = value();
      if (!parse_simd(v, &dev_desc.simd)) fail("--simd takes best, avx512, avx2, sse4 or neon, not '" + v + "'");
    } else if (a == "--tile") {
      std::string v = value();
      if (!parse_uint(v.c_str(), 128, &dev_desc.tile_size) ||
          (dev_desc.tile_size != 0 && (dev_desc.tile_size < 16 || dev_desc.tile_size % 16 != 0)))
        fail("--tile takes 0 or a multiple of 16 from 16 to 128, not '" + v + "'");
    } else {
      fail("unknown option '" + a + "' for bench (see 'tessera bench --help')");
    }
  }
  if (list) {
    for (const auto& s : bench_scenes())
      std::printf("%-20s %s\n", s.name, s.available ? "available" : (std::string("unavailable: needs ") + s.missing).c_str());
    return 0;
  }
  if (names.empty()) {
    for (const auto& s : bench_scenes())
      if (s.available) names.push_back(s.name);
  }
  for (const auto& n : names) {
    auto it = std::find_if(bench_scenes().begin(), bench_scenes().end(), [&](const auto& s) { return n == s.name; });
    if (it == bench_scenes().end()) {
      std::string known;
      for (const auto& s : bench_scenes()) known += std::string(known.empty() ? "" : ", ") + s.name;
      fail("unknown scene '" + n + "'; the scenes are: " + known);
    }
  }
  if (!png_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(png_dir, ec);
    if (ec) fail("cannot create --png-dir " + png_dir + ": " + ec.message());
  }
  auto device = tessera::Device::create(dev_desc);
  if (!device) fail(device.error().message);
  if (csv) std::printf("scene,threads,ms_per_frame,rate,unit\n");
  for (const auto& n : names) {
    const auto& info = *std::find_if(bench_scenes().begin(), bench_scenes().end(),
                                     [&](const auto& s) { return n == s.name; });
    if (!info.available) {
      if (csv) {
        std::printf("%s,%u,unavailable,,\n", info.name, device->thread_count());
      } else {
        std::printf("%-20s unavailable: needs %s\n", info.name, info.missing);
      }
      continue;
    }
    auto scene = tessera::bench::make_bench_scene(n);
    if (tessera::Status s = scene->prepare(*device); !s) fail(n + ": " + s.error().message);
    for (int w = 0; w < 2; ++w)
      if (tessera::Status s = scene->frame(*device); !s) fail(n + ": " + s.error().message);
    std::vector<double> times;
    tessera::FrameStats stats;
    const auto start = std::chrono::steady_clock::now();
    for (;;) {
      device->reset_stats();
      const auto t0 = std::chrono::steady_clock::now();
      if (tessera::Status s = scene->frame(*device); !s) fail(n + ": " + s.error().message);
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      stats = device->stats();
      if (times.size() >= frames && std::chrono::duration<double>(t1 - start).count() >= min_seconds) break;
    }
    std::sort(times.begin(), times.end());
    const double ms = times.size() % 2 ? times[times.size() / 2]
                                       : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
    double rate = 1000.0 / ms;  // frames/s
    if (info.unit == tessera::bench::RateUnit::kMpixels) rate = double(stats.pixels_written) / (ms * 1000.0);
    if (info.unit == tessera::bench::RateUnit::kMtriangles) rate = info.work_per_frame / (ms * 1000.0);
    if (csv) {
      std::printf("%s,%u,%.3f,%.2f,%s\n", info.name, device->thread_count(), ms, rate, unit_name(info.unit));
    } else {
      std::printf("%-18s %u thr  %9.3f ms/frame  %10.2f %-12s (%zu frames)\n", info.name,
                  device->thread_count(), ms, rate, unit_name(info.unit), times.size());
      std::printf("  primitives in %llu, culled %llu, clipped %llu; fragments shaded %llu, depth-rejected early %llu;\n"
                  "  texels fetched %llu; pixels written %llu; front end %.2f ms, back end %.2f ms\n",
                  (unsigned long long)stats.primitives_in, (unsigned long long)stats.primitives_culled,
                  (unsigned long long)stats.primitives_clipped, (unsigned long long)stats.fragments_shaded,
                  (unsigned long long)stats.fragments_depth_rejected, (unsigned long long)stats.texels_fetched,
                  (unsigned long long)stats.pixels_written, stats.front_end_ms, stats.back_end_ms);
    }
    std::fflush(stdout);
    if (!png_dir.empty()) {
      auto image = device->read_image(scene->color());
      if (!image) fail(n + ": " + image.error().message);
      const std::string path = png_dir + "/" + n + ".png";
      if (tessera::Status s = tessera::save_png(*image, path); !s) fail(s.error().message);
    }
  }
  return 0;
}

int cmd_info(int argc, char** argv) {
  if (argc == 1 && argv[0][0] != '-') return tessera::app::info_file(argv[0]);
  if (argc > 0) {
    const std::string a = argv[0];
    if (a == "-h" || a == "--help") {
      std::fputs("usage: tessera info [FILE]\n\nWith a glTF or OBJ file: what was loaded from it (nodes, meshes,\n"
                 "primitives, triangles, materials, textures, skins, animations, cameras,\n"
                 "lights, extensions). Without: the SIMD targets this build has and this CPU runs.\n",
                 stdout);
      return 0;
    }
    fail("info takes at most one file name (see 'tessera info --help')");
  }
  std::printf("SIMD targets runnable here, widest first:");
  for (auto t : {tessera::SimdTarget::kAVX512, tessera::SimdTarget::kAVX2, tessera::SimdTarget::kSSE4,
                 tessera::SimdTarget::kNEON}) {
    if (tessera::Device::create({.threads = 1, .simd = t})) std::printf(" %s", tessera::to_string(t));
  }
  std::printf("\n");
  return 0;
}

int cmd_render(int argc, char** argv) {
  if (argc > 0 && argv[0][0] != '-') return tessera::app::render_file(argv[0], argc - 1, argv + 1);
  bool classic = false;
  for (int i = 0; i < argc; ++i) classic = classic || std::string(argv[i]) == "--classic";
  for (int i = 0; i < argc; ++i)
    if (!classic && (std::string(argv[i]) == "-h" || std::string(argv[i]) == "--help")) {
      std::fputs(kRenderUsage, stdout);
      std::fputs("\n", stdout);
      return tessera::app::render_file("", argc, argv);
    }
  if (!classic) return tessera::app::render_file("", argc, argv);
  std::string output = "tessera.png";
  tessera::demos::ClassicSceneOptions scene;
  tessera::DeviceDesc dev_desc;
  bool stats = false;
  uint32_t frames = 1;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kRenderUsage, stdout);
      return 0;
    } else if (a == "--classic") {
    } else if (a == "-o" || a == "--output") {
      output = value();
      if (output.empty()) fail("the output file name is empty");
    } else if (a == "--size") {
      tessera::app::parse_size(value(), &scene.width, &scene.height);
    } else if (a == "--filter") {
      const std::string v = value();
      if (!tessera::app::sampler_for_filter(v, &scene.floor_sampler))
        fail("--filter takes nearest, bilinear, trilinear, aniso2, aniso4, aniso8 or aniso16, not '" + v + "'");
    } else if (a == "--affine") {
      scene.affine = true;
    } else if (a == "--msaa") {
      const char* v = value();
      if (!parse_uint(v, 8, &scene.samples) ||
          (scene.samples != 1 && scene.samples != 2 && scene.samples != 4 && scene.samples != 8))
        fail(std::string("--msaa takes 1, 2, 4 or 8 samples per pixel, not '") + v + "'");
    } else if (a == "--format") {
      const std::string v = value();
      struct Name {
        const char* name;
        tessera::Format format;
      };
      static constexpr Name kFormats[] = {{"rgba8", tessera::Format::kRGBA8_UNORM},
                                          {"bgra8", tessera::Format::kBGRA8_UNORM},
                                          {"srgb", tessera::Format::kRGBA8_SRGB},
                                          {"rgb565", tessera::Format::kRGB565_UNORM},
                                          {"rgba16f", tessera::Format::kRGBA16_FLOAT},
                                          {"rgba32f", tessera::Format::kRGBA32_FLOAT}};
      const Name* found = nullptr;
      for (const Name& n : kFormats)
        if (v == n.name) found = &n;
      if (found == nullptr) fail("--format takes rgba8, bgra8, srgb, rgb565, rgba16f or rgba32f, not '" + v + "'");
      scene.color_format = found->format;
    } else if (a == "--threads") {
      const char* v = value();
      if (!parse_uint(v, 256, &dev_desc.threads))
        fail(std::string("--threads takes a whole number from 0 to 256, not '") + v + "'");
    } else if (a == "--tile") {
      const char* v = value();
      if (!parse_uint(v, 128, &dev_desc.tile_size) || (dev_desc.tile_size != 0 && (dev_desc.tile_size < 16 || dev_desc.tile_size % 16 != 0)))
        fail(std::string("--tile takes 0 or a multiple of 16 from 16 to 128, not '") + v + "'");
    } else if (a == "--simd") {
      std::string v = value();
      if (!parse_simd(v, &dev_desc.simd)) fail("--simd takes best, avx512, avx2, sse4 or neon, not '" + v + "'");
    } else if (a == "--frames") {
      const char* v = value();
      if (!parse_uint(v, 100000, &frames) || frames == 0)
        fail(std::string("--frames takes a whole number from 1 to 100000, not '") + v + "'");
    } else if (a == "--stats") {
      stats = true;
    } else {
      fail("unknown option '" + a + "' for render (see 'tessera render --help')");
    }
  }
  auto device = tessera::Device::create(dev_desc);
  if (!device) fail(device.error().message);
  auto prepared = tessera::demos::ClassicScene::create(*device, scene);
  if (!prepared) fail(prepared.error().message);
  std::vector<double> times;
  for (uint32_t f = 0; f < frames; ++f) {
    device->reset_stats();
    const auto t0 = std::chrono::steady_clock::now();
    if (tessera::Status s = prepared->render(); !s) fail(s.error().message);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  const double ms = times[times.size() / 2];
  const bool wide = tessera::is_float_format(scene.color_format);
  if (wide) {
    auto texels = prepared->texels();
    if (!texels) fail(texels.error().message);
    auto image = tessera::image16_from_texels(scene.color_format, scene.width, scene.height, *texels);
    if (!image) fail(image.error().message);
    if (tessera::Status s = tessera::save_png16(*image, output); !s) fail(s.error().message);
  } else {
    auto image = prepared->image();
    if (!image) fail(image.error().message);
    if (tessera::Status s = tessera::save_png(*image, output); !s) fail(s.error().message);
  }
  std::printf("wrote %s (%ux%u %s, %u sample%s, %u-bit PNG, %u threads, %s, %.2f ms a frame%s)\n",
              output.c_str(), scene.width, scene.height, tessera::to_string(scene.color_format), scene.samples,
              scene.samples > 1 ? "s" : "", wide ? 16u : 8u, device->thread_count(),
              tessera::to_string(device->simd_target()), ms, frames > 1 ? ", median" : "");
  if (stats) {
    const tessera::FrameStats st = device->stats();
    std::printf("primitives in %llu, culled %llu, clipped %llu; vertices shaded %llu\n"
                "fragments tested %llu, shaded %llu, depth-rejected %llu, stencil-rejected %llu, alpha-rejected %llu,"
                " chroma-keyed %llu; blended %llu, pixels written %llu\n"
                "front end %.2f ms, back end %.2f ms, %u flush(es), tile %u\n",
                (unsigned long long)st.primitives_in, (unsigned long long)st.primitives_culled,
                (unsigned long long)st.primitives_clipped, (unsigned long long)st.vertices_shaded,
                (unsigned long long)st.fragments_tested, (unsigned long long)st.fragments_shaded,
                (unsigned long long)st.fragments_depth_rejected, (unsigned long long)st.fragments_stencil_rejected,
                (unsigned long long)st.fragments_alpha_rejected, (unsigned long long)st.fragments_chroma_rejected,
                (unsigned long long)st.fragments_blended, (unsigned long long)st.pixels_written, st.front_end_ms, st.back_end_ms, st.flushes,
                device->last_tile_size());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (cmd == "render") return cmd_render(argc - 2, argv + 2);
  if (cmd == "info") return cmd_info(argc - 2, argv + 2);
  if (cmd == "bench") return cmd_bench(argc - 2, argv + 2);
  if (cmd == "view") {
#if TESSERA_HAS_VIEWER
    if (argc > 2 && argv[2][0] != '-') return tessera::app::view_file(argv[2], argc - 3, argv + 3);
    return tessera::app::view_file("", argc - 2, argv + 2);
#else
    fail("this tessera was built without the viewer (SDL2 was not found, or TESSERA_BUILD_VIEWER=OFF)");
#endif
  }
  fail("unknown command '" + cmd + "' (see 'tessera --help')");
}
