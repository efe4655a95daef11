// Unit and property tests of stage 5, clip (src/clip/clipper.cpp): hand-worked
// triangles and lines against each kind of plane, bit-identical vertices on
// shared edges, the guard band in window coordinates, NaN outcodes, the SIMD
// outcodes against the scalar ones, and seeded random triangles checked
// against a double-precision Sutherland-Hodgman.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <vector>

#include "clip/clipper.hpp"
#include "clip/outcode_simd.hpp"
#include "core/simd_targets.hpp"
#include "support/rng.hpp"

namespace tessera::detail {
namespace {

constexpr int kStride = 7;  // posClip and three varyings
using Vertex = std::array<float, kStride>;

constexpr uint32_t kFixedBits = (1u << kClipFirstUser) - 1;

struct ViewportRect {
  float x, y, width, height;
};

uint32_t all_planes(const ClipPlanes& planes) { return (1u << planes.count) - 1; }

uint32_t mask_of(const ClipPlanes& planes, std::initializer_list<const float*> verts) {
  uint32_t mask = 0;
  for (const float* v : verts) mask |= clip_outcode(v, planes);
  return mask;
}

// Window coordinates as setup computes them: divide, viewport, snap to 1/256.
float snap(float v) { return std::nearbyint(v * 256.0f) / 256.0f; }
float window_x(const float* pos, const ViewportRect& vp) {
  return snap(vp.x + (pos[0] / pos[3] + 1.0f) * 0.5f * vp.width);
}
float window_y(const float* pos, const ViewportRect& vp) {
  return snap(vp.y + (1.0f - pos[1] / pos[3]) * 0.5f * vp.height);
}

// SplitMix64, so that a seed gives the same triangles with every standard library.
struct Rng {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1.0p-53; }
  float uniformf(float lo, float hi) { return float(uniform(lo, hi)); }
  bool coin() { return next() & 1; }
};

void expect_vertex_eq(const float* actual, const Vertex& expected, int index) {
  for (int k = 0; k < kStride; ++k) {
    EXPECT_EQ(actual[k], expected[k]) << "vertex " << index << " component " << k;
  }
}

// Twice the signed area of the polygon's projection x/w, y/w.
double signed_area_ndc(const float* verts, int n, int stride) {
  double area = 0;
  for (int j = 0; j < n; ++j) {
    const float* p = verts + j * stride;
    const float* q = verts + ((j + 1) % n) * stride;
    area += double(p[0] / p[3]) * (q[1] / q[3]) - double(q[0] / q[3]) * (p[1] / p[3]);
  }
  return area;
}

TEST(ClipPlanesTest, CountsUserPlanesAndClampsExtra) {
  float user[10][4];
  for (int i = 0; i < 10; ++i) {
    user[i][0] = float(i);
    user[i][1] = 1;
    user[i][2] = 2;
    user[i][3] = 3;
  }
  EXPECT_EQ(make_clip_planes(0, 0, 64, 64, nullptr, 0).count, int(kClipFirstUser));
  const ClipPlanes three = make_clip_planes(0, 0, 64, 64, user, 3);
  EXPECT_EQ(three.count, int(kClipFirstUser) + 3);
  EXPECT_EQ(three.planes[kClipFirstUser + 2].a, 2.0f);
  EXPECT_EQ(three.planes[kClipFirstUser + 2].d, 3.0f);
  const ClipPlanes clamped = make_clip_planes(0, 0, 64, 64, user, 10);
  EXPECT_EQ(clamped.count, kMaxClipPlanes);
  EXPECT_EQ(clamped.planes[kMaxClipPlanes - 1].a, 7.0f);
}

// A point exactly on each guard plane lands a few pixels inside the band.
TEST(ClipPlanesTest, GuardPlanesSitJustInsideTheBand) {
  const ViewportRect viewports[] = {{0, 0, 1920, 1080},
                                    {100, 50, 640, 480},
                                    {0, 0, 1, 1},
                                    {0, 0, 16384, 16384},
                                    {-2000, 3000, 800, 600}};
  for (const ViewportRect& vp : viewports) {
    SCOPED_TRACE(testing::Message()
                 << "viewport " << vp.x << "," << vp.y << " " << vp.width << "x" << vp.height);
    const ClipPlanes planes = make_clip_planes(vp.x, vp.y, vp.width, vp.height, nullptr, 0);
    const float w = 2.0f;
    // Each guard plane is s * x + g * w >= 0, so x = -g * w / s is on it.
    const ClipPlane& left = planes.planes[kClipGuardLeft];
    const ClipPlane& right = planes.planes[kClipGuardRight];
    const ClipPlane& top = planes.planes[kClipGuardTop];
    const ClipPlane& bottom = planes.planes[kClipGuardBottom];
    const float on_left[4] = {-left.d * w / left.a, 0, 0, w};
    const float on_right[4] = {-right.d * w / right.a, 0, 0, w};
    const float on_top[4] = {0, -top.d * w / top.b, 0, w};
    const float on_bottom[4] = {0, -bottom.d * w / bottom.b, 0, w};
    EXPECT_GE(window_x(on_left, vp), -kGuardBand);
    EXPECT_LE(window_x(on_left, vp), -kGuardBand + 8);
    EXPECT_LE(window_x(on_right, vp), kGuardBand - 1);
    EXPECT_GE(window_x(on_right, vp), kGuardBand - 1 - 8);
    EXPECT_GE(window_y(on_top, vp), -kGuardBand);
    EXPECT_LE(window_y(on_top, vp), -kGuardBand + 8);
    EXPECT_LE(window_y(on_bottom, vp), kGuardBand - 1);
    EXPECT_GE(window_y(on_bottom, vp), kGuardBand - 1 - 8);
  }
}

TEST(ClipOutcodeTest, EachPlaneSetsItsBit) {
  const float user[1][4] = {{1, 0, 0, 0}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 1);
  auto code = [&](float x, float y, float z, float w) {
    const float pos[4] = {x, y, z, w};
    return clip_outcode(pos, planes);
  };
  EXPECT_EQ(code(0.5f, 0, 0, 1), 0u);
  EXPECT_EQ(code(0.5f, 0, -2, 1), 1u << kClipNear);
  EXPECT_EQ(code(0.5f, 0, 2, 1), 1u << kClipFar);
  EXPECT_EQ(code(0, 0, 0, 1e-7f), 1u << kClipW);
  EXPECT_EQ(code(-1e6f, 0, 0, 1), (1u << kClipGuardLeft) | (1u << kClipFirstUser));
  EXPECT_EQ(code(1e6f, 0, 0, 1), 1u << kClipGuardRight);
  EXPECT_EQ(code(0.5f, 1e6f, 0, 1), 1u << kClipGuardTop);  // +y is up, row 0 is the top
  EXPECT_EQ(code(0.5f, -1e6f, 0, 1), 1u << kClipGuardBottom);
  EXPECT_EQ(code(-0.5f, 0, 0, 1), 1u << kClipFirstUser);
  EXPECT_EQ(code(0, 0, -1, 1), 0u) << "on the near plane and the user plane is inside";
}

TEST(ClipOutcodeTest, NaNAndInfinityAreOutsideEveryPlane) {
  const float user[2][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 2);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 4; ++k) {
    float pos[4] = {0.1f, 0.1f, 0.1f, 1};
    pos[k] = nan;
    EXPECT_EQ(clip_outcode(pos, planes), (1u << (kClipFirstUser + 2)) - 1) << "NaN in " << k;
    pos[k] = inf;
    EXPECT_EQ(clip_outcode(pos, planes), (1u << (kClipFirstUser + 2)) - 1) << "inf in " << k;
  }
  const Vertex good{0.1f, 0.1f, 0, 1, 0, 0, 0};
  Vertex bad = good;
  bad[3] = nan;
  std::vector<float> out(kMaxClipVertices * kStride);
  EXPECT_EQ(clip_triangle(good.data(), bad.data(), good.data(), kStride, planes, all_planes(planes),
                          out.data()),
            0);
  EXPECT_FALSE(clip_line(bad.data(), good.data(), kStride, planes, all_planes(planes), out.data(),
                         out.data() + kStride));
}

