// A colour attachment's output (types.hpp's ColorAttachment::output): each
// tile resolved, tone mapped and encoded to sRGB as the pass stores it. It
// must give exactly the bytes of the path through memory: the attachment
// stored, Device::resolve when multisampled, then post::ToneMapper::apply
// with the same description (whose curves tone_map_test.cpp checks against
// double precision, and whose resolve resolve_test.cpp checks). The scenes
// are seeded random triangles with flat HDR colours (negative, huge,
// infinite and NaN values among them), blended over each other, on every
// sample count, both float formats, both 8-bit outputs and every curve;
// the passes also run split into chunks (a small bin memory), with partial
// clears and loads, and on every thread count, tile size and SIMD target.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"
#include "tessera/post.hpp"

namespace tessera::test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Config {
  uint32_t width = 83, height = 61;  // partial tiles on both edges
  Format hdr = Format::kRGBA16_FLOAT;
  Format out = Format::kRGBA8_SRGB;
  uint32_t samples = 1;
  ToneMapDesc transform{};
  std::array<float, 4> clear_color{0, 0, 0, 0};
  bool clear = true;      // false: the attachment is loaded (prefilled by a first pass)
  Scissor clear_rect{};   // width 0: everything
  uint32_t triangles = 300;
  uint64_t seed = 1;
};

struct DeviceConfig {
  uint32_t threads = 2;
  uint32_t tile_size = 0;
  SimdTarget simd = SimdTarget::kBest;
  size_t bin_memory = 64u << 20;
};

// The colours the triangles take: edge values first, then seeded HDR ones.
std::array<float, 4> colour(Rng& rng, uint32_t i) {
  static constexpr float kValues[] = {0.0f, -0.0f, 1e-6f, 0.18f, 1.0f, 4.0f, 1000.0f, 65504.0f, 1e6f,
                                      -1.0f, kInf, kNaN, 0.003f, 2.5f};
  static constexpr float kAlphas[] = {1.0f, 0.5f, 0.0f, -0.5f, 2.0f, kNaN, 0.25f, 0.9f};
  constexpr uint32_t n = std::size(kValues);
  if (i < 3 * n)
    return {kValues[i % n], kValues[(i * 5 + 1) % n], kValues[(i * 7 + 3) % n], kAlphas[i % std::size(kAlphas)]};
  std::array<float, 4> c;
  for (int k = 0; k < 3; ++k) c[size_t(k)] = float(std::exp2(rng.uniform(-8.0, 6.0)));
  c[3] = float(rng.uniform(0.0, 1.0));
  return c;
}

// Flat-coloured triangles over the target (some past its edges), in three
// draws: opaque, alpha-blended, additive.
std::vector<std::vector<float>> scene(const Config& c) {
  Rng rng(c.seed);
  std::vector<std::vector<float>> draws(3);
  for (uint32_t t = 0; t < c.triangles; ++t) {
    const std::array<float, 4> col = colour(rng, t);
    const float cx = float(rng.uniform(-1.1, 1.1)), cy = float(rng.uniform(-1.1, 1.1));
    // A few large triangles, unless there are few: then most tiles stay clear.
    const float r = float(rng.uniform(0.02, t < 6 && c.triangles > 50 ? 1.2 : 0.2));
    std::vector<float>& v = draws[t % 3];
    for (int k = 0; k < 3; ++k) {
      const double a = rng.uniform(0.0, 6.2832);
      v.insert(v.end(), {cx + r * float(std::cos(a)), cy + r * float(std::sin(a)), 0.5f, 1.0f});
      v.insert(v.end(), col.begin(), col.end());
    }
  }
  return draws;
}

Device make_device(const DeviceConfig& d) {
  auto r = Device::create({.threads = d.threads, .tile_size = d.tile_size, .simd = d.simd, .bin_memory = d.bin_memory});
  EXPECT_TRUE(r.ok()) << r.error().message;
  return std::move(r).value();
}

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}

