// A colour attachment's output on SIMD lanes (tile_output_simd.hpp),
// compiled for every target through foreach_target. The averages are
// resolve_simd.cpp's (a sum from +0 in sample order, times 1 / samples,
// halves rounded to nearest even), the curve is the tone-map shader's
// (tone_curve-inl.hpp) and the bytes are those the colour write stores on
// an RGBA8_SRGB target (output_merge-inl.hpp): so the output equals the
// path through memory.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "output/tile_output_simd.cpp"
#include <hwy/foreach_target.h>

#include <cstring>

#include <hwy/highway.h>

#include "output/tile_output_simd.hpp"
#include "output/tone_curve-inl.hpp"
#include "tessera/detail/output_merge-inl.hpp"
#include "tessera/detail/texel_ops.hpp"
#include "tessera/shader_features.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Every sample of block b holds the bits of clear[0..3].
HWY_INLINE bool block_is(const float* block, size_t sample_floats, uint32_t samples, const float* clear) {
  const hn::ScalableTag<uint32_t> du;
  const size_t n = hn::Lanes(du);
  auto same = hn::Set(du, 0u);  // lanes where some bit differs
  for (uint32_t s = 0; s < samples; ++s)
    for (int c = 0; c < 4; ++c) {
      uint32_t bits;
      std::memcpy(&bits, clear + c, 4);
      const auto v = hn::Set(du, bits);
      const uint32_t* p = reinterpret_cast<const uint32_t*>(block + s * sample_floats + c * 16);
      for (size_t k = 0; k < size_t(kBlockPixels); k += n) same = hn::Or(same, hn::Xor(hn::LoadU(du, p + k), v));
    }
  return hn::AllTrue(du, hn::Eq(same, hn::Zero(du)));
}

TESSERA_KERNEL_ALIGN void ToneMapTile(const float* tile, size_t sample_floats, uint32_t samples, size_t blocks,
                                      bool half, const ToneMapUniforms& u, const float* clear, uint32_t clear_out,
                                      uint32_t* out) {
  using tessera::HWY_NAMESPACE::Float;
  using tessera::HWY_NAMESPACE::Lanes;
  using tessera::HWY_NAMESPACE::Vec4;
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  const size_t n = hn::Lanes(d);
  const auto inv = hn::Set(d, 1.0f / float(samples));
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  // As the colour write: NaN to 0, then [0, 1].
  auto clamp01 = [&](hn::Vec<Lanes> x) { return hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(x), x), zero), one); };
  for (size_t b = 0; b < blocks; ++b) {
    if (clear != nullptr && block_is(tile + b * 64, sample_floats, samples, clear)) {
      for (size_t k = 0; k < size_t(kBlockPixels); k += n)
        hn::StoreU(hn::Set(di, int32_t(clear_out)), di, reinterpret_cast<int32_t*>(out + b * kBlockPixels + k));
      continue;
    }
    for (size_t k = 0; k < size_t(kBlockPixels); k += n) {
      const float* p = tile + b * 64 + k;
      Vec4<Lanes> hdr;
      for (int c = 0; c < 4; ++c) {
        auto v = hn::LoadU(d, p + c * 16);
        if (samples > 1) {
          auto sum = zero;
          for (uint32_t s = 0; s < samples; ++s) sum = hn::Add(sum, hn::LoadU(d, p + s * sample_floats + c * 16));
          v = hn::Mul(sum, inv);
          if (half) v = texel::round_to_half(v);
        }
        hdr[c] = Float<Lanes>(v);
      }
      const Vec4<Lanes> r = tone_map_pixel(hdr, u);
      const auto q0 = linear_to_srgb8(clamp01(r.x.v));
      const auto q1 = linear_to_srgb8(clamp01(r.y.v));
      const auto q2 = linear_to_srgb8(clamp01(r.z.v));
      const auto q3 = texel::to_int_in_range(di, hn::Add(hn::Mul(clamp01(r.w.v), hn::Set(d, 255.0f)), hn::Set(d, 0.5f)));
      const auto packed = hn::Or(hn::Or(q0, hn::ShiftLeft<8>(q1)), hn::Or(hn::ShiftLeft<16>(q2), hn::ShiftLeft<24>(q3)));
      hn::StoreU(packed, di, reinterpret_cast<int32_t*>(out + b * kBlockPixels + k));
    }
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

ToneMapTileFn tone_map_tile_for(int64_t target) {
  switch (target) {
#define TESSERA_TONE_MAP_TILE_CASE(T, NS) \
  case T: return &NS::ToneMapTile;
#if HWY_TARGETS & HWY_AVX3
    TESSERA_TONE_MAP_TILE_CASE(HWY_AVX3, N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
    TESSERA_TONE_MAP_TILE_CASE(HWY_AVX2, N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
    TESSERA_TONE_MAP_TILE_CASE(HWY_SSE4, N_SSE4)
#endif
#if HWY_TARGETS & HWY_SSSE3
    TESSERA_TONE_MAP_TILE_CASE(HWY_SSSE3, N_SSSE3)
#endif
#if HWY_TARGETS & HWY_NEON
    TESSERA_TONE_MAP_TILE_CASE(HWY_NEON, N_NEON)
#endif
#if HWY_TARGETS & HWY_EMU128
    TESSERA_TONE_MAP_TILE_CASE(HWY_EMU128, N_EMU128)
#endif
#undef TESSERA_TONE_MAP_TILE_CASE
    default: return nullptr;
  }
}

}  // namespace tessera::detail
#endif
