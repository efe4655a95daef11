// Formats as storage, through the whole pipeline: names, sizes and kinds,
// write_texture then read_texture, a load and store through a pass, clears
// (whole and a rectangle), eight targets in one pass, the accumulation
// buffer, refused state and read_image. Expected bytes come from each
// format's definition (formats_pass.hpp), on every SIMD target.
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
