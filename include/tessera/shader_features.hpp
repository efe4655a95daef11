// What a shader declares about itself (ShaderFeatures: colour outputs,
// depth writes, discards, the tile layouts to compile), and
// TESSERA_KERNEL_FLATTEN, which a shader may put on its fragment function.
// The same for every SIMD target; included by tessera/shader.hpp, read by
// the kernel tables (detail/kernel_table-inl.hpp) and the device.
#pragma once

#include <cstdint>

// Flattened: every call inside is inlined, however large the function
// grows. Sanitizer builds skip it: it is for speed, and instrumented, it
// multiplies their compile time.
#if defined(__SANITIZE_ADDRESS__) || !(defined(__GNUC__) || defined(__clang__))
#define TESSERA_KERNEL_FLATTEN
#else
#define TESSERA_KERNEL_FLATTEN __attribute__((flatten))
#endif

// A hot kernel starts on a 64-byte line, so that its loops sit the same
// way in the instruction fetch whatever code the linker puts before it:
// its speed then depends on its own code alone, and a change elsewhere in
// the program does not move it by a few percent.
#if defined(__GNUC__) || defined(__clang__)
#define TESSERA_KERNEL_ALIGN __attribute__((aligned(64)))
#else
#define TESSERA_KERNEL_ALIGN
#endif

namespace tessera {

// What a fragment shader does besides writing colours; a shader declares
// `static constexpr tessera::ShaderFeatures kFeatures{...}` when it differs
// from the defaults. Anything that can kill a fragment after shading makes
// the depth write late.
struct ShaderFeatures {
  uint32_t color_outputs = 1;       // 1..8
  bool writes_depth = false;        // FragmentOut::depth replaces the interpolated depth
  bool discards = false;            // FragmentOut::discard is read
  bool writes_sample_mask = false;  // FragmentOut::sample_mask is read
  // Compile only the fragment kernels that apply fixed-function state
  // (blending, alpha test, stencil, fog...) and run them for every draw:
  // half the code and build time of the shader, at some fill rate on draws
  // that use none of that state. For shaders many and cheap, as in tests.
  bool one_kernel_per_layout = false;
  // The tile layouts its fragment kernels are compiled for (kColorTiles*,
  // kDepthTiles* below): all by default. A shader only ever drawn into,
  // say, RGBA16F targets with a D32F depth buffer compiles one kernel per
  // SIMD target instead of nine; a draw into a pass of a layout it left
  // out fails with an error.
  uint8_t color_tiles = 7;
  uint8_t depth_tiles = 7;
};
// ShaderFeatures::color_tiles: passes whose colour targets are 8-bit RGBA
// (RGBA8, BGRA8, RGBA8_SRGB, RGB565, RG8), or that have none; R8; float
// (RGBA32F, RGBA16F).
inline constexpr uint8_t kColorTiles8Bit = 1, kColorTilesR8 = 2, kColorTilesFloat = 4;
// ShaderFeatures::depth_tiles: no depth buffer; D32F (and D32F_S8); D24S8
// (and D16).
inline constexpr uint8_t kDepthTilesNone = 1, kDepthTilesD32F = 2, kDepthTilesD24S8 = 4;

}  // namespace tessera
