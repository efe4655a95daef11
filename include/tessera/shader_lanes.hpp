// The shading language's values: Float, Int and Mask (one value per SIMD
// lane), Vec2..Vec4 of Floats, their GLSL operators, and host matrices
// applied to them. Lanes is the lane type the kernels compile shaders
// with. Read once per SIMD target (through foreach_target.h), by every
// shader through tessera/shader.hpp.

#if defined(TESSERA_SHADER_LANES_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_SHADER_LANES_HPP_TARGET_
#undef TESSERA_SHADER_LANES_HPP_TARGET_
#else
#define TESSERA_SHADER_LANES_HPP_TARGET_
#endif

#include <cstdint>
#include <functional>

#include <hwy/highway.h>

#include "tessera/math.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// The lane type shaders are compiled with: up to 16 floats, one 4 x 4 block
// (four quads) on AVX-512, two quads on AVX2, one on SSE4 and NEON.
using Lanes = hn::CappedTag<float, 16>;

template <class D>
struct Mask;
template <class D>
struct Int;

// One float per lane.
template <class D>
struct Float {
  using V = hn::Vec<D>;
  static constexpr int kComponents = 1;
  V v;

  Float() : v(hn::Zero(D())) {}
  Float(V x) : v(x) {}
  Float(float s) : v(hn::Set(D(), s)) {}
  Float& operator[](int) { return *this; }
  const Float& operator[](int) const { return *this; }

  Float& operator+=(Float b) { return *this = Float(hn::Add(v, b.v)); }
  Float& operator-=(Float b) { return *this = Float(hn::Sub(v, b.v)); }
  Float& operator*=(Float b) { return *this = Float(hn::Mul(v, b.v)); }
  Float& operator/=(Float b) { return *this = Float(hn::Div(v, b.v)); }
};

// One boolean per lane.
template <class D>
struct Mask {
  hn::Mask<D> m;
  static Mask none() { return {hn::FirstN(D(), 0)}; }
  static Mask all() { return {hn::FirstN(D(), hn::MaxLanes(D()))}; }
};

// One 32-bit signed integer per lane.
template <class D>
struct Int {
  using DI = hn::RebindToSigned<D>;
  using V = hn::Vec<DI>;
  V v;
  Int() : v(hn::Zero(DI())) {}
  Int(V x) : v(x) {}
  Int(int32_t s) : v(hn::Set(DI(), s)) {}
};