TEST(ClipTriangleTest, InsideTriangleIsUnchanged) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  const Vertex v0{-0.5f, -0.5f, 0.25f, 1, 1, 2, 3};
  const Vertex v1{0.5f, -0.5f, -0.9f, 1, 4, 5, 6};
  const Vertex v2{0, 0.75f, 0.9f, 2, 7, 8, 9};
  ASSERT_EQ(mask_of(planes, {v0.data(), v1.data(), v2.data()}), 0u);
  std::vector<float> out(kMaxClipVertices * kStride);
  ASSERT_EQ(clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, all_planes(planes),
                          out.data()),
            3);
  EXPECT_EQ(std::memcmp(out.data(), v0.data(), sizeof v0), 0);
  EXPECT_EQ(std::memcmp(out.data() + kStride, v1.data(), sizeof v1), 0);
  EXPECT_EQ(std::memcmp(out.data() + 2 * kStride, v2.data(), sizeof v2), 0);
}

TEST(ClipTriangleTest, TriangleOutsideOnePlaneIsEmpty) {
  const float user[1][4] = {{1, 0, 0, 0}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 1);
  std::vector<float> out(kMaxClipVertices * kStride);
  struct Case {
    const char* name;
    Vertex v0, v1, v2;
  };
  const Case cases[] = {
      {"near", {0, 0, -2, 1}, {0.5f, 0, -3, 1}, {0, 0.5f, -1.5f, 1}},
      {"far", {0, 0, 2, 1}, {0.5f, 0, 3, 1}, {0, 0.5f, 1.5f, 1}},
      {"behind the eye", {0, 0, 0, -1}, {0.5f, 0, 0, -2}, {0, 0.5f, 0, -1}},
      {"user x >= 0", {-0.1f, 0, 0, 1}, {-0.5f, 0, 0, 1}, {-0.2f, 0.5f, 0, 1}},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(clip_triangle(c.v0.data(), c.v1.data(), c.v2.data(), kStride, planes,
                            all_planes(planes), out.data()),
              0)
        << c.name;
  }
}

