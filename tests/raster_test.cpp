// Unit tests of stages 6 and 8, setup and raster (src/setup, src/raster):
// seeded random triangles set up and rasterized tile by tile, checked block by
// block against the 64-bit block reference and pixel by pixel against the
// independent reference rasterizer, on both in-block paths (32- and 64-bit)
// and on the small-triangle path (tiny triangles over block and tile edges).
// Then end to end through the Device with the Solid shader: the top-left fill
// rule on hand-built cases, the scissor, and hierarchical depth, which must
// never change what per-pixel depth decides.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "core/simd_targets.hpp"
#include "raster/rasterizer.hpp"
#include "setup/triangle_setup.hpp"
#include "support/rng.hpp"
#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

using detail::Block;
using detail::HizView;
using detail::PixelRect;
using detail::RasterCounters;
using detail::SetupParams;
using detail::SetupResult;
using detail::TileRect;
using detail::TriangleSetup;
using detail::WinVertex;


// A triangle in window pixels, in floats as setup takes them; the reference
// gets the same values widened to double.
struct Tri2 {
  float x[3], y[3];
};

RefTriangle to_ref(const Tri2& t) {
  RefTriangle r;
  for (int i = 0; i < 3; ++i) {
    r.v[i].x = t.x[i];
    r.v[i].y = t.y[i];
  }
  return r;
}

// ---- (a) setup + raster against the block reference and the reference ----

constexpr int kGrid = 256;  // pixels checked per triangle, a multiple of every tile size
// Inside a block, 32-bit stepping is used when 3 * 256 * (|A| + |B|) < 2^31.
constexpr int64_t kInBlockSpan = 3 * 256;
constexpr int64_t k32BitLimit = int64_t(1) << 31;

enum class Kind { kSmall, kLarge, kSliver, kSubpixel, kFarOutside, kHuge, kCount };
const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kSmall: return "small";
    case Kind::kLarge: return "large";
    case Kind::kSliver: return "sliver";
    case Kind::kSubpixel: return "subpixel";
    case Kind::kFarOutside: return "far-outside";
    case Kind::kHuge: return "huge";
    case Kind::kCount: break;
  }
  return "?";
}

// Stored straight into floats: GCC 12's SLP vectorizer drops a
// double -> float -> double round trip in adjacent stores (at -O2), so the
// rounding happens where the value is kept.
float as_float(double v) { return float(v); }

// The line through P and Q extended from P both ways by up to `reach`
// pixels (a random share of it, at least min_share), kept within +-32000 px:
// its ends are two vertices whose edge crosses the grid at P.
void long_edge(Rng& rng, double px, double py, double qx, double qy, double reach, double min_share,
               float* ax, float* ay, float* bx, float* by) {
  double dx = qx - px, dy = qy - py;
  double len = std::hypot(dx, dy);
  if (len < 1e-3) dx = 1, dy = 0.3, len = std::hypot(dx, dy);
  dx /= len, dy /= len;
  // Largest t with |P + t d| <= 32000 on both axes, for t > 0 and t < 0.
  auto limit = [&](double sign) {
    double t = 1e9;
    if (dx != 0) t = std::min(t, ((sign * dx > 0 ? 32000.0 : -32000.0) - px) / (sign * dx));
    if (dy != 0) t = std::min(t, ((sign * dy > 0 ? 32000.0 : -32000.0) - py) / (sign * dy));
    return t;
  };
  const double t1 = std::min(reach, limit(1.0)) * rng.uniform(min_share, 1.0);
  const double t2 = std::min(reach, limit(-1.0)) * rng.uniform(min_share, 1.0);
  *ax = as_float(px + t1 * dx), *ay = as_float(py + t1 * dy);
  *bx = as_float(px - t2 * dx), *by = as_float(py - t2 * dy);
}

Tri2 random_triangle(Rng& rng, Kind kind, double gx, double gy) {
  Tri2 t{};
  auto in_grid = [&](double margin, float* x, float* y) {
    *x = as_float(rng.uniform(gx - margin, gx + kGrid + margin));
    *y = as_float(rng.uniform(gy - margin, gy + kGrid + margin));
  };
  switch (kind) {
    case Kind::kSmall: {
      float cx, cy;
      in_grid(4, &cx, &cy);
      for (int i = 0; i < 3; ++i) {
        t.x[i] = as_float(cx + rng.uniform(-6, 6));
        t.y[i] = as_float(cy + rng.uniform(-6, 6));
      }
      break;
    }
    case Kind::kLarge:
      for (int i = 0; i < 3; ++i) in_grid(200, &t.x[i], &t.y[i]);
      break;
    case Kind::kSliver: {
      // Two vertices far apart and the third within a pixel of their line.
      in_grid(100, &t.x[0], &t.y[0]);
      in_grid(100, &t.x[1], &t.y[1]);
      const double s = rng.uniform(0.1, 0.9), off = rng.uniform(-0.8, 0.8);
      const double dx = double(t.x[1]) - t.x[0], dy = double(t.y[1]) - t.y[0];
      const double len = std::max(std::hypot(dx, dy), 1e-3);
      t.x[2] = as_float(t.x[0] + s * dx - off * dy / len);
      t.y[2] = as_float(t.y[0] + s * dy + off * dx / len);
      break;
    }
    case Kind::kSubpixel: {
      // Vertices on pixel centres, on pixel corners, half a snapping step
      // either side of them, or anywhere on the 1/256 grid.
      float cx, cy;
      in_grid(0, &cx, &cy);
      static constexpr double kFrac[] = {0.5, 0.0, 0.5 - 1.0 / 512, 0.5 + 1.0 / 512, 1.0 / 512, 127.0 / 256};
      for (int i = 0; i < 3; ++i) {
        const int pick = rng.range(0, 6);
        const double fx = pick < 6 ? kFrac[pick] : rng.range(0, 255) / 256.0;
        const double fy = pick < 6 ? kFrac[rng.range(0, 5)] : rng.range(0, 255) / 256.0;
        t.x[i] = as_float(std::floor(cx + rng.uniform(-12, 12)) + fx);
        t.y[i] = as_float(std::floor(cy + rng.uniform(-12, 12)) + fy);
      }
      break;
    }
    case Kind::kFarOutside:
    case Kind::kHuge: {
      // Huge: edges over 10900 px, so the in-block steps need 64 bits.
      const double reach = kind == Kind::kHuge ? 32000 : 8000;
      const double min_share = kind == Kind::kHuge ? 0.5 : 0.12;
      float px, py, qx, qy;
      in_grid(0, &px, &py);
      in_grid(0, &qx, &qy);
      long_edge(rng, px, py, qx, qy, reach, min_share, &t.x[0], &t.y[0], &t.x[1], &t.y[1]);
      const double ang = rng.uniform(0, 6.283185307179586);
      const double r = rng.uniform(0.1, 1.0) * reach;
      t.x[2] = as_float(std::clamp(px + r * std::cos(ang), -32000.0, 32000.0));
      t.y[2] = as_float(std::clamp(py + r * std::sin(ang), -32000.0, 32000.0));
      break;
    }
    case Kind::kCount:
      break;
  }
  return t;
}

