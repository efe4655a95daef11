// The texel addressing and 8-bit filtering that both sampling paths share:
// the kernels of src/texture/sampler.cpp, and the direct path that
// shader_textures.hpp's sample() takes inline for the commonest case (8-bit RGBA
// read at level 0 with one filter, TextureBinding::direct and
// SamplerBinding::direct). One set of operations, so the two paths give
// the same bits. Included once per SIMD target, by shader_textures.hpp.

#if defined(TESSERA_TEXEL_OPS_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_TEXEL_OPS_HPP_TARGET_
#undef TESSERA_TEXEL_OPS_HPP_TARGET_
#else
#define TESSERA_TEXEL_OPS_HPP_TARGET_
#endif

#include <hwy/highway.h>

#include <cstdint>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/srgb_tables.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE::texel {
namespace hn = hwy::HWY_NAMESPACE;

// The shader's lane type (shader_lanes.hpp's Lanes), and its integer twin.
using D = hn::CappedTag<float, 16>;
using DI = hn::RebindToSigned<D>;
using VF = hn::Vec<D>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<D>;
using MI = hn::Mask<DI>;

struct Rgba {
  VF c[4];
};

// Truncation to int32 of floats known to lie within its range (no NaN):
// the bare hardware conversion on x86, without the fix-up ConvertTo adds
// for out-of-range lanes. The same result as ConvertTo on such input.
template <class DIn, class V>
HWY_INLINE hn::Vec<DIn> to_int_in_range(DIn di, V v) {
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128 && HWY_TARGET != HWY_SCALAR
#if HWY_TARGET <= HWY_AVX3
  if constexpr (hn::MaxLanes(di) == 16) return hn::Vec<DIn>{_mm512_cvttps_epi32(v.raw)};
#endif
#if HWY_TARGET <= HWY_AVX2
  if constexpr (hn::MaxLanes(di) == 8) return hn::Vec<DIn>{_mm256_cvttps_epi32(v.raw)};
#endif
  if constexpr (hn::MaxLanes(di) <= 4) return hn::Vec<DIn>{_mm_cvttps_epi32(v.raw)};
#endif
  return hn::ConvertTo(di, v);
}

// A half (the low 16 bits of each lane) widened to float, exactly, with
// integer operations: every target gives the same bits, those of
// tessera::half_to_float. Used by the RGBA16F texel reads and the resolve.
HWY_INLINE VF half_to_float_bits(VI h) {
  const D d;
  const DI di;
  const VI sign = hn::ShiftLeft<16>(hn::And(h, hn::Set(di, 0x8000)));
  const VI e = hn::And(hn::ShiftRight<10>(h), hn::Set(di, 31));
  const VI m = hn::And(h, hn::Set(di, 0x3FF));
  const VI normal = hn::Or(hn::ShiftLeft<23>(hn::Add(e, hn::Set(di, 112))), hn::ShiftLeft<13>(m));
  const VI special = hn::Or(hn::Set(di, 0x7F800000), hn::ShiftLeft<13>(m));
  const VI bits = hn::IfThenElse(hn::Eq(e, hn::Set(di, 31)), special, normal);
  const VF sub = hn::Mul(hn::ConvertTo(d, m), hn::Set(d, 5.9604644775390625e-8f));  // m * 2^-24
  const VF mag = hn::IfThenElse(hn::RebindMask(d, hn::Eq(e, hn::Zero(di))), sub, hn::BitCast(d, bits));
  return hn::Or(mag, hn::BitCast(d, sign));
}

// The same, by the x86 conversion instruction where the target has it
// (F16C with AVX2 and AVX-512): it gives those bits for every half but a
// signalling NaN, which it makes quiet, so a vector holding any NaN takes
// the integer path instead.
HWY_INLINE VF half_to_float(VI h) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2 && HWY_TARGET != HWY_EMU128
  const D d;
#if HWY_TARGET <= HWY_AVX3
  static_assert(hn::MaxLanes(D()) == 16);
  const VF f{_mm512_cvtph_ps(_mm512_cvtepi32_epi16(h.raw))};
#else
  static_assert(hn::MaxLanes(D()) == 8);
  // The low halves of the eight 32-bit lanes, packed into 8 x 16 bits.
  const __m256i low = _mm256_and_si256(h.raw, _mm256_set1_epi32(0xFFFF));
  const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi32(low, low), 0x08);
  const VF f{_mm256_cvtph_ps(_mm256_castsi256_si128(packed))};
#endif
  if (HWY_UNLIKELY(!hn::AllFalse(d, hn::IsNaN(f)))) return half_to_float_bits(h);
  return f;