// Operators are namespace-scope templates rather than hidden friends: GCC
// does not give friends defined in a class template the target attributes
// of the enclosing pragma region, and Highway's ops need them.
template <class D>
Float<D> operator+(Float<D> a, Float<D> b) {
  return hn::Add(a.v, b.v);
}
template <class D>
Float<D> operator+(Float<D> a, float b) {
  return hn::Add(a.v, hn::Set(D(), b));
}
template <class D>
Float<D> operator+(float a, Float<D> b) {
  return hn::Add(hn::Set(D(), a), b.v);
}
template <class D>
Float<D> operator-(Float<D> a, Float<D> b) {
  return hn::Sub(a.v, b.v);
}
template <class D>
Float<D> operator-(Float<D> a, float b) {
  return hn::Sub(a.v, hn::Set(D(), b));
}
template <class D>
Float<D> operator-(float a, Float<D> b) {
  return hn::Sub(hn::Set(D(), a), b.v);
}
template <class D>
Float<D> operator*(Float<D> a, Float<D> b) {
  return hn::Mul(a.v, b.v);
}
template <class D>
Float<D> operator*(Float<D> a, float b) {
  return hn::Mul(a.v, hn::Set(D(), b));
}
template <class D>
Float<D> operator*(float a, Float<D> b) {
  return hn::Mul(hn::Set(D(), a), b.v);
}
template <class D>
Float<D> operator/(Float<D> a, Float<D> b) {
  return hn::Div(a.v, b.v);
}
template <class D>
Float<D> operator/(Float<D> a, float b) {
  return hn::Div(a.v, hn::Set(D(), b));
}
template <class D>
Float<D> operator/(float a, Float<D> b) {
  return hn::Div(hn::Set(D(), a), b.v);
}
template <class D>
Float<D> operator-(Float<D> a) {
  return hn::Neg(a.v);
}
template <class D>
Mask<D> operator<(Float<D> a, Float<D> b) {
  return {hn::Lt(a.v, b.v)};
}
template <class D>
Mask<D> operator<(Float<D> a, float b) {
  return {hn::Lt(a.v, hn::Set(D(), b))};
}
template <class D>
Mask<D> operator<=(Float<D> a, Float<D> b) {
  return {hn::Le(a.v, b.v)};
}
template <class D>
Mask<D> operator<=(Float<D> a, float b) {
  return {hn::Le(a.v, hn::Set(D(), b))};
}
template <class D>
Mask<D> operator>(Float<D> a, Float<D> b) {
  return {hn::Gt(a.v, b.v)};
}
template <class D>
Mask<D> operator>(Float<D> a, float b) {
  return {hn::Gt(a.v, hn::Set(D(), b))};
}
template <class D>
Mask<D> operator>=(Float<D> a, Float<D> b) {
  return {hn::Ge(a.v, b.v)};
}
template <class D>
Mask<D> operator>=(Float<D> a, float b) {
  return {hn::Ge(a.v, hn::Set(D(), b))};
}
template <class D>
Mask<D> operator==(Float<D> a, Float<D> b) {
  return {hn::Eq(a.v, b.v)};
}
template <class D>
Mask<D> operator==(Float<D> a, float b) {
  return {hn::Eq(a.v, hn::Set(D(), b))};
}
template <class D>
Mask<D> operator!=(Float<D> a, Float<D> b) {
  return {hn::Ne(a.v, b.v)};
}
template <class D>
Mask<D> operator!=(Float<D> a, float b) {
  return {hn::Ne(a.v, hn::Set(D(), b))};
}
template <class D>
Mask<D> operator&(Mask<D> a, Mask<D> b) {
  return {hn::And(a.m, b.m)};
}
template <class D>
Mask<D> operator|(Mask<D> a, Mask<D> b) {
  return {hn::Or(a.m, b.m)};
}
template <class D>
Mask<D> operator^(Mask<D> a, Mask<D> b) {
  return {hn::Xor(a.m, b.m)};
}
template <class D>
Mask<D> operator!(Mask<D> a) {
  return {hn::Not(a.m)};
}
template <class D>
Int<D> operator+(Int<D> a, Int<D> b) {
  return hn::Add(a.v, b.v);
}
template <class D>
Int<D> operator-(Int<D> a, Int<D> b) {
  return hn::Sub(a.v, b.v);
}
template <class D>
Int<D> operator*(Int<D> a, Int<D> b) {
  return hn::Mul(a.v, b.v);
}
template <class D>
Int<D> operator&(Int<D> a, Int<D> b) {
  return hn::And(a.v, b.v);
}
template <class D>
Int<D> operator|(Int<D> a, Int<D> b) {
  return hn::Or(a.v, b.v);
}
template <class D>
Int<D> operator^(Int<D> a, Int<D> b) {
  return hn::Xor(a.v, b.v);
}

template <class D>
struct Vec2 {
  using F = Float<D>;
  static constexpr int kComponents = 2;
  Float<D> x, y;
  Vec2() = default;
  explicit Vec2(Float<D> s) : x(s), y(s) {}
  Vec2(Float<D> x_, Float<D> y_) : x(x_), y(y_) {}
  Vec2(Vec2f h) : x(h.x), y(h.y) {}
  Float<D>& operator[](int i) { return i == 0 ? x : y; }
  const Float<D>& operator[](int i) const { return i == 0 ? x : y; }
};

template <class D>
struct Vec3 {
  using F = Float<D>;
  static constexpr int kComponents = 3;
  Float<D> x, y, z;
  Vec3() = default;
  explicit Vec3(Float<D> s) : x(s), y(s), z(s) {}
  Vec3(Float<D> x_, Float<D> y_, Float<D> z_) : x(x_), y(y_), z(z_) {}
  Vec3(Vec2<D> xy, Float<D> z_) : x(xy.x), y(xy.y), z(z_) {}
  Vec3(Vec3f h) : x(h.x), y(h.y), z(h.z) {}
  Float<D>& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
  const Float<D>& operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
  Vec2<D> xy() const { return {x, y}; }
};

