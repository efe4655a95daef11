// The fixed-function operations after the shader, through the whole
// pipeline, against scalar references (src/output/blend.cpp).
//
// Blending: every colour factor x colour factor x op, with the alpha
// factors, alpha op and write mask rotated through all their values, on
// every colour format (RGBA8, R8, RGBA32F, BGRA8, RGBA8_SRGB, RGB565 with
// and without dither, RG8, RGBA16F) and every SIMD target this CPU runs.
// The source is a flat colour per 4 x 4 cell (outside [0, 1] and NaN on
// UNORM targets, to test the clamps), the destination random per pixel.
// The reference gives the blended floats (blend.hpp, the kernel's float
// operations in its order) and the stored value, which must match exactly:
// UNORM bytes round as x * 255 + 0.5 truncated after the clamp; sRGB to
// round(255 * encode(x)), correctly rounded; RGB565 as x * 31 (63) plus
// 0.5 (or the dither threshold) truncated; float bit for bit, RGBA16F
// after rounding to the nearest half, ties to even. Also every logic op,
// two targets with their own states, and the states a pipeline or draw
// must refuse.
//
// Alpha test and chroma key: every compare function against a reference,
// NaN and out-of-range alphas included, and keys hit by rounding; a
// dropped fragment writes neither colour nor depth, and the statistics
// count each test's rejections.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "output/blend.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"

namespace tessera::test {
namespace {

using detail::blend_reference;
using detail::float_to_unorm8;
using detail::unorm8_to_float;

// Formats blended through the tile conversions and write encodings.
bool encoded(Format f) {
  return f == Format::kBGRA8_UNORM || f == Format::kRGBA8_SRGB || f == Format::kRGB565_UNORM ||
         f == Format::kRG8_UNORM || f == Format::kRGBA16_FLOAT;
}
struct Target {
  Format format;
  bool dither = false;  // PipelineDesc::dither (RGB565)
};
constexpr Target kBlendTargets[] = {{Format::kRGBA8_UNORM}, {Format::kR8_UNORM},     {Format::kRGBA32_FLOAT},
                                    {Format::kBGRA8_UNORM}, {Format::kRGBA8_SRGB},   {Format::kRGB565_UNORM},
                                    {Format::kRGB565_UNORM, true}, {Format::kRG8_UNORM}, {Format::kRGBA16_FLOAT}};

constexpr uint32_t kSize = 16, kCell = 4, kCells = (kSize / kCell) * (kSize / kCell);
constexpr uint32_t kFloatsPerVertex = 12;  // pos, color, color1

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}


using Color = std::array<float, 4>;

// Flat-coloured cells: per cell its two outputs, and two triangles in
// window pixels whose corners all carry them.
struct Cells {
  std::vector<Color> src, src1;
  std::vector<float> vertices;
};

Cells make_cells(Rng& rng, bool unorm) {
  Cells c;
  auto value = [&]() -> float {
    const int kind = rng.range(0, 9);
    if (kind == 0) return 0.0f;
    if (kind == 1) return 1.0f;
    if (unorm && kind == 2) return rng.coin() ? std::numeric_limits<float>::quiet_NaN() : 1.5f;
    return float(unorm ? rng.uniform(-0.25, 1.25) : rng.uniform(-1.0, 2.0));
  };
  for (uint32_t i = 0; i < kCells; ++i) {
    c.src.push_back({value(), value(), value(), value()});
    c.src1.push_back({value(), value(), value(), value()});
    const float x0 = float((i % (kSize / kCell)) * kCell), y0 = float((i / (kSize / kCell)) * kCell);
    const float corners[4][2] = {{x0, y0}, {x0 + kCell, y0}, {x0 + kCell, y0 + kCell}, {x0, y0 + kCell}};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      c.vertices.insert(c.vertices.end(), {corners[k][0], corners[k][1], 0.0f, 1.0f});
      c.vertices.insert(c.vertices.end(), c.src[i].begin(), c.src[i].end());
      c.vertices.insert(c.vertices.end(), c.src1[i].begin(), c.src1[i].end());
    }
  }
  return c;
}

uint32_t cell_of(uint32_t x, uint32_t y) { return (y / kCell) * (kSize / kCell) + x / kCell; }

