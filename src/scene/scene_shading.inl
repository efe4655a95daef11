// What the built-in scene shaders share, on SIMD lanes: the vertex stage's
// morphing and skinning, material texture coordinates, punctual lights with
// their falloff, shadow-map lookups with percentage-closer filtering,
// normal and bump maps, and the environment's light. Read once per SIMD
// target by each shader file, after foreach_target.h.
#if defined(TESSERA_SCENE_SHADING_INL_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_SCENE_SHADING_INL_TARGET_
#undef TESSERA_SCENE_SHADING_INL_TARGET_
#else
#define TESSERA_SCENE_SHADING_INL_TARGET_
#endif

#include "scene/scene_shader.hpp"
#include "tessera/brdf.hpp"
#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::scene::detail::HWY_NAMESPACE {
using namespace tessera::HWY_NAMESPACE;
namespace hn = hwy::HWY_NAMESPACE;

// ---- The vertex stage -----------------------------------------------------------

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

// Every scene shader's vertex attributes: SceneVertex's fields in order.
template <class D>
struct SceneAttributes {
  Vec3<D> pos;
  Vec3<D> normal;
  Vec4<D> tangent;
  Vec2<D> uv0;
  Vec2<D> uv1;
  Vec4<D> color;
  Vec4<D> joints0;
  Vec4<D> weights0;
  Vec4<D> joints1;
  Vec4<D> weights1;
  Float<D> vertex_id;
};

// A vertex in world space: position, normal and tangent (w: the
// bitangent's sign), after morph targets and skinning.
template <class D>
struct WorldVertex {
  Vec3<D> pos;
  Vec3<D> normal;
  Vec4<D> tangent;
};

template <class D>
WorldVertex<D> world_vertex(const SceneAttributes<D>& in, const SceneUniforms& u) {
  Vec3<D> pos = in.pos;
  Vec3<D> normal = in.normal;
  Vec3<D> tangent = in.tangent.xyz();
  if (u.morph_count > 0) {
    // Active targets only (the host drops zero weights), each a gather
    // of nine floats per lane at the vertex's index.
    const Int<D> at = to_index(in.vertex_id, (1 << 24) - 1) * Int<D>(int32_t(kMorphFloats));
    for (uint32_t k = 0; k < u.morph_count; ++k) {
      const float* t = u.morph_targets[k];
      const Float<D> w(u.morph_weights[k]);
      auto delta = [&](int first) {
        return Vec3<D>(gather(t, at + Int<D>(first)), gather(t, at + Int<D>(first + 1)),
                       gather(t, at + Int<D>(first + 2)));
      };
      pos = pos + delta(0) * w;
      normal = normal + delta(3) * w;
      tangent = tangent + delta(6) * w;
    }
  }
  WorldVertex<D> out;
  if ((u.flags & kFlagSkinned) != 0) {
    Skin3x4<D> s;
    const int32_t last = int32_t(u.joint_count) - 1;
    add_influences(u.joints, last, in.joints0, in.weights0, s);
    if ((u.flags & kFlagSkinned8) != 0) add_influences(u.joints, last, in.joints1, in.weights1, s);
    for (int r = 0; r < 3; ++r) {
      out.pos[r] = s.m[0][r] * pos.x + s.m[1][r] * pos.y + s.m[2][r] * pos.z + s.m[3][r];
      out.normal[r] = s.m[0][r] * normal.x + s.m[1][r] * normal.y + s.m[2][r] * normal.z;
      out.tangent[r] = s.m[0][r] * tangent.x + s.m[1][r] * tangent.y + s.m[2][r] * tangent.z;
    }
  } else {
    out.pos = (u.model * Vec4<D>(pos, 1.0f)).xyz();
    out.normal = transform_dir(u.normal_matrix, normal);
    const Vec3<D> t = transform_dir(u.model, tangent);
    out.tangent.x = t.x, out.tangent.y = t.y, out.tangent.z = t.z;
  }
  out.tangent.w = in.tangent.w;
  return out;
}

// What the per-pixel shaders (Phong, Pbr) interpolate, and their vertex
// stage: the surface in world space and the material's inputs.
template <class D>
struct SurfaceVaryings {
  Vec3<D> pos_world;
  Vec3<D> n_world;
  Vec4<D> tangent;
  Vec2<D> uv0;
  Vec2<D> uv1;
  Vec4<D> color;
};

