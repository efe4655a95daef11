// The vertex kernel (stage 1): a shader's vertex function on N vertices
// per step, its attributes fetched from the draw's buffers
// (AttributeSource, contract.hpp), posClip and varyings written as SoA
// floats (VertexJob). Compiled with the shader in its translation unit,
// once per SIMD target (re-included through foreach_target.h); the front
// end (src/device) calls it through the kernel table.
//
// The kernels of the optional stages after it, tessellation and geometry,
// go beside it as tessellation_kernel-inl.hpp and geometry_kernel-inl.hpp,
// each with its entry in TargetKernels (kernel_table-inl.hpp).

#if defined(TESSERA_DETAIL_VERTEX_KERNEL_INL_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_DETAIL_VERTEX_KERNEL_INL_HPP_TARGET_
#undef TESSERA_DETAIL_VERTEX_KERNEL_INL_HPP_TARGET_
#else
#define TESSERA_DETAIL_VERTEX_KERNEL_INL_HPP_TARGET_
#endif

#include <cstddef>
#include <cstdint>
#include <cstring>

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/shader_reflection.hpp"
#include "tessera/shader_features.hpp"
#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using tessera::HWY_NAMESPACE::Float;
using tessera::HWY_NAMESPACE::Lanes;
using tessera::HWY_NAMESPACE::Mask;

// Loads component `comp` of attribute `src` for N consecutive elements
// starting at `first` (clamped to the readable range, so lanes past the end
// read the last element instead of memory past the buffer).
inline Float<Lanes> fetch_component(const AttributeSource& src, uint32_t first, uint32_t instance,
                                    int comp) {
  const Lanes d;
  constexpr size_t N = hn::MaxLanes(d);
  HWY_ALIGN float tmp[N];
  const uint32_t last = src.count - 1;
  if (src.per_instance) {
    uint32_t e = instance < last ? instance : last;
    const std::byte* p = src.base + size_t(e) * src.stride;
    float value;
    if (src.format == VertexFormat::kUnorm8x4) {
      value = float(uint8_t(p[comp])) * (1.0f / 255.0f);
    } else {
      std::memcpy(&value, p + comp * 4, 4);
    }
    return Float<Lanes>(value);
  }
  // Float attributes on 4-byte strides and alignment (the usual case) are
  // one gather; element indices stay below 2^31 / stride floats.
  const auto base_addr = reinterpret_cast<uintptr_t>(src.base);
  if (src.format != VertexFormat::kUnorm8x4 && src.stride % 4 == 0 && base_addr % 4 == 0 &&
      uint64_t(last) * (src.stride / 4) < (uint64_t(1) << 31) && uint64_t(last) + N < (uint64_t(1) << 31)) {
    const hn::RebindToSigned<Lanes> di;
    const auto lane = hn::Add(hn::Set(di, int32_t(first)), hn::Iota(di, 0));
    const auto element = hn::Min(lane, hn::Set(di, int32_t(last)));
    const auto index = hn::Add(hn::Mul(element, hn::Set(di, int32_t(src.stride / 4))), hn::Set(di, comp));
    return Float<Lanes>(hn::GatherIndex(d, reinterpret_cast<const float*>(src.base), index));
  }
  for (size_t i = 0; i < N; ++i) {
    uint32_t e = first + uint32_t(i);
    e = e < last ? e : last;
    const std::byte* p = src.base + size_t(e) * src.stride;
    if (src.format == VertexFormat::kUnorm8x4) {
      tmp[i] = float(uint8_t(p[comp])) * (1.0f / 255.0f);
    } else {
      std::memcpy(&tmp[i], p + comp * 4, 4);
    }
  }
  return Float<Lanes>(hn::Load(d, tmp));
}

// Vertex kernel: attributes in, posClip and varyings out (SoA), N vertices
// per step; lanes past the end compute duplicates that land in padding.
template <class S>
TESSERA_KERNEL_ALIGN void run_vertex(const VertexJob& job) {
  using T = ShaderTypes<S, Lanes>;
  const Lanes d;
  constexpr size_t N = hn::MaxLanes(d);
  const auto& uniforms = *reinterpret_cast<const typename T::Uniforms*>(job.uniforms);
  for (uint32_t i = 0; i < job.count; i += uint32_t(N)) {
    typename T::Attributes attrs;
    uint32_t a = 0;
    for_each_field(attrs, [&](auto& field) {
      const AttributeSource& src = job.attributes[a++];
      constexpr int n = components_of_field<decltype(field)>();
      const int available = int(components_of(src.format));
      for (int c = 0; c < n; ++c) {
        // Missing components read as (0, 0, 0, 1), as in OpenGL.
        field[c] = c < available ? fetch_component(src, job.first + i, job.instance, c)
                                 : Float<Lanes>(c == 3 ? 1.0f : 0.0f);
      }
    });
    typename T::Varyings vars;
    tessera::HWY_NAMESPACE::Vec4<Lanes> pos = S::vertex(attrs, uniforms, vars);
    float* out = job.out + job.out_first + i;
    for (int c = 0; c < 4; ++c) hn::StoreU(pos[c].v, d, out + c * job.out_stride);
    size_t comp = 4;
    for_each_field(vars, [&](auto& field) {
      constexpr int n = components_of_field<decltype(field)>();
      for (int c = 0; c < n; ++c) hn::StoreU(field[c].v, d, out + (comp++) * job.out_stride);
    });
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_DETAIL_VERTEX_KERNEL_INL_HPP_TARGET_
