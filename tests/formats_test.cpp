// The colour and depth formats beyond the tile layouts' own (types.hpp):
// BGRA8, RGBA8_SRGB, RGB565 (with the ordered dither), RG8, RGBA16F, D16
// and D32F_S8, through the whole pipeline. Expected values come from the
// formats' definitions, written here independently of the library: the
// sRGB curve in double precision, half floats by their bit patterns, the
// Bayer matrix, 16-bit depth rounding. Kernels run on every SIMD target
// this CPU has, and must give the same bytes on each.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "output/blend.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/detail/srgb_tables.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"

namespace tessera::test {
namespace {

using Color = std::array<float, 4>;

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}


constexpr Format kNewFormats[] = {Format::kBGRA8_UNORM,  Format::kRGBA8_SRGB, Format::kRGB565_UNORM,
                                  Format::kRG8_UNORM,    Format::kRGBA16_FLOAT, Format::kD16_UNORM,
                                  Format::kD32_FLOAT_S8_UINT};
constexpr Format kAllFormats[] = {Format::kR8_UNORM,     Format::kRGBA8_UNORM,   Format::kRGBA32_FLOAT,
                                  Format::kD32_FLOAT,    Format::kD24_UNORM_S8_UINT, Format::kBGRA8_UNORM,
                                  Format::kRGBA8_SRGB,   Format::kRGB565_UNORM,  Format::kRG8_UNORM,
                                  Format::kRGBA16_FLOAT, Format::kD16_UNORM,     Format::kD32_FLOAT_S8_UINT};

// ---- Independent definitions ------------------------------------------------

// IEC 61966-2-1 in double.
double srgb_decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double srgb_encode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

uint16_t u16_at(const std::vector<std::byte>& v, size_t i) {
  uint16_t h;
  std::memcpy(&h, v.data() + 2 * i, 2);
  return h;
}
uint32_t u32_at(const std::vector<std::byte>& v, size_t i) {
  uint32_t w;
  std::memcpy(&w, v.data() + 4 * i, 4);
  return w;
}
float f32_at(const std::vector<std::byte>& v, size_t i) {
  float f;
  std::memcpy(&f, v.data() + 4 * i, 4);
  return f;
}
uint32_t bits_of(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}
float float_of(uint32_t b) {
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

// ---- A pass over flat-coloured cells ------------------------------------------

constexpr uint32_t kSize = 16, kCell = 4, kPerRow = kSize / kCell, kCells = kPerRow * kPerRow;

struct Cell {
  Color color{0, 0, 0, 1};
  float z_ndc = 0.0f;
};

// Two triangles per cell for FlatColor or EightColor ({pos, color}).
std::vector<float> cell_vertices(const std::vector<Cell>& cells, uint32_t cell = kCell) {
  std::vector<float> v;
  const uint32_t per_row = kSize / cell;
  for (uint32_t i = 0; i < cells.size(); ++i) {
    const float x0 = float((i % per_row) * cell), y0 = float((i / per_row) * cell), s = float(cell);
    const float corners[4][2] = {{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      v.insert(v.end(), {corners[k][0], corners[k][1], cells[i].z_ndc, 1.0f});
      v.insert(v.end(), cells[i].color.begin(), cells[i].color.end());
    }
  }
  return v;
}

struct DrawItem {
  Program program;
  PipelineDesc pipeline{};
  std::vector<float> vertices;  // 8 floats per vertex
};

struct PassSpec {
  std::vector<Format> colors{Format::kRGBA8_UNORM};
  std::vector<std::vector<std::byte>> before;  // per colour target; empty: cleared
  Color clear_color{0, 0, 0, 0};
  Format depth = Format::kUndefined;
  std::vector<std::byte> depth_before;  // empty: cleared
  float clear_depth = 1.0f;
  uint8_t clear_stencil = 0;
  uint32_t width = kSize, height = kSize;
  Viewport viewport{};
  Scissor clear_rect{};  // set: the `before` contents are loaded and cleared inside it
};

struct Output {
  std::vector<std::vector<std::byte>> color;
  std::vector<std::byte> depth;
  std::string error;  // the first refusal, if any
};

Output run(const PassSpec& spec, const std::vector<DrawItem>& draws, SimdTarget simd = SimdTarget::kBest,
           uint32_t tile_size = 0, uint32_t threads = 2) {
  Output out;
  auto dev = Device::create({.threads = threads, .tile_size = tile_size, .simd = simd});
  if (!dev) {
    out.error = dev.error().message;
    return out;
  }
  PassDesc pass;
  pass.color_count = uint32_t(spec.colors.size());
  std::vector<Texture> colors;
  for (size_t i = 0; i < spec.colors.size(); ++i) {
    colors.push_back(must(dev->create_texture({.width = spec.width, .height = spec.height, .format = spec.colors[i]})));
    const bool keep = i < spec.before.size() && !spec.before[i].empty();
    if (keep) {
      EXPECT_TRUE(dev->write_texture(colors.back(), spec.before[i]).ok());
    }
    pass.color[i] = {.texture = colors.back(), .clear = !keep || spec.clear_rect.width != 0,
                     .clear_color = spec.clear_color};
  }
  Texture depth{};
  if (spec.depth != Format::kUndefined) {
    depth = must(dev->create_texture({.width = spec.width, .height = spec.height, .format = spec.depth}));
    if (!spec.depth_before.empty()) {
      EXPECT_TRUE(dev->write_texture(depth, spec.depth_before).ok());
    }
    pass.depth = {.texture = depth,
                  .clear = spec.depth_before.empty() || spec.clear_rect.width != 0,
                  .clear_depth = spec.clear_depth,
                  .clear_stencil = spec.clear_stencil};
  }
  pass.viewport = spec.viewport;
  pass.clear_rect = spec.clear_rect;
  if (Status s = dev->begin_pass(pass); !s) {
    out.error = s.error().message;
    return out;
  }
  TestUniforms u;
  u.mvp = window_to_clip(spec.width, spec.height);
  for (const DrawItem& d : draws) {
    auto pipe = dev->create_pipeline(d.program, d.pipeline);
    if (!pipe) {
      out.error = pipe.error().message;
      break;
    }
    const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(d.vertices))}));
    DrawDesc dd;
    dd.vertex_buffers[0] = {vb, 0};
    dd.count = uint32_t(d.vertices.size() / 8);
    dd.uniforms = as_bytes(u);
    if (Status s = dev->draw(*pipe, dd); !s && out.error.empty()) out.error = s.error().message;
  }
  EXPECT_TRUE(dev->end_pass().ok());
  for (size_t i = 0; i < colors.size(); ++i) {
    out.color.emplace_back(size_t(spec.width) * spec.height * bytes_per_pixel(spec.colors[i]));
    EXPECT_TRUE(dev->read_texture(colors[i], out.color.back()).ok());
  }
  if (depth.valid()) {
    out.depth.resize(size_t(spec.width) * spec.height * bytes_per_pixel(spec.depth));
    EXPECT_TRUE(dev->read_texture(depth, out.depth).ok());
  }
  return out;
}