// v0 is behind the near plane (z + w = -3), v1 and v2 in front (z + w = 1), so
// both cut edges meet the plane at t = 1 / (1 + 3) = 0.25 from the inside end.
TEST(ClipTriangleTest, NearPlaneGivesHandComputedVertices) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  const Vertex v0{0, 0, -4, 1, 10, 0, 7};
  const Vertex v1{1, 0, 0, 1, 20, 4, 7};
  const Vertex v2{0, 1, 0, 1, 30, 8, 7};
  const uint32_t mask = mask_of(planes, {v0.data(), v1.data(), v2.data()});
  ASSERT_EQ(mask, 1u << kClipNear);
  std::vector<float> out(kMaxClipVertices * kStride);
  ASSERT_EQ(clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, mask, out.data()), 4);
  expect_vertex_eq(&out[0], {0.75f, 0, -1, 1, 17.5f, 3, 7}, 0);
  expect_vertex_eq(&out[kStride], v1, 1);
  expect_vertex_eq(&out[2 * kStride], v2, 2);
  expect_vertex_eq(&out[3 * kStride], {0, 0.75f, -1, 1, 25, 6, 7}, 3);
  const float in[3 * kStride] = {0, 0, -4, 1, 10, 0, 7, 1, 0, 0, 1, 20, 4, 7, 0, 1, 0, 1, 30, 8, 7};
  EXPECT_GT(signed_area_ndc(in, 3, kStride) * signed_area_ndc(out.data(), 4, kStride), 0)
      << "winding must be kept";
}

// A vertex on the plane (d = 0) is inside and makes no second, equal vertex.
TEST(ClipTriangleTest, VertexOnThePlaneIsKeptOnce) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  const Vertex v0{0, 0, -1, 1, 0, 0, 0};  // z + w = 0
  const Vertex v1{1, 0, -4, 1, 4, 0, 0};  // z + w = -3
  const Vertex v2{0, 1, 0, 1, 0, 4, 0};   // z + w = 1: t = 0.25 towards v1
  std::vector<float> out(kMaxClipVertices * kStride);
  ASSERT_EQ(
      clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, 1u << kClipNear, out.data()),
      3);
  expect_vertex_eq(&out[0], v0, 0);
  expect_vertex_eq(&out[kStride], {0.25f, 0.75f, -1, 1, 1, 3, 0}, 1);
  expect_vertex_eq(&out[2 * kStride], v2, 2);
}

// With the widest vertex every component, the last varying included, is cut.
TEST(ClipTriangleTest, WidestVertexInterpolatesEveryComponent) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  std::vector<float> v0(kMaxClipStride), v1(kMaxClipStride), v2(kMaxClipStride);
  const float pos[3][4] = {{0, 0, -4, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}};
  for (int k = 0; k < 4; ++k) {
    v0[k] = pos[0][k];
    v1[k] = pos[1][k];
    v2[k] = pos[2][k];
  }
  for (int k = 4; k < kMaxClipStride; ++k) {
    v0[k] = float(4 * k);
    v1[k] = 0;
    v2[k] = float(k);
  }
  std::vector<float> out(kMaxClipVertices * kMaxClipStride);
  ASSERT_EQ(clip_triangle(v0.data(), v1.data(), v2.data(), kMaxClipStride, planes, 1u << kClipNear,
                          out.data()),
            4);
  for (int k = 4; k < kMaxClipStride; ++k) {
    EXPECT_EQ(out[k], float(k)) << "component " << k;                        // 0 + 0.25 * 4k
    EXPECT_EQ(out[3 * kMaxClipStride + k], float(k) + 0.25f * float(3 * k))  // k + 0.25 * 3k
        << "component " << k;
  }
}

TEST(ClipTriangleTest, VertexBehindTheEyeIsCutAtPositiveW) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  const Vertex v0{0, 0, 0, -1, 0, 0, 0};
  const Vertex v1{1, 0, 0, 1, 2, 0, 0};
  const Vertex v2{0, 1, 0, 1, 0, 2, 0};
  std::vector<float> out(kMaxClipVertices * kStride);

  // The w plane alone: the cuts sit at w = epsilon, halfway along each edge.
  ASSERT_EQ(
      clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, 1u << kClipW, out.data()), 4);
  const float* a = &out[0];
  const float* d = &out[3 * kStride];
  EXPECT_GT(a[3], 0.0f);
  EXPECT_LT(a[3], 1e-5f);
  EXPECT_NEAR(a[0], 0.5f, 1e-5f);
  EXPECT_NEAR(a[4], 1.0f, 1e-5f);  // varying halfway between 0 and 2
  EXPECT_GT(d[3], 0.0f);
  EXPECT_LT(d[3], 1e-5f);
  EXPECT_NEAR(d[1], 0.5f, 1e-5f);
  EXPECT_NEAR(d[5], 1.0f, 1e-5f);
  expect_vertex_eq(&out[kStride], v1, 1);
  expect_vertex_eq(&out[2 * kStride], v2, 2);

  // Every plane the outcodes ask for: what is left has w > 0 and is in the band.
  const uint32_t mask = mask_of(planes, {v0.data(), v1.data(), v2.data()});
  EXPECT_TRUE(mask & (1u << kClipW));
  const int n = clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, mask, out.data());
  ASSERT_GE(n, 3);
  const ViewportRect vp{0, 0, 640, 480};
  for (int j = 0; j < n; ++j) {
    const float* v = &out[j * kStride];
    EXPECT_GT(v[3], 0.0f) << "vertex " << j;
    EXPECT_EQ(clip_outcode(v, planes), 0u) << "vertex " << j;
    EXPECT_GE(window_x(v, vp), -kGuardBand);
    EXPECT_LE(window_x(v, vp), kGuardBand - 1);
    EXPECT_GE(window_y(v, vp), -kGuardBand);
    EXPECT_LE(window_y(v, vp), kGuardBand - 1);
  }
}

