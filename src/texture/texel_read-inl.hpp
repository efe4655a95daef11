// Texture sampling, reading texels: each format's texel size and decoding
// (per lane from gathered words, and a scalar twin for the cube path), the
// colour key, the border and the depth comparison, and Ctx, the state of one
// kernel call that every read consults. Per SIMD target; a part of
// sampler.cpp's translation unit, used by the filters and kernels.

#if defined(TESSERA_TEXTURE_TEXEL_READ_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_TEXTURE_TEXEL_READ_INL_HPP_
#undef TESSERA_TEXTURE_TEXEL_READ_INL_HPP_
#else
#define TESSERA_TEXTURE_TEXEL_READ_INL_HPP_
#endif

#include <hwy/highway.h>

#include <cstring>

#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sl = tessera::HWY_NAMESPACE;

using texel::D;
using texel::DI;
using texel::MF;
using texel::MI;
using texel::Rgba;
using texel::VF;
using texel::VI;
using texel::apply_key;
using texel::coherent_words;
using texel::half_to_float;
using texel::unorm_bits;
static_assert(std::is_same_v<D, sl::Lanes>);

template <Format F>
constexpr int32_t kBpp = F == Format::kR8_UNORM                                                    ? 1
                         : F == Format::kRGB565_UNORM || F == Format::kRG8_UNORM || F == Format::kD16_UNORM ? 2
                         : F == Format::kRGBA16_FLOAT                                               ? 8
                         : F == Format::kRGBA32_FLOAT                                               ? 16
                                                                                                    : 4;
template <Format F>
constexpr bool kIsDepth = is_depth_format(F);
template <Format F>
constexpr bool kUnormDepth = F == Format::kD16_UNORM || F == Format::kD24_UNORM_S8_UINT;
template <Format F>
constexpr bool kKeyable = F == Format::kRGBA8_UNORM || F == Format::kBGRA8_UNORM || F == Format::kRGBA8_SRGB;

float half_to_float_scalar(uint32_t h) {
  const uint32_t sign = (h & 0x8000u) << 16, e = (h >> 10) & 31, m = h & 0x3FF;
  float mag;
  if (e == 0) {
    mag = float(int32_t(m)) * 5.9604644775390625e-8f;
  } else {
    const uint32_t bits = e == 31 ? 0x7F800000u | m << 13 : (e + 112) << 23 | m << 13;
    std::memcpy(&mag, &bits, 4);
  }
  uint32_t b;
  std::memcpy(&b, &mag, 4);
  b |= sign;
  std::memcpy(&mag, &b, 4);
  return mag;
}

// A 1-, 2- or 4-byte texel as the 32-bit word it starts (the bytes past a
// small texel are ignored), decoded.
template <Format F>
HWY_INLINE Rgba decode_word(VI w, bool keyed, int32_t key) {
  const D d;
  const DI di;
  Rgba r;
  r.c[0] = r.c[1] = r.c[2] = hn::Zero(d);
  r.c[3] = hn::Set(d, 1.0f);
  if constexpr (kKeyable<F>) {
    if (keyed) w = apply_key(w, key);
  }
  {
    const float k = kInv255;
    if constexpr (F == Format::kRGBA8_UNORM || F == Format::kBGRA8_UNORM) {
      r = texel::decode_rgba8<F == Format::kBGRA8_UNORM>(w);
    } else if constexpr (F == Format::kRGBA8_SRGB) {
      r = texel::decode_srgb8(w);
    } else if constexpr (F == Format::kR8_UNORM) {
      r.c[0] = unorm_bits(w, 255, k);
    } else if constexpr (F == Format::kRG8_UNORM) {
      r.c[0] = unorm_bits(w, 255, k);
      r.c[1] = unorm_bits(hn::ShiftRight<8>(w), 255, k);
    } else if constexpr (F == Format::kRGB565_UNORM) {
      r.c[0] = hn::Div(hn::ConvertTo(d, hn::And(hn::ShiftRight<11>(w), hn::Set(di, 31))), hn::Set(d, 31.0f));
      r.c[1] = hn::Div(hn::ConvertTo(d, hn::And(hn::ShiftRight<5>(w), hn::Set(di, 63))), hn::Set(d, 63.0f));
      r.c[2] = hn::Div(hn::ConvertTo(d, hn::And(w, hn::Set(di, 31))), hn::Set(d, 31.0f));
    } else if constexpr (F == Format::kD16_UNORM) {
      r.c[0] = hn::Div(hn::ConvertTo(d, hn::And(w, hn::Set(di, 0xFFFF))), hn::Set(d, 65535.0f));
    } else {  // D24: 24-bit depth in a uint32
      r.c[0] = hn::Div(hn::ConvertTo(d, hn::And(w, hn::Set(di, 0xFFFFFF))), hn::Set(d, 16777215.0f));
    }
  }
  (void)di;
  return r;
}

