// The shading ladder through SceneRenderer on scenes built in code:
// Lambert's cosine law on a sphere against a double-precision reference,
// the highlight that Gouraud shading misses and flat shading's one colour
// per triangle, and a white furnace under a constant environment against
// the BRDF table's albedo.
#include "shading_scene.hpp"

namespace tessera::scene::shading_fixture {
namespace {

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

}  // namespace
}  // namespace tessera::scene::shading_fixture
