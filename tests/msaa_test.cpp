// Multisampling: coverage at Vulkan's standard sample positions (each sample
// plane against an exact integer edge test), watertight meshes at 2, 4 and
// 8 samples, the box resolve of an edge, per-sample depth and stencil,
// shading once per pixel or per sample, centroid interpolation,
// alpha-to-coverage and the shader's sample mask, the same bytes for any
// thread count and SIMD target, and the errors for unsupported state.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"
#include "tessera/math.hpp"

namespace tessera::test {
namespace {

// Vulkan's standard locations in sixteenths of a pixel (the spec's table),
// written out again here so that a wrong table in the library fails.
std::vector<std::array<int, 2>> standard_positions(uint32_t samples) {
  switch (samples) {
    case 2: return {{12, 12}, {4, 4}};
    case 4: return {{6, 2}, {14, 6}, {2, 10}, {10, 14}};
    case 8: return {{9, 5}, {7, 11}, {13, 9}, {5, 3}, {3, 13}, {1, 7}, {11, 15}, {15, 1}};
    default: return {{8, 8}};
  }
}


// A vertex of the {Vec4 pos, Vec4 color} shaders in window pixels.
void push_vertex(std::vector<float>& v, float x, float y, float z, std::array<float, 4> c) {
  v.insert(v.end(), {x, y, z, 1.0f, c[0], c[1], c[2], c[3]});
}

DrawSpec window_draw(Program program, uint32_t size, std::vector<float> vertices) {
  DrawSpec d;
  d.program = std::move(program);
  d.vertices = std::move(vertices);
  d.uniforms.mvp = window_to_clip(size, size);
  return d;
}

// Whether the sample at (px, py) (1/256 pixel) is inside the triangle with
// window vertices in 1/256 pixel; a sample exactly on an edge fails the
// test, which the geometry below is chosen to avoid.
bool inside(const int64_t (&x)[3], const int64_t (&y)[3], int64_t px, int64_t py) {
  const int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
  bool in = true;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const int64_t e = (x[j] - x[i]) * (py - y[i]) - (y[j] - y[i]) * (px - x[i]);
    EXPECT_NE(e, 0) << "a sample lies on an edge: choose other vertices";
    in = in && (area > 0 ? e > 0 : e < 0);
  }
  return in;
}

constexpr uint32_t kSize = 32;

// One white triangle on black, RGBA8, with an awkward slope on every edge.
struct EdgeCase {
  float x[3], y[3];
};
constexpr EdgeCase kEdgeTriangle{{2.0f + 3.0f / 256, 29.0f + 5.0f / 256, 9.0f + 11.0f / 256},
                                 {3.0f + 7.0f / 256, 11.0f + 1.0f / 256, 30.0f + 13.0f / 256}};

std::vector<float> edge_triangle_vertices() {
  std::vector<float> v;
  for (int i = 0; i < 3; ++i) push_vertex(v, kEdgeTriangle.x[i], kEdgeTriangle.y[i], 0.5f, {1, 1, 1, 1});
  return v;
}

TEST(Msaa, EverySamplePlaneMatchesTheStandardPositions) {
  int64_t x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    x[i] = std::lround(kEdgeTriangle.x[i] * 256);
    y[i] = std::lround(kEdgeTriangle.y[i] * 256);
  }
  for (uint32_t samples : {1u, 2u, 4u, 8u}) {
    auto dev = Device::create({.threads = 2});
    ASSERT_TRUE(dev.ok());
    const DrawSpec draws[] = {window_draw(ClipColor_program(), kSize, edge_triangle_vertices())};
    TargetSpec t{.width = kSize, .height = kSize, .samples = samples};
    const Rendered r = render(*dev, t, draws);
    ASSERT_EQ(r.color.size(), 1u);
    const auto pos = standard_positions(samples);
    size_t covered = 0;
    for (uint32_t s = 0; s < samples; ++s) {
      for (uint32_t py = 0; py < kSize; ++py) {
        for (uint32_t px = 0; px < kSize; ++px) {
          const bool in = inside(x, y, int64_t(px) * 256 + pos[s][0] * 16, int64_t(py) * 256 + pos[s][1] * 16);
          uint32_t v;
          std::memcpy(&v, r.color[0].data() + ((size_t(s) * kSize + py) * kSize + px) * 4, 4);
          ASSERT_EQ(v, in ? 0xFFFFFFFFu : 0u) << samples << "x sample " << s << " pixel " << px << "," << py;
          covered += in;
        }
      }
    }
    EXPECT_GT(covered, samples * 100u);
  }
}

