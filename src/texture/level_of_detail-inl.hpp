// Texture sampling, the level of detail of a 2D sample: lambda from the
// derivatives of (u, v) in level-0 texels and, under anisotropic filtering,
// the probe count and step along the major axis (Footprint). The bias,
// clamps and level choice that follow are the shading language's
// (detail_tex), shared with its inline path. Per SIMD target; a part of
// sampler.cpp's translation unit, used by the 2D and cube kernels.

#if defined(TESSERA_TEXTURE_LEVEL_OF_DETAIL_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_TEXTURE_LEVEL_OF_DETAIL_INL_HPP_
#undef TESSERA_TEXTURE_LEVEL_OF_DETAIL_INL_HPP_
#else
#define TESSERA_TEXTURE_LEVEL_OF_DETAIL_INL_HPP_
#endif

#include <hwy/highway.h>

#include <algorithm>

#include "tessera/shader.hpp"
#include "texture/texel_read-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace sl = tessera::HWY_NAMESPACE;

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

// The quad's screen-space derivatives, the shading language's own.
HWY_INLINE VF dfdx(VF v) { return sl::dFdx(sl::Float<D>(v)).v; }
HWY_INLINE VF dfdy(VF v) { return sl::dFdy(sl::Float<D>(v)).v; }

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_TEXTURE_LEVEL_OF_DETAIL_INL_HPP_
