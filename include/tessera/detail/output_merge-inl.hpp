// The output merger (stage 12) for N lanes of a tile: fog, then the
// colour write: store_color (the plain write), blend_color (blending,
// logic ops, write masks and the target encodings: sRGB, RGB565 and its
// dither, RG8, RGBA16F), blend_fast_rgba8 (the common blends as
// straight-line code), write_colors (every target of one step). Compiled
// with the shader, once per SIMD target; called by the fragment kernel
// (fragment_kernel-inl.hpp). src/output/blend.cpp is the scalar reference.

#if defined(TESSERA_DETAIL_OUTPUT_MERGE_INL_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_DETAIL_OUTPUT_MERGE_INL_HPP_TARGET_
#undef TESSERA_DETAIL_OUTPUT_MERGE_INL_HPP_TARGET_
#else
#define TESSERA_DETAIL_OUTPUT_MERGE_INL_HPP_TARGET_
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/texel_ops.hpp"
#include "tessera/shader_builtins.hpp"
#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using tessera::HWY_NAMESPACE::Float;
using tessera::HWY_NAMESPACE::Lanes;
using tessera::HWY_NAMESPACE::Mask;

// Linear [0, 1] (clamped, NaN as 0) to the sRGB byte round(255 *
// encode(v)): the count of kSrgbThreshold entries <= v (srgb_tables.hpp),
// which is v's bucket's count plus one if v reaches the next threshold (a
// bucket holds at most one): table reads only, the same bits on every
// target.
HWY_INLINE hn::Vec<hn::RebindToSigned<Lanes>> linear_to_srgb8(hn::Vec<Lanes> v) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  auto k = hn::Sub(hn::ShiftRight<15>(hn::BitCast(di, v)), hn::Set(di, kSrgbBucketBase));
  k = hn::Max(k, hn::Zero(di));  // below 2^-14: bucket 0, whose count is 0 and v below its threshold
  hn::Vec<decltype(di)> n;
  hn::Vec<Lanes> t;
  if constexpr (hn::MaxLanes(d) >= 8) {
    // The count and its threshold side by side (kSrgbBucketPairs): one
    // gather of 8-byte elements instead of two dependent ones.
    hn::Vec<decltype(di)> bits;
    texel::gather_pairs(reinterpret_cast<const uint8_t*>(kSrgbBucketPairs.data()), hn::ShiftLeft<3>(k), &n, &bits);
    t = hn::BitCast(d, bits);
  } else {
    n = hn::GatherIndex(di, kSrgbBucket.data(), k);
    t = hn::GatherIndex(d, kSrgbThreshold, n);  // n <= 255: the padding entry is above 1
  }
  return hn::Sub(n, hn::VecFromMask(di, hn::RebindMask(di, hn::Ge(v, t))));
}

