// Images in memory and as PNG and JPEG files: what the pipeline's render
// targets are read back into, what `tessera render` writes, and images read
// from users' files. File I/O lives here, in the present library, never in
// the pipeline stages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera {

// 8 bits per channel, rows tightly packed, row 0 at the top.
struct Image {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 4;  // 1 (grey), 3 (RGB) or 4 (RGBA)
  std::vector<uint8_t> pixels;

  uint8_t* row(uint32_t y) { return pixels.data() + size_t(y) * width * channels; }
  const uint8_t* row(uint32_t y) const { return pixels.data() + size_t(y) * width * channels; }
};

// Writes `image` as a PNG; an existing file is replaced only once the new one
// is complete (written beside it, then renamed).
Status save_png(const Image& image, const std::string& path);

// Reads any PNG libspng decodes, converted to 8-bit RGBA.
Result<Image> load_png(const std::string& path);

// Reads a baseline or progressive JPEG through libjpeg-turbo, greyscale,
// YCbCr, RGB, CMYK or YCCK (CMYK converted naively, without its ICC
// profile), as 8-bit RGBA with alpha 255, row 0 at the top. A truncated or
// corrupt file is an error, never a partly grey image. At most 16384 pixels
// in each direction.
Result<Image> load_jpeg(const std::string& path);

// Reads a PNG (load_png) or a JPEG (load_jpeg), chosen by the file's first
// bytes, not its name; any other file is an error naming the path.
Result<Image> load_image(const std::string& path);

// The same from bytes in memory (an image a glTF file embeds, say): a PNG or
// a JPEG by its first bytes, decoded as load_png and load_jpeg do, with
// their limits, as 8-bit RGBA. `name` stands for the bytes in messages. An
// image wider or taller than max_side is refused from its header, before
// its pixels are allocated.
Result<Image> decode_image(std::span<const std::byte> bytes, const std::string& name,
                           uint32_t max_side = kMaxTextureSize);

// A texture made from an image, as a file gives it: RGBA8 for RGB and RGBA
// images (RGB gets alpha 255), R8 for grey ones; with srgb, RGBA8_SRGB
// (grey expanded to RGB), whose colour the sampler decodes to linear. With
// mipmaps, the full chain is generated (Device::generate_mipmaps). Row 0 of
// the image is v = 0. Fails for an empty or inconsistent image.
struct ImageTextureOptions {
  bool srgb = false;
  bool mipmaps = true;
};
class Device;
Result<Texture> texture_from_image(Device& device, const Image& image, const ImageTextureOptions& options = {});

// 16 bits per channel, samples in native byte order, rows tightly packed.
struct Image16 {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 4;  // 1 (grey), 3 (RGB) or 4 (RGBA)
  std::vector<uint16_t> pixels;

  uint16_t* row(uint32_t y) { return pixels.data() + size_t(y) * width * channels; }
  const uint16_t* row(uint32_t y) const { return pixels.data() + size_t(y) * width * channels; }
};

// Writes a 16-bit PNG, replacing an existing file as save_png does.
Status save_png16(const Image16& image, const std::string& path);
// Reads any PNG as 16-bit RGBA: a 16-bit file's samples exactly, 8-bit
// ones scaled (v * 257). At most 1 GiB decoded (8192 x 8192 and a bit).
Result<Image16> load_png16(const std::string& path);

// A float colour texture as Device::read_texture gives it (RGBA32_FLOAT or
// RGBA16_FLOAT texels) as 16-bit RGBA: each channel clamped to [0, 1] (NaN
// to 0) and scaled to round(x * 65535), half up.
Result<Image16> image16_from_texels(Format format, uint32_t width, uint32_t height,
                                    std::span<const std::byte> texels);

}  // namespace tessera
