// Stage 13, blit: the MSAA resolve. Each pixel of a one-sample texture
// becomes the mean of the same pixel's samples in a multisampled texture of
// its format and size, per format as the comments below give it. Called by
// Device::resolve (src/device/device.cpp).
#include <cstring>
#include <string>

#include "blit/blitter.hpp"
#include "core/errors.hpp"
#include "output/blend.hpp"
#include "tessera/math.hpp"

namespace tessera::detail {

Status resolve(const TextureStorage& src, TextureStorage& dst) {
  if (src.desc.format != dst.desc.format || src.desc.width != dst.desc.width || src.desc.height != dst.desc.height)
    return invalid(ErrorCode::kInvalidArgument, std::string("resolve: the textures differ (") +
                                                    to_string(src.desc.format) + " " +
                                                    size_text(src.desc.width, src.desc.height) + " and " +
                                                    to_string(dst.desc.format) + " " +
                                                    size_text(dst.desc.width, dst.desc.height) + ")");
  if (dst.desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "resolve: the destination must have one sample per pixel");
  const Format f = src.desc.format;
  if (!is_color_format(f))
    return invalid(ErrorCode::kUnsupported, std::string("resolve: ") + to_string(f) +
                                                " textures cannot be resolved (colour formats only)");
  const uint32_t n = src.desc.samples;
  const size_t pixels = size_t(src.desc.width) * src.desc.height;
  const size_t bytes = pixels * bytes_per_pixel(f);
  const uint8_t* in = src.plane.data();
  uint8_t* out = dst.plane.data();
  auto u16 = [](const uint8_t* p) { return uint16_t(p[0] | p[1] << 8); };
  if (f == Format::kRGBA32_FLOAT || f == Format::kRGBA16_FLOAT) {
    // Floats: the sum in sample order times 1 / samples (RGBA16F: of the
    // halves widened, rounded back to the nearest half).
    const bool half = f == Format::kRGBA16_FLOAT;
    const float scale = 1.0f / float(n);
    for (size_t i = 0; i < pixels * 4; ++i) {
      float sum = 0.0f;
      for (uint32_t s = 0; s < n; ++s) {
        float v;
        if (half) {
          v = half_to_float(u16(in + (s * pixels * 4 + i) * 2));
        } else {
          std::memcpy(&v, in + (s * pixels * 4 + i) * 4, 4);
        }
        sum += v;
      }
      const float mean = sum * scale;
      if (half) {
        const uint16_t h = float_to_half(mean);
        out[2 * i] = uint8_t(h), out[2 * i + 1] = uint8_t(h >> 8);
      } else {
        std::memcpy(out + 4 * i, &mean, 4);
      }
    }
  } else if (f == Format::kRGBA8_SRGB) {
    // sRGB: colour averaged in linear (sum in sample order times 1 /
    // samples) and encoded again; alpha as UNORM.
    const float scale = 1.0f / float(n);
    for (size_t i = 0; i < bytes; ++i) {
      if (i % 4 == 3) {
        uint32_t sum = 0;
        for (uint32_t s = 0; s < n; ++s) sum += in[s * bytes + i];
        out[i] = uint8_t((sum + n / 2) / n);
        continue;
      }
      float sum = 0.0f;
      for (uint32_t s = 0; s < n; ++s) sum += detail::srgb8_to_linear(in[s * bytes + i]);
      out[i] = detail::linear_to_srgb8(sum * scale);
    }
  } else if (f == Format::kRGB565_UNORM) {
    // Each 5- or 6-bit field: the rounded mean of the samples' values.
    for (size_t i = 0; i < pixels; ++i) {
      uint32_t r = 0, g = 0, bl = 0;
      for (uint32_t s = 0; s < n; ++s) {
        const uint16_t v = u16(in + (s * pixels + i) * 2);
        r += v >> 11, g += (v >> 5) & 63, bl += v & 31;
      }
      const uint16_t v = uint16_t(((r + n / 2) / n) << 11 | ((g + n / 2) / n) << 5 | ((bl + n / 2) / n));
      out[2 * i] = uint8_t(v), out[2 * i + 1] = uint8_t(v >> 8);
    }
  } else {
    // UNORM bytes (R8, RG8, RGBA8, BGRA8): the mean of the stored values,
    // rounded half up.
    for (size_t i = 0; i < bytes; ++i) {
      uint32_t sum = 0;
      for (uint32_t s = 0; s < n; ++s) sum += in[s * bytes + i];
      out[i] = uint8_t((sum + n / 2) / n);
    }
  }
  return {};
}

}  // namespace tessera::detail
