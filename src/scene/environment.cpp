// Environment lighting for image-based lighting (environment.hpp): the
// octahedral map and the prefiltering that turns a radiance source (an
// equirectangular image, the procedural sky of sky.cpp, any function)
// into a GGX specular map, order-2 SH irradiance and the split-sum BRDF
// table. Called once by the scene renderer at start-up, before any frame.
//
// The source is first resampled into an octahedral RGB map twice the
// specular map's size with a box mip chain (the "source pyramid"); the
// specular levels are filtered importance sampling (Krivanek and Colbert
// 2008) from it: each GGX sample reads the pyramid trilinearly at the level
// whose texels cover the sample's share of the lobe. One thread, fixed
// summation order: the same bits on every machine and every run.
#include "tessera/environment.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <string>

#include "scene/sky_model.hpp"
#include "tessera/animation.hpp"
#include "tessera/device.hpp"

namespace tessera::scene {
namespace {

// The order-2 harmonics basis (environment.hpp's order and constants) at a
// unit direction, in T's precision: double for projections, float for
// evaluation.
template <class T>
void sh_basis(T x, T y, T z, T (&out)[9]) {
  out[0] = kShConstants[0];
  out[1] = kShConstants[1] * y;
  out[2] = kShConstants[2] * z;
  out[3] = kShConstants[3] * x;
  out[4] = kShConstants[4] * x * y;
  out[5] = kShConstants[5] * y * z;
  out[6] = kShConstants[6] * (T(3) * z * z - T(1));
  out[7] = kShConstants[7] * x * z;
  out[8] = kShConstants[8] * (x * x - y * y);
}

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kLn2 = 0.693147180559945309417;

// ---- Reproducible scalar maths (double) ---------------------------------

// log2 x for x > 0: x = m 2^e with m in [sqrt(1/2), sqrt(2)), ln m =
// 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.172, by its series to s^23.
double log2_d(double x) {
  if (!(x > 0.0)) return -1074.0;
  int e = 0;
  double m = std::frexp(x, &e);  // [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double term = s, sum = 0.0;
  for (int i = 1; i <= 23; i += 2) {
    sum += term / double(i);
    term *= s2;
  }
  return double(e) + 2.0 * sum / kLn2;
}

// Finite and non-negative, else 0.
float clean(float v) { return v > 0.0f && v <= FLT_MAX ? v : 0.0f; }

// Van der Corput's radical inverse in base 2: bit-reversed i / 2^32.
double radical_inverse(uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
  i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
  return double(i) * (1.0 / 4294967296.0);
}

// The i-th of n Hammersley points as a GGX half vector about +z (Karis
// 2013): phi = 2 pi i / n, cos(theta) = sqrt((1 - xi) / (1 + (a^2 - 1) xi)).
struct HalfVector {
  double x, y, z;
};
HalfVector ggx_half_vector(uint32_t i, uint32_t n, double alpha) {
  const double xi = radical_inverse(i);
  const double phi = kTwoPi * double(i) / double(n);
  const double a2 = alpha * alpha;
  const double cos_t = std::sqrt((1.0 - xi) / (1.0 + (a2 - 1.0) * xi));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  return {sin_t * tessera::cos(phi), sin_t * tessera::sin(phi), cos_t};
}

// ---- The octahedral source pyramid --------------------------------------

// RGB floats per texel; level k is (base >> k) square, down to 1 x 1.
struct Pyramid {
  std::vector<std::vector<float>> levels;
  uint32_t base = 0;
};

// The index of texel (i, j) of an n x n octahedral level, one texel
// outside the square allowed in each direction: across a fold, the
// mirrored row or column.
inline size_t folded_index(int n, int i, int j) {
  if (i < 0) {
    i = 0;
    j = n - 1 - j;
  } else if (i >= n) {
    i = n - 1;
    j = n - 1 - j;
  }
  if (j < 0) {
    j = 0;
    i = n - 1 - i;
  } else if (j >= n) {
    j = n - 1;
    i = n - 1 - i;
  }
  return size_t(j) * size_t(n) + size_t(i);
}
inline const float* fetch(const float* level, int n, int i, int j) { return level + folded_index(n, i, j) * 3; }

// Bilinear on an octahedral level (RGB, n x n) at uv, reading across folds.
inline void bilinear(const float* level, int n, Vec2f uv, float out[3]) {
  const float x = uv.x * float(n) - 0.5f;
  const float y = uv.y * float(n) - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const int x0 = int(fx0), y0 = int(fy0);
  const float* a = fetch(level, n, x0, y0);
  const float* b = fetch(level, n, x0 + 1, y0);
  const float* c = fetch(level, n, x0, y0 + 1);
  const float* d = fetch(level, n, x0 + 1, y0 + 1);
  for (int k = 0; k < 3; ++k) {
    const float top = a[k] + (b[k] - a[k]) * fx;
    const float bottom = c[k] + (d[k] - c[k]) * fx;
    out[k] = top + (bottom - top) * fy;
  }
}

// 2 x 2 boxes from the base down to 1 x 1.
void build_pyramid(Pyramid& p) {
  for (uint32_t n = p.base >> 1; n >= 1; n >>= 1) {
    const std::vector<float>& src = p.levels.back();
    std::vector<float> dst(size_t(n) * n * 3);
    const size_t sn = size_t(n) * 2;
    for (size_t j = 0; j < n; ++j) {
      for (size_t i = 0; i < n; ++i) {
        const float* a = &src[((2 * j) * sn + 2 * i) * 3];
        const float* c = &src[((2 * j + 1) * sn + 2 * i) * 3];
        for (int k = 0; k < 3; ++k) dst[(j * n + i) * 3 + size_t(k)] = ((a[k] + a[3 + k]) + (c[k] + c[3 + k])) * 0.25f;
      }
    }
    p.levels.push_back(std::move(dst));
  }
}

// The octahedron point of a texel centre before normalization (|x| + |y| +
// |z| = 1); its length gives the texel's solid angle: d omega / d area of
// the square = 1 / |v|^3 (the unfolding of the lower half is an isometry).
Vec3f octahedron_point(Vec2f uv) {
  float px = uv.x * 2.0f - 1.0f, pz = uv.y * 2.0f - 1.0f;
  const float y = 1.0f - std::fabs(px) - std::fabs(pz);
  if (y < 0.0f) {
    const float ox = px;
    px = (1.0f - std::fabs(pz)) * (ox >= 0.0f ? 1.0f : -1.0f);
    pz = (1.0f - std::fabs(ox)) * (pz >= 0.0f ? 1.0f : -1.0f);
  }
  return {px, y, pz};
}

Vec2f texel_uv(uint32_t i, uint32_t j, uint32_t n) {
  return {(float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n)};
}

// ---- The split-sum BRDF table -------------------------------------------

// Hammersley points as GGX half vectors for one roughness, reduced to what
// the split-sum integral reads (v lies in the xz plane, so h.y never
// enters): h.x and h.z, and the roughness's a^2.
struct BrdfRow {
  std::vector<double> hx, hz;
  double a2 = 0;
};
BrdfRow brdf_row(double roughness, uint32_t n) {
  const double alpha = roughness * roughness;
  BrdfRow row;
  row.a2 = alpha * alpha;
  row.hx.resize(n);
  row.hz.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const HalfVector h = ggx_half_vector(i, n, alpha);
    row.hx[i] = h.x;
    row.hz[i] = h.z;
  }
  return row;
}

// (scale, bias) = the mean over the samples of ((1 - Fc), Fc) f n.l / pdf,
// with f = F D V and pdf = D (n.h) / (4 v.h): F V 4 (n.l) (v.h) / (n.h).
Vec2f integrate_brdf_row(const BrdfRow& row, double nv) {
  const double a2 = row.a2;
  const double vx = std::sqrt(1.0 - nv * nv), vz = nv;
  const double gv = nv + std::sqrt(a2 + (1.0 - a2) * nv * nv);
  double scale = 0, bias = 0;
  const size_t n = row.hx.size();
  for (size_t i = 0; i < n; ++i) {
    const double hx = row.hx[i], hz = row.hz[i];
    const double vh = vx * hx + vz * hz;
    const double lz = 2.0 * vh * hz - vz;
    if (!(lz > 0.0) || !(vh > 0.0)) continue;
    const double gl = lz + std::sqrt(a2 + (1.0 - a2) * lz * lz);
    const double g = 4.0 * lz * vh / (hz * gl * gv);
    const double m = 1.0 - vh, m2 = m * m;
    const double fc = m2 * m2 * m;
    scale += (1.0 - fc) * g;
    bias += fc * g;
  }
  return {float(scale / double(n)), float(bias / double(n))};
}

// 512 samples a texel: within 0.009 of a converged integral everywhere
// (256 leave 0.016), in about 20 ms once per process.
constexpr uint32_t kLutSamples = 512;

const std::vector<float>& brdf_lut() {
  static const std::vector<float> table = [] {
    std::vector<float> t(size_t(kBrdfLutSize) * kBrdfLutSize * 4);
    for (uint32_t j = 0; j < kBrdfLutSize; ++j) {
      const BrdfRow row = brdf_row((double(j) + 0.5) / double(kBrdfLutSize), kLutSamples);
      for (uint32_t i = 0; i < kBrdfLutSize; ++i) {
        const Vec2f v = integrate_brdf_row(row, (double(i) + 0.5) / double(kBrdfLutSize));
        float* out = &t[(size_t(j) * kBrdfLutSize + i) * 4];
        out[0] = v.x;
        out[1] = v.y;
        out[2] = 0.0f;
        out[3] = 1.0f;
      }
    }
    return t;
  }();
  return table;
}

// ---- Prefiltering -------------------------------------------------------

Status check_desc(const EnvironmentDesc& desc) {
  const uint32_t s = desc.size;
  if (s < 8 || s > 1024 || (s & (s - 1)) != 0) {
    return make_error(ErrorCode::kInvalidArgument,
                      "environment: size " + std::to_string(s) + " is not a power of two in 8..1024");
  }
  const uint32_t max_levels = full_mip_count(s, s);
  if (desc.levels < 1 || desc.levels > max_levels) {
    return make_error(ErrorCode::kInvalidArgument, "environment: levels " + std::to_string(desc.levels) +
                                                       " is outside 1.." + std::to_string(max_levels) +
                                                       " for size " + std::to_string(s));
  }
  if (desc.samples < 1 || desc.samples > 4096) {
    return make_error(ErrorCode::kInvalidArgument,
                      "environment: samples " + std::to_string(desc.samples) + " is outside 1..4096");
  }
  return {};
}

// One GGX sample of a level, the same for every texel (n = v): the
// direction to read in the texel's tangent frame, its weight n.l, and the
// pyramid level that filtered importance sampling gives it: lod = 0.5
// log2(Omega_s / Omega_p) + bias, Omega_s = 1 / (N pdf) the sample's solid
// angle, pdf = D / 4 for n = v, Omega_p = 4 pi / base^2 a base texel's
// mean solid angle (corrected per direction by lod_offset). Colbert and
// Krivanek's bias is 1; measured against brute-force convolutions at 64
// samples, 1 blurs the lobe visibly (errors of 15-20 % of the value at
// roughness 0.2-0.6 for a smooth lobe) and 0 lets a small sun alias
// (40 %); 0.5 keeps both near 10 %.
constexpr double kLodBias = 0.5;

struct LobeSample {
  float x, y, z, weight;
  float lod;  // for a texel of the mean solid angle
};

std::vector<LobeSample> lobe_samples(double roughness, uint32_t count, uint32_t base) {
  std::vector<LobeSample> out;
  const double alpha = roughness * roughness;
  const double a2 = alpha * alpha;
  const double texel_omega = 4.0 * kPi / (double(base) * double(base));
  for (uint32_t i = 0; i < count; ++i) {
    const HalfVector h = ggx_half_vector(i, count, alpha);
    const double lz = 2.0 * h.z * h.z - 1.0;  // l = 2 (v.h) h - v with v = (0, 0, 1)
    if (!(lz > 0.0)) continue;
    const double d_denom = h.z * h.z * (a2 - 1.0) + 1.0;
    const double d = a2 / (kPi * d_denom * d_denom);
    const double sample_omega = 1.0 / (double(count) * d * 0.25);
    const double lod = 0.5 * log2_d(sample_omega / texel_omega) + kLodBias;
    LobeSample s;
    s.x = float(2.0 * h.z * h.x);
    s.y = float(2.0 * h.z * h.y);
    s.z = float(lz);
    s.weight = float(lz);
    s.lod = float(lod);
    out.push_back(s);
  }
  return out;
}

// The octahedral map's texels are not all the same solid angle: at a unit
// direction d with s = |x| + |y| + |z|, d omega / d area = s^3 (1 on the
// axes, 5.2 on the diagonals, pi on average), so a sample's level moves by
// 0.5 log2(pi / s^3) from the mean-texel one. log2 s for s in [1, sqrt 3]
// by 2 atanh(t) / ln 2, t = (s - 1) / (s + 1) <= 0.27, to t^5 (error under
// 4e-5, far below what a level of detail needs).
inline float lod_offset(Vec3f d) {
  const float s = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  const float t = (s - 1.0f) / (s + 1.0f);
  const float t2 = t * t;
  const float log2_s = 2.8853900817779268f * t * (1.0f + t2 * (0.33333333f + t2 * 0.2f));
  return 0.8257480647361594f - 1.5f * log2_s;  // 0.5 log2(pi) - 1.5 log2(s)
}

// Duff et al. 2017: a tangent frame (t, b) for a unit n, continuous except
// across n.z = 0's sign flip.
void tangent_frame(Vec3f n, Vec3f* t, Vec3f* b) {
  const float sign = n.z >= 0.0f ? 1.0f : -1.0f;
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  *t = {1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x};
  *b = {c, sign + n.y * n.y * a, -n.y};
}

// The exact integrals of the SH basis over an equirectangular pixel, as
// products of a row's integrals over mu = cos(theta) in [mu1, mu0] and a
// column's over phi in [phi0, phi1], with x = sin(theta) sin(phi), y = mu,
// z = -sin(theta) cos(phi), d omega = dmu dphi.
struct RowIntegrals {
  double one, mu, sin, mu_sin, sin2, mu2;  // of 1, mu, sqrt(1 - mu^2), mu sqrt(1 - mu^2), 1 - mu^2, mu^2
};
struct ColumnIntegrals {
  double one, sin, cos, sin2, cos2, sin_cos;
};
RowIntegrals row_integrals(double mu0, double mu1) {
  // int sqrt(1 - mu^2) = (mu sqrt(1 - mu^2) + asin(mu)) / 2, asin = pi/2 - acos.
  auto f_sin = [](double m) { return 0.5 * (m * std::sqrt(std::max(0.0, 1.0 - m * m)) - acos(m)); };
  auto f_mu_sin = [](double m) {
    const double c = std::max(0.0, 1.0 - m * m);
    return -c * std::sqrt(c) / 3.0;
  };
  return {mu0 - mu1,
          0.5 * (mu0 * mu0 - mu1 * mu1),
          f_sin(mu0) - f_sin(mu1),
          f_mu_sin(mu0) - f_mu_sin(mu1),
          (mu0 - mu0 * mu0 * mu0 / 3.0) - (mu1 - mu1 * mu1 * mu1 / 3.0),
          (mu0 * mu0 * mu0 - mu1 * mu1 * mu1) / 3.0};
}
ColumnIntegrals column_integrals(double phi0, double phi1) {
  const double s0 = tessera::sin(phi0), c0 = tessera::cos(phi0), s1 = tessera::sin(phi1), c1 = tessera::cos(phi1);
  const double d = phi1 - phi0;
  const double sin_2 = 2.0 * (s1 * c1 - s0 * c0);  // sin(2 phi1) - sin(2 phi0)
  return {d, c0 - c1, s1 - s0, 0.5 * d - 0.25 * sin_2, 0.5 * d + 0.25 * sin_2, 0.5 * (s1 * s1 - s0 * s0)};
}

// SH projection sums, in double: sum of radiance * Y_k(d) * solid angle.
struct ShSums {
  // A pixel of constant radiance: its exact integrals of the basis.
  void add_integrals(const RowIntegrals& r, const ColumnIntegrals& c, const float* rgb) {
    const double basis[9] = {kShConstants[0] * r.one * c.one,
                             kShConstants[1] * r.mu * c.one,
                             kShConstants[2] * -r.sin * c.cos,
                             kShConstants[3] * r.sin * c.sin,
                             kShConstants[4] * r.mu_sin * c.sin,
                             kShConstants[5] * -r.mu_sin * c.cos,
                             kShConstants[6] * (3.0 * r.sin2 * c.cos2 - r.one * c.one),
                             kShConstants[7] * -r.sin2 * c.sin_cos,
                             kShConstants[8] * (r.sin2 * c.sin2 - r.mu2 * c.one)};
    for (int k = 0; k < 9; ++k) {
      for (int ch = 0; ch < 3; ++ch) acc[k][ch] += double(rgb[ch]) * basis[k];
    }
  }
  double acc[9][3] = {};
  void add(double x, double y, double z, const float* rgb, double w) {
    double basis[9];
    sh_basis(x, y, z, basis);
    for (int k = 0; k < 9; ++k) {
      const double bw = basis[k] * w;
      for (int c = 0; c < 3; ++c) acc[k][c] += double(rgb[c]) * bw;
    }
  }
  // The radiance's coefficients times `scale`, convolved with the clamped
  // cosine: Ramamoorthi-Hanrahan's A_l / pi, 1, 2/3 and 1/4 for bands 0-2.
  std::array<Vec3f, 9> irradiance(double scale) const;
};

// Projects the base level (weights: each texel's solid angle, normalized
// to 4 pi). Midpoint quadrature: a constant c gives c to 2e-4 relative,
// the bands above 0 summing to that much instead of 0.
std::array<Vec3f, 9> project_sh(const Pyramid& p) {
  const uint32_t n = p.base;
  const std::vector<float>& level = p.levels[0];
  ShSums sums;
  double total = 0;
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      const Vec3f v = octahedron_point(texel_uv(i, j, n));
      const double len2 = double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z;
      const double len = std::sqrt(len2);
      const double w = 1.0 / (len2 * len);
      sums.add(v.x / len, v.y / len, v.z / len, &level[(size_t(j) * n + i) * 3], w);
      total += w;
    }
  }
  return sums.irradiance(4.0 * kPi / total);
}

