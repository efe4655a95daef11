// The fragment kernel (stages 9 to 12 for one triangle in one tile), in
// the steps every 2 x 2 quad takes: interpolate, early tests (depth and
// stencil before shading), shade, late tests (fragment_tests-inl.hpp) and
// output merge (output_merge-inl.hpp). Compiled with the shader, once per
// SIMD target; the back end (src/device) calls run_fragment through the
// kernel table.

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
#include "tessera/detail/fragment_tests-inl.hpp"
#include "tessera/detail/output_merge-inl.hpp"
#include "tessera/detail/shader_reflection.hpp"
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

// What one fragment kernel call shaded, dropped and wrote; added to the
// worker's statistics once, at its end. A local of run(), passed to the
// steps, so that the compiler holds it in registers.
struct FragmentCounters {
  uint64_t shaded = 0, written = 0, alpha_rejected = 0, chroma_rejected = 0;
  uint64_t tested = 0, blended = 0;
  DepthStencilTally ds;
  void add_to(WorkerStats& s) const {
    s.fragments_shaded += shaded;
    s.fragments_depth_rejected += ds.rejected;
    s.fragments_alpha_rejected += alpha_rejected;
    s.fragments_chroma_rejected += chroma_rejected;
    s.fragments_stencil_rejected += ds.stencil_rejected;
    s.fragments_tested += tested;
    s.fragments_blended += blended;
    s.pixels_written += written;
  }
};

// The interpolants of one triangle as the kernel evaluates them. Every
// interpolant k is c0 + c1 * P + c2 * Q per lane: with exact barycentrics
// (contract.hpp) c0 = f0, (c1, c2) = (d1, d2) and (P, Q) the barycentrics
// of vertices 1 and 2 from the integer edge values; otherwise c0 is the
// plane's value (in double) at the origin of the 128 x 128 pixel region
// holding the block, (c1, c2) its slopes and (P, Q) the lane's
// pixel-centre offset in that region: under 128 pixels, so float steps
// lose little on triangles large enough to take this path, and the regions
// do not depend on the tile size, so neither do the bits.
//
// The coefficients' arrays are a struct of their own, beside the routine
// rather than in it (see FragmentRoutine).
struct PlaneCoefficients {
  static constexpr uint32_t kMax = 3 + kMaxVaryingComponents;
  float c0[kMax], c1[kMax], c2[kMax];
  double slope_x[kMax], slope_y[kMax];
};

struct TrianglePlanes {
  PlaneCoefficients* coef = nullptr;
  bool bary = false;
  uint32_t count = 0;         // z, 1/w, then the varyings
  uint32_t interpolants = 0;  // count, then the per-vertex fog factor if there is one
  const Interpolant* varyings = nullptr;
  Interpolant fog{};
  int32_t region_x = INT32_MIN, region_y = INT32_MIN;  // plane path: the region c0 holds
  // Barycentric steps: edge e's value at a lane is its value at the block's
  // first sample plus A*256*lx + B*256*ly, all within 32 bits (contract.hpp).
  // Only triangles on that path are small enough for the products to fit.
  int32_t step_a0 = 0, step_b0 = 0, step_a2 = 0, step_b2 = 0;
  int32_t unbias0 = 0, unbias2 = 0;  // the top-left rule on edges 0 and 2
  // 1/w without slope (no perspective across the triangle): w is one value.
  bool constant_w = false, w_is_one = false;
  Float<Lanes> w_constant;

