// Triangle setup: snapping, edge functions with the top-left rule, bounds,
// and interpolation planes (see triangle_setup.hpp).
#include "setup/triangle_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace tessera::detail {

namespace {

int32_t snap(float v) {
  // Exact in float inside the guard band: v * 256 is exact, and below 2^23
  // floats are spaced at most 0.5 apart, so the + 0.5 does not round.
  return int32_t(std::floor(v * float(kSubpixelScale) + 0.5f));
}

// Floor division for a positive divisor.
int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

WinVertex to_window(const float* pos, const ViewportTransform& vt, const float* varyings) {
  WinVertex w;
  w.inv_w = 1.0f / pos[3];
  w.x = pos[0] * w.inv_w * vt.scale_x + vt.offset_x;
  w.y = pos[1] * w.inv_w * vt.scale_y + vt.offset_y;
  w.z = pos[2] * w.inv_w * vt.scale_z + vt.offset_z;
  w.varyings = varyings;
  return w;
}

namespace {

// Twice the signed area in (1/256 px)^2 of snapped positions; positive is
// clockwise on screen (y points down), so OpenGL's counter-clockwise (in
// its y-up window space) is negative here.
int64_t signed_area2(const int32_t xs[3], const int32_t ys[3]) {
  return int64_t(xs[1] - xs[0]) * (ys[2] - ys[0]) - int64_t(xs[2] - xs[0]) * (ys[1] - ys[0]);
}

bool is_front(int64_t area2, FrontFace front_face) {
  bool ccw = area2 < 0;
  return front_face == FrontFace::kCounterClockwise ? ccw : !ccw;
}

bool face_culled(bool front, Cull cull) {
  return (cull == Cull::kBack && !front) || (cull == Cull::kFront && front);
}

}  // namespace

SetupResult cull_triangle(const WinVertex v[3], const SetupParams& params, bool* front) {
  int32_t xs[3], ys[3];
  for (int i = 0; i < 3; ++i) {
    xs[i] = snap(v[i].x);
    ys[i] = snap(v[i].y);
  }
  int64_t area2 = signed_area2(xs, ys);
  if (area2 == 0) return SetupResult::kCulledZeroArea;
  const bool is_front_face = is_front(area2, params.front_face);
  if (front != nullptr) *front = is_front_face;
  return face_culled(is_front_face, params.cull) ? SetupResult::kCulledFace : SetupResult::kEmitted;
}

SetupResult setup_edges(const int32_t xs[3], const int32_t ys[3], const SetupParams& params, bool cull,
                        TriangleSetup* out, bool* swapped) {
  int64_t area2 = signed_area2(xs, ys);
  if (area2 == 0) return SetupResult::kCulledZeroArea;
  const bool front = is_front(area2, params.front_face);
  if (cull && face_culled(front, params.cull)) return SetupResult::kCulledFace;

  // Order the vertices so that the area is positive; vertex 0 stays the
  // provoking vertex and the reference point of the interpolants.
  int order[3] = {0, 1, 2};
  *swapped = area2 < 0;
  if (area2 < 0) {
    std::swap(order[1], order[2]);
    area2 = -area2;
  }
  int32_t x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    x[i] = xs[order[i]];
    y[i] = ys[order[i]];
  }

  // Bounds: pixel px is a candidate when one of its samples, px * 256 plus
  // an offset in [sample_lo, sample_hi] (the centre, 128, with one sample),
  // may lie in [min x, max x]; then clipped to the scissor.
  int32_t min_x = std::min({x[0], x[1], x[2]}), max_x = std::max({x[0], x[1], x[2]});
  int32_t min_y = std::min({y[0], y[1], y[2]}), max_y = std::max({y[0], y[1], y[2]});
  const int64_t lo = params.sample_lo, hi = params.sample_hi;
  int64_t px0 = -floor_div(-(int64_t(min_x) - hi), kSubpixelScale);
  int64_t px1 = floor_div(int64_t(max_x) - lo, kSubpixelScale) + 1;
  int64_t py0 = -floor_div(-(int64_t(min_y) - hi), kSubpixelScale);
  int64_t py1 = floor_div(int64_t(max_y) - lo, kSubpixelScale) + 1;
  const bool scissored = px0 < params.scissor.x0 || py0 < params.scissor.y0 || px1 > params.scissor.x1 ||
                         py1 > params.scissor.y1;
  px0 = std::max<int64_t>(px0, params.scissor.x0);
  py0 = std::max<int64_t>(py0, params.scissor.y0);
  px1 = std::min<int64_t>(px1, params.scissor.x1);
  py1 = std::min<int64_t>(py1, params.scissor.y1);
  if (px0 >= px1 || py0 >= py1) return SetupResult::kCulledScissor;