// What the target holds before the draw, per pixel, as bytes in
// read_texture's layout.
std::vector<std::byte> random_target(Rng& rng, Format f) {
  std::vector<std::byte> out(size_t(kSize) * kSize * bytes_per_pixel(f));
  if (f == Format::kRGBA32_FLOAT) {
    for (size_t i = 0; i < out.size() / 4; ++i) {
      const float v = float(rng.uniform(-0.5, 1.5));
      std::memcpy(out.data() + 4 * i, &v, 4);
    }
  } else if (f == Format::kRGBA16_FLOAT) {
    for (size_t i = 0; i < out.size() / 2; ++i) {
      const uint16_t h = float_to_half(float(rng.uniform(-0.5, 1.5)));
      std::memcpy(out.data() + 2 * i, &h, 2);
    }
  } else {
    for (auto& b : out) b = std::byte(rng.next() & 0xFF);
  }
  return out;
}

// The destination of pixel i as blending sees it.
Color dst_of(const std::vector<std::byte>& target, Format f, size_t i) {
  const auto* p = reinterpret_cast<const uint8_t*>(target.data());
  if (f == Format::kRGBA8_UNORM)
    return {unorm8_to_float(p[4 * i]), unorm8_to_float(p[4 * i + 1]), unorm8_to_float(p[4 * i + 2]),
            unorm8_to_float(p[4 * i + 3])};
  if (f == Format::kR8_UNORM) return {unorm8_to_float(p[i]), 0.0f, 0.0f, 1.0f};
  Color c;
  std::memcpy(c.data(), target.data() + 16 * i, 16);
  return c;
}

// The bytes pixel i must hold afterwards, for the formats with encodings:
// through the tile's value, as the kernel sees it (render_helpers.hpp).
void expected_encoded(const BlendState& b, Target t, const Color& src, const Color& src1,
                      const std::vector<std::byte>& before, size_t i, const Color& constant, const LogicOp* logic,
                      std::byte* out) {
  const Format f = t.format;
  const uint32_t bpp = bytes_per_pixel(f);
  const auto enc = encoding_of(f, t.dither);
  if (f == Format::kRGBA16_FLOAT) {
    // Logic ops do not apply to float formats, and with them on nothing
    // blends (Vulkan): the shader's colour passes through.
    BlendState eff = b;
    if (logic != nullptr) eff.enable = false;
    float pixel[4];
    for (int c = 0; c < 4; ++c) {
      uint16_t h;
      std::memcpy(&h, before.data() + bpp * i + 2 * size_t(c), 2);
      pixel[c] = half_to_float(h);
    }
    detail::write_float_reference(eff, enc, src.data(), src1.data(), constant.data(), pixel);
    for (int c = 0; c < 4; ++c) {
      const uint16_t h = float_to_half(pixel[c]);
      std::memcpy(out + 2 * c, &h, 2);
    }
    return;
  }
  const uint32_t old = tile_word_of(f, before.data() + bpp * i);
  const uint32_t x = uint32_t(i % kSize), y = uint32_t(i / kSize);
  const uint32_t word =
      detail::write_rgba8_reference(b, enc, logic != nullptr, logic != nullptr ? *logic : LogicOp::kCopy, src.data(),
                                    src1.data(), constant.data(), old, block_lane(x, y));
  texel_of_tile_word(f, word, out);
}

// The bytes pixel i must hold afterwards.
void expected_pixel(const BlendState& b, Target t, const Color& src, const Color& src1,
                    const std::vector<std::byte>& before, size_t i, const Color& constant, std::byte* out) {
  const Format f = t.format;
  if (encoded(f)) return expected_encoded(b, t, src, src1, before, i, constant, nullptr, out);
  const Color dst = dst_of(before, f, i);
  float r[4];
  blend_reference(b, f != Format::kRGBA32_FLOAT, src.data(), src1.data(), dst.data(), constant.data(), r);
  const uint32_t bpp = bytes_per_pixel(f);
  std::memcpy(out, before.data() + bpp * i, bpp);
  const int channels = f == Format::kR8_UNORM ? 1 : 4;
  for (int c = 0; c < channels; ++c) {
    if (!(b.write_mask & (1u << c))) continue;
    if (f == Format::kRGBA32_FLOAT) {
      std::memcpy(out + 4 * c, &r[c], 4);
    } else {
      out[c] = std::byte(float_to_unorm8(r[c]));
    }
  }
}

struct Blender {
  Device device;
  Texture target;
  Format format;
  Buffer vertices;
  uint32_t vertex_count = 0;
  bool dither = false;

  static Blender make(SimdTarget simd, Format f, const Cells& cells, bool dither = false) {
    auto dev = Device::create({.threads = 1, .simd = simd});
    EXPECT_TRUE(dev.ok());
    Blender b{std::move(*dev), {}, f, {}, 0, dither};
    b.target = must(b.device.create_texture({.width = kSize, .height = kSize, .format = f}));
    b.vertices = must(b.device.create_buffer({.data = std::as_bytes(std::span(cells.vertices))}));
    b.vertex_count = uint32_t(cells.vertices.size() / kFloatsPerVertex);
    return b;
  }

