// The texture filters the tessera command names (--filter, the viewer's F
// key): nearest, bilinear, trilinear, aniso2, aniso4, aniso8 and aniso16,
// as the sampler each stands for.
#pragma once

#include <string>

#include "tessera/types.hpp"

namespace tessera::viewer {

// The sampler `name` stands for; false for any other name.
inline bool sampler_for_filter(const std::string& name, SamplerDesc* out) {
  SamplerDesc s;  // trilinear
  if (name == "nearest") {
    s.mag_filter = s.min_filter = Filter::kNearest;
    s.mipmap_mode = MipmapMode::kNone;
  } else if (name == "bilinear") {
    s.mipmap_mode = MipmapMode::kNone;
  } else if (name == "trilinear") {
  } else if (name == "aniso2" || name == "aniso4" || name == "aniso8" || name == "aniso16") {
    s.max_anisotropy = float(std::stoi(name.substr(5)));
  } else {
    return false;
  }
  *out = s;
  return true;
}

}  // namespace tessera::viewer
