// The accumulation buffer (Device::accumulate) against a scalar model of
// types.hpp's AccumOp with the same float operations: a sequence of every
// op over RGBA8, R8 and RGBA32F colour, exact; jittered anti-aliasing
// built on it as early games did (four sub-pixel-shifted renders averaged:
// edge pixels take the fractions in between); and refused input.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <set>
#include <vector>

#include "output/blend.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

using detail::float_to_unorm8;
using detail::unorm8_to_float;

constexpr uint32_t kW = 13, kH = 7;

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}

TEST(Accumulate, EveryOpMatchesTheModel) {
  for (Format f : {Format::kRGBA8_UNORM, Format::kR8_UNORM, Format::kRGBA32_FLOAT}) {
    SCOPED_TRACE(to_string(f));
    Rng rng(31 + uint64_t(f));
    auto dev = Device::create({.threads = 1});
    ASSERT_TRUE(dev.ok());
    const Texture color = must(dev->create_texture({.width = kW, .height = kH, .format = f}));
    const Texture accum = must(dev->create_texture({.width = kW, .height = kH, .format = Format::kRGBA32_FLOAT}));
    const size_t pixels = size_t(kW) * kH, bpp = bytes_per_pixel(f);
    auto random_color = [&]() {
      std::vector<std::byte> c(pixels * bpp);
      if (f == Format::kRGBA32_FLOAT) {
        for (size_t i = 0; i < pixels * 4; ++i) {
          const float v = float(rng.uniform(-1, 2));
          std::memcpy(c.data() + 4 * i, &v, 4);
        }
      } else {
        for (auto& b : c) b = std::byte(rng.next() & 0xFF);
      }
      return c;
    };
    auto as_float = [&](const std::vector<std::byte>& c, size_t i, int k) -> float {
      if (f == Format::kRGBA32_FLOAT) {
        float v;
        std::memcpy(&v, c.data() + 16 * i + 4 * size_t(k), 4);
        return v;
      }
      if (f == Format::kR8_UNORM) return k == 0 ? unorm8_to_float(uint8_t(c[i])) : k == 3 ? 1.0f : 0.0f;
      return unorm8_to_float(uint8_t(c[4 * i + size_t(k)]));
    };
    std::vector<float> model(pixels * 4, 0.0f);
    struct Step {
      AccumOp op;
      float value;
    };
    const Step steps[] = {{AccumOp::kLoad, 0.5f},      {AccumOp::kAccumulate, 0.25f}, {AccumOp::kAdd, 0.1f},
                          {AccumOp::kMultiply, 1.5f},  {AccumOp::kAccumulate, -0.3f}, {AccumOp::kReturn, 0.8f}};
    std::vector<std::byte> c = random_color();
    ASSERT_TRUE(dev->write_texture(color, c).ok());
    for (const Step& s : steps) {
      ASSERT_TRUE(dev->accumulate(s.op, accum, color, s.value).ok());
      for (size_t i = 0; i < pixels; ++i) {
        for (int k = 0; k < 4; ++k) {
          float& a = model[4 * i + size_t(k)];
          const float cv = as_float(c, i, k);
          switch (s.op) {
            case AccumOp::kAccumulate: a += s.value * cv; break;
            case AccumOp::kLoad: a = s.value * cv; break;
            case AccumOp::kAdd: a += s.value; break;
            case AccumOp::kMultiply: a *= s.value; break;
            case AccumOp::kReturn: break;
          }
        }
      }
      if (s.op == AccumOp::kAccumulate) {  // a new frame for the next step
        c = random_color();
        ASSERT_TRUE(dev->write_texture(color, c).ok());
      }
    }
    std::vector<std::byte> acc(pixels * 16), got(pixels * bpp);
    ASSERT_TRUE(dev->read_texture(accum, acc).ok());
    ASSERT_EQ(std::memcmp(acc.data(), model.data(), acc.size()), 0) << "accumulation texture";
    ASSERT_TRUE(dev->read_texture(color, got).ok());
    for (size_t i = 0; i < pixels; ++i) {
      const int channels = f == Format::kR8_UNORM ? 1 : 4;
      for (int k = 0; k < channels; ++k) {
        const float r = 0.8f * model[4 * i + size_t(k)];
        if (f == Format::kRGBA32_FLOAT) {
          float v;
          std::memcpy(&v, got.data() + 16 * i + 4 * size_t(k), 4);
          ASSERT_EQ(v, r) << "pixel " << i << " channel " << k;
        } else {
          ASSERT_EQ(uint8_t(got[i * bpp + size_t(k)]), float_to_unorm8(r)) << "pixel " << i << " channel " << k;
        }
      }
    }
  }
}

