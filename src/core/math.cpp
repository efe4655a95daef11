// Host-side maths of include/tessera/math.hpp: matrices for cameras and
// models, and the deterministic sin/cos used wherever a value reaches an image.
#include "tessera/math.hpp"

#include <cmath>
#include <cstring>

namespace tessera {

Vec3f normalize(Vec3f v) {
  float len = std::sqrt(dot(v, v));  // IEEE sqrt is exact-rounded: deterministic
  return len > 0 ? v * (1.0f / len) : v;
}

Vec4f Mat4f::operator*(Vec4f v) const {
  Vec4f r;
  r.x = m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z + m[3][0] * v.w;
  r.y = m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z + m[3][1] * v.w;
  r.z = m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z + m[3][2] * v.w;
  r.w = m[0][3] * v.x + m[1][3] * v.y + m[2][3] * v.z + m[3][3] * v.w;
  return r;
}

Mat4f Mat4f::operator*(const Mat4f& b) const {
  Mat4f r;
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 4; ++row) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += m[k][row] * b.m[c][k];
      r.m[c][row] = s;
    }
  }
  return r;
}

Mat4f transpose(const Mat4f& a) {
  Mat4f r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) r.m[c][row] = a.m[row][c];
  return r;
}

bool invert(const Mat4f& a, Mat4f* out) {
  // Gauss-Jordan with partial pivoting, in double.
  double m[4][8];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      m[r][c] = a.m[c][r];
      m[r][c + 4] = r == c ? 1.0 : 0.0;
    }
  }
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r)
      if (std::fabs(m[r][col]) > std::fabs(m[pivot][col])) pivot = r;
    if (m[pivot][col] == 0.0) {
      *out = Mat4f{};
      return false;
    }
    if (pivot != col)
      for (int c = 0; c < 8; ++c) std::swap(m[pivot][c], m[col][c]);
    double inv = 1.0 / m[col][col];
    for (int c = 0; c < 8; ++c) m[col][c] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == col) continue;
      double f = m[r][col];
      for (int c = 0; c < 8; ++c) m[r][c] -= f * m[col][c];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out->m[c][r] = float(m[r][c + 4]);
  return true;
}

Mat4f perspective(float fovy, float aspect, float near_z, float far_z) {
  double f = 1.0 / tan(double(fovy) * 0.5);
  Mat4f r;
  r.m[0][0] = float(f / aspect);
  r.m[1][1] = float(f);
  r.m[2][2] = float((double(far_z) + near_z) / (double(near_z) - far_z));
  r.m[2][3] = -1.0f;
  r.m[3][2] = float(2.0 * far_z * near_z / (double(near_z) - far_z));
  r.m[3][3] = 0.0f;
  return r;
}

Mat4f look_at(Vec3f eye, Vec3f center, Vec3f up) {
  Vec3f f = normalize(center - eye);
  Vec3f s = normalize(cross(f, up));
  Vec3f u = cross(s, f);
  Mat4f r;
  r.m[0][0] = s.x; r.m[1][0] = s.y; r.m[2][0] = s.z;
  r.m[0][1] = u.x; r.m[1][1] = u.y; r.m[2][1] = u.z;
  r.m[0][2] = -f.x; r.m[1][2] = -f.y; r.m[2][2] = -f.z;
  r.m[3][0] = -dot(s, eye);
  r.m[3][1] = -dot(u, eye);
  r.m[3][2] = dot(f, eye);
  return r;
}

Mat4f translate(Vec3f t) {
  Mat4f r;
  r.m[3][0] = t.x;
  r.m[3][1] = t.y;
  r.m[3][2] = t.z;
  return r;
}

Mat4f scale(Vec3f s) {
  Mat4f r;
  r.m[0][0] = s.x;
  r.m[1][1] = s.y;
  r.m[2][2] = s.z;
  return r;
}

Mat4f rotate(float radians_, Vec3f axis) {
  float c = float(cos(radians_)), s = float(sin(radians_)), t = 1 - c;
  Vec3f a = axis;
  Mat4f r;
  r.m[0][0] = t * a.x * a.x + c;
  r.m[0][1] = t * a.x * a.y + s * a.z;
  r.m[0][2] = t * a.x * a.z - s * a.y;
  r.m[1][0] = t * a.x * a.y - s * a.z;
  r.m[1][1] = t * a.y * a.y + c;
  r.m[1][2] = t * a.y * a.z + s * a.x;
  r.m[2][0] = t * a.x * a.z + s * a.y;
  r.m[2][1] = t * a.y * a.z - s * a.x;
  r.m[2][2] = t * a.z * a.z + c;
  return r;
}

