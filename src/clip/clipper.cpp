// Stage 5, clip: builds the clip planes for a viewport, computes outcodes and
// clips triangles (Sutherland-Hodgman) and lines against the planes of a mask.
// Takes clip-space vertices of `stride` floats (posClip then varyings); gives
// a convex polygon or a shortened segment, every vertex inside the fixed
// planes so that setup can divide by w and snap to 24-bit fixed point.
// Called by the front end (src/device) for primitives whose outcodes need it.
#include "clip/clipper.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

namespace tessera::detail {
namespace {

// The guard band planes sit this many pixels inside [-kGuardBand,
// kGuardBand - 1]. A vertex on a plane reaches setup with the plane's
// coefficient rounded to float (2^-24 relative: under 0.002 px at 32768 px),
// then loses under 1/256 px (a float ulp there) in each operation of the
// divide and viewport transform and 1/512 px in snapping: well under a pixel.
// The rest is room for a setup that computes it another way (via 1/w, say).
constexpr double kGuardMargin = 4.0;

int plane_count(const ClipPlanes& planes) { return std::clamp(planes.count, 0, kMaxClipPlanes); }

bool is_finite_position(const float* pos) {
  return std::isfinite(pos[0]) && std::isfinite(pos[1]) && std::isfinite(pos[2]) &&
         std::isfinite(pos[3]);
}

// Signed distance (scaled) of pos from plane i; >= 0 is inside. The evaluation
// order is fixed so that a vertex gets the same distance in every primitive.
float plane_distance(const ClipPlanes& planes, int i, const float* pos) {
  const ClipPlane& p = planes.planes[i];
  const float d = p.a * pos[0] + p.b * pos[1] + p.c * pos[2] + p.d * pos[3];
  return i == kClipW ? d - kWEpsilon : d;
}

// A NaN distance (from a NaN or infinite plane, or overflow) counts as outside.
bool inside(float distance) { return distance >= 0; }

uint32_t outcode(const float* pos, const ClipPlanes& planes, int count) {
  uint32_t code = 0;
  for (int i = 0; i < count; ++i) {
    if (!inside(plane_distance(planes, i, pos))) code |= 1u << i;
  }
  return code;
}

// The point where edge (in_v, out_v) meets a plane, from the distances of its
// ends (d_in > 0 > d_out). Always stepping from the inside end makes the
// result independent of the direction the edge is walked. 0 <= t <= 1 holds
// in floats too, because d_in - d_out >= d_in after rounding.
void intersect(const float* in_v, float d_in, const float* out_v, float d_out, int stride,
               float* dst) {
  const float t = d_in / (d_in - d_out);
  for (int k = 0; k < stride; ++k) dst[k] = in_v[k] + t * (out_v[k] - in_v[k]);
}

// The fixed planes other than w have the form s * pos[axis] + d * w >= 0 with
// s = +-1 (make_clip_planes builds them so); returns the axis or -1.
int axis_of(const ClipPlane& p) {
  const float coef[3] = {p.a, p.b, p.c};
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (coef[k] == 0) continue;
    if (axis >= 0 || (coef[k] != 1 && coef[k] != -1)) return -1;
    axis = k;
  }
  return axis;
}

// Which fixed planes every output vertex must satisfy: those clipped against
// and those that all input vertices already satisfy (the polygon is a convex
// combination of them, so only rounding could take a new vertex outside).
uint32_t planes_to_settle(const float* const* verts, int n, const ClipPlanes& planes,
                          uint32_t mask) {
  const int fixed = std::min(plane_count(planes), int(kClipFirstUser));
  uint32_t outside_any = 0;
  for (int j = 0; j < n; ++j) outside_any |= outcode(verts[j], planes, fixed);
  return (mask | ~outside_any) & ((1u << fixed) - 1);
}

// Moves a new vertex onto any fixed plane in `bits` that rounding left it
// outside of. Interpolation from a vertex far from the eye towards one near it
// cancels catastrophically in w (1e6 + t * (1e-6 - 1e6) can round to 0), so a
// new vertex can miss the w plane or the guard band by any amount; clamping
// the one coordinate each plane bounds restores the guarantees setup relies on.
// w goes first because the other bounds are multiples of it; near and far
// (likewise left and right, top and bottom) bound one coordinate from both
// sides with lower <= upper, so settling one never breaks the other. The clamp
// test is the plane test itself, so a vertex that is inside stays bit-exact;
// the result depends on the vertex alone, so shared edges stay watertight.
void settle(float* pos, const ClipPlanes& planes, uint32_t bits) {
  const ClipPlane& pw = planes.planes[kClipW];
  const bool w_form = pw.a == 0 && pw.b == 0 && pw.c == 0 && pw.d == 1;
  if ((bits & (1u << kClipW)) && w_form && !inside(plane_distance(planes, kClipW, pos))) {
    pos[3] = kWEpsilon;
  }
  for (int i = 0; i < int(kClipFirstUser); ++i) {
    if (i == kClipW || !(bits & (1u << i))) continue;
    const ClipPlane& p = planes.planes[i];
    const int axis = axis_of(p);
    if (axis < 0 || inside(plane_distance(planes, i, pos))) continue;
    const float sign = axis == 0 ? p.a : axis == 1 ? p.b : p.c;
    const float bound = p.d * pos[3];
    pos[axis] = sign > 0 ? -bound : bound;
  }
}

// Puts a vertex just cut by fixed plane i exactly on it. Next to huge
// coordinates t rounds coarsely (1e30 against a bound of 1e3), and the
// interpolated coordinate can land anywhere on the segment's side of the
// plane; the cut coordinate is known exactly: the plane's bound. It depends
// on the new vertex alone, so shared edges stay identical.
void place_on_plane(float* pos, const ClipPlanes& planes, int i) {
  if (i >= int(kClipFirstUser)) return;
  if (i == kClipW) {
    const ClipPlane& pw = planes.planes[kClipW];
    if (pw.a == 0 && pw.b == 0 && pw.c == 0 && pw.d == 1) pos[3] = kWEpsilon;
    return;
  }
  const ClipPlane& p = planes.planes[i];
  const int axis = axis_of(p);
  if (axis < 0) return;
  const float sign = axis == 0 ? p.a : axis == 1 ? p.b : p.c;
  const float bound = p.d * pos[3];
  pos[axis] = sign > 0 ? -bound : bound;
}

}  // namespace

