// Stage 13, blit: the MSAA resolve. Each pixel of a one-sample texture
// becomes the mean of the same pixel's samples in a multisampled texture of
// its format and size: floats summed in sample order times 1 / samples
// (RGBA16F: the halves widened, the mean rounded to the nearest half),
// UNORM bytes rounded half up, sRGB and RGB565 as the comments below give
// them. The floats and bytes go through resolve_simd.cpp's kernels, the
// rest through the scalar rules here; runs of elements are spread over the
// device's threads. Called by Device::resolve (src/device/device.cpp).
#include <algorithm>
#include <cstdint>
#include <string>

#include "blit/blitter.hpp"
#include "blit/resolve_simd.hpp"
#include "core/errors.hpp"
#include "core/thread_pool.hpp"
#include "output/blend.hpp"

namespace tessera::detail {

namespace {

uint16_t load_u16(const uint8_t* p) { return uint16_t(p[0] | p[1] << 8); }

// sRGB: colour averaged in linear (sum in sample order times 1 / samples)
// and encoded again; alpha as UNORM. Elements are bytes.
void resolve_srgb8(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane, uint32_t n) {
  const float scale = 1.0f / float(n);
  for (size_t i = first; i < first + count; ++i) {
    if (i % 4 == 3) {
      uint32_t sum = 0;
      for (uint32_t s = 0; s < n; ++s) sum += in[s * plane + i];
      out[i] = uint8_t((sum + n / 2) / n);
      continue;
    }
    float sum = 0.0f;
    for (uint32_t s = 0; s < n; ++s) sum += detail::srgb8_to_linear(in[s * plane + i]);
    out[i] = detail::linear_to_srgb8(sum * scale);
  }
}

// RGB565: each 5- or 6-bit field the rounded mean of the samples' values.
// Elements are pixels.
void resolve_rgb565(const uint8_t* in, uint8_t* out, size_t first, size_t count, size_t plane, uint32_t n) {
  for (size_t i = first; i < first + count; ++i) {
    uint32_t r = 0, g = 0, bl = 0;
    for (uint32_t s = 0; s < n; ++s) {
      const uint16_t v = load_u16(in + (s * plane + i) * 2);
      r += v >> 11, g += (v >> 5) & 63, bl += v & 31;
    }
    const uint16_t v = uint16_t(((r + n / 2) / n) << 11 | ((g + n / 2) / n) << 5 | ((bl + n / 2) / n));
    out[2 * i] = uint8_t(v), out[2 * i + 1] = uint8_t(v >> 8);
  }
}

}  // namespace

Status resolve(const TextureStorage& src, TextureStorage& dst, ThreadPool& pool, int64_t target) {
  if (src.desc.format != dst.desc.format || src.desc.width != dst.desc.width || src.desc.height != dst.desc.height)
    return invalid(ErrorCode::kInvalidArgument, std::string("resolve: the textures differ (") +
                                                    to_string(src.desc.format) + " " +
                                                    size_text(src.desc.width, src.desc.height) + " and " +
                                                    to_string(dst.desc.format) + " " +
                                                    size_text(dst.desc.width, dst.desc.height) + ")");
  if (dst.desc.samples != 1)
    return invalid(ErrorCode::kInvalidArgument, "resolve: the destination must have one sample per pixel");
  const Format f = src.desc.format;
  if (!is_color_format(f))
    return invalid(ErrorCode::kUnsupported, std::string("resolve: ") + to_string(f) +
                                                " textures cannot be resolved (colour formats only)");
  const uint32_t n = src.desc.samples;
  const size_t pixels = size_t(src.desc.width) * src.desc.height;
  const size_t bytes = pixels * bytes_per_pixel(f);
  const uint8_t* in = src.plane.data();
  uint8_t* out = dst.plane.data();
  // The runs of elements (channels; RGB565: pixels) one job resolves: a
  // fixed size, so that which elements share a vector never depends on
  // the thread count.
  constexpr size_t kRun = size_t(1) << 15;
  const ResolveSimd simd = resolve_simd_for(target);
  ResolveRunFn run = nullptr;
  size_t elements = bytes, plane = bytes;
  if (f == Format::kRGBA32_FLOAT || f == Format::kRGBA16_FLOAT) {
    run = f == Format::kRGBA16_FLOAT ? simd.halves : simd.floats;
    elements = plane = pixels * 4;
  } else if (f == Format::kRGBA8_SRGB) {
    run = &resolve_srgb8;
  } else if (f == Format::kRGB565_UNORM) {
    run = &resolve_rgb565;
    elements = plane = pixels;
  } else {
    run = simd.bytes;
  }
  if (run == nullptr) return invalid(ErrorCode::kUnsupported, "resolve: no kernel for the device's SIMD target");
  const uint32_t jobs = uint32_t((elements + kRun - 1) / kRun);
  pool.run(jobs, [&](uint32_t job, uint32_t) {
    const size_t first = size_t(job) * kRun;
    run(in, out, first, std::min(kRun, elements - first), plane, n);
  });
  return {};
}

}  // namespace tessera::detail
