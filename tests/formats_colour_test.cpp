// The colour formats beyond RGBA8 through the pipeline: RGBA8_SRGB (tables
// against the curve in double, round trips, blending in linear), BGRA8 and
// RG8 byte order, RGB565 rounding, its Bayer dither and logic ops, and
// RGBA16F rounding to the nearest half by bit pattern. Kernels run on every
// SIMD target this CPU has and must give the same bytes on each.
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

// ---- sRGB -----------------------------------------------------------------------

// The tables are the double-precision curve rounded to float: decode to
// nearest, each threshold the least float at or above a midpoint's value.
TEST(Srgb, TablesAreTheCurveInDouble) {
  for (int n = 0; n < 256; ++n)
    EXPECT_EQ(detail::kSrgbDecode[n], float(srgb_decode(n / 255.0))) << "byte " << n;
  for (int n = 0; n < 255; ++n) {
    const double mid = srgb_decode((n + 0.5) / 255.0);
    const float t = detail::kSrgbThreshold[n];
    EXPECT_GE(double(t), mid) << n;
    EXPECT_LT(double(std::nextafter(t, 0.0f)), mid) << n;
  }
  // The kernel's first guess: bucket k's count is that of its least float,
  // and the bucket holds at most one more threshold.
  for (int32_t k = 0; k < detail::kSrgbBuckets; ++k) {
    const float lo = float_of(uint32_t(k + detail::kSrgbBucketBase) << 15);
    const float hi = float_of((uint32_t(k + detail::kSrgbBucketBase + 1) << 15) - 1);
    const int32_t n = detail::kSrgbBucket[size_t(k)];
    ASSERT_TRUE(n == 0 || detail::kSrgbThreshold[n - 1] <= lo) << k;
    ASSERT_TRUE(n == 255 || detail::kSrgbThreshold[n] > lo) << k;
    ASSERT_TRUE(n >= 254 || detail::kSrgbThreshold[n + 1] > hi) << "bucket " << k << " holds two thresholds";
  }
  EXPECT_GT(detail::kSrgbThreshold[0], 0x1p-14f) << "below the first bucket every value encodes to 0";
}

// Every byte written (write_texture) and blended with dst * 1 + src * 0
// (decoded to linear, encoded again) comes back unchanged; every byte's
// linear value as a clear colour, or as the shader's colour, gives it too.
TEST(Srgb, EveryByteRoundTrips) {
  std::vector<std::byte> bytes(size_t(kSize) * kSize * 4);
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i)
    for (int c = 0; c < 4; ++c) bytes[4 * i + size_t(c)] = std::byte((i + size_t(c) * 85) & 0xFF);
  std::vector<Cell> cells(kSize * kSize);
  for (size_t i = 0; i < cells.size(); ++i)
    cells[i].color = {detail::kSrgbDecode[i], detail::kSrgbDecode[255 - i], detail::kSrgbDecode[(i * 7) & 0xFF],
                      float(i) / 255.0f};
  for (SimdTarget simd : device_targets()) {
    PassSpec spec;
    spec.colors = {Format::kRGBA8_SRGB};
    spec.before = {bytes};
    DrawItem keep{FlatColor_program(), {}, cell_vertices({Cell{{1, 1, 1, 1}, 0}}, kSize)};
    keep.pipeline.blend[0] = {true, BlendFactor::kZero, BlendFactor::kOne, BlendOp::kAdd,
                              BlendFactor::kZero, BlendFactor::kOne, BlendOp::kAdd, kWriteAll};
    const Output kept = run(spec, {keep}, simd);
    ASSERT_TRUE(kept.error.empty()) << kept.error;
    EXPECT_EQ(kept.color[0], bytes) << to_string(simd);

    DrawItem shade{FlatColor_program(), {}, cell_vertices(cells, 1)};
    spec.before = {};
    const Output shaded = run(spec, {shade}, simd);
    ASSERT_TRUE(shaded.error.empty()) << shaded.error;
    for (size_t i = 0; i < cells.size(); ++i) {
      const uint32_t px = u32_at(shaded.color[0], i);
      ASSERT_EQ(px & 0xFF, i) << to_string(simd);
      ASSERT_EQ((px >> 8) & 0xFF, 255 - i) << to_string(simd);
      ASSERT_EQ((px >> 16) & 0xFF, (i * 7) & 0xFF) << to_string(simd);
      ASSERT_EQ(px >> 24, i) << to_string(simd);
    }
  }
  for (int n = 0; n < 256; n += 15) {
    PassSpec spec;
    spec.colors = {Format::kRGBA8_SRGB};
    spec.clear_color = {detail::kSrgbDecode[n], 0, 1, 1};
    const Output out = run(spec, {});
    EXPECT_EQ(u32_at(out.color[0], 3) & 0xFF, uint32_t(n));
  }
}

