// The options `tessera render FILE` and `tessera view FILE` share
// (scene_setup.hpp), and making the scene they name ready to render.
#include "scene_setup.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "default_scene.hpp"
#include "tessera/detail/srgb_tables.hpp"

namespace tessera::app {

const char* const kSceneOptionsHelp =
    "  --size WxH            image size in pixels, 1..16384 each (default: 1920x1080;\n"
    "                        view: the window's first size, 1280x720)\n"
    "  --camera N            look through the file's camera N (default: a camera that\n"
    "                        frames the whole scene from the front, +Z, a little above)\n"
    "  --orbit YAW,PITCH[,DISTANCE]\n"
    "                        the framing camera turned YAW degrees about +Y and raised\n"
    "                        PITCH degrees, at DISTANCE from its target (default: 0,15\n"
    "                        and as close as shows the whole scene)\n"
    "  --target X,Y,Z        the point the framing camera looks at (default: the\n"
    "                        centre of the scene's bounds)\n"
    "  --animation N|none    which animation plays (default: 0 when the file has any)\n"
    "  --time T              seconds into the animation (default: 0)\n"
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
    "  --wireframe           draw every triangle's edges over the shaded scene\n"
    "  --affine              interpolate texture coordinates without perspective, as\n"
    "                        the first texture mappers did (textures swim)\n"
    "  --scene N             which of the file's scenes (default: its default scene)\n"
    "  --simd TARGET         best, avx512, avx2, sse4 or neon (default: best)\n";

namespace {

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

}  // namespace

bool parse_float(const std::string& s, float lo, float hi, float* out) {
  char* end = nullptr;
  const float x = std::strtof(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !(x >= lo && x <= hi)) return false;
  *out = x;
  return true;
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


SceneSetup default_scene_setup() {
  SceneSetup setup;
  (void)parse_background("#3e3e44", &setup.options.background);
  return setup;
}

namespace {

// "A,B,C..." split at its commas.
std::vector<std::string> split_commas(const std::string& v) {
  std::vector<std::string> parts;
  for (size_t s = 0;;) {
    const size_t comma = v.find(',', s);
    parts.push_back(v.substr(s, comma == std::string::npos ? std::string::npos : comma - s));
    if (comma == std::string::npos) break;
    s = comma + 1;
  }
  return parts;
}

}  // namespace

bool parse_scene_option(int argc, char** argv, int* i, SceneSetup* setup) {
  scene::RenderOptions& options = setup->options;
  scene::FrameOptions& frame = setup->frame;
  const std::string a = argv[*i];
  auto value = [&]() -> std::string {
    if (*i + 1 >= argc) fail("option " + a + " needs a value");
    return argv[++*i];
  };
  if (a == "--size") {
    parse_size(value(), &options.width, &options.height);
  } else if (a == "--camera") {
    const std::string v = value();
    uint32_t c = 0;
    if (!parse_uint(v.c_str(), 1u << 30, &c)) fail("--camera takes a camera number, not '" + v + "'");
    frame.camera = int32_t(c);
  } else if (a == "--orbit") {
    const std::string v = value();
    const std::vector<std::string> parts = split_commas(v);
    if ((parts.size() != 2 && parts.size() != 3) || !parse_float(parts[0], -1e6f, 1e6f, &frame.yaw) ||
        !parse_float(parts[1], -90.0f, 90.0f, &frame.pitch) ||
        (parts.size() == 3 && !parse_float(parts[2], 1e-6f, 1e30f, &frame.distance)))
      fail("--orbit takes YAW,PITCH[,DISTANCE] in degrees (pitch -90..90) and scene units, not '" + v + "'");
    setup->orbit_given = true;
  } else if (a == "--target") {
    const std::string v = value();
    const std::vector<std::string> parts = split_commas(v);
    if (parts.size() != 3 || !parse_float(parts[0], -1e30f, 1e30f, &frame.target.x) ||
        !parse_float(parts[1], -1e30f, 1e30f, &frame.target.y) ||
        !parse_float(parts[2], -1e30f, 1e30f, &frame.target.z))
      fail("--target takes X,Y,Z, three finite numbers, not '" + v + "'");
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
    setup->animation_given = true;
  } else if (a == "--time") {
    const std::string v = value();
    if (!parse_float(v, -1e9f, 1e9f, &frame.time)) fail("--time takes a number of seconds, not '" + v + "'");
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
    if (!parse_uint(v.c_str(), 256, &setup->device.threads))
      fail("--threads takes a whole number from 0 to 256, not '" + v + "'");
  } else if (a == "--background") {
    const std::string v = value();
    setup->background_given = true;
    if (v == "sky" || v == "env") {
      options.environment_background = true;
    } else if (!parse_background(v, &options.background)) {
      fail("--background takes #RRGGBB, #RRGGBBAA, R,G,B[,A] in 0..1, black, white, grey, transparent or sky, not '" +
           v + "'");
    }
  } else if (a == "--shading") {
    const std::string v = value();
    if (!scene::shading_from_name(v, &options.shading))
      fail("--shading takes flat, gouraud, phong, pbr, unlit or default, not '" + v + "'");
    setup->shading_given = true;
  } else if (a == "--env") {
    setup->env_file = value();
    if (setup->env_file.empty()) fail("--env takes an .hdr or .exr file, sky or none");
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
  } else if (a == "--wireframe") {
    options.wireframe = true;
  } else if (a == "--affine") {
    options.affine = true;
  } else if (a == "--scene") {
    const std::string v = value();
    uint32_t n = 0;
    if (!parse_uint(v.c_str(), 1u << 30, &n)) fail("--scene takes a scene number, not '" + v + "'");
    options.scene = int32_t(n);
  } else if (a == "--simd") {
    const std::string v = value();
    if (!parse_simd(v, &setup->device.simd)) fail("--simd takes best, avx512, avx2, sse4 or neon, not '" + v + "'");
  } else {
    return false;
  }
  return true;
}

void load_scene_setup(const std::string& path, SceneSetup* setup, scene::Model* model,
                      scene::Environment* environment) {
  scene::RenderOptions& options = setup->options;
  scene::FrameOptions& frame = setup->frame;
  // The file, or the built-in scene: the shading ladder, seen from a
  // little above.
  setup->is_builtin = path.empty();
  if (setup->is_builtin) {
    auto made = scene::builtin_scene();
    if (!made) fail(made.error().message);
    setup->builtin = std::move(*made);
    *model = std::move(setup->builtin.model);
    if (!setup->shading_given) options.material_shading = setup->builtin.material_shading;
    if (!setup->orbit_given) frame.pitch = setup->builtin.pitch;
    if (!setup->background_given) options.environment_background = true;
  } else {
    auto loaded = scene::load_scene(path);
    if (!loaded) fail(loaded.error().message);
    *model = std::move(*loaded);
  }
  // The environment: a file, the built-in sky (the default) or none.
  const std::string& env_file = setup->env_file;
  if (env_file == "none") {
    options.sky = false;
  } else if (!env_file.empty() && env_file != "sky") {
    auto image = load_hdr_image(env_file);
    if (!image) fail(image.error().message);
    auto env = scene::prefilter_equirect(*image);
    if (!env) fail(env_file + ": " + env.error().message);
    *environment = std::move(*env);
    options.environment = environment;
  }
  if (!setup->animation_given) frame.animation = model->animations.empty() ? -1 : 0;
  if (frame.animation >= 0 && size_t(frame.animation) >= model->animations.size())
    fail(path + ": animation " + std::to_string(frame.animation) + " asked for, but the file has " +
         std::to_string(model->animations.size()));
  if (frame.camera >= 0 && size_t(frame.camera) >= model->cameras.size())
    fail(path + ": camera " + std::to_string(frame.camera) + " asked for, but the file has " +
         std::to_string(model->cameras.size()));
}

}  // namespace tessera::app