uint32_t cell_of(uint32_t x, uint32_t y) { return (y / kCell) * kPerRow + x / kCell; }

// ---- Names, sizes, the format predicates ---------------------------------------

TEST(Formats, NamesSizesAndKinds) {
  struct Want {
    Format f;
    const char* name;
    uint32_t bytes;
    bool color, depth, stencil;
  };
  const Want want[] = {
      {Format::kBGRA8_UNORM, "BGRA8_UNORM", 4, true, false, false},
      {Format::kRGBA8_SRGB, "RGBA8_SRGB", 4, true, false, false},
      {Format::kRGB565_UNORM, "RGB565_UNORM", 2, true, false, false},
      {Format::kRG8_UNORM, "RG8_UNORM", 2, true, false, false},
      {Format::kRGBA16_FLOAT, "RGBA16_FLOAT", 8, true, false, false},
      {Format::kD16_UNORM, "D16_UNORM", 2, false, true, false},
      {Format::kD32_FLOAT_S8_UINT, "D32_FLOAT_S8_UINT", 8, false, true, true},
      {Format::kD24_UNORM_S8_UINT, "D24_UNORM_S8_UINT", 4, false, true, true},
  };
  for (const Want& w : want) {
    EXPECT_STREQ(to_string(w.f), w.name);
    EXPECT_EQ(bytes_per_pixel(w.f), w.bytes) << w.name;
    EXPECT_EQ(is_color_format(w.f), w.color) << w.name;
    EXPECT_EQ(is_depth_format(w.f), w.depth) << w.name;
    EXPECT_EQ(has_stencil(w.f), w.stencil) << w.name;
  }
}

