// Clipping seen through the whole pipeline (Device -> src/clip -> setup ->
// raster): a perspective floor crossing the near plane and passing behind the
// eye, checked per pixel against a double-precision ray cast; explicit
// clip-space triangles and lines cut by near, far, w <= 0 and user planes;
// triangles far outside the guard band; and the primitives_clipped counter.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kRed = 0xFF0000FFu;  // RGBA8 (1, 0, 0, 1) read back little-endian
constexpr uint32_t kClear = 0;          // render()'s default clear colour
const Vec4f kRedF{1, 0, 0, 1};

Device make_device() {
  auto d = Device::create({.threads = 2});
  if (!d.ok()) throw std::runtime_error(d.error().message);
  return std::move(d).value();
}

void push(std::vector<float>& v, float x, float y, float z, float w, Vec4f c = kRedF) {
  v.insert(v.end(), {x, y, z, w, c.x, c.y, c.z, c.w});
}

DrawSpec color_draw(std::vector<float> verts, const Mat4f& mvp, PipelineDesc pd = {}) {
  DrawSpec d;
  d.program = ClipColor_program();
  d.pipeline = pd;
  d.vertices = std::move(verts);
  d.uniforms.mvp = mvp;
  return d;
}

// Where `inside(x, y)` (window coordinates, y down) holds at a pixel centre.
using Region = std::function<bool(double, double)>;

// The image is red where `inside` holds at the pixel centre and clear
// elsewhere, except that a pixel whose centre is within `slack` pixels of the
// region's boundary (inside changes between its centre and a point slack
// away along x, y or a diagonal) may be either.
::testing::AssertionResult image_matches(const std::vector<std::byte>& px, uint32_t w, uint32_t h,
                                         const Region& inside, double slack = 0.0) {
  if (px.size() != size_t(w) * h * 4) return ::testing::AssertionFailure() << "no image read back";
  size_t bad = 0;
  std::string first;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      const bool in = inside(cx, cy);
      bool ambiguous = false;
      for (int dy = -1; dy <= 1 && slack > 0 && !ambiguous; ++dy)
        for (int dx = -1; dx <= 1 && !ambiguous; ++dx)
          ambiguous = inside(cx + dx * slack, cy + dy * slack) != in;
      const uint32_t got = rgba8_at(px, w, x, y);
      if (ambiguous && (got == kRed || got == kClear)) continue;
      if (got == (in ? kRed : kClear)) continue;
      if (bad++ < 8) {
        char text[96];
        std::snprintf(text, sizeof text, "pixel (%u, %u) is 0x%08X, expected 0x%08X; ", x, y, got,
                      in ? kRed : kClear);
        first += text;
      }
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << first << bad << " pixels wrong";
}

size_t count_color(const std::vector<std::byte>& px, uint32_t w, uint32_t h, uint32_t color) {
  size_t n = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) n += rgba8_at(px, w, x, y) == color;
  return n;
}

// ---- A floor under a perspective camera --------------------------------------------

