// Animation sampling and posing (src/scene/animation.cpp) against hand
// values, closed forms and double-precision references: the inverse
// trigonometry against libm, slerp, the three interpolations and their
// clamping, world matrices, joint matrices and skinning, and scene bounds
// on small models built here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "tessera/animation.hpp"

namespace tessera::scene {
namespace {

// ---- double-precision references ---------------------------------------

struct Dq {
  double x = 0, y = 0, z = 0, w = 1;
};
struct Dm {
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};  // [column][row]
};
struct Dv {
  double x = 0, y = 0, z = 0;
};

Dq dq(Quat q) { return {q.x, q.y, q.z, q.w}; }
double ddot(Dq a, Dq b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
Dq dnormalize(Dq q) {
  const double n = std::sqrt(ddot(q, q));
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}
// A rotation of `angle` radians about a unit axis, as a quaternion.
Dq axis_angle(double ax, double ay, double az, double angle) {
  const double s = std::sin(angle / 2);
  return {ax * s, ay * s, az * s, std::cos(angle / 2)};
}
Quat to_float(Dq q) { return {float(q.x), float(q.y), float(q.z), float(q.w)}; }

// The textbook slerp: theta from acos of the dot, shorter arc.
Dq ref_slerp(Dq a, Dq b, double t) {
  a = dnormalize(a);
  b = dnormalize(b);
  double d = ddot(a, b);
  if (d < 0) {
    b = {-b.x, -b.y, -b.z, -b.w};
    d = -d;
  }
  const double theta = std::acos(std::min(d, 1.0));
  if (theta < 1e-12) return a;
  const double wa = std::sin((1 - t) * theta) / std::sin(theta);
  const double wb = std::sin(t * theta) / std::sin(theta);
  return dnormalize({wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z, wa * a.w + wb * b.w});
}

Dm ref_trs(Dv t, Dq q, Dv s) {
  q = dnormalize(q);
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};  // [row][col]
  const double sc[3] = {s.x, s.y, s.z};
  Dm m;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m.m[c][row] = r[row][c] * sc[c];
  m.m[3][0] = t.x;
  m.m[3][1] = t.y;
  m.m[3][2] = t.z;
  return m;
}
Dm ref_trs(const Trs& trs) {
  return ref_trs({trs.translation.x, trs.translation.y, trs.translation.z}, dq(trs.rotation),
                 {trs.scale.x, trs.scale.y, trs.scale.z});
}
Dm dmul(const Dm& a, const Dm& b) {
  Dm r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a.m[k][row] * b.m[c][k];
      r.m[c][row] = s;
    }
  return r;
}
Dm dm(const Mat4f& f) {
  Dm r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) r.m[c][row] = f.m[c][row];
  return r;
}
Mat4f to_float(const Dm& d) {
  Mat4f r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) r.m[c][row] = float(d.m[c][row]);
  return r;
}
// Inverse of an affine matrix (rotation-scale block and translation).
Dm dinvert_affine(const Dm& a) {
  const double(*m)[4] = a.m;
  // The 3x3 block's inverse by cofactors; element [c][r] of the result.
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2]) -
                     m[1][0] * (m[0][1] * m[2][2] - m[2][1] * m[0][2]) +
                     m[2][0] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]);
  Dm r;
  r.m[0][0] = (m[1][1] * m[2][2] - m[2][1] * m[1][2]) / det;
  r.m[1][0] = -(m[1][0] * m[2][2] - m[2][0] * m[1][2]) / det;
  r.m[2][0] = (m[1][0] * m[2][1] - m[2][0] * m[1][1]) / det;
  r.m[0][1] = -(m[0][1] * m[2][2] - m[2][1] * m[0][2]) / det;
  r.m[1][1] = (m[0][0] * m[2][2] - m[2][0] * m[0][2]) / det;
  r.m[2][1] = -(m[0][0] * m[2][1] - m[2][0] * m[0][1]) / det;
  r.m[0][2] = (m[0][1] * m[1][2] - m[1][1] * m[0][2]) / det;
  r.m[1][2] = -(m[0][0] * m[1][2] - m[1][0] * m[0][2]) / det;
  r.m[2][2] = (m[0][0] * m[1][1] - m[1][0] * m[0][1]) / det;
  for (int row = 0; row < 3; ++row)
    r.m[3][row] = -(r.m[0][row] * m[3][0] + r.m[1][row] * m[3][1] + r.m[2][row] * m[3][2]);
  return r;
}
Dv dapply(const Dm& m, Dv p) {
  return {m.m[0][0] * p.x + m.m[1][0] * p.y + m.m[2][0] * p.z + m.m[3][0],
          m.m[0][1] * p.x + m.m[1][1] * p.y + m.m[2][1] * p.z + m.m[3][1],
          m.m[0][2] * p.x + m.m[1][2] * p.y + m.m[2][2] * p.z + m.m[3][2]};
}

void expect_matrix_near(const Mat4f& got, const Dm& want, double tol, const char* what) {
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row)
      EXPECT_NEAR(got.m[c][row], want.m[c][row], tol) << what << " [" << c << "][" << row << "]";
}
void expect_quat_near(Quat got, Dq want, double tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
  EXPECT_NEAR(got.w, want.w, tol);
}
bool same_bits(Quat a, Quat b) {
  return std::memcmp(&a, &b, sizeof(Quat)) == 0;
}

AnimationSampler make_sampler(std::vector<float> input, std::vector<float> output, uint32_t components,
                              Interpolation interpolation) {
  AnimationSampler s;
  s.input = std::move(input);
  s.output = std::move(output);
  s.components = components;
  s.interpolation = interpolation;
  return s;
}

std::vector<float> sample3(const AnimationSampler& s, float t) {
  std::vector<float> out(3, -99.0f);
  sample(s, t, false, out.data());
  return out;
}
Quat sample_rotation(const AnimationSampler& s, float t) {
  Quat q{-9, -9, -9, -9};
  sample(s, t, true, &q.x);
  return q;
}

// ---- inverse trigonometry -------------------------------------------------

// Relative error allowed against libm, whose acos and atan2 are within an
// ulp or so of the true value: 1e-15 is about 4.5 ulps.
constexpr double kTrigRel = 1e-15;

void expect_rel(double got, double want, const char* what, double arg0, double arg1 = 0) {
  EXPECT_LE(std::fabs(got - want), kTrigRel * std::fabs(want))
      << what << "(" << arg0 << ", " << arg1 << ") = " << got << ", libm " << want;
}

