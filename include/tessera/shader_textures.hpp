// Texture sampling from a shader: sample (implicit level of detail from
// the quad's derivatives), sample_lod, sample_bias, sample_grad,
// sample_compare, gather, texel_fetch and texture_size, each one call of
// the bound texture's kernel (src/texture) for all lanes, or inline for
// the commonest 8-bit cases. detail_tex holds the level-of-detail steps
// the kernels share. Read once per SIMD target, through tessera/shader.hpp.

#if defined(TESSERA_SHADER_TEXTURES_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_SHADER_TEXTURES_HPP_TARGET_
#undef TESSERA_SHADER_TEXTURES_HPP_TARGET_
#else
#define TESSERA_SHADER_TEXTURES_HPP_TARGET_
#endif

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/texel_ops.hpp"
#include "tessera/shader_builtins.hpp"
#include "tessera/shader_features.hpp"
#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// A bound texture and a bound sampler, as FragmentIn gives them
// (DrawDesc::textures[i] and ::samplers[i]); the filtering is SamplerDesc's
// (types.hpp). Each function samples all lanes in one call of the
// texture's kernel (src/texture); implicit levels of detail come from the
// 2 x 2 quads' differences, as dFdx and dFdy give them.
using TextureRef = tessera::detail::TextureBinding;
using SamplerRef = tessera::detail::SamplerBinding;

