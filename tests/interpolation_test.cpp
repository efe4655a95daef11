// Interpolation through the whole pipeline against the double-precision
// reference rasterizer: smooth (perspective-correct), no-perspective and
// flat varyings read back from RGBA32F targets, and screen-space derivatives
// at triangle interiors and edges. Tolerance: |error| <= 1e-5 * max|varying|
// of the triangle, on triangles of area >= 1 px.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 64;

struct ClipVertex {
  float pos[4];
  float value[4];
};

// The pipeline's own float steps from clip space to window space (divide,
// then viewport), so the reference sees the very positions that get snapped.
void to_window_float(const ClipVertex& v, float* x, float* y) {
  const float inv_w = 1.0f / v.pos[3];
  const float half = float(kSize) * 0.5f;
  *x = v.pos[0] * inv_w * half + half;
  *y = v.pos[1] * inv_w * -half + half;
}

TEST(Interpolation, MatchesDoubleReferenceForEveryMode) {
  auto device = Device::create({.threads = 2});
  ASSERT_TRUE(device.ok()) << device.error().message;
  const uint32_t seed = 20261213;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ndc(-1.2f, 1.2f), wdist(0.5f, 5.0f), vdist(-100.0f, 100.0f);
  int checked_pixels = 0, triangles = 0;
  for (int iter = 0; iter < 150; ++iter) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " triangle " + std::to_string(iter));
    ClipVertex v[3];
    for (auto& cv : v) {
      const float w = wdist(rng);
      cv.pos[0] = ndc(rng) * w;
      cv.pos[1] = ndc(rng) * w;
      cv.pos[2] = 0.0f;
      cv.pos[3] = w;
      for (float& c : cv.value) c = vdist(rng);
    }
    RefTriangle ref;
    double max_abs[4] = {0, 0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      float x, y;
      to_window_float(v[k], &x, &y);
      ref.v[k] = RefVertex{x, y, 0.5, v[k].pos[3], {v[k].value[0], v[k].value[1], v[k].value[2], v[k].value[3]}};
      for (int c = 0; c < 4; ++c) max_abs[c] = std::max(max_abs[c], double(std::fabs(v[k].value[c])));
    }
    const double area = std::fabs((ref.v[1].x - ref.v[0].x) * (ref.v[2].y - ref.v[0].y) -
                                  (ref.v[2].x - ref.v[0].x) * (ref.v[1].y - ref.v[0].y)) * 0.5;
    if (area < 1.0) continue;
    ++triangles;

    DrawSpec d;
    d.program = Probe_program();
    for (const auto& cv : v) {
      d.vertices.insert(d.vertices.end(), cv.pos, cv.pos + 4);
      d.vertices.insert(d.vertices.end(), cv.value, cv.value + 4);
    }
    TargetSpec t{.width = kSize, .height = kSize, .color = Format::kRGBA32_FLOAT, .color_count = 3,
                 .clear_color = {-1e9f, -1e9f, -1e9f, -1e9f}};
    Rendered out = render(*device, t, std::span(&d, 1));
    ASSERT_EQ(out.color.size(), 3u);

    const RefInterp modes[3] = {RefInterp::Smooth, RefInterp::NoPerspective, RefInterp::Flat};
    for (int target = 0; target < 3; ++target) {
      std::vector<RefInterp> m(4, modes[target]);
      auto frags = ref_rasterize(ref, m, int(kSize), int(kSize));
      std::vector<uint8_t> covered(kSize * kSize, 0);
      for (const auto& f : frags) {
        covered[size_t(f.y) * kSize + size_t(f.x)] = 1;
        for (int c = 0; c < 4; ++c) {
          const float got = rgba32f_at(out.color[target], kSize, uint32_t(f.x), uint32_t(f.y), c);
          const double tol = 1e-5 * max_abs[c];
          ASSERT_NEAR(got, f.attrs[size_t(c)], tol)
              << "mode " << target << " pixel (" << f.x << ", " << f.y << ") channel " << c;
          if (modes[target] == RefInterp::Flat) {
            ASSERT_EQ(got, v[0].value[c]) << "flat is the provoking value";
          }
        }
        ++checked_pixels;
      }
      // Coverage agrees exactly: every pixel the reference leaves out keeps the clear value.
      for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x)
          if (!covered[y * kSize + x]) {
            ASSERT_EQ(rgba32f_at(out.color[target], kSize, x, y, 0), -1e9f) << x << "," << y;
          }
    }
  }
  EXPECT_GT(triangles, 50);
  EXPECT_GT(checked_pixels, 10000);
}

