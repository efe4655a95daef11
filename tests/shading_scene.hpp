// What the shading tests share: scenes built in code (a sphere, quads, lights,
// orthographic cameras, in double-precision vectors), the sphere's
// interpolated normal in double, a SceneRenderer frame read back before and
// after the tone map, and the sample models loaded once. The scenes the
// goldens also render are defined beside their tests. Included by
// shading_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "support/image_compare.hpp"
#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::scene::shading_fixture {

inline const std::string kAssets = TESSERA_TEST_ASSETS_DIR "/gltf/";
// As the scene goldens: one step of one channel, on no pixel more.
inline const test::Tolerance kGoldenTol{1, 0.0};
// The constant ambient radiance the renderer adds beside a file's own
// lights when there is no environment (SceneUniforms::ambient).
inline constexpr double kAmbient = 0.03;

// ---- Scenes built in code ------------------------------------------------------

struct V3 {
  double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline V3 unit(V3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }
inline V3 v3(Vec3f v) { return {v.x, v.y, v.z}; }
inline Vec3f f3(V3 v) { return {float(v.x), float(v.y), float(v.z)}; }

inline Model empty_model(const std::string& name) {
  Model m;
  m.path = name;
  m.format = "test";
  m.scenes.push_back({.name = "scene", .nodes = {}});
  return m;
}

inline uint32_t add_root(Model& m, Node node) {
  m.nodes.push_back(std::move(node));
  const uint32_t index = uint32_t(m.nodes.size() - 1);
  m.scenes[0].nodes.push_back(index);
  return index;
}

inline void add_mesh(Model& m, Primitive prim) {
  prim.vertex_count = uint32_t(prim.positions.size());
  Vec3f lo = prim.positions[0], hi = prim.positions[0];
  for (const Vec3f& p : prim.positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  prim.bounds_min = lo, prim.bounds_max = hi;
  m.meshes.push_back({.name = "mesh " + std::to_string(m.meshes.size()), .primitives = {std::move(prim)}});
  Node node{.name = m.meshes.back().name};
  node.mesh = int32_t(m.meshes.size() - 1);
  add_root(m, node);
}

// The rotation taking +Z to the unit vector d (not -Z): the half-way
// quaternion (z x d, 1 + z.d), normalized.
inline Quat rotation_to(V3 d) {
  const V3 axis = cross({0, 0, 1}, d);
  const double w = 1.0 + d.z;
  const double len = std::sqrt(dot(axis, axis) + w * w);
  return {float(axis.x / len), float(axis.y / len), float(axis.z / len), float(w / len)};
}

// A KHR_lights_punctual light; a directional one shines from `towards`
// (the direction to the light; the light points down its local -Z).
inline void add_directional(Model& m, V3 towards, Vec3f color, float intensity) {
  m.lights.push_back({.name = "sun", .type = Light::Type::kDirectional, .color = color, .intensity = intensity});
  Node node{.name = "sun"};
  node.light = int32_t(m.lights.size() - 1);
  node.trs.rotation = rotation_to(unit(towards));
  add_root(m, node);
}

inline void add_point(Model& m, V3 at, float intensity) {
  m.lights.push_back({.name = "bulb", .type = Light::Type::kPoint, .intensity = intensity});
  Node node{.name = "bulb"};
  node.light = int32_t(m.lights.size() - 1);
  node.trs.translation = f3(at);
  add_root(m, node);
}

// An orthographic camera of half-height ymag, the model's next camera: the
// frame's x spans ymag * width / height either side.
inline void add_ortho_camera(Model& m, V3 eye, Quat rotation, float ymag) {
  m.cameras.push_back({.name = "ortho", .type = Camera::Type::kOrthographic, .znear = 0.1f, .zfar = 40.0f,
                       .xmag = ymag, .ymag = ymag});
  Node node{.name = "camera"};
  node.camera = int32_t(m.cameras.size() - 1);
  node.trs.translation = f3(eye);
  node.trs.rotation = rotation;
  add_root(m, node);
}

// Seen from +Z by the camera above at (0, 0, 5): the world point a pixel
// centre of a width x height frame shows, in the plane z = 0.
struct FrontView {
  uint32_t width, height;
  double ymag;
  double x(uint32_t px) const { return ((px + 0.5) / width * 2.0 - 1.0) * ymag * width / height; }
  double y(uint32_t py) const { return (1.0 - (py + 0.5) / height * 2.0) * ymag; }
};
inline const V3 kFrontEye{0, 0, 5};

// A UV sphere of radius r about the origin, smooth normals, +Y its pole:
// vertex (i, j) at theta = pi j / stacks from +Y and phi = 2 pi i / slices
// about it from +Z, (sin theta sin phi, cos theta, sin theta cos phi).
struct SphereMesh {
  uint32_t slices, stacks;
  double r;
  Primitive prim;
  uint32_t at(uint32_t i, uint32_t j) const { return j * (slices + 1) + i; }
};

inline SphereMesh sphere(double r, uint32_t slices, uint32_t stacks, int32_t material) {
  SphereMesh s{slices, stacks, r, {}};
  Primitive& p = s.prim;
  p.material = material;
  p.texcoords.resize(1);
  for (uint32_t j = 0; j <= stacks; ++j) {
    const double theta = kPi * j / stacks;
    for (uint32_t i = 0; i <= slices; ++i) {
      const double phi = 2.0 * kPi * i / slices;
      const V3 n{tessera::sin(theta) * tessera::sin(phi), tessera::cos(theta), tessera::sin(theta) * tessera::cos(phi)};
      p.positions.push_back(f3(n * r));
      p.normals.push_back(f3(n));
      p.texcoords[0].push_back({float(i) / float(slices), float(j) / float(stacks)});
    }
  }
  for (uint32_t j = 0; j < stacks; ++j)
    for (uint32_t i = 0; i < slices; ++i) {
      const uint32_t a = s.at(i, j), b = s.at(i, j + 1);
      if (j != 0) p.indices.insert(p.indices.end(), {a, b, a + 1});
      if (j + 1 != stacks) p.indices.insert(p.indices.end(), {a + 1, b, b + 1});
    }
  return s;
}

// What the rasterizer interpolates at screen point (x, y) of a sphere seen
// from +Z orthographically: the front-most triangle covering (x, y), its
// vertex normals mixed by the barycentric weights and normalized. False
// off the mesh. Only the triangles near the analytic hit are tried.
inline bool sphere_normal_at(const SphereMesh& s, double x, double y, V3* normal) {
  const double rr = x * x + y * y;
  if (rr >= s.r * s.r) return false;
  const double theta = std::acos(std::clamp(y / s.r, -1.0, 1.0));
  double phi = std::atan2(x, std::sqrt(s.r * s.r - rr));
  if (phi < 0) phi += 2.0 * kPi;
  const int j0 = int(theta / (kPi / s.stacks)), i0 = int(phi / (2.0 * kPi / s.slices));
  double best_z = -1e30;
  bool found = false;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int j = j0 + dj;
      if (j < 0 || j >= int(s.stacks)) continue;
      const uint32_t i = uint32_t((i0 + di + int(s.slices)) % int(s.slices));
      const uint32_t a = s.at(i, uint32_t(j)), b = s.at(i, uint32_t(j) + 1);
      const uint32_t tris[2][3] = {{a, b, a + 1}, {a + 1, b, b + 1}};
      for (const auto& t : tris) {
        const V3 p0 = v3(s.prim.positions[t[0]]), p1 = v3(s.prim.positions[t[1]]), p2 = v3(s.prim.positions[t[2]]);
        const double area = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
        if (std::abs(area) < 1e-14) continue;
        const double l1 = ((x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (y - p0.y)) / area;
        const double l2 = ((p1.x - p0.x) * (y - p0.y) - (x - p0.x) * (p1.y - p0.y)) / area;
        const double l0 = 1.0 - l1 - l2;
        if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
        const double z = l0 * p0.z + l1 * p1.z + l2 * p2.z;
        if (z <= best_z) continue;
        best_z = z;
        *normal = unit(v3(s.prim.normals[t[0]]) * l0 + v3(s.prim.normals[t[1]]) * l1 + v3(s.prim.normals[t[2]]) * l2);
        found = true;
      }
    }
  return found;
}

// A quad of 2 triangles in the plane z = 0 facing +Z, x in [-hx, hx], y in
// [-hy, hy], uv (0, 0) at the top left, the same on both UV sets.
inline Primitive front_quad(float hx, float hy, int32_t material) {
  Primitive p;
  p.material = material;
  p.positions = {{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}};
  p.normals.assign(4, Vec3f{0, 0, 1});
  const std::vector<Vec2f> uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  p.texcoords = {uv, uv};
  p.indices = {0, 1, 2, 0, 2, 3};
  return p;
}

// ---- Rendering -----------------------------------------------------------------

struct Frame {
  uint32_t width = 0, height = 0;
  std::vector<float> linear;  // RGBA, before the tone map
  Image image;                // tone mapped, sRGB
  V3 at(uint32_t x, uint32_t y) const {
    const float* p = &linear[(size_t(y) * width + x) * 4];
    return {p[0], p[1], p[2]};
  }
};

// Frames of one renderer, in order.
inline Result<std::vector<Frame>> render_frames(const Model& m, const RenderOptions& options,
                                                const std::vector<FrameOptions>& frames, uint32_t threads = 2) {
  auto device = Device::create({.threads = threads});
  if (!device) return device.error();
  RenderOptions kept = options;
  kept.keep_linear = true;  // for linear()
  auto r = SceneRenderer::create(*device, m, kept);
  if (!r) return r.error();
  std::vector<Frame> out;
  for (const FrameOptions& f : frames) {
    if (Status s = r->render(f); !s) return s.error();
    auto linear = r->linear();
    if (!linear) return linear.error();
    auto image = r->image();
    if (!image) return image.error();
    out.push_back({options.width, options.height, std::move(*linear), std::move(*image)});
  }
  return out;
}

inline Result<Frame> render(const Model& m, const RenderOptions& options, const FrameOptions& frame,
                            uint32_t threads = 2) {
  auto frames = render_frames(m, options, {frame}, threads);
  if (!frames) return frames.error();
  return std::move(frames->front());
}

// The file's camera 0, the animation off.
inline const FrameOptions kCamera0{.animation = -1, .camera = 0};

// Options without the sky or an environment: only the model's lights and
// the constant ambient.
inline RenderOptions lit_only(uint32_t width, uint32_t height, Shading shading) {
  return {.width = width, .height = height, .shading = shading, .background = {0, 0, 0, 1}, .sky = false};
}

// A white Lambert material for the Phong shaders: no metal, and a given
// shininess with a zero specular colour makes ks = 0 (scene_render.cpp
// takes the file's Blinn-Phong terms when shininess > 0).
inline Material lambert(Vec4f base) {
  Material mat{.name = "lambert", .base_color_factor = base, .metallic_factor = 0.0f};
  mat.shininess = 1.0f;
  mat.specular_factor = {0, 0, 0};
  return mat;
}

// The sample models are loaded once for the tests that share them.
inline const Model* loaded(const std::string& file) {
  static std::map<std::string, Result<Model>> cache;  // a map: the models stay where they are
  auto it = cache.find(file);
  if (it == cache.end()) {
    it = cache.try_emplace(file, load_scene(kAssets + file)).first;
    if (!it->second.ok()) ADD_FAILURE() << it->second.error().message;
  }
  return it->second.ok() ? &*it->second : nullptr;
}
inline const char kNormalTangentTest[] = "NormalTangentTest/glTF/NormalTangentTest.gltf";
inline const char kDamagedHelmet[] = "DamagedHelmet/glTF-Binary/DamagedHelmet.glb";

inline double luminance(V3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// The scenes that both their tests and the goldens render: the light-mapped
// wall and its options (shading_maps_test.cpp), the shadow scene
// (shading_lights_test.cpp).
Model light_mapped_wall();
RenderOptions wall_options();
Model shadow_scene();

}  // namespace tessera::scene::shading_fixture
