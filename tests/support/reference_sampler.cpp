// The reference sampler (see reference_sampler.hpp): one query at a time in
// double precision, every step a rule of the Vulkan specification's texel
// filtering chapter, written to be checked by hand rather than to be fast.
// Section names in the comments are those of the specification ("Texel
// Filtering" and the sections around it in the "Image Operations" chapter).
#include "support/reference_sampler.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "tessera/math.hpp"

namespace tessera::test {
namespace {

using Rgba = std::array<double, 4>;

// Texel coordinates beyond this are refused (flagged, zero result) so that
// floor() always fits an int64 and index arithmetic cannot overflow; a float
// sampler has no fractional bits left there anyway.
constexpr double kMaxTexelCoord = 0x1p30;

template <class T>
T load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
void store(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

// The sRGB transfer function of IEC 61966-2-1, which Vulkan's "sRGB to
// linear conversion" cites: exact in double, not a table.
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double l) { return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

uint32_t unorm_encode(double v, uint32_t max) {
  return uint32_t(std::nearbyint(std::clamp(v, 0.0, 1.0) * max));
}

bool is_unorm_depth(Format f) { return f == Format::kD16_UNORM || f == Format::kD24_UNORM_S8_UINT; }

size_t texel_offset(const RefTexture& tex, uint32_t level, uint32_t layer, int32_t x, int32_t y) {
  const size_t w = mip_extent(tex.width, level), h = mip_extent(tex.height, level);
  return ((size_t(layer) * h + size_t(y)) * w + size_t(x)) * ref_texel_bytes(tex.format);
}

bool inside(const RefTexture& tex, uint32_t level, uint32_t layer, int64_t x, int64_t y) {
  return level < tex.levels && layer < tex.layers && x >= 0 && y >= 0 &&
         x < int64_t(mip_extent(tex.width, level)) && y < int64_t(mip_extent(tex.height, level));
}

// Vulkan's "Wrapping Operation" table, on an integer texel index i of a
// level n texels wide. Clamp to border returns -1: the border texel.
int64_t wrap(int64_t i, int64_t n, AddressMode mode) {
  switch (mode) {
    case AddressMode::kRepeat: {
      const int64_t t = i % n;
      return t < 0 ? t + n : t;
    }
    case AddressMode::kMirroredRepeat: {
      int64_t t = i % (2 * n);
      if (t < 0) t += 2 * n;
      return t < n ? t : 2 * n - 1 - t;
    }
    case AddressMode::kClampToEdge: return std::clamp<int64_t>(i, 0, n - 1);
    case AddressMode::kClampToBorder: return i >= 0 && i < n ? i : -1;
    case AddressMode::kMirrorClampToEdge: return std::clamp<int64_t>(i >= 0 ? i : -1 - i, 0, n - 1);
  }
  return -1;
}

bool compare_passes(Compare op, double reference, double depth) {
  switch (op) {
    case Compare::kNever: return false;
    case Compare::kLess: return reference < depth;
    case Compare::kEqual: return reference == depth;
    case Compare::kLessEqual: return reference <= depth;
    case Compare::kGreater: return reference > depth;
    case Compare::kNotEqual: return reference != depth;
    case Compare::kGreaterEqual: return reference >= depth;
    case Compare::kAlways: return true;
  }
  return false;
}

// ---- Cube faces: Vulkan's "Cube Map Face Selection and Transformations" ----
// The face of a direction by its major axis; ties go to x, then y, as the
// specification's table lists them (which face a tie picks is left to the
// implementation there, so ties are flagged).
template <class T>
uint32_t major_face(T x, T y, T z) {
  const T ax = x < 0 ? -x : x, ay = y < 0 ? -y : y, az = z < 0 ? -z : z;
  if (ax >= ay && ax >= az) return x >= 0 ? 0 : 1;
  if (ay >= az) return y >= 0 ? 2 : 3;
  return z >= 0 ? 4 : 5;
}

// (sc, tc, ma) of a vector on a face: the table's linear map, so it applies
// to derivatives as well as to the direction.
template <class T>
std::array<T, 3> face_axes(uint32_t face, T x, T y, T z) {
  switch (face) {
    case 0: return {-z, -y, x};  // +X
    case 1: return {z, -y, x};   // -X
    case 2: return {x, z, y};    // +Y
    case 3: return {x, -z, y};   // -Y
    case 4: return {x, -y, z};   // +Z
    default: return {-x, -y, z};  // -Z
  }
}

// The inverse of face_axes for a point on the face: the direction whose
// (sc, tc) on `face` are the given ones and whose major axis has magnitude m.
std::array<int64_t, 3> face_direction(uint32_t face, int64_t sc, int64_t tc, int64_t m) {
  switch (face) {
    case 0: return {m, -tc, -sc};
    case 1: return {-m, -tc, sc};
    case 2: return {sc, m, tc};
    case 3: return {sc, -m, -tc};
    case 4: return {sc, -tc, m};
    default: return {-sc, -tc, -m};
  }
}

// Where on a level one probe samples: normalized (u, v) (a cube face's
// (s, t)) and the layer (a cube's face).
struct Pos {
  double u = 0, v = 0;
  uint32_t layer = 0;
};

class Sampler {
 public:
  Sampler(const RefTexture& tex, const SamplerDesc& s, const RefQuery& q, double eps)
      : tex_(tex), s_(s), q_(q), eps_(eps), cube_(tex.type == TextureType::kCube) {
    compare_ = s.compare_enable && q.compare;
    // "Depth Compare Operation": for UNORM depth formats the reference is
    // clamped to [0, 1] before the comparison.
    reference_ = is_unorm_depth(tex.format) ? std::clamp(q.reference, 0.0, 1.0) : q.reference;
  }

  RefResult run();

 private:
  Rgba fetch() const;
  bool inputs_finite() const;
  std::optional<Pos> position(const double coord[3]);
  std::optional<Rgba> texel(uint32_t level, uint32_t layer, int64_t i, int64_t j);
  Rgba border_texel() const;
  Rgba compared(const Rgba& t);
  void flag_near_integer(double x) {
    if (std::abs(x - std::nearbyint(x)) < eps_) near_ = true;
  }
  std::array<std::optional<Rgba>, 4> footprint(uint32_t level, const Pos& p, int64_t* i0, int64_t* j0,
                                               double* alpha, double* beta);
  Rgba filter_level(Filter filter, uint32_t level, const Pos& p);
  Rgba filter_lambda(double lambda, const Pos& p);
  uint32_t nearest_level(double lambda) const;
  void flag_lambda(double unclamped);
  Rgba gather(const Pos& p);

  const RefTexture& tex_;
  const SamplerDesc& s_;
  const RefQuery& q_;
  const double eps_;
  const bool cube_;
  bool compare_ = false;
  double reference_ = 0;
  bool near_ = false;
};

// "Texel Input Validation Operations": a fetch outside the level, the
// layers or the levels reads zero (this project's robust choice).
Rgba Sampler::fetch() const {
  if (q_.level < 0 || q_.icoord[2] < 0) return {};
  const uint32_t level = uint32_t(q_.level), layer = uint32_t(q_.icoord[2]);
  if (!inside(tex_, level, layer, q_.icoord[0], q_.icoord[1])) return {};
  return ref_texel(tex_, level, layer, q_.icoord[0], q_.icoord[1]);
}

bool Sampler::inputs_finite() const {
  auto finite = [](const double* v, int n) {
    for (int k = 0; k < n; ++k) {
      if (!std::isfinite(v[k])) return false;
    }
    return true;
  };
  const int dims = cube_ || tex_.layers > 1 ? 3 : 2;
  if (!finite(q_.coord, dims)) return false;
  const bool derivatives = q_.op == RefOp::kGrad || q_.op == RefOp::kBias;
  if (derivatives && (!finite(q_.ddx, dims) || !finite(q_.ddy, dims))) return false;
  if ((q_.op == RefOp::kLod || q_.op == RefOp::kBias) && !std::isfinite(q_.lod)) return false;
  return !(compare_ && !std::isfinite(q_.reference));
}

// The normalized coordinates of `coord`: (u, v) and the rounded layer of a
// 2D array, or a cube direction's face and (s, t). Empty for a zero cube
// direction, which has no face.
std::optional<Pos> Sampler::position(const double coord[3]) {
  if (!cube_) {
    // "Array layer selection": layer = clamp(RNE(coord[2]), 0, layers - 1);
    // nearbyint rounds half to even in the default rounding mode.
    uint32_t layer = 0;
    if (tex_.layers > 1) {
      const double frac = coord[2] - std::floor(coord[2]);
      if (std::abs(frac - 0.5) < eps_) near_ = true;
      layer = uint32_t(std::clamp(std::nearbyint(coord[2]), 0.0, double(tex_.layers - 1)));
    }
    return Pos{coord[0], coord[1], layer};
  }
  const double x = coord[0], y = coord[1], z = coord[2];
  std::array<double, 3> mag = {std::abs(x), std::abs(y), std::abs(z)};
  std::sort(mag.begin(), mag.end());
  if (mag[2] == 0) return std::nullopt;
  if (mag[2] - mag[1] <= eps_ * mag[2]) near_ = true;  // a face tie
  const uint32_t face = major_face(x, y, z);
  const auto [sc, tc, ma] = face_axes(face, x, y, z);
  // s = 1/2 (sc / |ma| + 1), t = 1/2 (tc / |ma| + 1).
  return Pos{0.5 * (sc / std::abs(ma) + 1.0), 0.5 * (tc / std::abs(ma) + 1.0), face};
}

// The border texel: border_color as given; for depth formats its first
// component is the depth, and the texel reads as depth formats do.
Rgba Sampler::border_texel() const {
  const auto& b = s_.border_color;
  if (is_depth_format(tex_.format)) return {double(b[0]), 0, 0, 1};
  return {double(b[0]), double(b[1]), double(b[2]), double(b[3])};
}

// "Depth Compare Operation": with comparison on, each texel becomes 1 where
// `reference OP depth` holds and 0 elsewhere, before filtering.
Rgba Sampler::compared(const Rgba& t) {
  if (!compare_) return t;
  if (std::abs(reference_ - t[0]) < eps_) near_ = true;
  return {compare_passes(s_.compare, reference_, t[0]) ? 1.0 : 0.0, 0, 0, 1};
}

// Texel (i, j) of a level after the address mode (2D), or with "Cube Map
// Edge Handling" (cubes): an index one past a face's edge on one axis reads
// the neighbouring face's texel there. Empty for a cube corner texel, which
// has no face; the linear filter fills it in.
std::optional<Rgba> Sampler::texel(uint32_t level, uint32_t layer, int64_t i, int64_t j) {
  const int64_t w = mip_extent(tex_.width, level), h = mip_extent(tex_.height, level);
  if (!cube_) {
    const int64_t x = wrap(i, w, s_.address_u), y = wrap(j, h, s_.address_v);
    if (x < 0 || y < 0) return compared(border_texel());
    return compared(ref_texel(tex_, level, layer, int32_t(x), int32_t(y)));
  }
  const int64_t n = w;  // faces are square
  const bool out_i = i < 0 || i >= n, out_j = j < 0 || j >= n;
  if (!out_i && !out_j) return compared(ref_texel(tex_, level, layer, int32_t(i), int32_t(j)));
  if (out_i && out_j) return std::nullopt;
  assert(i >= -1 && i <= n && j >= -1 && j <= n && "a cube footprint leaves its face by one texel at most");
  // The texel centre's direction in units of half a texel: (sc, tc) = (2i +
  // 1 - n, 2j + 1 - n) on a face at distance n. One of them is now n + 1,
  // larger than n, so that axis is the major one of the neighbouring face.
  const auto [x, y, z] = face_direction(layer, 2 * i + 1 - n, 2 * j + 1 - n, n);
  const uint32_t face = major_face(x, y, z);
  const auto [sc, tc, ma] = face_axes(face, x, y, z);
  const int64_t m = ma < 0 ? -ma : ma;
  // The texel containing (s, t) = ((sc / m + 1) / 2, (tc / m + 1) / 2):
  // floor((c + m) * n / (2 m)), exact in integers (c + m >= 0 as |c| <= m).
  const int64_t fi = std::clamp<int64_t>((sc + m) * n / (2 * m), 0, n - 1);
  const int64_t fj = std::clamp<int64_t>((tc + m) * n / (2 * m), 0, n - 1);
  return compared(ref_texel(tex_, level, face, int32_t(fi), int32_t(fj)));
}

// The 2 x 2 texels of LINEAR filtering, "Texel Selection": i0 = floor(u' -
// 1/2), alpha = frac(u' - 1/2) (and j0, beta for v'), in the order (i0, j0),
// (i1, j0), (i0, j1), (i1, j1). A cube corner texel, which lies on no face,
// is the mean of the other three ("Cube Map Edge Handling" leaves it to the
// implementation; this is the project's choice).
std::array<std::optional<Rgba>, 4> Sampler::footprint(uint32_t level, const Pos& p, int64_t* i0,
                                                      int64_t* j0, double* alpha, double* beta) {
  const double x = p.u * mip_extent(tex_.width, level) - 0.5;
  const double y = p.v * mip_extent(tex_.height, level) - 0.5;
  *i0 = int64_t(std::floor(x));
  *j0 = int64_t(std::floor(y));
  *alpha = x - double(*i0);
  *beta = y - double(*j0);
  std::array<std::optional<Rgba>, 4> t = {texel(level, p.layer, *i0, *j0), texel(level, p.layer, *i0 + 1, *j0),
                                          texel(level, p.layer, *i0, *j0 + 1),
                                          texel(level, p.layer, *i0 + 1, *j0 + 1)};
  for (size_t k = 0; k < 4; ++k) {
    if (t[k]) continue;
    Rgba mean{};
    for (size_t o = 0; o < 4; ++o) {
      if (o == k) continue;
      assert(t[o] && "only one texel of a footprint is a cube corner");
      for (size_t c = 0; c < 4; ++c) mean[c] += (*t[o])[c] / 3.0;
    }
    t[k] = mean;
  }
  return t;
}

// One level filtered at p, "Texel Selection" and "Texel Filtering".
Rgba Sampler::filter_level(Filter filter, uint32_t level, const Pos& p) {
  const double x = p.u * mip_extent(tex_.width, level), y = p.v * mip_extent(tex_.height, level);
  if (!(std::abs(x) < kMaxTexelCoord && std::abs(y) < kMaxTexelCoord)) {
    near_ = true;
    return {};
  }
  if (filter == Filter::kNearest) {
    // NEAREST: i = floor(u'), j = floor(v'); a cube stays on its face.
    flag_near_integer(x);
    flag_near_integer(y);
    int64_t i = int64_t(std::floor(x)), j = int64_t(std::floor(y));
    if (cube_) {
      const int64_t n = mip_extent(tex_.width, level);
      i = std::clamp<int64_t>(i, 0, n - 1);
      j = std::clamp<int64_t>(j, 0, n - 1);
    }
    return *texel(level, p.layer, i, j);
  }
  // LINEAR: the weights move continuously across texel edges, so no edge
  // is a decision to flag.
  int64_t i0, j0;
  double a, b;
  const auto t = footprint(level, p, &i0, &j0, &a, &b);
  const double w[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
  Rgba r{};
  for (size_t k = 0; k < 4; ++k) {
    for (size_t c = 0; c < 4; ++c) r[c] += w[k] * (*t[k])[c];
  }
  return r;
}

// MipmapMode::kNearest's level for lambda > 0: d = ceil(d' + 1/2) - 1, so
// halves round down, with d' = min(lambda, q).
uint32_t Sampler::nearest_level(double lambda) const {
  const double dp = std::min(lambda, double(tex_.levels - 1));
  return dp <= 0 ? 0 : uint32_t(std::ceil(dp + 0.5) - 1);
}

// The level decisions near their boundaries: those where lambda' - eps and
// lambda' + eps, clamped as lambda is, decide differently. A lambda held
// at min_lod or max_lod by the clamp is no boundary, however near 0 it is.
void Sampler::flag_lambda(double unclamped) {
  auto clamped = [&](double l) {
    const double c = std::clamp(l, double(s_.min_lod), double(s_.max_lod));
    return std::isnan(c) ? double(s_.min_lod) : c;
  };
  const double lo = clamped(unclamped - eps_), hi = clamped(unclamped + eps_);
  const double q = tex_.levels - 1;
  // The mag/min switch (only a decision when the two filters differ).
  if ((lo <= 0) != (hi <= 0) && s_.mag_filter != s_.min_filter) near_ = true;
  // The nearest level's rounding.
  if (s_.mipmap_mode == MipmapMode::kNearest && lo > 0 && nearest_level(lo) != nearest_level(hi)) near_ = true;
  // The linear blend reaching the last level, where d_hi stops at q: the
  // value is continuous there, but an implementation's split of lambda into
  // level and fraction is not, so it is flagged as well.
  if (s_.mipmap_mode == MipmapMode::kLinear && q > 0 && lo < q && hi >= q) near_ = true;
}

// "Level-of-Detail Operation" after lambda is known, and "Image Level(s)
// Selection": lambda <= 0 magnifies at level 0; otherwise min_filter at the
// level mipmap_mode picks, with d' = clamp(lambda, 0, q), q = levels - 1.
Rgba Sampler::filter_lambda(double lambda, const Pos& p) {
  if (lambda <= 0) return filter_level(s_.mag_filter, 0, p);
  const uint32_t q = tex_.levels - 1;
  const double dp = std::min(lambda, double(q));
  switch (s_.mipmap_mode) {
    case MipmapMode::kNone: return filter_level(s_.min_filter, 0, p);
    case MipmapMode::kNearest: return filter_level(s_.min_filter, nearest_level(lambda), p);
    case MipmapMode::kLinear: {
      // d_hi = floor(d'), d_lo = min(d_hi + 1, q), delta = frac(d').
      const uint32_t hi = uint32_t(std::floor(dp));
      if (hi == q) return filter_level(s_.min_filter, q, p);
      const double delta = dp - std::floor(dp);
      const Rgba a = filter_level(s_.min_filter, hi, p), b = filter_level(s_.min_filter, hi + 1, p);
      Rgba r;
      for (size_t c = 0; c < 4; ++c) r[c] = (1 - delta) * a[c] + delta * b[c];
      return r;
    }
  }
  return {};
}

// "Texel Gathering": the LINEAR footprint of level 0, one component of each
// texel in the order (i0, j1), (i1, j1), (i1, j0), (i0, j0). The footprint
// itself is the decision here, so its edges are flagged.
Rgba Sampler::gather(const Pos& p) {
  const double x = p.u * tex_.width - 0.5, y = p.v * tex_.height - 0.5;
  if (!(std::abs(x) < kMaxTexelCoord && std::abs(y) < kMaxTexelCoord)) {
    near_ = true;
    return {};
  }
  flag_near_integer(x);
  flag_near_integer(y);
  int64_t i0, j0;
  double a, b;
  const auto t = footprint(0, p, &i0, &j0, &a, &b);
  // A comparison's result is in component 0 (OpImageDrefGather).
  const size_t c = compare_ ? 0 : size_t(std::clamp(q_.component, 0, 3));
  return {(*t[2])[c], (*t[3])[c], (*t[1])[c], (*t[0])[c]};
}

RefResult Sampler::run() {
  if (q_.op == RefOp::kFetch) return {fetch(), false};
  if (!inputs_finite()) return {{}, true};
  const std::optional<Pos> centre = position(q_.coord);
  if (!centre) return {{}, true};
  if (q_.op == RefOp::kGather) {
    const Rgba r = gather(*centre);
    return {r, near_};
  }

  // "Scale Factor Operation": the derivatives of (u, v) in level-0 texels,
  // rho_x = |d(u', v')/dx|, rho_y = |d(u', v')/dy|. A cube's (s, t) change
  // with the direction by the quotient rule on s = 1/2 (sc / |ma| + 1):
  // ds/dx = 1/2 (dsc/dx |ma| - sc d|ma|/dx) / ma^2, d|ma| = sign(ma) dma.
  double dudx = q_.ddx[0], dvdx = q_.ddx[1], dudy = q_.ddy[0], dvdy = q_.ddy[1];
  if (cube_) {
    const uint32_t face = centre->layer;
    const auto [sc, tc, ma] = face_axes(face, q_.coord[0], q_.coord[1], q_.coord[2]);
    const auto dx = face_axes(face, q_.ddx[0], q_.ddx[1], q_.ddx[2]);
    const auto dy = face_axes(face, q_.ddy[0], q_.ddy[1], q_.ddy[2]);
    const double am = std::abs(ma), sgn = ma < 0 ? -1.0 : 1.0, ma2 = ma * ma;
    dudx = 0.5 * (dx[0] * am - sc * sgn * dx[2]) / ma2;
    dvdx = 0.5 * (dx[1] * am - tc * sgn * dx[2]) / ma2;
    dudy = 0.5 * (dy[0] * am - sc * sgn * dy[2]) / ma2;
    dvdy = 0.5 * (dy[1] * am - tc * sgn * dy[2]) / ma2;
  }
  const double w = tex_.width, h = tex_.height;
  const double rho_x = std::sqrt((dudx * w) * (dudx * w) + (dvdx * h) * (dvdx * h));
  const double rho_y = std::sqrt((dudy * w) * (dudy * w) + (dvdy * h) * (dvdy * h));
  // Derivatives so large that rho overflows are as good as infinite ones.
  if (!std::isfinite(rho_x) || !std::isfinite(rho_y)) return {{}, true};

  // "Level-of-Detail Operation": lambda_base = log2(rho_max) isotropically;
  // anisotropically (the specification's example, which types.hpp adopts)
  // eta = min(rho_max / rho_min, max_anisotropy), N = ceil(eta) probes and
  // lambda_base = log2(rho_max / eta). kLod gives lambda_base and one probe.
  const double rho_max = std::max(rho_x, rho_y), rho_min = std::min(rho_x, rho_y);
  const double max_aniso = s_.max_anisotropy;
  assert(max_aniso >= 1 && max_aniso <= 16 && "a valid sampler's max_anisotropy is in [1, 16]");
  double lambda_base = 0;
  uint32_t probes = 1;
  if (q_.op == RefOp::kLod) {
    lambda_base = q_.lod;
  } else if (max_aniso > 1 && !cube_) {
    // (Cubes filter isotropically, as types.hpp's SamplerDesc says.)
    double eta = 1;
    if (rho_min > 0) {
      const double ratio = rho_max / rho_min;
      eta = std::min(ratio, max_aniso);
      // ceil(eta) changes at integers below max_anisotropy (above it eta is
      // clamped, and at it the count is the same on both sides).
      const double k = std::nearbyint(ratio);
      if (std::abs(ratio - k) <= eps_ * k && k < max_aniso) near_ = true;
    } else if (rho_max > 0) {
      eta = max_aniso;
    }
    probes = uint32_t(std::ceil(eta));
    if (probes > 1 && std::abs(rho_x - rho_y) <= eps_ * rho_max) near_ = true;  // the major axis
    lambda_base = std::log2(rho_max / eta);
  } else {
    lambda_base = std::log2(rho_max);
  }
  // lambda' = lambda_base + clamp(sampler bias + shader bias, -16, 16);
  // lambda = clamp(lambda', min_lod, max_lod), NaN taken as min_lod.
  const double shader_bias = q_.op == RefOp::kBias ? q_.lod : 0.0;
  const double bias = std::clamp(double(s_.lod_bias) + shader_bias, -16.0, 16.0);
  double lambda = std::clamp(lambda_base + bias, double(s_.min_lod), double(s_.max_lod));
  if (std::isnan(lambda)) lambda = s_.min_lod;
  flag_lambda(lambda_base + bias);

  if (probes == 1) {
    const Rgba r = filter_lambda(lambda, *centre);
    return {r, near_};
  }
  // Anisotropic probes (the specification's example): N points spaced
  // evenly along the longer screen axis's derivative, (i / (N + 1) - 1/2)
  // of it from the centre, each filtered at the same lambda, averaged. A
  // cube's probes move its direction and each picks its own face; an
  // array's stay on the centre's layer.
  const double* d = rho_x >= rho_y ? q_.ddx : q_.ddy;
  Rgba sum{};
  for (uint32_t k = 1; k <= probes; ++k) {
    const double offset = double(k) / double(probes + 1) - 0.5;
    double coord[3] = {q_.coord[0] + offset * d[0], q_.coord[1] + offset * d[1], q_.coord[2]};
    if (cube_) coord[2] += offset * d[2];
    std::optional<Pos> p = position(coord);
    if (!p) {
      near_ = true;
      continue;
    }
    if (!cube_) p->layer = centre->layer;
    const Rgba r = filter_lambda(lambda, *p);
    for (size_t c = 0; c < 4; ++c) sum[c] += r[c] / probes;
  }
  return {sum, near_};
}

}  // namespace

uint32_t ref_texel_bytes(Format format) {
  switch (format) {
    case Format::kR8_UNORM: return 1;
    case Format::kRG8_UNORM:
    case Format::kRGB565_UNORM:
    case Format::kD16_UNORM: return 2;
    case Format::kRGBA8_UNORM:
    case Format::kBGRA8_UNORM:
    case Format::kRGBA8_SRGB:
    case Format::kD32_FLOAT:
    case Format::kD24_UNORM_S8_UINT: return 4;
    case Format::kRGBA16_FLOAT:
    case Format::kD32_FLOAT_S8_UINT: return 8;
    case Format::kRGBA32_FLOAT: return 16;
    case Format::kUndefined: break;
  }
  return 0;
}

RefTexture ref_make_texture(TextureType type, Format format, uint32_t width, uint32_t height, uint32_t layers,
                            uint32_t levels) {
  RefTexture tex;
  tex.type = type;
  tex.format = format;
  tex.width = width;
  tex.height = height;
  tex.layers = layers;
  tex.levels = levels == 0 ? full_mip_count(width, height) : levels;
  for (uint32_t d = 0; d < tex.levels; ++d) {
    tex.level_bytes.emplace_back(size_t(mip_extent(width, d)) * mip_extent(height, d) * layers *
                                 ref_texel_bytes(format));
  }
  return tex;
}

std::array<double, 4> ref_texel(const RefTexture& tex, uint32_t level, uint32_t layer, int32_t x, int32_t y) {
  assert(inside(tex, level, layer, x, y) && "ref_texel reads inside the level");
  assert(tex.level_bytes.size() == tex.levels && "every level has its bytes");
  const uint8_t* p = tex.level_bytes[level].data() + texel_offset(tex, level, layer, x, y);
  auto u8 = [&](int k) { return p[k] / 255.0; };
  switch (tex.format) {
    case Format::kR8_UNORM: return {u8(0), 0, 0, 1};
    case Format::kRG8_UNORM: return {u8(0), u8(1), 0, 1};
    case Format::kRGBA8_UNORM: return {u8(0), u8(1), u8(2), u8(3)};
    case Format::kBGRA8_UNORM: return {u8(2), u8(1), u8(0), u8(3)};
    case Format::kRGBA8_SRGB:
      return {srgb_to_linear(u8(0)), srgb_to_linear(u8(1)), srgb_to_linear(u8(2)), u8(3)};
    case Format::kRGB565_UNORM: {
      const uint16_t v = load<uint16_t>(p);
      return {(v >> 11) / 31.0, ((v >> 5) & 63) / 63.0, (v & 31) / 31.0, 1};
    }
    case Format::kRGBA16_FLOAT: {
      Rgba r;
      for (size_t c = 0; c < 4; ++c) r[c] = half_to_float(load<uint16_t>(p + 2 * c));
      return r;
    }
    case Format::kRGBA32_FLOAT: {
      Rgba r;
      for (size_t c = 0; c < 4; ++c) r[c] = load<float>(p + 4 * c);
      return r;
    }
    case Format::kD16_UNORM: return {load<uint16_t>(p) / 65535.0, 0, 0, 1};
    case Format::kD24_UNORM_S8_UINT: return {(load<uint32_t>(p) >> 8) / 16777215.0, 0, 0, 1};
    case Format::kD32_FLOAT:
    case Format::kD32_FLOAT_S8_UINT: return {load<float>(p), 0, 0, 1};
    case Format::kUndefined: break;
  }
  return {};
}

void ref_store_texel(RefTexture& tex, uint32_t level, uint32_t layer, int32_t x, int32_t y,
                     const std::array<double, 4>& rgba) {
  assert(inside(tex, level, layer, x, y) && "ref_store_texel writes inside the level");
  uint8_t* p = tex.level_bytes[level].data() + texel_offset(tex, level, layer, x, y);
  auto u8 = [&](double v) { return uint8_t(unorm_encode(v, 255)); };
  switch (tex.format) {
    case Format::kR8_UNORM: p[0] = u8(rgba[0]); break;
    case Format::kRG8_UNORM:
      p[0] = u8(rgba[0]);
      p[1] = u8(rgba[1]);
      break;
    case Format::kRGBA8_UNORM:
      for (size_t c = 0; c < 4; ++c) p[c] = u8(rgba[c]);
      break;
    case Format::kBGRA8_UNORM:
      p[0] = u8(rgba[2]);
      p[1] = u8(rgba[1]);
      p[2] = u8(rgba[0]);
      p[3] = u8(rgba[3]);
      break;
    case Format::kRGBA8_SRGB:
      for (size_t c = 0; c < 3; ++c) p[c] = u8(linear_to_srgb(std::clamp(rgba[c], 0.0, 1.0)));
      p[3] = u8(rgba[3]);
      break;
    case Format::kRGB565_UNORM:
      store<uint16_t>(p, uint16_t(unorm_encode(rgba[0], 31) << 11 | unorm_encode(rgba[1], 63) << 5 |
                                  unorm_encode(rgba[2], 31)));
      break;
    case Format::kRGBA16_FLOAT:
      for (size_t c = 0; c < 4; ++c) store<uint16_t>(p + 2 * c, float_to_half(float(rgba[c])));
      break;
    case Format::kRGBA32_FLOAT:
      for (size_t c = 0; c < 4; ++c) store<float>(p + 4 * c, float(rgba[c]));
      break;
    case Format::kD16_UNORM: store<uint16_t>(p, uint16_t(unorm_encode(rgba[0], 65535))); break;
    case Format::kD24_UNORM_S8_UINT: store<uint32_t>(p, unorm_encode(rgba[0], 16777215) << 8); break;
    case Format::kD32_FLOAT: store<float>(p, float(rgba[0])); break;
    case Format::kD32_FLOAT_S8_UINT:
      store<float>(p, float(rgba[0]));
      store<uint32_t>(p + 4, 0);
      break;
    case Format::kUndefined: break;
  }
}

RefResult ref_sample(const RefTexture& tex, const SamplerDesc& sampler, const RefQuery& query, double eps) {
  return Sampler(tex, sampler, query, eps).run();
}

}  // namespace tessera::test
