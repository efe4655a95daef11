// Tile rasterization (rasterizer.hpp). Edge values are 64-bit at block
// corners; inside a block that an edge crosses they fit 32 bits whenever
// 3 * 256 * (|A| + |B|) < 2^31, because a crossing edge's values in the
// block lie within that span of zero. Larger edges (triangles over ~10900
// pixels across) take the 64-bit path per sample.
#include "raster/rasterizer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>

#include "setup/triangle_setup.hpp"

namespace tessera::detail {

namespace {

constexpr int64_t kPixelStep = kSubpixelScale;             // one pixel in edge units
constexpr int64_t kBlockSpan = kSubpixelScale * (kBlockSize - 1);  // first to last sample
constexpr int64_t k32BitLimit = int64_t(1) << 31;

// Sample (pixel centre) position of pixel p in 1/256 pixel units.
constexpr int64_t sample_pos(int64_t p) { return p * kSubpixelScale + kSubpixelHalf; }

// Bits of the block's lanes that fall inside the rectangle [x0, x1) x [y0, y1)
// given relative to the block origin (values outside 0..4 clamp).
uint16_t rect_mask(int32_t x0, int32_t y0, int32_t x1, int32_t y1) {
  uint16_t m = 0;
  for (int l = 0; l < kBlockPixels; ++l) {
    int lx = kBlockLaneX[l], ly = kBlockLaneY[l];
    if (lx >= x0 && lx < x1 && ly >= y0 && ly < y1) m |= uint16_t(1u << l);
  }
  return m;
}

uint16_t edge_mask_32(int64_t e_origin, int32_t a, int32_t b) {
  // All partial sums stay within +-3 * 256 * (|A| + |B|) < 2^31 of zero.
  const int32_t e0 = int32_t(e_origin);
  const int32_t sa = a * int32_t(kPixelStep), sb = b * int32_t(kPixelStep);
  uint16_t m = 0;
  for (int l = 0; l < kBlockPixels; ++l) {
    int32_t e = e0 + sa * kBlockLaneX[l] + sb * kBlockLaneY[l];
    m |= uint16_t(uint32_t(e >= 0) << l);
  }
  return m;
}

uint16_t edge_mask_64(int64_t e_origin, int32_t a, int32_t b) {
  uint16_t m = 0;
  for (int l = 0; l < kBlockPixels; ++l) {
    int64_t e = e_origin + int64_t(a) * kPixelStep * kBlockLaneX[l] +
                int64_t(b) * kPixelStep * kBlockLaneY[l];
    m |= uint16_t(uint32_t(e >= 0) << l);
  }
  return m;
}

// The triangle's smallest and largest depth over a block's pixel centres,
// in double along its plane, widened by a margin above the float rounding
// of the fragment kernel's own evaluation (which grows with the slope).
void block_depth_bounds(const TriangleSetup& tri, int32_t px, int32_t py, float* lo, float* hi) {
  const double bx = double(px) - tri.x0, by = double(py) - tri.y0;
  double zmin = 0, zmax = 0;
  for (int c = 0; c < 4; ++c) {
    const double xr = bx + ((c & 1) ? 3.5 : 0.5), yr = by + ((c & 2) ? 3.5 : 0.5);
    const double z = tri.z.f0 + double(tri.z_dx) * xr + double(tri.z_dy) * yr;
    if (c == 0 || z < zmin) zmin = z;
    if (c == 0 || z > zmax) zmax = z;
  }
  const double margin = (1.0 + 4.0 * (std::fabs(tri.z_dx) + std::fabs(tri.z_dy))) / double(1 << 20);
  *lo = float(std::clamp(zmin, 0.0, 1.0) - margin);
  *hi = float(std::clamp(zmax, 0.0, 1.0) + margin);
}

}  // namespace

uint16_t block_coverage_reference(const TriangleSetup& tri, int32_t px, int32_t py) {
  uint16_t m = 0;
  for (int l = 0; l < kBlockPixels; ++l) {
    int64_t sx = sample_pos(px + kBlockLaneX[l]), sy = sample_pos(py + kBlockLaneY[l]);
    bool in = true;
    for (int e = 0; e < 3; ++e)
      in = in && int64_t(tri.edge_a[e]) * sx + int64_t(tri.edge_b[e]) * sy + tri.edge_c[e] >= 0;
    bool inside_rect = px + kBlockLaneX[l] >= tri.min_x && px + kBlockLaneX[l] < tri.max_x &&
                       py + kBlockLaneY[l] >= tri.min_y && py + kBlockLaneY[l] < tri.max_y;
    if (in && inside_rect) m |= uint16_t(1u << l);
  }
  return m;
}

uint32_t rasterize_tile(const TriangleSetup& tri, const TileRect& tile, const HizView& hiz,
                        Block* out, RasterCounters* counters) {
  const int32_t tile_x1 = tile.x0 + int32_t(tile.blocks_x) * kBlockSize;
  const int32_t tile_y1 = tile.y0 + int32_t(tile.blocks_y) * kBlockSize;
  const int32_t x0 = std::max(tri.min_x, tile.x0), x1 = std::min(tri.max_x, tile_x1);
  const int32_t y0 = std::max(tri.min_y, tile.y0), y1 = std::min(tri.max_y, tile_y1);
  if (x0 >= x1 || y0 >= y1) return 0;
  const int32_t bx0 = (x0 - tile.x0) / kBlockSize, bx1 = (x1 - tile.x0 + kBlockSize - 1) / kBlockSize;
  const int32_t by0 = (y0 - tile.y0) / kBlockSize, by1 = (y1 - tile.y0 + kBlockSize - 1) / kBlockSize;

  // Per edge: the offsets from a block's first sample to the sample where
  // the edge is smallest and largest, and whether 32 bits suffice.
  int64_t lo_off[3], hi_off[3];
  bool fits32[3];
  for (int e = 0; e < 3; ++e) {
    int64_t da = int64_t(tri.edge_a[e]) * kBlockSpan, db = int64_t(tri.edge_b[e]) * kBlockSpan;
    lo_off[e] = std::min<int64_t>(da, 0) + std::min<int64_t>(db, 0);
    hi_off[e] = std::max<int64_t>(da, 0) + std::max<int64_t>(db, 0);
    fits32[e] = hi_off[e] - lo_off[e] < k32BitLimit;
  }

  uint32_t n = 0;
  for (int32_t by = by0; by < by1; ++by) {
    const int32_t py = tile.y0 + by * kBlockSize;
    for (int32_t bx = bx0; bx < bx1; ++bx) {
      const int32_t px = tile.x0 + bx * kBlockSize;
      uint16_t mask = 0xFFFF;
      // Pixels of the block outside the clipped bounds (scissor, target edge).
      if (px < x0 || py < y0 || px + kBlockSize > x1 || py + kBlockSize > y1)
        mask = rect_mask(x0 - px, y0 - py, x1 - px, y1 - py);
      const int64_t sx = sample_pos(px), sy = sample_pos(py);
      for (int e = 0; e < 3 && mask; ++e) {
        const int64_t e_origin = int64_t(tri.edge_a[e]) * sx + int64_t(tri.edge_b[e]) * sy + tri.edge_c[e];
        if (e_origin + hi_off[e] < 0) {
          mask = 0;  // the whole block is outside this edge
        } else if (e_origin + lo_off[e] < 0) {
          mask &= fits32[e] ? edge_mask_32(e_origin, tri.edge_a[e], tri.edge_b[e])
                            : edge_mask_64(e_origin, tri.edge_a[e], tri.edge_b[e]);
        }
      }
      if (!mask) continue;
      if (hiz.test != HizView::Test::kNone) {
        const size_t b = size_t(by) * tile.blocks_x + size_t(bx);
        float lo, hi;
        block_depth_bounds(tri, px, py, &lo, &hi);
        bool reject = hiz.test == HizView::Test::kLess ? lo > hiz.max[b] : hi < hiz.min[b];
        if (reject) {
          counters->hiz_rejected_samples += uint64_t(std::popcount(mask));
          continue;
        }
      }
      out[n++] = Block{uint8_t(bx), uint8_t(by), mask};
    }
  }
  return n;
}

}  // namespace tessera::detail
