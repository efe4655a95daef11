// Tile buffers and their copies to and from render targets (tile_buffer.hpp).
#include "output/tile_buffer.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>

#include "output/blend.hpp"
#include "tessera/math.hpp"

namespace tessera::detail {

namespace {

// Pixel (x, y) of a tile is element block(x, y) * 16 + lane(x, y).
inline size_t tile_index(uint32_t x, uint32_t y, uint32_t blocks_x) {
  static constexpr uint8_t kLane[4][4] = {{0, 1, 4, 5}, {2, 3, 6, 7}, {8, 9, 12, 13}, {10, 11, 14, 15}};
  size_t block = size_t(y / kBlockSize) * blocks_x + x / kBlockSize;
  return block * kBlockPixels + kLane[y % kBlockSize][x % kBlockSize];
}

uint32_t swap_red_blue(uint32_t v) { return (v & 0xFF00FF00u) | ((v >> 16) & 0xFFu) | ((v & 0xFFu) << 16); }

// With kSwap (BGRA8 targets), the n pixels just copied to p swap red and
// blue, so the tile holds RGBA and the target BGRA.
template <bool kSwap, class T>
inline void swizzle(T* p, int n) {
  if constexpr (kSwap) {
    static_assert(sizeof(T) == 4);
    for (int i = 0; i < n; ++i) p[i] = swap_red_blue(p[i]);
  }
}

// The part of a tile copy outside the whole blocks, pixel pairs at a time:
// the columns right of them, and the rows below them.
template <class T, bool Store, bool kSwap = false>
void copy_rest(T* tile, T* rows, uint32_t width, int32_t x0, int32_t y0, uint32_t w, uint32_t h, uint32_t full_w,
               uint32_t full_h, uint32_t blocks_x) {
  for (uint32_t y = 0; y < h; ++y) {
    T* row = rows + (size_t(y0) + y) * width + x0;
    uint32_t x = y < full_h ? full_w : 0;
    for (; x + 2 <= w; x += 2) {
      T* t = tile + tile_index(x, y, blocks_x);  // lanes of x and x + 1 are adjacent
      if constexpr (Store) {
        std::memcpy(row + x, t, 2 * sizeof(T));
        swizzle<kSwap>(row + x, 2);
      } else {
        std::memcpy(t, row + x, 2 * sizeof(T));
        swizzle<kSwap>(t, 2);
      }
    }
    for (; x < w; ++x) {
      T* t = tile + tile_index(x, y, blocks_x);
      if constexpr (Store) {
        row[x] = *t;
        swizzle<kSwap>(row + x, 1);
      } else {
        *t = row[x];
        swizzle<kSwap>(t, 1);
      }
    }
  }
}

// Copies a tile of T elements to (Store) or from (!Store) linear rows,
// clipped to the plane. Whole 4 x 4 blocks move as pairs of adjacent lanes
// (a quad row is two adjacent pixels); a store of 32-bit pixels may hand
// them to `simd` instead (tile_store_simd.hpp). kSwap: BGRA8 (swizzle).
template <class T, bool Store, bool kSwap = false>
void copy_tile(T* tile, const TargetPlane& plane, int32_t x0, int32_t y0, uint32_t size,
               StoreBlocks32Fn simd = nullptr, bool stream = false) {
  const uint32_t w = std::min<uint32_t>(size, plane.width - uint32_t(x0));
  const uint32_t h = std::min<uint32_t>(size, plane.height - uint32_t(y0));
  const uint32_t blocks_x = size / kBlockSize;
  T* rows = reinterpret_cast<T*>(plane.data);
  // Whole blocks inside the plane: row r of a block is the lane pairs
  // (0,1) (4,5), (2,3) (6,7), (8,9) (12,13), (10,11) (14,15) for r = 0..3.
  static constexpr uint8_t kRowPairs[4][2] = {{0, 4}, {2, 6}, {8, 12}, {10, 14}};
  const uint32_t full_w = w / kBlockSize * kBlockSize, full_h = h / kBlockSize * kBlockSize;
  if constexpr (Store && sizeof(T) == 4) {
    if (simd != nullptr && full_w > 0 && full_h > 0) {
      simd(reinterpret_cast<const uint32_t*>(tile), blocks_x, full_w / kBlockSize, full_h / kBlockSize,
           reinterpret_cast<uint32_t*>(rows + size_t(y0) * plane.width + x0), plane.width, kSwap, stream);
      return copy_rest<T, Store, kSwap>(tile, rows, plane.width, x0, y0, w, h, full_w, full_h, blocks_x);
    }
  }
  for (uint32_t by = 0; by < full_h; by += kBlockSize) {
    T* block = tile + size_t(by / kBlockSize) * blocks_x * kBlockPixels;
    for (uint32_t r = 0; r < 4; ++r) {
      T* row = rows + (size_t(y0) + by + r) * plane.width + x0;
      T* b = block;
      for (uint32_t x = 0; x < full_w; x += kBlockSize, b += kBlockPixels) {
        if constexpr (Store) {
          std::memcpy(row + x, b + kRowPairs[r][0], 2 * sizeof(T));
          std::memcpy(row + x + 2, b + kRowPairs[r][1], 2 * sizeof(T));
          swizzle<kSwap>(row + x, 4);
        } else {
          std::memcpy(b + kRowPairs[r][0], row + x, 2 * sizeof(T));
          std::memcpy(b + kRowPairs[r][1], row + x + 2, 2 * sizeof(T));
          swizzle<kSwap>(b + kRowPairs[r][0], 2);
          swizzle<kSwap>(b + kRowPairs[r][1], 2);
        }
      }
    }
  }
  copy_rest<T, Store, kSwap>(tile, rows, plane.width, x0, y0, w, h, full_w, full_h, blocks_x);
}

// RGBA32F: pixel (x, y) of the tile has channel c at
// block * 64 + c * 16 + lane; the target holds 4 floats per pixel.
template <bool Store>
void copy_float_tile(float* tile, const TargetPlane& plane, int32_t x0, int32_t y0, uint32_t size) {
  const uint32_t w = std::min<uint32_t>(size, plane.width - uint32_t(x0));
  const uint32_t h = std::min<uint32_t>(size, plane.height - uint32_t(y0));
  const uint32_t blocks_x = size / kBlockSize;
  float* rows = reinterpret_cast<float*>(plane.data);
  for (uint32_t y = 0; y < h; ++y) {
    float* row = rows + ((size_t(y0) + y) * plane.width + x0) * 4;
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = tile_index(x, y, blocks_x);
      float* t = tile + (i & ~size_t(15)) * 4 + (i & 15);
      for (int c = 0; c < 4; ++c) {
        if constexpr (Store) {
          row[4 * x + c] = t[16 * c];
        } else {
          t[16 * c] = row[4 * x + c];
        }
      }
    }
  }
}

// Calls f(tile element, target pixel bytes) for every pixel of the tile
// inside the plane: the per-pixel path of formats that convert.
template <class F>
void for_each_pixel(const TargetPlane& plane, int32_t x0, int32_t y0, uint32_t size, F f) {
  const uint32_t w = std::min<uint32_t>(size, plane.width - uint32_t(x0));
  const uint32_t h = std::min<uint32_t>(size, plane.height - uint32_t(y0));
  const uint32_t blocks_x = size / kBlockSize;
  for (uint32_t y = 0; y < h; ++y) {
    uint8_t* row = plane.data + ((size_t(y0) + y) * plane.width + uint32_t(x0)) * plane.bytes_per_pixel;
    for (uint32_t x = 0; x < w; ++x) f(tile_index(x, y, blocks_x), row + size_t(x) * plane.bytes_per_pixel);
  }
}

uint16_t load_u16(const uint8_t* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}
void store_u16(uint8_t* p, uint32_t v) {
  const auto u = uint16_t(v);
  std::memcpy(p, &u, 2);
}

// RGB565 bits to the tile's bit-replicated bytes (alpha 255), and back.
uint32_t expand_rgb565(uint32_t v) {
  const uint32_t r = v >> 11, g = (v >> 5) & 63, b = v & 31;
  return ((r << 3) | (r >> 2)) | (((g << 2) | (g >> 4)) << 8) | (((b << 3) | (b >> 2)) << 16) | 0xFF000000u;
}
uint32_t pack_rgb565(uint32_t v) { return ((v & 0xF8u) << 8) | ((v >> 5) & 0x7E0u) | ((v >> 19) & 0x1Fu); }

// The half bits of an RGBA16F tile value. Every write, clear and load
// rounds to a half (blend_color, clear_color, load_color), so the value is
// one exactly and the conversion needs no rounding: normal halves rebias
// the exponent, subnormals are |x| * 2^24 (an integer below 1024),
// infinities and NaN keep the top of the payload (NaN stays quiet). What
// float_to_half gives for such values, with fewer branches, inline.
inline uint16_t half_of_tile_value(float x) {
  assert(round_to_half(x) == x || x != x);
  uint32_t bits;
  std::memcpy(&bits, &x, 4);
  const uint32_t sign = (bits >> 16) & 0x8000u, a = bits & 0x7FFFFFFFu;
  if (a >= 0x7F800000u) return uint16_t(sign | 0x7C00u | ((a >> 13) & 0x3FFu) | (a > 0x7F800000u ? 0x200u : 0u));
  if (a >= 0x38800000u) return uint16_t(sign | ((a - 0x38000000u) >> 13));
  return uint16_t(sign | uint32_t(std::fabs(x) * 16777216.0f));
}

}  // namespace