  // Edge i runs from vertex i to vertex i + 1: E(X, Y) = A X + B Y + C with
  // A = y_i - y_j, B = x_j - x_i, positive inside. Top-left edges (D3D's rule
  // in y-down space: dy < 0, or dy == 0 and dx > 0) include E == 0; the others
  // need E >= 1, folded into C so the test is E >= 0 everywhere.
  uint32_t flags = (front ? kTriangleFrontFacing : 0) | (scissored ? kTriangleScissored : 0);
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3;
    int32_t a = y[i] - y[j];
    int32_t b = x[j] - x[i];
    int32_t dy = -a, dx = b;
    bool top_left = dy < 0 || (dy == 0 && dx > 0);
    out->edge_a[i] = a;
    out->edge_b[i] = b;
    out->edge_c[i] = -(int64_t(a) * x[i] + int64_t(b) * y[i]) - (top_left ? 0 : 1);
    if (top_left) flags |= kTriangleTopLeftEdge0 << i;
  }
  // Exact barycentrics when the edge values of every block touching the
  // triangle fit 32 bits (contract.hpp), at every sample of the block.
  const int64_t kSpan = 3 * kSubpixelScale + (hi - lo);
  const int64_t limit = int64_t(1) << 31;
  auto edge_span = [&](int e) {
    return kSpan * (std::abs(int64_t(out->edge_a[e])) + std::abs(int64_t(out->edge_b[e])));
  };
  if (area2 + edge_span(0) < limit && area2 + edge_span(2) < limit) flags |= kTriangleExactBarycentrics;
  out->min_x = int32_t(px0);
  out->min_y = int32_t(py0);
  out->max_x = int32_t(px1);
  out->max_y = int32_t(py1);

  out->x0 = float(x[0]) / kSubpixelScale;
  out->y0 = float(y[0]) / kSubpixelScale;
  out->dx1 = float(x[1] - x[0]) / kSubpixelScale;
  out->dy1 = float(y[1] - y[0]) / kSubpixelScale;
  out->dx2 = float(x[2] - x[0]) / kSubpixelScale;
  out->dy2 = float(y[2] - y[0]) / kSubpixelScale;
  out->inv_area2 = float(1.0 / double(area2));
  out->flags = flags;
  out->varying_count = params.varying_count;
  return SetupResult::kEmitted;
}

void setup_interpolants(const WinVertex v_in[3], bool swapped, const SetupParams& params,
                        const float* provoking, TriangleSetup* out) {
  const WinVertex* v[3] = {&v_in[0], &v_in[swapped ? 2 : 1], &v_in[swapped ? 1 : 2]};
  // All in float, one rounding per operation, exactly as the SIMD setup
  // (setup_simd.cpp) computes it.
  auto interpolant = [](float f0, float f1, float f2) { return Interpolant{f0, f1 - f0, f2 - f0}; };
  out->z = interpolant(v[0]->z, v[1]->z, v[2]->z);
  out->inv_w = params.affine ? Interpolant{1.0f, 0.0f, 0.0f} : interpolant(v[0]->inv_w, v[1]->inv_w, v[2]->inv_w);
  Interpolant* values = reinterpret_cast<Interpolant*>(out + 1);
  if (provoking == nullptr) provoking = v_in[0].varyings;
  for (uint32_t k = 0; k < params.varying_count; ++k) {
    const Interp mode = params.affine && params.interp[k] != Interp::kFlat ? Interp::kNoPerspective : params.interp[k];
    switch (mode) {
      case Interp::kFlat:
        values[k] = Interpolant{provoking[k], 0, 0};
        break;
      case Interp::kNoPerspective:
        values[k] = interpolant(v[0]->varyings[k], v[1]->varyings[k], v[2]->varyings[k]);
        break;
      case Interp::kSmooth:
      case Interp::kCentroid:
        values[k] = interpolant(v[0]->varyings[k] * v[0]->inv_w, v[1]->varyings[k] * v[1]->inv_w,
                                v[2]->varyings[k] * v[2]->inv_w);
        break;
    }
  }
}