// The scene into `hdr` (its clear, or what a first pass left there), with
// `out` as its output when given.
void draw_scene(Device& device, const Config& c, Texture hdr, Texture out) {
  std::vector<Buffer> buffers;
  std::vector<Pipeline> pipes;
  if (!c.clear) {
    // Something to load: a first pass of other triangles.
    Config first = c;
    first.clear = true;
    first.clear_color = {0.25f, 3.0f, -1.0f, 0.75f};
    first.seed = c.seed + 100;
    first.triangles = 30;
    draw_scene(device, first, hdr, Texture{});
  }
  PassDesc pass{};
  pass.color[0] = {.texture = hdr, .clear = c.clear, .clear_color = c.clear_color, .store = !out.valid()};
  pass.color[0].output = out;
  pass.color[0].output_transform = c.transform;
  pass.clear_rect = c.clear_rect;
  ASSERT_TRUE(device.begin_pass(pass).ok());
  const std::vector<std::vector<float>> draws = scene(c);
  const BlendState blends[3] = {BlendState{}, kBlendAlpha,
                                BlendState{.enable = true, .src_color = BlendFactor::kOne, .dst_color = BlendFactor::kOne,
                                           .src_alpha = BlendFactor::kOne, .dst_alpha = BlendFactor::kOne}};
  for (size_t d = 0; d < draws.size(); ++d) {
    if (draws[d].empty()) continue;
    PipelineDesc pd{};
    pd.blend[0] = blends[d];
    pipes.push_back(must(device.create_pipeline(FlatColor_program(), pd)));
    buffers.push_back(must(device.create_buffer({std::as_bytes(std::span(draws[d]))})));
    DrawDesc dd{};
    TestUniforms u{};
    dd.uniforms = as_bytes(u);
    dd.vertex_buffers[0] = {buffers.back(), 0};
    dd.count = uint32_t(draws[d].size() / kPosColorFloats);
    EXPECT_TRUE(device.draw(pipes.back(), dd).ok());
  }
  EXPECT_TRUE(device.end_pass().ok());
  for (Buffer b : buffers) EXPECT_TRUE(device.destroy(b).ok());
  for (Pipeline p : pipes) EXPECT_TRUE(device.destroy(p).ok());
}

std::vector<std::byte> read(Device& device, Texture t, uint32_t w, uint32_t h) {
  std::vector<std::byte> px(size_t(w) * h * 4);
  EXPECT_TRUE(device.read_texture(t, px).ok());
  return px;
}

// The output the pass writes itself.
std::vector<std::byte> in_tile(const Config& c, const DeviceConfig& dc = {}) {
  Device device = make_device(dc);
  const Texture hdr = must(device.create_texture({.width = c.width, .height = c.height, .format = c.hdr, .samples = c.samples}));
  const Texture out = must(device.create_texture({.width = c.width, .height = c.height, .format = c.out}));
  draw_scene(device, c, hdr, out);
  return read(device, out, c.width, c.height);
}

// Through memory: stored, resolved, tone mapped by its own pass.
std::vector<std::byte> through_memory(const Config& c) {
  Device device = make_device({});
  const Texture hdr = must(device.create_texture({.width = c.width, .height = c.height, .format = c.hdr, .samples = c.samples}));
  const Texture out = must(device.create_texture({.width = c.width, .height = c.height, .format = c.out}));
  draw_scene(device, c, hdr, Texture{});
  Texture single = hdr;
  if (c.samples > 1) {
    single = must(device.create_texture({.width = c.width, .height = c.height, .format = c.hdr}));
    EXPECT_TRUE(device.resolve(hdr, single).ok());
  }
  auto mapper = post::ToneMapper::create(device);
  EXPECT_TRUE(mapper.ok());
  EXPECT_TRUE(mapper->apply(single, out, c.transform).ok());
  return read(device, out, c.width, c.height);
}

// The first pixel (x, y) where two outputs differ, for the message.
std::string first_difference(const std::vector<std::byte>& a, const std::vector<std::byte>& b, uint32_t width) {
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (a[i] != b[i])
      return "pixel (" + std::to_string(i / 4 % width) + ", " + std::to_string(i / 4 / width) + ") channel " +
             std::to_string(i % 4) + ": " + std::to_string(int(a[i])) + " in the tile, " + std::to_string(int(b[i])) +
             " through memory";
  return a.size() == b.size() ? "none" : "sizes differ";
}