// The plain write: what blend_color stores without blending, masks or
// logic ops, for the encodings the fast kernels take (kNone, and kRGBA16F
// on float tiles; an 8-bit tile's test of sRGB cost its fill scenes 5%).
template <ColorLayout CL>
inline void store_color(void* plane, size_t index, const tessera::HWY_NAMESPACE::Vec4<Lanes>& c,
                        hn::Mask<Lanes> live, TargetEncoding encoding) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  // Round to nearest: clamp to [0, 1] (NaN to 0), scale by 255, add 0.5,
  // truncate. Every step is exact or IEEE-rounded, the same on all targets.
  auto to_u8 = [&](Float<Lanes> x) {
#if HWY_ARCH_X86
    // x86 max returns its second operand when the first is NaN: NaN -> 0,
    // as the explicit test gives on other targets.
    auto v = hn::Min(hn::Max(x.v, hn::Zero(d)), hn::Set(d, 1.0f));
#else
    auto v = hn::IfThenZeroElse(hn::IsNaN(x.v), x.v);
    v = hn::Min(hn::Max(v, hn::Zero(d)), hn::Set(d, 1.0f));
#endif
    v = hn::Add(hn::Mul(v, hn::Set(d, 255.0f)), hn::Set(d, 0.5f));
    return texel::to_int_in_range(di, v);  // in [0.5, 255.5]
  };
  if constexpr (CL == ColorLayout::kRGBA32F) {
    // index = block * 16 + step; the block's planes start at block * 64.
    float* base = static_cast<float*>(plane) + (index & ~size_t(15)) * 4 + (index & 15);
    const bool half = encoding == TargetEncoding::kRGBA16F;
    for (int ch = 0; ch < 4; ++ch) {
      float* p = base + ch * 16;
      const auto v = half ? texel::round_to_half(c[ch].v) : c[ch].v;
      hn::StoreU(hn::IfThenElse(live, v, hn::LoadU(d, p)), d, p);
    }
  } else if constexpr (CL == ColorLayout::kRGBA8) {
    auto packed = hn::Or(hn::Or(to_u8(c.x), hn::ShiftLeft<8>(to_u8(c.y))),
                         hn::Or(hn::ShiftLeft<16>(to_u8(c.z)), hn::ShiftLeft<24>(to_u8(c.w))));
    int32_t* p = static_cast<int32_t*>(plane) + index;
    if (hn::AllTrue(d, live)) {
      hn::StoreU(packed, di, p);
    } else {
      hn::StoreU(hn::IfThenElse(hn::RebindMask(di, live), packed, hn::LoadU(di, p)), di, p);
    }
  } else {
    constexpr size_t N = hn::MaxLanes(d);
    HWY_ALIGN int32_t v[N];
    HWY_ALIGN int32_t m[N];
    hn::Store(to_u8(c.x), di, v);
    hn::Store(hn::VecFromMask(di, hn::RebindMask(di, live)), di, m);
    uint8_t* p = static_cast<uint8_t*>(plane) + index;
    for (size_t i = 0; i < N; ++i)
      if (m[i]) p[i] = uint8_t(v[i]);
  }
}

// A logic op (types.hpp) on the stored bits of N lanes.
template <class V>
HWY_INLINE V apply_logic_op(LogicOp op, V s, V d) {
  switch (op) {
    case LogicOp::kClear: return hn::Xor(s, s);
    case LogicOp::kAnd: return hn::And(s, d);
    case LogicOp::kAndReverse: return hn::AndNot(d, s);
    case LogicOp::kCopy: return s;
    case LogicOp::kAndInverted: return hn::AndNot(s, d);
    case LogicOp::kNoOp: return d;
    case LogicOp::kXor: return hn::Xor(s, d);
    case LogicOp::kOr: return hn::Or(s, d);
    case LogicOp::kNor: return hn::Not(hn::Or(s, d));
    case LogicOp::kEquivalent: return hn::Not(hn::Xor(s, d));
    case LogicOp::kInvert: return hn::Not(d);
    case LogicOp::kOrReverse: return hn::Or(s, hn::Not(d));
    case LogicOp::kCopyInverted: return hn::Not(s);
    case LogicOp::kOrInverted: return hn::Or(hn::Not(s), d);
    case LogicOp::kNand: return hn::Not(hn::And(s, d));
    case LogicOp::kSet: return hn::Not(hn::Xor(s, s));
  }
  return s;
}