// ---- read_texture / write_texture, and a load and store through a pass ---------

// Bytes every pixel of which is a valid texel of f (depth in [0, 1], the
// unused bytes of D32F_S8's stencil word zero), at random.
std::vector<std::byte> random_texels(Rng& rng, Format f, size_t pixels) {
  std::vector<std::byte> out(pixels * bytes_per_pixel(f));
  for (auto& b : out) b = std::byte(rng.next() & 0xFF);
  for (size_t i = 0; i < pixels; ++i) {
    if (f == Format::kD32_FLOAT || f == Format::kD32_FLOAT_S8_UINT) {
      const float d = float(rng.uniform(0.0, 1.0));
      std::memcpy(out.data() + bytes_per_pixel(f) * i, &d, 4);
    }
    if (f == Format::kD32_FLOAT_S8_UINT) std::memset(out.data() + 8 * i + 5, 0, 3);
    if (f == Format::kRGBA32_FLOAT) {
      for (int c = 0; c < 4; ++c) {
        const float v = float(rng.uniform(-2.0, 2.0));
        std::memcpy(out.data() + 16 * i + 4 * size_t(c), &v, 4);
      }
    }
    if (f == Format::kRGBA16_FLOAT) {
      // Keep NaNs out: a pass stores float_to_half of the widened NaN,
      // which is the quiet NaN with the same top payload bits, not always
      // the same bits.
      for (int c = 0; c < 4; ++c) {
        uint16_t h;
        std::memcpy(&h, out.data() + 8 * i + 2 * size_t(c), 2);
        if ((h & 0x7C00) == 0x7C00) h = uint16_t(h & ~0x4000);
        std::memcpy(out.data() + 8 * i + 2 * size_t(c), &h, 2);
      }
    }
  }
  return out;
}

TEST(Formats, WriteThenReadEveryFormat) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  Rng rng(0xF0F0);
  for (Format f : kAllFormats) {
    for (auto [w, h] : {std::pair{1u, 1u}, std::pair{37u, 21u}}) {
      const Texture t = must(dev->create_texture({.width = w, .height = h, .format = f}));
      const auto data = random_texels(rng, f, size_t(w) * h);
      ASSERT_TRUE(dev->write_texture(t, data).ok()) << to_string(f);
      std::vector<std::byte> back(data.size());
      ASSERT_TRUE(dev->read_texture(t, back).ok()) << to_string(f);
      EXPECT_EQ(back, data) << to_string(f) << " " << w << "x" << h;
      std::vector<std::byte> wrong(data.size() + 1);
      EXPECT_FALSE(dev->write_texture(t, wrong).ok()) << to_string(f);
      EXPECT_FALSE(dev->read_texture(t, wrong).ok()) << to_string(f);
    }
  }
}