TEST(InverseTrig, AcosMatchesLibm) {
  const uint64_t seed = 20240611;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> xs = {-1.0, -0.5, -0.0, 0.0, 0.5, 1.0, 1e-300, -1e-300, 0x1p-1060, 0.7071067811865476};
  for (int k = 1; k <= 52; ++k) {
    xs.push_back(1.0 - std::ldexp(1.0, -k));  // results down to 1.5e-8
    xs.push_back(-1.0 + std::ldexp(1.0, -k));
    xs.push_back(std::ldexp(1.0, -k));
  }
  for (int i = 0; i < 200000; ++i) xs.push_back(u(rng));
  for (double x : xs) expect_rel(scene::acos(x), std::acos(x), "acos", x);
  EXPECT_EQ(scene::acos(1.0), 0.0);
  // Clamped to [-1, 1]; NaN stays NaN.
  EXPECT_EQ(scene::acos(1.5), 0.0);
  EXPECT_EQ(scene::acos(-7.0), scene::acos(-1.0));
  EXPECT_NEAR(scene::acos(-1.0), kPi, 1e-15 * kPi);
  EXPECT_TRUE(std::isnan(scene::acos(std::numeric_limits<double>::quiet_NaN())));
}

TEST(InverseTrig, Atan2MatchesLibmInEveryQuadrantAndScale) {
  const uint64_t seed = 77;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mant(0.5, 1.0);
  std::uniform_int_distribution<int> expo(-70, 70), sign(0, 1);
  for (int i = 0; i < 300000; ++i) {
    // Ratios from 2^-140 to 2^140, so every branch (|y| <= |x| or not,
    // x < 0, the reduction at 0.66) is taken many times.
    const double y = (sign(rng) ? -1 : 1) * std::ldexp(mant(rng), expo(rng));
    const double x = (sign(rng) ? -1 : 1) * std::ldexp(mant(rng), i % 3 == 0 ? expo(rng) : expo(rng) / 8);
    expect_rel(scene::atan2(y, x), std::atan2(y, x), "atan2", y, x);
  }
  // Around the branch points: |y| = |x|, |y/x| = 0.66, near the axes.
  for (double r : {1.0, 0.66, 0.6600000000000001, 0.6599999999999999, 1 / 0.66, 1e-17, 1e17}) {
    for (double sx : {1.0, -1.0})
      for (double sy : {1.0, -1.0}) expect_rel(scene::atan2(sy * r, sx), std::atan2(sy * r, sx), "atan2", sy * r, sx);
  }
}

TEST(InverseTrig, Atan2SpecialValuesAsIeee) {
  const double inf = std::numeric_limits<double>::infinity();
  const double cases[][2] = {{0.0, 0.0},   {-0.0, 0.0},  {0.0, -0.0}, {-0.0, -0.0}, {0.0, 3.0},
                             {-0.0, -3.0}, {2.0, 0.0},   {-2.0, -0.0}, {inf, inf},  {-inf, inf},
                             {inf, -inf},  {-inf, -inf}, {inf, 1.0},  {1.0, inf},  {-1.0, -inf},
                             {1e-320, 1.0}, {1.0, 1e-320}, {1e308, -1e-308}};
  for (const auto& c : cases) {
    const double got = scene::atan2(c[0], c[1]), want = std::atan2(c[0], c[1]);
    EXPECT_LE(std::fabs(got - want), kTrigRel * std::fabs(want)) << "atan2(" << c[0] << ", " << c[1] << ")";
    EXPECT_EQ(std::signbit(got), std::signbit(want)) << "atan2(" << c[0] << ", " << c[1] << ")";
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(scene::atan2(nan, 1.0)));
  EXPECT_TRUE(std::isnan(scene::atan2(1.0, nan)));
}

// ---- quaternions ----------------------------------------------------------

// The slerp tolerance: the result is computed in double and rounded once,
// so it is within half a float ulp of the true value, 2^-25 < 3e-8 for
// components below 1; the margin is for the reference's own error.
constexpr double kSlerpTol = 3.5e-8;

TEST(Quaternion, NormalizeKeepsUnitKeysAndScalesOthers) {
  const Quat unit = to_float(dnormalize({0.1, -0.7, 0.3, 0.5}));
  EXPECT_TRUE(same_bits(normalize(unit), unit));
  const Quat scaled{0, 0, 3, 4};
  const Quat n = normalize(scaled);
  EXPECT_FLOAT_EQ(n.z, 0.6f);
  EXPECT_FLOAT_EQ(n.w, 0.8f);
  EXPECT_EQ(n.x, 0.0f);
  const Quat zero = normalize(Quat{0, 0, 0, 0});
  EXPECT_TRUE(same_bits(zero, Quat{0, 0, 0, 1}));
  const Quat bad = normalize(Quat{std::numeric_limits<float>::quiet_NaN(), 0, 0, 1});
  EXPECT_TRUE(same_bits(bad, Quat{0, 0, 0, 1}));
}

TEST(Quaternion, SlerpEndpointsAreTheInputsBitForBit) {
  const Quat a = to_float(dnormalize({0.2, 0.4, -0.1, 0.9}));
  const Quat b = to_float(dnormalize({-0.3, 0.1, 0.8, 0.5}));
  ASSERT_GT(ddot(dq(a), dq(b)), 0);
  EXPECT_TRUE(same_bits(slerp(a, b, 0.0f), a));
  EXPECT_TRUE(same_bits(slerp(a, b, 1.0f), b));
  // b negated: the shorter arc ends at -(-b) = b.
  const Quat nb{-b.x, -b.y, -b.z, -b.w};
  EXPECT_TRUE(same_bits(slerp(a, nb, 1.0f), b));
  EXPECT_TRUE(same_bits(slerp(a, b, std::numeric_limits<float>::quiet_NaN()), a));
}

TEST(Quaternion, SlerpTakesTheShorterArc) {
  // 190 degrees about z is -170 degrees the short way: halfway is -85
  // degrees, where the long way would give +95.
  const Quat a{0, 0, 0, 1};
  const Quat b = to_float(axis_angle(0, 0, 1, 190 * kPi / 180));
  ASSERT_LT(b.w, 0.0f);
  expect_quat_near(slerp(a, b, 0.5f), axis_angle(0, 0, 1, -85 * kPi / 180), kSlerpTol);
  // The same with a and -a: one rotation, so every t gives a.
  const Quat c = to_float(dnormalize({0.3, -0.2, 0.6, 0.7}));
  const Quat nc{-c.x, -c.y, -c.z, -c.w};
  for (float t : {0.25f, 0.5f, 0.9f}) expect_quat_near(slerp(c, nc, t), dq(c), kSlerpTol);
}

TEST(Quaternion, SlerpHalfTurnApartFollowsTheDotSign) {
  // Exactly 180 degrees apart (dot 0): no negation, halfway is +90 degrees.
  const Quat a{0, 0, 0, 1};
  expect_quat_near(slerp(a, Quat{0, 0, 1, 0}, 0.5f), axis_angle(0, 0, 1, kPi / 2), kSlerpTol);
  // A hair past 180 (dot < 0): the other way round, halfway is -90 degrees.
  const Dq past = dnormalize({0, 0, 1, -1e-4});
  const Quat got = slerp(a, to_float(past), 0.5f);
  expect_quat_near(got, ref_slerp({0, 0, 0, 1}, past, 0.5), kSlerpTol);
  EXPECT_LT(got.z, -0.7f);
}

