// The texel-order measurement of micro_texel_order.cpp.
#pragma once

#include <cstdint>

namespace tessera::bench {

// One 1920 x 1080 frame of nearest reads from a size x size texture of
// 32-bit texels (size a power of two, at least 4), laid out in rows or
// (tiled) in 4 x 4 tiles, each tile's 16 texels in row order; texel
// coordinates are (x * cos - y * sin, x * sin + y * cos) of the pixel (x,
// y), scale_cos and scale_sin those products' factors. Returns a checksum
// so that the reads cannot be dropped.
int64_t read_frame(const uint32_t* texels, int32_t size, bool tiled, float scale_cos, float scale_sin);

}  // namespace tessera::bench