struct PathCounts {
  uint64_t partial32 = 0;  // (block, edge) pairs an edge crosses on the 32-bit path
  uint64_t partial64 = 0;  // ... and on the 64-bit path
  uint64_t small_tiles = 0;  // (triangle, tile) pairs within 2 x 2 blocks: the small-triangle path
  uint64_t other_tiles = 0;  // ... and the others
};

std::string describe(const Tri2& t) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < 3; ++i) s << " (" << t.x[i] << ", " << t.y[i] << ")";
  return s.str();
}

// Sets up `t`, rasterizes every tile of the grid at (gx, gy) and checks the
// blocks and the union of their coverage; counts which in-block path each
// crossing edge takes.
::testing::AssertionResult check_triangle(const Tri2& t, int32_t gx, int32_t gy, int tile_size,
                                          const PixelRect& scissor, PathCounts* paths) {
  WinVertex v[3];
  for (int i = 0; i < 3; ++i) {
    v[i].x = t.x[i];
    v[i].y = t.y[i];
    v[i].z = 0.5f;
  }
  SetupParams params;
  params.scissor = scissor;
  TriangleSetup tri{};
  const SetupResult result = detail::setup_triangle(v, params, false, nullptr, &tri);
  const RefTriangle ref = to_ref(t);

  int64_t sx[3], sy[3];
  for (int i = 0; i < 3; ++i) sx[i] = ref_snap(t.x[i]), sy[i] = ref_snap(t.y[i]);
  const int64_t area2 = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
  if ((result == SetupResult::kCulledZeroArea) != (area2 == 0))
    return ::testing::AssertionFailure() << "zero-area cull " << (result == SetupResult::kCulledZeroArea)
                                         << " but snapped area2 " << area2;

  std::vector<uint8_t> cover(size_t(kGrid) * kGrid, 0);
  if (result == SetupResult::kEmitted) {
    if (tri.min_x < scissor.x0 || tri.min_y < scissor.y0 || tri.max_x > scissor.x1 || tri.max_y > scissor.y1)
      return ::testing::AssertionFailure() << "bounds [" << tri.min_x << ", " << tri.max_x << ") x ["
                                           << tri.min_y << ", " << tri.max_y << ") leave the scissor";
    const uint32_t nb = uint32_t(tile_size / detail::kBlockSize);
    std::vector<Block> blocks(size_t(nb) * nb);
    std::vector<uint8_t> listed(blocks.size());
    for (int ty = 0; ty < kGrid / tile_size; ++ty) {
      for (int tx = 0; tx < kGrid / tile_size; ++tx) {
        const TileRect rect{gx + tx * tile_size, gy + ty * tile_size, nb, nb};
        RasterCounters counters;
        // Which path the rasterizer takes: at most 2 x 2 blocks of the tile
        // inside the bounds (its small-triangle path when the edges fit too).
        const int32_t bx0 = std::max(tri.min_x, rect.x0), bx1 = std::min(tri.max_x, rect.x0 + tile_size);
        const int32_t by0 = std::max(tri.min_y, rect.y0), by1 = std::min(tri.max_y, rect.y0 + tile_size);
        if (bx0 < bx1 && by0 < by1) {
          const bool small = (bx1 - 1) / 4 - bx0 / 4 < 2 && (by1 - 1) / 4 - by0 / 4 < 2;
          (small ? paths->small_tiles : paths->other_tiles) += 1;
        }
        const uint32_t n = detail::rasterize_tile(tri, rect, HizView{}, blocks.data(), &counters);
        if (n > blocks.size()) return ::testing::AssertionFailure() << n << " blocks in a tile of " << blocks.size();
        // Every SIMD target lists the same blocks with the same masks.
        for (int64_t target : detail::runnable_targets()) {
          std::vector<Block> other(blocks.size());
          RasterCounters c2;
          const uint32_t n2 = detail::rasterize_tile_for(target)(tri, rect, HizView{}, other.data(), &c2);
          bool same = n2 == n;
          for (uint32_t k = 0; k < n && same; ++k)
            same = other[k].bx == blocks[k].bx && other[k].by == blocks[k].by && other[k].mask == blocks[k].mask;
          if (!same) return ::testing::AssertionFailure() << "target " << target << " lists other blocks";
        }
        std::fill(listed.begin(), listed.end(), uint8_t(0));
        int64_t prev = -1;
        for (uint32_t k = 0; k < n; ++k) {
          const Block& b = blocks[k];
          const int64_t idx = int64_t(b.by) * nb + b.bx;
          if (b.bx >= nb || b.by >= nb || idx <= prev)
            return ::testing::AssertionFailure() << "block " << k << " (" << int(b.bx) << ", " << int(b.by)
                                                 << ") out of the tile or out of row-major order";
          prev = idx;
          listed[size_t(idx)] = 1;
          const int32_t px = rect.x0 + b.bx * detail::kBlockSize, py = rect.y0 + b.by * detail::kBlockSize;
          const uint16_t want = detail::block_coverage_reference(tri, px, py);
          if (b.mask == 0 || b.mask != want)
            return ::testing::AssertionFailure() << "block at pixel (" << px << ", " << py << ") mask 0x" << std::hex
                                                 << b.mask << " reference 0x" << want;
          for (int l = 0; l < detail::kBlockPixels; ++l) {
            if (b.mask & (1u << l))
              cover[size_t(py - gy + detail::kBlockLaneY[l]) * kGrid + size_t(px - gx + detail::kBlockLaneX[l])] += 1;
          }
          // Which path the rasterizer took for each edge crossing the block.
          for (int e = 0; e < 3; ++e) {
            bool any_in = false, any_out = false;
            for (int l = 0; l < detail::kBlockPixels; ++l) {
              const int64_t x = int64_t(px + detail::kBlockLaneX[l]) * 256 + 128;
              const int64_t y = int64_t(py + detail::kBlockLaneY[l]) * 256 + 128;
              const bool in = int64_t(tri.edge_a[e]) * x + int64_t(tri.edge_b[e]) * y + tri.edge_c[e] >= 0;
              any_in = any_in || in;
              any_out = any_out || !in;
            }
            if (!(any_in && any_out)) continue;
            const int64_t span = kInBlockSpan * (std::abs(int64_t(tri.edge_a[e])) + std::abs(int64_t(tri.edge_b[e])));
            (span < k32BitLimit ? paths->partial32 : paths->partial64) += 1;
          }
        }
        for (uint32_t by = 0; by < nb; ++by) {
          for (uint32_t bx = 0; bx < nb; ++bx) {
            if (listed[size_t(by) * nb + bx]) continue;
            const int32_t px = rect.x0 + int32_t(bx) * detail::kBlockSize;
            const int32_t py = rect.y0 + int32_t(by) * detail::kBlockSize;
            const uint16_t want = detail::block_coverage_reference(tri, px, py);
            if (want != 0)
              return ::testing::AssertionFailure() << "block at pixel (" << px << ", " << py
                                                   << ") not listed but reference coverage 0x" << std::hex << want;
          }
        }
      }
    }
  }

  // A pixel centre outside the snapped bounding box is outside the triangle,
  // so the reference is asked only inside it (one pixel of margin).
  const int64_t bx0 = (std::min({sx[0], sx[1], sx[2]}) >> 8) - 1, bx1 = (std::max({sx[0], sx[1], sx[2]}) >> 8) + 1;
  const int64_t by0 = (std::min({sy[0], sy[1], sy[2]}) >> 8) - 1, by1 = (std::max({sy[0], sy[1], sy[2]}) >> 8) + 1;
  for (int y = 0; y < kGrid; ++y) {
    for (int x = 0; x < kGrid; ++x) {
      const int px = gx + x, py = gy + y;
      const bool in_scissor = px >= scissor.x0 && px < scissor.x1 && py >= scissor.y0 && py < scissor.y1;
      const bool in_box = px >= bx0 && px <= bx1 && py >= by0 && py <= by1;
      const bool want = in_scissor && in_box && ref_covers(ref, px, py);
      const int got = cover[size_t(y) * kGrid + size_t(x)];
      if (got != int(want))
        return ::testing::AssertionFailure() << "pixel (" << px << ", " << py << ") covered " << got
                                             << " times, reference " << want << " (in scissor " << in_scissor << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(RasterTiles, RandomTrianglesMatchBlockReferenceAndReferenceRasterizer) {
  constexpr int kPerKind = 80;
  constexpr int kTileSizes[] = {16, 32, 64, 128};
  PathCounts paths;
  PathCounts per_kind[int(Kind::kCount)];
  int failures = 0;
  for (uint64_t seed = 1; seed <= uint64_t(kPerKind) * int(Kind::kCount) && failures < 5; ++seed) {
    Rng rng(seed * 7919);
    const Kind kind = Kind(seed % uint64_t(Kind::kCount));
    // The grid anywhere in a 16384 px target, so sample positions reach
    // 22 bits; tiles of every size the device allows.
    const int32_t gx = 128 * rng.range(0, (16384 - kGrid) / 128);
    const int32_t gy = 128 * rng.range(0, (16384 - kGrid) / 128);
    const int tile_size = kTileSizes[rng.range(0, 3)];
    PixelRect scissor{gx, gy, gx + kGrid, gy + kGrid};
    if (rng.range(0, 1) == 1) {
      scissor.x0 = gx + rng.range(0, 120);
      scissor.y0 = gy + rng.range(0, 120);
      scissor.x1 = scissor.x0 + rng.range(1, gx + kGrid - scissor.x0);
      scissor.y1 = scissor.y0 + rng.range(1, gy + kGrid - scissor.y0);
    }
    const Tri2 t = random_triangle(rng, kind, gx, gy);
    PathCounts before = paths;
    const auto ok = check_triangle(t, gx, gy, tile_size, scissor, &paths);
    per_kind[int(kind)].partial32 += paths.partial32 - before.partial32;
    per_kind[int(kind)].partial64 += paths.partial64 - before.partial64;
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << " (" << kind_name(kind) << ", tile " << tile_size << ", grid at " << gx
                    << ", " << gy << ", scissor [" << scissor.x0 << ", " << scissor.x1 << ") x [" << scissor.y0
                    << ", " << scissor.y1 << "), vertices" << describe(t) << "): " << ok.message();
    }
  }
  // The test is only as good as the paths it reaches: both in-block paths,
  // on many blocks.
  EXPECT_GT(paths.partial32, 5000u);
  EXPECT_GT(paths.partial64, 1000u);
  EXPECT_GT(per_kind[int(Kind::kHuge)].partial64, 1000u);
  // And both tile paths: triangles within 2 x 2 blocks of a tile, and larger.
  EXPECT_GT(paths.small_tiles, 50u);
  EXPECT_GT(paths.other_tiles, 500u);
}

// Tiny triangles, a pixel or two as in a dense mesh, many on block and tile
// boundaries: the rasterizer's small-triangle path, with and without a
// scissor, on every tile size.
TEST(RasterTiles, TinyTrianglesMatchBlockReferenceAndReferenceRasterizer) {
  constexpr int kTileSizes[] = {16, 32, 64, 128};
  PathCounts paths;
  int failures = 0;
  for (uint64_t seed = 1; seed <= 3000 && failures < 5; ++seed) {
    Rng rng(seed * 104729);
    const int32_t gx = 128 * rng.range(0, (16384 - kGrid) / 128);
    const int32_t gy = 128 * rng.range(0, (16384 - kGrid) / 128);
    const int tile_size = kTileSizes[rng.range(0, 3)];
    PixelRect scissor{gx, gy, gx + kGrid, gy + kGrid};
    // Centres anywhere, or near a block corner (a multiple of 4 pixels).
    double cx = rng.uniform(gx + 4, gx + kGrid - 4), cy = rng.uniform(gy + 4, gy + kGrid - 4);
    if (rng.coin()) cx = 4 * std::floor(cx / 4) + rng.uniform(-1, 1), cy = 4 * std::floor(cy / 4) + rng.uniform(-1, 1);
    if (rng.range(0, 3) == 0) {
      // A scissor edge through the triangle's neighbourhood.
      scissor.x0 = int32_t(cx) - rng.range(-2, 2);
      scissor.y1 = int32_t(cy) + rng.range(-2, 2) + 1;
    }
    Tri2 t{};
    const double reach = rng.coin() ? 2.5 : 1.0;
    for (int i = 0; i < 3; ++i) {
      t.x[i] = as_float(cx + rng.uniform(-reach, reach));
      t.y[i] = as_float(cy + rng.uniform(-reach, reach));
    }
    const auto ok = check_triangle(t, gx, gy, tile_size, scissor, &paths);
    if (!ok) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << " (tile " << tile_size << ", grid at " << gx << ", " << gy
                    << ", scissor [" << scissor.x0 << ", " << scissor.x1 << ") x [" << scissor.y0 << ", "
                    << scissor.y1 << "), vertices" << describe(t) << "): " << ok.message();
    }
  }
  EXPECT_GT(paths.small_tiles, 2000u);
}

// Hand-made triangles on the paths' boundary: a long edge whose |A| + |B|
// (in 1/256 px) puts the in-block span just under 2^31 (the last 32-bit
// case), on it, and over it (64-bit), at every slope sign.
TEST(RasterTiles, EdgesAtThe32BitLimitMatchTheReference) {
  // 3 * 256 * (|A| + |B|) < 2^31  <=>  |A| + |B| <= 2796202.
  constexpr int64_t kLast32 = 2796202;
  static_assert(kInBlockSpan * kLast32 < k32BitLimit && kInBlockSpan * (kLast32 + 1) >= k32BitLimit);
  constexpr int32_t kG = 896;  // grid origin, a multiple of 128
  PathCounts paths;
  for (int64_t extra : {-256, -1, 0, 1, 2, 256}) {
    for (int sign = 0; sign < 4; ++sign) {
      const int64_t total = kLast32 + extra;
      const int64_t dx = total * 7 / 10, dy = total - dx;
      const int64_t sxs = (sign & 1) ? -1 : 1, sys = (sign & 2) ? -1 : 1;
      // In 1/256 px: the long edge v0 -> v1 passes near the grid centre; the
      // third vertex sits 900 px to one side. Every value is a float exactly
      // (at most 21 significant bits), so snapping returns it unchanged.
      const int64_t cx = (kG + 128) * 256 + 77, cy = (kG + 128) * 256 + 179;
      const int64_t fx[3] = {cx - sxs * dx / 2, cx - sxs * dx / 2 + sxs * dx, cx + 900 * 256 * sys};
      const int64_t fy[3] = {cy - sys * dy / 2, cy - sys * dy / 2 + sys * dy, cy - 900 * 256 * sxs};
      Tri2 t{};
      for (int i = 0; i < 3; ++i) t.x[i] = float(fx[i]) / 256, t.y[i] = float(fy[i]) / 256;
      const PixelRect scissor{kG, kG, kG + kGrid, kG + kGrid};
      PathCounts here;
      EXPECT_TRUE(check_triangle(t, kG, kG, 64, scissor, &here)) << "extra " << extra << " sign " << sign
                                                                  << " vertices" << describe(t);
      // The long edge decides the path: 64-bit exactly when over the limit.
      if (extra <= 0) {
        EXPECT_GT(here.partial32, 0u) << "extra " << extra;
      } else {
        EXPECT_GT(here.partial64, 0u) << "extra " << extra;
      }
      paths.partial32 += here.partial32, paths.partial64 += here.partial64;
    }
  }
  EXPECT_GT(paths.partial32, 0u);
  EXPECT_GT(paths.partial64, 0u);
}

// Window depth at pixel centre (px, py) of the plane through the snapped
// vertices, from exact integer edge values (barycentrics) in double: the
// value the fragment kernel approximates to within float rounding.
double exact_depth(const int64_t sx[3], const int64_t sy[3], const float z[3], int32_t px, int32_t py) {
  const int64_t cx = int64_t(px) * 256 + 128, cy = int64_t(py) * 256 + 128;
  auto edge = [&](int i, int j) { return double((sx[j] - sx[i]) * (cy - sy[i]) - (sy[j] - sy[i]) * (cx - sx[i])); };
  const double area2 = edge(0, 1) + edge(1, 2) + edge(2, 0);
  // Vertex k's weight is the edge opposite it over the doubled area.
  return (edge(1, 2) * z[0] + edge(2, 0) * z[1] + edge(0, 1) * z[2]) / area2;
}

// Hierarchical depth may reject a block only when no covered sample could
// pass. With the stored bound 2^-21 beyond the triangle's nearest covered
// sample (LESS) or farthest (GREATER) (a few float ulps, more than the
// kernel's rounding), that sample would pass against a stored value at the
// bound, so every covered block must still be listed, mask unchanged.
TEST(RasterTiles, HierarchicalDepthKeepsBlocksThatCouldPass) {
  constexpr int kTile = 64;
  constexpr uint32_t kBlocks = kTile / detail::kBlockSize;
  constexpr double kBeyond = 0x1p-21;
  int failures = 0;
  uint64_t rejected_far = 0, blocks_checked = 0;
  for (uint64_t seed = 1; seed <= 300 && failures < 5; ++seed) {
    Rng rng(seed * 104729);
    // Small, large and huge (plane path) triangles with depth in [0.2, 0.8].
    const double reach = seed % 3 == 0 ? 20000 : seed % 3 == 1 ? 40 : 4;
    WinVertex v[3];
    int64_t sx[3], sy[3];
    float z[3];
    const double cx = rng.uniform(0, kTile), cy = rng.uniform(0, kTile);
    for (int i = 0; i < 3; ++i) {
      v[i].x = float(cx + rng.uniform(-reach, reach));
      v[i].y = float(cy + rng.uniform(-reach, reach));
      v[i].z = z[i] = float(rng.uniform(0.2, 0.8));
      sx[i] = ref_snap(v[i].x), sy[i] = ref_snap(v[i].y);
    }
    SetupParams params;
    params.scissor = {0, 0, kTile, kTile};
    TriangleSetup tri{};
    if (detail::setup_triangle(v, params, false, nullptr, &tri) != SetupResult::kEmitted) continue;
    const TileRect rect{0, 0, kBlocks, kBlocks};
    std::vector<Block> all(kBlocks * kBlocks), got(kBlocks * kBlocks);
    RasterCounters counters;
    const uint32_t n_all = detail::rasterize_tile(tri, rect, HizView{}, all.data(), &counters);
    blocks_checked += n_all;

    std::vector<float> max_less(kBlocks * kBlocks, 1.0f), min_greater(kBlocks * kBlocks, 0.0f);
    for (uint32_t k = 0; k < n_all; ++k) {
      const Block& b = all[k];
      double lo = 2, hi = -1;
      for (int l = 0; l < detail::kBlockPixels; ++l) {
        if (!(b.mask & (1u << l))) continue;
        const double zs = exact_depth(sx, sy, z, b.bx * 4 + detail::kBlockLaneX[l], b.by * 4 + detail::kBlockLaneY[l]);
        lo = std::min(lo, zs), hi = std::max(hi, zs);
      }
      max_less[size_t(b.by) * kBlocks + b.bx] = float(lo + kBeyond);
      min_greater[size_t(b.by) * kBlocks + b.bx] = float(hi - kBeyond);
    }
    for (HizView::Test test : {HizView::Test::kLess, HizView::Test::kGreater}) {
      HizView hiz{test, max_less.data(), min_greater.data()};
      RasterCounters cn;
      const uint32_t n = detail::rasterize_tile(tri, rect, hiz, got.data(), &cn);
      bool same = n == n_all && cn.hiz_rejected_samples == 0;
      for (uint32_t k = 0; same && k < n; ++k)
        same = got[k].bx == all[k].bx && got[k].by == all[k].by && got[k].mask == all[k].mask;
      if (!same) {
        ++failures;
        ADD_FAILURE() << "seed " << seed << (test == HizView::Test::kLess ? " LESS" : " GREATER") << ": " << n
                      << " of " << n_all << " blocks kept, " << cn.hiz_rejected_samples << " samples rejected";
      }
    }
    // Stored depth 0.1 everywhere is nearer than the small triangles'
    // every sample (>= 0.2, no extrapolation beyond their vertices' range in
    // a block they cover): the feature must reject something.
    std::vector<float> near_max(kBlocks * kBlocks, 0.1f), near_min(kBlocks * kBlocks, 0.1f);
    HizView hiz{HizView::Test::kLess, near_max.data(), near_min.data()};
    RasterCounters cn;
    detail::rasterize_tile(tri, rect, hiz, got.data(), &cn);
    rejected_far += cn.hiz_rejected_samples;
  }
  EXPECT_GT(blocks_checked, 3000u);
  EXPECT_GT(rejected_far, 0u);
}

// ---- Through the Device: Solid shader into RGBA8 ----

constexpr uint32_t kWhite = 0xFFFFFFFFu;  // Solid's default colour (1, 1, 1, 1)

Device make_device() {
  auto d = Device::create({});
  EXPECT_TRUE(bool(d)) << (d ? "" : d.error().message);
  return std::move(*d);
}

struct Point {
  float x, y, z = 0;
};

DrawSpec solid_draw(const std::vector<Point>& verts, uint32_t w, uint32_t h, Vec4f color = {1, 1, 1, 1}) {
  DrawSpec d;
  d.program = Solid_program();
  d.pipeline.bindings[0].stride = 4 * sizeof(float);
  for (const Point& p : verts) d.vertices.insert(d.vertices.end(), {p.x, p.y, p.z, 1.0f});
  d.uniforms.mvp = window_to_clip(w, h);
  d.uniforms.color = color;
  return d;
}

std::vector<uint32_t> to_pixels(const Rendered& r, uint32_t w, uint32_t h) {
  std::vector<uint32_t> px;
  if (r.color.empty() || r.color[0].size() != size_t(w) * h * 4) return px;
  px.resize(size_t(w) * h);
  std::memcpy(px.data(), r.color[0].data(), px.size() * 4);
  return px;
}

std::vector<uint32_t> render_solid(Device& dev, const std::vector<Point>& verts, uint32_t w, uint32_t h,
                                   Scissor scissor = {}, std::array<float, 4> clear = {0, 0, 0, 0}) {
  const DrawSpec d = solid_draw(verts, w, h);
  TargetSpec ts;
  ts.width = w, ts.height = h;
  ts.clear_color = clear;
  ts.scissor = scissor;
  return to_pixels(render(dev, ts, std::span(&d, 1)), w, h);
}

std::string picture_of(const std::vector<uint32_t>& px, uint32_t w, uint32_t h) {
  std::string s;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) s += px[size_t(y) * w + x] == kWhite ? '#' : px[size_t(y) * w + x] == 0 ? '.' : '?';
    s += '\n';
  }
  return s;
}

