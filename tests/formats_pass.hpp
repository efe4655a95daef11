// What the format tests share: the formats listed, their definitions
// written independently of the library (the sRGB curve in double, texel
// words by their bytes), and a pass over flat-coloured 4 x 4 cells on a
// 16 x 16 target that returns every target's bytes (run). Included by
// formats_*_test.cpp.
#pragma once

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "support/must.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/srgb_curve.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"

namespace tessera::test {

using Color = std::array<float, 4>;

inline constexpr Format kNewFormats[] = {Format::kBGRA8_UNORM,  Format::kRGBA8_SRGB, Format::kRGB565_UNORM,
                                         Format::kRG8_UNORM,    Format::kRGBA16_FLOAT, Format::kD16_UNORM,
                                         Format::kD32_FLOAT_S8_UINT};
inline constexpr Format kAllFormats[] = {Format::kR8_UNORM,     Format::kRGBA8_UNORM,   Format::kRGBA32_FLOAT,
                                         Format::kD32_FLOAT,    Format::kD24_UNORM_S8_UINT, Format::kBGRA8_UNORM,
                                         Format::kRGBA8_SRGB,   Format::kRGB565_UNORM,  Format::kRG8_UNORM,
                                         Format::kRGBA16_FLOAT, Format::kD16_UNORM,     Format::kD32_FLOAT_S8_UINT};

// ---- Independent definitions ------------------------------------------------
// (the sRGB curve is support/srgb_curve.hpp)

inline uint16_t u16_at(const std::vector<std::byte>& v, size_t i) {
  uint16_t h;
  std::memcpy(&h, v.data() + 2 * i, 2);
  return h;
}
inline uint32_t u32_at(const std::vector<std::byte>& v, size_t i) {
  uint32_t w;
  std::memcpy(&w, v.data() + 4 * i, 4);
  return w;
}
inline float f32_at(const std::vector<std::byte>& v, size_t i) {
  float f;
  std::memcpy(&f, v.data() + 4 * i, 4);
  return f;
}
inline uint32_t bits_of(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}
inline float float_of(uint32_t b) {
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

// ---- A pass over flat-coloured cells ------------------------------------------

inline constexpr uint32_t kSize = 16, kCell = 4, kPerRow = kSize / kCell, kCells = kPerRow * kPerRow;

struct Cell {
  Color color{0, 0, 0, 1};
  float z_ndc = 0.0f;
};

// Two triangles per cell for FlatColor or EightColor ({pos, color}).
inline std::vector<float> cell_vertices(const std::vector<Cell>& cells, uint32_t cell = kCell) {
  std::vector<float> v;
  const uint32_t per_row = kSize / cell;
  for (uint32_t i = 0; i < cells.size(); ++i) {
    const float x0 = float((i % per_row) * cell), y0 = float((i / per_row) * cell), s = float(cell);
    const float corners[4][2] = {{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      v.insert(v.end(), {corners[k][0], corners[k][1], cells[i].z_ndc, 1.0f});
      v.insert(v.end(), cells[i].color.begin(), cells[i].color.end());
    }
  }
  return v;
}

struct DrawItem {
  Program program;
  PipelineDesc pipeline{};
  std::vector<float> vertices;  // 8 floats per vertex
};

struct PassSpec {
  std::vector<Format> colors{Format::kRGBA8_UNORM};
  std::vector<std::vector<std::byte>> before;  // per colour target; empty: cleared
  Color clear_color{0, 0, 0, 0};
  Format depth = Format::kUndefined;
  std::vector<std::byte> depth_before;  // empty: cleared
  float clear_depth = 1.0f;
  uint8_t clear_stencil = 0;
  uint32_t width = kSize, height = kSize;
  Viewport viewport{};
  Scissor clear_rect{};  // set: the `before` contents are loaded and cleared inside it
};

struct Output {
  std::vector<std::vector<std::byte>> color;
  std::vector<std::byte> depth;
  std::string error;  // the first refusal, if any
};

inline Output run(const PassSpec& spec, const std::vector<DrawItem>& draws, SimdTarget simd = SimdTarget::kBest,
                  uint32_t tile_size = 0, uint32_t threads = 2) {
  Output out;
  auto dev = Device::create({.threads = threads, .tile_size = tile_size, .simd = simd});
  if (!dev) {
    out.error = dev.error().message;
    return out;
  }
  PassDesc pass;
  pass.color_count = uint32_t(spec.colors.size());
  std::vector<Texture> colors;
  for (size_t i = 0; i < spec.colors.size(); ++i) {
    colors.push_back(must(dev->create_texture({.width = spec.width, .height = spec.height, .format = spec.colors[i]})));
    const bool keep = i < spec.before.size() && !spec.before[i].empty();
    if (keep) {
      EXPECT_TRUE(dev->write_texture(colors.back(), spec.before[i]).ok());
    }
    pass.color[i] = {.texture = colors.back(), .clear = !keep || spec.clear_rect.width != 0,
                     .clear_color = spec.clear_color};
  }
  Texture depth{};
  if (spec.depth != Format::kUndefined) {
    depth = must(dev->create_texture({.width = spec.width, .height = spec.height, .format = spec.depth}));
    if (!spec.depth_before.empty()) {
      EXPECT_TRUE(dev->write_texture(depth, spec.depth_before).ok());
    }
    pass.depth = {.texture = depth,
                  .clear = spec.depth_before.empty() || spec.clear_rect.width != 0,
                  .clear_depth = spec.clear_depth,
                  .clear_stencil = spec.clear_stencil};
  }
  pass.viewport = spec.viewport;
  pass.clear_rect = spec.clear_rect;
  if (Status s = dev->begin_pass(pass); !s) {
    out.error = s.error().message;
    return out;
  }
  TestUniforms u;
  u.mvp = window_to_clip(spec.width, spec.height);
  for (const DrawItem& d : draws) {
    auto pipe = dev->create_pipeline(d.program, d.pipeline);
    if (!pipe) {
      out.error = pipe.error().message;
      break;
    }
    const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(d.vertices))}));
    DrawDesc dd;
    dd.vertex_buffers[0] = {vb, 0};
    dd.count = uint32_t(d.vertices.size() / 8);
    dd.uniforms = as_bytes(u);
    if (Status s = dev->draw(*pipe, dd); !s && out.error.empty()) out.error = s.error().message;
  }
  EXPECT_TRUE(dev->end_pass().ok());
  for (size_t i = 0; i < colors.size(); ++i) {
    out.color.emplace_back(size_t(spec.width) * spec.height * bytes_per_pixel(spec.colors[i]));
    EXPECT_TRUE(dev->read_texture(colors[i], out.color.back()).ok());
  }
  if (depth.valid()) {
    out.depth.resize(size_t(spec.width) * spec.height * bytes_per_pixel(spec.depth));
    EXPECT_TRUE(dev->read_texture(depth, out.depth).ok());
  }
  return out;
}