#else
  return half_to_float_bits(h);
#endif
}

// A channel rounded to the nearest half float and widened back (types.hpp's
// RGBA16_FLOAT), with integer operations, so every target gives the same
// bits as float_to_half (math.hpp): normal halves round the mantissa to 10
// bits, ties to even (a carry moves into the exponent); magnitudes from
// 65520 up become infinity; below 2^-14 the step is 2^-24, and adding 0.5
// (whose float step is 2^-24) rounds to it in IEEE arithmetic; infinities
// and NaN pass; the sign is kept, so tiny negatives give -0. Used by the
// RGBA16F colour write (output_merge-inl.hpp) and the resolve.
HWY_INLINE VF round_to_half(VF x) {
  const D d;
  const DI di;
  const auto bits = hn::BitCast(di, x);
  const auto sign = hn::And(bits, hn::Set(di, int32_t(0x80000000u)));
  const auto a = hn::And(bits, hn::Set(di, 0x7FFFFFFF));
  auto normal = hn::Add(a, hn::Add(hn::Set(di, 0xFFF), hn::And(hn::ShiftRight<13>(a), hn::Set(di, 1))));
  normal = hn::And(normal, hn::Set(di, ~0x1FFF));
  normal = hn::IfThenElse(hn::Gt(normal, hn::Set(di, 0x477FE000)), hn::Set(di, 0x7F800000), normal);
  const auto tiny = hn::BitCast(
      di, hn::Sub(hn::Add(hn::BitCast(d, a), hn::Set(d, 0.5f)), hn::Set(d, 0.5f)));
  auto r = hn::IfThenElse(hn::Lt(a, hn::Set(di, 0x38800000)), tiny, normal);
  r = hn::IfThenElse(hn::Gt(a, hn::Set(di, 0x7F7FFFFF)), a, r);
  return hn::BitCast(d, hn::Or(r, sign));
}

HWY_INLINE VF unorm_bits(VI w, int32_t mask, float scale) {
  const D d;
  const DI di;
  return hn::Mul(hn::ConvertTo(d, hn::And(w, hn::Set(di, mask))), hn::Set(d, scale));
}

// Colour-keyed words (their low 24 bits equal to key) become 0: transparent
// black in every 8-bit format.
HWY_INLINE VI apply_key(VI w, int32_t key) {
  const DI di;
  return hn::IfThenZeroElse(hn::Eq(hn::And(w, hn::Set(di, 0xFFFFFF)), hn::Set(di, key)), w);
}

// RGBA8 (bytes R G B A) or BGRA8 words as RGBA floats, b * kInv255.
template <bool kBgra>
HWY_INLINE Rgba decode_rgba8(VI w) {
  Rgba r;
  const VF c0 = unorm_bits(w, 255, kInv255);
  const VF c2 = unorm_bits(hn::ShiftRight<16>(w), 255, kInv255);
  r.c[0] = kBgra ? c2 : c0;
  r.c[1] = unorm_bits(hn::ShiftRight<8>(w), 255, kInv255);
  r.c[2] = kBgra ? c0 : c2;
  r.c[3] = unorm_bits(hn::ShiftRight<24>(w), 255, kInv255);
  return r;
}

// An RGBA8_SRGB word: R, G, B through the decode table, alpha linear.
HWY_INLINE Rgba decode_srgb8(VI w) {
  const D d;
  const DI di;
  Rgba r;
  r.c[0] = hn::GatherIndex(d, kSrgbDecode, hn::And(w, hn::Set(di, 255)));
  r.c[1] = hn::GatherIndex(d, kSrgbDecode, hn::And(hn::ShiftRight<8>(w), hn::Set(di, 255)));
  r.c[2] = hn::GatherIndex(d, kSrgbDecode, hn::And(hn::ShiftRight<16>(w), hn::Set(di, 255)));
  r.c[3] = unorm_bits(hn::ShiftRight<24>(w), 255, kInv255);
  return r;
}

// NaN to 0, then within +-2^24 (every float there converts to an int32
// exactly, and every index stays far from overflow).
HWY_INLINE VF sanitize(VF x) {
  const D d;
  x = hn::IfThenZeroElse(hn::IsNaN(x), x);
  return hn::Min(hn::Max(x, hn::Set(d, -16777216.0f)), hn::Set(d, 16777216.0f));
}

