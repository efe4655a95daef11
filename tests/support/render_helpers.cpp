// Device-driving helpers for tests (render_helpers.hpp).
#include "support/render_helpers.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace tessera::test {

std::vector<SimdTarget> device_targets() {
  std::vector<SimdTarget> out;
  for (SimdTarget t : {SimdTarget::kAVX512, SimdTarget::kAVX2, SimdTarget::kSSE4, SimdTarget::kNEON})
    if (Device::create({.threads = 1, .simd = t})) out.push_back(t);
  return out;
}

Mat4f window_to_clip(uint32_t width, uint32_t height) {
  Mat4f m;
  m.m[0][0] = 2.0f / float(width);
  m.m[3][0] = -1.0f;
  m.m[1][1] = -2.0f / float(height);
  m.m[3][1] = 1.0f;
  return m;
}

std::vector<float> depth_ramp_quad(float z_left, float z_right) {
  const float c[4][3] = {{-1, -1, z_left}, {1, -1, z_right}, {1, 1, z_right}, {-1, 1, z_left}};
  std::vector<float> v;
  for (int k : {0, 1, 2, 0, 2, 3}) v.insert(v.end(), {c[k][0], c[k][1], c[k][2], 1.0f, 1, 1, 1, 1});
  return v;
}

uint32_t rgba8_at(const std::vector<std::byte>& pixels, uint32_t width, uint32_t x, uint32_t y) {
  uint32_t v;
  std::memcpy(&v, pixels.data() + (size_t(y) * width + x) * 4, 4);
  return v;
}

float rgba32f_at(const std::vector<std::byte>& pixels, uint32_t width, uint32_t x, uint32_t y, int c) {
  float v;
  std::memcpy(&v, pixels.data() + ((size_t(y) * width + x) * 4 + size_t(c)) * 4, 4);
  return v;
}

uint32_t tile_word_of(Format f, const std::byte* texel) {
  const auto* b = reinterpret_cast<const uint8_t*>(texel);
  switch (f) {
    case Format::kBGRA8_UNORM: return uint32_t(b[2]) | uint32_t(b[1]) << 8 | uint32_t(b[0]) << 16 | uint32_t(b[3]) << 24;
    case Format::kRGB565_UNORM: {
      const uint32_t v = uint32_t(b[0]) | uint32_t(b[1]) << 8, r = v >> 11, g = (v >> 5) & 63, bl = v & 31;
      return ((r << 3) | (r >> 2)) | ((g << 2) | (g >> 4)) << 8 | ((bl << 3) | (bl >> 2)) << 16 | 0xFF000000u;
    }
    case Format::kRG8_UNORM: return uint32_t(b[0]) | uint32_t(b[1]) << 8 | 0xFF000000u;
    default: return uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
  }
}

void texel_of_tile_word(Format f, uint32_t word, std::byte* texel) {
  auto* b = reinterpret_cast<uint8_t*>(texel);
  const uint8_t r = uint8_t(word), g = uint8_t(word >> 8), bl = uint8_t(word >> 16), a = uint8_t(word >> 24);
  switch (f) {
    case Format::kBGRA8_UNORM: b[0] = bl, b[1] = g, b[2] = r, b[3] = a; break;
    case Format::kRGB565_UNORM: {
      const auto v = uint16_t((r >> 3) << 11 | (g >> 2) << 5 | (bl >> 3));
      std::memcpy(b, &v, 2);
      break;
    }
    case Format::kRG8_UNORM: b[0] = r, b[1] = g; break;
    default: b[0] = r, b[1] = g, b[2] = bl, b[3] = a; break;
  }
}

detail::TargetEncoding encoding_of(Format f, bool dither) {
  switch (f) {
    case Format::kRGBA8_SRGB: return detail::TargetEncoding::kSRGB;
    case Format::kRGB565_UNORM: return dither ? detail::TargetEncoding::kRGB565Dither : detail::TargetEncoding::kRGB565;
    case Format::kRG8_UNORM: return detail::TargetEncoding::kRG8;
    case Format::kRGBA16_FLOAT: return detail::TargetEncoding::kRGBA16F;
    default: return detail::TargetEncoding::kNone;
  }
}