TEST(Quaternion, SlerpTinyAngles) {
  const Dq a = dnormalize({0.1, 0.2, 0.3, 0.9});
  // Rotations by 2e-7 rad (below the 1e-6 fallback to normalized lerp) and
  // 4e-6 rad (slerp proper) about x, composed onto a: the exact result at
  // t is a rotated by t times the angle.
  for (double angle : {2e-7, 4e-6, 1e-3}) {
    auto rotated = [&](double phi) {
      const Dq r = axis_angle(1, 0, 0, phi);  // r * a
      return Dq{r.w * a.x + r.x * a.w + r.y * a.z - r.z * a.y, r.w * a.y - r.x * a.z + r.y * a.w + r.z * a.x,
                r.w * a.z + r.x * a.y - r.y * a.x + r.z * a.w, r.w * a.w - r.x * a.x - r.y * a.y - r.z * a.z};
    };
    const Quat q0 = to_float(a), q1 = to_float(rotated(angle));
    for (float t : {0.125f, 0.5f, 0.8f}) {
      SCOPED_TRACE(testing::Message() << "angle " << angle << " t " << t);
      const Quat got = slerp(q0, q1, t);
      expect_quat_near(got, ref_slerp(dq(q0), dq(q1), t), kSlerpTol);
      EXPECT_NEAR(ddot(dq(got), dq(got)), 1.0, 2.5e-7);
    }
  }
  const Quat q = to_float(a);
  expect_quat_near(slerp(q, q, 0.3f), dq(q), kSlerpTol);
}

TEST(Quaternion, SlerpMatchesDoubleReferenceOnRandomPairs) {
  const uint64_t seed = 12345;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<float> ut(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    const Dq a = dnormalize({g(rng), g(rng), g(rng), g(rng)});
    Dq b = dnormalize({g(rng), g(rng), g(rng), g(rng)});
    if (i % 4 == 1) b = dnormalize({a.x + 1e-3 * b.x, a.y + 1e-3 * b.y, a.z + 1e-3 * b.z, a.w + 1e-3 * b.w});
    if (i % 4 == 2) b = dnormalize({-a.x + 0.05 * b.x, -a.y + 0.05 * b.y, -a.z + 0.05 * b.z, -a.w + 0.05 * b.w});
    const Quat q0 = to_float(a), q1 = to_float(b);
    const float t = i % 16 == 0 ? 1e-6f : ut(rng);
    const Quat got = slerp(q0, q1, t);
    const Dq want = ref_slerp(dq(q0), dq(q1), t);
    ASSERT_NEAR(got.x, want.x, kSlerpTol) << "pair " << i << " t " << t;
    ASSERT_NEAR(got.y, want.y, kSlerpTol) << "pair " << i << " t " << t;
    ASSERT_NEAR(got.z, want.z, kSlerpTol) << "pair " << i << " t " << t;
    ASSERT_NEAR(got.w, want.w, kSlerpTol) << "pair " << i << " t " << t;
  }
}

TEST(Quaternion, ToMatrixIsTrsAndIgnoresTheQuaternionsLength) {
  Trs trs;
  trs.translation = {1.5f, -2, 3};
  trs.rotation = to_float(dnormalize({0.3, -0.5, 0.2, 0.8}));
  trs.scale = {2, 0.5f, -1.25f};
  const Mat4f m = to_matrix(trs);
  expect_matrix_near(m, ref_trs(trs), 3e-7, "to_matrix");
  Trs doubled = trs;
  doubled.rotation = {trs.rotation.x * 2, trs.rotation.y * 2, trs.rotation.z * 2, trs.rotation.w * 2};
  expect_matrix_near(to_matrix(doubled), ref_trs(trs), 3e-7, "to_matrix of 2q");
  // The identity TRS is the identity, exactly.
  const Mat4f id = to_matrix(Trs{}), want = Mat4f::identity();
  EXPECT_EQ(std::memcmp(&id, &want, sizeof(Mat4f)), 0);
}

// ---- sampling ---------------------------------------------------------------

TEST(Sample, LinearTranslationByHand) {
  const AnimationSampler s = make_sampler({0, 2, 3}, {0, 0, 0, 4, -2, 8, 1, 1, 1}, 3, Interpolation::kLinear);
  EXPECT_EQ(sample3(s, 0.5f), (std::vector<float>{1, -0.5f, 2}));  // s = 1/4 of the first key pair
  EXPECT_EQ(sample3(s, 1.5f), (std::vector<float>{3, -1.5f, 6}));
  EXPECT_EQ(sample3(s, 2.5f), (std::vector<float>{2.5f, -0.5f, 4.5f}));
  EXPECT_EQ(sample3(s, 2.0f), (std::vector<float>{4, -2, 8}));
  const std::vector<float> third = sample3(s, 2.75f);
  EXPECT_FLOAT_EQ(third[0], 1.75f);
  EXPECT_FLOAT_EQ(third[1], 0.25f);
  EXPECT_FLOAT_EQ(third[2], 2.75f);
}

