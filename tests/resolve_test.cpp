// The MSAA resolve of every colour format against a scalar model written
// here (halves widened and rounded in double precision, not through the
// library's conversions), on random samples with every special value
// (NaN, infinities, zeros of both signs, subnormals, sums that overflow),
// in textures whose element counts leave partial vectors and span several
// of the resolve's runs; and the same bytes for any thread count and SIMD
// target.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "tessera/device.hpp"

namespace tessera::test {
namespace {

// Half bits to float: sign * m * 2^(e - 25) in double, exact.
float half_value(uint16_t h) {
  const int e = (h >> 10) & 31, m = h & 0x3FF;
  const double sign = (h & 0x8000) ? -1.0 : 1.0;
  if (e == 31) {
    const uint32_t bits = uint32_t(h & 0x8000) << 16 | 0x7F800000u | uint32_t(m) << 13;
    return std::bit_cast<float>(bits);
  }
  if (e == 0) return float(sign * std::ldexp(double(m), -24));
  return float(sign * std::ldexp(double(m | 0x400), e - 25));
}

// Float to the nearest half, ties to even, in double: the integer number
// of the value's half-sized steps, rounded. NaN keeps the top of its
// payload and sets the quiet bit; what rounds past 65504 is infinity.
uint16_t half_bits(float x) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  const uint16_t sign = uint16_t((bits >> 16) & 0x8000);
  if (std::isnan(x)) return uint16_t(sign | 0x7E00 | ((bits >> 13) & 0x3FF));
  const double a = std::fabs(double(x));
  if (std::isinf(x) || a >= 65520.0) return uint16_t(sign | 0x7C00);
  if (a < std::ldexp(1.0, -14)) {  // subnormal steps of 2^-24
    const double q = std::nearbyint(std::ldexp(a, 24));
    return uint16_t(sign | uint16_t(q));  // 1024 is the smallest normal, as it should be
  }
  int e = 0;
  std::frexp(a, &e);  // a = f * 2^e, f in [0.5, 1)
  const double step = std::ldexp(1.0, e - 11);
  const double q = std::nearbyint(a / step);  // 1024 .. 2048
  const int he = e + 14 + (q >= 2048.0 ? 1 : 0);
  const uint32_t m = q >= 2048.0 ? 0 : uint32_t(q) - 1024;
  return uint16_t(sign | he << 10 | m);
}

bool half_is_nan(uint16_t h) { return (h & 0x7C00) == 0x7C00 && (h & 0x3FF) != 0; }

// Random halves: uniform bits (every special included), and ordinary
// values near each other so that sums round.
uint16_t random_half(std::mt19937& rng) {
  switch (rng() % 4) {
    case 0: return uint16_t(rng());
    case 1: return uint16_t(0x3C00 + rng() % 0x400);  // [1, 2)
    case 2: return uint16_t(rng() % 0x400);           // subnormals
    default: return uint16_t(0x7B00 + rng() % 0x100);  // near 65504: sums overflow
  }
}
float random_float(std::mt19937& rng) {
  switch (rng() % 5) {
    case 0: return std::bit_cast<float>(uint32_t(rng()));  // NaN and infinities among them
    case 1: return std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
    case 2: return std::bit_cast<float>(uint32_t(rng() % 0x800000));  // float subnormals
    case 3: return 3.0e38f;
    default: return float(rng() % 3) - 1.0f;  // -1, 0, 1
  }
}

// The model: each element the mean of its samples by the format's rule.
std::vector<uint8_t> model_resolve(Format f, const std::vector<uint8_t>& in, size_t pixels, uint32_t n) {
  const size_t bpp = bytes_per_pixel(f);
  const size_t plane = pixels * bpp;
  std::vector<uint8_t> out(plane);
  if (f == Format::kRGBA16_FLOAT) {
    for (size_t i = 0; i < pixels * 4; ++i) {
      float sum = 0.0f;
      for (uint32_t s = 0; s < n; ++s) {
        uint16_t h;
        std::memcpy(&h, in.data() + s * plane + 2 * i, 2);
        sum += half_value(h);
      }
      const uint16_t h = half_bits(sum * (1.0f / float(n)));
      std::memcpy(out.data() + 2 * i, &h, 2);
    }
  } else if (f == Format::kRGBA32_FLOAT) {
    for (size_t i = 0; i < pixels * 4; ++i) {
      float sum = 0.0f;
      for (uint32_t s = 0; s < n; ++s) {
        float v;
        std::memcpy(&v, in.data() + s * plane + 4 * i, 4);
        sum += v;
      }
      const float mean = sum * (1.0f / float(n));
      std::memcpy(out.data() + 4 * i, &mean, 4);
    }
  } else {  // UNORM bytes
    for (size_t i = 0; i < plane; ++i) {
      uint32_t sum = 0;
      for (uint32_t s = 0; s < n; ++s) sum += in[s * plane + i];
      out[i] = uint8_t((sum + n / 2) / n);
    }
  }
  return out;
}

// Resolves `data` (every sample, read_texture's layout) on a device of the
// given threads and target; empty if the target cannot run here.
std::vector<uint8_t> device_resolve(Format f, uint32_t w, uint32_t h, uint32_t n, const std::vector<uint8_t>& data,
                                    uint32_t threads, SimdTarget simd) {
  auto dev = Device::create({.threads = threads, .simd = simd});
  if (!dev.ok()) return {};
  auto ms = dev->create_texture({.width = w, .height = h, .format = f, .samples = n});
  auto one = dev->create_texture({.width = w, .height = h, .format = f});
  EXPECT_TRUE(ms.ok() && one.ok());
  EXPECT_TRUE(dev->write_texture(*ms, std::as_bytes(std::span(data))));
  EXPECT_TRUE(dev->resolve(*ms, *one));
  std::vector<uint8_t> got(size_t(w) * h * bytes_per_pixel(f));
  EXPECT_TRUE(dev->read_texture(*one, std::as_writable_bytes(std::span(got))));
  return got;
}

std::vector<uint8_t> random_samples(Format f, size_t pixels, uint32_t n, std::mt19937& rng) {
  const size_t plane = pixels * bytes_per_pixel(f);
  std::vector<uint8_t> data(plane * n);
  if (f == Format::kRGBA16_FLOAT) {
    for (size_t i = 0; i < data.size() / 2; ++i) {
      const uint16_t v = random_half(rng);
      std::memcpy(data.data() + 2 * i, &v, 2);
    }
  } else if (f == Format::kRGBA32_FLOAT) {
    for (size_t i = 0; i < data.size() / 4; ++i) {
      const float v = random_float(rng);
      std::memcpy(data.data() + 4 * i, &v, 4);
    }
  } else {
    for (auto& b : data) b = uint8_t(rng());
  }
  return data;
}

TEST(Resolve, MatchesTheScalarModelOnEveryValue) {
  std::mt19937 rng(20261224);
  // 181 x 53 pixels: 38,372 channels, over one run of the resolve and not
  // a whole number of vectors.
  const uint32_t w = 181, h = 53;
  const size_t pixels = size_t(w) * h;
  for (Format f : {Format::kRGBA16_FLOAT, Format::kRGBA32_FLOAT, Format::kRGBA8_UNORM, Format::kBGRA8_UNORM,
                   Format::kR8_UNORM, Format::kRG8_UNORM}) {
    for (uint32_t n : {2u, 4u, 8u}) {
      const auto data = random_samples(f, pixels, n, rng);
      const auto want = model_resolve(f, data, pixels, n);
      const auto got = device_resolve(f, w, h, n, data, 2, SimdTarget::kBest);
      ASSERT_EQ(got.size(), want.size());
      size_t nan_both = 0;
      for (size_t i = 0; i < got.size();) {
        if (f == Format::kRGBA16_FLOAT) {
          uint16_t a, b;
          std::memcpy(&a, got.data() + i, 2);
          std::memcpy(&b, want.data() + i, 2);
          // Which NaN a sum of two NaNs keeps is the hardware's choice.
          if (half_is_nan(a) && half_is_nan(b)) {
            ++nan_both;
          } else {
            ASSERT_EQ(a, b) << "RGBA16F, " << n << " samples, element " << i / 2 << ": got " << std::hex << a
                            << " want " << b;
          }
          i += 2;
        } else if (f == Format::kRGBA32_FLOAT) {
          float a, b;
          std::memcpy(&a, got.data() + i, 4);
          std::memcpy(&b, want.data() + i, 4);
          if (std::isnan(a) && std::isnan(b)) {
            ++nan_both;
          } else {
            ASSERT_EQ(std::bit_cast<uint32_t>(a), std::bit_cast<uint32_t>(b))
                << "RGBA32F, " << n << " samples, element " << i / 4 << ": got " << a << " want " << b;
          }
          i += 4;
        } else {
          ASSERT_EQ(got[i], want[i]) << to_string(f) << ", " << n << " samples, byte " << i;
          ++i;
        }
      }
      if (f == Format::kRGBA16_FLOAT || f == Format::kRGBA32_FLOAT) {
        EXPECT_GT(nan_both, 0u) << "the inputs had NaNs";
      }
    }
  }
}

// The model's half conversion agrees with itself at the edges it handles
// separately: a wrong model would make the test above meaningless.
TEST(Resolve, ModelHalvesRoundAsTheStandardSays) {
  EXPECT_EQ(half_bits(1.0f), 0x3C00);
  EXPECT_EQ(half_bits(65504.0f), 0x7BFF);
  EXPECT_EQ(half_bits(65519.99f), 0x7BFF);
  EXPECT_EQ(half_bits(65520.0f), 0x7C00);
  EXPECT_EQ(half_bits(-0.0f), 0x8000);
  EXPECT_EQ(half_bits(std::ldexp(1.0f, -24)), 0x0001);
  EXPECT_EQ(half_bits(std::ldexp(1.0f, -25)), 0x0000);            // a tie: to even, 0
  EXPECT_EQ(half_bits(std::ldexp(3.0f, -25)), 0x0002);            // a tie: to even, 2
  EXPECT_EQ(half_bits(std::ldexp(1.0f, -14)), 0x0400);            // the smallest normal
  EXPECT_EQ(half_bits(std::ldexp(1023.5f, -24)), 0x0400);         // rounds up into the normals
  EXPECT_EQ(half_bits(1.0f + std::ldexp(1.0f, -11)), 0x3C00);     // a tie: to even
  EXPECT_EQ(half_bits(1.0f + std::ldexp(3.0f, -11)), 0x3C02);     // a tie: to even
  for (uint32_t h = 0; h < 0x10000; ++h) {
    if (half_is_nan(uint16_t(h))) continue;
    ASSERT_EQ(half_bits(half_value(uint16_t(h))), h) << std::hex << h;
  }
}

TEST(Resolve, SameBytesForAnyThreadCountAndTarget) {
  std::mt19937 rng(7);
  const uint32_t w = 181, h = 53;
  for (Format f : {Format::kRGBA16_FLOAT, Format::kRGBA32_FLOAT, Format::kRGBA8_UNORM, Format::kRGBA8_SRGB,
                   Format::kRGB565_UNORM}) {
    const auto data = random_samples(f, size_t(w) * h, 4, rng);
    const auto first = device_resolve(f, w, h, 4, data, 1, SimdTarget::kBest);
    ASSERT_FALSE(first.empty());
    for (uint32_t threads : {1u, 2u, 3u})
      for (SimdTarget simd : {SimdTarget::kAVX512, SimdTarget::kAVX2, SimdTarget::kSSE4, SimdTarget::kNEON}) {
        const auto got = device_resolve(f, w, h, 4, data, threads, simd);
        if (got.empty()) continue;  // the target cannot run here
        ASSERT_EQ(got, first) << to_string(f) << ", " << threads << " threads, " << to_string(simd);
      }
  }
}

}  // namespace
}  // namespace tessera::test
