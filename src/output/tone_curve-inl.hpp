// The output transform on SIMD lanes, once per target: a pixel's linear
// scene colour through the input rules, exposure, the curve and the
// compositing of types.hpp's ToneMapDesc, to display-referred linear colour.
// One definition for the tone-map shader (src/post/tone_map.cpp) and the
// tile store's output (tile_output_simd.cpp), so both give the same bits;
// post.cpp's scalar reference has the same float operations in the same
// order. Written in the shading language's values (shader_lanes.hpp).

#if defined(TESSERA_OUTPUT_TONE_CURVE_INL_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_OUTPUT_TONE_CURVE_INL_HPP_TARGET_
#undef TESSERA_OUTPUT_TONE_CURVE_INL_HPP_TARGET_
#else
#define TESSERA_OUTPUT_TONE_CURVE_INL_HPP_TARGET_
#endif

#include <hwy/highway.h>

#include "output/tone_curve.hpp"
#include "tessera/shader_builtins.hpp"
#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace tone {

using tessera::HWY_NAMESPACE::Float;
using tessera::HWY_NAMESPACE::Vec3;
using tessera::HWY_NAMESPACE::Vec4;

// NaN, negatives and -0 to +0 (a comparison with NaN is false), and
// everything past hi, +inf included, to hi.
template <class D>
HWY_INLINE Float<D> sanitize(Float<D> v, float hi) {
  return min(select(v > 0.0f, v, Float<D>(0.0f)), Float<D>(hi));
}

// Row i of m dotted with v: (m[i][0] x + m[i][1] y) + m[i][2] z.
template <class D>
HWY_INLINE Vec3<D> mul_rows(const float (&m)[3][3], const Vec3<D>& v) {
  Vec3<D> r;
  for (int i = 0; i < 3; ++i) r[i] = Float<D>(m[i][0]) * v.x + Float<D>(m[i][1]) * v.y + Float<D>(m[i][2]) * v.z;
  return r;
}

}  // namespace tone

// hdr: linear scene colour and alpha (premultiplied when u.composite).
// Returns display-referred linear colour in [0, 1] and the output alpha;
// u.encode_srgb is the caller's to apply.
template <class D>
HWY_INLINE tessera::HWY_NAMESPACE::Vec4<D> tone_map_pixel(const tessera::HWY_NAMESPACE::Vec4<D>& hdr,
                                                          const ToneMapUniforms& u) {
  using tessera::HWY_NAMESPACE::Float;
  using tessera::HWY_NAMESPACE::Vec3;
  using tessera::HWY_NAMESPACE::Vec4;
  using tone::sanitize;
  Float<D> alpha = sanitize(hdr.w, 1.0f);
  Vec3<D> c = hdr.rgb();
  // Premultiplied: the colour of what covers the pixel is rgb / a.
  if (u.composite != 0) c = select(alpha > 0.0f, c / alpha, Vec3<D>(Float<D>(0.0f)));
  c = c * Float<D>(u.exposure);
  for (int i = 0; i < 3; ++i) c[i] = sanitize(c[i], kMaxInput);
  if (u.curve == uint32_t(ToneMap::kAces)) {
    // v in the fit's space, f(v) = (v (v + a0) - a1) / (v (b0 v + b1) + b2)
    // per channel (the denominator is at least b2 > 0), back to sRGB.
    const Vec3<D> v = tone::mul_rows(kAcesInput, c);
    const Vec3<D> a = v * (v + Float<D>(kAcesA0)) - Float<D>(kAcesA1);
    const Vec3<D> b = v * (Float<D>(kAcesB0) * v + Float<D>(kAcesB1)) + Float<D>(kAcesB2);
    c = saturate(tone::mul_rows(kAcesOutput, a / b));
  } else if (u.curve == uint32_t(ToneMap::kReinhard)) {
    c = c / (Float<D>(1.0f) + c);
  } else {
    c = saturate(c);
  }
  if (u.composite != 0) {
    // Over the background, straight alpha: a' = bg.a + a (1 - bg.a).
    const Float<D> bg_a(u.background[3]);
    const Float<D> out_a = bg_a + alpha * (Float<D>(1.0f) - bg_a);
    const Vec3<D> bg(Float<D>(u.background[0]), Float<D>(u.background[1]), Float<D>(u.background[2]));
    const Vec3<D> over = c * alpha + bg * (bg_a * (Float<D>(1.0f) - alpha));
    c = select(out_a > 0.0f, over / out_a, Vec3<D>(Float<D>(0.0f)));
    alpha = out_a;
  }
  return Vec4<D>(c, alpha);
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