struct Vec3d {
  double x, y, z;
};
Vec3d operator+(Vec3d a, Vec3d b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3d operator*(Vec3d a, double s) { return {a.x * s, a.y * s, a.z * s}; }

// The landscape benchmark's view: the floor y = 0, x in [-1000, 1000],
// z in [-2000, 10] (so it reaches behind the eye), seen from (0, 1.5, 0)
// looking 12 degrees down, 256 x 144.
struct FloorView {
  static constexpr uint32_t kWidth = 256, kHeight = 144;
  static constexpr double kFovyDeg = 60, kPitchDeg = 12;
  double near_z = 0.1, far_z = 5000;

  double fovy() const { return kFovyDeg * kPi / 180; }
  double aspect() const { return double(kWidth) / kHeight; }
  double pitch() const { return kPitchDeg * kPi / 180; }
  Vec3d eye() const { return {0, 1.5, 0}; }
  // Camera basis: forward, right, up.
  Vec3d forward() const { return {0, -std::sin(pitch()), -std::cos(pitch())}; }
  Vec3d right() const { return {1, 0, 0}; }
  Vec3d up() const { return {0, std::cos(pitch()), -std::sin(pitch())}; }

  Mat4f mvp() const {
    const Vec3d f = forward();
    const Vec3f eye_f{0, 1.5f, 0};
    const Vec3f center{eye_f.x + float(f.x), eye_f.y + float(f.y), eye_f.z + float(f.z)};
    return perspective(radians(float(kFovyDeg)), float(aspect()), float(near_z), float(far_z)) *
           look_at(eye_f, center, {0, 1, 0});
  }

  std::vector<float> floor_vertices() const {
    std::vector<float> v;
    const float quad[4][2] = {{-1000, -2000}, {1000, -2000}, {1000, 10}, {-1000, 10}};
    for (int i : {0, 1, 2, 0, 2, 3}) push(v, quad[i][0], 0.0f, quad[i][1], 1.0f);
    return v;
  }

  // The view distance (along `forward`) at which the ray through window
  // point (wx, wy) meets the floor plane, or a negative value if it does not.
  double hit_distance(double wx, double wy) const {
    const double th = std::tan(fovy() / 2);
    const double nx = 2 * wx / kWidth - 1, ny = 1 - 2 * wy / kHeight;
    // A direction whose component along `forward` is 1, so the ray
    // parameter is the view depth.
    const Vec3d dir = forward() + right() * (nx * th * aspect()) + up() * (ny * th);
    if (dir.y >= 0) return -1;
    return -eye().y / dir.y;
  }

  bool covers(double wx, double wy) const {
    const double t = hit_distance(wx, wy);
    if (t < near_z || t > far_z) return false;
    const double th = std::tan(fovy() / 2);
    const double nx = 2 * wx / kWidth - 1, ny = 1 - 2 * wy / kHeight;
    const Vec3d p = eye() + (forward() + right() * (nx * th * aspect()) + up() * (ny * th)) * t;
    return p.x >= -1000 && p.x <= 1000 && p.z >= -2000 && p.z <= 10;
  }

  // Window depth of a point at view distance t: OpenGL's projection, then
  // z * 0.5 + 0.5.
  double window_depth(double t) const {
    const double n = near_z, f = far_z;
    const double z_ndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * t);
    return z_ndc * 0.5 + 0.5;
  }
};

void expect_floor_matches(const FloorView& view) {
  Device dev = make_device();
  PipelineDesc pd;
  pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  const DrawSpec draws[] = {color_draw(view.floor_vertices(), view.mvp(), pd)};
  const Rendered r = render(dev, {.width = FloorView::kWidth, .height = FloorView::kHeight,
                                  .depth = Format::kD32_FLOAT},
                            draws);
  ASSERT_EQ(r.color.size(), 1u);
  const Region inside = [&](double x, double y) { return view.covers(x, y); };
  // Float matrices and 1/256 px snapping move edges by far less than a
  // pixel; anything else (a wrong clip, the part behind the eye drawn
  // mirrored) is wrong far from the edges.
  EXPECT_TRUE(image_matches(r.color[0], FloorView::kWidth, FloorView::kHeight, inside, 1.0));

  // The scene is not trivial: most of the lower image is floor, the top sky.
  const size_t floor_px = count_color(r.color[0], FloorView::kWidth, FloorView::kHeight, kRed);
  EXPECT_GT(floor_px, size_t(FloorView::kWidth) * FloorView::kHeight / 3);
  EXPECT_LT(floor_px, size_t(FloorView::kWidth) * FloorView::kHeight);

  // Depth where the floor is drawn well inside: the projection of the hit
  // distance. The clipped vertices on the near plane get w ~ 0.1 as the
  // float difference of w ~ 2000 and w ~ -10, so it is only good to about
  // 1e-4 absolute (1e-3 relative); their depth is off by ~5e-4, of which
  // ~1e-5 reaches the visible rows (measured 1.2e-5 at the bottom). 5e-5
  // allows that and still catches a depth plane that is wrong (depth spans
  // 0.95..1 here, a pixel row ~5e-4 at the bottom).
  double worst = 0;
  for (uint32_t y = 1; y + 1 < FloorView::kHeight; ++y) {
    for (uint32_t x = 1; x + 1 < FloorView::kWidth; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) all = all && view.covers(x + 0.5 + dx, y + 0.5 + dy);
      if (!all || rgba8_at(r.color[0], FloorView::kWidth, x, y) != kRed) continue;
      float got;
      std::memcpy(&got, r.depth.data() + (size_t(y) * FloorView::kWidth + x) * 4, 4);
      const double want = view.window_depth(view.hit_distance(x + 0.5, y + 0.5));
      worst = std::max(worst, std::fabs(double(got) - want));
    }
  }
  EXPECT_LE(worst, 5e-5);

  // Both triangles reach behind the eye.
  EXPECT_EQ(r.stats.primitives_in, 2u);
  EXPECT_EQ(r.stats.primitives_clipped, 2u);
}

