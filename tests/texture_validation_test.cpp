// Texture calls that must fail through the public API: impossible texture
// descriptions, regions out of range, sampler state outside its ranges,
// draw bindings that cannot be sampled and generate_mipmaps on depth or in
// an open pass. Each names the value at fault and touches nothing, and the
// device renders afterwards.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "texture_fixture.hpp"

namespace tessera::test {
namespace {

// ---- Bad input ---------------------------------------------------------------------

TEST_F(TextureTest, CreateTextureRejectsImpossibleDescriptions) {
  struct Case {
    const char* what;
    TextureDesc desc;
    ErrorCode code;
    const char* names;
  };
  const Case cases[] = {
      {"width 0", {.width = 0, .height = 16}, ErrorCode::kInvalidSize, "texture size 0x16"},
      {"height 0", {.width = 16, .height = 0}, ErrorCode::kInvalidSize, "texture size 16x0"},
      {"width 16385", {.width = 16385, .height = 16}, ErrorCode::kInvalidSize, "texture size 16385x16"},
      {"height 16385", {.width = 16, .height = 16385}, ErrorCode::kInvalidSize, "texture size 16x16385"},
      {"mip levels past the chain", {.width = 16, .height = 8, .mip_levels = 6}, ErrorCode::kInvalidArgument,
       "6 mip levels asked of a 16x8 texture, whose chain has 5"},
      {"layers 0", {.width = 16, .height = 16, .layers = 0}, ErrorCode::kInvalidSize, "layer count 0"},
      {"layers 2049", {.width = 16, .height = 16, .layers = 2049}, ErrorCode::kInvalidSize, "layer count 2049"},
      {"cube not square", {.width = 16, .height = 8, .type = TextureType::kCube, .layers = 6},
       ErrorCode::kInvalidArgument, "cube texture has 6 square layers; asked 6 of 16x8"},
      {"cube of 5 layers", {.width = 16, .height = 16, .type = TextureType::kCube, .layers = 5},
       ErrorCode::kInvalidArgument, "asked 5 of 16x16"},
      {"multisampled with mips", {.width = 16, .height = 16, .samples = 4, .mip_levels = 2},
       ErrorCode::kUnsupported, "multisampled texture has one mip level"},
      {"256 GiB of layers",
       {.width = 16384, .height = 16384, .format = Format::kRGBA32_FLOAT, .layers = 64},
       ErrorCode::kInvalidSize, "over the 16 GiB limit"},
  };
  for (const Case& c : cases) EXPECT_TRUE(fails_with(dev().create_texture(c.desc), c.code, c.names)) << c.what;
  // The limits themselves are accepted.
  EXPECT_TRUE(dev().create_texture({.width = 16, .height = 8, .mip_levels = 5}));
  EXPECT_TRUE(dev().create_texture({.width = 1, .height = 1, .layers = 2048}));
  EXPECT_TRUE(dev().create_texture({.width = 4, .height = 4, .type = TextureType::kCube, .layers = 6}));
  expect_device_renders();
}

TEST_F(TextureTest, OutOfRangeRegionsFailAndTouchNothing) {
  // Levels 8x4, 4x2, 2x1; two layers.
  const TextureDesc desc{.width = 8, .height = 4, .mip_levels = 3, .layers = 2};
  const Texture t = texture(desc);
  Rng rng(7);
  std::vector<Bytes> before;
  for (uint32_t layer = 0; layer < 2; ++layer) {
    for (uint32_t level = 0; level < 3; ++level) {
      before.push_back(random_bytes(size_t(mip_extent(8, level)) * mip_extent(4, level) * 4, rng));
      ASSERT_TRUE(dev().write_texture(t, {.level = level, .layer = layer}, before.back()));
    }
  }
  struct Case {
    const char* what;
    TextureRegion region;
    size_t bytes;
    ErrorCode code;
    const char* names;
  };
  const Case cases[] = {
      {"level past the chain", {.level = 3}, 4, ErrorCode::kInvalidArgument,
       "level 3 layer 0 of a texture with 3 levels and 2 layers"},
      {"layer past the array", {.layer = 2}, 8 * 4 * 4, ErrorCode::kInvalidArgument,
       "level 0 layer 2 of a texture with 3 levels and 2 layers"},
      {"origin right of level 0", {.x = 8}, 4, ErrorCode::kInvalidSize, "origin 8,0 is outside level 0 (8x4)"},
      {"origin below level 1", {.level = 1, .y = 2}, 4, ErrorCode::kInvalidSize,
       "origin 0,2 is outside level 1 (4x2)"},
      {"width past the edge", {.x = 6, .width = 3, .height = 1}, 12, ErrorCode::kInvalidSize,
       "a 3x1 region at 6,0 reaches past level 0 (8x4)"},
      {"height past the edge", {.level = 2, .layer = 1, .width = 1, .height = 2}, 8, ErrorCode::kInvalidSize,
       "a 1x2 region at 0,0 reaches past level 2 (2x1)"},
      {"data short of the region", {.level = 1, .x = 1, .width = 2, .height = 2}, 15, ErrorCode::kInvalidSize,
       "a 2x2 region needs 16 bytes, got 15"},
      {"data beyond the region", {.level = 1, .x = 1, .width = 2, .height = 2}, 17, ErrorCode::kInvalidSize,
       "a 2x2 region needs 16 bytes, got 17"},
  };
  for (const Case& c : cases) {
    const Bytes data(c.bytes, std::byte{0x5A});
    EXPECT_TRUE(fails_with(dev().write_texture(t, c.region, data), c.code, "write_texture: " + std::string(c.names)))
        << c.what;
    Bytes out(c.bytes, std::byte{0xA5});
    EXPECT_TRUE(fails_with(dev().read_texture(t, c.region, out), c.code, "read_texture: " + std::string(c.names)))
        << c.what;
    EXPECT_EQ(out, Bytes(c.bytes, std::byte{0xA5})) << c.what << ": a failed read wrote into its output";
  }
  // The whole-texture calls: level 0 of layer 0, 128 bytes.
  EXPECT_TRUE(fails_with(dev().write_texture(t, Bytes(127)), ErrorCode::kInvalidSize, "needs 128 bytes, got 127"));
  EXPECT_TRUE(fails_with(dev().write_texture(t, Bytes(129)), ErrorCode::kInvalidSize, "needs 128 bytes, got 129"));
  Bytes short_out(127);
  EXPECT_TRUE(fails_with(dev().read_texture(t, short_out), ErrorCode::kInvalidSize, "needs 128 bytes, got 127"));

  size_t i = 0;
  for (uint32_t layer = 0; layer < 2; ++layer)
    for (uint32_t level = 0; level < 3; ++level, ++i)
      EXPECT_EQ(read_level(t, desc.format, mip_extent(8, level), mip_extent(4, level), level, layer), before[i])
          << "level " << level << " layer " << layer << " changed";
  expect_device_renders();
}

TEST_F(TextureTest, CreateSamplerRejectsStateOutsideItsRanges) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Case {
    const char* what;
    SamplerDesc desc;
    const char* names;
  };
  auto with = [](auto change) {
    SamplerDesc d;
    change(d);
    return d;
  };
  const Case cases[] = {
      {"NaN lod_bias", with([&](SamplerDesc& d) { d.lod_bias = nan; }), "lod_bias must be within -16 .. 16"},
      {"lod_bias 17", with([](SamplerDesc& d) { d.lod_bias = 17.0f; }), "lod_bias must be within -16 .. 16"},
      {"lod_bias -17", with([](SamplerDesc& d) { d.lod_bias = -17.0f; }), "lod_bias must be within -16 .. 16"},
      {"max_anisotropy 0.5", with([](SamplerDesc& d) { d.max_anisotropy = 0.5f; }),
       "max_anisotropy must be within 1 .. 16"},
      {"max_anisotropy 17", with([](SamplerDesc& d) { d.max_anisotropy = 17.0f; }),
       "max_anisotropy must be within 1 .. 16"},
      {"NaN max_anisotropy", with([&](SamplerDesc& d) { d.max_anisotropy = nan; }),
       "max_anisotropy must be within 1 .. 16"},
      {"max_lod < min_lod", with([](SamplerDesc& d) { d.min_lod = 3.0f;
        d.max_lod = 2.0f; }),
       "min_lod <= max_lod"},
      {"NaN min_lod", with([&](SamplerDesc& d) { d.min_lod = nan; }), "min_lod <= max_lod, not NaN"},
      {"NaN border colour", with([&](SamplerDesc& d) { d.border_color[2] = nan; }), "border colour must be finite"},
      {"infinite border colour", with([&](SamplerDesc& d) { d.border_color[0] = inf; }),
       "border colour must be finite"},
      {"unknown mag filter", with([](SamplerDesc& d) { d.mag_filter = Filter(2); }), "unknown filter"},
      {"unknown min filter", with([](SamplerDesc& d) { d.min_filter = Filter(0xFF); }), "unknown filter"},
      {"unknown mipmap mode", with([](SamplerDesc& d) { d.mipmap_mode = MipmapMode(3); }), "unknown filter"},
      {"unknown address u", with([](SamplerDesc& d) { d.address_u = AddressMode(5); }), "address mode"},
      {"unknown address v", with([](SamplerDesc& d) { d.address_v = AddressMode(200); }), "address mode"},
      {"unknown compare", with([](SamplerDesc& d) { d.compare = Compare(8); }), "compare"},
  };
  for (const Case& c : cases)
    EXPECT_TRUE(fails_with(dev().create_sampler(c.desc), ErrorCode::kInvalidArgument, c.names)) << c.what;
  // The ends of the ranges are accepted.
  EXPECT_TRUE(dev().create_sampler({.lod_bias = 16.0f, .max_anisotropy = 16.0f}));
  EXPECT_TRUE(dev().create_sampler({.lod_bias = -16.0f, .min_lod = 2.0f, .max_lod = 2.0f, .max_anisotropy = 1.0f}));
  expect_device_renders();
}

TEST_F(TextureTest, DrawRejectsBindingsItCannotSample) {
  constexpr uint32_t kSize = 8;
  const Texture target = texture({.width = kSize, .height = kSize});
  const Texture depth = texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT});
  const Texture msaa = texture({.width = kSize, .height = kSize, .samples = 4});
  const Texture gone = texture({.width = 2, .height = 2});
  const Sampler gone_sampler = must(dev().create_sampler({}));
  ASSERT_TRUE(dev().destroy(gone));
  ASSERT_TRUE(dev().destroy(gone_sampler));

  const std::vector<TexVertex> full = quad(0, 0, kSize, kSize);
  const std::vector<TexVertex> middle = quad(2, 2, 6, 6, {0, 1, 0, 1});
  const Buffer full_vb = must(dev().create_buffer({std::as_bytes(std::span(full))}));
  const Buffer middle_vb = must(dev().create_buffer({std::as_bytes(std::span(middle))}));
  const bench::BenchUniforms u{window_to_clip(kSize, kSize)};

  PassDesc pass;
  pass.color[0] = {.texture = target, .clear_color = {0, 0, 1, 1}};
  pass.depth = {.texture = depth};
  ASSERT_TRUE(dev().begin_pass(pass));
  struct Case {
    const char* what;
    uint32_t slot;
    Texture texture;
    Sampler sampler;
    ErrorCode code;
    const char* names;
  };
  const Case cases[] = {
      {"destroyed texture", 3, gone, nearest_, ErrorCode::kInvalidHandle, "draw: texture 3 is stale or unknown"},
      {"destroyed sampler", 5, white_, gone_sampler, ErrorCode::kInvalidHandle, "draw: sampler 5 is stale or unknown"},
      {"the pass's colour attachment", 0, target, nearest_, ErrorCode::kInvalidArgument,
       "draw: texture 0 is colour attachment 0 of the open pass"},
      {"the pass's depth attachment", 1, depth, nearest_, ErrorCode::kInvalidArgument,
       "draw: texture 1 is the depth attachment of the open pass"},
      {"a multisampled texture", 2, msaa, nearest_, ErrorCode::kInvalidArgument,
       "draw: texture 2 is multisampled; resolve it"},
  };
  for (const Case& c : cases) {
    DrawDesc d = draw_desc(full_vb, uint32_t(full.size()), u, white_, nearest_);
    d.textures[c.slot] = c.texture;
    d.samplers[c.slot] = c.sampler;
    EXPECT_TRUE(fails_with(dev().draw(textured_, d), c.code, c.names)) << c.what;
  }
  // The failed draws recorded nothing; a good one in the same pass renders.
  EXPECT_TRUE(dev().draw(textured_, draw_desc(middle_vb, uint32_t(middle.size()), u, white_, nearest_)));
  ASSERT_TRUE(dev().end_pass());
  const Bytes out = read_level(target, Format::kRGBA8_UNORM, kSize, kSize, 0);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const bool inside = x >= 2 && x < 6 && y >= 2 && y < 6;
      EXPECT_EQ(texel_at(out, kSize, x, y), (inside ? Rgba8{0, 255, 0, 255} : Rgba8{0, 0, 255, 255}))
          << "pixel " << x << "," << y;
    }
  EXPECT_TRUE(dev().destroy(full_vb));
  EXPECT_TRUE(dev().destroy(middle_vb));
  expect_device_renders();
}