// Triangles (P, Q, R) and (Q, P, S) walk edge PQ in opposite directions; the
// vertices they make on it must be the same bits.
TEST(ClipTriangleTest, SharedEdgeGivesBitIdenticalVertices) {
  constexpr int kShareStride = 4 + 8;
  const float user[1][4] = {{1, 0, 0, 0}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 1);
  for (uint64_t seed = 1; seed <= 2000; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    Rng rng{seed};
    const bool with_user = seed % 2 == 0;  // also cut PQ by x >= 0 after the near plane
    auto random_vertex = [&](bool behind_near, float x_lo, float x_hi) {
      std::array<float, kShareStride> v;
      const float w = rng.uniformf(0.5f, 2);
      v[0] = rng.uniformf(x_lo, x_hi) * w;
      v[1] = rng.uniformf(-0.8f, 0.8f) * w;
      v[2] = behind_near ? rng.uniformf(-3, -1.2f) * w : rng.uniformf(-0.8f, 0.8f) * w;
      v[3] = w;
      for (int k = 4; k < kShareStride; ++k) v[k] = rng.uniformf(-10, 10);
      return v;
    };
    const auto p = random_vertex(true, with_user ? -0.8f : 0.1f, with_user ? -0.1f : 0.8f);
    const auto q = random_vertex(false, 0.1f, 0.8f);
    const auto r = random_vertex(false, 0.1f, 0.8f);
    const auto s = random_vertex(false, 0.1f, 0.8f);
    const uint32_t mask = (1u << kClipNear) | (with_user ? 1u << kClipFirstUser : 0u);
    float out_a[kMaxClipVertices * kShareStride];
    float out_b[kMaxClipVertices * kShareStride];
    const int na = clip_triangle(p.data(), q.data(), r.data(), kShareStride, planes, mask, out_a);
    const int nb = clip_triangle(q.data(), p.data(), s.data(), kShareStride, planes, mask, out_b);
    ASSERT_GE(na, 3);
    ASSERT_GE(nb, 3);
    // R and S are far apart, so only Q and the new vertex on PQ appear in both.
    int shared = 0;
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nb; ++j) {
        const float* va = out_a + i * kShareStride;
        const float* vb = out_b + j * kShareStride;
        double dist = 0;
        for (int k = 0; k < 4; ++k) dist += std::fabs(double(va[k]) - vb[k]);
        if (dist > 1e-4) continue;
        ++shared;
        EXPECT_EQ(std::memcmp(va, vb, sizeof(float) * kShareStride), 0)
            << "vertex " << i << " of (P, Q, R) and " << j << " of (Q, P, S)";
      }
    }
    EXPECT_EQ(shared, 2);
  }
}

TEST(ClipTriangleTest, UserPlaneKeepsTheHalfSpace) {
  const float user[1][4] = {{1, 0, 0, 0}};  // x >= 0
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 1);
  // x goes -1 -> 3 on edge v0 v1 (cut at t = 0.75 from v1) and 3 -> -1 on v1 v2.
  const Vertex v0{-1, -0.5f, 0, 1, 0, 0, 0};
  const Vertex v1{3, 0, 0, 1, 8, 0, 0};
  const Vertex v2{-1, 0.5f, 0, 1, 0, 8, 0};
  const uint32_t mask = mask_of(planes, {v0.data(), v1.data(), v2.data()});
  ASSERT_EQ(mask, 1u << kClipFirstUser);
  std::vector<float> out(kMaxClipVertices * kStride);
  ASSERT_EQ(clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, mask, out.data()), 3);
  expect_vertex_eq(&out[0], {0, -0.375f, 0, 1, 2, 0, 0}, 0);
  expect_vertex_eq(&out[kStride], v1, 1);
  expect_vertex_eq(&out[2 * kStride], {0, 0.375f, 0, 1, 2, 6, 0}, 2);
}