ClipPlanes make_clip_planes(float vp_x, float vp_y, float vp_width, float vp_height,
                            const float (*user)[4], uint32_t user_count) {
  ClipPlanes result;
  result.planes[kClipNear] = {0, 0, 1, 1};
  result.planes[kClipFar] = {0, 0, -1, 1};
  result.planes[kClipW] = {0, 0, 0, 1};  // plane_distance subtracts kWEpsilon

  // An empty viewport draws nothing, but dividing by its size would make every
  // guard plane infinite or NaN; one pixel keeps them finite.
  const double half_w = 0.5 * (vp_width > 0 ? double(vp_width) : 1.0);
  const double half_h = 0.5 * (vp_height > 0 ? double(vp_height) : 1.0);
  const double lo = -double(kGuardBand) + kGuardMargin;
  const double hi = double(kGuardBand) - 1 - kGuardMargin;
  // With w > 0, x_win = vp_x + (x/w + 1) * half_w >= lo  <=>  x >= g_left * w.
  const float g_left = float((lo - vp_x) / half_w - 1);
  const float g_right = float((hi - vp_x) / half_w - 1);
  // y_win = vp_y + (1 - y/w) * half_h grows downwards, so the top limit bounds
  // y from above: y_win >= lo  <=>  y <= g_top * w.
  const float g_top = float(1 - (lo - vp_y) / half_h);
  const float g_bottom = float(1 - (hi - vp_y) / half_h);
  result.planes[kClipGuardLeft] = {1, 0, 0, -g_left};
  result.planes[kClipGuardRight] = {-1, 0, 0, g_right};
  result.planes[kClipGuardTop] = {0, -1, 0, g_top};
  result.planes[kClipGuardBottom] = {0, 1, 0, -g_bottom};

  const uint32_t n = user ? std::min(user_count, kMaxUserClipPlanes) : 0;
  for (uint32_t i = 0; i < n; ++i) {
    result.planes[kClipFirstUser + i] = {user[i][0], user[i][1], user[i][2], user[i][3]};
  }
  result.count = kClipFirstUser + int(n);
  return result;
}

uint32_t clip_outcode(const float pos[4], const ClipPlanes& planes) {
  const int count = plane_count(planes);
  // Infinities are treated as NaN: no plane can cut an edge to them.
  if (!is_finite_position(pos)) return (1u << count) - 1;
  return outcode(pos, planes, count);
}