TEST(ClipRender, FloorCrossingTheNearPlaneMatchesRayCast) {
  const FloorView view;
  expect_floor_matches(view);
}

TEST(ClipRender, FloorCutByTheFarPlaneMatchesRayCast) {
  FloorView view;
  view.far_z = 40;  // cuts the floor along a horizontal line well below the horizon
  expect_floor_matches(view);
}

// ---- Explicit clip-space triangles (mvp = identity, 64 x 64) -------------------------

constexpr uint32_t kSize = 64;

double win_x(double ndc) { return (ndc + 1) * 0.5 * kSize; }
double win_y(double ndc) { return (1 - ndc) * 0.5 * kSize; }

RefTriangle ref_tri(std::array<std::array<double, 2>, 3> ndc) {
  RefTriangle t;
  for (int i = 0; i < 3; ++i) t.v[i].x = win_x(ndc[i][0]), t.v[i].y = win_y(ndc[i][1]);
  return t;
}

Region coverage_region(const std::vector<RefTriangle>& tris) {
  const std::vector<int> cov = ref_coverage_count(tris, kSize, kSize);
  // Points off the target (image_matches looks a pixel around each one)
  // are outside.
  return [cov](double x, double y) {
    if (x < 0 || y < 0 || x >= kSize || y >= kSize) return false;
    return cov[size_t(y) * kSize + size_t(x)] > 0;
  };
}

// A triangle with z = 0 at A and B and z = +-2 at C: the far (z <= w) or
// near (z >= -w) plane cuts it where z = +-1, through the midpoints of AC
// and BC. All values are dyadic, so the cut vertices are exact and the
// visible quad's coverage is the reference's, pixel for pixel.
void expect_cut_at_midpoints(float z_c) {
  Device dev = make_device();
  const std::array<std::array<double, 2>, 3> p = {{{-0.75, -0.875}, {0.875, -0.625}, {0.125, 0.875}}};
  std::vector<float> v;
  push(v, float(p[0][0]), float(p[0][1]), 0.0f, 1.0f);
  push(v, float(p[1][0]), float(p[1][1]), 0.0f, 1.0f);
  push(v, float(p[2][0]), float(p[2][1]), z_c, 1.0f);
  const DrawSpec draws[] = {color_draw(v, Mat4f::identity())};
  const Rendered r = render(dev, {.depth = Format::kD32_FLOAT}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  const std::array<double, 2> mac = {(p[0][0] + p[2][0]) / 2, (p[0][1] + p[2][1]) / 2};
  const std::array<double, 2> mbc = {(p[1][0] + p[2][0]) / 2, (p[1][1] + p[2][1]) / 2};
  const Region kept = coverage_region({ref_tri({p[0], p[1], mbc}), ref_tri({p[0], mbc, mac})});
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, kept));
  // The whole triangle would be clearly bigger: the test can fail.
  const Region whole = coverage_region({ref_tri(p)});
  EXPECT_FALSE(image_matches(r.color[0], kSize, kSize, whole));
  EXPECT_EQ(r.stats.primitives_clipped, 1u);
  // Every stored depth is inside [0, 1] and on the visible side.
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
    float d;
    std::memcpy(&d, r.depth.data() + 4 * i, 4);
    ASSERT_GE(d, 0.0f);
    ASSERT_LE(d, 1.0f);
  }
}

TEST(ClipRender, FarPlaneCutsTriangleExactly) { expect_cut_at_midpoints(2.0f); }
TEST(ClipRender, NearPlaneCutsTriangleExactly) { expect_cut_at_midpoints(-2.0f); }

// The part of clip-space triangle (a, b, c) in front of the eye covers NDC
// point (x, y) when (x, y, 1) is a positive combination of the vertices'
// (x, y, w): homogeneous rasterization's test, independent of clipping.
Region in_front_region(const std::array<std::array<double, 3>, 3>& v) {
  // Solve M b = (x, y, 1) by Cramer's rule; M's columns are the vertices.
  auto det3 = [](const std::array<std::array<double, 3>, 3>& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2]) - m[1][0] * (m[0][1] * m[2][2] - m[2][1] * m[0][2]) +
           m[2][0] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]);
  };
  const double det = det3(v);
  return [v, det, det3](double wx, double wy) {
    const std::array<double, 3> rhs = {wx / kSize * 2 - 1, 1 - wy / kSize * 2, 1};
    for (int i = 0; i < 3; ++i) {
      auto m = v;
      m[i] = rhs;
      if (!(det3(m) / det > 0)) return false;
    }
    return true;
  };
}

