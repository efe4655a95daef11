// The sampling kernels (sampler.hpp), compiled for every SIMD target through
// foreach_target. One kernel per texture format, which reads the sampler
// state at run time: the branches are per vector, the same for all lanes.
//
// The rules are SamplerDesc's (types.hpp). What is particular to this
// implementation:
// - Repeat and mirrored repeat reduce the coordinate to one period before
//   scaling it to texels (u - floor(u) is exact in float), so a texture far
//   from the origin filters as finely as one near it.
// - Coordinates are clamped to +-2^24 texels and NaN reads as 0 before any
//   conversion to integers, and every index is wrapped or clamped into its
//   level: no input reads outside the texture.
// - Every lane is computed with the same float operations in the same
//   order on every target (log2 is the shading language's own), so images
//   do not depend on the CPU.
// - Cube maps take a scalar path per lane (a face per lane, and texels
//   from the neighbouring face at edges), with the same arithmetic.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "texture/sampler.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "tessera/shader.hpp"
#include "texture/sampler.hpp"

#ifndef TESSERA_SAMPLER_COUNTER_
#define TESSERA_SAMPLER_COUNTER_
namespace tessera::detail {
constinit thread_local uint64_t t_texels_sampled [[gnu::tls_model("initial-exec")]] = 0;
namespace {
inline uint64_t& texel_counter() { return t_texels_sampled; }
}  // namespace
}  // namespace tessera::detail
#endif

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
using texel::reduce;
using texel::sanitize;
using texel::unorm_bits;
using texel::wrap;
using sl::detail_tex::choose_levels;
using sl::detail_tex::finish_lambda;
using sl::detail_tex::LevelChoice;
static_assert(std::is_same_v<D, sl::Lanes>);

// ---- Texel formats --------------------------------------------------------------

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