namespace detail_tex {
template <class D>
struct Call {
  static constexpr size_t kMax = 16;
  HWY_ALIGN float c[3][kMax];
  HWY_ALIGN float extra[6][kMax];
  HWY_ALIGN float reference[kMax];
  HWY_ALIGN float out[4 * kMax];
  tessera::detail::SampleArgs args;
  uint64_t* texels = nullptr;
  void coords(const Float<D>* v, int n) {
    for (int i = 0; i < n; ++i) {
      hn::Store(v[i].v, D(), c[i]);
      args.coord[i] = c[i];
    }
  }
  void extra_at(int slot, Float<D> v) { hn::Store(v.v, D(), extra[slot]); }
  Vec4<D> run(const TextureRef& t, const SamplerRef& s) {
    const D d;
    args.lanes = uint32_t(hn::Lanes(d));
    args.texels = texels;
    t.sample(t, s, args, out);
    const size_t n = hn::Lanes(d);
    return Vec4<D>(Float<D>(hn::Load(d, out)), Float<D>(hn::Load(d, out + n)), Float<D>(hn::Load(d, out + 2 * n)),
                   Float<D>(hn::Load(d, out + 3 * n)));
  }
};

// The level of detail, shared by the sampling kernels (src/texture) and
// the inline trilinear path below, so that both give the same bits.
namespace tx = tessera::detail::HWY_NAMESPACE::texel;

// The squared lengths of the pixel's footprint along x and y, in level-0
// texels of a width x height texture (Vulkan's rho_x^2 and rho_y^2).
HWY_INLINE void footprint_lengths(int32_t width, int32_t height, tx::VF dudx, tx::VF dvdx, tx::VF dudy, tx::VF dvdy,
                                  tx::VF* rx2, tx::VF* ry2) {
  const tx::D d;
  const tx::VF wf = hn::Set(d, float(width)), hf = hn::Set(d, float(height));
  const tx::VF ax = hn::Mul(dudx, wf), bx = hn::Mul(dvdx, hf);
  const tx::VF ay = hn::Mul(dudy, wf), by = hn::Mul(dvdy, hf);
  *rx2 = hn::Add(hn::Mul(ax, ax), hn::Mul(bx, bx));
  *ry2 = hn::Add(hn::Mul(ay, ay), hn::Mul(by, by));
}

// Isotropic lambda = log2(max(rho_x, rho_y)), as half the log of the
// larger square.
HWY_INLINE tx::VF isotropic_lambda(tx::VF rx2, tx::VF ry2) {
  const tx::D d;
  return hn::Mul(hn::Set(d, 0.5f), log2(Float<tx::D>(hn::Max(rx2, ry2))).v);
}

// lambda' = lambda + clamp(sampler bias + shader bias, -16, 16), then
// clamped to [min_lod, max_lod]; NaN becomes min_lod.
HWY_INLINE tx::VF finish_lambda(const SamplerDesc& s, tx::VF lambda, tx::VF shader_bias) {
  const tx::D d;
  const tx::VF bias = hn::Min(hn::Max(hn::Add(hn::Set(d, s.lod_bias), shader_bias), hn::Set(d, -16.0f)),
                              hn::Set(d, 16.0f));
  tx::VF l = hn::Add(lambda, bias);
  l = hn::IfThenElse(hn::IsNaN(l), hn::Set(d, s.min_lod), l);
  l = hn::Min(hn::Max(l, hn::Set(d, s.min_lod)), hn::Set(d, s.max_lod));
  return hn::Min(hn::Max(l, hn::Set(d, -64.0f)), hn::Set(d, 64.0f));
}

// Which levels and filters each lane uses at level of detail lambda.
struct LevelChoice {
  tx::VI hi, lo;   // level(s)
  tx::VF delta;    // weight of lo (mip linear)
  tx::MF lin;      // bilinear within a level
  bool blend;      // some lane blends two levels
  // Every lane's hi (lo) is hi0 (lo0): their sizes need no lookup.
  bool hi_uniform = true, lo_uniform = true;
  int32_t hi0 = 0, lo0 = 0;
  void find_uniform() {
    const tx::DI di;
    hi0 = hn::GetLane(hi), lo0 = hn::GetLane(lo);
    hi_uniform = hn::AllTrue(di, hn::Eq(hi, hn::Set(di, hi0)));
    lo_uniform = hn::AllTrue(di, hn::Eq(lo, hn::Set(di, lo0)));
  }
};
// last_level: the texture's levels - 1.
HWY_INLINE LevelChoice choose_levels(const SamplerDesc& s, int32_t last_level, tx::VF lambda) {
  const tx::D d;
  const tx::DI di;
  const tx::VF zero = hn::Zero(d);
  const tx::MF mag = hn::Le(lambda, zero);
  const tx::MF min_lin = s.min_filter == Filter::kLinear ? hn::Not(mag) : hn::FirstN(d, 0);
  const tx::MF mag_lin = s.mag_filter == Filter::kLinear ? mag : hn::FirstN(d, 0);
  LevelChoice ch;
  ch.lin = hn::Or(min_lin, mag_lin);
  ch.hi = ch.lo = hn::Zero(di);
  ch.delta = zero;
  ch.blend = false;
  const tx::VI last = hn::Set(di, last_level);
  if (s.mipmap_mode == MipmapMode::kNone || last_level == 0) return ch;
  const tx::VF l = hn::Max(lambda, zero);  // magnified lanes: level 0
  if (s.mipmap_mode == MipmapMode::kNearest) {
    // ceil(lambda + 0.5) - 1: the nearest level, halves rounding down.
    const tx::VF dn = hn::Sub(hn::Ceil(hn::Add(l, hn::Set(d, 0.5f))), hn::Set(d, 1.0f));
    ch.hi = ch.lo = hn::Min(hn::Max(hn::ConvertTo(di, dn), hn::Zero(di)), last);
    ch.find_uniform();
    return ch;
  }
  const tx::VF fl = hn::Floor(l);
  ch.hi = hn::Min(hn::ConvertTo(di, fl), last);
  ch.lo = hn::Min(hn::Add(ch.hi, hn::Set(di, 1)), last);
  ch.delta = hn::IfThenZeroElse(hn::RebindMask(d, hn::Eq(ch.hi, last)), hn::Sub(l, fl));
  ch.blend = !hn::AllTrue(d, hn::Eq(ch.delta, zero));
  ch.find_uniform();
  return ch;
}

// (1 - delta) of the upper level plus delta of the lower.
HWY_INLINE void mix_levels(tx::Rgba& r, const tx::Rgba& lo, tx::VF delta) {
  const tx::VF nd = hn::Sub(hn::Set(tx::D(), 1.0f), delta);
  for (int k = 0; k < 4; ++k) r.c[k] = hn::Add(hn::Mul(r.c[k], nd), hn::Mul(lo.c[k], delta));
}

// What the inline path reads (TextureBinding::direct): 8-bit RGBA words
// (RGBA8, BGRA8 read as RGBA and swapped by the caller), RGBA8_SRGB, or
// float texels.
enum class InlineTexels { kWords = 1, kSrgb = 3, kFloat = 4, kHalf = 5 };

// Filtering without the kernel (SamplerBinding::direct != 0: no
// anisotropy, border or key; any min, mag and mipmap filters) on a 2D
// texture the inline path reads, at the implicit level of detail or at
// *lod: the kernel's path for that case, operation for operation
// (sampler.cpp). Not inlined into the fragment kernels: one copy per
// target and translation unit instead of one per kernel kept the shader
// builds about 20% shorter, at no measured cost (its arguments and result
// stay in registers).
template <InlineTexels kTexels>
HWY_NOINLINE TESSERA_KERNEL_ALIGN tx::Rgba sample_levels(const TextureRef& t, const SamplerDesc& s, tx::VF u,
                                                         tx::VF v, const tx::VF* lod, uint64_t& texels) {
  const tx::D d;
  // As the kernel: where lambda decides nothing (one filter for both
  // sides, and no mipmaps to choose from), it is not worked out.
  const bool lod_matters = s.mag_filter != s.min_filter || (s.mipmap_mode != MipmapMode::kNone && t.levels > 1);
  tx::VF raw = hn::Zero(d);
  if (lod != nullptr) {
    raw = *lod;
  } else if (lod_matters) {
    const tx::VF dudx = dFdx(Float<tx::D>(u)).v, dvdx = dFdx(Float<tx::D>(v)).v;
    const tx::VF dudy = dFdy(Float<tx::D>(u)).v, dvdy = dFdy(Float<tx::D>(v)).v;
    tx::VF rx2, ry2;
    footprint_lengths(t.level_width[0], t.level_height[0], dudx, dvdx, dudy, dvdy, &rx2, &ry2);
    raw = isotropic_lambda(rx2, ry2);
  }
  const LevelChoice ch = choose_levels(s, int32_t(t.levels) - 1, finish_lambda(s, raw, hn::Zero(d)));
  auto level = [&](tx::VI lv, bool uniform, int32_t lv0) {
    tx::VI w, h, off;
    tx::level_sizes(t.level_width, t.level_height, t.level_offset, lv, uniform, lv0, &w, &h, &off);
    const uint8_t* base = t.level[0].data;
    if constexpr (kTexels == InlineTexels::kFloat || kTexels == InlineTexels::kHalf) {
      return tx::filter_floats<kTexels == InlineTexels::kHalf>(base, s.address_u, s.address_v, t.pow2, u, v, w, h,
                                                               off, ch.lin, texels);
    } else {
      return tx::filter_words<kTexels == InlineTexels::kSrgb>(base, s.address_u, s.address_v, t.pow2, u, v, w, h,
                                                              off, ch.lin, texels);
    }
  };
  tx::Rgba r = level(ch.hi, ch.hi_uniform, ch.hi0);
  if (ch.blend) mix_levels(r, level(ch.lo, ch.lo_uniform, ch.lo0), ch.delta);
  return r;
}

// sample_levels for the texture's kind; BGRA8 swapped back to RGBA.
HWY_INLINE tx::Rgba sample_inline(const TextureRef& t, const SamplerDesc& s, tx::VF u, tx::VF v, const tx::VF* lod) {
  uint64_t& texels = tessera::detail::t_texels_sampled;
  switch (t.direct) {
    case 3: return sample_levels<InlineTexels::kSrgb>(t, s, u, v, lod, texels);
    case 4: return sample_levels<InlineTexels::kFloat>(t, s, u, v, lod, texels);
    case 5: return sample_levels<InlineTexels::kHalf>(t, s, u, v, lod, texels);
    default: break;
  }
  tx::Rgba r = sample_levels<InlineTexels::kWords>(t, s, u, v, lod, texels);
  if (t.direct == 2) std::swap(r.c[0], r.c[2]);  // BGRA8
  return r;
}
}  // namespace detail_tex