  // Draws the cells over `before` with state `bs` (and a logic op when
  // `logic` is set); returns the target.
  std::vector<std::byte> draw(const BlendState& bs, const Color& constant, const std::vector<std::byte>& before,
                              const LogicOp* logic = nullptr) {
    PipelineDesc pd;
    pd.blend[0] = bs;
    pd.blend_constant = constant;
    pd.dither = dither;
    if (logic != nullptr) {
      pd.logic_op_enable = true;
      pd.logic_op = *logic;
    }
    auto pipe = device.create_pipeline(DualColor_program(), pd);
    EXPECT_TRUE(pipe.ok()) << pipe.error().message;
    EXPECT_TRUE(device.write_texture(target, before).ok());
    PassDesc pass;
    pass.color[0] = {.texture = target, .clear = false};
    EXPECT_TRUE(device.begin_pass(pass).ok());
    TestUniforms u;
    u.mvp = window_to_clip(kSize, kSize);
    DrawDesc dd;
    dd.vertex_buffers[0] = {vertices, 0};
    dd.count = vertex_count;
    dd.uniforms = as_bytes(u);
    EXPECT_TRUE(device.draw(*pipe, dd).ok());
    EXPECT_TRUE(device.end_pass().ok());
    std::vector<std::byte> out(before.size());
    EXPECT_TRUE(device.read_texture(target, out).ok());
    EXPECT_TRUE(device.destroy(*pipe).ok());
    return out;
  }
};

TEST(Blend, EveryFactorAndOpMatchesTheReference) {
  const auto targets = device_targets();
  ASSERT_FALSE(targets.empty());
  for (Target target : kBlendTargets) {
    const Format f = target.format;
    const uint64_t seed = 0xB1E9D + uint64_t(f) + (target.dither ? 100 : 0);
    Rng rng(seed);
    const Cells cells = make_cells(rng, !is_float_format(f));
    const Color constant = {float(rng.uniform(-0.2, 1.2)), float(rng.uniform(-0.2, 1.2)),
                            float(rng.uniform(-0.2, 1.2)), float(rng.uniform(-0.2, 1.2))};
    const std::vector<std::byte> before = random_target(rng, f);
    const uint32_t bpp = bytes_per_pixel(f);
    for (SimdTarget simd : targets) {
      Blender blender = Blender::make(simd, f, cells, target.dither);
      for (uint32_t sf = 0; sf < kBlendFactorCount; ++sf) {
        for (uint32_t df = 0; df < kBlendFactorCount; ++df) {
          for (uint32_t op = 0; op < kBlendOpCount; ++op) {
            BlendState bs;
            bs.enable = true;
            bs.src_color = BlendFactor(sf);
            bs.dst_color = BlendFactor(df);
            bs.color_op = BlendOp(op);
            // Alpha's factors and op, and the mask, rotate through all values.
            bs.src_alpha = BlendFactor((sf * 7 + df + 3) % kBlendFactorCount);
            bs.dst_alpha = BlendFactor((df * 5 + op + 1) % kBlendFactorCount);
            bs.alpha_op = BlendOp((sf + df + op) % kBlendOpCount);
            bs.write_mask = uint8_t((sf + 2 * df + 3 * op) % 16);
            if ((sf + df + op) % 3 == 0) bs.write_mask = kWriteAll;
            const std::vector<std::byte> got = blender.draw(bs, constant, before);
            for (uint32_t y = 0; y < kSize; ++y) {
              for (uint32_t x = 0; x < kSize; ++x) {
                const size_t i = size_t(y) * kSize + x;
                const uint32_t cell = cell_of(x, y);
                std::byte want[16];
                expected_pixel(bs, target, cells.src[cell], cells.src1[cell], before, i, constant, want);
                ASSERT_EQ(std::memcmp(got.data() + bpp * i, want, bpp), 0)
                    << to_string(f) << (target.dither ? " dithered " : " ") << to_string(simd) << " seed " << seed
                    << " colour "
                    << to_string(bs.src_color) << " " << to_string(bs.color_op) << " " << to_string(bs.dst_color)
                    << ", alpha " << to_string(bs.src_alpha) << " " << to_string(bs.alpha_op) << " "
                    << to_string(bs.dst_alpha) << ", mask " << int(bs.write_mask) << ", pixel " << x << "," << y;
              }
            }
          }
        }
      }
    }
  }
}