// A pass that loads every tile and stores it back unchanged (colour write
// mask 0; depth test NEVER) gives back the bytes written: tile load and
// store convert losslessly, on partial tiles and blocks, for every tile
// size and SIMD target.
TEST(Formats, LoadAndStoreThroughAPassKeepEveryByte) {
  Rng rng(0x10AD);
  const uint32_t w = 37, h = 21;
  for (Format f : kAllFormats) {
    PassSpec spec;
    spec.width = w, spec.height = h;
    DrawItem d{FlatColor_program(), {}, {}};
    const float cs[4][2] = {{0, 0}, {float(w), 0}, {float(w), float(h)}, {0, float(h)}};
    for (int k : {0, 1, 2, 0, 2, 3}) d.vertices.insert(d.vertices.end(), {cs[k][0], cs[k][1], 0, 1, 0.3f, 0.6f, 0.9f, 0.5f});
    if (is_color_format(f)) {
      spec.colors = {f};
      spec.before = {random_texels(rng, f, size_t(w) * h)};
      d.pipeline.blend[0].write_mask = 0;
    } else {
      spec.colors = {Format::kRGBA8_UNORM};
      spec.before = {random_texels(rng, Format::kRGBA8_UNORM, size_t(w) * h)};
      spec.depth = f;
      spec.depth_before = random_texels(rng, f, size_t(w) * h);
      d.pipeline.depth = {.test = true, .write = true, .compare = Compare::kNever};
    }
    for (SimdTarget simd : device_targets()) {
      for (uint32_t tile : {16u, 32u}) {
        const Output out = run(spec, {d}, simd, tile);
        ASSERT_TRUE(out.error.empty()) << out.error;
        EXPECT_EQ(out.color[0], spec.before[0]) << to_string(f) << " " << to_string(simd) << " tile " << tile;
        if (!is_color_format(f)) {
          EXPECT_EQ(out.depth, spec.depth_before) << to_string(f) << " " << to_string(simd) << " tile " << tile;
        }
      }
    }
  }
}

// ---- Clears ---------------------------------------------------------------------

TEST(Formats, ClearsStoreWhatTheFormatHolds) {
  const Color c{0.5f, 0.25f, 1.0f, 0.2f};
  auto clear_bytes = [&](Format f) {
    PassSpec spec;
    spec.colors = {f};
    spec.clear_color = c;
    spec.width = 5, spec.height = 3;  // the clear reaches every pixel of a partial tile
    const Output out = run(spec, {});
    EXPECT_TRUE(out.error.empty()) << out.error;
    return out.color.empty() ? std::vector<std::byte>{} : out.color[0];
  };
  const auto bgra = clear_bytes(Format::kBGRA8_UNORM);
  // 0.5 -> 128, 0.25 -> 64, 1 -> 255, 0.2 -> 51; bytes B, G, R, A.
  EXPECT_EQ(u32_at(bgra, 14), 255u | 64u << 8 | 128u << 16 | 51u << 24);
  const auto srgb = clear_bytes(Format::kRGBA8_SRGB);
  // encode(0.5) = 0.7354 -> 188, encode(0.25) = 0.5371 -> 137; alpha linear.
  EXPECT_EQ(u32_at(srgb, 0), 188u | 137u << 8 | 255u << 16 | 51u << 24);
  const auto rgb565 = clear_bytes(Format::kRGB565_UNORM);
  // 0.5 * 31 + 0.5 = 16, 0.25 * 63 + 0.5 = 16, 31.
  EXPECT_EQ(u16_at(rgb565, 7), uint16_t(16 << 11 | 16 << 5 | 31));
  const auto rg8 = clear_bytes(Format::kRG8_UNORM);
  EXPECT_EQ(u16_at(rg8, 3), uint16_t(128 | 64 << 8));
  PassSpec half_spec;
  half_spec.colors = {Format::kRGBA16_FLOAT};
  half_spec.clear_color = {0.1f, -65520.0f, 1.0f + 0x1p-11f, 3e-8f};
  half_spec.width = 5, half_spec.height = 3;
  const Output half = run(half_spec, {});
  ASSERT_TRUE(half.error.empty()) << half.error;
  // 0.1 -> 0x2E66; -65520 -> -inf; 1 + 2^-11 (a tie) -> 1.0 (even); 3e-8
  // is past half of 2^-24 (2.98e-8): the least subnormal.
  for (size_t i = 0; i < 15; ++i) {
    EXPECT_EQ(u16_at(half.color[0], 4 * i + 0), 0x2E66);
    EXPECT_EQ(u16_at(half.color[0], 4 * i + 1), 0xFC00);
    EXPECT_EQ(u16_at(half.color[0], 4 * i + 2), 0x3C00);
    EXPECT_EQ(u16_at(half.color[0], 4 * i + 3), 0x0001);
  }
  // Depth: D16 rounds d * 65535; D32F_S8 keeps the float and the stencil.
  PassSpec ds;
  ds.width = 5, ds.height = 3;
  ds.depth = Format::kD16_UNORM;
  ds.clear_depth = 0.3f;
  const Output d16 = run(ds, {});
  ASSERT_TRUE(d16.error.empty()) << d16.error;
  EXPECT_EQ(u16_at(d16.depth, 9), uint16_t(0.3f * 65535.0f + 0.5f));
  ds.depth = Format::kD32_FLOAT_S8_UINT;
  ds.clear_stencil = 0xA5;
  const Output d32s8 = run(ds, {});
  ASSERT_TRUE(d32s8.error.empty()) << d32s8.error;
  EXPECT_EQ(f32_at(d32s8.depth, 2 * 9), 0.3f);
  EXPECT_EQ(u32_at(d32s8.depth, 2 * 9 + 1), 0xA5u);
}

