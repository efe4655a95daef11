// The fragment kernel (stages 9 to 12 for one triangle in one tile):
// run_fragment interpolates depth and varyings over the blocks the
// rasterizer found covered, tests depth and stencil early where the shader
// allows, runs the shader's fragment function on 2 x 2 quads, tests late
// where it must, and hands the colour to the output merger
// (output_merge-inl.hpp). Compiled with the shader, once per SIMD target;
// the back end (src/device) calls it through the kernel table.

#if defined(TESSERA_DETAIL_FRAGMENT_KERNEL_INL_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_DETAIL_FRAGMENT_KERNEL_INL_HPP_TARGET_
#undef TESSERA_DETAIL_FRAGMENT_KERNEL_INL_HPP_TARGET_
#else
#define TESSERA_DETAIL_FRAGMENT_KERNEL_INL_HPP_TARGET_
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/output_merge-inl.hpp"
#include "tessera/detail/shader_reflection.hpp"
#include "tessera/detail/texel_ops.hpp"
#include "tessera/shader_builtins.hpp"
#include "tessera/shader_features.hpp"
#include "tessera/shader_interface.hpp"
#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using tessera::HWY_NAMESPACE::Float;
using tessera::HWY_NAMESPACE::Lanes;
using tessera::HWY_NAMESPACE::Mask;

inline constexpr int32_t kSubpixelStep = 256;  // 8 sub-pixel bits (src/setup)