// A half (the low 16 bits) widened to float, exactly, with integer
// operations: every target gives the same bits.
HWY_INLINE VF half_to_float(VI h) {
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
      r.c[0] = hn::GatherIndex(d, kSrgbDecode, hn::And(w, hn::Set(di, 255)));
      r.c[1] = hn::GatherIndex(d, kSrgbDecode, hn::And(hn::ShiftRight<8>(w), hn::Set(di, 255)));
      r.c[2] = hn::GatherIndex(d, kSrgbDecode, hn::And(hn::ShiftRight<16>(w), hn::Set(di, 255)));
      r.c[3] = unorm_bits(hn::ShiftRight<24>(w), 255, k);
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
  if constexpr (F == Format::kRGBA32_FLOAT) {
    r.c[0] = hn::GatherOffset(d, fbase, off);
    r.c[1] = hn::GatherOffset(d, fbase, hn::Add(off, hn::Set(di, 4)));
    r.c[2] = hn::GatherOffset(d, fbase, hn::Add(off, hn::Set(di, 8)));
    r.c[3] = hn::GatherOffset(d, fbase, hn::Add(off, hn::Set(di, 12)));
  } else if constexpr (F == Format::kD32_FLOAT || F == Format::kD32_FLOAT_S8_UINT) {
    r.c[0] = hn::GatherOffset(d, fbase, off);
  } else if constexpr (F == Format::kRGBA16_FLOAT) {
    const VI w0 = hn::GatherOffset(di, ibase, off);
    const VI w1 = hn::GatherOffset(di, ibase, hn::Add(off, hn::Set(di, 4)));
    r.c[0] = half_to_float(hn::And(w0, hn::Set(di, 0xFFFF)));
    r.c[1] = half_to_float(hn::And(hn::ShiftRight<16>(w0), hn::Set(di, 0xFFFF)));
    r.c[2] = half_to_float(hn::And(w1, hn::Set(di, 0xFFFF)));
    r.c[3] = half_to_float(hn::And(hn::ShiftRight<16>(w1), hn::Set(di, 0xFFFF)));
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

// The filtered value at (u, v) on levels of size (w, h) per lane at byte
// offsets level_off: nearest where `lin` is false, bilinear where it is
// true. any_linear: some lane of lin is set.
template <Format F>
HWY_INLINE Rgba filter_at(Ctx& c, VF u, VF v, VI w, VI h, VI level_off, MF lin, bool any_linear, VF ref) {
  const D d;
  const DI di;
  const VI row = hn::Mul(w, hn::Set(di, kBpp<F>));
  const AddressMode au = c.s->address_u, av = c.s->address_v;
  const VF half = hn::IfThenElseZero(lin, hn::Set(d, 0.5f));
  const VF wf = hn::ConvertTo(d, w), hf = hn::ConvertTo(d, h);
  const bool pow2 = c.t->pow2;
  MI b00 = hn::FirstN(di, 0);
  if (!any_linear) {
    MI bi = b00, bj = b00;
    VI i, j;
    texel::axis<false>(au, pow2, u, w, wf, half, &i, nullptr, nullptr, &bi, nullptr);
    texel::axis<false>(av, pow2, v, h, hf, half, &j, nullptr, nullptr, &bj, nullptr);
    c.texels += hn::Lanes(d);
    return tap<F>(c, level_off, row, i, j, hn::Or(bi, bj), ref);
  }
  MI bi0 = b00, bi1 = b00, bj0 = b00, bj1 = b00;
  VI ia, ib, ja, jb;
  VF a, b;
  texel::axis<true>(au, pow2, u, w, wf, half, &ia, &ib, &a, &bi0, &bi1);
  texel::axis<true>(av, pow2, v, h, hf, half, &ja, &jb, &b, &bj0, &bj1);
  a = hn::IfThenElseZero(lin, a);
  b = hn::IfThenElseZero(lin, b);
  // Every lane at a texel centre (a texel a pixel, aligned): the filter is
  // its first texel exactly, whose neighbours have weight 0. Not for float
  // formats, where a neighbour's infinity or NaN would show through.
  if constexpr (!is_float_format(F) && !kIsDepth<F>) {
    const MF zero_weights = hn::And(hn::Eq(a, hn::Zero(d)), hn::Eq(b, hn::Zero(d)));
    if (hn::AllTrue(d, zero_weights)) {
      c.texels += hn::Lanes(d);
      return tap<F>(c, level_off, row, ia, ja, hn::Or(bi0, bj0), ref);
    }
  }
  c.texels += 4 * hn::Lanes(d);
  if constexpr (F == Format::kRGBA8_UNORM || F == Format::kBGRA8_UNORM) {
    const MI border = hn::Or(hn::Or(bi0, bi1), hn::Or(bj0, bj1));
    if (hn::AllFalse(di, border)) {
      // Nearest lanes (a = b = 0) come out as their texel exactly.
      const VI bpp = hn::Set(di, kBpp<F>);
      const VI ra = hn::Add(level_off, hn::Mul(ja, row)), rb = hn::Add(level_off, hn::Mul(jb, row));
      const VI xa = hn::Mul(ia, bpp), xb = hn::Mul(ib, bpp);
      return texel::bilinear_rgba8<F == Format::kBGRA8_UNORM>(c.base, hn::Add(ra, xa), hn::Add(ra, xb),
                                                              hn::Add(rb, xa), hn::Add(rb, xb), a, b, c.keyed,
                                                              c.key);
    }
  }
  const Rgba t00 = tap<F>(c, level_off, row, ia, ja, hn::Or(bi0, bj0), ref);
  const Rgba t10 = tap<F>(c, level_off, row, ib, ja, hn::Or(bi1, bj0), ref);
  const Rgba t01 = tap<F>(c, level_off, row, ia, jb, hn::Or(bi0, bj1), ref);
  const Rgba t11 = tap<F>(c, level_off, row, ib, jb, hn::Or(bi1, bj1), ref);
  const VF one_f = hn::Set(d, 1.0f);
  const VF na = hn::Sub(one_f, a), nb = hn::Sub(one_f, b);
  Rgba r;
  for (int k = 0; k < 4; ++k) {
    const VF top = hn::Add(hn::Mul(t00.c[k], na), hn::Mul(t10.c[k], a));
    const VF bottom = hn::Add(hn::Mul(t01.c[k], na), hn::Mul(t11.c[k], a));
    r.c[k] = hn::Add(hn::Mul(top, nb), hn::Mul(bottom, b));
  }
  // Nearest lanes take t00 itself (a = b = 0 gives it too, except where a
  // texel is infinite or NaN).
  for (int k = 0; k < 4; ++k) r.c[k] = hn::IfThenElse(lin, r.c[k], t00.c[k]);
  return r;
}
// filter_at on each lane's level. layer_off: each lane's layer, in bytes.
// `uniform`: every lane's level is `level0`, read without a table lookup.
template <Format F>
Rgba filter_level(Ctx& c, VF u, VF v, VI level, bool uniform, int32_t level0, VI layer_off, MF lin, VF ref) {
  VI w, h, off;
  texel::level_sizes(c.width, c.height, c.offset, level, uniform, level0, &w, &h, &off);
  return filter_at<F>(c, u, v, w, h, hn::Add(off, layer_off), lin, !hn::AllFalse(D(), lin), ref);
}

// The level(s) around lambda at (u, v): one level, or (1 - delta) of the
// upper plus delta of the lower.
template <Format F>
HWY_INLINE Rgba filter_mips(Ctx& c, VF u, VF v, VI layer_off, const LevelChoice& ch, VF ref) {
  Rgba r = filter_level<F>(c, u, v, ch.hi, ch.hi_uniform, ch.hi0, layer_off, ch.lin, ref);
  if (!ch.blend) return r;
  sl::detail_tex::mix_levels(r, filter_level<F>(c, u, v, ch.lo, ch.lo_uniform, ch.lo0, layer_off, ch.lin, ref),
                             ch.delta);
  return r;
}

// Lambda before bias and clamps, and the anisotropic probe count and step,
// from the derivatives of (u, v) in level-0 texels.
struct Footprint {
  VF lambda;
  VI probes;             // 1 when isotropic
  VF step_u, step_v;     // per probe along the major axis (normalized coordinates)
  int max_probes = 1;
};
HWY_INLINE Footprint footprint(const Ctx& c, VF dudx, VF dvdx, VF dudy, VF dvdy) {
  const D d;
  const DI di;
  VF rx2, ry2;
  sl::detail_tex::footprint_lengths(c.width[0], c.height[0], dudx, dvdx, dudy, dvdy, &rx2, &ry2);
  Footprint f;
  f.probes = hn::Set(di, 1);
  f.step_u = f.step_v = hn::Zero(d);
  const float max_aniso = c.s->max_anisotropy;
  if (max_aniso <= 1.0f) {
    f.lambda = sl::detail_tex::isotropic_lambda(rx2, ry2);
    return f;
  }
  const MF x_major = hn::Ge(rx2, ry2);
  const VF rho_max = hn::Sqrt(hn::IfThenElse(x_major, rx2, ry2));
  const VF rho_min = hn::Sqrt(hn::IfThenElse(x_major, ry2, rx2));
  // eta = min(rho_max / rho_min, max anisotropy): the maximum where rho_min
  // is 0, and 1 where both are (or where the derivatives are not finite).
  VF eta = hn::Min(hn::Div(rho_max, rho_min), hn::Set(d, max_aniso));
  eta = hn::IfThenElse(hn::Eq(rho_min, hn::Zero(d)), hn::Set(d, max_aniso), eta);
  eta = hn::IfThenElse(hn::Eq(rho_max, hn::Zero(d)), hn::Set(d, 1.0f), eta);
  eta = hn::IfThenElse(hn::IsFinite(eta), eta, hn::Set(d, 1.0f));
  eta = hn::Max(eta, hn::Set(d, 1.0f));
  f.lambda = sl::log2(sl::Float<D>(hn::Div(rho_max, eta))).v;
  f.probes = hn::ConvertTo(di, hn::Ceil(eta));
  f.step_u = hn::IfThenElse(x_major, dudx, dudy);
  f.step_v = hn::IfThenElse(x_major, dvdx, dvdy);
  HWY_ALIGN int32_t n[16];
  hn::Store(f.probes, di, n);
  for (size_t i = 0; i < hn::Lanes(d); ++i) f.max_probes = std::max(f.max_probes, int(n[i]));
  return f;
}

HWY_INLINE VF dfdx(VF v) { return sl::dFdx(sl::Float<D>(v)).v; }
HWY_INLINE VF dfdy(VF v) { return sl::dFdy(sl::Float<D>(v)).v; }

// ---- Cube maps, one lane at a time --------------------------------------------------

// Face and face coordinates of a direction (SamplerDesc's table): sc, tc
// and the major axis value ma.
struct CubeFace {
  int face;
  float sc, tc, ma;
};
CubeFace cube_face(float x, float y, float z) {
  const float ax = std::fabs(x), ay = std::fabs(y), az = std::fabs(z);
  if (ax >= ay && ax >= az) return x >= 0 ? CubeFace{0, -z, -y, x} : CubeFace{1, z, -y, x};
  if (ay >= az) return y >= 0 ? CubeFace{2, x, z, y} : CubeFace{3, x, -z, y};
  return z >= 0 ? CubeFace{4, x, -y, z} : CubeFace{5, -x, -y, z};
}
// The inverse: the direction of face coordinates (sc, tc) at major-axis
// value ma (signed: negative on the -X, -Y and -Z faces).
void cube_direction(int face, int64_t sc, int64_t tc, int64_t ma, int64_t out[3]) {
  switch (face) {
    case 0: out[0] = ma, out[1] = -tc, out[2] = -sc; break;
    case 1: out[0] = ma, out[1] = -tc, out[2] = sc; break;
    case 2: out[0] = sc, out[1] = ma, out[2] = tc; break;
    case 3: out[0] = sc, out[1] = ma, out[2] = -tc; break;
    case 4: out[0] = sc, out[1] = -tc, out[2] = ma; break;
    default: out[0] = -sc, out[1] = -tc, out[2] = ma; break;
  }
}
// Texel (i, j) of face `face` at size n, with one index possibly a step
// outside: the texel of the neighbouring face there, found in doubled
// integer units (a texel centre is 2i + 1 - n from the face centre).
// Returns false for a corner (both outside), which has no texel.
bool cube_texel(int face, int32_t i, int32_t j, int32_t n, int* out_face, int32_t* oi, int32_t* oj) {
  const bool in_i = i >= 0 && i < n, in_j = j >= 0 && j < n;
  if (in_i && in_j) {
    *out_face = face, *oi = i, *oj = j;
    return true;
  }
  if (!in_i && !in_j) return false;
  int64_t dir[3];
  const int64_t ma = (face & 1) ? -int64_t(n) : int64_t(n);
  cube_direction(face, 2 * int64_t(i) + 1 - n, 2 * int64_t(j) + 1 - n, ma, dir);
  int64_t a[3] = {dir[0] < 0 ? -dir[0] : dir[0], dir[1] < 0 ? -dir[1] : dir[1], dir[2] < 0 ? -dir[2] : dir[2]};
  int f;
  int64_t sc, tc, m;
  if (a[0] > a[1] && a[0] > a[2]) {
    f = dir[0] >= 0 ? 0 : 1;
    sc = f == 0 ? -dir[2] : dir[2], tc = -dir[1], m = a[0];
  } else if (a[1] > a[2]) {
    f = dir[1] >= 0 ? 2 : 3;
    sc = dir[0], tc = f == 2 ? dir[2] : -dir[2], m = a[1];
  } else {
    f = dir[2] >= 0 ? 4 : 5;
    sc = f == 4 ? dir[0] : -dir[0], tc = -dir[1], m = a[2];
  }
  // index = floor((c + m) * n / (2 m)), c in [-m, m].
  auto idx = [&](int64_t cc) {
    const int64_t k = ((cc + m) * n) / (2 * m);
    return int32_t(std::clamp<int64_t>(k, 0, n - 1));
  };
  *out_face = f, *oi = idx(sc), *oj = idx(tc);
  return true;
}

template <Format F>
void cube_texel_value(const Ctx& c, int level, int face, int32_t i, int32_t j, float ref, float out[4]) {
  const uint8_t* p = c.base + size_t(face) * size_t(c.layer_bytes) + size_t(c.offset[level]) +
                     (size_t(j) * size_t(c.width[level]) + size_t(i)) * kBpp<F>;
  fetch_scalar<F>(p, out, c.keyed, c.key);
  if constexpr (kIsDepth<F>) {
    if (c.compare) out[0] = compare_holds(c.s->compare, ref, out[0]) ? 1.0f : 0.0f;
  }
}

// One cube level at face coordinates (s, t) in [0, 1].
template <Format F>
void cube_level(Ctx& c, int level, int face, float s, float t, bool lin, float ref, float out[4]) {
  const int32_t n = c.width[level];
  const float x = std::clamp(s * float(n), 0.0f, float(n)), y = std::clamp(t * float(n), 0.0f, float(n));
  if (!lin) {
    const int32_t i = std::min(int32_t(std::floor(x)), n - 1), j = std::min(int32_t(std::floor(y)), n - 1);
    cube_texel_value<F>(c, level, face, i, j, ref, out);
    c.texels += 1;
    return;
  }
  const float xs = x - 0.5f, ys = y - 0.5f;
  const float fx = std::floor(xs), fy = std::floor(ys);
  const float a = xs - fx, b = ys - fy;
  const int32_t i0 = int32_t(fx), j0 = int32_t(fy);
  float tex[4][4];
  bool have[4];
  const int32_t ti[4] = {i0, i0 + 1, i0, i0 + 1}, tj[4] = {j0, j0, j0 + 1, j0 + 1};
  for (int k = 0; k < 4; ++k) {
    int f;
    int32_t ii, jj;
    have[k] = cube_texel(face, ti[k], tj[k], n, &f, &ii, &jj);
    if (have[k]) cube_texel_value<F>(c, level, f, ii, jj, ref, tex[k]);
  }
  // A corner: the missing texel is the mean of the three that exist.
  for (int k = 0; k < 4; ++k) {
    if (have[k]) continue;
    for (int ch = 0; ch < 4; ++ch) {
      float sum = 0.0f;
      for (int m = 0; m < 4; ++m)
        if (m != k) sum += tex[m][ch];
      tex[k][ch] = sum * (1.0f / 3.0f);
    }
  }
  c.texels += 4;
  const float na = 1.0f - a, nb = 1.0f - b;
  for (int ch = 0; ch < 4; ++ch) {
    const float top = tex[0][ch] * na + tex[1][ch] * a;
    const float bottom = tex[2][ch] * na + tex[3][ch] * a;
    out[ch] = top * nb + bottom * b;
  }
}

// The scalar twin of log2 (shader_builtins.hpp's), one lane through the SIMD one.
float log2_scalar(float x) {
  HWY_ALIGN float v[16];
  const D d;
  hn::Store(sl::log2(sl::Float<D>(hn::Set(d, x))).v, d, v);
  return v[0];
}

template <Format F>
void sample_cube(Ctx& c, const SampleArgs& a, size_t first, float* out) {
  const D d;
  const size_t n = hn::Lanes(d);
  const SamplerDesc& s = *c.s;
  HWY_ALIGN float dx[3][16], dy[3][16];
  // Direction derivatives: the quad's, or the given gradients.
  for (int k = 0; k < 3; ++k) {
    if (a.op == SampleOp::kGrad) {
      hn::Store(hn::LoadU(d, a.grad[k] + first), d, dx[k]);
      hn::Store(hn::LoadU(d, a.grad[3 + k] + first), d, dy[k]);
    } else {
      const VF v = hn::LoadU(d, a.coord[k] + first);
      hn::Store(dfdx(v), d, dx[k]);
      hn::Store(dfdy(v), d, dy[k]);
    }
  }
  const int32_t size = c.width[0];
  for (size_t lane = 0; lane < n; ++lane) {
    const size_t i = first + lane;
    float dir[3];
    for (int k = 0; k < 3; ++k) {
      dir[k] = a.coord[k][i];
      if (!std::isfinite(dir[k])) dir[k] = 0.0f;
    }
    if (dir[0] == 0.0f && dir[1] == 0.0f && dir[2] == 0.0f) dir[2] = 1.0f;
    const CubeFace cf = cube_face(dir[0], dir[1], dir[2]);
    const float am = std::fabs(cf.ma);
    const float fs = 0.5f * (cf.sc / am + 1.0f), ft = 0.5f * (cf.tc / am + 1.0f);
    float res[4] = {0, 0, 0, 1};
    const float ref = a.compare && a.reference != nullptr
                          ? (kUnormDepth<F> ? std::clamp(a.reference[i], 0.0f, 1.0f) : a.reference[i])
                          : 0.0f;
    if (a.op == SampleOp::kGather) {
      // Gather on a cube: the 2 x 2 footprint of level 0 (edges included).
      const float x = std::clamp(fs * float(size), 0.0f, float(size)) - 0.5f;
      const float y = std::clamp(ft * float(size), 0.0f, float(size)) - 0.5f;
      const int32_t i0 = int32_t(std::floor(x)), j0 = int32_t(std::floor(y));
      const int32_t ti[4] = {i0, i0 + 1, i0 + 1, i0}, tj[4] = {j0 + 1, j0 + 1, j0, j0};
      float vals[4] = {};
      bool have[4];
      for (int k = 0; k < 4; ++k) {
        int f;
        int32_t ii, jj;
        float t4[4];
        have[k] = cube_texel(cf.face, ti[k], tj[k], size, &f, &ii, &jj);
        if (have[k]) {
          cube_texel_value<F>(c, 0, f, ii, jj, ref, t4);
          vals[k] = t4[c.compare ? 0 : a.component & 3];
        }
      }
      for (int k = 0; k < 4; ++k) {
        if (have[k]) continue;
        float sum = 0.0f;
        for (int m = 0; m < 4; ++m)
          if (m != k) sum += vals[m];
        vals[k] = sum * (1.0f / 3.0f);
      }
      for (int k = 0; k < 4; ++k) out[k * a.lanes + i] = vals[k];
      continue;
    }
    float lambda;
    if (a.op == SampleOp::kLod) {
      lambda = a.lod[i];
    } else {
      // d(s)/dx = 0.5 (dsc |ma| - sc d|ma|) / ma^2, and so on (Vulkan's
      // cube map derivatives), in face texels.
      auto face_d = [&](const float* dd, float out2[2]) {
        const CubeFace g = cube_face(dir[0], dir[1], dir[2]);
        float dsc, dtc, dma;
        switch (g.face) {
          case 0: dsc = -dd[2], dtc = -dd[1], dma = dd[0]; break;
          case 1: dsc = dd[2], dtc = -dd[1], dma = dd[0]; break;
          case 2: dsc = dd[0], dtc = dd[2], dma = dd[1]; break;
          case 3: dsc = dd[0], dtc = -dd[2], dma = dd[1]; break;
          case 4: dsc = dd[0], dtc = -dd[1], dma = dd[2]; break;
          default: dsc = -dd[0], dtc = -dd[1], dma = dd[2]; break;
        }
        const float dam = g.ma < 0 ? -dma : dma;
        const float m2 = g.ma * g.ma;
        out2[0] = 0.5f * (dsc * am - g.sc * dam) / m2 * float(size);
        out2[1] = 0.5f * (dtc * am - g.tc * dam) / m2 * float(size);
      };
      const float ddx[3] = {dx[0][lane], dx[1][lane], dx[2][lane]};
      const float ddy[3] = {dy[0][lane], dy[1][lane], dy[2][lane]};
      float gx[2], gy[2];
      face_d(ddx, gx);
      face_d(ddy, gy);
      const float rx2 = gx[0] * gx[0] + gx[1] * gx[1], ry2 = gy[0] * gy[0] + gy[1] * gy[1];
      lambda = 0.5f * log2_scalar(std::max(rx2, ry2));
      if (a.op == SampleOp::kBias) lambda += 0.0f;  // the bias joins below
    }
    float bias = a.op == SampleOp::kBias ? a.lod[i] : 0.0f;
    bias = std::clamp(s.lod_bias + bias, -16.0f, 16.0f);
    lambda = lambda + bias;
    if (std::isnan(lambda)) lambda = s.min_lod;
    lambda = std::clamp(std::clamp(lambda, s.min_lod, s.max_lod), -64.0f, 64.0f);
    const bool mag = lambda <= 0.0f;
    const bool lin = (mag ? s.mag_filter : s.min_filter) == Filter::kLinear;
    int hi = 0, lo = 0;
    float delta = 0.0f;
    if (s.mipmap_mode != MipmapMode::kNone && c.last_level > 0) {
      const float l = std::max(lambda, 0.0f);
      if (s.mipmap_mode == MipmapMode::kNearest) {
        hi = lo = std::clamp(int(std::ceil(l + 0.5f) - 1.0f), 0, c.last_level);
      } else {
        const float fl = std::floor(l);
        hi = std::min(int(fl), c.last_level);
        lo = std::min(hi + 1, c.last_level);
        delta = hi == c.last_level ? 0.0f : l - fl;
      }
    }
    cube_level<F>(c, hi, cf.face, fs, ft, lin, ref, res);
    if (delta != 0.0f) {
      float r2[4];
      cube_level<F>(c, lo, cf.face, fs, ft, lin, ref, r2);
      for (int k = 0; k < 4; ++k) res[k] = res[k] * (1.0f - delta) + r2[k] * delta;
    }
    if constexpr (kIsDepth<F>) res[1] = res[2] = 0.0f, res[3] = 1.0f;
    for (int k = 0; k < 4; ++k) out[k * a.lanes + i] = res[k];
  }
}

// ---- The kernels -----------------------------------------------------------------

template <Format F>
void sample_vector(Ctx& c, const SampleArgs& a, size_t first, float* out) {
  const D d;
  const DI di;
  const TextureBinding& t = *c.t;
  const SamplerDesc& s = *c.s;
  const size_t lanes = a.lanes;
  Rgba r;
  if (a.op == SampleOp::kFetch) {
    const VI x = hn::LoadU(di, a.icoord[0] + first), y = hn::LoadU(di, a.icoord[1] + first);
    const VI layer = a.icoord[2] != nullptr ? hn::LoadU(di, a.icoord[2] + first) : hn::Zero(di);
    const bool level_ok = a.level >= 0 && a.level <= c.last_level;
    const int32_t lv = level_ok ? a.level : 0;
    const VI w = hn::Set(di, c.width[lv]), h = hn::Set(di, c.height[lv]);
    const VI zero = hn::Zero(di);
    MI inside = hn::And(hn::AndNot(hn::Lt(x, zero), hn::Lt(x, w)), hn::AndNot(hn::Lt(y, zero), hn::Lt(y, h)));
    inside = hn::And(inside, hn::AndNot(hn::Lt(layer, zero), hn::Lt(layer, hn::Set(di, int32_t(t.layers)))));
    if (!level_ok) inside = hn::FirstN(di, 0);
    const VI xi = hn::IfThenElseZero(inside, x), yi = hn::IfThenElseZero(inside, y);
    const VI li = hn::IfThenElseZero(inside, layer);
    const VI off = hn::Add(hn::Add(hn::Set(di, c.offset[lv]), hn::Mul(li, hn::Set(di, c.layer_bytes))),
                           hn::Add(hn::Mul(yi, hn::Set(di, c.width[lv] * kBpp<F>)), hn::Mul(xi, hn::Set(di, kBpp<F>))));
    r = fetch<F>(c.base, off);
    c.texels += hn::Lanes(d);
    for (int k = 0; k < 4; ++k) r.c[k] = hn::IfThenElseZero(hn::RebindMask(d, inside), r.c[k]);
  } else {
    const VF u = hn::LoadU(d, a.coord[0] + first), v = hn::LoadU(d, a.coord[1] + first);
    VI layer_off = hn::Zero(di);
    if (t.layers > 1 && a.coord[2] != nullptr) {
      // The layer: round half to even, clamped (NaN reads layer 0).
      VF l = hn::LoadU(d, a.coord[2] + first);
      l = hn::IfThenZeroElse(hn::IsNaN(l), l);
      l = hn::Min(hn::Max(hn::Round(l), hn::Zero(d)), hn::Set(d, float(t.layers - 1)));
      layer_off = hn::Mul(hn::ConvertTo(di, l), hn::Set(di, c.layer_bytes));
    }
    VF ref = hn::Zero(d);
    if (c.compare) {
      ref = hn::LoadU(d, a.reference + first);
      if constexpr (kUnormDepth<F>) ref = hn::Min(hn::Max(ref, hn::Zero(d)), hn::Set(d, 1.0f));
    }
    if (a.op == SampleOp::kGather) {
      // The bilinear footprint of level 0, Vulkan's order: (i0, j1), (i1,
      // j1), (i1, j0), (i0, j0).
      const VI w = hn::Set(di, c.width[0]), h = hn::Set(di, c.height[0]);
      const VI row = hn::Set(di, c.width[0] * kBpp<F>);
      const VF x = hn::Sub(sanitize(hn::Mul(reduce(s.address_u, u), hn::ConvertTo(d, w))), hn::Set(d, 0.5f));
      const VF y = hn::Sub(sanitize(hn::Mul(reduce(s.address_v, v), hn::ConvertTo(d, h))), hn::Set(d, 0.5f));
      const VI i0 = hn::ConvertTo(di, hn::Floor(x)), j0 = hn::ConvertTo(di, hn::Floor(y));
      const MI none = hn::FirstN(di, 0);
      MI bi0 = none, bi1 = none, bj0 = none, bj1 = none;
      const VI one = hn::Set(di, 1);
      const VI ia = wrap(s.address_u, i0, w, &bi0), ib = wrap(s.address_u, hn::Add(i0, one), w, &bi1);
      const VI ja = wrap(s.address_v, j0, h, &bj0), jb = wrap(s.address_v, hn::Add(j0, one), h, &bj1);
      const int comp = c.compare ? 0 : a.component & 3;  // a comparison's result is in channel 0
      const VI lo = hn::Add(hn::Set(di, c.offset[0]), layer_off);
      r.c[0] = tap<F>(c, lo, row, ia, jb, hn::Or(bi0, bj1), ref).c[comp];
      r.c[1] = tap<F>(c, lo, row, ib, jb, hn::Or(bi1, bj1), ref).c[comp];
      r.c[2] = tap<F>(c, lo, row, ib, ja, hn::Or(bi1, bj0), ref).c[comp];
      r.c[3] = tap<F>(c, lo, row, ia, ja, hn::Or(bi0, bj0), ref).c[comp];
      c.texels += 4 * hn::Lanes(d);
    } else {
      VF dudx, dvdx, dudy, dvdy;
      if (a.op == SampleOp::kGrad) {
        dudx = hn::LoadU(d, a.grad[0] + first), dvdx = hn::LoadU(d, a.grad[1] + first);
        dudy = hn::LoadU(d, a.grad[3] + first), dvdy = hn::LoadU(d, a.grad[4] + first);
      } else {
        dudx = dfdx(u), dvdx = dfdx(v), dudy = dfdy(u), dvdy = dfdy(v);
      }
      Footprint fp;
      // Without mipmaps or anisotropy, and with one filter for both, lambda
      // changes nothing: skip it.
      const bool lod_matters = s.max_anisotropy > 1.0f || s.mag_filter != s.min_filter ||
                               (s.mipmap_mode != MipmapMode::kNone && c.last_level > 0);
      if (!lod_matters) {
        fp.lambda = hn::Zero(d);
        fp.probes = hn::Set(di, 1);
        fp.step_u = fp.step_v = hn::Zero(d);
      } else if (a.op == SampleOp::kLod) {
        fp.lambda = hn::LoadU(d, a.lod + first);
        fp.probes = hn::Set(di, 1);
        fp.step_u = fp.step_v = hn::Zero(d);
      } else {
        fp = footprint(c, dudx, dvdx, dudy, dvdy);
      }
      const VF shader_bias = a.op == SampleOp::kBias ? hn::LoadU(d, a.lod + first) : hn::Zero(d);
      const VF lambda = finish_lambda(s, fp.lambda, shader_bias);
      const LevelChoice ch = choose_levels(s, c.last_level, lambda);
      if (fp.max_probes <= 1) {
        r = filter_mips<F>(c, u, v, layer_off, ch, ref);
      } else {
        // ceil(eta) probes at (i / (N + 1) - 1/2) of the major axis'
        // derivative, i = 1 .. N, averaged; lanes with fewer probes skip
        // the rest.
        const VF nf = hn::ConvertTo(d, fp.probes);
        const VF inv_n1 = hn::Div(hn::Set(d, 1.0f), hn::Add(nf, hn::Set(d, 1.0f)));
        Rgba sum;
        for (int k = 0; k < 4; ++k) sum.c[k] = hn::Zero(d);
        for (int p = 1; p <= fp.max_probes; ++p) {
          const MF on = hn::RebindMask(d, hn::Not(hn::Gt(hn::Set(di, p), fp.probes)));
          const VF o = hn::Sub(hn::Mul(hn::Set(d, float(p)), inv_n1), hn::Set(d, 0.5f));
          const VF pu = hn::Add(u, hn::Mul(o, fp.step_u)), pv = hn::Add(v, hn::Mul(o, fp.step_v));
          const Rgba pr = filter_mips<F>(c, pu, pv, layer_off, ch, ref);
          for (int k = 0; k < 4; ++k) sum.c[k] = hn::Add(sum.c[k], hn::IfThenElseZero(on, pr.c[k]));
        }
        for (int k = 0; k < 4; ++k) r.c[k] = hn::Div(sum.c[k], nf);
      }
      if constexpr (kIsDepth<F>) {
        r.c[1] = r.c[2] = hn::Zero(d);
        r.c[3] = hn::Set(d, 1.0f);
      }
    }
  }
  for (int k = 0; k < 4; ++k) hn::StoreU(r.c[k], d, out + k * lanes + first);
}

// The common case straight through, without the level of detail: a 2D
// texture (or layer 0 of an array) of 8-bit RGBA read at level 0 with one
// filter, where lambda would change nothing (no mipmaps or a single level,
// no anisotropy, the min filter equal to the mag filter), and no border,
// colour key or comparison. Its results are sample_vector's exactly.
template <Format F>
constexpr bool kDirect = F == Format::kRGBA8_UNORM || F == Format::kBGRA8_UNORM || F == Format::kRGBA8_SRGB;

bool takes_direct(const TextureBinding& t, const SamplerBinding& sb, const SampleArgs& a) {
  return a.op != SampleOp::kGather && a.op != SampleOp::kFetch && t.type == TextureType::k2D &&
         (t.layers == 1 || a.coord[2] == nullptr) && (sb.direct & (kDirectNearest | kDirectLinear)) != 0 &&
         (t.levels == 1 || (sb.direct & kDirectAnyLevels) != 0);
}

template <Format F, bool kLinear>
void sample_direct(Ctx& c, const SampleArgs& a, float* out) {
  const D d;
  const DI di;
  const VI w = hn::Set(di, c.width[0]), h = hn::Set(di, c.height[0]), off = hn::Set(di, c.offset[0]);
  const MF lin = hn::FirstN(d, kLinear ? hn::Lanes(d) : 0);
  const size_t lanes = a.lanes;
  for (size_t first = 0; first < lanes; first += hn::Lanes(d)) {
    const VF u = hn::LoadU(d, a.coord[0] + first), v = hn::LoadU(d, a.coord[1] + first);
    const Rgba r = filter_at<F>(c, u, v, w, h, off, lin, kLinear, hn::Zero(d));
    for (int k = 0; k < 4; ++k) hn::StoreU(r.c[k], d, out + k * lanes + first);
  }
}

template <Format F>
void Sample(const TextureBinding& t, const SamplerBinding& sb, const SampleArgs& a, float* out) {
  const D d;
  static constexpr SamplerDesc kFetchSampler{};
  Ctx c;
  c.t = &t;
  c.s = sb.valid ? &sb.desc : &kFetchSampler;
  if (!sb.valid && a.op != SampleOp::kFetch) {
    for (size_t i = 0; i < 4 * size_t(a.lanes); ++i) out[i] = 0.0f;
    return;
  }
  c.base = t.level[0].data;
  c.width = t.level_width;
  c.height = t.level_height;
  c.offset = t.level_offset;
  c.layer_bytes = t.layer_bytes;
  c.last_level = int32_t(t.levels) - 1;
  if constexpr (kDirect<F>) {
    if (sb.valid && takes_direct(t, sb, a)) {
      if ((sb.direct & kDirectLinear) != 0) {
        sample_direct<F, true>(c, a, out);
      } else {
        sample_direct<F, false>(c, a, out);
      }
      *(a.texels != nullptr ? a.texels : &texel_counter()) += c.texels;
      return;
    }
  }
  c.compare = kIsDepth<F> && a.compare && c.s->compare_enable && a.reference != nullptr;
  if constexpr (kKeyable<F>) {
    if (c.s->color_key_enable) {
      const auto& k = c.s->color_key;
      c.keyed = true;
      c.key = F == Format::kBGRA8_UNORM ? int32_t(k[2]) | int32_t(k[1]) << 8 | int32_t(k[0]) << 16
                                        : int32_t(k[0]) | int32_t(k[1]) << 8 | int32_t(k[2]) << 16;
    }
  }
  for (int k = 0; k < 4; ++k) c.border[k] = hn::Set(d, c.s->border_color[k]);
  const size_t n = hn::Lanes(d);
  for (size_t first = 0; first < a.lanes; first += n) {
    if (t.type == TextureType::kCube && a.op != SampleOp::kFetch) {
      sample_cube<F>(c, a, first, out);
    } else {
      sample_vector<F>(c, a, first, out);
    }
  }
  *(a.texels != nullptr ? a.texels : &texel_counter()) += c.texels;
}

void SampleEmpty(const TextureBinding&, const SamplerBinding&, const SampleArgs& a, float* out) {
  for (size_t i = 0; i < 4 * size_t(a.lanes); ++i) out[i] = 0.0f;
}

SampleFn SampleFor(Format f) {
  switch (f) {
    case Format::kR8_UNORM: return &Sample<Format::kR8_UNORM>;
    case Format::kRGBA8_UNORM: return &Sample<Format::kRGBA8_UNORM>;
    case Format::kRGBA32_FLOAT: return &Sample<Format::kRGBA32_FLOAT>;
    case Format::kD32_FLOAT: return &Sample<Format::kD32_FLOAT>;
    case Format::kD24_UNORM_S8_UINT: return &Sample<Format::kD24_UNORM_S8_UINT>;
    case Format::kBGRA8_UNORM: return &Sample<Format::kBGRA8_UNORM>;
    case Format::kRGBA8_SRGB: return &Sample<Format::kRGBA8_SRGB>;
    case Format::kRGB565_UNORM: return &Sample<Format::kRGB565_UNORM>;
    case Format::kRG8_UNORM: return &Sample<Format::kRG8_UNORM>;
    case Format::kRGBA16_FLOAT: return &Sample<Format::kRGBA16_FLOAT>;
    case Format::kD16_UNORM: return &Sample<Format::kD16_UNORM>;
    case Format::kD32_FLOAT_S8_UINT: return &Sample<Format::kD32_FLOAT_S8_UINT>;
    default: return nullptr;
  }
}
// This target's kernels, for the dispatch below.
struct TargetSampling {
  SampleFn (*for_format)(Format);
  SampleFn empty;
  uint32_t lanes;
};
TargetSampling Kernels() { return {&SampleFor, &SampleEmpty, uint32_t(hn::Lanes(D()))}; }

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

void fill_level_tables(TextureBinding& b) {
  for (uint32_t l = 0; l < 16; ++l) {
    const uint32_t k = l < b.levels ? l : 0;
    b.level_width[l] = int32_t(b.level[k].width);
    b.level_height[l] = int32_t(b.level[k].height);
    b.level_offset[l] = int32_t(b.level[k].data - b.level[0].data);
  }
  b.layer_bytes = int32_t(b.level[0].layer_bytes);
  auto is_pow2 = [](uint32_t n) { return n != 0 && (n & (n - 1)) == 0; };
  b.pow2 = b.levels > 0 && is_pow2(b.level[0].width) && is_pow2(b.level[0].height);
  const bool plain = b.type == TextureType::k2D && b.levels > 0;
  b.direct = !plain                                ? 0
             : b.format == Format::kRGBA8_UNORM ? 1
             : b.format == Format::kBGRA8_UNORM ? 2
                                                : 0;
}

uint64_t take_texel_count() {
  const uint64_t n = t_texels_sampled;
  t_texels_sampled = 0;
  return n;
}

uint8_t direct_modes(const SamplerDesc& s) {
  if (s.max_anisotropy > 1.0f || s.mag_filter != s.min_filter || s.color_key_enable ||
      s.address_u == AddressMode::kClampToBorder || s.address_v == AddressMode::kClampToBorder)
    return 0;
  const uint8_t filter = s.min_filter == Filter::kLinear ? kDirectLinear : kDirectNearest;
  const bool trilinear = filter == kDirectLinear && s.mipmap_mode == MipmapMode::kLinear;
  return uint8_t(filter | (s.mipmap_mode == MipmapMode::kNone ? kDirectAnyLevels : 0) |
                 (trilinear ? kDirectTrilinear : 0));
}

namespace {
// The kernels of a Highway target bit; nothing when it was not compiled.
struct Sampling {
  SampleFn (*for_format)(Format) = nullptr;
  SampleFn empty = nullptr;
  uint32_t lanes = 0;
};
template <class T>
Sampling from(T k) {
  return {k.for_format, k.empty, k.lanes};
}
Sampling sampling_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return from(N_AVX3::Kernels());
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return from(N_AVX2::Kernels());
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return from(N_SSE4::Kernels());
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return from(N_SSSE3::Kernels());
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return from(N_NEON::Kernels());
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return from(N_EMU128::Kernels());
#endif
    default: return {};
  }
}
}  // namespace

SampleFn sample_fn_for(int64_t target, Format f) {
  const Sampling k = sampling_for(target);
  return k.for_format != nullptr ? k.for_format(f) : nullptr;
}
SampleFn empty_sample_fn(int64_t target) { return sampling_for(target).empty; }
uint32_t sample_lanes_for(int64_t target) { return sampling_for(target).lanes; }

}  // namespace tessera::detail
#endif