// A fill-rule case: a triangle in window pixels and the pixels it must
// cover in the top-left 12 x 12 of the target, drawn row by row ('#'
// covered); the rest of the target stays clear.
struct FillCase {
  const char* name;
  std::array<Point, 3> v;
  std::array<const char*, 12> expected;
};

// Every case's expectation is worked out by hand from the conventions: pixel
// (px, py) is sampled at (px + 0.5, py + 0.5), snapped positions are
// floor(v * 256 + 0.5) / 256, and a centre exactly on an edge is in only for
// a top edge (horizontal, interior below) or a left edge (interior to its
// right, not horizontal).
const FillCase kFillCases[] = {
    // Top edge y = 2.5 (in: row 2), left edge x = 2.5 (in: column 2), the
    // diagonal x + y = 11 is a right edge (out: centres with px + py = 10).
    // So px >= 2, py >= 2, px + py <= 9. Vertex (2, 2) is on the top and
    // left edges: in; vertices (8, 2) and (2, 8) touch the diagonal: out.
    {"top-left corner",
     {{{2.5f, 2.5f}, {8.5f, 2.5f}, {2.5f, 8.5f}}},
     {"............", "............", "..######....", "..#####.....", "..####......", "..###.......",
      "..##........", "..#.........", "............", "............", "............", "............"}},
    // The other half of the square [2.5, 8.5]^2: bottom edge y = 8.5 (out:
    // row 8), right edge x = 8.5 (out: column 8), the diagonal is now a left
    // edge (in: px + py = 10). So px <= 7, py <= 7, px + py >= 10; with the
    // case above it covers rows and columns 2..7 exactly once. All three
    // vertex centres are on a bottom or right edge: out.
    {"bottom-right corner",
     {{{8.5f, 8.5f}, {2.5f, 8.5f}, {8.5f, 2.5f}}},
     {"............", "............", "............", ".......#....", "......##....", ".....###....",
      "....####....", "...#####....", "............", "............", "............", "............"}},
    // Apex up: left edge from (1.5, 9.5) to (5.5, 1.5) is in, right edge out,
    // bottom edge y = 9.5 out (row 9 empty). Row py spans centres with
    // 5.5 - (cy - 1.5) / 2 <= cx < 5.5 + (cy - 1.5) / 2; in odd rows centres
    // lie on both slanted edges (left one in, right one out). The apex (5, 1)
    // lies on both: out.
    {"apex up, bottom edge",
     {{{5.5f, 1.5f}, {1.5f, 9.5f}, {9.5f, 9.5f}}},
     {"............", "............", ".....#......", "....##......", "....###.....", "...####.....",
      "...#####....", "..######....", "..#######...", "............", "............", "............"}},
    // Apex down: top edge y = 2.5 in (row 2 from centre 1.5, on the left edge,
    // to 8.5; 9.5 is on the right edge: out). Row py spans
    // 1.5 + (cy - 2.5) / 2 <= cx < 9.5 - (cy - 2.5) / 2; apex (5, 10): out.
    {"apex down, top edge",
     {{{1.5f, 2.5f}, {9.5f, 2.5f}, {5.5f, 10.5f}}},
     {"............", "............", ".########...", "..#######...", "..######....", "...#####....",
      "...####.....", "....###.....", "....##......", ".....#......", "............", "............"}},
    // One pixel: the top-left vertex's centre (4, 4) is on the top and left
    // edges; (5, 4) and (4, 5) touch the diagonal right edge.
    {"only its top-left vertex",
     {{{4.5f, 4.5f}, {5.5f, 4.5f}, {4.5f, 5.5f}}},
     {"............", "............", "............", "............", "....#.......", "............",
      "............", "............", "............", "............", "............", "............"}},
    // The other half of that pixel square: every vertex centre is on its
    // bottom or right edge, so a triangle of area 1/2 covers nothing.
    {"covers none of its vertices",
     {{{5.5f, 5.5f}, {4.5f, 5.5f}, {5.5f, 4.5f}}},
     {"............", "............", "............", "............", "............", "............",
      "............", "............", "............", "............", "............", "............"}},
    // The first case moved by -1/512 px: v * 256 + 0.5 lands on an integer,
    // which floor keeps, so every vertex snaps back onto 2.5 or 8.5 and the
    // picture is the first case's.
    {"half a step below snaps up",
     {{{2.5f - 1.0f / 512, 2.5f - 1.0f / 512},
       {8.5f - 1.0f / 512, 2.5f - 1.0f / 512},
       {2.5f - 1.0f / 512, 8.5f - 1.0f / 512}}},
     {"............", "............", "..######....", "..#####.....", "..####......", "..###.......",
      "..##........", "..#.........", "............", "............", "............", "............"}},
    // The first case moved by +1/512 px: it snaps to +1/256, so the top and
    // left edges pass just below / right of row and column 2's centres (out)
    // and the diagonal, now x + y = 11 + 2/256, has the centres with
    // px + py = 10 strictly inside. So px >= 3, py >= 3, px + py <= 10.
    {"half a step above snaps up",
     {{{2.5f + 1.0f / 512, 2.5f + 1.0f / 512},
       {8.5f + 1.0f / 512, 2.5f + 1.0f / 512},
       {2.5f + 1.0f / 512, 8.5f + 1.0f / 512}}},
     {"............", "............", "............", "...#####....", "...####.....", "...###......",
      "...##.......", "...#........", "............", "............", "............", "............"}},
    // A vertical left edge x = 3.5 (in: column 3) and a long right edge from
    // (7.5, 1.5) to (3.5, 10.5) (out), crossing block boundaries; row cy
    // covers 3.5 <= cx < 3.5 + 4 (10.5 - cy) / 9, and the right edge meets
    // pixel centres only at its ends, (7, 1) and (3, 10), both out. The top
    // edge y = 1.5 has row 1's centres 3.5 .. 6.5 in.
    {"vertical left edge, long right edge",
     {{{3.5f, 1.5f}, {7.5f, 1.5f}, {3.5f, 10.5f}}},
     {"............", "...####.....", "...####.....", "...####.....", "...###......", "...###......",
      "...##.......", "...##.......", "...#........", "...#........", "............", "............"}},
};

