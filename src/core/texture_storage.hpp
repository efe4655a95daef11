// A texture's memory: its levels and layers in one plane, depth's stencil
// in a second. The device allocates it (Device::create_texture) and binds
// it as a render target or a sampled texture; the blitter (src/blit)
// converts, resolves and copies texels in it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/cache_aligned.hpp"
#include "tessera/types.hpp"

namespace tessera::detail {

// Bytes per pixel of a texture's main plane: the read-back size, except
// that depth with stencil keeps its stencil in a plane of its own (D24 as
// 24-bit in uint32, D32F as float).
inline uint32_t plane_bytes_per_pixel(Format f) {
  return f == Format::kD24_UNORM_S8_UINT || f == Format::kD32_FLOAT_S8_UINT ? 4u : bytes_per_pixel(f);
}

// Every level of every layer, layer after layer, each layer its levels
// from 0 down (a multisampled texture has one of each: its samples one
// after another). Level 0 of layer 0 starts the plane.
struct TextureStorage {
  TextureDesc desc;  // mip_levels resolved: never 0
  // Cache-aligned, so that a tile row of 16 pixels is whole cache lines.
  // Zero until written (cache_aligned.hpp's ZeroedAllocator).
  ZeroedVector<uint8_t> plane;    // colour as read back, or depth (float, 24-bit in uint32, uint16)
  ZeroedVector<uint8_t> stencil;  // formats with stencil only
  size_t level_offset[kMaxMipLevels] = {};  // in pixels from the start of a layer
  size_t layer_pixels = 0;
  uint32_t level_width(uint32_t level) const { return mip_extent(desc.width, level); }
  uint32_t level_height(uint32_t level) const { return mip_extent(desc.height, level); }
  size_t pixel_offset(uint32_t level, uint32_t layer) const { return layer * layer_pixels + level_offset[level]; }
  uint32_t bpp() const { return plane_bytes_per_pixel(desc.format); }
  bool has_stencil_plane() const { return !stencil.empty(); }
};

}  // namespace tessera::detail
