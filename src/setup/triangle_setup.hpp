// Stage 6, setup: from window-space vertices to what the rasterizer and the
// fragment kernel need: positions snapped to 1/256 pixel, the three edge
// functions with the top-left rule folded in, the pixel bounds inside the
// scissor, and interpolants for depth, 1/w and every varying. Lines and points
// become window-space quads first and share the triangle path. Called by the
// front end (src/device/front_end.cpp) after clipping and the divide by w.
#pragma once

#include <cstdint>

#include "tessera/detail/contract.hpp"

namespace tessera::detail {

// 8 sub-pixel bits: positions within the +-32768 px guard band are 24-bit
// signed integers, so an edge value A*x + B*y + C needs at most
// 25 + 24 + 1 = 50 bits: 64-bit arithmetic at block corners; 32-bit steps
// only where |A| + |B| keeps a block's range below 2^31 (src/raster).
inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixelScale = 1 << kSubpixelBits;
inline constexpr int kSubpixelHalf = kSubpixelScale / 2;

// A vertex after the divide by w and the viewport transform.
struct WinVertex {
  float x = 0, y = 0;   // pixels, y down
  float z = 0;          // window depth in [min_depth, max_depth]
  float inv_w = 1;      // 1 / w_clip
  const float* varyings = nullptr;
};

struct ViewportTransform {
  float scale_x = 1, offset_x = 0;
  float scale_y = 1, offset_y = 0;
  float scale_z = 0.5f, offset_z = 0.5f;
};

// Pixel rectangle [x0, x1) x [y0, y1): the scissor within the render target.
struct PixelRect {
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct SetupParams {
  ViewportTransform viewport;
  PixelRect scissor;
  Cull cull = Cull::kNone;
  FrontFace front_face = FrontFace::kCounterClockwise;
  uint32_t varying_count = 0;
  const Interp* interp = nullptr;
  // PipelineDesc::affine: 1/w is 1 across every triangle and smooth
  // varyings interpolate linearly in screen space.
  bool affine = false;
  // The smallest and largest sample offset within a pixel, either axis, in
  // 1/256 pixel (contract.hpp's table): pixel bounds take every pixel one of
  // whose samples may be inside, and exact barycentrics allow for the span.
  int32_t sample_lo = 128, sample_hi = 128;
};

enum class SetupResult : uint8_t { kEmitted, kCulledFace, kCulledZeroArea, kCulledScissor };

// The offset types.hpp's DepthBias gives a set-up triangle, in double from
// its plane: added to its depth at vertex 0, so every sample moves by it.
// `unorm_bits`: the depth buffer's UNORM bits (24 or 16), 0 for float depth.
double depth_bias_offset(const TriangleSetup& tri, const DepthBias& bias, uint32_t unorm_bits);
void apply_depth_bias(TriangleSetup* tri, const DepthBias& bias, uint32_t unorm_bits);

// Divide by w and apply the viewport: posClip must have w > 0 (clipping
// guarantees it) and land inside the guard band.
WinVertex to_window(const float* pos_clip, const ViewportTransform& vt, const float* varyings);

// Sets up triangle (v0, v1, v2). Flat varyings take their values from
// `provoking` (the primitive's first vertex before clipping; null: v0's).
// `cull` says whether face culling applies (not for the quads of lines and
// points). Writes a TriangleSetup followed by params.varying_count Interpolants.
SetupResult setup_triangle(const WinVertex v[3], const SetupParams& params, bool cull,
                           const float* provoking, TriangleSetup* out);

// The two halves of setup_triangle, for the SIMD setup to share: the integer
// part (culling, bounds, edges, flags, vertex deltas) from snapped positions,
// which reports whether vertices 1 and 2 were swapped to make the area
// positive; and the interpolants (z, 1/w, varyings) in that order.
SetupResult setup_edges(const int32_t xs[3], const int32_t ys[3], const SetupParams& params, bool cull,
                        TriangleSetup* out, bool* swapped);
void setup_interpolants(const WinVertex v[3], bool swapped, const SetupParams& params,
                        const float* provoking, TriangleSetup* out);
// A window coordinate snapped to 1/256 pixel.
int32_t snap_coordinate(float v);

// Face culling alone, for triangles drawn as lines or points: kEmitted when
// the triangle is kept; `front` (if set) receives its facing.
SetupResult cull_triangle(const WinVertex v[3], const SetupParams& params, bool* front = nullptr);

// Bytes of one TriangleSetup with its interpolants, rounded up so that
// records laid end to end keep TriangleSetup's alignment.
inline size_t setup_bytes(uint32_t varying_count) {
  const size_t bytes = sizeof(TriangleSetup) + varying_count * sizeof(Interpolant);
  return (bytes + alignof(TriangleSetup) - 1) & ~(alignof(TriangleSetup) - 1);
}

// A 1-pixel-wide line as a parallelogram: offset by half a pixel either side
// along the minor axis (OpenGL's aliased line rule), so an x-major line lights
// one pixel per column, ends half-open by the top-left rule. Writes the two
// triangles' vertices (6) to `tris`; flat varyings come from a.
void line_quad(const WinVertex& a, const WinVertex& b, WinVertex tris[6]);

// A point of `size` pixels as an axis-aligned square around its centre.
void point_quad(const WinVertex& p, float size, WinVertex tris[6]);

}  // namespace tessera::detail
