// Tile rasterization (rasterizer.hpp). Edge values are 64-bit at block
// corners; inside a block that an edge crosses they fit 32 bits whenever
// 3 * 256 * (|A| + |B|) < 2^31, because a crossing edge's values in the
// block lie within that span of zero. Larger edges (triangles over ~10900
// pixels across) take the 64-bit path per sample. Compiled for every SIMD
// target (foreach_target); the per-sample masks of a block are one vector
// compare on AVX-512. Integer results are the same on every target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "raster/rasterizer.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include "core/simd_targets.hpp"
#include "raster/rasterizer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>

#include "setup/triangle_setup.hpp"
#include "tessera/shader_features.hpp"

#ifndef TESSERA_RASTER_RASTERIZER_SHARED_
#define TESSERA_RASTER_RASTERIZER_SHARED_
namespace tessera::detail {

namespace {

constexpr int64_t kPixelStep = kSubpixelScale;             // one pixel in edge units
constexpr int64_t kBlockSpan = kSubpixelScale * (kBlockSize - 1);  // first to last sample
constexpr int64_t k32BitLimit = int64_t(1) << 31;

// Sample position of pixel p in 1/256 pixel units: the pixel's origin plus
// the centre sample's offset (contract.hpp; other samples are the triangle
// moved by their offset from the centre, see the back end).
constexpr int64_t sample_pos(int64_t p) { return p * kSubpixelScale + kSamplePositions1[0].x; }
constexpr int64_t sample_pos_y(int64_t p) { return p * kSubpixelScale + kSamplePositions1[0].y; }

// Lanes of a block whose column (row) lies in [a, b), for a, b in 0..4.
constexpr std::array<std::array<uint16_t, 5>, 5> axis_masks(const uint8_t (&coord)[16]) {
  std::array<std::array<uint16_t, 5>, 5> m{};
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 4; ++b)
      for (int l = 0; l < kBlockPixels; ++l)
        if (coord[l] >= a && coord[l] < b) m[a][b] = uint16_t(m[a][b] | (1u << l));
  return m;
}
// Lane l's pixel offset in its block as 32-bit lanes (kBlockLaneX/Y).
alignas(64) constexpr int32_t kLaneX[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
alignas(64) constexpr int32_t kLaneY[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};

constexpr auto kColumnMask = axis_masks(kBlockLaneX);
constexpr auto kRowMask = axis_masks(kBlockLaneY);

// Bits of the block's lanes inside the rectangle [x0, x1) x [y0, y1) given
// relative to the block origin.
uint16_t rect_mask(int32_t x0, int32_t y0, int32_t x1, int32_t y1) {
  auto c = [](int32_t v) { return std::clamp(v, 0, 4); };
  return uint16_t(kColumnMask[c(x0)][c(x1)] & kRowMask[c(y0)][c(y1)]);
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

// The depth plane of a triangle in double, for hierarchical depth: slopes
// per pixel, and a margin above how far the fragment kernel's float depth
// may stray from it (a few roundings of values up to 1, plus up to 128
// pixels of slope on the plane path; 2^-20 per unit is far above both).
struct DepthPlane {
  double dx = 0, dy = 0, margin = 0;
};

DepthPlane depth_plane(const TriangleSetup& tri) {
  const double det = double(tri.dx1) * tri.dy2 - double(tri.dx2) * tri.dy1;
  DepthPlane p;
  p.dx = (double(tri.z.d1) * tri.dy2 - double(tri.z.d2) * tri.dy1) / det;
  p.dy = (double(tri.z.d2) * tri.dx1 - double(tri.z.d1) * tri.dx2) / det;
  p.margin = (1.0 + 256.0 * (std::fabs(p.dx) + std::fabs(p.dy))) / double(1 << 20);
  return p;
}

}  // namespace

}  // namespace tessera::detail
#endif  // TESSERA_RASTER_RASTERIZER_SHARED_

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Coverage bits of one edge over a block's 16 samples. All partial sums
// stay within +-3 * 256 * (|A| + |B|) < 2^31 of zero (the caller checks).
uint16_t EdgeMask32(int64_t e_origin, int32_t a, int32_t b) {
  const hn::CappedTag<int32_t, 16> d;
  constexpr size_t N = hn::MaxLanes(d);
  const auto e0 = hn::Set(d, int32_t(e_origin));
  const auto sa = hn::Set(d, a * int32_t(kPixelStep)), sb = hn::Set(d, b * int32_t(kPixelStep));
  uint32_t m = 0;
  for (size_t i = 0; i < 16; i += N) {
    const auto e = hn::Add(e0, hn::Add(hn::Mul(sa, hn::Load(d, kLaneX + i)), hn::Mul(sb, hn::Load(d, kLaneY + i))));
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, hn::Gt(e, hn::Set(d, -1)), bits);  // e >= 0
    m |= (uint32_t(bits[0]) | (uint32_t(bits[1]) << 8)) << i;
  }
  return uint16_t(m);
}

