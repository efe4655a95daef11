// What the tone-map shader (tone_map.cpp, compiled per SIMD target) and its
// host side and scalar reference (post.cpp) share: the compiled program, and
// the uniforms and the curves' constants, which are the output stage's
// (output/tone_curve.hpp: a colour attachment's output applies them too).
#pragma once

#include <cstdint>

#include "output/tone_curve.hpp"
#include "tessera/program.hpp"

namespace tessera::post::detail {

// The output stage's (output/tone_curve.hpp).
using tessera::detail::kAcesA0;
using tessera::detail::kAcesA1;
using tessera::detail::kAcesB0;
using tessera::detail::kAcesB1;
using tessera::detail::kAcesB2;
using tessera::detail::kAcesInput;
using tessera::detail::kAcesOutput;
using tessera::detail::kMaxInput;
using tessera::detail::ToneMapUniforms;

// The shader: a full-screen triangle whose fragments fetch texel (x, y) of
// texture 0 and write it tone-mapped to colour 0.
tessera::Program ToneMapShader_program();

}  // namespace tessera::post::detail
