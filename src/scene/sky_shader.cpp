// The environment drawn as the background (scene_shader.hpp's Sky): a
// full-screen triangle at the far plane whose fragments take the
// environment's radiance along their view ray, through the inverse of the
// camera's view-projection: the built-in sky's closed form, or a file's
// environment from its map. Compiled for every SIMD target through
// foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scene/sky_shader.cpp"
#include <hwy/foreach_target.h>

#include "scene/scene_shading.inl"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {

// The built-in sky's radiance along a ray, sky.cpp's sky_model_radiance
// in float: above the horizon (mu = y >= 0), with g = 1 - mu and
// t = (1 + d.s) / 2, zenith + (horizon - zenith) g^3 + band g^12 +
// wide t^8 + tight (t^256 + (t^64 - t^256) haze); below it, the ground,
// reached over y from 0 to -0.035.
template <class D>
Vec3<D> sky_closed_form(const Vec3<D>& ray, const SkyUniforms& u) {
  const Vec3<D> d = normalize(ray);
  const Float<D> g = Float<D>(1.0f) - max(d.y, Float<D>(0.0f));
  const Float<D> g3 = g * g * g;
  const Float<D> g12 = (g3 * g3) * (g3 * g3);
  const Float<D> t = saturate((Float<D>(1.0f) + dot(d, uniform3<D>(u.sun))) * 0.5f);
  const Float<D> t2 = t * t, t4 = t2 * t2, t8 = t4 * t4, t16 = t8 * t8, t32 = t16 * t16, t64 = t32 * t32;
  const Float<D> t256 = (t64 * t64) * (t64 * t64);
  const Float<D> lobe = t256 + (t64 - t256) * u.haze;
  const Float<D> blend = smoothstep(Float<D>(0.0f), Float<D>(0.035f), -d.y);
  const Vec3<D> zenith = uniform3<D>(u.zenith);
  const Vec3<D> sky = zenith + (uniform3<D>(u.horizon) - zenith) * g3 + uniform3<D>(u.band) * g12 +
                      uniform3<D>(u.glow_wide) * t8 + uniform3<D>(u.glow_tight) * lobe;
  return sky + (uniform3<D>(u.ground) - sky) * blend;
}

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
    const Vec3<D> radiance =
        u.analytic != 0 ? sky_closed_form(dir, u)
                        : sample_lod(frag.textures[0], frag.samplers[0], octahedral_uv(dir), Float<D>(u.lod)).rgb();
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(radiance * u.intensity, Float<D>(1.0f));
    return out;
  }
};

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::scene::detail, Sky)
