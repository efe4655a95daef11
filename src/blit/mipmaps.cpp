// Stage 13, blit: mip generation. Each level below 0 of every layer is a
// box filter of the level above, exact for halving and area-weighted from
// odd sizes; 8-bit UNORM in integers, other formats in float (sRGB in
// linear). Called by Device::generate_mipmaps (src/device/device.cpp).
#include <cstdint>
#include <string>

#include "blit/blitter.hpp"
#include "blit/texel_convert.hpp"
#include "core/errors.hpp"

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

}  // namespace

Status generate_mipmaps(TextureStorage& t) {
  const Format f = t.desc.format;
  if (!is_color_format(f))
    return invalid(ErrorCode::kUnsupported, std::string("generate_mipmaps: ") + to_string(f) +
                                                " is not a colour format (supply depth levels with write_texture)");
  const uint32_t bpp = bytes_per_pixel(f);
  // 8-bit UNORM channels, every byte one: a box of whole texels is summed
  // in integers and rounded half up, as the benchmark scenes' crate
  // texture's chain is (bench/reference/crate.hpp).
  const bool byte_channels = f == Format::kR8_UNORM || f == Format::kRG8_UNORM || f == Format::kRGBA8_UNORM ||
                             f == Format::kBGRA8_UNORM;
  for (uint32_t layer = 0; layer < t.desc.layers; ++layer) {
    for (uint32_t l = 1; l < t.desc.mip_levels; ++l) {
      const uint32_t sw = t.level_width(l - 1), sh = t.level_height(l - 1);
      const uint32_t dw = t.level_width(l), dh = t.level_height(l);
      const uint8_t* src = t.plane.data() + t.pixel_offset(l - 1, layer) * bpp;
      uint8_t* dst = t.plane.data() + t.pixel_offset(l, layer) * bpp;
      for (uint32_t y = 0; y < dh; ++y) {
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
  }
  return {};
}

}  // namespace tessera::detail
