// Stage 5's per-vertex half on SIMD lanes: the clip outcodes of a run of
// shaded vertices, read from the vertex stage's structure-of-arrays output.
// The same bits as clip_outcode vertex by vertex (the same float operations
// in the same order; tested), so the front end may use either.
#pragma once

#include <cstddef>
#include <cstdint>

#include "clip/clipper.hpp"

namespace tessera::detail {

// Outcodes of vertices [0, count): position component c of vertex i at
// pos[c * stride + i]; codes[i] = clip_outcode of that position. Reads (not
// writes) up to a whole vector past count.
using OutcodesFn = void (*)(const float* pos, size_t stride, uint32_t count, const ClipPlanes& planes,
                            uint32_t* codes);

// The implementation compiled for a Highway target bit (nullptr if none).
OutcodesFn outcodes_for(int64_t target);

}  // namespace tessera::detail
