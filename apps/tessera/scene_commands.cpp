// `tessera render FILE` and `tessera info FILE`: glTF and OBJ scenes from
// the command line, one still or a numbered sequence of an animation or an
// orbit.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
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

int info_file(const std::string& path) {
  auto loaded = scene::load_scene(path);
  if (!loaded) fail(loaded.error().message);
  const scene::Model& m = *loaded;
  uint64_t triangles = 0, vertices = 0, primitives = 0;
  std::map<Topology, uint64_t> modes;
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      ++primitives;
      vertices += p.vertex_count;
      const uint64_t n = p.indices.empty() ? p.vertex_count : p.indices.size();
      ++modes[p.topology];
      if (p.topology == Topology::kTriangleList) triangles += n / 3;
      if ((p.topology == Topology::kTriangleStrip || p.topology == Topology::kTriangleFan) && n >= 3) triangles += n - 2;
    }
  std::printf("%s: %s\n", path.c_str(), m.format.c_str());
  std::printf("scenes: %zu (default %d)\n", m.scenes.size(), m.default_scene);
  for (size_t i = 0; i < m.scenes.size(); ++i)
    std::printf("  scene %zu '%s': %zu root node(s)\n", i, m.scenes[i].name.c_str(), m.scenes[i].nodes.size());
  std::printf("nodes: %zu\n", m.nodes.size());
  std::printf("meshes: %zu, primitives: %llu, vertices: %llu, triangles: %llu\n", m.meshes.size(),
              (unsigned long long)primitives, (unsigned long long)vertices, (unsigned long long)triangles);
  for (size_t i = 0; i < m.meshes.size(); ++i) {
    const auto& mesh = m.meshes[i];
    std::printf("  mesh %zu '%s':", i, mesh.name.c_str());
    for (const auto& p : mesh.primitives) {
      std::printf(" [%u vertices, %zu indices, %zu UV set(s)%s%s%s%s, material %d", p.vertex_count, p.indices.size(),
                  p.texcoords.size(), p.normals.empty() ? "" : ", normals", p.colors.empty() ? "" : ", colours",
                  p.tangents.empty() ? "" : (p.tangents_generated ? ", tangents (generated)" : ", tangents"),
                  p.joints.empty() ? "" : ", skinned", p.material);
      if (!p.targets.empty()) std::printf(", %zu morph target(s)", p.targets.size());
      std::printf("]");
    }
    std::printf("\n");
  }
  static const char* kAlpha[] = {"OPAQUE", "MASK", "BLEND"};
  std::printf("materials: %zu\n", m.materials.size());
  for (size_t i = 0; i < m.materials.size(); ++i) {
    const auto& mat = m.materials[i];
    std::printf("  material %zu '%s': %s%s%s, base colour (%.3g %.3g %.3g %.3g)", i, mat.name.c_str(),
                kAlpha[int(mat.alpha_mode)], mat.double_sided ? ", double-sided" : "", mat.unlit ? ", unlit" : "",
                mat.base_color_factor.x, mat.base_color_factor.y, mat.base_color_factor.z, mat.base_color_factor.w);
    const std::pair<const char*, const scene::TextureUse*> uses[] = {
        {"base colour", &mat.base_color}, {"metallic-roughness", &mat.metallic_roughness}, {"normal", &mat.normal},
        {"occlusion", &mat.occlusion},    {"emissive", &mat.emissive},                     {"specular", &mat.specular},
        {"bump", &mat.bump}};
    for (const auto& [name, use] : uses)
      if (use->valid()) std::printf(", %s texture %d (UV %u)", name, use->texture, use->texcoord);
    std::printf("\n");
  }
  std::printf("textures: %zu, images: %zu\n", m.textures.size(), m.images.size());
  for (size_t i = 0; i < m.images.size(); ++i)
    std::printf("  image %zu '%s': %ux%u\n", i, m.images[i].name.c_str(), m.images[i].image.width,
                m.images[i].image.height);
  std::printf("skins: %zu\n", m.skins.size());
  for (size_t i = 0; i < m.skins.size(); ++i)
    std::printf("  skin %zu '%s': %zu joints\n", i, m.skins[i].name.c_str(), m.skins[i].joints.size());
  std::printf("animations: %zu\n", m.animations.size());
  for (size_t i = 0; i < m.animations.size(); ++i)
    std::printf("  animation %zu '%s': %.3f s (%.3f to %.3f), %zu channel(s)\n", i, m.animations[i].name.c_str(),
                m.animations[i].end - m.animations[i].start, m.animations[i].start, m.animations[i].end,
                m.animations[i].channels.size());
  std::printf("cameras: %zu\n", m.cameras.size());
  for (size_t i = 0; i < m.cameras.size(); ++i) {
    const auto& c = m.cameras[i];
    if (c.type == scene::Camera::Type::kPerspective)
      std::printf("  camera %zu '%s': perspective, yfov %.4g rad, znear %.4g, zfar %s\n", i, c.name.c_str(), c.yfov,
                  c.znear, c.zfar > 0 ? std::to_string(c.zfar).c_str() : "infinite");
    else
      std::printf("  camera %zu '%s': orthographic, xmag %.4g, ymag %.4g, znear %.4g, zfar %.4g\n", i,
                  c.name.c_str(), c.xmag, c.ymag, c.znear, c.zfar);
  }
  static const char* kLight[] = {"directional", "point", "spot"};
  std::printf("lights: %zu\n", m.lights.size());
  for (size_t i = 0; i < m.lights.size(); ++i)
    std::printf("  light %zu '%s': %s, intensity %.4g\n", i, m.lights[i].name.c_str(), kLight[int(m.lights[i].type)],
                m.lights[i].intensity);
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
    return s.empty() ? std::string("none") : s;
  };
  std::printf("extensions used: %s\n", list(m.extensions_used).c_str());
  std::printf("extensions not supported (ignored): %s\n", list(m.extensions_unsupported).c_str());
  for (const auto& w : m.warnings) std::printf("warning: %s\n", w.c_str());
  return 0;
}

}  // namespace tessera::app
