// Stages 6 and 8, setup and raster (src/setup, src/raster), without a
// device: seeded random triangles set up and rasterized tile by tile,
// checked block by block against the 64-bit block reference and pixel by
// pixel against the independent reference rasterizer, on both in-block
// paths (32- and 64-bit), the small-triangle path, edges at the 32-bit
// limit, and hierarchical depth keeping every block that could pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "core/simd_targets.hpp"
#include "raster/rasterizer.hpp"
#include "setup/triangle_setup.hpp"
#include "support/reference_raster.hpp"
#include "support/rng.hpp"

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

// ---- setup + raster against the block reference and the reference ----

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

}  // namespace
}  // namespace tessera::test
