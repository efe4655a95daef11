// brdf.hpp on shader lanes: each term of the glTF metallic-roughness BRDF
// against double-precision references written from the glTF 2.0
// specification's Appendix B, white-furnace integrals of its lobes and of
// normalized Blinn-Phong, and finite values on every degenerate input. A
// plain translation unit, so the header is compiled for Highway's static
// target; each call evaluates kLanes inputs at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tessera/math.hpp"
#include "tessera/shader.hpp"
#include "tessera/brdf.hpp"

namespace tessera::test {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
namespace sl = tessera::HWY_NAMESPACE;
namespace brdf = sl::brdf;
using D = sl::Lanes;
using F = sl::Float<D>;
using V3 = sl::Vec3<D>;

constexpr size_t kLanes = hn::MaxLanes(D());
using Lane = std::array<float, kLanes>;

// Float's unit roundoff 2^-24: the tolerances below count roundings in it.
constexpr double kU = 0x1p-24;
constexpr double kPi = tessera::kPi;

// ---- Double-precision vectors and lane packing ---------------------------------
struct Dv {
  double x = 0, y = 0, z = 0;
};
Dv operator+(Dv a, Dv b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Dv operator-(Dv a, Dv b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Dv operator*(Dv a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(Dv a, Dv b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Dv cross(Dv a, Dv b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Dv normalized(Dv a) { return a * (1.0 / std::sqrt(dot(a, a))); }
double at(Dv a, int c) { return c == 0 ? a.x : c == 1 ? a.y : a.z; }

// What a float lane holds of x: the references take exactly the lanes'
// inputs. Through a volatile because GCC 12's SLP vectorizer (-O2 and up,
// SSE4) drops the double -> float -> double round trip of a pair of them.
double as_float(double x) {
  volatile float f = float(x);
  return f;
}
Dv as_float(Dv a) { return {as_float(a.x), as_float(a.y), as_float(a.z)}; }

F lanes(const Lane& a) { return F(hn::LoadU(D(), a.data())); }
Lane values(F f) {
  Lane a;
  hn::StoreU(f.v, D(), a.data());
  return a;
}
template <class Fn>
F lanes_of(Fn&& fn) {
  Lane a;
  for (size_t i = 0; i < kLanes; ++i) a[i] = float(fn(i));
  return lanes(a);
}
template <class Fn>
V3 vec_lanes_of(Fn&& fn) {
  return {lanes_of([&](size_t i) { return fn(i).x; }), lanes_of([&](size_t i) { return fn(i).y; }),
          lanes_of([&](size_t i) { return fn(i).z; })};
}
std::array<Lane, 3> values(const V3& v) { return {values(v.x), values(v.y), values(v.z)}; }

// splitmix64: the same sequence on every platform and standard library.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  Dv unit() {
    for (;;) {
      const Dv p{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double r2 = dot(p, p);
      if (r2 > 1e-4 && r2 <= 1.0) return normalized(p);
    }
  }
  // A unit vector on n's side; one time in eight grazing, n.w in [0, 1e-3].
  Dv toward(Dv n) {
    Dv w = unit();
    if (dot(w, n) < 0) w = w * -1.0;
    if (uniform() < 0.125) {
      const Dv t = w - n * dot(w, n);
      if (dot(t, t) > 1e-6) w = normalized(normalized(t) + n * uniform(0.0, 1e-3));
    }
    return as_float(w);
  }

 private:
  uint64_t state_;
};

// ---- References from the glTF 2.0 specification, Appendix B --------------------
// The header's conventions where the specification writes |x|: n.l and n.v
// below 0 count as 0 (it documents the clamp; the inputs here are in front).
double ref_distribution(double n_dot_h, double alpha) {
  // D = alpha^2 chi+(n.h) / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)
  if (n_dot_h <= 0) return 0;
  const double a2 = alpha * alpha;
  const double d = n_dot_h * n_dot_h * (a2 - 1) + 1;
  return a2 / (kPi * d * d);
}
double ref_visibility(double n_dot_l, double n_dot_v, double alpha) {
  // Height-correlated Smith: V = 1 / (2 (|n.v| sqrt(a2 + (1 - a2) (n.l)^2)
  //                                    + |n.l| sqrt(a2 + (1 - a2) (n.v)^2))).
  // The header floors that sum at 1e-12 (V at most 5e11, so F D V times any
  // light stays finite); only n.l and n.v both below 1e-12 / alpha reach it.
  const double a2 = alpha * alpha;
  const double nl = std::max(n_dot_l, 0.0), nv = std::max(n_dot_v, 0.0);
  const double sum = nv * std::sqrt(a2 + (1 - a2) * nl * nl) + nl * std::sqrt(a2 + (1 - a2) * nv * nv);
  return 0.5 / std::max(sum, 1e-12);
}
double ref_fresnel(double f0, double v_dot_h) {
  // F = f0 + (1 - f0) (1 - |v.h|)^5
  const double m = 1 - std::min(std::abs(v_dot_h), 1.0);
  return f0 + (1 - f0) * m * m * m * m * m;
}

struct RefSurface {
  Dv diffuse, f0;
  double alpha = 0;
};
// c_diff = mix(base, 0, metallic), f0 = mix(0.04, base, metallic), alpha =
// roughness^2, with metallic in [0, 1] and roughness in [0.03, 1] (the
// header's documented clamps), in double from the float inputs.
RefSurface ref_surface(Dv base, double metallic, double roughness) {
  const double m = std::clamp(metallic, 0.0, 1.0);
  const double r = std::clamp(roughness, as_float(0.03), 1.0);
  return {base * (1 - m), Dv{0.04, 0.04, 0.04} * (1 - m) + base * m, r * r};
}

// What a BRDF of (n, v, l) depends on, with h = normalize(v + l) and n taken
// as the direction it stands for (a float unit vector is 1 +- 2^-24 long,
// which 1 - (n.h)^2 would magnify in a sharp highlight): n.l, n.v, v.h and
// the angle between n and h as its cosine and sine.
struct Dots {
  double nl, nv, nh, sin_nh, vh;
};
Dots dots_of(Dv n, Dv v, Dv l) {
  const Dv nn = normalized(n), h = normalized(v + l), c = cross(nn, h);
  return {dot(nn, l), dot(nn, v), dot(nn, h), std::sqrt(dot(c, c)), dot(v, h)};
}
// f_diffuse = (1 - F) c_diff / pi and f_specular = F D V, channel c.
struct RefLobes {
  double diffuse, specular;
};
RefLobes ref_lobes(const RefSurface& s, int c, const Dots& d) {
  const double f = ref_fresnel(at(s.f0, c), d.vh);
  return {(1 - f) * at(s.diffuse, c) / kPi,
          f * ref_distribution(d.nh, s.alpha) * ref_visibility(d.nl, d.nv, s.alpha)};
}

// How far g can move when each argument moves by its error bound, one at a
// time, the changes summed (first order): the spread of an exact evaluation
// over inputs that carry float rounding. x[i] never goes above hi[i].
template <size_t N, class G>
double spread(G&& g, const std::array<double, N>& x, const std::array<double, N>& err,
              const std::array<double, N>& hi) {
  const double g0 = g(x);
  double total = 0;
  for (size_t i = 0; i < N; ++i) {
    std::array<double, N> up = x, down = x;
    up[i] = std::min(x[i] + err[i], hi[i]);
    down[i] = x[i] - err[i];
    total += std::max(std::abs(g(up) - g0), std::abs(g(down) - g0));
  }
  return total;
}

// ---- 1. Each term against the specification ---------------------------------------
constexpr uint64_t kSeed = 0x7E55E4A;
constexpr int kBatches = 2048;  // kBatches * kLanes random inputs per test

double power12(double x) {
  const double x3 = x * x * x;
  return x3 * x3 * x3 * x3;
}
// A roughness as the float a material holds, in [0.03, 1].
double random_roughness(Rng& rng) { return as_float(rng.uniform(0.03, 1.0)); }

TEST(BrdfTerms, DistributionMatchesSpecification) {
  SCOPED_TRACE(testing::Message() << "seed " << kSeed);
  Rng rng(kSeed);
  for (int b = 0; b < kBatches; ++b) {
    Lane nh{}, alpha{};
    for (size_t i = 0; i < kLanes; ++i) {
      const double r = random_roughness(rng);
      alpha[i] = float(r * r);
      // Half the inputs in the highlight: 1 - x^12 puts a quarter of them
      // within 1e-7 of 1, where a sharp lobe peaks.
      nh[i] = float(rng.uniform() < 0.5 ? rng.uniform() : 1 - power12(rng.uniform()));
    }
    const Lane got = values(brdf::distribution_ggx(lanes(nh), lanes(alpha)));
    for (size_t i = 0; i < kLanes; ++i) {
      const double want = ref_distribution(nh[i], alpha[i]);
      // d = (1 - n.h)(1 + n.h) + (n.h)^2 a2 sums two non-negative terms of
      // 3 roundings each, d^2 doubles that, and a2, 1 / pi and the division
      // add 4: 14 roundings, 24 ulps with margin, uniformly over the lobe.
      ASSERT_NEAR(got[i], want, 24 * kU * want) << "D(n.h " << nh[i] << ", alpha " << alpha[i] << ")";
    }
  }
}

TEST(BrdfTerms, DistributionPeakIsOneOverPiAlphaSquared) {
  // At n.h = 1, D = 1 / (pi alpha^2) for every roughness down to 0.03, whose
  // d^2 = alpha^4 = 6.6e-13 a guard against 0 / 0 must stay below. d = a2
  // then takes 2 roundings and the rest 4: 16 ulps.
  for (int k = 0; k <= 97; ++k) {
    const float r = 0.03f + 0.01f * float(k);
    const float alpha = r * r;
    const double a2 = double(alpha) * alpha;
    const double got = values(brdf::distribution_ggx(F(1.0f), F(alpha)))[0];
    EXPECT_NEAR(got, 1 / (kPi * a2), 16 * kU / (kPi * a2)) << "roughness " << r;
  }
}

TEST(BrdfTerms, VisibilityMatchesSpecification) {
  SCOPED_TRACE(testing::Message() << "seed " << kSeed);
  Rng rng(kSeed + 1);
  // A quarter of the cosines grazing, x^12 (a quarter of those below 1e-7).
  auto cosine = [&] { return rng.uniform() < 0.25 ? power12(rng.uniform()) : rng.uniform(); };
  for (int b = 0; b < kBatches; ++b) {
    Lane nl{}, nv{}, alpha{};
    for (size_t i = 0; i < kLanes; ++i) {
      const double r = random_roughness(rng);
      alpha[i] = float(r * r);
      nl[i] = float(cosine());
      nv[i] = float(cosine());
    }
    const Lane got = values(brdf::visibility_smith_ggx(lanes(nl), lanes(nv), lanes(alpha)));
    for (size_t i = 0; i < kLanes; ++i) {
      const double want = ref_visibility(nl[i], nv[i], alpha[i]);
      // Sums and products of non-negative terms and two square roots: about
      // 12 roundings and no cancellation, so 24 ulps relative.
      ASSERT_NEAR(got[i], want, 24 * kU * want)
          << "V(n.l " << nl[i] << ", n.v " << nv[i] << ", alpha " << alpha[i] << ")";
    }
  }
}

TEST(BrdfTerms, FresnelMatchesSpecification) {
  SCOPED_TRACE(testing::Message() << "seed " << kSeed);
  Rng rng(kSeed + 2);
  for (int b = 0; b < kBatches; ++b) {
    std::array<Dv, kLanes> f0;
    Lane vh{};
    for (size_t i = 0; i < kLanes; ++i) {
      f0[i] = as_float(Dv{rng.uniform(), rng.uniform(), rng.uniform()});
      // |v.h| is what counts: some negative, some at 0 and 1.
      const double u = rng.uniform();
      vh[i] = float(u < 0.05 ? 0.0 : u < 0.1 ? 1.0 : rng.uniform(-1.0, 1.0));
    }
    const auto got = values(brdf::fresnel_schlick(vec_lanes_of([&](size_t i) { return f0[i]; }), lanes(vh)));
    for (size_t i = 0; i < kLanes; ++i) {
      for (int c = 0; c < 3; ++c) {
        const double want = ref_fresnel(at(f0[i], c), vh[i]);
        // 1 - |v.h| is exact for |v.h| >= 0.5 and one rounding below; then
        // 4 products and f0 + (1 - f0) w, all terms non-negative: 16 ulps.
        ASSERT_NEAR(got[c][i], want, 16 * kU * want) << "F(f0 " << at(f0[i], c) << ", v.h " << vh[i] << ")";
      }
    }
  }
}

// A random shading case: a surface and n, v, l with v and l in front of n;
// a quarter of them with l near v's mirror direction, in the highlight.
struct Case {
  Dv base, incoming, n, v, l;
  double metallic = 0, roughness = 0;
};
Case random_case(Rng& rng) {
  Case k;
  k.base = as_float(Dv{rng.uniform(), rng.uniform(), rng.uniform()});
  k.incoming = as_float(Dv{rng.uniform(0, 4), rng.uniform(0, 4), rng.uniform(0, 4)});
  k.metallic = as_float(rng.uniform());
  k.roughness = random_roughness(rng);
  k.n = as_float(rng.unit());
  k.v = rng.toward(k.n);
  k.l = rng.toward(k.n);
  if (rng.uniform() < 0.25) {
    const double alpha = k.roughness * k.roughness;
    const Dv h = normalized(k.n + rng.unit() * (alpha * rng.uniform()));
    const Dv mirror = h * (2 * dot(k.v, h)) - k.v;
    if (dot(mirror, k.n) > 0) k.l = as_float(normalized(mirror));
  }
  return k;
}

TEST(BrdfTerms, EvaluateAndShadeMatchSpecification) {
  SCOPED_TRACE(testing::Message() << "seed " << kSeed);
  Rng rng(kSeed + 3);
  for (int b = 0; b < kBatches; ++b) {
    std::array<Case, kLanes> k;
    for (auto& c : k) c = random_case(rng);
    const auto s = brdf::metallic_roughness(vec_lanes_of([&](size_t i) { return k[i].base; }),
                                            lanes_of([&](size_t i) { return k[i].metallic; }),
                                            lanes_of([&](size_t i) { return k[i].roughness; }));
    const V3 n = vec_lanes_of([&](size_t i) { return k[i].n; });
    const V3 v = vec_lanes_of([&](size_t i) { return k[i].v; });
    const V3 l = vec_lanes_of([&](size_t i) { return k[i].l; });
    const auto lobes = brdf::evaluate(s, n, v, l);
    const auto diffuse = values(lobes.diffuse), specular = values(lobes.specular);
    const auto shaded = values(brdf::shade(s, n, v, l, vec_lanes_of([&](size_t i) { return k[i].incoming; })));
    for (size_t i = 0; i < kLanes; ++i) {
      const RefSurface rs = ref_surface(k[i].base, k[i].metallic, k[i].roughness);
      const Dots d = dots_of(k[i].n, k[i].v, k[i].l);
      for (int c = 0; c < 3; ++c) {
        const RefLobes want = ref_lobes(rs, c, d);
        // The lanes' inputs to the terms carry rounding: n.l and n.v are
        // float dot products of float unit vectors (6 ulps of 1);
        // h = normalize(v + l) and n x h point within 8 ulps of a radian of
        // the true directions, and v.h carries 12. The tolerance is twice
        // the reference's spread over those, h's error taken as a rotation
        // of the angle between n and h (its sine and cosine move together,
        // as they do in the lanes), plus 32 ulps of the terms' own
        // arithmetic. 1 - F cancels where F nears 1, so the diffuse lobe's
        // absolute error scales with c_diff / pi, not with the result.
        const std::array<double, 4> x{d.nl, d.nv, 0.0, d.vh}, err{6 * kU, 6 * kU, 8 * kU, 12 * kU},
            hi{1, 1, 1, 1};
        auto lobe = [&](bool spec) {
          return [&, spec](const std::array<double, 4>& y) {
            const double nh = d.nh * (1 - y[2] * y[2] / 2) - d.sin_nh * y[2];
            const RefLobes r = ref_lobes(rs, c, {y[0], y[1], nh, 0, y[3]});
            return spec ? r.specular : r.diffuse;
          };
        };
        const double tol_d =
            2 * spread<4>(lobe(false), x, err, hi) + 32 * kU * (want.diffuse + at(rs.diffuse, c) / kPi);
        const double tol_s = 2 * spread<4>(lobe(true), x, err, hi) + 32 * kU * want.specular;
        ASSERT_NEAR(diffuse[c][i], want.diffuse, tol_d) << "lane " << i << " channel " << c << " batch " << b;
        ASSERT_NEAR(specular[c][i], want.specular, tol_s) << "lane " << i << " channel " << c << " batch " << b;
        // shade = (f_diffuse + f_specular) max(n.l, 0) incoming.
        const double nl = std::max(d.nl, 0.0), inc = at(k[i].incoming, c);
        const double want_shade = (want.diffuse + want.specular) * nl * inc;
        const double tol_shade =
            ((tol_d + tol_s) * nl + (want.diffuse + want.specular) * 6 * kU) * inc + 8 * kU * want_shade;
        ASSERT_NEAR(shaded[c][i], want_shade, tol_shade) << "lane " << i << " channel " << c << " batch " << b;
      }
    }
  }
}

// ---- 2. White furnace ------------------------------------------------------------------
// Directional albedos, the integral over l of a lobe times n.l, by midpoint
// quadrature on a grid x grid set of directions. n = +z, v in the xz plane.
constexpr Dv kNormal{0, 0, 1};
Dv view_at(double degrees) {
  const double t = degrees * kPi / 180;
  return as_float(Dv{tessera::sin(t), 0, tessera::cos(t)});
}

// One quadrature node: a light direction and its weight (zero: skipped).
struct Node {
  Dv l = kNormal;
  double weight = 0;
};

// The specular lobe's nodes: (t, phi) on the grid maps to h with density
// D(h) n.h, since cos^2 theta_h = (1 - t) / (1 + (a2 - 1) t) inverts GGX's
// cumulative distribution; l = reflect(-v, h) and d omega_l = 4 v.h
// d omega_h, so a node weighs 4 (v.h) (n.l) / (D(h) n.h count), D in double.
// Directions below the horizon weigh 0.
Node specular_node(double alpha, Dv v, size_t grid, size_t index) {
  const double t = (double(index / grid) + 0.5) / double(grid);
  const double phi = 2 * kPi * (double(index % grid) + 0.5) / double(grid);
  const double a2 = alpha * alpha;
  const double c2 = (1 - t) / (1 + (a2 - 1) * t);
  const double c = std::sqrt(c2), s = std::sqrt(std::max(0.0, 1 - c2));
  const Dv h{s * tessera::cos(phi), s * tessera::sin(phi), c};
  const double vh = dot(v, h);
  const Dv dir = h * (2 * vh) - v;
  Node node;
  if (vh <= 0 || dir.z <= 0) return node;
  node.l = as_float(normalized(dir));
  node.weight = 4 * vh * node.l.z / (ref_distribution(c, alpha) * c * double(grid * grid));
  return node;
}
// The diffuse lobe's: cosine-weighted, cos theta_l = sqrt(s) for (s, phi) on
// the grid, so every node weighs pi / count (its density carries the n.l).
Node diffuse_node(size_t grid, size_t index) {
  const double s = (double(index / grid) + 0.5) / double(grid);
  const double phi = 2 * kPi * (double(index % grid) + 0.5) / double(grid);
  const double r = std::sqrt(1 - s);
  return {as_float(Dv{r * tessera::cos(phi), r * tessera::sin(phi), std::sqrt(s)}), kPi / double(grid * grid)};
}

// The sum over nodes of weight * lobe(l), the lobe evaluated kLanes nodes at
// a time (the last group padded with weight 0).
template <class Nodes, class Lobe>
double integrate(size_t count, Nodes&& node_at, Lobe&& lobe) {
  double sum = 0;
  for (size_t first = 0; first < count; first += kLanes) {
    std::array<Node, kLanes> nodes{};
    for (size_t i = 0; i < kLanes && first + i < count; ++i) nodes[i] = node_at(first + i);
    const Lane f = values(lobe(nodes, vec_lanes_of([&](size_t i) { return nodes[i].l; })));
    for (size_t i = 0; i < kLanes; ++i) sum += nodes[i].weight * f[i];
  }
  return sum;
}

constexpr size_t kGrid = 160;  // 25600 nodes per integral

brdf::Surface<D> lanes_surface(double base, double metallic, double roughness) {
  return brdf::metallic_roughness(V3(F(float(base))), F(float(metallic)), F(float(roughness)));
}
// The lanes' albedo of one lobe (red channel) of `s` seen from v.
double lanes_albedo(const brdf::Surface<D>& s, Dv v, bool specular) {
  const V3 n = vec_lanes_of([](size_t) { return kNormal; });
  const V3 vl = vec_lanes_of([&](size_t) { return v; });
  auto lobe = [&](const std::array<Node, kLanes>&, const V3& l) {
    const auto f = brdf::evaluate(s, n, vl, l);
    return specular ? f.specular.x : f.diffuse.x;
  };
  const double alpha = values(s.alpha)[0];
  if (specular) return integrate(kGrid * kGrid, [&](size_t i) { return specular_node(alpha, v, kGrid, i); }, lobe);
  return integrate(kGrid * kGrid, [&](size_t i) { return diffuse_node(kGrid, i); }, lobe);
}
// The same integral of the reference BRDF, in double throughout.
double ref_albedo(const RefSurface& s, Dv v, bool specular) {
  double sum = 0;
  for (size_t i = 0; i < kGrid * kGrid; ++i) {
    const Node node = specular ? specular_node(s.alpha, v, kGrid, i) : diffuse_node(kGrid, i);
    if (node.weight == 0) continue;
    const RefLobes f = ref_lobes(s, 0, dots_of(kNormal, v, node.l));
    sum += node.weight * (specular ? f.specular : f.diffuse);
  }
  return sum;
}

constexpr double kViews[] = {0, 30, 60, 80, 88};  // degrees from n

// The quadrature's own error, against a grid 4 times finer: under 2e-4
// where an albedo nears 1, up to 1e-2 at 88 degrees, where the horizon cuts
// through the lobe. So albedos are held to 1 + 1e-3, and lower bounds sit
// 0.01 or more below both grids' values.
constexpr double kQuadrature = 1e-3;

// Two albedos known in closed form: 1 for a metal at roughness 0.03 seen
// head-on (a near-mirror), and 1 - ln 2 at roughness 1 (D = 1 / pi and V =
// 1 / (2 (1 + n.l)), so E = the integral of mu / (1 + mu) over [0, 1]).

TEST(BrdfFurnace, QuadratureIntegratesKnownAlbedos) {
  EXPECT_NEAR(ref_albedo(ref_surface({1, 1, 1}, 1, as_float(0.03)), kNormal, true), 1.0, 2e-5);
  EXPECT_NEAR(ref_albedo(ref_surface({1, 1, 1}, 1, 1.0), kNormal, true), 1 - 0.69314718055994531, 2e-5);
}

TEST(BrdfFurnace, WhiteMetalKeepsAtMostTheEnergyItReceives) {
  // F0 = 1, so F = 1 and the albedo is the GGX lobe's single scattering
  // alone: at most 1, and short of it by the energy that scatters more than
  // once, which single scattering drops. The lower bounds are the
  // reference's least albedos over these views less 0.01 or more (measured:
  // 0.9995, 0.951, 0.895, 0.856, 0.627, 0.307).
  struct Row {
    double roughness, lower;
  };
  constexpr Row kRows[] = {{0.03, 0.99}, {0.1, 0.94}, {0.25, 0.88}, {0.5, 0.84}, {0.75, 0.61}, {1.0, 0.30}};
  double previous_head_on = 2;
  for (const Row& row : kRows) {
    for (double view : kViews) {
      SCOPED_TRACE(testing::Message() << "roughness " << row.roughness << ", view " << view << " deg");
      const Dv v = view_at(view);
      const double got = lanes_albedo(lanes_surface(1, 1, row.roughness), v, true);
      const double want = ref_albedo(ref_surface({1, 1, 1}, 1, as_float(row.roughness)), v, true);
      // Through the same nodes, the lanes and the reference differ only by
      // float evaluation: 1e-5 of the albedo.
      EXPECT_NEAR(got, want, 1e-5);
      EXPECT_LE(got, 1 + kQuadrature);
      EXPECT_GE(got, row.lower);
      if (view == 0) {
        // Head-on, more roughness loses more energy.
        EXPECT_LT(got, previous_head_on);
        previous_head_on = got;
      }
    }
  }
}

TEST(BrdfFurnace, WhiteDielectricConservesEnergyNearNormalIncidence) {
  // Base 1, metallic 0: the specular lobe with F0 = 0.04 plus the diffuse
  // one weighted by 1 - F(v.h). Near normal incidence that sums to at most
  // 1. The specification warns that this coupling is not energy conserving
  // in general, and it is not towards grazing views, where the Fresnel-lit
  // specular lobe adds to a diffuse lobe that 1 - F(v.h) barely dims:
  // the sum reaches 1.03 at 60 degrees and 1.78 at 88 (roughness 0.03);
  // those views are held to the reference and to 1.85.
  for (double roughness : {0.03, 0.1, 0.25, 0.5, 0.75, 1.0}) {
    for (double view : kViews) {
      SCOPED_TRACE(testing::Message() << "roughness " << roughness << ", view " << view << " deg");
      const Dv v = view_at(view);
      const auto s = lanes_surface(1, 0, roughness);
      const RefSurface rs = ref_surface({1, 1, 1}, 0, as_float(roughness));
      const double spec = lanes_albedo(s, v, true), diff = lanes_albedo(s, v, false);
      EXPECT_NEAR(spec, ref_albedo(rs, v, true), 1e-5);
      EXPECT_NEAR(diff, ref_albedo(rs, v, false), 1e-5);
      EXPECT_LE(spec + diff, view <= 30 ? 1 + kQuadrature : 1.85);
    }
  }
}

TEST(BrdfFurnace, LambertLobeIntegratesToOne) {
  // The diffuse lobe with its Fresnel factor divided out (in double, from
  // the reference) is c_diff / pi; for a white dielectric that integrates
  // to 1. The cosine-weighted nodes integrate a constant exactly, so what
  // is left is the lanes' float error.
  for (double view : kViews) {
    SCOPED_TRACE(testing::Message() << "view " << view << " deg");
    const Dv v = view_at(view);
    const auto s = lanes_surface(1, 0, 0.5);
    const V3 n = vec_lanes_of([](size_t) { return kNormal; });
    const V3 vl = vec_lanes_of([&](size_t) { return v; });
    const double albedo = integrate(
        kGrid * kGrid, [&](size_t i) { return diffuse_node(kGrid, i); },
        [&](const std::array<Node, kLanes>& nodes, const V3& l) {
          const F lambert = brdf::evaluate(s, n, vl, l).diffuse.x;
          return lambert /
                 lanes_of([&](size_t i) { return 1 - ref_fresnel(0.04, dots_of(kNormal, v, nodes[i].l).vh); });
        });
    EXPECT_NEAR(albedo, 1.0, 1e-5);
  }
}

// ---- 3. Blinn-Phong ---------------------------------------------------------------------
// Head-on (v = n) the normalized lobe's albedo has a closed form: h at
// theta_h sends l to 2 theta_h, so n.l = 2 c^2 - 1 (c = n.h) and d omega_l
// = 4 c d omega_h, and
//   E(s) = (s + 8) / (8 pi) 2 pi integral from 1/sqrt 2 to 1 of c^s (2 c^2 - 1) 4 c dc
//        = (s + 8) (2 (1 - 2^-(s+4)/2) / (s + 4) - (1 - 2^-(s+2)/2) / (s + 2)),
// computed for whole s by products.
double phong_albedo_head_on(int s) {
  double c0_s2 = 0.5;  // (1 / sqrt 2)^(s + 2)
  for (int i = 0; i < s; ++i) c0_s2 *= 0.70710678118654752;
  const double c0_s4 = c0_s2 * 0.5;
  return (s + 8) * (2 * (1 - c0_s4) / (s + 4) - (1 - c0_s2) / (s + 2));
}

TEST(BlinnPhong, HeadOnAlbedoMatchesItsClosedForm) {
  // The (s + 8) / (8 pi) normalization is approximate: the closed form
  // rises from 1.024 at s = 1 to 1.075 at s = 8 to 10 and falls back to
  // 1.002 at s = 1000, never below 1 nor above 1.08. The lanes integrate h = (sqrt(1 - c^2) cos phi, ..., c)
  // with c = 1 - x^2 on a midpoint grid in x (fine enough for the s = 1000
  // lobe, 0.03 wide in x) and 16 values of phi, and must match it to 2e-4.
  constexpr size_t kSteps = 2048, kPhi = 16;
  const double x_max = std::sqrt(1 - 0.70710678118654752);  // n.l = 0 beyond
  const V3 n = vec_lanes_of([](size_t) { return kNormal; });
  for (int shininess : {1, 2, 4, 10, 32, 100, 300, 1000}) {
    SCOPED_TRACE(testing::Message() << "shininess " << shininess);
    const double albedo = integrate(
        kSteps * kPhi,
        [&](size_t index) {
          const double x = x_max * (double(index / kPhi) + 0.5) / double(kSteps);
          const double phi = 2 * kPi * (double(index % kPhi) + 0.5) / double(kPhi);
          const double c = 1 - x * x, s = std::sqrt(1 - c * c);
          const Dv h{s * tessera::cos(phi), s * tessera::sin(phi), c};
          // d omega_l = 4 c d omega_h, d omega_h = dc dphi = 2 x dx dphi.
          return Node{as_float(h * (2 * c) - kNormal), 4 * c * 2 * x * (x_max / kSteps) * (2 * kPi / kPhi)};
        },
        [&](const std::array<Node, kLanes>&, const V3& l) {
          return brdf::blinn_phong(n, n, l, float(shininess)).specular;
        });
    const double want = phong_albedo_head_on(shininess);
    EXPECT_NEAR(albedo, want, 2e-4);
    EXPECT_GT(albedo, 1.0);
    EXPECT_LT(albedo, 1.08);
  }
}

TEST(BlinnPhong, DiffuseIntegratesToOne) {
  // n.l / pi over the hemisphere, on a midpoint grid in (cos theta_l, phi),
  // exact for a term linear in cos theta_l: what is left is float error.
  constexpr size_t kSteps = 256, kPhi = 64;
  const V3 n = vec_lanes_of([](size_t) { return kNormal; });
  for (double view : kViews) {
    const V3 v = vec_lanes_of([&](size_t) { return view_at(view); });
    const double albedo = integrate(
        kSteps * kPhi,
        [&](size_t index) {
          const double mu = (double(index / kPhi) + 0.5) / double(kSteps);
          const double phi = 2 * kPi * (double(index % kPhi) + 0.5) / double(kPhi);
          const double r = std::sqrt(1 - mu * mu);
          return Node{as_float(Dv{r * tessera::cos(phi), r * tessera::sin(phi), mu}), 2 * kPi / double(kSteps * kPhi)};
        },
        [&](const std::array<Node, kLanes>&, const V3& l) { return brdf::blinn_phong(n, v, l, 32.0f).diffuse; });
    EXPECT_NEAR(albedo, 1.0, 1e-5) << "view " << view << " deg";
  }
}

TEST(BlinnPhong, ShininessFallsWithRoughnessWithinItsClamps) {
  // 2 / alpha^2 - 2 (alpha = roughness^2) with roughness clamped to
  // [0.03, 1] and the exponent to [1, 8192]: 8192 up to roughness 0.125,
  // 1 from 0.904 on, strictly falling between.
  float previous = brdf::phong_shininess(-1.0f);
  EXPECT_EQ(previous, 8192.0f);
  EXPECT_EQ(brdf::phong_shininess(0.0f), 8192.0f);
  EXPECT_EQ(brdf::phong_shininess(1.0f), 1.0f);
  EXPECT_EQ(brdf::phong_shininess(2.0f), 1.0f);
  for (int k = 0; k <= 1500; ++k) {
    const float r = 0.001f * float(k);
    const float s = brdf::phong_shininess(r);
    SCOPED_TRACE(testing::Message() << "roughness " << r);
    ASSERT_GE(s, 1.0f);
    ASSERT_LE(s, 8192.0f);
    ASSERT_LE(s, previous);
    if (r > 0.13f && r < 0.9f) {
      const double a2 = double(r) * r * r * r;
      ASSERT_LT(s, previous);
      // r^4 takes 3 roundings, 2 / a2 one, - 2 one more: 8 ulps of 2 / a2.
      ASSERT_NEAR(s, 2 / a2 - 2, 8 * kU * (2 / a2));
    }
    previous = s;
  }
}

// ---- 4. Degenerate inputs -----------------------------------------------------------------
// n = +z throughout; each case a (v, l) pair at a boundary of the domain.
struct Pair {
  Dv v, l;
};
const std::vector<Pair>& degenerate_pairs() {
  static const std::vector<Pair> pairs = {
      {{0, 0, 1}, {1, 0, 0}},                       // n.l = 0
      {{1, 0, 0}, {0, 0, 1}},                       // n.v = 0
      {{1, 0, 0}, {1, 0, 0}},                       // both grazing, v = l
      {{1, 0, 0}, {-1, 0, 0}},                      // both grazing, v = -l: v + l = 0
      {{0, 0, -1}, {0, 0, 1}},                      // v = -l, the view from behind
      {{0, 0, 1}, {0, 0, -1}},                      // v = -l, the light from behind
      {{0.6, 0, 0.8}, {0.3, 0.2, -0.9327379}},      // back-facing light
      {{0.6, 0, 0.8}, {0, 0, -1}},                  // the light straight behind
      {{0, 0, 1}, {0, 0, 1}},                       // v = l = n
      {{0.48, 0.6, 0.64}, {0.48, 0.6, 0.64}},       // v = l
      {{0.6, 0, -0.8}, {0, 0.6, 0.8}},              // back-facing view
      {{0, 0, 1}, {1, 0, 1e-30}},                   // n.l tiny but positive
      {{0, 0, 1}, {1, 0, -1e-30}},                  // n.l tiny and negative
  };
  return pairs;
}

bool all_finite(const Lane& a) {
  return std::all_of(a.begin(), a.end(), [](float x) { return std::isfinite(x); });
}

TEST(BrdfEdges, EveryTermIsFiniteOnDegenerateInputs) {
  // Surfaces at the ends of their ranges and beyond: roughness 0 (clamped
  // to 0.03) to 2, metallic -1 to 2, black and white bases; and raw
  // surfaces with alpha 0 and 1, which metallic_roughness never makes.
  struct Material {
    double base, metallic, roughness;
  };
  const Material materials[] = {{1, 1, 0},    {1, 0, 0},    {0, 0, 0.03}, {1, 0.5, 1}, {1, -1, 2},
                                {0.5, 2, -1}, {0, 1, 1},    {1, 0, 1}};
  std::vector<brdf::Surface<D>> surfaces;
  for (const Material& m : materials) surfaces.push_back(lanes_surface(m.base, m.metallic, m.roughness));
  surfaces.push_back({V3(F(1.0f)), V3(F(0.04f)), F(0.0f)});
  surfaces.push_back({V3(F(1.0f)), V3(F(1.0f)), F(1.0f)});

  const V3 n = vec_lanes_of([](size_t) { return kNormal; });
  const auto& pairs = degenerate_pairs();
  for (size_t first = 0; first < pairs.size(); first += kLanes) {
    // This group of pairs, the last repeated to fill the lanes.
    auto pair = [&](size_t i) { return pairs[std::min(first + i, pairs.size() - 1)]; };
    const V3 v = vec_lanes_of([&](size_t i) { return as_float(pair(i).v); });
    const V3 l = vec_lanes_of([&](size_t i) { return as_float(pair(i).l); });
    auto context = [&](size_t i) {
      const Pair p = pair(i);
      return testing::Message() << "v (" << p.v.x << ", " << p.v.y << ", " << p.v.z << "), l (" << p.l.x << ", "
                                << p.l.y << ", " << p.l.z << ")";
    };
    // v = -l has no half vector: it must come out 0, not the NaN of
    // normalizing the zero vector.
    const auto h = values(brdf::half_vector(v, l));
    for (size_t i = 0; i < kLanes; ++i) {
      const Pair p = pair(i);
      const bool opposite = p.v.x == -p.l.x && p.v.y == -p.l.y && p.v.z == -p.l.z;
      EXPECT_TRUE(std::isfinite(h[0][i]) && std::isfinite(h[1][i]) && std::isfinite(h[2][i])) << context(i);
      if (opposite) {
        EXPECT_TRUE(h[0][i] == 0 && h[1][i] == 0 && h[2][i] == 0) << context(i);
      }
    }
    for (size_t m = 0; m < surfaces.size(); ++m) {
      const auto lobes = brdf::evaluate(surfaces[m], n, v, l);
      const auto shaded = values(brdf::shade(surfaces[m], n, v, l, V3(F(1000.0f))));
      const auto diffuse = values(lobes.diffuse), specular = values(lobes.specular);
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(all_finite(diffuse[c]) && all_finite(specular[c]) && all_finite(shaded[c])) << "surface " << m;
      }
      for (size_t i = 0; i < kLanes; ++i) {
        for (int c = 0; c < 3; ++c) {
          EXPECT_GE(shaded[c][i], 0.0f) << "surface " << m << ", " << context(i);
          // A light behind the surface (or in its plane) gives nothing.
          if (pair(i).l.z <= 0) {
            EXPECT_EQ(shaded[c][i], 0.0f) << "surface " << m << ", " << context(i);
          }
        }
      }
    }
    for (float shininess : {1.0f, 10.0f, 1000.0f, 8192.0f}) {
      const auto t = brdf::blinn_phong(n, v, l, shininess);
      const Lane diffuse = values(t.diffuse), specular = values(t.specular);
      EXPECT_TRUE(all_finite(diffuse) && all_finite(specular)) << "shininess " << shininess;
      for (size_t i = 0; i < kLanes; ++i) {
        if (pair(i).l.z > 0) continue;
        EXPECT_EQ(diffuse[i], 0.0f) << "shininess " << shininess << ", " << context(i);
        EXPECT_EQ(specular[i], 0.0f) << "shininess " << shininess << ", " << context(i);
      }
    }
  }
}

TEST(BrdfEdges, TermsStayFiniteAtTheirArgumentsBounds) {
  // D, V and F on the corners of their domains, alpha 0 (no surface has it,
  // but a caller may pass it) included.
  const float cosines[] = {-1.0f, -0.0f, 0.0f, 1e-30f, 1e-7f, 0.5f, 1.0f, 1.0000001f};
  const float alphas[] = {0.0f, 1e-6f, 9e-4f, 0.5f, 1.0f};
  for (float alpha : alphas) {
    for (float a : cosines) {
      const float d = values(brdf::distribution_ggx(F(a), F(alpha)))[0];
      EXPECT_TRUE(std::isfinite(d) && d >= 0) << "D(" << a << ", " << alpha << ") = " << d;
      if (a <= 0) {
        EXPECT_EQ(d, 0.0f) << "D(" << a << ", " << alpha << ")";
      }
      for (float b : cosines) {
        const float vis = values(brdf::visibility_smith_ggx(F(a), F(b), F(alpha)))[0];
        EXPECT_TRUE(std::isfinite(vis) && vis > 0) << "V(" << a << ", " << b << ", " << alpha << ") = " << vis;
        // As documented, n.l and n.v below 0 count as 0.
        const float clamped =
            values(brdf::visibility_smith_ggx(F(std::max(a, 0.0f)), F(std::max(b, 0.0f)), F(alpha)))[0];
        EXPECT_EQ(vis, clamped) << "V(" << a << ", " << b << ", " << alpha << ")";
      }
    }
  }
  for (float vh : {-2.0f, -1.0f, -0.0f, 0.0f, 0.5f, 1.0f, 2.0f}) {
    for (float f0 : {0.0f, 0.04f, 1.0f}) {
      const float f = values(brdf::fresnel_schlick(V3(F(f0)), F(vh)).x)[0];
      EXPECT_TRUE(f >= f0 && f <= 1.0f) << "F(" << f0 << ", " << vh << ") = " << f;
    }
  }
}

TEST(BrdfEdges, MetallicRoughnessClampsItsInputs) {
  const V3 base(tessera::Vec3f{0.25f, 0.5f, 1.0f});
  struct Row {
    float metallic, roughness;
    float diffuse_scale, metal, alpha;  // expected: base * scale, f0 = mix(0.04, base, metal)
  };
  const Row rows[] = {{-1, 0, 1, 0, 0.03f * 0.03f}, {0, -5, 1, 0, 0.03f * 0.03f}, {2, 2, 0, 1, 1},
                      {1, 1, 0, 1, 1},              {0.5f, 0.5f, 0.5f, 0.5f, 0.25f}};
  for (const Row& row : rows) {
    SCOPED_TRACE(testing::Message() << "metallic " << row.metallic << ", roughness " << row.roughness);
    const auto s = brdf::metallic_roughness(base, F(row.metallic), F(row.roughness));
    EXPECT_EQ(values(s.alpha)[0], row.alpha);
    const auto diffuse = values(s.diffuse), f0 = values(s.f0);
    const float b[] = {0.25f, 0.5f, 1.0f};
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(diffuse[c][0], b[c] * row.diffuse_scale);
      EXPECT_NEAR(f0[c][0], 0.04 + (b[c] - 0.04) * row.metal, 2 * kU);
    }
  }
}

}  // namespace
}  // namespace tessera::test