template <class D>
Vec4<D> surface_vertex(const SceneAttributes<D>& in, const SceneUniforms& u, SurfaceVaryings<D>& out) {
  const WorldVertex<D> w = world_vertex<D>(in, u);
  out.pos_world = w.pos;
  out.n_world = w.normal;
  out.tangent = w.tangent;
  out.uv0 = in.uv0;
  out.uv1 = in.uv1;
  out.color = (u.flags & kFlagConstantColor) != 0 ? Vec4<D>(Float<D>(1.0f)) : in.color;
  return u.view_proj * Vec4<D>(w.pos, 1.0f);
}

template <class D>
Vec3<D> uniform3(const Vec4f& v) {
  return Vec3<D>(Vec3f{v.x, v.y, v.z});
}

// From pos towards the viewer, not normalised: to the eye's position, or
// (eye.w = 0, orthographic cameras) along the one direction to the viewer.
template <class D>
Vec3<D> to_eye(const SceneUniforms& u, const Vec3<D>& pos) {
  if (u.eye.w == 0.0f) return uniform3<D>(u.eye);
  return uniform3<D>(u.eye) - pos;
}

// ---- Materials ------------------------------------------------------------------

// The texture coordinates of material map `slot`: its UV set through its
// KHR_texture_transform.
template <class D>
Vec2<D> material_uv(const Vec2<D>& uv0, const Vec2<D>& uv1, const SceneUniforms& u, uint32_t slot) {
  const Vec4f& r0 = u.uv_row0[slot];
  const Vec4f& r1 = u.uv_row1[slot];
  const Vec2<D>& uv = r0.w != 0.0f ? uv1 : uv0;
  return Vec2<D>(Float<D>(r0.x) * uv.x + Float<D>(r0.y) * uv.y + Float<D>(r0.z),
                 Float<D>(r1.x) * uv.x + Float<D>(r1.y) * uv.y + Float<D>(r1.z));
}

template <class D>
Vec4<D> material_map(const FragmentIn<D>& frag, const Vec2<D>& uv0, const Vec2<D>& uv1, const SceneUniforms& u,
                     uint32_t slot) {
  return sample(frag.textures[slot], frag.samplers[slot], material_uv(uv0, uv1, u, slot));
}

// Base colour: factor times vertex colour times the base map.
template <class D>
Vec4<D> base_color(const FragmentIn<D>& frag, const Vec4<D>& color, const Vec2<D>& uv0, const Vec2<D>& uv1,
                   const SceneUniforms& u) {
  Vec4<D> base = color * Vec4<D>(u.base_color_factor);
  if ((u.flags & kFlagBaseTexture) != 0) base = base * material_map(frag, uv0, uv1, u, kSlotBase);
  return base;
}

template <class D>
Vec3<D> emission(const FragmentIn<D>& frag, const Vec2<D>& uv0, const Vec2<D>& uv1, const SceneUniforms& u) {
  Vec3<D> e = uniform3<D>(u.emissive);
  if ((u.flags & kFlagEmissiveTexture) != 0) e = e * material_map(frag, uv0, uv1, u, kSlotEmissive).rgb();
  return e;
}

// Blinn-Phong's two colours: the diffuse albedo (the base colour less its
// metal) and the specular colour, which is the material's own (OBJ's Ks
// and its map) or, for metallic-roughness materials
// (kFlagSpecularFromMetal), the reflectance at normal incidence: 4 % for
// the dielectric, the base colour for metal, the metallic factor times the
// map's blue channel per texel.
template <class D>
struct ClassicSurface {
  Vec3<D> albedo;
  Vec3<D> ks;
};

template <class D>
ClassicSurface<D> classic_surface(const FragmentIn<D>& frag, const Vec3<D>& base, const Vec2<D>& uv0,
                                  const Vec2<D>& uv1, const SceneUniforms& u) {
  Float<D> metallic(u.material.x);
  if ((u.flags & kFlagMetalRoughTexture) != 0 && (u.flags & kFlagSpecularFromMetal) != 0)
    metallic = metallic * material_map(frag, uv0, uv1, u, kSlotMetalRough).z;
  metallic = saturate(metallic);
  ClassicSurface<D> s;
  s.albedo = base * (Float<D>(1.0f) - metallic);
  if ((u.flags & kFlagSpecularFromMetal) != 0) {
    s.ks = mix(Vec3<D>(Float<D>(0.04f)), base, metallic);
  } else {
    s.ks = uniform3<D>(u.specular);
    if ((u.flags & kFlagSpecularTexture) != 0) s.ks = s.ks * material_map(frag, uv0, uv1, u, kSlotSpecular).rgb();
  }
  return s;
}

