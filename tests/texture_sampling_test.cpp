// Sampling textures through real draws with TexturedColor: rendering into
// a level or layer and sampling it in a later pass, texel centres, inline
// sampling against the kernel, empty slots, fetch statistics, colour keys,
// and the landscape floor giving the same bytes on every thread count and
// SIMD target.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <set>
#include <vector>

#include "bench_scenes.hpp"
#include "crate.hpp"
#include "support/rng.hpp"
#include "texture_fixture.hpp"

namespace tessera::test {
namespace {

// ---- Render to texture, then sample ----------------------------------------------

TEST_F(TextureTest, RenderedLevelIsSampledInALaterPass) {
  constexpr uint32_t kSize = 64;
  const Texture rt = texture({.width = kSize, .height = kSize, .mip_levels = 0});
  // A quad whose vertex colours differ, so its pixels do.
  std::vector<TexVertex> q = quad(8, 12, 56, 40);
  const Color corner[4] = {{0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 0, 1}, {0.5f, 0.25f, 1, 0.5f}};
  const int which[6] = {0, 1, 2, 0, 2, 3};
  for (int i = 0; i < 6; ++i) {
    const Color& c = corner[which[i]];
    q[i].r = c[0], q[i].g = c[1], q[i].b = c[2], q[i].a = c[3];
  }
  PassDesc first;
  first.color[0] = {.texture = rt, .clear_color = {1, 0, 0, 1}};
  ASSERT_TRUE(render(first, kSize, kSize, {{q, white_, nearest_}}));
  const Bytes written = read_level(rt, Format::kRGBA8_UNORM, kSize, kSize, 0);
  EXPECT_EQ(texel_at(written, kSize, 0, 0), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(texel_at(written, kSize, 63, 63), (Rgba8{255, 0, 0, 255}));
  EXPECT_NE(texel_at(written, kSize, 32, 26), (Rgba8{255, 0, 0, 255}));
  EXPECT_NE(texel_at(written, kSize, 10, 14), texel_at(written, kSize, 54, 38));

  // The chain follows what was rendered.
  ASSERT_TRUE(dev().generate_mipmaps(rt));
  EXPECT_LE(max_step_difference(read_level(rt, Format::kRGBA8_UNORM, 32, 32, 1),
                                box_downsample_unorm8(written, kSize, kSize)),
            0);

  // One texel a pixel, nearest: level 0 exactly.
  const Bytes sampled = render_rgba8(kSize, kSize, {0, 0, 0, 0}, {{quad(0, 0, kSize, kSize), rt, nearest_}});
  EXPECT_EQ(sampled, written);
}

TEST_F(TextureTest, RendersIntoALevelAndLayerOfAnArray) {
  // Levels 32x16 and 16x8; three layers, each marked so stray writes show.
  const Texture arr = texture({.width = 32, .height = 16, .mip_levels = 2, .layers = 3});
  Bytes marks[3][2];
  for (uint32_t layer = 0; layer < 3; ++layer)
    for (uint32_t level = 0; level < 2; ++level) {
      marks[layer][level] = Bytes(size_t(mip_extent(32, level)) * mip_extent(16, level) * 4,
                                  std::byte(16 * layer + level + 1));
      ASSERT_TRUE(dev().write_texture(arr, {.level = level, .layer = layer}, marks[layer][level]));
    }
  PassDesc pass;
  pass.color[0] = {.texture = arr, .level = 1, .layer = 2, .clear_color = {0, 0, 1, 1}};
  ASSERT_TRUE(render(pass, 16, 8, {{quad(4, 2, 12, 6, {0, 1, 0, 1}), white_, nearest_}}));
  const Bytes got = read_level(arr, Format::kRGBA8_UNORM, 16, 8, 1, 2);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 16; ++x) {
      const bool inside = x >= 4 && x < 12 && y >= 2 && y < 6;
      EXPECT_EQ(texel_at(got, 16, x, y), (inside ? Rgba8{0, 255, 0, 255} : Rgba8{0, 0, 255, 255}))
          << "pixel " << x << "," << y;
    }
  // A region read of part of it agrees.
  Bytes part(4 * 2 * 4);
  ASSERT_TRUE(dev().read_texture(arr, {.level = 1, .layer = 2, .x = 10, .y = 1, .width = 4, .height = 2}, part));
  EXPECT_EQ(texel_at(part, 4, 1, 1), (Rgba8{0, 255, 0, 255}));  // pixel 11,2
  EXPECT_EQ(texel_at(part, 4, 2, 1), (Rgba8{0, 0, 255, 255}));  // pixel 12,2
  EXPECT_EQ(texel_at(part, 4, 1, 0), (Rgba8{0, 0, 255, 255}));  // pixel 11,1
  for (uint32_t layer = 0; layer < 3; ++layer)
    for (uint32_t level = 0; level < 2; ++level)
      if (layer != 2 || level != 1) {
        EXPECT_EQ(read_level(arr, Format::kRGBA8_UNORM, mip_extent(32, level), mip_extent(16, level), level, layer),
                  marks[layer][level])
            << "level " << level << " layer " << layer;
      }
}

// ---- Sampling through a real draw -----------------------------------------------

// uv covering [0, 1] over a target the texture's size puts every pixel
// centre on its texel's centre: nearest and linear both return the texel.
TEST_F(TextureTest, TexelCentresSampleTheirTexels) {
  constexpr uint32_t kSize = 4;
  std::vector<uint8_t> texels;
  for (uint32_t i = 0; i < kSize * kSize; ++i)
    texels.insert(texels.end(), {uint8_t(16 * i), uint8_t(255 - 16 * i), uint8_t(7 + 5 * i), uint8_t(255 - i)});
  const Texture t = texture({.width = kSize, .height = kSize});
  ASSERT_TRUE(dev().write_texture(t, bytes_of(texels)));
  for (Filter f : {Filter::kNearest, Filter::kLinear}) {
    SCOPED_TRACE(f == Filter::kNearest ? "nearest" : "linear");
    const Sampler s = must(dev().create_sampler({.mag_filter = f,
                                                 .min_filter = f,
                                                 .mipmap_mode = MipmapMode::kNone,
                                                 .address_u = AddressMode::kClampToEdge,
                                                 .address_v = AddressMode::kClampToEdge}));
    EXPECT_EQ(render_rgba8(kSize, kSize, {0, 0, 0, 0}, {{quad(0, 0, kSize, kSize), t, s}}), bytes_of(texels));
  }
  // Magnified twice, nearest: each texel fills its 2 x 2 pixels.
  const Bytes big = render_rgba8(2 * kSize, 2 * kSize, {0, 0, 0, 0}, {{quad(0, 0, 2 * kSize, 2 * kSize), t, nearest_}});
  for (uint32_t y = 0; y < 2 * kSize; ++y)
    for (uint32_t x = 0; x < 2 * kSize; ++x)
      EXPECT_EQ(texel_at(big, 2 * kSize, x, y), texel_at(bytes_of(texels), kSize, x / 2, y / 2))
          << "pixel " << x << "," << y;
}

// shader_textures.hpp's sample() reads 8-bit RGBA at level 0 inline (SamplerBinding::
// direct), and trilinear too; a mip-linear sampler with a colour key over
// the same texture, magnified so that every lane is at level 0, takes the
// general kernel instead (no texel has red 0, nor can a mip level's, so
// the key (0, 0, 0) changes nothing). All must give the same bytes:
// rotated, with uv on both sides of zero (repeat's reduction), on clamp,
// and on a size that is not a power of two.
TEST_F(TextureTest, InlineSamplingEqualsTheKernel) {
  struct Case {
    uint32_t w, h;
    Format format;
    AddressMode address;
  };
  const Case cases[] = {{8, 8, Format::kRGBA8_UNORM, AddressMode::kRepeat},
                        {16, 4, Format::kBGRA8_UNORM, AddressMode::kRepeat},
                        {8, 8, Format::kRGBA8_UNORM, AddressMode::kMirroredRepeat},
                        {6, 5, Format::kRGBA8_UNORM, AddressMode::kRepeat},
                        {8, 8, Format::kBGRA8_UNORM, AddressMode::kClampToEdge}};
  constexpr uint32_t kTarget = 64;
  // A quad turned by about 23 degrees, uv from -1.37 to 1.61: about five
  // pixels a texel.
  auto turned = [](float c, float s) {
    std::vector<TexVertex> v;
    const float uv[4][2] = {{-1.37f, -1.21f}, {1.61f, -1.21f}, {1.61f, 1.45f}, {-1.37f, 1.45f}};
    const float corner[4][2] = {{-40, -40}, {40, -40}, {40, 40}, {-40, 40}};
    TexVertex q[4];
    for (int i = 0; i < 4; ++i)
      q[i] = {32 + c * corner[i][0] - s * corner[i][1], 32 + s * corner[i][0] + c * corner[i][1], 0, 1, 1, 1, 1,
              uv[i][0], uv[i][1]};
    v = {q[0], q[1], q[2], q[0], q[2], q[3]};
    return v;
  };
  const auto geometry = turned(0.9205f, 0.3907f);
  for (const Case& k : cases) {
    SCOPED_TRACE(std::to_string(k.w) + "x" + std::to_string(k.h) + " " + to_string(k.format) + " address " +
                 std::to_string(int(k.address)));
    std::vector<uint8_t> texels;
    for (uint32_t i = 0; i < k.w * k.h; ++i)
      texels.insert(texels.end(),
                    {uint8_t(128 | (37 * i)), uint8_t(255 - 11 * i), uint8_t(91 + 23 * i), uint8_t(200 + i)});
    const Texture t = texture({.width = k.w, .height = k.h, .format = k.format, .mip_levels = 0});
    ASSERT_TRUE(dev().write_texture(t, bytes_of(texels)));
    ASSERT_TRUE(dev().generate_mipmaps(t));
    for (Filter f : {Filter::kNearest, Filter::kLinear}) {
      SCOPED_TRACE(f == Filter::kNearest ? "nearest" : "linear");
      SamplerDesc desc{.mag_filter = f, .min_filter = f, .mipmap_mode = MipmapMode::kNone,
                       .address_u = k.address, .address_v = k.address};
      const Sampler inline_sampler = must(dev().create_sampler(desc));
      desc.mipmap_mode = MipmapMode::kLinear;
      const Sampler mip_sampler = must(dev().create_sampler(desc));  // inline trilinear when linear
      desc.color_key_enable = true;
      const Sampler kernel_sampler = must(dev().create_sampler(desc));
      dev().reset_stats();
      const Bytes a = render_rgba8(kTarget, kTarget, {0, 0, 0, 0}, {{geometry, t, inline_sampler}});
      const uint64_t inline_texels = dev().stats().texels_fetched;
      dev().reset_stats();
      const Bytes m = render_rgba8(kTarget, kTarget, {0, 0, 0, 0}, {{geometry, t, mip_sampler}});
      const uint64_t mip_texels = dev().stats().texels_fetched;
      dev().reset_stats();
      const Bytes b = render_rgba8(kTarget, kTarget, {0, 0, 0, 0}, {{geometry, t, kernel_sampler}});
      EXPECT_EQ(a, b);
      EXPECT_EQ(m, b);
      EXPECT_EQ(inline_texels, dev().stats().texels_fetched);
      EXPECT_EQ(mip_texels, dev().stats().texels_fetched);
      EXPECT_GT(inline_texels, 0u);
      EXPECT_TRUE(dev().destroy(inline_sampler));
      EXPECT_TRUE(dev().destroy(mip_sampler));
      EXPECT_TRUE(dev().destroy(kernel_sampler));
    }
    EXPECT_TRUE(dev().destroy(t));
  }
}

// Float textures (RGBA32F, RGBA16F) are filtered inline too, at every
// filter and level of detail without anisotropy; clamp-to-border sends the
// same sampling through the kernel, and with every tap inside the texture
// both must give the same floats. Values span signs and magnitudes, with
// an infinity and a NaN among them, which propagate the same way.
TEST_F(TextureTest, InlineFloatSamplingEqualsTheKernel) {
  constexpr uint32_t kSize = 16, kTarget = 48;
  Rng rng(7);
  std::vector<float> values(kSize * kSize * 4);
  for (float& v : values) v = float(rng.uniform(-2.0, 8.0));
  values[4 * (5 * kSize + 6)] = std::numeric_limits<float>::infinity();
  values[4 * (9 * kSize + 9) + 1] = std::numeric_limits<float>::quiet_NaN();
  const Texture target = texture({.width = kTarget, .height = kTarget, .format = Format::kRGBA32_FLOAT});
  auto render_float = [&](Texture t, Sampler smp, float size) {
    PassDesc pass;
    pass.color[0] = {.texture = target, .clear_color = {0, 0, 0, 0}};
    // uv over the texture's middle, so that every tap of levels 0 to 2
    // lies inside it whatever the address mode.
    const std::vector<Draw> draws = {{quad(1, 1, 1 + size, 1 + size, {1, 1, 1, 1}, {0.34f, 0.31f, 0.66f, 0.69f}), t, smp}};
    Status st = render(pass, kTarget, kTarget, draws);
    EXPECT_TRUE(st) << st.error().message;
    Bytes out(size_t(kTarget) * kTarget * 16);
    EXPECT_TRUE(dev().read_texture(target, out));
    return out;
  };
  for (Format format : {Format::kRGBA32_FLOAT, Format::kRGBA16_FLOAT}) {
    SCOPED_TRACE(to_string(format));
    const Texture t = texture({.width = kSize, .height = kSize, .format = format, .mip_levels = 3});
    std::vector<std::byte> texels;
    if (format == Format::kRGBA32_FLOAT) {
      texels.resize(values.size() * 4);
      std::memcpy(texels.data(), values.data(), texels.size());
    } else {
      for (float v : values) {
        const uint16_t h = float_to_half(v);
        texels.push_back(std::byte(h & 0xFF));
        texels.push_back(std::byte(h >> 8));
      }
    }
    ASSERT_TRUE(dev().write_texture(t, texels));
    ASSERT_TRUE(dev().generate_mipmaps(t));
    for (Filter mag : {Filter::kNearest, Filter::kLinear})
      for (Filter min : {Filter::kNearest, Filter::kLinear})
        for (MipmapMode mip : {MipmapMode::kNone, MipmapMode::kNearest, MipmapMode::kLinear}) {
          SamplerDesc d{.mag_filter = mag, .min_filter = min, .mipmap_mode = mip,
                        .address_u = AddressMode::kClampToEdge, .address_v = AddressMode::kClampToEdge};
          const Sampler inline_sampler = must(dev().create_sampler(d));
          d.address_u = d.address_v = AddressMode::kClampToBorder;
          const Sampler kernel_sampler = must(dev().create_sampler(d));
          // Magnified, and minified across levels 0 to 2.
          for (float size : {46.0f, 5.0f, 2.0f}) {
            const Bytes a = render_float(t, inline_sampler, size);
            const Bytes b = render_float(t, kernel_sampler, size);
            EXPECT_EQ(a, b) << "mag " << int(mag) << " min " << int(min) << " mip " << int(mip) << " size " << size;
          }
          EXPECT_TRUE(dev().destroy(inline_sampler));
          EXPECT_TRUE(dev().destroy(kernel_sampler));
        }
    EXPECT_TRUE(dev().destroy(t));
  }
}

TEST_F(TextureTest, EmptySlotsSampleZero) {
  const Color clear{0.2f, 0.4f, 0.6f, 1.0f};
  const Bytes zero(4 * 4 * 4, std::byte{0});
  dev().reset_stats();
  EXPECT_EQ(render_rgba8(4, 4, clear, {{quad(0, 0, 4, 4), Texture{}, nearest_}}), zero) << "no texture";
  EXPECT_EQ(render_rgba8(4, 4, clear, {{quad(0, 0, 4, 4), white_, Sampler{}}}), zero) << "no sampler";
  EXPECT_EQ(dev().stats().texels_fetched, 0u);
  EXPECT_GT(dev().stats().fragments_shaded, 0u);
}

TEST_F(TextureTest, TexelsFetchedCountsTexturedDrawsOnly) {
  dev().reset_stats();
  (void)render_rgba8(8, 8, {0, 0, 0, 1}, {{quad(0, 0, 8, 8), white_, nearest_}});
  EXPECT_GE(dev().stats().texels_fetched, 64u) << "a textured draw of 64 pixels";

  // The untextured shader over the same pixels.
  struct Vertex {
    float x, y, z, r, g, b, a;
  };
  std::vector<Vertex> v;
  for (const TexVertex& t : quad(0, 0, 8, 8)) v.push_back({t.x, t.y, t.z, t.r, t.g, t.b, t.a});
  const Pipeline plain = must(dev().create_pipeline(bench::VertexColor_program(), {}));
  const Buffer vb = must(dev().create_buffer({std::as_bytes(std::span(v))}));
  const Texture target = texture({.width = 8, .height = 8});
  PassDesc pass;
  pass.color[0] = {.texture = target};
  const bench::BenchUniforms u{window_to_clip(8, 8)};
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = uint32_t(v.size());
  d.uniforms = tessera::as_bytes(u);
  dev().reset_stats();
  ASSERT_TRUE(dev().begin_pass(pass));
  ASSERT_TRUE(dev().draw(plain, d));
  ASSERT_TRUE(dev().end_pass());
  EXPECT_EQ(dev().stats().fragments_shaded, 64u);
  EXPECT_EQ(dev().stats().texels_fetched, 0u);
}

// ---- Colour keys --------------------------------------------------------------------------

TEST_F(TextureTest, ColourKeyedTexelsAreTransparentAndDropWithTheAlphaTest) {
  const Texture t = texture({.width = 4, .height = 1});
  const uint8_t texels[16] = {255, 0, 255, 255, 200, 10, 10, 255, 255, 0, 255, 255, 10, 10, 200, 255};
  ASSERT_TRUE(dev().write_texture(t, std::as_bytes(std::span(texels))));
  SamplerDesc desc{.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNone,
                   .color_key_enable = true, .color_key = {255, 0, 255}};
  const Sampler keyed = must(dev().create_sampler(desc));
  desc.mag_filter = desc.min_filter = Filter::kLinear;
  const Sampler keyed_linear = must(dev().create_sampler(desc));
  // Keyed texels read as transparent black.
  Bytes out = render_rgba8(4, 1, {0, 1, 0, 1}, {{quad(0, 0, 4, 1), t, keyed}});
  EXPECT_EQ(texel_at(out, 4, 0, 0), (Rgba8{0, 0, 0, 0}));
  EXPECT_EQ(texel_at(out, 4, 1, 0), (Rgba8{200, 10, 10, 255}));
  EXPECT_EQ(texel_at(out, 4, 2, 0), (Rgba8{0, 0, 0, 0}));
  // Halfway between a keyed texel and the red one, bilinear fades: half the
  // red, half the alpha.
  out = render_rgba8(4, 1, {0, 1, 0, 1}, {{quad(0, 0, 4, 1, {1, 1, 1, 1}, {0.125f, 0, 1.125f, 1}), t, keyed_linear}});
  const Rgba8 half = texel_at(out, 4, 0, 0);
  EXPECT_NEAR(half[0], 100, 1);
  EXPECT_NEAR(half[3], 128, 1);
  // With the alpha test the keyed texels are dropped: the clear stays.
  textured_ = must(dev().create_pipeline(
      bench::TexturedColor_program(), {.alpha_test = {.enable = true, .compare = Compare::kGreater, .reference = 0.5f}}));
  out = render_rgba8(4, 1, {0, 1, 0, 1}, {{quad(0, 0, 4, 1), t, keyed}});
  EXPECT_EQ(texel_at(out, 4, 0, 0), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(texel_at(out, 4, 1, 0), (Rgba8{200, 10, 10, 255}));
  EXPECT_EQ(texel_at(out, 4, 2, 0), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(texel_at(out, 4, 3, 0), (Rgba8{10, 10, 200, 255}));
}

// ---- Determinism ---------------------------------------------------------------

// The landscape scenes' floor (bench_scenes.cpp) at 192 x 108 with the
// crate's generated chain, trilinear and 16x anisotropic: the same bytes
// with 1 and 2 threads on every SIMD target this CPU runs; the crate as
// RGBA8 and as RGBA8_SRGB (whose trilinear is inline too).
TEST(TextureDeterminism, LandscapeIsBitIdenticalAcrossThreadsAndTargets) {
  constexpr uint32_t kW = 192, kH = 108;
  const std::vector<glref::TextureLevel> chain = glref::make_crate_mip_chain();
  std::vector<TexVertex> floor_quad;
  const float corners[4][2] = {{-1000, 10}, {1000, 10}, {1000, -2000}, {-1000, -2000}};
  for (int i : {0, 1, 2, 0, 2, 3})
    floor_quad.push_back({corners[i][0], 0, corners[i][1], 1, 1, 1, 1, corners[i][0] / 2, corners[i][1] / 2});
  const bench::BenchUniforms u{bench::landscape_mvp()};
  const SamplerDesc samplers[] = {
      {.mag_filter = Filter::kLinear, .min_filter = Filter::kLinear, .mipmap_mode = MipmapMode::kLinear},
      {.mag_filter = Filter::kLinear,
       .min_filter = Filter::kLinear,
       .mipmap_mode = MipmapMode::kLinear,
       .max_anisotropy = 16.0f},
      // Without mipmaps: sample()'s inline path (SamplerBinding::direct).
      {.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNone},
      {.mag_filter = Filter::kLinear, .min_filter = Filter::kLinear, .mipmap_mode = MipmapMode::kNone},
      // Trilinear again with a colour key that no level's texel has, which
      // sends it through the kernel: its image must be the inline one's.
      {.mag_filter = Filter::kLinear,
       .min_filter = Filter::kLinear,
       .mipmap_mode = MipmapMode::kLinear,
       .color_key_enable = true,
       .color_key = {1, 2, 3}},
      // Different min and mag filters (lambda picks per lane, as glTF's
      // NEAREST_MIPMAP_LINEAR with a LINEAR mag filter does), inline and
      // through the kernel.
      {.mag_filter = Filter::kLinear, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kLinear},
      {.mag_filter = Filter::kLinear,
       .min_filter = Filter::kNearest,
       .mipmap_mode = MipmapMode::kLinear,
       .color_key_enable = true,
       .color_key = {1, 2, 3}},
      {.mag_filter = Filter::kNearest, .min_filter = Filter::kLinear, .mipmap_mode = MipmapMode::kNearest},
      {.mag_filter = Filter::kNearest,
       .min_filter = Filter::kLinear,
       .mipmap_mode = MipmapMode::kNearest,
       .color_key_enable = true,
       .color_key = {1, 2, 3}},
  };
  for (const glref::TextureLevel& level : chain)
    for (size_t i = 0; i < level.rgba.size(); i += 4)
      ASSERT_FALSE(level.rgba[i] == 1 && level.rgba[i + 1] == 2 && level.rgba[i + 2] == 3)
          << "the crate holds the key colour; pick another";

  // Every sampler's image from one device configuration; empty on an error.
  auto render_on = [&](SimdTarget simd, uint32_t threads, Format format) -> std::vector<Bytes> {
    auto created = Device::create({.threads = threads, .simd = simd});
    if (!created) {
      ADD_FAILURE() << created.error().message;
      return {};
    }
    Device& dev = *created;
    const Texture crate = must(dev.create_texture(
        {.width = glref::kCrateSize, .height = glref::kCrateSize, .format = format, .mip_levels = 0}));
    const Texture color = must(dev.create_texture({.width = kW, .height = kH}));
    const Texture depth = must(dev.create_texture({.width = kW, .height = kH, .format = Format::kD32_FLOAT}));
    const Buffer vb = must(dev.create_buffer({std::as_bytes(std::span(floor_quad))}));
    const Pipeline pipe = must(dev.create_pipeline(
        bench::TexturedColor_program(), {.depth = {.test = true, .write = true, .compare = Compare::kLess}}));
    if (!dev.write_texture(crate, bytes_of(chain[0].rgba)) || !dev.generate_mipmaps(crate)) {
      ADD_FAILURE() << "crate upload failed";
      return {};
    }
    std::vector<Bytes> images;
    for (const SamplerDesc& sd : samplers) {
      const Sampler s = must(dev.create_sampler(sd));
      PassDesc pass;
      pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 1}};
      pass.depth = {.texture = depth};
      Status st = dev.begin_pass(pass);
      if (st) st = dev.draw(pipe, draw_desc(vb, uint32_t(floor_quad.size()), u, crate, s));
      if (st) st = dev.end_pass();
      if (!st) {
        ADD_FAILURE() << st.error().message;
        return {};
      }
      Bytes out(size_t(kW) * kH * 4);
      EXPECT_TRUE(dev.read_texture(color, out));
      images.push_back(std::move(out));
    }
    return images;
  };

  const std::vector<SimdTarget> targets = device_targets();
  ASSERT_FALSE(targets.empty());
  for (Format format : {Format::kRGBA8_UNORM, Format::kRGBA8_SRGB}) {
    SCOPED_TRACE(to_string(format));
    const std::vector<Bytes> reference = render_on(targets[0], 1, format);
    ASSERT_EQ(reference.size(), std::size(samplers));
    // The floor fills the lower part of the frame with many distinct colours
    // (a blank or flat image would match itself trivially).
    // Nearest gives only the crate's own colours, a few dozen.
    for (size_t k = 0; k < reference.size(); ++k) {
      std::set<uint32_t> colors;
      for (size_t i = 0; i < reference[k].size(); i += 4) {
        uint32_t c;
        std::memcpy(&c, reference[k].data() + i, 4);
        colors.insert(c);
      }
      EXPECT_GT(colors.size(), k == 2 ? 20u : 100u) << k;
    }
    EXPECT_NE(reference[0], reference[1]) << "anisotropic filtering changed nothing";
    for (auto [inline_k, kernel_k] : {std::pair<size_t, size_t>{0, 4}, {5, 6}, {7, 8}}) {
      const auto inline_diff =
          std::mismatch(reference[inline_k].begin(), reference[inline_k].end(), reference[kernel_k].begin());
      EXPECT_TRUE(inline_diff.first == reference[inline_k].end())
          << "sampler " << inline_k << " inline differs from the kernel's at pixel "
          << (inline_diff.first - reference[inline_k].begin()) / 4;
    }
    for (SimdTarget simd : targets) {
      for (uint32_t threads : {1u, 2u}) {
        const std::vector<Bytes> images = render_on(simd, threads, format);
        ASSERT_EQ(images.size(), std::size(samplers));
        static constexpr const char* kNames[] = {"trilinear", "aniso16",        "nearest",
                                                 "bilinear",  "trilinear keyed", "mag linear",
                                                 "mag linear keyed", "min linear", "min linear keyed"};
        static_assert(std::size(kNames) == std::size(samplers));
        for (size_t k = 0; k < images.size(); ++k) {
          const auto diff = std::mismatch(images[k].begin(), images[k].end(), reference[k].begin());
          EXPECT_TRUE(diff.first == images[k].end())
              << to_string(simd) << ", " << threads << " threads, " << kNames[k]
              << ": first difference at pixel " << (diff.first - images[k].begin()) / 4;
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::test