  // vertex_fog: the per-vertex fog factor's interpolant, or null.
  void setup(const TriangleSetup& tri, const Interpolant* vertex_fog, PlaneCoefficients& coefficients) {
    coef = &coefficients;
    float* c0 = coef->c0;
    float* c1 = coef->c1;
    float* c2 = coef->c2;
    double* slope_x = coef->slope_x;
    double* slope_y = coef->slope_y;
    bary = (tri.flags & kTriangleExactBarycentrics) != 0;
    count = 2 + tri.varying_count;
    interpolants = count + (vertex_fog != nullptr ? 1 : 0);
    varyings = tri.varyings();
    if (vertex_fog != nullptr) fog = *vertex_fog;
    const double inv_det = bary ? 0.0 : 1.0 / (double(tri.dx1) * tri.dy2 - double(tri.dx2) * tri.dy1);
    for (uint32_t i = 0; i < interpolants; ++i) {
      const Interpolant& f = interpolant(tri, i);
      c0[i] = f.f0;
      if (bary) {
        c1[i] = f.d1;
        c2[i] = f.d2;
      } else {
        slope_x[i] = (double(f.d1) * tri.dy2 - double(f.d2) * tri.dy1) * inv_det;
        slope_y[i] = (double(f.d2) * tri.dx1 - double(f.d1) * tri.dx2) * inv_det;
        c1[i] = float(slope_x[i]);
        c2[i] = float(slope_y[i]);
      }
    }
    constant_w = tri.inv_w.d1 == 0.0f && tri.inv_w.d2 == 0.0f;
    w_constant = Float<Lanes>(1.0f / tri.inv_w.f0);
    w_is_one = constant_w && tri.inv_w.f0 == 1.0f;
    step_a0 = bary ? tri.edge_a[0] * kSubpixelStep : 0;
    step_b0 = bary ? tri.edge_b[0] * kSubpixelStep : 0;
    step_a2 = bary ? tri.edge_a[2] * kSubpixelStep : 0;
    step_b2 = bary ? tri.edge_b[2] * kSubpixelStep : 0;
    unbias0 = (tri.flags & (kTriangleTopLeftEdge0 << 0)) ? 0 : 1;
    unbias2 = (tri.flags & (kTriangleTopLeftEdge0 << 2)) ? 0 : 1;
  }

  const Interpolant& interpolant(const TriangleSetup& tri, uint32_t k) const {
    return k == 0 ? tri.z : k == 1 ? tri.inv_w : k < count ? varyings[k - 2] : fog;
  }

  // Plane path: c0 at the origin (rx, ry) of the next region.
  void enter_region(const TriangleSetup& tri, int32_t rx, int32_t ry) {
    region_x = rx, region_y = ry;
    const double ox = double(rx) - tri.x0, oy = double(ry) - tri.y0;
    for (uint32_t i = 0; i < interpolants; ++i) {
      const Interpolant& f = interpolant(tri, i);
      coef->c0[i] = float(double(f.f0) + coef->slope_x[i] * ox + coef->slope_y[i] * oy);
    }
  }

  Float<Lanes> value_at(uint32_t i, Float<Lanes> p, Float<Lanes> q) const {
    return Float<Lanes>(coef->c0[i]) + Float<Lanes>(coef->c1[i]) * p + Float<Lanes>(coef->c2[i]) * q;
  }
};

// Each sample's offset from the pixel centre, in pixels (the plane path)
// and as the change of edges 0 and 2 (the exact path); and the samples in
// the order centroid interpolation tries them, farthest from the centre
// first, so that the nearest covered one is taken last.
struct SampleOffsets {
  float ox[kMaxSamples] = {}, oy[kMaxSamples] = {};
  int32_t de0[kMaxSamples] = {}, de2[kMaxSamples] = {};
  uint32_t centroid_order[kMaxSamples] = {};

  void setup(const TriangleSetup& tri, bool bary, uint32_t samples) {
    const SamplePosition* sp = sample_positions(samples);
    for (uint32_t s = 0; s < samples; ++s) {
      const int32_t dx = sp[s].x - kSubpixelStep / 2, dy = sp[s].y - kSubpixelStep / 2;
      ox[s] = float(dx) / kSubpixelStep;
      oy[s] = float(dy) / kSubpixelStep;
      if (bary) {
        de0[s] = tri.edge_a[0] * dx + tri.edge_b[0] * dy;
        de2[s] = tri.edge_a[2] * dx + tri.edge_b[2] * dy;
      }
      centroid_order[s] = s;
    }
    auto dist = [&](uint32_t s) { return ox[s] * ox[s] + oy[s] * oy[s]; };
    for (uint32_t i = 1; i < samples; ++i)  // insertion sort: far first, then higher index first
      for (uint32_t j = i; j > 0; --j) {
        const uint32_t a = centroid_order[j - 1], b = centroid_order[j];
        if (dist(a) > dist(b) || (dist(a) == dist(b) && a > b)) break;
        std::swap(centroid_order[j - 1], centroid_order[j]);
      }
  }
};

// Where one block of the tile lies, for its steps.
struct BlockState {
  size_t index = 0;               // in the tile's blocks
  int32_t px = 0, py = 0;         // origin in pixels
  float region_bx = 0.0f, region_by = 0.0f;  // origin in its 128 x 128 region
  int32_t e0_origin = 0, e2_origin = 0;      // exact path: edges at its first sample
  const uint16_t* smask = nullptr;           // multisampling: each sample's coverage
};

