// The tessera command: parses the command line with CLI11 into one of the
// subcommands (render, view, bench, info) and runs it. Help goes to stdout with status 0; a
// parse error is one line "tessera: ..." on stderr with status 2.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "classic_scene.hpp"
#include "cli_options.hpp"
#include "cli_util.hpp"
#include "filters.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"

namespace {

using tessera::app::Command;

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

// The commands not yet on CLI11: their arguments, as they were given,
// to their own parsers.
Command add_pass_through(CLI::App& app, const char* name, const char* description, int (*run)(int, char**)) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->prefix_command();
  cmd->set_help_flag();
  return [cmd, run] {
    std::vector<std::string> args = cmd->remaining();
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    return run(int(args.size()), argv.data());
  };
}

Command add_render(CLI::App& app) {
  return add_pass_through(app, "render", "render a glTF or OBJ file, or the built-in scene, to PNG", cmd_render);
}

#if TESSERA_HAS_VIEWER
int cmd_view(int argc, char** argv) {
  if (argc > 0 && argv[0][0] != '-') return tessera::app::view_file(argv[0], argc - 1, argv + 1);
  return tessera::app::view_file("", argc, argv);
}

Command add_view(CLI::App& app) {
  return add_pass_through(app, "view", "show a glTF or OBJ file, or the built-in scene, in a window", cmd_view);
}
#endif

#if !TESSERA_HAS_VIEWER
Command add_missing_view_command(CLI::App& app) {
  app.add_subcommand("view", "show a scene in a window (not in this build)")->allow_extras();
  return []() -> int {
    tessera::app::fail("this tessera was built without the viewer (SDL2 was not found, or TESSERA_BUILD_VIEWER=OFF)");
  };
}
#endif

}  // namespace

int main(int argc, char** argv) {
  namespace app = tessera::app;
  CLI::App cli("Tessera renders 3D scenes on the CPU.", "tessera");
  // Inherited by every subcommand: a repeated option takes its last
  // value, as before; arguments no command knows are refused by
  // refuse_extras with the command's own line.
  cli.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  cli.allow_extras();
  cli.require_subcommand(0, 1);
  cli.set_help_flag("-h,--help", "show this help");
  cli.formatter(app::make_formatter());

  std::vector<std::pair<CLI::App*, Command>> commands;
  auto add = [&](const char* name, Command (*make)(CLI::App&)) {
    Command run = make(cli);
    commands.emplace_back(cli.get_subcommand(name), std::move(run));
  };
  add("render", add_render);
#if TESSERA_HAS_VIEWER
  add("view", add_view);
#else
  add("view", add_missing_view_command);
#endif
  add("bench", app::add_bench_command);
  add("info", app::add_info_command);
  cli.footer("Run 'tessera COMMAND --help' for the options of a command.");

  if (argc < 2) {
    std::fputs(cli.help().c_str(), stderr);
    return 2;
  }
  if (std::string(argv[1]) == "help") {
    std::fputs(cli.help().c_str(), stdout);
    return 0;
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& help) {
    return cli.exit(help);
  } catch (const CLI::ParseError& e) {
    app::fail(app::one_line(e));
  }
  for (auto& [cmd, run] : commands)
    if (cmd->parsed()) return run();
  const std::vector<std::string> extras = cli.remaining();
  if (!extras.empty()) app::fail("unknown command '" + extras.front() + "' (see 'tessera --help')");
  std::fputs(cli.help().c_str(), stderr);
  return 2;
}