TEST(Sample, StepAtKeysAndBetween) {
  const AnimationSampler s = make_sampler({0, 1, 2.5f}, {1, 2, 3, 4, 5, 6, 7, 8, 9}, 3, Interpolation::kStep);
  EXPECT_EQ(sample3(s, 0.0f), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(sample3(s, 0.999f), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(sample3(s, 1.0f), (std::vector<float>{4, 5, 6}));  // exactly on a key: that key
  EXPECT_EQ(sample3(s, std::nextafter(1.0f, 0.0f)), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(sample3(s, 2.4f), (std::vector<float>{4, 5, 6}));
  EXPECT_EQ(sample3(s, 2.5f), (std::vector<float>{7, 8, 9}));
  EXPECT_EQ(sample3(s, 100.0f), (std::vector<float>{7, 8, 9}));
}

// A Hermite spline reproduces any cubic whose values and derivatives it is
// given at the keys, so with keys from f and f' the sampler must return f
// everywhere; unequal key intervals check that tangents are scaled by them.
TEST(Sample, CubicSplineReproducesACubic) {
  auto f = [](int i, double t) {
    const double a = 0.5 + i, b = -2 + 0.5 * i, c = 1 - i, d = 3;
    return ((a * t + b) * t + c) * t + d;
  };
  auto df = [](int i, double t) {
    const double a = 0.5 + i, b = -2 + 0.5 * i, c = 1 - i;
    return (3 * a * t + 2 * b) * t + c;
  };
  const std::vector<float> times = {0.5f, 1.25f, 3.0f, 3.125f};
  std::vector<float> out;
  for (float tk : times) {
    for (int i = 0; i < 3; ++i) out.push_back(float(df(i, tk)));  // in-tangent
    for (int i = 0; i < 3; ++i) out.push_back(float(f(i, tk)));   // value
    for (int i = 0; i < 3; ++i) out.push_back(float(df(i, tk)));  // out-tangent
  }
  const AnimationSampler s = make_sampler(times, out, 3, Interpolation::kCubicSpline);
  for (float t : {0.5f, 0.6f, 1.0f, 1.25f, 2.0f, 2.9f, 3.0f, 3.0625f, 3.125f}) {
    const std::vector<float> got = sample3(s, t);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], f(i, t), 2e-6 * (1 + std::fabs(f(i, t)))) << "t " << t;
  }
  // Beyond the keys: the first and last values, never a tangent.
  EXPECT_EQ(sample3(s, 0.0f), (std::vector<float>{out[3], out[4], out[5]}));
  EXPECT_EQ(sample3(s, 5.0f), (std::vector<float>{out[30], out[31], out[32]}));
}

TEST(Sample, CubicSplineTangentsByHand) {
  // One component, keys at 0 and 2: v0 = 1, b0 = 3, v1 = 5, a1 = -1.
  // At s = 1/2: h = (1/2, 1/8, 1/2, -1/8), so p = 0.5 + 0.125*2*3 + 2.5 - 0.125*2*(-1) = 4.0.
  AnimationSampler s = make_sampler({0, 2}, {7, 1, 3, -1, 5, 9}, 1, Interpolation::kCubicSpline);
  float v = 0;
  sample(s, 1.0f, false, &v);
  EXPECT_FLOAT_EQ(v, 4.0f);
}

TEST(Sample, ClampsBeforeTheFirstAndAfterTheLastKey) {
  for (Interpolation ip : {Interpolation::kLinear, Interpolation::kStep, Interpolation::kCubicSpline}) {
    const bool cubic = ip == Interpolation::kCubicSpline;
    std::vector<float> out;
    for (float v : {10.0f, 20.0f}) {
      if (cubic) out.insert(out.end(), {99, 99, 99});
      out.insert(out.end(), {v, v + 1, v + 2});
      if (cubic) out.insert(out.end(), {-99, -99, -99});
    }
    const AnimationSampler s = make_sampler({1, 2}, out, 3, ip);
    const float inf = std::numeric_limits<float>::infinity();
    for (float t : {-5.0f, 0.0f, 1.0f, -inf, std::numeric_limits<float>::quiet_NaN()})
      EXPECT_EQ(sample3(s, t), (std::vector<float>{10, 11, 12})) << "t " << t << " interpolation " << int(ip);
    for (float t : {2.0f, 3.0f, inf})
      EXPECT_EQ(sample3(s, t), (std::vector<float>{20, 21, 22})) << "t " << t << " interpolation " << int(ip);
  }
}

TEST(Sample, OneKeyIsConstant) {
  for (Interpolation ip : {Interpolation::kLinear, Interpolation::kStep, Interpolation::kCubicSpline}) {
    const bool cubic = ip == Interpolation::kCubicSpline;
    const AnimationSampler s = make_sampler(
        {0.75f}, cubic ? std::vector<float>{5, 5, 5, 1, 2, 3, 6, 6, 6} : std::vector<float>{1, 2, 3}, 3, ip);
    for (float t : {-1.0f, 0.75f, 0.8f, 1e9f}) EXPECT_EQ(sample3(s, t), (std::vector<float>{1, 2, 3}));
  }
}

TEST(Sample, BinarySearchFindsTheKeyAmongThousands) {
  // 5000 keys at irregular times, value k at key k: LINEAR gives k + s.
  std::vector<float> times, values;
  double t = 0;
  for (int k = 0; k < 5000; ++k) {
    times.push_back(float(t));
    values.push_back(float(k));
    t += 0.01 + 0.005 * (k % 7);
  }
  const AnimationSampler s = make_sampler(times, values, 1, Interpolation::kLinear);
  for (int k : {0, 1, 2, 17, 1234, 2500, 4097, 4998, 4999}) {
    float v = -1;
    sample(s, times[size_t(k)], false, &v);
    EXPECT_EQ(v, float(k)) << "on key " << k;
    if (k == 4999) continue;
    const double mid = 0.5 * (double(times[size_t(k)]) + times[size_t(k) + 1]);
    sample(s, float(mid), false, &v);
    const double sk = (double(float(mid)) - times[size_t(k)]) / (double(times[size_t(k) + 1]) - times[size_t(k)]);
    EXPECT_NEAR(v, k + sk, 1e-3) << "between keys " << k << " and " << k + 1;
    EXPECT_GT(v, float(k));
    EXPECT_LT(v, float(k + 1));
  }
}

TEST(Sample, RotationLinearIsSlerpOnTheShorterArc) {
  const Dq k0 = axis_angle(0, 0, 1, 0.3), k1 = axis_angle(0.6, 0.8, 0, 2.0);
  const Dq k2 = {-k0.x, -k0.y, -k0.z, -k0.w};  // the first key again, sign flipped
  std::vector<float> out;
  for (const Dq& k : {k0, k1, k2}) out.insert(out.end(), {float(k.x), float(k.y), float(k.z), float(k.w)});
  const AnimationSampler s = make_sampler({0, 1, 3}, out, 4, Interpolation::kLinear);
  for (float t : {0.1f, 0.5f, 0.77f, 1.5f, 2.9f}) {
    const double u = t < 1 ? t : (t - 1.0) / 2.0;
    const Dq a = t < 1 ? dq(to_float(k0)) : dq(to_float(k1));
    const Dq b = t < 1 ? dq(to_float(k1)) : dq(to_float(k2));
    expect_quat_near(sample_rotation(s, t), ref_slerp(a, b, u), kSlerpTol);
  }
  // On a key, the key's own bits.
  EXPECT_TRUE(same_bits(sample_rotation(s, 1.0f), to_float(k1)));
  // The same sampler read as a plain vector is a component-wise lerp.
  float v[4];
  sample(s, 0.5f, false, v);
  EXPECT_NEAR(v[3], 0.5 * (float(k0.w) + float(k1.w)), 1e-7);
}

TEST(Sample, RotationCubicSplineIsNormalized) {
  const Quat k0 = to_float(axis_angle(0, 0, 1, 0.0)), k1 = to_float(axis_angle(0, 0, 1, kPi / 2));
  const float tan0[4] = {0.3f, 0.1f, -0.2f, 0.4f}, tan1[4] = {-0.5f, 0.25f, 0.6f, 0.1f};
  std::vector<float> out;
  auto key = [&](const float* in_t, Quat v, const float* out_t) {
    out.insert(out.end(), in_t, in_t + 4);
    out.insert(out.end(), {v.x, v.y, v.z, v.w});
    out.insert(out.end(), out_t, out_t + 4);
  };
  key(tan1, k0, tan0);
  key(tan1, k1, tan0);
  const AnimationSampler s = make_sampler({0, 1.5f}, out, 4, Interpolation::kCubicSpline);
  for (float t : {0.3f, 0.75f, 1.2f}) {
    const double u = t / 1.5, u2 = u * u, u3 = u2 * u, td = 1.5;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    const double v0[4] = {k0.x, k0.y, k0.z, k0.w}, v1[4] = {k1.x, k1.y, k1.z, k1.w};
    double p[4];
    for (int i = 0; i < 4; ++i) p[i] = h00 * v0[i] + h10 * td * tan0[i] + h01 * v1[i] + h11 * td * tan1[i];
    const Dq raw{p[0], p[1], p[2], p[3]};
    ASSERT_GT(std::fabs(std::sqrt(ddot(raw, raw)) - 1), 0.01) << "the raw Hermite value should not be unit";
    const Quat got = sample_rotation(s, t);
    EXPECT_NEAR(ddot(dq(got), dq(got)), 1.0, 2.5e-7) << "t " << t;
    expect_quat_near(got, dnormalize(raw), kSlerpTol);
  }
}

TEST(Sample, ShortOrEmptyArraysAreNeverReadPastTheirEnd) {
  // Four times, but output for only two keys: the sampler has two keys.
  const AnimationSampler s = make_sampler({0, 1, 2, 3}, {0, 0, 0, 2, 4, 6, 100}, 3, Interpolation::kLinear);
  EXPECT_EQ(sample3(s, 0.5f), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(sample3(s, 2.5f), (std::vector<float>{2, 4, 6}));
  // CUBICSPLINE with one whole key (in-tangent, value, out-tangent) and a part of another.
  const AnimationSampler cubic =
      make_sampler({0, 1}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13}, 3, Interpolation::kCubicSpline);
  EXPECT_EQ(sample3(cubic, 0.5f), (std::vector<float>{4, 5, 6}));
  // Less than one key: no keys, zeros.
  const AnimationSampler partial = make_sampler({0, 1}, {1, 2, 3, 4, 5, 6, 7, 8}, 3, Interpolation::kCubicSpline);
  EXPECT_EQ(sample3(partial, 0.5f), (std::vector<float>{0, 0, 0}));
  const AnimationSampler empty = make_sampler({}, {}, 4, Interpolation::kLinear);
  EXPECT_TRUE(same_bits(sample_rotation(empty, 1.0f), Quat{0, 0, 0, 1}));
  const AnimationSampler unsorted = make_sampler({2, 1, 0, 3}, {0, 1, 2, 3}, 1, Interpolation::kCubicSpline);
  float v = -1;
  sample(unsorted, 2.5f, false, &v);  // any key's value is fine; a bad read or NaN is not
  EXPECT_TRUE(std::isfinite(v));
}

// ---- poses ------------------------------------------------------------------

TEST(Pose, RestPoseWeightsComeFromTheNodeTheMeshOrZeros) {
  Model model;
  Mesh mesh;
  mesh.primitives.resize(2);
  mesh.primitives[0].targets.resize(2);
  mesh.primitives[1].targets.resize(3);
  mesh.weights = {0.5f, 0.25f, 0.125f};
  Mesh bare = mesh;
  bare.weights.clear();
  model.meshes = {mesh, bare};
  model.nodes.resize(4);
  model.nodes[0].mesh = 0;
  model.nodes[0].weights = {1, 2, 3};
  model.nodes[1].mesh = 0;
  model.nodes[2].mesh = 1;
  model.nodes[3].mesh = 7;  // out of range: no mesh
  const Pose pose = rest_pose(model);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(pose.weights[1], (std::vector<float>{0.5f, 0.25f, 0.125f}));
  EXPECT_EQ(pose.weights[2], (std::vector<float>{0, 0, 0}));
  EXPECT_TRUE(pose.weights[3].empty());
}

// Three nodes stored child first: 0 is a child of 2, 2 a child of 1, 1 a
// root; node 3 a matrix node under 0.
Model hierarchy() {
  Model model;
  model.nodes.resize(4);
  Node& leaf = model.nodes[0];
  Node& root = model.nodes[1];
  Node& middle = model.nodes[2];
  root.children = {2};
  middle.parent = 1;
  middle.children = {0};
  leaf.parent = 2;
  leaf.children = {3};
  root.trs = {{1, 2, 3}, to_float(axis_angle(0, 1, 0, 0.7)), {2, 2, 2}};
  middle.trs = {{0, 1.5f, 0}, to_float(dnormalize({0.2, 0.1, -0.4, 0.9})), {1, 0.5f, 3}};
  leaf.trs = {{-0.5f, 0, 2}, to_float(axis_angle(1, 0, 0, -1.1)), {0.75f, 0.75f, 1.25f}};
  Node& fixed = model.nodes[3];
  fixed.parent = 0;
  fixed.has_matrix = true;
  fixed.matrix = to_matrix({{4, 5, 6}, to_float(axis_angle(0, 0, 1, 0.4)), {1, 1, 1}});
  fixed.trs.translation = {100, 100, 100};  // ignored: the matrix wins
  return model;
}

TEST(Pose, WorldMatricesThroughThreeLevelsMatchDoubleReference) {
  const Model model = hierarchy();
  const Pose pose = rest_pose(model);
  ASSERT_EQ(pose.world.size(), 4u);
  const Dm root = ref_trs(model.nodes[1].trs);
  const Dm middle = dmul(root, ref_trs(model.nodes[2].trs));
  const Dm leaf = dmul(middle, ref_trs(model.nodes[0].trs));
  const Dm fixed = dmul(leaf, dm(model.nodes[3].matrix));
  // Entries up to about 20; three float products each add a few ulps.
  expect_matrix_near(pose.world[1], root, 2e-6, "root");
  expect_matrix_near(pose.world[2], middle, 4e-6, "middle");
  expect_matrix_near(pose.world[0], leaf, 1e-5, "leaf");
  expect_matrix_near(pose.world[3], fixed, 2e-5, "matrix node");
}

TEST(Pose, ParentCyclesAndBadParentsDoNotHang) {
  Model model;
  model.nodes.resize(3);
  model.nodes[0].parent = 1;
  model.nodes[1].parent = 0;
  model.nodes[2].parent = 99;
  for (Node& n : model.nodes) n.trs.translation = {1, 0, 0};
  const Pose pose = rest_pose(model);
  ASSERT_EQ(pose.world.size(), 3u);
  for (const Mat4f& m : pose.world) EXPECT_TRUE(std::isfinite(m.m[3][0]));
  EXPECT_EQ(pose.world[2].m[3][0], 1.0f);  // a parent out of range: a root
}

TEST(Pose, AnimateOverwritesOnlyTheChannelsTargets) {
  Model model = hierarchy();
  Animation anim;
  anim.samplers.push_back(make_sampler({0, 1}, {0, 0, 0, 10, 20, 30}, 3, Interpolation::kLinear));
  anim.samplers.push_back(make_sampler({0, 1}, {1, 1, 1, 3, 3, 3}, 3, Interpolation::kLinear));
  anim.channels.push_back({.sampler = 0, .node = 2, .path = AnimPath::kTranslation});
  anim.channels.push_back({.sampler = 1, .node = 3, .path = AnimPath::kScale});  // a matrix node: ignored
  anim.channels.push_back({.sampler = 5, .node = 0, .path = AnimPath::kScale});  // bad sampler: skipped
  anim.channels.push_back({.sampler = 1, .node = 40, .path = AnimPath::kScale});  // bad node: skipped
  anim.channels.push_back({.sampler = 0, .node = 0, .path = AnimPath::kRotation});  // 3 floats for a rotation: skipped
  model.animations.push_back(anim);

  Pose pose = rest_pose(model);
  const Trs custom{{7, 8, 9}, {}, {1, 1, 1}};
  pose.local[1] = custom;  // an application's own change to a node the animation leaves alone
  animate(model, 0, 0.5f, &pose);
  EXPECT_EQ(pose.local[2].translation.x, 5.0f);
  EXPECT_EQ(pose.local[2].translation.y, 10.0f);
  EXPECT_EQ(pose.local[2].translation.z, 15.0f);
  // Node 2's rotation and scale stay its own.
  EXPECT_TRUE(same_bits(pose.local[2].rotation, model.nodes[2].trs.rotation));
  EXPECT_EQ(pose.local[2].scale.z, 3.0f);
  EXPECT_EQ(pose.local[1].translation.x, 7.0f);
  EXPECT_TRUE(same_bits(pose.local[0].rotation, model.nodes[0].trs.rotation));
  EXPECT_EQ(pose.local[0].scale.x, 0.75f);
  EXPECT_EQ(pose.local[3].scale.x, 1.0f);
  // The world matrices follow the new locals.
  const Dm root = ref_trs(custom);
  Trs middle = model.nodes[2].trs;
  middle.translation = {5, 10, 15};
  expect_matrix_near(pose.world[2], dmul(root, ref_trs(middle)), 1e-5, "animated middle");
  expect_matrix_near(pose.world[3],
                     dmul(dmul(dmul(root, ref_trs(middle)), ref_trs(model.nodes[0].trs)), dm(model.nodes[3].matrix)),
                     4e-5, "matrix node under it");
  // An animation index out of range changes nothing but still updates world.
  Pose before = pose;
  animate(model, 3, 0.5f, &pose);
  EXPECT_EQ(pose.local[2].translation.x, before.local[2].translation.x);
}

TEST(Pose, WeightsChannel) {
  Model model;
  Mesh mesh;
  mesh.primitives.resize(1);
  mesh.primitives[0].targets.resize(2);
  mesh.weights = {0.5f, 0.25f};
  model.meshes.push_back(mesh);
  model.nodes.resize(2);
  model.nodes[0].mesh = 0;
  model.nodes[1].mesh = 0;
  model.nodes[1].has_matrix = true;  // weights of a matrix node animate all the same
  Animation anim;
  anim.samplers.push_back(make_sampler({0, 1, 2}, {0, 0, 1, 0.5f, 0, 1}, 2, Interpolation::kLinear));
  anim.samplers.push_back(make_sampler({0, 1}, {1, 1, 1, 3, 3, 3}, 3, Interpolation::kStep));
  anim.channels.push_back({.sampler = 0, .node = 0, .path = AnimPath::kWeights});
  anim.channels.push_back({.sampler = 0, .node = 1, .path = AnimPath::kWeights});
  model.animations.push_back(anim);
  Pose pose = rest_pose(model);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.5f, 0.25f}));
  animate(model, 0, 0.25f, &pose);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.25f, 0.125f}));
  EXPECT_EQ(pose.weights[1], (std::vector<float>{0.25f, 0.125f}));
  animate(model, 0, 1.5f, &pose);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.5f, 0.75f}));
  // A sampler with more components than the node has weights fills what there is.
  model.animations[0].channels = {{.sampler = 1, .node = 0, .path = AnimPath::kWeights}};
  animate(model, 0, 5.0f, &pose);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{3, 3}));
}

