// Decoding a PNG or a JPEG held in memory, the back ends of decode_image
// (image_load.cpp): png.cpp and jpeg.cpp decode files and bytes with the
// same code, limits and messages. `name` stands for the bytes in messages.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "tessera/image.hpp"

namespace tessera::detail {

// Each refuses an image over max_side pixels in either direction (and any
// over 16384) from its header, before allocating its pixels.
Result<Image> decode_png(std::span<const uint8_t> bytes, const std::string& name, uint32_t max_side);
Result<Image> decode_jpeg(std::span<const uint8_t> bytes, const std::string& name, uint32_t max_side);

}  // namespace tessera::detail
