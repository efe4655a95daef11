// The environment drawn as the background (scene_shader.hpp's Sky): a
// full-screen triangle at the far plane whose fragments look up the
// environment's radiance along their view ray, through the inverse of the
// camera's view-projection. Compiled for every SIMD target through
// foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scene/sky_shader.cpp"
#include <hwy/foreach_target.h>

#include "scene/scene_shading.inl"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {

struct Sky {
  using Uniforms = SkyUniforms;
  static constexpr ShaderFeatures kFeatures{
      .one_kernel_per_layout = true, .color_tiles = kColorTilesFloat, .depth_tiles = kDepthTilesD32F};
  template <class D>
  struct Attributes {
    Vec2<D> ndc;
  };
  template <class D>
  struct Varyings {
    NoPerspective<Vec2<D>> ndc;
  };

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms&, Varyings<D>& out) {
    out.ndc = in.ndc;
    return Vec4<D>(in.ndc, Float<D>(1.0f), Float<D>(1.0f));
  }

  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    // A point on the far side of the view along the pixel's ray, less the
    // eye: the ray's direction (w divides out of the normalisation's sign
    // only when positive, which it is for points in front of the camera).
    const Vec4<D> p = u.inv_view_proj * Vec4<D>(in.ndc.x, in.ndc.y, Float<D>(1.0f), Float<D>(1.0f));
    const Vec3<D> dir = p.xyz() - uniform3<D>(u.eye) * p.w;
    const Vec3<D> radiance = sample_lod(frag.textures[0], frag.samplers[0], octahedral_uv(dir), Float<D>(u.lod)).rgb();
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(radiance * u.intensity, Float<D>(1.0f));
    return out;
  }
};

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::scene::detail, Sky)
