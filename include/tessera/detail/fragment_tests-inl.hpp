// The per-fragment tests of N lanes of a block: depth and stencil against
// the tile's buffers with their writes (early, stage 9, before shading;
// late, stage 12, after it), the alpha test, chroma key and alpha to
// coverage on the shader's colour 0, and the refresh of a block's
// hierarchical depth bounds after depth writes. Compiled with the shader,
// once per SIMD target; the fragment kernel (fragment_kernel-inl.hpp)
// decides which apply and when, and counts what they drop.

#if defined(TESSERA_DETAIL_FRAGMENT_TESTS_INL_HPP_TARGET_) == defined(HWY_TARGET_TOGGLE)
#ifdef TESSERA_DETAIL_FRAGMENT_TESTS_INL_HPP_TARGET_
#undef TESSERA_DETAIL_FRAGMENT_TESTS_INL_HPP_TARGET_
#else
#define TESSERA_DETAIL_FRAGMENT_TESTS_INL_HPP_TARGET_
#endif

#include <cstddef>
#include <cstdint>

#include <hwy/highway.h>

#include "tessera/detail/contract.hpp"
#include "tessera/detail/texel_ops.hpp"
#include "tessera/shader_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using tessera::HWY_NAMESPACE::Float;
using tessera::HWY_NAMESPACE::Lanes;

// A stencil operation (types.hpp) on the stored values s.
HWY_INLINE hn::Vec<hn::RebindToSigned<Lanes>> apply_stencil_op(StencilOp op, hn::Vec<hn::RebindToSigned<Lanes>> s,
                                                               uint8_t reference) {
  const hn::RebindToSigned<Lanes> di;
  switch (op) {
    case StencilOp::kKeep: return s;
    case StencilOp::kZero: return hn::Zero(di);
    case StencilOp::kReplace: return hn::Set(di, int32_t(reference));
    case StencilOp::kIncrementClamp: return hn::Min(hn::Add(s, hn::Set(di, 1)), hn::Set(di, 255));
    case StencilOp::kDecrementClamp: return hn::Max(hn::Sub(s, hn::Set(di, 1)), hn::Zero(di));
    case StencilOp::kInvert: return hn::Xor(s, hn::Set(di, 255));
    case StencilOp::kIncrementWrap: return hn::And(hn::Add(s, hn::Set(di, 1)), hn::Set(di, 255));
    case StencilOp::kDecrementWrap: return hn::And(hn::Sub(s, hn::Set(di, 1)), hn::Set(di, 255));
  }
  return s;
}

// What the depth and stencil tests of one fragment kernel call dropped and
// wrote. The kernel keeps it in a local of its own, where the compiler
// holds it in registers; inside the tests' state it would stay in memory.
struct DepthStencilTally {
  uint64_t rejected = 0, stencil_rejected = 0;
  bool wrote_depth = false;  // in the current block: its hi-z bounds need a refresh
};

// Depth and stencil tests of one triangle's fragments in a tile of layout
// DL, N lanes at a time at element `at` of the tile's planes. The draw's
// state is read once, here: the tile stores may alias the FragmentState
// as far as the compiler knows, so fields read in the loop would be
// reloaded.
template <DepthLayout DL>
class DepthStencilTests {
 public:
  using DI = hn::RebindToSigned<Lanes>;
  using M = hn::Mask<Lanes>;

  HWY_INLINE DepthStencilTests(const FragmentState& st, TileBuffers& tile, const StencilFace& face)
      : depth_on(DL != DepthLayout::kNone && st.depth_test),
        depth_write(depth_on && st.depth_write),
        tile_(tile),
        face_(face),
        unorm_max_(st.depth_unorm_max),
        less_only_(st.depth_less && !st.depth_equal && !st.depth_greater),
        less_equal_(st.depth_less && st.depth_equal && !st.depth_greater),
        m_less_(mask_of(st.depth_less)),
        m_equal_(mask_of(st.depth_equal)),
        m_greater_(mask_of(st.depth_greater)) {}