// The forms the kernel blends as straight-line code (blend_fast_form:
// SrcAlpha or One over OneMinusSrcAlpha or One, added, colour and alpha
// chosen apart) give the reference's bytes too; with any channel masked
// they take the general path, also checked.
TEST(Blend, StraightLineFormsMatchTheReference) {
  const Format f = Format::kRGBA8_UNORM;
  Rng rng(0xFA57);
  const Cells cells = make_cells(rng, true);
  const std::vector<std::byte> before = random_target(rng, f);
  const Color constant{0, 0, 0, 0};
  const BlendFactor srcs[] = {BlendFactor::kSrcAlpha, BlendFactor::kOne};
  const BlendFactor dsts[] = {BlendFactor::kOneMinusSrcAlpha, BlendFactor::kOne};
  for (SimdTarget simd : device_targets()) {
    Blender blender = Blender::make(simd, f, cells);
    for (int form = 0; form < 32; ++form) {
      BlendState bs;
      bs.enable = true;
      bs.src_color = srcs[form & 1];
      bs.dst_color = dsts[(form >> 1) & 1];
      bs.src_alpha = srcs[(form >> 2) & 1];
      bs.dst_alpha = dsts[(form >> 3) & 1];
      if (form & 16) bs.write_mask = kWriteR | kWriteG | kWriteB;
      EXPECT_EQ(detail::blend_fast_form(bs, true) != 0, (form & 16) == 0);
      const std::vector<std::byte> got = blender.draw(bs, constant, before);
      for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
        std::byte want[4];
        const uint32_t cell = cell_of(uint32_t(i % kSize), uint32_t(i / kSize));
        expected_pixel(bs, Target{f}, cells.src[cell], cells.src1[cell], before, i, constant, want);
        ASSERT_EQ(std::memcmp(got.data() + 4 * i, want, 4), 0) << to_string(simd) << " form " << form << " pixel " << i;
      }
    }
  }
}

// Every logic op on the UNORM targets, on the bytes a store would write and
// the old ones, with write masks; float targets ignore logic ops and, as
// every target does while they are on, do not blend (Vulkan): they take the
// shader's colour unmodified, write mask applied. RGB565 and RG8 take them on
// their own bits, BGRA8 on its channels; sRGB targets take neither the op
// nor blending (Vulkan): the shader's colour is stored encoded.
TEST(Blend, EveryLogicOpOnUnormTargets) {
  const auto targets = device_targets();
  for (Target target : kBlendTargets) {
    const Format f = target.format;
    const uint64_t seed = 0x10610 + uint64_t(f) + (target.dither ? 100 : 0);
    Rng rng(seed);
    const Cells cells = make_cells(rng, !is_float_format(f));
    const std::vector<std::byte> before = random_target(rng, f);
    const uint32_t bpp = bytes_per_pixel(f);
    for (SimdTarget simd : targets) {
      Blender blender = Blender::make(simd, f, cells, target.dither);
      for (uint32_t o = 0; o < kLogicOpCount; ++o) {
        const LogicOp op = LogicOp(o);
        BlendState bs;
        bs.enable = (o % 2) == 1;  // ignored on UNORM targets while the logic op is on
        bs.write_mask = uint8_t(o % 3 == 0 ? kWriteAll : (o * 5) % 16);
        const auto got = blender.draw(bs, {0, 0, 0, 0}, before, &op);
        for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
          const uint32_t cell = cell_of(uint32_t(i % kSize), uint32_t(i / kSize));
          std::byte want[16];
          if (encoded(f)) {
            expected_encoded(bs, target, cells.src[cell], cells.src1[cell], before, i, {0, 0, 0, 0}, &op, want);
            if (f == Format::kRGBA8_SRGB) {
              // The check of the reference itself: the encoded source, blending off.
              BlendState off = bs;
              off.enable = false;
              std::byte plain[4];
              expected_encoded(off, target, cells.src[cell], cells.src1[cell], before, i, {0, 0, 0, 0}, nullptr,
                               plain);
              ASSERT_EQ(std::memcmp(plain, want, 4), 0);
            }
          } else if (f == Format::kRGBA32_FLOAT) {
            BlendState off = bs;
            off.enable = false;
            expected_pixel(off, target, cells.src[cell], cells.src1[cell], before, i, {0, 0, 0, 0}, want);
          } else {
            std::memcpy(want, before.data() + bpp * i, bpp);
            const int channels = f == Format::kR8_UNORM ? 1 : 4;
            for (int c = 0; c < channels; ++c) {
              if (!(bs.write_mask & (1u << c))) continue;
              const uint32_t s = float_to_unorm8(cells.src[cell][size_t(c)]);
              const uint32_t d = uint8_t(before[bpp * i + size_t(c)]);
              want[c] = std::byte(detail::logic_op_reference(op, s, d) & 0xFF);
            }
          }
          ASSERT_EQ(std::memcmp(got.data() + bpp * i, want, bpp), 0)
              << to_string(f) << " " << to_string(simd) << " seed " << seed << " logic op " << o << " mask "
              << int(bs.write_mask) << " pixel " << i;
        }
      }
    }
  }
}