uint32_t quantize_unorm_depth(float d, uint32_t max) {
  return std::min<uint32_t>(uint32_t(d * float(max) + 0.5f), max);
}

uint32_t clear_value_rgba8(Format f, const float rgba[4]) {
  switch (f) {
    case Format::kRGBA8_SRGB:
      return uint32_t(linear_to_srgb8(rgba[0])) | uint32_t(linear_to_srgb8(rgba[1])) << 8 |
             uint32_t(linear_to_srgb8(rgba[2])) << 16 | uint32_t(float_to_unorm8(rgba[3])) << 24;
    case Format::kRGB565_UNORM:
      return uint32_t(quantize_unorm_bits(rgba[0], 5, 0.5f)) | uint32_t(quantize_unorm_bits(rgba[1], 6, 0.5f)) << 8 |
             uint32_t(quantize_unorm_bits(rgba[2], 5, 0.5f)) << 16 | 0xFF000000u;
    case Format::kRG8_UNORM:
      return uint32_t(float_to_unorm8(rgba[0])) | uint32_t(float_to_unorm8(rgba[1])) << 8 | 0xFF000000u;
    default: return pack_rgba8(rgba);
  }
}

uint32_t pack_rgba8(const float rgba[4]) {
  uint32_t v = 0;
  for (int c = 0; c < 4; ++c) {
    float f = std::isnan(rgba[c]) ? 0.0f : std::clamp(rgba[c], 0.0f, 1.0f);
    v |= uint32_t(f * 255.0f + 0.5f) << (8 * c);
  }
  return v;
}

