// The consumer's shader: a colour gradient from vertex colours, tinted by a
// uniform, with a procedural stripe from the fragment position.
#pragma once

#include <tessera/math.hpp>
#include <tessera/program.hpp>

namespace consumer {

struct GradientUniforms {
  tessera::Vec4f tint;
  float stripe_width;
};

tessera::Program Gradient_program();

}  // namespace consumer
