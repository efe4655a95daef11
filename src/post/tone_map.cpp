// The tone-map shader (tone_map.hpp): a full-screen triangle whose fragment
// stage reads its pixel's texel of the HDR source exactly (texel_fetch, no
// filtering), applies exposure and the curve (and, compositing, lays the
// result over a background colour: output/tone_curve-inl.hpp, which the
// tile store's output shares), and writes display-referred linear colour,
// or on RGBA8_UNORM targets the sRGB byte's value. Compiled
// per SIMD target through foreach_target; post.cpp holds the host side and
// the scalar reference, with the same float operations in the same order.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/tone_map.cpp"
#include <hwy/foreach_target.h>

#include "output/tone_curve-inl.hpp"
#include "post/tone_map.hpp"
#include "tessera/post.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::post::detail::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;
namespace hn = hwy::HWY_NAMESPACE;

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
    const Vec4<D> out_color = tessera::detail::HWY_NAMESPACE::tone_map_pixel(hdr, u);
    Vec3<D> c = out_color.rgb();
    if (u.encode_srgb != 0) {
      // The byte an RGBA8_SRGB target would store (the output stage's own
      // encoder), as the value an RGBA8_UNORM store rounds back to it.
      const D d;
      for (int i = 0; i < 3; ++i)
        c[i] = Float<D>(hn::Mul(hn::ConvertTo(d, tessera::detail::HWY_NAMESPACE::linear_to_srgb8(c[i].v)),
                                hn::Set(d, tessera::detail::kInv255)));
    }
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(c, out_color.w);
    return out;
  }
};

}  // namespace tessera::post::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::post::detail, ToneMapShader)