// Blending and colour write masks (types.hpp's BlendState) for N lanes of
// a target: the target's colour is read (UNORM bytes as b * kInv255), the
// shader's colour and the constant are clamped to [0, 1] on UNORM targets
// (NaN to 0), each channel becomes op(src * sf, dst * df), and the result
// is stored as store_color would store it, channels outside the write
// mask keeping their old bits; with `logic` on a UNORM target the
// shader's colour as stored is combined with the old bits by the logic op
// instead of blended. Min and max are `a < b ? a : b` and
// `a > b ? a : b`. src/output/blend.cpp is the scalar reference, with the
// same float operations in the same order.
//
// `encoding` (contract.hpp) makes the write what the target's format
// holds, on the tile layout's values:
//   kSRGB: dst's R, G, B decode through kSrgbDecode; the result encodes
//     through linear_to_srgb8; alpha is linear. No logic op, and no
//     blending while logic ops are on (Vulkan: such formats pass through).
//   kRGB565(Dither): dst reads as v / 31, v / 63, v / 31 of the bits the
//     8-bit values expand; the result is truncated after x * (2^bits - 1)
//     plus 0.5 or the lane's kDitherThreshold, and stored as its bit
//     replication ((v << 3) | (v >> 2) for 5 bits), alpha 255. Bitwise
//     logic ops on replicated bits equal those on the 5/6-bit values.
//   kRG8: blue 0 and alpha 255 after everything else.
//   kRGBA16F: each written channel is rounded by round_to_half.
// The dither needs no pixel position: index is the block's element plus
// the step (plus whole planes of tile pixels, which are whole blocks), so
// index & 15 is the step's first lane, and blocks sit on multiples of 4 in
// the window (contract.hpp's kDitherThreshold).
template <ColorLayout CL>
HWY_NOINLINE void blend_color(void* plane, size_t index, const tessera::HWY_NAMESPACE::Vec4<Lanes>& src_in,
                              const tessera::HWY_NAMESPACE::Vec4<Lanes>& src1_in, hn::Mask<Lanes> live,
                              const BlendState& bs, const float* constant, bool logic, LogicOp logic_op,
                              TargetEncoding encoding) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  using V = hn::Vec<Lanes>;
  constexpr bool kUnorm = CL != ColorLayout::kRGBA32F;
  const bool srgb = CL == ColorLayout::kRGBA8 && encoding == TargetEncoding::kSRGB;
  const bool rgb565 = CL == ColorLayout::kRGBA8 &&
                      (encoding == TargetEncoding::kRGB565 || encoding == TargetEncoding::kRGB565Dither);
  const bool rg8 = CL == ColorLayout::kRGBA8 && encoding == TargetEncoding::kRG8;
  const bool half = CL == ColorLayout::kRGBA32F && encoding == TargetEncoding::kRGBA16F;
  const bool blending = bs.enable && !(kUnorm && logic);  // a logic op replaces blending
  const bool logic_bits = kUnorm && logic && !srgb;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  auto clamp01 = [&](V x) { return hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(x), x), zero), one); };
  V s[4], s1[4], dst[4], k[4];
  for (int c = 0; c < 4; ++c) {
    s[c] = kUnorm ? clamp01(src_in[c].v) : src_in[c].v;
    s1[c] = kUnorm ? clamp01(src1_in[c].v) : src1_in[c].v;
    const float kc = constant[c];
    k[c] = hn::Set(d, !kUnorm ? kc : !(kc > 0.0f) ? 0.0f : kc > 1.0f ? 1.0f : kc);  // NaN to 0
  }
  hn::Vec<decltype(di)> old_packed;
  float* fplanes = nullptr;
  if constexpr (CL == ColorLayout::kRGBA8) {
    old_packed = hn::LoadU(di, static_cast<const int32_t*>(plane) + index);
    // UNORM bytes read as b * fl(1 / 255), as unorm8_to_float (blend.cpp).
    const V inv = hn::Set(d, kInv255);
    hn::Vec<decltype(di)> byte[4];
    for (int c = 0; c < 4; ++c) byte[c] = hn::And(hn::ShiftRightSame(old_packed, 8 * c), hn::Set(di, 0xFF));
    // Only blending reads dst as colour; a plain write (an encoding's
    // store, or a write mask) needs the old bits alone.
    for (int c = 0; c < 4; ++c) dst[c] = zero;
    if (blending) {
      for (int c = 0; c < 4; ++c) dst[c] = hn::Mul(hn::ConvertTo(d, byte[c]), inv);
      if (srgb) {
        for (int c = 0; c < 3; ++c) dst[c] = hn::GatherIndex(d, kSrgbDecode, byte[c]);
      } else if (rgb565) {
        dst[0] = hn::Div(hn::ConvertTo(d, hn::ShiftRight<3>(byte[0])), hn::Set(d, 31.0f));
        dst[1] = hn::Div(hn::ConvertTo(d, hn::ShiftRight<2>(byte[1])), hn::Set(d, 63.0f));
        dst[2] = hn::Div(hn::ConvertTo(d, hn::ShiftRight<3>(byte[2])), hn::Set(d, 31.0f));
      }
    }
  } else if constexpr (CL == ColorLayout::kR8) {
    constexpr size_t N = hn::MaxLanes(d);
    HWY_ALIGN int32_t bytes[N];
    const uint8_t* p = static_cast<const uint8_t*>(plane) + index;
    for (size_t i = 0; i < N; ++i) bytes[i] = p[i];
    old_packed = hn::Load(di, bytes);
    dst[0] = hn::Mul(hn::ConvertTo(d, old_packed), hn::Set(d, kInv255));
    dst[1] = dst[2] = zero;  // R8 reads as (r, 0, 0, 1)
    dst[3] = one;
  } else {
    fplanes = static_cast<float*>(plane) + (index & ~size_t(15)) * 4 + (index & 15);
    for (int c = 0; c < 4; ++c) dst[c] = hn::LoadU(d, fplanes + c * 16);
  }
  auto factor = [&](BlendFactor f, int c) -> V {
    switch (f) {
      case BlendFactor::kZero: return zero;
      case BlendFactor::kOne: return one;
      case BlendFactor::kSrcColor: return s[c];
      case BlendFactor::kOneMinusSrcColor: return hn::Sub(one, s[c]);
      case BlendFactor::kDstColor: return dst[c];
      case BlendFactor::kOneMinusDstColor: return hn::Sub(one, dst[c]);
      case BlendFactor::kSrcAlpha: return s[3];
      case BlendFactor::kOneMinusSrcAlpha: return hn::Sub(one, s[3]);
      case BlendFactor::kDstAlpha: return dst[3];
      case BlendFactor::kOneMinusDstAlpha: return hn::Sub(one, dst[3]);
      case BlendFactor::kConstantColor: return k[c];
      case BlendFactor::kOneMinusConstantColor: return hn::Sub(one, k[c]);
      case BlendFactor::kConstantAlpha: return k[3];
      case BlendFactor::kOneMinusConstantAlpha: return hn::Sub(one, k[3]);
      case BlendFactor::kSrcAlphaSaturate: {
        if (c == 3) return one;
        const V a = s[3], b = hn::Sub(one, dst[3]);
        return hn::IfThenElse(hn::Lt(a, b), a, b);
      }
      case BlendFactor::kSrc1Color: return s1[c];
      case BlendFactor::kOneMinusSrc1Color: return hn::Sub(one, s1[c]);
      case BlendFactor::kSrc1Alpha: return s1[3];
      case BlendFactor::kOneMinusSrc1Alpha: return hn::Sub(one, s1[3]);
    }
    return zero;
  };
  V r[4];
  for (int c = 0; c < 4; ++c) {
    if (!blending) {
      r[c] = s[c];
      continue;
    }
    const BlendOp op = c == 3 ? bs.alpha_op : bs.color_op;
    switch (op) {
      case BlendOp::kMin: r[c] = hn::IfThenElse(hn::Lt(s[c], dst[c]), s[c], dst[c]); continue;
      case BlendOp::kMax: r[c] = hn::IfThenElse(hn::Gt(s[c], dst[c]), s[c], dst[c]); continue;
      default: break;
    }
    const V a = hn::Mul(s[c], factor(c == 3 ? bs.src_alpha : bs.src_color, c));
    const V b = hn::Mul(dst[c], factor(c == 3 ? bs.dst_alpha : bs.dst_color, c));
    r[c] = op == BlendOp::kAdd ? hn::Add(a, b) : op == BlendOp::kSubtract ? hn::Sub(a, b) : hn::Sub(b, a);
  }
  if constexpr (CL == ColorLayout::kRGBA32F) {
    for (int c = 0; c < 4; ++c) {
      if (!(bs.write_mask & (1u << c))) continue;
      float* p = fplanes + c * 16;
      hn::StoreU(hn::IfThenElse(live, half ? texel::round_to_half(r[c]) : r[c], dst[c]), d, p);
    }
  } else {
    // As store_color: clamp (NaN to 0), scale by 255, add 0.5, truncate.
    auto to_u8 = [&](V x) {
      return texel::to_int_in_range(di, hn::Add(hn::Mul(clamp01(x), hn::Set(d, 255.0f)), hn::Set(d, 0.5f)));
    };
    const auto lanes_live = hn::RebindMask(di, live);
    if constexpr (CL == ColorLayout::kRGBA8) {
      hn::Vec<decltype(di)> q[4];
      for (int c = 0; c < 4; ++c) q[c] = to_u8(r[c]);
      if (srgb) {
        for (int c = 0; c < 3; ++c) q[c] = linear_to_srgb8(clamp01(r[c]));
      } else if (rgb565) {
        const V t = encoding == TargetEncoding::kRGB565Dither ? hn::LoadU(d, kDitherThreshold.data() + (index & 15))
                                                              : hn::Set(d, 0.5f);
        for (int c = 0; c < 3; ++c) {
          const bool six = c == 1;
          const auto v = hn::ConvertTo(di, hn::Add(hn::Mul(clamp01(r[c]), hn::Set(d, six ? 63.0f : 31.0f)), t));
          q[c] = six ? hn::Or(hn::ShiftLeft<2>(v), hn::ShiftRight<4>(v)) : hn::Or(hn::ShiftLeft<3>(v), hn::ShiftRight<2>(v));
        }
      }
      auto packed = hn::Or(hn::Or(q[0], hn::ShiftLeft<8>(q[1])), hn::Or(hn::ShiftLeft<16>(q[2]), hn::ShiftLeft<24>(q[3])));
      if (logic_bits) packed = apply_logic_op(logic_op, packed, old_packed);
      uint32_t keep = 0;
      for (int c = 0; c < 4; ++c)
        if (bs.write_mask & (1u << c)) keep |= 0xFFu << (8 * c);
      const auto m = hn::Set(di, int32_t(keep));
      packed = hn::Or(hn::And(packed, m), hn::AndNot(m, old_packed));
      // Channels the format lacks read back as 0 (blue) and 1 (alpha).
      if (rgb565) packed = hn::Or(packed, hn::Set(di, int32_t(0xFF000000u)));
      if (rg8) packed = hn::Or(hn::And(packed, hn::Set(di, 0x0000FFFF)), hn::Set(di, int32_t(0xFF000000u)));
      int32_t* p = static_cast<int32_t*>(plane) + index;
      hn::StoreU(hn::IfThenElse(lanes_live, packed, old_packed), di, p);
    } else {
      if (!(bs.write_mask & kWriteR)) return;
      constexpr size_t N = hn::MaxLanes(d);
      HWY_ALIGN int32_t v[N];
      auto value = to_u8(r[0]);
      if (logic) value = hn::And(apply_logic_op(logic_op, value, old_packed), hn::Set(di, 0xFF));
      hn::Store(hn::IfThenElse(lanes_live, value, old_packed), di, v);
      uint8_t* p = static_cast<uint8_t*>(plane) + index;
      for (size_t i = 0; i < N; ++i) p[i] = uint8_t(v[i]);
    }
  }
}

