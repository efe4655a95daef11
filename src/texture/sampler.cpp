// Stage 11's kernels (sampler.hpp): Sample<F>, one kernel per texture
// format, which reads the sampler state at run time (the branches are per
// vector, the same for all lanes); the table of them per SIMD target; and
// sample_fn_for, through which draw binds its CPU's kernels. Compiled for
// every target through foreach_target, with the steps in -inl headers.
//
// The steps are parts of this one translation unit, which alone includes
// them: texel_read (formats, decoding, border, comparison), filter_2d
// (nearest, bilinear, across levels), level_of_detail (lambda, anisotropic
// probes), cube_map, and sample_2d (fetch, gather, filtered 2D and array
// samples, the direct path). One unit, and plain functions not `inline`,
// so that the compiler inlines as it did when they were one file.
//
// The rules are SamplerDesc's (types.hpp). What is particular to this
// implementation:
// - Repeat and mirrored repeat reduce the coordinate to one period before
//   scaling it to texels (u - floor(u) is exact in float), so a texture far
//   from the origin filters as finely as one near it.
// - Coordinates are clamped to +-2^24 texels and NaN reads as 0 before any
//   conversion to integers, and every index is wrapped or clamped into its
//   level: no input reads outside the texture.
// - Every lane is computed with the same float operations in the same
//   order on every target (log2 is the shading language's own), so images
//   do not depend on the CPU.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "texture/sampler.cpp"
#include <hwy/foreach_target.h>

#include <hwy/highway.h>

#include "tessera/shader.hpp"
#include "texture/sampler.hpp"

#ifndef TESSERA_SAMPLER_COUNTER_
#define TESSERA_SAMPLER_COUNTER_
namespace tessera::detail {
constinit thread_local uint64_t t_texels_sampled [[gnu::tls_model("initial-exec")]] = 0;
namespace {
inline uint64_t& texel_counter() { return t_texels_sampled; }
}  // namespace
}  // namespace tessera::detail
#endif

// The steps, in the order each builds on the ones before it.
#include "texture/texel_read-inl.hpp"
#include "texture/filter_2d-inl.hpp"
#include "texture/level_of_detail-inl.hpp"
#include "texture/cube_map-inl.hpp"
#include "texture/sample_2d-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace tessera::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <Format F>
void Sample(const TextureBinding& t, const SamplerBinding& sb, const SampleArgs& a, float* out) {
  const D d;
  static constexpr SamplerDesc kFetchSampler{};
  Ctx c;
  c.t = &t;
  c.s = sb.valid ? &sb.desc : &kFetchSampler;
  if (!sb.valid && a.op != SampleOp::kFetch) {
    for (size_t i = 0; i < 4 * size_t(a.lanes); ++i) out[i] = 0.0f;
    return;
  }
  c.base = t.level[0].data;
  c.width = t.level_width;
  c.height = t.level_height;
  c.offset = t.level_offset;
  c.layer_bytes = t.layer_bytes;
  c.last_level = int32_t(t.levels) - 1;
  if constexpr (kDirect<F>) {
    if (sb.valid && takes_direct(t, sb, a)) {
      if ((sb.direct & kDirectLinear) != 0) {
        sample_direct<F, true>(c, a, out);
      } else {
        sample_direct<F, false>(c, a, out);
      }
      *(a.texels != nullptr ? a.texels : &texel_counter()) += c.texels;
      return;
    }
  }
  c.compare = kIsDepth<F> && a.compare && c.s->compare_enable && a.reference != nullptr;
  if constexpr (kKeyable<F>) {
    if (c.s->color_key_enable) {
      const auto& k = c.s->color_key;
      c.keyed = true;
      c.key = F == Format::kBGRA8_UNORM ? int32_t(k[2]) | int32_t(k[1]) << 8 | int32_t(k[0]) << 16
                                        : int32_t(k[0]) | int32_t(k[1]) << 8 | int32_t(k[2]) << 16;
    }
  }
  for (int k = 0; k < 4; ++k) c.border[k] = hn::Set(d, c.s->border_color[k]);
  const size_t n = hn::Lanes(d);
  for (size_t first = 0; first < a.lanes; first += n) {
    if (t.type == TextureType::kCube && a.op != SampleOp::kFetch) {
      sample_cube<F>(c, a, first, out);
    } else {
      sample_vector<F>(c, a, first, out);
    }
  }
  *(a.texels != nullptr ? a.texels : &texel_counter()) += c.texels;
}

void SampleEmpty(const TextureBinding&, const SamplerBinding&, const SampleArgs& a, float* out) {
  for (size_t i = 0; i < 4 * size_t(a.lanes); ++i) out[i] = 0.0f;
}

