// What goes into a texture: region uploads and read-back that change only
// their rectangle, mip chains from generate_mipmaps against box filters
// computed here and against crate.hpp's chain, and image files turned into
// textures (and the images that cannot be).
#include <gtest/gtest.h>

#include <vector>

#include "crate.hpp"
#include "tessera/image.hpp"
#include "texture_fixture.hpp"

namespace tessera::test {
namespace {

// ---- Regions ------------------------------------------------------------------------

// A sub-rectangle written into level 2 of layer 1 of an array changes that
// rectangle and nothing else, for colour and for the depth formats whose
// stencil read_texture interleaves.
TEST_F(TextureTest, RegionWriteChangesOnlyItsRectangle) {
  // Levels 20x12, 10x6, 5x3; three layers.
  constexpr uint32_t kW = 20, kH = 12, kLevels = 3, kLayers = 3;
  const TextureRegion rect{.level = 2, .layer = 1, .x = 1, .y = 1, .width = 3, .height = 2};
  for (Format f : {Format::kRGBA8_UNORM, Format::kR8_UNORM, Format::kRGBA32_FLOAT, Format::kD24_UNORM_S8_UINT,
                   Format::kD32_FLOAT_S8_UINT}) {
    SCOPED_TRACE(to_string(f));
    const uint32_t bpp = bytes_per_pixel(f);
    const Texture t = texture({.width = kW, .height = kH, .format = f, .mip_levels = kLevels, .layers = kLayers});
    Rng rng(0x5EED + uint64_t(f));
    Bytes before[kLayers][kLevels];
    for (uint32_t layer = 0; layer < kLayers; ++layer)
      for (uint32_t level = 0; level < kLevels; ++level) {
        before[layer][level] =
            random_texels(f, size_t(mip_extent(kW, level)) * mip_extent(kH, level), rng);
        ASSERT_TRUE(dev().write_texture(t, {.level = level, .layer = layer}, before[layer][level]));
      }
    const Bytes patch = random_texels(f, size_t(rect.width) * rect.height, rng);
    ASSERT_TRUE(dev().write_texture(t, rect, patch));

    // The level, whole: the patch inside the rectangle, the old texels outside.
    const uint32_t lw = mip_extent(kW, 2), lh = mip_extent(kH, 2);
    Bytes expected = before[1][2];
    for (uint32_t y = 0; y < rect.height; ++y)
      std::memcpy(expected.data() + ((rect.y + y) * lw + rect.x) * bpp, patch.data() + y * rect.width * bpp,
                  rect.width * bpp);
    ASSERT_NE(expected, before[1][2]);
    EXPECT_EQ(read_level(t, f, lw, lh, 2, 1), expected);
    Bytes patch_back(patch.size());
    ASSERT_TRUE(dev().read_texture(t, rect, patch_back));
    EXPECT_EQ(patch_back, patch);
    // Every other level and layer as it was.
    for (uint32_t layer = 0; layer < kLayers; ++layer)
      for (uint32_t level = 0; level < kLevels; ++level)
        if (layer != 1 || level != 2) {
          EXPECT_EQ(read_level(t, f, mip_extent(kW, level), mip_extent(kH, level), level, layer),
                    before[layer][level])
              << "level " << level << " layer " << layer;
        }
    // The whole-texture read is level 0 of layer 0.
    Bytes whole(size_t(kW) * kH * bpp);
    ASSERT_TRUE(dev().read_texture(t, whole));
    EXPECT_EQ(whole, before[0][0]);
  }
}

// ---- Mip generation -------------------------------------------------------------

TEST_F(TextureTest, GeneratedCrateChainEqualsCrateHpp) {
  const std::vector<glref::TextureLevel> chain = glref::make_crate_mip_chain();
  ASSERT_EQ(chain.size(), 9u);
  const Texture t = texture({.width = glref::kCrateSize, .height = glref::kCrateSize, .mip_levels = 0});
  ASSERT_TRUE(dev().write_texture(t, bytes_of(chain[0].rgba)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  for (uint32_t l = 0; l < chain.size(); ++l)
    EXPECT_EQ(read_level(t, Format::kRGBA8_UNORM, uint32_t(chain[l].width), uint32_t(chain[l].height), l),
              bytes_of(chain[l].rgba))
        << "level " << l;
}

// Odd sides take the exact footprint's three texels; every level is checked
// against a double-precision box of the level above as the device made it,
// within one 8-bit step.
TEST_F(TextureTest, OddSizesFilterTheExactFootprint) {
  struct Size {
    uint32_t width, height;
  };
  for (Size s : {Size{7, 5}, Size{37, 10}, Size{5, 17}}) {
    SCOPED_TRACE(std::to_string(s.width) + "x" + std::to_string(s.height));
    const uint32_t levels = full_mip_count(s.width, s.height);
    const Texture t = texture({.width = s.width, .height = s.height, .mip_levels = 0});
    Rng rng(1000 + s.width * 31 + s.height);
    ASSERT_TRUE(dev().write_texture(t, random_bytes(size_t(s.width) * s.height * 4, rng)));
    ASSERT_TRUE(dev().generate_mipmaps(t));
    Bytes above = read_level(t, Format::kRGBA8_UNORM, s.width, s.height, 0);
    for (uint32_t l = 1; l < levels; ++l) {
      const uint32_t aw = mip_extent(s.width, l - 1), ah = mip_extent(s.height, l - 1);
      const Bytes level = read_level(t, Format::kRGBA8_UNORM, mip_extent(s.width, l), mip_extent(s.height, l), l);
      EXPECT_LE(max_step_difference(level, box_downsample_unorm8(above, aw, ah)), 1) << "level " << l;
      above = level;
    }
  }
  // 7x5: level 1 is 3x2 and level 2 1x1, the last.
  EXPECT_EQ(full_mip_count(7, 5), 3u);
}

TEST_F(TextureTest, ChainSizesHalveRoundingDown) {
  // 37x10: 18x5, 9x2, 4x1, 2x1, 1x1.
  const uint32_t widths[] = {37, 18, 9, 4, 2, 1}, heights[] = {10, 5, 2, 1, 1, 1};
  ASSERT_EQ(full_mip_count(37, 10), 6u);
  EXPECT_TRUE(fails_with(dev().create_texture({.width = 37, .height = 10, .mip_levels = 7}),
                         ErrorCode::kInvalidArgument, "whose chain has 6"));
  const Texture t = texture({.width = 37, .height = 10, .mip_levels = 0});
  for (uint32_t l = 0; l < 6; ++l) {
    EXPECT_EQ(mip_extent(37, l), widths[l]);
    EXPECT_EQ(mip_extent(10, l), heights[l]);
    // A whole-level read takes exactly that many texels.
    Bytes exact(size_t(widths[l]) * heights[l] * 4), over(exact.size() + 4);
    EXPECT_TRUE(dev().read_texture(t, {.level = l}, exact)) << "level " << l;
    EXPECT_FALSE(dev().read_texture(t, {.level = l}, over)) << "level " << l;
  }
  Bytes past(4);
  EXPECT_TRUE(fails_with(dev().read_texture(t, {.level = 6}, past), ErrorCode::kInvalidArgument, "level 6"));
}

// sRGB texels are decoded, averaged and encoded again: 0 and 255 average to
// encode(0.5) = 188, not 128. Alpha is linear.
TEST_F(TextureTest, SrgbIsFilteredInLinear) {
  const Texture t = texture({.width = 2, .height = 2, .format = Format::kRGBA8_SRGB, .mip_levels = 0});
  const std::vector<uint8_t> texels = {0,  255, 0, 255,  // row 0: R 0 then 255
                                       255, 64, 0, 255,  //
                                       0,  128, 0, 255,  // row 1
                                       255, 192, 0, 51};
  ASSERT_TRUE(dev().write_texture(t, bytes_of(texels)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  const Bytes level1 = read_level(t, Format::kRGBA8_SRGB, 1, 1, 1);
  const Rgba8 got = texel_at(level1, 1, 0, 0);
  EXPECT_EQ(std::lround(255.0 * srgb_encode(0.5)), 188);
  EXPECT_EQ(got[0], 188);
  const double g = (srgb_decode(255 / 255.0) + srgb_decode(64 / 255.0) + srgb_decode(128 / 255.0) +
                    srgb_decode(192 / 255.0)) / 4;
  EXPECT_NEAR(got[1], 255.0 * srgb_encode(g), 1.0);
  EXPECT_EQ(got[2], 0);
  EXPECT_EQ(got[3], 204);  // (3 * 255 + 51) / 4, linear
}

// RGBA32F halves exactly where the average is representable: values k / 8
// average over 2 x 2 to k / 32, over 4 x 4 to k / 128 and so on.
TEST_F(TextureTest, FloatChainsAreExactAverages) {
  constexpr uint32_t kW = 8, kH = 4;
  const Texture t = texture({.width = kW, .height = kH, .format = Format::kRGBA32_FLOAT, .mip_levels = 0});
  Rng rng(42);
  std::vector<float> level0(size_t(kW) * kH * 4);
  for (float& v : level0) v = float(rng.range(-1000, 1000)) / 8.0f;
  ASSERT_TRUE(dev().write_texture(t, bytes_of(level0)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  std::vector<double> above(level0.begin(), level0.end());
  for (uint32_t l = 1; l < full_mip_count(kW, kH); ++l) {
    const uint32_t aw = mip_extent(kW, l - 1), ah = mip_extent(kH, l - 1);
    const uint32_t w = mip_extent(kW, l), h = mip_extent(kH, l);
    const Bytes got = read_level(t, Format::kRGBA32_FLOAT, w, h, l);
    std::vector<double> expected(size_t(w) * h * 4);
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x)
        for (uint32_t c = 0; c < 4; ++c) {
          double sum = 0;
          for (const Tap& ty : box_taps(ah, y))
            for (const Tap& tx : box_taps(aw, x)) sum += ty.weight * tx.weight * above[(ty.index * aw + tx.index) * 4 + c];
          expected[(y * w + x) * 4 + c] = sum;
          float v;
          std::memcpy(&v, got.data() + ((y * w + x) * 4 + c) * 4, 4);
          EXPECT_EQ(double(v), sum) << "level " << l << " texel " << x << "," << y << " channel " << c;
        }
    above = expected;
  }
}

// Each face of a cube is its own chain: no texel of one face reaches
// another's levels.
TEST_F(TextureTest, CubeFacesEachGenerateTheirOwnChain) {
  constexpr uint32_t kSize = 8;
  const Texture t =
      texture({.width = kSize, .height = kSize, .type = TextureType::kCube, .mip_levels = 0, .layers = 6});
  Rng rng(6);
  for (uint32_t face = 0; face < 6; ++face)
    ASSERT_TRUE(dev().write_texture(t, {.layer = face}, random_bytes(kSize * kSize * 4, rng)));
  ASSERT_TRUE(dev().generate_mipmaps(t));
  std::vector<Bytes> last_levels;
  for (uint32_t face = 0; face < 6; ++face) {
    Bytes above = read_level(t, Format::kRGBA8_UNORM, kSize, kSize, 0, face);
    for (uint32_t l = 1; l < full_mip_count(kSize, kSize); ++l) {
      const uint32_t s = mip_extent(kSize, l);
      const Bytes level = read_level(t, Format::kRGBA8_UNORM, s, s, l, face);
      // Power-of-two sides: the 2 x 2 box, (a + b + c + d + 2) / 4 exactly.
      Bytes expected(level.size());
      for (uint32_t y = 0; y < s; ++y)
        for (uint32_t x = 0; x < s; ++x)
          for (uint32_t c = 0; c < 4; ++c) {
            auto at = [&](uint32_t ax, uint32_t ay) { return uint32_t(above[(ay * 2 * s + ax) * 4 + c]); };
            expected[(y * s + x) * 4 + c] =
                std::byte((at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1) + 2) / 4);
          }
      EXPECT_EQ(level, expected) << "face " << face << " level " << l;
      above = level;
    }
    last_levels.push_back(above);
  }
  // Random faces of 64 texels each average to distinct 1x1 levels.
  for (uint32_t a = 0; a < 6; ++a)
    for (uint32_t b = a + 1; b < 6; ++b)
      EXPECT_NE(last_levels[a], last_levels[b]) << "faces " << a << " and " << b << " end in the same texel";
}

// ---- Image files into textures ----------------------------------------------------------

TEST_F(TextureTest, ImageFilesBecomeTextures) {
  // A 3 x 2 RGB PNG through the file, load_image and texture_from_image.
  Image rgb{.width = 3, .height = 2, .channels = 3, .pixels = {}};
  for (int i = 0; i < 18; ++i) rgb.pixels.push_back(uint8_t(i * 13 + 7));
  const std::string path = ::testing::TempDir() + "/texture_from_image.png";
  ASSERT_TRUE(save_png(rgb, path));
  auto loaded = load_image(path);
  ASSERT_TRUE(loaded) << loaded.error().message;
  auto tex = texture_from_image(dev(), *loaded);
  ASSERT_TRUE(tex) << tex.error().message;
  std::vector<std::byte> level0(3 * 2 * 4), level1(4);
  ASSERT_TRUE(dev().read_texture(*tex, TextureRegion{.level = 0}, level0));
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(uint8_t(level0[size_t(i * 4 + k)]), rgb.pixels[size_t(i * 3 + k)]);
    EXPECT_EQ(uint8_t(level0[size_t(i * 4 + 3)]), 255);
  }
  // 3 x 2 has a 1 x 1 level: the footprint mean of all six texels.
  ASSERT_TRUE(dev().read_texture(*tex, TextureRegion{.level = 1}, level1));
  for (int k = 0; k < 3; ++k) {
    double sum = 0;
    for (int i = 0; i < 6; ++i) sum += rgb.pixels[size_t(i * 3 + k)];
    EXPECT_NEAR(double(uint8_t(level1[size_t(k)])), sum / 6.0, 1.0);
  }
  // Grey: R8; grey as sRGB: RGBA8_SRGB with the grey in R, G and B.
  Image grey{.width = 2, .height = 2, .channels = 1, .pixels = {10, 20, 30, 40}};
  auto g = texture_from_image(dev(), grey, {.srgb = false, .mipmaps = false});
  ASSERT_TRUE(g);
  std::vector<std::byte> r8(4), srgb(16);
  ASSERT_TRUE(dev().read_texture(*g, r8));
  EXPECT_EQ(uint8_t(r8[3]), 40);
  auto gs = texture_from_image(dev(), grey, {.srgb = true, .mipmaps = false});
  ASSERT_TRUE(gs);
  ASSERT_TRUE(dev().read_texture(*gs, srgb));
  EXPECT_EQ(uint8_t(srgb[12]), 40);
  EXPECT_EQ(uint8_t(srgb[14]), 40);
  EXPECT_EQ(uint8_t(srgb[15]), 255);
}

TEST_F(TextureTest, ImagesThatCannotBeTexturesFail) {
  EXPECT_TRUE(fails_with(texture_from_image(dev(), Image{}), ErrorCode::kInvalidSize, "the image is empty"));
  Image two{.width = 2, .height = 2, .channels = 2, .pixels = std::vector<uint8_t>(8)};
  EXPECT_TRUE(fails_with(texture_from_image(dev(), two), ErrorCode::kInvalidArgument, "1, 3 or 4 channels"));
  Image short_image{.width = 4, .height = 4, .channels = 4, .pixels = std::vector<uint8_t>(63)};
  EXPECT_TRUE(fails_with(texture_from_image(dev(), short_image), ErrorCode::kInvalidSize, "holds 63 bytes, not 64"));
  Image huge{.width = 16385, .height = 1, .channels = 1, .pixels = std::vector<uint8_t>(16385)};
  EXPECT_TRUE(fails_with(texture_from_image(dev(), huge), ErrorCode::kInvalidSize, "16385x1"));
  expect_device_renders();
}

}  // namespace
}  // namespace tessera::test
