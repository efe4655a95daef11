// The Pbr scene shader (scene_shader.hpp): glTF 2.0's metallic-roughness
// material under punctual lights with shadow maps and image-based light,
// with the base colour, metallic-roughness, normal, occlusion and emissive
// maps. The same program draws KHR_materials_unlit materials (the base
// colour alone) and the depth-only pass of shadow maps. Compiled for every
// SIMD target through foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scene/pbr_shader.cpp"
#include <hwy/foreach_target.h>

#include "scene/scene_shading.inl"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {

struct Pbr {
  using Uniforms = SceneUniforms;
  // glTF's MASK mode discards; the pipeline's alpha test would leave the
  // stored alpha at the texel's instead of opaque. Kernels only for the
  // layouts it draws with: the HDR target and depth-only shadow passes
  // (whose pass has the 8-bit layout), both over D32F depth; and for each
  // the fast one too, which opaque draws into the HDR target take (2% of a
  // Duck frame), beside the one that reads blending for BLEND draws.
  static constexpr ShaderFeatures kFeatures{.discards = true,
                                            .one_kernel_per_layout = false,
                                            .color_tiles = kColorTiles8Bit | kColorTilesFloat,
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
    if ((u.flags & (kFlagUnlit | kFlagDepthOnly)) != 0) {
      out.color[0] = Vec4<D>(base.rgb(), alpha);
      return out;
    }
    Float<D> metallic(u.material.x), roughness(u.material.y);
    if ((u.flags & kFlagMetalRoughTexture) != 0) {
      const Vec4<D> mr = material_map(frag, in.uv0, in.uv1, u, kSlotMetalRough);
      roughness = roughness * mr.y;
      metallic = metallic * mr.z;
    }
    const brdf::Surface<D> surface = brdf::metallic_roughness(base.rgb(), metallic, roughness);
    const Vec3<D> n = shading_normal(frag, in.pos_world, in.n_world, in.tangent, in.uv0, in.uv1, u);
    const Vec3<D> v = normalize(to_eye(u, in.pos_world));
    Vec3<D> rgb(Float<D>(0.0f));
    for (uint32_t i = 0; i < u.light_count; ++i) {
      const SceneLight& L = u.lights[i];
      const Incoming<D> li = incoming(L, in.pos_world);
      const Float<D> lit = shadow(frag, L, in.pos_world, n);
      rgb = rgb + brdf::shade(surface, n, v, li.l, li.radiance * lit);
    }
    // Indirect light, darkened by the occlusion map: diffuse from the
    // environment's harmonics, specular from its prefiltered level for the
    // roughness along the reflected ray, weighted by the split-sum
    // environment BRDF.
    // What the specular lobe reflects of uniform light is taken from the
    // diffuse one (1 - specular albedo), so a white surface in a uniform
    // environment returns no more than arrives.
    const Float<D> ao = occlusion(frag, in.uv0, in.uv1, u);
    const Vec3<D> one(Float<D>(1.0f));
    Vec3<D> indirect;
    if ((u.flags & kFlagEnvironment) != 0) {
      const Float<D> n_dot_v = max(dot(n, v), Float<D>(1e-4f));
      const Vec3<D> r = reflect(-v, n);
      const Float<D> rough = clamp(roughness, Float<D>(0.0f), Float<D>(1.0f));
      const Vec3<D> pre = sample_lod(frag.textures[kSlotEnvironment], frag.samplers[kSlotEnvironment],
                                     octahedral_uv(r), rough * u.env_max_lod)
                              .rgb();
      const Vec4<D> ab = sample(frag.textures[kSlotBrdfLut], frag.samplers[kSlotBrdfLut], Vec2<D>(n_dot_v, rough));
      const Vec3<D> spec = surface.f0 * ab.x + Vec3<D>(ab.y);
      indirect = surface.diffuse * (one - spec) * sh_irradiance(n, u.irradiance_sh) + pre * spec * u.env_intensity;
    } else {
      const Vec3<D> a = uniform3<D>(u.ambient);
      indirect = surface.diffuse * (one - surface.f0) * a + surface.f0 * a;
    }
    rgb = rgb + indirect * ao + emission(frag, in.uv0, in.uv1, u);
    out.color[0] = Vec4<D>(rgb, alpha);
    return out;
  }
};

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::scene::detail, Pbr)
