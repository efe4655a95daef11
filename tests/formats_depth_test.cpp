// The depth formats beyond D24S8 and D32F through the pipeline: D16's
// depth test and depth bias at 16-bit resolution (round(z * 65535) against
// D24), and D32F_S8's stencil masking a draw.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "formats_pass.hpp"
#include "output/blend.hpp"
#include "tessera/detail/srgb_tables.hpp"

namespace tessera::test {
namespace {

// ---- D16 -----------------------------------------------------------------------

// Window depth quantises to round(z * 65535): a second surface closer by
// less than a step z-fights exactly where the two round to the same value
// (LESS then fails), and on D24 the same pairs never tie.
TEST(D16, DepthTestAtSixteenBits) {
  Rng rng(0xD16);
  std::vector<Cell> far(kCells), near(kCells);
  for (uint32_t i = 0; i < kCells; ++i) {
    // Window depth = z_ndc * 0.5 + 0.5, exact for multiples of 2^-22.
    const float z = float(rng.range(1 << 20, 3 << 20)) * 0x1p-22f;
    const float delta = float(rng.range(1, 12)) * 0x1p-22f;  // 1/65535 is about 64 of these
    far[i] = {{1, 0, 0, 1}, 2 * z - 1};
    near[i] = {{0, 1, 0, 1}, 2 * (z - delta) - 1};
  }
  for (Format f : {Format::kD16_UNORM, Format::kD24_UNORM_S8_UINT}) {
    for (SimdTarget simd : device_targets()) {
      PassSpec spec;
      spec.depth = f;
      PipelineDesc pd;
      pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
      const Output out =
          run(spec, {DrawItem{FlatColor_program(), pd, cell_vertices(far)}, DrawItem{FlatColor_program(), pd, cell_vertices(near)}},
              simd);
      ASSERT_TRUE(out.error.empty()) << out.error;
      const float max = f == Format::kD16_UNORM ? 65535.0f : 16777215.0f;
      uint32_t ties = 0;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const uint32_t c = cell_of(x, y);
          const float zf = far[c].z_ndc * 0.5f + 0.5f, zn = near[c].z_ndc * 0.5f + 0.5f;
          const uint32_t qf = uint32_t(zf * max + 0.5f), qn = uint32_t(zn * max + 0.5f);
          const bool near_wins = qn < qf;
          ties += !near_wins;
          const size_t i = size_t(y) * kSize + x;
          ASSERT_EQ(u32_at(out.color[0], i), near_wins ? 0xFF00FF00u : 0xFF0000FFu)
              << to_string(f) << " " << to_string(simd) << " cell " << c;
          const uint32_t stored = f == Format::kD16_UNORM ? u16_at(out.depth, i) : u32_at(out.depth, i) >> 8;
          ASSERT_EQ(stored, near_wins ? qn : qf) << to_string(f) << " cell " << c;
        }
      }
      if (f == Format::kD16_UNORM) {
        EXPECT_GT(ties, 0u) << "some pairs must fall in one 16-bit step";
      } else {
        EXPECT_EQ(ties, 0u);
      }
    }
  }
}

// Depth bias on D16 has r = 2^-16: a constant factor of 2 moves 0.5 to
// 0.5 + 2^-15, stored as the kernel rounds it (with r = 2^-24 it would
// stay at 32768).
TEST(D16, DepthBiasUsesSixteenBitResolution) {
  PassSpec spec;
  spec.depth = Format::kD16_UNORM;
  PipelineDesc pd;
  pd.depth = {.test = true, .write = true, .compare = Compare::kAlways};
  pd.depth.bias = {.enable = true, .constant = 2.0f};
  const Output out = run(spec, {DrawItem{FlatColor_program(), pd, cell_vertices({Cell{{1, 1, 1, 1}, 0}}, kSize)}});
  ASSERT_TRUE(out.error.empty()) << out.error;
  EXPECT_EQ(u16_at(out.depth, 33), uint16_t((0.5f + 0x1p-15f) * 65535.0f + 0.5f));
  EXPECT_GT(u16_at(out.depth, 33), 32768) << "2^-24 per unit would leave 0.5 at 32768";
}

// ---- D32F_S8 -------------------------------------------------------------------

// The stencil buffer beside float depth: the left half is marked (ref 1,
// replace, colour masked), then a full quad draws where stencil == 1, with
// depth tested in float; the same as on D24S8.
TEST(D32fS8, StencilMasksADraw) {
  for (Format f : {Format::kD32_FLOAT_S8_UINT, Format::kD24_UNORM_S8_UINT}) {
    for (SimdTarget simd : device_targets()) {
      PassSpec spec;
      spec.depth = f;
      spec.clear_depth = 0.75f;
      spec.clear_stencil = 7;
      PipelineDesc mark;
      mark.blend[0].write_mask = 0;
      mark.stencil.enable = true;
      mark.stencil.front = mark.stencil.back = {.pass_op = StencilOp::kReplace, .reference = 1};
      std::vector<float> left = cell_vertices({Cell{{1, 1, 1, 1}, 0}, Cell{{1, 1, 1, 1}, 0}}, 8);
      left.resize(48);  // the first cell: x 0..8, y 0..8
      PipelineDesc draw;
      draw.stencil.enable = true;
      draw.stencil.front = draw.stencil.back = {.pass_op = StencilOp::kIncrementClamp, .compare = Compare::kEqual,
                                                .reference = 1};
      draw.depth = {.test = true, .write = true, .compare = Compare::kLess};
      // z_ndc 0: window depth 0.5, in front of the cleared 0.75.
      const Output out = run(spec, {DrawItem{FlatColor_program(), mark, left},
                                    DrawItem{FlatColor_program(), draw, cell_vertices({Cell{{0, 0, 1, 1}, 0}}, kSize)}},
                             simd);
      ASSERT_TRUE(out.error.empty()) << out.error;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const size_t i = size_t(y) * kSize + x;
          const bool marked = x < 8 && y < 8;
          ASSERT_EQ(u32_at(out.color[0], i), marked ? 0xFFFF0000u : 0u) << to_string(f) << " " << x << "," << y;
          const float want_depth = marked ? 0.5f : 0.75f;
          if (f == Format::kD32_FLOAT_S8_UINT) {
            ASSERT_EQ(f32_at(out.depth, 2 * i), want_depth) << x << "," << y;
            ASSERT_EQ(u32_at(out.depth, 2 * i + 1), marked ? 2u : 7u) << x << "," << y;
          } else {
            ASSERT_EQ(u32_at(out.depth, i) >> 8, uint32_t(want_depth * 16777215.0f + 0.5f)) << x << "," << y;
            ASSERT_EQ(u32_at(out.depth, i) & 0xFF, marked ? 2u : 7u) << x << "," << y;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::test