// Blending off with a write mask stores the shader's colour in the
// unmasked channels only.
TEST(Blend, WriteMaskWithoutBlending) {
  Rng rng(77);
  const Cells cells = make_cells(rng, true);
  const std::vector<std::byte> before = random_target(rng, Format::kRGBA8_UNORM);
  Blender blender = Blender::make(SimdTarget::kBest, Format::kRGBA8_UNORM, cells);
  for (uint8_t mask = 0; mask <= kWriteAll; ++mask) {
    BlendState bs;
    bs.write_mask = mask;
    const auto got = blender.draw(bs, {0, 0, 0, 0}, before);
    for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
      const uint32_t cell = cell_of(uint32_t(i % kSize), uint32_t(i / kSize));
      for (int c = 0; c < 4; ++c) {
        const uint8_t want = (mask & (1u << c)) ? float_to_unorm8(cells.src[cell][size_t(c)])
                                                : uint8_t(before[4 * i + size_t(c)]);
        ASSERT_EQ(uint8_t(got[4 * i + size_t(c)]), want) << "mask " << int(mask) << " pixel " << i << " channel " << c;
      }
    }
  }
}

// The usual transparency, by hand: 50% red over a known colour.
TEST(Blend, AlphaBlendingByHand) {
  Cells cells;
  cells.src.assign(kCells, {1.0f, 0.0f, 0.0f, 0.5f});
  cells.src1 = cells.src;
  for (uint32_t i = 0; i < kCells; ++i) {
    const float x0 = float((i % 4) * kCell), y0 = float((i / 4) * kCell);
    const float corners[4][2] = {{x0, y0}, {x0 + kCell, y0}, {x0 + kCell, y0 + kCell}, {x0, y0 + kCell}};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      cells.vertices.insert(cells.vertices.end(), {corners[k][0], corners[k][1], 0.0f, 1.0f});
      cells.vertices.insert(cells.vertices.end(), {1.0f, 0.0f, 0.0f, 0.5f, 1.0f, 0.0f, 0.0f, 0.5f});
    }
  }
  std::vector<std::byte> before(size_t(kSize) * kSize * 4);
  for (size_t i = 0; i < before.size(); i += 4) {
    before[i] = std::byte(0), before[i + 1] = std::byte(200), before[i + 2] = std::byte(100);
    before[i + 3] = std::byte(255);
  }
  Blender blender = Blender::make(SimdTarget::kBest, Format::kRGBA8_UNORM, cells);
  const auto got = blender.draw(kBlendAlpha, {0, 0, 0, 0}, before);
  // r = 1 * 0.5 + 0 = 0.5 -> 128; g = 200/255 * 0.5 -> 100; b = 100/255 * 0.5
  // -> 50; a = 0.5 * 0.5 + 1 * 0.5 = 0.75 -> 191.
  EXPECT_EQ(rgba8_at(got, kSize, 5, 9), 0xBF326480u);
}