// RasterizeTile's path for triangles over at most 2 x 2 blocks of the tile,
// [bx0, bx1) x [by0, by1), whose edge values there fit 32 bits; origin[e] is
// edge e at the first sample of block (bx0, by0).
HWY_INLINE uint32_t RasterizeSmall(const TriangleSetup& tri, const TileRect& tile, const HizView& hiz,
                                     int32_t bx0, int32_t bx1, int32_t by0, int32_t by1, int32_t x0, int32_t y0,
                                     int32_t x1, int32_t y1, const int64_t origin[3], Block* out,
                                     RasterCounters* counters) {
  const hn::CappedTag<int32_t, 16> d;
  constexpr size_t N = hn::MaxLanes(d);
  constexpr size_t kSteps = 16 / N;
  int32_t step_x[3], step_y[3];
  hn::Vec<decltype(d)> lane_off[3][kSteps];
  for (int e = 0; e < 3; ++e) {
    const int32_t a = tri.edge_a[e] * int32_t(kPixelStep), b = tri.edge_b[e] * int32_t(kPixelStep);
    step_x[e] = a * kBlockSize;
    step_y[e] = b * kBlockSize;
    for (size_t s = 0; s < kSteps; ++s)
      lane_off[e][s] = hn::Add(hn::Add(hn::Mul(hn::Set(d, a), hn::Load(d, kLaneX + s * N)),
                                       hn::Mul(hn::Set(d, b), hn::Load(d, kLaneY + s * N))),
                               hn::Set(d, int32_t(origin[e])));
  }
  const bool scissored = (tri.flags & kTriangleScissored) != 0;
  // Hierarchical depth from the vertices' depth range (tight over a block
  // or two), with the margin of RasterizeTile's plane.
  constexpr double kVertexMargin = 1.0 / (1 << 20);
  const double z_lo = double(tri.z.f0) + std::min({0.0f, tri.z.d1, tri.z.d2}) - kVertexMargin;
  const double z_hi = double(tri.z.f0) + std::max({0.0f, tri.z.d1, tri.z.d2}) + kVertexMargin;
  uint32_t n = 0;
  for (int32_t by = by0; by < by1; ++by) {
    const int32_t py = tile.y0 + by * kBlockSize;
    for (int32_t bx = bx0; bx < bx1; ++bx) {
      const int32_t px = tile.x0 + bx * kBlockSize;
      uint32_t mask = 0;
      for (size_t s = 0; s < kSteps; ++s) {
        auto inside = hn::Gt(hn::Add(lane_off[0][s], hn::Set(d, step_x[0] * (bx - bx0) + step_y[0] * (by - by0))),
                             hn::Set(d, -1));
        for (int e = 1; e < 3; ++e) {
          const auto v = hn::Add(lane_off[e][s], hn::Set(d, step_x[e] * (bx - bx0) + step_y[e] * (by - by0)));
          inside = hn::And(inside, hn::Gt(v, hn::Set(d, -1)));
        }
        uint8_t bits[8] = {};
        hn::StoreMaskBits(d, inside, bits);
        mask |= (uint32_t(bits[0]) | (uint32_t(bits[1]) << 8)) << (s * N);
      }
      if (scissored && (px < x0 || py < y0 || px + kBlockSize > x1 || py + kBlockSize > y1))
        mask &= rect_mask(x0 - px, y0 - py, x1 - px, y1 - py);
      if (mask == 0) continue;
      if (hiz.test != HizView::Test::kNone) {
        const size_t b = size_t(by) * tile.blocks_x + size_t(bx);
        const bool reject = hiz.test == HizView::Test::kLess ? std::min(z_lo, 1.0) > double(hiz.max[b])
                                                              : std::max(z_hi, 0.0) < double(hiz.min[b]);
        if (reject) {
          counters->hiz_rejected_samples += uint64_t(std::popcount(mask));
          continue;
        }
      }
      out[n++] = Block{uint8_t(bx), uint8_t(by), uint16_t(mask)};
    }
  }
  return n;
}