// Eight user planes |x|, |y| <= w / 2 and |x +- y| <= 0.6 w cut a big triangle
// down to the octagon with corners (+-0.5, +-0.1) and (+-0.1, +-0.5).
TEST(ClipTriangleTest, EightUserPlanesGiveTheOctagon) {
  const float user[8][4] = {{1, 0, 0, 0.5f}, {-1, 0, 0, 0.5f},  {0, 1, 0, 0.5f},  {0, -1, 0, 0.5f},
                            {1, 1, 0, 0.6f}, {-1, -1, 0, 0.6f}, {1, -1, 0, 0.6f}, {-1, 1, 0, 0.6f}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 8);
  ASSERT_EQ(planes.count, kMaxClipPlanes);
  const Vertex v0{-3, -3, 0, 1, 0, 0, 0};
  const Vertex v1{3, -3, 0, 1, 0, 0, 0};
  const Vertex v2{0, 3, 0, 1, 0, 0, 0};
  const uint32_t mask = mask_of(planes, {v0.data(), v1.data(), v2.data()});
  ASSERT_EQ(mask, all_planes(planes) & ~kFixedBits);
  std::vector<float> out(kMaxClipVertices * kStride);
  const int n = clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, mask, out.data());
  ASSERT_EQ(n, 8);
  const float corners[8][2] = {{0.5f, 0.1f}, {0.5f, -0.1f}, {-0.5f, 0.1f}, {-0.5f, -0.1f},
                               {0.1f, 0.5f}, {-0.1f, 0.5f}, {0.1f, -0.5f}, {-0.1f, -0.5f}};
  for (const auto& c : corners) {
    bool found = false;
    for (int j = 0; j < n; ++j) {
      found |= std::fabs(out[j * kStride] - c[0]) < 1e-6f &&
               std::fabs(out[j * kStride + 1] - c[1]) < 1e-6f;
    }
    EXPECT_TRUE(found) << "corner " << c[0] << ", " << c[1];
  }
  for (int j = 0; j < n; ++j) {
    for (int i = kClipFirstUser; i < planes.count; ++i) {
      const ClipPlane& pl = planes.planes[i];
      const float* v = &out[j * kStride];
      EXPECT_GE(pl.a * v[0] + pl.b * v[1] + pl.c * v[2] + pl.d * v[3], -1e-6f);
    }
  }
  EXPECT_GT(signed_area_ndc(out.data(), n, kStride), 0) << "winding must be kept";
}

// A vertex at 1e30 is cut by the guard band planes, and what is left maps to
// window coordinates inside [-32768, 32767], reaching the edge of the band.
TEST(ClipTriangleTest, HugeCoordinateIsCutToTheGuardBand) {
  const ViewportRect viewports[] = {{0, 0, 1920, 1080},
                                    {100, 50, 640, 480},
                                    {0, 0, 1, 1},
                                    {0, 0, 16384, 16384},
                                    {-2000, 3000, 800, 600}};
  // The far vertex (at w = 1) and the window edge the cut must reach: x, y,
  // or, going diagonally, whichever of the two the band meets first.
  enum Reach { kX, kY, kEither };
  struct Case {
    float x, y;
    float edge_x, edge_y;
    Reach reach;
  };
  const Case cases[] = {{1e30f, 0, kGuardBand - 1, 0, kX},
                        {-1e30f, 0, -kGuardBand, 0, kX},
                        {0, 1e30f, 0, -kGuardBand, kY},
                        {0, -1e30f, 0, kGuardBand - 1, kY},
                        {1e30f, -1e30f, kGuardBand - 1, kGuardBand - 1, kEither}};
  for (const ViewportRect& vp : viewports) {
    const ClipPlanes planes = make_clip_planes(vp.x, vp.y, vp.width, vp.height, nullptr, 0);
    for (const Case& c : cases) {
      SCOPED_TRACE(testing::Message() << "viewport " << vp.x << "," << vp.y << " " << vp.width
                                      << "x" << vp.height << ", far vertex " << c.x << ", " << c.y);
      const Vertex v0{c.x, c.y, 0, 1, 1, 0, 0};
      const Vertex v1{-0.5f, 0.5f, 0, 1, 0, 1, 0};
      const Vertex v2{0.5f, 0.5f, 0, 1, 0, 0, 1};
      const uint32_t mask = mask_of(planes, {v0.data(), v1.data(), v2.data()});
      std::vector<float> out(kMaxClipVertices * kStride);
      const int n =
          clip_triangle(v0.data(), v1.data(), v2.data(), kStride, planes, mask, out.data());
      ASSERT_GE(n, 3);
      float min_x = 1e9f, max_x = -1e9f, min_y = 1e9f, max_y = -1e9f;
      for (int j = 0; j < n; ++j) {
        const float xw = window_x(&out[j * kStride], vp);
        const float yw = window_y(&out[j * kStride], vp);
        EXPECT_GE(xw, -kGuardBand) << "vertex " << j;
        EXPECT_LE(xw, kGuardBand - 1) << "vertex " << j;
        EXPECT_GE(yw, -kGuardBand) << "vertex " << j;
        EXPECT_LE(yw, kGuardBand - 1) << "vertex " << j;
        min_x = std::min(min_x, xw);
        max_x = std::max(max_x, xw);
        min_y = std::min(min_y, yw);
        max_y = std::max(max_y, yw);
      }
      const bool reached_x = c.edge_x > 0 ? max_x >= c.edge_x - 8 : min_x <= c.edge_x + 8;
      const bool reached_y = c.edge_y > 0 ? max_y >= c.edge_y - 8 : min_y <= c.edge_y + 8;
      const bool reached = c.reach == kX   ? reached_x
                           : c.reach == kY ? reached_y
                                           : reached_x || reached_y;
      EXPECT_TRUE(reached) << "x from " << min_x << " to " << max_x << ", y from " << min_y
                           << " to " << max_y;
    }
  }
}