// Two targets, each with its own state and the shader's own output.
TEST(Blend, EachTargetHasItsOwnState) {
  Rng rng(4242);
  const Cells cells = make_cells(rng, true);
  auto dev = Device::create({.threads = 2});
  ASSERT_TRUE(dev.ok());
  Texture t[2];
  std::vector<std::byte> before[2];
  for (int k = 0; k < 2; ++k) {
    t[k] = must(dev->create_texture({.width = kSize, .height = kSize, .format = Format::kRGBA8_UNORM}));
    before[k] = random_target(rng, Format::kRGBA8_UNORM);
    ASSERT_TRUE(dev->write_texture(t[k], before[k]).ok());
  }
  PipelineDesc pd;
  pd.blend[0] = kBlendAlpha;
  pd.blend[1] = BlendState{true, BlendFactor::kOne, BlendFactor::kOne, BlendOp::kReverseSubtract,
                           BlendFactor::kZero, BlendFactor::kOne, BlendOp::kMax, kWriteR | kWriteA};
  auto pipe = dev->create_pipeline(DualColor_program(), pd);
  ASSERT_TRUE(pipe.ok()) << pipe.error().message;
  auto vb = dev->create_buffer({.data = std::as_bytes(std::span(cells.vertices))});
  PassDesc pass;
  pass.color_count = 2;
  pass.color[0] = {.texture = t[0], .clear = false};
  pass.color[1] = {.texture = t[1], .clear = false};
  ASSERT_TRUE(dev->begin_pass(pass).ok());
  TestUniforms u;
  u.mvp = window_to_clip(kSize, kSize);
  DrawDesc dd;
  dd.vertex_buffers[0] = {*vb, 0};
  dd.count = uint32_t(cells.vertices.size() / kFloatsPerVertex);
  dd.uniforms = as_bytes(u);
  ASSERT_TRUE(dev->draw(*pipe, dd).ok());
  ASSERT_TRUE(dev->end_pass().ok());
  EXPECT_EQ(dev->stats().fragments_blended, uint64_t(kSize) * kSize);  // target 0 blends every pixel
  for (int k = 0; k < 2; ++k) {
    std::vector<std::byte> got(before[k].size());
    ASSERT_TRUE(dev->read_texture(t[k], got).ok());
    for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
      const uint32_t cell = cell_of(uint32_t(i % kSize), uint32_t(i / kSize));
      const Color& src = k == 0 ? cells.src[cell] : cells.src1[cell];
      std::byte want[4];
      expected_pixel(pd.blend[size_t(k)], Target{Format::kRGBA8_UNORM}, src, src, before[k], i, {0, 0, 0, 0}, want);
      ASSERT_EQ(std::memcmp(got.data() + 4 * i, want, 4), 0) << "target " << k << " pixel " << i;
    }
  }
}

TEST(Blend, StatesThatCannotWorkAreRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  BlendState dual = kBlendAlpha;
  dual.dst_color = BlendFactor::kOneMinusSrc1Color;
  {
    PipelineDesc pd;
    pd.blend[1] = dual;  // dual-source on target 1
    auto p = dev->create_pipeline(DualColor_program(), pd);
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.error().message.find("dual-source"), std::string::npos) << p.error().message;
  }
  {
    PipelineDesc pd;
    pd.blend[0] = dual;  // a shader with one output has no second source
    auto p = dev->create_pipeline(ClipColor_program(), pd);
    ASSERT_FALSE(p.ok());
    EXPECT_NE(p.error().message.find("two outputs"), std::string::npos) << p.error().message;
  }
  {
    PipelineDesc pd;
    pd.blend[2].write_mask = 0x10;
    EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  }
  {
    PipelineDesc pd;
    pd.blend[0].enable = true;
    pd.blend[0].src_alpha = BlendFactor(200);
    EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
    pd.blend[0].src_alpha = BlendFactor::kOne;
    pd.blend[0].color_op = BlendOp(9);
    EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  }
  {
    PipelineDesc pd;
    pd.logic_op_enable = true;
    pd.logic_op = LogicOp(16);
    EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  }
  {
    // Min and max ignore the factors, so a SRC1 factor there is harmless.
    PipelineDesc pd;
    pd.blend[1] = dual;
    pd.blend[1].color_op = BlendOp::kMin;
    EXPECT_TRUE(dev->create_pipeline(ClipColor_program(), pd).ok());
  }
  {
    // Dual-source into a pass of two targets: refused at draw, nothing drawn.
    PipelineDesc pd;
    pd.blend[0] = dual;
    auto pipe = dev->create_pipeline(DualColor_program(), pd);
    ASSERT_TRUE(pipe.ok()) << pipe.error().message;
    Texture t0 = must(dev->create_texture({.width = 8, .height = 8}));
    Texture t1 = must(dev->create_texture({.width = 8, .height = 8}));
    PassDesc pass;
    pass.color_count = 2;
    pass.color[0].texture = t0;
    pass.color[1].texture = t1;
    ASSERT_TRUE(dev->begin_pass(pass).ok());
    const std::vector<float> tri = {0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1, 1, 1, 1, 1,
                                    1, 1, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    auto vb = dev->create_buffer({.data = std::as_bytes(std::span(tri))});
    TestUniforms u;
    DrawDesc dd;
    dd.vertex_buffers[0] = {*vb, 0};
    dd.count = 3;
    dd.uniforms = as_bytes(u);
    auto s = dev->draw(*pipe, dd);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("one colour target"), std::string::npos) << s.error().message;
    ASSERT_TRUE(dev->end_pass().ok());
  }
}