TEST(FillRule, HandBuiltCasesInEveryVertexOrder) {
  Device dev = make_device();
  // A power of two, so window_to_clip and the viewport transform are exact
  // (x * 2/16 - 1, then * 8 + 8) and the half-step snapping cases stay ties.
  constexpr uint32_t kSize = 16;
  // Three rotations of each winding: the rule may not depend on which vertex
  // comes first or on the orientation.
  constexpr int kOrders[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (const FillCase& c : kFillCases) {
    for (const auto& order : kOrders) {
      SCOPED_TRACE(std::string(c.name) + ", order " + std::to_string(order[0]) + std::to_string(order[1]) +
                   std::to_string(order[2]));
      const std::vector<Point> verts = {c.v[order[0]], c.v[order[1]], c.v[order[2]]};
      const std::vector<uint32_t> px = render_solid(dev, verts, kSize, kSize);
      ASSERT_EQ(px.size(), size_t(kSize) * kSize);
      RefTriangle ref;
      for (int i = 0; i < 3; ++i) ref.v[i].x = verts[i].x, ref.v[i].y = verts[i].y;
      int wrong = 0, wrong_ref = 0;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const bool want = y < 12 && x < 12 && c.expected[y][x] == '#';
          const uint32_t got = px[size_t(y) * kSize + x];
          wrong += got != (want ? kWhite : 0u);
          wrong_ref += ref_covers(ref, int(x), int(y)) != want;
        }
      }
      std::string expected;
      for (const char* row : c.expected) expected += std::string(row) + "\n";
      EXPECT_EQ(wrong, 0) << "rendered:\n" << picture_of(px, kSize, kSize) << "expected:\n" << expected;
      // The hand-worked picture and the reference rasterizer must agree too,
      // or one of them misreads the conventions.
      EXPECT_EQ(wrong_ref, 0) << "the reference disagrees with the hand-worked picture";
    }
  }
}

