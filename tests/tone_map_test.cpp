// The output transform pass (tessera/post.hpp): exposure, the ACES fit,
// Reinhard and a clamp, then sRGB. Expected values come from the curves
// written here again in double precision from their published constants
// (Stephen Hill's ACES fit) and the sRGB curve of IEC 61966-2-1; the pass runs
// through the device on every SIMD target this CPU has and 1 to 3 threads,
// and must give the same bytes on each. Tolerances: 1 in an 8-bit channel,
// 1e-5 in a float one.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "tessera/detail/srgb_tables.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"
#include "tessera/post.hpp"

namespace tessera::test {
namespace {

using post::ToneMap;
using post::ToneMapDesc;
using post::ToneMapper;
using Rgba = std::array<float, 4>;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr ToneMap kCurves[] = {ToneMap::kAces, ToneMap::kReinhard, ToneMap::kNone};
constexpr float kExposures[] = {1.0f, 0.25f, 4.0f, 0.7f};

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}

// A mapper has no empty state to fall back on: a failed create ends the test.
ToneMapper make_mapper(Device& device) {
  Result<ToneMapper> r = ToneMapper::create(device);
  if (!r.ok()) {
    ADD_FAILURE() << r.error().message;
    std::abort();
  }
  return std::move(r).value();
}

// ---- Independent definitions, in double ------------------------------------

// Stephen Hill's ACES RRT + ODT fit (BakingLab's ACES.hlsl): input matrix,
// the rational fit per channel, output matrix, clamp.
constexpr double kIn[3][3] = {{0.59719, 0.35458, 0.04823}, {0.07600, 0.90834, 0.01566}, {0.02840, 0.13383, 0.83777}};
constexpr double kOut[3][3] = {
    {1.60475, -0.53108, -0.07367}, {-0.10208, 1.10813, -0.00605}, {-0.00327, -0.07276, 1.07602}};
double aces_fit(double v) { return (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081); }
double clamp01(double v) { return std::min(std::max(v, 0.0), 1.0); }

// The pass's input rules: NaN and negatives to 0, beyond 2^60 (infinity
// included) to 2^60, after exposure.
double clean(double v) { return v > 0.0 ? std::min(v, 0x1p60) : 0.0; }

std::array<double, 3> reference(const Rgba& c, const ToneMapDesc& desc) {
  std::array<double, 3> x;
  for (int i = 0; i < 3; ++i) x[i] = clean(double(c[i]) * double(desc.exposure));
  std::array<double, 3> r;
  switch (desc.curve) {
    case ToneMap::kAces: {
      double f[3];
      for (int i = 0; i < 3; ++i) f[i] = aces_fit(kIn[i][0] * x[0] + kIn[i][1] * x[1] + kIn[i][2] * x[2]);
      for (int i = 0; i < 3; ++i) r[i] = clamp01(kOut[i][0] * f[0] + kOut[i][1] * f[1] + kOut[i][2] * f[2]);
      break;
    }
    case ToneMap::kReinhard:
      for (int i = 0; i < 3; ++i) r[i] = x[i] / (1.0 + x[i]);
      break;
    case ToneMap::kNone:
      for (int i = 0; i < 3; ++i) r[i] = clamp01(x[i]);
      break;
  }
  return r;
}
double alpha_reference(float a) { return a > 0.0f ? std::min(double(a), 1.0) : 0.0; }

double srgb_encode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }
int srgb_byte(double l) { return int(std::lround(255.0 * srgb_encode(clamp01(l)))); }

// ---- Textures ------------------------------------------------------------------

struct Frame {
  uint32_t width = 0, height = 0;
  std::vector<Rgba> pixels;  // as the source holds them (RGBA16F: already rounded to halves)
};