// blend_color's result for the forms FragmentState::blend_fast covers
// (contract.hpp), as straight-line code: the same float operations in the
// same order (a factor of One is no multiply: s * 1 == s), so the same bits.
HWY_INLINE void blend_fast_rgba8(void* plane, size_t index, const tessera::HWY_NAMESPACE::Vec4<Lanes>& src,
                                 hn::Mask<Lanes> live, uint8_t form) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  using V = hn::Vec<Lanes>;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  // Clamp to [0, 1], NaN to 0 (x86 max returns its second operand for NaN).
  auto clamp01 = [&](V x) {
#if HWY_ARCH_X86
    return hn::Min(hn::Max(x, zero), one);
#else
    return hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(x), x), zero), one);
#endif
  };
  int32_t* p = static_cast<int32_t*>(plane) + index;
  const auto old = hn::LoadU(di, p);
  const V a = clamp01(src.w.v), inv_a = hn::Sub(one, a);
  const V inv255 = hn::Set(d, kInv255);
  const auto byte = hn::Set(di, 0xFF);
  // Channel c of one stored pixel per lane, as a byte, and back.
  auto unpack = [&](int c) {
    switch (c) {
      case 0: return hn::And(old, byte);
      case 1: return hn::And(hn::ShiftRight<8>(old), byte);
      case 2: return hn::And(hn::ShiftRight<16>(old), byte);
      default: return hn::And(hn::ShiftRight<24>(old), byte);
    }
  };
  auto place = [&](int c, hn::Vec<decltype(di)> q) {
    switch (c) {
      case 0: return q;
      case 1: return hn::ShiftLeft<8>(q);
      case 2: return hn::ShiftLeft<16>(q);
      default: return hn::ShiftLeft<24>(q);
    }
  };
  hn::Vec<decltype(di)> packed = hn::Zero(di);
  for (int c = 0; c < 4; ++c) {
    const bool src_one = (form & (c == 3 ? kBlendFastAlphaSrcOne : kBlendFastColorSrcOne)) != 0;
    const bool dst_one = (form & (c == 3 ? kBlendFastAlphaDstOne : kBlendFastColorDstOne)) != 0;
    const V s = c == 3 ? a : clamp01(src[c].v);
    const V dv = hn::Mul(hn::ConvertTo(d, unpack(c)), inv255);
    const V x = src_one ? s : hn::Mul(s, a);
    const V y = dst_one ? dv : hn::Mul(dv, inv_a);
    // Finite inputs in [0, 1]: the sum is never NaN.
    const V r = hn::Min(hn::Max(hn::Add(x, y), zero), one);
    packed = hn::Or(packed,
                    place(c, texel::to_int_in_range(di, hn::Add(hn::Mul(r, hn::Set(d, 255.0f)), hn::Set(d, 0.5f)))));
  }
  hn::StoreU(hn::IfThenElse(hn::RebindMask(di, live), packed, old), di, p);
}

