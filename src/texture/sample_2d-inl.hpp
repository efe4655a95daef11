// Texture sampling of 2D textures and arrays, one vector of lanes at a
// time: texel_fetch, gather's 2 x 2 footprint, and filtered samples
// (implicit, biased or explicit LOD, or gradients) with anisotropic probes;
// and the direct path for 8-bit RGBA at level 0 with one filter. Per SIMD
// target; a part of sampler.cpp's translation unit, whose Sample calls them.

#if defined(TESSERA_TEXTURE_SAMPLE_2D_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_TEXTURE_SAMPLE_2D_INL_HPP_
#undef TESSERA_TEXTURE_SAMPLE_2D_INL_HPP_
#else
#define TESSERA_TEXTURE_SAMPLE_2D_INL_HPP_
#endif

#include <hwy/highway.h>

#include "tessera/shader.hpp"
#include "texture/filter_2d-inl.hpp"
#include "texture/level_of_detail-inl.hpp"
#include "texture/texel_read-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sl = tessera::HWY_NAMESPACE;

using texel::reduce;
using texel::sanitize;
using texel::wrap;
using sl::detail_tex::choose_levels;
using sl::detail_tex::finish_lambda;

// Lanes first .. first + one vector of a 2D or array texture's call, into
// out's four channel planes of a.lanes floats.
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

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_TEXTURE_SAMPLE_2D_INL_HPP_
