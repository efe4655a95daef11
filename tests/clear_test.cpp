// Clears of a sub-rectangle (PassDesc::clear_rect): inside it every
// attachment takes its clear value (colour in RGBA8, R8 and RGBA32F; depth
// in D32F and D24S8 with stencil), outside it keeps what it held, for tile
// sizes smaller and larger than the rectangle and a rectangle reaching past
// the target; and a draw after a partial clear depth-tests against the
// cleared and the kept depth alike (hierarchical depth refreshed). Transient
// attachments (store = false) are not written back, yet carry their values
// across the back-end runs of one pass.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "output/blend.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kW = 75, kH = 41;

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}

// A white full-screen quad in clip space (position, colour), ClipColor's
// attributes, drawn as the one draw of a pass.
const std::vector<float> kQuad = {-1, -1, 0, 1, 1, 1, 1, 1, 1, -1, 0, 1, 1, 1, 1, 1, 1, 1, 0, 1, 1, 1, 1, 1,
                                  -1, -1, 0, 1, 1, 1, 1, 1, 1, 1,  0, 1, 1, 1, 1, 1, -1, 1, 0, 1, 1, 1, 1, 1};
Status quad_pass(Device& dev, const PassDesc& pass, Pipeline pipe, Buffer vb) {
  if (Status s = dev.begin_pass(pass); !s) return s;
  TestUniforms u;
  DrawDesc dd;
  dd.vertex_buffers[0] = {vb, 0};
  dd.count = 6;
  dd.uniforms = as_bytes(u);
  const Status drawn = dev.draw(pipe, dd);
  const Status ended = dev.end_pass();
  return drawn ? ended : drawn;
}

bool inside(const Scissor& r, uint32_t x, uint32_t y) {
  return int64_t(x) >= r.x && int64_t(x) < r.x + int64_t(r.width) && int64_t(y) >= r.y &&
         int64_t(y) < r.y + int64_t(r.height);
}

TEST(ClearRect, InsideClearedOutsideKept) {
  const Scissor rects[] = {{10, 5, 37, 20}, {60, 30, 100, 100}, {0, 0, 1, 1}};
  for (Format cf : {Format::kRGBA8_UNORM, Format::kR8_UNORM, Format::kRGBA32_FLOAT}) {
    for (Format df : {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT}) {
      for (uint32_t tile : {16u, 64u}) {
        for (const Scissor& rect : rects) {
          SCOPED_TRACE(::testing::Message() << to_string(cf) << " " << to_string(df) << " tile " << tile
                                            << " rect " << rect.x << "," << rect.y << " " << rect.width << "x"
                                            << rect.height);
          auto dev = Device::create({.threads = 2, .tile_size = tile});
          ASSERT_TRUE(dev.ok());
          const Texture color = must(dev->create_texture({.width = kW, .height = kH, .format = cf}));
          const Texture depth = must(dev->create_texture({.width = kW, .height = kH, .format = df}));
          Rng rng(kW * tile + uint64_t(cf) * 7 + uint64_t(df));
          const size_t pixels = size_t(kW) * kH, cb = bytes_per_pixel(cf);
          std::vector<std::byte> c0(pixels * cb), d0(pixels * 4);
          if (cf == Format::kRGBA32_FLOAT) {
            for (size_t i = 0; i < pixels * 4; ++i) {
              const float v = float(rng.uniform(-1, 2));
              std::memcpy(c0.data() + 4 * i, &v, 4);
            }
          } else {
            for (auto& b : c0) b = std::byte(rng.next() & 0xFF);
          }
          for (size_t i = 0; i < pixels; ++i) {
            const uint32_t v = df == Format::kD32_FLOAT
                                   ? [&] {
                                       const float f = float(rng.uniform(0, 1));
                                       uint32_t u;
                                       std::memcpy(&u, &f, 4);
                                       return u;
                                     }()
                                   : uint32_t(rng.next());
            std::memcpy(d0.data() + 4 * i, &v, 4);
          }
          ASSERT_TRUE(dev->write_texture(color, c0).ok());
          ASSERT_TRUE(dev->write_texture(depth, d0).ok());
          PassDesc pass;
          pass.color[0] = {.texture = color, .clear = true, .clear_color = {0.25f, 0.5f, 0.75f, 1.0f}};
          pass.depth = {.texture = depth, .clear = true, .clear_depth = 0.375f, .clear_stencil = 9};
          pass.clear_rect = rect;
          ASSERT_TRUE(dev->begin_pass(pass).ok());
          ASSERT_TRUE(dev->end_pass().ok());
          std::vector<std::byte> c1(c0.size()), d1(d0.size());
          ASSERT_TRUE(dev->read_texture(color, c1).ok());
          ASSERT_TRUE(dev->read_texture(depth, d1).ok());
          // The clear values as stored.
          std::vector<std::byte> cc(cb);
          const float clear[4] = {0.25f, 0.5f, 0.75f, 1.0f};
          if (cf == Format::kRGBA32_FLOAT) {
            std::memcpy(cc.data(), clear, 16);
          } else {
            for (size_t k = 0; k < cb; ++k) cc[k] = std::byte(detail::float_to_unorm8(clear[k]));
          }
          uint32_t dc;
          if (df == Format::kD32_FLOAT) {
            const float z = 0.375f;
            std::memcpy(&dc, &z, 4);
          } else {
            dc = (uint32_t(0.375f * 16777215.0f + 0.5f) << 8) | 9u;
          }
          for (uint32_t y = 0; y < kH; ++y) {
            for (uint32_t x = 0; x < kW; ++x) {
              const size_t i = size_t(y) * kW + x;
              const bool in = inside(rect, x, y);
              ASSERT_EQ(std::memcmp(c1.data() + cb * i, in ? cc.data() : c0.data() + cb * i, cb), 0)
                  << "colour at " << x << "," << y << (in ? " (inside)" : " (outside)");
              uint32_t got, want;
              std::memcpy(&got, d1.data() + 4 * i, 4);
              std::memcpy(&want, d0.data() + 4 * i, 4);
              ASSERT_EQ(got, in ? dc : want) << "depth at " << x << "," << y << (in ? " (inside)" : " (outside)");
            }
          }
        }
      }
    }
  }
}

