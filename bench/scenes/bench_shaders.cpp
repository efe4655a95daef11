// The benchmark scenes' shader, compiled for every SIMD target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "bench_shaders.cpp"
#include <hwy/foreach_target.h>

#include "bench_shaders.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::bench::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;

// The fragment kernels each shader compiles (ShaderFeatures::color_tiles,
// depth_tiles): the layouts its users draw into. The benchmark scenes use
// RGBA8 over D32F or no depth; the texture tests also draw VertexColor and
// TexturedColor into float targets and over stencil formats.
constexpr ShaderFeatures kTestedFeatures{.color_tiles = kColorTiles8Bit | kColorTilesFloat};
constexpr ShaderFeatures kBenchFeatures{.color_tiles = kColorTiles8Bit,
                                        .depth_tiles = kDepthTilesNone | kDepthTilesD32F};

struct VertexColor {
  using Uniforms = BenchUniforms;
  static constexpr ShaderFeatures kFeatures = kTestedFeatures;
  template <class D>
  struct Attributes {
    Vec3<D> pos;
    Vec4<D> color;
  };
  template <class D>
  struct Varyings {
    Vec4<D> color;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    return u.mvp * Vec4<D>(in.pos, 1.0f);
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    return out;
  }
};

struct TexturedColor {
  using Uniforms = BenchUniforms;
  static constexpr ShaderFeatures kFeatures = kTestedFeatures;
  template <class D>
  struct Attributes {
    Vec3<D> pos;
    Vec4<D> color;
    Vec2<D> uv;
  };
  template <class D>
  struct Varyings {
    Vec4<D> color;
    Vec2<D> uv;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    out.uv = in.uv;
    return u.mvp * Vec4<D>(in.pos, 1.0f);
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = sample(frag.textures[0], frag.samplers[0], in.uv) * in.color;
    return out;
  }
};

// Colour = the texel at uv: the landscape scenes' fragment, as
// docs/benchmarks.md defines it (no vertex colour to interpolate or multiply by).
struct Textured {
  using Uniforms = BenchUniforms;
  static constexpr ShaderFeatures kFeatures = kBenchFeatures;
  template <class D>
  struct Attributes {
    Vec3<D> pos;
    Vec2<D> uv;
  };
  template <class D>
  struct Varyings {
    Vec2<D> uv;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.uv = in.uv;
    return u.mvp * Vec4<D>(in.pos, 1.0f);
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = sample(frag.textures[0], frag.samplers[0], in.uv);
    return out;
  }
};

}  // namespace tessera::bench::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::bench, VertexColor)
TESSERA_REGISTER_SHADER(tessera::bench, TexturedColor)
TESSERA_REGISTER_SHADER(tessera::bench, Textured)
