// The tessera command. `tessera render` draws the built-in scene into a PNG;
// later stages add bench, view and scene files as subcommands here.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "default_scene.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"

namespace {

constexpr const char* kUsage =
    "usage: tessera <command> [options]\n"
    "\n"
    "Tessera renders 3D scenes on the CPU.\n"
    "\n"
    "commands:\n"
    "  render    render the built-in scene to a PNG file\n"
    "  info      print the SIMD targets this build has and this CPU runs\n"
    "\n"
    "Run 'tessera <command> --help' for the options of a command.\n";

constexpr const char* kRenderUsage =
    "usage: tessera render [-o FILE] [--size WxH] [--threads N] [--simd TARGET] [--tile N]\n"
    "\n"
    "Renders the built-in default scene (a lit floor, cube, spheres and a torus\n"
    "in perspective) to a PNG file.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE  where to write the PNG (default: tessera.png)\n"
    "  --size WxH         image size in pixels, 1..16384 each (default: 1920x1080)\n"
    "  --threads N        threads doing rendering work in total, the calling\n"
    "                     thread included; 0 means one per core (default: 0)\n"
    "  --simd TARGET      best, avx512, avx2, sse4 or neon (default: best); the\n"
    "                     image is the same for every target\n"
    "  --tile N           tile size in pixels, 16..128 in steps of 16, or 0 to\n"
    "                     choose from the formats (default: 0)\n"
    "  --stats            print pipeline statistics and timings\n"
    "  -h, --help         show this help\n";

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "tessera: %s\n", message.c_str());
  std::exit(2);
}

bool parse_uint(const char* s, uint32_t max, uint32_t* out) {
  if (*s == '\0') return false;
  uint64_t v = 0;
  for (const char* p = s; *p; ++p) {
    if (*p < '0' || *p > '9') return false;
    v = v * 10 + uint64_t(*p - '0');
    if (v > max) return false;
  }
  *out = uint32_t(v);
  return true;
}

int cmd_info() {
  std::printf("SIMD targets runnable here, widest first:");
  for (auto t : {tessera::SimdTarget::kAVX512, tessera::SimdTarget::kAVX2, tessera::SimdTarget::kSSE4,
                 tessera::SimdTarget::kNEON}) {
    if (tessera::Device::create({.threads = 1, .simd = t})) std::printf(" %s", tessera::to_string(t));
  }
  std::printf("\n");
  return 0;
}

int cmd_render(int argc, char** argv) {
  std::string output = "tessera.png";
  tessera::app::DefaultSceneOptions scene;
  tessera::DeviceDesc dev_desc;
  bool stats = false;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) fail("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::fputs(kRenderUsage, stdout);
      return 0;
    } else if (a == "-o" || a == "--output") {
      output = value();
      if (output.empty()) fail("the output file name is empty");
    } else if (a == "--size") {
      std::string v = value();
      size_t x = v.find('x');
      uint32_t w = 0, h = 0;
      if (x == std::string::npos || !parse_uint(v.substr(0, x).c_str(), 16384, &w) ||
          !parse_uint(v.substr(x + 1).c_str(), 16384, &h) || w == 0 || h == 0)
        fail("--size takes WxH with each between 1 and 16384, not '" + v + "'");
      scene.width = w, scene.height = h;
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
      if (v == "best") dev_desc.simd = tessera::SimdTarget::kBest;
      else if (v == "avx512") dev_desc.simd = tessera::SimdTarget::kAVX512;
      else if (v == "avx2") dev_desc.simd = tessera::SimdTarget::kAVX2;
      else if (v == "sse4") dev_desc.simd = tessera::SimdTarget::kSSE4;
      else if (v == "neon") dev_desc.simd = tessera::SimdTarget::kNEON;
      else fail("--simd takes best, avx512, avx2, sse4 or neon, not '" + v + "'");
    } else if (a == "--stats") {
      stats = true;
    } else {
      fail("unknown option '" + a + "' for render (see 'tessera render --help')");
    }
  }
  auto device = tessera::Device::create(dev_desc);
  if (!device) fail(device.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  auto image = tessera::app::render_default_scene(*device, scene);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!image) fail(image.error().message);
  if (tessera::Status s = tessera::save_png(*image, output); !s) fail(s.error().message);
  std::printf("wrote %s (%ux%u, %u threads, %s, %.1f ms)\n", output.c_str(), scene.width, scene.height,
              device->thread_count(), tessera::to_string(device->simd_target()), ms);
  if (stats) {
    const tessera::FrameStats st = device->stats();
    std::printf("primitives in %llu, culled %llu, clipped %llu; vertices shaded %llu\n"
                "fragments shaded %llu, depth-rejected %llu; pixels written %llu\n"
                "front end %.2f ms, back end %.2f ms, %u flush(es), tile %u\n",
                (unsigned long long)st.primitives_in, (unsigned long long)st.primitives_culled,
                (unsigned long long)st.primitives_clipped, (unsigned long long)st.vertices_shaded,
                (unsigned long long)st.fragments_shaded, (unsigned long long)st.fragments_depth_rejected,
                (unsigned long long)st.pixels_written, st.front_end_ms, st.back_end_ms, st.flushes,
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
  if (cmd == "info") return cmd_info();
  fail("unknown command '" + cmd + "' (see 'tessera --help')");
}
