// Images in memory and as PNG files: what the pipeline's render targets are
// read back into, and what `tessera render` writes. File I/O lives here, in
// the present library, never in the pipeline stages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tessera/result.hpp"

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

}  // namespace tessera
