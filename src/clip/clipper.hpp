// Stage 5, clip: homogeneous clipping of triangles and lines in clip space
// against near and far, w > 0, the guard band for x and y, and up to eight
// user planes. Takes clip-space vertices (posClip then the varyings, floats);
// gives a convex polygon (a fan) or a shortened line. Called by the front end
// (src/device) for the few primitives whose outcodes say they need it.
#pragma once

#include <cstdint>

#include "tessera/types.hpp"

namespace tessera::detail {

// A point p is inside when a*x + b*y + c*z + d*w >= 0.
struct ClipPlane {
  float a = 0, b = 0, c = 0, d = 0;
};

// Plane order is fixed: near, far, w > 0, guard band -x, +x, -y, +y, then
// user planes. Bit i of an outcode or plane mask names planes[i].
enum ClipPlaneIndex : uint32_t {
  kClipNear = 0,
  kClipFar = 1,
  kClipW = 2,
  kClipGuardLeft = 3,
  kClipGuardRight = 4,
  kClipGuardTop = 5,
  kClipGuardBottom = 6,
  kClipFirstUser = 7,
};
inline constexpr int kMaxClipPlanes = kClipFirstUser + int(kMaxUserClipPlanes);

// Clipping to w >= kWEpsilon rather than w >= 0 keeps the divide by w in setup
// finite. Near and far together already imply w >= 0 (-w <= z <= w), so this
// plane only cuts primitives that reach the eye plane itself.
inline constexpr float kWEpsilon = 1e-6f;
inline constexpr int kMaxClipVertices = 3 + kMaxClipPlanes;
inline constexpr int kMaxClipStride = 4 + int(kMaxVaryingComponents);

// Screen coordinates must stay within +-kGuardBand pixels so that 8 sub-pixel
// bits keep positions within 24-bit signed integers.
inline constexpr float kGuardBand = 32768.0f;

struct ClipPlanes {
  ClipPlane planes[kMaxClipPlanes];
  int count = kClipFirstUser;
};

// Builds the fixed planes for a viewport (origin x, y and size in pixels) and
// appends `user_count` user planes.
ClipPlanes make_clip_planes(float vp_x, float vp_y, float vp_width, float vp_height,
                            const float (*user)[4], uint32_t user_count);

// Bit i set when pos (x, y, z, w) is outside planes.planes[i]. A NaN
// coordinate is outside every plane.
uint32_t clip_outcode(const float pos[4], const ClipPlanes& planes);

// Clips triangle (v0, v1, v2), each `stride` floats (posClip then varyings),
// against the planes in `mask`. Writes the polygon (in order, a fan around
// out[0]) to `out`, which holds kMaxClipVertices * stride floats; returns its
// vertex count, 0 when nothing is left. An intersection on edge (P, Q) is
// computed from the inside vertex towards the outside one, so the two
// triangles that share an edge produce the same new vertex bit for bit.
int clip_triangle(const float* v0, const float* v1, const float* v2, int stride,
                  const ClipPlanes& planes, uint32_t mask, float* out);

// Clips the segment (a, b) likewise. Returns false when nothing is left;
// otherwise writes the kept segment's ends to out_a and out_b.
bool clip_line(const float* a, const float* b, int stride, const ClipPlanes& planes,
               uint32_t mask, float* out_a, float* out_b);

}  // namespace tessera::detail