// Repeat and mirrored repeat: the coordinate within one period (exact).
HWY_INLINE VF reduce(AddressMode m, VF u) {
  const D d;
  u = hn::IfThenZeroElse(hn::IsNaN(u), u);
  if (m == AddressMode::kRepeat) return hn::Sub(u, hn::Floor(u));
  if (m == AddressMode::kMirroredRepeat) {
    return hn::Sub(u, hn::Mul(hn::Set(d, 2.0f), hn::Floor(hn::Mul(u, hn::Set(d, 0.5f)))));
  }
  return u;
}

// A texel index wrapped into [0, n) (types.hpp's AddressMode); *border
// gets the lanes that read the border colour instead.
HWY_INLINE VI wrap(AddressMode m, VI i, VI n, MI* border) {
  const DI di;
  const VI zero = hn::Zero(di), one = hn::Set(di, 1);
  const VI last = hn::Sub(n, one);
  switch (m) {
    case AddressMode::kRepeat: {  // i in [-1, n] after reduce()
      i = hn::IfThenElse(hn::Lt(i, zero), hn::Add(i, n), i);
      i = hn::IfThenElse(hn::Lt(i, n), i, hn::Sub(i, n));
      return hn::Min(hn::Max(i, zero), last);  // never needed for reduced input; keeps any lane inside
    }
    case AddressMode::kMirroredRepeat: {  // i in [-1, 2n]
      const VI n2 = hn::Add(n, n);
      i = hn::IfThenElse(hn::Lt(i, zero), hn::Add(i, n2), i);
      i = hn::IfThenElse(hn::Lt(i, n2), i, hn::Sub(i, n2));
      i = hn::IfThenElse(hn::Lt(i, n), i, hn::Sub(hn::Sub(n2, one), i));
      return hn::Min(hn::Max(i, zero), last);
    }
    case AddressMode::kClampToBorder:
      *border = hn::Or(*border, hn::Or(hn::Lt(i, zero), hn::Gt(i, last)));
      return hn::Min(hn::Max(i, zero), last);
    case AddressMode::kMirrorClampToEdge:
      i = hn::IfThenElse(hn::Lt(i, zero), hn::Sub(hn::Set(di, -1), i), i);
      return hn::Min(i, last);
    case AddressMode::kClampToEdge:
    default: return hn::Min(hn::Max(i, zero), last);
  }
}

// One axis of a lookup on a level of n texels (nf = n as float): the
// texel i0 of each lane and, with kPair, the next one i1 (for bilinear)
// and frac, the weight of i1 before the caller masks it. half: 0.5 on the
// lanes that filter linearly, 0 on the others. *border0 and *border1 as
// wrap() gives them for i0 and i1.
//
// The general form reduces u to one period, scales, clamps, converts and
// wraps. On a power-of-two n with repeat, lanes with |u * n| < 2^22 take
// a shorter form: u * n is exact there, so floor(u * n - half) mod n is
// the index, read from the float's low bits through the 1.5 * 2^23 bias,
// and the fraction needs no reduction (whose u - floor(u) rounds for
// small negative u). Which form a lane takes depends on that lane alone,
// so results do not depend on the vector width.
template <bool kPair>
HWY_INLINE void axis(AddressMode m, bool pow2, VF u, VI n, VF nf, VF half, VI* i0, VI* i1, VF* frac, MI* border0,
                     MI* border1) {
  const D d;
  const DI di;
  const VI one = hn::Set(di, 1);
  VI f0, f1;
  VF ffrac;
  MF fast = hn::FirstN(d, 0);
  if (m == AddressMode::kRepeat && pow2) {
    const VF x = hn::Mul(u, nf);
    fast = hn::Lt(hn::Abs(x), hn::Set(d, 4194304.0f));  // false on NaN
    const VF xs = hn::Sub(x, half);
    const VF fx = hn::Floor(xs);
    const VI bits = hn::BitCast(di, hn::Add(fx, hn::Set(d, 12582912.0f)));
    const VI mask = hn::Sub(n, one);
    f0 = hn::And(bits, mask);
    if constexpr (kPair) {
      f1 = hn::And(hn::Add(bits, one), mask);
      ffrac = hn::Sub(xs, fx);
    }
    if (hn::AllTrue(d, fast)) {
      *i0 = f0;
      if constexpr (kPair) *i1 = f1, *frac = ffrac;
      return;
    }
  }
  const VF xs = hn::Sub(sanitize(hn::Mul(reduce(m, u), nf)), half);
  const VF fx = hn::Floor(xs);
  const VI i = to_int_in_range(di, fx);  // within +-(2^24 + 1)
  *i0 = wrap(m, i, n, border0);
  if constexpr (kPair) {
    *i1 = wrap(m, hn::Add(i, one), n, border1);
    *frac = hn::Sub(xs, fx);
  }
  if (!hn::AllFalse(d, fast)) {
    const MI fi = hn::RebindMask(di, fast);
    *i0 = hn::IfThenElse(fi, f0, *i0);
    if constexpr (kPair) {
      *i1 = hn::IfThenElse(fi, f1, *i1);
      *frac = hn::IfThenElse(fast, ffrac, *frac);
    }
  }
}