  // Depth test of zf against the stored depth at `at`. D24: quantises zf
  // into the value write_depth stores.
  HWY_INLINE M depth_pass(Float<Lanes> zf, size_t at) {
    const Lanes d;
    const DI di;
    if constexpr (DL == DepthLayout::kD32F) {
      auto stored = hn::LoadU(d, tile_.depth32 + at);
      if (less_only_) return hn::Lt(zf.v, stored);
      if (less_equal_) return hn::Le(zf.v, stored);
      return hn::Or(hn::Or(hn::And(hn::Lt(zf.v, stored), m_less_), hn::And(hn::Eq(zf.v, stored), m_equal_)),
                    hn::And(hn::Gt(zf.v, stored), m_greater_));
    } else {
      // 24-bit unsigned values compare correctly as signed 32-bit.
      // d * (2^24 - 1) rounded; the float sum can reach 2^24 at d = 1, so clamp.
      zq_ = hn::Min(hn::ConvertTo(di, hn::Add(hn::Mul(zf.v, hn::Set(d, unorm_max_)), hn::Set(d, 0.5f))),
                    hn::Set(di, int32_t(unorm_max_)));
      auto stored = hn::LoadU(di, reinterpret_cast<const int32_t*>(tile_.depth24) + at);
      if (less_only_) return hn::RebindMask(d, hn::Lt(zq_, stored));
      if (less_equal_) return hn::RebindMask(d, hn::Not(hn::Gt(zq_, stored)));
      auto lt = hn::RebindMask(d, hn::Lt(zq_, stored));
      auto eq = hn::RebindMask(d, hn::Eq(zq_, stored));
      auto gt = hn::RebindMask(d, hn::Gt(zq_, stored));
      return hn::Or(hn::Or(hn::And(lt, m_less_), hn::And(eq, m_equal_)), hn::And(gt, m_greater_));
    }
  }

  // Writes zf (D24: the value depth_pass last quantised) on lanes m at `at`.
  HWY_INLINE void write_depth(Float<Lanes> zf, M m, size_t at, DepthStencilTally& t) {
    const Lanes d;
    const DI di;
    if constexpr (DL == DepthLayout::kD32F) {
      float* p = tile_.depth32 + at;
      hn::StoreU(hn::IfThenElse(m, zf.v, hn::LoadU(d, p)), d, p);
    } else if constexpr (DL == DepthLayout::kD24S8) {
      int32_t* p = reinterpret_cast<int32_t*>(tile_.depth24) + at;
      hn::StoreU(hn::IfThenElse(hn::RebindMask(di, m), zq_, hn::LoadU(di, p)), di, p);
    }
    t.wrote_depth = true;
  }

  // Stencil and depth tests of zf on lanes m at `at`, with their writes:
  // the lanes that pass both.
  HWY_INLINE M stencil_depth(Float<Lanes> zf, M m, size_t at, DepthStencilTally& t) {
    const Lanes d;
    const DI di;
    constexpr size_t N = hn::MaxLanes(d);
    HWY_ALIGN int32_t sv[N];
    uint8_t* sp = tile_.stencil + at;
    for (size_t i = 0; i < N; ++i) sv[i] = sp[i];
    const auto s = hn::Load(di, sv);
    const auto cmask = hn::Set(di, int32_t(face_.compare_mask));
    const auto ref = hn::Set(di, int32_t(face_.reference & face_.compare_mask));
    const auto stored = hn::And(s, cmask);
    const uint8_t sc = uint8_t(face_.compare);  // Vulkan's order: bits less, equal, greater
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
    t.stencil_rejected += hn::CountTrue(di, s_fail);
    t.rejected += hn::CountTrue(di, d_fail);
    auto nv = hn::IfThenElse(s_fail, apply_stencil_op(face_.fail_op, s, face_.reference),
                             hn::IfThenElse(d_fail, apply_stencil_op(face_.depth_fail_op, s, face_.reference),
                                            apply_stencil_op(face_.pass_op, s, face_.reference)));
    const auto wmask = hn::Set(di, int32_t(face_.write_mask));
    nv = hn::IfThenElse(mi, hn::Or(hn::And(nv, wmask), hn::AndNot(wmask, s)), s);
    hn::Store(nv, di, sv);
    for (size_t i = 0; i < N; ++i) sp[i] = uint8_t(sv[i]);
    if (depth_write) write_depth(zf, hn::RebindMask(d, pass), at, t);
    return hn::RebindMask(d, pass);
  }

  // The depth test alone before shading, on lanes m at `at`, with its
  // write unless something after shading can still drop the fragment.
  HWY_INLINE M early_depth(Float<Lanes> zf, M m, size_t at, bool late_write, DepthStencilTally& t) {
    const Lanes d;
    auto pass = depth_pass(zf, at);
    t.rejected += hn::CountTrue(d, hn::AndNot(pass, m));
    m = hn::And(m, pass);
    if (depth_write && !late_write) write_depth(zf, m, at, t);
    return m;
  }

  // After shading, without stencil: the depth test of the shader's depth
  // (kTest), or only the write an early test left for later.
  template <bool kTest>
  HWY_INLINE M late_depth(Float<Lanes> zf, M m, size_t at, DepthStencilTally& t) {
    const Lanes d;
    if constexpr (kTest) {
      auto pass = depth_pass(zf, at);
      t.rejected += hn::CountTrue(d, hn::AndNot(pass, m));
      m = hn::And(m, pass);
    } else if constexpr (DL == DepthLayout::kD24S8) {
      depth_pass(zf, at);  // recomputes the quantised depth for the write
    }
    if (depth_write) write_depth(zf, m, at, t);
    return m;
  }

