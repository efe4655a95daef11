// Stage 8, raster: the 4 x 4 blocks of one tile that a set-up triangle
// covers, with a coverage mask per block over the sample table (one sample
// at the pixel centre). Blocks wholly inside all three edges are accepted
// without per-sample work; blocks behind the hierarchical depth are
// rejected. Called by the back end (src/device/back_end.cpp) per triangle
// and tile, in submission order; its output feeds the fragment kernel.
#pragma once

#include <cstdint>

#include "tessera/detail/contract.hpp"

namespace tessera::detail {

struct TileRect {
  int32_t x0 = 0, y0 = 0;            // tile origin (pixels, a multiple of 16)
  uint32_t blocks_x = 0, blocks_y = 0;
};

// Hierarchical depth of a tile for the rasterizer: per block the bounds of
// its stored depth; `test` says which bound can reject (LESS-like compares
// reject blocks whose stored maximum is nearer than the triangle's minimum).
struct HizView {
  enum class Test : uint8_t { kNone, kLess, kGreater };
  Test test = Test::kNone;
  const float* max = nullptr;
  const float* min = nullptr;
};

struct RasterCounters {
  uint64_t hiz_rejected_samples = 0;
};

// Writes the covered blocks, in row-major block order, to `out` (room for
// blocks_x * blocks_y) and returns how many. The same on every SIMD target.
using RasterizeTileFn = uint32_t (*)(const TriangleSetup& tri, const TileRect& tile, const HizView& hiz,
                                     Block* out, RasterCounters* counters);
// The implementation compiled for a Highway target bit (nullptr if none).
RasterizeTileFn rasterize_tile_for(int64_t target);
// The widest target this CPU runs (for tests and tools).
uint32_t rasterize_tile(const TriangleSetup& tri, const TileRect& tile, const HizView& hiz,
                        Block* out, RasterCounters* counters);

// Coverage of one block, sample by sample, in 64-bit arithmetic: the
// reference the fast paths are tested against.
uint16_t block_coverage_reference(const TriangleSetup& tri, int32_t px, int32_t py);

}  // namespace tessera::detail