// Seeded triangles through the Device on the pixel-centre and snapping
// lattice (coordinates that are multiples of 1/4 and 1/256 px, so many
// centres lie exactly on edges and vertices), each whole image against the
// reference, in both windings. With a power-of-two target and coordinates on
// the 1/256 grid, x * 2/w - 1 and the viewport's inverse are exact in float,
// so the device snaps exactly the positions the reference is given.
TEST(FillRule, LatticeTrianglesMatchTheReferenceInBothWindings) {
  Device dev = make_device();
  constexpr uint32_t kW = 64, kH = 32;  // powers of two: exact transforms
  int failures = 0;
  for (uint64_t seed = 1; seed <= 60 && failures < 3; ++seed) {
    Rng rng(seed * 31337);
    std::vector<Point> verts;
    const double step = (seed % 2) ? 0.25 : 1.0 / 256;
    for (int i = 0; i < 3; ++i) {
      const double x = std::floor(rng.uniform(-6, kW + 6) / step) * step;
      const double y = std::floor(rng.uniform(-6, kH + 6) / step) * step;
      verts.push_back({float(x), float(y)});
    }
    for (int winding = 0; winding < 2; ++winding) {
      if (winding == 1) std::swap(verts[1], verts[2]);
      const std::vector<uint32_t> px = render_solid(dev, verts, kW, kH);
      ASSERT_EQ(px.size(), size_t(kW) * kH);
      RefTriangle ref;
      for (int i = 0; i < 3; ++i) ref.v[i].x = verts[i].x, ref.v[i].y = verts[i].y;
      for (uint32_t y = 0; y < kH; ++y) {
        for (uint32_t x = 0; x < kW; ++x) {
          const uint32_t want = ref_covers(ref, int(x), int(y)) ? kWhite : 0u;
          if (px[size_t(y) * kW + x] != want) {
            ++failures;
            ADD_FAILURE() << "seed " << seed << " winding " << winding << ": pixel (" << x << ", " << y << ") is 0x"
                          << std::hex << px[size_t(y) * kW + x] << ", reference 0x" << want << "\n"
                          << picture_of(px, kW, kH);
            y = kH;
            break;
          }
        }
      }
    }
  }
}

