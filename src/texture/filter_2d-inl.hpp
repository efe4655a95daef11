// Texture sampling, the 2D filters: nearest and bilinear at (u, v) on one
// level per lane (filter_at, addressing through texel_ops.hpp's axis), on
// each lane's own level (filter_level), and across the one or two levels
// around lambda (filter_mips). Gives RGBA per lane to sample_2d-inl.hpp's
// kernels. Per SIMD target; a part of sampler.cpp's translation unit.

#if defined(TESSERA_TEXTURE_FILTER_2D_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_TEXTURE_FILTER_2D_INL_HPP_
#undef TESSERA_TEXTURE_FILTER_2D_INL_HPP_
#else
#define TESSERA_TEXTURE_FILTER_2D_INL_HPP_
#endif

#include <hwy/highway.h>

#include "tessera/shader.hpp"
#include "texture/texel_read-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sl = tessera::HWY_NAMESPACE;

using sl::detail_tex::LevelChoice;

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
  // Nearest lanes take t00 itself (a = b = 0 gives it too, except where a
  // texel is infinite or NaN).
  return texel::mix_bilinear(t00, t10, t01, t11, a, b, lin);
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

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_TEXTURE_FILTER_2D_INL_HPP_