TEST(ClearRect, DrawTestsAgainstClearedAndKeptDepth) {
  for (uint32_t tile : {16u, 64u}) {
    auto dev = Device::create({.threads = 2, .tile_size = tile});
    ASSERT_TRUE(dev.ok());
    const Texture color = must(dev->create_texture({.width = kW, .height = kH}));
    const Texture depth = must(dev->create_texture({.width = kW, .height = kH, .format = Format::kD32_FLOAT}));
    // Everything near (0.2) first; the rectangle is cleared to far, so a
    // quad at 0.5 with LESS lands inside it only.
    {
      PassDesc pass;
      pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 1}};
      pass.depth = {.texture = depth, .clear = true, .clear_depth = 0.2f};
      ASSERT_TRUE(dev->begin_pass(pass).ok());
      ASSERT_TRUE(dev->end_pass().ok());
    }
    const Scissor rect{20, 8, 30, 25};
    auto pipe = must(dev->create_pipeline(ClipColor_program(), {.depth = {.test = true, .compare = Compare::kLess}}));
    const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(kQuad))}));
    PassDesc pass;
    pass.color[0] = {.texture = color, .clear = false};
    pass.depth = {.texture = depth, .clear = true, .clear_depth = 1.0f};
    pass.clear_rect = rect;
    ASSERT_TRUE(quad_pass(*dev, pass, pipe, vb).ok());
    std::vector<std::byte> img(size_t(kW) * kH * 4);
    ASSERT_TRUE(dev->read_texture(color, img).ok());
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x)
        ASSERT_EQ(rgba8_at(img, kW, x, y), inside(rect, x, y) ? 0xFFFFFFFFu : 0xFF000000u)
            << "tile " << tile << " pixel " << x << "," << y;
  }
}

