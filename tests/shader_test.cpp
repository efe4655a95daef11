// The shading language's own maths (exp2, log2, sin, cos, pow, sqrt,
// inversesqrt, fract) evaluated in a fragment shader on every SIMD target
// this CPU runs, against double-precision references, and bit-identical
// between targets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 64;

// A full-screen quad whose no-perspective value sweeps each function's range.
DrawSpec sweep() {
  DrawSpec d;
  d.program = Funcs_program();
  d.pipeline.topology = Topology::kTriangleStrip;
  // corners: pos (x, y), value (exp2 arg, log2 arg, angle, exponent)
  const float c[4][8] = {{-1, -1, 0, 1, -20.0f, 0.001f, -100.0f, -3.0f},
                         {1, -1, 0, 1, 20.0f, 0.001f, 100.0f, -3.0f},
                         {-1, 1, 0, 1, -20.0f, 1000.0f, -100.0f, 3.0f},
                         {1, 1, 0, 1, 20.0f, 1000.0f, 100.0f, 3.0f}};
  for (const auto& v : c) d.vertices.insert(d.vertices.end(), v, v + 8);
  return d;
}


TEST(ShaderMath, MatchesDoublePrecisionOnEveryTarget) {
  const DrawSpec d = sweep();
  std::vector<std::vector<std::byte>> first;
  for (SimdTarget target : device_targets()) {
    SCOPED_TRACE(to_string(target));
    auto device = Device::create({.threads = 1, .simd = target});
    ASSERT_TRUE(device.ok());
    TargetSpec t{.width = kSize, .height = kSize, .color = Format::kRGBA32_FLOAT, .color_count = 3};
    Rendered out = render(*device, t, std::span(&d, 1));
    ASSERT_EQ(out.color.size(), 3u);
    for (uint32_t y = 0; y < kSize; ++y) {
      for (uint32_t x = 0; x < kSize; ++x) {
        auto at = [&](int target_index, int c) { return rgba32f_at(out.color[target_index], kSize, x, y, c); };
        const double vx = at(0, 0), vy = at(0, 1), vz = at(0, 2), vw = at(0, 3);
        ASSERT_NEAR(at(1, 0), std::exp2(vx), 1e-6 * std::exp2(vx)) << "exp2(" << vx << ")";
        ASSERT_NEAR(at(1, 1), std::log2(vy), 2e-6) << "log2(" << vy << ")";
        ASSERT_NEAR(at(1, 2), std::sin(vz), 2e-6) << "sin(" << vz << ")";
        ASSERT_NEAR(at(1, 3), std::cos(vz), 2e-6) << "cos(" << vz << ")";
        const double p = std::pow(vy, vw);
        ASSERT_NEAR(at(2, 0), p, 1e-5 * p) << "pow(" << vy << ", " << vw << ")";
        // sqrt is IEEE: exactly the float nearest the true root.
        ASSERT_EQ(at(2, 1), std::sqrt(float(vy))) << "sqrt(" << vy << ")";
        ASSERT_NEAR(at(2, 2), 1.0 / std::sqrt(vy), 3e-7 / std::sqrt(vy)) << "inversesqrt(" << vy << ")";
        ASSERT_EQ(at(2, 3), float(vz) - std::floor(float(vz))) << "fract(" << vz << ")";
      }
    }
    if (first.empty()) {
      first = out.color;
    } else {
      for (int i = 0; i < 3; ++i) EXPECT_TRUE(out.color[i] == first[i]) << "output " << i << " differs between targets";
    }
  }
}

TEST(ShaderMath, SpecialValues) {
  // exp2 saturates, log2 of 0 is -inf and of a negative NaN, sin of a huge
  // argument stays finite: no lane traps or produces garbage.
  DrawSpec d;
  d.program = Funcs_program();
  d.pipeline.topology = Topology::kTriangleStrip;
  const float c[4][8] = {{-1, -1, 0, 1, 500.0f, 0.0f, 1e30f, 2.0f},
                         {1, -1, 0, 1, 500.0f, 0.0f, 1e30f, 2.0f},
                         {-1, 1, 0, 1, 500.0f, 0.0f, 1e30f, 2.0f},
                         {1, 1, 0, 1, 500.0f, 0.0f, 1e30f, 2.0f}};
  for (const auto& v : c) d.vertices.insert(d.vertices.end(), v, v + 8);
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  TargetSpec t{.width = 8, .height = 8, .color = Format::kRGBA32_FLOAT, .color_count = 3};
  Rendered out = render(*device, t, std::span(&d, 1));
  ASSERT_EQ(out.color.size(), 3u);
  EXPECT_TRUE(std::isinf(rgba32f_at(out.color[1], 8, 3, 3, 0)));           // exp2(500)
  EXPECT_EQ(rgba32f_at(out.color[1], 8, 3, 3, 1), -INFINITY);              // log2(0)
  EXPECT_LE(std::fabs(rgba32f_at(out.color[1], 8, 3, 3, 2)), 1.0f);         // sin(1e30)
  EXPECT_LE(std::fabs(rgba32f_at(out.color[1], 8, 3, 3, 3)), 1.0f);         // cos(1e30)
}

// A shader's sample mask removes samples like coverage does: with one
// sample per pixel, a pixel whose bit 0 is clear is neither written nor
// counted, and its depth stays the cleared value.
TEST(ShaderOutputs, SampleMaskRemovesSamples) {
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device.ok());
  DrawSpec d;
  d.program = SampleMask_program();
  d.pipeline.topology = Topology::kTriangleStrip;
  d.pipeline.depth = {.test = true, .write = true, .compare = Compare::kLess};
  d.uniforms.mvp = window_to_clip(32, 8);
  d.uniforms.params.x = 0.5f;
  // colour.x runs 0 .. 1 left to right, no perspective: kept where x >= 16.
  const float c[4][8] = {{0, 0, 0, 1, 0, 1, 0, 1}, {32, 0, 0, 1, 1, 1, 0, 1}, {0, 8, 0, 1, 0, 1, 0, 1}, {32, 8, 0, 1, 1, 1, 0, 1}};
  for (const auto& v : c) d.vertices.insert(d.vertices.end(), v, v + 8);
  TargetSpec t{.width = 32, .height = 8, .depth = Format::kD32_FLOAT};
  Rendered out = render(*device, t, std::span(&d, 1));
  ASSERT_EQ(out.color.size(), 1u);
  for (uint32_t y = 0; y < 8; ++y) {
    for (uint32_t x = 0; x < 32; ++x) {
      const bool kept = (float(x) + 0.5f) / 32.0f >= 0.5f;
      const uint32_t px = rgba8_at(out.color[0], 32, x, y);
      float depth;
      std::memcpy(&depth, out.depth.data() + (y * 32 + x) * 4, 4);
      EXPECT_EQ(px != 0, kept) << x << "," << y;
      EXPECT_EQ(depth, kept ? 0.5f : 1.0f) << x << "," << y;
    }
  }
  EXPECT_EQ(out.stats.pixels_written, 16u * 8u);
}

}  // namespace
}  // namespace tessera::test
