// The test shaders (test_shaders.hpp; see test_shaders.cpp) of draws and
// targets: instancing, position-only coverage, the maths built-ins, two
// and eight colour outputs, and the multisampling probes (centroid, sample
// positions, sample bits).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "support/test_shaders_samples_targets.cpp"
#include <hwy/foreach_target.h>

#include "support/test_shaders.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::test::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;

#include "support/test_shader_parts.inl"

// The narrowly used shaders compile only the tile layouts their tests draw
// into (ShaderFeatures::color_tiles, depth_tiles): the kernels of the test
// shaders are most of the suite's build. Instanced: RGBA8 targets.
struct Instanced {
  static constexpr ShaderFeatures kFeatures{.one_kernel_per_layout = true, .color_tiles = kColorTiles8Bit};
  using Uniforms = TestUniforms;
  template <class D>
  struct Attributes {
    Vec4<D> pos;
    Vec4<D> color;
    Vec4<D> offset;
  };
  template <class D>
  struct Varyings {
    Vec4<D> color;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    return u.mvp * Vec4<D>(in.pos.xyz() + in.offset.xyz(), in.pos.w);
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    return out;
  }
};

struct Funcs : ColorShader<NoPerspective> {
  // Drawn by shader_test only, into float targets.
  static constexpr ShaderFeatures kFeatures{.color_outputs = 3,
                                            .one_kernel_per_layout = true,
                                            .color_tiles = kColorTiles8Bit | kColorTilesFloat,
                                            .depth_tiles = kDepthTilesNone | kDepthTilesD32F};
  template <class D>
  static FragmentOut<D, 3> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D, 3> out;
    const Vec4<D>& v = in.color;
    out.color[0] = v;
    out.color[1] = Vec4<D>(exp2(v.x), log2(v.y), sin(v.z), cos(v.z));
    out.color[2] = Vec4<D>(pow(v.y, v.w), sqrt(v.y), inversesqrt(v.y), fract(v.z));
    return out;
  }
};

struct Solid {
  static constexpr ShaderFeatures kFeatures{.one_kernel_per_layout = true};
  using Uniforms = TestUniforms;
  template <class D>
  struct Attributes {
    Vec4<D> pos;
  };
  template <class D>
  struct Varyings {};
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>&) {
    return u.mvp * in.pos;
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>&, const Uniforms& u) {
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(u.color);
    if (u.params.x != 0.0f) {
      out.color[0] = select(frag.front_facing, Vec4<D>(Vec4f{1, 0, 0, 1}), Vec4<D>(Vec4f{0, 0, 1, 1}));
    }
    return out;
  }
};

// Two flat colours out: outputs 0 and 1 (dual-source blending, or two
// targets).
template <class D>
struct PosTwoColors {
  Vec4<D> pos;
  Vec4<D> color;
  Vec4<D> color1;
};
struct DualColor {
  using Uniforms = TestUniforms;
  static constexpr ShaderFeatures kFeatures{.color_outputs = 2, .one_kernel_per_layout = true};
  template <class D>
  using Attributes = PosTwoColors<D>;
  template <class D>
  struct Varyings {
    Flat<Vec4<D>> color;
    Flat<Vec4<D>> color1;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    out.color1 = in.color1;
    return u.mvp * in.pos;
  }
  template <class D>
  static FragmentOut<D, 2> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D, 2> out;
    out.color[0] = in.color;
    out.color[1] = in.color1;
    return out;
  }
};

// Multisampling probes, read back from float targets (and CentroidProbe
// from 8-bit ones over depth too).
struct CentroidProbe {
  using Uniforms = TestUniforms;
  static constexpr ShaderFeatures kFeatures{.color_outputs = 2,
                                            .one_kernel_per_layout = true,
                                            .color_tiles = kColorTiles8Bit | kColorTilesFloat,
                                            .depth_tiles = kDepthTilesNone | kDepthTilesD32F};
  template <class D>
  using Attributes = PosColor<D>;
  template <class D>
  struct Varyings {
    Vec4<D> smooth;
    Centroid<Vec4<D>> centroid;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.smooth = in.color;
    out.centroid = in.color;
    return u.mvp * in.pos;
  }
  template <class D>
  static FragmentOut<D, 2> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D, 2> out;
    out.color[0] = in.smooth;
    out.color[1] = in.centroid;
    return out;
  }
};

struct FragCoord : Solid {
  static constexpr ShaderFeatures kFeatures{.one_kernel_per_layout = true,
                                            .color_tiles = kColorTilesFloat,
                                            .depth_tiles = kDepthTilesNone | kDepthTilesD32F};
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>&, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(frag.frag_coord.x, frag.frag_coord.y, frag.frag_coord.z, Float<D>(1.0f));
    return out;
  }
};

struct SampleBits : Solid {
  static constexpr ShaderFeatures kFeatures{
      .writes_sample_mask = true, .one_kernel_per_layout = true, .color_tiles = kColorTiles8Bit | kColorTilesFloat};
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>&, const Uniforms& u) {
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(u.color);
    out.sample_mask = Int<D>(int32_t(u.params.x));
    return out;
  }
};

// Eight outputs, each a different mix of the colour, so a target that got
// another's output shows it.
struct EightColor {
  using Uniforms = TestUniforms;
  static constexpr ShaderFeatures kFeatures{.color_outputs = 8, .one_kernel_per_layout = true};
  template <class D>
  using Attributes = PosColor<D>;
  template <class D>
  struct Varyings {
    Flat<Vec4<D>> color;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    return u.mvp * in.pos;
  }
  template <class D>
  static FragmentOut<D, 8> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D, 8> out;
    for (int t = 0; t < 8; ++t) {
      out.color[t] = Vec4<D>(in.color[t % 4], in.color[(t + 1) % 4], Float<D>(float(t) / 7.0f),
                             Float<D>(float(8 - t) / 8.0f));
    }
    return out;
  }
};

}  // namespace tessera::test::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::test, Instanced)
TESSERA_REGISTER_SHADER(tessera::test, Funcs)
TESSERA_REGISTER_SHADER(tessera::test, Solid)
TESSERA_REGISTER_SHADER(tessera::test, DualColor)
TESSERA_REGISTER_SHADER(tessera::test, CentroidProbe)
TESSERA_REGISTER_SHADER(tessera::test, FragCoord)
TESSERA_REGISTER_SHADER(tessera::test, SampleBits)
TESSERA_REGISTER_SHADER(tessera::test, EightColor)
