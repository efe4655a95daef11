// The output transform's host side (tone_curve.hpp): a description's checks
// and its uniforms.
#include "output/tone_curve.hpp"

#include <cmath>

namespace tessera::detail {

ToneMapUniforms tone_map_uniforms(const ToneMapDesc& desc, bool encode_srgb) {
  return ToneMapUniforms{.exposure = desc.exposure,
                         .curve = uint32_t(desc.curve),
                         .encode_srgb = encode_srgb ? 1u : 0u,
                         .composite = desc.composite ? 1u : 0u,
                         .background = {desc.background[0], desc.background[1], desc.background[2],
                                        desc.background[3]}};
}

std::string tone_map_problem(const ToneMapDesc& desc) {
  if (!(std::isfinite(desc.exposure) && desc.exposure > 0.0f))
    return "exposure must be finite and above 0, not " + std::to_string(desc.exposure);
  if (uint8_t(desc.curve) > uint8_t(ToneMap::kNone))
    return "the curve holds an unknown value " + std::to_string(int(desc.curve));
  for (float v : desc.background)
    if (desc.composite && !(v >= 0.0f && v <= 1.0f))
      return "the background's channels must be within 0..1 (display-referred), not " + std::to_string(v);
  return {};
}

}  // namespace tessera::detail