// A clear limited to a rectangle stores the same converted values inside
// it and keeps every byte outside, in every format.
TEST(Formats, ClearRectangleConvertsInsideAndKeepsOutside) {
  Rng rng(0xC1EA);
  const uint32_t w = 37, h = 21;
  const Scissor rect{.x = 5, .y = 3, .width = 20, .height = 9};
  for (Format f : kAllFormats) {
    PassSpec spec;
    spec.width = w, spec.height = h;
    spec.clear_rect = rect;
    spec.clear_color = {0.5f, 0.25f, 1.0f, 0.2f};
    spec.clear_depth = 0.3f;
    spec.clear_stencil = 0x5A;
    if (is_color_format(f)) {
      spec.colors = {f};
      spec.before = {random_texels(rng, f, size_t(w) * h)};
    } else {
      spec.before = {random_texels(rng, Format::kRGBA8_UNORM, size_t(w) * h)};
      spec.depth = f;
      spec.depth_before = random_texels(rng, f, size_t(w) * h);
    }
    const Output out = run(spec, {});
    ASSERT_TRUE(out.error.empty()) << out.error;
    // The whole-target clear of the same values, for what inside must hold.
    PassSpec whole = spec;
    whole.clear_rect = {};
    whole.before = {};
    whole.depth_before = {};
    const Output cleared = run(whole, {});
    const std::vector<std::byte>& got = is_color_format(f) ? out.color[0] : out.depth;
    const std::vector<std::byte>& before = is_color_format(f) ? spec.before[0] : spec.depth_before;
    const std::vector<std::byte>& inside = is_color_format(f) ? cleared.color[0] : cleared.depth;
    const uint32_t bpp = bytes_per_pixel(f);
    for (uint32_t y = 0; y < h; ++y) {
      for (uint32_t x = 0; x < w; ++x) {
        const size_t i = size_t(y) * w + x;
        const bool in = x >= 5 && x < 25 && y >= 3 && y < 12;
        ASSERT_EQ(std::memcmp(got.data() + bpp * i, (in ? inside : before).data() + bpp * i, bpp), 0)
            << to_string(f) << " pixel " << x << "," << y << (in ? " inside" : " outside");
      }
    }
  }
}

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

uint16_t pack565(uint32_t r, uint32_t g, uint32_t b) { return uint16_t(r << 11 | g << 5 | b); }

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

// ---- Several targets, mixed formats -----------------------------------------