void TileStore::prepare(const TileLayout& layout) {
  layout_ = layout;
  sample_ = 0;
  const size_t plane_pixels = size_t(layout.tile_size) * layout.tile_size;
  const size_t pixels = plane_pixels * layout.samples;  // every sample plane
  const size_t blocks = plane_pixels / kBlockPixels;
  for (uint32_t t = 0; t < layout.color_count; ++t) {
    size_t words = (pixels * layout.color_bytes + 3) / 4;
    if (color_[t].size() < words) color_[t].resize(words);
  }
  if (layout.depth != DepthLayout::kNone) {
    if (depth_.size() < pixels) depth_.resize(pixels);
    if (hiz_max_.size() < blocks) {
      hiz_max_.resize(blocks);
      hiz_min_.resize(blocks);
    }
  }
  stencil_on_ = layout.depth != DepthLayout::kNone &&
                (layout.depth_format == Format::kUndefined ? layout.depth == DepthLayout::kD24S8
                                                           : has_stencil(layout.depth_format));
  depth_max_ = layout.depth_format == Format::kD16_UNORM ? 65535u : 16777215u;
  if (stencil_on_ && stencil_.size() < pixels) stencil_.resize(pixels);
  if (layout.tone_map_tile != nullptr && output_.size() < plane_pixels) output_.resize(plane_pixels);
  buffers_ = TileBuffers{};
  buffers_.blocks_x = buffers_.blocks_y = layout.tile_size / kBlockSize;
  buffers_.samples = layout.samples;
  buffers_.sample_stride = plane_pixels;
  for (uint32_t t = 0; t < layout.color_count; ++t) buffers_.color[t] = color_[t].data();
  if (layout.depth == DepthLayout::kD32F) buffers_.depth32 = reinterpret_cast<float*>(depth_.data());
  if (layout.depth == DepthLayout::kD24S8) buffers_.depth24 = depth_.data();
  if (stencil_on_) buffers_.stencil = stencil_.data();
  // Hierarchical depth bounds cover one sample per pixel only.
  if (layout.depth != DepthLayout::kNone && layout.samples == 1) {
    buffers_.hiz_max = hiz_max_.data();
    buffers_.hiz_min = hiz_min_.data();
  }
}

