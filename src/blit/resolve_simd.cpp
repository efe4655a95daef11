// The MSAA resolve's kernels (resolve_simd.hpp), compiled for every target
// through foreach_target. Halves are widened (texel_ops.hpp, as the texel
// reads widen them) and narrowed with integer operations that give exactly
// tessera::half_to_float and float_to_half (math.cpp), specials and
// subnormals included. A run's last partial vector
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

using DF = texel::D;  // texel_ops.hpp's lanes, for its half_to_float
using DI = texel::DI;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

constexpr uint32_t kMaxSamples = 8;

// Float to half bits, rounded to nearest even, as float_to_half: NaN keeps
// the top of its payload and the quiet bit, 65520 and up become infinity.
HWY_INLINE VI narrow_half(VF x) {
  const DI di;
  const DU du;
  const auto bits = hn::BitCast(di, x);
  const auto sign = hn::And(hn::ShiftRight<16>(bits), hn::Set(di, 0x8000));
  // |x|'s bits: below 2^31, so signed compares order them (a >= k as a > k - 1).
  const auto a = hn::And(bits, hn::Set(di, 0x7FFFFFFF));
  const auto payload = hn::And(hn::ShiftRight<13>(a), hn::Set(di, 0x3FF));
  const auto inf_nan =
      hn::IfThenElse(hn::Gt(a, hn::Set(di, 0x7F800000)), hn::Or(hn::Set(di, 0x7E00), payload), hn::Set(di, 0x7C00));
  // Normal: round the mantissa to 10 bits (a carry moves into the
  // exponent), rebias 127 -> 15.
  const auto r = hn::Add(hn::Add(a, hn::Set(di, 0xFFF)), hn::And(hn::ShiftRight<13>(a), hn::Set(di, 1)));
  const auto normal = hn::ShiftRight<13>(hn::Sub(r, hn::Set(di, 0x38000000)));
  // Subnormal: mant >> (126 - e), rounded to nearest even; zero where the
  // exponent is 0 or the shift passes 24.
  const auto e = hn::ShiftRight<23>(a);
  const auto shift = hn::Sub(hn::Set(di, 126), e);
  const auto sh = hn::BitCast(du, hn::Min(hn::Max(shift, hn::Set(di, 1)), hn::Set(di, 31)));
  const auto mant = hn::BitCast(du, hn::Or(hn::And(a, hn::Set(di, 0x7FFFFF)), hn::Set(di, 0x800000)));
  const auto q = hn::BitCast(di, mant >> sh);
  const auto one = hn::Set(du, 1);
  const auto rem = hn::BitCast(di, hn::And(mant, hn::Sub(one << sh, one)));
  const auto half = hn::BitCast(di, one << hn::Sub(sh, one));
  const auto up = hn::Or(hn::Gt(rem, half),
                         hn::And(hn::Eq(rem, half), hn::Eq(hn::And(q, hn::Set(di, 1)), hn::Set(di, 1))));
  const auto rounded = hn::IfThenElse(up, hn::Add(q, hn::Set(di, 1)), q);
  const auto flushed = hn::Or(hn::Eq(e, hn::Zero(di)), hn::Gt(shift, hn::Set(di, 24)));
  const auto sub = hn::IfThenZeroElse(flushed, rounded);
  const auto mag = hn::IfThenElse(
      hn::Gt(a, hn::Set(di, 0x7F7FFFFF)), inf_nan,
      hn::IfThenElse(hn::Gt(a, hn::Set(di, 0x477FEFFF)), hn::Set(di, 0x7C00),
                     hn::IfThenElse(hn::Gt(a, hn::Set(di, 0x387FFFFF)), normal, sub)));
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