TEST(Blend, WriteTextureChecksItsInput) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  Texture t = must(dev->create_texture({.width = 4, .height = 4}));
  std::vector<std::byte> wrong(15);
  EXPECT_FALSE(dev->write_texture(t, wrong).ok());
  Texture z = must(dev->create_texture({.width = 2, .height = 1, .format = Format::kD32_FLOAT}));
  const float depths[2] = {0.5f, std::numeric_limits<float>::quiet_NaN()};
  EXPECT_FALSE(dev->write_texture(z, std::as_bytes(std::span(depths))).ok());
  const float ok_depths[2] = {0.5f, 1.0f};
  EXPECT_TRUE(dev->write_texture(z, std::as_bytes(std::span(ok_depths))).ok());
  std::vector<std::byte> back(8);
  ASSERT_TRUE(dev->read_texture(z, back).ok());
  EXPECT_EQ(std::memcmp(back.data(), ok_depths, 8), 0);
}

// Cells of the given colours (one per cell, both outputs) at NDC depth 0,
// window depth 0.5, drawn over a cleared colour and D32F depth of 1.0 with
// depth test LESS and writes on, under `pd`'s alpha test or chroma key.
struct TestedDraw {
  std::vector<std::byte> color, depth;
  FrameStats stats;
};

TestedDraw draw_tested(const std::vector<Color>& colors, PipelineDesc pd) {
  Cells cells;
  cells.src = colors;
  cells.src1 = colors;
  for (uint32_t i = 0; i < kCells; ++i) {
    const float x0 = float((i % 4) * kCell), y0 = float((i / 4) * kCell);
    const float corners[4][2] = {{x0, y0}, {x0 + kCell, y0}, {x0 + kCell, y0 + kCell}, {x0, y0 + kCell}};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      cells.vertices.insert(cells.vertices.end(), {corners[k][0], corners[k][1], 0.0f, 1.0f});
      cells.vertices.insert(cells.vertices.end(), colors[i].begin(), colors[i].end());
      cells.vertices.insert(cells.vertices.end(), colors[i].begin(), colors[i].end());
    }
  }
  TestedDraw out;
  auto dev = Device::create({.threads = 2});
  EXPECT_TRUE(dev.ok());
  if (!dev) return out;
  const Texture color = must(dev->create_texture({.width = kSize, .height = kSize}));
  const Texture depth = must(dev->create_texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT}));
  pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  auto pipe = dev->create_pipeline(DualColor_program(), pd);
  EXPECT_TRUE(pipe.ok()) << pipe.error().message;
  if (!pipe) return out;
  auto vb = must(dev->create_buffer({.data = std::as_bytes(std::span(cells.vertices))}));
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear = true, .clear_color = {0.0f, 0.0f, 0.0f, 0.0f}};
  pass.depth = {.texture = depth, .clear = true, .clear_depth = 1.0f};
  EXPECT_TRUE(dev->begin_pass(pass).ok());
  TestUniforms u;
  u.mvp = window_to_clip(kSize, kSize);
  DrawDesc dd;
  dd.vertex_buffers[0] = {vb, 0};
  dd.count = uint32_t(cells.vertices.size() / kFloatsPerVertex);
  dd.uniforms = as_bytes(u);
  EXPECT_TRUE(dev->draw(*pipe, dd).ok());
  EXPECT_TRUE(dev->end_pass().ok());
  out.color.resize(size_t(kSize) * kSize * 4);
  out.depth.resize(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(dev->read_texture(color, out.color).ok());
  EXPECT_TRUE(dev->read_texture(depth, out.depth).ok());
  out.stats = dev->stats();
  return out;
}

// Checks every pixel: a kept cell has its colour and depth 0.5, a dropped
// one the clear values; returns how many pixels were dropped.
uint64_t check_kept(const TestedDraw& r, const std::vector<Color>& colors, const std::vector<bool>& kept,
                    const std::string& what) {
  uint64_t dropped = 0;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const uint32_t cell = cell_of(x, y);
      const size_t i = size_t(y) * kSize + x;
      uint32_t want = 0;
      float want_depth = 1.0f;
      if (kept[cell]) {
        for (int c = 0; c < 4; ++c) want |= uint32_t(float_to_unorm8(colors[cell][size_t(c)])) << (8 * c);
        want_depth = 0.5f;
      } else {
        ++dropped;
      }
      float depth;
      std::memcpy(&depth, r.depth.data() + 4 * i, 4);
      EXPECT_EQ(rgba8_at(r.color, kSize, x, y), want) << what << " pixel " << x << "," << y;
      EXPECT_EQ(depth, want_depth) << what << " pixel " << x << "," << y << ": a dropped fragment wrote depth";
    }
  }
  return dropped;
}