// Coordinates: Vec2 (u, v) for 2D textures; Vec3 for 2D arrays (u, v,
// layer) and cubes (a direction).
template <class D, class V>
Vec4<D> sample_impl(const TextureRef& t, const SamplerRef& s, const V& coord, tessera::detail::SampleOp op,
                    const Float<D>* lod, const std::type_identity_t<V>* ddx, const std::type_identity_t<V>* ddy,
                    const Float<D>* reference) {
  detail_tex::Call<D> call;
  constexpr int n = V::kComponents;
  Float<D> cs[3];
  for (int i = 0; i < n; ++i) cs[i] = coord[i];
  call.coords(cs, n);
  call.args.op = op;
  if (lod != nullptr) {
    call.extra_at(0, *lod);
    call.args.lod = call.extra[0];
  }
  if (ddx != nullptr) {
    for (int i = 0; i < n; ++i) {
      call.extra_at(i, (*ddx)[i]);
      call.extra_at(3 + i, (*ddy)[i]);
    }
    for (int i = 0; i < 6; ++i) call.args.grad[i] = call.extra[i];
  }
  if (reference != nullptr) {
    hn::Store(reference->v, D(), call.reference);
    call.args.reference = call.reference;
    call.args.compare = true;
  }
  return call.run(t, s);
}

