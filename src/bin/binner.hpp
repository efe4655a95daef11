// Stage 7, bin: sorts the set-up triangles of one front-end batch into the
// screen tiles they touch, keeping submission order within each tile. Each
// batch bins on its own (no locks); the back end walks a tile's lists batch
// by batch, in batch order, which is submission order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/cache_aligned.hpp"
#include "tessera/detail/contract.hpp"

namespace tessera::detail {

struct TileGrid {
  uint32_t tile_size = 64;
  uint32_t tiles_x = 0, tiles_y = 0;
  // The pass's sample offsets within a pixel (SetupParams::sample_lo/hi).
  int32_t sample_lo = 128, sample_hi = 128;
  uint32_t count() const { return tiles_x * tiles_y; }
};

// The front end's output for one batch: set-up triangles of one draw, and
// per tile the numbers of those that touch it. Workers fill neighbouring
// batches at the same time, and the counts change with every triangle: each
// batch has cache lines of its own.
struct alignas(kCacheLine) BinBatch {
  uint32_t draw = 0;
  size_t setup_stride = 0;           // bytes per TriangleSetup with its planes
  uint32_t triangle_count = 0;
  std::vector<std::byte> setups;     // triangle_count * setup_stride, grows, never shrinks
  std::vector<uint32_t> tile_start;  // tiles + 1 offsets into entries
  std::vector<uint32_t> entries;     // first entry_count used; grows, never shrinks
  uint32_t entry_count = 0;
  std::vector<uint32_t> single_tile; // scratch: a triangle's only tile, or ~0u

  void reset(uint32_t draw_index, size_t stride);
  // Room for one more triangle; commit_triangle() keeps it.
  TriangleSetup* next_triangle() { return reserve(1); }
  // Room for n more triangles, contiguous; returns the first.
  TriangleSetup* reserve(uint32_t n);
  void commit_triangle() { ++triangle_count; }
  const TriangleSetup& triangle(uint32_t i) const {
    return *reinterpret_cast<const TriangleSetup*>(setups.data() + size_t(i) * setup_stride);
  }
  size_t bytes() const { return setups.capacity() + entries.capacity() * sizeof(uint32_t); }
  uint32_t tile_begin(uint32_t tile) const { return tile_start[tile]; }
  uint32_t tile_end(uint32_t tile) const { return tile_start[tile + 1]; }
};

// Fills batch.tile_start and batch.entries from its triangles.
void bin_triangles(BinBatch& batch, const TileGrid& grid);

// Whether a triangle can touch the tile (conservative edge test at the
// tile's most inside corner sample).
bool triangle_touches_tile(const TriangleSetup& tri, int32_t x0, int32_t y0, int32_t size, int32_t sample_lo = 128,
                           int32_t sample_hi = 128);

}  // namespace tessera::detail