TEST(ClipRender, VertexBehindTheEyeDrawsOnlyTheInFrontPart) {
  Device dev = make_device();
  // z = 0 everywhere, so near, far and w all cut where w = 0.
  const std::array<std::array<double, 3>, 3> tri = {{{-0.6, -0.7, 1}, {0.8, -0.5, 1}, {0.1, 0.6, -0.5}}};
  std::vector<float> v;
  for (const auto& p : tri) push(v, float(p[0]), float(p[1]), 0.0f, float(p[2]));
  const DrawSpec draws[] = {color_draw(v, Mat4f::identity())};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, in_front_region(tri), 1.0));
  // Dividing by w without clipping would draw the triangle through
  // (0.1, 0.6) / -0.5 = (-0.2, -1.2) instead: make sure that differs.
  const Region naive = coverage_region({ref_tri({{{-0.6, -0.7}, {0.8, -0.5}, {-0.2, -1.2}}})});
  EXPECT_FALSE(image_matches(r.color[0], kSize, kSize, naive, 1.0));
  EXPECT_GT(count_color(r.color[0], kSize, kSize, kRed), size_t(kSize) * kSize / 4);
  EXPECT_EQ(r.stats.primitives_clipped, 1u);
}

TEST(ClipRender, TwoVerticesBehindTheEyeDrawOnlyTheInFrontPart) {
  Device dev = make_device();
  const std::array<std::array<double, 3>, 3> tri = {{{-0.3, -0.8, 1}, {0.9, 0.4, -1}, {-0.7, 0.5, -0.25}}};
  std::vector<float> v;
  for (const auto& p : tri) push(v, float(p[0]), float(p[1]), 0.0f, float(p[2]));
  const DrawSpec draws[] = {color_draw(v, Mat4f::identity())};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, in_front_region(tri), 1.0));
  EXPECT_GT(count_color(r.color[0], kSize, kSize, kRed), 0u);
  EXPECT_EQ(r.stats.primitives_clipped, 1u);
}

// ---- Guard band -------------------------------------------------------------------------

std::vector<float> window_quad(float x0, float y0, float x1, float y1, float z) {
  std::vector<float> v;
  const float c[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int i : {0, 1, 2, 0, 2, 3}) push(v, c[i][0], c[i][1], z, 1.0f);
  return v;
}

TEST(ClipRender, FullScreenTriangleFromHugeCoordinatesEqualsFullScreenQuad) {
  Device dev = make_device();
  // Sizes that leave partial tiles and blocks.
  for (auto [w, h] : {std::pair{64u, 64u}, std::pair{100u, 75u}}) {
    SCOPED_TRACE(std::to_string(w) + " x " + std::to_string(h));
    const Mat4f mvp = window_to_clip(w, h);
    const TargetSpec target{.width = w, .height = h, .depth = Format::kD32_FLOAT};
    // Vertices 1e6 px out, about 30 times the guard band.
    std::vector<float> huge;
    push(huge, -1e6f, -1e6f, 0.25f, 1.0f);
    push(huge, 3e6f, -1e6f, 0.25f, 1.0f);
    push(huge, -1e6f, 3e6f, 0.25f, 1.0f);
    const DrawSpec huge_draws[] = {color_draw(huge, mvp)};
    const DrawSpec quad_draws[] = {color_draw(window_quad(0, 0, float(w), float(h), 0.25f), mvp)};
    const Rendered a = render(dev, target, huge_draws);
    const Rendered b = render(dev, target, quad_draws);
    ASSERT_EQ(a.color.size(), 1u);
    ASSERT_EQ(b.color.size(), 1u);
    EXPECT_EQ(count_color(b.color[0], w, h, kRed), size_t(w) * h);
    EXPECT_TRUE(a.color[0] == b.color[0]);
    EXPECT_TRUE(a.depth == b.depth);
    EXPECT_EQ(a.stats.primitives_clipped, 1u);
    EXPECT_EQ(b.stats.primitives_clipped, 0u);
  }
}

