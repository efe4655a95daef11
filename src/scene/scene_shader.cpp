// The scene shader (scene_shader.hpp): skinning and morphing in the vertex
// stage, on all lanes at once (joint matrices and morph deltas gathered per
// lane by index), and base-colour shading in the fragment stage. Compiled
// for every SIMD target through foreach_target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "scene/scene_shader.cpp"
#include <hwy/foreach_target.h>

#include "scene/scene_shader.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;
namespace hn = hwy::HWY_NAMESPACE;

// Lane i of the result is base[index_i].
template <class D>
Float<D> gather(const float* base, Int<D> index) {
  return Float<D>(hn::GatherIndex(D(), base, index.v));
}

// Integer lanes from the float attribute (joint and vertex indices arrive
// as floats), clamped to [0, last] so no lane reads outside the array.
template <class D>
Int<D> to_index(Float<D> f, int32_t last) {
  const hn::RebindToSigned<D> di;
  auto i = hn::ConvertTo(di, hn::Max(f.v, hn::Zero(D())));
  return Int<D>(hn::Min(i, hn::Set(di, last)));
}

// Rows 0-2 of a weighted sum of joint matrices (glTF skins are affine).
template <class D>
struct Skin3x4 {
  Float<D> m[4][3];  // [column][row]
};

template <class D>
void add_influences(const Mat4f* joints, int32_t last, const Vec4<D>& joint, const Vec4<D>& weight,
                    Skin3x4<D>& s) {
  const float* base = &joints[0].m[0][0];
  for (int k = 0; k < 4; ++k) {
    const Int<D> j = to_index(joint[k], last) * Int<D>(16);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) s.m[c][r] += weight[k] * gather(base, j + Int<D>(c * 4 + r));
  }
}

struct Scene {
  using Uniforms = SceneUniforms;
  // glTF's MASK mode discards; the pipeline's alpha test would leave the
  // stored alpha at the texel's instead of opaque. One fragment kernel per
  // tile layout (the one that reads blending and the other fixed-function
  // state), as BLEND draws need it anyway: half the build time of this
  // file, which both CI builds compile.
  static constexpr ShaderFeatures kFeatures{.discards = true, .one_kernel_per_layout = true};
  template <class D>
  struct Attributes {
    Vec3<D> pos;
    Vec3<D> normal;
    Vec2<D> uv0;
    Vec2<D> uv1;
    Vec4<D> color;
    Vec4<D> joints0;
    Vec4<D> weights0;
    Vec4<D> joints1;
    Vec4<D> weights1;
    Float<D> vertex_id;
  };
  template <class D>
  struct Varyings {
    Vec3<D> pos_world;
    Vec3<D> n_world;
    Vec2<D> uv0;
    Vec2<D> uv1;
    Vec4<D> color;
  };

  template <class D>
  static Vec4<D> vertex(const Attributes<D>& in, const Uniforms& u, Varyings<D>& out) {
    Vec3<D> pos = in.pos;
    Vec3<D> normal = in.normal;
    if (u.morph_count > 0) {
      // Active targets only (the host drops zero weights), each a gather
      // of six floats per lane at the vertex's index.
      const Int<D> at = to_index(in.vertex_id, (1 << 24) - 1) * Int<D>(6);
      for (uint32_t k = 0; k < u.morph_count; ++k) {
        const float* t = u.morph_targets[k];
        const Float<D> w(u.morph_weights[k]);
        pos = pos + Vec3<D>(gather(t, at), gather(t, at + Int<D>(1)), gather(t, at + Int<D>(2))) * w;
        normal = normal + Vec3<D>(gather(t, at + Int<D>(3)), gather(t, at + Int<D>(4)), gather(t, at + Int<D>(5))) * w;
      }
    }
    Vec3<D> world, n;
    if ((u.flags & kFlagSkinned) != 0) {
      Skin3x4<D> s;
      const int32_t last = int32_t(u.joint_count) - 1;
      add_influences(u.joints, last, in.joints0, in.weights0, s);
      if ((u.flags & kFlagSkinned8) != 0) add_influences(u.joints, last, in.joints1, in.weights1, s);
      for (int r = 0; r < 3; ++r) {
        world[r] = s.m[0][r] * pos.x + s.m[1][r] * pos.y + s.m[2][r] * pos.z + s.m[3][r];
        n[r] = s.m[0][r] * normal.x + s.m[1][r] * normal.y + s.m[2][r] * normal.z;
      }
    } else {
      world = (u.model * Vec4<D>(pos, 1.0f)).xyz();
      n = transform_dir(u.normal_matrix, normal);
    }
    out.pos_world = world;
    out.n_world = n;
    out.uv0 = in.uv0;
    out.uv1 = in.uv1;
    out.color = in.color;
    return u.view_proj * Vec4<D>(world, 1.0f);
  }

