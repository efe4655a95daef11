// Test helpers that drive a Device end to end: upload vertices and indices,
// draw with one of the test shaders, and read the targets back, so each
// test states only its geometry and what it expects.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "support/test_shaders.hpp"
#include "tessera/detail/contract.hpp"
#include "tessera/device.hpp"

namespace tessera::test {

struct DrawSpec {
  Program program;
  PipelineDesc pipeline{};
  std::vector<float> vertices;      // interleaved floats, binding 0
  std::vector<float> instances;     // per-instance floats, binding 1 (Instanced shader)
  std::vector<uint32_t> indices;    // empty: not indexed
  IndexType index_type = IndexType::kUint32;
  uint32_t first = 0;
  uint32_t count = 0;               // 0: all indices or vertices
  int32_t base_vertex = 0;
  uint32_t instance_count = 1;
  TestUniforms uniforms{};
};

struct TargetSpec {
  uint32_t width = 64, height = 64;
  Format color = Format::kRGBA8_UNORM;
  uint32_t color_count = 1;
  Format depth = Format::kUndefined;
  std::array<float, 4> clear_color{0, 0, 0, 0};
  float clear_depth = 1.0f;
  Viewport viewport{};
  Scissor scissor{};
  uint32_t samples = 1;  // every attachment; read back with all its samples
};

struct Rendered {
  std::vector<std::vector<std::byte>> color;  // per target, as read_texture gives it
  std::vector<std::byte> depth;
  FrameStats stats;
};

// Floats per vertex of the {Vec4 pos, Vec4 color} shaders.
inline constexpr uint32_t kPosColorFloats = 8;

// Renders the draws in one pass; fails the calling test (ADD_FAILURE) and
// returns empty targets when the device reports an error.
Rendered render(Device& device, const TargetSpec& target, std::span<const DrawSpec> draws);

// An orthographic matrix mapping window pixels (x right, y down, origin at
// the top left of a width x height target) to clip space, z passed through.
Mat4f window_to_clip(uint32_t width, uint32_t height);

// The SIMD targets a Device can be created with on this CPU, best first.
std::vector<SimdTarget> device_targets();

// Two triangles covering clip space (w = 1) for the {Vec4 pos, Vec4 color}
// shaders, white, NDC depth z_left at x = -1 to z_right at x = 1 (window
// depth linear in x).
std::vector<float> depth_ramp_quad(float z_left, float z_right);

// RGBA8 pixel (x, y) of a read-back colour target.
uint32_t rgba8_at(const std::vector<std::byte>& pixels, uint32_t width, uint32_t x, uint32_t y);
// RGBA32F pixel (x, y) channel c.
float rgba32f_at(const std::vector<std::byte>& pixels, uint32_t width, uint32_t x, uint32_t y, int c);

// Formats on the RGBA8 tile layout, by their definitions (types.hpp): a
// read-back texel as the tile's word (bytes R, G, B, A; RGB565 bit-
// replicated to 8 bits with alpha 255, RG8 with blue 0 and alpha 255), and
// the word back to the texel.
uint32_t tile_word_of(Format f, const std::byte* texel);
void texel_of_tile_word(Format f, uint32_t word, std::byte* texel);
// What the kernel applies on writes to a target of format f.
detail::TargetEncoding encoding_of(Format f, bool dither);
// The lane of pixel (x, y) in its 4 x 4 block (contract.hpp's layout).
inline uint32_t block_lane(uint32_t x, uint32_t y) { return (y & 2) * 4 + (x & 2) * 2 + (y & 1) * 2 + (x & 1); }

}  // namespace tessera::test