TEST(ClipRender, HugeTriangleEdgeCrossingTheScreenLandsWhereItShould) {
  Device dev = make_device();
  // Edge A-B is the line through window (0, 10) and (64, 40), with A and B
  // 1e6 px away; C far below. Everything below the line is covered.
  const double slope = 30.0 / 64.0;
  const double ax = -1e6, ay = 10 + ax * slope, bx = 1e6, by = 10 + bx * slope;
  std::vector<float> v;
  push(v, float(ax), float(ay), 0.0f, 1.0f);
  push(v, float(bx), float(by), 0.0f, 1.0f);
  push(v, 0.0f, 1e6f, 0.0f, 1.0f);
  const DrawSpec draws[] = {color_draw(v, window_to_clip(kSize, kSize))};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  const Region below = [&](double x, double y) { return y > 10 + x * slope; };
  // Float positions at 1e6 px are good to 1/16 px; clipping keeps the
  // edge within a pixel on screen.
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, below, 1.0));
  EXPECT_EQ(r.stats.primitives_clipped, 1u);
}

// ---- User clip planes ---------------------------------------------------------------------

PipelineDesc with_planes(std::initializer_list<std::array<float, 4>> planes,
                         Topology topo = Topology::kTriangleList) {
  PipelineDesc pd;
  pd.topology = topo;
  for (const auto& p : planes) pd.clip_planes[pd.clip_plane_count++] = p;
  return pd;
}

// Centres of pixels of the 64 x 64 target have clip x and y of odd/64, so
// planes with even or /64-odd offsets chosen below never pass through one:
// the expected images are exact.
double centre_clip_x(double wx) { return wx / kSize * 2 - 1; }
double centre_clip_y(double wy) { return 1 - wy / kSize * 2; }

TEST(ClipRender, UserPlaneRemovesTheLeftHalfExactly) {
  Device dev = make_device();
  const DrawSpec draws[] = {
      color_draw(window_quad(0, 0, kSize, kSize, 0), window_to_clip(kSize, kSize), with_planes({{1, 0, 0, 0}}))};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, [](double x, double) { return x > 32; }));
  EXPECT_EQ(r.stats.primitives_clipped, 2u);
}

TEST(ClipRender, SeveralUserPlanesAtOnce) {
  Device dev = make_device();
  // x >= 0 and y >= 0 in clip space: the top right quadrant.
  const DrawSpec draws[] = {color_draw(window_quad(0, 0, kSize, kSize, 0), window_to_clip(kSize, kSize),
                                       with_planes({{1, 0, 0, 0}, {0, 1, 0, 0}}))};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, [](double x, double y) { return x > 32 && y < 32; }));
}

TEST(ClipRender, EightUserPlanesCutAnOctagon) {
  Device dev = make_device();
  const float e = 0.75f, d = 45.0f / 64.0f;
  const std::array<std::array<float, 4>, 8> planes = {{{-1, 0, 0, e},
                                                       {1, 0, 0, e},
                                                       {0, -1, 0, e},
                                                       {0, 1, 0, e},
                                                       {-1, -1, 0, d},
                                                       {1, 1, 0, d},
                                                       {-1, 1, 0, d},
                                                       {1, -1, 0, d}}};
  PipelineDesc pd;
  for (const auto& p : planes) pd.clip_planes[pd.clip_plane_count++] = p;
  ASSERT_EQ(pd.clip_plane_count, kMaxUserClipPlanes);
  const DrawSpec draws[] = {color_draw(window_quad(0, 0, kSize, kSize, 0), window_to_clip(kSize, kSize), pd)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  const Region octagon = [&](double wx, double wy) {
    const double x = centre_clip_x(wx), y = centre_clip_y(wy);
    for (const auto& p : planes)
      if (p[0] * x + p[1] * y + p[3] < 0) return false;
    return true;
  };
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, octagon));
  EXPECT_EQ(r.stats.primitives_clipped, 2u);
}

TEST(ClipRender, UserPlanesKeepOrCullWholeTriangles) {
  Device dev = make_device();
  // A triangle right of x = 0 is kept unclipped; one left of it is culled.
  std::vector<float> v;
  push(v, 0.25f, -0.5f, 0, 1);
  push(v, 0.75f, -0.5f, 0, 1);
  push(v, 0.5f, 0.5f, 0, 1);
  push(v, -0.75f, -0.5f, 0, 1);
  push(v, -0.25f, -0.5f, 0, 1);
  push(v, -0.5f, 0.5f, 0, 1);
  const DrawSpec draws[] = {color_draw(v, Mat4f::identity(), with_planes({{1, 0, 0, 0}}))};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize,
                            coverage_region({ref_tri({{{0.25, -0.5}, {0.75, -0.5}, {0.5, 0.5}}})})));
  EXPECT_EQ(r.stats.primitives_clipped, 0u);
  EXPECT_EQ(r.stats.primitives_culled, 1u);
}