// N lanes of a block on their way through the steps.
struct StepLanes {
  size_t step = 0;       // the first lane, in the block
  uint32_t pass = 0;     // sample shading: the sample
  size_t index = 0;      // the first lane, in the tile's planes
  Float<Lanes> lx, ly;   // pixel centres in the block (sample shading: the sample's)
  Float<Lanes> P, Q;     // where the interpolants are evaluated
  hn::Vec<hn::RebindToSigned<Lanes>> e0, e2;  // exact path: edges 0 and 2
  Float<Lanes> z;        // window depth
  Float<Lanes> inv_w, w;
  hn::Mask<Lanes> live;  // lanes still in the pipeline
  // Pixel-rate multisampling: the lanes live in each sample; `live` is
  // their union. An array of run_step's: one inside this struct would
  // keep all of it in memory.
  hn::Mask<Lanes>* slive = nullptr;
};

// The fragment pipeline of one triangle in one tile, built once per call
// of run_fragment from the triangle's setup and the draw's state, then run
// block by block, N lanes per step, through interpolate, early tests,
// shade, late tests and output merge (SwiftShader's PixelRoutine takes the
// same steps).
//
// Every step is inlined into run_fragment by its flatten attribute. The
// steps are plain inline functions, not HWY_INLINE: GCC does not flatten
// the calls an always_inline function makes, so the shader, sample() and
// the language's operators would stay calls. What a step's lambdas read
// is copied into locals first, and the counters are a local of run():
// a capture or a member would keep them in memory. No member is an array:
// GCC keeps a local object's fields in registers only while no part of it
// is indexed at run time, so the plane coefficients and sample offsets
// are locals of run_fragment that the routine refers to.
//
// The draw's state is read once, here: the tile stores may alias
// *job.state as far as the compiler knows, so fields read in the loop
// would be reloaded. The flags that only the fixed-function kernels read
// are behind accessors that are false at compile time without them.
template <class S, ColorLayout CL, DepthLayout DL, bool kFixedFunction>
class FragmentRoutine {
  using T = ShaderTypes<S, Lanes>;
  using DI = hn::RebindToSigned<Lanes>;
  using M = hn::Mask<Lanes>;
  using Vec4L = tessera::HWY_NAMESPACE::Vec4<Lanes>;
  static constexpr size_t N = hn::MaxLanes(Lanes());
  static_assert(16 % N == 0, "a block is a whole number of steps");
  static constexpr ShaderFeatures kFeatures = features_of<S>();
  static constexpr bool kLateDepth = kFeatures.writes_depth;
  static constexpr bool kLateWrite = kFeatures.writes_depth || kFeatures.discards || kFeatures.writes_sample_mask;

 public:
  FragmentRoutine(const FragmentJob& job, PlaneCoefficients& coefficients, SampleOffsets& offsets)
      : job_(job),
        tri_(*job.tri),
        st_(*job.state),
        tile_(*job.tile),
        uniforms_(*reinterpret_cast<const typename T::Uniforms*>(job.uniforms)),
        alpha_on_(kFixedFunction && st_.alpha_test.enable),
        chroma_on_(kFixedFunction && st_.chroma_key.enable),
        fog_on_(kFixedFunction && st_.fog.mode != FogMode::kOff),
        fog_vertex_(fog_on_ && st_.fog.per_vertex),
        depth_clamp_(kFixedFunction && st_.depth_clamp),
        blend0_(kFixedFunction && st_.blend[0].enable),
        a2c_(kFixedFunction && st_.alpha_to_coverage),
        z_min_(st_.z_min),
        z_max_(st_.z_max),
        // Multisampling (fixed-function kernels only; contract.hpp's
        // TileBuffers): with pixel-rate shading the tests and writes loop
        // over the samples of each lane; with sample shading the whole step
        // runs once per sample.
        samples_(kFixedFunction ? tile_.samples : 1),
        msaa_(kFixedFunction && samples_ > 1),
        per_sample_(msaa_ && st_.sample_shading),
        multi_(msaa_ && !per_sample_),
        sstride_(tile_.sample_stride),
        // Tests after shading that can drop a fragment: depth is written after them.
        late_write_(kLateWrite || alpha_on_ || chroma_on_ || a2c_),
        // Stencil (D24S8 and D32F_S8) is tested with depth: early, with its
        // writes, when nothing after shading can drop the fragment; else
        // both after shading, where a dropped fragment changes no stencil
        // either.
        stencil_on_(kFixedFunction && DL != DepthLayout::kNone && tile_.stencil != nullptr && st_.stencil.enable),
        early_tests_(!kLateDepth && !(stencil_on_ && late_write_)),
        front_{hn::RebindMask(Lanes(), hn::MaskFromVec(hn::Set(DI(), (tri_.flags & kTriangleFrontFacing) ? -1 : 0)))},
        so_(offsets),
        ds_(st_, tile_, (tri_.flags & kTriangleFrontFacing) ? st_.stencil.front : st_.stencil.back) {
    if constexpr (kFixedFunction) {
      for (uint32_t t = 0; t < st_.color_count; ++t)
        blends_ = blends_ || st_.blend[t].enable || st_.blend[t].write_mask != kWriteAll ||
                  st_.encoding[t] != TargetEncoding::kNone;
      blends_ = blends_ || st_.logic_op_enable;
    }
    if (fog_vertex()) {
      const Interpolant f = vertex_fog(st_.fog, tri_);
      planes_.setup(tri_, &f, coefficients);
    } else {
      planes_.setup(tri_, nullptr, coefficients);
    }
    if (msaa()) so_.setup(tri_, planes_.bary, samples_);
  }