// ---- (c) Scissor ----

// Pixels outside the scissor keep the clear colour; inside, coverage is the
// reference's. Scissors inside the target, across its edges, and one pixel.
TEST(Scissor, PixelsOutsideAreNeverWritten) {
  Device dev = make_device();
  constexpr uint32_t kW = 128, kH = 64;  // powers of two: exact transforms
  const uint32_t kClear = 0xFF0000FFu;  // (1, 0, 0, 1): red, opaque
  const Scissor scissors[] = {
      {.x = 9, .y = 13, .width = 30, .height = 21},
      {.x = 16, .y = 16, .width = 16, .height = 16},  // block- and tile-aligned
      {.x = -10, .y = 40, .width = 40, .height = 100},  // across the left and bottom edges
      {.x = 100, .y = -5, .width = 1000, .height = 20},  // across the right and top edges
      {.x = 33, .y = 47, .width = 1, .height = 1},
  };
  int failures = 0;
  for (uint64_t seed = 1; seed <= 40 && failures < 3; ++seed) {
    Rng rng(seed * 2654435761u);
    std::vector<Point> verts;
    // Triangles from small to twice the target, many crossing the scissor.
    const double reach = (seed % 3 == 0) ? 2000 : 60;
    // On the 1/256 grid, so the device and the reference see the same positions.
    auto grid = [](double v) { return float(std::floor(v * 256) / 256); };
    for (int i = 0; i < 3; ++i)
      verts.push_back({grid(rng.uniform(-reach, kW + reach)), grid(rng.uniform(-reach, kH + reach))});
    const Scissor sc = scissors[seed % std::size(scissors)];
    const std::vector<uint32_t> px = render_solid(dev, verts, kW, kH, sc, {1, 0, 0, 1});
    ASSERT_EQ(px.size(), size_t(kW) * kH);
    RefTriangle ref;
    for (int i = 0; i < 3; ++i) ref.v[i].x = verts[i].x, ref.v[i].y = verts[i].y;
    for (uint32_t y = 0; y < kH; ++y) {
      for (uint32_t x = 0; x < kW; ++x) {
        const bool inside = int64_t(x) >= sc.x && int64_t(x) < sc.x + int64_t(sc.width) && int64_t(y) >= sc.y &&
                            int64_t(y) < sc.y + int64_t(sc.height);
        const uint32_t want = inside && ref_covers(ref, int(x), int(y)) ? kWhite : kClear;
        if (px[size_t(y) * kW + x] != want) {
          ++failures;
          ADD_FAILURE() << "seed " << seed << ", scissor (" << sc.x << ", " << sc.y << ") " << sc.width << " x "
                        << sc.height << ": pixel (" << x << ", " << y << ") is 0x" << std::hex
                        << px[size_t(y) * kW + x] << ", expected 0x" << want;
          y = kH;
          break;
        }
      }
    }
  }
}

