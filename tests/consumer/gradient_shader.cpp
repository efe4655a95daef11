// Compiled for every SIMD target the installed Tessera was built with.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "gradient_shader.cpp"
#include <hwy/foreach_target.h>

#include <tessera/shader.hpp>

#include "gradient_shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace consumer::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;

struct Gradient {
  using Uniforms = GradientUniforms;
  template <class D>
  struct Attributes {
    Vec2<D> pos;
    Vec3<D> color;
  };
  template <class D>
  struct Varyings {
    Vec3<D> color;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms&, Varyings<D>& out) {
    out.color = in.color;
    return Vec4<D>(in.pos, 0.0f, 1.0f);
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    // Dark stripes every stripe_width pixels along x.
    Float<D> stripe = fract(frag.frag_coord.x / u.stripe_width);
    Float<D> k = select(stripe < 0.5f, Float<D>(1.0f), Float<D>(0.25f));
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(in.color * Vec3<D>(tessera::Vec3f{u.tint.x, u.tint.y, u.tint.z}) * k, 1.0f);
    return out;
  }
};

}  // namespace consumer::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(consumer, Gradient)
