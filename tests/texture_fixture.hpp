// What the texture tests share: byte helpers, the box filter of a mip step
// in double (footprints exact for odd sizes, sRGB filtered in linear),
// random valid texels, and TextureTest, a device with the bench scenes'
// TexturedColor shader (colour = texture 0 at uv * vertex colour) that
// renders quads into a target and reads levels back. Included by
// texture_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench_shaders.hpp"
#include "support/must.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/srgb_curve.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"

namespace tessera::test {

using Bytes = std::vector<std::byte>;
using Color = std::array<float, 4>;
using Rgba8 = std::array<uint8_t, 4>;

// A failed call with this code whose message contains `names` (the value
// or rule at fault), for Status and Result alike.
template <class R>
::testing::AssertionResult fails_with(const R& r, ErrorCode code, const std::string& names) {
  if (r.ok())
    return ::testing::AssertionFailure() << "succeeded; expected " << to_string(code) << " naming '" << names << "'";
  const Error& e = r.error();
  if (e.code != code)
    return ::testing::AssertionFailure() << "gave " << to_string(e.code) << " (" << e.message << "), expected "
                                         << to_string(code);
  if (e.message.find(names) == std::string::npos)
    return ::testing::AssertionFailure() << "message '" << e.message << "' does not name '" << names << "'";
  return ::testing::AssertionSuccess();
}

template <class T>
Bytes bytes_of(const std::vector<T>& v) {
  const auto b = std::as_bytes(std::span(v));
  return Bytes(b.begin(), b.end());
}

inline Rgba8 texel_at(const Bytes& level, uint32_t width, uint32_t x, uint32_t y) {
  Rgba8 t;
  std::memcpy(t.data(), level.data() + (size_t(y) * width + x) * 4, 4);
  return t;
}

// ---- The box filter of a mip step, in double ------------------------------------

// One axis: the texels of the level above under destination texel x and
// their weights. An even size halves, a half each; an odd size s = 2n + 1
// has n texels whose footprints [x s / n, (x + 1) s / n) cover 2x, 2x + 1
// and 2x + 2 by (n - x) / s, n / s and (x + 1) / s; size 1 stays itself.
struct Tap {
  uint32_t index;
  double weight;
};
inline std::vector<Tap> box_taps(uint32_t src, uint32_t x) {
  if (src == 1) return {{0, 1.0}};
  if (src % 2 == 0) return {{2 * x, 0.5}, {2 * x + 1, 0.5}};
  const double s = src, n = (src - 1) / 2;
  return {{2 * x, (n - x) / s}, {2 * x + 1, n / s}, {2 * x + 2, (x + 1) / s}};
}

// The next level of a width x height level of 4-byte texels; `decode` and
// `encode` map a byte to the value filtered and back (sRGB colour is
// filtered in linear), rounding to nearest.
template <class Decode, class Encode>
Bytes box_downsample(const Bytes& src, uint32_t width, uint32_t height, Decode decode, Encode encode) {
  const uint32_t dw = mip_extent(width, 1), dh = mip_extent(height, 1);
  Bytes dst(size_t(dw) * dh * 4);
  for (uint32_t y = 0; y < dh; ++y) {
    for (uint32_t x = 0; x < dw; ++x) {
      for (uint32_t c = 0; c < 4; ++c) {
        double sum = 0;
        for (const Tap& ty : box_taps(height, y))
          for (const Tap& tx : box_taps(width, x))
            sum += ty.weight * tx.weight * decode(c, uint8_t(src[(size_t(ty.index) * width + tx.index) * 4 + c]));
        dst[(size_t(y) * dw + x) * 4 + c] = std::byte(encode(c, sum));
      }
    }
  }
  return dst;
}
inline Bytes box_downsample_unorm8(const Bytes& src, uint32_t width, uint32_t height) {
  return box_downsample(
      src, width, height, [](uint32_t, uint8_t v) { return double(v); },
      [](uint32_t, double v) { return uint8_t(std::floor(v + 0.5)); });
}

// The largest channel difference of two 8-bit images of equal size.
inline int max_step_difference(const Bytes& a, const Bytes& b) {
  int worst = a.size() == b.size() ? 0 : 256;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
  return worst;
}

inline Bytes random_bytes(size_t n, Rng& rng) {
  Bytes out(n);
  for (std::byte& b : out) b = std::byte(rng.next() & 0xFF);
  return out;
}

// A valid texel of f in read_texture's layout: depths in [0, 1], stencil
// words with only their low byte set, finite floats.
inline void random_texel(Format f, Rng& rng, std::byte* out) {
  const uint32_t bpp = bytes_per_pixel(f);
  if (f == Format::kD32_FLOAT || f == Format::kD32_FLOAT_S8_UINT) {
    const float depth = float(rng.uniform(0.0, 1.0));
    std::memcpy(out, &depth, 4);
    if (f == Format::kD32_FLOAT_S8_UINT) {
      const uint32_t stencil = uint32_t(rng.range(0, 255));
      std::memcpy(out + 4, &stencil, 4);
    }
  } else if (f == Format::kRGBA32_FLOAT) {
    for (int c = 0; c < 4; ++c) {
      const float v = float(rng.uniform(-4.0, 4.0));
      std::memcpy(out + 4 * c, &v, 4);
    }
  } else {
    for (uint32_t i = 0; i < bpp; ++i) out[i] = std::byte(rng.next() & 0xFF);
  }
}
inline Bytes random_texels(Format f, size_t count, Rng& rng) {
  Bytes out(count * bytes_per_pixel(f));
  for (size_t i = 0; i < count; ++i) random_texel(f, rng, out.data() + i * bytes_per_pixel(f));
  return out;
}

// ---- Draws through TexturedColor ---------------------------------------------------

struct TexVertex {
  float x, y, z;
  float r, g, b, a;
  float u, v;
};

// Two triangles over the window rectangle (x0, y0)-(x1, y1) in pixels,
// uv from (u0, v0) at its top left to (u1, v1) at its bottom right.
inline std::vector<TexVertex> quad(float x0, float y0, float x1, float y1, Color c = {1, 1, 1, 1},
                                   std::array<float, 4> uv = {0, 0, 1, 1}) {
  const TexVertex tl{x0, y0, 0, c[0], c[1], c[2], c[3], uv[0], uv[1]};
  const TexVertex tr{x1, y0, 0, c[0], c[1], c[2], c[3], uv[2], uv[1]};
  const TexVertex br{x1, y1, 0, c[0], c[1], c[2], c[3], uv[2], uv[3]};
  const TexVertex bl{x0, y1, 0, c[0], c[1], c[2], c[3], uv[0], uv[3]};
  return {tl, tr, br, tl, br, bl};
}

struct Draw {
  std::vector<TexVertex> vertices;
  Texture texture{};
  Sampler sampler{};
};

inline DrawDesc draw_desc(Buffer vertices, uint32_t count, const bench::BenchUniforms& u, Texture t, Sampler s) {
  DrawDesc d;
  d.vertex_buffers[0] = {vertices, 0};
  d.count = count;
  d.uniforms = tessera::as_bytes(u);
  d.textures[0] = t;
  d.samplers[0] = s;
  return d;
}

class TextureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto d = Device::create({.threads = 2});
    ASSERT_TRUE(d.ok()) << d.error().message;
    dev_.emplace(std::move(*d));
    textured_ = must(dev().create_pipeline(bench::TexturedColor_program(), {}));
    white_ = texture({.width = 1, .height = 1});
    const Bytes white(4, std::byte{255});
    ASSERT_TRUE(dev().write_texture(white_, white));
    nearest_ = must(dev().create_sampler(
        {.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNearest}));
  }

  Device& dev() { return *dev_; }
  Texture texture(const TextureDesc& desc) { return must(dev().create_texture(desc)); }

  // One pass of the draws over a width x height attachment, positions in
  // its window pixels; the first error (vertex buffers freed either way).
  Status render(const PassDesc& pass, uint32_t width, uint32_t height, const std::vector<Draw>& draws) {
    const bench::BenchUniforms u{window_to_clip(width, height)};
    std::vector<Buffer> buffers;
    Status s;
    for (const Draw& d : draws) {
      auto b = dev().create_buffer({std::as_bytes(std::span(d.vertices))});
      if (!b) {
        s = b.error();
        break;
      }
      buffers.push_back(*b);
    }
    if (s) s = dev().begin_pass(pass);
    if (s) {
      for (size_t i = 0; i < draws.size() && s; ++i)
        s = dev().draw(textured_, draw_desc(buffers[i], uint32_t(draws[i].vertices.size()), u, draws[i].texture,
                                            draws[i].sampler));
      const Status ended = dev().end_pass();
      if (s) s = ended;
    }
    for (Buffer b : buffers) EXPECT_TRUE(dev().destroy(b));
    return s;
  }

  // A width x height RGBA8 target cleared to `clear` with the draws in it, read back.
  Bytes render_rgba8(uint32_t width, uint32_t height, Color clear, const std::vector<Draw>& draws) {
    const Texture target = texture({.width = width, .height = height});
    PassDesc pass;
    pass.color[0] = {.texture = target, .clear_color = clear};
    Status s = render(pass, width, height, draws);
    EXPECT_TRUE(s) << s.error().message;
    Bytes out(size_t(width) * height * 4);
    EXPECT_TRUE(dev().read_texture(target, out));
    EXPECT_TRUE(dev().destroy(target));
    return out;
  }

  // Level `level` of layer `layer`, whole; the caller gives its size.
  Bytes read_level(Texture t, Format f, uint32_t width, uint32_t height, uint32_t level, uint32_t layer = 0) {
    Bytes out(size_t(width) * height * bytes_per_pixel(f));
    Status s = dev().read_texture(t, {.level = level, .layer = layer}, out);
    EXPECT_TRUE(s) << s.error().message;
    return out;
  }

  // That the device still renders after failed calls: a white quad over
  // the middle of a blue 8 x 8 target.
  void expect_device_renders() {
    const Bytes out = render_rgba8(8, 8, {0, 0, 1, 1}, {{quad(2, 2, 6, 6), white_, nearest_}});
    ASSERT_EQ(out.size(), 8u * 8u * 4u);
    EXPECT_EQ(texel_at(out, 8, 4, 4), (Rgba8{255, 255, 255, 255}));
    EXPECT_EQ(texel_at(out, 8, 0, 0), (Rgba8{0, 0, 255, 255}));
  }

  std::optional<Device> dev_;
  Pipeline textured_{};
  Texture white_{};
  Sampler nearest_{};
};

}  // namespace tessera::test
