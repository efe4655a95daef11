// The shader the micro-benchmarks (micro_stages.cpp) drive: the reference
// scenes' vertex colour shader (position through one matrix, colour
// interpolated), compiled for every SIMD target. The uniforms are the bare
// matrix, so no type outside the per-target passes has to be shared.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "micro_shaders.cpp"
#include <hwy/foreach_target.h>

#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::bench::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;

struct MicroColor {
  using Uniforms = tessera::Mat4f;  // model-view-projection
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
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& mvp, Varyings<D>& out) {
    out.color = in.color;
    return mvp * Vec4<D>(in.pos, 1.0f);
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    return out;
  }
};

}  // namespace tessera::bench::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::bench, MicroColor)