SampleFn SampleFor(Format f) {
  switch (f) {
    case Format::kR8_UNORM: return &Sample<Format::kR8_UNORM>;
    case Format::kRGBA8_UNORM: return &Sample<Format::kRGBA8_UNORM>;
    case Format::kRGBA32_FLOAT: return &Sample<Format::kRGBA32_FLOAT>;
    case Format::kD32_FLOAT: return &Sample<Format::kD32_FLOAT>;
    case Format::kD24_UNORM_S8_UINT: return &Sample<Format::kD24_UNORM_S8_UINT>;
    case Format::kBGRA8_UNORM: return &Sample<Format::kBGRA8_UNORM>;
    case Format::kRGBA8_SRGB: return &Sample<Format::kRGBA8_SRGB>;
    case Format::kRGB565_UNORM: return &Sample<Format::kRGB565_UNORM>;
    case Format::kRG8_UNORM: return &Sample<Format::kRG8_UNORM>;
    case Format::kRGBA16_FLOAT: return &Sample<Format::kRGBA16_FLOAT>;
    case Format::kD16_UNORM: return &Sample<Format::kD16_UNORM>;
    case Format::kD32_FLOAT_S8_UINT: return &Sample<Format::kD32_FLOAT_S8_UINT>;
    default: return nullptr;
  }
}
// This target's kernels, for the dispatch below.
struct TargetSampling {
  SampleFn (*for_format)(Format);
  SampleFn empty;
  uint32_t lanes;
};
TargetSampling Kernels() { return {&SampleFor, &SampleEmpty, uint32_t(hn::Lanes(D()))}; }

}  // namespace tessera::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace tessera::detail {

void fill_level_tables(TextureBinding& b) {
  for (uint32_t l = 0; l < 16; ++l) {
    const uint32_t k = l < b.levels ? l : 0;
    b.level_width[l] = int32_t(b.level[k].width);
    b.level_height[l] = int32_t(b.level[k].height);
    b.level_offset[l] = int32_t(b.level[k].data - b.level[0].data);
  }
  b.layer_bytes = int32_t(b.level[0].layer_bytes);
  auto is_pow2 = [](uint32_t n) { return n != 0 && (n & (n - 1)) == 0; };
  b.pow2 = b.levels > 0 && is_pow2(b.level[0].width) && is_pow2(b.level[0].height);
  const bool plain = b.type == TextureType::k2D && b.levels > 0;
  b.direct = !plain                                ? 0
             : b.format == Format::kRGBA8_UNORM ? 1
             : b.format == Format::kBGRA8_UNORM ? 2
             : b.format == Format::kRGBA8_SRGB  ? 3
             : b.format == Format::kRGBA32_FLOAT ? 4
             : b.format == Format::kRGBA16_FLOAT ? 5
                                                : 0;
}

uint64_t take_texel_count() {
  const uint64_t n = t_texels_sampled;
  t_texels_sampled = 0;
  return n;
}

uint8_t direct_modes(const SamplerDesc& s) {
  if (s.max_anisotropy > 1.0f || s.color_key_enable || s.address_u == AddressMode::kClampToBorder ||
      s.address_v == AddressMode::kClampToBorder)
    return 0;
  // The level of detail matters (mipmaps, or a filter for each side of
  // lambda = 0): sample() takes its inline path with mips.
  const bool lod = s.mipmap_mode != MipmapMode::kNone || s.mag_filter != s.min_filter;
  if (s.mag_filter != s.min_filter) return kDirectTrilinear;
  const uint8_t filter = s.min_filter == Filter::kLinear ? kDirectLinear : kDirectNearest;
  return uint8_t(filter | (s.mipmap_mode == MipmapMode::kNone ? kDirectAnyLevels : 0) |
                 (lod ? kDirectTrilinear : 0));
}

namespace {
// The kernels of a Highway target bit; nothing when it was not compiled.
struct Sampling {
  SampleFn (*for_format)(Format) = nullptr;
  SampleFn empty = nullptr;
  uint32_t lanes = 0;
};
template <class T>
Sampling from(T k) {
  return {k.for_format, k.empty, k.lanes};
}
Sampling sampling_for(int64_t target) {
  switch (target) {
#if HWY_TARGETS & HWY_AVX3
    case HWY_AVX3: return from(N_AVX3::Kernels());
#endif
#if HWY_TARGETS & HWY_AVX2
    case HWY_AVX2: return from(N_AVX2::Kernels());
#endif
#if HWY_TARGETS & HWY_SSE4
    case HWY_SSE4: return from(N_SSE4::Kernels());
#endif
#if HWY_TARGETS & HWY_SSSE3
    case HWY_SSSE3: return from(N_SSSE3::Kernels());
#endif
#if HWY_TARGETS & HWY_NEON
    case HWY_NEON: return from(N_NEON::Kernels());
#endif
#if HWY_TARGETS & HWY_EMU128
    case HWY_EMU128: return from(N_EMU128::Kernels());
#endif
    default: return {};
  }
}
}  // namespace

SampleFn sample_fn_for(int64_t target, Format f) {
  const Sampling k = sampling_for(target);
  return k.for_format != nullptr ? k.for_format(f) : nullptr;
}
SampleFn empty_sample_fn(int64_t target) { return sampling_for(target).empty; }
uint32_t sample_lanes_for(int64_t target) { return sampling_for(target).lanes; }

}  // namespace tessera::detail
#endif
