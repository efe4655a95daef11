// The tone-map shader (tone_map.hpp): a full-screen triangle whose fragment
// stage reads its pixel's texel of the HDR source exactly (texel_fetch, no
// filtering), applies exposure and the curve (and, compositing, lays the
// result over a background colour), and writes display-referred linear
// colour, or on RGBA8_UNORM targets the sRGB byte's value. Compiled
// per SIMD target through foreach_target; post.cpp holds the host side and
// the scalar reference, with the same float operations in the same order.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/tone_map.cpp"
#include <hwy/foreach_target.h>

#include "post/tone_map.hpp"
#include "tessera/post.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::post::detail::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;
namespace hn = hwy::HWY_NAMESPACE;

// NaN, negatives and -0 to +0 (a comparison with NaN is false), and
// everything past kMaxInput, +inf included, to kMaxInput.
template <class D>
Float<D> sanitize(Float<D> v, float hi) {
  return min(select(v > 0.0f, v, Float<D>(0.0f)), Float<D>(hi));
}

// Row i of m dotted with v: (m[i][0] x + m[i][1] y) + m[i][2] z.
template <class D>
Vec3<D> mul_rows(const float (&m)[3][3], const Vec3<D>& v) {
  Vec3<D> r;
  for (int i = 0; i < 3; ++i) r[i] = Float<D>(m[i][0]) * v.x + Float<D>(m[i][1]) * v.y + Float<D>(m[i][2]) * v.z;
  return r;
}

struct ToneMapShader {
  using Uniforms = ToneMapUniforms;
  // Kernels for the targets apply() takes (8-bit RGBA and float tiles),
  // without depth: two a SIMD target instead of nine.
  static constexpr ShaderFeatures kFeatures{
      .one_kernel_per_layout = true, .color_tiles = kColorTiles8Bit | kColorTilesFloat, .depth_tiles = kDepthTilesNone};
  template <class D>
  struct Attributes {
    Vec2<D> posClip;
  };
  template <class D>
  struct Varyings {};

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms&, Varyings<D>&) {
    return Vec4<D>(in.posClip, Float<D>(0.0f), Float<D>(1.0f));
  }

  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>&, const Uniforms& u) {
    const hn::RebindToSigned<D> di;
    // Pixel centres are x + 0.5 >= 0.5, so truncation gives the pixel.
    const Int<D> x(hn::ConvertTo(di, frag.frag_coord.x.v));
    const Int<D> y(hn::ConvertTo(di, frag.frag_coord.y.v));
    const Vec4<D> hdr = texel_fetch(frag.textures[0], x, y);
    Float<D> alpha = sanitize(hdr.w, 1.0f);
    Vec3<D> c = hdr.rgb();
    // Premultiplied: the colour of what covers the pixel is rgb / a.
    if (u.composite != 0) c = select(alpha > 0.0f, c / alpha, Vec3<D>(Float<D>(0.0f)));
    c = c * Float<D>(u.exposure);
    for (int i = 0; i < 3; ++i) c[i] = sanitize(c[i], kMaxInput);
    if (u.curve == uint32_t(ToneMap::kAces)) {
      // v in the fit's space, f(v) = (v (v + a0) - a1) / (v (b0 v + b1) + b2)
      // per channel (the denominator is at least b2 > 0), back to sRGB.
      const Vec3<D> v = mul_rows(kAcesInput, c);
      const Vec3<D> a = v * (v + Float<D>(kAcesA0)) - Float<D>(kAcesA1);
      const Vec3<D> b = v * (Float<D>(kAcesB0) * v + Float<D>(kAcesB1)) + Float<D>(kAcesB2);
      c = saturate(mul_rows(kAcesOutput, a / b));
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
    if (u.encode_srgb != 0) {
      // The byte an RGBA8_SRGB target would store (the output stage's own
      // encoder), as the value an RGBA8_UNORM store rounds back to it.
      const D d;
      for (int i = 0; i < 3; ++i)
        c[i] = Float<D>(hn::Mul(hn::ConvertTo(d, tessera::detail::HWY_NAMESPACE::linear_to_srgb8(c[i].v)),
                                hn::Set(d, tessera::detail::kInv255)));
    }
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(c, alpha);
    return out;
  }
};

}  // namespace tessera::post::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::post::detail, ToneMapShader)
