// Full-frame passes after a frame is rendered (docs/architecture.md's stage 14,
// src/post): each one draws a full-screen triangle through the pipeline, so it
// runs on all the device's threads and SIMD lanes and gives the same bits for
// any thread count. The first is the output transform, which turns a linear
// HDR colour target into the displayable image: exposure, a tone curve, sRGB.
#pragma once

#include <array>
#include <cstdint>

#include "tessera/device.hpp"
#include "tessera/math.hpp"
#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera::post {

// The curves and the description live with the device's types, which a
// colour attachment's output shares (types.hpp).
using tessera::ToneMap;
using tessera::ToneMapDesc;

// The output transform pass. Created once per device (it holds the pipeline
// and the full-screen triangle's buffer), then applied any number of times.
// The device must outlive it; the destructor gives its resources back to the
// device (unless a pass is open then: they stay until the device goes).
class ToneMapper {
 public:
  static Result<ToneMapper> create(Device& device);

  ToneMapper(ToneMapper&& other) noexcept;
  ToneMapper& operator=(ToneMapper&& other) noexcept;
  ToneMapper(const ToneMapper&) = delete;
  ToneMapper& operator=(const ToneMapper&) = delete;
  ~ToneMapper();

  // Level 0, layer 0 of src to level 0, layer 0 of dst, the same size.
  // src: single-sample 2D RGBA16_FLOAT or RGBA32_FLOAT, linear scene colour.
  // dst: single-sample 2D and not src, one of
  //   RGBA8_SRGB    display-referred linear colour, which the target's
  //                 format encodes to sRGB on the write;
  //   RGBA8_UNORM   the same bytes, the pass encoding sRGB itself;
  //   RGBA16_FLOAT, RGBA32_FLOAT  display-referred linear, not encoded.
  // Not while a pass is open: it runs one pass to completion. Each colour
  // channel, after exposure and before the curve: NaN and negative values
  // become 0, +inf (and anything past 2^60) becomes 2^60, which every
  // curve takes to 1. Alpha is copied, clamped to [0, 1] (NaN to 0), and
  // with desc.composite becomes the composited alpha. The curve and the
  // compositing are those of tone_map_reference and
  // tone_map_pixel_reference, with the same float operations.
  Status apply(Texture src, Texture dst, const ToneMapDesc& desc);

 private:
  ToneMapper(Device* device, Buffer triangle, Pipeline pipeline)
      : device_(device), triangle_(triangle), pipeline_(pipeline) {}
  void release();

  Device* device_ = nullptr;
  Buffer triangle_{};
  Pipeline pipeline_{};
};

// The curves on one value, in scalar code, for tests and documentation:
// exposure, the input rules of ToneMapper::apply, then the curve. The pass
// gives the same result within float rounding (in fact the same bits).
Vec3f tone_map_reference(Vec3f linear, const ToneMapDesc& desc);
// One whole pixel as the pass makes it, before any sRGB encoding: alpha's
// rules, then the curve, and with desc.composite the division by alpha and
// the compositing over the background.
Vec4f tone_map_pixel_reference(Vec4f src, const ToneMapDesc& desc);

}  // namespace tessera::post