int32_t snap_coordinate(float v) { return snap(v); }

SetupResult setup_triangle(const WinVertex v_in[3], const SetupParams& params, bool cull,
                           const float* provoking, TriangleSetup* out) {
  int32_t xs[3], ys[3];
  for (int i = 0; i < 3; ++i) {
    xs[i] = snap(v_in[i].x);
    ys[i] = snap(v_in[i].y);
  }
  bool swapped = false;
  const SetupResult r = setup_edges(xs, ys, params, cull, out, &swapped);
  if (r == SetupResult::kEmitted) setup_interpolants(v_in, swapped, params, provoking, out);
  return r;
}


void line_quad(const WinVertex& a, const WinVertex& b, WinVertex tris[6]) {
  float dx = b.x - a.x, dy = b.y - a.y;
  bool x_major = std::fabs(dx) >= std::fabs(dy);
  float ox = x_major ? 0.0f : 0.5f, oy = x_major ? 0.5f : 0.0f;
  WinVertex a0 = a, a1 = a, b0 = b, b1 = b;
  a0.x -= ox, a0.y -= oy, a1.x += ox, a1.y += oy;
  b0.x -= ox, b0.y -= oy, b1.x += ox, b1.y += oy;
  // Both triangles start at an `a` corner so a's flat varyings provoke.
  tris[0] = a0, tris[1] = b0, tris[2] = b1;
  tris[3] = a0, tris[4] = b1, tris[5] = a1;
}

void point_quad(const WinVertex& p, float size, WinVertex tris[6]) {
  float h = size * 0.5f;
  WinVertex c[4] = {p, p, p, p};
  c[0].x -= h, c[0].y -= h;
  c[1].x += h, c[1].y -= h;
  c[2].x += h, c[2].y += h;
  c[3].x -= h, c[3].y += h;
  tris[0] = c[0], tris[1] = c[1], tris[2] = c[2];
  tris[3] = c[0], tris[4] = c[2], tris[5] = c[3];
}

double depth_bias_offset(const TriangleSetup& tri, const DepthBias& bias, uint32_t unorm_bits) {
  const double det = double(tri.dx1) * tri.dy2 - double(tri.dx2) * tri.dy1;
  const double dzdx = (double(tri.z.d1) * tri.dy2 - double(tri.z.d2) * tri.dy1) / det;
  const double dzdy = (double(tri.z.d2) * tri.dx1 - double(tri.z.d1) * tri.dx2) / det;
  const double m = std::max(std::fabs(dzdx), std::fabs(dzdy));
  double r = std::ldexp(1.0, -int(unorm_bits));
  if (unorm_bits == 0) {
    const double z0 = tri.z.f0, z1 = double(tri.z.f0) + tri.z.d1, z2 = double(tri.z.f0) + tri.z.d2;
    const double zmax = std::max({std::fabs(z0), std::fabs(z1), std::fabs(z2)});
    int e = 0;
    std::frexp(zmax, &e);  // zmax = f * 2^e, f in [0.5, 1): IEEE exponent e - 1
    r = zmax > 0 ? std::ldexp(1.0, e - 1 - 23) : std::ldexp(1.0, -149);
  }
  double o = double(bias.slope) * m + double(bias.constant) * r;
  if (bias.clamp > 0) o = std::min(o, double(bias.clamp));
  if (bias.clamp < 0) o = std::max(o, double(bias.clamp));
  return o;
}

void apply_depth_bias(TriangleSetup* tri, const DepthBias& bias, uint32_t unorm_bits) {
  tri->z.f0 = float(double(tri->z.f0) + depth_bias_offset(*tri, bias, unorm_bits));
}

}  // namespace tessera::detail