// The colour outputs of one step into the tile's targets at element `at`,
// on lanes m: stored as they are, or (`blends`: some target blends, masks
// channels, encodes or takes a logic op) through blend_fast_rgba8 or
// blend_color. A second output is the second source of dual-source
// blending (one target only).
template <ColorLayout CL, uint32_t kOutputs>
inline void write_colors(const TileBuffers& tile, const FragmentState& st, bool blends,
                         const tessera::HWY_NAMESPACE::Vec4<Lanes>* color, size_t at, hn::Mask<Lanes> m) {
  // A pass has a target for each output as a rule: telling the compiler
  // so keeps the stores on the step's straight path.
  if (!blends) {
    for (uint32_t t = 0; t < kOutputs; ++t) {
      if (HWY_UNLIKELY(t >= st.color_count)) break;
      store_color<CL>(tile.color[t], at, color[t], m, st.encoding[t]);
    }
    return;
  }
  for (uint32_t t = 0; t < kOutputs; ++t) {
    if (HWY_UNLIKELY(t >= st.color_count)) break;
    if constexpr (CL == ColorLayout::kRGBA8) {
      if (HWY_LIKELY(st.blend_fast[t] != 0)) {
        blend_fast_rgba8(tile.color[t], at, color[t], m, st.blend_fast[t]);
        continue;
      }
    }
    blend_color<CL>(tile.color[t], at, color[t], color[kOutputs > 1 ? 1 : 0], m, st.blend[t], st.blend_constant,
                    st.logic_op_enable, st.logic_op, st.encoding[t]);
  }
}