// The texels at byte offsets `off` from base, as RGBA floats (depth: (d, 0,
// 0, 1)). 1- and 2-byte texels are read as the 32-bit word they start
// (the plane has kTexelPadding bytes beyond its last texel).
template <Format F>
HWY_INLINE Rgba fetch(const uint8_t* base, VI off, bool keyed = false, int32_t key = 0) {
  const D d;
  const DI di;
  Rgba r;
  r.c[0] = r.c[1] = r.c[2] = hn::Zero(d);
  r.c[3] = hn::Set(d, 1.0f);
  const float* fbase = reinterpret_cast<const float*>(base);
  const int32_t* ibase = reinterpret_cast<const int32_t*>(base);
  if constexpr (F == Format::kRGBA32_FLOAT || F == Format::kRGBA16_FLOAT) {
    // Two channels (or a whole RGBA16F texel) an 8-byte element: a gather
    // of half as many elements, the same bits (texel_ops.hpp).
    return texel::fetch_float_texels<F == Format::kRGBA16_FLOAT>(base, off);
  } else if constexpr (F == Format::kD32_FLOAT || F == Format::kD32_FLOAT_S8_UINT) {
    r.c[0] = hn::GatherOffset(d, fbase, off);
  } else {
    return decode_word<F>(hn::GatherOffset(di, ibase, off), keyed, key);
  }
  return r;
}

// The same texel, one lane: the same operations, so the cube path's
// texels equal the 2D path's.
template <Format F>
void fetch_scalar(const uint8_t* p, float c[4], bool keyed = false, int32_t key = 0) {
  c[0] = c[1] = c[2] = 0.0f;
  c[3] = 1.0f;
  uint32_t w = 0;
  std::memcpy(&w, p, 4);
  if (kKeyable<F> && keyed && (w & 0xFFFFFFu) == uint32_t(key)) w = 0;
  auto u8 = [&](int shift) { return float(int32_t((w >> shift) & 255)) * kInv255; };
  if constexpr (F == Format::kRGBA32_FLOAT) {
    std::memcpy(c, p, 16);
  } else if constexpr (F == Format::kD32_FLOAT || F == Format::kD32_FLOAT_S8_UINT) {
    std::memcpy(c, p, 4);
  } else if constexpr (F == Format::kRGBA16_FLOAT) {
    uint32_t w1;
    std::memcpy(&w1, p + 4, 4);
    c[0] = half_to_float_scalar(w & 0xFFFF), c[1] = half_to_float_scalar(w >> 16);
    c[2] = half_to_float_scalar(w1 & 0xFFFF), c[3] = half_to_float_scalar(w1 >> 16);
  } else if constexpr (F == Format::kRGBA8_UNORM) {
    c[0] = u8(0), c[1] = u8(8), c[2] = u8(16), c[3] = u8(24);
  } else if constexpr (F == Format::kBGRA8_UNORM) {
    c[0] = u8(16), c[1] = u8(8), c[2] = u8(0), c[3] = u8(24);
  } else if constexpr (F == Format::kRGBA8_SRGB) {
    c[0] = kSrgbDecode[w & 255], c[1] = kSrgbDecode[(w >> 8) & 255], c[2] = kSrgbDecode[(w >> 16) & 255];
    c[3] = u8(24);
  } else if constexpr (F == Format::kR8_UNORM) {
    c[0] = u8(0);
  } else if constexpr (F == Format::kRG8_UNORM) {
    c[0] = u8(0), c[1] = u8(8);
  } else if constexpr (F == Format::kRGB565_UNORM) {
    c[0] = float(int32_t((w >> 11) & 31)) / 31.0f;
    c[1] = float(int32_t((w >> 5) & 63)) / 63.0f;
    c[2] = float(int32_t(w & 31)) / 31.0f;
  } else if constexpr (F == Format::kD16_UNORM) {
    c[0] = float(int32_t(w & 0xFFFF)) / 65535.0f;
  } else {
    c[0] = float(int32_t(w & 0xFFFFFF)) / 16777215.0f;
  }
}

