// SIMD triangle setup (setup_simd.hpp), compiled for every target through
// foreach_target. Each float operation is the one setup_triangle does, in
// the same order, so both give identical bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "setup/setup_simd.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include <algorithm>

#include "setup/setup_simd.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void SetupTriangles(const SetupGroup& g, const SetupParams& params, std::byte* out, size_t record_bytes,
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
    HWY_ALIGN int32_t xs[3][N], ys[3][N];
    HWY_ALIGN float zw[3][N], iw[3][N];
    hn::Vec<decltype(di)> idx[3];
    for (int k = 0; k < 3; ++k) {
      idx[k] = hn::Load(di, slot[k]);
      const auto x = hn::GatherIndex(d, g.vertices + 0 * g.stride, idx[k]);
      const auto y = hn::GatherIndex(d, g.vertices + 1 * g.stride, idx[k]);
      const auto z = hn::GatherIndex(d, g.vertices + 2 * g.stride, idx[k]);
      const auto w = hn::GatherIndex(d, g.vertices + 3 * g.stride, idx[k]);
      const auto inv_w = hn::Div(hn::Set(d, 1.0f), w);
      const auto xw = hn::Add(hn::Mul(hn::Mul(x, inv_w), hn::Set(d, vt.scale_x)), hn::Set(d, vt.offset_x));
      const auto yw = hn::Add(hn::Mul(hn::Mul(y, inv_w), hn::Set(d, vt.scale_y)), hn::Set(d, vt.offset_y));
      const auto zwin = hn::Add(hn::Mul(hn::Mul(z, inv_w), hn::Set(d, vt.scale_z)), hn::Set(d, vt.offset_z));
      const auto scale = hn::Set(d, float(kSubpixelScale)), half = hn::Set(d, 0.5f);
      hn::Store(hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(xw, scale), half))), di, xs[k]);
      hn::Store(hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(yw, scale), half))), di, ys[k]);
      hn::Store(zwin, d, zw[k]);
      hn::Store(inv_w, d, iw[k]);
    }

    // Edges and bounds per lane, by the scalar code.
    HWY_ALIGN int32_t swap_lane[N];
    for (size_t i = 0; i < N; ++i) {
      swap_lane[i] = 0;
      if (i >= n) continue;
      auto* tri = reinterpret_cast<TriangleSetup*>(out + (base + i) * record_bytes);
      const int32_t x3[3] = {xs[0][i], xs[1][i], xs[2][i]}, y3[3] = {ys[0][i], ys[1][i], ys[2][i]};
      bool swapped = false;
      results[base + i] = setup_edges(x3, y3, params, true, tri, &swapped);
      swap_lane[i] = swapped ? -1 : 0;
    }
    const auto swap = hn::RebindMask(d, hn::MaskFromVec(hn::Load(di, swap_lane)));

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
    write(hn::Load(d, zw[0]), hn::Load(d, zw[1]), hn::Load(d, zw[2]), offsetof(TriangleSetup, z));
    const auto iw0 = hn::Load(d, iw[0]), iw1 = hn::Load(d, iw[1]), iw2 = hn::Load(d, iw[2]);
    write(iw0, iw1, iw2, offsetof(TriangleSetup, inv_w));
    for (uint32_t k = 0; k < nvary; ++k) {
      const float* comp = g.vertices + (4 + k) * g.stride;
      auto v0 = hn::GatherIndex(d, comp, idx[0]);
      auto v1 = hn::GatherIndex(d, comp, idx[1]);
      auto v2 = hn::GatherIndex(d, comp, idx[2]);
      const size_t offset = sizeof(TriangleSetup) + k * sizeof(Interpolant);
      switch (params.interp[k]) {
        case Interp::kFlat:
          write(v0, v0, v0, offset);
          break;
        case Interp::kNoPerspective:
          write(v0, v1, v2, offset);
          break;
        case Interp::kSmooth:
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