TEST(Pose, AnimateOnAPoseOfTheWrongSizeStartsFromRest) {
  const Model model = hierarchy();
  Pose pose;
  animate(model, 0, 0.0f, &pose);
  ASSERT_EQ(pose.local.size(), 4u);
  ASSERT_EQ(pose.world.size(), 4u);
  expect_matrix_near(pose.world[1], ref_trs(model.nodes[1].trs), 2e-6, "root");
}

// ---- skinning -----------------------------------------------------------------

// A 3-joint chain stored out of order (joint 0 is node 2, joint 1 node 0,
// joint 2 node 1) under an unjointed root (node 3), a skinned mesh on node 4
// whose own transform glTF ignores, and a rotation animation on joints 0
// and 1.
struct SkinnedChain {
  Model model;
  std::vector<Dq> k0, k1;  // joint 0's and joint 1's rotation keys
  std::vector<float> times = {0, 1, 2.5f};
};

SkinnedChain skinned_chain() {
  SkinnedChain c;
  Model& m = c.model;
  m.nodes.resize(5);
  Node& base = m.nodes[3];
  Node& j0 = m.nodes[2];
  Node& j1 = m.nodes[0];
  Node& j2 = m.nodes[1];
  base.children = {2};
  base.trs = {{0, -1, 0}, to_float(axis_angle(0, 1, 0, 0.3)), {1, 1, 1}};
  j0.parent = 3;
  j0.children = {0};
  j1.parent = 2;
  j1.children = {1};
  j2.parent = 0;
  j1.trs.translation = {0, 1, 0};
  j2.trs.translation = {0, 1.25f, 0};
  j2.trs.scale = {1.5f, 1.5f, 1.5f};
  Node& body = m.nodes[4];
  body.mesh = 0;
  body.skin = 0;
  body.trs.translation = {50, 50, 50};  // must not move the skinned vertices

  Skin skin;
  skin.joints = {2, 0, 1};
  // Inverse bind matrices: the inverses of the joints' rest world matrices.
  const Dm w3 = ref_trs(base.trs);
  const Dm w0 = dmul(w3, ref_trs(j0.trs));
  const Dm w1 = dmul(w0, ref_trs(j1.trs));
  const Dm w2 = dmul(w1, ref_trs(j2.trs));
  for (const Dm& w : {w0, w1, w2}) skin.inverse_bind.push_back(to_float(dinvert_affine(w)));
  m.skins.push_back(skin);

  Mesh mesh;
  Primitive prim;
  prim.positions = {{0.1f, 0.2f, 0}, {0.3f, 1.1f, -0.2f}, {-0.2f, 1.9f, 0.4f}, {0, 2.6f, 0.1f}, {0.5f, 0.5f, 0.5f}};
  prim.vertex_count = uint32_t(prim.positions.size());
  prim.joints = {{{0, 1, 0, 0}, {0, 1, 2, 0}, {1, 2, 0, 0}, {2, 1, 0, 0}, {0, 1, 2, 0}}};
  prim.weights = {
      {{1, 0, 0, 0}, {0.5f, 0.3f, 0.2f, 0}, {0.6f, 0.4f, 0, 0}, {0.9f, 0.1f, 0, 0}, {0.25f, 0.25f, 0.25f, 0.25f}}};
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  m.scenes.push_back({.name = "chain", .nodes = {3, 4}});

  c.k0 = {axis_angle(0, 0, 1, 0), axis_angle(0, 0, 1, 0.8), axis_angle(0, 0, 1, -0.4)};
  c.k1 = {axis_angle(1, 0, 0, 0.2), axis_angle(1, 0, 0, 1.3), axis_angle(0.6, 0, 0.8, 0.5)};
  Animation anim;
  for (const auto* keys : {&c.k0, &c.k1}) {
    std::vector<float> out;
    for (const Dq& q : *keys) out.insert(out.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
    anim.samplers.push_back(make_sampler(c.times, out, 4, Interpolation::kLinear));
  }
  anim.channels.push_back({.sampler = 0, .node = 2, .path = AnimPath::kRotation});
  anim.channels.push_back({.sampler = 1, .node = 0, .path = AnimPath::kRotation});
  m.animations.push_back(anim);
  return c;
}

// The skinned chain's joint matrices at t, all in double from the keys.
std::vector<Dm> reference_joints(const SkinnedChain& c, double t) {
  auto key_rotation = [&](const std::vector<Dq>& keys) {
    const size_t k = t < c.times[1] ? 0 : 1;
    const double u = (t - c.times[k]) / (double(c.times[k + 1]) - c.times[k]);
    return ref_slerp(dq(to_float(keys[k])), dq(to_float(keys[k + 1])), u);
  };
  const Model& m = c.model;
  Trs j0 = m.nodes[2].trs, j1 = m.nodes[0].trs;
  const Dm w3 = ref_trs(m.nodes[3].trs);
  auto trs_with = [](const Trs& trs, Dq q) {
    return ref_trs({trs.translation.x, trs.translation.y, trs.translation.z}, q,
                   {trs.scale.x, trs.scale.y, trs.scale.z});
  };
  const Dm w0 = dmul(w3, trs_with(j0, key_rotation(c.k0)));
  const Dm w1 = dmul(w0, trs_with(j1, key_rotation(c.k1)));
  const Dm w2 = dmul(w1, ref_trs(m.nodes[1].trs));
  std::vector<Dm> out;
  const Dm worlds[3] = {w0, w1, w2};
  for (int i = 0; i < 3; ++i) out.push_back(dmul(worlds[i], dm(m.skins[0].inverse_bind[size_t(i)])));
  return out;
}

std::vector<Dv> reference_skinned(const Primitive& prim, const std::vector<Dm>& joints) {
  std::vector<Dv> out;
  for (size_t v = 0; v < prim.positions.size(); ++v) {
    const Dv p{prim.positions[v].x, prim.positions[v].y, prim.positions[v].z};
    const float w[4] = {prim.weights[0][v].x, prim.weights[0][v].y, prim.weights[0][v].z, prim.weights[0][v].w};
    Dv q;
    for (int k = 0; k < 4; ++k) {
      const Dv r = dapply(joints[prim.joints[0][v][size_t(k)]], p);
      q = {q.x + w[k] * r.x, q.y + w[k] * r.y, q.z + w[k] * r.z};
    }
    out.push_back(q);
  }
  return out;
}

// Joint matrices within 2e-6 of the double reference (entries below about
// 3, a handful of float roundings through three levels), skinned positions
// within 5e-6 (coordinates below 4; the four weighted products add a few
// float roundings more).
TEST(Skinning, JointMatricesAndSkinnedVerticesMatchDoubleReference) {
  const SkinnedChain c = skinned_chain();
  const Primitive& prim = c.model.meshes[0].primitives[0];
  for (float t : {0.0f, 0.4f, 1.0f, 1.7f, 2.5f, 4.0f}) {
    SCOPED_TRACE(testing::Message() << "t " << t);
    Pose pose = rest_pose(c.model);
    animate(c.model, 0, t, &pose);
    const std::vector<Mat4f> joints = joint_matrices(c.model, 0, pose);
    ASSERT_EQ(joints.size(), 3u);
    const std::vector<Dm> want = reference_joints(c, std::min(double(t), 2.5));
    for (size_t i = 0; i < 3; ++i) expect_matrix_near(joints[i], want[i], 2e-6, "joint");

    const std::vector<Dv> want_pos = reference_skinned(prim, want);
    for (size_t v = 0; v < prim.positions.size(); ++v) {
      const Vec4f p{prim.positions[v].x, prim.positions[v].y, prim.positions[v].z, 1};
      const float w[4] = {prim.weights[0][v].x, prim.weights[0][v].y, prim.weights[0][v].z, prim.weights[0][v].w};
      Vec4f q{0, 0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const Vec4f r = joints[prim.joints[0][v][size_t(k)]] * p;
        q = {q.x + w[k] * r.x, q.y + w[k] * r.y, q.z + w[k] * r.z, 0};
      }
      EXPECT_NEAR(q.x, want_pos[v].x, 5e-6) << "vertex " << v;
      EXPECT_NEAR(q.y, want_pos[v].y, 5e-6) << "vertex " << v;
      EXPECT_NEAR(q.z, want_pos[v].z, 5e-6) << "vertex " << v;
    }
  }
  // At rest the joint matrices are the identity: the bind pose.
  const Pose rest = rest_pose(c.model);
  for (const Mat4f& j : joint_matrices(c.model, 0, rest)) expect_matrix_near(j, Dm{}, 1e-6, "rest joint");
  EXPECT_TRUE(joint_matrices(c.model, 1, rest).empty());
}

TEST(Skinning, SkinWithJointsOutOfRangeOrNoInverseBinds) {
  SkinnedChain c = skinned_chain();
  c.model.skins[0].joints.push_back(1000);
  c.model.skins[0].inverse_bind.resize(2);
  const Pose pose = rest_pose(c.model);
  const std::vector<Mat4f> joints = joint_matrices(c.model, 0, pose);
  ASSERT_EQ(joints.size(), 4u);
  expect_matrix_near(joints[2], dm(pose.world[1]), 0, "no inverse bind: the world matrix");
  expect_matrix_near(joints[3], Dm{}, 0, "a joint outside the model: identity");
}

// ---- bounds -------------------------------------------------------------------

TEST(Bounds, SkinnedMeshAtAPoseMatchesTheReferenceSkinning) {
  const SkinnedChain c = skinned_chain();
  Pose pose = rest_pose(c.model);
  animate(c.model, 0, 1.7f, &pose);
  const std::vector<Dv> want = reference_skinned(c.model.meshes[0].primitives[0], reference_joints(c, 1.7));
  Dv lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (const Dv& p : want) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  Vec3f mn, mx;
  ASSERT_TRUE(scene_bounds(c.model, 0, pose, &mn, &mx));
  EXPECT_NEAR(mn.x, lo.x, 5e-6);
  EXPECT_NEAR(mn.y, lo.y, 5e-6);
  EXPECT_NEAR(mn.z, lo.z, 5e-6);
  EXPECT_NEAR(mx.x, hi.x, 5e-6);
  EXPECT_NEAR(mx.y, hi.y, 5e-6);
  EXPECT_NEAR(mx.z, hi.z, 5e-6);
}

TEST(Bounds, StaticAndMorphedMeshes) {
  Model model;
  Mesh mesh;
  Primitive prim;
  prim.positions = {{-1, -1, -1}, {1, 1, 1}, {0, 0, 0}};
  prim.vertex_count = 3;
  prim.targets.resize(2);
  prim.targets[0].positions = {{0, 0, 0}, {2, 0, 0}, {0, 0, 0}};  // moves vertex 1 along x
  prim.targets[1].positions = {{0, 0, 0}, {0, 0, 0}, {0, -8, 0}};  // moves vertex 2 down
  mesh.primitives.push_back(prim);
  mesh.weights = {0.5f, 0.25f};
  model.meshes.push_back(mesh);
  model.nodes.resize(2);
  model.nodes[0].children = {1};
  model.nodes[0].trs.translation = {10, 0, 0};
  model.nodes[1].parent = 0;
  model.nodes[1].mesh = 0;
  model.nodes[1].trs.scale = {2, 2, 2};
  model.scenes.push_back({.name = "s", .nodes = {0}});
  model.scenes.push_back({.name = "empty", .nodes = {}});
  const Pose pose = rest_pose(model);
  Vec3f mn, mx;
  ASSERT_TRUE(scene_bounds(model, 0, pose, &mn, &mx));
  // Vertex 1 at (1 + 0.5*2) * 2 + 10 = 14 in x; vertex 2 at -8*0.25*2 = -4 in y.
  EXPECT_FLOAT_EQ(mn.x, 8);
  EXPECT_FLOAT_EQ(mx.x, 14);
  EXPECT_FLOAT_EQ(mn.y, -4);
  EXPECT_FLOAT_EQ(mx.y, 2);
  EXPECT_FLOAT_EQ(mn.z, -2);
  EXPECT_FLOAT_EQ(mx.z, 2);
  // A scene with no geometry, and one that does not exist.
  EXPECT_FALSE(scene_bounds(model, 1, pose, &mn, &mx));
  EXPECT_FALSE(scene_bounds(model, 2, pose, &mn, &mx));
  Model none;
  none.nodes.resize(1);
  none.scenes.push_back({.name = "n", .nodes = {0, 5}});
  EXPECT_FALSE(scene_bounds(none, 0, rest_pose(none), &mn, &mx));
}


// ---- a real file ----------------------------------------------------------------

// The glTF sample AnimatedCube: one LINEAR rotation channel on node 0, keys
// at 0, 1 and 2 s: the identity, a half turn about y and a full turn
// (written as (0, 1, 0, -4.37e-8) and (0, -8.74e-8, 0, -1)).
TEST(RealFile, AnimatedCubeRotatesAsItsKeysSay) {
  Result<Model> loaded = load_gltf(TESSERA_TEST_ASSETS_DIR "/gltf/AnimatedCube/glTF/AnimatedCube.gltf");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Model& model = loaded.value();
  ASSERT_EQ(model.animations.size(), 1u);
  ASSERT_FALSE(model.nodes.empty());
  const Animation& anim = model.animations[0];
  ASSERT_EQ(anim.channels.size(), 1u);
  EXPECT_EQ(anim.channels[0].path, AnimPath::kRotation);
  EXPECT_EQ(anim.channels[0].node, 0u);
  const AnimationSampler& s = anim.samplers.at(anim.channels[0].sampler);

  Pose pose = rest_pose(model);
  animate(model, 0, 1.0f, &pose);
  const Quat half_turn = pose.local[0].rotation;
  EXPECT_TRUE(same_bits(half_turn, Quat{0.0f, 1.0f, 0.0f, -4.371138828673793e-08f}));
  // The half turn about y flips x and z.
  EXPECT_NEAR(pose.world[0].m[0][0], -1.0f, 1e-6);
  EXPECT_NEAR(pose.world[0].m[2][2], -1.0f, 1e-6);

  // Halfway to it: dot(key 0, key 1) = -4.4e-8 < 0, so the shorter arc runs
  // to -key 1, a quarter turn the negative way.
  animate(model, 0, 0.5f, &pose);
  const Quat quarter = pose.local[0].rotation;
  EXPECT_FALSE(same_bits(quarter, half_turn));
  auto key = [&](size_t k) {
    return Dq{s.output.at(4 * k), s.output.at(4 * k + 1), s.output.at(4 * k + 2), s.output.at(4 * k + 3)};
  };
  expect_quat_near(quarter, ref_slerp(key(0), key(1), 0.5), kSlerpTol);
  expect_quat_near(quarter, axis_angle(0, 1, 0, -kPi / 2), kSlerpTol);
  // After the last key, the last key.
  animate(model, 0, 7.0f, &pose);
  EXPECT_TRUE(same_bits(pose.local[0].rotation, Quat{0.0f, -8.742277657347586e-08f, 0.0f, -1.0f}));

  // The unit cube's bounds at the quarter turn: rotated 90 degrees about y, still +-1.
  animate(model, 0, 0.5f, &pose);
  Vec3f mn, mx;
  ASSERT_TRUE(scene_bounds(model, uint32_t(model.default_scene), pose, &mn, &mx));
  EXPECT_NEAR(mn.x, -1.0f, 2e-6);
  EXPECT_NEAR(mx.y, 1.0f, 2e-6);
  EXPECT_NEAR(mx.z, 1.0f, 2e-6);
}

}  // namespace
}  // namespace tessera::scene
