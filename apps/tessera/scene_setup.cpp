// The options `tessera render FILE` and `tessera view FILE` share
// (scene_setup.hpp), checked and stored by CLI11, and making the scene
// they name ready to render.
#include "scene_setup.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_options.hpp"
#include "filter_names.hpp"
#include "tessera/detail/srgb_tables.hpp"

namespace tessera::app {

using viewer::sampler_for_filter;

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

// --orbit's value: the distance only when given.
struct Orbit {
  float yaw = 0, pitch = 0, distance = 0;
  bool has_distance = false;
};

bool parse_orbit(const std::string& v, Orbit* out) {
  const std::vector<std::string> parts = split_commas(v);
  Orbit o;
  o.has_distance = parts.size() == 3;
  if ((parts.size() != 2 && parts.size() != 3) || !parse_float(parts[0], -1e6f, 1e6f, &o.yaw) ||
      !parse_float(parts[1], -90.0f, 90.0f, &o.pitch) ||
      (o.has_distance && !parse_float(parts[2], 1e-6f, 1e30f, &o.distance)))
    return false;
  *out = o;
  return true;
}

bool parse_target(const std::string& v, Vec3f* out) {
  const std::vector<std::string> parts = split_commas(v);
  Vec3f t;
  if (parts.size() != 3 || !parse_float(parts[0], -1e30f, 1e30f, &t.x) || !parse_float(parts[1], -1e30f, 1e30f, &t.y) ||
      !parse_float(parts[2], -1e30f, 1e30f, &t.z))
    return false;
  *out = t;
  return true;
}

bool parse_animation(const std::string& v, int32_t* out) {
  uint32_t n = 0;
  if (v == "none") *out = -1;
  else if (parse_uint(v, 1u << 30, &n)) *out = int32_t(n);
  else return false;
  return true;
}

// --background's value: a colour, or the environment.
struct Background {
  std::array<float, 4> color{};
  bool environment = false;
};

bool parse_background_option(const std::string& v, Background* out) {
  if (v == "sky" || v == "env") return out->environment = true;
  return parse_background(v, &out->color);
}

}  // namespace

