// GLSL's built-in functions on shader lanes: min, max, clamp, mix, step,
// select, dot, cross, normalize, reflect; exp2, log2, pow, exp, log, sin
// and cos (the project's own, the same bits on every target); dFdx and
// dFdy across 2 x 2 quads. Read once per SIMD target, through
// tessera/shader.hpp.

#if defined(TESSERA_SHADER_BUILTINS_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_SHADER_BUILTINS_HPP_TARGET_
#undef TESSERA_SHADER_BUILTINS_HPP_TARGET_
#else
#define TESSERA_SHADER_BUILTINS_HPP_TARGET_
#endif

#include <cmath>

#include <hwy/highway.h>

#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

template <class D>
Float<D> min(Float<D> a, Float<D> b) {
  return hn::Min(a.v, b.v);
}
template <class D>
Float<D> max(Float<D> a, Float<D> b) {
  return hn::Max(a.v, b.v);
}
template <class D>
Float<D> clamp(Float<D> x, Float<D> lo, Float<D> hi) {
  return min(max(x, lo), hi);
}
template <class D>
Float<D> saturate(Float<D> x) {
  return clamp(x, Float<D>(0.0f), Float<D>(1.0f));
}
template <class D>
Float<D> abs(Float<D> a) {
  return hn::Abs(a.v);
}
template <class D>
Float<D> floor(Float<D> a) {
  return hn::Floor(a.v);
}
template <class D>
Float<D> fract(Float<D> a) {
  return a - floor(a);
}
template <class D>
Float<D> sqrt(Float<D> a) {
  return hn::Sqrt(a.v);  // exact IEEE square root on every target
}
template <class D>
Float<D> inversesqrt(Float<D> a) {
  return Float<D>(1.0f) / sqrt(a);  // never the approximate rsqrt
}
template <class D>
Float<D> mix(Float<D> a, Float<D> b, Float<D> t) {
  return a + (b - a) * t;
}
template <class D>
Float<D> step(Float<D> edge, Float<D> x) {
  return hn::IfThenElseZero(hn::Ge(x.v, edge.v), hn::Set(D(), 1.0f));
}
template <class D>
Float<D> smoothstep(Float<D> e0, Float<D> e1, Float<D> x) {
  Float<D> t = saturate((x - e0) / (e1 - e0));
  return t * t * (Float<D>(3.0f) - Float<D>(2.0f) * t);
}
template <class D>
Float<D> select(Mask<D> m, Float<D> yes, Float<D> no) {
  return hn::IfThenElse(m.m, yes.v, no.v);
}
template <class D, VecType V>
V select(Mask<D> m, const V& yes, const V& no) {
  V r;
  for (int i = 0; i < V::kComponents; ++i) r[i] = select(m, yes[i], no[i]);
  return r;
}
template <VecType V>
V min(const V& a, const V& b) {
  return zip(a, b, [](auto p, auto q) { return min(p, q); });
}
template <VecType V>
V max(const V& a, const V& b) {
  return zip(a, b, [](auto p, auto q) { return max(p, q); });
}
template <VecType V, class F>
V clamp(const V& x, F lo, F hi) {
  return map(x, [&](auto p) { return clamp(p, decltype(p)(lo), decltype(p)(hi)); });
}
template <VecType V>
V saturate(const V& x) {
  return map(x, [](auto p) { return saturate(p); });
}
template <VecType V>
V abs(const V& x) {
  return map(x, [](auto p) { return abs(p); });
}
template <VecType V>
V floor(const V& x) {
  return map(x, [](auto p) { return floor(p); });
}
template <VecType V>
V fract(const V& x) {
  return map(x, [](auto p) { return fract(p); });
}
template <VecType V, class T>
V mix(const V& a, const V& b, const T& t) {
  if constexpr (VecType<T>) {
    V r;
    for (int i = 0; i < V::kComponents; ++i) r[i] = mix(a[i], b[i], t[i]);
    return r;
  } else {
    return zip(a, b, [&](auto p, auto q) { return mix(p, q, decltype(p)(t)); });
  }
}
template <VecType V>
auto dot(const V& a, const V& b) {
  auto s = a[0] * b[0];
  for (int i = 1; i < V::kComponents; ++i) s = s + a[i] * b[i];
  return s;
}
template <class D>
Vec3<D> cross(const Vec3<D>& a, const Vec3<D>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <VecType V>
auto length(const V& a) {
  return sqrt(dot(a, a));
}
template <VecType V>
V normalize(const V& a) {
  return a * inversesqrt(dot(a, a));
}
template <VecType V>
V reflect(const V& i, const V& n) {
  return i - n * (decltype(i.x)(2.0f) * dot(n, i));
}

// exp2, log2, pow, sin and cos: the project's own, from + - * / and
// bit operations only, so every target and machine gives the same bits.
// Relative error below 2e-7 on the ranges that matter for shading.
template <class D>
Float<D> exp2(Float<D> x) {
  const D d;
  const hn::RebindToSigned<D> di;
  Float<D> xc = clamp(x, Float<D>(-126.0f), Float<D>(126.0f));
  Float<D> n = floor(xc);
  // 2^f = e^(f ln 2) for f in [0, 1): Taylor series to degree 8 (error < 1e-7).
  Float<D> g = (xc - n) * Float<D>(0.69314718055994531f);
  Float<D> p(1.0f / 40320.0f);
  p = p * g + Float<D>(1.0f / 5040.0f);
  p = p * g + Float<D>(1.0f / 720.0f);
  p = p * g + Float<D>(1.0f / 120.0f);
  p = p * g + Float<D>(1.0f / 24.0f);
  p = p * g + Float<D>(1.0f / 6.0f);
  p = p * g + Float<D>(0.5f);
  p = p * g + Float<D>(1.0f);
  p = p * g + Float<D>(1.0f);
  auto bits = hn::ShiftLeft<23>(hn::Add(hn::ConvertTo(di, n.v), hn::Set(di, 127)));
  Float<D> scale(hn::BitCast(d, bits));
  Float<D> r = p * scale;
  r = select(Mask<D>{hn::Gt(x.v, hn::Set(d, 126.0f))}, Float<D>(HUGE_VALF), r);
  r = select(Mask<D>{hn::Lt(x.v, hn::Set(d, -126.0f))}, Float<D>(0.0f), r);
  return select(Mask<D>{hn::IsNaN(x.v)}, x, r);
}

template <class D>
Float<D> log2(Float<D> x) {
  const D d;
  const hn::RebindToSigned<D> di;
  auto bits = hn::BitCast(di, x.v);
  auto e = hn::Sub(hn::ShiftRight<23>(hn::And(bits, hn::Set(di, 0x7F800000))), hn::Set(di, 127));
  Float<D> m(hn::BitCast(d, hn::Or(hn::And(bits, hn::Set(di, 0x007FFFFF)), hn::Set(di, 0x3F800000))));
  // Bring m into [sqrt(1/2), sqrt(2)) so t = (m - 1) / (m + 1) stays below 0.172.
  Mask<D> big = m > Float<D>(1.41421356f);
  m = select(big, m * Float<D>(0.5f), m);
  Float<D> ef(hn::ConvertTo(d, e));
  ef = select(big, ef + Float<D>(1.0f), ef);
  Float<D> t = (m - Float<D>(1.0f)) / (m + Float<D>(1.0f));
  Float<D> t2 = t * t;
  // ln m = 2 (t + t^3/3 + t^5/5 + t^7/7 + t^9/9)
  Float<D> p(1.0f / 9.0f);
  p = p * t2 + Float<D>(1.0f / 7.0f);
  p = p * t2 + Float<D>(1.0f / 5.0f);
  p = p * t2 + Float<D>(1.0f / 3.0f);
  p = p * t2 + Float<D>(1.0f);
  Float<D> r = ef + (Float<D>(2.0f) * t * p) * Float<D>(1.44269504088896341f);
  r = select(x == Float<D>(0.0f), Float<D>(-HUGE_VALF), r);
  r = select(x < Float<D>(0.0f), Float<D>(NAN), r);
  r = select(x == Float<D>(HUGE_VALF), x, r);
  return select(Mask<D>{hn::IsNaN(x.v)}, x, r);
}

template <class D>
Float<D> pow(Float<D> x, Float<D> y) {
  return exp2(y * log2(x));
}
template <class D>
Float<D> exp(Float<D> x) {
  return exp2(x * Float<D>(1.44269504088896341f));
}
template <class D>
Float<D> log(Float<D> x) {
  return log2(x) * Float<D>(0.69314718055994531f);
}

namespace detail_trig {
// x = k pi/2 + r with |r| <= pi/4; pi/2 in three parts (Cody-Waite).
template <class D>
Float<D> reduce(Float<D> x, hn::Vec<hn::RebindToSigned<D>>* quadrant) {
  const hn::RebindToSigned<D> di;
  Float<D> k = Float<D>(hn::Round(hn::Mul(x.v, hn::Set(D(), 0.636619772f))));
  *quadrant = hn::ConvertTo(di, k.v);
  Float<D> r = x - k * Float<D>(1.5703125f);
  r = r - k * Float<D>(4.83751297e-04f);
  r = r - k * Float<D>(7.54978995e-08f);
  return r;
}
template <class D>
Float<D> sin_poly(Float<D> r) {
  Float<D> r2 = r * r;
  Float<D> p(1.0f / 362880.0f);
  p = p * r2 + Float<D>(-1.0f / 5040.0f);
  p = p * r2 + Float<D>(1.0f / 120.0f);
  p = p * r2 + Float<D>(-1.0f / 6.0f);
  return r + r * r2 * p;
}
template <class D>
Float<D> cos_poly(Float<D> r) {
  Float<D> r2 = r * r;
  Float<D> p(1.0f / 40320.0f);
  p = p * r2 + Float<D>(-1.0f / 720.0f);
  p = p * r2 + Float<D>(1.0f / 24.0f);
  p = p * r2 + Float<D>(-0.5f);
  return Float<D>(1.0f) + r2 * p;
}
template <class D>
Float<D> sincos(Float<D> x, int phase) {
  const hn::RebindToSigned<D> di;
  hn::Vec<hn::RebindToSigned<D>> q;
  // Arguments beyond 2^20 lose all angular precision in float; clamp them so
  // the quadrant fits an int on every target.
  Float<D> xc = clamp(x, Float<D>(-1048576.0f), Float<D>(1048576.0f));
  Float<D> r = reduce(xc, &q);
  q = hn::Add(q, hn::Set(di, phase));
  Float<D> s = sin_poly(r), c = cos_poly(r);
  auto odd = hn::RebindMask(D(), hn::Eq(hn::And(q, hn::Set(di, 1)), hn::Set(di, 1)));
  auto neg = hn::RebindMask(D(), hn::Eq(hn::And(q, hn::Set(di, 2)), hn::Set(di, 2)));
  Float<D> v = select(Mask<D>{odd}, c, s);
  v = select(Mask<D>{neg}, -v, v);
  return select(Mask<D>{hn::IsNaN(x.v)}, x, v);
}
}  // namespace detail_trig

template <class D>
Float<D> sin(Float<D> x) {
  return detail_trig::sincos(x, 0);
}
template <class D>
Float<D> cos(Float<D> x) {
  return detail_trig::sincos(x, 1);
}

// Screen-space derivatives across the 2 x 2 quad (lanes 0 1 / 2 3 of each
// 128-bit block): the difference between horizontal, or vertical, neighbours.
template <class D>
Float<D> dFdx(Float<D> v) {
  return hn::Sub(hn::DupOdd(v.v), hn::DupEven(v.v));
}
template <class D>
Float<D> dFdy(Float<D> v) {
  const D d;
  const hn::RebindToSigned<D> di;
  auto swapped = hn::Shuffle1032(v.v);  // lanes 2 3 0 1 of each quad
  auto upper = hn::RebindMask(d, hn::Ne(hn::And(hn::Iota(di, 0), hn::Set(di, 2)), hn::Zero(di)));
  return hn::IfThenElse(upper, hn::Sub(v.v, swapped), hn::Sub(swapped, v.v));
}
template <VecType V>
V dFdx(const V& v) {
  return map(v, [](auto p) { return dFdx(p); });
}
template <VecType V>
V dFdy(const V& v) {
  return map(v, [](auto p) { return dFdy(p); });
}

}  // namespace tessera::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_SHADER_BUILTINS_HPP_TARGET_
