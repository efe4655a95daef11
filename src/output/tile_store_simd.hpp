// Stage 12's store on SIMD lanes: the whole 4 x 4 blocks of a tile of 32-bit
// pixels (RGBA8 or BGRA8 colour, D32F or D24 depth) to the target's linear rows, a
// block row (4 pixels, 16 bytes) per vector. With `stream`, rows that start
// on 16 bytes go out as non-temporal stores: a finished frame is not read
// again soon, and a store that does not first read the line it writes halves
// the memory traffic, which is what two workers storing tiles at once
// contend for. The same bytes as the scalar copy either way (tested).
#pragma once

#include <cstddef>
#include <cstdint>

namespace tessera::detail {

// Copies blocks_w x blocks_h whole blocks of `tile` (block layout of
// contract.hpp, blocks_x blocks per tile row) to `rows`, whose pixel (x, y)
// is rows[y * pitch + x], tile pixel (0, 0) at rows[0]. With `swap_rb`
// each pixel's bytes 0 and 2 trade places (RGBA tiles to BGRA8 targets).
// Ends with a store fence when streaming, so the pixels are visible to
// whoever the worker signals next.
using StoreBlocks32Fn = void (*)(const uint32_t* tile, uint32_t blocks_x, uint32_t blocks_w, uint32_t blocks_h,
                                 uint32_t* rows, size_t pitch, bool swap_rb, bool stream);

// Sets count 32-bit words from dst on to value, a vector at a time: the
// tile clears (a 64 x 64 plane is 16 KiB, which baseline 16-byte stores
// take four times as many instructions to write as AVX-512's).
using Fill32Fn = void (*)(uint32_t* dst, uint32_t value, size_t count);

// The implementations compiled for a Highway target bit (nullptrs if none).
struct TileSimd {
  StoreBlocks32Fn store_blocks32 = nullptr;
  Fill32Fn fill32 = nullptr;
};
TileSimd tile_simd_for(int64_t target);

}  // namespace tessera::detail
