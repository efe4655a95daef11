// Shaders the tests draw with, compiled for every SIMD target
// (test_shaders.cpp). Positions are multiplied by TestUniforms::mvp; tests
// that work in clip or window space pass the identity or an ortho matrix.
#pragma once

#include "tessera/math.hpp"
#include "tessera/program.hpp"

namespace tessera::test {

struct TestUniforms {
  Mat4f mvp;
  Vec4f color{1, 1, 1, 1};
  Vec4f params{0, 0, 0, 0};
};

// Attributes {Vec4 pos, Vec4 color}; smooth colour out.
Program ClipColor_program();
// The same with the colour Flat (provoking vertex).
Program FlatColor_program();
// Attributes {Vec4 pos, Vec4 value}; three outputs: value smooth,
// no-perspective and flat (for RGBA32F targets).
Program Probe_program();
// Attributes {Vec4 pos, Vec4 value}; out (dFdx v.x, dFdy v.x, dFdx v.y, dFdy v.y).
Program Derivs_program();
// Attributes {Vec4 pos, Vec4 color}; discards where color.x < params.x.
Program Discard_program();
// Attributes {Vec4 pos, Vec4 color}; writes depth = color.w, colour = color.
Program DepthOut_program();
// Attributes {Vec4 pos, Vec4 color, Vec4 offset (per instance)}; pos + offset.
Program Instanced_program();
// Attributes {Vec4 pos, Vec4 value}; three outputs: value (no-perspective),
// (exp2 v.x, log2 v.y, sin v.z, cos v.z), (pow(v.y, v.w), sqrt v.y,
// inversesqrt v.y, fract v.z): the shading language's own maths, read back.
Program Funcs_program();
// Attributes {Vec4 pos, Vec4 color}; writes the sample mask: a pixel keeps
// its sample only where color.x >= params.x (one sample per pixel).
Program SampleMask_program();
// Attributes {Vec4 pos}; uniform colour; red when front-facing, blue when
// back-facing if params.x != 0.
Program Solid_program();
// Attributes {Vec4 pos, Vec4 color, Vec4 color1}; two outputs, both flat:
// color and color1.
Program DualColor_program();
// Multisampling. Attributes {Vec4 pos, Vec4 value}; two outputs: value
// smooth and value Centroid<> (RGBA32F targets).
Program CentroidProbe_program();
// Attributes {Vec4 pos}; out (frag_coord.x, frag_coord.y, frag_coord.z, 1).
Program FragCoord_program();
// Attributes {Vec4 pos}; uniform colour, sample mask int(params.x).
Program SampleBits_program();
// Attributes {Vec4 pos, Vec4 color}; eight outputs, flat: output t is
// (color[t % 4], color[(t + 1) % 4], t / 7, (8 - t) / 8).
Program EightColor_program();

}  // namespace tessera::test
