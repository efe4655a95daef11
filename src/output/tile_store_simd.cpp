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
#include "tessera/shader_features.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET <= HWY_AVX3
// Four blocks (64 pixels, four 512-bit vectors of eight pixel pairs) to
// their four rows of 16 pixels. Pair k of a block is lanes 2k, 2k + 1, so
// row r is pairs (0 2) (1 3) (4 6) (5 7) for r = 0..3: one two-source
// permute takes rows 0 and 1 (or 2 and 3) of two blocks, and a 128-bit
// shuffle joins two such halves into a row.
HWY_INLINE void store_four_blocks(const uint32_t* b, uint32_t* row0, size_t pitch, bool swap_rb, bool stream) {
  const __m512i a = _mm512_loadu_si512(b), bb = _mm512_loadu_si512(b + 16);
  const __m512i c = _mm512_loadu_si512(b + 32), d = _mm512_loadu_si512(b + 48);
  // Rows 0 | 1 and 2 | 3 of blocks (x, y); y's pairs are indices 8..15.
  const __m512i rows01 = _mm512_setr_epi64(0, 2, 8, 10, 1, 3, 9, 11);
  const __m512i rows23 = _mm512_setr_epi64(4, 6, 12, 14, 5, 7, 13, 15);
  const __m512i ab01 = _mm512_permutex2var_epi64(a, rows01, bb), ab23 = _mm512_permutex2var_epi64(a, rows23, bb);
  const __m512i cd01 = _mm512_permutex2var_epi64(c, rows01, d), cd23 = _mm512_permutex2var_epi64(c, rows23, d);
  __m512i out[4] = {_mm512_shuffle_i64x2(ab01, cd01, 0x44), _mm512_shuffle_i64x2(ab01, cd01, 0xEE),
                    _mm512_shuffle_i64x2(ab23, cd23, 0x44), _mm512_shuffle_i64x2(ab23, cd23, 0xEE)};
  for (int r = 0; r < 4; ++r) {
    __m512i v = out[r];
    if (swap_rb) {  // (v & 0xFF00FF00) | (v >> 16 & 0xFF) | (v & 0xFF) << 16
      const __m512i keep = _mm512_and_si512(v, _mm512_set1_epi32(int32_t(0xFF00FF00u)));
      const __m512i byte0 = _mm512_and_si512(v, _mm512_set1_epi32(0xFF));
      const __m512i byte2 = _mm512_and_si512(_mm512_srli_epi32(v, 16), _mm512_set1_epi32(0xFF));
      v = _mm512_or_si512(keep, _mm512_or_si512(byte2, _mm512_slli_epi32(byte0, 16)));
    }
    uint32_t* dst = row0 + size_t(r) * pitch;
    if (stream) {
      _mm512_stream_si512(reinterpret_cast<__m512i*>(dst), v);
    } else {
      _mm512_storeu_si512(dst, v);
    }
  }
}
#endif

TESSERA_KERNEL_ALIGN void StoreBlocks32(const uint32_t* tile, uint32_t blocks_x, uint32_t blocks_w, uint32_t blocks_h, uint32_t* rows,
                   size_t pitch, bool swap_rb, bool stream) {
#if HWY_TARGET <= HWY_AVX3
  // Whole groups of four blocks a vector per row; streamed only where
  // every row of the group starts on 64 bytes.
  const uint32_t groups = blocks_w / 4;
  if (groups > 0) {
    const bool aligned = (reinterpret_cast<uintptr_t>(rows) & 63) == 0 && (pitch * 4) % 64 == 0;
    const bool wide_stream = stream && aligned;
    for (uint32_t by = 0; by < blocks_h; ++by) {
      const uint32_t* block_row = tile + size_t(by) * blocks_x * 16;
      uint32_t* row0 = rows + size_t(by) * 4 * pitch;
      for (uint32_t g = 0; g < groups; ++g)
        store_four_blocks(block_row + size_t(g) * 64, row0 + size_t(g) * 16, pitch, swap_rb, wide_stream);
    }
    if (wide_stream) hwy::FlushStream();
    if (groups * 4 == blocks_w) return;
    // The rest of each block row below.
    const uint32_t done = groups * 4;
    tile += size_t(done) * 16;
    rows += size_t(done) * 4;
    blocks_w -= done;
  }
#endif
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

TESSERA_KERNEL_ALIGN void Fill32(uint32_t* dst, uint32_t value, size_t count) {
  const hn::ScalableTag<uint32_t> d;
  const size_t n = hn::Lanes(d);
  const auto v = hn::Set(d, value);
  size_t i = 0;
  for (; i + 4 * n <= count; i += 4 * n) {
    hn::StoreU(v, d, dst + i);
    hn::StoreU(v, d, dst + i + n);
    hn::StoreU(v, d, dst + i + 2 * n);
    hn::StoreU(v, d, dst + i + 3 * n);
  }
  for (; i + n <= count; i += n) hn::StoreU(v, d, dst + i);
  for (; i < count; ++i) dst[i] = value;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

TileSimd tile_simd_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return {&N_AVX3::StoreBlocks32, &N_AVX3::Fill32};
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return {&N_AVX2::StoreBlocks32, &N_AVX2::Fill32};
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return {&N_SSE4::StoreBlocks32, &N_SSE4::Fill32};
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return {&N_SSSE3::StoreBlocks32, &N_SSSE3::Fill32};
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return {&N_NEON::StoreBlocks32, &N_NEON::Fill32};
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return {&N_EMU128::StoreBlocks32, &N_EMU128::Fill32};
#endif
    default: return {};
  }
}

}  // namespace tessera::detail
#endif
