// The glTF 2.0 metallic-roughness BRDF (the specification's Appendix B) and
// the Blinn-Phong terms, on shader lanes: what the built-in scene shaders
// light with, and what a user's shader can call. Include it after
// <tessera/shader.hpp> in a file compiled through foreach_target.h; like
// that header it is read once per SIMD target.
//
// Conventions: n, v and l are unit vectors from the surface (normal, to the
// eye, to the light); alpha is the GGX width, roughness squared. Every
// function returns finite values for every input in range, grazing and
// back-facing ones included (the dot products are clamped), so a shader
// needs no guards of its own.
#if defined(TESSERA_BRDF_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_BRDF_HPP_TARGET_
#undef TESSERA_BRDF_HPP_TARGET_
#else
#define TESSERA_BRDF_HPP_TARGET_
#endif

#include "tessera/shader.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::HWY_NAMESPACE::brdf {

inline constexpr float kInvPi = 0.318309886183790671538f;

// Trowbridge-Reitz (GGX) normal distribution:
// D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2), for n.h > 0, else 0,
// with d = (n.h)^2 (alpha^2 - 1) + 1 summed as sin^2 + (n.h)^2 alpha^2
// (sin^2 = 1 - (n.h)^2): in a sharp highlight d is about alpha^2 (8e-7 at
// roughness 0.03), which 1 - (n.h)^2 of a float n.h near 1 gives to one
// part in 7 only. `sin2_nh` is |n x h|^2, free of that cancellation
// (evaluate passes it); from n.h alone it is (1 - n.h)(1 + n.h), two
// roundings from the n.h given. The guard on d^2 (0 / 0 for alpha = 0 at
// n.h = 1) sits below the peak's alpha^4 at roughness 0.03 (6.6e-13) and
// bounds D by 1 / (pi 1e-7).
template <class D>
Float<D> distribution_ggx(Float<D> n_dot_h, Float<D> sin2_nh, Float<D> alpha) {
  const Float<D> a2 = alpha * alpha;
  const Float<D> d = sin2_nh + n_dot_h * n_dot_h * a2;
  const Float<D> value = a2 * kInvPi / max(d * d, Float<D>(1e-14f));
  return select(n_dot_h > 0.0f, value, Float<D>(0.0f));
}
template <class D>
Float<D> distribution_ggx(Float<D> n_dot_h, Float<D> alpha) {
  const Float<D> c = min(n_dot_h, Float<D>(1.0f));
  return distribution_ggx(n_dot_h, (1.0f - c) * (1.0f + c), alpha);
}

// Smith's height-correlated masking-shadowing for GGX folded with the
// 1 / (4 n.l n.v) of the microfacet model (glTF's V_GGX, Appendix B.3.2):
// V = 0.5 / (n.v sqrt(a2 + (1 - a2) (n.l)^2) + n.l sqrt(a2 + (1 - a2) (n.v)^2)).
// n.l and n.v are taken as at least 0; the guard keeps V finite where both
// are 0 (shade's n.l factor then makes the light's share 0).
template <class D>
Float<D> visibility_smith_ggx(Float<D> n_dot_l, Float<D> n_dot_v, Float<D> alpha) {
  const Float<D> a2 = alpha * alpha;
  const Float<D> nl = max(n_dot_l, Float<D>(0.0f));
  const Float<D> nv = max(n_dot_v, Float<D>(0.0f));
  const Float<D> sum = nv * sqrt(a2 + (Float<D>(1.0f) - a2) * nl * nl) +
                       nl * sqrt(a2 + (Float<D>(1.0f) - a2) * nv * nv);
  return Float<D>(0.5f) / max(sum, Float<D>(1e-12f));
}

// Schlick's weight (1 - |v.h|)^5.
template <class D>
Float<D> schlick_weight(Float<D> v_dot_h) {
  const Float<D> m = Float<D>(1.0f) - min(abs(v_dot_h), Float<D>(1.0f));
  const Float<D> m2 = m * m;
  return m2 * m2 * m;
}

// Schlick's Fresnel: f0 + (1 - f0) (1 - |v.h|)^5.
template <class D>
Vec3<D> fresnel_schlick(const Vec3<D>& f0, Float<D> v_dot_h) {
  const Float<D> w = schlick_weight(v_dot_h);
  return f0 + (Vec3<D>(Float<D>(1.0f)) - f0) * w;
}

// normalize(v + l), and 0 where v = -l rather than the NaN of normalizing
// the zero vector: n.h and v.h are then 0, so D and the Phong lobe give 0.
// (x86's min and max happen to drop a NaN operand; NEON's keep it.)
template <class D>
Vec3<D> half_vector(const Vec3<D>& v, const Vec3<D>& l) {
  const Vec3<D> s = v + l;
  const Float<D> len2 = dot(s, s);
  return s * select(len2 > 0.0f, inversesqrt(len2), Float<D>(0.0f));
}