void TileStore::begin_tile(int32_t x0, int32_t y0) {
  buffers_.x0 = x0;
  buffers_.y0 = y0;
}

void TileStore::fill32(uint32_t* dst, uint32_t value, size_t count) const {
  if (layout_.fill32 != nullptr) return layout_.fill32(dst, value, count);
  std::fill_n(dst, count, value);
}

void TileStore::clear_color(uint32_t target, const float rgba_in[4]) {
  const size_t pixels = size_t(layout_.tile_size) * layout_.tile_size;
  float rgba[4];
  for (int c = 0; c < 4; ++c)
    rgba[c] = layout_.color_format[target] == Format::kRGBA16_FLOAT ? round_to_half(rgba_in[c]) : rgba_in[c];
  if (layout_.color_bytes == 16) {
    float* p = reinterpret_cast<float*>(color_plane(target));
    for (size_t b = 0; b < pixels / kBlockPixels; ++b)
      for (int ch = 0; ch < 4; ++ch) std::fill_n(p + b * 64 + ch * 16, 16, rgba[ch]);
  } else if (layout_.color_bytes == 4) {
    fill32(color_plane(target), clear_value_rgba8(layout_.color_format[target], rgba), pixels);
  } else {
    std::memset(color_plane(target), int(pack_rgba8(rgba) & 0xFF), pixels);
  }
}

void TileStore::clear_depth(float depth, uint8_t stencil) {
  const size_t pixels = size_t(layout_.tile_size) * layout_.tile_size;
  const size_t blocks = pixels / kBlockPixels;
  float d = std::clamp(depth, 0.0f, 1.0f);
  if (layout_.depth == DepthLayout::kD32F) {
    fill32(depth_plane(), std::bit_cast<uint32_t>(d), pixels);
  } else if (layout_.depth == DepthLayout::kD24S8) {
    const uint32_t q = quantize_unorm_depth(d, depth_max_);
    fill32(depth_plane(), q, pixels);
    d = float(q) / float(depth_max_);
  }
  if (stencil_on_) std::memset(stencil_plane(), stencil, pixels);
  if (layout_.samples > 1) return;
  std::fill_n(hiz_max_.data(), blocks, d);
  std::fill_n(hiz_min_.data(), blocks, d);
}

void TileStore::clear_color_rect(uint32_t target, const float rgba_in[4], uint32_t x0, uint32_t y0, uint32_t x1,
                                 uint32_t y1) {
  const uint32_t blocks_x = layout_.tile_size / kBlockSize;
  float rgba[4];
  for (int c = 0; c < 4; ++c)
    rgba[c] = layout_.color_format[target] == Format::kRGBA16_FLOAT ? round_to_half(rgba_in[c]) : rgba_in[c];
  const uint32_t packed = clear_value_rgba8(layout_.color_format[target], rgba);
  for (uint32_t y = y0; y < y1; ++y) {
    for (uint32_t x = x0; x < x1; ++x) {
      const size_t i = tile_index(x, y, blocks_x);
      if (layout_.color_bytes == 16) {
        float* p = reinterpret_cast<float*>(color_plane(target)) + (i & ~size_t(15)) * 4 + (i & 15);
        for (int ch = 0; ch < 4; ++ch) p[ch * 16] = rgba[ch];
      } else if (layout_.color_bytes == 4) {
        color_plane(target)[i] = packed;
      } else {
        reinterpret_cast<uint8_t*>(color_plane(target))[i] = uint8_t(packed & 0xFF);
      }
    }
  }
}

