// The MSAA resolve's kernels (resolve_simd.hpp), compiled for every target
// through foreach_target. Halves are widened and rounded with
// texel_ops.hpp's operations (those of the texel reads and the RGBA16F
// colour write), which give exactly tessera::half_to_float and
// float_to_half (math.cpp), specials and subnormals included. A run's last partial vector
// goes through the same vector code on a padded copy, so every element
// takes the same arithmetic whatever the run's length or the target's width.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "blit/resolve_simd.cpp"
#include <hwy/foreach_target.h>

#include <cstring>

#include <hwy/highway.h>

#include "blit/resolve_simd.hpp"
#include "tessera/detail/texel_ops.hpp"
#include "tessera/shader_features.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = texel::D;  // texel_ops.hpp's lanes, for its half conversions
using DI = texel::DI;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

constexpr uint32_t kMaxSamples = 8;

// Float to half bits, as float_to_half: texel_ops.hpp's round_to_half
// (nearest even; 65520 and up to infinity), then the exact half's bits.
// NaN keeps the top of its payload and gets the quiet bit.
HWY_INLINE VI narrow_half(VF x) {
  const DF d;
  const DI di;
  const auto r = hn::BitCast(di, texel::round_to_half(x));
  const auto sign = hn::And(hn::ShiftRight<16>(r), hn::Set(di, 0x8000));
  const auto a = hn::And(r, hn::Set(di, 0x7FFFFFFF));  // below 2^31: signed compares order it
  const auto payload = hn::And(hn::ShiftRight<13>(a), hn::Set(di, 0x3FF));
  const auto quiet = hn::IfThenElseZero(hn::Gt(a, hn::Set(di, 0x7F800000)), hn::Set(di, 0x200));
  const auto inf_nan = hn::Or(hn::Set(di, 0x7C00), hn::Or(payload, quiet));
  const auto normal = hn::ShiftRight<13>(hn::Sub(a, hn::Set(di, 0x38000000)));
  // Below 2^-14 the rounded value is a whole number of 2^-24 steps.
  const auto sub = hn::ConvertTo(di, hn::Mul(hn::BitCast(d, a), hn::Set(d, 16777216.0f)));
  const auto mag = hn::IfThenElse(hn::Gt(a, hn::Set(di, 0x7F7FFFFF)), inf_nan,
                                  hn::IfThenElse(hn::Lt(a, hn::Set(di, 0x38800000)), sub, normal));
  return hn::Or(mag, sign);
}

// One vector of elements: sample s of lane k at src[s * plane + i + k],
// the mean to dst[i + k]. Kind: the element type and its rule.
struct Halves {
  using T = uint16_t;
  static void mean(const T* src, T* dst, size_t i, size_t plane, uint32_t samples) {
    const DF d;
    const DI di;
    const hn::Rebind<uint16_t, DF> d16;
    auto sum = hn::Zero(d);  // in sample order, from +0 as the scalar sum
    for (uint32_t s = 0; s < samples; ++s)
      sum = hn::Add(sum, texel::half_to_float(hn::BitCast(di, hn::PromoteTo(DU(), hn::LoadU(d16, src + s * plane + i)))));
    const auto mean = hn::Mul(sum, hn::Set(d, 1.0f / float(samples)));
    hn::StoreU(hn::DemoteTo(d16, narrow_half(mean)), d16, dst + i);
  }
};
struct Floats {
  using T = float;
  static void mean(const T* src, T* dst, size_t i, size_t plane, uint32_t samples) {
    const DF d;
    auto sum = hn::Zero(d);
    for (uint32_t s = 0; s < samples; ++s) sum = hn::Add(sum, hn::LoadU(d, src + s * plane + i));
    hn::StoreU(hn::Mul(sum, hn::Set(d, 1.0f / float(samples))), d, dst + i);
  }
};
struct Bytes {
  using T = uint8_t;
  // The mean rounded half up: (sum + n / 2) / n, n a power of two.
  static void mean(const T* src, T* dst, size_t i, size_t plane, uint32_t samples) {
    const DI di;
    const hn::Rebind<uint8_t, DI> d8;
    auto sum = hn::Set(di, int32_t(samples / 2));
    for (uint32_t s = 0; s < samples; ++s) sum = hn::Add(sum, hn::PromoteTo(di, hn::LoadU(d8, src + s * plane + i)));
    const int bits = samples >= 8 ? 3 : samples >= 4 ? 2 : samples >= 2 ? 1 : 0;
    hn::StoreU(hn::DemoteTo(d8, hn::ShiftRightSame(sum, bits)), d8, dst + i);
  }
};

template <class Kind>
void resolve_run(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane, uint32_t samples) {
  using T = typename Kind::T;
  const DF d;
  const size_t n = hn::Lanes(d);
  const T* src = reinterpret_cast<const T*>(in);
  T* dst = reinterpret_cast<T*>(out);
  const size_t end = first + count;
  size_t i = first;
  for (; i + n <= end; i += n) Kind::mean(src, dst, i, plane, samples);
  if (i == end) return;
  // The rest, padded to a whole vector in planes of n elements.
  const size_t rest = end - i;
  HWY_ALIGN T tmp[kMaxSamples * hn::MaxLanes(d)] = {};
  HWY_ALIGN T res[hn::MaxLanes(d)] = {};
  for (uint32_t s = 0; s < samples; ++s) std::memcpy(tmp + s * n, src + s * plane + i, rest * sizeof(T));
  Kind::mean(tmp, res, 0, n, samples);
  std::memcpy(dst + i, res, rest * sizeof(T));
}

TESSERA_KERNEL_ALIGN void ResolveHalves(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane,
                                        uint32_t samples) {
  resolve_run<Halves>(in, out, first, count, plane, samples);
}
TESSERA_KERNEL_ALIGN void ResolveFloats(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane,
                                        uint32_t samples) {
  resolve_run<Floats>(in, out, first, count, plane, samples);
}
TESSERA_KERNEL_ALIGN void ResolveBytes(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane,
                                       uint32_t samples) {
  resolve_run<Bytes>(in, out, first, count, plane, samples);
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

ResolveSimd resolve_simd_for(int64_t target) {
  switch (target) {
#define TESSERA_RESOLVE_CASE(T, NS) \
  case T: return {&NS::ResolveHalves, &NS::ResolveFloats, &NS::ResolveBytes};
#if HWY_TARGETS & HWY_AVX3
    TESSERA_RESOLVE_CASE(HWY_AVX3, N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
    TESSERA_RESOLVE_CASE(HWY_AVX2, N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
    TESSERA_RESOLVE_CASE(HWY_SSE4, N_SSE4)
#endif
#if HWY_TARGETS & HWY_SSSE3
    TESSERA_RESOLVE_CASE(HWY_SSSE3, N_SSSE3)
#endif
#if HWY_TARGETS & HWY_NEON
    TESSERA_RESOLVE_CASE(HWY_NEON, N_NEON)
#endif
#if HWY_TARGETS & HWY_EMU128
    TESSERA_RESOLVE_CASE(HWY_EMU128, N_EMU128)
#endif
#undef TESSERA_RESOLVE_CASE
    default: return {};
  }
}

}  // namespace tessera::detail
#endif