TEST(ClipLineTest, InsideSegmentIsUnchanged) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  const Vertex a{0, 0, 0, 1, 1, 2, 3};
  const Vertex b{0.5f, -0.5f, 0.5f, 1, 4, 5, 6};
  Vertex oa{}, ob{};
  ASSERT_TRUE(
      clip_line(a.data(), b.data(), kStride, planes, all_planes(planes), oa.data(), ob.data()));
  EXPECT_EQ(oa, a);
  EXPECT_EQ(ob, b);
}

TEST(ClipLineTest, OutsideSegmentIsRejected) {
  const float user[1][4] = {{1, 0, 0, 0}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 1);
  Vertex oa{}, ob{};
  const Vertex a{0, 0, -2, 1, 0, 0, 0};
  const Vertex b{0.5f, 0, -3, 1, 0, 0, 0};
  EXPECT_FALSE(
      clip_line(a.data(), b.data(), kStride, planes, all_planes(planes), oa.data(), ob.data()));
  const Vertex c{-0.5f, 0, 0, 1, 0, 0, 0};
  const Vertex d{-0.1f, 0.5f, 0, 1, 0, 0, 0};
  EXPECT_FALSE(
      clip_line(c.data(), d.data(), kStride, planes, all_planes(planes), oa.data(), ob.data()));
  // Each end outside a different plane: the near cut leaves an end outside x >= 0.
  const Vertex e{0.5f, 0, -3, 1, 0, 0, 0};
  const Vertex f{-0.5f, 0, 0.5f, 1, 0, 0, 0};
  EXPECT_FALSE(
      clip_line(e.data(), f.data(), kStride, planes, all_planes(planes), oa.data(), ob.data()));
}

TEST(ClipLineTest, NearPlaneCutInEitherDirection) {
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, nullptr, 0);
  const Vertex a{0, 0, -4, 1, 10, 0, 7};
  const Vertex b{1, 0, 0, 1, 20, 4, 7};
  const Vertex cut{0.75f, 0, -1, 1, 17.5f, 3, 7};  // t = 0.25 from b, as in the triangle test
  Vertex oa{}, ob{};
  ASSERT_TRUE(
      clip_line(a.data(), b.data(), kStride, planes, all_planes(planes), oa.data(), ob.data()));
  EXPECT_EQ(oa, cut);
  EXPECT_EQ(ob, b);
  Vertex ra{}, rb{};
  ASSERT_TRUE(
      clip_line(b.data(), a.data(), kStride, planes, all_planes(planes), ra.data(), rb.data()));
  EXPECT_EQ(ra, b);
  EXPECT_EQ(std::memcmp(rb.data(), oa.data(), sizeof rb), 0);
}

TEST(ClipLineTest, UserPlaneCut) {
  const float user[1][4] = {{1, 0, 0, 0}};
  const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, 1);
  const Vertex a{-1, 0, 0, 1, 0, 0, 0};
  const Vertex b{3, 1, 0, 1, 8, 0, 0};  // d = 3 at b, -1 at a: t = 0.75 from b
  Vertex oa{}, ob{};
  ASSERT_TRUE(
      clip_line(a.data(), b.data(), kStride, planes, 1u << kClipFirstUser, oa.data(), ob.data()));
  EXPECT_EQ(oa, (Vertex{0, 0.25f, 0, 1, 2, 0, 0}));
  EXPECT_EQ(ob, b);
}

// Double-precision Sutherland-Hodgman with the same rules (on the plane is
// inside, cuts stepped from the inside end), for the property test.
using RefPolygon = std::vector<std::vector<double>>;

double ref_distance(const ClipPlanes& planes, int i, const std::vector<double>& v) {
  const ClipPlane& p = planes.planes[i];
  const double d =
      double(p.a) * v[0] + double(p.b) * v[1] + double(p.c) * v[2] + double(p.d) * v[3];
  return i == kClipW ? d - 1e-6 : d;  // the w plane's epsilon only matters near w = 0
}