void TileStore::clear_depth_rect(float depth, uint8_t stencil, uint32_t x0, uint32_t y0, uint32_t x1,
                                 uint32_t y1) {
  const uint32_t blocks_x = layout_.tile_size / kBlockSize;
  const float d = std::clamp(depth, 0.0f, 1.0f);
  const uint32_t q = quantize_unorm_depth(d, depth_max_);
  for (uint32_t y = y0; y < y1; ++y) {
    for (uint32_t x = x0; x < x1; ++x) {
      const size_t i = tile_index(x, y, blocks_x);
      if (layout_.depth == DepthLayout::kD32F) {
        reinterpret_cast<float*>(depth_plane())[i] = d;
      } else if (layout_.depth == DepthLayout::kD24S8) {
        depth_plane()[i] = q;
      }
      if (stencil_on_) stencil_plane()[i] = stencil;
    }
  }
  refresh_hiz();
}

void TileStore::load_color(uint32_t target, const TargetPlane& plane) {
  uint32_t* tile = color_plane(target);
  auto* ftile = reinterpret_cast<float*>(tile);
  switch (layout_.color_format[target]) {
    case Format::kBGRA8_UNORM:
      return copy_tile<uint32_t, false, true>(tile, plane, buffers_.x0, buffers_.y0, layout_.tile_size);
    case Format::kRGB565_UNORM:
      return for_each_pixel(plane, buffers_.x0, buffers_.y0, layout_.tile_size,
                            [&](size_t i, const uint8_t* p) { tile[i] = expand_rgb565(load_u16(p)); });
    case Format::kRG8_UNORM:
      return for_each_pixel(plane, buffers_.x0, buffers_.y0, layout_.tile_size, [&](size_t i, const uint8_t* p) {
        tile[i] = uint32_t(p[0]) | uint32_t(p[1]) << 8 | 0xFF000000u;
      });
    case Format::kRGBA16_FLOAT:
      return for_each_pixel(plane, buffers_.x0, buffers_.y0, layout_.tile_size, [&](size_t i, const uint8_t* p) {
        float* t = ftile + (i & ~size_t(15)) * 4 + (i & 15);
        for (int c = 0; c < 4; ++c) t[16 * c] = half_to_float(load_u16(p + 2 * c));
      });
    default: break;
  }
  if (layout_.color_bytes == 16) {
    copy_float_tile<false>(reinterpret_cast<float*>(color_plane(target)), plane, buffers_.x0,
                           buffers_.y0, layout_.tile_size);
  } else if (layout_.color_bytes == 4) {
    copy_tile<uint32_t, false>(color_plane(target), plane, buffers_.x0, buffers_.y0, layout_.tile_size);
  } else {
    copy_tile<uint8_t, false>(reinterpret_cast<uint8_t*>(color_plane(target)), plane, buffers_.x0,
                              buffers_.y0, layout_.tile_size);
  }
}

void TileStore::store_color(uint32_t target, const TargetPlane& plane, bool stream) const {
  const uint32_t* tile = color_plane(target);
  const auto* ftile = reinterpret_cast<const float*>(tile);
  switch (layout_.color_format[target]) {
    case Format::kBGRA8_UNORM:
      return copy_tile<uint32_t, true, true>(const_cast<uint32_t*>(tile), plane, buffers_.x0, buffers_.y0,
                                             layout_.tile_size, layout_.store_blocks32, stream);
    case Format::kRGB565_UNORM:
      return for_each_pixel(plane, buffers_.x0, buffers_.y0, layout_.tile_size,
                            [&](size_t i, uint8_t* p) { store_u16(p, pack_rgb565(tile[i])); });
    case Format::kRG8_UNORM:
      return for_each_pixel(plane, buffers_.x0, buffers_.y0, layout_.tile_size, [&](size_t i, uint8_t* p) {
        p[0] = uint8_t(tile[i]);
        p[1] = uint8_t(tile[i] >> 8);
      });
    case Format::kRGBA16_FLOAT:
      return for_each_pixel(plane, buffers_.x0, buffers_.y0, layout_.tile_size, [&](size_t i, uint8_t* p) {
        const float* t = ftile + (i & ~size_t(15)) * 4 + (i & 15);
        for (int c = 0; c < 4; ++c) store_u16(p + 2 * c, half_of_tile_value(t[16 * c]));
      });
    default: break;
  }
  if (layout_.color_bytes == 16) {
    copy_float_tile<true>(reinterpret_cast<float*>(color_plane(target)), plane,
                          buffers_.x0, buffers_.y0, layout_.tile_size);
  } else if (layout_.color_bytes == 4) {
    copy_tile<uint32_t, true>(color_plane(target), plane, buffers_.x0,
                              buffers_.y0, layout_.tile_size, layout_.store_blocks32, stream);
  } else {
    copy_tile<uint8_t, true>(reinterpret_cast<uint8_t*>(color_plane(target)),
                             plane, buffers_.x0, buffers_.y0, layout_.tile_size);
  }
}

