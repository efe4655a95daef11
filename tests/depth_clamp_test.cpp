// Depth clamp (DepthState::clamp): a quad reaching past the far plane (and
// one past the near plane) is clipped there without it and drawn whole with
// it, its depth clamped to the viewport's range, [0, 1] or narrower; depth
// at extreme values (inf - inf in the interpolants) lands on the far bound
// with the same bytes on every SIMD target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 32;

std::vector<float> quad(float z_left, float z_right) { return depth_ramp_quad(z_left, z_right); }

struct Out {
  std::vector<float> depth;
  std::vector<std::byte> color;
};

Out draw(const std::vector<float>& v, bool clamp, float min_depth = 0, float max_depth = 1,
         SimdTarget simd = SimdTarget::kBest) {
  auto dev = Device::create({.threads = 2, .simd = simd});
  EXPECT_TRUE(dev.ok());
  DrawSpec d;
  d.program = ClipColor_program();
  d.pipeline.depth = {.test = true, .write = true, .compare = Compare::kAlways, .clamp = clamp};
  d.vertices = v;
  TargetSpec t;
  t.width = t.height = kSize;
  t.depth = Format::kD32_FLOAT;
  t.viewport = {.x = 0, .y = 0, .width = kSize, .height = kSize, .min_depth = min_depth, .max_depth = max_depth};
  const DrawSpec draws[] = {d};
  const Rendered r = render(*dev, t, draws);
  Out o;
  o.depth.resize(size_t(kSize) * kSize);
  if (!r.depth.empty()) std::memcpy(o.depth.data(), r.depth.data(), r.depth.size());
  if (!r.color.empty()) o.color = r.color[0];
  return o;
}

TEST(DepthClamp, FarAndNearAreClampedInsteadOfClipped) {
  // NDC depth -2 to 2 across the target: window depth -0.5 to 1.5.
  const auto v = quad(-2.0f, 2.0f);
  const Out clipped = draw(v, false), clamped = draw(v, true);
  size_t clipped_drawn = 0;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const size_t i = size_t(y) * kSize + x;
      const double window = -0.5 + 2.0 * (x + 0.5) / kSize;
      // Clamped: every pixel drawn, depth the window depth within [0, 1].
      EXPECT_EQ(rgba8_at(clamped.color, kSize, x, y), 0xFFFFFFFFu) << x << "," << y;
      EXPECT_NEAR(clamped.depth[i], std::clamp(window, 0.0, 1.0), 1e-6) << x << "," << y;
      // Clipped: only where the window depth lies in [0, 1].
      const bool drawn = rgba8_at(clipped.color, kSize, x, y) != 0;
      clipped_drawn += drawn;
      if (window < -0.01 || window > 1.01) {
        EXPECT_FALSE(drawn) << x << "," << y;
      }
      if (window > 0.01 && window < 0.99) {
        EXPECT_TRUE(drawn) << x << "," << y;
      }
    }
  }
  EXPECT_LT(clipped_drawn, size_t(kSize) * kSize * 3 / 4);
}

TEST(DepthClamp, ClampsToANarrowViewportRange) {
  const Out o = draw(quad(-2.0f, 2.0f), true, 0.25f, 0.75f);
  for (uint32_t x = 0; x < kSize; ++x) {
    // Window depth 0.5 + 0.25 * ndc, ndc from -2 to 2, clamped to [0.25, 0.75].
    const double ndc = -2.0 + 4.0 * (x + 0.5) / kSize;
    EXPECT_NEAR(o.depth[x], std::clamp(0.5 + 0.25 * ndc, 0.25, 0.75), 1e-6) << "column " << x;
  }
}

TEST(DepthClamp, ExtremeDepthIsDeterministicOnEveryTarget) {
  const auto v = quad(-3e38f, 3e38f);
  std::vector<float> first;
  for (SimdTarget s : device_targets()) {
    SCOPED_TRACE(to_string(s));
    const Out o = draw(v, true, 0, 1, s);
    for (float z : o.depth) ASSERT_TRUE(z >= 0.0f && z <= 1.0f) << z;
    if (first.empty()) {
      first = o.depth;
    } else {
      ASSERT_EQ(std::memcmp(first.data(), o.depth.data(), first.size() * 4), 0);
    }
  }
  ASSERT_FALSE(first.empty());
}

}  // namespace
}  // namespace tessera::test