std::array<Vec3f, 9> ShSums::irradiance(double scale) const {
  constexpr double kBand[9] = {1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25};
  std::array<Vec3f, 9> sh{};
  for (int k = 0; k < 9; ++k) {
    sh[size_t(k)] = {float(acc[k][0] * scale * kBand[k]), float(acc[k][1] * scale * kBand[k]),
                     float(acc[k][2] * scale * kBand[k])};
  }
  return sh;
}

// Everything after the source pyramid's base level: the box chain, the
// specular levels, the SH and the table.
Environment prefilter_pyramid(Pyramid& p, const EnvironmentDesc& desc, const std::array<Vec3f, 9>* sh = nullptr) {
  build_pyramid(p);
  const uint32_t top = uint32_t(p.levels.size() - 1);
  Environment env;
  env.size = desc.size;
  env.levels = desc.levels;
  env.specular.resize(desc.levels);

  // Level 0: the pyramid level of the same size, with alpha.
  uint32_t same = 0;
  while ((p.base >> same) > desc.size) ++same;
  {
    const std::vector<float>& src = p.levels[same];
    std::vector<float>& dst = env.specular[0];
    const size_t count = size_t(desc.size) * desc.size;
    dst.resize(count * 4);
    for (size_t t = 0; t < count; ++t) {
      dst[4 * t] = src[3 * t];
      dst[4 * t + 1] = src[3 * t + 1];
      dst[4 * t + 2] = src[3 * t + 2];
      dst[4 * t + 3] = 1.0f;
    }
  }

  for (uint32_t l = 1; l < desc.levels; ++l) {
    const double roughness = double(l) / double(desc.levels - 1);
    const std::vector<LobeSample> samples = lobe_samples(roughness, desc.samples, p.base);
    float total = 0.0f;
    for (const LobeSample& s : samples) total += s.weight;
    const float inv_total = total > 0.0f ? 1.0f / total : 0.0f;
    const uint32_t n = desc.size >> l;
    std::vector<float>& dst = env.specular[l];
    dst.resize(size_t(n) * n * 4);
    for (uint32_t j = 0; j < n; ++j) {
      for (uint32_t i = 0; i < n; ++i) {
        const Vec3f nrm = octahedral_decode(texel_uv(i, j, n));
        Vec3f t, b;
        tangent_frame(nrm, &t, &b);
        float sum[3] = {0, 0, 0};
        for (const LobeSample& s : samples) {
          const Vec3f dir{t.x * s.x + b.x * s.y + nrm.x * s.z, t.y * s.x + b.y * s.y + nrm.y * s.z,
                          t.z * s.x + b.z * s.y + nrm.z * s.z};
          const Vec2f uv = octahedral_encode(dir);
          const float lod = std::clamp(s.lod + lod_offset(dir), 0.0f, float(top));
          const uint32_t level0 = uint32_t(lod);
          const uint32_t level1 = std::min(level0 + 1, top);
          const float blend = lod - float(level0);
          float c0[3], c1[3];
          bilinear(p.levels[level0].data(), int(p.base >> level0), uv, c0);
          bilinear(p.levels[level1].data(), int(p.base >> level1), uv, c1);
          for (int k = 0; k < 3; ++k) sum[k] += (c0[k] + (c1[k] - c0[k]) * blend) * s.weight;
        }
        float* out = &dst[(size_t(j) * n + i) * 4];
        out[0] = sum[0] * inv_total;
        out[1] = sum[1] * inv_total;
        out[2] = sum[2] * inv_total;
        out[3] = 1.0f;
      }
    }
  }

  env.irradiance_sh = sh ? *sh : project_sh(p);
  env.lut_size = kBrdfLutSize;
  env.brdf_lut = brdf_lut();
  return env;
}