void TileStore::store_output(uint32_t target, const TargetPlane& out, const ToneMapUniforms& u, const float* clear,
                             uint32_t clear_out, bool stream) const {
  assert(layout_.color_bytes == 16 && layout_.tone_map_tile != nullptr);
  const size_t plane_pixels = size_t(layout_.tile_size) * layout_.tile_size;
  layout_.tone_map_tile(reinterpret_cast<const float*>(color_[target].data()), plane_pixels * 4, layout_.samples,
                        plane_pixels / kBlockPixels, layout_.color_format[target] == Format::kRGBA16_FLOAT, u, clear,
                        clear_out, output_.data());
  copy_tile<uint32_t, true>(output_.data(), out, buffers_.x0, buffers_.y0, layout_.tile_size, layout_.store_blocks32,
                            stream);
}

void TileStore::fill_output(const TargetPlane& out, uint32_t value, bool stream) const {
  fill32(output_.data(), value, size_t(layout_.tile_size) * layout_.tile_size);
  copy_tile<uint32_t, true>(output_.data(), out, buffers_.x0, buffers_.y0, layout_.tile_size, layout_.store_blocks32,
                            stream);
}

void TileStore::load_depth(const TargetPlane& depth, const TargetPlane* stencil) {
  // Pixels of the tile beyond the target keep the far value, so they never
  // hold the hierarchical bounds back.
  const size_t pixels = size_t(layout_.tile_size) * layout_.tile_size;
  fill32(depth_plane(), layout_.depth == DepthLayout::kD32F ? 0x3F800000u : depth_max_, pixels);
  if (layout_.depth_format == Format::kD16_UNORM) {
    uint32_t* tile = depth_plane();
    for_each_pixel(depth, buffers_.x0, buffers_.y0, layout_.tile_size,
                   [&](size_t i, const uint8_t* p) { tile[i] = load_u16(p); });
  } else {
    copy_tile<uint32_t, false>(depth_plane(), depth, buffers_.x0, buffers_.y0, layout_.tile_size);
  }
  if (stencil != nullptr && stencil_on_)
    copy_tile<uint8_t, false>(stencil_plane(), *stencil, buffers_.x0, buffers_.y0, layout_.tile_size);
  refresh_hiz();
}

void TileStore::store_depth(const TargetPlane& depth, const TargetPlane* stencil, bool stream) const {
  if (layout_.depth_format == Format::kD16_UNORM) {
    const uint32_t* tile = depth_plane();
    for_each_pixel(depth, buffers_.x0, buffers_.y0, layout_.tile_size,
                   [&](size_t i, uint8_t* p) { store_u16(p, tile[i]); });
  } else {
    copy_tile<uint32_t, true>(depth_plane(), depth, buffers_.x0, buffers_.y0,
                              layout_.tile_size, layout_.store_blocks32, stream);
  }
  if (stencil != nullptr && stencil_on_)
    copy_tile<uint8_t, true>(stencil_plane(), *stencil, buffers_.x0,
                             buffers_.y0, layout_.tile_size);
}

void TileStore::refresh_hiz() {
  if (layout_.samples > 1) return;
  const size_t blocks = size_t(layout_.tile_size) * layout_.tile_size / kBlockPixels;
  for (size_t b = 0; b < blocks; ++b) {
    float lo = 0, hi = 0;
    for (int l = 0; l < kBlockPixels; ++l) {
      float v = layout_.depth == DepthLayout::kD32F
                    ? reinterpret_cast<float*>(depth_plane())[b * kBlockPixels + l]
                    : float(depth_plane()[b * kBlockPixels + l]) / float(depth_max_);
      if (l == 0 || v < lo) lo = v;
      if (l == 0 || v > hi) hi = v;
    }
    hiz_min_[b] = lo;
    hiz_max_[b] = hi;
  }
}

}  // namespace tessera::detail