void add_scene_options(CLI::App& cmd, SceneSetup* setup) {
  scene::RenderOptions& options = setup->options;
  scene::FrameOptions& frame = setup->frame;
  const size_t before = cmd.get_options().size();
  add_size_option(cmd, &options.width, &options.height,
                  "image size in pixels, 1..16384 each (default: 1920x1080;\n"
                  "view: the window's first size, 1280x720)");
  add_checked<uint32_t>(cmd, "--camera", "N",
                        "look through the file's camera N (default: a camera\n"
                        "that frames the whole scene)",
                        "a camera number", whole(0, 1u << 30), [&frame](const uint32_t& c) { frame.camera = int32_t(c); });
  add_checked<Orbit>(cmd, "--orbit", "YAW,PITCH[,DISTANCE]",
                     "the framing camera turned YAW degrees about +Y and\n"
                     "raised PITCH degrees, at DISTANCE from its target\n"
                     "(default: 0,15, from the front, +Z, a little above, far\n"
                     "enough that the sphere around the scene fits the view)",
                     "YAW,PITCH[,DISTANCE] in degrees (pitch -90..90) and scene units", parse_orbit,
                     [&frame](const Orbit& o) {
                       frame.yaw = o.yaw, frame.pitch = o.pitch;
                       if (o.has_distance) frame.distance = o.distance;
                     });
  add_checked<Vec3f>(cmd, "--target", "X,Y,Z",
                     "the point the framing camera looks at (default: the\n"
                     "centre of the scene's bounds)",
                     "X,Y,Z, three finite numbers", parse_target, &frame.target);
  add_checked<int32_t>(cmd, "--animation", "N|none", "which animation plays (default: 0 when the file has any)",
                       "an animation number or none", parse_animation, &frame.animation);
  add_checked<float>(
      cmd, "--time", "T", "seconds into the animation (default: 0)", "a number of seconds",
      [](const std::string& v, float* t) { return parse_float(v, -1e9f, 1e9f, t); }, &frame.time);
  add_checked<SamplerDesc>(cmd, "--filter", "FILTER",
                           "filter every texture with nearest, bilinear, trilinear,\n"
                           "aniso2, aniso4, aniso8 or aniso16 (default: the file's\n"
                           "samplers; trilinear where it gives none)",
                           "nearest, bilinear, trilinear, aniso2, aniso4, aniso8 or aniso16", sampler_for_filter,
                           [&options](const SamplerDesc& f) { options.filter = f, options.override_filter = true; });
  add_checked<uint32_t>(cmd, "--msaa", "N", "samples per pixel: 1, 2, 4 or 8 (default: 1)",
                        "1, 2, 4 or 8 samples per pixel",
                        one_of<uint32_t>({{"1", 1}, {"2", 2}, {"4", 4}, {"8", 8}}), &options.samples);
  add_device_options(cmd, &setup->device, false);
  add_checked<Background>(cmd, "--background", "COLOUR",
                          "#RRGGBB or #RRGGBBAA (sRGB, as in CSS), R,G,B[,A]\n"
                          "(linear, 0..1), black, white, grey, transparent, or\n"
                          "sky: the environment (default: #3e3e44; the built-in\n"
                          "scene: sky)",
                          "#RRGGBB, #RRGGBBAA, R,G,B[,A] in 0..1, black, white, grey, transparent or sky",
                          parse_background_option, [&options](const Background& b) {
                            if (b.environment) options.environment_background = true;
                            else options.background = b.color;
                          });
  add_checked<scene::Shading>(cmd, "--shading", "MODE",
                              "flat (a colour per triangle), gouraud (lit per vertex),\n"
                              "phong (Blinn-Phong per pixel), pbr (glTF's metallic-\n"
                              "roughness BRDF with every map), unlit (base colour\n"
                              "times vertex colour, no light, no tone map); default:\n"
                              "pbr (the built-in scene: each rung its own)",
                              "flat, gouraud, phong, pbr, unlit or default", scene::shading_from_name,
                              &options.shading);
  add_checked<std::string>(
      cmd, "--env", "FILE|sky|none",
      "image-based light from an equirectangular .hdr or .exr,\n"
      "the built-in sky and its sun (default), or none (a key\n"
      "and a fill light and a constant ambient)",
      "an .hdr or .exr file, sky or none", [](const std::string& v, std::string* out) { return !v.empty() && (*out = v, true); },
      &setup->env_file);
  add_checked<float>(
      cmd, "--exposure", "EV", "stops of exposure before the tone map (default: 0)", "stops from -20 to 20",
      [](const std::string& v, float* ev) { return parse_float(v, -20.0f, 20.0f, ev); },
      [&options](const float& ev) { options.exposure = exp2_stops(ev); });
  add_checked<post::ToneMap>(cmd, "--tone-map", "CURVE", "aces (default), reinhard or none (clamp)",
                             "aces, reinhard or none",
                             one_of<post::ToneMap>({{"aces", post::ToneMap::kAces},
                                                    {"reinhard", post::ToneMap::kReinhard},
                                                    {"none", post::ToneMap::kNone}}),
                             &options.tone_map);
  add_checked<bool>(cmd, "--shadows", "on|off", "shadow maps for directional and spot lights (default: on)",
                    "on or off", one_of<bool>({{"on", true}, {"off", false}}), &options.shadows);
  cmd.add_flag("--wireframe", options.wireframe, "draw every triangle's edges over the shaded scene");
  cmd.add_flag("--affine", options.affine,
               "interpolate texture coordinates without perspective,\n"
               "as the first texture mappers did (textures swim)");
  add_checked<uint32_t>(cmd, "--scene", "N", "which of the file's scenes (default: its default scene)",
                        "a scene number", whole(0, 1u << 30), [&options](const uint32_t& n) { options.scene = int32_t(n); });
  const std::vector<CLI::Option*> all = cmd.get_options();
  for (size_t k = before; k < all.size(); ++k) all[k]->group(kSceneOptionsGroup);
}

void note_given_options(const CLI::App& cmd, SceneSetup* setup) {
  setup->animation_given = cmd.count("--animation") > 0;
  setup->shading_given = cmd.count("--shading") > 0;
  setup->orbit_given = cmd.count("--orbit") > 0;
  setup->background_given = cmd.count("--background") > 0;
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
    frame.framing = setup->builtin.framing;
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
