// Stage 6 on SIMD lanes: setup of a group of up to 16 filled triangles that
// need no clipping, one triangle per lane for the divide by w, the viewport,
// snapping, the interpolants, and for triangles under 64 pixels across the
// culling, bounds and edges too (in 32 bits; only the 64-bit constants C
// are scalar); larger ones reuse the scalar setup_edges per lane. Gives the
// same bytes as setup_triangle (tested), so the front end can mix both in
// submission order.
#pragma once

#include <cstddef>
#include <cstdint>

#include "setup/triangle_setup.hpp"

namespace tessera::detail {

inline constexpr uint32_t kSetupGroup = 16;

struct SetupGroup {
  const float* vertices = nullptr;  // SoA: component c of vertex slot s at vertices[c * stride + s]
  size_t stride = 0;
  uint32_t slots[kSetupGroup][3] = {};
  uint32_t count = 0;
};

// Sets up g's triangles into out (count records of `record_bytes` each, a
// TriangleSetup followed by its interpolants) and their results.
using SetupGroupFn = void (*)(const SetupGroup& g, const SetupParams& params, std::byte* out,
                              size_t record_bytes, SetupResult* results);

// The implementation compiled for a Highway target bit (nullptr if none).
SetupGroupFn setup_group_for(int64_t target);

}  // namespace tessera::detail