TEST(Msaa, ResolvedEdgesHaveTheirFractionalCoverage) {
  int64_t x[3], y[3];
  for (int i = 0; i < 3; ++i) {
    x[i] = std::lround(kEdgeTriangle.x[i] * 256);
    y[i] = std::lround(kEdgeTriangle.y[i] * 256);
  }
  for (uint32_t samples : {2u, 4u, 8u}) {
    auto dev = Device::create({.threads = 2});
    ASSERT_TRUE(dev.ok());
    auto ms = dev->create_texture({.width = kSize, .height = kSize, .samples = samples});
    auto one = dev->create_texture({.width = kSize, .height = kSize});
    ASSERT_TRUE(ms.ok() && one.ok());
    PassDesc pass;
    pass.color[0] = {.texture = *ms, .clear = true, .clear_color = {0, 0, 0, 0}};
    ASSERT_TRUE(dev->begin_pass(pass));
    auto pipe = dev->create_pipeline(ClipColor_program(), {});
    ASSERT_TRUE(pipe.ok());
    const auto v = edge_triangle_vertices();
    auto vb = dev->create_buffer({std::as_bytes(std::span(v))});
    ASSERT_TRUE(vb.ok());
    TestUniforms u;
    u.mvp = window_to_clip(kSize, kSize);
    DrawDesc dd;
    dd.vertex_buffers[0] = {*vb, 0};
    dd.count = 3;
    dd.uniforms = as_bytes(u);
    ASSERT_TRUE(dev->draw(*pipe, dd));
    ASSERT_TRUE(dev->end_pass());
    ASSERT_TRUE(dev->resolve(*ms, *one));
    auto img = dev->read_image(*one);
    ASSERT_TRUE(img.ok());
    const auto pos = standard_positions(samples);
    uint32_t partial = 0;
    for (uint32_t py = 0; py < kSize; ++py) {
      for (uint32_t px = 0; px < kSize; ++px) {
        uint32_t k = 0;
        for (uint32_t s = 0; s < samples; ++s)
          k += inside(x, y, int64_t(px) * 256 + pos[s][0] * 16, int64_t(py) * 256 + pos[s][1] * 16);
        // The rounded mean of k bytes of 255 and the rest 0.
        const uint32_t expect = (255 * k + samples / 2) / samples;
        partial += k > 0 && k < samples;
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(img->row(py)[px * 4 + uint32_t(c)], expect) << samples << "x pixel " << px << "," << py;
      }
    }
    EXPECT_GT(partial, 20u) << "the edges should cross many pixels partly";
  }
}