// Per-lane pixel centres of the block layout (contract.hpp) and the
// coverage bit of each lane.
struct BlockLanes {
  alignas(64) static constexpr float x[16] = {0.5f, 1.5f, 0.5f, 1.5f, 2.5f, 3.5f, 2.5f, 3.5f,
                                              0.5f, 1.5f, 0.5f, 1.5f, 2.5f, 3.5f, 2.5f, 3.5f};
  alignas(64) static constexpr float y[16] = {0.5f, 0.5f, 1.5f, 1.5f, 0.5f, 0.5f, 1.5f, 1.5f,
                                              2.5f, 2.5f, 3.5f, 3.5f, 2.5f, 2.5f, 3.5f, 3.5f};
  alignas(64) static constexpr int32_t ix[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
  alignas(64) static constexpr int32_t iy[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};
  alignas(64) static constexpr int32_t bit[16] = {1 << 0,  1 << 1,  1 << 2,  1 << 3,
                                                  1 << 4,  1 << 5,  1 << 6,  1 << 7,
                                                  1 << 8,  1 << 9,  1 << 10, 1 << 11,
                                                  1 << 12, 1 << 13, 1 << 14, 1 << 15};
};

// Fragment kernel: for each block a triangle covers in a tile, N lanes per
// step: interpolate depth, test early where the shader allows, interpolate
// the varyings (smooth ones as (v/w) / (1/w)), shade, test late where it
// must, write depth and colour under the live mask.
//
// Every interpolant k is c0 + c1 * P + c2 * Q per lane: with exact
// barycentrics (contract.hpp) c0 = f0, (c1, c2) = (d1, d2) and (P, Q) the
// barycentrics of vertices 1 and 2 from the integer edge values; otherwise
// c0 is the plane's value (in double) at the origin of the 128 x 128 pixel
// region holding the block, (c1, c2) its slopes and (P, Q) the lane's
// pixel-centre offset in that region: under 128 pixels, so float steps
// lose little on triangles large enough to take this path, and the regions
// do not depend on the tile size, so neither do the bits.
// Flattened: every call the shader and the shading language make is
// inlined, however large the kernel grows (blend_color stays a call).
// Sanitizer builds skip it: it is for speed, and instrumented, it
// multiplies their compile time.
//
// kFixedFunction: the kernel reads the fixed-function state after shading
// (blending, logic ops, write masks, alpha test, chroma key, stencil, fog,
// depth clamp); without it that state must be off (the device picks the
// kernel per draw), so the common path carries none of its code.
template <class S, ColorLayout CL, DepthLayout DL, bool kFixedFunction>
TESSERA_KERNEL_FLATTEN TESSERA_KERNEL_ALIGN void run_fragment(const FragmentJob& job) {
  using T = ShaderTypes<S, Lanes>;
  using tessera::HWY_NAMESPACE::FragmentIn;
  using tessera::HWY_NAMESPACE::Vec4;
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  constexpr size_t N = hn::MaxLanes(d);
  static_assert(16 % N == 0, "a block is a whole number of steps");
  using lanes = BlockLanes;
  constexpr ShaderFeatures features = features_of<S>();
  constexpr bool kLateDepth = features.writes_depth;
  constexpr bool kLateWrite = features.writes_depth || features.discards || features.writes_sample_mask;

  const TriangleSetup& tri = *job.tri;
  const FragmentState& st = *job.state;
  TileBuffers& tile = *job.tile;
  const auto& uniforms = *reinterpret_cast<const typename T::Uniforms*>(job.uniforms);
  const bool bary = (tri.flags & kTriangleExactBarycentrics) != 0;
  const uint32_t count = 2 + tri.varying_count;  // z, 1/w, then the varyings
  // The fog factor (types.hpp) at distance c = w_clip, or window depth zz
  // for the table; unclamped.
  auto fog_factor = [&](Float<Lanes> c, Float<Lanes> zz) {
    const Fog& fog = st.fog;
    if (fog.mode == FogMode::kTable) {
      const auto pos = hn::Mul(zz.v, hn::Set(d, 63.0f));
      const auto i = hn::Min(hn::ConvertTo(di, hn::Floor(pos)), hn::Set(di, 62));
      const auto t = hn::Sub(pos, hn::ConvertTo(d, i));
      const auto a = hn::GatherIndex(d, fog.table.data(), i);
      const auto b = hn::GatherIndex(d, fog.table.data(), hn::Add(i, hn::Set(di, 1)));
      return Float<Lanes>(hn::Add(a, hn::Mul(hn::Sub(b, a), t)));
    }
    if (fog.mode == FogMode::kLinear) return (Float<Lanes>(fog.end) - c) * Float<Lanes>(1.0f / (fog.end - fog.start));
    Float<Lanes> x = Float<Lanes>(fog.density) * c;
    if (fog.mode == FogMode::kExp2) x = x * x;
    return tessera::HWY_NAMESPACE::exp(-x);
  };
  // Per-vertex fog: the factor at each vertex (clamped), over w, as one
  // more perspective-correct interpolant after the varyings.
  const bool fog_vertex = kFixedFunction && st.fog.mode != FogMode::kOff && st.fog.per_vertex;
  Interpolant fog_interp{};
  if (fog_vertex) {
    HWY_ALIGN float vc[hn::MaxLanes(d)] = {}, vz[hn::MaxLanes(d)] = {}, vf[hn::MaxLanes(d)];
    const float iw[3] = {tri.inv_w.f0, tri.inv_w.f0 + tri.inv_w.d1, tri.inv_w.f0 + tri.inv_w.d2};
    const float zv[3] = {tri.z.f0, tri.z.f0 + tri.z.d1, tri.z.f0 + tri.z.d2};
    for (int i = 0; i < 3; ++i) {
      vc[i] = 1.0f / iw[i];
      vz[i] = std::fmin(std::fmax(zv[i], 0.0f), 1.0f);
    }
    auto f = fog_factor(Float<Lanes>(hn::Load(d, vc)), Float<Lanes>(hn::Load(d, vz))).v;
    f = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(f), f), hn::Zero(d)), hn::Set(d, 1.0f));
    hn::Store(f, d, vf);
    const float g0 = vf[0] * iw[0];
    fog_interp = Interpolant{g0, vf[1] * iw[1] - g0, vf[2] * iw[2] - g0};
  }
  const uint32_t interpolants = count + (fog_vertex ? 1 : 0);
  const Interpolant* vin = tri.varyings();
  auto interpolant = [&](uint32_t k) -> const Interpolant& {
    return k == 0 ? tri.z : k == 1 ? tri.inv_w : k < count ? vin[k - 2] : fog_interp;
  };
  float c0[3 + kMaxVaryingComponents], c1[3 + kMaxVaryingComponents], c2[3 + kMaxVaryingComponents];
  double slope_x[3 + kMaxVaryingComponents], slope_y[3 + kMaxVaryingComponents];
  {
    const double inv_det = bary ? 0.0 : 1.0 / (double(tri.dx1) * tri.dy2 - double(tri.dx2) * tri.dy1);
    for (uint32_t k = 0; k < interpolants; ++k) {
      const Interpolant& f = interpolant(k);
      c0[k] = f.f0;
      if (bary) {
        c1[k] = f.d1;
        c2[k] = f.d2;
      } else {
        slope_x[k] = (double(f.d1) * tri.dy2 - double(f.d2) * tri.dy1) * inv_det;
        slope_y[k] = (double(f.d2) * tri.dx1 - double(f.d1) * tri.dx2) * inv_det;
        c1[k] = float(slope_x[k]);
        c2[k] = float(slope_y[k]);
      }
    }
  }
  // 1/w without slope (no perspective across the triangle): w is one value.
  const bool constant_w = tri.inv_w.d1 == 0.0f && tri.inv_w.d2 == 0.0f;
  const Float<Lanes> w_constant(1.0f / tri.inv_w.f0);
  const bool w_is_one = constant_w && tri.inv_w.f0 == 1.0f;
  // Barycentric steps: edge e's value at a lane is its value at the block's
  // first sample plus A*256*lx + B*256*ly, all within 32 bits (contract.hpp).
  // Only triangles on that path are small enough for the products to fit.
  const int32_t step_a0 = bary ? tri.edge_a[0] * kSubpixelStep : 0;
  const int32_t step_b0 = bary ? tri.edge_b[0] * kSubpixelStep : 0;
  const int32_t step_a2 = bary ? tri.edge_a[2] * kSubpixelStep : 0;
  const int32_t step_b2 = bary ? tri.edge_b[2] * kSubpixelStep : 0;
  const int32_t unbias0 = (tri.flags & (kTriangleTopLeftEdge0 << 0)) ? 0 : 1;
  const int32_t unbias2 = (tri.flags & (kTriangleTopLeftEdge0 << 2)) ? 0 : 1;
  bool blends = false;  // any target blending or masking channels
  if constexpr (kFixedFunction) {
    for (uint32_t t = 0; t < st.color_count; ++t)
      blends = blends || st.blend[t].enable || st.blend[t].write_mask != kWriteAll ||
               st.encoding[t] != TargetEncoding::kNone;
    blends = blends || st.logic_op_enable;
  }
  const bool depth_on = DL != DepthLayout::kNone && st.depth_test;
  // Tests after shading that can drop a fragment: depth is written after them.
  const bool alpha_on = kFixedFunction && st.alpha_test.enable;
  const bool chroma_on = kFixedFunction && st.chroma_key.enable;
  const bool fog_on = kFixedFunction && st.fog.mode != FogMode::kOff;
  // Read once: the tile stores below may alias *job.state as far as the
  // compiler knows, so fields read in the loop would be reloaded.
  const bool depth_clamp = kFixedFunction && st.depth_clamp, blend0 = kFixedFunction && st.blend[0].enable;
  const float z_min = st.z_min, z_max = st.z_max, depth_unorm_max = st.depth_unorm_max;
  // Multisampling (fixed-function kernels only; contract.hpp's TileBuffers):
  // with pixel-rate shading the tests and writes loop over the samples of
  // each lane; with sample shading the whole step runs once per sample.
  const uint32_t samples = kFixedFunction ? tile.samples : 1;
  const bool msaa = kFixedFunction && samples > 1;
  const bool per_sample = msaa && st.sample_shading;
  const bool multi = msaa && !per_sample;  // several samples per shaded lane
  const bool a2c = kFixedFunction && st.alpha_to_coverage;
  const size_t sstride = tile.sample_stride;
  // Each sample's offset from the pixel centre, in pixels (the plane path)
  // and as the change of edges 0 and 2 (the exact path); and the samples in
  // the order centroid interpolation tries them, farthest from the centre
  // first, so that the nearest covered one is taken last.
  float sox[kMaxSamples] = {}, soy[kMaxSamples] = {};
  int32_t sde0[kMaxSamples] = {}, sde2[kMaxSamples] = {};
  uint32_t centroid_order[kMaxSamples] = {};
  if (msaa) {
    const SamplePosition* sp = sample_positions(samples);
    for (uint32_t s = 0; s < samples; ++s) {
      const int32_t ox = sp[s].x - kSubpixelStep / 2, oy = sp[s].y - kSubpixelStep / 2;
      sox[s] = float(ox) / kSubpixelStep;
      soy[s] = float(oy) / kSubpixelStep;
      if (bary) {
        sde0[s] = tri.edge_a[0] * ox + tri.edge_b[0] * oy;
        sde2[s] = tri.edge_a[2] * ox + tri.edge_b[2] * oy;
      }
      centroid_order[s] = s;
    }
    auto dist = [&](uint32_t s) { return sox[s] * sox[s] + soy[s] * soy[s]; };
    for (uint32_t i = 1; i < samples; ++i)  // insertion sort: far first, then higher index first
      for (uint32_t j = i; j > 0; --j) {
        const uint32_t a = centroid_order[j - 1], b = centroid_order[j];
        if (dist(a) > dist(b) || (dist(a) == dist(b) && a > b)) break;
        std::swap(centroid_order[j - 1], centroid_order[j]);
      }
  }
  const uint32_t passes = per_sample ? samples : 1;
  const bool late_write = kLateWrite || alpha_on || chroma_on || a2c;
  // Stencil (D24S8 and D32F_S8) is tested with depth: early, with its writes, when
  // nothing after shading can drop the fragment; else both after shading,
  // where a dropped fragment changes no stencil either.
  const bool stencil_on = kFixedFunction && DL != DepthLayout::kNone && tile.stencil != nullptr && st.stencil.enable;
  const bool early_tests = !kLateDepth && !(stencil_on && late_write);
  const StencilFace& face = (tri.flags & kTriangleFrontFacing) ? st.stencil.front : st.stencil.back;

  const bool depth_write = depth_on && st.depth_write;
  const auto m_less = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, st.depth_less ? -1 : 0)));
  const auto m_equal = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, st.depth_equal ? -1 : 0)));
  const auto m_greater = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, st.depth_greater ? -1 : 0)));
  // The commonest tests as one compare each (the same lanes as the general form).
  const bool depth_less_only = st.depth_less && !st.depth_equal && !st.depth_greater;
  const bool depth_less_equal = st.depth_less && st.depth_equal && !st.depth_greater;
  const Mask<Lanes> front{hn::RebindMask(
      d, hn::MaskFromVec(hn::Set(di, (tri.flags & kTriangleFrontFacing) ? -1 : 0)))};

  uint64_t shaded = 0, rejected = 0, written = 0, alpha_rejected = 0, chroma_rejected = 0, stencil_rejected = 0;
  uint64_t tested = 0, blended = 0;
  int32_t region_x = INT32_MIN, region_y = INT32_MIN;  // plane path: region c0 holds
  for (uint32_t bi = 0; bi < job.block_count; ++bi) {
    const Block blk = job.blocks[bi];
    const size_t block_index = size_t(blk.by) * tile.blocks_x + blk.bx;
    // The block origin in pixels and relative to vertex 0 (both exact).
    const int32_t px = tile.x0 + int32_t(blk.bx) * kBlockSize, py = tile.y0 + int32_t(blk.by) * kBlockSize;
    const float bx = float(px) - tri.x0, by = float(py) - tri.y0;
    constexpr int32_t kRegion = 128;
    const int32_t rx = px & ~(kRegion - 1), ry = py & ~(kRegion - 1);
    const float region_bx = float(px - rx), region_by = float(py - ry);
    if (!bary && (rx != region_x || ry != region_y)) {
      region_x = rx, region_y = ry;
      const double ox = double(rx) - tri.x0, oy = double(ry) - tri.y0;
      for (uint32_t k = 0; k < interpolants; ++k) {
        const Interpolant& f = interpolant(k);
        c0[k] = float(double(f.f0) + slope_x[k] * ox + slope_y[k] * oy);
      }
    }
    int32_t e0_origin = 0, e2_origin = 0;
    if (bary) {
      const int64_t sx = int64_t(px) * kSubpixelStep + kSubpixelStep / 2;
      const int64_t sy = int64_t(py) * kSubpixelStep + kSubpixelStep / 2;
      e0_origin = int32_t(int64_t(tri.edge_a[0]) * sx + int64_t(tri.edge_b[0]) * sy + tri.edge_c[0] + unbias0);
      e2_origin = int32_t(int64_t(tri.edge_a[2]) * sx + int64_t(tri.edge_b[2]) * sy + tri.edge_c[2] + unbias2);
    }
    bool wrote_depth = false;
    uint16_t smask[kMaxSamples] = {};
    if (msaa)
      for (uint32_t s = 0; s < samples; ++s) smask[s] = job.sample_masks[size_t(bi) * samples + s];
    for (size_t step = 0; step < 16; step += N)
    for (uint32_t sample_pass = 0; sample_pass < passes; ++sample_pass) {
      // Sample shading: this pass is sample `sample_pass`, in its own plane.
      const size_t index = block_index * kBlockPixels + step + (per_sample ? sample_pass * sstride : 0);
      const uint16_t pass_mask = per_sample ? smask[sample_pass] : blk.mask;
      auto covered = hn::RebindMask(
          d, hn::TestBit(hn::Set(di, int32_t(pass_mask)), hn::Load(di, lanes::bit + step)));
      if (hn::AllFalse(d, covered)) continue;
      Float<Lanes> lx(hn::Load(d, lanes::x + step)), ly(hn::Load(d, lanes::y + step));
      if (per_sample) lx = lx + sox[sample_pass], ly = ly + soy[sample_pass];
      Float<Lanes> P = lx + region_bx, Q = ly + region_by;
      hn::Vec<decltype(di)> e0, e2;
      if (bary) {
        const auto ix = hn::Load(di, lanes::ix + step), iy = hn::Load(di, lanes::iy + step);
        e0 = hn::Add(hn::Set(di, e0_origin), hn::Add(hn::Mul(hn::Set(di, step_a0), ix), hn::Mul(hn::Set(di, step_b0), iy)));
        e2 = hn::Add(hn::Set(di, e2_origin), hn::Add(hn::Mul(hn::Set(di, step_a2), ix), hn::Mul(hn::Set(di, step_b2), iy)));
        if (per_sample) e0 = hn::Add(e0, hn::Set(di, sde0[sample_pass])), e2 = hn::Add(e2, hn::Set(di, sde2[sample_pass]));
        P = Float<Lanes>(hn::ConvertTo(d, e2)) * tri.inv_area2;  // vertex 1
        Q = Float<Lanes>(hn::ConvertTo(d, e0)) * tri.inv_area2;  // vertex 2
      }
      // Where sample s of a lane lies (pixel-rate multisampling).
      auto sample_pq = [&](uint32_t s, Float<Lanes>& Ps, Float<Lanes>& Qs) {
        if (bary) {
          Ps = Float<Lanes>(hn::ConvertTo(d, hn::Add(e2, hn::Set(di, sde2[s])))) * tri.inv_area2;
          Qs = Float<Lanes>(hn::ConvertTo(d, hn::Add(e0, hn::Set(di, sde0[s])))) * tri.inv_area2;
        } else {
          Ps = P + sox[s];
          Qs = Q + soy[s];
        }
      };
      auto value_at = [&](uint32_t k, Float<Lanes> p, Float<Lanes> q) {
        return Float<Lanes>(c0[k]) + Float<Lanes>(c1[k]) * p + Float<Lanes>(c2[k]) * q;
      };
      auto value = [&](uint32_t k) { return value_at(k, P, Q); };
      // Window depth, clamped to [0, 1] as the depth range requires.
      auto depth_at = [&](Float<Lanes> p, Float<Lanes> q) {
        const Float<Lanes> raw = value_at(0, p, q);
        if (depth_clamp) {
          // Unclipped depth can be anything, NaN included (inf - inf).
          return Float<Lanes>(hn::IfThenElse(hn::IsNaN(raw.v), hn::Set(d, z_max),
                                             hn::Min(hn::Max(raw.v, hn::Set(d, z_min)), hn::Set(d, z_max))));
        }
        return Float<Lanes>(hn::Min(hn::Max(raw.v, hn::Zero(d)), hn::Set(d, 1.0f)));
      };
      const Float<Lanes> z = depth_at(P, Q);
      auto sample_depth = [&](uint32_t s) {
        Float<Lanes> Ps, Qs;
        sample_pq(s, Ps, Qs);
        return depth_at(Ps, Qs);
      };

      auto live = covered;
      // Pixel-rate multisampling: the lanes live in each sample, and their union in `live`.
      hn::Mask<Lanes> slive[kMaxSamples];
      auto union_of_samples = [&] {
        auto u = hn::FirstN(d, 0);
        for (uint32_t s = 0; s < samples; ++s) u = hn::Or(u, slive[s]);
        return u;
      };
      if (multi) {
        for (uint32_t s = 0; s < samples; ++s) {
          slive[s] = hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(smask[s])), hn::Load(di, lanes::bit + step)));
          tested += hn::CountTrue(d, slive[s]);
        }
      } else {
        tested += hn::CountTrue(d, covered);
      }
      hn::Vec<decltype(di)> zq;  // D24: the quantised depth
      // Depth test of zf against the stored depth at `at`.
      auto depth_pass = [&](Float<Lanes> zf, size_t at) {
        if constexpr (DL == DepthLayout::kD32F) {
          auto stored = hn::LoadU(d, tile.depth32 + at);
          if (depth_less_only) return hn::Lt(zf.v, stored);
          if (depth_less_equal) return hn::Le(zf.v, stored);
          return hn::Or(hn::Or(hn::And(hn::Lt(zf.v, stored), m_less),
                               hn::And(hn::Eq(zf.v, stored), m_equal)),
                        hn::And(hn::Gt(zf.v, stored), m_greater));
        } else {
          // 24-bit unsigned values compare correctly as signed 32-bit.
          // d * (2^24 - 1) rounded; the float sum can reach 2^24 at d = 1, so clamp.
          zq = hn::Min(hn::ConvertTo(di, hn::Add(hn::Mul(zf.v, hn::Set(d, depth_unorm_max)), hn::Set(d, 0.5f))),
                       hn::Set(di, int32_t(depth_unorm_max)));
          auto stored = hn::LoadU(di, reinterpret_cast<const int32_t*>(tile.depth24) + at);
          if (depth_less_only) return hn::RebindMask(d, hn::Lt(zq, stored));
          if (depth_less_equal) return hn::RebindMask(d, hn::Not(hn::Gt(zq, stored)));
          auto lt = hn::RebindMask(d, hn::Lt(zq, stored));
          auto eq = hn::RebindMask(d, hn::Eq(zq, stored));
          auto gt = hn::RebindMask(d, hn::Gt(zq, stored));
          return hn::Or(hn::Or(hn::And(lt, m_less), hn::And(eq, m_equal)), hn::And(gt, m_greater));
        }
      };
      // Writes zf (D24: the zq depth_pass last computed) on lanes m at `at`.
      auto write_depth = [&](Float<Lanes> zf, hn::Mask<Lanes> m, size_t at) {
        if constexpr (DL == DepthLayout::kD32F) {
          float* p = tile.depth32 + at;
          hn::StoreU(hn::IfThenElse(m, zf.v, hn::LoadU(d, p)), d, p);
        } else if constexpr (DL == DepthLayout::kD24S8) {
          int32_t* p = reinterpret_cast<int32_t*>(tile.depth24) + at;
          hn::StoreU(hn::IfThenElse(hn::RebindMask(di, m), zq, hn::LoadU(di, p)), di, p);
        }
      };
      // Stencil and depth tests of zf on lanes m at `at`, with their
      // writes: the lanes that pass both.
      auto stencil_depth = [&](Float<Lanes> zf, hn::Mask<Lanes> m, size_t at) {
        HWY_ALIGN int32_t sv[N];
        uint8_t* sp = tile.stencil + at;
        for (size_t i = 0; i < N; ++i) sv[i] = sp[i];
        const auto s = hn::Load(di, sv);
        const auto cmask = hn::Set(di, int32_t(face.compare_mask));
        const auto ref = hn::Set(di, int32_t(face.reference & face.compare_mask));
        const auto stored = hn::And(s, cmask);
        const uint8_t sc = uint8_t(face.compare);  // Vulkan's order: bits less, equal, greater
        auto s_pass = hn::Lt(ref, ref);
        if (sc & 1) s_pass = hn::Or(s_pass, hn::Lt(ref, stored));
        if (sc & 2) s_pass = hn::Or(s_pass, hn::Eq(ref, stored));
        if (sc & 4) s_pass = hn::Or(s_pass, hn::Gt(ref, stored));
        const auto mi = hn::RebindMask(di, m);
        auto d_pass = hn::Eq(ref, ref);
        if (depth_on) d_pass = hn::RebindMask(di, depth_pass(zf, at));
        const auto s_fail = hn::AndNot(s_pass, mi);
        const auto s_ok = hn::And(mi, s_pass);
        const auto d_fail = hn::AndNot(d_pass, s_ok);
        const auto pass = hn::And(s_ok, d_pass);
        stencil_rejected += hn::CountTrue(di, s_fail);
        rejected += hn::CountTrue(di, d_fail);
        auto apply = [&](StencilOp op) {
          switch (op) {
            case StencilOp::kKeep: return s;
            case StencilOp::kZero: return hn::Zero(di);
            case StencilOp::kReplace: return hn::Set(di, int32_t(face.reference));
            case StencilOp::kIncrementClamp: return hn::Min(hn::Add(s, hn::Set(di, 1)), hn::Set(di, 255));
            case StencilOp::kDecrementClamp: return hn::Max(hn::Sub(s, hn::Set(di, 1)), hn::Zero(di));
            case StencilOp::kInvert: return hn::Xor(s, hn::Set(di, 255));
            case StencilOp::kIncrementWrap: return hn::And(hn::Add(s, hn::Set(di, 1)), hn::Set(di, 255));
            case StencilOp::kDecrementWrap: return hn::And(hn::Sub(s, hn::Set(di, 1)), hn::Set(di, 255));
          }
          return s;
        };
        auto nv = hn::IfThenElse(s_fail, apply(face.fail_op),
                                 hn::IfThenElse(d_fail, apply(face.depth_fail_op), apply(face.pass_op)));
        const auto wmask = hn::Set(di, int32_t(face.write_mask));
        nv = hn::IfThenElse(mi, hn::Or(hn::And(nv, wmask), hn::AndNot(wmask, s)), s);
        hn::Store(nv, di, sv);
        for (size_t i = 0; i < N; ++i) sp[i] = uint8_t(sv[i]);
        if (depth_write) {
          write_depth(zf, hn::RebindMask(d, pass), at);
          wrote_depth = true;
        }
        return hn::RebindMask(d, pass);
      };
      // The early depth test alone on lanes m at `at`, with its write when
      // nothing after shading can drop the fragment.
      auto early_depth = [&](Float<Lanes> zf, hn::Mask<Lanes> m, size_t at) {
        auto pass = depth_pass(zf, at);
        rejected += hn::CountTrue(d, hn::AndNot(pass, m));
        m = hn::And(m, pass);
        if (depth_write && !late_write) {
          write_depth(zf, m, at);
          wrote_depth = true;
        }
        return m;
      };
      if constexpr (DL != DepthLayout::kNone) {
        if (multi && (stencil_on ? early_tests : depth_on && !kLateDepth)) {
          for (uint32_t s = 0; s < samples; ++s) {
            if (hn::AllFalse(d, slive[s])) continue;
            const Float<Lanes> zs = sample_depth(s);
            slive[s] = stencil_on ? stencil_depth(zs, slive[s], index + s * sstride)
                                  : early_depth(zs, slive[s], index + s * sstride);
          }
          live = union_of_samples();
          if (hn::AllFalse(d, live)) continue;
        } else if (!multi && stencil_on && early_tests) {
          live = stencil_depth(z, live, index);
          if (hn::AllFalse(d, live)) continue;
        } else if (!multi && !stencil_on && depth_on && !kLateDepth) {
          live = early_depth(z, live, index);
          if (hn::AllFalse(d, live)) continue;
        }
      }

      // Shade every lane of the quads (helper lanes included) so that
      // derivatives are defined at triangle edges.
      Float<Lanes> inv_w = constant_w ? Float<Lanes>(tri.inv_w.f0) : value(1);
      Float<Lanes> w = constant_w ? w_constant : Float<Lanes>(1.0f) / inv_w;
      // Centroid varyings: at the nearest covered sample where a lane is
      // only partly covered, at the shading point elsewhere.
      Float<Lanes> Pc = P, Qc = Q, wc = w;
      bool centroid_moved = false;
      if (multi) {
        auto full = hn::Not(hn::FirstN(d, 0));
        for (uint32_t s = 0; s < samples; ++s)
          full = hn::And(full, hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(smask[s])), hn::Load(di, lanes::bit + step))));
        for (uint32_t i = 0; i < samples; ++i) {
          const uint32_t s = centroid_order[i];
          const auto cov = hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(smask[s])), hn::Load(di, lanes::bit + step)));
          const auto sel = hn::AndNot(full, cov);
          if (hn::AllFalse(d, sel)) continue;
          Float<Lanes> Ps, Qs;
          sample_pq(s, Ps, Qs);
          Pc = hn::IfThenElse(sel, Ps.v, Pc.v);
          Qc = hn::IfThenElse(sel, Qs.v, Qc.v);
          centroid_moved = true;
        }
        if (centroid_moved && !constant_w) wc = Float<Lanes>(1.0f) / value_at(1, Pc, Qc);
      }
      typename T::Varyings vars;
      uint32_t k = 2;
      for_each_field(vars, [&](auto& field) {
        constexpr int n = components_of_field<decltype(field)>();
        constexpr Interp mode = interp_of<std::remove_cvref_t<decltype(field)>>();
        for (int c = 0; c < n; ++c, ++k) {
          if constexpr (mode == Interp::kFlat) {
            field[c] = Float<Lanes>(tri.varyings()[k - 2].f0);
          } else if constexpr (mode == Interp::kNoPerspective) {
            field[c] = value(k);
          } else if constexpr (mode == Interp::kCentroid) {
            field[c] = w_is_one ? value_at(k, Pc, Qc) : value_at(k, Pc, Qc) * wc;
          } else {
            // w == 1 (no perspective at all) leaves the value as it is.
            field[c] = w_is_one ? value(k) : value(k) * w;
          }
        }
      });
      FragmentIn<Lanes> in;
      in.frag_coord = Vec4<Lanes>(lx + Float<Lanes>(bx + tri.x0), ly + Float<Lanes>(by + tri.y0), z, inv_w);
      in.front_facing = front;
      in.textures = job.textures;
      in.samplers = job.samplers;
      auto out = S::fragment(in, vars, uniforms);
      shaded += hn::CountTrue(d, live);

      if constexpr (features.discards) live = hn::AndNot(out.discard.m, live);
      // The shader's sample mask: bit s keeps sample s (bit 0 with one sample).
      if constexpr (features.writes_sample_mask) {
        if (multi) {
          for (uint32_t s = 0; s < samples; ++s)
            slive[s] = hn::And(slive[s], hn::RebindMask(d, hn::TestBit(out.sample_mask.v, hn::Set(di, 1 << s))));
        } else {
          const int32_t bit = per_sample ? 1 << sample_pass : 1;
          live = hn::And(live, hn::RebindMask(d, hn::TestBit(out.sample_mask.v, hn::Set(di, bit))));
        }
      }
      // Alpha test and chroma key on colour 0, in the API's order.
      if (alpha_on) {
        const uint8_t ac = uint8_t(st.alpha_test.compare);  // Vulkan's order: bits less, equal, greater
        const bool alpha_always = st.alpha_test.compare == Compare::kAlways;
        const auto alpha_ref = hn::Set(d, st.alpha_test.reference);
        const auto a_less = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, (ac & 1) ? -1 : 0)));
        const auto a_equal = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, (ac & 2) ? -1 : 0)));
        const auto a_greater = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, (ac & 4) ? -1 : 0)));
        const auto a = out.color[0].w.v;
        const auto pass_a = hn::Or(hn::Or(hn::And(hn::Lt(a, alpha_ref), a_less), hn::And(hn::Eq(a, alpha_ref), a_equal)),
                                   hn::And(hn::Gt(a, alpha_ref), a_greater));
        const auto failed = hn::AndNot(alpha_always ? hn::Not(hn::FirstN(d, 0)) : pass_a, live);
        alpha_rejected += hn::CountTrue(d, failed);
        live = hn::AndNot(failed, live);
      }
      if (chroma_on) {
        const auto key_r = hn::Set(di, int32_t(st.chroma_key.key[0]));
        const auto key_g = hn::Set(di, int32_t(st.chroma_key.key[1]));
        const auto key_b = hn::Set(di, int32_t(st.chroma_key.key[2]));
        auto q = [&](const Float<Lanes>& x) {  // as store_color rounds
          auto v = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(x.v), x.v), hn::Zero(d)), hn::Set(d, 1.0f));
          return texel::to_int_in_range(di, hn::Add(hn::Mul(v, hn::Set(d, 255.0f)), hn::Set(d, 0.5f)));
        };
        const auto keyed = hn::RebindMask(
            d, hn::And(hn::And(hn::Eq(q(out.color[0].x), key_r), hn::Eq(q(out.color[0].y), key_g)),
                       hn::Eq(q(out.color[0].z), key_b)));
        const auto dropped = hn::And(keyed, live);
        chroma_rejected += hn::CountTrue(d, dropped);
        live = hn::AndNot(dropped, live);
      }
      // Alpha to coverage: the first floor(a * samples + 0.5) samples stay.
      if (a2c) {
        auto a = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(out.color[0].w.v), out.color[0].w.v), hn::Zero(d)),
                         hn::Set(d, 1.0f));
        const auto kept = hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(a, hn::Set(d, float(samples))), hn::Set(d, 0.5f))));
        if (multi) {
          for (uint32_t s = 0; s < samples; ++s)
            slive[s] = hn::And(slive[s], hn::RebindMask(d, hn::Gt(kept, hn::Set(di, int32_t(s)))));
        } else {
          live = hn::And(live, hn::RebindMask(d, hn::Gt(kept, hn::Set(di, int32_t(per_sample ? sample_pass : 0)))));
        }
      }
      if (multi) {
        for (uint32_t s = 0; s < samples; ++s) slive[s] = hn::And(slive[s], live);
        live = union_of_samples();
      }
      // Fog on every colour output (types.hpp's formulas): the factor of
      // this point, or the vertices' factors interpolated.
      if (fog_on) {
        const Fog& fog = st.fog;
        Float<Lanes> f = fog_vertex ? (w_is_one ? value(count) : value(count) * w) : fog_factor(w, z);
        f = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(f.v), f.v), hn::Zero(d)), hn::Set(d, 1.0f));
        const Float<Lanes> g = Float<Lanes>(1.0f) - f;
        for (uint32_t t = 0; t < features.color_outputs; ++t)
          for (int c = 0; c < 3; ++c) out.color[t][c] = f * out.color[t][c] + g * Float<Lanes>(fog.color[size_t(c)]);
      }
      if constexpr (DL != DepthLayout::kNone) {
        // The shader's depth, as the depth range requires, for every sample.
        auto shader_depth = [&] {
          Float<Lanes> zf = hn::IfThenZeroElse(hn::IsNaN(out.depth.v), out.depth.v);
          return Float<Lanes>(hn::Min(hn::Max(zf.v, hn::Zero(d)), hn::Set(d, 1.0f)));
        };
        // The late tests and writes of one sample plane.
        auto late_tests = [&](Float<Lanes> zf, hn::Mask<Lanes> m, size_t at) {
          if (stencil_on) return stencil_depth(zf, m, at);
          if constexpr (kLateDepth) {
            auto pass_d = depth_pass(zf, at);
            rejected += hn::CountTrue(d, hn::AndNot(pass_d, m));
            m = hn::And(m, pass_d);
          } else if constexpr (DL == DepthLayout::kD24S8) {
            depth_pass(zf, at);  // recomputes zq for the write
          }
          if (depth_write) {
            write_depth(zf, m, at);
            wrote_depth = true;
          }
          return m;
        };
        const bool late = stencil_on ? !early_tests : depth_on && late_write;
        if (late && multi) {
          for (uint32_t s = 0; s < samples; ++s) {
            if (hn::AllFalse(d, slive[s])) continue;
            slive[s] = late_tests(kLateDepth ? shader_depth() : sample_depth(s), slive[s], index + s * sstride);
          }
          live = union_of_samples();
        } else if (late) {
          live = late_tests(kLateDepth ? shader_depth() : z, live, index);
        }
      }
      if (hn::AllFalse(d, live)) continue;
      // Colour, into each sample plane its lanes are live in.
      const uint32_t planes = multi ? samples : 1;
      for (uint32_t s = 0; s < planes; ++s) {
        const auto m = multi ? slive[s] : live;
        if (multi && hn::AllFalse(d, m)) continue;
        const size_t at = index + (multi ? s * sstride : 0);
        if (!blends) {
          for (uint32_t t = 0; t < st.color_count && t < features.color_outputs; ++t)
            store_color<CL>(tile.color[t], at, out.color[t], m);
        } else {
          for (uint32_t t = 0; t < st.color_count && t < features.color_outputs; ++t) {
            if constexpr (CL == ColorLayout::kRGBA8) {
              if (st.blend_fast[t] != 0) {
                blend_fast_rgba8(tile.color[t], at, out.color[t], m, st.blend_fast[t]);
                continue;
              }
            }
            // Dual-source blending reads the second output (one target only).
            blend_color<CL>(tile.color[t], at, out.color[t], out.color[features.color_outputs > 1 ? 1 : 0], m,
                            st.blend[t], st.blend_constant, st.logic_op_enable, st.logic_op, st.encoding[t]);
          }
        }
        written += hn::CountTrue(d, m);
        if (blend0) blended += hn::CountTrue(d, m);
      }
    }
    // Hierarchical depth: refresh the block's bounds where depth was written.
    if (wrote_depth && job.refresh_hiz && tile.hiz_max != nullptr) {
      // Min and max of the block's 16 depths, a vector at a time (depths are
      // never NaN: they are clamped to [0, 1] before they are stored).
      float lo, hi;
      if constexpr (DL == DepthLayout::kD32F) {
        const float* z = tile.depth32 + block_index * kBlockPixels;
        auto vlo = hn::LoadU(d, z), vhi = vlo;
        for (size_t i = N; i < 16; i += N) {
          const auto v = hn::LoadU(d, z + i);
          vlo = hn::Min(vlo, v);
          vhi = hn::Max(vhi, v);
        }
        lo = hn::GetLane(hn::MinOfLanes(d, vlo));
        hi = hn::GetLane(hn::MaxOfLanes(d, vhi));
      } else {
        // 24-bit values are non-negative, so signed 32-bit order is theirs.
        const auto* z = reinterpret_cast<const int32_t*>(tile.depth24) + block_index * kBlockPixels;
        auto vlo = hn::LoadU(di, z), vhi = vlo;
        for (size_t i = N; i < 16; i += N) {
          const auto v = hn::LoadU(di, z + i);
          vlo = hn::Min(vlo, v);
          vhi = hn::Max(vhi, v);
        }
        lo = float(hn::GetLane(hn::MinOfLanes(di, vlo))) / depth_unorm_max;
        hi = float(hn::GetLane(hn::MaxOfLanes(di, vhi))) / depth_unorm_max;
      }
      tile.hiz_min[block_index] = lo;
      tile.hiz_max[block_index] = hi;
    }
  }
  job.stats->fragments_shaded += shaded;
  job.stats->fragments_depth_rejected += rejected;
  job.stats->fragments_alpha_rejected += alpha_rejected;
  job.stats->fragments_chroma_rejected += chroma_rejected;
  job.stats->fragments_stencil_rejected += stencil_rejected;
  job.stats->fragments_tested += tested;
  job.stats->fragments_blended += blended;
  job.stats->pixels_written += written;
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_DETAIL_FRAGMENT_KERNEL_INL_HPP_TARGET_