// The occlusion map's factor on indirect light: 1 + strength (ao - 1).
template <class D>
Float<D> occlusion(const FragmentIn<D>& frag, const Vec2<D>& uv0, const Vec2<D>& uv1, const SceneUniforms& u) {
  if ((u.flags & kFlagOcclusionTexture) == 0) return Float<D>(1.0f);
  const Float<D> ao = material_map(frag, uv0, uv1, u, kSlotOcclusion).x;
  return Float<D>(1.0f) + (ao - 1.0f) * u.material.w;
}

// The shading normal, unit length and facing the viewer's side: the
// interpolated normal (or, without normals, the face's from the position's
// derivatives), turned to the back for back faces of double-sided
// surfaces, then tilted by a tangent-space normal map or a height map.
template <class D>
Vec3<D> shading_normal(const FragmentIn<D>& frag, const Vec3<D>& pos, const Vec3<D>& n_in, const Vec4<D>& tangent,
                       const Vec2<D>& uv0, const Vec2<D>& uv1, const SceneUniforms& u) {
  Vec3<D> n;
  if ((u.flags & kFlagFlatNormals) != 0) {
    n = normalize(cross(dFdx(pos), dFdy(pos)));
    // A derived normal's sign follows the screen's winding: face the eye.
    n = select(dot(n, to_eye(u, pos)) < 0.0f, -n, n);
    return n;
  }
  n = normalize(n_in);
  n = select(frag.front_facing, n, -n);
  if ((u.flags & (kFlagNormalTexture | kFlagBumpTexture)) == 0) return n;
  // The tangent frame, Gram-Schmidt against the interpolated normal; the
  // bitangent's sign turns with the face as the normal does.
  const Vec3<D> t_raw = tangent.xyz() - n * dot(n, tangent.xyz());
  const Float<D> t_len2 = dot(t_raw, t_raw);
  const Vec3<D> t = t_raw * inversesqrt(max(t_len2, Float<D>(1e-20f)));
  const Float<D> sign = select(frag.front_facing, tangent.w, -tangent.w);
  const Vec3<D> b = cross(n, t) * select(sign < 0.0f, Float<D>(-1.0f), Float<D>(1.0f));
  Vec3<D> perturbed;
  const Vec2<D> uv = material_uv(uv0, uv1, u, kSlotNormal);
  if ((u.flags & kFlagNormalTexture) != 0) {
    const Vec3<D> m = sample(frag.textures[kSlotNormal], frag.samplers[kSlotNormal], uv).rgb() * 2.0f - 1.0f;
    const Float<D> s(u.material.z);
    perturbed = t * (m.x * s) + b * (m.y * s) + n * m.z;
  } else {
    // Bump mapping: the height's steps to the next texel in u and in v
    // (scaled by the material's bump height) tilt the normal against them.
    const TextureSize size = texture_size(frag.textures[kSlotNormal]);
    const Float<D> du(1.0f / float(size.width)), dv(1.0f / float(size.height));
    const TextureRef& tex = frag.textures[kSlotNormal];
    const SamplerRef& smp = frag.samplers[kSlotNormal];
    const Float<D> h = sample(tex, smp, uv).x;
    const Float<D> hu = sample(tex, smp, Vec2<D>(uv.x + du, uv.y)).x;
    const Float<D> hv = sample(tex, smp, Vec2<D>(uv.x, uv.y + dv)).x;
    const Float<D> s(u.material.z);
    perturbed = n - t * ((hu - h) * s) - b * ((hv - h) * s);
  }
  // Without tangents (a zero attribute) the map cannot be placed: keep n.
  return select(t_len2 > 1e-12f, normalize(perturbed), n);
}

// ---- Lights ---------------------------------------------------------------------

// The direction to a light and the radiance it brings (colour times
// intensity times KHR_lights_punctual's falloff: inverse square within
// the range window clamp(1 - (d / range)^4, 0, 1)^2, and the spot's cone).
template <class D>
struct Incoming {
  Vec3<D> l;
  Vec3<D> radiance;
};

template <class D>
Incoming<D> incoming(const SceneLight& L, const Vec3<D>& pos) {
  Incoming<D> r;
  if (L.position.w == 0.0f) {
    r.l = uniform3<D>(L.position);
    r.radiance = uniform3<D>(L.color);
    return r;
  }
  const Vec3<D> d = uniform3<D>(L.position) - pos;
  const Float<D> dist2 = max(dot(d, d), Float<D>(1e-8f));
  r.l = d * inversesqrt(dist2);
  Float<D> atten = Float<D>(1.0f) / dist2;
  if (L.color.w > 0.0f) {
    const Float<D> r2 = dist2 * (1.0f / (L.color.w * L.color.w));
    const Float<D> win = saturate(Float<D>(1.0f) - r2 * r2);
    atten = atten * win * win;
  }
  if (L.spot.w > 0.0f) {
    const Float<D> t = saturate(dot(uniform3<D>(L.spot), -r.l) * L.spot.w + L.params.x);
    atten = atten * t * t;
  }
  r.radiance = uniform3<D>(L.color) * atten;
  return r;
}

