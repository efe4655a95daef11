// Unit tests of the tile buffers (src/output/tile_buffer): a load followed
// by a store gives back every pixel of the target, on targets whose sizes
// are not multiples of the tile or the block, for each element size, and
// a pixel lands in the lane the block layout (contract.hpp) gives it.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "output/tile_buffer.hpp"
#include "support/rng.hpp"

namespace tessera::detail {
namespace {

struct Case {
  uint32_t width, height, tile, bytes;
};

class TileRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(TileRoundTrip, LoadThenStoreKeepsEveryPixel) {
  const Case c = GetParam();
  test::Rng rng(c.width * 131 + c.height * 7 + c.bytes);
  std::vector<uint8_t> src(size_t(c.width) * c.height * c.bytes);
  for (auto& b : src) b = uint8_t(rng.next() & 0xFF);
  std::vector<uint8_t> dst(src.size(), 0);
  const TargetPlane in{src.data(), c.width, c.height, c.bytes};
  const TargetPlane out{dst.data(), c.width, c.height, c.bytes};

  TileStore ts;
  TileLayout layout;
  layout.color_count = 1;
  layout.color_bytes = c.bytes;
  layout.tile_size = c.tile;
  ts.prepare(layout);
  for (uint32_t y0 = 0; y0 < c.height; y0 += c.tile) {
    for (uint32_t x0 = 0; x0 < c.width; x0 += c.tile) {
      ts.begin_tile(int32_t(x0), int32_t(y0));
      ts.load_color(0, in);
      // Lane l of the tile's second block row's first block holds pixel
      // (kBlockLaneX[l], 4 + kBlockLaneY[l]) of the tile.
      if (c.bytes == 4) {
        const auto* lanes = static_cast<const uint32_t*>(ts.buffers().color[0]) + (c.tile / 4) * 16;
        for (int l = 0; l < kBlockPixels; ++l) {
          const uint32_t x = x0 + kBlockLaneX[l], y = y0 + 4 + kBlockLaneY[l];
          if (x >= c.width || y >= c.height) continue;
          uint32_t want;
          std::memcpy(&want, &src[(size_t(y) * c.width + x) * 4], 4);
          EXPECT_EQ(lanes[l], want) << "lane " << l;
        }
      }
      ts.store_color(0, out);
    }
  }
  ASSERT_EQ(src, dst);
}

INSTANTIATE_TEST_SUITE_P(Sizes, TileRoundTrip,
                         ::testing::Values(Case{64, 64, 64, 4}, Case{37, 23, 16, 4}, Case{130, 67, 64, 4},
                                           Case{5, 3, 16, 4}, Case{1, 1, 16, 4}, Case{37, 23, 16, 1},
                                           Case{130, 67, 32, 1}, Case{67, 130, 128, 4}));

}  // namespace
}  // namespace tessera::detail