// ---- (d) Hierarchical depth ----

// Depth of the background quad A at pixel column px: A spans the 64 x 64
// target with window depth 0.25 at x = 0 and 0.75 at x = 64, so at the
// centre 0.25 + (px + 0.5) / 128: multiples of 2^-8, exact in float, and the
// plane's slope (1/128) and every product the kernel forms are exact too.
double background_depth(int px) { return 0.25 + (px + 0.5) / 128.0; }

// The quantisation of a D24 target, as the fragment kernel computes it in
// float: round(z * (2^24 - 1)).
int64_t d24(double z) {
  const float scaled = float(z) * 16777215.0f;
  return int64_t(scaled + 0.5f);
}

struct HizCase {
  const char* name;
  Compare compare;
  float clear_depth;
  // Window depth of the occluder B at the top and bottom rows (linear in y
  // between its vertices at y = 0 and y = 64).
  double z_top, z_bottom;
};

// Window depth -> the z of a vertex under window_to_clip (z_win = z * 0.5 + 0.5).
float clip_z(double z_win) { return float(2.0 * z_win - 1.0); }

std::vector<Point> quad(double z_top_left, double z_top_right, double z_bottom_left, double z_bottom_right) {
  // Two triangles over [0, 64]^2 sharing the diagonal.
  const Point tl{0, 0, clip_z(z_top_left)}, tr{64, 0, clip_z(z_top_right)};
  const Point bl{0, 64, clip_z(z_bottom_left)}, br{64, 64, clip_z(z_bottom_right)};
  return {tl, tr, bl, tr, br, bl};
}