inline uint32_t cell_of(uint32_t x, uint32_t y) { return (y / kCell) * kPerRow + x / kCell; }

// Bytes every pixel of which is a valid texel of f (depth in [0, 1], the
// unused bytes of D32F_S8's stencil word zero), at random.
inline std::vector<std::byte> random_texels(Rng& rng, Format f, size_t pixels) {
  std::vector<std::byte> out(pixels * bytes_per_pixel(f));
  for (auto& b : out) b = std::byte(rng.next() & 0xFF);
  for (size_t i = 0; i < pixels; ++i) {
    if (f == Format::kD32_FLOAT || f == Format::kD32_FLOAT_S8_UINT) {
      const float d = float(rng.uniform(0.0, 1.0));
      std::memcpy(out.data() + bytes_per_pixel(f) * i, &d, 4);
    }
    if (f == Format::kD32_FLOAT_S8_UINT) std::memset(out.data() + 8 * i + 5, 0, 3);
    if (f == Format::kRGBA32_FLOAT) {
      for (int c = 0; c < 4; ++c) {
        const float v = float(rng.uniform(-2.0, 2.0));
        std::memcpy(out.data() + 16 * i + 4 * size_t(c), &v, 4);
      }
    }
    if (f == Format::kRGBA16_FLOAT) {
      // Keep NaNs out: a pass stores float_to_half of the widened NaN,
      // which is the quiet NaN with the same top payload bits, not always
      // the same bits.
      for (int c = 0; c < 4; ++c) {
        uint16_t h;
        std::memcpy(&h, out.data() + 8 * i + 2 * size_t(c), 2);
        if ((h & 0x7C00) == 0x7C00) h = uint16_t(h & ~0x4000);
        std::memcpy(out.data() + 8 * i + 2 * size_t(c), &h, 2);
      }
    }
  }
  return out;
}

inline uint16_t pack565(uint32_t r, uint32_t g, uint32_t b) { return uint16_t(r << 11 | g << 5 | b); }

}  // namespace tessera::test