// The base of the source pyramid from a radiance function, read at the
// texel centres of a (2 size)^2 map.
template <class Radiance>
Pyramid gather_base(const Radiance& radiance, uint32_t size) {
  Pyramid p;
  p.base = size * 2;
  const uint32_t n = p.base;
  std::vector<float> level(size_t(n) * n * 3);
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      const Vec3f c = radiance(octahedral_decode(texel_uv(i, j, n)));
      float* out = &level[(size_t(j) * n + i) * 3];
      out[0] = clean(c.x);
      out[1] = clean(c.y);
      out[2] = clean(c.z);
    }
  }
  p.levels.push_back(std::move(level));
  return p;
}

// Bilinear in an equirectangular image (RGB of RGBA, wrapping in u,
// clamped in v), at a direction.
Vec3f equirect_bilinear(const ImageF& img, Vec3f d) {
  const double u = 0.5 + atan2(double(d.x), -double(d.z)) / kTwoPi;
  const double v = acos(double(d.y)) / kPi;
  const double x = u * img.width - 0.5, y = v * img.height - 0.5;
  const double fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = float(x - fx0), fy = float(y - fy0);
  const int64_t w = img.width, h = img.height;
  int64_t x0 = int64_t(fx0) % w;
  if (x0 < 0) x0 += w;
  const int64_t x1 = (x0 + 1) % w;
  const int64_t y0 = std::clamp<int64_t>(int64_t(fy0), 0, h - 1);
  const int64_t y1 = std::clamp<int64_t>(int64_t(fy0) + 1, 0, h - 1);
  auto px = [&](int64_t xx, int64_t yy, int c) { return clean(img.pixels[size_t((yy * w + xx) * 4 + c)]); };
  float out[3];
  for (int c = 0; c < 3; ++c) {
    const float top = px(x0, y0, c) + (px(x1, y0, c) - px(x0, y0, c)) * fx;
    const float bottom = px(x0, y1, c) + (px(x1, y1, c) - px(x0, y1, c)) * fx;
    out[c] = top + (bottom - top) * fy;
  }
  return {out[0], out[1], out[2]};
}

}  // namespace

