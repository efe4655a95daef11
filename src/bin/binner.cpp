// Binning by a counting sort over tiles (binner.hpp).
#include "bin/binner.hpp"

#include <algorithm>

#include "setup/triangle_setup.hpp"

namespace tessera::detail {

void BinBatch::reset(uint32_t draw_index, size_t stride) {
  draw = draw_index;
  setup_stride = stride;
  triangle_count = 0;
  entry_count = 0;
}

TriangleSetup* BinBatch::reserve(uint32_t n) {
  const size_t need = size_t(triangle_count + n) * setup_stride;
  if (setups.size() < need) setups.resize(std::max(need, setups.size() * 2));
  return reinterpret_cast<TriangleSetup*>(setups.data() + size_t(triangle_count) * setup_stride);
}

bool triangle_touches_tile(const TriangleSetup& tri, int32_t x0, int32_t y0, int32_t size, int32_t sample_lo,
                           int32_t sample_hi) {
  // The extremes of the tile's sample positions (its pixel centres, with
  // one sample) along each axis.
  const int64_t sx0 = int64_t(x0) * kSubpixelScale + sample_lo;
  const int64_t sy0 = int64_t(y0) * kSubpixelScale + sample_lo;
  const int64_t span = int64_t(size - 1) * kSubpixelScale + (sample_hi - sample_lo);
  for (int e = 0; e < 3; ++e) {
    const int64_t a = tri.edge_a[e], b = tri.edge_b[e];
    const int64_t best = a * (sx0 + (a > 0 ? span : 0)) + b * (sy0 + (b > 0 ? span : 0)) + tri.edge_c[e];
    if (best < 0) return false;
  }
  return true;
}

namespace {

// Pixel coordinate to tile coordinate by a multiplication. With
// m = ceil(2^32 / size) = (2^32 + e) / size, e < size, the product's high
// half is floor(x / size) whenever x * e < 2^32: pixel bounds lie inside
// the target (x <= kMaxRenderTargetSize = 2^14) and size <= 128.
struct TileDivider {
  uint64_t recip;
  explicit TileDivider(uint32_t size) : recip(((uint64_t(1) << 32) + size - 1) / size) {}
  uint32_t operator()(int32_t px) const { return uint32_t((uint64_t(uint32_t(px)) * recip) >> 32); }
};
static_assert(uint64_t(kMaxRenderTargetSize) * 128 < (uint64_t(1) << 32));

// Tiles a triangle's bounds cover; those of triangles spanning more than a
// few tiles are also tested against the edges.
template <class F>
void for_each_tile(const TriangleSetup& tri, const TileGrid& grid, const TileDivider& div, F&& f) {
  const int32_t s = int32_t(grid.tile_size);
  const uint32_t tx0 = div(tri.min_x), tx1 = div(tri.max_x - 1);
  const uint32_t ty0 = div(tri.min_y), ty1 = div(tri.max_y - 1);
  const bool test_edges = (tx1 - tx0 + 1) * (ty1 - ty0 + 1) > 4;
  for (uint32_t ty = ty0; ty <= ty1; ++ty) {
    for (uint32_t tx = tx0; tx <= tx1; ++tx) {
      if (test_edges &&
          !triangle_touches_tile(tri, int32_t(tx) * s, int32_t(ty) * s, s, grid.sample_lo, grid.sample_hi))
        continue;
      f(ty * grid.tiles_x + tx);
    }
  }
}

}  // namespace

void bin_triangles(BinBatch& batch, const TileGrid& grid) {
  const uint32_t tiles = grid.count();
  const uint32_t n = batch.triangle_count;
  batch.tile_start.assign(tiles + 1, 0);
  if (batch.single_tile.size() < n) batch.single_tile.resize(n);
  // Most triangles are small and touch one tile: find it once, count it,
  // and remember it for the fill pass.
  const TileDivider div(grid.tile_size);
  for (uint32_t i = 0; i < n; ++i) {
    const TriangleSetup& tri = batch.triangle(i);
    const uint32_t tx0 = div(tri.min_x), tx1 = div(tri.max_x - 1);
    const uint32_t ty0 = div(tri.min_y), ty1 = div(tri.max_y - 1);
    if (tx0 == tx1 && ty0 == ty1) {
      const uint32_t t = ty0 * grid.tiles_x + tx0;
      batch.single_tile[i] = t;
      ++batch.tile_start[t + 1];
    } else {
      batch.single_tile[i] = ~0u;
      for_each_tile(tri, grid, div, [&](uint32_t t) { ++batch.tile_start[t + 1]; });
    }
  }
  for (uint32_t t = 0; t < tiles; ++t) batch.tile_start[t + 1] += batch.tile_start[t];
  batch.entry_count = batch.tile_start[tiles];
  if (batch.entries.size() < batch.entry_count) batch.entries.resize(batch.entry_count);
  // Fill with a running cursor per tile, reusing tile_start shifted by one.
  std::vector<uint32_t>& start = batch.tile_start;
  for (uint32_t i = 0; i < n; ++i) {
    if (batch.single_tile[i] != ~0u) {
      batch.entries[start[batch.single_tile[i]]++] = i;
    } else {
      for_each_tile(batch.triangle(i), grid, div, [&](uint32_t t) { batch.entries[start[t]++] = i; });
    }
  }
  // start[t] now holds the end of tile t, i.e. the start of t + 1.
  for (uint32_t t = tiles; t > 0; --t) start[t] = start[t - 1];
  start[0] = 0;
}

}  // namespace tessera::detail