// Eight targets at once, each its own output and blend state, in formats
// of one layout mixed (RGBA8, sRGB, BGRA8, RGB565, RG8), against the
// scalar reference per target.
TEST(Formats, EightMixedTargetsInOnePass) {
  const Format formats[8] = {Format::kRGBA8_UNORM, Format::kRGBA8_SRGB,   Format::kBGRA8_UNORM,
                             Format::kRGB565_UNORM, Format::kRG8_UNORM,   Format::kRGBA8_SRGB,
                             Format::kRGBA8_UNORM, Format::kRGB565_UNORM};
  Rng rng(0x8888);
  std::vector<Cell> cells(kCells);
  for (auto& c : cells)
    c.color = {float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1))};
  PassSpec spec;
  spec.colors.assign(formats, formats + 8);
  for (Format f : formats) spec.before.push_back(random_texels(rng, f, size_t(kSize) * kSize));
  DrawItem d{EightColor_program(), {}, cell_vertices(cells)};
  d.pipeline.dither = true;
  for (int t = 0; t < 8; ++t) {
    if (t % 2 == 1) d.pipeline.blend[size_t(t)] = kBlendAlpha;
    if (t == 6) d.pipeline.blend[size_t(t)].write_mask = kWriteR | kWriteA;
  }
  for (SimdTarget simd : device_targets()) {
    const Output out = run(spec, {d}, simd);
    ASSERT_TRUE(out.error.empty()) << out.error;
    for (int t = 0; t < 8; ++t) {
      const uint32_t bpp = bytes_per_pixel(formats[t]);
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const size_t i = size_t(y) * kSize + x;
          const Color& in = cells[cell_of(x, y)].color;
          const float src[4] = {in[size_t(t % 4)], in[size_t((t + 1) % 4)], float(t) / 7.0f, float(8 - t) / 8.0f};
          const float zero[4] = {0, 0, 0, 0};
          const uint32_t want = detail::write_rgba8_reference(
              d.pipeline.blend[size_t(t)], encoding_of(formats[t], true), false, LogicOp::kCopy, src, src, zero,
              tile_word_of(formats[t], spec.before[size_t(t)].data() + bpp * i), block_lane(x, y));
          std::byte want_texel[4];
          texel_of_tile_word(formats[t], want, want_texel);
          ASSERT_EQ(std::memcmp(out.color[size_t(t)].data() + bpp * i, want_texel, bpp), 0)
              << "target " << t << " " << to_string(formats[t]) << " " << to_string(simd) << " pixel " << x << ","
              << y;
        }
      }
    }
  }
  // RGBA32F and RGBA16F share the float layout.
  PassSpec fl;
  fl.colors = {Format::kRGBA32_FLOAT, Format::kRGBA16_FLOAT};
  const Output out = run(fl, {DrawItem{EightColor_program(), {}, cell_vertices(cells)}});
  ASSERT_TRUE(out.error.empty()) << out.error;
  EXPECT_EQ(f32_at(out.color[0], 4 * 17), cells[cell_of(1, 1)].color[0]);
  EXPECT_EQ(u16_at(out.color[1], 4 * 17), float_to_half(cells[cell_of(1, 1)].color[1]));
}

// Eight targets of one plain format (the kernel without fixed-function
// state), each with its own output: RGBA8 bytes and RGBA32F floats.
TEST(Formats, EightPlainTargetsInOnePass) {
  Rng rng(0x8008);
  std::vector<Cell> cells(kCells);
  for (auto& c : cells)
    c.color = {float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1))};
  for (Format f : {Format::kRGBA8_UNORM, Format::kRGBA32_FLOAT}) {
    for (SimdTarget simd : device_targets()) {
      PassSpec spec;
      spec.colors.assign(8, f);
      const Output out = run(spec, {DrawItem{EightColor_program(), {}, cell_vertices(cells)}}, simd);
      ASSERT_TRUE(out.error.empty()) << out.error;
      for (int t = 0; t < 8; ++t) {
        for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
          const Color& in = cells[cell_of(uint32_t(i % kSize), uint32_t(i / kSize))].color;
          const float want[4] = {in[size_t(t % 4)], in[size_t((t + 1) % 4)], float(t) / 7.0f, float(8 - t) / 8.0f};
          for (int c = 0; c < 4; ++c) {
            if (f == Format::kRGBA8_UNORM) {
              ASSERT_EQ(uint8_t(out.color[size_t(t)][4 * i + size_t(c)]), detail::float_to_unorm8(want[c]))
                  << to_string(simd) << " target " << t << " pixel " << i;
            } else {
              ASSERT_EQ(f32_at(out.color[size_t(t)], 4 * i + size_t(c)), want[c])
                  << to_string(simd) << " target " << t << " pixel " << i;
            }
          }
        }
      }
    }
  }
}