  template <class D>
  static Vec2<D> transform_uv(const Vec2<D>& uv, const Vec4f& r0, const Vec4f& r1) {
    return Vec2<D>(Float<D>(r0.x) * uv.x + Float<D>(r0.y) * uv.y + Float<D>(r0.z),
                   Float<D>(r1.x) * uv.x + Float<D>(r1.y) * uv.y + Float<D>(r1.z));
  }

  template <class D>
  static FragmentOut<D> fragment(const FragmentIn<D>& frag, const Varyings<D>& in, const Uniforms& u) {
    Vec4<D> base = in.color * Vec4<D>(Float<D>(u.base_color_factor.x), Float<D>(u.base_color_factor.y),
                                      Float<D>(u.base_color_factor.z), Float<D>(u.base_color_factor.w));
    if ((u.flags & kFlagBaseTexture) != 0) {
      const Vec2<D> uv = transform_uv((u.flags & kFlagBaseUv1) != 0 ? in.uv1 : in.uv0, u.base_uv_row0, u.base_uv_row1);
      base = base * sample(frag.textures[0], frag.samplers[0], uv);
    }
    Vec3<D> rgb = base.rgb();
    if ((u.flags & kFlagUnlit) == 0) {
      const Vec3<D> eye(Vec3f{u.eye.x, u.eye.y, u.eye.z});
      const Vec3<D> to_eye = eye - in.pos_world;
      Vec3<D> n;
      if ((u.flags & kFlagFlatNormals) != 0) {
        n = cross(dFdx(in.pos_world), dFdy(in.pos_world));
      } else {
        n = in.n_world;
      }
      n = normalize(n);
      // Light the side that faces the eye: double-sided surfaces seen from
      // behind, and derived normals whatever their winding.
      n = select(dot(n, to_eye) < 0.0f, -n, n);
      Vec3<D> light(Vec3f{u.ambient.x, u.ambient.y, u.ambient.z});
      for (uint32_t i = 0; i < u.light_count; ++i) {
        const SceneLight& L = u.lights[i];
        Vec3<D> l;
        Float<D> atten(1.0f);
        if (L.position.w == 0.0f) {
          l = Vec3<D>(Vec3f{L.position.x, L.position.y, L.position.z});
        } else {
          const Vec3<D> d = Vec3<D>(Vec3f{L.position.x, L.position.y, L.position.z}) - in.pos_world;
          const Float<D> dist2 = max(dot(d, d), Float<D>(1e-8f));
          l = d * inversesqrt(dist2);
          atten = Float<D>(1.0f) / dist2;
          if (L.color.w > 0.0f) {
            // KHR_lights_punctual's window: clamp(1 - (d / range)^4, 0, 1)^2.
            const Float<D> r2 = dist2 * (1.0f / (L.color.w * L.color.w));
            const Float<D> win = saturate(Float<D>(1.0f) - r2 * r2);
            atten = atten * win * win;
          }
          if (L.spot.w > 0.0f) {
            const Vec3<D> sd(Vec3f{L.spot.x, L.spot.y, L.spot.z});
            const Float<D> t = saturate(dot(sd, -l) * L.spot.w + L.spot_offset.x);
            atten = atten * t * t;
          }
        }
        const Float<D> ndl = max(dot(n, l), Float<D>(0.0f));
        light = light + Vec3<D>(Vec3f{L.color.x, L.color.y, L.color.z}) * (ndl * atten);
      }
      rgb = rgb * light;
      Vec3<D> emissive(Vec3f{u.emissive.x, u.emissive.y, u.emissive.z});
      if ((u.flags & kFlagEmissiveTexture) != 0) {
        const Vec2<D> uv =
            transform_uv((u.flags & kFlagEmissiveUv1) != 0 ? in.uv1 : in.uv0, u.emissive_uv_row0, u.emissive_uv_row1);
        emissive = emissive * sample(frag.textures[1], frag.samplers[1], uv).rgb();
      }
      rgb = rgb + emissive;
    }
    FragmentOut<D> out;
    if ((u.flags & kFlagMask) != 0) out.discard = base.w < Float<D>(u.alpha_cutoff);
    const Float<D> alpha = (u.flags & (kFlagOpaque | kFlagMask)) != 0 ? Float<D>(1.0f) : base.w;
    out.color[0] = Vec4<D>(rgb, alpha);
    return out;
  }
};

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

TESSERA_REGISTER_SHADER(tessera::scene::detail, Scene)
