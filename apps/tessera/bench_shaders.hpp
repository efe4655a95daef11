// Shaders of the benchmark scenes (bench_shaders.cpp): vertex colours,
// interpolated, with positions through one matrix.
#pragma once

#include "tessera/math.hpp"
#include "tessera/program.hpp"

namespace tessera::app {

struct BenchUniforms {
  Mat4f mvp;
};

// Attributes {Vec3 pos, Vec4 color}; colour smooth, position mvp * (pos, 1).
Program VertexColor_program();

}  // namespace tessera::app