// Meshes covering the whole target, every sample exactly once: a jittered
// grid of triangles (seed 0..2), and a fan of 96 thin slivers around an
// inner point reaching far past the target (seed 3).
std::vector<float> watertight_mesh(uint32_t seed) {
  std::vector<float> v;
  const std::array<float, 4> c{1.0f / 255.0f, 0, 0, 0};
  auto tri = [&](float x0, float y0, float x1, float y1, float x2, float y2) {
    push_vertex(v, x0, y0, 0.5f, c);
    push_vertex(v, x1, y1, 0.5f, c);
    push_vertex(v, x2, y2, 0.5f, c);
  };
  if (seed == 3) {
    const float cx = 13.3f, cy = 17.85f;
    constexpr int kSlivers = 96;
    for (int k = 0; k < kSlivers; ++k) {
      const double a0 = 2 * M_PI * k / kSlivers, a1 = 2 * M_PI * (k + 1) / kSlivers;
      tri(cx, cy, cx + float(100 * std::cos(a0)), cy + float(100 * std::sin(a0)), cx + float(100 * std::cos(a1)),
          cy + float(100 * std::sin(a1)));
    }
    return v;
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> jitter(-90, 90);
  constexpr int kCells = 6;
  const float step = float(kSize + 8) / kCells;
  float gx[kCells + 1][kCells + 1], gy[kCells + 1][kCells + 1];
  for (int j = 0; j <= kCells; ++j)
    for (int i = 0; i <= kCells; ++i) {
      const bool border = i == 0 || j == 0 || i == kCells || j == kCells;
      gx[j][i] = -4.0f + step * float(i) + (border ? 0.0f : float(jitter(rng)) / 64.0f);
      gy[j][i] = -4.0f + step * float(j) + (border ? 0.0f : float(jitter(rng)) / 64.0f);
    }
  for (int j = 0; j < kCells; ++j)
    for (int i = 0; i < kCells; ++i) {
      tri(gx[j][i], gy[j][i], gx[j][i + 1], gy[j][i + 1], gx[j + 1][i + 1], gy[j + 1][i + 1]);
      tri(gx[j][i], gy[j][i], gx[j + 1][i + 1], gy[j + 1][i + 1], gx[j + 1][i], gy[j + 1][i]);
    }
  return v;
}

TEST(Msaa, MeshesAreWatertightAtEverySampleCount) {
  for (uint32_t samples : {2u, 4u, 8u}) {
    for (uint32_t seed : {0u, 1u, 2u, 3u}) {
      auto dev = Device::create({.threads = 2});
      ASSERT_TRUE(dev.ok());
      DrawSpec d = window_draw(ClipColor_program(), kSize, watertight_mesh(seed));
      d.pipeline.blend[0] = {.enable = true,
                             .src_color = BlendFactor::kOne,
                             .dst_color = BlendFactor::kOne,
                             .src_alpha = BlendFactor::kOne,
                             .dst_alpha = BlendFactor::kOne};
      const DrawSpec draws[] = {d};
      const Rendered r = render(*dev, {.width = kSize, .height = kSize, .samples = samples}, draws);
      ASSERT_EQ(r.color.size(), 1u);
      for (size_t i = 0; i < size_t(kSize) * kSize * samples; ++i) {
        uint32_t v;
        std::memcpy(&v, r.color[0].data() + i * 4, 4);
        ASSERT_EQ(v, 1u) << samples << "x seed " << seed << " sample " << i / (kSize * kSize) << " pixel "
                         << i % kSize << "," << i / kSize % kSize << " covered " << (v & 0xFF) << " times";
      }
    }
  }
}

TEST(Msaa, DepthAndStencilAreKeptPerSample) {
  // A depth ramp in x over the whole target: each sample plane holds the
  // plane's depth at that sample's own position.
  auto dev = Device::create({.threads = 2});
  ASSERT_TRUE(dev.ok());
  DrawSpec d;
  d.program = ClipColor_program();
  d.pipeline.depth = {.test = true, .write = true, .compare = Compare::kAlways};
  d.pipeline.stencil.enable = true;
  d.pipeline.stencil.front = d.pipeline.stencil.back = {.pass_op = StencilOp::kIncrementClamp,
                                                         .compare = Compare::kAlways};
  d.vertices = depth_ramp_quad(-1.0f, 1.0f);  // window depth 0 at x = 0 to 1 at x = kSize
  const uint32_t samples = 4;
  TargetSpec t{.width = kSize, .height = kSize, .depth = Format::kD24_UNORM_S8_UINT, .samples = samples};
  // A second draw over the left half only adds one more to the stencil.
  DrawSpec half = d;
  half.vertices.clear();
  for (auto [x, y] : {std::pair{-1.0f, -1.0f}, {0.0f, -1.0f}, {0.0f, 1.0f}, {-1.0f, -1.0f}, {0.0f, 1.0f}, {-1.0f, 1.0f}})
    half.vertices.insert(half.vertices.end(), {x, y, -1.0f, 1.0f, 1, 1, 1, 1});
  const DrawSpec draws[] = {d, half};
  const Rendered r = render(*dev, t, draws);
  ASSERT_EQ(r.depth.size(), size_t(kSize) * kSize * samples * 4);
  const auto pos = standard_positions(samples);
  for (uint32_t s = 0; s < samples; ++s) {
    for (uint32_t y = 0; y < kSize; ++y) {
      for (uint32_t x = 0; x < kSize; ++x) {
        uint32_t v;
        std::memcpy(&v, r.depth.data() + ((size_t(s) * kSize + y) * kSize + x) * 4, 4);
        const double sx = x + pos[s][0] / 16.0;
        const uint32_t stencil = v & 0xFF, depth = v >> 8;
        EXPECT_EQ(stencil, sx < kSize / 2 ? 2u : 1u) << "sample " << s << " pixel " << x << "," << y;
        if (sx < kSize / 2) continue;  // the second draw wrote depth 0 there
        EXPECT_NEAR(double(depth) / 16777215.0, sx / kSize, 2e-6) << "sample " << s << " pixel " << x << "," << y;
      }
    }
  }
}

TEST(Msaa, ShadingIsPerPixelUnlessSampleShadingIsOn) {
  for (bool per_sample : {false, true}) {
    auto dev = Device::create({.threads = 2});
    ASSERT_TRUE(dev.ok());
    std::vector<float> v;
    for (auto [x, y] : {std::pair{0.0f, 0.0f}, {40.0f, 0.0f}, {0.0f, 40.0f}})
      v.insert(v.end(), {x, y, 0.5f, 1.0f});
    DrawSpec d;
    d.program = FragCoord_program();
    d.pipeline.sample_shading = per_sample;
    d.vertices = v;
    d.pipeline.bindings[0].stride = 16;
    d.uniforms.mvp = window_to_clip(kSize, kSize);
    const uint32_t samples = 8;
    const DrawSpec draws[] = {d};
    const Rendered r = render(*dev, {.width = kSize, .height = kSize, .color = Format::kRGBA32_FLOAT,
                                     .samples = samples}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    const auto pos = standard_positions(samples);
    const size_t plane = size_t(kSize) * kSize * 4 * 4;
    for (uint32_t s = 0; s < samples; ++s) {
      std::vector<std::byte> one(r.color[0].begin() + std::ptrdiff_t(s * plane),
                                 r.color[0].begin() + std::ptrdiff_t((s + 1) * plane));
      for (uint32_t y = 0; y < 4; ++y) {
        for (uint32_t x = 0; x < 4; ++x) {
          const float ex = per_sample ? float(x) + float(pos[s][0]) / 16 : float(x) + 0.5f;
          const float ey = per_sample ? float(y) + float(pos[s][1]) / 16 : float(y) + 0.5f;
          EXPECT_EQ(rgba32f_at(one, kSize, x, y, 0), ex) << per_sample << " sample " << s;
          EXPECT_EQ(rgba32f_at(one, kSize, x, y, 1), ey) << per_sample << " sample " << s;
        }
      }
    }
  }
}

TEST(Msaa, CentroidVaryingsStayInsideThePrimitive) {
  // A quad from x = 10.6 to 30 with value = window x (values exact to a few
  // float roundings). Pixel 10's centre
  // (10.5) is outside, so its smooth value extrapolates to 10.5; the
  // centroid value is taken at the nearest covered sample, which at 4x is
  // sample 1 at x = 10.875 (sample 3, at 10.625, is as near; the lower
  // index wins).
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  std::vector<float> v;
  const float x0 = 2714.0f / 256, x1 = 30.0f;  // 10.6, on the sub-pixel grid
  for (auto [x, y] : {std::pair{x0, 0.0f}, {x1, 0.0f}, {x1, 32.0f}, {x0, 0.0f}, {x1, 32.0f}, {x0, 32.0f}})
    push_vertex(v, x, y, 0.5f, {x, 0, 0, 1});
  DrawSpec d = window_draw(CentroidProbe_program(), kSize, v);
  const DrawSpec draws[] = {d};
  const Rendered r = render(*dev, {.width = kSize, .height = kSize, .color = Format::kRGBA32_FLOAT,
                                   .color_count = 2, .samples = 4}, draws);
  ASSERT_EQ(r.color.size(), 2u);
  for (uint32_t y = 0; y < kSize; ++y) {
    // Sample 1 covers pixel 10 (10.875 > 10.6): plane 1 holds both values.
    const size_t plane = size_t(kSize) * kSize * 16;
    std::vector<std::byte> s1(r.color[0].begin() + std::ptrdiff_t(plane), r.color[0].begin() + std::ptrdiff_t(2 * plane));
    std::vector<std::byte> c1(r.color[1].begin() + std::ptrdiff_t(plane), r.color[1].begin() + std::ptrdiff_t(2 * plane));
    EXPECT_NEAR(rgba32f_at(s1, kSize, 10, y, 0), 10.5f, 1e-4f) << y;
    EXPECT_NEAR(rgba32f_at(c1, kSize, 10, y, 0), 10.875f, 1e-4f) << y;
    // Pixels one triangle covers wholly, away from the quad's diagonal
    // (where each triangle covers part of a pixel): centroid is the centre.
    const double diagonal = x0 + (y + 0.5) * (x1 - x0) / kSize;
    const uint32_t px = diagonal < 26 ? 28 : 13;
    EXPECT_NEAR(rgba32f_at(c1, kSize, px, y, 0), float(px) + 0.5f, 1e-4f) << y;
    EXPECT_EQ(rgba32f_at(c1, kSize, px, y, 0), rgba32f_at(s1, kSize, px, y, 0)) << y;
  }
}

// Resolved byte of a white pixel where `kept` of `samples` samples were written.
uint32_t resolved(uint32_t kept, uint32_t samples) { return (255 * kept + samples / 2) / samples; }

uint8_t resolved_pixel(Device& dev, const DrawSpec& d, uint32_t samples) {
  auto ms = dev.create_texture({.width = 8, .height = 8, .samples = samples});
  auto one = dev.create_texture({.width = 8, .height = 8});
  EXPECT_TRUE(ms.ok() && one.ok());
  PassDesc pass;
  pass.color[0] = {.texture = *ms, .clear = true, .clear_color = {0, 0, 0, 0}};
  EXPECT_TRUE(dev.begin_pass(pass));
  auto pipe = dev.create_pipeline(d.program, d.pipeline);
  EXPECT_TRUE(pipe.ok());
  auto vb = dev.create_buffer({std::as_bytes(std::span(d.vertices))});
  DrawDesc dd;
  dd.vertex_buffers[0] = {*vb, 0};
  dd.count = uint32_t(d.vertices.size() / (d.pipeline.bindings[0].stride ? d.pipeline.bindings[0].stride / 4 : 8));
  dd.uniforms = as_bytes(d.uniforms);
  EXPECT_TRUE(dev.draw(*pipe, dd));
  EXPECT_TRUE(dev.end_pass());
  EXPECT_TRUE(dev.resolve(*ms, *one));
  auto img = dev.read_image(*one);
  return img ? img->row(3)[3 * 4] : 0;
}

TEST(Msaa, AlphaToCoverageAndTheSampleMaskDropSamples) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  for (uint32_t samples : {1u, 2u, 4u, 8u}) {
    for (float alpha : {0.0f, 0.1f, 0.3f, 0.5f, 0.74f, 1.0f}) {
      DrawSpec d;
      d.program = ClipColor_program();
      d.pipeline.alpha_to_coverage = true;
      d.vertices = depth_ramp_quad(0.0f, 0.0f);
      for (size_t i = 0; i < d.vertices.size(); i += 8) d.vertices[i + 7] = alpha;
      const uint32_t kept = uint32_t(std::floor(alpha * float(samples) + 0.5f));
      const uint8_t got = resolved_pixel(*dev, d, samples);
      // Red is 255 in every kept sample.
      EXPECT_EQ(got, resolved(kept, samples)) << samples << "x alpha " << alpha;
    }
    // The shader's mask: bit s keeps sample s.
    for (uint32_t mask : {0u, 1u, 5u, 0xAu, 0xFFu}) {
      DrawSpec d;
      d.program = SampleBits_program();
      d.vertices.clear();
      for (auto [x, y] : {std::pair{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}})
        d.vertices.insert(d.vertices.end(), {x, y, 0.0f, 1.0f});
      d.pipeline.bindings[0].stride = 16;
      d.uniforms.color = {1, 1, 1, 1};
      d.uniforms.params.x = float(mask);
      const uint32_t kept = uint32_t(std::popcount(mask & ((1u << samples) - 1)));
      EXPECT_EQ(resolved_pixel(*dev, d, samples), resolved(kept, samples)) << samples << "x mask " << mask;
    }
  }
}

// Overlapping triangles at random depths, half of them blended, into 4x
// colour and depth.
std::vector<std::byte> busy_scene(const DeviceDesc& desc, uint32_t samples, bool per_sample) {
  auto dev = Device::create(desc);
  EXPECT_TRUE(dev.ok());
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-8.0f, 40.0f), unit(0.0f, 1.0f);
  std::vector<DrawSpec> draws;
  for (int k = 0; k < 2; ++k) {
    std::vector<float> v;
    for (int i = 0; i < 60 * 3; ++i)
      push_vertex(v, pos(rng), pos(rng), unit(rng), {unit(rng), unit(rng), unit(rng), unit(rng)});
    DrawSpec d = window_draw(CentroidProbe_program(), kSize, v);
    d.pipeline.depth = {.test = true, .write = k == 0, .compare = Compare::kLess};
    d.pipeline.sample_shading = per_sample;
    if (k == 1) d.pipeline.blend[0] = kBlendAlpha;
    draws.push_back(d);
  }
  const Rendered r = render(*dev, {.width = kSize, .height = kSize, .color_count = 2,
                                   .depth = Format::kD32_FLOAT, .samples = samples}, draws);
  std::vector<std::byte> all;
  for (const auto& c : r.color) all.insert(all.end(), c.begin(), c.end());
  all.insert(all.end(), r.depth.begin(), r.depth.end());
  return all;
}

