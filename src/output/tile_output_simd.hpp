// Stage 12's output on SIMD lanes: a colour attachment's output
// (types.hpp), made as its tile is stored for the last time. Each pixel's
// samples are averaged as Device::resolve averages them, taken through the
// output transform (tone_curve-inl.hpp) and encoded to sRGB bytes, so the
// HDR tile never goes through memory. tile_output_simd.cpp compiles it once
// per SIMD target; the tile store (tile_buffer.cpp) writes the bytes out.
#pragma once

#include <cstddef>
#include <cstdint>

#include "output/tone_curve.hpp"

namespace tessera::detail {

// `blocks` whole blocks of an RGBA32F tile (contract.hpp's block layout:
// block b's channel c at tile + b * 64 + c * 16, sample s a further
// s * sample_floats on) to out[b * 16 + lane], RGBA8 packed as the tile
// layout holds it: sRGB bytes of the colour, alpha as UNORM. With several
// samples each channel is their sum in sample order from +0 times
// 1 / samples, rounded to a half with `half` (an RGBA16F attachment):
// what storing the samples and resolving them gives, bit for bit. With
// `clear` (the four channels as the tile holds the attachment's clear
// colour), a block whose every sample holds exactly those bits is
// clear_out, the kernel's own result for them, without the arithmetic.
using ToneMapTileFn = void (*)(const float* tile, size_t sample_floats, uint32_t samples, size_t blocks, bool half,
                               const ToneMapUniforms& u, const float* clear, uint32_t clear_out, uint32_t* out);

// The kernel compiled for a Highway target bit (nullptr if none).
ToneMapTileFn tone_map_tile_for(int64_t target);

}  // namespace tessera::detail
