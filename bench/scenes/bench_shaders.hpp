// Shaders of the benchmark scenes (bench_shaders.cpp): vertex colours,
// interpolated, optionally times a texture, with positions through one
// matrix.
#pragma once

#include "tessera/math.hpp"
#include "tessera/program.hpp"

namespace tessera::bench {

struct BenchUniforms {
  Mat4f mvp;
};

// Attributes {Vec3 pos, Vec4 color}; colour smooth, position mvp * (pos, 1).
Program VertexColor_program();
// Attributes {Vec3 pos, Vec4 color, Vec2 uv}: the colour times texture 0
// at uv through sampler 0.
Program TexturedColor_program();
// Attributes {Vec3 pos, Vec2 uv}: texture 0 at uv through sampler 0.
Program Textured_program();

}  // namespace tessera::bench
