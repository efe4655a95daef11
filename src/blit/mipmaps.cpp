// Stage 13, blit: mip generation. Each level below 0 of every layer is a
// box filter of the level above, exact for halving and area-weighted from
// odd sizes; 8-bit UNORM in integers, other formats in float (sRGB in
// linear), rows spread over the device's threads. Called by
// Device::generate_mipmaps (src/device/device.cpp).
#include <algorithm>
#include <cstdint>
#include <string>

#include "blit/blitter.hpp"
#include "blit/texel_convert.hpp"
#include "core/errors.hpp"
#include "core/thread_pool.hpp"

namespace tessera::detail {

namespace {

// One axis of a mip step: the source texels of destination texel x and
// their weights. Halving exactly: 2x and 2x + 1, a half each; from an odd
// size s = 2n + 1: 2x, 2x + 1, 2x + 2 weighted by how much of each the
// destination texel's footprint [x s / n, (x + 1) s / n) covers, (n - x) /
// s, n / s and (x + 1) / s; from size 1: the texel itself.
struct Taps {
  int count = 0;
  uint32_t index[3] = {};
  float weight[3] = {};
};
Taps mip_taps(uint32_t src, uint32_t dst, uint32_t x) {
  Taps t;
  if (src == 1) {
    t.count = 1, t.index[0] = 0, t.weight[0] = 1.0f;
  } else if (src == 2 * dst) {
    t.count = 2, t.index[0] = 2 * x, t.index[1] = 2 * x + 1, t.weight[0] = t.weight[1] = 0.5f;
  } else {
    const float s = float(src);
    t.count = 3;
    t.index[0] = 2 * x, t.index[1] = 2 * x + 1, t.index[2] = 2 * x + 2;
    t.weight[0] = float(dst - x) / s, t.weight[1] = float(dst) / s, t.weight[2] = float(x + 1) / s;
  }
  return t;
}

// The general float path below for a 2 x 2 box of sRGB texels (rows r0
// and r1, two texels each), written out: the same operations in the same
// order, without the per-texel format switch. Mip chains of sRGB colour
// maps are most of a glTF scene's load time.
void out_srgb_box(const uint8_t* r0, const uint8_t* r1, uint8_t* out) {
  for (int k = 0; k < 4; ++k) {
    auto value = [&](const uint8_t* p) { return k < 3 ? srgb8_to_linear(p[k]) : unorm8_to_float(p[k]); };
    float row0 = 0.0f, row1 = 0.0f;
    row0 += value(r0) * 0.5f;
    row0 += value(r0 + 4) * 0.5f;
    row1 += value(r1) * 0.5f;
    row1 += value(r1 + 4) * 0.5f;
    float acc = 0.0f;
    acc += row0 * 0.5f;
    acc += row1 * 0.5f;
    out[k] = k < 3 ? linear_to_srgb8(acc) : float_to_unorm8(acc);
  }
}

// Rows [y0, y1) of level l of `layer` from level l - 1.
void mip_rows(TextureStorage& t, uint32_t layer, uint32_t l, uint32_t y0, uint32_t y1) {
  const Format f = t.desc.format;
  const uint32_t bpp = bytes_per_pixel(f);
  // 8-bit UNORM channels, every byte one: a box of whole texels is summed
  // in integers and rounded half up, as the benchmark scenes' crate
  // texture's chain is (bench/reference/crate.hpp).
  const bool byte_channels = f == Format::kR8_UNORM || f == Format::kRG8_UNORM || f == Format::kRGBA8_UNORM ||
                             f == Format::kBGRA8_UNORM;
  const uint32_t sw = t.level_width(l - 1), sh = t.level_height(l - 1);
  const uint32_t dw = t.level_width(l), dh = t.level_height(l);
  const uint8_t* src = t.plane.data() + t.pixel_offset(l - 1, layer) * bpp;
  uint8_t* dst = t.plane.data() + t.pixel_offset(l, layer) * bpp;
  for (uint32_t y = y0; y < y1; ++y) {
    const Taps ty = mip_taps(sh, dh, y);
    for (uint32_t x = 0; x < dw; ++x) {
      const Taps tx = mip_taps(sw, dw, x);
      uint8_t* out = dst + (size_t(y) * dw + x) * bpp;
      if (byte_channels && tx.count < 3 && ty.count < 3) {
        const uint32_t n = uint32_t(tx.count * ty.count);
        for (uint32_t c = 0; c < bpp; ++c) {
          uint32_t sum = 0;
          for (int j = 0; j < ty.count; ++j)
            for (int i = 0; i < tx.count; ++i) sum += src[(size_t(ty.index[j]) * sw + tx.index[i]) * bpp + c];
          out[c] = uint8_t((sum + n / 2) / n);
        }
        continue;
      }
      if (f == Format::kRGBA8_SRGB && tx.count == 2 && ty.count == 2) {
        out_srgb_box(src + (size_t(ty.index[0]) * sw + tx.index[0]) * 4,
                     src + (size_t(ty.index[1]) * sw + tx.index[0]) * 4, out);
        continue;
      }
      // Otherwise in float, linear for sRGB (texel_to_float decodes),
      // rows then columns in a fixed order, and stored as a draw stores.
      float acc[4] = {0, 0, 0, 0};
      for (int j = 0; j < ty.count; ++j) {
        float row[4] = {0, 0, 0, 0};
        for (int i = 0; i < tx.count; ++i) {
          float c[4];
          texel_to_float(f, src + (size_t(ty.index[j]) * sw + tx.index[i]) * bpp, c);
          for (int k = 0; k < 4; ++k) row[k] += c[k] * tx.weight[i];
        }
        for (int k = 0; k < 4; ++k) acc[k] += row[k] * ty.weight[j];
      }
      float_to_texel(f, acc, out);
    }
  }
}

}  // namespace

Status generate_mipmaps(TextureStorage& t, ThreadPool* pool) {
  const Format f = t.desc.format;
  if (!is_color_format(f))
    return invalid(ErrorCode::kUnsupported, std::string("generate_mipmaps: ") + to_string(f) +
                                                " is not a colour format (supply depth levels with write_texture)");
  // Levels in order, each in runs of rows of about kRunTexels texels spread
  // over the pool: every texel is computed alone, so the bytes do not
  // depend on how the rows are split.
  constexpr uint32_t kRunTexels = 32768;
  for (uint32_t layer = 0; layer < t.desc.layers; ++layer) {
    for (uint32_t l = 1; l < t.desc.mip_levels; ++l) {
      const uint32_t dw = t.level_width(l), dh = t.level_height(l);
      const uint32_t rows = std::max<uint32_t>(1, kRunTexels / dw);
      const uint32_t runs = (dh + rows - 1) / rows;
      if (pool == nullptr || runs == 1) {
        mip_rows(t, layer, l, 0, dh);
        continue;
      }
      pool->run(runs, [&](uint32_t run, uint32_t) {
        mip_rows(t, layer, l, run * rows, std::min(dh, (run + 1) * rows));
      });
    }
  }
  return {};
}

}  // namespace tessera::detail
