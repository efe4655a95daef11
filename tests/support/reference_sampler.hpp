// The referee for texture sampling tests: a scalar, double-precision sampler
// written from the texel filtering chapter of the Vulkan specification
// ("Texel Filtering", "Texel Coordinate Systems", "Cube Map Face
// Selection"), sharing no code with src/texture. Takes a texture as the bytes
// Device::read_texture gives and one query; gives the filtered RGBA and
// whether the query sits so close to a decision that a float sampler may
// legitimately decide the other way. The SIMD sampler's tests call it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tessera/types.hpp"

namespace tessera::test {

struct RefTexture {
  TextureType type = TextureType::k2D;
  Format format = Format::kRGBA8_UNORM;
  uint32_t width = 0, height = 0, layers = 1, levels = 1;
  // Per level: every layer's texels, layer after layer, rows top to bottom,
  // in the byte layout Device::read_texture gives for the format (types.hpp):
  // RGBA8 4 bytes, BGRA8 B, G, R, A, RGBA8_SRGB sRGB bytes and linear alpha,
  // RGB565 uint16 (R in bits 11-15), R8, RG8, RGBA16F four halves, RGBA32F
  // four floats, D16 uint16, D32F float, D24S8 uint32 = depth24 << 8 |
  // stencil, D32F_S8 8 bytes: float depth, then uint32 stencil.
  std::vector<std::vector<uint8_t>> level_bytes;
};

// Bytes per texel in RefTexture::level_bytes.
uint32_t ref_texel_bytes(Format format);

// A texture of the given shape with every level allocated and zeroed
// (levels 0 asks for the full chain). Cubes take layers = 6 and width as the
// face size.
RefTexture ref_make_texture(TextureType type, Format format, uint32_t width, uint32_t height,
                            uint32_t layers, uint32_t levels);

// The texel decoded as the sampler sees it, RGBA: UNORM v / (2^bits - 1);
// sRGB decoded with the exact sRGB curve (alpha linear); RGB565 as (r / 31,
// g / 63, b / 31, 1); R8 (r, 0, 0, 1); RG8 (r, g, 0, 1); halves and floats
// exactly; depth formats (d, 0, 0, 1). (x, y) must lie inside the level.
std::array<double, 4> ref_texel(const RefTexture& tex, uint32_t level, uint32_t layer, int32_t x,
                                int32_t y);

// The inverse, for building test textures: encodes `rgba` into texel (x, y)
// (UNORM rounded to nearest after clamping to [0, 1], sRGB encoded first,
// halves rounded to nearest even, depth formats from rgba[0], stencil 0).
void ref_store_texel(RefTexture& tex, uint32_t level, uint32_t layer, int32_t x, int32_t y,
                     const std::array<double, 4>& rgba);

// What a query asks, as detail::SampleOp (contract.hpp) without the
// implicit derivatives, which the SIMD sampler's tests turn into kGrad.
enum class RefOp {
  kGrad,    // lambda from ddx and ddy
  kLod,     // lambda_base = lod; one probe, as there is no footprint
  kBias,    // from ddx and ddy, plus lod
  kGather,  // component `component` of the linear footprint's texels, level 0
  kFetch,   // texel icoord of layer icoord[2] at `level`, unfiltered, no comparison
};

struct RefQuery {
  RefOp op = RefOp::kGrad;
  double coord[3] = {};  // u, v, then the layer (2D arrays), or a cube's direction x, y, z
  double ddx[3] = {}, ddy[3] = {};  // derivatives of coord per pixel (kGrad, kBias)
  double lod = 0;                   // kLod: the LOD; kBias: the shader's bias
  bool compare = false;             // with SamplerDesc::compare_enable: a comparison against
  double reference = 0;             // the reference
  int component = 0;                // kGather
  int32_t icoord[3] = {};           // kFetch: x, y, layer
  int32_t level = 0;                // kFetch
};

struct RefResult {
  std::array<double, 4> value{};
  // True when the query lies within `eps` of a decision boundary where
  // float and double may legitimately choose differently (see ref_sample),
  // or when an input is not finite. Tests skip such queries or widen their
  // tolerance; they must not compare them exactly.
  bool near_boundary = false;
};

// One sample, as the SIMD sampler must give it. `eps` is absolute in texel
// units for texel-edge decisions, in lambda for the level decisions, in
// depth for comparisons, and relative for cube face ties, anisotropy ratios
// and the major-axis choice. A float sampler's texel coordinate is off by
// about |u * width| * 2^-24, so the default suits coordinates up to about
// 1000 texels; scale it for larger ones.
//
// The flagged boundaries: a nearest texel edge (and, for kGather, the
// linear footprint's edge); the mag/min switch when the two filters differ,
// a nearest-mip rounding boundary, and the linear blend reaching the last
// level, each where lambda' - eps and lambda' + eps (clamped to [min_lod,
// max_lod] as lambda is) fall on different sides, so a lambda the clamp
// holds at min_lod = 0 is no boundary; the probe count ceil(eta) changing;
// the anisotropic major-axis choice (rho_x ~ rho_y); cube face ties; the
// 0.5 array-layer rounding; and a comparison where |reference - depth| <
// eps.
RefResult ref_sample(const RefTexture& tex, const SamplerDesc& sampler, const RefQuery& query,
                     double eps = 1e-4);

}  // namespace tessera::test