std::string describe(const Config& c) {
  return std::string(to_string(c.hdr)) + " to " + to_string(c.out) + ", " + std::to_string(c.samples) +
         " samples, curve " + std::to_string(int(c.transform.curve)) + (c.transform.composite ? ", composited" : "");
}

TEST(TileOutput, SameBytesAsStoreResolveAndToneMap) {
  const ToneMapDesc transforms[] = {
      {.exposure = 1.0f, .curve = ToneMap::kAces},
      {.exposure = 0.6f, .curve = ToneMap::kReinhard},
      {.exposure = 2.0f, .curve = ToneMap::kNone},
      {.exposure = 1.5f, .curve = ToneMap::kAces, .composite = true, .background = {0.5f, 0.5f, 0.5f, 1.0f}},
      {.exposure = 1.0f, .curve = ToneMap::kReinhard, .composite = true, .background = {0.1f, 0.7f, 0.2f, 0.4f}},
  };
  for (Format hdr : {Format::kRGBA16_FLOAT, Format::kRGBA32_FLOAT})
    for (uint32_t samples : {1u, 2u, 4u, 8u})
      for (size_t t = 0; t < std::size(transforms); ++t) {
        Config c;
        c.hdr = hdr;
        c.samples = samples;
        c.transform = transforms[t];
        c.out = t % 2 == 0 ? Format::kRGBA8_SRGB : Format::kRGBA8_UNORM;
        c.seed = 17 + t + samples;
        const auto a = in_tile(c), b = through_memory(c);
        ASSERT_EQ(a, b) << describe(c) << ": " << first_difference(a, b, c.width);
      }
}

TEST(TileOutput, ClearColoursLoadsAndPartialClears) {
  Config c;
  c.width = 250, c.height = 190;
  c.samples = 4;
  c.transform = {.exposure = 1.0f, .curve = ToneMap::kAces, .composite = true, .background = {0.5f, 0.5f, 0.5f, 1}};
  for (const auto& clear : {std::array<float, 4>{0, 0, 0, 0}, std::array<float, 4>{0.3f, 2.0f, -1.0f, 0.5f},
                            std::array<float, 4>{1e30f, 0.1f, 0.0f, 1.0f}}) {
    c.clear_color = clear;
    c.triangles = 12;  // most tiles hold the clear colour alone
    for (Format hdr : {Format::kRGBA16_FLOAT, Format::kRGBA32_FLOAT}) {
      c.hdr = hdr;
      ASSERT_EQ(in_tile(c), through_memory(c)) << describe(c) << ", clear " << clear[0];
    }
  }
  c.clear = false;
  ASSERT_EQ(in_tile(c), through_memory(c)) << "loaded";
  c.clear = true;
  c.clear_rect = {.x = 10, .y = 7, .width = 140, .height = 93};
  ASSERT_EQ(in_tile(c), through_memory(c)) << "partial clear";
  c.triangles = 0;
  ASSERT_EQ(in_tile(c), through_memory(c)) << "no draws, partial clear";
}

TEST(TileOutput, SameBytesForAnyThreadsTilesChunksAndTargets) {
  Config c;
  c.width = 150, c.height = 97;
  c.samples = 4;
  c.triangles = 1500;
  c.transform = {.exposure = 1.0f, .curve = ToneMap::kAces, .composite = true, .background = {0.5f, 0.5f, 0.5f, 1}};
  const auto expected = through_memory(c);
  ASSERT_EQ(in_tile(c), expected);
  // 64 KiB of bins: the pass flushes in several chunks, whose tiles go
  // through the attachment in between.
  for (uint32_t threads : {1u, 3u})
    for (uint32_t tile : {0u, 16u, 64u})
      ASSERT_EQ(in_tile(c, {.threads = threads, .tile_size = tile, .bin_memory = 64u << 10}), expected)
          << threads << " threads, tile size " << tile;
  for (SimdTarget simd : device_targets())
    ASSERT_EQ(in_tile(c, {.simd = simd}), expected) << to_string(simd);
}

