// The output transform's constants and uniforms (types.hpp's ToneMapDesc as
// the SIMD code takes it), shared by the tone-map shader (src/post), the
// tile store's output (tile_output_simd.cpp) and the scalar reference
// (src/post/post.cpp). The curve itself, per SIMD target, is
// tone_curve-inl.hpp.
#pragma once

#include <cstdint>
#include <string>

#include "tessera/types.hpp"

namespace tessera::detail {

struct ToneMapUniforms {
  float exposure = 1.0f;
  uint32_t curve = 0;        // ToneMap
  uint32_t encode_srgb = 0;  // 1 on RGBA8_UNORM targets: write the sRGB byte's value
  uint32_t composite = 0;    // ToneMapDesc::composite
  float background[4] = {};  // ToneMapDesc::background
};

// After exposure, inputs are clamped to [0, kMaxInput]: +inf becomes a
// finite value every curve takes to 1, and the ACES fit's v * v (v about
// 2^60 at most, as each row of the input matrix sums to 1) stays near
// 2^120, far from float's 2^128.
inline constexpr float kMaxInput = 0x1p60f;

// Stephen Hill's fit of the ACES RRT + ODT (BakingLab's ACES.hlsl, by MJP
// and David Neubelt, MIT licence), as rows applied to column vectors:
// kAcesInput takes linear sRGB through XYZ, the D65-to-D60 adaptation and
// AP1 to the RRT's saturation step; per channel the rational fit
//   f(v) = (v (v + a0) - a1) / (v (b0 v + b1) + b2)
// of the RRT and ODT; kAcesOutput takes the ODT's saturation step through
// XYZ and D60-to-D65 back to linear sRGB. Then a clamp to [0, 1].
inline constexpr float kAcesInput[3][3] = {
    {0.59719f, 0.35458f, 0.04823f},
    {0.07600f, 0.90834f, 0.01566f},
    {0.02840f, 0.13383f, 0.83777f},
};
inline constexpr float kAcesOutput[3][3] = {
    {1.60475f, -0.53108f, -0.07367f},
    {-0.10208f, 1.10813f, -0.00605f},
    {-0.00327f, -0.07276f, 1.07602f},
};
inline constexpr float kAcesA0 = 0.0245786f, kAcesA1 = 0.000090537f;
inline constexpr float kAcesB0 = 0.983729f, kAcesB1 = 0.4329510f, kAcesB2 = 0.238081f;

// The uniforms of `desc`; encode_srgb for an RGBA8_UNORM destination.
ToneMapUniforms tone_map_uniforms(const ToneMapDesc& desc, bool encode_srgb);
// Why `desc` cannot be applied (an empty string when it can): the exposure,
// the curve's value, the background's channels when compositing.
std::string tone_map_problem(const ToneMapDesc& desc);

}  // namespace tessera::detail