  void run() {
    const uint32_t passes = per_sample() ? samples_ : 1;
    FragmentCounters n;
    for (uint32_t bi = 0; bi < job_.block_count; ++bi) {
      const Block blk = job_.blocks[bi];
      BlockState b = begin_block(blk, bi);
      n.ds.wrote_depth = false;
      for (size_t step = 0; step < 16; step += N)
        for (uint32_t pass = 0; pass < passes; ++pass) run_step(blk, b, step, pass, n);
      if constexpr (DL != DepthLayout::kNone) {
        if (n.ds.wrote_depth && job_.refresh_hiz && tile_.hiz_max != nullptr) ds_.refresh_hiz(b.index);
      }
    }
    n.add_to(*job_.stats);
  }

 private:
  bool msaa() const { return kFixedFunction && msaa_; }
  bool per_sample() const { return kFixedFunction && per_sample_; }
  bool multi() const { return kFixedFunction && multi_; }  // several samples per shaded lane
  bool stencil_on() const { return kFixedFunction && stencil_on_; }
  bool alpha_on() const { return kFixedFunction && alpha_on_; }
  bool chroma_on() const { return kFixedFunction && chroma_on_; }
  bool a2c() const { return kFixedFunction && a2c_; }
  bool fog_on() const { return kFixedFunction && fog_on_; }
  bool fog_vertex() const { return kFixedFunction && fog_vertex_; }
  bool depth_clamp() const { return kFixedFunction && depth_clamp_; }
  bool blends() const { return kFixedFunction && blends_; }  // any target blending or masking channels

  // Where block blk (the bi-th of the job) lies; the plane path's c0 moves
  // to a new region here, the exact path's edges to the block's origin.
  BlockState begin_block(const Block& blk, uint32_t bi) {
    BlockState b;
    b.index = size_t(blk.by) * tile_.blocks_x + blk.bx;
    const int32_t px = tile_.x0 + int32_t(blk.bx) * kBlockSize, py = tile_.y0 + int32_t(blk.by) * kBlockSize;
    b.px = px, b.py = py;
    constexpr int32_t kRegion = 128;
    const int32_t rx = px & ~(kRegion - 1), ry = py & ~(kRegion - 1);
    b.region_bx = float(px - rx), b.region_by = float(py - ry);
    // A new region comes once in many blocks: its code stays out of the
    // blocks' straight path.
    if (HWY_UNLIKELY(!planes_.bary && (rx != planes_.region_x || ry != planes_.region_y)))
      planes_.enter_region(tri_, rx, ry);
    if (planes_.bary) {
      const int64_t sx = int64_t(px) * kSubpixelStep + kSubpixelStep / 2;
      const int64_t sy = int64_t(py) * kSubpixelStep + kSubpixelStep / 2;
      b.e0_origin = int32_t(int64_t(tri_.edge_a[0]) * sx + int64_t(tri_.edge_b[0]) * sy + tri_.edge_c[0] + planes_.unbias0);
      b.e2_origin = int32_t(int64_t(tri_.edge_a[2]) * sx + int64_t(tri_.edge_b[2]) * sy + tri_.edge_c[2] + planes_.unbias2);
    }
    if (msaa()) b.smask = job_.sample_masks + size_t(bi) * samples_;
    return b;
  }