// ---- Lines ------------------------------------------------------------------------------

// Exactly the pixels (x, y) with x in [x0, x1) on row y are red.
Region row_run(int y, int x0, int x1) {
  return [=](double px, double py) { return int(py) == y && int(px) >= x0 && int(px) < x1; };
}

TEST(ClipRender, LineCrossingTheNearPlaneStopsThere) {
  Device dev = make_device();
  for (float z_end : {-3.0f, 3.0f}) {
    SCOPED_TRACE(z_end < 0 ? "near plane" : "far plane");
    // From (-0.5, 0.2, 0) to (0.5, 0.2, z_end): the plane z = -+1 is met a
    // third of the way, at x = -1/6 (window 26.67). The line runs on window
    // row y = 25.6, so x-major it lights row 25 from x = 16 to 26.
    std::vector<float> v;
    push(v, -0.5f, 0.2f, 0.0f, 1.0f);
    push(v, 0.5f, 0.2f, z_end, 1.0f);
    PipelineDesc pd;
    pd.topology = Topology::kLineList;
    const DrawSpec draws[] = {color_draw(v, Mat4f::identity(), pd)};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, row_run(25, 16, 27)));
    EXPECT_EQ(r.stats.primitives_clipped, 1u);
  }
}

TEST(ClipRender, LinePassingBehindTheEyeDrawsOnlyTheInFrontPart) {
  Device dev = make_device();
  // Camera at the origin looking down -z, 90 degrees, near 0.5. The line
  // from (0.1, -1, -4) to (-0.1, -1, 4) passes through (0, -1, 0) on the
  // eye plane, so its in-front part projects to the constant x = 0.025 NDC
  // (window 32.8: column 32) from y = -0.25 NDC (window 40) down past the
  // bottom. Dividing the behind part by its negative w would draw it from
  // window y 24 upwards instead.
  const Mat4f mvp = perspective(radians(90), 1.0f, 0.5f, 100.0f);
  std::vector<float> v;
  push(v, 0.1f, -1.0f, -4.0f, 1.0f);
  push(v, -0.1f, -1.0f, 4.0f, 1.0f);
  PipelineDesc pd;
  pd.topology = Topology::kLineList;
  const DrawSpec draws[] = {color_draw(v, mvp, pd)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_matches(r.color[0], kSize, kSize,
                            [](double x, double y) { return int(x) == 32 && y > 40; }));
  EXPECT_EQ(r.stats.primitives_clipped, 1u);
}

TEST(ClipRender, LineCutByUserPlane) {
  Device dev = make_device();
  // Window row y = 20.5 from x = 3.25 to 60.25 lights pixels 3..59 of row
  // 20; the plane x >= 0 (window x >= 32) keeps 32..59.
  std::vector<float> v;
  push(v, 3.25f, 20.5f, 0.0f, 1.0f);
  push(v, 60.25f, 20.5f, 0.0f, 1.0f);
  for (bool clipped : {false, true}) {
    SCOPED_TRACE(clipped ? "with the plane" : "without");
    const PipelineDesc pd = clipped ? with_planes({{1, 0, 0, 0}}, Topology::kLineList)
                                    : with_planes({}, Topology::kLineList);
    const DrawSpec draws[] = {color_draw(v, window_to_clip(kSize, kSize), pd)};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_TRUE(image_matches(r.color[0], kSize, kSize, row_run(20, clipped ? 32 : 3, 60)));
    EXPECT_EQ(r.stats.primitives_clipped, clipped ? 1u : 0u);
  }
}

TEST(ClipRender, LineEntirelyOutsideAUserPlaneIsCulled) {
  Device dev = make_device();
  std::vector<float> v;
  push(v, 3.25f, 20.5f, 0.0f, 1.0f);
  push(v, 30.25f, 40.5f, 0.0f, 1.0f);
  const DrawSpec draws[] = {
      color_draw(v, window_to_clip(kSize, kSize), with_planes({{1, 0, 0, 0}}, Topology::kLineList))};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_EQ(count_color(r.color[0], kSize, kSize, kClear), size_t(kSize) * kSize);
  EXPECT_EQ(r.stats.primitives_culled, 1u);
}

}  // namespace
}  // namespace tessera::test