// Transient attachments (store = false): the pass tests and writes them in
// its tiles but need not write them back.
TEST(TransientAttachments, OnePassLeavesTheTextureUnwritten) {
  auto dev = Device::create({.threads = 2, .tile_size = 32});
  ASSERT_TRUE(dev.ok());
  const Texture color = must(dev->create_texture({.width = kW, .height = kH}));
  const Texture depth = must(dev->create_texture({.width = kW, .height = kH, .format = Format::kD32_FLOAT}));
  Rng rng(77);
  std::vector<std::byte> c0(size_t(kW) * kH * 4), d0(size_t(kW) * kH * 4);
  for (auto& b : c0) b = std::byte(rng.next() & 0xFF);
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const float v = float(rng.uniform(0, 1));
    std::memcpy(d0.data() + 4 * i, &v, 4);
  }
  auto pipe = must(dev->create_pipeline(ClipColor_program(),
                                        {.depth = {.test = true, .write = true, .compare = Compare::kLess}}));
  const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(kQuad))}));
  for (const bool store_color : {true, false}) {
    SCOPED_TRACE(store_color ? "colour stored" : "colour transient");
    ASSERT_TRUE(dev->write_texture(color, c0).ok());
    ASSERT_TRUE(dev->write_texture(depth, d0).ok());
    PassDesc pass;
    pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 1}, .store = store_color};
    pass.depth = {.texture = depth, .clear = true, .clear_depth = 1.0f, .store = false};
    ASSERT_TRUE(quad_pass(*dev, pass, pipe, vb).ok());
    std::vector<std::byte> c1(c0.size()), d1(d0.size());
    ASSERT_TRUE(dev->read_texture(color, c1).ok());
    ASSERT_TRUE(dev->read_texture(depth, d1).ok());
    // The draw passed the cleared depth everywhere, yet the depth texture
    // holds what it held before.
    EXPECT_TRUE(d1 == d0);
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x)
        ASSERT_EQ(rgba8_at(c1, kW, x, y), store_color ? 0xFFFFFFFFu : rgba8_at(c0, kW, x, y))
            << "pixel " << x << "," << y;
  }
}

// A pass split into several back-end runs stores and reloads its tiles
// between them, transient depth included: a far quad drawn after a near
// grid of many triangles must stay hidden across the flushes.
TEST(TransientAttachments, DepthSurvivesFlushesWithinThePass) {
  constexpr uint32_t kCells = 120;
  std::vector<float> v;
  // Position (x, y, z, 1), colour (0, g, 1 - g, 1): the grid blue, the far quad green.
  auto vertex = [&](float x, float y, float z, float g) { v.insert(v.end(), {x, y, z, 1, 0, g, 1 - g, 1}); };
  for (uint32_t j = 0; j < kCells; ++j)
    for (uint32_t i = 0; i < kCells; ++i) {
      const float x0 = -1 + 2.0f * float(i) / kCells, x1 = -1 + 2.0f * float(i + 1) / kCells;
      const float y0 = -1 + 2.0f * float(j) / kCells, y1 = -1 + 2.0f * float(j + 1) / kCells;
      for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}})
        vertex(x, y, -0.5f, 0);
    }
  const uint32_t grid_vertices = uint32_t(v.size() / 8);
  for (const auto& [x, y] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, -1.0f}, {1.0f, 1.0f},
                             {-1.0f, 1.0f}})
    vertex(x, y, 0.5f, 1);
  auto render = [&](bool store_depth, FrameStats* stats) {
    auto dev = Device::create({.threads = 2, .tile_size = 32, .bin_memory = 64u << 10});
    EXPECT_TRUE(dev.ok());
    const Texture color = must(dev->create_texture({.width = kW, .height = kH}));
    const Texture depth = must(dev->create_texture({.width = kW, .height = kH, .format = Format::kD32_FLOAT}));
    auto pipe = must(dev->create_pipeline(ClipColor_program(),
                                          {.depth = {.test = true, .write = true, .compare = Compare::kLess}}));
    const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(v))}));
    PassDesc pass;
    pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 1}};
    pass.depth = {.texture = depth, .clear = true, .clear_depth = 1.0f, .store = store_depth};
    EXPECT_TRUE(dev->begin_pass(pass).ok());
    TestUniforms u;
    DrawDesc dd;
    dd.vertex_buffers[0] = {vb, 0};
    dd.uniforms = as_bytes(u);
    dd.count = grid_vertices;
    EXPECT_TRUE(dev->draw(pipe, dd).ok());
    dd.first = grid_vertices;
    dd.count = 6;
    EXPECT_TRUE(dev->draw(pipe, dd).ok());
    EXPECT_TRUE(dev->end_pass().ok());
    *stats = dev->stats();
    std::vector<std::byte> img(size_t(kW) * kH * 4);
    EXPECT_TRUE(dev->read_texture(color, img).ok());
    return img;
  };
  FrameStats stored_stats, transient_stats;
  const auto stored = render(true, &stored_stats);
  const auto transient = render(false, &transient_stats);
  EXPECT_GT(transient_stats.flushes, 1u) << "the budget should force several back-end runs";
  EXPECT_EQ(transient_stats.flushes, stored_stats.flushes);
  EXPECT_TRUE(transient == stored);
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x)
      ASSERT_EQ(rgba8_at(transient, kW, x, y), 0xFFFF0000u) << "the far quad shows at " << x << "," << y;
}

}  // namespace
}  // namespace tessera::test
