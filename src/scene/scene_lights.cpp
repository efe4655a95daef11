// The lights of a frame and their shadow maps (scene_render_state.hpp):
// the file's punctual lights as posed, else the built-in sky's sun, else a
// key and a fill light fixed to the camera; then a depth-only pass from
// each directional and spot light over the scene's bounds, whose matrix
// and map the lights then carry. Steps of SceneRenderer::render
// (scene_render.cpp), after the draw list and before the main pass.
#include <algorithm>
#include <cmath>

#include "scene/scene_render_state.hpp"

namespace tessera::scene {

using detail::DrawItem;
using detail::Frame;
using detail::GpuPrimitive;
using detail::length;
using detail::PreparedDraw;
using detail::SceneLight;
using detail::SceneUniforms;
using detail::ShaderModel;
using detail::transform_point;

namespace {

// The punctual lights on the scene's nodes, breadth first, in world space.
void file_lights(const Model& model, uint32_t scene, const Pose& pose, std::vector<SceneLight>* lights,
                 std::vector<bool>* spot_or_sun) {
  std::vector<uint32_t> lit(model.scenes[scene].nodes.begin(), model.scenes[scene].nodes.end());
  for (size_t i = 0; i < lit.size(); ++i) {
    const Node& node = model.nodes[lit[i]];
    for (uint32_t c : node.children) lit.push_back(c);
    if (node.light < 0 || size_t(node.light) >= model.lights.size()) continue;
    const Light& L = model.lights[size_t(node.light)];
    const Mat4f& w = pose.world[lit[i]];
    SceneLight o{};
    const Vec3f fwd = normalize(Vec3f{-w.m[2][0], -w.m[2][1], -w.m[2][2]});  // lights point down local -Z
    o.color = {L.color.x * L.intensity, L.color.y * L.intensity, L.color.z * L.intensity, L.range};
    if (L.type == Light::Type::kDirectional) {
      o.position = {-fwd.x, -fwd.y, -fwd.z, 0};
    } else {
      o.position = {w.m[3][0], w.m[3][1], w.m[3][2], 1};
      if (L.type == Light::Type::kSpot) {
        const float ci = float(tessera::cos(L.inner_cone)), co = float(tessera::cos(L.outer_cone));
        const float scale = 1.0f / std::max(0.001f, ci - co);
        o.spot = {fwd.x, fwd.y, fwd.z, scale};
        o.params.x = -co * scale;
      }
    }
    lights->push_back(o);
    spot_or_sun->push_back(L.type != Light::Type::kPoint);
  }
}

// World to shadow-map texture coordinates: clip space through the
// viewport's mapping (x right, y down, depth from 0 to 1).
Mat4f shadow_bias() {
  Mat4f b;
  b.m[0][0] = 0.5f, b.m[3][0] = 0.5f;
  b.m[1][1] = -0.5f, b.m[3][1] = 0.5f;
  b.m[2][2] = 0.5f, b.m[3][2] = 0.5f;
  return b;
}

// A light's view and projection for its shadow map, and the size of one
// of the map's texels in world units (at the scene for a spot).
struct LightView {
  Mat4f view, proj;
  float texel_world;
};

// A directional light: an orthographic box around the bounds lo..hi
// (centre and radius their sphere's), seen along the light.
LightView directional_view(const SceneLight& L, Vec3f lo, Vec3f hi, Vec3f centre, float radius, uint32_t size) {
  LightView v;
  const Vec3f l = normalize(Vec3f{L.position.x, L.position.y, L.position.z});
  const Vec3f up = std::abs(l.y) > 0.99f ? Vec3f{0, 0, 1} : Vec3f{0, 1, 0};
  v.view = look_at(centre + l * (radius * 2.0f), centre, up);
  // The eight corners of the bounds in the light's view.
  float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f, z0 = 1e30f, z1 = -1e30f;
  for (int k = 0; k < 8; ++k) {
    const Vec3f c = transform_point(v.view, {(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
    x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
    z0 = std::min(z0, c.z), z1 = std::max(z1, c.z);
  }
  const float half = std::max(x1 - x0, y1 - y0) * 0.5f * 1.02f;
  const float cx = (x0 + x1) * 0.5f, cy = (y0 + y1) * 0.5f;
  v.proj = detail::orthographic(half, half, -z1 - radius * 0.02f, -z0 + radius * 0.02f);
  v.proj = v.proj * translate({-cx, -cy, 0});
  v.texel_world = 2.0f * half / float(size);
  return v;
}

// A spot light: a perspective over its cone, near and far around the
// bounds' sphere.
LightView spot_view(const SceneLight& L, Vec3f centre, float radius, uint32_t size) {
  LightView v;
  const Vec3f p{L.position.x, L.position.y, L.position.z};
  const Vec3f dir = normalize(Vec3f{L.spot.x, L.spot.y, L.spot.z});
  const Vec3f up = std::abs(dir.y) > 0.99f ? Vec3f{0, 0, 1} : Vec3f{0, 1, 0};
  v.view = look_at(p, p + dir, up);
  // The cone's half angle from its offset and scale: cos(outer) =
  // -offset / scale.
  const float cos_outer = std::clamp(-L.params.x / L.spot.w, 0.05f, 1.0f);
  const double outer = scene::acos(cos_outer);
  const float fovy = float(std::min(2.0 * outer + 0.05, 3.0));
  const float dist = length(centre - p);
  const float far_z = dist + radius;
  const float near_z = std::max(far_z * 0.002f, dist - radius);
  v.proj = perspective(fovy, 1.0f, near_z, far_z);
  v.texel_world = 2.0f * float(tessera::tan(fovy * 0.5)) * std::max(dist, near_z) / float(size);
  return v;
}

}  // namespace

void SceneRenderer::State::collect_lights(Frame* f) {
  std::vector<SceneLight>& lights = frame_lights;
  lights.clear();
  f->spot_or_sun.clear();
  file_lights(*model, scene, f->pose, &lights, &f->spot_or_sun);
  if (lights.empty()) {
    if (has_env && options.environment == nullptr) {
      const Vec3f d = sun.direction, c = sun.color;
      lights.push_back({{d.x, d.y, d.z, 0}, {c.x, c.y, c.z, 0}, {}, {0, -1, 0, 0}, {}});
      f->spot_or_sun.push_back(true);
    } else if (!has_env) {
      // Over the viewer's left shoulder, and a weaker fill from the right,
      // with a constant ambient.
      const Mat4f& v = camera.view;  // rows of its 3 x 3: right, up, back
      const Vec3f right{v.m[0][0], v.m[1][0], v.m[2][0]}, up{v.m[0][1], v.m[1][1], v.m[2][1]},
          back{v.m[0][2], v.m[1][2], v.m[2][2]};
      const Vec3f key = normalize(right * -0.45f + up * 0.65f + back * 0.6f);
      const Vec3f fill = normalize(right * 0.7f + up * -0.1f + back * 0.5f);
      const float pi = float(kPi);
      lights.push_back({{key.x, key.y, key.z, 0}, {0.75f * pi, 0.75f * pi, 0.72f * pi, 0}, {}, {0, -1, 0, 0}, {}});
      lights.push_back({{fill.x, fill.y, fill.z, 0}, {0.22f * pi, 0.23f * pi, 0.26f * pi, 0}, {}, {0, -1, 0, 0}, {}});
      f->spot_or_sun.push_back(false);
      f->spot_or_sun.push_back(false);
      f->base.ambient = {0.18f, 0.18f, 0.2f, 0};
    }
  } else if (!has_env) {
    f->base.ambient = {0.03f, 0.03f, 0.03f, 0};
  }
}

Status SceneRenderer::State::render_shadow_maps(Frame* f) {
  f->shadow_count = 0;
  if (!options.shadows || !f->any_shadow_receiver) return {};
  // The bounds of the scene as posed now.
  Vec3f lo{-1, -1, -1}, hi{1, 1, 1};
  if (!scene_bounds(*model, scene, f->pose, &lo, &hi)) lo = {-1, -1, -1}, hi = {1, 1, 1};
  const Vec3f centre = (lo + hi) * 0.5f;
  const float radius = std::max(length(hi - lo) * 0.5f, 1e-4f);
  uint32_t& count = f->shadow_count;
  for (size_t li = 0; li < frame_lights.size() && count < detail::kMaxShadowMaps; ++li) {
    if (!f->spot_or_sun[li]) continue;
    SceneLight& L = frame_lights[li];
    const bool directional = L.position.w == 0.0f;
    const uint32_t size = directional ? options.shadow_map_size : std::max(16u, options.shadow_map_size / 2);
    const LightView lv = directional ? directional_view(L, lo, hi, centre, radius, size)
                                     : spot_view(L, centre, radius, size);
    // The maps stay from frame to frame; one is remade when its size changes.
    if (count >= shadow_maps.size()) {
      auto t = device->create_texture({.width = size, .height = size, .format = Format::kD32_FLOAT});
      if (!t) return t.error();
      shadow_maps.push_back({*t, size});
    } else if (shadow_maps[count].size != size) {
      (void)device->destroy(shadow_maps[count].depth);
      auto t = device->create_texture({.width = size, .height = size, .format = Format::kD32_FLOAT});
      if (!t) return t.error();
      shadow_maps[count] = {*t, size};
    }
    const Mat4f light_vp = lv.proj * lv.view;
    if (Status s = draw_shadow_casters(*f, shadow_maps[count].depth, light_vp); !s) return s;
    L.shadow = shadow_bias() * light_vp;
    L.params.y = float(count);
    L.params.z = lv.texel_world * 1.5f;
    L.params.w = 1.0f / float(size);
    ++count;
  }
  return {};
}

// One depth-only pass into `depth` from a light: every draw that casts.
Status SceneRenderer::State::draw_shadow_casters(const Frame& f, Texture depth_map, const Mat4f& light_vp) {
  PassDesc pass{};
  pass.color_count = 0;
  pass.depth = DepthAttachment{.texture = depth_map, .clear = true, .clear_depth = 1.0f};
  if (Status s = device->begin_pass(pass); !s) return s;
  Status failed;
  for (size_t d = 0; d < f.draws.size() && failed; ++d) {
    const PreparedDraw& pd = f.draws[d];
    if (!pd.casts) continue;
    const DrawItem& item = f.items[pd.item];
    const Primitive& prim = model->meshes[item.mesh].primitives[item.primitive];
    const GpuPrimitive& gp = meshes[item.mesh][item.primitive];
    SceneUniforms u = pd.u;
    u.view_proj = light_vp;
    u.flags |= detail::kFlagDepthOnly;
    // Only MASK's cutout needs the base colour's alpha in a depth pass.
    if ((u.flags & detail::kFlagMask) == 0) u.flags &= ~detail::kFlagBaseTexture;
    u.light_count = 0;
    auto pipe = pipeline({ShaderModel::kPbr, prim.topology, pd.cull, pd.mirrored, false, true});
    if (!pipe) {
      failed = pipe.error();
      break;
    }
    DrawDesc draw = pd.draw;
    detail::bind_geometry(gp, &draw);
    draw.uniforms = as_bytes(u);
    failed = device->draw(*pipe, draw);
  }
  Status ended = device->end_pass();
  if (!failed) return failed;
  return ended;
}

}  // namespace tessera::scene