// ---- Shared state of one call ----------------------------------------------------

struct Ctx {
  const TextureBinding* t = nullptr;
  const SamplerDesc* s = nullptr;
  const uint8_t* base = nullptr;  // level 0 of layer 0
  const int32_t* width = nullptr;  // the binding's level tables
  const int32_t* height = nullptr;
  const int32_t* offset = nullptr;
  int32_t layer_bytes = 0;
  int32_t last_level = 0;
  bool compare = false;
  // SamplerDesc::color_key as the stored word's low 24 bits, on the
  // formats it applies to.
  bool keyed = false;
  int32_t key = 0;
  VF border[4];
  uint64_t texels = 0;
};

bool compare_holds(Compare op, float ref, float d) {
  switch (op) {
    case Compare::kNever: return false;
    case Compare::kLess: return ref < d;
    case Compare::kEqual: return ref == d;
    case Compare::kLessEqual: return ref <= d;
    case Compare::kGreater: return ref > d;
    case Compare::kNotEqual: return ref != d;
    case Compare::kGreaterEqual: return ref >= d;
    case Compare::kAlways: return true;
  }
  return false;
}
HWY_INLINE VF compare_vec(Compare op, VF ref, VF d) {
  const D df;
  const VF one = hn::Set(df, 1.0f);
  switch (op) {
    case Compare::kNever: return hn::Zero(df);
    case Compare::kLess: return hn::IfThenElseZero(hn::Lt(ref, d), one);
    case Compare::kEqual: return hn::IfThenElseZero(hn::Eq(ref, d), one);
    case Compare::kLessEqual: return hn::IfThenElseZero(hn::Le(ref, d), one);
    case Compare::kGreater: return hn::IfThenElseZero(hn::Gt(ref, d), one);
    case Compare::kNotEqual: return hn::IfThenZeroElse(hn::Eq(ref, d), one);
    case Compare::kGreaterEqual: return hn::IfThenElseZero(hn::Ge(ref, d), one);
    case Compare::kAlways: return one;
  }
  return one;
}

// 4-byte texels that decode_word reads.
template <Format F>
constexpr bool kWordTexel = F == Format::kRGBA8_UNORM || F == Format::kBGRA8_UNORM || F == Format::kRGBA8_SRGB ||
                            F == Format::kD24_UNORM_S8_UINT;

// One texel per lane at (i, j) of each lane's level, with the border and
// the depth comparison applied.
template <Format F>
HWY_INLINE Rgba tap(Ctx& c, VI level_off, VI row, VI i, VI j, MI border, VF ref) {
  const D d;
  const DI di;
  Rgba r;
  VI words;
  if (kWordTexel<F> && hn::AllFalse(di, border) && coherent_words(c.base, level_off, row, i, j, &words)) {
    r = decode_word<F>(words, c.keyed, c.key);
  } else {
    const VI off = hn::Add(hn::Add(level_off, hn::Mul(j, row)), hn::Mul(i, hn::Set(di, kBpp<F>)));
    r = fetch<F>(c.base, off, c.keyed, c.key);
  }
  if (!hn::AllFalse(di, border)) {
    const MF b = hn::RebindMask(d, border);
    for (int k = 0; k < 4; ++k) r.c[k] = hn::IfThenElse(b, c.border[k], r.c[k]);
    if constexpr (kIsDepth<F>) {
      r.c[1] = r.c[2] = hn::IfThenElse(b, hn::Zero(d), r.c[1]);
      r.c[3] = hn::Set(d, 1.0f);
    }
  }
  if constexpr (kIsDepth<F>) {
    if (c.compare) r.c[0] = compare_vec(c.s->compare, ref, r.c[0]);
  }
  return r;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_TEXTURE_TEXEL_READ_INL_HPP_
