// Unit tests of the tile buffers (src/output/tile_buffer): a load followed
// by a store gives back every pixel of the target, on targets whose sizes
// are not multiples of the tile or the block, for each element size, and
// a pixel lands in the lane the block layout (contract.hpp) gives it; the
// SIMD store of 32-bit tiles, streamed or not, writes the scalar copy's
// bytes on every target, on rows that are 16-byte aligned and rows that
// are not.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/simd_targets.hpp"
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

// Stores every tile of a random 32-bit target through the scalar copy and
// through each target's SIMD store, into buffers whose untouched bytes are
// a marker, and compares them whole. `offset` shifts the plane's start by
// that many pixels from a 64-byte boundary, so rows lose 16-byte alignment.
// BGRA8 targets go through the same stores with red and blue swapped at
// load and store: a round trip gives the bytes back either way.
TEST(TileStoreSimd, MatchesTheScalarCopyOnEveryTarget) {
  const Case cases[] = {{64, 64, 64, 4}, {130, 67, 64, 4}, {37, 23, 16, 4}, {5, 3, 16, 4}, {1920, 72, 64, 4},
                        {67, 130, 128, 4}, {3, 3, 16, 4}};
  for (const Format format : {Format::kRGBA8_UNORM, Format::kBGRA8_UNORM}) {
    for (const Case& c : cases) {
      for (uint32_t offset : {0u, 1u, 2u, 4u}) {
        test::Rng rng(c.width * 977 + c.height * 13 + offset);
        std::vector<uint32_t> src(size_t(c.width) * c.height);
        for (auto& v : src) v = rng.next();
        const TargetPlane in{reinterpret_cast<uint8_t*>(src.data()), c.width, c.height, 4};
        const size_t words = size_t(c.width) * c.height + offset + 16;
        CacheAlignedVector<uint32_t> want(words, 0xA5A5A5A5u);
        const TargetPlane want_plane{reinterpret_cast<uint8_t*>(want.data() + offset), c.width, c.height, 4};

        TileLayout layout;
        layout.color_count = 1;
        layout.color_bytes = 4;
        layout.color_format[0] = format;
        layout.tile_size = c.tile;
        auto store_all = [&](TileStore& ts, const TargetPlane& out, bool stream) {
          for (uint32_t y0 = 0; y0 < c.height; y0 += c.tile) {
            for (uint32_t x0 = 0; x0 < c.width; x0 += c.tile) {
              ts.begin_tile(int32_t(x0), int32_t(y0));
              ts.load_color(0, in);
              ts.store_color(0, out, stream);
            }
          }
        };
        TileStore scalar;
        scalar.prepare(layout);
        store_all(scalar, want_plane, false);
        ASSERT_EQ(std::memcmp(want.data() + offset, src.data(), src.size() * 4), 0) << "scalar copy";

        for (int64_t target : runnable_targets()) {
          for (bool stream : {false, true}) {
            SCOPED_TRACE(::testing::Message() << to_string(format) << " target " << target << " size " << c.width
                                              << "x" << c.height
                                              << " tile " << c.tile << " offset " << offset << " stream " << stream);
            layout.store_blocks32 = tile_simd_for(target).store_blocks32;
            ASSERT_NE(layout.store_blocks32, nullptr);
            TileStore ts;
            ts.prepare(layout);
            CacheAlignedVector<uint32_t> got(words, 0xA5A5A5A5u);
            store_all(ts, TargetPlane{reinterpret_cast<uint8_t*>(got.data() + offset), c.width, c.height, 4},
                      stream);
            ASSERT_EQ(got, want);
          }
        }
      }
    }
  }
}

// The SIMD clear fill sets exactly the words asked for, at any start and
// length (a vector's worth, four, and ragged tails), on every target.
TEST(TileStoreSimd, Fill32SetsExactlyTheWordsAskedFor) {
  for (int64_t target : runnable_targets()) {
    const Fill32Fn fill = tile_simd_for(target).fill32;
    ASSERT_NE(fill, nullptr) << "target " << target;
    for (size_t offset : {0u, 1u, 3u})
      for (size_t count : {0u, 1u, 7u, 16u, 63u, 64u, 65u, 4096u}) {
        SCOPED_TRACE(::testing::Message() << "target " << target << " offset " << offset << " count " << count);
        std::vector<uint32_t> words(count + offset + 80, 0xA5A5A5A5u);
        fill(words.data() + offset, 0x3F800001u, count);
        for (size_t i = 0; i < words.size(); ++i) {
          const bool in = i >= offset && i < offset + count;
          ASSERT_EQ(words[i], in ? 0x3F800001u : 0xA5A5A5A5u) << "word " << i;
        }
      }
  }
}

}  // namespace
}  // namespace tessera::detail