  // One step of N lanes of a block (with sample shading, of one sample).
  // The exits are marked unlikely (a step that loses every lane is the
  // exception), so that GCC lays shading and output merge on the straight
  // path; `b` and `vars` are not const, since GCC keeps a const object
  // that a call initialises in memory rather than in registers.
  void run_step(const Block& blk, const BlockState& b, size_t step, uint32_t pass, FragmentCounters& n) {
    hn::Mask<Lanes> slive[kMaxSamples];
    StepLanes q;
    q.slive = slive;
    if (!interpolate_depth(blk, b, step, pass, q, n)) return;
    if (HWY_UNLIKELY(!early_tests(q, n.ds))) return;
    typename T::Varyings vars = interpolate_varyings(b, q);
    auto out = shade(b, q, vars, n);
    if (HWY_UNLIKELY(!late_tests(q, out, n))) return;
    merge_output(q, out, n);
  }

  // Interpolate, first: which lanes the triangle covers, where they lie
  // and their depth. False when it covers none of them.
  bool interpolate_depth(const Block& blk, const BlockState& b, size_t step, uint32_t pass, StepLanes& q,
                         FragmentCounters& n) {
    const Lanes d;
    const DI di;
    using lanes = BlockLanes;
    q.step = step, q.pass = pass;
    // Sample shading: this pass is sample `pass`, in its own plane.
    q.index = b.index * kBlockPixels + step + (per_sample() ? pass * sstride_ : 0);
    const uint16_t pass_mask = per_sample() ? b.smask[pass] : blk.mask;
    auto covered = hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(pass_mask)), hn::Load(di, lanes::bit + step)));
    if (HWY_UNLIKELY(hn::AllFalse(d, covered))) return false;
    q.lx = Float<Lanes>(hn::Load(d, lanes::x + step)), q.ly = Float<Lanes>(hn::Load(d, lanes::y + step));
    if (per_sample()) q.lx = q.lx + so_.ox[pass], q.ly = q.ly + so_.oy[pass];
    q.P = q.lx + b.region_bx, q.Q = q.ly + b.region_by;
    if (planes_.bary) {
      const auto ix = hn::Load(di, lanes::ix + step), iy = hn::Load(di, lanes::iy + step);
      q.e0 = hn::Add(hn::Set(di, b.e0_origin),
                     hn::Add(hn::Mul(hn::Set(di, planes_.step_a0), ix), hn::Mul(hn::Set(di, planes_.step_b0), iy)));
      q.e2 = hn::Add(hn::Set(di, b.e2_origin),
                     hn::Add(hn::Mul(hn::Set(di, planes_.step_a2), ix), hn::Mul(hn::Set(di, planes_.step_b2), iy)));
      if (per_sample()) q.e0 = hn::Add(q.e0, hn::Set(di, so_.de0[pass])), q.e2 = hn::Add(q.e2, hn::Set(di, so_.de2[pass]));
      q.P = Float<Lanes>(hn::ConvertTo(d, q.e2)) * tri_.inv_area2;  // vertex 1
      q.Q = Float<Lanes>(hn::ConvertTo(d, q.e0)) * tri_.inv_area2;  // vertex 2
    }
    q.z = depth_at(q.P, q.Q);
    q.live = covered;
    if (multi()) {
      for (uint32_t s = 0; s < samples_; ++s) {
        q.slive[s] = hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(b.smask[s])), hn::Load(di, lanes::bit + step)));
        n.tested += hn::CountTrue(d, q.slive[s]);
      }
    } else {
      n.tested += hn::CountTrue(d, covered);
    }
    return true;
  }

  // Window depth at (p, q), clamped to [0, 1] as the depth range requires.
  Float<Lanes> depth_at(Float<Lanes> p, Float<Lanes> q) const {
    const Lanes d;
    const Float<Lanes> raw = planes_.value_at(0, p, q);
    if (depth_clamp()) {
      // Unclipped depth can be anything, NaN included (inf - inf).
      return Float<Lanes>(hn::IfThenElse(hn::IsNaN(raw.v), hn::Set(d, z_max_),
                                         hn::Min(hn::Max(raw.v, hn::Set(d, z_min_)), hn::Set(d, z_max_))));
    }
    return Float<Lanes>(hn::Min(hn::Max(raw.v, hn::Zero(d)), hn::Set(d, 1.0f)));
  }

  // Where sample s of each lane lies (pixel-rate multisampling).
  void sample_pq(const StepLanes& q, uint32_t s, Float<Lanes>& Ps, Float<Lanes>& Qs) const {
    const Lanes d;
    const DI di;
    if (planes_.bary) {
      Ps = Float<Lanes>(hn::ConvertTo(d, hn::Add(q.e2, hn::Set(di, so_.de2[s])))) * tri_.inv_area2;
      Qs = Float<Lanes>(hn::ConvertTo(d, hn::Add(q.e0, hn::Set(di, so_.de0[s])))) * tri_.inv_area2;
    } else {
      Ps = q.P + so_.ox[s];
      Qs = q.Q + so_.oy[s];
    }
  }
  Float<Lanes> sample_depth(const StepLanes& q, uint32_t s) const {
    Float<Lanes> Ps, Qs;
    sample_pq(q, s, Ps, Qs);
    return depth_at(Ps, Qs);
  }
  M union_of_samples(const StepLanes& q) const {
    auto u = hn::FirstN(Lanes(), 0);
    for (uint32_t s = 0; s < samples_; ++s) u = hn::Or(u, q.slive[s]);
    return u;
  }

  // Early tests: depth, with stencil where it is on, before shading, when
  // nothing the shader does can change their outcome. False when no lane
  // passes.
  bool early_tests(StepLanes& q, DepthStencilTally& t) {
    if constexpr (DL != DepthLayout::kNone) {
      const Lanes d;
      if (multi() && (stencil_on() ? early_tests_ : ds_.depth_on && !kLateDepth)) {
        for (uint32_t s = 0; s < samples_; ++s) {
          if (hn::AllFalse(d, q.slive[s])) continue;
          const Float<Lanes> zs = sample_depth(q, s);
          const size_t at = q.index + s * sstride_;
          q.slive[s] = stencil_on() ? ds_.stencil_depth(zs, q.slive[s], at, t)
                                    : ds_.early_depth(zs, q.slive[s], at, late_write_, t);
        }
        q.live = union_of_samples(q);
        return !hn::AllFalse(d, q.live);
      }
      if (!multi() && stencil_on() && early_tests_) {
        q.live = ds_.stencil_depth(q.z, q.live, q.index, t);
        return !hn::AllFalse(d, q.live);
      }
      if (!multi() && !stencil_on() && ds_.depth_on && !kLateDepth) {
        q.live = ds_.early_depth(q.z, q.live, q.index, late_write_, t);
        return !hn::AllFalse(d, q.live);
      }
    }
    return true;
  }

  // Interpolate, then: 1/w, w and the varyings, each as its qualifier
  // says, on every lane of the quads (helper lanes included) so that
  // derivatives are defined at triangle edges.
  typename T::Varyings interpolate_varyings(const BlockState& b, StepLanes& q) const {
    const Lanes d;
    const DI di;
    using lanes = BlockLanes;
    q.inv_w = planes_.constant_w ? Float<Lanes>(tri_.inv_w.f0) : planes_.value_at(1, q.P, q.Q);
    q.w = planes_.constant_w ? planes_.w_constant : Float<Lanes>(1.0f) / q.inv_w;
    // Centroid varyings: at the nearest covered sample where a lane is
    // only partly covered, at the shading point elsewhere.
    Float<Lanes> Pc = q.P, Qc = q.Q, wc = q.w;
    bool centroid_moved = false;
    if (multi()) {
      const auto bits = hn::Load(di, lanes::bit + q.step);
      auto full = hn::Not(hn::FirstN(d, 0));
      for (uint32_t s = 0; s < samples_; ++s)
        full = hn::And(full, hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(b.smask[s])), bits)));
      for (uint32_t i = 0; i < samples_; ++i) {
        const uint32_t s = so_.centroid_order[i];
        const auto cov = hn::RebindMask(d, hn::TestBit(hn::Set(di, int32_t(b.smask[s])), bits));
        const auto sel = hn::AndNot(full, cov);
        if (hn::AllFalse(d, sel)) continue;
        Float<Lanes> Ps, Qs;
        sample_pq(q, s, Ps, Qs);
        Pc = hn::IfThenElse(sel, Ps.v, Pc.v);
        Qc = hn::IfThenElse(sel, Qs.v, Qc.v);
        centroid_moved = true;
      }
      if (centroid_moved && !planes_.constant_w) wc = Float<Lanes>(1.0f) / planes_.value_at(1, Pc, Qc);
    }
    // Copies for the lambda (see FragmentRoutine).
    const Float<Lanes> P = q.P, Q = q.Q, w = q.w;
    const TrianglePlanes& planes = planes_;
    typename T::Varyings vars;
    uint32_t k = 2;
    for_each_field(vars, [&](auto& field) {
      constexpr int n = components_of_field<decltype(field)>();
      constexpr Interp mode = interp_of<std::remove_cvref_t<decltype(field)>>();
      for (int c = 0; c < n; ++c, ++k) {
        if constexpr (mode == Interp::kFlat) {
          field[c] = Float<Lanes>(planes.varyings[k - 2].f0);
        } else if constexpr (mode == Interp::kNoPerspective) {
          field[c] = planes.value_at(k, P, Q);
        } else if constexpr (mode == Interp::kCentroid) {
          field[c] = planes.w_is_one ? planes.value_at(k, Pc, Qc) : planes.value_at(k, Pc, Qc) * wc;
        } else {
          // w == 1 (no perspective at all) leaves the value as it is.
          field[c] = planes.w_is_one ? planes.value_at(k, P, Q) : planes.value_at(k, P, Q) * w;
        }
      }
    });
    return vars;
  }

  // Shade: the shader's fragment function on every lane of the quads.
  auto shade(const BlockState& b, const StepLanes& q, const typename T::Varyings& vars, FragmentCounters& n) {
    tessera::HWY_NAMESPACE::FragmentIn<Lanes> in;
    // The block origin relative to vertex 0 (exact), then back: the
    // rounding the pixel centres have always had.
    const float bx = float(b.px) - tri_.x0, by = float(b.py) - tri_.y0;
    in.frag_coord = Vec4L(q.lx + Float<Lanes>(bx + tri_.x0), q.ly + Float<Lanes>(by + tri_.y0), q.z, q.inv_w);
    in.front_facing = front_;
    in.textures = job_.textures;
    in.samplers = job_.samplers;
    auto out = S::fragment(in, vars, uniforms_);
    n.shaded += hn::CountTrue(Lanes(), q.live);
    return out;
  }

  // Late tests: what the shader's outputs drop (discard, sample mask), the
  // alpha test, chroma key and alpha to coverage on colour 0, in the API's
  // order, then depth and stencil where they could not run early. False
  // when no lane is left.
  template <class Out>
  bool late_tests(StepLanes& q, const Out& out, FragmentCounters& n) {
    const Lanes d;
    const DI di;
    if constexpr (kFeatures.discards) q.live = hn::AndNot(out.discard.m, q.live);
    // The shader's sample mask: bit s keeps sample s (bit 0 with one sample).
    if constexpr (kFeatures.writes_sample_mask) {
      if (multi()) {
        for (uint32_t s = 0; s < samples_; ++s)
          q.slive[s] = hn::And(q.slive[s], hn::RebindMask(d, hn::TestBit(out.sample_mask.v, hn::Set(di, 1 << s))));
      } else {
        const int32_t bit = per_sample() ? 1 << q.pass : 1;
        q.live = hn::And(q.live, hn::RebindMask(d, hn::TestBit(out.sample_mask.v, hn::Set(di, bit))));
      }
    }
    if (alpha_on()) q.live = alpha_test(st_.alpha_test, out.color[0].w.v, q.live, n.alpha_rejected);
    if (chroma_on()) q.live = chroma_key(st_.chroma_key, out.color[0], q.live, n.chroma_rejected);
    // Alpha to coverage: the first floor(a * samples + 0.5) samples stay.
    if (a2c()) {
      const auto kept = samples_covered_by_alpha(out.color[0].w.v, samples_);
      if (multi()) {
        for (uint32_t s = 0; s < samples_; ++s)
          q.slive[s] = hn::And(q.slive[s], hn::RebindMask(d, hn::Gt(kept, hn::Set(di, int32_t(s)))));
      } else {
        q.live = hn::And(q.live, hn::RebindMask(d, hn::Gt(kept, hn::Set(di, int32_t(per_sample() ? q.pass : 0)))));
      }
    }
    if (multi()) {
      for (uint32_t s = 0; s < samples_; ++s) q.slive[s] = hn::And(q.slive[s], q.live);
      q.live = union_of_samples(q);
    }
    if constexpr (DL != DepthLayout::kNone) late_depth_stencil(q, out, n.ds);
    return !hn::AllFalse(d, q.live);
  }

  // The late depth and stencil tests and writes, of every sample plane
  // the lanes are live in.
  template <class Out>
  void late_depth_stencil(StepLanes& q, const Out& out, DepthStencilTally& t) {
    const Lanes d;
    const bool late = stencil_on() ? !early_tests_ : ds_.depth_on && late_write_;
    if (!late) return;
    // The shader's depth, as the depth range requires, for every sample.
    Float<Lanes> shader_z;
    if constexpr (kLateDepth) {
      const Float<Lanes> zf = hn::IfThenZeroElse(hn::IsNaN(out.depth.v), out.depth.v);
      shader_z = Float<Lanes>(hn::Min(hn::Max(zf.v, hn::Zero(d)), hn::Set(d, 1.0f)));
    }
    if (multi()) {
      for (uint32_t s = 0; s < samples_; ++s) {
        if (hn::AllFalse(d, q.slive[s])) continue;
        q.slive[s] = late_test(kLateDepth ? shader_z : sample_depth(q, s), q.slive[s], q.index + s * sstride_, t);
      }
      q.live = union_of_samples(q);
    } else {
      q.live = late_test(kLateDepth ? shader_z : q.z, q.live, q.index, t);
    }
  }
  M late_test(Float<Lanes> zf, M m, size_t at, DepthStencilTally& t) {
    return stencil_on() ? ds_.stencil_depth(zf, m, at, t) : ds_.template late_depth<kLateDepth>(zf, m, at, t);
  }

  // Output merge: fog on every colour output (the factor of this point, or
  // the vertices' factors interpolated), then the colours into each sample
  // plane their lanes are live in (output_merge-inl.hpp).
  template <class Out>
  void merge_output(const StepLanes& q, Out& out, FragmentCounters& n) {
    const Lanes d;
    if (fog_on()) {
      const uint32_t k = planes_.count;
      const Float<Lanes> f = fog_vertex() ? (planes_.w_is_one ? planes_.value_at(k, q.P, q.Q)
                                                              : planes_.value_at(k, q.P, q.Q) * q.w)
                                          : fog_factor(st_.fog, q.w, q.z);
      apply_fog<kFeatures.color_outputs>(st_.fog, f, out.color);
    }
    const uint32_t planes = multi() ? samples_ : 1;
    for (uint32_t s = 0; s < planes; ++s) {
      auto m = multi() ? q.slive[s] : q.live;
      if (multi() && hn::AllFalse(d, m)) continue;
      const size_t at = q.index + (multi() ? s * sstride_ : 0);
      write_colors<CL, kFeatures.color_outputs>(tile_, st_, blends(), out.color, at, m);
      n.written += hn::CountTrue(d, m);
      if (blend0_) n.blended += hn::CountTrue(d, m);
    }
  }

  const FragmentJob& job_;
  const TriangleSetup& tri_;
  const FragmentState& st_;
  TileBuffers& tile_;
  const typename T::Uniforms& uniforms_;
  const bool alpha_on_, chroma_on_, fog_on_, fog_vertex_, depth_clamp_, blend0_, a2c_;
  const float z_min_, z_max_;
  const uint32_t samples_;
  const bool msaa_, per_sample_, multi_;
  const size_t sstride_;
  const bool late_write_, stencil_on_, early_tests_;
  const Mask<Lanes> front_;
  bool blends_ = false;
  TrianglePlanes planes_;
  SampleOffsets& so_;
  DepthStencilTests<DL> ds_;
};

// Fragment kernel: the fragment pipeline of one triangle over the blocks
// the rasterizer found it covers in a tile (FragmentRoutine above).
// Flattened (TESSERA_KERNEL_FLATTEN): every call the steps, the shader and
// the shading language make is inlined, however large the kernel grows
// (blend_color and sample_trilinear stay calls).
//
// kFixedFunction: the kernel reads the fixed-function state after shading
// (blending, logic ops, write masks, alpha test, chroma key, stencil, fog,
// depth clamp, multisampling); without it that state must be off (the
// device picks the kernel per draw), so the common path carries none of
// its code.
template <class S, ColorLayout CL, DepthLayout DL, bool kFixedFunction>
TESSERA_KERNEL_FLATTEN TESSERA_KERNEL_ALIGN void run_fragment(const FragmentJob& job) {
  PlaneCoefficients coefficients;
  SampleOffsets offsets;
  FragmentRoutine<S, CL, DL, kFixedFunction> routine(job, coefficients, offsets);
  routine.run();
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_DETAIL_FRAGMENT_KERNEL_INL_HPP_TARGET_