RefPolygon reference_clip(RefPolygon poly, const ClipPlanes& planes, uint32_t mask) {
  for (int i = 0; i < planes.count && poly.size() >= 3; ++i) {
    if (!(mask & (1u << i))) continue;
    RefPolygon next;
    const size_t n = poly.size();
    for (size_t j = 0; j < n; ++j) {
      const auto& cur = poly[j];
      const auto& nxt = poly[(j + 1) % n];
      const double dc = ref_distance(planes, i, cur);
      const double dn = ref_distance(planes, i, nxt);
      if (dc >= 0) next.push_back(cur);
      if ((dc > 0 && dn < 0) || (dc < 0 && dn > 0)) {
        const auto& in = dc > 0 ? cur : nxt;
        const auto& out = dc > 0 ? nxt : cur;
        const double din = dc > 0 ? dc : dn;
        const double dout = dc > 0 ? dn : dc;
        const double t = din / (din - dout);
        std::vector<double> v(in.size());
        for (size_t k = 0; k < v.size(); ++k) v[k] = in[k] + t * (out[k] - in[k]);
        next.push_back(v);
      }
    }
    poly = std::move(next);
  }
  if (poly.size() < 3) poly.clear();
  return poly;
}

// Drops vertices within `tol` of the previous one, so that slivers that float
// and double rounding resolve differently do not count as a difference.
RefPolygon merge_close(const RefPolygon& poly, double tol) {
  auto close = [tol](const std::vector<double>& u, const std::vector<double>& v) {
    for (size_t k = 0; k < 4; ++k) {
      if (std::fabs(u[k] - v[k]) > tol) return false;
    }
    return true;
  };
  RefPolygon merged;
  for (const auto& v : poly) {
    if (merged.empty() || !close(merged.back(), v)) merged.push_back(v);
  }
  while (merged.size() > 1 && close(merged.back(), merged.front())) merged.pop_back();
  return merged;
}

// Random triangles against viewports whose guard band is pushed next to the
// view volume (so guard planes cut ordinary triangles) and random user planes,
// compared with the double reference. Tolerance 1e-4: inputs are at most 8 in
// magnitude, and each of up to 15 cuts adds a few float ulps (about 1e-6).
TEST(ClipPropertyTest, MatchesDoublePrecisionReference) {
  const ViewportRect viewports[] = {
      {32000, -32500, 1000, 1000}, {-33000, 32000, 1000, 1000}, {0, 0, 1920, 1080}};
  constexpr double kTol = 1e-4;
  int nonempty = 0;
  for (uint64_t seed = 1; seed <= 3000; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    Rng rng{seed};
    const ViewportRect& vp = viewports[rng.next() % 3];
    float user[8][4];
    for (auto& u : user) {
      u[0] = rng.uniformf(-1, 1);
      u[1] = rng.uniformf(-1, 1);
      u[2] = rng.uniformf(-1, 1);
      u[3] = rng.uniformf(0.3f, 1.5f);  // keeps the view volume's centre
    }
    const uint32_t user_count = uint32_t(rng.next() % 9);
    const ClipPlanes planes = make_clip_planes(vp.x, vp.y, vp.width, vp.height, user, user_count);
    Vertex v[3];
    RefPolygon tri;
    for (auto& vert : v) {
      vert[3] = rng.uniformf(0.25f, 2);
      for (int k = 0; k < 3; ++k) vert[k] = rng.uniformf(-3, 3) * vert[3];
      for (int k = 4; k < kStride; ++k) vert[k] = rng.uniformf(-1, 1);
      tri.emplace_back(vert.begin(), vert.end());
    }
    const uint32_t mask = mask_of(planes, {v[0].data(), v[1].data(), v[2].data()});
    std::vector<float> out(kMaxClipVertices * kStride);
    const int n =
        clip_triangle(v[0].data(), v[1].data(), v[2].data(), kStride, planes, mask, out.data());
    RefPolygon actual;
    for (int j = 0; j < n; ++j) actual.emplace_back(&out[j * kStride], &out[(j + 1) * kStride]);
    const RefPolygon expected = merge_close(reference_clip(tri, planes, mask), kTol);
    actual = merge_close(actual, kTol);
    ASSERT_EQ(actual.size(), expected.size());
    if (expected.empty()) continue;
    ++nonempty;
    // Same cyclic order; the reference's first vertex may have been merged.
    size_t offset = 0;
    double best = 1e300;
    for (size_t o = 0; o < actual.size(); ++o) {
      double dist = 0;
      for (int k = 0; k < 4; ++k) dist += std::fabs(actual[o][k] - expected[0][k]);
      if (dist < best) {
        best = dist;
        offset = o;
      }
    }
    for (size_t j = 0; j < expected.size(); ++j) {
      for (int k = 0; k < kStride; ++k) {
        ASSERT_NEAR(actual[(j + offset) % actual.size()][k], expected[j][k], kTol)
            << "vertex " << j << " component " << k;
      }
    }
  }
  EXPECT_GT(nonempty, 1000);
}

