// The two oldest rungs of the shading ladder (scene_shader.hpp), both with
// Blinn-Phong's terms so that only where they are evaluated differs from
// the Phong shader:
//   Flat     one colour per triangle: the face normal from the position's
//            derivatives, lit at the provoking vertex (a flat varying), so
//            the light is the same across the triangle; texture varies.
//   Gouraud  lit per vertex with the vertex normal, the diffuse and
//            specular light interpolated and applied to the texture per
//            pixel: smooth, and blind to a highlight inside a triangle.
// Neither reads shadow maps or normal maps, as the hardware of their time
// did not. Compiled for every SIMD target through foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scene/flat_gouraud_shaders.cpp"
#include <hwy/foreach_target.h>

#include "scene/scene_shading.inl"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {

// Diffuse and specular light at a point with normal n seen from the eye:
// every punctual light's Blinn-Phong terms plus the indirect light on the
// diffuse side.
template <class D>
struct ClassicLight {
  Vec3<D> diffuse;
  Vec3<D> specular;
};

template <class D>
ClassicLight<D> classic_light(const Vec3<D>& pos, const Vec3<D>& n, const SceneUniforms& u) {
  const Vec3<D> v = normalize(to_eye(u, pos));
  ClassicLight<D> c{ambient_irradiance(n, u), Vec3<D>(Float<D>(0.0f))};
  for (uint32_t i = 0; i < u.light_count; ++i) {
    const Incoming<D> li = incoming(u.lights[i], pos);
    const brdf::PhongTerms<D> t = brdf::blinn_phong(n, v, li.l, u.specular.w);
    c.diffuse = c.diffuse + li.radiance * t.diffuse;
    c.specular = c.specular + li.radiance * t.specular;
  }
  return c;
}

template <class D>
FragmentOut<D> classic_output(const FragmentIn<D>& frag, const Vec4<D>& color, const Vec2<D>& uv0,
                              const Vec2<D>& uv1, const ClassicLight<D>& light, const SceneUniforms& u) {
  FragmentOut<D> out;
  const Vec4<D> base = base_color(frag, color, uv0, uv1, u);
  if ((u.flags & kFlagMask) != 0) out.discard = base.w < Float<D>(u.alpha_cutoff);
  const Float<D> alpha = (u.flags & (kFlagOpaque | kFlagMask)) != 0 ? Float<D>(1.0f) : base.w;
  const ClassicSurface<D> s = classic_surface(frag, base.rgb(), uv0, uv1, u);
  const Vec3<D> rgb = s.albedo * light.diffuse + s.ks * light.specular + emission(frag, uv0, uv1, u);
  out.color[0] = Vec4<D>(rgb, alpha);
  return out;
}

struct Flat {
  using Uniforms = SceneUniforms;
  static constexpr ShaderFeatures kFeatures{.discards = true,
                                            .one_kernel_per_layout = true,
                                            .color_tiles = kColorTilesFloat,
                                            .depth_tiles = kDepthTilesD32F};
  template <class D>
  using Attributes = SceneAttributes<D>;
  template <class D>
  struct Varyings {
    Vec3<D> pos_world;
    tessera::HWY_NAMESPACE::Flat<Vec3<D>> lit_at;  // the provoking vertex's position
    Vec2<D> uv0;
    Vec2<D> uv1;
    Vec4<D> color;
  };

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    const WorldVertex<D> w = world_vertex<D>(in, u);
    out.pos_world = w.pos;
    out.lit_at = w.pos;
    out.uv0 = in.uv0;
    out.uv1 = in.uv1;
    out.color = in.color;
    return u.view_proj * Vec4<D>(w.pos, 1.0f);
  }

  template <class D>
  HWY_NOINLINE TESSERA_KERNEL_FLATTEN static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    // The face's normal, whatever the mesh's normals say, towards the eye.
    Vec3<D> n = normalize(cross(dFdx(in.pos_world), dFdy(in.pos_world)));
    const Vec3<D> at = in.lit_at;
    n = select(dot(n, to_eye(u, at)) < 0.0f, -n, n);
    return classic_output(frag, in.color, in.uv0, in.uv1, classic_light(at, n, u), u);
  }
};

struct Gouraud {
  using Uniforms = SceneUniforms;
  static constexpr ShaderFeatures kFeatures{.discards = true,
                                            .one_kernel_per_layout = true,
                                            .color_tiles = kColorTilesFloat,
                                            .depth_tiles = kDepthTilesD32F};
  template <class D>
  using Attributes = SceneAttributes<D>;
  template <class D>
  struct Varyings {
    Vec3<D> diffuse;
    Vec3<D> specular;
    Vec2<D> uv0;
    Vec2<D> uv1;
    Vec4<D> color;
  };

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    const WorldVertex<D> w = world_vertex<D>(in, u);
    // Without normals the vertex has none to light with: face the eye.
    const Vec3<D> n = (u.flags & kFlagFlatNormals) != 0 ? normalize(to_eye(u, w.pos)) : normalize(w.normal);
    const ClassicLight<D> c = classic_light(w.pos, n, u);
    out.diffuse = c.diffuse;
    out.specular = c.specular;
    out.uv0 = in.uv0;
    out.uv1 = in.uv1;
    out.color = in.color;
    return u.view_proj * Vec4<D>(w.pos, 1.0f);
  }

  template <class D>
  HWY_NOINLINE TESSERA_KERNEL_FLATTEN static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    return classic_output(frag, in.color, in.uv0, in.uv1, ClassicLight<D>{in.diffuse, in.specular}, u);
  }
};

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::scene::detail, Flat)
TESSERA_REGISTER_SHADER(tessera::scene::detail, Gouraud)