// ---- The accumulation buffer -----------------------------------------------------

// accumulate reads every colour format as a shader would (sRGB decoded,
// BGRA8 reordered, RGB565 as v / 31 and v / 63, RG8 with blue 0 and alpha
// 1, halves widened) and kReturn stores as a draw without blending does.
TEST(Formats, AccumulateReadsAndWritesEveryColourFormat) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  const Texture accum = must(dev->create_texture({.width = 1, .height = 1, .format = Format::kRGBA32_FLOAT}));
  struct Case {
    Format f;
    std::vector<uint8_t> texel;
    Color seen;  // as accumulate loads it
  };
  const float third = half_to_float(0x3555);  // the half nearest 1/3
  const Case cases[] = {
      {Format::kBGRA8_UNORM, {51, 102, 153, 204}, {0.6f, 0.4f, 0.2f, 0.8f}},
      {Format::kRGBA8_SRGB, {188, 0, 255, 51}, {detail::kSrgbDecode[188], 0.0f, 1.0f, 0.2f}},
      {Format::kRGB565_UNORM, {uint8_t(pack565(10, 21, 31)), uint8_t(pack565(10, 21, 31) >> 8)},
       {10.0f / 31, 21.0f / 63, 1.0f, 1.0f}},
      {Format::kRG8_UNORM, {255, 51}, {1.0f, 0.2f, 0.0f, 1.0f}},
      {Format::kRGBA16_FLOAT, {0x55, 0x35, 0x00, 0x3C, 0x00, 0xC0, 0x00, 0x00}, {third, 1.0f, -2.0f, 0.0f}},
  };
  for (const Case& c : cases) {
    const Texture t = must(dev->create_texture({.width = 1, .height = 1, .format = c.f}));
    ASSERT_TRUE(dev->write_texture(t, std::as_bytes(std::span(c.texel))).ok());
    ASSERT_TRUE(dev->accumulate(AccumOp::kLoad, accum, t, 1.0f).ok());
    std::vector<std::byte> a(16);
    ASSERT_TRUE(dev->read_texture(accum, a).ok());
    for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(f32_at(a, size_t(k)), c.seen[size_t(k)]) << to_string(c.f) << " " << k;
    // Returned unchanged, every texel comes back as it was.
    ASSERT_TRUE(dev->accumulate(AccumOp::kReturn, accum, t, 1.0f).ok());
    std::vector<std::byte> back(c.texel.size());
    ASSERT_TRUE(dev->read_texture(t, back).ok());
    EXPECT_EQ(std::memcmp(back.data(), c.texel.data(), back.size()), 0) << to_string(c.f);
  }
}

// ---- What must be refused -------------------------------------------------------