// Lane l of a call is pixel (kLaneX[l], kLaneY[l]) of its vector's
// rectangle of whole quads (contract.hpp's block layout), the same for
// every width: one quad (SSE4), 4 x 2 (AVX2), 4 x 4 (AVX-512).
HWY_ALIGN constexpr int32_t kLaneX[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
HWY_ALIGN constexpr int32_t kLaneY[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};

// Where the lanes' texels are the pixels' own pattern (one texel a pixel,
// unrotated, on one level and layer: blits, full-screen passes, text and
// sprites drawn 1:1), their 4-byte words are read as rows with plain loads
// rather than a gather. False, reading nothing, otherwise. row: each
// lane's row pitch in bytes.
HWY_INLINE bool coherent_words(const uint8_t* base, VI level_off, VI row, VI i, VI j, VI* out) {
  const DI di;
  const int32_t i0 = hn::GetLane(i), j0 = hn::GetLane(j), o0 = hn::GetLane(level_off);
  const VI lane_y = hn::Load(di, kLaneY);
  // Columns first: where they do not match (most draws), one test decides.
  if (!hn::AllTrue(di, hn::And(hn::Eq(i, hn::Add(hn::Set(di, i0), hn::Load(di, kLaneX))),
                               hn::Eq(level_off, hn::Set(di, o0)))))
    return false;
  // Rows run down the texture, or up it (v growing upwards, as OpenGL's
  // texture coordinates usually do on screen).
  int32_t dir = 1;
  if (!hn::AllTrue(di, hn::Eq(j, hn::Add(hn::Set(di, j0), lane_y)))) {
    if (!hn::AllTrue(di, hn::Eq(j, hn::Sub(hn::Set(di, j0), lane_y)))) return false;
    dir = -1;
  }
  const int32_t stride = hn::GetLane(row);
  const uint8_t* p = base + o0 + ptrdiff_t(j0) * stride + ptrdiff_t(i0) * 4;
  const hn::Full128<int32_t> d4;
  const hn::Full128<uint64_t> d64;
  // Four texels of row y (SSE4 uses two: the rest is the next texels of
  // the plane or its padding, read and dropped).
  auto row_at = [&](int y) {
    return hn::BitCast(d64, hn::LoadU(d4, reinterpret_cast<const int32_t*>(p + ptrdiff_t(dir * y) * stride)));
  };
  const auto r0 = row_at(0), r1 = row_at(1);
  const auto q0 = hn::BitCast(d4, hn::InterleaveLower(d64, r0, r1));  // texels 0 1 of rows 0 1
  // The lane count is the target's (Lanes is capped at 16 floats).
#if HWY_TARGET <= HWY_AVX3
  static_assert(hn::MaxLanes(DI()) == 16);
  const auto r2 = row_at(2), r3 = row_at(3);
  const hn::Half<DI> dh;
  const auto lo = hn::Combine(dh, hn::BitCast(d4, hn::InterleaveUpper(d64, r0, r1)), q0);
  const auto hi = hn::Combine(dh, hn::BitCast(d4, hn::InterleaveUpper(d64, r2, r3)),
                              hn::BitCast(d4, hn::InterleaveLower(d64, r2, r3)));
  *out = hn::Combine(di, hi, lo);
#elif HWY_TARGET == HWY_AVX2
  static_assert(hn::MaxLanes(DI()) == 8);
  *out = hn::Combine(di, hn::BitCast(d4, hn::InterleaveUpper(d64, r0, r1)), q0);
#else
  static_assert(hn::MaxLanes(DI()) == 4);
  *out = q0;
#endif
  return true;
}

// The two 4-byte words at each byte offset o from base (o and o + 4),
// as one 8-byte element each: a gather of half as many elements (vectors
// of 8 lanes or more).
HWY_INLINE void gather_pairs(const uint8_t* base, VI o, VI* first, VI* second) {
  const DI di;
  const hn::Half<DI> dh;
  const hn::Repartition<int64_t, DI> d64;
  const int64_t* qbase = reinterpret_cast<const int64_t*>(base);
  const VI lo = hn::BitCast(di, hn::GatherOffset(d64, qbase, hn::PromoteTo(d64, hn::LowerHalf(dh, o))));
  const VI hi = hn::BitCast(di, hn::GatherOffset(d64, qbase, hn::PromoteTo(d64, hn::UpperHalf(dh, o))));
  *first = hn::ConcatEven(di, hi, lo);
  *second = hn::ConcatOdd(di, hi, lo);
}

// The 4-byte words at byte offsets o0 and o1 from base. Where every o1 is
// o0 + 4 (the texel and its right neighbour, the common case of bilinear
// filtering), each pair is one 8-byte element of a half-width gather:
// half the loads. The plane's padding (kTexelPadding) covers the last
// texel's pair.
HWY_INLINE void gather_pair(const uint8_t* base, VI o0, VI o1, VI* w0, VI* w1) {
  const DI di;
  const int32_t* ibase = reinterpret_cast<const int32_t*>(base);
  if constexpr (hn::MaxLanes(di) >= 8) {
    if (hn::AllTrue(di, hn::Eq(o1, hn::Add(o0, hn::Set(di, 4))))) return gather_pairs(base, o0, w0, w1);
  }
  *w0 = hn::GatherOffset(di, ibase, o0);
  *w1 = hn::GatherOffset(di, ibase, o1);
}

// 8-bit RGBA texels (RGBA8, BGRA8) filtered in integers: 8-bit weights
// (a * 256 rounded), each channel's bilinear sum exact in 32 bits, one
// conversion to float at the end. Rounding the weights moves the result
// by at most 255 / 512 of a step per axis, so it stays within one 8-bit
// step of the exact filter. o00 ... o11: byte offsets from base.
template <bool kBgra>
HWY_INLINE Rgba bilinear_rgba8(const uint8_t* base, VI o00, VI o10, VI o01, VI o11, VF a, VF b, bool keyed,
                               int32_t key) {
  const D d;
  const DI di;
  VI w00, w10, w01, w11;
  gather_pair(base, o00, o10, &w00, &w10);
  gather_pair(base, o01, o11, &w01, &w11);
  if (keyed) {
    w00 = apply_key(w00, key), w10 = apply_key(w10, key);
    w01 = apply_key(w01, key), w11 = apply_key(w11, key);
  }
  const VI ia = to_int_in_range(di, hn::Round(hn::Mul(a, hn::Set(d, 256.0f))));  // a, b in [0, 1]
  const VI ib = to_int_in_range(di, hn::Round(hn::Mul(b, hn::Set(d, 256.0f))));
  const VI m = hn::Set(di, 255);
  const VF scale = hn::Set(d, 1.0f / (255.0f * 65536.0f));
  auto channel = [&](VI c00, VI c10, VI c01, VI c11) {
    const VI top = hn::Add(hn::ShiftLeft<8>(c00), hn::Mul(hn::Sub(c10, c00), ia));
    const VI bottom = hn::Add(hn::ShiftLeft<8>(c01), hn::Mul(hn::Sub(c11, c01), ia));
    const VI v = hn::Add(hn::ShiftLeft<8>(top), hn::Mul(hn::Sub(bottom, top), ib));
    return hn::Mul(hn::ConvertTo(d, v), scale);
  };
  Rgba r;
  const VF c0 = channel(hn::And(w00, m), hn::And(w10, m), hn::And(w01, m), hn::And(w11, m));
  r.c[1] = channel(hn::And(hn::ShiftRight<8>(w00), m), hn::And(hn::ShiftRight<8>(w10), m),
                   hn::And(hn::ShiftRight<8>(w01), m), hn::And(hn::ShiftRight<8>(w11), m));
  const VF c2 = channel(hn::And(hn::ShiftRight<16>(w00), m), hn::And(hn::ShiftRight<16>(w10), m),
                        hn::And(hn::ShiftRight<16>(w01), m), hn::And(hn::ShiftRight<16>(w11), m));
  r.c[3] = channel(hn::And(hn::ShiftRight<24>(w00), m), hn::And(hn::ShiftRight<24>(w10), m),
                   hn::And(hn::ShiftRight<24>(w01), m), hn::And(hn::ShiftRight<24>(w11), m));
  r.c[0] = kBgra ? c2 : c0;
  r.c[2] = kBgra ? c0 : c2;
  return r;
}

// The direct path: level 0 of a 2D texture of 8-bit RGBA words (RGBA8,
// BGRA8 with kBgra), nearest or (kLinear) bilinear, any address mode but
// the border. The operations and their order are sampler.cpp's
// filter_at for that case, so the result is the kernel's to the bit.
// texels: the count of texels read, as the kernels count them.
template <bool kBgra>
HWY_INLINE Rgba texel_words(const uint8_t* base, VI level_off, VI row, VI i, VI j) {
  const DI di;
  VI words;
  if (!coherent_words(base, level_off, row, i, j, &words)) {
    const VI off = hn::Add(hn::Add(level_off, hn::Mul(j, row)), hn::ShiftLeft<2>(i));
    words = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(base), off);
  }
  return decode_rgba8<kBgra>(words);
}