  // Hierarchical depth: the bounds of block `block` after its depth writes.
  // Min and max of its 16 depths, a vector at a time (depths are never
  // NaN: they are clamped to [0, 1] before they are stored).
  HWY_INLINE void refresh_hiz(size_t block) {
    const Lanes d;
    const DI di;
    constexpr size_t N = hn::MaxLanes(d);
    float lo, hi;
    if constexpr (DL == DepthLayout::kD32F) {
      const float* z = tile_.depth32 + block * kBlockPixels;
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
      const auto* z = reinterpret_cast<const int32_t*>(tile_.depth24) + block * kBlockPixels;
      auto vlo = hn::LoadU(di, z), vhi = vlo;
      for (size_t i = N; i < 16; i += N) {
        const auto v = hn::LoadU(di, z + i);
        vlo = hn::Min(vlo, v);
        vhi = hn::Max(vhi, v);
      }
      lo = float(hn::GetLane(hn::MinOfLanes(di, vlo))) / unorm_max_;
      hi = float(hn::GetLane(hn::MaxOfLanes(di, vhi))) / unorm_max_;
    }
    tile_.hiz_min[block] = lo;
    tile_.hiz_max[block] = hi;
  }

  const bool depth_on, depth_write;

 private:
  HWY_INLINE static M mask_of(bool on) {
    const Lanes d;
    const DI di;
    return hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, on ? -1 : 0)));
  }

  TileBuffers& tile_;
  const StencilFace& face_;
  const float unorm_max_;
  const bool less_only_, less_equal_;  // the commonest tests as one compare each
  const M m_less_, m_equal_, m_greater_;
  hn::Vec<DI> zq_;  // D24: the quantised depth
};

// The alpha test (types.hpp's AlphaTest) of alpha a on the live lanes:
// those that pass.
HWY_INLINE hn::Mask<Lanes> alpha_test(const AlphaTest& test, hn::Vec<Lanes> a, hn::Mask<Lanes> live,
                                      uint64_t& rejected) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  const uint8_t ac = uint8_t(test.compare);  // Vulkan's order: bits less, equal, greater
  const bool alpha_always = test.compare == Compare::kAlways;
  const auto alpha_ref = hn::Set(d, test.reference);
  const auto a_less = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, (ac & 1) ? -1 : 0)));
  const auto a_equal = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, (ac & 2) ? -1 : 0)));
  const auto a_greater = hn::RebindMask(d, hn::MaskFromVec(hn::Set(di, (ac & 4) ? -1 : 0)));
  const auto pass_a = hn::Or(hn::Or(hn::And(hn::Lt(a, alpha_ref), a_less), hn::And(hn::Eq(a, alpha_ref), a_equal)),
                             hn::And(hn::Gt(a, alpha_ref), a_greater));
  const auto failed = hn::AndNot(alpha_always ? hn::Not(hn::FirstN(d, 0)) : pass_a, live);
  rejected += hn::CountTrue(d, failed);
  return hn::AndNot(failed, live);
}

// The chroma key (types.hpp's ChromaKey) on colour c: the live lanes whose
// R, G and B, rounded as store_color rounds them, differ from the key.
inline hn::Mask<Lanes> chroma_key(const ChromaKey& key, const tessera::HWY_NAMESPACE::Vec4<Lanes>& c,
                                  hn::Mask<Lanes> live, uint64_t& rejected) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  const auto key_r = hn::Set(di, int32_t(key.key[0]));
  const auto key_g = hn::Set(di, int32_t(key.key[1]));
  const auto key_b = hn::Set(di, int32_t(key.key[2]));
  auto q = [&](const Float<Lanes>& x) {
    auto v = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(x.v), x.v), hn::Zero(d)), hn::Set(d, 1.0f));
    return texel::to_int_in_range(di, hn::Add(hn::Mul(v, hn::Set(d, 255.0f)), hn::Set(d, 0.5f)));
  };
  const auto keyed = hn::RebindMask(
      d, hn::And(hn::And(hn::Eq(q(c.x), key_r), hn::Eq(q(c.y), key_g)), hn::Eq(q(c.z), key_b)));
  const auto dropped = hn::And(keyed, live);
  rejected += hn::CountTrue(d, dropped);
  return hn::AndNot(dropped, live);
}

// Alpha to coverage: how many of a pixel's first samples stay,
// floor(a * samples + 0.5) with a clamped to [0, 1] (NaN as 0).
HWY_INLINE hn::Vec<hn::RebindToSigned<Lanes>> samples_covered_by_alpha(hn::Vec<Lanes> alpha, uint32_t samples) {
  const Lanes d;
  const hn::RebindToSigned<Lanes> di;
  auto a = hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(alpha), alpha), hn::Zero(d)), hn::Set(d, 1.0f));
  return hn::ConvertTo(di, hn::Floor(hn::Add(hn::Mul(a, hn::Set(d, float(samples))), hn::Set(d, 0.5f))));
}

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // TESSERA_DETAIL_FRAGMENT_TESTS_INL_HPP_TARGET_
