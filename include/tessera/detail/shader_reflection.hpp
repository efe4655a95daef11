// What the kernels learn about a shader from its types, the same for every
// SIMD target: the fields of its Attributes and Varyings (aggregate
// reflection), how each varying is interpolated, and its ShaderFeatures.
// Read by the vertex and fragment kernels and the kernel tables
// (detail/*-inl.hpp).
#pragma once

#include <cstddef>
#include <type_traits>

#include "tessera/detail/contract.hpp"
#include "tessera/shader_features.hpp"

namespace tessera::detail {

// Aggregate reflection: the number of fields of an aggregate and a visit of
// each in declaration order, through structured bindings.
struct AnyField {
  template <class T>
  operator T() const noexcept;  // never defined: unevaluated use only
};

template <class T, class... A>
constexpr size_t field_count() {
  if constexpr (requires { T{A{}..., AnyField{}}; }) {
    return field_count<T, A..., AnyField>();
  } else {
    return sizeof...(A);
  }
}

inline constexpr size_t kMaxReflectedFields = 12;

template <class T, class F>
void for_each_field(T& t, F&& f) {
  constexpr size_t n = field_count<std::remove_const_t<T>>();
  static_assert(n <= kMaxReflectedFields, "at most 12 fields in Attributes and Varyings");
  if constexpr (n == 1) {
    auto& [a] = t;
    f(a);
  } else if constexpr (n == 2) {
    auto& [a, b] = t;
    f(a), f(b);
  } else if constexpr (n == 3) {
    auto& [a, b, c] = t;
    f(a), f(b), f(c);
  } else if constexpr (n == 4) {
    auto& [a, b, c, d] = t;
    f(a), f(b), f(c), f(d);
  } else if constexpr (n == 5) {
    auto& [a, b, c, d, e] = t;
    f(a), f(b), f(c), f(d), f(e);
  } else if constexpr (n == 6) {
    auto& [a, b, c, d, e, g] = t;
    f(a), f(b), f(c), f(d), f(e), f(g);
  } else if constexpr (n == 7) {
    auto& [a, b, c, d, e, g, h] = t;
    f(a), f(b), f(c), f(d), f(e), f(g), f(h);
  } else if constexpr (n == 8) {
    auto& [a, b, c, d, e, g, h, i] = t;
    f(a), f(b), f(c), f(d), f(e), f(g), f(h), f(i);
  } else if constexpr (n == 9) {
    auto& [a, b, c, d, e, g, h, i, j] = t;
    f(a), f(b), f(c), f(d), f(e), f(g), f(h), f(i), f(j);
  } else if constexpr (n == 10) {
    auto& [a, b, c, d, e, g, h, i, j, k] = t;
    f(a), f(b), f(c), f(d), f(e), f(g), f(h), f(i), f(j), f(k);
  } else if constexpr (n == 11) {
    auto& [a, b, c, d, e, g, h, i, j, k, l] = t;
    f(a), f(b), f(c), f(d), f(e), f(g), f(h), f(i), f(j), f(k), f(l);
  } else if constexpr (n == 12) {
    auto& [a, b, c, d, e, g, h, i, j, k, l, m] = t;
    f(a), f(b), f(c), f(d), f(e), f(g), f(h), f(i), f(j), f(k), f(l), f(m);
  }
}

template <class S>
constexpr ShaderFeatures features_of() {
  if constexpr (requires { S::kFeatures; }) {
    return S::kFeatures;
  } else {
    return ShaderFeatures{};
  }
}

// A varying's interpolation: its qualifier's (Flat, NoPerspective,
// Centroid in shader_interface.hpp), or smooth.
template <class T>
constexpr Interp interp_of() {
  if constexpr (requires { T::kInterp; }) {
    return T::kInterp;
  } else {
    return Interp::kSmooth;
  }
}

template <class T>
constexpr int components_of_field() {
  return std::remove_cvref_t<T>::kComponents;
}

// A shader's Attributes and Varyings on lane type D, and its Uniforms.
template <class S, class D>
struct ShaderTypes {
  using Attributes = typename S::template Attributes<D>;
  using Varyings = typename S::template Varyings<D>;
  using Uniforms = typename S::Uniforms;
};

}  // namespace tessera::detail
