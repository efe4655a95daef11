// The built-in procedural sky's model (environment.hpp's SkyDesc): what a
// direction's radiance needs that does not depend on the direction, made
// once per SkyDesc, and its closed form along a direction. sky.cpp holds
// both; prefilter_sky and sky_radiance evaluate it in double, and the scene
// renderer hands it in float to the sky shader (sky_shader.cpp), which
// evaluates the same form per pixel for the background.
#pragma once

#include "tessera/environment.hpp"

namespace tessera::scene::detail {

// Linear RGB colours, in double.
struct SkyModel {
  double sun[3];
  double zenith[3], horizon[3], band[3];
  double glow_wide[3], glow_tight[3];  // times t^8 and the aureole lobe, t = (1 + cos gamma) / 2
  double haze = 0;
  double ground[3];
  double sun_irradiance[3];
};

SkyModel make_sky_model(const SkyDesc& sky);
// Unit-normalized (zero: up) before use.
Vec3f sky_model_radiance(const SkyModel& m, Vec3f dir);
// The direction towards the sun as used (NaN and zero taken care of).
Vec3f sun_direction_of(const SkyDesc& sky);

}  // namespace tessera::scene::detail