// A metallic-roughness surface as the BRDF takes it: the diffuse colour
// (base colour, none for metal), the reflectance at normal incidence (4 %
// for the dielectric, the base colour for metal) and alpha.
template <class D>
struct Surface {
  Vec3<D> diffuse;
  Vec3<D> f0;
  Float<D> alpha;
};

// roughness is clamped to [0.03, 1]: below that the highlight of a
// punctual light is narrower than a pixel and its peak overflows halves.
template <class D>
Surface<D> metallic_roughness(const Vec3<D>& base_color, Float<D> metallic, Float<D> roughness) {
  Surface<D> s;
  const Float<D> m = saturate(metallic);
  s.diffuse = base_color * (Float<D>(1.0f) - m);
  s.f0 = mix(Vec3<D>(Float<D>(0.04f)), base_color, m);
  const Float<D> r = clamp(roughness, Float<D>(0.03f), Float<D>(1.0f));
  s.alpha = r * r;
  return s;
}

// The two lobes of the BRDF for one light direction, without the n.l of
// the rendering equation: f_diffuse = (1 - F) diffuse / pi and f_specular
// = F D V, with F at v.h.
template <class D>
struct Lobes {
  Vec3<D> diffuse;
  Vec3<D> specular;
};

template <class D>
Lobes<D> evaluate(const Surface<D>& s, const Vec3<D>& n, const Vec3<D>& v, const Vec3<D>& l) {
  const Vec3<D> h = half_vector(v, l);
  const Float<D> n_dot_l = dot(n, l);
  const Float<D> n_dot_v = dot(n, v);
  const Float<D> n_dot_h = dot(n, h);
  const Vec3<D> n_cross_h = cross(n, h);
  const Float<D> v_dot_h = dot(v, h);
  const Vec3<D> f = fresnel_schlick(s.f0, v_dot_h);
  Lobes<D> out;
  out.diffuse = (Vec3<D>(Float<D>(1.0f)) - f) * s.diffuse * kInvPi;
  out.specular = f * (distribution_ggx(n_dot_h, dot(n_cross_h, n_cross_h), s.alpha) *
                      visibility_smith_ggx(n_dot_l, n_dot_v, s.alpha));
  return out;
}

// Outgoing radiance from one light of radiance-times-attenuation
// `incoming` along l: (f_diffuse + f_specular) max(n.l, 0) incoming.
template <class D>
Vec3<D> shade(const Surface<D>& s, const Vec3<D>& n, const Vec3<D>& v, const Vec3<D>& l, const Vec3<D>& incoming) {
  const Lobes<D> f = evaluate(s, n, v, l);
  return (f.diffuse + f.specular) * (incoming * max(dot(n, l), Float<D>(0.0f)));
}

// Blinn-Phong, energy-normalized so that it sits on the same scale as the
// BRDF above: diffuse albedo / pi, specular ks (shininess + 8) / (8 pi)
// (n.h)^shininess, both times max(n.l, 0). Returns (diffuse, specular)
// factors that multiply the light's colour.
template <class D>
struct PhongTerms {
  Float<D> diffuse;
  Float<D> specular;
};

template <class D>
PhongTerms<D> blinn_phong(const Vec3<D>& n, const Vec3<D>& v, const Vec3<D>& l, Float<D> shininess) {
  const Float<D> n_dot_l = max(dot(n, l), Float<D>(0.0f));
  const Vec3<D> h = half_vector(v, l);
  const Float<D> n_dot_h = max(dot(n, h), Float<D>(0.0f));
  PhongTerms<D> t;
  t.diffuse = n_dot_l * kInvPi;
  const Float<D> lobe = pow(n_dot_h, shininess) * ((shininess + 8.0f) * (0.125f * kInvPi));
  t.specular = select(n_dot_l > 0.0f, lobe * n_dot_l, Float<D>(0.0f));
  return t;
}

template <class D>
PhongTerms<D> blinn_phong(const Vec3<D>& n, const Vec3<D>& v, const Vec3<D>& l, float shininess) {
  return blinn_phong(n, v, l, Float<D>(shininess));
}

// The Blinn-Phong exponent that matches a GGX roughness near the peak
// (Walter et al.'s Beckmann correspondence: 2 / alpha^2 - 2), with the
// roughness clamped as metallic_roughness does and the exponent to
// [1, 8192]: falling with roughness, 8192 up to 0.125, 1 from 0.904.
inline float phong_shininess(float roughness) {
  const float r = roughness < 0.03f ? 0.03f : roughness > 1.0f ? 1.0f : roughness;
  const float a2 = r * r * r * r;
  const float s = 2.0f / a2 - 2.0f;
  return s < 1.0f ? 1.0f : s > 8192.0f ? 8192.0f : s;
}

}  // namespace tessera::HWY_NAMESPACE::brdf
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_BRDF_HPP_TARGET_