namespace {
// Taylor coefficients on |r| <= pi/4; 1/n! to double precision. At pi/4 the
// first omitted term is below 1e-17.
double sin_poly(double r) {
  double r2 = r * r;
  double p = 1.0 / 6227020800.0;          // 1/13!
  p = p * r2 - 1.0 / 39916800.0;          // 1/11!
  p = p * r2 + 1.0 / 362880.0;            // 1/9!
  p = p * r2 - 1.0 / 5040.0;              // 1/7!
  p = p * r2 + 1.0 / 120.0;
  p = p * r2 - 1.0 / 6.0;
  return r + r * r2 * p;
}
double cos_poly(double r) {
  double r2 = r * r;
  double p = 1.0 / 87178291200.0;         // 1/14!
  p = p * r2 - 1.0 / 479001600.0;         // 1/12!
  p = p * r2 + 1.0 / 3628800.0;           // 1/10!
  p = p * r2 - 1.0 / 40320.0;             // 1/8!
  p = p * r2 + 1.0 / 720.0;
  p = p * r2 - 1.0 / 24.0;
  p = p * r2 + 0.5;
  return 1.0 - r2 * p;
}
// x = k * pi/2 + r, |r| <= pi/4, with pi/2 split in two for a Cody-Waite reduction.
double reduce(double x, int64_t* quadrant) {
  constexpr double kInvHalfPi = 0.63661977236758134308;
  constexpr double kHalfPiHi = 1.5707963267341256;      // 33 significant bits
  constexpr double kHalfPiLo = 6.077100506506192e-11;
  double k = std::nearbyint(x * kInvHalfPi);
  *quadrant = int64_t(k);
  return (x - k * kHalfPiHi) - k * kHalfPiLo;
}
}  // namespace

double sin(double x) {
  if (!std::isfinite(x)) return x - x;  // NaN
  int64_t q;
  double r = reduce(x, &q);
  switch (q & 3) {
    case 0: return sin_poly(r);
    case 1: return cos_poly(r);
    case 2: return -sin_poly(r);
    default: return -cos_poly(r);
  }
}

double cos(double x) {
  if (!std::isfinite(x)) return x - x;
  int64_t q;
  double r = reduce(x, &q);
  switch (q & 3) {
    case 0: return cos_poly(r);
    case 1: return -sin_poly(r);
    case 2: return -cos_poly(r);
    default: return sin_poly(r);
  }
}

double tan(double x) { return sin(x) / cos(x); }

uint16_t float_to_half(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const uint32_t sign = (bits >> 16) & 0x8000u, a = bits & 0x7FFFFFFFu;
  if (a >= 0x7F800000u)  // infinity, or NaN with the top of its payload and the quiet bit
    return uint16_t(sign | (a > 0x7F800000u ? 0x7E00u | ((a >> 13) & 0x3FFu) : 0x7C00u));
  if (a >= 0x477FF000u) return uint16_t(sign | 0x7C00u);  // 65520 and up round past 65504
  if (a >= 0x38800000u) {
    // Normal half: round the 23-bit mantissa to 10 bits, ties to even (a
    // carry moves into the exponent, as it should), and rebias 127 -> 15.
    const uint32_t r = a + 0xFFFu + ((a >> 13) & 1u);
    return uint16_t(sign | ((r - 0x38000000u) >> 13));
  }
  // Subnormal half: |x| = mant * 2^(e - 150) in steps of 2^-24 is
  // mant >> (126 - e), rounded to nearest even; the shift is at least 14.
  const uint32_t e = a >> 23;
  const uint32_t shift = 126 - e;
  if (e == 0 || shift > 24) return uint16_t(sign);
  const uint32_t mant = (a & 0x7FFFFFu) | 0x800000u;
  uint32_t q = mant >> shift;
  const uint32_t rem = mant & ((1u << shift) - 1), half = 1u << (shift - 1);
  if (rem > half || (rem == half && (q & 1u))) ++q;
  return uint16_t(sign | q);
}

float half_to_float(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  int32_t e = (h >> 10) & 0x1F;
  uint32_t m = h & 0x3FFu, bits;
  if (e == 31) {
    bits = sign | 0x7F800000u | (m << 13);
  } else if (e == 0 && m == 0) {
    bits = sign;
  } else {
    if (e == 0) {  // subnormal: normalise, one exponent step per shift
      e = 1;
      while (!(m & 0x400u)) {
        m <<= 1;
        --e;
      }
      m &= 0x3FFu;
    }
    bits = sign | (uint32_t(e + 112) << 23) | (m << 13);
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace tessera
