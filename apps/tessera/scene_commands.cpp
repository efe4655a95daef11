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
#include "default_scene.hpp"
#include "tessera/animation.hpp"
#include "tessera/detail/srgb_tables.hpp"
#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/post.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::app {

namespace {

constexpr const char* kRenderFileUsage =
    "usage: tessera render FILE [-o OUT.png] [--size WxH] [--camera N] [--orbit YAW,PITCH[,DISTANCE]]\n"
    "                      [--animation N|none] [--time T] [--frames A-B] [--fps F] [--filter FILTER]\n"
    "                      [--msaa N] [--threads N] [--background COLOUR] [--shading MODE]\n"
    "                      [--env FILE|sky|none] [--exposure EV] [--tone-map CURVE] [--shadows on|off]\n"
    "                      [--scene N] [--simd TARGET] [--stats]\n"
    "\n"
    "Renders a glTF 2.0 (.gltf, .glb) or OBJ (.obj with its .mtl) scene to PNG;\n"
    "without FILE, the built-in scene: the shading ladder side by side.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE     where to write the PNG (default: the scene's name .png);\n"
    "                        with --frames, a run of # in it becomes the frame number\n"
    "                        (walk_####.png), else _NNNN goes before the extension\n"
    "  --size WxH            image size in pixels, 1..16384 each (default: 1920x1080)\n"
    "  --camera N            look through the file's camera N (default: a camera that\n"
    "                        frames the whole scene from the front, +Z)\n"
    "  --orbit YAW,PITCH[,DISTANCE]\n"
    "                        the framing camera turned YAW degrees about +Y and raised\n"
    "                        PITCH degrees, at DISTANCE from the centre (default: 0,0\n"
    "                        and as close as shows the whole scene)\n"
    "  --animation N|none    which animation plays (default: 0 when the file has any)\n"
    "  --time T              seconds into the animation (default: 0)\n"
    "  --frames A-B          render frames A to B: frame i at time T + i / fps; a file\n"
    "                        without animation orbits once around it over the frames\n"
    "  --fps F               frames per second of the sequence (default: 24)\n"
    "  --filter FILTER       filter every texture with nearest, bilinear, trilinear,\n"
    "                        aniso2, aniso4, aniso8 or aniso16 (default: the file's\n"
    "                        samplers; trilinear where it gives none)\n"
    "  --msaa N              samples per pixel: 1, 2, 4 or 8 (default: 1)\n"
    "  --threads N           rendering threads, the calling one included; 0: one per\n"
    "                        core (default: 0)\n"
    "  --background COLOUR   #RRGGBB or #RRGGBBAA (sRGB, as in CSS), R,G,B[,A] (linear,\n"
    "                        0..1), black, white, grey, transparent, or sky: the\n"
    "                        environment (default: #3e3e44; the built-in scene: sky)\n"
    "  --shading MODE        flat (a colour per triangle), gouraud (lit per vertex),\n"
    "                        phong (Blinn-Phong per pixel), pbr (glTF's metallic-\n"
    "                        roughness BRDF with every map), unlit (base colour times\n"
    "                        vertex colour, no light, no tone map); default: pbr\n"
    "  --env FILE|sky|none   image-based light from an equirectangular .hdr or .exr,\n"
    "                        the built-in sky and its sun (default), or none (a key\n"
    "                        and a fill light and a constant ambient)\n"
    "  --exposure EV         stops of exposure before the tone map (default: 0)\n"
    "  --tone-map CURVE      aces (default), reinhard or none (clamp)\n"
    "  --shadows on|off      shadow maps for directional and spot lights (default: on)\n"
    "  --scene N             which of the file's scenes (default: its default scene)\n"
    "  --simd TARGET         best, avx512, avx2, sse4 or neon (default: best)\n"
    "  --stats               print the last frame's pipeline statistics\n"
    "  -h, --help            show this help\n";


bool parse_background(const std::string& v, std::array<float, 4>* out) {
  if (v == "black") *out = {0, 0, 0, 1};
  else if (v == "white") *out = {1, 1, 1, 1};
  else if (v == "grey" || v == "gray") return parse_background("#808080", out);
  else if (v == "transparent") *out = {0, 0, 0, 0};
  else if (!v.empty() && v[0] == '#') {
    if (v.size() != 7 && v.size() != 9) return false;
    uint8_t c[4] = {0, 0, 0, 255};
    for (size_t i = 0; i + 1 < v.size(); i += 2) {
      char* end = nullptr;
      const std::string byte = v.substr(i + 1, 2);
      const long b = std::strtol(byte.c_str(), &end, 16);
      if (*end != '\0' || byte.size() != 2 || !std::isxdigit(byte[0]) || !std::isxdigit(byte[1])) return false;
      c[i / 2] = uint8_t(b);
    }
    // The sRGB bytes decoded by the table the pipeline decodes with.
    *out = {tessera::detail::kSrgbDecode[c[0]], tessera::detail::kSrgbDecode[c[1]],
            tessera::detail::kSrgbDecode[c[2]], float(c[3]) / 255.0f};
  } else {
    float c[4] = {0, 0, 0, 1};
    size_t n = 0, start = 0;
    while (n < 4) {
      const size_t comma = v.find(',', start);
      const std::string part = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      char* end = nullptr;
      const float x = std::strtof(part.c_str(), &end);
      if (part.empty() || *end != '\0' || !(x >= 0.0f && x <= 1.0f)) return false;
      c[n++] = x;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (n < 3 || v.find(',', start) != std::string::npos) return false;
    *out = {c[0], c[1], c[2], c[3]};
  }
  return true;
}

bool parse_float(const std::string& s, float lo, float hi, float* out) {
  char* end = nullptr;
  const float x = std::strtof(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(x >= lo && x <= hi)) return false;
  *out = x;
  return true;
}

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

// 2^ev without libm (reproducible): 2^floor exactly, the fraction's
// power from its Taylor series.
float exp2_stops(float ev) {
  const double whole = std::floor(double(ev));
  const double x = (double(ev) - whole) * 0.69314718055994530942;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 20; ++k) sum += term *= x / k;
  return float(std::ldexp(sum, int(whole)));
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
  scene::RenderOptions options;
  (void)parse_background("#3e3e44", &options.background);
  scene::FrameOptions frame;
  DeviceDesc dev_desc;
  std::string output;
  bool animation_given = false, stats = false, sequence = false, shading_given = false, orbit_given = false,
       background_given = false;
  std::string env_file;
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
      return 0;
    } else if (a == "-o" || a == "--output") {
      output = value();
      if (output.empty()) fail("the output file name is empty");
    } else if (a == "--size") {
      parse_size(value(), &options.width, &options.height);
    } else if (a == "--camera") {
      const std::string v = value();
      uint32_t c = 0;
      if (!parse_uint(v.c_str(), 1u << 30, &c)) fail("--camera takes a camera number, not '" + v + "'");
      frame.camera = int32_t(c);
    } else if (a == "--orbit") {
      const std::string v = value();
      std::vector<std::string> parts;
      for (size_t s = 0;;) {
        const size_t comma = v.find(',', s);
        parts.push_back(v.substr(s, comma == std::string::npos ? std::string::npos : comma - s));
        if (comma == std::string::npos) break;
        s = comma + 1;
      }
      if ((parts.size() != 2 && parts.size() != 3) || !parse_float(parts[0], -1e6f, 1e6f, &frame.yaw) ||
          !parse_float(parts[1], -90.0f, 90.0f, &frame.pitch) ||
          (parts.size() == 3 && !parse_float(parts[2], 1e-6f, 1e30f, &frame.distance)))
        fail("--orbit takes YAW,PITCH[,DISTANCE] in degrees (pitch -90..90) and scene units, not '" + v + "'");
      orbit_given = true;
    } else if (a == "--animation") {
      const std::string v = value();
      uint32_t n = 0;
      if (v == "none") {
        frame.animation = -1;
      } else if (parse_uint(v.c_str(), 1u << 30, &n)) {
        frame.animation = int32_t(n);
      } else {
        fail("--animation takes an animation number or none, not '" + v + "'");
      }
      animation_given = true;
    } else if (a == "--time") {
      const std::string v = value();
      if (!parse_float(v, -1e9f, 1e9f, &frame.time)) fail("--time takes a number of seconds, not '" + v + "'");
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
    } else if (a == "--filter") {
      const std::string v = value();
      if (!sampler_for_filter(v, &options.filter))
        fail("--filter takes nearest, bilinear, trilinear, aniso2, aniso4, aniso8 or aniso16, not '" + v + "'");
      options.override_filter = true;
    } else if (a == "--msaa") {
      const std::string v = value();
      if (!parse_uint(v.c_str(), 8, &options.samples) ||
          (options.samples != 1 && options.samples != 2 && options.samples != 4 && options.samples != 8))
        fail("--msaa takes 1, 2, 4 or 8 samples per pixel, not '" + v + "'");
    } else if (a == "--threads") {
      const std::string v = value();
      if (!parse_uint(v.c_str(), 256, &dev_desc.threads))
        fail("--threads takes a whole number from 0 to 256, not '" + v + "'");
    } else if (a == "--background") {
      const std::string v = value();
      background_given = true;
      if (v == "sky" || v == "env") {
        options.environment_background = true;
      } else if (!parse_background(v, &options.background))
        fail("--background takes #RRGGBB, #RRGGBBAA, R,G,B[,A] in 0..1, black, white, grey, transparent or sky, not '" +
             v + "'");
    } else if (a == "--shading") {
      const std::string v = value();
      if (!scene::shading_from_name(v, &options.shading))
        fail("--shading takes flat, gouraud, phong, pbr, unlit or default, not '" + v + "'");
      shading_given = true;
    } else if (a == "--env") {
      env_file = value();
      if (env_file.empty()) fail("--env takes an .hdr or .exr file, sky or none");
    } else if (a == "--exposure") {
      const std::string v = value();
      float ev = 0.0f;
      if (!parse_float(v, -20.0f, 20.0f, &ev)) fail("--exposure takes stops from -20 to 20, not '" + v + "'");
      options.exposure = exp2_stops(ev);
    } else if (a == "--tone-map") {
      const std::string v = value();
      if (v == "aces") options.tone_map = post::ToneMap::kAces;
      else if (v == "reinhard") options.tone_map = post::ToneMap::kReinhard;
      else if (v == "none") options.tone_map = post::ToneMap::kNone;
      else fail("--tone-map takes aces, reinhard or none, not '" + v + "'");
    } else if (a == "--shadows") {
      const std::string v = value();
      if (v == "on") options.shadows = true;
      else if (v == "off") options.shadows = false;
      else fail("--shadows takes on or off, not '" + v + "'");
    } else if (a == "--scene") {
      const std::string v = value();
      uint32_t n = 0;
      if (!parse_uint(v.c_str(), 1u << 30, &n)) fail("--scene takes a scene number, not '" + v + "'");
      options.scene = int32_t(n);
    } else if (a == "--simd") {
      const std::string v = value();
      if (!parse_simd(v, &dev_desc.simd)) fail("--simd takes best, avx512, avx2, sse4 or neon, not '" + v + "'");
    } else if (a == "--stats") {
      stats = true;
    } else {
      fail("unknown option '" + a + "' for render (see 'tessera render FILE --help')");
    }
  }
  // The file, or the built-in scene: the shading ladder, seen from a
  // little above.
  const bool builtin = path.empty();
  scene::BuiltinScene ladder;
  Result<scene::Model> model = scene::Model{};
  if (builtin) {
    auto made = scene::builtin_scene();
    if (!made) fail(made.error().message);
    ladder = std::move(*made);
    model = std::move(ladder.model);
    if (!shading_given) options.material_shading = ladder.material_shading;
    if (!orbit_given) frame.pitch = ladder.pitch;
    if (!background_given) options.environment_background = true;
  } else {
    model = scene::load_scene(path);
    if (!model) fail(model.error().message);
  }
  // The environment: a file, the built-in sky (the default) or none.
  scene::Environment environment;
  if (env_file == "none") {
    options.sky = false;
  } else if (!env_file.empty() && env_file != "sky") {
    auto image = load_hdr_image(env_file);
    if (!image) fail(image.error().message);
    auto env = scene::prefilter_equirect(*image);
    if (!env) fail(env_file + ": " + env.error().message);
    environment = std::move(*env);
    options.environment = &environment;
  }
  if (!animation_given) frame.animation = model->animations.empty() ? -1 : 0;
  if (frame.animation >= 0 && size_t(frame.animation) >= model->animations.size())
    fail(path + ": animation " + std::to_string(frame.animation) + " asked for, but the file has " +
         std::to_string(model->animations.size()));
  if (frame.camera >= 0 && size_t(frame.camera) >= model->cameras.size())
    fail(path + ": camera " + std::to_string(frame.camera) + " asked for, but the file has " +
         std::to_string(model->cameras.size()));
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