// A shader's linear value stores round(255 * encode(v)), the curve in
// double, correctly rounded: seeded values over [0, 1] (denser near 0,
// where the curve is steep) and just either side of every midpoint.
TEST(Srgb, ShaderValuesEncodeCorrectlyRounded) {
  const uint64_t seed = 0x5A6B;
  Rng rng(seed);
  std::vector<float> values;
  for (int n = 0; n < 255; ++n) {
    const float t = detail::kSrgbThreshold[n];
    values.push_back(t);
    values.push_back(std::nextafter(t, 0.0f));
  }
  while (values.size() % (kSize * kSize * 3) != 0) {
    const double u = rng.uniform(0.0, 1.0);
    values.push_back(float(rng.coin() ? u : u * u * u));
  }
  for (SimdTarget simd : device_targets()) {
    for (size_t base = 0; base < values.size(); base += kSize * kSize * 3) {
      std::vector<Cell> cells(kSize * kSize);
      for (size_t i = 0; i < cells.size(); ++i)
        cells[i].color = {values[base + 3 * i], values[base + 3 * i + 1], values[base + 3 * i + 2], 1.0f};
      PassSpec spec;
      spec.colors = {Format::kRGBA8_SRGB};
      const Output out = run(spec, {DrawItem{FlatColor_program(), {}, cell_vertices(cells, 1)}}, simd);
      ASSERT_TRUE(out.error.empty()) << out.error;
      for (size_t i = 0; i < cells.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
          const float v = cells[i].color[size_t(c)];
          const double want = std::floor(255.0 * srgb_encode(double(v)) + 0.5);
          const uint32_t got = (u32_at(out.color[0], i) >> (8 * c)) & 0xFF;
          ASSERT_EQ(got, uint32_t(want)) << to_string(simd) << " seed " << seed << " value " << v;
        }
      }
    }
  }
}

// Blending is in linear: 50% black over white is linear 0.5, byte 188; the
// same on RGBA8_UNORM is 128. Alpha blends as it is.
TEST(Srgb, BlendsInLinear) {
  for (SimdTarget simd : device_targets()) {
    for (Format f : {Format::kRGBA8_SRGB, Format::kRGBA8_UNORM}) {
      PassSpec spec;
      spec.colors = {f};
      spec.clear_color = {1, 1, 1, 1};
      DrawItem d{FlatColor_program(), {}, cell_vertices({Cell{{0, 0, 0, 0.5f}, 0}}, kSize)};
      d.pipeline.blend[0] = kBlendAlpha;
      const Output out = run(spec, {d}, simd);
      ASSERT_TRUE(out.error.empty()) << out.error;
      const uint32_t want_rgb = f == Format::kRGBA8_SRGB ? 188 : 128;
      // alpha: 0.5 * 0.5 + 1 * 0.5 = 0.75 -> 191.
      EXPECT_EQ(u32_at(out.color[0], 77), want_rgb | want_rgb << 8 | want_rgb << 16 | 191u << 24)
          << to_string(f) << " " << to_string(simd);
    }
  }
}