TEST(Msaa, SameBytesForAnyThreadCountAndSimdTarget) {
  for (bool per_sample : {false, true}) {
    const auto base = busy_scene({.threads = 1}, 4, per_sample);
    ASSERT_FALSE(base.empty());
    EXPECT_EQ(busy_scene({.threads = 3}, 4, per_sample), base) << "3 threads";
    EXPECT_EQ(busy_scene({.threads = 2, .tile_size = 16}, 4, per_sample), base) << "16-pixel tiles";
    for (SimdTarget t : device_targets())
      EXPECT_EQ(busy_scene({.threads = 2, .simd = t}, 4, per_sample), base) << to_string(t);
  }
}

TEST(Msaa, TilesNeverGrowWithTheSampleCount) {
  uint32_t last = 0;
  for (uint32_t samples : {1u, 2u, 4u, 8u}) {
    auto dev = Device::create({.threads = 1});
    ASSERT_TRUE(dev.ok());
    const DrawSpec draws[] = {window_draw(ClipColor_program(), 256, edge_triangle_vertices())};
    (void)render(*dev, {.width = 256, .height = 256, .depth = Format::kD24_UNORM_S8_UINT, .samples = samples},
                 draws);
    const uint32_t tile = dev->last_tile_size();
    // Colour and depth of a tile (9 bytes a sample) stay within 64 KiB
    // times the sample count, up to four; and the tile is the largest
    // size that does.
    const size_t budget = (size_t(64) << 10) * std::min(samples, 4u);
    EXPECT_LE(size_t(tile) * tile * 9 * samples, budget) << samples;
    if (tile < 128) {
      EXPECT_GT(size_t(2 * tile) * (2 * tile) * 9 * samples, budget) << samples;
    }
    if (last != 0) {
      EXPECT_LE(tile, last);
    }
    last = tile;
  }
}