// ---- Public functions ---------------------------------------------------

Vec2f octahedral_encode(Vec3f dir) {
  const float s = std::fabs(dir.x) + std::fabs(dir.y) + std::fabs(dir.z);
  if (!(s > 0.0f) || !(s <= FLT_MAX)) return {0.5f, 0.5f};
  float px = dir.x / s, pz = dir.z / s;
  if (dir.y < 0.0f) {
    const float ox = px;
    px = (1.0f - std::fabs(pz)) * (ox >= 0.0f ? 1.0f : -1.0f);
    pz = (1.0f - std::fabs(ox)) * (pz >= 0.0f ? 1.0f : -1.0f);
  }
  return {px * 0.5f + 0.5f, pz * 0.5f + 0.5f};
}

Vec3f octahedral_decode(Vec2f uv) {
  const Vec3f v = octahedron_point(uv);
  const float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / len, v.y / len, v.z / len};
}

Vec2f integrate_brdf(float n_dot_v, float roughness, uint32_t samples) {
  const double nv = std::clamp(double(n_dot_v), 1e-6, 1.0);
  const double r = std::isnan(roughness) ? 1.0 : std::clamp(double(roughness), 0.0, 1.0);
  return integrate_brdf_row(brdf_row(r, std::clamp(samples, 1u, 1u << 20)), nv);
}

