// Stage 13, blit: the MSAA resolve's kernels on SIMD lanes, one set per
// Highway target (resolve_simd.cpp). Each takes a run of elements (one
// channel of one pixel each) of a multisampled texture's planes and writes
// their means with the bits of resolve.cpp's rules: floats summed in sample
// order and scaled by 1 / samples (halves widened exactly and rounded back
// to nearest even), bytes rounded half up. resolve.cpp splits a texture
// into runs over the device's threads and calls these.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tessera::detail {

// Elements [first, first + count) of `in`, whose sample s of element i is
// at element s * plane + i, averaged into out[i]. samples is 1, 2, 4 or 8.
using ResolveRunFn = void (*)(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane,
                              uint32_t samples);

// The kernels of one Highway target bit (nullptrs if none): RGBA16F
// halves, RGBA32F floats and UNORM bytes (R8, RG8, RGBA8, BGRA8).
struct ResolveSimd {
  ResolveRunFn halves = nullptr;
  ResolveRunFn floats = nullptr;
  ResolveRunFn bytes = nullptr;
};
ResolveSimd resolve_simd_for(int64_t target);

}  // namespace tessera::detail