template <class D>
struct Vec4 {
  using F = Float<D>;
  static constexpr int kComponents = 4;
  Float<D> x, y, z, w;
  Vec4() = default;
  explicit Vec4(Float<D> s) : x(s), y(s), z(s), w(s) {}
  Vec4(Float<D> x_, Float<D> y_, Float<D> z_, Float<D> w_) : x(x_), y(y_), z(z_), w(w_) {}
  Vec4(Vec3<D> xyz, Float<D> w_) : x(xyz.x), y(xyz.y), z(xyz.z), w(w_) {}
  Vec4(Vec2<D> xy, Float<D> z_, Float<D> w_) : x(xy.x), y(xy.y), z(z_), w(w_) {}
  Vec4(Vec4f h) : x(h.x), y(h.y), z(h.z), w(h.w) {}
  Float<D>& operator[](int i) { return i == 0 ? x : i == 1 ? y : i == 2 ? z : w; }
  const Float<D>& operator[](int i) const { return i == 0 ? x : i == 1 ? y : i == 2 ? z : w; }
  Vec2<D> xy() const { return {x, y}; }
  Vec3<D> xyz() const { return {x, y, z}; }
  Vec3<D> rgb() const { return {x, y, z}; }
};

// Vec2..Vec4 and types derived from them (Flat<Vec3<D>>, ...).
template <class V>
concept VecType = requires {
  typename V::F;
  V::kComponents;
} && (V::kComponents >= 2);

// Component-wise arithmetic on vectors, with vectors or a Float broadcast.
template <VecType V, class F>
V map(const V& a, F&& f) {
  V r;
  for (int i = 0; i < V::kComponents; ++i) r[i] = f(a[i]);
  return r;
}
template <VecType V, class F>
V zip(const V& a, const V& b, F&& f) {
  V r;
  for (int i = 0; i < V::kComponents; ++i) r[i] = f(a[i], b[i]);
  return r;
}

template <VecType V>
V operator+(const V& a, const V& b) {
  return zip(a, b, std::plus<>());
}
template <VecType V>
V operator+(const V& a, const typename V::F& s) {
  return map(a, [&](const typename V::F& p) { return p + s; });
}
template <VecType V>
V operator+(const typename V::F& s, const V& a) {
  return map(a, [&](const typename V::F& p) { return s + p; });
}
template <VecType V>
V& operator+=(V& a, const V& b) {
  return a = a + b;
}
template <VecType V>
V operator-(const V& a, const V& b) {
  return zip(a, b, std::minus<>());
}
template <VecType V>
V operator-(const V& a, const typename V::F& s) {
  return map(a, [&](const typename V::F& p) { return p - s; });
}
template <VecType V>
V operator-(const typename V::F& s, const V& a) {
  return map(a, [&](const typename V::F& p) { return s - p; });
}
template <VecType V>
V& operator-=(V& a, const V& b) {
  return a = a - b;
}
template <VecType V>
V operator*(const V& a, const V& b) {
  return zip(a, b, std::multiplies<>());
}
template <VecType V>
V operator*(const V& a, const typename V::F& s) {
  return map(a, [&](const typename V::F& p) { return p * s; });
}
template <VecType V>
V operator*(const typename V::F& s, const V& a) {
  return map(a, [&](const typename V::F& p) { return s * p; });
}
template <VecType V>
V& operator*=(V& a, const V& b) {
  return a = a * b;
}
template <VecType V>
V operator/(const V& a, const V& b) {
  return zip(a, b, std::divides<>());
}
template <VecType V>
V operator/(const V& a, const typename V::F& s) {
  return map(a, [&](const typename V::F& p) { return p / s; });
}
template <VecType V>
V operator/(const typename V::F& s, const V& a) {
  return map(a, [&](const typename V::F& p) { return s / p; });
}
template <VecType V>
V& operator/=(V& a, const V& b) {
  return a = a / b;
}

template <VecType V>
V operator-(const V& a) {
  return map(a, [](auto p) { return -p; });
}

// Uniform matrices are host values; each element is broadcast.
template <class D>
Vec4<D> operator*(const Mat4f& m, const Vec4<D>& v) {
  Vec4<D> r;
  for (int row = 0; row < 4; ++row) {
    r[row] = Float<D>(m.m[0][row]) * v.x + Float<D>(m.m[1][row]) * v.y +
             Float<D>(m.m[2][row]) * v.z + Float<D>(m.m[3][row]) * v.w;
  }
  return r;
}
// The upper 3 x 3 of m applied to a direction.
template <class D>
Vec3<D> transform_dir(const Mat4f& m, const Vec3<D>& v) {
  Vec3<D> r;
  for (int row = 0; row < 3; ++row) {
    r[row] = Float<D>(m.m[0][row]) * v.x + Float<D>(m.m[1][row]) * v.y +
             Float<D>(m.m[2][row]) * v.z;
  }
  return r;
}

}  // namespace tessera::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_SHADER_LANES_HPP_TARGET_
