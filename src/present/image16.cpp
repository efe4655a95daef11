// Float texels to 16-bit images (image.hpp): what `tessera render --format
// rgba16f` writes, so HDR-capable targets keep more than 8 bits in a PNG.
#include <cmath>
#include <cstring>
#include <string>

#include "tessera/image.hpp"
#include "tessera/math.hpp"

namespace tessera {

Result<Image16> image16_from_texels(Format format, uint32_t width, uint32_t height,
                                    std::span<const std::byte> texels) {
  if (format != Format::kRGBA32_FLOAT && format != Format::kRGBA16_FLOAT)
    return make_error(ErrorCode::kInvalidArgument, std::string("16-bit images come from RGBA32_FLOAT or "
                                                               "RGBA16_FLOAT texels, not ") +
                                                       to_string(format));
  if (width == 0 || height == 0 || width > kMaxRenderTargetSize || height > kMaxRenderTargetSize)
    return make_error(ErrorCode::kInvalidSize, "16-bit image size " + std::to_string(width) + "x" +
                                                   std::to_string(height) + " is outside 1x1 .. 16384x16384");
  const size_t pixels = size_t(width) * height, bpp = bytes_per_pixel(format);
  if (texels.size() != pixels * bpp)
    return make_error(ErrorCode::kInvalidSize, "a " + std::to_string(width) + "x" + std::to_string(height) + " " +
                                                   to_string(format) + " texture is " +
                                                   std::to_string(pixels * bpp) + " bytes, not " +
                                                   std::to_string(texels.size()));
  Image16 image;
  image.width = width;
  image.height = height;
  image.channels = 4;
  image.pixels.resize(pixels * 4);
  for (size_t i = 0; i < pixels * 4; ++i) {
    float v;
    if (format == Format::kRGBA32_FLOAT) {
      std::memcpy(&v, texels.data() + 4 * i, 4);
    } else {
      uint16_t h;
      std::memcpy(&h, texels.data() + 2 * i, 2);
      v = half_to_float(h);
    }
    v = std::isnan(v) ? 0.0f : v < 0.0f ? 0.0f : v > 1.0f ? 1.0f : v;
    image.pixels[i] = uint16_t(double(v) * 65535.0 + 0.5);  // the product is exact in double
  }
  return image;
}

}  // namespace tessera
