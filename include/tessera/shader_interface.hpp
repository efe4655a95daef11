// What a shader's stages exchange with the pipeline: the interpolation
// qualifiers of Varyings fields (Flat, NoPerspective, Centroid), what the
// fragment function reads besides its varyings (FragmentIn) and what it
// returns (FragmentOut). Read once per SIMD target, through
// tessera/shader.hpp; ShaderFeatures (shader_features.hpp) says which of
// FragmentOut's fields a shader writes.

#if defined(TESSERA_SHADER_INTERFACE_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_SHADER_INTERFACE_HPP_TARGET_
#undef TESSERA_SHADER_INTERFACE_HPP_TARGET_
#else
#define TESSERA_SHADER_INTERFACE_HPP_TARGET_
#endif

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/shader_features.hpp"
#include "tessera/shader_lanes.hpp"
#include "tessera/shader_textures.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::HWY_NAMESPACE {

// Interpolation qualifiers for fields of a shader's Varyings struct; a plain
// field is Smooth (perspective-correct).
template <class T>
struct Flat : T {
  using T::T;
  Flat() = default;
  Flat(const T& t) : T(t) {}
  static constexpr tessera::detail::Interp kInterp = tessera::detail::Interp::kFlat;
};
template <class T>
struct NoPerspective : T {
  using T::T;
  NoPerspective() = default;
  NoPerspective(const T& t) : T(t) {}
  static constexpr tessera::detail::Interp kInterp = tessera::detail::Interp::kNoPerspective;
};
// Perspective-correct, but never extrapolated past the triangle when it
// covers only some samples of a pixel (GLSL's `centroid`).
template <class T>
struct Centroid : T {
  using T::T;
  Centroid() = default;
  Centroid(const T& t) : T(t) {}
  static constexpr tessera::detail::Interp kInterp = tessera::detail::Interp::kCentroid;
};

// What the fragment function sees besides its varyings.
template <class D>
struct FragmentIn {
  // x + 0.5, y + 0.5 (pixel centre; the sample's position with sample
  // shading), window z, 1 / w_clip, all at that point.
  Vec4<D> frag_coord;
  Mask<D> front_facing;
  // The draw's textures and samplers, kMaxTextureBindings of each.
  const TextureRef* textures = nullptr;
  const SamplerRef* samplers = nullptr;
};

// What it returns: colours for up to eight targets, and what kFeatures
// says it writes besides.
template <class D, int N = 1>
struct FragmentOut {
  Vec4<D> color[N];
  Float<D> depth;
  Mask<D> discard = Mask<D>::none();
  Int<D> sample_mask = Int<D>(-1);
};

}  // namespace tessera::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_SHADER_INTERFACE_HPP_TARGET_
