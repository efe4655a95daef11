// Byte-identical images for every thread count (1, 2, 3, 8), tile size
// (16 to 128), SIMD target this CPU runs, bin budget (forcing several
// back-end flushes per pass) and repeated runs: the classic scene and a
// seeded soup of overlapping, depth-tested, partly clipped triangles.
#include <gtest/gtest.h>

#include <random>

#include "classic_scene.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {


struct Config {
  uint32_t threads;
  uint32_t tile;
  SimdTarget simd;
  size_t bin_memory = 64u << 20;
  std::string name() const {
    return std::string(to_string(simd)) + " threads " + std::to_string(threads) + " tile " +
           std::to_string(tile) + " bins " + std::to_string(bin_memory);
  }
};

std::vector<Config> configs() {
  std::vector<Config> out;
  for (SimdTarget s : device_targets())
    for (uint32_t threads : {1u, 2u, 3u, 8u})
      for (uint32_t tile : {16u, 32u, 48u, 64u, 128u}) out.push_back({threads, tile, s});
  return out;
}

Image classic_scene(const Config& c, uint32_t w, uint32_t h, FrameStats* stats = nullptr) {
  auto device = Device::create({.threads = c.threads, .tile_size = c.tile, .simd = c.simd, .bin_memory = c.bin_memory});
  EXPECT_TRUE(device.ok()) << device.error().message;
  if (!device) return {};
  auto image = demos::render_classic_scene(*device, {.width = w, .height = h});
  EXPECT_TRUE(image.ok()) << image.error().message;
  if (stats) *stats = device->stats();
  return image ? *image : Image{};
}

TEST(Determinism, ClassicSceneSameBytesForEveryConfiguration) {
  const auto all = configs();
  ASSERT_FALSE(all.empty());
  const Image ref = classic_scene(all.front(), 480, 270);
  ASSERT_FALSE(ref.pixels.empty());
  for (const Config& c : all) {
    SCOPED_TRACE(c.name());
    const Image img = classic_scene(c, 480, 270);
    ASSERT_TRUE(img.pixels == ref.pixels) << "image differs from " << all.front().name();
  }
}

TEST(Determinism, SmallBinBudgetFlushesAndGivesTheSameBytes) {
  const Config base{2, 64, SimdTarget::kBest};
  const Image ref = classic_scene(base, 640, 360);
  for (uint32_t threads : {1u, 3u}) {
    Config c{threads, 32, SimdTarget::kBest, 64u << 10};
    SCOPED_TRACE(c.name());
    FrameStats stats;
    const Image img = classic_scene(c, 640, 360, &stats);
    EXPECT_GT(stats.flushes, 1u) << "the budget should force several back-end runs";
    ASSERT_TRUE(img.pixels == ref.pixels);
  }
}

TEST(Determinism, FullHdOneAndTwoThreadsAndRepeatedRuns) {
  const Image one = classic_scene({1, 0, SimdTarget::kBest}, 1920, 1080);
  const Image two = classic_scene({2, 0, SimdTarget::kBest}, 1920, 1080);
  const Image again = classic_scene({2, 0, SimdTarget::kBest}, 1920, 1080);
  ASSERT_FALSE(one.pixels.empty());
  EXPECT_TRUE(one.pixels == two.pixels);
  EXPECT_TRUE(two.pixels == again.pixels);
}

// 3000 random triangles with random depth and colour in a perspective
// frustum, some crossing the near plane and some far outside the screen.
DrawSpec triangle_soup(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-4.0f, 4.0f), z(-12.0f, 0.5f), size(-0.6f, 0.6f), col(0.0f, 1.0f);
  DrawSpec d;
  d.program = ClipColor_program();
  d.pipeline.depth = {.test = true, .write = true, .compare = Compare::kLessEqual};
  d.uniforms.mvp = perspective(radians(60), 1.0f, 0.25f, 50.0f);
  for (int t = 0; t < 3000; ++t) {
    const float cx = xy(rng), cy = xy(rng), cz = z(rng);
    for (int k = 0; k < 3; ++k) {
      d.vertices.insert(d.vertices.end(), {cx + size(rng) * 3, cy + size(rng) * 3, cz + size(rng), 1.0f,
                                           col(rng), col(rng), col(rng), 1.0f});
    }
  }
  return d;
}

TEST(Determinism, TriangleSoupSameBytesForEveryConfiguration) {
  const uint32_t seed = 4242;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const DrawSpec soup = triangle_soup(seed);
  const TargetSpec target{.width = 256, .height = 256, .depth = Format::kD32_FLOAT};
  std::vector<std::byte> ref_color, ref_depth;
  for (const Config& c : configs()) {
    SCOPED_TRACE(c.name());
    auto device = Device::create({.threads = c.threads, .tile_size = c.tile, .simd = c.simd});
    ASSERT_TRUE(device.ok());
    Rendered out = render(*device, target, std::span(&soup, 1));
    ASSERT_EQ(out.color.size(), 1u);
    if (ref_color.empty()) {
      ref_color = out.color[0];
      ref_depth = out.depth;
      EXPECT_GT(out.stats.primitives_clipped, 0u) << "the soup should exercise clipping";
      continue;
    }
    ASSERT_TRUE(out.color[0] == ref_color);
    ASSERT_TRUE(out.depth == ref_depth);
  }
}

// Many instances of a mesh whose vertex count is not a multiple of the
// vector width: each instance's vertices are shaded by their own jobs, in
// parallel, and must not spill into the next instance's.
TEST(Determinism, InstancedDrawsSameBytesForEveryThreadCount) {
  DrawSpec d;
  d.program = Instanced_program();
  d.pipeline.bindings[0] = {.stride = 32};
  d.pipeline.bindings[1] = {.stride = 16, .per_instance = true};
  d.pipeline.attributes[0] = {.binding = 0, .format = VertexFormat::kFloat32x4, .offset = 0};
  d.pipeline.attributes[1] = {.binding = 0, .format = VertexFormat::kFloat32x4, .offset = 16};
  d.pipeline.attributes[2] = {.binding = 1, .format = VertexFormat::kFloat32x4, .offset = 0};
  d.pipeline.attribute_count = 3;
  d.uniforms.mvp = window_to_clip(128, 128);
  // A 37-vertex strip-like list: 12 triangles plus one spare vertex.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(0.0f, 24.0f), col(0.0f, 1.0f);
  for (int v = 0; v < 37; ++v) d.vertices.insert(d.vertices.end(), {pos(rng), pos(rng), 0, 1, col(rng), col(rng), col(rng), 1});
  d.count = 36;
  d.instance_count = 25;
  for (int i = 0; i < 25; ++i) d.instances.insert(d.instances.end(), {float(i % 5) * 24.0f, float(i / 5) * 24.0f, 0, 0});
  const TargetSpec target{.width = 128, .height = 128};
  std::vector<std::byte> ref;
  for (uint32_t threads : {1u, 2u, 3u, 8u}) {
    for (int repeat = 0; repeat < 3; ++repeat) {
      SCOPED_TRACE("threads " + std::to_string(threads));
      auto device = Device::create({.threads = threads});
      ASSERT_TRUE(device.ok());
      Rendered out = render(*device, target, std::span(&d, 1));
      ASSERT_EQ(out.color.size(), 1u);
      if (ref.empty()) {
        ref = out.color[0];
        EXPECT_EQ(out.stats.primitives_in, 12u * 25u);
      }
      ASSERT_TRUE(out.color[0] == ref);
    }
  }
}

}  // namespace
}  // namespace tessera::test