// Extreme triangles (coordinates up to 2^101, about 2.5e30; w near 0 or negative) against all
// 15 planes: at most kMaxClipVertices vertices, nothing written past them,
// every vertex inside the fixed planes, w > 0 and in the guard band.
TEST(ClipPropertyTest, AllPlanesKeepTheInvariants) {
  const ViewportRect viewports[] = {{0, 0, 1920, 1080},
                                    {0, 0, 1, 1},
                                    {0, 0, 16384, 16384},
                                    {32000, -32500, 1000, 1000},
                                    {-33000, 32000, 1000, 1000}};
  constexpr float kCanary = -12345.5f;
  int nonempty = 0;
  for (uint64_t seed = 1; seed <= 20000; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    Rng rng{seed};
    const ViewportRect& vp = viewports[rng.next() % 5];
    float user[8][4];
    for (auto& u : user) {
      u[0] = rng.uniformf(-1, 1);
      u[1] = rng.uniformf(-1, 1);
      u[2] = rng.uniformf(-1, 1);
      u[3] = rng.uniformf(0.3f, 1.5f);
    }
    const ClipPlanes planes = make_clip_planes(vp.x, vp.y, vp.width, vp.height, user, 8);
    auto magnitude = [&] {
      const int kind = int(rng.next() % 4);
      const float sign = rng.coin() ? 1.0f : -1.0f;
      if (kind == 0) return sign * std::ldexp(rng.uniformf(1, 2), int(rng.next() % 128) - 27);
      return rng.uniformf(-3, 3);
    };
    Vertex v[3];
    for (auto& vert : v) {
      for (int k = 0; k < 3; ++k) vert[k] = magnitude();
      const int wkind = int(rng.next() % 4);
      const float wsign = rng.coin() ? 1.0f : -1.0f;
      vert[3] = wkind == 0   ? wsign * std::ldexp(rng.uniformf(1, 2), -int(rng.next() % 24) - 8)
                : wkind == 1 ? std::ldexp(rng.uniformf(1, 2), int(rng.next() % 90) + 10)
                             : rng.uniformf(-0.5f, 3);
      for (int k = 4; k < kStride; ++k) vert[k] = rng.uniformf(-1, 1);
    }
    std::vector<float> out((kMaxClipVertices + 4) * kStride, kCanary);
    const int n = clip_triangle(v[0].data(), v[1].data(), v[2].data(), kStride, planes,
                                all_planes(planes), out.data());
    ASSERT_TRUE(n == 0 || (n >= 3 && n <= kMaxClipVertices)) << "n = " << n;
    for (size_t i = kMaxClipVertices * kStride; i < out.size(); ++i) ASSERT_EQ(out[i], kCanary);
    if (n > 0) ++nonempty;
    for (int j = 0; j < n; ++j) {
      const float* p = &out[j * kStride];
      ASSERT_EQ(clip_outcode(p, planes) & kFixedBits, 0u) << "vertex " << j;
      ASSERT_GT(p[3], 0.0f) << "vertex " << j;
      const float xw = window_x(p, vp);
      const float yw = window_y(p, vp);
      ASSERT_TRUE(xw >= -kGuardBand && xw <= kGuardBand - 1) << "vertex " << j << " x " << xw;
      ASSERT_TRUE(yw >= -kGuardBand && yw <= kGuardBand - 1) << "vertex " << j << " y " << yw;
    }
  }
  EXPECT_GT(nonempty, 2000);
}

// The SIMD outcodes give clip_outcode's bits on every target: positions
// inside, outside and exactly on planes, with w at and around the epsilon,
// non-finite ones, ragged counts, and user planes.
TEST(Clip, SimdOutcodesMatchScalar) {
  test::Rng rng(11);
  const float user[2][4] = {{1, -1, 0, 0.25f}, {0, 0.5f, 1, 0}};
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (uint32_t user_count : {0u, 2u}) {
    const ClipPlanes planes = make_clip_planes(0, 0, 640, 480, user, user_count);
    for (uint32_t count : {1u, 15u, 16u, 17u, 100u}) {
      const size_t stride = count + 16;  // a whole vector past the end, as the vertex stage leaves
      std::vector<float> pos(4 * stride, 0.0f);
      for (uint32_t i = 0; i < count; ++i) {
        float v[4];
        for (float& c : v) c = float(rng.uniform(-2.0, 2.0));
        switch (rng.range(0, 5)) {
          case 0: v[2] = v[3]; break;           // on the far plane
          case 1: v[3] = 1e-6f; break;          // on the w plane
          case 2: v[3] = rng.coin() ? 5e-7f : 2e-6f; break;
          case 3: v[rng.range(0, 3)] = rng.coin() ? (rng.coin() ? inf : -inf) : nan; break;
          case 4: v[0] = -v[3]; break;          // on a side
          default: break;
        }
        for (int c = 0; c < 4; ++c) pos[size_t(c) * stride + i] = v[c];
      }
      for (int64_t target : runnable_targets()) {
        SCOPED_TRACE(::testing::Message() << "target " << target << " count " << count << " user " << user_count);
        const OutcodesFn fn = outcodes_for(target);
        ASSERT_NE(fn, nullptr);
        std::vector<uint32_t> codes(count + 16, 0xDEADBEEFu);
        fn(pos.data(), stride, count, planes, codes.data());
        for (uint32_t i = 0; i < count; ++i) {
          const float v[4] = {pos[i], pos[stride + i], pos[2 * stride + i], pos[3 * stride + i]};
          ASSERT_EQ(codes[i], clip_outcode(v, planes)) << "vertex " << i;
        }
        EXPECT_EQ(codes[count], 0xDEADBEEFu) << "wrote past the count";
      }
    }
  }
}

}  // namespace
}  // namespace tessera::detail