// The fraction of the light that reaches pos: 1 without a shadow map. The
// receiver moves along its geometric normal by the light's normal offset,
// then four bilinear compare taps half a texel apart (each a 2 x 2
// percentage-closer filter) average a 3 x 3 texel tent. Outside the map
// (its border is depth 1) is lit.
template <class D>
Float<D> shadow(const FragmentIn<D>& frag, const SceneLight& L, const Vec3<D>& pos, const Vec3<D>& n) {
  if (L.params.y < 0.0f) return Float<D>(1.0f);
  const uint32_t slot = kSlotShadow0 + uint32_t(L.params.y);
  const Vec3<D> p = pos + n * L.params.z;
  const Vec4<D> s = L.shadow * Vec4<D>(p, 1.0f);
  const Float<D> inv_w = Float<D>(1.0f) / s.w;
  const Vec2<D> uv(s.x * inv_w, s.y * inv_w);
  const Float<D> depth = s.z * inv_w;
  const Float<D> h(0.5f * L.params.w);
  const TextureRef& t = frag.textures[slot];
  const SamplerRef& smp = frag.samplers[slot];
  Float<D> lit = sample_compare(t, smp, Vec2<D>(uv.x - h, uv.y - h), depth);
  lit = lit + sample_compare(t, smp, Vec2<D>(uv.x + h, uv.y - h), depth);
  lit = lit + sample_compare(t, smp, Vec2<D>(uv.x - h, uv.y + h), depth);
  lit = lit + sample_compare(t, smp, Vec2<D>(uv.x + h, uv.y + h), depth);
  // Behind a spot light's projection (w <= 0) nothing is in its map.
  return select(s.w > 0.0f, lit * 0.25f, Float<D>(1.0f));
}

// ---- The environment ------------------------------------------------------------

// environment.hpp's octahedral map: p = (x, z) / (|x| + |y| + |z|), folded
// over the diagonals for y < 0 to (1 - |p.y|, 1 - |p.x|) with p's signs,
// then uv = p / 2 + 1/2 (+Y at the centre).
template <class D>
Vec2<D> octahedral_uv(const Vec3<D>& d) {
  const Float<D> inv = Float<D>(1.0f) / max(abs(d.x) + abs(d.y) + abs(d.z), Float<D>(1e-20f));
  const Float<D> px = d.x * inv, pz = d.z * inv;
  const Float<D> sx = select(px < 0.0f, Float<D>(-1.0f), Float<D>(1.0f));
  const Float<D> sz = select(pz < 0.0f, Float<D>(-1.0f), Float<D>(1.0f));
  const Float<D> fx = (Float<D>(1.0f) - abs(pz)) * sx, fz = (Float<D>(1.0f) - abs(px)) * sz;
  const Mask<D> below = d.y < 0.0f;
  return Vec2<D>(select(below, fx, px) * 0.5f + 0.5f, select(below, fz, pz) * 0.5f + 0.5f);
}

// E(n) / pi from the order-2 harmonics (environment.hpp's basis order and
// constants: Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), Y2-1 (yz), Y20
// (3z^2 - 1), Y21 (xz), Y22 (x^2 - y^2)).
template <class D>
Vec3<D> sh_irradiance(const Vec3<D>& n, const Vec4f* sh) {
  const Float<D> x = n.x, y = n.y, z = n.z;
  const Float<D> basis[9] = {Float<D>(0.282095f), y * 0.488603f, z * 0.488603f, x * 0.488603f,
                             x * y * 1.092548f, y * z * 1.092548f, (z * z * 3.0f - 1.0f) * 0.315392f,
                             x * z * 1.092548f, (x * x - y * y) * 0.546274f};
  Vec3<D> e(Float<D>(0.0f));
  for (int i = 0; i < 9; ++i) e = e + uniform3<D>(sh[i]) * basis[i];
  return max(e, Vec3<D>(Float<D>(0.0f)));
}

// Diffuse light without lights' directions: the environment's irradiance,
// or the constant ambient.
template <class D>
Vec3<D> ambient_irradiance(const Vec3<D>& n, const SceneUniforms& u) {
  if ((u.flags & kFlagEnvironment) != 0) return sh_irradiance(n, u.irradiance_sh);
  return uniform3<D>(u.ambient);
}

}  // namespace tessera::scene::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_SCENE_SHADING_INL_TARGET_