std::vector<std::byte> texels_of(const Frame& f, Format format) {
  std::vector<std::byte> out(f.pixels.size() * bytes_per_pixel(format));
  for (size_t i = 0; i < f.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      if (format == Format::kRGBA32_FLOAT) {
        std::memcpy(out.data() + 16 * i + 4 * c, &f.pixels[i][c], 4);
      } else {
        const uint16_t h = float_to_half(f.pixels[i][c]);
        std::memcpy(out.data() + 8 * i + 2 * c, &h, 2);
      }
    }
  return out;
}

// The frame as a source of `format` holds it.
Frame stored_as(Frame f, Format format) {
  if (format == Format::kRGBA16_FLOAT)
    for (Rgba& p : f.pixels)
      for (float& v : p) v = half_to_float(float_to_half(v));
  return f;
}

// The edge values, each channel taking them in a different order, then
// seeded random HDR colours over 2^-12 .. 2^12.
Frame test_frame(uint32_t width, uint32_t height, uint64_t seed) {
  const float values[] = {0.0f, -0.0f, 1e-6f, 1e-40f, 0.18f, 0.5f, 1.0f,  4.0f,   16.0f, 1000.0f,
                          -1.0f, -kInf, kNaN,  kInf,   1e30f, 3e38f, 0.01f, 0.003f, 2.5f,  65504.0f};
  const float alphas[] = {1.0f, 0.5f, 0.0f, -0.5f, 2.0f, kNaN, kInf, 0.25f};
  constexpr size_t n = std::size(values);
  Frame f{width, height, std::vector<Rgba>(size_t(width) * height)};
  Rng rng(seed);
  for (size_t i = 0; i < f.pixels.size(); ++i) {
    if (i < n * n) {
      f.pixels[i] = {values[i % n], values[(i / n) % n], values[(i * 7 + 3) % n], alphas[i % std::size(alphas)]};
    } else {
      for (int c = 0; c < 3; ++c) f.pixels[i][c] = float(std::exp2(rng.uniform(-12.0, 12.0)));
      f.pixels[i][3] = float(rng.uniform(0.0, 1.0));
    }
  }
  return f;
}

struct Output {
  std::vector<std::byte> bytes;  // the destination as read_texture gives it
  Status status;
};

// Tone-maps `frame` from a `src_format` texture into a `dst_format` one.
Output tone_map(Device& device, const Frame& frame, Format src_format, Format dst_format, const ToneMapDesc& desc) {
  Output run;
  ToneMapper mapper = make_mapper(device);
  const Texture src = must(device.create_texture({.width = frame.width, .height = frame.height, .format = src_format}));
  const Texture dst = must(device.create_texture({.width = frame.width, .height = frame.height, .format = dst_format}));
  EXPECT_TRUE(device.write_texture(src, texels_of(frame, src_format)).ok());
  run.status = mapper.apply(src, dst, desc);
  run.bytes.resize(size_t(frame.width) * frame.height * bytes_per_pixel(dst_format));
  EXPECT_TRUE(device.read_texture(dst, run.bytes).ok());
  EXPECT_TRUE(device.destroy(src).ok());
  EXPECT_TRUE(device.destroy(dst).ok());
  return run;
}

float f32_at(const std::vector<std::byte>& v, size_t i) {
  float f;
  std::memcpy(&f, v.data() + 4 * i, 4);
  return f;
}
uint16_t u16_at(const std::vector<std::byte>& v, size_t i) {
  uint16_t h;
  std::memcpy(&h, v.data() + 2 * i, 2);
  return h;
}

std::string describe(const Rgba& p, const ToneMapDesc& d) {
  return "input (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ", " +
         std::to_string(p[3]) + ") curve " + std::to_string(int(d.curve)) + " exposure " + std::to_string(d.exposure);
}

Device make_device(uint32_t threads = 2, SimdTarget simd = SimdTarget::kBest) {
  return std::move(Device::create({.threads = threads, .simd = simd}).value());
}

// ---- Against the double-precision curves -------------------------------------

class ToneMapFormats : public ::testing::TestWithParam<Format> {};