TEST_F(TextureTest, GenerateMipmapsRejectsDepthAndOpenPasses) {
  for (Format f : {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT, Format::kD16_UNORM, Format::kD32_FLOAT_S8_UINT}) {
    const Texture t = texture({.width = 4, .height = 4, .format = f, .mip_levels = 3});
    Rng rng(11);
    const Bytes level0 = random_texels(f, 16, rng), level1 = random_texels(f, 4, rng);
    ASSERT_TRUE(dev().write_texture(t, level0));
    ASSERT_TRUE(dev().write_texture(t, {.level = 1}, level1));
    EXPECT_TRUE(fails_with(dev().generate_mipmaps(t), ErrorCode::kUnsupported,
                           std::string("generate_mipmaps: ") + to_string(f) + " is not a colour format"));
    EXPECT_EQ(read_level(t, f, 2, 2, 1), level1) << to_string(f) << ": a failed generate_mipmaps wrote level 1";
  }
  const Texture color = texture({.width = 4, .height = 4, .mip_levels = 0});
  const Texture target = texture({.width = 4, .height = 4});
  PassDesc pass;
  pass.color[0] = {.texture = target};
  ASSERT_TRUE(dev().begin_pass(pass));
  EXPECT_TRUE(fails_with(dev().generate_mipmaps(color), ErrorCode::kInvalidState, "a pass is open"));
  ASSERT_TRUE(dev().end_pass());
  EXPECT_TRUE(dev().generate_mipmaps(color));
  expect_device_renders();
}

}  // namespace
}  // namespace tessera::test
