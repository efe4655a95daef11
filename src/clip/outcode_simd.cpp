// SIMD clip outcodes (outcode_simd.hpp), compiled for every target through
// foreach_target. Each distance is clipper.cpp's plane_distance: ((a x +
// b y) + c z) + d w, minus the w epsilon for the w plane, and a vertex is
// outside a plane unless its distance is >= 0 (so NaN is outside).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "clip/outcode_simd.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include <algorithm>

#include "clip/outcode_simd.hpp"
#include "tessera/shader_features.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

TESSERA_KERNEL_ALIGN void ComputeOutcodes(const float* pos, size_t stride, uint32_t count, const ClipPlanes& planes, uint32_t* codes) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  constexpr size_t N = hn::MaxLanes(d);
  const int n_planes = std::clamp(planes.count, 0, kMaxClipPlanes);
  const auto all = hn::Set(di, int32_t((1u << n_planes) - 1));
  for (uint32_t i = 0; i < count; i += uint32_t(N)) {
    const auto x = hn::LoadU(d, pos + i), y = hn::LoadU(d, pos + stride + i);
    const auto z = hn::LoadU(d, pos + 2 * stride + i), w = hn::LoadU(d, pos + 3 * stride + i);
    auto code = hn::Zero(di);
    for (int p = 0; p < n_planes; ++p) {
      const ClipPlane& pl = planes.planes[p];
      auto dist = hn::Add(hn::Add(hn::Add(hn::Mul(hn::Set(d, pl.a), x), hn::Mul(hn::Set(d, pl.b), y)),
                                  hn::Mul(hn::Set(d, pl.c), z)),
                          hn::Mul(hn::Set(d, pl.d), w));
      if (p == kClipW) dist = hn::Sub(dist, hn::Set(d, kWEpsilon));
      const auto inside = hn::RebindMask(di, hn::Ge(dist, hn::Zero(d)));
      code = hn::Or(code, hn::IfThenZeroElse(inside, hn::Set(di, int32_t(1u << p))));
    }
    // Infinities and NaN: outside every plane (clip_outcode).
    const auto finite = hn::And(hn::And(hn::IsFinite(x), hn::IsFinite(y)), hn::And(hn::IsFinite(z), hn::IsFinite(w)));
    code = hn::IfThenElse(hn::RebindMask(di, finite), code, all);
    if (i + N <= count) {
      hn::StoreU(code, di, reinterpret_cast<int32_t*>(codes + i));
    } else {
      HWY_ALIGN int32_t tail[N];
      hn::Store(code, di, tail);
      for (uint32_t k = 0; i + k < count; ++k) codes[i + k] = uint32_t(tail[k]);
    }
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

OutcodesFn outcodes_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return &N_AVX3::ComputeOutcodes;
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return &N_AVX2::ComputeOutcodes;
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return &N_SSE4::ComputeOutcodes;
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return &N_SSSE3::ComputeOutcodes;
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return &N_NEON::ComputeOutcodes;
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return &N_EMU128::ComputeOutcodes;
#endif
    default: return nullptr;
  }
}

}  // namespace tessera::detail
#endif
