// `tessera render --classic`: the classic scene of demos/ rendered straight
// into a colour target of any format, without the scene renderer, timed
// over --frames identical frames; an 8-bit or a 16-bit PNG out. A command
// of its own with options of its own, which main.cpp picks when the render
// command's arguments hold --classic.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "classic_scene.hpp"
#include "cli_options.hpp"
#include "filter_names.hpp"
#include "tessera/device.hpp"
#include "tessera/image.hpp"

namespace tessera::app {

using viewer::sampler_for_filter;

namespace {

struct ClassicRequest {
  std::string output = "tessera.png";
  demos::ClassicSceneOptions scene;
  DeviceDesc device;
  bool stats = false;
  uint32_t frames = 1;
};

void print_stats(const Device& device) {
  const FrameStats st = device.stats();
  std::printf("primitives in %llu, culled %llu, clipped %llu; vertices shaded %llu\n"
              "fragments tested %llu, shaded %llu, depth-rejected %llu, stencil-rejected %llu, alpha-rejected %llu,"
              " chroma-keyed %llu; blended %llu, pixels written %llu\n"
              "front end %.2f ms, back end %.2f ms, %u flush(es), tile %u\n",
              (unsigned long long)st.primitives_in, (unsigned long long)st.primitives_culled,
              (unsigned long long)st.primitives_clipped, (unsigned long long)st.vertices_shaded,
              (unsigned long long)st.fragments_tested, (unsigned long long)st.fragments_shaded,
              (unsigned long long)st.fragments_depth_rejected, (unsigned long long)st.fragments_stencil_rejected,
              (unsigned long long)st.fragments_alpha_rejected, (unsigned long long)st.fragments_chroma_rejected,
              (unsigned long long)st.fragments_blended, (unsigned long long)st.pixels_written, st.front_end_ms,
              st.back_end_ms, st.flushes, device.last_tile_size());
}

int render_classic(const ClassicRequest& request) {
  const demos::ClassicSceneOptions& scene = request.scene;
  const std::string& output = request.output;
  const uint32_t frames = request.frames;
  auto device = Device::create(request.device);
  if (!device) fail(device.error().message);
  auto prepared = demos::ClassicScene::create(*device, scene);
  if (!prepared) fail(prepared.error().message);
  std::vector<double> times;
  for (uint32_t f = 0; f < frames; ++f) {
    device->reset_stats();
    const auto t0 = std::chrono::steady_clock::now();
    if (Status s = prepared->render(); !s) fail(s.error().message);
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(times.begin(), times.end());
  const double ms = times[times.size() / 2];
  const bool wide = is_float_format(scene.color_format);
  if (wide) {
    auto texels = prepared->texels();
    if (!texels) fail(texels.error().message);
    auto image = image16_from_texels(scene.color_format, scene.width, scene.height, *texels);
    if (!image) fail(image.error().message);
    if (Status s = save_png16(*image, output); !s) fail(s.error().message);
  } else {
    auto image = prepared->image();
    if (!image) fail(image.error().message);
    if (Status s = save_png(*image, output); !s) fail(s.error().message);
  }
  std::printf("wrote %s (%ux%u %s, %u sample%s, %u-bit PNG, %u threads, %s, %.2f ms a frame%s)\n", output.c_str(),
              scene.width, scene.height, to_string(scene.color_format), scene.samples, scene.samples > 1 ? "s" : "",
              wide ? 16u : 8u, device->thread_count(), to_string(device->simd_target()), ms,
              frames > 1 ? ", median" : "");
  if (request.stats) print_stats(*device);
  return 0;
}

}  // namespace

Command add_classic_command(CLI::App& app) {
  auto request = std::make_shared<ClassicRequest>();
  demos::ClassicSceneOptions& scene = request->scene;
  CLI::App* cmd = app.add_subcommand("render", "render the classic scene to PNG");
  cmd->footer(
      "Renders the classic built-in scene (a lit, textured floor to the horizon,\n"
      "a cube, spheres and a torus in perspective, in fog) straight into a\n"
      "colour target of any format, without the scene renderer.");
  cmd->add_flag("--classic")->description("the classic scene (this command)");
  add_checked<std::string>(
      *cmd, "-o,--output", "FILE", "where to write the PNG (default: tessera.png)", "a file name",
      [](const std::string& v, std::string* out) { return !v.empty() && (*out = v, true); }, &request->output);
  add_size_option(*cmd, &scene.width, &scene.height, "image size in pixels, 1..16384 each (default: 1920x1080)");
  add_checked<Format>(*cmd, "--format", "FORMAT",
                      "the colour target: rgba8, bgra8, srgb, rgb565 (8-bit\n"
                      "PNG) or rgba16f, rgba32f (16-bit PNG, clamped to\n"
                      "[0, 1]) (default: rgba8)",
                      "rgba8, bgra8, srgb, rgb565, rgba16f or rgba32f",
                      one_of<Format>({{"rgba8", Format::kRGBA8_UNORM},
                                      {"bgra8", Format::kBGRA8_UNORM},
                                      {"srgb", Format::kRGBA8_SRGB},
                                      {"rgb565", Format::kRGB565_UNORM},
                                      {"rgba16f", Format::kRGBA16_FLOAT},
                                      {"rgba32f", Format::kRGBA32_FLOAT}}),
                      &scene.color_format);
  add_checked<uint32_t>(*cmd, "--msaa", "N",
                        "samples per pixel: 1, 2, 4 or 8, resolved into the\nimage (default: 1)",
                        "1, 2, 4 or 8 samples per pixel",
                        one_of<uint32_t>({{"1", 1}, {"2", 2}, {"4", 4}, {"8", 8}}), &scene.samples);
  add_checked<SamplerDesc>(*cmd, "--filter", "FILTER",
                           "the floor texture's filter: nearest, bilinear,\n"
                           "trilinear, aniso2, aniso4, aniso8 or aniso16\n"
                           "(default: trilinear)",
                           "nearest, bilinear, trilinear, aniso2, aniso4, aniso8 or aniso16", sampler_for_filter,
                           &scene.floor_sampler);
  cmd->add_flag("--affine", scene.affine,
                "interpolate without perspective, as early software\n"
                "renderers did: the floor texture swims and bends");
  add_device_options(*cmd, &request->device, true);
  add_checked<uint32_t>(*cmd, "--frames", "N",
                        "render the frame N times (default: 1) and report the\n"
                        "median time of one frame; every frame is identical",
                        "a whole number from 1 to 100000", whole(1, 100000), &request->frames);
  cmd->add_flag("--stats", request->stats, "print the last frame's pipeline statistics");
  return [request, cmd] {
    refuse_extras(*cmd, "tessera render --classic --help");
    return render_classic(*request);
  };
}

}  // namespace tessera::app
