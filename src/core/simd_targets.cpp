// SIMD target discovery through Highway's runtime detection.
#include "core/simd_targets.hpp"

#include <hwy/highway.h>
#include <hwy/targets.h>

namespace tessera::detail {

int64_t hwy_target_of(SimdTarget t) {
  switch (t) {
    case SimdTarget::kAVX512: return HWY_AVX3;
    case SimdTarget::kAVX2: return HWY_AVX2;
    case SimdTarget::kSSE4: return HWY_SSE4;
    case SimdTarget::kNEON: return HWY_NEON;
    case SimdTarget::kBest: return 0;
  }
  return 0;
}

SimdTarget simd_target_of(int64_t hwy_target) {
  switch (hwy_target) {
    case HWY_AVX3: return SimdTarget::kAVX512;
    case HWY_AVX2: return SimdTarget::kAVX2;
    case HWY_SSE4: return SimdTarget::kSSE4;
    case HWY_NEON: return SimdTarget::kNEON;
    default: return SimdTarget::kBest;
  }
}

std::vector<int64_t> runnable_targets() {
  // Lower bits are wider targets in Highway's numbering.
  std::vector<int64_t> out;
  int64_t mask = hwy::SupportedTargets() & HWY_TARGETS;
  for (int bit = 0; bit < 63; ++bit)
    if (mask & (int64_t(1) << bit)) out.push_back(int64_t(1) << bit);
  return out;
}

}  // namespace tessera::detail