// Bilinear filtering of 8-bit RGBA words at (u, v) on levels of size (w, h)
// per lane at byte offsets level_off from base, any address mode but the
// border: sampler.cpp's filter_at for that case, operation for operation.
template <bool kBgra>
HWY_INLINE Rgba bilinear_level(const uint8_t* base, AddressMode au, AddressMode av, bool pow2, VF u, VF v, VI w, VI h,
                               VI level_off, uint64_t& texels) {
  const D d;
  const DI di;
  const VI row = hn::ShiftLeft<2>(w);
  const VF half = hn::Set(d, 0.5f);
  const VF wf = hn::ConvertTo(d, w), hf = hn::ConvertTo(d, h);
  MI unused = hn::FirstN(di, 0);
  VI ia, ib, ja, jb;
  VF a, b;
  axis<true>(au, pow2, u, w, wf, half, &ia, &ib, &a, &unused, &unused);
  axis<true>(av, pow2, v, h, hf, half, &ja, &jb, &b, &unused, &unused);
  if (hn::AllTrue(d, hn::And(hn::Eq(a, hn::Zero(d)), hn::Eq(b, hn::Zero(d))))) {
    texels += hn::Lanes(d);
    return texel_words<kBgra>(base, level_off, row, ia, ja);
  }
  texels += 4 * hn::Lanes(d);
  const VI ra = hn::Add(level_off, hn::Mul(ja, row)), rb = hn::Add(level_off, hn::Mul(jb, row));
  const VI xa = hn::ShiftLeft<2>(ia), xb = hn::ShiftLeft<2>(ib);
  return bilinear_rgba8<kBgra>(base, hn::Add(ra, xa), hn::Add(ra, xb), hn::Add(rb, xa), hn::Add(rb, xb), a, b, false,
                               0);
}