TEST_P(ToneMapFormats, MatchesTheDoubleReferenceOnEveryCurveAndExposure) {
  const Format src_format = GetParam();
  Device device = make_device();
  const Frame frame = stored_as(test_frame(29, 23, 7), src_format);
  for (ToneMap curve : kCurves) {
    for (float exposure : kExposures) {
      const ToneMapDesc desc{.exposure = exposure, .curve = curve};
      const Output srgb = tone_map(device, frame, src_format, Format::kRGBA8_SRGB, desc);
      const Output unorm = tone_map(device, frame, src_format, Format::kRGBA8_UNORM, desc);
      const Output f32 = tone_map(device, frame, src_format, Format::kRGBA32_FLOAT, desc);
      const Output f16 = tone_map(device, frame, src_format, Format::kRGBA16_FLOAT, desc);
      ASSERT_TRUE(srgb.status.ok()) << srgb.status.error().message;
      ASSERT_TRUE(unorm.status.ok()) << unorm.status.error().message;
      ASSERT_TRUE(f32.status.ok()) << f32.status.error().message;
      ASSERT_TRUE(f16.status.ok()) << f16.status.error().message;
      // The pass encodes sRGB itself on UNORM targets: the same bytes.
      EXPECT_EQ(srgb.bytes, unorm.bytes) << "curve " << int(curve) << " exposure " << exposure;
      int failures = 0;
      for (size_t i = 0; i < frame.pixels.size() && failures < 10; ++i) {
        const Rgba& p = frame.pixels[i];
        const auto want = reference(p, desc);
        const Vec3f scalar = post::tone_map_reference({p[0], p[1], p[2]}, desc);
        const float scalar_c[3] = {scalar.x, scalar.y, scalar.z};
        const float want_alpha = float(alpha_reference(p[3]));
        for (int c = 0; c < 4; ++c) {
          const double w = c < 3 ? want[c] : want_alpha;
          const float got = f32_at(f32.bytes, 4 * i + c);
          const int byte = int(srgb.bytes[4 * i + c]);
          const int want_byte = c < 3 ? srgb_byte(w) : int(std::lround(255.0 * w));
          bool bad = !(std::abs(double(got) - w) <= 1e-5) || std::abs(byte - want_byte) > 1;
          // The scalar reference is the shader's arithmetic: the same bits,
          // and after the 16-bit target's rounding the same half.
          const float exact = c < 3 ? scalar_c[c] : want_alpha;
          bad = bad || std::memcmp(&got, &exact, 4) != 0 || u16_at(f16.bytes, 4 * i + c) != float_to_half(exact);
          if (bad) {
            ++failures;
            ADD_FAILURE() << describe(p, desc) << " channel " << c << ": float " << got << " (scalar " << exact
                          << ", double " << w << "), byte " << byte << " (want " << want_byte << "), half 0x"
                          << std::hex << u16_at(f16.bytes, 4 * i + c) << std::dec;
          }
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sources, ToneMapFormats, ::testing::Values(Format::kRGBA32_FLOAT, Format::kRGBA16_FLOAT),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(ToneMap, EdgeValuesFollowTheInputRules) {
  // Channel by channel: NaN 0, +inf 1 after every curve, negatives 0.
  Device device = make_device();
  const Frame frame{4, 1, {{kNaN, kInf, -3.0f, kNaN}, {-kInf, 0.0f, -0.0f, kInf}, {kInf, kInf, kInf, -1.0f},
                           {1e-40f, kNaN, 1e30f, 0.5f}}};
  for (ToneMap curve : kCurves) {
    const Output run = tone_map(device, frame, Format::kRGBA32_FLOAT, Format::kRGBA32_FLOAT, {.curve = curve});
    ASSERT_TRUE(run.status.ok()) << run.status.error().message;
    auto at = [&](size_t px, int c) { return f32_at(run.bytes, 4 * px + c); };
    SCOPED_TRACE("curve " + std::to_string(int(curve)));
    // White from +inf in every channel; the alpha rules.
    for (int c = 0; c < 3; ++c) EXPECT_EQ(at(2, c), 1.0f);
    EXPECT_EQ(at(0, 3), 0.0f);
    EXPECT_EQ(at(1, 3), 1.0f);
    EXPECT_EQ(at(2, 3), 0.0f);
    EXPECT_EQ(at(3, 3), 0.5f);
    // All zero input is zero, with a positive sign.
    for (int c = 0; c < 3; ++c) EXPECT_EQ(std::signbit(at(1, c)) ? -1.0f : at(1, c), 0.0f) << c;
    if (curve == ToneMap::kAces) {
      // The fit's input matrix is all positive: one infinite channel is
      // large in all three of its channels, and the colour is white.
      for (int c = 0; c < 3; ++c) EXPECT_EQ(at(0, c), 1.0f) << c;
    } else {
      // Per channel: NaN 0, +inf 1, negatives 0.
      EXPECT_EQ(at(0, 0), 0.0f);
      EXPECT_EQ(at(0, 1), 1.0f);
      EXPECT_EQ(at(0, 2), 0.0f);
      EXPECT_EQ(at(3, 1), 0.0f);
      EXPECT_EQ(at(3, 2), 1.0f);
    }
  }
}

// ---- The ACES curve's shape -------------------------------------------------------

TEST(ToneMap, AcesIsMonotonicAndMapsZeroGreyAndHighlightsAsTheFitSays) {
  // Row 0: a grey ramp; rows 1-3: red, green, blue alone, each 0, then
  // 2^-14 to almost 2^10 in steps of 2^(1/16).
  constexpr uint32_t kSteps = 16 * 24 + 1;
  Frame frame{kSteps, 4, std::vector<Rgba>(kSteps * 4)};
  for (uint32_t i = 0; i < kSteps; ++i) {
    const float v = i == 0 ? 0.0f : float(std::exp2(double(i - 1) / 16.0 - 14.0));
    frame.pixels[i] = {v, v, v, 1};
    for (int c = 0; c < 3; ++c) {
      Rgba p{0, 0, 0, 1};
      p[c] = v;
      frame.pixels[kSteps * (1 + c) + i] = p;
    }
  }
  Device device = make_device();
  const Output run = tone_map(device, frame, Format::kRGBA32_FLOAT, Format::kRGBA32_FLOAT, {.curve = ToneMap::kAces});
  ASSERT_TRUE(run.status.ok()) << run.status.error().message;
  auto at = [&](uint32_t row, uint32_t i, int c) { return f32_at(run.bytes, 4 * (size_t(row) * kSteps + i) + c); };
  for (uint32_t row = 0; row < 4; ++row) {
    // Along the grey ramp every channel, along a channel's own ramp that
    // channel, never falls.
    for (int c = 0; c < 3; ++c) {
      if (row != 0 && c != int(row) - 1) continue;
      for (uint32_t i = 1; i < kSteps; ++i)
        ASSERT_GE(at(row, i, c), at(row, i - 1, c)) << "row " << row << " channel " << c << " step " << i;
      EXPECT_EQ(at(row, 0, c), 0.0f) << "row " << row;
      EXPECT_GT(at(row, kSteps - 1, c), 0.999f) << "row " << row << " channel " << c;
    }
  }
  // Grey 1000 is white, to within a thousandth.
  const Frame bright{1, 1, {{1000.0f, 1000.0f, 1000.0f, 1}}};
  const Output hi = tone_map(device, bright, Format::kRGBA32_FLOAT, Format::kRGBA32_FLOAT, {.curve = ToneMap::kAces});
  for (int c = 0; c < 3; ++c) EXPECT_GE(f32_at(hi.bytes, c), 0.999f);
  // Mid grey: each row of the input matrix sums to 1, so every channel of
  // the fit's space holds 0.18, and the output is f(0.18) times the row
  // sums of the output matrix.
  const Frame grey{1, 1, {{0.18f, 0.18f, 0.18f, 1}}};
  const Output mid = tone_map(device, grey, Format::kRGBA32_FLOAT, Format::kRGBA32_FLOAT, {.curve = ToneMap::kAces});
  const double f = aces_fit(double(0.18f));
  for (int c = 0; c < 3; ++c) {
    const double want = f * (kOut[c][0] + kOut[c][1] + kOut[c][2]);
    EXPECT_NEAR(f32_at(mid.bytes, c), want, 1e-5) << c;
  }
  // A darker grey than the 0.18 input: the toe of a filmic curve.
  EXPECT_LT(f, 0.18);
  EXPECT_GT(f, 0.05);
}

// ---- Bad arguments ------------------------------------------------------------------

TEST(ToneMapBadInput, EveryBadArgumentIsAnErrorAndLeavesTheDestination) {
  Device device = make_device();
  ToneMapper mapper = make_mapper(device);
  auto tex = [&](uint32_t w, uint32_t h, Format f, uint32_t samples = 1) {
    return must(device.create_texture({.width = w, .height = h, .format = f, .samples = samples}));
  };
  const Texture src = tex(16, 8, Format::kRGBA16_FLOAT);
  const Texture dst = tex(16, 8, Format::kRGBA8_SRGB);
  const std::vector<std::byte> marker(16 * 8 * 4, std::byte{0x5A});
  ASSERT_TRUE(device.write_texture(dst, marker).ok());
  const Texture stale = tex(16, 8, Format::kRGBA32_FLOAT);
  ASSERT_TRUE(device.destroy(stale).ok());

  struct Case {
    const char* what;
    Texture src, dst;
    ToneMapDesc desc;
    ErrorCode code;
  };
  const Case cases[] = {
      {"different sizes", src, tex(16, 9, Format::kRGBA8_SRGB), {}, ErrorCode::kInvalidSize},
      {"multisampled source", tex(16, 8, Format::kRGBA16_FLOAT, 4), dst, {}, ErrorCode::kInvalidArgument},
      {"multisampled destination", src, tex(16, 8, Format::kRGBA8_SRGB, 4), {}, ErrorCode::kInvalidArgument},
      {"depth source", tex(16, 8, Format::kD32_FLOAT), dst, {}, ErrorCode::kUnsupported},
      {"depth destination", src, tex(16, 8, Format::kD24_UNORM_S8_UINT), {}, ErrorCode::kUnsupported},
      {"8-bit source", tex(16, 8, Format::kRGBA8_UNORM), dst, {}, ErrorCode::kUnsupported},
      {"RGB565 destination", src, tex(16, 8, Format::kRGB565_UNORM), {}, ErrorCode::kUnsupported},
      {"no source", Texture{}, dst, {}, ErrorCode::kInvalidHandle},
      {"no destination", src, Texture{}, {}, ErrorCode::kInvalidHandle},
      {"destroyed source", stale, dst, {}, ErrorCode::kInvalidHandle},
      {"src == dst", src, src, {}, ErrorCode::kInvalidArgument},
      {"exposure 0", src, dst, {.exposure = 0.0f}, ErrorCode::kInvalidArgument},
      {"exposure NaN", src, dst, {.exposure = kNaN}, ErrorCode::kInvalidArgument},
      {"exposure negative", src, dst, {.exposure = -1.0f}, ErrorCode::kInvalidArgument},
      {"exposure infinite", src, dst, {.exposure = kInf}, ErrorCode::kInvalidArgument},
      {"unknown curve", src, dst, {.curve = ToneMap(7)}, ErrorCode::kInvalidArgument},
      {"background above 1", src, dst, {.composite = true, .background = {0, 2, 0, 1}}, ErrorCode::kInvalidArgument},
      {"background negative", src, dst, {.composite = true, .background = {0, 0, 0, -1}},
       ErrorCode::kInvalidArgument},
      {"background NaN", src, dst, {.composite = true, .background = {kNaN, 0, 0, 1}}, ErrorCode::kInvalidArgument},
  };
  for (const Case& c : cases) {
    const Status s = mapper.apply(c.src, c.dst, c.desc);
    ASSERT_FALSE(s.ok()) << c.what;
    EXPECT_EQ(s.error().code, c.code) << c.what << ": " << s.error().message;
    EXPECT_EQ(s.error().message.rfind("ToneMapper::apply: ", 0), 0u) << s.error().message;
  }
  // A handle from another device is not this one's.
  Device other = make_device();
  const Texture foreign = must(other.create_texture({.width = 16, .height = 8, .format = Format::kRGBA16_FLOAT}));
  EXPECT_EQ(mapper.apply(foreign, dst, {}).error().code, ErrorCode::kInvalidHandle);

  // While a pass is open: refused, and that pass still ends normally.
  const Texture target = tex(4, 4, Format::kRGBA8_UNORM);
  ASSERT_TRUE(device.begin_pass({.color = {{{.texture = target}}}}).ok());
  const Status in_pass = mapper.apply(src, dst, {});
  ASSERT_FALSE(in_pass.ok());
  EXPECT_EQ(in_pass.error().code, ErrorCode::kInvalidState) << in_pass.error().message;
  EXPECT_TRUE(device.end_pass().ok());

  std::vector<std::byte> after(marker.size());
  ASSERT_TRUE(device.read_texture(dst, after).ok());
  EXPECT_EQ(after, marker) << "a refused call wrote the destination";
  // And the mapper still works.
  EXPECT_TRUE(mapper.apply(src, dst, {}).ok());

  // A moved-from mapper says so.
  ToneMapper moved = std::move(mapper);
  EXPECT_EQ(mapper.apply(src, dst, {}).error().code, ErrorCode::kInvalidState);  // NOLINT(bugprone-use-after-move)
  EXPECT_TRUE(moved.apply(src, dst, {}).ok());
}

// ---- Compositing over a background colour ----------------------------------------

// With composite, every pixel (premultiplied: colour times alpha) is the
// scalar reference's bits on a float target and, in double, the curve of
// rgb / a laid over the background: within 1e-5 and 1 in a byte. An empty
// pixel is the background exactly, whatever the curve and exposure.
TEST(ToneMap, CompositesThePremultipliedSceneOverTheBackgroundInDisplaySpace) {
  Device device = make_device();
  Frame frame = test_frame(29, 23, 5);
  // Premultiplied, as a scene cleared to transparent holds it.
  for (size_t i = 400; i < frame.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) frame.pixels[i][c] *= frame.pixels[i][3];
  frame.pixels[401] = {0, 0, 0, 0};
  frame = stored_as(frame, Format::kRGBA32_FLOAT);
  const float grey = tessera::detail::kSrgbDecode[128];  // #808080
  const Rgba backgrounds[] = {{grey, grey, grey, 1}, {1, 0.5f, 0, 0.5f}, {0, 0, 0, 0}};
  for (const Rgba& bg : backgrounds) {
    for (ToneMap curve : kCurves) {
      const ToneMapDesc desc{.exposure = 1.5f, .curve = curve, .composite = true, .background = bg};
      const Output f32 = tone_map(device, frame, Format::kRGBA32_FLOAT, Format::kRGBA32_FLOAT, desc);
      const Output srgb = tone_map(device, frame, Format::kRGBA32_FLOAT, Format::kRGBA8_SRGB, desc);
      ASSERT_TRUE(f32.status.ok() && srgb.status.ok()) << f32.status.error().message;
      int failures = 0;
      for (size_t i = 0; i < frame.pixels.size() && failures < 10; ++i) {
        const Rgba& p = frame.pixels[i];
        const Vec4f exact = post::tone_map_pixel_reference(Vec4f{p[0], p[1], p[2], p[3]}, desc);
        // In double: un-premultiplied, the curve, then over bg.
        const double a = alpha_reference(p[3]);
        Rgba straight = {0, 0, 0, 1};
        for (int c = 0; c < 3; ++c) straight[c] = a > 0.0 ? float(double(p[c]) / a) : 0.0f;
        const auto curved = reference(straight, desc);
        const double out_a = double(bg[3]) + a * (1.0 - double(bg[3]));
        for (int c = 0; c < 4; ++c) {
          double w = out_a;
          if (c < 3) w = out_a > 0.0 ? (curved[c] * a + double(bg[c]) * double(bg[3]) * (1.0 - a)) / out_a : 0.0;
          const float got = f32_at(f32.bytes, 4 * i + c);
          const float e = c == 0 ? exact.x : c == 1 ? exact.y : c == 2 ? exact.z : exact.w;
          const int byte = int(srgb.bytes[4 * i + c]);
          const int want_byte = c < 3 ? srgb_byte(w) : int(std::lround(255.0 * w));
          // Dividing by a tiny alpha magnifies the float rounding of the
          // source's rgb / a: the double reference is looser there.
          const double tol = a > 1e-3 ? 1e-5 : 1e-3;
          if (std::memcmp(&got, &e, 4) != 0 || !(std::abs(double(got) - w) <= tol) ||
              std::abs(byte - want_byte) > 1) {
            ++failures;
            ADD_FAILURE() << describe(p, desc) << " over (" << bg[0] << ", " << bg[1] << ", " << bg[2] << ", "
                          << bg[3] << ") channel " << c << ": float " << got << " (scalar " << e << ", double " << w
                          << "), byte " << byte << " (want " << want_byte << ")";
          }
        }
      }
      // The empty pixel: the background itself, bit for bit.
      for (int c = 0; c < 4; ++c) {
        const float want = bg[3] > 0.0f || c == 3 ? bg[c] : 0.0f;
        EXPECT_EQ(f32_at(f32.bytes, 4 * 401 + c), want) << "channel " << c;
      }
    }
  }
  // #808080 over nothing is the byte 128 on an sRGB target.
  const Frame empty{4, 4, std::vector<Rgba>(16, Rgba{0, 0, 0, 0})};
  const ToneMapDesc over_grey{.composite = true, .background = {grey, grey, grey, 1}};
  const Output out = tone_map(device, empty, Format::kRGBA16_FLOAT, Format::kRGBA8_SRGB, over_grey);
  ASSERT_TRUE(out.status.ok());
  for (size_t i = 0; i < out.bytes.size(); ++i) EXPECT_EQ(int(out.bytes[i]), i % 4 == 3 ? 255 : 128) << i;
}

// ---- Determinism -------------------------------------------------------------------

TEST(ToneMap, SameBytesForEveryThreadCountAndSimdTarget) {
  // Larger than one tile and not a multiple of any, so tiles and quads end
  // inside the image.
  const Frame frame = test_frame(203, 141, 11);
  std::vector<std::byte> first_srgb, first_f32;
  for (SimdTarget simd : device_targets()) {
    for (uint32_t threads : {1u, 2u, 3u}) {
      SCOPED_TRACE(std::string(to_string(simd)) + ", " + std::to_string(threads) + " threads");
      Device device = make_device(threads, simd);
      const ToneMapDesc desc{.exposure = 1.5f, .curve = ToneMap::kAces};
      const Output srgb = tone_map(device, frame, Format::kRGBA16_FLOAT, Format::kRGBA8_SRGB, desc);
      const Output f32 = tone_map(device, frame, Format::kRGBA32_FLOAT, Format::kRGBA32_FLOAT, desc);
      ASSERT_TRUE(srgb.status.ok() && f32.status.ok());
      if (first_srgb.empty()) {
        first_srgb = srgb.bytes;
        first_f32 = f32.bytes;
        continue;
      }
      EXPECT_TRUE(srgb.bytes == first_srgb);
      EXPECT_TRUE(f32.bytes == first_f32);
    }
  }
}

}  // namespace
}  // namespace tessera::test
