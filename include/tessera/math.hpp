// Scalar maths for application and set-up code: vectors, column-major 4x4
// matrices, the OpenGL-style projection and view matrices, and the project's
// own sin/cos/tan. libm's transcendental functions differ between library
// versions, so nothing that reaches an image uses them.
#pragma once

#include <cstdint>

namespace tessera {

struct Vec2f {
  float x = 0, y = 0;
};
struct Vec3f {
  float x = 0, y = 0, z = 0;
};
struct Vec4f {
  float x = 0, y = 0, z = 0, w = 0;
};

inline Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3f normalize(Vec3f v);

// Column-major, as in OpenGL and GLSL: m[c][r], transforms column vectors.
struct Mat4f {
  float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

  static Mat4f identity() { return {}; }
  Vec4f operator*(Vec4f v) const;
  Mat4f operator*(const Mat4f& b) const;
};

Mat4f transpose(const Mat4f& a);
// Inverse; returns false (and the identity) for a singular matrix.
bool invert(const Mat4f& a, Mat4f* out);

// gluPerspective: fovy in radians, clip z in [-w, w].
Mat4f perspective(float fovy, float aspect, float near_z, float far_z);
Mat4f look_at(Vec3f eye, Vec3f center, Vec3f up);
Mat4f translate(Vec3f t);
Mat4f scale(Vec3f s);
Mat4f rotate(float radians, Vec3f axis);  // right-handed, about a unit axis

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr float radians(float degrees) { return float(degrees * (kPi / 180.0)); }

// Correctly reproducible sin/cos/tan: range reduction by pi/2 in double, then
// minimax polynomials; the same bits on every machine (|error| < 2e-16 before
// rounding to double).
double sin(double x);
double cos(double x);
double tan(double x);

// IEEE binary16 (RGBA16_FLOAT texels): a float rounded to the nearest half
// (ties to even; beyond 65504 to infinity; NaN stays NaN, quiet, sign
// kept), and a half widened to float (exact). Integer operations only.
uint16_t float_to_half(float x);
float half_to_float(uint16_t h);

}  // namespace tessera