// The float bilinear filter of four texels with weights a (across) and b
// (down), rows first: ((t00 (1 - a) + t10 a) (1 - b) + (t01 (1 - a) + t11
// a) b); lanes outside `lin` take t00 itself. sampler.cpp's filter_at and
// the inline level filters share it.
HWY_INLINE Rgba mix_bilinear(const Rgba& t00, const Rgba& t10, const Rgba& t01, const Rgba& t11, VF a, VF b, MF lin) {
  const D d;
  const VF one = hn::Set(d, 1.0f);
  const VF na = hn::Sub(one, a), nb = hn::Sub(one, b);
  Rgba r;
  for (int k = 0; k < 4; ++k) {
    const VF top = hn::Add(hn::Mul(t00.c[k], na), hn::Mul(t10.c[k], a));
    const VF bottom = hn::Add(hn::Mul(t01.c[k], na), hn::Mul(t11.c[k], a));
    r.c[k] = hn::IfThenElse(lin, hn::Add(hn::Mul(top, nb), hn::Mul(bottom, b)), t00.c[k]);
  }
  return r;
}

// RGBA32F (kHalf: RGBA16F) texels at byte offsets `off` from base: two
// channels (or a whole RGBA16F texel) a gathered 8-byte element where
// vectors hold 8 lanes or more, else one gather per 4-byte word.
template <bool kHalf>
HWY_INLINE Rgba fetch_float_texels(const uint8_t* base, VI off) {
  const D d;
  const DI di;
  Rgba r;
  VI w0, w1;
  if constexpr (hn::MaxLanes(di) >= 8) {
    gather_pairs(base, off, &w0, &w1);
  } else {
    w0 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(base), off);
    w1 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(base), hn::Add(off, hn::Set(di, 4)));
  }
  if constexpr (kHalf) {
    r.c[0] = half_to_float(hn::And(w0, hn::Set(di, 0xFFFF)));
    r.c[1] = half_to_float(hn::And(hn::ShiftRight<16>(w0), hn::Set(di, 0xFFFF)));
    r.c[2] = half_to_float(hn::And(w1, hn::Set(di, 0xFFFF)));
    r.c[3] = half_to_float(hn::And(hn::ShiftRight<16>(w1), hn::Set(di, 0xFFFF)));
  } else {
    r.c[0] = hn::BitCast(d, w0), r.c[1] = hn::BitCast(d, w1);
    if constexpr (hn::MaxLanes(di) >= 8) {
      gather_pairs(base, hn::Add(off, hn::Set(di, 8)), &w0, &w1);
    } else {
      w0 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(base), hn::Add(off, hn::Set(di, 8)));
      w1 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(base), hn::Add(off, hn::Set(di, 12)));
    }
    r.c[2] = hn::BitCast(d, w0), r.c[3] = hn::BitCast(d, w1);
  }
  return r;
}