// Resolve in each colour format: two samples a pixel written directly,
// one black and one white (or 0 and 1), averaged as the format says.
TEST(Msaa, ResolveAveragesEachFormatAsItsValuesMean) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  struct Case {
    Format format;
    std::vector<uint8_t> low, high, want;  // one pixel's bytes
  };
  const uint16_t h0 = float_to_half(0.0f), h1 = float_to_half(1.0f), hmid = float_to_half(0.5f);
  auto halves = [](uint16_t a, uint16_t b, uint16_t c, uint16_t d) {
    return std::vector<uint8_t>{uint8_t(a), uint8_t(a >> 8), uint8_t(b), uint8_t(b >> 8),
                                uint8_t(c), uint8_t(c >> 8), uint8_t(d), uint8_t(d >> 8)};
  };
  const Case cases[] = {
      {Format::kRGBA8_UNORM, {0, 0, 0, 0}, {255, 255, 255, 255}, {128, 128, 128, 128}},
      {Format::kBGRA8_UNORM, {0, 10, 20, 30}, {255, 11, 21, 31}, {128, 11, 21, 31}},
      {Format::kR8_UNORM, {3}, {4}, {4}},
      {Format::kRG8_UNORM, {0, 200}, {255, 201}, {128, 201}},
      // sRGB: linear 0 and 1 average to 0.5, which encodes as 188.
      {Format::kRGBA8_SRGB, {0, 0, 0, 0}, {255, 255, 255, 255}, {188, 188, 188, 128}},
      // RGB565: fields 0 and 31 (63) average to 16 (32); little-endian words.
      {Format::kRGB565_UNORM, {0x00, 0x00}, {0xFF, 0xFF}, {uint8_t((16 << 11 | 32 << 5 | 16) & 0xFF),
                                                            uint8_t((16 << 11 | 32 << 5 | 16) >> 8)}},
      {Format::kRGBA16_FLOAT, halves(h0, h0, h1, h0), halves(h1, h1, h1, h0), halves(hmid, hmid, h1, h0)},
  };
  for (const Case& c : cases) {
    const uint32_t bpp = bytes_per_pixel(c.format);
    ASSERT_EQ(c.low.size(), bpp) << to_string(c.format);
    auto ms = dev->create_texture({.width = 4, .height = 4, .format = c.format, .samples = 2});
    auto one = dev->create_texture({.width = 4, .height = 4, .format = c.format});
    ASSERT_TRUE(ms.ok() && one.ok()) << to_string(c.format);
    std::vector<std::byte> data(16 * 2 * bpp);
    for (size_t i = 0; i < 16; ++i) {
      std::memcpy(data.data() + i * bpp, c.low.data(), bpp);              // sample 0
      std::memcpy(data.data() + (16 + i) * bpp, c.high.data(), bpp);      // sample 1
    }
    ASSERT_TRUE(dev->write_texture(*ms, data)) << to_string(c.format);
    ASSERT_TRUE(dev->resolve(*ms, *one)) << to_string(c.format);
    std::vector<std::byte> got(16 * bpp);
    ASSERT_TRUE(dev->read_texture(*one, got));
    for (size_t i = 0; i < 16; ++i)
      for (uint32_t k = 0; k < bpp; ++k)
        ASSERT_EQ(uint8_t(got[i * bpp + k]), c.want[k]) << to_string(c.format) << " byte " << k;
  }
}

