// SIMD triangle setup (setup_simd.hpp), compiled for every target through
// foreach_target. Each float operation is the one setup_triangle does, in
// the same order, so both give identical bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "setup/setup_simd.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include <algorithm>

#include "setup/setup_simd.hpp"
#include "tessera/shader_features.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

TESSERA_KERNEL_ALIGN void SetupTriangles(const SetupGroup& g, const SetupParams& params, std::byte* out, size_t record_bytes,
                    SetupResult* results) {
  const hn::CappedTag<float, kSetupGroup> d;
  const hn::RebindToSigned<decltype(d)> di;
  constexpr size_t N = hn::MaxLanes(d);
  const ViewportTransform& vt = params.viewport;
  const uint32_t nvary = params.varying_count;
  for (uint32_t base = 0; base < g.count; base += uint32_t(N)) {
    const uint32_t n = std::min<uint32_t>(uint32_t(N), g.count - base);
    HWY_ALIGN int32_t slot[3][N];
    for (size_t i = 0; i < N; ++i)
      for (int k = 0; k < 3; ++k) slot[k][i] = int32_t(g.slots[base + std::min<uint32_t>(uint32_t(i), n - 1)][k]);

    // Divide, viewport and snap, vertex by vertex: x * (1 / w) * scale + offset.
    hn::Vec<decltype(di)> idx[3], X[3], Y[3];
    hn::Vec<decltype(d)> zw[3], iw[3];
    for (int k = 0; k < 3; ++k) {
      idx[k] = hn::Load(di, slot[k]);
      const auto x = hn::GatherIndex(d, g.vertices + 0 * g.stride, idx[k]);
      const auto y = hn::GatherIndex(d, g.vertices + 1 * g.stride, idx[k]);
      const auto z = hn::GatherIndex(d, g.vertices + 2 * g.stride, idx[k]);
      const auto w = hn::GatherIndex(d, g.vertices + 3 * g.stride, idx[k]);
      const auto inv_w = hn::Div(hn::Set(d, 1.0f), w);
      const auto xw = hn::Add(hn::Mul(hn::Mul(x, inv_w), hn::Set(d, vt.scale_x)), hn::Set(d, vt.offset_x));
      const auto yw = hn::Add(hn::Mul(hn::Mul(y, inv_w), hn::Set(d, vt.scale_y)), hn::Set(d, vt.offset_y));
      zw[k] = hn::Add(hn::Mul(hn::Mul(z, inv_w), hn::Set(d, vt.scale_z)), hn::Set(d, vt.offset_z));
      const auto scale = hn::Set(d, float(kSubpixelScale)), half = hn::Set(d, 0.5f);
      X[k] = hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(xw, scale), half)));
      Y[k] = hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(yw, scale), half)));
      iw[k] = inv_w;
    }

    // Edges and bounds. Triangles whose vertices lie within 2^14 sub-pixels
    // (64 pixels) of vertex 0 on both axes, nearly all of a dense mesh's,
    // take them on lanes in 32 bits, where 2 * area stays under 2^29; the
    // others, and the 64-bit constants C of all, go through scalar code.
    // Integer results are exact either way, so the bytes are setup_edges'.
    const auto dx1 = hn::Sub(X[1], X[0]), dy1 = hn::Sub(Y[1], Y[0]);
    const auto dx2 = hn::Sub(X[2], X[0]), dy2 = hn::Sub(Y[2], Y[0]);
    const auto limit = hn::Set(di, 1 << 14);
    const auto small = hn::And(hn::And(hn::Lt(hn::Abs(dx1), limit), hn::Lt(hn::Abs(dy1), limit)),
                               hn::And(hn::Lt(hn::Abs(dx2), limit), hn::Lt(hn::Abs(dy2), limit)));
    const auto area_signed = hn::Sub(hn::Mul(dx1, dy2), hn::Mul(dx2, dy1));
    const auto zero = hn::Zero(di);
    const auto swap_i = hn::Lt(area_signed, zero);  // negative: counter-clockwise in GL's (y-up) terms
    const auto ccw = swap_i;
    const auto front = params.front_face == FrontFace::kCounterClockwise ? ccw : hn::Not(ccw);
    const auto no = hn::Lt(zero, zero);
    const auto face_culled = params.cull == Cull::kBack    ? hn::Not(front)
                             : params.cull == Cull::kFront ? front
                                                           : no;
    // Vertices in the order that makes the area positive.
    const auto x1 = hn::IfThenElse(swap_i, X[2], X[1]), x2 = hn::IfThenElse(swap_i, X[1], X[2]);
    const auto y1 = hn::IfThenElse(swap_i, Y[2], Y[1]), y2 = hn::IfThenElse(swap_i, Y[1], Y[2]);
    const auto area2 = hn::Abs(area_signed);
    // Pixel bounds: ceil((min - hi) / 256) and floor((max - lo) / 256) + 1,
    // with lo = hi = 128 (the centre) for one sample (triangle_setup.cpp).
    const auto min_x = hn::Min(hn::Min(X[0], X[1]), X[2]), max_x = hn::Max(hn::Max(X[0], X[1]), X[2]);
    const auto min_y = hn::Min(hn::Min(Y[0], Y[1]), Y[2]), max_y = hn::Max(hn::Max(Y[0], Y[1]), Y[2]);
    const auto round_up = hn::Set(di, int32_t(kSubpixelScale - 1) - params.sample_hi), lo = hn::Set(di, params.sample_lo);
    const auto px0 = hn::ShiftRight<kSubpixelBits>(hn::Add(min_x, round_up));
    const auto py0 = hn::ShiftRight<kSubpixelBits>(hn::Add(min_y, round_up));
    const auto px1 = hn::Add(hn::ShiftRight<kSubpixelBits>(hn::Sub(max_x, lo)), hn::Set(di, 1));
    const auto py1 = hn::Add(hn::ShiftRight<kSubpixelBits>(hn::Sub(max_y, lo)), hn::Set(di, 1));
    const auto sx0 = hn::Set(di, params.scissor.x0), sy0 = hn::Set(di, params.scissor.y0);
    const auto sx1 = hn::Set(di, params.scissor.x1), sy1 = hn::Set(di, params.scissor.y1);
    const auto scissored = hn::Or(hn::Or(hn::Lt(px0, sx0), hn::Lt(py0, sy0)), hn::Or(hn::Gt(px1, sx1), hn::Gt(py1, sy1)));
    const auto cx0 = hn::Max(px0, sx0), cy0 = hn::Max(py0, sy0), cx1 = hn::Min(px1, sx1), cy1 = hn::Min(py1, sy1);
    const auto outside = hn::Or(hn::Not(hn::Lt(cx0, cx1)), hn::Not(hn::Lt(cy0, cy1)));
    // Edge i from vertex i to i + 1: A = y_i - y_j, B = x_j - x_i; top or
    // left where A > 0, or A == 0 and B > 0.
    const hn::Vec<decltype(di)> ex[3] = {X[0], x1, x2}, ey[3] = {Y[0], y1, y2};
    hn::Vec<decltype(di)> ea[3], eb[3];
    auto flags = hn::Or(hn::IfThenElseZero(front, hn::Set(di, int32_t(kTriangleFrontFacing))),
                        hn::IfThenElseZero(scissored, hn::Set(di, int32_t(kTriangleScissored))));
    for (int e = 0; e < 3; ++e) {
      const int j = (e + 1) % 3;
      ea[e] = hn::Sub(ey[e], ey[j]);
      eb[e] = hn::Sub(ex[j], ex[e]);
      const auto top_left = hn::Or(hn::Gt(ea[e], zero), hn::And(hn::Eq(ea[e], zero), hn::Gt(eb[e], zero)));
      flags = hn::Or(flags, hn::IfThenElseZero(top_left, hn::Set(di, int32_t(kTriangleTopLeftEdge0 << e))));
    }
    // Exact barycentrics need 2 * area + (768 + sample span) * (|A| + |B|)
    // < 2^31 for edges 0 and 2 (contract.hpp; the span is under 256): always
    // so here, where 2 * area < 2^29 and |A|, |B| < 2^15.
    flags = hn::Or(flags, hn::Set(di, int32_t(kTriangleExactBarycentrics)));
    // What each lane's triangle becomes, in setup_edges' order of tests.
    const auto result = hn::IfThenElse(
        hn::Eq(area_signed, zero), hn::Set(di, int32_t(SetupResult::kCulledZeroArea)),
        hn::IfThenElse(face_culled, hn::Set(di, int32_t(SetupResult::kCulledFace)),
                       hn::IfThenElse(outside, hn::Set(di, int32_t(SetupResult::kCulledScissor)),
                                      hn::Set(di, int32_t(SetupResult::kEmitted)))));
    const auto inv_scale = hn::Set(d, 1.0f / float(kSubpixelScale));
    auto to_px = [&](hn::Vec<decltype(di)> v) { return hn::Mul(hn::ConvertTo(d, v), inv_scale); };

    HWY_ALIGN int32_t l_small[N], l_result[N], l_flags[N], l_area[N], l_bounds[4][N], l_a[3][N], l_b[3][N],
        l_x[3][N], l_y[3][N], l_swap[N];
    HWY_ALIGN float l_pos[6][N];
    hn::Store(hn::VecFromMask(di, small), di, l_small);
    hn::Store(result, di, l_result);
    hn::Store(flags, di, l_flags);
    hn::Store(area2, di, l_area);
    hn::Store(cx0, di, l_bounds[0]);
    hn::Store(cy0, di, l_bounds[1]);
    hn::Store(cx1, di, l_bounds[2]);
    hn::Store(cy1, di, l_bounds[3]);
    for (int e = 0; e < 3; ++e) {
      hn::Store(ea[e], di, l_a[e]);
      hn::Store(eb[e], di, l_b[e]);
      hn::Store(ex[e], di, l_x[e]);
      hn::Store(ey[e], di, l_y[e]);
    }
    hn::Store(to_px(X[0]), d, l_pos[0]);
    hn::Store(to_px(Y[0]), d, l_pos[1]);
    hn::Store(to_px(hn::Sub(x1, X[0])), d, l_pos[2]);
    hn::Store(to_px(hn::Sub(y1, Y[0])), d, l_pos[3]);
    hn::Store(to_px(hn::Sub(x2, X[0])), d, l_pos[4]);
    hn::Store(to_px(hn::Sub(y2, Y[0])), d, l_pos[5]);
    hn::Store(hn::VecFromMask(di, swap_i), di, l_swap);

    for (size_t i = 0; i < n; ++i) {
      auto* tri = reinterpret_cast<TriangleSetup*>(out + (base + i) * record_bytes);
      if (!l_small[i]) {
        HWY_ALIGN int32_t xs[3][N], ys[3][N];
        for (int k = 0; k < 3; ++k) {
          hn::Store(X[k], di, xs[k]);
          hn::Store(Y[k], di, ys[k]);
        }
        const int32_t x3[3] = {xs[0][i], xs[1][i], xs[2][i]}, y3[3] = {ys[0][i], ys[1][i], ys[2][i]};
        bool swapped = false;
        results[base + i] = setup_edges(x3, y3, params, true, tri, &swapped);
        l_swap[i] = swapped ? -1 : 0;
        continue;
      }
      results[base + i] = SetupResult(l_result[i]);
      if (results[base + i] != SetupResult::kEmitted) continue;
      for (int e = 0; e < 3; ++e) {
        const int32_t a = l_a[e][i], b = l_b[e][i];
        const bool top_left = (l_flags[i] & int32_t(kTriangleTopLeftEdge0 << e)) != 0;
        tri->edge_a[e] = a;
        tri->edge_b[e] = b;
        tri->edge_c[e] = -(int64_t(a) * l_x[e][i] + int64_t(b) * l_y[e][i]) - (top_left ? 0 : 1);
      }
      tri->min_x = l_bounds[0][i];
      tri->min_y = l_bounds[1][i];
      tri->max_x = l_bounds[2][i];
      tri->max_y = l_bounds[3][i];
      tri->x0 = l_pos[0][i];
      tri->y0 = l_pos[1][i];
      tri->dx1 = l_pos[2][i];
      tri->dy1 = l_pos[3][i];
      tri->dx2 = l_pos[4][i];
      tri->dy2 = l_pos[5][i];
      tri->inv_area2 = float(1.0 / double(l_area[i]));
      tri->flags = uint32_t(l_flags[i]);
      tri->varying_count = nvary;
    }
    const auto swap = hn::RebindMask(d, hn::MaskFromVec(hn::Load(di, l_swap)));

    // Interpolants: f0 at vertex 0, and the differences to vertices 1 and 2
    // in the swapped order where the area was negative.
    HWY_ALIGN float f0[N], d1[N], d2[N];
    auto write = [&](const hn::Vec<decltype(d)>& a, const hn::Vec<decltype(d)>& b, const hn::Vec<decltype(d)>& c,
                     size_t offset) {
      const auto v1 = hn::IfThenElse(swap, c, b), v2 = hn::IfThenElse(swap, b, c);
      hn::Store(a, d, f0);
      hn::Store(hn::Sub(v1, a), d, d1);
      hn::Store(hn::Sub(v2, a), d, d2);
      for (size_t i = 0; i < n; ++i) {
        if (results[base + i] != SetupResult::kEmitted) continue;
        auto* dst = reinterpret_cast<Interpolant*>(out + (base + i) * record_bytes + offset);
        *dst = Interpolant{f0[i], d1[i], d2[i]};
      }
    };
    write(zw[0], zw[1], zw[2], offsetof(TriangleSetup, z));
    const auto iw0 = iw[0], iw1 = iw[1], iw2 = iw[2];
    if (params.affine) {
      const auto one = hn::Set(d, 1.0f);
      write(one, one, one, offsetof(TriangleSetup, inv_w));
    } else {
      write(iw0, iw1, iw2, offsetof(TriangleSetup, inv_w));
    }
    for (uint32_t k = 0; k < nvary; ++k) {
      const float* comp = g.vertices + (4 + k) * g.stride;
      auto v0 = hn::GatherIndex(d, comp, idx[0]);
      auto v1 = hn::GatherIndex(d, comp, idx[1]);
      auto v2 = hn::GatherIndex(d, comp, idx[2]);
      const size_t offset = sizeof(TriangleSetup) + k * sizeof(Interpolant);
      const Interp mode =
          params.affine && params.interp[k] != Interp::kFlat ? Interp::kNoPerspective : params.interp[k];
      switch (mode) {
        case Interp::kFlat:
          write(v0, v0, v0, offset);
          break;
        case Interp::kNoPerspective:
          write(v0, v1, v2, offset);
          break;
        case Interp::kSmooth:
        case Interp::kCentroid:
          write(hn::Mul(v0, iw0), hn::Mul(v1, iw1), hn::Mul(v2, iw2), offset);
          break;
      }
    }
  }
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

SetupGroupFn setup_group_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return &N_AVX3::SetupTriangles;
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return &N_AVX2::SetupTriangles;
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return &N_SSE4::SetupTriangles;
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return &N_SSSE3::SetupTriangles;
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return &N_NEON::SetupTriangles;
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return &N_EMU128::SetupTriangles;
#endif
    default: return nullptr;
  }
}

}  // namespace tessera::detail
#endif