// ---- Fog (types.hpp's formulas), mixed into the colours before the write ----

// The fog factor at distance c = w_clip, or window depth zz for the
// table; unclamped.
inline Float<Lanes> fog_factor(const Fog& fog, Float<Lanes> c, Float<Lanes> zz) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  if (fog.mode == FogMode::kTable) {
    const auto pos = hn::Mul(zz.v, hn::Set(d, 63.0f));
    const auto i = hn::Min(hn::ConvertTo(di, hn::Floor(pos)), hn::Set(di, 62));
    const auto t = hn::Sub(pos, hn::ConvertTo(d, i));
    const auto a = hn::GatherIndex(d, fog.table.data(), i);
    const auto b = hn::GatherIndex(d, fog.table.data(), hn::Add(i, hn::Set(di, 1)));
    return Float<Lanes>(hn::Add(a, hn::Mul(hn::Sub(b, a), t)));
  }
  if (fog.mode == FogMode::kLinear) return (Float<Lanes>(fog.end) - c) * Float<Lanes>(1.0f / (fog.end - fog.start));
  Float<Lanes> x = Float<Lanes>(fog.density) * c;
  if (fog.mode == FogMode::kExp2) x = x * x;
  return tessera::HWY_NAMESPACE::exp(-x);
}

// Per-vertex fog: the factor at each vertex (clamped), over w, as one more
// perspective-correct interpolant after the varyings.
inline Interpolant vertex_fog(const Fog& fog, const TriangleSetup& tri) {
  const Lanes d;
  HWY_ALIGN float vc[hn::MaxLanes(d)] = {}, vz[hn::MaxLanes(d)] = {}, vf[hn::MaxLanes(d)];
  const float iw[3] = {tri.inv_w.f0, tri.inv_w.f0 + tri.inv_w.d1, tri.inv_w.f0 + tri.inv_w.d2};
  const float zv[3] = {tri.z.f0, tri.z.f0 + tri.z.d1, tri.z.f0 + tri.z.d2};
  for (int i = 0; i < 3; ++i) {
    vc[i] = 1.0f / iw[i];
    vz[i] = std::fmin(std::fmax(zv[i], 0.0f), 1.0f);
  }
  auto f = fog_factor(fog, Float<Lanes>(hn::Load(d, vc)), Float<Lanes>(hn::Load(d, vz))).v;
  f = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(f), f), hn::Zero(d)), hn::Set(d, 1.0f));
  hn::Store(f, d, vf);
  const float g0 = vf[0] * iw[0];
  return Interpolant{g0, vf[1] * iw[1] - g0, vf[2] * iw[2] - g0};
}

// rgb = f * rgb + (1 - f) * fog colour on every output, f clamped to
// [0, 1] (NaN as 0); alpha kept.
template <uint32_t kOutputs>
inline void apply_fog(const Fog& fog, Float<Lanes> f, tessera::HWY_NAMESPACE::Vec4<Lanes>* color) {
  const Lanes d;
  f = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(f.v), f.v), hn::Zero(d)), hn::Set(d, 1.0f));
  const Float<Lanes> g = Float<Lanes>(1.0f) - f;
  for (uint32_t t = 0; t < kOutputs; ++t)
    for (int c = 0; c < 3; ++c) color[t][c] = f * color[t][c] + g * Float<Lanes>(fog.color[size_t(c)]);
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_DETAIL_OUTPUT_MERGE_INL_HPP_TARGET_