// One level of RGBA32F (kHalf: RGBA16F) texels with each lane's filter,
// any address mode but the border: sampler.cpp's filter_at for float
// formats, operation for operation (no texel-centre shortcut, so that a
// neighbour's infinity or NaN shows as it does there).
template <bool kHalf>
HWY_INLINE Rgba filter_floats(const uint8_t* base, AddressMode au, AddressMode av, bool pow2, VF u, VF v, VI w, VI h,
                              VI level_off, MF lin, uint64_t& texels) {
  const D d;
  const DI di;
  const VI bpp = hn::Set(di, kHalf ? 8 : 16);
  const VI row = hn::Mul(w, bpp);
  const VF half = hn::IfThenElseZero(lin, hn::Set(d, 0.5f));
  const VF wf = hn::ConvertTo(d, w), hf = hn::ConvertTo(d, h);
  MI unused = hn::FirstN(di, 0);
  auto at = [&](VI i, VI j) {
    return fetch_float_texels<kHalf>(base, hn::Add(hn::Add(level_off, hn::Mul(j, row)), hn::Mul(i, bpp)));
  };
  if (hn::AllFalse(d, lin)) {
    VI i, j;
    axis<false>(au, pow2, u, w, wf, half, &i, nullptr, nullptr, &unused, nullptr);
    axis<false>(av, pow2, v, h, hf, half, &j, nullptr, nullptr, &unused, nullptr);
    texels += hn::Lanes(d);
    return at(i, j);
  }
  VI ia, ib, ja, jb;
  VF a, b;
  axis<true>(au, pow2, u, w, wf, half, &ia, &ib, &a, &unused, &unused);
  axis<true>(av, pow2, v, h, hf, half, &ja, &jb, &b, &unused, &unused);
  a = hn::IfThenElseZero(lin, a);
  b = hn::IfThenElseZero(lin, b);
  texels += 4 * hn::Lanes(d);
  const Rgba t00 = at(ia, ja), t10 = at(ib, ja), t01 = at(ia, jb), t11 = at(ib, jb);
  return mix_bilinear(t00, t10, t01, t11, a, b, lin);
}

