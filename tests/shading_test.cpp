// The shading ladder through SceneRenderer, on scenes built in
// code and on two sample models: Lambert's cosine law on a sphere against a
// double-precision reference, the highlight that Gouraud shading misses and
// flat shading's one colour per triangle, a white furnace under a constant
// environment, normal maps the right way round, a light map, shadows without
// acne or peter-panning, and golden images (tests/golden/shading) that are
// the same bytes on one and on three threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scene/scene_shader.hpp"
#include "support/image_compare.hpp"
#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::scene {
namespace {

const std::string kAssets = TESSERA_TEST_ASSETS_DIR "/gltf/";
// As the scene goldens: one step of one channel, on no pixel more.
const test::Tolerance kGoldenTol{1, 0.0};
// The constant ambient radiance the renderer adds beside a file's own
// lights when there is no environment (SceneUniforms::ambient).
constexpr double kAmbient = 0.03;

// ---- Scenes built in code ------------------------------------------------------

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 unit(V3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }
V3 v3(Vec3f v) { return {v.x, v.y, v.z}; }
Vec3f f3(V3 v) { return {float(v.x), float(v.y), float(v.z)}; }

Model empty_model(const std::string& name) {
  Model m;
  m.path = name;
  m.format = "test";
  m.scenes.push_back({.name = "scene", .nodes = {}});
  return m;
}

uint32_t add_root(Model& m, Node node) {
  m.nodes.push_back(std::move(node));
  const uint32_t index = uint32_t(m.nodes.size() - 1);
  m.scenes[0].nodes.push_back(index);
  return index;
}

void add_mesh(Model& m, Primitive prim) {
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
Quat rotation_to(V3 d) {
  const V3 axis = cross({0, 0, 1}, d);
  const double w = 1.0 + d.z;
  const double len = std::sqrt(dot(axis, axis) + w * w);
  return {float(axis.x / len), float(axis.y / len), float(axis.z / len), float(w / len)};
}

// A KHR_lights_punctual light; a directional one shines from `towards`
// (the direction to the light; the light points down its local -Z).
void add_directional(Model& m, V3 towards, Vec3f color, float intensity) {
  m.lights.push_back({.name = "sun", .type = Light::Type::kDirectional, .color = color, .intensity = intensity});
  Node node{.name = "sun"};
  node.light = int32_t(m.lights.size() - 1);
  node.trs.rotation = rotation_to(unit(towards));
  add_root(m, node);
}

void add_point(Model& m, V3 at, float intensity) {
  m.lights.push_back({.name = "bulb", .type = Light::Type::kPoint, .intensity = intensity});
  Node node{.name = "bulb"};
  node.light = int32_t(m.lights.size() - 1);
  node.trs.translation = f3(at);
  add_root(m, node);
}

// An orthographic camera of half-height ymag, the model's next camera: the
// frame's x spans ymag * width / height either side.
void add_ortho_camera(Model& m, V3 eye, Quat rotation, float ymag) {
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
const V3 kFrontEye{0, 0, 5};

// A UV sphere of radius r about the origin, smooth normals, +Y its pole:
// vertex (i, j) at theta = pi j / stacks from +Y and phi = 2 pi i / slices
// about it from +Z, (sin theta sin phi, cos theta, sin theta cos phi).
struct SphereMesh {
  uint32_t slices, stacks;
  double r;
  Primitive prim;
  uint32_t at(uint32_t i, uint32_t j) const { return j * (slices + 1) + i; }
};

SphereMesh sphere(double r, uint32_t slices, uint32_t stacks, int32_t material) {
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
bool sphere_normal_at(const SphereMesh& s, double x, double y, V3* normal) {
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
Primitive front_quad(float hx, float hy, int32_t material) {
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
Result<std::vector<Frame>> render_frames(const Model& m, const RenderOptions& options,
                                         const std::vector<FrameOptions>& frames, uint32_t threads = 2) {
  auto device = Device::create({.threads = threads});
  if (!device) return device.error();
  auto r = SceneRenderer::create(*device, m, options);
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

Result<Frame> render(const Model& m, const RenderOptions& options, const FrameOptions& frame, uint32_t threads = 2) {
  auto frames = render_frames(m, options, {frame}, threads);
  if (!frames) return frames.error();
  return std::move(frames->front());
}

// The file's camera 0, the animation off.
const FrameOptions kCamera0{.animation = -1, .camera = 0};

// Options without the sky or an environment: only the model's lights and
// the constant ambient.
RenderOptions lit_only(uint32_t width, uint32_t height, Shading shading) {
  return {.width = width, .height = height, .shading = shading, .background = {0, 0, 0, 1}, .sky = false};
}

// A white Lambert material for the Phong shaders: no metal, and a given
// shininess with a zero specular colour makes ks = 0 (scene_render.cpp
// takes the file's Blinn-Phong terms when shininess > 0).
Material lambert(Vec4f base) {
  Material mat{.name = "lambert", .base_color_factor = base, .metallic_factor = 0.0f};
  mat.shininess = 1.0f;
  mat.specular_factor = {0, 0, 0};
  return mat;
}

// ---- 1. Lambert's cosine law ------------------------------------------------------

// A white sphere under one directional light of colour c and intensity pi:
// the outgoing radiance is albedo / pi * E * max(n.l, 0) + ambient * albedo =
// c max(n.l, 0) + 0.03 per channel, with n the normal the rasterizer
// interpolates over the tessellated sphere (sphere_normal_at, in double).
// The tolerance is the half-precision target's (2^-11 relative) and float
// rounding of the interpolation, with room: 1.5e-3 + 1e-3 relative. Every
// pixel whose normal faces the camera by more than 0.25 is checked: the lit
// side, the terminator (n.l near 0) and the dark side (ambient only).
TEST(ShadingLambert, SphereFollowsTheCosineLaw) {
  constexpr uint32_t kSize = 128;
  const FrontView view{kSize, kSize, 1.1};
  Model m = empty_model("lambert sphere");
  const SphereMesh s = sphere(1.0, 128, 64, 0);
  add_mesh(m, s.prim);
  m.materials.push_back(lambert({1, 1, 1, 1}));
  const V3 l = unit({0.7, 0.4, 0.5});
  const V3 color{1.0, 0.8, 0.6};
  add_directional(m, l, f3(color), float(kPi));
  add_ortho_camera(m, kFrontEye, Quat{}, float(view.ymag));
  RenderOptions options = lit_only(kSize, kSize, Shading::kPhong);
  options.shadows = false;
  auto frame = render(m, options, kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  size_t checked = 0, terminator = 0, dark = 0;
  for (uint32_t py = 0; py < kSize; ++py)
    for (uint32_t px = 0; px < kSize; ++px) {
      V3 n;
      if (!sphere_normal_at(s, view.x(px), view.y(py), &n) || n.z < 0.25) continue;
      const double nl = dot(n, l);
      const V3 want = color * std::max(nl, 0.0) + V3{kAmbient, kAmbient, kAmbient};
      const V3 got = frame->at(px, py);
      for (int c = 0; c < 3; ++c) {
        const double w = c == 0 ? want.x : c == 1 ? want.y : want.z;
        const double g = c == 0 ? got.x : c == 1 ? got.y : got.z;
        ASSERT_NEAR(g, w, 1.5e-3 + 1e-3 * w) << "pixel (" << px << ", " << py << ") channel " << c << ", n.l " << nl;
      }
      ++checked;
      if (std::abs(nl) < 0.05) ++terminator;
      if (nl < -0.1) ++dark;
    }
  // The sphere fills most of the frame, and both sides and the terminator
  // between them are among the checked pixels.
  EXPECT_GT(checked, size_t(8000));
  EXPECT_GT(terminator, size_t(200));
  EXPECT_GT(dark, size_t(1500));

  // With shadow maps on, the sphere must not shadow its own lit side: away
  // from the terminator (n.l > 0.3) every pixel is the same as without.
  options.shadows = true;
  auto shadowed = render(m, options, kCamera0);
  ASSERT_TRUE(shadowed.ok()) << shadowed.error().message;
  size_t differ = 0, lit = 0;
  for (uint32_t py = 0; py < kSize; ++py)
    for (uint32_t px = 0; px < kSize; ++px) {
      V3 n;
      if (!sphere_normal_at(s, view.x(px), view.y(py), &n) || n.z < 0.25 || dot(n, l) < 0.3) continue;
      ++lit;
      const V3 a = frame->at(px, py), b = shadowed->at(px, py);
      if (a.x != b.x || a.y != b.y || a.z != b.z) ++differ;
    }
  EXPECT_GT(lit, size_t(3000));
  EXPECT_EQ(differ, size_t(0)) << "of " << lit << " lit pixels, self-shadowed";
}

// ---- 2. Per pixel, per vertex, per face ----------------------------------------------

// Blinn-Phong (brdf.hpp's normalized form) in double at a point p of a
// surface with normal n, grey albedo and ks, under a point light of
// intensity I at `light` (I / d^2), seen through an orthographic camera
// at `eye` (every view ray parallel: v is eye's direction), plus the ambient.
double blinn_phong_point(V3 p, V3 n, V3 light, V3 eye, double albedo, double ks, double s, double intensity) {
  const V3 d = light - p;
  const double dist2 = dot(d, d);
  const V3 l = d * (1.0 / std::sqrt(dist2));
  const V3 v = unit(eye);
  const V3 h = unit(v + l);
  const double nl = std::max(dot(n, l), 0.0), nh = std::max(dot(n, h), 0.0);
  const double diffuse = albedo / kPi * nl;
  const double specular = nl > 0 ? ks * (s + 8.0) / (8.0 * kPi) * std::pow(nh, s) * nl : 0.0;
  return (diffuse + specular) * intensity / dist2 + kAmbient * albedo;
}

// The classic failure of per-vertex light: a shiny 2 x 2 quad of two
// triangles with a point light 0.25 above its centre. Per pixel (kPhong)
// the centre holds the highlight, 1 / 0.25^2 times the light a corner
// gets; Gouraud lights only the four corners, all alike, so its centre is
// the corners' light interpolated: no brighter than they are.
TEST(ShadingLadder, PhongShowsTheHighlightGouraudMisses) {
  constexpr uint32_t kSize = 129;  // odd: the centre pixel's centre is the quad's centre
  const FrontView view{kSize, kSize, 1.0};
  Model m = empty_model("shiny quad");
  add_mesh(m, front_quad(1, 1, 0));
  Material shiny{.name = "shiny", .base_color_factor = {0.5f, 0.5f, 0.5f, 1}, .metallic_factor = 0.0f};
  shiny.shininess = 64.0f;
  shiny.specular_factor = {0.5f, 0.5f, 0.5f};
  m.materials.push_back(shiny);
  const V3 bulb{0, 0, 0.25};
  add_point(m, bulb, 1.0f);
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  auto phong = render(m, lit_only(kSize, kSize, Shading::kPhong), kCamera0);
  auto gouraud = render(m, lit_only(kSize, kSize, Shading::kGouraud), kCamera0);
  ASSERT_TRUE(phong.ok()) << phong.error().message;
  ASSERT_TRUE(gouraud.ok()) << gouraud.error().message;
  auto reference = [&](double x, double y) {
    return blinn_phong_point({x, y, 0}, {0, 0, 1}, bulb, kFrontEye, 0.5, 0.5, 64.0, 1.0);
  };
  // Per pixel, Blinn-Phong at every 8th pixel's centre (half precision and
  // float rounding: 2e-3 relative).
  for (uint32_t py = 0; py < kSize; py += 8)
    for (uint32_t px = 0; px < kSize; px += 8) {
      const double want = reference(view.x(px), view.y(py));
      EXPECT_NEAR(phong->at(px, py).x, want, 2e-3 * want) << "pixel (" << px << ", " << py << ")";
    }
  const double centre = phong->at(64, 64).x;
  EXPECT_NEAR(centre, reference(0, 0), 2e-3 * reference(0, 0));
  // The corners' regions (4 x 4 pixels at each) and the centre.
  double corner_max = 0;
  for (uint32_t y : {0u, 1u, 2u, 3u, kSize - 4, kSize - 3, kSize - 2, kSize - 1})
    for (uint32_t x : {0u, 1u, 2u, 3u, kSize - 4, kSize - 3, kSize - 2, kSize - 1}) {
      corner_max = std::max(corner_max, gouraud->at(x, y).x);
      EXPECT_LT(phong->at(x, y).x * 20.0, centre) << "phong, pixel (" << x << ", " << y << ")";
    }
  const double vertex = reference(1, 1);  // every corner's light, by symmetry
  const double g_centre = gouraud->at(64, 64).x;
  EXPECT_NEAR(g_centre, vertex, 2e-3 * vertex);
  EXPECT_LE(g_centre, corner_max * 1.002);
  EXPECT_GT(centre, 100.0 * g_centre);
}

// Flat shading: one tilted triangle whose vertex normals all differ, under
// a directional light with a specular term: Blinn-Phong with the face's
// normal at the provoking (first) vertex. Every pixel at least 2 pixels
// inside its edges has exactly the same colour in the image. In the HDR
// frame they may differ by one step of a half float (2^-11 relative): the
// shader derives the face normal per 2 x 2 quad from the position's
// derivatives, whose float rounding varies from quad to quad (about 1% of
// the pixels, in one channel). Per pixel the same triangle is far from
// uniform (the check can fail).
TEST(ShadingLadder, FlatGivesATriangleOneColour) {
  constexpr uint32_t kSize = 128;
  Model m = empty_model("flat triangle");
  Primitive tri;
  tri.material = 0;
  const V3 a{-0.9, -0.8, -0.3}, b{0.9, -0.6, 0.2}, c{0.1, 0.9, 0.4};
  tri.positions = {f3(a), f3(b), f3(c)};
  tri.normals = {f3(unit({-0.5, -0.3, 1})), f3(unit({0.6, -0.2, 1})), f3(unit({0.1, 0.7, 0.6}))};
  add_mesh(m, tri);
  Material mat{.name = "flat", .base_color_factor = {0.8f, 0.6f, 0.4f, 1}, .metallic_factor = 0.0f};
  mat.shininess = 16.0f;
  mat.specular_factor = {0.3f, 0.3f, 0.3f};
  m.materials.push_back(mat);
  const V3 l = unit({-0.3, 0.5, 0.8});
  add_directional(m, l, {1, 1, 1}, 2.0f);
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  auto flat = render(m, lit_only(kSize, kSize, Shading::kFlat), kCamera0);
  auto phong = render(m, lit_only(kSize, kSize, Shading::kPhong), kCamera0);
  ASSERT_TRUE(flat.ok()) << flat.error().message;
  ASSERT_TRUE(phong.ok()) << phong.error().message;
  // The triangle on screen, in pixels, and a pixel centre's distance
  // inside its three edges (clockwise on screen, y down).
  auto screen = [&](V3 p) { return V3{(p.x + 1.0) * 0.5 * kSize, (1.0 - p.y) * 0.5 * kSize, 0}; };
  const V3 corner[3] = {screen(a), screen(b), screen(c)};
  auto inside_by = [&](double x, double y) {
    double d = 1e30;
    for (int e = 0; e < 3; ++e) {
      const V3 p = corner[e], q = corner[(e + 1) % 3];
      const double len = std::sqrt((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y));
      d = std::min(d, -((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x)) / len);
    }
    return d;
  };
  // The reference colour, in double.
  const V3 nf = unit(cross(b - a, c - a));
  const V3 h = unit(unit(kFrontEye) + l);  // orthographic: one view direction
  const double nl = dot(nf, l), spec = 0.3 * 24.0 / (8.0 * kPi) * std::pow(dot(nf, h), 16.0) * nl;
  const double albedo[3] = {0.8, 0.6, 0.4};
  double want[3];
  for (int k = 0; k < 3; ++k) want[k] = albedo[k] * (2.0 * nl / kPi + kAmbient) + 2.0 * spec;
  size_t interior = 0;
  const uint8_t* first = nullptr;
  const float* first_linear = nullptr;
  std::set<std::array<uint8_t, 3>> phong_colours;
  for (uint32_t py = 0; py < kSize; ++py)
    for (uint32_t px = 0; px < kSize; ++px) {
      if (inside_by(px + 0.5, py + 0.5) < 2.0) continue;
      ++interior;
      const uint8_t* p = flat->image.row(py) + 4 * px;
      const float* f = &flat->linear[(size_t(py) * kSize + px) * 4];
      if (first == nullptr) {
        first = p, first_linear = f;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], want[k], 2e-3 * want[k]) << "channel " << k;
      }
      ASSERT_TRUE(p[0] == first[0] && p[1] == first[1] && p[2] == first[2])
          << "pixel (" << px << ", " << py << ") is (" << int(p[0]) << ", " << int(p[1]) << ", " << int(p[2])
          << "), the first (" << int(first[0]) << ", " << int(first[1]) << ", " << int(first[2]) << ")";
      for (int k = 0; k < 3; ++k)  // one step of a half float: 10 fraction bits
        ASSERT_LE(std::abs(f[k] - first_linear[k]), std::ldexp(1.0, std::ilogb(first_linear[k]) - 10))
            << "pixel (" << px << ", " << py << ") channel " << k;
      const uint8_t* q = phong->image.row(py) + 4 * px;
      phong_colours.insert({q[0], q[1], q[2]});
    }
  EXPECT_GT(interior, size_t(3000));
  EXPECT_GT(phong_colours.size(), size_t(100)) << "per pixel, the triangle should vary";
}

// ---- 3. The white furnace ---------------------------------------------------------

// The split-sum table's (scale + bias) at (n.v, roughness), bilinear with
// clamp to edge as the shader's sampler reads it: a white metal's (f0 = 1)
// specular albedo.
double lut_albedo(const Environment& env, double n_dot_v, double roughness) {
  const int n = int(env.lut_size);
  const double s = n_dot_v * n - 0.5, t = roughness * n - 0.5;
  const int i0 = int(std::floor(s)), j0 = int(std::floor(t));
  const double fs = s - i0, ft = t - j0;
  auto texel = [&](int i, int j) {
    i = std::clamp(i, 0, n - 1), j = std::clamp(j, 0, n - 1);
    const float* p = &env.brdf_lut[(size_t(j) * size_t(n) + size_t(i)) * 4];
    return double(p[0]) + double(p[1]);
  };
  return (texel(i0, j0) * (1 - fs) + texel(i0 + 1, j0) * fs) * (1 - ft) +
         (texel(i0, j0 + 1) * (1 - fs) + texel(i0 + 1, j0 + 1) * fs) * ft;
}

// A white sphere (base colour 1) in an environment of radiance 1 from every
// direction, no punctual lights (a Model without lights and an environment
// given: the renderer adds none), under kPbr, at the pixels whose normal
// faces the camera by more than 0.3. A white surface can reflect at most
// what arrives: 1 (the tolerance, 0.02, covers half floats, the harmonics
// and the table's interpolation).
// - The dielectric (metallic 0) is the diffuse lobe plus a 4% specular one:
//   with the diffuse weighted by what the specular leaves (1 - its albedo,
//   as glTF's fresnel_mix does for a punctual light), 1 at every angle and
//   roughness; within 0.95..1.02.
// - The metal (metallic 1, f0 = 1) is the specular lobe alone. The map of a
//   constant environment is 1 at every level, so the pixel is the split-sum
//   table's scale + bias at its n.v and roughness (lut_albedo, within 5e-3):
//   1 for a mirror, and less as the roughness grows, because single-scattering
//   GGX drops the light that bounces between microfacets more than once (at
//   roughness 1 about half of it, most at grazing angles). The bands are the
//   measured ranges with about 0.04 of room.
TEST(ShadingFurnace, WhiteSphereInAConstantEnvironment) {
  auto env = prefilter([](Vec3f) { return Vec3f{1, 1, 1}; }, {.size = 32, .levels = 6, .samples = 64});
  ASSERT_TRUE(env.ok()) << env.error().message;
  constexpr uint32_t kSize = 96;
  const FrontView view{kSize, kSize, 1.1};
  Model m = empty_model("furnace");
  const SphereMesh s = sphere(1.0, 64, 32, 0);
  add_mesh(m, s.prim);
  m.materials.push_back({});
  add_ortho_camera(m, kFrontEye, Quat{}, float(view.ymag));
  struct Case {
    float metallic, roughness;
    double lo, hi;  // the band every channel of every pixel stays in
  };
  for (const Case c : {Case{0, 1, 0.95, 1.02}, Case{0, 0.5f, 0.95, 1.02}, Case{0, 0.1f, 0.95, 1.02},
                       Case{1, 0, 0.99, 1.005}, Case{1, 0.25f, 0.86, 1.005}, Case{1, 0.5f, 0.80, 0.96},
                       Case{1, 0.75f, 0.58, 0.79}, Case{1, 1, 0.27, 0.6}}) {
    m.materials[0] = {.name = "white", .base_color_factor = {1, 1, 1, 1}, .metallic_factor = c.metallic,
                      .roughness_factor = c.roughness};
    RenderOptions options{.width = kSize, .height = kSize, .shading = Shading::kPbr, .background = {0, 0, 0, 1},
                          .environment = &*env, .sky = false};
    auto frame = render(m, options, kCamera0);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    double lo = 1e30, hi = 0;
    size_t checked = 0;
    for (uint32_t py = 0; py < kSize; ++py)
      for (uint32_t px = 0; px < kSize; ++px) {
        const double x = view.x(px), y = view.y(py);
        V3 n;
        if (!sphere_normal_at(s, x, y, &n) || n.z < 0.3) continue;
        ++checked;
        const V3 p = frame->at(px, py);
        const double at = std::max(dot(n, unit(kFrontEye)), 1e-4);  // orthographic: one view direction
        for (double ch : {p.x, p.y, p.z}) {
          lo = std::min(lo, ch), hi = std::max(hi, ch);
          if (c.metallic == 1) {
            ASSERT_NEAR(ch, lut_albedo(*env, at, c.roughness), 5e-3)
                << "metal, roughness " << c.roughness << ", pixel (" << px << ", " << py << "), n.v " << at;
          }
        }
      }
    EXPECT_GT(checked, size_t(4000));
    EXPECT_GE(lo, c.lo) << "metallic " << c.metallic << ", roughness " << c.roughness;
    EXPECT_LE(hi, c.hi) << "metallic " << c.metallic << ", roughness " << c.roughness;
    EXPECT_LE(hi, 1.02) << "metallic " << c.metallic << ", roughness " << c.roughness << " reflects more than arrives";
  }
}

// ---- 4. Normal maps, light maps, shadows ---------------------------------------------

// The sample models are loaded once for the tests that share them.
const Model* loaded(const std::string& file) {
  static std::map<std::string, Result<Model>> cache;  // a map: the models stay where they are
  auto it = cache.find(file);
  if (it == cache.end()) {
    it = cache.try_emplace(file, load_scene(kAssets + file)).first;
    if (!it->second.ok()) ADD_FAILURE() << it->second.error().message;
  }
  return it->second.ok() ? &*it->second : nullptr;
}
const char kNormalTangentTest[] = "NormalTangentTest/glTF/NormalTangentTest.gltf";
const char kDamagedHelmet[] = "DamagedHelmet/glTF-Binary/DamagedHelmet.glb";

double luminance(V3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// NormalTangentTest pairs real bumps (left of each pair) with flat quads
// normal-mapped to look the same (right), and generates its tangents. Lit
// in turn from the left, right, top and bottom (directional lights 37
// degrees off the view axis), a pixel brighter under the left light than
// the right faces left, and likewise up or down. Each bump is a blob of
// such pixels; on every one, real or mapped, the left-facing pixels must
// lie left of the right-facing ones and the up-facing above the
// down-facing: a flipped red or green channel (or a wrong tangent or
// bitangent) puts a mapped bump's light on the wrong side. Without its
// normal map the model shows only the real bumps: half the blobs.
struct BumpCount {
  size_t blobs = 0, right_way = 0;
};

// A directional light that an animation turns: at time k (0, 1, ...) it
// shines from towards[k] (STEP keys), so that one renderer shows each.
void add_turning_light(Model& m, const std::vector<V3>& towards, float intensity) {
  add_directional(m, towards[0], {1, 1, 1}, intensity);
  AnimationSampler keys{.components = 4, .interpolation = Interpolation::kStep};
  for (size_t k = 0; k < towards.size(); ++k) {
    const Quat q = rotation_to(unit(towards[k]));
    keys.input.push_back(float(k));
    keys.output.insert(keys.output.end(), {q.x, q.y, q.z, q.w});
  }
  m.animations.push_back({.name = "turning light", .samplers = {keys},
                          .channels = {{.sampler = 0, .node = uint32_t(m.nodes.size() - 1), .path = AnimPath::kRotation}},
                          .start = 0.0f, .end = float(towards.size() - 1)});
}

BumpCount count_bumps(const Model& base, bool with_normal_map) {
  Model m = base;
  if (!with_normal_map)
    for (Material& mat : m.materials) mat.normal = {};
  constexpr uint32_t kSize = 192;
  add_turning_light(m, {{-0.6, 0, 0.8}, {0.6, 0, 0.8}, {0, 0.6, 0.8}, {0, -0.6, 0.8}}, 3.0f);
  // Orthographic from far in front (the model spans x -1.11..1.11, y
  // -1.2..0.95): the shaders take the camera's position as the eye, so
  // from 20 units the view direction is nearly the same over the model
  // and the flat parts of glossy cells look alike under opposite lights.
  add_ortho_camera(m, {0, -0.125, 20}, Quat{}, 1.15f);
  RenderOptions options = lit_only(kSize, kSize, Shading::kPbr);
  options.shadows = false;
  const int32_t turn = int32_t(m.animations.size() - 1);
  const int32_t camera = int32_t(m.cameras.size() - 1);
  std::vector<FrameOptions> frames_at;
  for (int k = 0; k < 4; ++k) frames_at.push_back({.animation = turn, .time = float(k), .camera = camera});
  auto frames = render_frames(m, options, frames_at);
  if (!frames.ok()) {
    ADD_FAILURE() << frames.error().message;
    return {};
  }
  std::vector<double> lum[4];
  for (int k = 0; k < 4; ++k) {
    const Frame& f = (*frames)[size_t(k)];
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x) lum[k].push_back(luminance(f.at(x, y)));
  }
  // A pixel of a bump: its brightness changes by more than 15% between
  // the two lights of a pair.
  auto differs = [&](size_t i, int pair) {
    const double a = lum[2 * pair][i], b = lum[2 * pair + 1][i];
    return std::abs(a - b) > 0.15 * (a + b) * 0.5 && a + b > 1e-3;
  };
  std::vector<bool> seen(size_t(kSize) * kSize, false);
  BumpCount count;
  for (size_t start = 0; start < seen.size(); ++start) {
    if (seen[start] || !(differs(start, 0) || differs(start, 1))) continue;
    std::vector<size_t> stack{start}, members;
    seen[start] = true;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const uint32_t x = uint32_t(i % kSize), y = uint32_t(i / kSize);
      const size_t next[4] = {x > 0 ? i - 1 : i, x + 1 < kSize ? i + 1 : i, y > 0 ? i - kSize : i,
                              y + 1 < kSize ? i + kSize : i};
      for (size_t j : next)
        if (!seen[j] && (differs(j, 0) || differs(j, 1))) {
          seen[j] = true;
          stack.push_back(j);
        }
    }
    double sum[4] = {}, n[4] = {};
    for (size_t i : members) {
      const double x = double(i % kSize), y = double(i / kSize);
      if (lum[0][i] > lum[1][i]) sum[0] += x, n[0] += 1;  // faces left
      if (lum[1][i] > lum[0][i]) sum[1] += x, n[1] += 1;  // faces right
      if (lum[2][i] > lum[3][i]) sum[2] += y, n[2] += 1;  // faces up
      if (lum[3][i] > lum[2][i]) sum[3] += y, n[3] += 1;  // faces down
    }
    // A bump has pixels facing each way; specks at the cells' edges and
    // the tilted label plate do not.
    if (members.size() < 100 || n[0] == 0 || n[1] == 0 || n[2] == 0 || n[3] == 0) continue;
    ++count.blobs;
    if (sum[0] / n[0] < sum[1] / n[1] && sum[2] / n[2] < sum[3] / n[3]) ++count.right_way;
  }
  return count;
}

TEST(ShadingNormalMaps, NormalTangentTestBumpsFaceTheRightWay) {
  const Model* model = loaded(kNormalTangentTest);
  ASSERT_NE(model, nullptr);
  const BumpCount mapped = count_bumps(*model, true);
  const BumpCount real = count_bumps(*model, false);
  // Two columns of five pairs show (the third, gold, is metal: black
  // without an environment but for highlights).
  EXPECT_EQ(real.blobs, size_t(10));
  EXPECT_EQ(real.right_way, real.blobs);
  EXPECT_EQ(mapped.blobs, 2 * real.blobs);
  EXPECT_EQ(mapped.right_way, mapped.blobs);
  // The check can fail: with the map's green channel inverted (a
  // DirectX-convention map), every mapped bump has its up and down swapped.
  Model flipped = *model;
  const TextureUse& normal = flipped.materials[0].normal;
  ASSERT_TRUE(normal.valid());
  Image& map = flipped.images[size_t(flipped.textures[size_t(normal.texture)].image)].image;
  for (size_t i = 1; i < map.pixels.size(); i += map.channels) map.pixels[i] = uint8_t(255 - map.pixels[i]);
  const BumpCount wrong = count_bumps(flipped, true);
  EXPECT_EQ(wrong.blobs, mapped.blobs);
  EXPECT_EQ(wrong.right_way, real.blobs);
}

// sRGB-encoded byte to linear, as the texture unit decodes it.
double srgb_to_linear(uint8_t b) {
  const double c = b / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A brick wall's base texture: 128 x 64 texels, bricks 32 x 16 in rows
// offset by half a brick, 2 texels of mortar, each brick its own red.
Image brick_texture() {
  Image im{.width = 128, .height = 64, .channels = 4, .pixels = std::vector<uint8_t>(128 * 64 * 4)};
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) {
      const uint32_t row = y / 16, sx = x + (row % 2) * 16;
      const bool mortar = y % 16 < 2 || sx % 32 < 2;
      const uint32_t hash = ((sx / 32) * 7919u + row * 104729u) * 2654435761u >> 24;
      uint8_t* p = im.row(y) + 4 * x;
      if (mortar) {
        p[0] = 168, p[1] = 162, p[2] = 150;
      } else {
        p[0] = uint8_t(140 + hash % 50), p[1] = uint8_t(58 + hash % 23), p[2] = uint8_t(44 + hash % 17);
      }
      p[3] = 255;
    }
  return im;
}

// A 16 x 8 light map: a dim base, a bright spot whose four central texels
// (10..11, 2..3) saturate to one warm white, and a dark corner (texels
// x <= 3, y >= 5) of one value.
Image light_map_texture() {
  Image im{.width = 16, .height = 8, .channels = 4, .pixels = std::vector<uint8_t>(16 * 8 * 4)};
  for (uint32_t y = 0; y < im.height; ++y)
    for (uint32_t x = 0; x < im.width; ++x) {
      const double dx = x + 0.5 - 11.0, dy = y + 0.5 - 3.0;
      const double spot = std::max(0.0, 1.0 - std::sqrt(dx * dx + dy * dy) / 5.0);
      double v = std::min(1.0, 0.25 + 0.9 * spot);
      if (x <= 3 && y >= 5) v = 0.04;
      uint8_t* p = im.row(y) + 4 * x;
      p[0] = uint8_t(std::lround(255 * v)), p[1] = uint8_t(std::lround(240 * v)), p[2] = uint8_t(std::lround(210 * v));
      p[3] = 255;
    }
  return im;
}

// The light-mapped wall: a 4:3 quad filling an orthographic view (pixel
// (px, py) of 192 x 144 samples uv ((px + 0.5) / 192, (py + 0.5) / 144) on
// both sets), the bricks on TEXCOORD_0, the light map on TEXCOORD_1 at
// scale 2 (an overbright map, as Quake's were). An environment of zero
// radiance keeps the renderer from adding lights of its own (with neither
// lights nor an environment it adds a key and a fill light), so the light
// map is all the light: colour = base * light map * 2.
constexpr uint32_t kWallW = 192, kWallH = 144;
Model light_mapped_wall() {
  Model m = empty_model("light-mapped wall");
  add_mesh(m, front_quad(4.0f / 3.0f, 1.0f, 0));
  m.images.push_back({.name = "bricks", .image = brick_texture()});
  m.images.push_back({.name = "light map", .image = light_map_texture()});
  m.textures.push_back({.image = 0});
  m.textures.push_back({.image = 1});
  Material mat{.name = "wall", .metallic_factor = 0.0f, .roughness_factor = 0.8f};
  mat.base_color = TextureUse{.texture = 0, .texcoord = 0};
  mat.light_map = TextureUse{.texture = 1, .texcoord = 1, .scale = 2.0f};
  m.materials.push_back(mat);
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  return m;
}

const Environment& dark_environment() {
  static const Result<Environment> env = prefilter([](Vec3f) { return Vec3f{0, 0, 0}; }, {.size = 8, .levels = 4});
  EXPECT_TRUE(env.ok());
  return env.value();
}

RenderOptions wall_options() {
  return {.width = kWallW, .height = kWallH, .shading = Shading::kPhong, .background = {0, 0, 0, 1},
          .environment = &dark_environment(), .sky = false};
}

// The texel a bilinear sample of `im` (repeat) at uv returns when its four
// taps are one colour; false otherwise.
bool uniform_sample(const Image& im, double u, double v, std::array<uint8_t, 3>* rgb) {
  const int x0 = int(std::floor(u * im.width - 0.5)), y0 = int(std::floor(v * im.height - 0.5));
  bool first = true;
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const uint32_t x = uint32_t((x0 + dx + int(im.width)) % int(im.width));
      const uint32_t y = uint32_t((y0 + dy + int(im.height)) % int(im.height));
      const uint8_t* p = im.row(y) + 4 * x;
      const std::array<uint8_t, 3> c{p[0], p[1], p[2]};
      if (first) *rgb = c, first = false;
      if (c != *rgb) return false;
    }
  return true;
}

TEST(ShadingLightMap, WallIsBaseTimesLightMapTimesScale) {
  const Model m = light_mapped_wall();
  auto frame = render(m, wall_options(), kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  const Image& bricks = m.images[0].image;
  const Image& lmap = m.images[1].image;
  // Near the spot's centre (light-map texel corner (11, 3)) and in the dark
  // corner (texel corner (2, 6)): the first pixel nearby whose samples of
  // both maps are a single texel each.
  struct Probe {
    const char* what;
    uint32_t px, py;
  };
  for (const Probe& probe : {Probe{"spot", 131, 53}, Probe{"dark corner", 23, 107}}) {
    bool found = false;
    for (uint32_t py = probe.py - 6; py <= probe.py + 6 && !found; ++py)
      for (uint32_t px = probe.px - 6; px <= probe.px + 6 && !found; ++px) {
        const double u = (px + 0.5) / kWallW, v = (py + 0.5) / kWallH;
        std::array<uint8_t, 3> base, light;
        if (!uniform_sample(bricks, u, v, &base) || !uniform_sample(lmap, u, v, &light)) continue;
        found = true;
        const V3 got = frame->at(px, py);
        for (int c = 0; c < 3; ++c) {
          const double want = srgb_to_linear(base[size_t(c)]) * srgb_to_linear(light[size_t(c)]) * 2.0;
          const double g = c == 0 ? got.x : c == 1 ? got.y : got.z;
          EXPECT_NEAR(g, want, 2e-3 * want + 1e-5) << probe.what << ", pixel (" << px << ", " << py << ") channel " << c;
        }
      }
    EXPECT_TRUE(found) << probe.what;
  }
}


// A box's faces, outward normals, counter-clockwise seen from outside.
Primitive box(V3 lo, V3 hi, int32_t material) {
  Primitive p;
  p.material = material;
  const V3 c = (lo + hi) * 0.5, e = (hi - lo) * 0.5;
  const V3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (double sign : {-1.0, 1.0}) {
      const V3 n = axes[a] * sign;
      const V3 u = axes[(a + 1) % 3] * sign, v = axes[(a + 2) % 3];  // u x v = n
      const double eu = dot(e, axes[(a + 1) % 3]), ev = dot(e, v), en = dot(e, axes[a]);
      const V3 centre = c + n * en;
      const uint32_t first = uint32_t(p.positions.size());
      for (auto [su, sv] : {std::pair{-1.0, -1.0}, std::pair{1.0, -1.0}, std::pair{1.0, 1.0}, std::pair{-1.0, 1.0}}) {
        p.positions.push_back(f3(centre + u * (su * eu) + v * (sv * ev)));
        p.normals.push_back(f3(n));
      }
      p.indices.insert(p.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
    }
  return p;
}

// The shadow scene: a 4 x 4 floor at y = 0, a 0.8 cube standing on it at
// the origin and a thin upright panel (double-sided, in the plane z =
// 0.9) standing on it too, under one directional light from above and the
// right-front. Camera 0 looks straight down (orthographic, image top = -Z).
const V3 kShadowLight = unit({0.6, 1.0, 0.3});
const V3 kCubeLo{-0.4, 0, -0.4}, kCubeHi{0.4, 0.8, 0.4};
constexpr double kPanelZ = 0.9, kPanelX0 = 0.9, kPanelX1 = 1.5, kPanelTop = 0.7;

Model shadow_scene() {
  Model m = empty_model("shadow scene");
  Primitive floor;
  floor.material = 0;
  floor.positions = {{-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}};
  floor.normals.assign(4, Vec3f{0, 1, 0});
  floor.indices = {0, 1, 2, 0, 2, 3};
  add_mesh(m, floor);
  add_mesh(m, box(kCubeLo, kCubeHi, 1));
  Primitive panel;
  panel.material = 2;
  panel.positions = {{float(kPanelX0), 0, float(kPanelZ)}, {float(kPanelX1), 0, float(kPanelZ)},
                     {float(kPanelX1), float(kPanelTop), float(kPanelZ)}, {float(kPanelX0), float(kPanelTop), float(kPanelZ)}};
  panel.normals.assign(4, Vec3f{0, 0, 1});
  panel.indices = {0, 1, 2, 0, 2, 3};
  add_mesh(m, panel);
  m.materials.push_back({.name = "floor", .base_color_factor = {0.8f, 0.8f, 0.75f, 1}, .metallic_factor = 0.0f,
                         .roughness_factor = 0.8f, .double_sided = true});
  m.materials.push_back({.name = "cube", .base_color_factor = {0.8f, 0.3f, 0.2f, 1}, .metallic_factor = 0.0f,
                         .roughness_factor = 0.5f});
  m.materials.push_back({.name = "panel", .base_color_factor = {0.2f, 0.4f, 0.8f, 1}, .metallic_factor = 0.0f,
                         .roughness_factor = 0.5f, .double_sided = true});
  add_directional(m, kShadowLight, {1, 0.97f, 0.9f}, 3.0f);
  add_ortho_camera(m, {0, 5, 0}, Quat{-0.70710678f, 0, 0, 0.70710678f}, 2.0f);
  return m;
}

// Whether the floor point (x, 0, z) sees the light: the ray towards it
// misses the cube (slab test) and the panel.
bool floor_lit(double x, double z) {
  const V3 o{x, 0, z}, l = kShadowLight;
  double t0 = 1e-9, t1 = 1e30;
  const double lo[3] = {kCubeLo.x, kCubeLo.y, kCubeLo.z}, hi[3] = {kCubeHi.x, kCubeHi.y, kCubeHi.z};
  const double oo[3] = {o.x, o.y, o.z}, ll[3] = {l.x, l.y, l.z};
  bool hits_cube = true;
  for (int a = 0; a < 3 && hits_cube; ++a) {
    const double ta = (lo[a] - oo[a]) / ll[a], tb = (hi[a] - oo[a]) / ll[a];
    t0 = std::max(t0, std::min(ta, tb)), t1 = std::min(t1, std::max(ta, tb));
    if (t0 > t1) hits_cube = false;
  }
  if (hits_cube) return false;
  const double t = (kPanelZ - z) / l.z;
  if (t > 0) {
    const double px = x + t * l.x, py = t * l.y;
    if (px >= kPanelX0 && px <= kPanelX1 && py <= kPanelTop) return false;
  }
  return true;
}

// Top-down, 128 x 128 over the 4 x 4 floor: pixel (px, py) shows floor
// point (x, z) below; the cube's top covers its footprint.
TEST(ShadingShadows, FloorShadowsWithoutAcneOrPeterPanning) {
  constexpr uint32_t kSize = 128;
  constexpr double kPixel = 4.0 / kSize;
  auto wx = [](double px) { return (px + 0.5) * kPixel - 2.0; };
  auto wz = [](double py) { return (py + 0.5) * kPixel - 2.0; };
  const Model m = shadow_scene();
  auto frame = render(m, lit_only(kSize, kSize, Shading::kPbr), kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  auto on_cube = [&](double x, double z) { return std::abs(x) < 0.4 + kPixel && std::abs(z) < 0.4 + kPixel; };
  // Clearly lit or clearly shadowed: the same 1.5 pixels around, off the cube.
  double lit_lo = 1e30, lit_hi = 0, dark_lo = 1e30, dark_hi = 0;
  size_t lit_n = 0, dark_n = 0;
  for (uint32_t py = 0; py < kSize; ++py)
    for (uint32_t px = 0; px < kSize; ++px) {
      const double x = wx(px), z = wz(py);
      if (on_cube(x, z)) continue;
      const bool lit = floor_lit(x, z);
      bool clear = true;
      for (double dz = -1.5; dz <= 1.5 && clear; dz += 0.75)
        for (double dx = -1.5; dx <= 1.5 && clear; dx += 0.75)
          clear = !on_cube(x + dx * kPixel, z + dz * kPixel) && floor_lit(x + dx * kPixel, z + dz * kPixel) == lit;
      if (!clear) continue;
      const double y = luminance(frame->at(px, py));
      if (lit) {
        lit_lo = std::min(lit_lo, y), lit_hi = std::max(lit_hi, y), ++lit_n;
      } else {
        dark_lo = std::min(dark_lo, y), dark_hi = std::max(dark_hi, y), ++dark_n;
      }
    }
  ASSERT_GT(lit_n, size_t(8000));
  ASSERT_GT(dark_n, size_t(300));
  // In the shadow only the ambient is left: far darker than any lit pixel.
  EXPECT_LT(dark_hi * 4.0, lit_lo);
  // No acne: the lit floor is smooth (the specular lobe varies a little
  // with the view direction), not speckled with shadowed pixels.
  EXPECT_LT(lit_hi - lit_lo, 0.03 * lit_hi);
  // No peter-panning: the floor right against the objects' bases on their
  // shadow side (pixel centres 0.3 to 1.5 pixels away) is in shadow. The
  // cube's shadow leaves its -X and -Z faces; the panel's leaves its -Z side.
  const double threshold = (dark_hi + lit_lo) * 0.5;
  size_t contact = 0;
  for (uint32_t py = 0; py < kSize; ++py)
    for (uint32_t px = 0; px < kSize; ++px) {
      const double x = wx(px), z = wz(py);
      const bool cube_x = x < -0.4 && x > -0.4 - 1.5 * kPixel && std::abs(z) < 0.35;
      const bool cube_z = z < -0.4 && z > -0.4 - 1.5 * kPixel && std::abs(x) < 0.35;
      const bool panel = z < kPanelZ - 0.3 * kPixel && z > kPanelZ - 1.5 * kPixel && x > kPanelX0 && x < kPanelX1;
      if (!cube_x && !cube_z && !panel) continue;
      // Not at the shadow's ends (the panel's shadow leaves it slanted).
      if (floor_lit(x - 1.5 * kPixel, z) || floor_lit(x + 1.5 * kPixel, z) || floor_lit(x, z)) continue;
      ++contact;
      EXPECT_LT(luminance(frame->at(px, py)), threshold) << "floor at (" << x << ", " << z << ") lit at the contact";
    }
  EXPECT_GT(contact, size_t(40));
}


// ---- 5. The other maps, many lights, a spot's shadow ----------------------------

// An 8-bit image of one channel value per texel, grey, as a texture with
// nearest filtering and clamped edges (exact texels in the tests below).
int32_t add_grey_texture(Model& m, uint32_t w, uint32_t h, const std::function<uint8_t(uint32_t, uint32_t)>& value) {
  Image im{w, h, 4, std::vector<uint8_t>(size_t(w) * h * 4)};
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      uint8_t* px = &im.pixels[(size_t(y) * w + x) * 4];
      px[0] = px[1] = px[2] = value(x, y), px[3] = 255;
    }
  m.images.push_back({"grey " + std::to_string(m.images.size()), std::move(im)});
  const SamplerDesc nearest{.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest,
                            .mipmap_mode = MipmapMode::kNone, .address_u = AddressMode::kClampToEdge,
                            .address_v = AddressMode::kClampToEdge};
  m.textures.push_back({.image = int32_t(m.images.size() - 1), .sampler = nearest, .sampler_given = true});
  return int32_t(m.textures.size() - 1);
}

// Bump mapping: a height map rising 16 steps a texel to the right (+X on
// the quad) tilts the normal to -X by the step times the bump scale:
// n' = normalize(-scale * 16 / 255, 0, 1). Lit from the right it is darker
// than the flat quad, from the left brighter, each as Lambert's law gives
// for n' (nearest texels: the steps are exact, but for the last column).
TEST(ShadingMaps, BumpMapTiltsTheNormalDownItsSlope) {
  constexpr uint32_t kSize = 64;
  const double scale = 8.0, tilt = scale * 16.0 / 255.0;
  const V3 bent = unit({-tilt, 0, 1});
  for (const bool from_right : {true, false}) {
    SCOPED_TRACE(from_right ? "light from the right" : "light from the left");
    const V3 l = unit({from_right ? 0.8 : -0.8, 0, 1});
    Model m = empty_model("bumped quad");
    Primitive quad = front_quad(1, 1, 0);
    quad.vertex_count = uint32_t(quad.positions.size());
    generate_tangents(quad, 0);
    ASSERT_EQ(quad.tangents.size(), 4u);
    add_mesh(m, std::move(quad));
    Material mat = lambert({1, 1, 1, 1});
    mat.bump.texture = add_grey_texture(m, 16, 16, [](uint32_t x, uint32_t) { return uint8_t(x * 16); });
    mat.bump.scale = float(scale);
    m.materials.push_back(mat);
    add_directional(m, l, {1, 1, 1}, float(kPi));
    add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
    const RenderOptions options = lit_only(kSize, kSize, Shading::kPhong);
    auto bumped = render(m, options, kCamera0);
    ASSERT_TRUE(bumped.ok()) << bumped.error().message;
    m.materials[0].bump = TextureUse{};
    auto flat = render(m, options, kCamera0);
    ASSERT_TRUE(flat.ok()) << flat.error().message;
    // Away from the last texel column (its right neighbour is itself).
    for (uint32_t y : {8u, 32u, 56u})
      for (uint32_t x : {4u, 20u, 40u}) {
        EXPECT_NEAR(flat->at(x, y).x, dot({0, 0, 1}, l) + kAmbient, 2e-3) << x << ", " << y;
        EXPECT_NEAR(bumped->at(x, y).x, std::max(dot(bent, l), 0.0) + kAmbient, 3e-3) << x << ", " << y;
      }
    if (from_right) EXPECT_LT(bumped->at(20, 32).x, flat->at(20, 32).x - 0.2);
    else EXPECT_GT(bumped->at(20, 32).x, flat->at(20, 32).x + 0.05);
  }
}

// Any number of lights a draw: twelve (the old limit was eight) from the
// front, each pi / 12, light a white Lambert quad as one light of pi does.
TEST(ShadingLights, TwelveLightsAllCount) {
  Model m = empty_model("quad under twelve lights");
  add_mesh(m, front_quad(1, 1, 0));
  m.materials.push_back(lambert({1, 1, 1, 1}));
  for (int i = 0; i < 12; ++i) add_directional(m, {0, 0, 1}, {1, 1, 1}, float(kPi / 12));
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  auto frame = render(m, lit_only(32, 32, Shading::kPbr), kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  // PBR's white dielectric: (1 - F) / pi diffuse plus the specular lobe of
  // roughness 1 seen and lit head-on; the sum of twelve equals one light's.
  auto one = [&] {
    Model single = m;
    single.lights.resize(1);
    single.lights[0].intensity = float(kPi);
    std::vector<Node> nodes;
    for (const Node& n : single.nodes)
      if (n.light <= 0) nodes.push_back(n);
    single.nodes = nodes;
    single.scenes[0].nodes.clear();
    for (uint32_t i = 0; i < single.nodes.size(); ++i) single.scenes[0].nodes.push_back(i);
    return render(single, lit_only(32, 32, Shading::kPbr), kCamera0);
  }();
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_GT(frame->at(16, 16).x, 0.5);
  EXPECT_NEAR(frame->at(16, 16).x, one->at(16, 16).x, 2e-3);
}

// A spot light straight above a box on a floor: the box's shadow falls
// where the rays from the spot pass through the box, the floor outside the
// cone is dark, and inside the cone beyond the shadow it is lit.
TEST(ShadingShadows, SpotLightShadowsItsCone) {
  Model m = empty_model("spot over a box");
  Primitive floor;
  floor.material = 0;
  floor.positions = {{-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}};
  floor.normals.assign(4, Vec3f{0, 1, 0});
  floor.indices = {0, 1, 2, 0, 2, 3};
  add_mesh(m, std::move(floor));
  add_mesh(m, box({-0.3, 0, -0.3}, {0.3, 0.6, 0.3}, 0));
  m.materials.push_back(lambert({1, 1, 1, 1}));
  m.lights.push_back({.name = "spot", .type = Light::Type::kSpot, .intensity = 40.0f, .inner_cone = 0.3f,
                      .outer_cone = 0.5f});
  Node spot{.name = "spot"};
  spot.light = 0;
  spot.trs.translation = {0, 3, 0};
  spot.trs.rotation = rotation_to({0, 1, 0});  // its -Z straight down
  add_root(m, spot);
  auto device = Device::create({.threads = 2});
  ASSERT_TRUE(device.ok());
  RenderOptions options = lit_only(256, 256, Shading::kPhong);
  auto r = SceneRenderer::create(*device, m, options);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->render({.animation = -1, .pitch = 89.0f}).ok());
  auto linear = r->linear();
  ASSERT_TRUE(linear.ok());
  const CameraState& cam = r->camera();
  const Mat4f vp = cam.proj * cam.view;
  auto floor_at = [&](double x, double z) {
    const Vec4f c = vp * Vec4f{float(x), 0.0f, float(z), 1.0f};
    const uint32_t px = uint32_t((c.x / c.w * 0.5 + 0.5) * 256), py = uint32_t((0.5 - c.y / c.w * 0.5) * 256);
    const float* p = &(*linear)[(size_t(py) * 256 + px) * 4];
    return double(p[0]);
  };
  // Rays from (0, 3, 0) to the floor at x cross the box's top (y = 0.6)
  // at 0.8 x: inside it for x < 0.375. The cone's edge is at 3 tan(0.5) =
  // 1.64.
  for (double z : {-0.2, 0.0, 0.2}) {
    const double shadowed = floor_at(0.34, z), lit = floor_at(0.5, z), outside = floor_at(2.2, z);
    EXPECT_LT(shadowed, 0.1 * lit) << "z " << z;
    EXPECT_LT(outside, 0.1 * lit) << "z " << z;
    EXPECT_GT(lit, 0.5) << "z " << z;
    EXPECT_NEAR(shadowed, kAmbient, 5e-3);
  }
  for (double x : {-0.34, 0.0}) EXPECT_LT(floor_at(-0.34, x), 0.1 * floor_at(-0.5, x));
}

// The occlusion map darkens the environment's light by its texel value
// (strength 1): a white Lambert quad in a uniform environment of 1 reads
// the map's value, 1 where it is white.
TEST(ShadingMaps, OcclusionMapDarkensIndirectLight) {
  Model m = empty_model("occluded quad");
  add_mesh(m, front_quad(1, 1, 0));
  Material mat = lambert({1, 1, 1, 1});
  mat.occlusion.texture = add_grey_texture(m, 2, 1, [](uint32_t x, uint32_t) { return uint8_t(x == 0 ? 64 : 255); });
  m.materials.push_back(mat);
  add_ortho_camera(m, kFrontEye, Quat{}, 1.0f);
  auto env = prefilter([](Vec3f) { return Vec3f{1, 1, 1}; });
  ASSERT_TRUE(env.ok()) << env.error().message;
  RenderOptions options = lit_only(32, 32, Shading::kPhong);
  options.environment = &*env;
  options.sky = false;
  auto frame = render(m, options, kCamera0);
  ASSERT_TRUE(frame.ok()) << frame.error().message;
  EXPECT_NEAR(frame->at(8, 16).x, 64.0 / 255.0, 4e-3);   // left half: the dark texel
  EXPECT_NEAR(frame->at(24, 16).x, 1.0, 4e-3);           // right half: unoccluded
}

// The scene shaders compile fragment kernels only for the tile layouts they
// draw into (ShaderFeatures::color_tiles, depth_tiles): the Sky shader
// draws into an RGBA16F target over D32F depth, and a draw into an RGBA8
// target is refused with an error naming it, not run through a null kernel.
TEST(ShadingKernels, ADrawIntoALayoutTheShaderLeftOutFails) {
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  const float corners[6] = {-1, -1, 3, -1, -1, 3};
  auto tri = device->create_buffer({.data = std::as_bytes(std::span(corners))});
  ASSERT_TRUE(tri.ok());
  PipelineDesc d{};
  d.bindings[0] = VertexBinding{.stride = 8};
  d.attributes[0] = VertexAttribute{.binding = 0, .format = VertexFormat::kFloat32x2, .offset = 0};
  d.attribute_count = 1;
  auto pipe = device->create_pipeline(scene::detail::Sky_program(), d);
  ASSERT_TRUE(pipe.ok()) << pipe.error().message;
  const scene::detail::SkyUniforms u{};
  const DrawDesc draw{.vertex_buffers = {VertexBufferView{*tri, 0}}, .count = 3, .uniforms = as_bytes(u)};
  for (const bool supported : {false, true}) {
    const Format color_format = supported ? Format::kRGBA16_FLOAT : Format::kRGBA8_UNORM;
    auto color = device->create_texture({.width = 16, .height = 16, .format = color_format});
    auto depth = device->create_texture({.width = 16, .height = 16, .format = Format::kD32_FLOAT});
    ASSERT_TRUE(color.ok() && depth.ok());
    PassDesc pass{};
    pass.color[0] = ColorAttachment{.texture = *color};
    pass.depth = DepthAttachment{.texture = *depth};
    ASSERT_TRUE(device->begin_pass(pass).ok());
    const Status s = device->draw(*pipe, draw);
    if (supported) {
      EXPECT_TRUE(s.ok()) << s.error().message;
    } else {
      ASSERT_FALSE(s.ok());
      EXPECT_EQ(s.error().code, ErrorCode::kUnsupported);
      EXPECT_NE(s.error().message.find("Sky"), std::string::npos) << s.error().message;
      EXPECT_NE(s.error().message.find("no fragment kernel for 8-bit RGBA tiles"), std::string::npos)
          << s.error().message;
    }
    EXPECT_TRUE(device->end_pass().ok());
  }
}

// ---- Goldens, the same bytes on one and three threads -----------------------------

struct GoldenCase {
  const char* golden;  // tests/golden/shading/<golden>.png
  std::function<Result<Frame>(uint32_t threads)> render;
};
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.golden; }

Result<Frame> render_file(const char* file, RenderOptions options, FrameOptions frame, uint32_t threads) {
  const Model* m = loaded(file);
  if (m == nullptr) return make_error(ErrorCode::kIo, std::string(file) + " did not load");
  return render(*m, options, frame, threads);
}

const GoldenCase kGoldens[] = {
    // Under the built-in sky, as shipped: the bumps on both sides of each
    // pair should look alike, each lit from the upper right (the sun). The
    // chart is seen square on, from the front.
    {"normal_tangent_test",
     [](uint32_t t) { return render_file(kNormalTangentTest, {.width = 192, .height = 192}, {.pitch = 0, .framing = Framing::kCorners}, t); }},
    {"light_mapped_wall", [](uint32_t t) { return render(light_mapped_wall(), wall_options(), kCamera0, t); }},
    // The shadow scene from above the front left, under the built-in sky
    // and the scene's own light (which replaces the sky's sun).
    {"shadows",
     [](uint32_t t) {
       return render(shadow_scene(), {.width = 192, .height = 144, .shading = Shading::kPbr},
                     {.animation = -1, .yaw = -35, .pitch = 40}, t);
     }},
    {"damaged_helmet",
     [](uint32_t t) { return render_file(kDamagedHelmet, {.width = 256, .height = 256}, {.yaw = 40, .pitch = 10}, t); }},
    {"builtin_scene",
     [](uint32_t t) -> Result<Frame> {
       static const Result<BuiltinScene> scene = builtin_scene();
       if (!scene.ok()) return scene.error();
       // As `tessera render` shows it: the sky behind the scene.
       RenderOptions options{.width = 256, .height = 144, .material_shading = scene.value().material_shading};
       options.environment_background = true;
       return render(scene.value().model, options, {.pitch = scene.value().pitch, .framing = scene.value().framing}, t);
     }},
};

class ShadingGolden : public testing::TestWithParam<GoldenCase> {};

TEST_P(ShadingGolden, MatchesTheGoldenOnOneAndThreeThreads) {
  const GoldenCase& c = GetParam();
  auto one = c.render(1);
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_TRUE(test::matches_golden(one->image, std::string("shading/") + c.golden, kGoldenTol));
  auto three = c.render(3);
  ASSERT_TRUE(three.ok()) << three.error().message;
  EXPECT_TRUE(test::images_identical(one->image, three->image));
  EXPECT_EQ(one->linear, three->linear) << "the HDR frames differ";
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShadingGolden, testing::ValuesIn(kGoldens),
                         [](const testing::TestParamInfo<GoldenCase>& p) { return std::string(p.param.golden); });

}  // namespace
}  // namespace tessera::scene
