// Stage 12's storage, output: the worker-owned tile buffers in the block
// layout (contract.hpp), and the moves between them and the render targets'
// linear rows: clear, load, store, and the hierarchical depth bounds that
// go with them. The back end (src/device/back_end.cpp) owns one TileStore
// per worker; only that worker touches it while it works on a tile.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cache_aligned.hpp"
#include "output/tile_output_simd.hpp"
#include "output/tile_store_simd.hpp"
#include "tessera/detail/contract.hpp"

namespace tessera::detail {

// A render target plane as the back end sees it: linear rows.
struct TargetPlane {
  uint8_t* data = nullptr;
  uint32_t width = 0, height = 0;
  uint32_t bytes_per_pixel = 0;  // as the format stores it: 1, 2, 4, 8 or 16
};

// Formats convert between the tile layout's values and the target's bytes
// at load and store (and clears store what a write would): BGRA8 swaps red
// and blue; RGB565 and RG8 pack and expand; RGBA16F holds halves in float
// planes; D16 is 16-bit in the 24-bit layout's lanes; D32F_S8 is the D32F
// layout with a stencil plane. kUndefined: the layout's own format.
struct TileLayout {
  uint32_t color_count = 0;
  uint32_t color_bytes = 4;  // per pixel (1, 4 or 16), shared by all colour targets of a pass
  Format color_format[kMaxColorTargets] = {};
  DepthLayout depth = DepthLayout::kNone;
  Format depth_format = Format::kUndefined;
  uint32_t tile_size = 64;
  uint32_t samples = 1;  // sample planes per buffer (contract.hpp)
  // Whole blocks of 32-bit planes go out through this (SIMD) when set.
  StoreBlocks32Fn store_blocks32 = nullptr;
  // The clears of 32-bit planes go through this (SIMD) when set.
  Fill32Fn fill32 = nullptr;
  // The outputs of float colour targets (store_output); needed for them.
  ToneMapTileFn tone_map_tile = nullptr;
};

class alignas(kCacheLine) TileStore {
 public:
  // Sizes the buffers for `layout`; allocates only when they grow.
  void prepare(const TileLayout& layout);
  TileBuffers& buffers() { return buffers_; }

  // Points the buffers at the tile with origin (x0, y0).
  void begin_tile(int32_t x0, int32_t y0);
  // The sample plane the clears, loads and stores below act on (0 until
  // changed; prepare() resets it). Hierarchical depth is kept for
  // single-sample tiles only.
  void select_sample(uint32_t s) { sample_ = s; }
  void clear_color(uint32_t target, const float rgba[4]);
  void clear_depth(float depth, uint8_t stencil);
  // The same inside [x0, x1) x [y0, y1), in pixels from the tile's origin.
  void clear_color_rect(uint32_t target, const float rgba[4], uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1);
  void clear_depth_rect(float depth, uint8_t stencil, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1);
  // Copy between the tile and the targets' rows, clipped to the target.
  void load_color(uint32_t target, const TargetPlane& plane);
  // `stream`: the tile is final for the pass, so the store may bypass the
  // caches (tile_store_simd.hpp).
  void store_color(uint32_t target, const TargetPlane& plane, bool stream = false) const;
  // A colour attachment's output (types.hpp): every sample of float target
  // `target` resolved, tone mapped by `u` and encoded to sRGB bytes
  // (layout_.tone_map_tile), into the RGBA8 plane `out`.
  // clear: the attachment's clear colour as the tile holds it and its
  // output clear_out, or nullptr (tile_output_simd.hpp).
  void store_output(uint32_t target, const TargetPlane& out, const ToneMapUniforms& u, const float* clear,
                    uint32_t clear_out, bool stream) const;
  // The tile's part of the RGBA8 plane `out` set to `value`: the output of
  // a tile that holds only the clear colour.
  void fill_output(const TargetPlane& out, uint32_t value, bool stream) const;
  void load_depth(const TargetPlane& depth, const TargetPlane* stencil);
  void store_depth(const TargetPlane& depth, const TargetPlane* stencil, bool stream = false) const;

 private:
  void refresh_hiz();
  void fill32(uint32_t* dst, uint32_t value, size_t count) const;  // layout_.fill32 or a loop
  // Sample plane sample_ of each buffer (the buffers stay logically const
  // for the stores, which only read them).
  size_t plane_pixels() const { return size_t(layout_.tile_size) * layout_.tile_size; }
  uint32_t* color_plane(uint32_t t) const {
    return const_cast<uint32_t*>(color_[t].data()) + plane_pixels() * sample_ * layout_.color_bytes / 4;
  }
  uint32_t* depth_plane() const { return const_cast<uint32_t*>(depth_.data()) + plane_pixels() * sample_; }
  uint8_t* stencil_plane() const { return const_cast<uint8_t*>(stencil_.data()) + plane_pixels() * sample_; }

  TileLayout layout_;
  uint32_t sample_ = 0;
  bool stencil_on_ = false;           // the depth format has a stencil plane
  uint32_t depth_max_ = 16777215u;    // 2^bits - 1 of the UNORM depth layout
  CacheAlignedVector<uint32_t> color_[kMaxColorTargets];  // sized in bytes / 4, rounded up
  CacheAlignedVector<uint32_t> depth_;
  CacheAlignedVector<uint8_t> stencil_;
  CacheAlignedVector<float> hiz_max_, hiz_min_;
  // The RGBA8 pixels store_output and fill_output write out, in the block
  // layout (mutable: the stores are const, this is their scratch).
  mutable CacheAlignedVector<uint32_t> output_;
  TileBuffers buffers_;
};

// Colour targets store RGBA8 as little-endian bytes R, G, B, A in one uint32.
uint32_t pack_rgba8(const float rgba[4]);
// A clear colour as a tile of format `f` (layout RGBA8 or R8) holds it: as a
// write would store it, without blending or dither.
uint32_t clear_value_rgba8(Format f, const float rgba[4]);
// Depth in [0, 1] to UNORM depth with `max` = 2^bits - 1, as the fragment
// kernel rounds it.
uint32_t quantize_unorm_depth(float d, uint32_t max);

}  // namespace tessera::detail
