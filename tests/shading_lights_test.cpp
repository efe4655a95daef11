// Lights and shadows through SceneRenderer: a floor's shadows without acne
// or peter-panning against a ray cast from each floor point in double, a
// spot light's shadow and cone against the rays from the spot, and twelve
// lights summing to one of their total intensity.
#include "shading_scene.hpp"

namespace tessera::scene::shading_fixture {
namespace {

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

}  // namespace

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

namespace {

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
  options.keep_linear = true;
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

}  // namespace
}  // namespace tessera::scene::shading_fixture
