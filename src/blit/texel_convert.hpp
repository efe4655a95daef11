// Stage 13, blit: one colour texel of any colour format to the float RGBA
// a shader reads and back. Inline, as the per-texel loops of mip
// generation and the accumulation buffer (mipmaps.cpp, accumulate.cpp)
// call them for every texel they touch.
#pragma once

#include <cstdint>
#include <cstring>

#include "output/blend.hpp"
#include "tessera/math.hpp"
#include "tessera/types.hpp"

namespace tessera::detail {

// A colour texel as a shader would read it (linear; channels the format
// lacks as 0 and alpha 1), and a colour stored as a draw without blending
// or dither stores it.
inline void texel_to_float(Format f, const uint8_t* p, float c[4]) {
  c[0] = c[1] = c[2] = 0.0f;
  c[3] = 1.0f;
  switch (f) {
    case Format::kR8_UNORM: c[0] = unorm8_to_float(p[0]); break;
    case Format::kRGBA8_UNORM:
      for (int k = 0; k < 4; ++k) c[k] = unorm8_to_float(p[k]);
      break;
    case Format::kBGRA8_UNORM:
      for (int k = 0; k < 4; ++k) c[k] = unorm8_to_float(p[k == 3 ? 3 : 2 - k]);
      break;
    case Format::kRGBA8_SRGB:
      for (int k = 0; k < 3; ++k) c[k] = srgb8_to_linear(p[k]);
      c[3] = unorm8_to_float(p[3]);
      break;
    case Format::kRGB565_UNORM: {
      const uint32_t v = uint32_t(p[0]) | uint32_t(p[1]) << 8;
      c[0] = float(v >> 11) / 31.0f;
      c[1] = float((v >> 5) & 63) / 63.0f;
      c[2] = float(v & 31) / 31.0f;
      break;
    }
    case Format::kRG8_UNORM:
      c[0] = unorm8_to_float(p[0]);
      c[1] = unorm8_to_float(p[1]);
      break;
    case Format::kRGBA16_FLOAT:
      for (int k = 0; k < 4; ++k) c[k] = half_to_float(uint16_t(p[2 * k] | p[2 * k + 1] << 8));
      break;
    default: std::memcpy(c, p, 16); break;  // RGBA32F
  }
}
inline void float_to_texel(Format f, const float c[4], uint8_t* p) {
  switch (f) {
    case Format::kR8_UNORM: p[0] = float_to_unorm8(c[0]); break;
    case Format::kRGBA8_UNORM:
      for (int k = 0; k < 4; ++k) p[k] = float_to_unorm8(c[k]);
      break;
    case Format::kBGRA8_UNORM:
      for (int k = 0; k < 4; ++k) p[k == 3 ? 3 : 2 - k] = float_to_unorm8(c[k]);
      break;
    case Format::kRGBA8_SRGB:
      for (int k = 0; k < 3; ++k) p[k] = linear_to_srgb8(c[k]);
      p[3] = float_to_unorm8(c[3]);
      break;
    case Format::kRGB565_UNORM: {
      const uint32_t v = uint32_t(quantize_unorm_bits(c[0], 5, 0.5f) >> 3) << 11 |
                         uint32_t(quantize_unorm_bits(c[1], 6, 0.5f) >> 2) << 5 |
                         uint32_t(quantize_unorm_bits(c[2], 5, 0.5f) >> 3);
      p[0] = uint8_t(v), p[1] = uint8_t(v >> 8);
      break;
    }
    case Format::kRG8_UNORM:
      p[0] = float_to_unorm8(c[0]);
      p[1] = float_to_unorm8(c[1]);
      break;
    case Format::kRGBA16_FLOAT:
      for (int k = 0; k < 4; ++k) {
        const uint16_t h = float_to_half(c[k]);
        p[2 * k] = uint8_t(h), p[2 * k + 1] = uint8_t(h >> 8);
      }
      break;
    default: std::memcpy(p, c, 16); break;  // RGBA32F
  }
}

}  // namespace tessera::detail