TESSERA_KERNEL_ALIGN uint32_t RasterizeTile(const TriangleSetup& tri, const TileRect& tile, const HizView& hiz, Block* out,
                       RasterCounters* counters) {
  const int32_t tile_x1 = tile.x0 + int32_t(tile.blocks_x) * kBlockSize;
  const int32_t tile_y1 = tile.y0 + int32_t(tile.blocks_y) * kBlockSize;
  const int32_t x0 = std::max(tri.min_x, tile.x0), x1 = std::min(tri.max_x, tile_x1);
  const int32_t y0 = std::max(tri.min_y, tile.y0), y1 = std::min(tri.max_y, tile_y1);
  if (x0 >= x1 || y0 >= y1) return 0;
  const int32_t bx0 = (x0 - tile.x0) / kBlockSize, bx1 = (x1 - tile.x0 + kBlockSize - 1) / kBlockSize;
  const int32_t by0 = (y0 - tile.y0) / kBlockSize, by1 = (y1 - tile.y0 + kBlockSize - 1) / kBlockSize;

  // Small triangles (at most 2 x 2 blocks here, most of a dense mesh's)
  // skip the bookkeeping that pays off on large ones: all three edges are
  // tested on every block, in 32 bits, which suffice when the edge values at
  // the region's first sample are under 2^30 and |A|, |B| under 2^16 (the
  // region's 7-pixel spans add under 2^28).
  if (bx1 - bx0 <= 2 && by1 - by0 <= 2) {
    const int64_t sx = sample_pos(tile.x0 + bx0 * kBlockSize), sy = sample_pos_y(tile.y0 + by0 * kBlockSize);
    int64_t origin[3];
    bool fits = true;
    for (int e = 0; e < 3; ++e) {
      origin[e] = int64_t(tri.edge_a[e]) * sx + int64_t(tri.edge_b[e]) * sy + tri.edge_c[e];
      fits = fits && std::abs(origin[e]) < (int64_t(1) << 30) && std::abs(tri.edge_a[e]) < (1 << 16) &&
             std::abs(tri.edge_b[e]) < (1 << 16);
    }
    if (fits) return RasterizeSmall(tri, tile, hiz, bx0, bx1, by0, by1, x0, y0, x1, y1, origin, out, counters);
  }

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

  // Edges that are non-negative over every sample of the covered blocks need
  // no per-block test; an edge negative over all of them empties the tile.
  const int64_t region_sx = sample_pos(tile.x0 + bx0 * kBlockSize);
  const int64_t region_sy = sample_pos_y(tile.y0 + by0 * kBlockSize);
  const int64_t span_x = int64_t((bx1 - bx0) * kBlockSize - 1) * kSubpixelScale;
  const int64_t span_y = int64_t((by1 - by0) * kBlockSize - 1) * kSubpixelScale;
  int active[3], active_count = 0;
  int64_t row_origin[3];
  for (int e = 0; e < 3; ++e) {
    const int64_t a = tri.edge_a[e], b = tri.edge_b[e];
    const int64_t origin = a * region_sx + b * region_sy + tri.edge_c[e];
    const int64_t lo = origin + std::min<int64_t>(a * span_x, 0) + std::min<int64_t>(b * span_y, 0);
    const int64_t hi = origin + std::max<int64_t>(a * span_x, 0) + std::max<int64_t>(b * span_y, 0);
    if (hi < 0) return 0;
    if (lo >= 0) continue;
    row_origin[active_count] = origin;
    active[active_count++] = e;
  }

  // Depth at the first pixel centre of the first covered block, then by the
  // plane's slopes: a block's bounds are its first centre's depth plus the
  // slopes over the 3 pixels to its far corners, widened by the margin.
  // Small triangles use the range of their vertices' depths instead: as
  // tight over a block or two, and free of the plane's division.
  DepthPlane zp;
  double z_first = 0, z_lo_off = 0, z_hi_off = 0;
  const bool small = (bx1 - bx0) * (by1 - by0) <= 4;
  constexpr double kVertexMargin = 1.0 / (1 << 20);
  const double z_vertex_lo = double(tri.z.f0) + std::min({0.0f, tri.z.d1, tri.z.d2}) - kVertexMargin;
  const double z_vertex_hi = double(tri.z.f0) + std::max({0.0f, tri.z.d1, tri.z.d2}) + kVertexMargin;
  if (hiz.test != HizView::Test::kNone && !small) {
    zp = depth_plane(tri);
    const double cx = double(tile.x0 + bx0 * kBlockSize) + 0.5 - tri.x0;
    const double cy = double(tile.y0 + by0 * kBlockSize) + 0.5 - tri.y0;
    z_first = tri.z.f0 + zp.dx * cx + zp.dy * cy;
    z_lo_off = 3.0 * (std::min(zp.dx, 0.0) + std::min(zp.dy, 0.0)) - zp.margin;
    z_hi_off = 3.0 * (std::max(zp.dx, 0.0) + std::max(zp.dy, 0.0)) + zp.margin;
  }
  constexpr int64_t kBlockStep = int64_t(kBlockSize) * kSubpixelScale;
  const bool scissored = (tri.flags & kTriangleScissored) != 0;

  // Hierarchical depth: whether block b, of the ones the triangle covers,
  // lies behind what is stored (counted as rejected samples when it does).
  auto hiz_rejects = [&](int32_t bx, int32_t by, uint16_t mask) {
    if (hiz.test == HizView::Test::kNone) return false;
    const size_t b = size_t(by) * tile.blocks_x + size_t(bx);
    double lo = z_vertex_lo, hi = z_vertex_hi;
    if (!small) {
      const double zc = z_first + zp.dx * double((bx - bx0) * kBlockSize) + zp.dy * double((by - by0) * kBlockSize);
      lo = std::max(lo, zc + z_lo_off);
      hi = std::min(hi, zc + z_hi_off);
    }
    const bool reject = hiz.test == HizView::Test::kLess ? std::min(lo, 1.0) > double(hiz.max[b])
                                                          : std::max(hi, 0.0) < double(hiz.min[b]);
    if (reject) counters->hiz_rejected_samples += uint64_t(std::popcount(mask));
    return reject;
  };

  // When every active edge stays within 32 bits over the whole region (all
  // triangles but the large ones), each block's masks are one vector add
  // and compare per edge, in wrapping 32-bit arithmetic whose results are
  // exact because the true values fit.
  bool region32 = true;
  for (int i = 0; i < active_count && region32; ++i) {
    const int e = active[i];
    const int64_t a = tri.edge_a[e], b = tri.edge_b[e];
    const int64_t lo = row_origin[i] + std::min<int64_t>(a * span_x, 0) + std::min<int64_t>(b * span_y, 0);
    const int64_t hi = row_origin[i] + std::max<int64_t>(a * span_x, 0) + std::max<int64_t>(b * span_y, 0);
    region32 = lo >= INT32_MIN && hi <= INT32_MAX;
  }
  if (region32) {
    const hn::CappedTag<int32_t, 16> d;
    constexpr size_t N = hn::MaxLanes(d);
    constexpr size_t kSteps = 16 / N;
    // Per active edge: its value at each lane relative to the block's first
    // sample, and its steps per block; unsigned so that wrapping is defined.
    hn::Vec<decltype(d)> lane_off[3][kSteps];
    uint32_t step_x[3], step_y[3], origin[3];
    for (int i = 0; i < active_count; ++i) {
      const uint32_t a = uint32_t(tri.edge_a[active[i]]) * uint32_t(kPixelStep);
      const uint32_t b = uint32_t(tri.edge_b[active[i]]) * uint32_t(kPixelStep);
      for (size_t s = 0; s < kSteps; ++s)
        lane_off[i][s] = hn::Add(hn::Mul(hn::Set(d, int32_t(a)), hn::Load(d, kLaneX + s * N)),
                                 hn::Mul(hn::Set(d, int32_t(b)), hn::Load(d, kLaneY + s * N)));
      step_x[i] = a * uint32_t(kBlockSize);
      step_y[i] = b * uint32_t(kBlockSize);
      origin[i] = uint32_t(row_origin[i]);
    }
    uint32_t n = 0;
    for (int32_t by = by0; by < by1; ++by) {
      const int32_t py = tile.y0 + by * kBlockSize;
      uint32_t e_blk[3];
      for (int i = 0; i < active_count; ++i) e_blk[i] = origin[i] + uint32_t(by - by0) * step_y[i];
      for (int32_t bx = bx0; bx < bx1; ++bx) {
        const int32_t px = tile.x0 + bx * kBlockSize;
        uint32_t mask = 0xFFFF;
        if (scissored && (px < x0 || py < y0 || px + kBlockSize > x1 || py + kBlockSize > y1))
          mask = rect_mask(x0 - px, y0 - py, x1 - px, y1 - py);
        for (size_t s = 0; s < kSteps; ++s) {
          auto inside = hn::FirstN(d, N);
          for (int i = 0; i < active_count; ++i) {
            const auto e = hn::Add(hn::Set(d, int32_t(e_blk[i])), lane_off[i][s]);
            inside = hn::And(inside, hn::Gt(e, hn::Set(d, -1)));
          }
          uint8_t bits[8] = {};
          hn::StoreMaskBits(d, inside, bits);
          const uint32_t m = uint32_t(bits[0]) | (uint32_t(bits[1]) << 8);
          mask &= ~(((1u << N) - 1) << (s * N)) | (m << (s * N));
        }
        for (int i = 0; i < active_count; ++i) e_blk[i] += step_x[i];
        if (mask == 0 || hiz_rejects(bx, by, uint16_t(mask))) continue;
        out[n++] = Block{uint8_t(bx), uint8_t(by), uint16_t(mask)};
      }
    }
    return n;
  }

  uint32_t n = 0;
  for (int32_t by = by0; by < by1; ++by, [&] {
         for (int i = 0; i < active_count; ++i) row_origin[i] += int64_t(tri.edge_b[active[i]]) * kBlockStep;
       }()) {
    const int32_t py = tile.y0 + by * kBlockSize;
    int64_t e_origin[3];
    for (int i = 0; i < active_count; ++i) e_origin[i] = row_origin[i];
    for (int32_t bx = bx0; bx < bx1; ++bx) {
      const int32_t px = tile.x0 + bx * kBlockSize;
      uint16_t mask = 0xFFFF;
      // Pixels of the block outside the clipped bounds (scissor, target edge).
      if (scissored && (px < x0 || py < y0 || px + kBlockSize > x1 || py + kBlockSize > y1))
        mask = rect_mask(x0 - px, y0 - py, x1 - px, y1 - py);
      for (int i = 0; i < active_count && mask; ++i) {
        const int e = active[i];
        if (e_origin[i] + hi_off[e] < 0) {
          mask = 0;  // the whole block is outside this edge
        } else if (e_origin[i] + lo_off[e] < 0) {
          mask &= fits32[e] ? EdgeMask32(e_origin[i], tri.edge_a[e], tri.edge_b[e])
                            : edge_mask_64(e_origin[i], tri.edge_a[e], tri.edge_b[e]);
        }
      }
      for (int i = 0; i < active_count; ++i) e_origin[i] += int64_t(tri.edge_a[active[i]]) * kBlockStep;
      if (!mask || hiz_rejects(bx, by, mask)) continue;
      out[n++] = Block{uint8_t(bx), uint8_t(by), mask};
    }
  }
  return n;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

RasterizeTileFn rasterize_tile_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return &N_AVX3::RasterizeTile;
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return &N_AVX2::RasterizeTile;
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return &N_SSE4::RasterizeTile;
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return &N_SSSE3::RasterizeTile;
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return &N_NEON::RasterizeTile;
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return &N_EMU128::RasterizeTile;
#endif
    default: return nullptr;
  }
}

uint32_t rasterize_tile(const TriangleSetup& tri, const TileRect& tile, const HizView& hiz, Block* out,
                        RasterCounters* counters) {
  static const RasterizeTileFn best = rasterize_tile_for(runnable_targets().front());
  return best(tri, tile, hiz, out, counters);
}

uint16_t block_coverage_reference(const TriangleSetup& tri, int32_t px, int32_t py) {
  uint16_t m = 0;
  for (int l = 0; l < kBlockPixels; ++l) {
    int64_t sx = sample_pos(px + kBlockLaneX[l]), sy = sample_pos_y(py + kBlockLaneY[l]);
    bool in = true;
    for (int e = 0; e < 3; ++e)
      in = in && int64_t(tri.edge_a[e]) * sx + int64_t(tri.edge_b[e]) * sy + tri.edge_c[e] >= 0;
    bool inside_rect = px + kBlockLaneX[l] >= tri.min_x && px + kBlockLaneX[l] < tri.max_x &&
                       py + kBlockLaneY[l] >= tri.min_y && py + kBlockLaneY[l] < tri.max_y;
    if (in && inside_rect) m |= uint16_t(1u << l);
  }
  return m;
}

}  // namespace tessera::detail
#endif  // HWY_ONCE