TEST(Formats, BadStateIsRefused) {
  // Formats of different tile layouts in one pass.
  const std::pair<Format, Format> mixes[] = {{Format::kRGBA8_UNORM, Format::kRGBA16_FLOAT},
                                             {Format::kR8_UNORM, Format::kRG8_UNORM},
                                             {Format::kRGBA8_SRGB, Format::kRGBA32_FLOAT},
                                             {Format::kRGBA16_FLOAT, Format::kRGB565_UNORM}};
  for (auto [a, b] : mixes) {
    PassSpec spec;
    spec.colors = {a, b};
    const Output out = run(spec, {});
    EXPECT_NE(out.error.find("must share a tile layout"), std::string::npos) << out.error;
    EXPECT_NE(out.error.find(to_string(a)), std::string::npos) << out.error;
    EXPECT_NE(out.error.find(to_string(b)), std::string::npos) << out.error;
  }
  // A stencil test without a stencil buffer: refused at draw, naming the format.
  for (Format depth : {Format::kD16_UNORM, Format::kD32_FLOAT, Format::kUndefined}) {
    PassSpec spec;
    spec.depth = depth;
    PipelineDesc pd;
    pd.stencil.enable = true;
    const Output out = run(spec, {DrawItem{FlatColor_program(), pd, cell_vertices({Cell{}}, kSize)}});
    EXPECT_NE(out.error.find("no stencil buffer"), std::string::npos) << out.error;
    if (depth != Format::kUndefined) {
      EXPECT_NE(out.error.find(to_string(depth)), std::string::npos) << out.error;
    }
    ASSERT_FALSE(out.color.empty());
    EXPECT_EQ(u32_at(out.color[0], 0), 0u) << "nothing drawn";
  }
  // Sizes, and a colour format as depth or the other way round.
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  for (Format f : kNewFormats) {
    EXPECT_FALSE(dev->create_texture({.width = 0, .height = 4, .format = f}).ok()) << to_string(f);
    EXPECT_FALSE(dev->create_texture({.width = 4, .height = 0, .format = f}).ok()) << to_string(f);
    EXPECT_FALSE(dev->create_texture({.width = kMaxRenderTargetSize + 1, .height = 1, .format = f}).ok());
    EXPECT_FALSE(dev->create_texture({.width = 1, .height = 0xFFFFFFFFu, .format = f}).ok());
    const Texture t = must(dev->create_texture({.width = 4, .height = 4, .format = f}));
    PassDesc pass;
    if (is_color_format(f)) {
      pass.depth.texture = t;
      pass.color[0].texture = must(dev->create_texture({.width = 4, .height = 4}));
    } else {
      pass.color[0].texture = t;
    }
    auto s = dev->begin_pass(pass);
    EXPECT_FALSE(s.ok()) << to_string(f);
    if (!s.ok()) {
      EXPECT_NE(s.error().message.find(to_string(f)), std::string::npos) << s.error().message;
    }
  }
  EXPECT_FALSE(dev->create_texture({.width = 4, .height = 4, .format = Format(200)}).ok());
  // D32F_S8 depth outside [0, 1] is refused like D32F's.
  const Texture z = must(dev->create_texture({.width = 1, .height = 1, .format = Format::kD32_FLOAT_S8_UINT}));
  const float bad[2] = {std::numeric_limits<float>::quiet_NaN(), 0.0f};
  auto s = dev->write_texture(z, std::as_bytes(std::span(bad)));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("D32_FLOAT_S8_UINT"), std::string::npos) << s.error().message;
}

// read_image gives every 8-bit colour format as RGBA8 (R8 as grey) and
// refuses float formats with a pointer to the 16-bit path.
TEST(Formats, ReadImageOfEightBitFormats) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  const uint8_t bgra[4] = {10, 20, 30, 40};
  const uint16_t rgb565 = pack565(31, 0, 1);
  const uint8_t rg[2] = {7, 9};
  struct Case {
    Format f;
    const void* texel;
    std::array<uint8_t, 4> want;
  };
  const Case cases[] = {{Format::kBGRA8_UNORM, bgra, {30, 20, 10, 40}},
                        {Format::kRGBA8_SRGB, bgra, {10, 20, 30, 40}},
                        {Format::kRGB565_UNORM, &rgb565, {255, 0, 8, 255}},
                        {Format::kRG8_UNORM, rg, {7, 9, 0, 255}}};
  for (const Case& c : cases) {
    const Texture t = must(dev->create_texture({.width = 1, .height = 1, .format = c.f}));
    ASSERT_TRUE(dev->write_texture(t, std::span(static_cast<const std::byte*>(c.texel), bytes_per_pixel(c.f))).ok());
    auto img = dev->read_image(t);
    ASSERT_TRUE(img.ok()) << img.error().message;
    ASSERT_EQ(img->channels, 4u);
    EXPECT_EQ((std::array<uint8_t, 4>{img->pixels[0], img->pixels[1], img->pixels[2], img->pixels[3]}), c.want)
        << to_string(c.f);
  }
  const Texture h = must(dev->create_texture({.width = 1, .height = 1, .format = Format::kRGBA16_FLOAT}));
  auto img = dev->read_image(h);
  ASSERT_FALSE(img.ok());
  EXPECT_NE(img.error().message.find("RGBA16_FLOAT"), std::string::npos);
}

}  // namespace
}  // namespace tessera::test