TEST(AlphaTest, EveryCompareAgainstTheReference) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float alphas[kCells] = {0.0f, 0.25f, 0.5f,  0.75f, 1.0f,   nan,   -0.5f, 1.5f,
                                0.5f, 0.49f, 0.51f, 0.5f,  0.125f, 0.99f, 0.5f,  0.0f};
  std::vector<Color> colors;
  for (uint32_t i = 0; i < kCells; ++i) colors.push_back({0.1f * float(i % 10), 0.5f, 1.0f, alphas[i]});
  const float ref = 0.5f;
  for (uint32_t c = 0; c <= uint32_t(Compare::kAlways); ++c) {
    const Compare cmp = Compare(c);
    PipelineDesc pd;
    pd.alpha_test = {.enable = true, .compare = cmp, .reference = ref};
    const TestedDraw r = draw_tested(colors, pd);
    std::vector<bool> kept(kCells);
    for (uint32_t i = 0; i < kCells; ++i) {
      const float a = alphas[i];
      bool pass = false;
      switch (cmp) {
        case Compare::kNever: pass = false; break;
        case Compare::kLess: pass = a < ref; break;
        case Compare::kEqual: pass = a == ref; break;
        case Compare::kLessEqual: pass = a <= ref; break;
        case Compare::kGreater: pass = a > ref; break;
        case Compare::kNotEqual: pass = a < ref || a > ref; break;  // NaN fails
        case Compare::kGreaterEqual: pass = a >= ref; break;
        case Compare::kAlways: pass = true; break;
      }
      kept[i] = pass;
    }
    const uint64_t dropped = check_kept(r, colors, kept, "compare " + std::to_string(c));
    EXPECT_EQ(r.stats.fragments_alpha_rejected, dropped) << "compare " << c;
    EXPECT_EQ(r.stats.fragments_tested, uint64_t(kSize) * kSize) << "compare " << c;
    EXPECT_EQ(r.stats.fragments_blended, 0u);
    EXPECT_EQ(r.stats.pixels_written, uint64_t(kSize) * kSize - dropped) << "compare " << c;
  }
}

TEST(ChromaKey, ColoursThatRoundToTheKeyAreDropped) {
  // Key magenta. 0.001 rounds to byte 0, 0.003 to 1; alpha is never compared.
  const std::array<uint8_t, 3> key{255, 0, 255};
  std::vector<Color> colors(kCells);
  Rng rng(99);
  for (auto& c : colors) c = {float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), 1.0f};
  colors[0] = {1.0f, 0.0f, 1.0f, 1.0f};
  colors[3] = {1.0f, 0.001f, 1.0f, 0.2f};
  colors[5] = {1.0f, 0.003f, 1.0f, 1.0f};
  colors[6] = {1.5f, -1.0f, 2.0f, 0.0f};  // clamps onto the key
  colors[9] = {254.6f / 255.0f, 0.0f, 1.0f, 1.0f};
  colors[12] = {254.4f / 255.0f, 0.0f, 1.0f, 1.0f};
  PipelineDesc pd;
  pd.chroma_key = {.enable = true, .key = key};
  const TestedDraw r = draw_tested(colors, pd);
  std::vector<bool> kept(kCells);
  for (uint32_t i = 0; i < kCells; ++i)
    kept[i] = !(float_to_unorm8(colors[i][0]) == key[0] && float_to_unorm8(colors[i][1]) == key[1] &&
                float_to_unorm8(colors[i][2]) == key[2]);
  for (uint32_t i : {0u, 3u, 6u, 9u}) EXPECT_FALSE(kept[i]) << "cell " << i << " should match the key";
  for (uint32_t i : {5u, 12u}) EXPECT_TRUE(kept[i]) << "cell " << i << " should not match the key";
  const uint64_t dropped = check_kept(r, colors, kept, "chroma key");
  EXPECT_EQ(r.stats.fragments_chroma_rejected, dropped);
  EXPECT_EQ(r.stats.fragments_alpha_rejected, 0u);
}

TEST(AlphaTest, BadStateIsRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  PipelineDesc pd;
  pd.alpha_test = {.enable = true, .compare = Compare(8), .reference = 0.5f};
  EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  pd.alpha_test = {.enable = true, .compare = Compare::kLess,
                   .reference = std::numeric_limits<float>::quiet_NaN()};
  auto p = dev->create_pipeline(ClipColor_program(), pd);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("NaN"), std::string::npos) << p.error().message;
}

}  // namespace
}  // namespace tessera::test
