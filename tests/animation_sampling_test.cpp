// Animation sampling (src/scene/animation.cpp) against hand values, closed
// forms and double-precision references: acos and atan2 against libm, slerp
// (endpoints, shorter arc, tiny angles, random pairs), and the step, linear
// and cubic-spline interpolations with their clamping and key search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "animation_reference.hpp"

namespace tessera::scene {
namespace {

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

}  // namespace
}  // namespace tessera::scene
