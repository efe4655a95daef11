// A shader's kernel table for one SIMD target: make_info (what the device
// learns from the shader's types: attributes, varyings and their
// interpolation, uniform size, features) and make_kernels (the vertex
// kernel and one fragment kernel per tile layout, plain and with the
// fixed-function state). TESSERA_REGISTER_SHADER (shader_registration.hpp)
// gathers one table per target. A tessellation or geometry kernel gets its
// entry here, beside the vertex kernel's.

#if defined(TESSERA_DETAIL_KERNEL_TABLE_INL_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_DETAIL_KERNEL_TABLE_INL_HPP_TARGET_
#undef TESSERA_DETAIL_KERNEL_TABLE_INL_HPP_TARGET_
#else
#define TESSERA_DETAIL_KERNEL_TABLE_INL_HPP_TARGET_
#endif

#include <cstdint>
#include <cstring>

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/fragment_kernel-inl.hpp"
#include "tessera/detail/shader_reflection.hpp"
#include "tessera/detail/vertex_kernel-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using tessera::HWY_NAMESPACE::Float;
using tessera::HWY_NAMESPACE::Lanes;
using tessera::HWY_NAMESPACE::Mask;

template <class S>
ShaderInfo make_info(const char* name) {
  using T = ShaderTypes<S, Lanes>;
  ShaderInfo info;
  info.name = name;
  typename T::Attributes attrs;
  for_each_field(attrs, [&](auto& f) {
    info.attribute_components[info.attribute_count++] =
        uint8_t(components_of_field<decltype(f)>());
  });
  typename T::Varyings vars;
  for_each_field(vars, [&](auto& f) {
    constexpr int n = components_of_field<decltype(f)>();
    constexpr Interp mode = interp_of<std::remove_cvref_t<decltype(f)>>();
    for (int i = 0; i < n; ++i) info.interp[info.varying_count++] = mode;
  });
  info.uniform_size = uint32_t(sizeof(typename T::Uniforms));
  constexpr ShaderFeatures features = features_of<S>();
  static_assert(features.color_outputs >= 1 && features.color_outputs <= kMaxColorTargets);
  info.color_outputs = features.color_outputs;
  info.writes_depth = features.writes_depth;
  info.discards = features.discards;
  info.writes_sample_mask = features.writes_sample_mask;
  return info;
}

// One fragment kernel per (colour layout, depth layout), plain or (kFF)
// with the fixed-function state.
// One fragment kernel per (colour layout, depth layout) the shader's
// features name (ShaderFeatures::color_tiles, depth_tiles); the others stay
// null, and the device refuses draws that would need them.
template <class S, bool kFF, ColorLayout CL, DepthLayout DL>
void fill_fragment_kernel(FragmentKernel (&table)[size_t(ColorLayout::kCount)][size_t(DepthLayout::kCount)]) {
  constexpr ShaderFeatures f = features_of<S>();
  constexpr uint8_t cbit = CL == ColorLayout::kRGBA8 ? kColorTiles8Bit : CL == ColorLayout::kR8 ? kColorTilesR8
                                                                                                 : kColorTilesFloat;
  constexpr uint8_t dbit = DL == DepthLayout::kNone ? kDepthTilesNone : DL == DepthLayout::kD32F ? kDepthTilesD32F
                                                                                                  : kDepthTilesD24S8;
  if constexpr ((f.color_tiles & cbit) != 0 && (f.depth_tiles & dbit) != 0)
    table[size_t(CL)][size_t(DL)] = &run_fragment<S, CL, DL, kFF>;
}

template <class S, bool kFF>
void fill_fragment_kernels(FragmentKernel (&table)[size_t(ColorLayout::kCount)][size_t(DepthLayout::kCount)]) {
  fill_fragment_kernel<S, kFF, ColorLayout::kRGBA8, DepthLayout::kNone>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kRGBA8, DepthLayout::kD32F>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kRGBA8, DepthLayout::kD24S8>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kR8, DepthLayout::kNone>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kR8, DepthLayout::kD32F>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kR8, DepthLayout::kD24S8>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kRGBA32F, DepthLayout::kNone>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kRGBA32F, DepthLayout::kD32F>(table);
  fill_fragment_kernel<S, kFF, ColorLayout::kRGBA32F, DepthLayout::kD24S8>(table);
}

template <class S>
TargetKernels make_kernels(int64_t target) {
  TargetKernels k;
  k.target = target;
  k.vertex = &run_vertex<S>;
  fill_fragment_kernels<S, true>(k.fragment_ff);
  if constexpr (features_of<S>().one_kernel_per_layout) {
    std::memcpy(k.fragment, k.fragment_ff, sizeof(k.fragment));
  } else {
    fill_fragment_kernels<S, false>(k.fragment);
  }
  return k;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_DETAIL_KERNEL_TABLE_INL_HPP_TARGET_