TEST(TileOutput, BadOutputsAreRefused) {
  Device device = make_device({});
  auto tex = [&](Format f, uint32_t w = 32, uint32_t h = 32, uint32_t samples = 1) {
    return must(device.create_texture({.width = w, .height = h, .format = f, .samples = samples}));
  };
  const Texture hdr = tex(Format::kRGBA16_FLOAT), out = tex(Format::kRGBA8_SRGB);
  auto begin = [&](Texture attachment, Texture output, ToneMapDesc t = {}) {
    PassDesc pass{};
    pass.color[0] = {.texture = attachment, .store = false};
    pass.color[0].output = output;
    pass.color[0].output_transform = t;
    Status s = device.begin_pass(pass);
    if (s) {
      EXPECT_TRUE(device.end_pass().ok());
    }
    return s;
  };
  auto expect = [&](Status s, ErrorCode code, const std::string& words) {
    ASSERT_FALSE(s.ok()) << words;
    EXPECT_EQ(s.error().code, code) << s.error().message;
    EXPECT_NE(s.error().message.find(words), std::string::npos) << s.error().message;
  };
  EXPECT_TRUE(begin(hdr, out).ok());
  expect(begin(tex(Format::kRGBA8_UNORM), out), ErrorCode::kUnsupported, "RGBA16_FLOAT or RGBA32_FLOAT attachment");
  expect(begin(hdr, tex(Format::kRGBA16_FLOAT)), ErrorCode::kUnsupported, "RGBA8_SRGB or RGBA8_UNORM");
  expect(begin(hdr, tex(Format::kRGBA8_SRGB, 32, 31)), ErrorCode::kInvalidSize, "32x31");
  expect(begin(tex(Format::kRGBA16_FLOAT, 32, 32, 4), tex(Format::kRGBA8_SRGB, 32, 32, 4)), ErrorCode::kInvalidArgument,
         "multisampled");
  expect(begin(hdr, Texture{.index = 999, .generation = 1, .device = 0}), ErrorCode::kInvalidHandle, "not a live texture");
  expect(begin(hdr, out, {.exposure = kNaN}), ErrorCode::kInvalidArgument, "exposure");
  expect(begin(hdr, out, {.exposure = 0.0f}), ErrorCode::kInvalidArgument, "exposure");
  expect(begin(hdr, out, {.curve = ToneMap(7)}), ErrorCode::kInvalidArgument, "curve");
  expect(begin(hdr, out, {.composite = true, .background = {0, 2, 0, 1}}), ErrorCode::kInvalidArgument, "background");
  {
    PassDesc pass{};
    pass.color_count = 2;
    pass.color[0] = {.texture = hdr};
    pass.color[0].output = out;
    pass.color[1] = {.texture = tex(Format::kRGBA16_FLOAT)};
    pass.color[1].output = out;
    expect(device.begin_pass(pass), ErrorCode::kInvalidArgument, "colour attachment 0's too");
    pass.color[1].output = pass.color[1].texture;
    expect(device.begin_pass(pass), ErrorCode::kUnsupported, "RGBA8_SRGB or RGBA8_UNORM");
  }
  // An output may not be sampled in the pass that writes it.
  const Pipeline pipe = must(device.create_pipeline(FlatColor_program(), PipelineDesc{}));
  const std::vector<float> tri = depth_ramp_quad(0.5f, 0.5f);
  const Buffer vb = must(device.create_buffer({std::as_bytes(std::span(tri))}));
  PassDesc pass{};
  pass.color[0] = {.texture = hdr};
  pass.color[0].output = out;
  ASSERT_TRUE(device.begin_pass(pass).ok());
  DrawDesc dd{};
  TestUniforms u{};
  dd.uniforms = as_bytes(u);
  dd.vertex_buffers[0] = {vb, 0};
  dd.count = 6;
  dd.textures[0] = out;
  expect(device.draw(pipe, dd), ErrorCode::kInvalidArgument, "output");
  EXPECT_TRUE(device.end_pass().ok());
}

}  // namespace
}  // namespace tessera::test