TEST(Msaa, UnsupportedStateIsRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  for (uint32_t samples : {0u, 3u, 16u, 64u}) {
    auto t = dev->create_texture({.width = 8, .height = 8, .samples = samples});
    ASSERT_FALSE(t.ok()) << samples;
    EXPECT_NE(t.error().message.find("sample count"), std::string::npos) << t.error().message;
  }
  auto ms = dev->create_texture({.width = 8, .height = 8, .samples = 4});
  auto ms2 = dev->create_texture({.width = 8, .height = 8, .samples = 2});
  auto one = dev->create_texture({.width = 8, .height = 8});
  auto depth1 = dev->create_texture({.width = 8, .height = 8, .format = Format::kD32_FLOAT});
  auto depth4 = dev->create_texture({.width = 8, .height = 8, .format = Format::kD32_FLOAT, .samples = 4});
  auto f4 = dev->create_texture({.width = 8, .height = 8, .format = Format::kRGBA32_FLOAT, .samples = 4});
  ASSERT_TRUE(ms.ok() && ms2.ok() && one.ok() && depth1.ok() && depth4.ok() && f4.ok());
  // Attachments with different sample counts.
  PassDesc pass;
  pass.color[0] = {.texture = *ms};
  pass.depth = {.texture = *depth1};
  EXPECT_FALSE(dev->begin_pass(pass));
  pass.color_count = 2;
  pass.color[1] = {.texture = *ms2};
  pass.depth = {};
  EXPECT_FALSE(dev->begin_pass(pass));
  // Resolve: into a multisampled texture, across formats or sizes, of depth.
  EXPECT_FALSE(dev->resolve(*ms, *ms2));
  EXPECT_FALSE(dev->resolve(*f4, *one));
  EXPECT_FALSE(dev->resolve(*depth4, *depth1));
  auto big = dev->create_texture({.width = 16, .height = 8});
  EXPECT_FALSE(dev->resolve(*ms, *big));
  // Multisampled textures are not images, nor accumulation sources.
  EXPECT_FALSE(dev->read_image(*ms).ok());
  auto accum = dev->create_texture({.width = 8, .height = 8, .format = Format::kRGBA32_FLOAT});
  EXPECT_FALSE(dev->accumulate(AccumOp::kAccumulate, *accum, *ms, 1.0f));
  // read_texture wants every sample.
  std::vector<std::byte> small(8 * 8 * 4);
  EXPECT_FALSE(dev->read_texture(*ms, small));
  std::vector<std::byte> all(8 * 8 * 4 * 4);
  EXPECT_TRUE(dev->read_texture(*ms, all));
  // A resolve leaves a single-sample texture that is fine to read.
  EXPECT_TRUE(dev->resolve(*ms, *one));
  EXPECT_TRUE(dev->read_image(*one).ok());
}

}  // namespace
}  // namespace tessera::test