// Logic ops are for UNORM formats: an sRGB target takes neither the logic
// op nor blending while they are on (the shader's colour, encoded), an
// RGBA8 target beside it in the same pass takes the op.
TEST(Srgb, LogicOpsPassSrgbThrough) {
  PassSpec spec;
  spec.colors = {Format::kRGBA8_SRGB, Format::kRGBA8_UNORM};
  spec.clear_color = {1, 1, 1, 1};
  DrawItem d{EightColor_program(), {}, cell_vertices({Cell{{0.5f, 0.25f, 0, 1}, 0}}, kSize)};
  d.pipeline.logic_op_enable = true;
  d.pipeline.logic_op = LogicOp::kXor;
  d.pipeline.blend[0] = kBlendAlpha;
  const Output out = run(spec, {d});
  ASSERT_TRUE(out.error.empty()) << out.error;
  // EightColor output 0: (0.5, 0.25, 0, 1): sRGB bytes 188, 137, 0, 255.
  EXPECT_EQ(u32_at(out.color[0], 5), 188u | 137u << 8 | 0u << 16 | 255u << 24);
  // Output 1: (0.25, 0, 1/7, 7/8) -> 64, 0, 36, 223, XOR the white clear.
  EXPECT_EQ(u32_at(out.color[1], 5), (64u ^ 255) | (0u ^ 255) << 8 | (36u ^ 255) << 16 | (223u ^ 255) << 24);
}

// ---- BGRA8 and RG8 ----------------------------------------------------------

TEST(Bgra8, BytesAreBlueGreenRedAlpha) {
  for (SimdTarget simd : device_targets()) {
    PassSpec spec;
    spec.colors = {Format::kBGRA8_UNORM};
    // The destination: bytes B=10, G=20, R=30, A=40 everywhere.
    spec.before = {std::vector<std::byte>(size_t(kSize) * kSize * 4)};
    for (size_t i = 0; i < size_t(kSize) * kSize; ++i)
      for (int c = 0; c < 4; ++c) spec.before[0][4 * i + size_t(c)] = std::byte(10 * (c + 1));
    // Red with src * 1 + dst * 1 on colour: R = 1 (255), G = 20, B = 10;
    // alpha src * 0 + dst * 1 keeps 40; the right half of the target only.
    DrawItem d{FlatColor_program(), {}, {}};
    const std::vector<float> half_cells = cell_vertices({Cell{{1, 0, 0, 1}, 0}, Cell{{1, 0, 0, 1}, 0}}, 8);
    d.vertices.assign(half_cells.begin() + 48, half_cells.end());  // the second cell: x 8..16, y 0..8
    d.pipeline.blend[0] = {true, BlendFactor::kOne, BlendFactor::kOne, BlendOp::kAdd,
                           BlendFactor::kZero, BlendFactor::kOne, BlendOp::kAdd, kWriteAll};
    const Output out = run(spec, {d}, simd);
    ASSERT_TRUE(out.error.empty()) << out.error;
    EXPECT_EQ(u32_at(out.color[0], 3 * kSize + 12), 10u | 20u << 8 | 255u << 16 | 40u << 24) << to_string(simd);
    EXPECT_EQ(u32_at(out.color[0], 3 * kSize + 2), 10u | 20u << 8 | 30u << 16 | 40u << 24) << to_string(simd);
  }
}

TEST(Rg8, BlueIsZeroAndAlphaOne) {
  for (SimdTarget simd : device_targets()) {
    PassSpec spec;
    spec.colors = {Format::kRG8_UNORM, Format::kRGBA8_UNORM};
    spec.clear_color = {0.2f, 0.4f, 0.6f, 0.0f};
    // Output 0 (0.6, 0.8, 0, 1): blended src * dst_alpha + dst * (1 -
    // dst_alpha); RG8's alpha reads as 1, so the source replaces the
    // cleared (0.2, 0.4). On the RGBA8 target (cleared alpha 0) the
    // destination stays.
    DrawItem d{EightColor_program(), {}, cell_vertices({Cell{{0.6f, 0.8f, 0.0f, 1.0f}, 0}}, kSize)};
    for (int t = 0; t < 2; ++t)
      d.pipeline.blend[size_t(t)] = {true, BlendFactor::kDstAlpha, BlendFactor::kOneMinusDstAlpha, BlendOp::kAdd,
                                     BlendFactor::kOne, BlendFactor::kZero, BlendOp::kAdd, kWriteAll};
    const Output out = run(spec, {d}, simd);
    ASSERT_TRUE(out.error.empty()) << out.error;
    EXPECT_EQ(u16_at(out.color[0], 40), uint16_t(153 | 204 << 8)) << to_string(simd);
    // Output 1 is (0.8, 0, 1/7, 7/8): kept dst 0.2, 0.4, 0.6, alpha src 7/8.
    EXPECT_EQ(u32_at(out.color[1], 40), 51u | 102u << 8 | 153u << 16 | 223u << 24) << to_string(simd);
  }
}