int clip_triangle(const float* v0, const float* v1, const float* v2, int stride,
                  const ClipPlanes& planes, uint32_t mask, float* out) {
  if (stride < 4 || stride > kMaxClipStride) return 0;
  const float* const in[3] = {v0, v1, v2};
  for (const float* v : in) {
    if (!is_finite_position(v)) return 0;
  }
  const int count = plane_count(planes);
  mask &= (1u << count) - 1;
  const uint32_t settle_bits = planes_to_settle(in, 3, planes, mask);

  // Clipping a convex polygon by one plane adds at most one vertex, so
  // kMaxClipVertices holds the result of every plane; the bound is still
  // checked because rounding can make a polygon very slightly non-convex.
  float buffers[2][kMaxClipVertices * kMaxClipStride];
  float* src = buffers[0];
  float* dst = buffers[1];
  for (int j = 0; j < 3; ++j) std::memcpy(src + j * stride, in[j], sizeof(float) * stride);
  int n = 3;
  bool created = false;

  for (int i = 0; i < count && n >= 3; ++i) {
    if (!(mask & (1u << i))) continue;
    float dist[kMaxClipVertices];
    for (int j = 0; j < n; ++j) dist[j] = plane_distance(planes, i, src + j * stride);

    // A vertex on the plane is kept and makes no new vertex, so no edge gets
    // a zero-length twin. A full buffer drops further vertices: the polygon
    // stays inside every plane, only a sliver of it is lost.
    int m = 0;
    for (int j = 0; j < n; ++j) {
      const int k = j + 1 == n ? 0 : j + 1;
      const float* cur = src + j * stride;
      const float* next = src + k * stride;
      if (inside(dist[j]) && m < kMaxClipVertices) {
        std::memcpy(dst + m++ * stride, cur, sizeof(float) * stride);
      }
      if (m == kMaxClipVertices) continue;
      if (dist[j] > 0 && !inside(dist[k])) {
        intersect(cur, dist[j], next, dist[k], stride, dst + m * stride);
        place_on_plane(dst + m++ * stride, planes, i);
        created = true;
      } else if (!inside(dist[j]) && dist[k] > 0) {
        intersect(next, dist[k], cur, dist[j], stride, dst + m * stride);
        place_on_plane(dst + m++ * stride, planes, i);
        created = true;
      }
    }
    std::swap(src, dst);
    n = m;
  }
  if (n < 3) return 0;

  if (created) {
    for (int j = 0; j < n; ++j) {
      float* pos = src + j * stride;
      settle(pos, planes, settle_bits);
      // Overflow in a huge primitive, or a NaN plane, leaves nothing drawable.
      if (!is_finite_position(pos)) return 0;
    }
  }
  std::memcpy(out, src, sizeof(float) * stride * n);
  return n;
}

bool clip_line(const float* a, const float* b, int stride, const ClipPlanes& planes, uint32_t mask,
               float* out_a, float* out_b) {
  if (stride < 4 || stride > kMaxClipStride) return false;
  if (!is_finite_position(a) || !is_finite_position(b)) return false;
  const int count = plane_count(planes);
  mask &= (1u << count) - 1;
  const float* const in[2] = {a, b};
  const uint32_t settle_bits = planes_to_settle(in, 2, planes, mask);

  float ends[2][kMaxClipStride];
  std::memcpy(ends[0], a, sizeof(float) * stride);
  std::memcpy(ends[1], b, sizeof(float) * stride);
  bool moved[2] = {false, false};
  float scratch[kMaxClipStride];

  for (int i = 0; i < count; ++i) {
    if (!(mask & (1u << i))) continue;
    const float d[2] = {plane_distance(planes, i, ends[0]), plane_distance(planes, i, ends[1])};
    if (!inside(d[0]) && !inside(d[1])) return false;
    for (int e = 0; e < 2; ++e) {
      if (inside(d[e])) continue;
      const int keep = 1 - e;
      // An end on the plane is the whole remaining segment (a point), as a
      // vertex on the plane counts as inside.
      if (d[keep] > 0) {
        intersect(ends[keep], d[keep], ends[e], d[e], stride, scratch);
        place_on_plane(scratch, planes, i);
        std::memcpy(ends[e], scratch, sizeof(float) * stride);
      } else {
        std::memcpy(ends[e], ends[keep], sizeof(float) * stride);
      }
      moved[e] = true;
    }
  }

  for (int e = 0; e < 2; ++e) {
    if (!moved[e]) continue;
    settle(ends[e], planes, settle_bits);
    if (!is_finite_position(ends[e])) return false;
  }
  std::memcpy(out_a, ends[0], sizeof(float) * stride);
  std::memcpy(out_b, ends[1], sizeof(float) * stride);
  return true;
}

}  // namespace tessera::detail
