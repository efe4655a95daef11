// Per-pixel Blinn-Phong with an optional procedural checker, for the
// classic scene. Compiled for every SIMD target through foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "classic_shaders.cpp"
#include <hwy/foreach_target.h>

#include "classic_shaders.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::demos::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;

struct Lit {
  using Uniforms = LitUniforms;
  // The classic scene's targets: 8-bit or float colour (never R8) over
  // D32F; only those kernels are compiled.
  static constexpr ShaderFeatures kFeatures{.color_tiles = kColorTiles8Bit | kColorTilesFloat,
                                            .depth_tiles = kDepthTilesD32F};
  template <class D>
  struct Attributes {
    Vec3<D> pos;
    Vec3<D> normal;
    Vec3<D> color;
  };
  template <class D>
  struct Varyings {
    Vec3<D> pos_world;
    Vec3<D> n_world;
    Vec3<D> color;
  };

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    Vec4<D> pos_world = u.model * Vec4<D>(in.pos, 1.0f);
    out.pos_world = pos_world.xyz();
    out.n_world = transform_dir(u.model, in.normal);
    out.color = in.color * Vec3<D>(Vec3f{u.base_color.x, u.base_color.y, u.base_color.z});
    return u.view_proj * pos_world;
  }

  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    Vec3<D> n = normalize(in.n_world);
    Vec3<D> l(Vec3f{u.light_dir.x, u.light_dir.y, u.light_dir.z});
    Vec3<D> v = normalize(Vec3<D>(Vec3f{u.eye.x, u.eye.y, u.eye.z}) - in.pos_world);
    Vec3<D> h = normalize(l + v);
    Float<D> diffuse = max(dot(n, l), Float<D>(0.0f));
    Float<D> spec = pow(max(dot(n, h), Float<D>(0.0f)), Float<D>(u.params.z)) * u.params.y;
    Vec3<D> albedo = in.color;
    if (u.params.x > 0.0f) {
      // A checker from the world position: cells of 1 / scale.
      Float<D> cx = floor(in.pos_world.x * u.params.x), cz = floor(in.pos_world.z * u.params.x);
      Float<D> parity = fract((cx + cz) * 0.5f);
      albedo = albedo * select(parity > 0.25f, Float<D>(0.55f), Float<D>(1.0f));
    }
    if (u.params.w > 0.0f) {
      // Texture 0 laid over the x-z plane, params.w repeats per unit.
      const Vec2<D> uv(in.pos_world.x * u.params.w, in.pos_world.z * u.params.w);
      albedo = albedo * sample(frag.textures[0], frag.samplers[0], uv).rgb();
    }
    Vec3<D> rgb = albedo * (diffuse * 0.85f + 0.15f) + Vec3<D>(spec);
    FragmentOut<D> out;
    out.color[0] = Vec4<D>(saturate(rgb), Float<D>(u.base_color.w));  // alpha: the object's opacity
    return out;
  }
};

}  // namespace tessera::demos::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::demos, Lit)