// ---- RGB565 -----------------------------------------------------------------

// Without dither each channel is x * (2^bits - 1) rounded half up; alpha is
// not stored; blending reads dst as v / 31 and v / 63.
TEST(Rgb565, RoundsEachChannel) {
  Rng rng(0x565);
  std::vector<Cell> cells(kSize * kSize);
  for (auto& c : cells) c.color = {float(rng.uniform(-0.1, 1.1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), 0.3f};
  for (SimdTarget simd : device_targets()) {
    PassSpec spec;
    spec.colors = {Format::kRGB565_UNORM};
    const Output out = run(spec, {DrawItem{FlatColor_program(), {}, cell_vertices(cells, 1)}}, simd);
    ASSERT_TRUE(out.error.empty()) << out.error;
    for (size_t i = 0; i < cells.size(); ++i) {
      auto q = [&](int c, float steps) {
        const float x = std::fmin(std::fmax(cells[i].color[size_t(c)], 0.0f), 1.0f);
        return uint32_t(x * steps + 0.5f);
      };
      ASSERT_EQ(u16_at(out.color[0], i), pack565(q(0, 31), q(1, 63), q(2, 31))) << to_string(simd) << " " << i;
    }
  }
  // Additive blend of 1/31 over a stored 10/31: 11.
  PassSpec spec;
  spec.colors = {Format::kRGB565_UNORM};
  spec.before = {std::vector<std::byte>(size_t(kSize) * kSize * 2)};
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
    const uint16_t v = pack565(10, 40, 3);
    std::memcpy(spec.before[0].data() + 2 * i, &v, 2);
  }
  DrawItem d{FlatColor_program(), {}, cell_vertices({Cell{{1.0f / 31, 1.0f / 63, 0, 0}, 0}}, kSize)};
  d.pipeline.blend[0] = {true, BlendFactor::kOne, BlendFactor::kOne, BlendOp::kAdd,
                         BlendFactor::kOne, BlendFactor::kOne, BlendOp::kAdd, kWriteAll};
  const Output out = run(spec, {d});
  EXPECT_EQ(u16_at(out.color[0], 100), pack565(11, 41, 3));
}

