// The Phong scene shader (scene_shader.hpp): Blinn-Phong evaluated per
// pixel, the model of the late fixed-function era done right, with the
// multitexturing of its games: a light map on the second UV set that
// modulates the base texture (Quake's), a height map for bump mapping or a
// normal map, a specular colour map, a roughness map (the exponent per
// texel) and an ambient-occlusion map; shadow maps from the lights that
// have them. Compiled for every SIMD target through foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scene/phong_shader.cpp"
#include <hwy/foreach_target.h>

#include "scene/scene_shading.inl"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {

struct Phong {
  using Uniforms = SceneUniforms;
  static constexpr ShaderFeatures kFeatures{.discards = true,
                                            .one_kernel_per_layout = true,
                                            .color_tiles = kColorTilesFloat,
                                            .depth_tiles = kDepthTilesD32F};
  template <class D>
  using Attributes = SceneAttributes<D>;
  template <class D>
  using Varyings = SurfaceVaryings<D>;

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    return surface_vertex(in, u, out);
  }

  template <class D>
  HWY_NOINLINE TESSERA_KERNEL_FLATTEN static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    FragmentOut<D> out;
    const Vec4<D> base = base_color(frag, in.color, in.uv0, in.uv1, u);
    if ((u.flags & kFlagMask) != 0) out.discard = base.w < Float<D>(u.alpha_cutoff);
    const Float<D> alpha = (u.flags & (kFlagOpaque | kFlagMask)) != 0 ? Float<D>(1.0f) : base.w;
    const ClassicSurface<D> surface = classic_surface(frag, base.rgb(), in.uv0, in.uv1, u);
    const Vec3<D>& albedo = surface.albedo;
    const Vec3<D>& ks = surface.ks;
    Float<D> shininess(u.specular.w);
    if ((u.flags & kFlagMetalRoughTexture) != 0) {
      // The roughness map sets the exponent per texel, as phong_shininess
      // does per material: 2 / r^4 - 2, within [1, 8192].
      const Float<D> r = clamp(material_map(frag, in.uv0, in.uv1, u, kSlotMetalRough).y * u.material.y,
                               Float<D>(0.03f), Float<D>(1.0f));
      const Float<D> r2 = r * r;
      shininess = clamp(Float<D>(2.0f) / (r2 * r2) - 2.0f, Float<D>(1.0f), Float<D>(8192.0f));
    }
    const Vec3<D> n = shading_normal(frag, in.pos_world, in.n_world, in.tangent, in.uv0, in.uv1, u);
    const Vec3<D> v = normalize(to_eye(u, in.pos_world));
    Vec3<D> rgb(Float<D>(0.0f));
    for (uint32_t i = 0; i < u.light_count; ++i) {
      const SceneLight& L = u.lights[i];
      const Incoming<D> li = incoming(L, in.pos_world);
      const Float<D> lit = shadow(frag, L, in.pos_world, n);
      const brdf::PhongTerms<D> t = brdf::blinn_phong(n, v, li.l, shininess);
      rgb = rgb + (albedo * t.diffuse + ks * t.specular) * (li.radiance * lit);
    }
    // Indirect light: a light map holds all of it (baked, Quake's way);
    // otherwise the environment's irradiance or the ambient. Occlusion
    // darkens either.
    Vec3<D> indirect;
    if ((u.flags & kFlagLightMap) != 0) {
      indirect = material_map(frag, in.uv0, in.uv1, u, kSlotLightMap).rgb() * u.ambient.w;
    } else {
      indirect = ambient_irradiance(n, u);
    }
    rgb = rgb + albedo * indirect * occlusion(frag, in.uv0, in.uv1, u) + emission(frag, in.uv0, in.uv1, u);
    out.color[0] = Vec4<D>(rgb, alpha);
    return out;
  }
};

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::scene::detail, Phong)
