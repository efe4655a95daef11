// Stage 13, blit: the accumulation buffer of OpenGL's glAccum, an RGBA32F
// texture that a colour texture's texels (as a shader reads them) are
// added, loaded or scaled into, and returned from as a draw stores colour.
// Called by Device::accumulate (src/device/device.cpp).
#include <string>

#include "blit/blitter.hpp"
#include "blit/texel_convert.hpp"
#include "core/errors.hpp"

namespace tessera::detail {

Status accumulate(AccumOp op, TextureStorage& accum, TextureStorage& color, float value) {
  if (accum.desc.samples != 1 || color.desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "accumulate: multisampled textures must be resolved first");
  if (accum.desc.format != Format::kRGBA32_FLOAT)
    return invalid(ErrorCode::kInvalidArgument, std::string("accumulate: the accumulation texture is ") +
                                                    to_string(accum.desc.format) + "; it must be RGBA32_FLOAT");
  if (!is_color_format(color.desc.format))
    return invalid(ErrorCode::kInvalidArgument,
                   std::string("accumulate: ") + to_string(color.desc.format) + " is not a colour format");
  if (accum.desc.width != color.desc.width || accum.desc.height != color.desc.height)
    return invalid(ErrorCode::kInvalidSize, "accumulate: the textures differ in size (" +
                                                size_text(accum.desc.width, accum.desc.height) + " and " +
                                                size_text(color.desc.width, color.desc.height) + ")");
  const size_t pixels = size_t(accum.desc.width) * accum.desc.height;
  float* acc = reinterpret_cast<float*>(accum.plane.data());
  uint8_t* bytes = color.plane.data();
  const Format f = color.desc.format;
  const uint32_t bpp = bytes_per_pixel(f);
  for (size_t i = 0; i < pixels; ++i) {
    float* A = acc + 4 * i;
    float C[4];
    texel_to_float(f, bytes + bpp * i, C);
    switch (op) {
      case AccumOp::kAccumulate:
        for (int k = 0; k < 4; ++k) A[k] += value * C[k];
        break;
      case AccumOp::kLoad:
        for (int k = 0; k < 4; ++k) A[k] = value * C[k];
        break;
      case AccumOp::kAdd:
        for (int k = 0; k < 4; ++k) A[k] += value;
        break;
      case AccumOp::kMultiply:
        for (int k = 0; k < 4; ++k) A[k] *= value;
        break;
      case AccumOp::kReturn: {
        float r[4];
        for (int k = 0; k < 4; ++k) r[k] = value * A[k];
        float_to_texel(f, r, bytes + bpp * i);
        break;
      }
    }
  }
  return {};
}

}  // namespace tessera::detail