// The dither adds (M[y & 3][x & 3] + 0.5) / 16 before truncating, M the
// Bayer matrix; a flat grey between two steps comes out as the matrix's
// pattern, fixed to window pixels (the same with every tile size, thread
// count and SIMD target), and averages to the grey.
TEST(Rgb565, OrderedDitherPattern) {
  static constexpr int kM[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  const uint32_t w = 40, h = 24;
  // 5-bit value 10.3 and 6-bit value 40.7: grey levels between steps.
  const float r = 10.3f / 31.0f, g = 40.7f / 63.0f, b = 0.0f;
  std::vector<std::byte> first;
  for (SimdTarget simd : device_targets()) {
    for (uint32_t tile : {16u, 32u, 64u}) {
      for (uint32_t threads : {1u, 2u}) {
        PassSpec spec;
        spec.colors = {Format::kRGB565_UNORM};
        spec.width = w, spec.height = h;
        DrawItem d{FlatColor_program(), {}, {}};
        const float cs[4][2] = {{0, 0}, {float(w), 0}, {float(w), float(h)}, {0, float(h)}};
        for (int k : {0, 1, 2, 0, 2, 3}) d.vertices.insert(d.vertices.end(), {cs[k][0], cs[k][1], 0, 1, r, g, b, 1});
        d.pipeline.dither = true;
        const Output out = run(spec, {d}, simd, tile, threads);
        ASSERT_TRUE(out.error.empty()) << out.error;
        double sum_r = 0, sum_g = 0;
        for (uint32_t y = 0; y < h; ++y) {
          for (uint32_t x = 0; x < w; ++x) {
            const float t = (float(kM[y & 3][x & 3]) + 0.5f) / 16.0f;
            const uint32_t wr = uint32_t(r * 31.0f + t), wg = uint32_t(g * 63.0f + t);
            const uint16_t got = u16_at(out.color[0], size_t(y) * w + x);
            ASSERT_EQ(got, pack565(wr, wg, 0)) << to_string(simd) << " tile " << tile << " pixel " << x << "," << y;
            sum_r += got >> 11;
            sum_g += (got >> 5) & 63;
          }
        }
        EXPECT_NEAR(sum_r / (w * h), 10.3, 1.0 / 32) << "the dither averages to the grey";
        EXPECT_NEAR(sum_g / (w * h), 40.7, 1.0 / 32);
        if (first.empty()) first = out.color[0];
        EXPECT_EQ(out.color[0], first) << to_string(simd) << " tile " << tile << " threads " << threads;
      }
    }
  }
  // Off by default: the same grey is one flat value.
  PassSpec spec;
  spec.colors = {Format::kRGB565_UNORM};
  const Output flat = run(spec, {DrawItem{FlatColor_program(), {}, cell_vertices({Cell{{r, g, b, 1}, 0}}, kSize)}});
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) ASSERT_EQ(u16_at(flat.color[0], i), pack565(10, 41, 0));
}

// Logic ops on RGB565 act on its 5/6-bit values.
TEST(Rgb565, LogicOpsOnTheStoredBits) {
  PassSpec spec;
  spec.colors = {Format::kRGB565_UNORM};
  spec.before = {std::vector<std::byte>(size_t(kSize) * kSize * 2)};
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
    const uint16_t v = pack565(0b10110, 0b011001, 0b00111);
    std::memcpy(spec.before[0].data() + 2 * i, &v, 2);
  }
  // Source 5/31, 33/63, 31/31.
  DrawItem d{FlatColor_program(), {}, cell_vertices({Cell{{5.0f / 31, 33.0f / 63, 1, 1}, 0}}, kSize)};
  d.pipeline.logic_op_enable = true;
  d.pipeline.logic_op = LogicOp::kXor;
  const Output out = run(spec, {d});
  ASSERT_TRUE(out.error.empty()) << out.error;
  EXPECT_EQ(u16_at(out.color[0], 9), pack565(0b10110 ^ 5, 0b011001 ^ 33, 0b00111 ^ 31));
  d.pipeline.logic_op = LogicOp::kInvert;
  EXPECT_EQ(u16_at(run(spec, {d}).color[0], 9), uint16_t(~pack565(0b10110, 0b011001, 0b00111)));
}

// ---- RGBA16F ------------------------------------------------------------------

