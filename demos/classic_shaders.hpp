// Shaders of the classic scene (classic_shaders.cpp) and their uniforms.
#pragma once

#include "tessera/math.hpp"
#include "tessera/program.hpp"

namespace tessera::demos {

struct LitUniforms {
  Mat4f view_proj;
  Mat4f model;
  Vec4f light_dir;   // towards the light, world space, w unused
  Vec4f eye;         // camera position, world space
  Vec4f base_color;  // multiplies the vertex colour
  Vec4f params;      // x: checker scale (0: none), y: specular strength, z: shininess,
                     // w: texture 0's repeats per unit over x-z (0: untextured)
};

Program Lit_program();

}  // namespace tessera::demos
