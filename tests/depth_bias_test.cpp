// Depth bias (polygon offset) through the Device against its formula in
// types.hpp, evaluated here in double from the triangle's vertices: the
// constant term on D24 (r = 2^-24) and D32F (r from the depth's exponent),
// the slope term on a tilted triangle, clipped triangles, both clamps,
// lines that are not biased, and refused non-finite factors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 32;

std::vector<float> quad(float z_left, float z_right) { return depth_ramp_quad(z_left, z_right); }

// Window depth of every pixel, as floats (D24 values divided by 2^24 - 1).
std::vector<double> render_depth(Format depth, const std::vector<float>& vertices, const DepthBias& bias,
                                 Topology topology = Topology::kTriangleList) {
  auto dev = Device::create({.threads = 2});
  EXPECT_TRUE(dev.ok());
  DrawSpec draw;
  draw.program = ClipColor_program();
  draw.pipeline.topology = topology;
  draw.pipeline.depth = {.test = true, .write = true, .compare = Compare::kAlways, .bias = bias};
  draw.vertices = vertices;
  TargetSpec target;
  target.width = target.height = kSize;
  target.depth = depth;
  const DrawSpec draws[] = {draw};
  const Rendered r = render(*dev, target, draws);
  std::vector<double> out;
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
    uint32_t bits;
    std::memcpy(&bits, r.depth.data() + 4 * i, 4);
    if (depth == Format::kD24_UNORM_S8_UINT) {
      out.push_back(double(bits >> 8) / 16777215.0);
    } else {
      float f;
      std::memcpy(&f, &bits, 4);
      out.push_back(f);
    }
  }
  return out;
}

TEST(DepthBias, ConstantTermUsesTheFormatsResolution) {
  // Window depth 0.75 everywhere (NDC 0.5): D24 moves by c * 2^-24; D32F by
  // c * 2^(e - 23) with 0.75 = 1.5 * 2^-1, e = -1.
  const double c = 6.0;
  const DepthBias bias{.enable = true, .constant = float(c)};
  {
    const auto plain = render_depth(Format::kD24_UNORM_S8_UINT, quad(0.5f, 0.5f), {});
    const auto biased = render_depth(Format::kD24_UNORM_S8_UINT, quad(0.5f, 0.5f), bias);
    // Quantised as the fragment kernel does it, in float: z * (2^24 - 1) + 0.5, truncated.
    auto d24 = [](float z) { return double(uint32_t(z * 16777215.0f + 0.5f)) / 16777215.0; };
    const double want = d24(float(0.75 + c * std::ldexp(1.0, -24)));
    EXPECT_EQ(plain[0], d24(0.75f));
    EXPECT_GT(want, d24(0.75f));
    for (double z : biased) ASSERT_EQ(z, want);
  }
  {
    const auto biased = render_depth(Format::kD32_FLOAT, quad(0.5f, 0.5f), bias);
    const float want = float(0.75 + c * std::ldexp(1.0, -1 - 23));
    for (double z : biased) ASSERT_EQ(float(z), want);
  }
}

TEST(DepthBias, SlopeTermFollowsTheSteepestDepthGradient) {
  // NDC depth -0.5 to 0.5 across 32 pixels: window depth 0.25 to 0.75, so
  // m = 0.5 / 32 per pixel; a slope factor of 2 moves it by 1/32.
  const double m = 0.5 / kSize, slope = 2.0;
  const auto plain = render_depth(Format::kD32_FLOAT, quad(-0.5f, 0.5f), {});
  const auto biased = render_depth(Format::kD32_FLOAT, quad(-0.5f, 0.5f), {.enable = true, .slope = float(slope)});
  for (size_t i = 0; i < plain.size(); ++i) {
    const double want = std::min(1.0, plain[i] + slope * m);
    ASSERT_NEAR(biased[i], want, 1e-6) << "pixel " << i;
  }
  // And in y: the same plane turned a quarter (depth varying along y).
  std::vector<float> v = quad(-0.5f, 0.5f);
  for (size_t k = 0; k < v.size(); k += 8) std::swap(v[k], v[k + 1]);
  const auto plain_y = render_depth(Format::kD32_FLOAT, v, {});
  const auto biased_y = render_depth(Format::kD32_FLOAT, v, {.enable = true, .slope = float(slope)});
  for (size_t i = 0; i < plain_y.size(); ++i) ASSERT_NEAR(biased_y[i], std::min(1.0, plain_y[i] + slope * m), 1e-6);
}

TEST(DepthBias, ClippedTrianglesAreBiasedToo) {
  // NDC depth -1.5 to 0.5: the near plane cuts the left quarter off, so these
  // triangles take the clipper's path. Window depth -0.25 to 0.75 over 32
  // pixels: m = 1 / 32, the offset with slope factor 1.
  const auto plain = render_depth(Format::kD32_FLOAT, quad(-1.5f, 0.5f), {});
  const auto biased = render_depth(Format::kD32_FLOAT, quad(-1.5f, 0.5f), {.enable = true, .slope = 1});
  size_t visible = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    if (plain[i] == 1.0) {
      ASSERT_EQ(biased[i], 1.0) << "pixel " << i;
      continue;
    }
    ++visible;
    ASSERT_NEAR(biased[i], plain[i] + 1.0 / kSize, 1e-6) << "pixel " << i;
  }
  EXPECT_GT(visible, plain.size() / 2);
  EXPECT_LT(visible, plain.size());
}

TEST(DepthBias, ClampLimitsTheOffsetBothWays) {
  const auto plain = render_depth(Format::kD32_FLOAT, quad(-0.5f, 0.5f), {});
  const auto up = render_depth(Format::kD32_FLOAT, quad(-0.5f, 0.5f), {.enable = true, .slope = 8, .clamp = 0.01f});
  const auto down =
      render_depth(Format::kD32_FLOAT, quad(-0.5f, 0.5f), {.enable = true, .slope = -8, .clamp = -0.01f});
  for (size_t i = 0; i < plain.size(); ++i) {
    ASSERT_NEAR(up[i], plain[i] + 0.01, 1e-6) << "pixel " << i;
    ASSERT_NEAR(down[i], plain[i] - 0.01, 1e-6) << "pixel " << i;
  }
}

TEST(DepthBias, LinePrimitivesAreNotBiased) {
  // A horizontal line across the middle row at window depth 0.75.
  const std::vector<float> line = {-1, 0.03f, 0.5f, 1, 1, 1, 1, 1, 1, 0.03f, 0.5f, 1, 1, 1, 1, 1};
  const auto plain = render_depth(Format::kD32_FLOAT, line, {}, Topology::kLineList);
  const auto biased = render_depth(Format::kD32_FLOAT, line, {.enable = true, .constant = 1000, .slope = 4},
                                   Topology::kLineList);
  size_t drawn = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    ASSERT_EQ(biased[i], plain[i]) << "pixel " << i;
    drawn += plain[i] != 1.0;
  }
  EXPECT_GT(drawn, 0u) << "the line drew nothing";
}

TEST(DepthBias, NonFiniteFactorsAreRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    PipelineDesc pd;
    pd.depth.bias = {.enable = true, .constant = bad};
    EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
    pd.depth.bias = {.enable = true, .slope = 1, .clamp = bad};
    EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  }
}

}  // namespace
}  // namespace tessera::test