// Each channel rounds to the nearest half (ties to even) and overflows to
// infinity; representable values and NaN are kept. Read back as halves.
TEST(Rgba16f, RoundsToNearestHalf) {
  struct Case {
    float in;
    uint16_t want;
  };
  const float inf = std::numeric_limits<float>::infinity();
  const Case cases[] = {
      {1.0f, 0x3C00},                    // exact
      {-2.5f, 0xC100},                   // exact
      {65504.0f, 0x7BFF},                // the largest half
      {0x1p-24f, 0x0001},                // the least subnormal
      {-0x1p-14f, 0x8400},               // the least normal, negative
      {0.0f, 0x0000},
      {1.0f + 0x1p-11f, 0x3C00},         // halfway, to even (down)
      {1.0f + 3 * 0x1p-11f, 0x3C02},     // halfway, to even (up)
      {1.0f + 0x1p-11f + 0x1p-20f, 0x3C01},  // just past halfway
      {65519.996f, 0x7BFF},              // below the overflow midpoint
      {65520.0f, 0x7C00},                // the midpoint goes to even: infinity
      {1e6f, 0x7C00},
      {-1e6f, 0xFC00},
      {inf, 0x7C00},
      {-inf, 0xFC00},
      {0x1p-25f, 0x0000},                // halfway between 0 and 2^-24: even
      {3 * 0x1p-25f, 0x0002},            // halfway between 1 and 2 steps: even
      {0x1p-26f, 0x0000},
      {-0x1p-26f, 0x8000},               // the sign is kept
      {0x1p-14f - 0x1p-25f, 0x0400},     // rounds up into the normals
      {float_of(0x00000001u), 0x0000},   // a float subnormal
  };
  constexpr size_t kCount = sizeof(cases) / sizeof(cases[0]);
  std::vector<Cell> cells((kCount + 3) / 4 + 1);
  for (size_t i = 0; i < kCount; ++i) cells[i / 4].color[i % 4] = cases[i].in;
  cells.back().color = {std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN(), 0, 0};
  for (SimdTarget simd : device_targets()) {
    PassSpec spec;
    spec.colors = {Format::kRGBA16_FLOAT};
    const Output out = run(spec, {DrawItem{FlatColor_program(), {}, cell_vertices(cells, 1)}}, simd);
    ASSERT_TRUE(out.error.empty()) << out.error;
    for (size_t i = 0; i < kCount; ++i)
      EXPECT_EQ(u16_at(out.color[0], i), cases[i].want) << to_string(simd) << " value " << cases[i].in;
    const size_t nan = (cells.size() - 1) * 4;
    EXPECT_EQ(u16_at(out.color[0], nan) & 0x7E00, 0x7E00) << "NaN stays a (quiet) NaN";
    EXPECT_EQ(u16_at(out.color[0], nan + 1) & 0xFE00, 0xFE00) << "with its sign";
  }
}

// Blending rounds the result: 0.1 + 0.2 in float, then to half (the
// destination was the half nearest 0.1), and the constant stays unclamped.
TEST(Rgba16f, BlendResultIsRounded) {
  PassSpec spec;
  spec.colors = {Format::kRGBA16_FLOAT, Format::kRGBA32_FLOAT};
  spec.clear_color = {0.1f, 0.1f, 0.1f, 0.1f};
  DrawItem d{EightColor_program(), {}, cell_vertices({Cell{{0.2f, 3.0f, 0, 0}, 0}}, kSize)};
  for (int t = 0; t < 2; ++t)
    d.pipeline.blend[size_t(t)] = {true, BlendFactor::kOne, BlendFactor::kOne, BlendOp::kAdd,
                                   BlendFactor::kOne, BlendFactor::kOne, BlendOp::kAdd, kWriteAll};
  const Output out = run(spec, {d});
  ASSERT_TRUE(out.error.empty()) << out.error;
  const float dst = half_to_float(float_to_half(0.1f));
  EXPECT_EQ(u16_at(out.color[0], 4 * 7 + 0), float_to_half(0.2f + dst));
  EXPECT_EQ(u16_at(out.color[0], 4 * 7 + 1), float_to_half(3.0f + dst));
  // The RGBA32F target beside it keeps float precision (its clear is 0.1f).
  EXPECT_EQ(f32_at(out.color[1], 4 * 7 + 0), 3.0f + 0.1f);
}

// The library's conversions agree with the kernel's rounding (blend.hpp's
// round_to_half, the same operations) on floats of every exponent, and
// widening every half and narrowing it back is the identity.
TEST(Rgba16f, ConversionsAgree) {
  for (uint64_t b = 0; b < (uint64_t(1) << 32); b += 997) {
    const float x = float_of(uint32_t(b));
    if (std::isnan(x)) continue;
    ASSERT_EQ(bits_of(half_to_float(float_to_half(x))), bits_of(detail::round_to_half(x))) << x;
  }
  for (uint32_t h = 0; h < 0x10000; ++h) {
    const float f = half_to_float(uint16_t(h));
    if (std::isnan(f)) {
      EXPECT_EQ(float_to_half(f) & 0x7E00, 0x7E00) << h;
      continue;
    }
    ASSERT_EQ(float_to_half(f), h) << h;
    ASSERT_EQ(bits_of(detail::round_to_half(f)), bits_of(f)) << h;
  }
}

}  // namespace
}  // namespace tessera::test