// The texture at coord, its level of detail from the quad's derivatives.
template <class D>
Vec4<D> sample(const TextureRef& t, const SamplerRef& s, const Vec2<D>& uv) {
  // 8-bit RGBA at level 0 with one filter, or trilinear on its mipmaps
  // (SamplerBinding::direct; sRGB trilinear too), is read here inline,
  // without the kernel's call: the same operations, so the same bits.
  if constexpr (std::is_same_v<D, Lanes>) {
    namespace tx = tessera::detail::HWY_NAMESPACE::texel;
    const uint8_t sd = s.direct;
    if (t.direct != 0 && t.direct < 3 &&
        (sd & (tessera::detail::kDirectNearest | tessera::detail::kDirectLinear)) != 0 &&
        (t.levels == 1 || (sd & tessera::detail::kDirectAnyLevels) != 0)) {
      const auto au = s.desc.address_u, av = s.desc.address_v;
      uint64_t& texels = tessera::detail::t_texels_sampled;
      tx::Rgba r = (sd & tessera::detail::kDirectLinear) != 0
                       ? tx::sample_direct<false, true>(t, au, av, uv.x.v, uv.y.v, texels)
                       : tx::sample_direct<false, false>(t, au, av, uv.x.v, uv.y.v, texels);
      if (t.direct == 2) std::swap(r.c[0], r.c[2]);  // BGRA8
      return Vec4<D>(Float<D>(r.c[0]), Float<D>(r.c[1]), Float<D>(r.c[2]), Float<D>(r.c[3]));
    }
    if (t.direct != 0 && sd != 0) {
      const tx::Rgba r = detail_tex::sample_inline(t, s.desc, uv.x.v, uv.y.v, nullptr);
      return Vec4<D>(Float<D>(r.c[0]), Float<D>(r.c[1]), Float<D>(r.c[2]), Float<D>(r.c[3]));
    }
  }
  return sample_impl<D>(t, s, uv, tessera::detail::SampleOp::kImplicit, nullptr, nullptr, nullptr, nullptr);
}
template <class D>
Vec4<D> sample(const TextureRef& t, const SamplerRef& s, const Vec3<D>& uvw) {
  return sample_impl<D>(t, s, uvw, tessera::detail::SampleOp::kImplicit, nullptr, nullptr, nullptr, nullptr);
}
// At an explicit level of detail (lambda before the sampler's bias and
// clamps); inline on the textures and samplers sample() reads inline.
template <class D, class V>
Vec4<D> sample_lod(const TextureRef& t, const SamplerRef& s, const V& coord, Float<D> lod) {
  if constexpr (std::is_same_v<D, Lanes> && std::is_same_v<V, Vec2<D>>) {
    if (t.direct != 0 && s.direct != 0) {
      const auto r = detail_tex::sample_inline(t, s.desc, coord.x.v, coord.y.v, &lod.v);
      return Vec4<D>(Float<D>(r.c[0]), Float<D>(r.c[1]), Float<D>(r.c[2]), Float<D>(r.c[3]));
    }
  }
  return sample_impl<D>(t, s, coord, tessera::detail::SampleOp::kLod, &lod, nullptr, nullptr, nullptr);
}
// The implicit level of detail plus a bias.
template <class D, class V>
Vec4<D> sample_bias(const TextureRef& t, const SamplerRef& s, const V& coord, Float<D> bias) {
  return sample_impl<D>(t, s, coord, tessera::detail::SampleOp::kBias, &bias, nullptr, nullptr, nullptr);
}
// With the derivatives given (per pixel, of coord along x and y).
template <class D, class V>
Vec4<D> sample_grad(const TextureRef& t, const SamplerRef& s, const V& coord, const V& ddx, const V& ddy) {
  return sample_impl<D>(t, s, coord, tessera::detail::SampleOp::kGrad, nullptr, &ddx, &ddy, nullptr);
}
// Depth textures with a compare sampler: the filtered fraction of texels
// for which `reference OP depth` holds (2 x 2 PCF with linear filtering).
template <class D, class V>
Float<D> sample_compare(const TextureRef& t, const SamplerRef& s, const V& coord, Float<D> reference) {
  return sample_impl<D>(t, s, coord, tessera::detail::SampleOp::kImplicit, nullptr, nullptr, nullptr, &reference).x;
}
template <class D, class V>
Float<D> sample_compare_lod(const TextureRef& t, const SamplerRef& s, const V& coord, Float<D> reference,
                            Float<D> lod) {
  return sample_impl<D>(t, s, coord, tessera::detail::SampleOp::kLod, &lod, nullptr, nullptr, &reference).x;
}
// Component `component` of the four texels a bilinear sample of level 0
// would read, in Vulkan's order: (i0, j1), (i1, j1), (i1, j0), (i0, j0).
template <class D, class V>
Vec4<D> gather(const TextureRef& t, const SamplerRef& s, const V& coord, int component = 0) {
  detail_tex::Call<D> call;
  constexpr int n = V::kComponents;
  Float<D> cs[3];
  for (int i = 0; i < n; ++i) cs[i] = coord[i];
  call.coords(cs, n);
  call.args.op = tessera::detail::SampleOp::kGather;
  call.args.component = uint8_t(component & 3);
  return call.run(t, s);
}
// Texel (x, y) of `layer` at `level`, unfiltered; outside the texture: zero.
template <class D>
Vec4<D> texel_fetch(const TextureRef& t, Int<D> x, Int<D> y, int level = 0, Int<D> layer = Int<D>(0)) {
  detail_tex::Call<D> call;
  const hn::RebindToSigned<D> di;
  HWY_ALIGN int32_t ix[16], iy[16], il[16];
  hn::Store(x.v, di, ix);
  hn::Store(y.v, di, iy);
  hn::Store(layer.v, di, il);
  call.args.op = tessera::detail::SampleOp::kFetch;
  call.args.icoord[0] = ix, call.args.icoord[1] = iy, call.args.icoord[2] = il;
  call.args.level = level;
  static const SamplerRef kNone{};
  return call.run(t, kNone);
}
// Size of a level, its count of layers, and of levels (0 for an empty slot).
struct TextureSize {
  uint32_t width = 0, height = 0, layers = 0;
};
inline TextureSize texture_size(const TextureRef& t, uint32_t level = 0) {
  if (level >= t.levels) return {};
  return {t.level[level].width, t.level[level].height, t.layers};
}
inline uint32_t texture_levels(const TextureRef& t) { return t.levels; }

}  // namespace tessera::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_SHADER_TEXTURES_HPP_TARGET_
