// Which SIMD targets this build compiled and this CPU runs, as Highway
// target bits, and the mapping to the public SimdTarget names.
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/types.hpp"

namespace tessera::detail {

// Highway target bit for a named target (0 for kBest or an unknown one).
int64_t hwy_target_of(SimdTarget t);
SimdTarget simd_target_of(int64_t hwy_target);
// Targets the library was compiled for that this CPU supports, widest first.
std::vector<int64_t> runnable_targets();

}  // namespace tessera::detail
