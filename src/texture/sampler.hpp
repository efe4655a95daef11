// Stage 11, texture sampling: the kernels behind a shader's sample(),
// sample_lod(), sample_compare(), gather() and texel_fetch() (shader_textures.hpp),
// compiled for every SIMD target and chosen per texture format when a
// draw binds its textures. One call samples a whole vector of lanes (whole
// 2 x 2 quads), so the cost of the indirect call is paid per vector, never
// per sample. Everything the filtering does follows SamplerDesc's comment
// (types.hpp), which is the Vulkan specification's texel filtering; a
// scalar double-precision reference of the same rules is in
// tests/support/reference_sampler.cpp.
#pragma once

#include <cstdint>

#include "tessera/detail/contract.hpp"

namespace tessera::detail {

// The kernel for textures of format f on a Highway target bit (nullptr when
// that target was not compiled or f cannot be sampled).
SampleFn sample_fn_for(int64_t target, Format f);
// An empty binding's kernel: every lane reads zero.
SampleFn empty_sample_fn(int64_t target);
// Lanes one call of that target's kernels takes (SampleArgs::lanes), the
// width of the shader's lane type there.
uint32_t sample_lanes_for(int64_t target);

// Fills binding's level tables (level_width ... layer_bytes) from its
// level views, and its direct kind from its format and type.
void fill_level_tables(TextureBinding& binding);
// SamplerBinding::direct for a sampler.
uint8_t direct_modes(const SamplerDesc& sampler);

// Texels the kernels have read on this thread since the last call (the
// back end adds them to its worker's FrameStats after each tile).
uint64_t take_texel_count();

// Bytes a sampled texture's plane is allocated beyond its texels, so that
// a 32-bit gather of its last 1- or 2-byte texel stays inside it.
inline constexpr size_t kTexelPadding = 16;
// The largest plane the kernels address (32-bit byte offsets).
inline constexpr size_t kMaxSampledBytes = (size_t(1) << 31) - 64;

}  // namespace tessera::detail
