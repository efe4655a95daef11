// What the animation tests share: double-precision references for
// quaternions (normalize, slerp), TRS and affine matrices, comparisons
// against them with a stated tolerance, and samplers built and sampled in
// one call. Included by animation_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "tessera/animation.hpp"

namespace tessera::scene {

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

inline Dq dq(Quat q) { return {q.x, q.y, q.z, q.w}; }
inline double ddot(Dq a, Dq b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
inline Dq dnormalize(Dq q) {
  const double n = std::sqrt(ddot(q, q));
  return {q.x / n, q.y / n, q.z / n, q.w / n};
}
// A rotation of `angle` radians about a unit axis, as a quaternion.
inline Dq axis_angle(double ax, double ay, double az, double angle) {
  const double s = std::sin(angle / 2);
  return {ax * s, ay * s, az * s, std::cos(angle / 2)};
}
inline Quat to_float(Dq q) { return {float(q.x), float(q.y), float(q.z), float(q.w)}; }

// The textbook slerp: theta from acos of the dot, shorter arc.
inline Dq ref_slerp(Dq a, Dq b, double t) {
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

inline Dm ref_trs(Dv t, Dq q, Dv s) {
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
inline Dm ref_trs(const Trs& trs) {
  return ref_trs({trs.translation.x, trs.translation.y, trs.translation.z}, dq(trs.rotation),
                 {trs.scale.x, trs.scale.y, trs.scale.z});
}
inline Dm dmul(const Dm& a, const Dm& b) {
  Dm r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a.m[k][row] * b.m[c][k];
      r.m[c][row] = s;
    }
  return r;
}
inline Dm dm(const Mat4f& f) {
  Dm r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) r.m[c][row] = f.m[c][row];
  return r;
}
inline Mat4f to_float(const Dm& d) {
  Mat4f r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) r.m[c][row] = float(d.m[c][row]);
  return r;
}
// Inverse of an affine matrix (rotation-scale block and translation).
inline Dm dinvert_affine(const Dm& a) {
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
inline Dv dapply(const Dm& m, Dv p) {
  return {m.m[0][0] * p.x + m.m[1][0] * p.y + m.m[2][0] * p.z + m.m[3][0],
          m.m[0][1] * p.x + m.m[1][1] * p.y + m.m[2][1] * p.z + m.m[3][1],
          m.m[0][2] * p.x + m.m[1][2] * p.y + m.m[2][2] * p.z + m.m[3][2]};
}

inline void expect_matrix_near(const Mat4f& got, const Dm& want, double tol, const char* what) {
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row)
      EXPECT_NEAR(got.m[c][row], want.m[c][row], tol) << what << " [" << c << "][" << row << "]";
}
inline void expect_quat_near(Quat got, Dq want, double tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
  EXPECT_NEAR(got.w, want.w, tol);
}
inline bool same_bits(Quat a, Quat b) {
  return std::memcmp(&a, &b, sizeof(Quat)) == 0;
}

inline AnimationSampler make_sampler(std::vector<float> input, std::vector<float> output, uint32_t components,
                                     Interpolation interpolation) {
  AnimationSampler s;
  s.input = std::move(input);
  s.output = std::move(output);
  s.components = components;
  s.interpolation = interpolation;
  return s;
}

inline std::vector<float> sample3(const AnimationSampler& s, float t) {
  std::vector<float> out(3, -99.0f);
  sample(s, t, false, out.data());
  return out;
}
inline Quat sample_rotation(const AnimationSampler& s, float t) {
  Quat q{-9, -9, -9, -9};
  sample(s, t, true, &q.x);
  return q;
}

// The slerp tolerance: the result is computed in double and rounded once,
// so it is within half a float ulp of the true value, 2^-25 < 3e-8 for
// components below 1; the margin is for the reference's own error.
inline constexpr double kSlerpTol = 3.5e-8;

}  // namespace tessera::scene