Vec3f evaluate_sh(const std::array<Vec3f, 9>& sh, Vec3f n) {
  const float x = n.x, y = n.y, z = n.z;
  float basis[9];
  sh_basis(x, y, z, basis);
  Vec3f out{};
  for (size_t i = 0; i < 9; ++i) out = out + sh[i] * basis[i];
  return out;
}

Vec3f sample_specular(const Environment& env, uint32_t level, Vec3f dir) {
  if (level >= env.specular.size() || level >= 32) return {};
  const uint32_t n = env.size >> level;
  const std::vector<float>& texels = env.specular[level];
  if (n == 0 || texels.size() != size_t(n) * n * 4) return {};
  // The level as RGB, for the pyramid's fold-aware bilinear.
  std::vector<float> rgb(size_t(n) * n * 3);
  for (size_t t = 0; t < size_t(n) * n; ++t) {
    rgb[3 * t] = texels[4 * t];
    rgb[3 * t + 1] = texels[4 * t + 1];
    rgb[3 * t + 2] = texels[4 * t + 2];
  }
  float c[3];
  bilinear(rgb.data(), int(n), octahedral_encode(dir), c);
  return {c[0], c[1], c[2]};
}

Result<Environment> prefilter(const std::function<Vec3f(Vec3f)>& radiance, const EnvironmentDesc& desc) {
  if (Status s = check_desc(desc); !s) return s.error();
  if (!radiance) return make_error(ErrorCode::kInvalidArgument, "environment: no radiance function");
  Pyramid p = gather_base(radiance, desc.size);
  return prefilter_pyramid(p, desc);
}