// One level of 8-bit RGBA words (kSrgb: RGBA8_SRGB) with each lane's own
// filter: bilinear where `lin` is set, nearest elsewhere (a sampler whose
// min and mag filters differ, lambda choosing per lane). sampler.cpp's
// filter_at for that case, operation for operation: the nearest-only
// path, the texel-centre shortcut, the integer filter for RGBA8 (whose
// nearest lanes come out as their texel) and the float one for sRGB
// (whose nearest lanes take their first texel).
template <bool kSrgb>
HWY_INLINE Rgba filter_words(const uint8_t* base, AddressMode au, AddressMode av, bool pow2, VF u, VF v, VI w, VI h,
                             VI level_off, MF lin, uint64_t& texels) {
  const D d;
  const DI di;
  const VI row = hn::ShiftLeft<2>(w);
  const VF half = hn::IfThenElseZero(lin, hn::Set(d, 0.5f));
  const VF wf = hn::ConvertTo(d, w), hf = hn::ConvertTo(d, h);
  MI unused = hn::FirstN(di, 0);
  auto decode = [](VI words) { return kSrgb ? decode_srgb8(words) : decode_rgba8<false>(words); };
  auto words_at = [&](VI i, VI j) {
    VI words;
    if (!coherent_words(base, level_off, row, i, j, &words)) {
      const VI off = hn::Add(hn::Add(level_off, hn::Mul(j, row)), hn::ShiftLeft<2>(i));
      words = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(base), off);
    }
    return words;
  };
  if (hn::AllFalse(d, lin)) {
    VI i, j;
    axis<false>(au, pow2, u, w, wf, half, &i, nullptr, nullptr, &unused, nullptr);
    axis<false>(av, pow2, v, h, hf, half, &j, nullptr, nullptr, &unused, nullptr);
    texels += hn::Lanes(d);
    return decode(words_at(i, j));
  }
  VI ia, ib, ja, jb;
  VF a, b;
  axis<true>(au, pow2, u, w, wf, half, &ia, &ib, &a, &unused, &unused);
  axis<true>(av, pow2, v, h, hf, half, &ja, &jb, &b, &unused, &unused);
  a = hn::IfThenElseZero(lin, a);
  b = hn::IfThenElseZero(lin, b);
  if (hn::AllTrue(d, hn::And(hn::Eq(a, hn::Zero(d)), hn::Eq(b, hn::Zero(d))))) {
    texels += hn::Lanes(d);
    return decode(words_at(ia, ja));
  }
  texels += 4 * hn::Lanes(d);
  const VI ra = hn::Add(level_off, hn::Mul(ja, row)), rb = hn::Add(level_off, hn::Mul(jb, row));
  const VI xa = hn::ShiftLeft<2>(ia), xb = hn::ShiftLeft<2>(ib);
  if constexpr (!kSrgb) {
    return bilinear_rgba8<false>(base, hn::Add(ra, xa), hn::Add(ra, xb), hn::Add(rb, xa), hn::Add(rb, xb), a, b,
                                 false, 0);
  } else {
    VI w00, w10, w01, w11;
    gather_pair(base, hn::Add(ra, xa), hn::Add(ra, xb), &w00, &w10);
    gather_pair(base, hn::Add(rb, xa), hn::Add(rb, xb), &w01, &w11);
    const Rgba t00 = decode_srgb8(w00), t10 = decode_srgb8(w10), t01 = decode_srgb8(w01), t11 = decode_srgb8(w11);
    return mix_bilinear(t00, t10, t01, t11, a, b, lin);
  }
}

// Each lane's level size and byte offset from the 16-entry tables
// (TextureBinding::level_width and its neighbours). Where a vector holds
// 16 lanes one in-register permute reads a table (a gather costs several
// times more); `uniform`: every lane's level is level0, no lookup at all.
HWY_INLINE void level_sizes(const int32_t* width, const int32_t* height, const int32_t* offset, VI level, bool uniform,
                            int32_t level0, VI* w, VI* h, VI* off) {
  const DI di;
  if (uniform) {
    *w = hn::Set(di, width[level0]);
    *h = hn::Set(di, height[level0]);
    *off = hn::Set(di, offset[level0]);
  } else if constexpr (hn::MaxLanes(di) == 16) {
    const auto idx = hn::IndicesFromVec(di, level);
    *w = hn::TableLookupLanes(hn::Load(di, width), idx);
    *h = hn::TableLookupLanes(hn::Load(di, height), idx);
    *off = hn::TableLookupLanes(hn::Load(di, offset), idx);
  } else {
    *w = hn::GatherIndex(di, width, level);
    *h = hn::GatherIndex(di, height, level);
    *off = hn::GatherIndex(di, offset, level);
  }
}

// The direct path: level 0 of a 2D texture of 8-bit RGBA words (RGBA8,
// BGRA8 with kBgra), nearest or (kLinear) bilinear, any address mode but
// the border. The operations and their order are sampler.cpp's
// filter_at for that case, so the result is the kernel's to the bit.
template <bool kBgra, bool kLinear>
HWY_INLINE Rgba sample_direct(const TextureBinding& t, AddressMode au, AddressMode av, VF u, VF v,
                              uint64_t& texels) {
  const D d;
  const DI di;
  const VI w = hn::Set(di, t.level_width[0]), h = hn::Set(di, t.level_height[0]);
  const VI level_off = hn::Set(di, t.level_offset[0]);
  const uint8_t* base = t.level[0].data;
  if constexpr (kLinear) {
    return bilinear_level<kBgra>(base, au, av, t.pow2, u, v, w, h, level_off, texels);
  } else {
    const VF wf = hn::ConvertTo(d, w), hf = hn::ConvertTo(d, h);
    const VF half = hn::Zero(d);
    MI unused = hn::FirstN(di, 0);
    VI i, j;
    axis<false>(au, t.pow2, u, w, wf, half, &i, nullptr, nullptr, &unused, nullptr);
    axis<false>(av, t.pow2, v, h, hf, half, &j, nullptr, nullptr, &unused, nullptr);
    texels += hn::Lanes(d);
    return texel_words<kBgra>(base, level_off, hn::ShiftLeft<2>(w), i, j);
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE::texel
HWY_AFTER_NAMESPACE();

#endif  // per-target guard