TEST(Accumulate, JitteredFramesAntiAliasAnEdge) {
  auto dev = Device::create({.threads = 2});
  ASSERT_TRUE(dev.ok());
  constexpr uint32_t kSize = 32;
  const Texture accum =
      must(dev->create_texture({.width = kSize, .height = kSize, .format = Format::kRGBA32_FLOAT}));
  // A white triangle with a slanted edge, shifted by a quarter pixel each frame.
  const float jitter[4][2] = {{-0.375f, -0.125f}, {0.125f, -0.375f}, {0.375f, 0.125f}, {-0.125f, 0.375f}};
  Texture color{};
  for (int k = 0; k < 4; ++k) {
    DrawSpec d;
    d.program = ClipColor_program();
    d.vertices = {3, 2, 0, 1, 1, 1, 1, 1, 29, 9, 0, 1, 1, 1, 1, 1, 8, 30, 0, 1, 1, 1, 1, 1};
    for (size_t v = 0; v < d.vertices.size(); v += 8) {
      d.vertices[v] += jitter[k][0];
      d.vertices[v + 1] += jitter[k][1];
    }
    d.uniforms.mvp = window_to_clip(kSize, kSize);
    // Render into a texture of this device so it can be accumulated.
    if (!color.valid()) color = must(dev->create_texture({.width = kSize, .height = kSize}));
    auto pipe = must(dev->create_pipeline(d.program, d.pipeline));
    const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(d.vertices))}));
    PassDesc pass;
    pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 1}};
    ASSERT_TRUE(dev->begin_pass(pass).ok());
    DrawDesc dd;
    dd.vertex_buffers[0] = {vb, 0};
    dd.count = 3;
    dd.uniforms = as_bytes(d.uniforms);
    ASSERT_TRUE(dev->draw(pipe, dd).ok());
    ASSERT_TRUE(dev->end_pass().ok());
    ASSERT_TRUE(dev->accumulate(k == 0 ? AccumOp::kLoad : AccumOp::kAccumulate, accum, color, 0.25f).ok());
  }
  ASSERT_TRUE(dev->accumulate(AccumOp::kReturn, accum, color, 1.0f).ok());
  std::vector<std::byte> img(size_t(kSize) * kSize * 4);
  ASSERT_TRUE(dev->read_texture(color, img).ok());
  // Every pixel is covered by 0 to 4 of the frames: red is one of five values.
  const std::set<int> allowed = {0, 64, 128, 191, 255};
  std::set<int> seen;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const int r = int(rgba8_at(img, kSize, x, y) & 0xFF);
      ASSERT_TRUE(allowed.count(r)) << "pixel " << x << "," << y << " red " << r;
      seen.insert(r);
    }
  }
  EXPECT_EQ(seen.size(), allowed.size()) << "the edge should take every fraction";
}

TEST(Accumulate, BadInputIsRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  const Texture c8 = must(dev->create_texture({.width = 4, .height = 4}));
  const Texture a = must(dev->create_texture({.width = 4, .height = 4, .format = Format::kRGBA32_FLOAT}));
  const Texture small = must(dev->create_texture({.width = 2, .height = 4, .format = Format::kRGBA32_FLOAT}));
  const Texture z = must(dev->create_texture({.width = 4, .height = 4, .format = Format::kD32_FLOAT}));
  EXPECT_FALSE(dev->accumulate(AccumOp::kLoad, c8, c8, 1.0f).ok());     // accumulation not RGBA32F
  EXPECT_FALSE(dev->accumulate(AccumOp::kLoad, small, c8, 1.0f).ok());  // sizes differ
  EXPECT_FALSE(dev->accumulate(AccumOp::kLoad, a, z, 1.0f).ok());       // depth is not colour
  EXPECT_FALSE(dev->accumulate(AccumOp::kAdd, a, c8, std::numeric_limits<float>::quiet_NaN()).ok());
  EXPECT_FALSE(dev->accumulate(AccumOp(9), a, c8, 1.0f).ok());
  PassDesc pass;
  pass.color[0].texture = c8;
  ASSERT_TRUE(dev->begin_pass(pass).ok());
  auto s = dev->accumulate(AccumOp::kLoad, a, c8, 1.0f);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("pass is open"), std::string::npos) << s.error().message;
  ASSERT_TRUE(dev->end_pass().ok());
  EXPECT_TRUE(dev->accumulate(AccumOp::kLoad, a, c8, 1.0f).ok());
}

}  // namespace
}  // namespace tessera::test