Result<Environment> prefilter_sky(const SkyDesc& sky, const EnvironmentDesc& desc) {
  if (Status s = check_desc(desc); !s) return s.error();
  const detail::SkyModel model = detail::make_sky_model(sky);
  Pyramid p = gather_base([&](Vec3f d) { return detail::sky_model_radiance(model, d); }, desc.size);
  return prefilter_pyramid(p, desc);
}

// The SH come from the image's own pixels, each its exact solid angle, so
// the irradiance keeps every pixel's energy whatever the map's resolution.
// The map: an image finer than the base (at least two pixels a texel on
// average) is splatted into it, each pixel's radiance times its solid
// angle spread over the four texel centres around it by bilinear weights
// (across the folds), and each texel divided by the weights it got; that
// keeps a constant constant and every pixel counted, with a texel's
// energy off by the few percent its neighbourhood's pixel count varies. A
// texel no pixel reaches reads the image bilinearly instead, and so does
// every texel of a coarser image.
Result<Environment> prefilter_equirect(const ImageF& equirect, const EnvironmentDesc& desc) {
  if (Status s = check_desc(desc); !s) return s.error();
  const uint64_t w = equirect.width, h = equirect.height;
  if (w == 0 || h == 0 || w > kMaxTextureSize || h > kMaxTextureSize) {
    return make_error(ErrorCode::kInvalidSize, "environment: the equirectangular image is " + std::to_string(w) +
                                                   " x " + std::to_string(h) + " (1.." +
                                                   std::to_string(kMaxTextureSize) + " a side)");
  }
  if (uint64_t(equirect.pixels.size()) != w * h * 4) {
    return make_error(ErrorCode::kInvalidSize, "environment: the equirectangular image has " +
                                                   std::to_string(equirect.pixels.size()) + " floats for " +
                                                   std::to_string(w) + " x " + std::to_string(h) + " RGBA");
  }
  const uint32_t base = desc.size * 2;
  const bool splat = w * h >= 2 * uint64_t(base) * base;
  std::vector<float> acc(splat ? size_t(base) * base * 4 : 0, 0.0f);  // RGB times weight, weight
  std::vector<double> sin_lon(w), cos_lon(w);
  for (uint64_t x = 0; x < w; ++x) {
    const double lon = ((double(x) + 0.5) / double(w) - 0.5) * kTwoPi;
    sin_lon[x] = tessera::sin(lon);
    cos_lon[x] = tessera::cos(lon);
  }
  std::vector<ColumnIntegrals> columns(w);
  for (uint64_t x = 0; x < w; ++x) {
    columns[x] = column_integrals((double(x) / double(w) - 0.5) * kTwoPi, (double(x + 1) / double(w) - 0.5) * kTwoPi);
  }
  ShSums sums;
  double cos_top = 1.0;
  for (uint64_t y = 0; y < h; ++y) {
    const double theta = (double(y) + 0.5) / double(h) * kPi;
    const double sin_t = tessera::sin(theta), cos_t = tessera::cos(theta);
    const double cos_bottom = y + 1 == h ? -1.0 : tessera::cos(double(y + 1) / double(h) * kPi);
    const double omega = kTwoPi / double(w) * (cos_top - cos_bottom);
    const RowIntegrals band = row_integrals(cos_top, cos_bottom);
    cos_top = cos_bottom;
    const float* row = equirect.pixels.data() + y * w * 4;
    for (uint64_t x = 0; x < w; ++x) {
      const float rgb[3] = {clean(row[4 * x]), clean(row[4 * x + 1]), clean(row[4 * x + 2])};
      sums.add_integrals(band, columns[x], rgb);
      if (!splat) continue;
      const double dx = sin_lon[x] * sin_t, dz = -cos_lon[x] * sin_t;
      const Vec2f uv = octahedral_encode({float(dx), float(cos_t), float(dz)});
      const float tx = uv.x * float(base) - 0.5f, ty = uv.y * float(base) - 0.5f;
      const float fx0 = std::floor(tx), fy0 = std::floor(ty);
      const float fx = tx - fx0, fy = ty - fy0;
      const int x0 = int(fx0), y0 = int(fy0);
      const float weights[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
      for (int k = 0; k < 4; ++k) {
        const float wk = float(omega) * weights[k];
        float* a = &acc[folded_index(int(base), x0 + (k & 1), y0 + (k >> 1)) * 4];
        a[0] += rgb[0] * wk;
        a[1] += rgb[1] * wk;
        a[2] += rgb[2] * wk;
        a[3] += wk;
      }
    }
  }
  const std::array<Vec3f, 9> sh = sums.irradiance(1.0);
  if (!splat) {
    Pyramid p = gather_base([&](Vec3f d) { return equirect_bilinear(equirect, d); }, desc.size);
    return prefilter_pyramid(p, desc, &sh);
  }
  Pyramid p;
  p.base = base;
  std::vector<float> level(size_t(base) * base * 3);
  for (uint32_t j = 0; j < base; ++j) {
    for (uint32_t i = 0; i < base; ++i) {
      const float* a = &acc[(size_t(j) * base + i) * 4];
      float* out = &level[(size_t(j) * base + i) * 3];
      if (a[3] > 0.0f) {
        out[0] = a[0] / a[3];
        out[1] = a[1] / a[3];
        out[2] = a[2] / a[3];
      } else {
        const Vec3f c = equirect_bilinear(equirect, octahedral_decode(texel_uv(i, j, base)));
        out[0] = c.x;
        out[1] = c.y;
        out[2] = c.z;
      }
    }
  }
  p.levels.push_back(std::move(level));
  return prefilter_pyramid(p, desc, &sh);
}

Result<EnvironmentTextures> upload(Device& device, const Environment& env) {
  const uint32_t s = env.size;
  if (s < 1 || s > kMaxTextureSize || env.levels < 1 || env.levels > full_mip_count(s, s) ||
      env.specular.size() != env.levels) {
    return make_error(ErrorCode::kInvalidArgument, "environment upload: size " + std::to_string(s) +
                                                       " with " + std::to_string(env.levels) + " levels and " +
                                                       std::to_string(env.specular.size()) + " level arrays");
  }
  for (uint32_t l = 0; l < env.levels; ++l) {
    const size_t n = mip_extent(s, l);
    if (env.specular[l].size() != n * n * 4) {
      return make_error(ErrorCode::kInvalidSize, "environment upload: level " + std::to_string(l) + " has " +
                                                     std::to_string(env.specular[l].size()) + " floats, not " +
                                                     std::to_string(n * n * 4));
    }
  }
  const uint32_t ls = env.lut_size;
  if (ls < 1 || ls > kMaxTextureSize || env.brdf_lut.size() != size_t(ls) * ls * 4) {
    return make_error(ErrorCode::kInvalidSize, "environment upload: a " + std::to_string(ls) + "^2 BRDF table with " +
                                                   std::to_string(env.brdf_lut.size()) + " floats");
  }

  Result<Texture> specular = device.create_texture(
      {.width = s, .height = s, .format = Format::kRGBA16_FLOAT, .mip_levels = env.levels});
  if (!specular) return specular.error();
  std::vector<uint16_t> halves;
  for (uint32_t l = 0; l < env.levels; ++l) {
    const std::vector<float>& src = env.specular[l];
    halves.resize(src.size());
    for (size_t k = 0; k < src.size(); ++k) halves[k] = float_to_half(src[k]);
    const uint32_t n = mip_extent(s, l);
    const Status st = device.write_texture(*specular, TextureRegion{.level = l, .width = n, .height = n},
                                           std::as_bytes(std::span<const uint16_t>(halves)));
    if (!st) {
      (void)device.destroy(*specular);
      return st.error();
    }
  }
  Result<Texture> lut = device.create_texture({.width = ls, .height = ls, .format = Format::kRGBA32_FLOAT});
  if (!lut) {
    (void)device.destroy(*specular);
    return lut.error();
  }
  if (Status st = device.write_texture(*lut, std::as_bytes(std::span<const float>(env.brdf_lut))); !st) {
    (void)device.destroy(*specular);
    (void)device.destroy(*lut);
    return st.error();
  }
  EnvironmentTextures out;
  out.specular = *specular;
  out.brdf_lut = *lut;
  out.levels = env.levels;
  out.irradiance_sh = env.irradiance_sh;
  return out;
}

}  // namespace tessera::scene
