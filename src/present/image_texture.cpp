// texture_from_image (image.hpp): an image file's pixels into a sampled
// texture, expanded to a format the sampler reads.
#include <string>
#include <vector>

#include "tessera/device.hpp"
#include "tessera/image.hpp"

namespace tessera {

Result<Texture> texture_from_image(Device& device, const Image& image, const ImageTextureOptions& options) {
  const uint32_t c = image.channels;
  if (image.width == 0 || image.height == 0)
    return Error{ErrorCode::kInvalidSize, "texture_from_image: the image is empty"};
  if (c != 1 && c != 3 && c != 4)
    return Error{ErrorCode::kInvalidArgument,
                 "texture_from_image: images have 1, 3 or 4 channels, not " + std::to_string(c)};
  const size_t pixels = size_t(image.width) * image.height;
  if (image.pixels.size() != pixels * c)
    return Error{ErrorCode::kInvalidSize, "texture_from_image: a " + std::to_string(image.width) + "x" +
                                              std::to_string(image.height) + " image of " + std::to_string(c) +
                                              " channels holds " + std::to_string(image.pixels.size()) +
                                              " bytes, not " + std::to_string(pixels * c)};
  const bool grey = c == 1 && !options.srgb;
  const Format format = grey ? Format::kR8_UNORM : options.srgb ? Format::kRGBA8_SRGB : Format::kRGBA8_UNORM;
  std::vector<uint8_t> texels;
  const std::vector<uint8_t>* data = &image.pixels;
  if (!grey && c != 4) {
    // Grey or RGB to RGBA, alpha opaque.
    texels.resize(pixels * 4);
    for (size_t i = 0; i < pixels; ++i) {
      const uint8_t* p = image.pixels.data() + i * c;
      uint8_t* q = texels.data() + i * 4;
      q[0] = p[0], q[1] = p[c == 3 ? 1 : 0], q[2] = p[c == 3 ? 2 : 0], q[3] = 255;
    }
    data = &texels;
  }
  auto t = device.create_texture({.width = image.width, .height = image.height, .format = format,
                                  .mip_levels = options.mipmaps ? 0u : 1u});
  if (!t) return t.error();
  Status s = device.write_texture(*t, std::as_bytes(std::span(*data)));
  if (s && options.mipmaps) s = device.generate_mipmaps(*t);
  if (!s) {
    (void)device.destroy(*t);
    return s.error();
  }
  return *t;
}

}  // namespace tessera
