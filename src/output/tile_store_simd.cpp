// SIMD tile stores (tile_store_simd.hpp), compiled for every target through
// foreach_target. Row r of a block is its lane pairs (0,1) (4,5), (2,3)
// (6,7), (8,9) (12,13), (10,11) (14,15) for r = 0..3: two 64-bit halves
// joined into one 128-bit vector.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "output/tile_store_simd.cpp"
#include <hwy/foreach_target.h>

#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include "output/tile_store_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void StoreBlocks32(const uint32_t* tile, uint32_t blocks_x, uint32_t blocks_w, uint32_t blocks_h, uint32_t* rows,
                   size_t pitch, bool swap_rb, bool stream) {
  const hn::FixedTag<uint64_t, 2> d64;
  const hn::Repartition<uint32_t, decltype(d64)> d32;
  static constexpr uint8_t kRowPairs[4][2] = {{0, 4}, {2, 6}, {8, 12}, {10, 14}};
  bool streamed = false;
  for (uint32_t by = 0; by < blocks_h; ++by) {
    const uint32_t* block_row = tile + size_t(by) * blocks_x * 16;
    for (uint32_t r = 0; r < 4; ++r) {
      uint32_t* row = rows + (size_t(by) * 4 + r) * pitch;
      const uint32_t* b = block_row;
      const uint32_t p0 = kRowPairs[r][0], p1 = kRowPairs[r][1];
      // Pixel pairs are 8-byte aligned in the tile (even lanes of a
      // cache-aligned buffer) but read unaligned: nothing here needs more.
      auto pixels = [&](uint32_t bx) {
        const uint64_t* q = reinterpret_cast<const uint64_t*>(b + size_t(bx) * 16);
        const auto lo = hn::LoadU(hn::FixedTag<uint64_t, 1>(), q + p0 / 2);
        const auto hi = hn::LoadU(hn::FixedTag<uint64_t, 1>(), q + p1 / 2);
        const auto v = hn::BitCast(d32, hn::Combine(d64, hi, lo));
        if (!swap_rb) return v;
        // (v & 0xFF00FF00) | (v >> 16 & 0xFF) | (v & 0xFF) << 16
        const auto keep = hn::And(v, hn::Set(d32, 0xFF00FF00u));
        const auto byte0 = hn::And(v, hn::Set(d32, 0xFFu));
        const auto byte2 = hn::And(hn::ShiftRight<16>(v), hn::Set(d32, 0xFFu));
        return hn::Or(keep, hn::Or(byte2, hn::ShiftLeft<16>(byte0)));
      };
      if (stream && (reinterpret_cast<uintptr_t>(row) & 15) == 0) {
        for (uint32_t bx = 0; bx < blocks_w; ++bx) hn::Stream(pixels(bx), d32, row + size_t(bx) * 4);
        streamed = true;
      } else {
        for (uint32_t bx = 0; bx < blocks_w; ++bx) hn::StoreU(pixels(bx), d32, row + size_t(bx) * 4);
      }
    }
  }
  if (streamed) hwy::FlushStream();
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

StoreBlocks32Fn store_blocks32_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return &N_AVX3::StoreBlocks32;
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return &N_AVX2::StoreBlocks32;
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return &N_SSE4::StoreBlocks32;
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return &N_SSSE3::StoreBlocks32;
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return &N_NEON::StoreBlocks32;
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return &N_EMU128::StoreBlocks32;
#endif
    default: return nullptr;
  }
}

}  // namespace tessera::detail
#endif
