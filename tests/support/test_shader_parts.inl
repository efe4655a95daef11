// Parts shared by the test shaders' two translation units
// (test_shaders.cpp, test_shaders_samples_targets.cpp), included inside
// each SIMD target's namespace, so once per target: no include guard.

template <class D>
struct PosColor {
  Vec4<D> pos;
  Vec4<D> color;
};

template <template <class> class Qualifier>
struct ColorShader {
  static constexpr ShaderFeatures kFeatures{.one_kernel_per_layout = true};
  using Uniforms = TestUniforms;
  template <class D>
  using Attributes = PosColor<D>;
  template <class D>
  struct Varyings {
    Qualifier<Vec4<D>> color;
  };
  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    out.color = in.color;
    return u.mvp * in.pos;
  }
  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>&, const Varyings<D>& in, const Uniforms&) {
    FragmentOut<D> out;
    out.color[0] = in.color;
    return out;
  }
};