// v = 3x + 0.5y + 7 (and -2x + 4y) in window space, drawn with w = 1 so
// smooth interpolation is linear: the derivatives are the constants,
// including in quads the triangle only partly covers (helper lanes).
TEST(Derivatives, ConstantGradientHoldsAtEdges) {
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  DrawSpec d;
  d.program = Derivs_program();
  d.uniforms.mvp = window_to_clip(kSize, kSize);
  const float tri[3][2] = {{3.3f, 2.1f}, {60.7f, 9.4f}, {17.2f, 57.9f}};
  for (const auto& p : tri) {
    const float vx = 3.0f * p[0] + 0.5f * p[1] + 7.0f, vy = -2.0f * p[0] + 4.0f * p[1];
    d.vertices.insert(d.vertices.end(), {p[0], p[1], 0.0f, 1.0f, vx, vy, 0.0f, 0.0f});
  }
  TargetSpec t{.width = kSize, .height = kSize, .color = Format::kRGBA32_FLOAT,
               .clear_color = {-999, -999, -999, -999}};
  Rendered out = render(*device, t, std::span(&d, 1));
  ASSERT_EQ(out.color.size(), 1u);
  int edge_pixels = 0, pixels = 0;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      if (rgba32f_at(out.color[0], kSize, x, y, 0) == -999) continue;
      ++pixels;
      // A pixel whose quad neighbour is uncovered ran its derivative on a helper lane.
      const uint32_t nx = x ^ 1, ny = y ^ 1;
      if (rgba32f_at(out.color[0], kSize, nx, y, 0) == -999 || rgba32f_at(out.color[0], kSize, x, ny, 0) == -999)
        ++edge_pixels;
      EXPECT_NEAR(rgba32f_at(out.color[0], kSize, x, y, 0), 3.0f, 1e-3) << x << "," << y;
      EXPECT_NEAR(rgba32f_at(out.color[0], kSize, x, y, 1), 0.5f, 1e-3) << x << "," << y;
      EXPECT_NEAR(rgba32f_at(out.color[0], kSize, x, y, 2), -2.0f, 1e-3) << x << "," << y;
      EXPECT_NEAR(rgba32f_at(out.color[0], kSize, x, y, 3), 4.0f, 1e-3) << x << "," << y;
    }
  }
  EXPECT_GT(pixels, 1000);
  EXPECT_GT(edge_pixels, 50);
}

// Under perspective, dFdx is the difference to the horizontal quad
// neighbour: compare with the reference's value at both pixel centres.
TEST(Derivatives, PerspectiveMatchesNeighbourDifference) {
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  DrawSpec d;
  d.program = Derivs_program();
  const ClipVertex v[3] = {{{-0.9f, -0.9f, 0, 1.0f}, {0, 0, 0, 0}},
                           {{0.9f * 4, -0.8f * 4, 0, 4.0f}, {40, 10, 0, 0}},
                           {{-0.7f * 2, 0.95f * 2, 0, 2.0f}, {-5, 30, 0, 0}}};
  RefTriangle ref;
  for (int k = 0; k < 3; ++k) {
    d.vertices.insert(d.vertices.end(), v[k].pos, v[k].pos + 4);
    d.vertices.insert(d.vertices.end(), v[k].value, v[k].value + 4);
    float x, y;
    to_window_float(v[k], &x, &y);
    ref.v[k] = RefVertex{x, y, 0.5, v[k].pos[3], {v[k].value[0], v[k].value[1]}};
  }
  TargetSpec t{.width = kSize, .height = kSize, .color = Format::kRGBA32_FLOAT,
               .clear_color = {-999, -999, -999, -999}};
  Rendered out = render(*device, t, std::span(&d, 1));
  ASSERT_EQ(out.color.size(), 1u);
  // The reference value at any pixel centre, covered or not: interpolate
  // with barycentrics extended outside the triangle.
  auto value_at = [&](double px, double py, int c) {
    const auto& a = ref.v[0];
    const auto& b = ref.v[1];
    const auto& e = ref.v[2];
    double det = (b.x - a.x) * (e.y - a.y) - (e.x - a.x) * (b.y - a.y);
    double l1 = ((px - a.x) * (e.y - a.y) - (e.x - a.x) * (py - a.y)) / det;
    double l2 = ((b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y)) / det;
    double l0 = 1 - l1 - l2;
    double num = l0 * a.attrs[c] / a.w + l1 * b.attrs[c] / b.w + l2 * e.attrs[c] / e.w;
    double den = l0 / a.w + l1 / b.w + l2 / e.w;
    return num / den;
  };
  int pixels = 0;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      if (rgba32f_at(out.color[0], kSize, x, y, 0) == -999) continue;
      ++pixels;
      const double x0 = double(x & ~1u) + 0.5, y0 = double(y & ~1u) + 0.5;
      const double ddx = value_at(x0 + 1, y0 + (y & 1), 0) - value_at(x0, y0 + (y & 1), 0);
      const double ddy = value_at(x0 + (x & 1), y0 + 1, 0) - value_at(x0 + (x & 1), y0, 0);
      EXPECT_NEAR(rgba32f_at(out.color[0], kSize, x, y, 0), ddx, 2e-3) << x << "," << y;
      EXPECT_NEAR(rgba32f_at(out.color[0], kSize, x, y, 1), ddy, 2e-3) << x << "," << y;
    }
  }
  EXPECT_GT(pixels, 1000);
}

}  // namespace
}  // namespace tessera::test
