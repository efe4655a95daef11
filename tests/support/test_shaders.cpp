// The test shaders (test_shaders.hpp), in two translation units so that
// their kernels compile in parallel: this one, the probes of interpolation
// and of the fragment stage's built-ins (derivatives, discard, depth and
// sample-mask outputs), and test_shaders_samples_targets.cpp; both share
// the definitions in test_shader_parts.inl.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "support/test_shaders.cpp"
#include <hwy/foreach_target.h>

#include "support/test_shaders.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::test::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;

#include "support/test_shader_parts.inl"

template <class T>
using SmoothOf = T;
using ClipColor = ColorShader<SmoothOf>;
using FlatColor = ColorShader<Flat>;

struct Probe {
  using Uniforms = TestUniforms;
  static constexpr ShaderFeatures kFeatures{.color_outputs = 3, .one_kernel_per_layout = true};
  template <class D>
  using Attributes = PosColor<D>;
  template <class D>
  struct Varyings {
    Vec4<D> smooth;
    NoPerspective<Vec4<D>> linear;
    Flat<Vec4<D>> flat;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.smooth = in.color;
    out.linear = in.color;
    out.flat = in.color;
    return u.mvp * in.pos;
  }
  template <class D>
  static FragmentOut<D, 3> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D, 3> out;
    out.color[0] = in.smooth;
    out.color[1] = in.linear;
    out.color[2] = in.flat;
    return out;
  }
};

// The vertex half the single-output shaders below share: colour through.
struct PassColor {
  static constexpr ShaderFeatures kFeatures{.one_kernel_per_layout = true};
  using Uniforms = TestUniforms;
  template <class D>
  using Attributes = PosColor<D>;
  template <class D>
  struct Varyings {
    Vec4<D> color;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    return u.mvp * in.pos;
  }
};

// The narrowly used shaders compile only the tile layouts their tests draw
// into (ShaderFeatures::color_tiles, depth_tiles): the kernels of the test
// shaders are most of the suite's build.
struct Derivs : PassColor {
  static constexpr ShaderFeatures kFeatures{.one_kernel_per_layout = true,
                                            .color_tiles = kColorTiles8Bit | kColorTilesFloat,
                                            .depth_tiles = kDepthTilesNone | kDepthTilesD32F};
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    const Vec4<D>& v = in.color;
    out.color[0] = Vec4<D>(dFdx(v.x), dFdy(v.x), dFdx(v.y), dFdy(v.y));
    return out;
  }
};

struct Discard : PassColor {
  static constexpr ShaderFeatures kFeatures{
      .discards = true, .one_kernel_per_layout = true, .color_tiles = kColorTiles8Bit | kColorTilesFloat};
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms& u) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    out.discard = in.color.x < Float<D>(u.params.x);
    return out;
  }
};

struct DepthOut : PassColor {
  static constexpr ShaderFeatures kFeatures{
      .writes_depth = true, .one_kernel_per_layout = true, .color_tiles = kColorTiles8Bit | kColorTilesFloat};
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    out.depth = in.color.w;
    return out;
  }
};

struct SampleMask : PassColor {
  static constexpr ShaderFeatures kFeatures{.writes_sample_mask = true,
                                            .one_kernel_per_layout = true,
                                            .color_tiles = kColorTiles8Bit | kColorTilesFloat,
                                            .depth_tiles = kDepthTilesNone | kDepthTilesD32F};
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms& u) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    const Mask<D> keep = in.color.x >= Float<D>(u.params.x);
    out.sample_mask = Int<D>(hn::IfThenElseZero(hn::RebindMask(hn::RebindToSigned<D>(), keep.m),
                                                 hn::Set(hn::RebindToSigned<D>(), 1)));
    return out;
  }
};

}  // namespace tessera::test::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::test, ClipColor)
TESSERA_REGISTER_SHADER(tessera::test, FlatColor)
TESSERA_REGISTER_SHADER(tessera::test, Probe)
TESSERA_REGISTER_SHADER(tessera::test, Derivs)
TESSERA_REGISTER_SHADER(tessera::test, Discard)
TESSERA_REGISTER_SHADER(tessera::test, DepthOut)
TESSERA_REGISTER_SHADER(tessera::test, SampleMask)