// A draws the background, then B is depth-tested against it. Per pixel, B
// wins exactly where its depth compares true against A's (the clear loses
// to A everywhere). The cases put B just beyond or exactly at a block's
// stored bound, where a hierarchical test that is not conservative would
// reject a block that still has passing pixels.
TEST(HierarchicalDepth, NeverChangesThePerPixelResult) {
  Device dev = make_device();
  constexpr uint32_t kSize = 64;
  // Block columns 40..43 hold A at 0.56640625 .. 0.58984375 (max at px 43);
  // block 36..39 at 0.53515625 (min at px 36) .. 0.55859375.
  const double a43 = background_depth(43), a36 = background_depth(36);
  const HizCase cases[] = {
      // Just nearer than the block's maximum: only column 43 of that block
      // passes, and every column right of it.
      {"less, just below a block maximum", Compare::kLess, 1.0f, a43 - 0x1p-24, a43 - 0x1p-24},
      // Equal to the block's maximum: LESS_EQUAL passes at column 43 itself.
      {"less-equal, at a block maximum", Compare::kLessEqual, 1.0f, a43, a43},
      {"less, equal to a block maximum fails", Compare::kLess, 1.0f, a43, a43},
      // Just farther than the block's minimum with GREATER: column 36 and
      // everything left of it.
      {"greater, just above a block minimum", Compare::kGreater, 0.0f, a36 + 0x1p-24, a36 + 0x1p-24},
      {"greater-equal, at a block minimum", Compare::kGreaterEqual, 0.0f, a36, a36},
      // Sloped in y (0.625 - (py + 0.5) / 256 at the centres, exact): B wins
      // in a diagonal band, many blocks partly, and never ties with A since
      // py = 94.5 - 2 px has no integer solution.
      {"less, sloped across blocks", Compare::kLess, 1.0f, 0.625, 0.375},
      {"greater, sloped across blocks", Compare::kGreater, 0.0f, 0.625, 0.375},
  };
  const uint32_t kA = 0xFF00FF00u;  // (0, 1, 0, 1): green
  for (Format depth_format : {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT}) {
    for (const HizCase& c : cases) {
      SCOPED_TRACE(std::string(c.name) + (depth_format == Format::kD32_FLOAT ? ", D32F" : ", D24S8"));
      DrawSpec draws[2] = {solid_draw(quad(0.25, 0.75, 0.25, 0.75), kSize, kSize, {0, 1, 0, 1}),
                           solid_draw(quad(c.z_top, c.z_top, c.z_bottom, c.z_bottom), kSize, kSize)};
      for (DrawSpec& d : draws) d.pipeline.depth = {.test = true, .write = true, .compare = c.compare};
      // A must cover everything whatever the clear: ALWAYS for A.
      draws[0].pipeline.depth.compare = Compare::kAlways;
      TargetSpec ts;
      ts.width = ts.height = kSize;
      ts.depth = depth_format;
      ts.clear_depth = c.clear_depth;
      const std::vector<uint32_t> px = to_pixels(render(dev, ts, draws), kSize, kSize);
      ASSERT_EQ(px.size(), size_t(kSize) * kSize);
      int wins = 0, losses = 0, wrong = 0;
      std::string first_wrong;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const double za = background_depth(int(x));
          const double zb = c.z_top + (c.z_bottom - c.z_top) * (y + 0.5) / 64.0;
          // Both depths are exact floats (see background_depth and the case
          // comments), so the comparison here is the kernel's.
          const bool d24f = depth_format == Format::kD24_UNORM_S8_UINT;
          const int cmp = d24f ? (d24(zb) < d24(za) ? -1 : d24(zb) > d24(za) ? 1 : 0)
                               : (float(zb) < float(za) ? -1 : float(zb) > float(za) ? 1 : 0);
          bool pass = false;
          switch (c.compare) {
            case Compare::kLess: pass = cmp < 0; break;
            case Compare::kLessEqual: pass = cmp <= 0; break;
            case Compare::kGreater: pass = cmp > 0; break;
            case Compare::kGreaterEqual: pass = cmp >= 0; break;
            default: break;
          }
          (pass ? wins : losses) += 1;
          const uint32_t want = pass ? kWhite : kA;
          if (px[size_t(y) * kSize + x] != want && wrong++ == 0) {
            std::ostringstream s;
            s << "pixel (" << x << ", " << y << ") is 0x" << std::hex << px[size_t(y) * kSize + x] << ", expected 0x"
              << want << std::dec << " (A " << za << ", B " << zb << ")";
            first_wrong = s.str();
          }
        }
      }
      EXPECT_EQ(wrong, 0) << first_wrong;
      // Each case has both outcomes, so neither "all pass" nor "all fail"
      // slips through.
      EXPECT_GT(wins, 0);
      EXPECT_GT(losses, 0);
    }
  }
}

// Line and point primitives are front-facing, whatever way the quads that
// draw them wind; lines and points of the polygon modes face as their
// polygon does (Solid draws front red, back blue).
TEST(Facing, LinesAndPointsFaceAsTheirPrimitive) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  constexpr uint32_t kW = 32;
  const uint32_t red = 0xFF0000FFu, blue = 0xFFFF0000u;
  auto count = [](const std::vector<uint32_t>& px, uint32_t c) { return std::count(px.begin(), px.end(), c); };
  // Segments and points in every direction.
  std::vector<Point> lines = {{4, 4}, {28, 6}, {28, 10}, {4, 8}, {10, 30}, {12, 2}, {20, 2}, {18, 30}};
  for (Topology topo : {Topology::kLineList, Topology::kPointList}) {
    DrawSpec d = solid_draw(lines, kW, kW);
    d.pipeline.topology = topo;
    d.pipeline.point_size = 3.0f;
    d.uniforms.params.x = 1.0f;
    TargetSpec ts{.width = kW, .height = kW};
    const auto px = to_pixels(render(*dev, ts, std::span(&d, 1)), kW, kW);
    EXPECT_GT(count(px, red), 20) << int(topo);
    EXPECT_EQ(count(px, blue), 0) << int(topo);
  }
  // One triangle each way round: counter-clockwise as the target shows it
  // (y down) is front, as for filled triangles.
  const std::vector<Point> ccw = {{4, 4}, {4, 28}, {28, 4}}, cw = {{4, 4}, {28, 4}, {4, 28}};
  for (PolygonMode mode : {PolygonMode::kLine, PolygonMode::kPoint}) {
    for (int k = 0; k < 2; ++k) {
      DrawSpec d = solid_draw(k == 0 ? ccw : cw, kW, kW);
      d.pipeline.polygon_mode = mode;
      d.pipeline.point_size = 3.0f;
      d.uniforms.params.x = 1.0f;
      TargetSpec ts{.width = kW, .height = kW};
      const auto px = to_pixels(render(*dev, ts, std::span(&d, 1)), kW, kW);
      const uint32_t want = k == 0 ? red : blue, other = k == 0 ? blue : red;
      EXPECT_GT(count(px, want), 8) << int(mode) << " " << k;
      EXPECT_EQ(count(px, other), 0) << int(mode) << " " << k;
    }
  }
}

}  // namespace
}  // namespace tessera::test