Rendered render(Device& device, const TargetSpec& target, std::span<const DrawSpec> draws) {
  Rendered out;
  std::vector<Texture> colors;
  for (uint32_t i = 0; i < target.color_count; ++i) {
    auto t = device.create_texture(
        {.width = target.width, .height = target.height, .format = target.color, .samples = target.samples});
    if (!t) {
      ADD_FAILURE() << "create_texture: " << t.error().message;
      return out;
    }
    colors.push_back(*t);
  }
  Texture depth{};
  if (target.depth != Format::kUndefined) {
    auto t = device.create_texture(
        {.width = target.width, .height = target.height, .format = target.depth, .samples = target.samples});
    if (!t) {
      ADD_FAILURE() << "create_texture: " << t.error().message;
      return out;
    }
    depth = *t;
  }
  PassDesc pass;
  pass.color_count = target.color_count;
  for (uint32_t i = 0; i < target.color_count; ++i)
    pass.color[i] = {.texture = colors[i], .clear = true, .clear_color = target.clear_color};
  pass.depth = {.texture = depth, .clear = true, .clear_depth = target.clear_depth};
  pass.viewport = target.viewport;
  pass.scissor = target.scissor;

  std::vector<Buffer> buffers;
  std::vector<Pipeline> pipes;
  auto fail = [&](const char* what, const Error& e) {
    ADD_FAILURE() << what << ": " << e.message;
    return out;
  };
  if (Status s = device.begin_pass(pass); !s) return fail("begin_pass", s.error());
  for (const DrawSpec& d : draws) {
    auto pipe = device.create_pipeline(d.program, d.pipeline);
    if (!pipe) return fail("create_pipeline", pipe.error());
    pipes.push_back(*pipe);
    DrawDesc dd;
    dd.uniforms = as_bytes(d.uniforms);
    dd.first = d.first;
    dd.base_vertex = d.base_vertex;
    dd.instance_count = d.instance_count;
    if (!d.vertices.empty()) {
      auto vb = device.create_buffer({std::as_bytes(std::span(d.vertices))});
      if (!vb) return fail("create_buffer", vb.error());
      buffers.push_back(*vb);
      dd.vertex_buffers[0] = {*vb, 0};
    }
    if (!d.instances.empty()) {
      auto ib = device.create_buffer({std::as_bytes(std::span(d.instances))});
      if (!ib) return fail("create_buffer", ib.error());
      buffers.push_back(*ib);
      dd.vertex_buffers[1] = {*ib, 0};
    }
    uint32_t n = 0;
    if (!d.indices.empty()) {
      std::vector<uint16_t> i16(d.indices.begin(), d.indices.end());
      auto ib = d.index_type == IndexType::kUint16 ? device.create_buffer({std::as_bytes(std::span(i16))})
                                                   : device.create_buffer({std::as_bytes(std::span(d.indices))});
      if (!ib) return fail("create_buffer", ib.error());
      buffers.push_back(*ib);
      dd.index_buffer = *ib;
      dd.index_type = d.index_type;
      n = uint32_t(d.indices.size());
    } else {
      const uint32_t stride = d.pipeline.bindings[0].stride ? d.pipeline.bindings[0].stride / 4 : kPosColorFloats;
      n = uint32_t(d.vertices.size() / stride);
    }
    dd.count = d.count ? d.count : n - d.first;
    if (Status s = device.draw(*pipe, dd); !s) return fail("draw", s.error());
  }
  device.reset_stats();
  if (Status s = device.end_pass(); !s) return fail("end_pass", s.error());
  out.stats = device.stats();
  const size_t bpp = bytes_per_pixel(target.color);
  for (Texture t : colors) {
    std::vector<std::byte> px(size_t(target.width) * target.height * target.samples * bpp);
    if (Status s = device.read_texture(t, px); !s) return fail("read_texture", s.error());
    out.color.push_back(std::move(px));
    (void)device.destroy(t);
  }
  if (depth.valid()) {
    out.depth.resize(size_t(target.width) * target.height * target.samples * 4);
    if (Status s = device.read_texture(depth, out.depth); !s) return fail("read_texture", s.error());
    (void)device.destroy(depth);
  }
  for (Buffer b : buffers) (void)device.destroy(b);
  for (Pipeline p : pipes) (void)device.destroy(p);
  return out;
}

}  // namespace tessera::test
