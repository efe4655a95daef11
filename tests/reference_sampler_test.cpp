// Tests of the reference sampler (tests/support/reference_sampler), the
// referee of the SIMD sampler's tests: the sampler properties run on it,
// and hand-worked cases whose answers follow from the specification's
// formulas alone (decoding, wrapping, level selection, anisotropic probes,
// gather order, fetch bounds, the near-boundary flags).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "support/reference_sampler.hpp"
#include "support/rng.hpp"
#include "support/sampler_properties.hpp"

namespace tessera::test {
namespace {

using Rgba = std::array<double, 4>;

// The reference's values are double; 1e-12 allows for the rounding of
// u * width and of the weights, nothing more.
constexpr double kTolerance = 1e-12;
constexpr uint64_t kSeed = 20261213;

std::array<double, 4> reference(const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
  return ref_sample(tex, s, q).value;
}

TEST(ReferenceSamplerProperties, TexelCentresReturnTexels) {
  EXPECT_TRUE(texel_centres_return_texels(reference, kTolerance, kSeed));
}
TEST(ReferenceSamplerProperties, AddressModesExactAtEdges) {
  EXPECT_TRUE(address_modes_exact_at_edges(reference, kTolerance));
}
TEST(ReferenceSamplerProperties, LodMonotoneInScale) {
  EXPECT_TRUE(lod_monotone_in_scale(reference, kTolerance, kSeed));
}
TEST(ReferenceSamplerProperties, OddMipLevelsExact) { EXPECT_TRUE(odd_mip_levels_exact(reference, kTolerance)); }
TEST(ReferenceSamplerProperties, CubeEdgesAndCornersBlend) {
  EXPECT_TRUE(cube_edges_and_corners_blend(reference, kTolerance));
}
TEST(ReferenceSamplerProperties, CompareGivesFractionPassing) {
  EXPECT_TRUE(compare_gives_fraction_passing(reference, kTolerance, kSeed));
}

// A property must be able to fail: a sampler that reads the wrong level,
// wraps wrongly or ignores the comparison is caught.
TEST(ReferenceSamplerProperties, CatchBrokenSamplers) {
  const SampleFunc level_one = [](const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
    RefQuery shifted = q;
    if (q.op == RefOp::kLod) shifted.lod += 1;
    return ref_sample(tex, s, shifted).value;
  };
  EXPECT_FALSE(odd_mip_levels_exact(level_one, kTolerance));
  const SampleFunc swapped_axes = [](const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
    SamplerDesc t = s;
    std::swap(t.address_u, t.address_v);
    return ref_sample(tex, t, q).value;
  };
  EXPECT_FALSE(address_modes_exact_at_edges(swapped_axes, kTolerance));
  const SampleFunc no_compare = [](const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
    SamplerDesc t = s;
    t.compare_enable = false;
    return ref_sample(tex, t, q).value;
  };
  EXPECT_FALSE(compare_gives_fraction_passing(no_compare, kTolerance, kSeed));
  const SampleFunc always_level0 = [](const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
    SamplerDesc t = s;
    t.max_lod = 0;
    return ref_sample(tex, t, q).value;
  };
  EXPECT_FALSE(lod_monotone_in_scale(always_level0, kTolerance, kSeed));
  const SampleFunc nearest_only = [](const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
    SamplerDesc t = s;
    t.mag_filter = t.min_filter = Filter::kNearest;
    return ref_sample(tex, t, q).value;
  };
  EXPECT_FALSE(cube_edges_and_corners_blend(nearest_only, kTolerance));
  const SampleFunc half_texel_off = [](const RefTexture& tex, const SamplerDesc& s, const RefQuery& q) {
    RefQuery shifted = q;
    shifted.coord[0] += 0.5 / tex.width;
    return ref_sample(tex, s, shifted).value;
  };
  EXPECT_FALSE(texel_centres_return_texels(half_texel_off, kTolerance, kSeed));
}

// ---- Decoding -------------------------------------------------------------

// A 1 x 1 texture holding the bytes of `bits` (a value or an array).
template <class T>
RefTexture one_texel(Format format, const T& bits) {
  RefTexture tex = ref_make_texture(TextureType::k2D, format, 1, 1, 1, 1);
  static_assert(sizeof bits <= 16, "a texel is at most 16 bytes");
  std::memcpy(tex.level_bytes[0].data(), &bits, sizeof bits);
  return tex;
}

void expect_rgba(const Rgba& got, const Rgba& want, double tolerance = kTolerance) {
  for (size_t c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << "channel " << c;
}

TEST(ReferenceTexel, DecodesEveryFormat) {
  expect_rgba(ref_texel(one_texel(Format::kR8_UNORM, uint8_t(51)), 0, 0, 0, 0), {0.2, 0, 0, 1});
  expect_rgba(ref_texel(one_texel(Format::kRG8_UNORM, uint16_t(0xFF33)), 0, 0, 0, 0), {0.2, 1, 0, 1});
  expect_rgba(ref_texel(one_texel(Format::kRGBA8_UNORM, uint32_t(0x00FF3366)), 0, 0, 0, 0),
              {0.4, 0.2, 1, 0});
  expect_rgba(ref_texel(one_texel(Format::kBGRA8_UNORM, uint32_t(0x00FF3366)), 0, 0, 0, 0),
              {1, 0.2, 0.4, 0});
  // sRGB 188 is linear ((188/255 + 0.055) / 1.055)^2.4 = 0.50289; alpha stays linear.
  expect_rgba(ref_texel(one_texel(Format::kRGBA8_SRGB, uint32_t(0x3300BCBC)), 0, 0, 0, 0),
              {0.5028864580325687, 0.5028864580325687, 0, 0.2});
  expect_rgba(ref_texel(one_texel(Format::kRGB565_UNORM, uint16_t(0xF800 | (21 << 5) | 3)), 0, 0, 0, 0),
              {1, 21 / 63.0, 3 / 31.0, 1});
  const uint16_t halves[4] = {0x3C00, 0xC000, 0x3800, 0x0001};  // 1, -2, 0.5, 2^-24
  expect_rgba(ref_texel(one_texel(Format::kRGBA16_FLOAT, halves), 0, 0, 0, 0), {1, -2, 0.5, 0x1p-24});
  const float floats[4] = {0.1f, -3.0f, 1e20f, 0.0f};
  expect_rgba(ref_texel(one_texel(Format::kRGBA32_FLOAT, floats), 0, 0, 0, 0),
              {double(0.1f), -3, double(1e20f), 0}, 0);
  expect_rgba(ref_texel(one_texel(Format::kD16_UNORM, uint16_t(65535)), 0, 0, 0, 0), {1, 0, 0, 1});
  // D24S8: the depth is the top 24 bits; the stencil byte is ignored.
  expect_rgba(ref_texel(one_texel(Format::kD24_UNORM_S8_UINT, uint32_t(0x800000u << 8 | 0xAB)), 0, 0, 0, 0),
              {8388608 / 16777215.0, 0, 0, 1});
  expect_rgba(ref_texel(one_texel(Format::kD32_FLOAT, 0.25f), 0, 0, 0, 0), {0.25, 0, 0, 1});
  const uint32_t d32s8[2] = {0x3F400000u, 0xFFu};  // 0.75, stencil 255
  expect_rgba(ref_texel(one_texel(Format::kD32_FLOAT_S8_UINT, d32s8), 0, 0, 0, 0), {0.75, 0, 0, 1});
}

TEST(ReferenceTexel, StoreThenReadRoundTrips) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA8_SRGB, 2, 2, 1, 1);
  for (int v = 0; v < 256; ++v) {
    // Every sRGB byte's linear value encodes back to the byte.
    const double lin = ref_texel(one_texel(Format::kRGBA8_SRGB, uint32_t(v)), 0, 0, 0, 0)[0];
    ref_store_texel(tex, 0, 0, 1, 1, {lin, 0, 0, 0});
    EXPECT_EQ(tex.level_bytes[0][12], v);
  }
}

// ---- Wrapping, on a 4-texel strip whose texel i is i ----------------------

RefTexture strip(uint32_t n) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, n, 1, 1, 1);
  for (uint32_t i = 0; i < n; ++i) ref_store_texel(tex, 0, 0, int32_t(i), 0, {double(i), 0, 0, 1});
  return tex;
}

// The texel NEAREST picks at texel coordinate x (centre x + 0.5).
double nearest_at(const RefTexture& tex, AddressMode mode, int x) {
  SamplerDesc s;
  s.mag_filter = s.min_filter = Filter::kNearest;
  s.address_u = mode;
  s.border_color = {-1, -1, -1, -1};
  RefQuery q;
  q.op = RefOp::kLod;
  q.coord[0] = (x + 0.5) / tex.width;
  q.coord[1] = 0.5;
  return ref_sample(tex, s, q).value[0];
}

TEST(ReferenceWrap, EachModeFollowsTheSpecificationsTable) {
  const RefTexture tex = strip(4);
  struct Case {
    AddressMode mode;
    int x;
    double texel;
  };
  const Case cases[] = {
      {AddressMode::kRepeat, -1, 3},           {AddressMode::kRepeat, -5, 3},
      {AddressMode::kRepeat, 4, 0},            {AddressMode::kRepeat, 9, 1},
      {AddressMode::kMirroredRepeat, -1, 0},   {AddressMode::kMirroredRepeat, -4, 3},
      {AddressMode::kMirroredRepeat, -5, 3},   {AddressMode::kMirroredRepeat, 4, 3},
      {AddressMode::kMirroredRepeat, 7, 0},    {AddressMode::kMirroredRepeat, 8, 0},
      {AddressMode::kClampToEdge, -3, 0},      {AddressMode::kClampToEdge, 6, 3},
      {AddressMode::kClampToBorder, -1, -1},   {AddressMode::kClampToBorder, 4, -1},
      {AddressMode::kClampToBorder, 3, 3},     {AddressMode::kMirrorClampToEdge, -1, 0},
      {AddressMode::kMirrorClampToEdge, -3, 2}, {AddressMode::kMirrorClampToEdge, -9, 3},
      {AddressMode::kMirrorClampToEdge, 5, 3},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(nearest_at(tex, c.mode, c.x), c.texel) << "mode " << int(c.mode) << " texel " << c.x;
  }
}

TEST(ReferenceWrap, LinearBlendsTheWrappedNeighbours) {
  const RefTexture tex = strip(4);
  SamplerDesc s;
  s.address_u = AddressMode::kRepeat;
  RefQuery q;
  q.op = RefOp::kLod;
  q.coord[1] = 0.5;
  q.coord[0] = 0.0;  // halfway between texel 3 (wrapped -1) and texel 0
  EXPECT_DOUBLE_EQ(ref_sample(tex, s, q).value[0], 1.5);
  q.coord[0] = 0.25 / 4;  // u' = 0.25: 0.25 of texel 3, 0.75 of texel 0
  EXPECT_DOUBLE_EQ(ref_sample(tex, s, q).value[0], 0.25 * 3);
}

TEST(ReferenceWrap, DepthBorderIsTheFirstComponent) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kD32_FLOAT, 2, 2, 1, 1);
  SamplerDesc s;
  s.mag_filter = Filter::kNearest;
  s.address_u = s.address_v = AddressMode::kClampToBorder;
  s.border_color = {0.75f, 0.5f, 0.25f, 0.0f};
  RefQuery q;
  q.op = RefOp::kLod;
  q.coord[0] = -0.2;
  q.coord[1] = 0.5;
  expect_rgba(ref_sample(tex, s, q).value, {0.75, 0, 0, 1});
  s.compare_enable = q.compare = true;
  s.compare = Compare::kLess;
  q.reference = 0.5;  // 0.5 < 0.75
  expect_rgba(ref_sample(tex, s, q).value, {1, 0, 0, 1});
}

// ---- Levels ---------------------------------------------------------------

// 16 x 16 with its full chain, level d the constant d.
RefTexture level_valued() {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, 16, 16, 1, 0);
  for (uint32_t d = 0; d < tex.levels; ++d) {
    for (uint32_t y = 0; y < mip_extent(16, d); ++y) {
      for (uint32_t x = 0; x < mip_extent(16, d); ++x) {
        ref_store_texel(tex, d, 0, int32_t(x), int32_t(y), {double(d), 0, 0, 1});
      }
    }
  }
  return tex;
}

RefResult at_lod(const RefTexture& tex, const SamplerDesc& s, double lod) {
  RefQuery q;
  q.op = RefOp::kLod;
  q.coord[0] = q.coord[1] = 0.3;
  q.lod = lod;
  return ref_sample(tex, s, q);
}

TEST(ReferenceLevels, NearestMipRoundsHalvesDown) {
  const RefTexture tex = level_valued();
  SamplerDesc s;
  s.mipmap_mode = MipmapMode::kNearest;
  EXPECT_EQ(at_lod(tex, s, 1.4).value[0], 1);
  const RefResult half = at_lod(tex, s, 1.5);  // ceil(1.5 + 0.5) - 1 = 1
  EXPECT_EQ(half.value[0], 1);
  EXPECT_TRUE(half.near_boundary);
  EXPECT_EQ(at_lod(tex, s, 1.51).value[0], 2);
  EXPECT_EQ(at_lod(tex, s, 99).value[0], 4);  // the last level
}

TEST(ReferenceLevels, LinearMipBlendsTheTwoLevels) {
  const RefTexture tex = level_valued();
  SamplerDesc s;
  EXPECT_DOUBLE_EQ(at_lod(tex, s, 0.25).value[0], 0.25);
  EXPECT_DOUBLE_EQ(at_lod(tex, s, 2.75).value[0], 2.75);
  EXPECT_DOUBLE_EQ(at_lod(tex, s, 4.5).value[0], 4);
  s.mipmap_mode = MipmapMode::kNone;
  EXPECT_DOUBLE_EQ(at_lod(tex, s, 2.75).value[0], 0);
}

TEST(ReferenceLevels, BiasIsClampedAndLodRangeApplies) {
  const RefTexture tex = level_valued();
  SamplerDesc s;
  s.lod_bias = 20;  // clamped to 16
  EXPECT_DOUBLE_EQ(at_lod(tex, s, -14.5).value[0], 1.5);
  s.lod_bias = 0;
  s.min_lod = 1.25f;
  s.max_lod = 2.5f;
  EXPECT_DOUBLE_EQ(at_lod(tex, s, -3).value[0], 1.25);
  EXPECT_DOUBLE_EQ(at_lod(tex, s, 3).value[0], 2.5);
  // kBias: the shader's bias adds to the footprint's LOD (here 1: two texels).
  RefQuery q;
  q.op = RefOp::kBias;
  q.coord[0] = q.coord[1] = 0.3;
  q.ddx[0] = 2.0 / 16;
  q.ddy[1] = 2.0 / 16;
  q.lod = 0.5;
  s = SamplerDesc{};
  EXPECT_DOUBLE_EQ(ref_sample(tex, s, q).value[0], 1.5);
}

TEST(ReferenceLevels, MagMinSwitchIsFlaggedOnlyWhenTheFiltersDiffer) {
  const RefTexture tex = level_valued();
  SamplerDesc s;
  s.mag_filter = Filter::kNearest;
  s.min_filter = Filter::kLinear;
  EXPECT_TRUE(at_lod(tex, s, 0).near_boundary);
  EXPECT_FALSE(at_lod(tex, s, 0.5).near_boundary);
  s.mag_filter = Filter::kLinear;
  EXPECT_FALSE(at_lod(tex, s, 0).near_boundary);
}

// ---- Anisotropy -----------------------------------------------------------

// An 8-texel strip along u (or v) whose texel i is 2^i: a mean of probes
// names exactly which texels they read.
RefTexture powers(bool along_v) {
  RefTexture tex =
      ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, along_v ? 1 : 8, along_v ? 8 : 1, 1, 1);
  for (int i = 0; i < 8; ++i) {
    ref_store_texel(tex, 0, 0, along_v ? 0 : i, along_v ? i : 0, {std::ldexp(1.0, i), 0, 0, 1});
  }
  return tex;
}

TEST(ReferenceAnisotropy, ProbesAlongTheLongerAxis) {
  SamplerDesc s;
  s.mag_filter = s.min_filter = Filter::kNearest;
  s.mipmap_mode = MipmapMode::kNone;
  s.max_anisotropy = 16;
  RefQuery q;
  q.coord[0] = q.coord[1] = 0.5;
  // rho_x = 8, rho_y = 1: eta 8, eight probes at u' = 4 + (k / 9 - 1/2) 8,
  // 0.89 .. 7.11, one in each texel.
  q.ddx[0] = 1;
  q.ddy[1] = 1;
  EXPECT_DOUBLE_EQ(ref_sample(powers(false), s, q).value[0], 255.0 / 8);
  // max_anisotropy 4: eta 4, probes at 4 + (k / 5 - 1/2) 8 = 1.6, 3.2, 4.8,
  // 6.4, and lambda = log2(8 / 4) = 1 (a single level: level 0).
  s.max_anisotropy = 4;
  EXPECT_DOUBLE_EQ(ref_sample(powers(false), s, q).value[0], (2.0 + 8 + 16 + 64) / 4);
  // The same along y on the strip turned upright: now rho_x = 1 (one texel
  // wide) and rho_y = 8, so the probes follow ddy.
  EXPECT_DOUBLE_EQ(ref_sample(powers(true), s, q).value[0], (2.0 + 8 + 16 + 64) / 4);
}

TEST(ReferenceAnisotropy, ProbeCountIsCeilEta) {
  SamplerDesc s;
  s.mag_filter = s.min_filter = Filter::kNearest;
  s.mipmap_mode = MipmapMode::kNone;
  s.max_anisotropy = 16;
  RefQuery q;
  q.coord[0] = q.coord[1] = 0.5;
  // rho_x = 5, rho_y = 2: eta 2.5, three probes at u' = 4 + (k / 4 - 1/2) 5
  // = 2.75, 4, 5.25: texels 2, 4, 5.
  q.ddx[0] = 5.0 / 8;
  q.ddy[1] = 2;
  const RefResult r = ref_sample(powers(false), s, q);
  EXPECT_DOUBLE_EQ(r.value[0], (4.0 + 16 + 32) / 3);
  EXPECT_TRUE(r.near_boundary);  // the middle probe sits on a texel edge
  // An exactly isotropic footprint is one probe, flagged: eta = 1 is where
  // the count changes.
  q.ddx[0] = 2.0 / 8;
  const RefResult one = ref_sample(powers(false), s, q);
  EXPECT_DOUBLE_EQ(one.value[0], 16);
  EXPECT_TRUE(one.near_boundary);
}

// ---- Gather and fetch -----------------------------------------------------

TEST(ReferenceGather, ReturnsVulkansOrder) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, 2, 2, 1, 1);
  ref_store_texel(tex, 0, 0, 0, 0, {1, 10, 0, 0});
  ref_store_texel(tex, 0, 0, 1, 0, {2, 20, 0, 0});
  ref_store_texel(tex, 0, 0, 0, 1, {3, 30, 0, 0});
  ref_store_texel(tex, 0, 0, 1, 1, {4, 40, 0, 0});
  SamplerDesc s;
  RefQuery q;
  q.op = RefOp::kGather;
  q.coord[0] = q.coord[1] = 0.4;  // footprint (0, 0) .. (1, 1)
  expect_rgba(ref_sample(tex, s, q).value, {3, 4, 2, 1});  // (i0, j1), (i1, j1), (i1, j0), (i0, j0)
  q.component = 1;
  expect_rgba(ref_sample(tex, s, q).value, {30, 40, 20, 10});
  // With repeat, u = v = 0 has i0 = j0 = -1, which wrap to 1.
  q.coord[0] = q.coord[1] = 0.0;
  q.component = 0;
  const RefResult wrapped = ref_sample(tex, s, q);
  expect_rgba(wrapped.value, {2, 1, 3, 4});
}

TEST(ReferenceFetch, OutsideTheTextureIsZero) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, 3, 2, 2, 2);
  ref_store_texel(tex, 1, 1, 0, 0, {5, 6, 7, 8});
  SamplerDesc s;
  RefQuery q;
  q.op = RefOp::kFetch;
  q.level = 1;
  q.icoord[2] = 1;
  expect_rgba(ref_sample(tex, s, q).value, {5, 6, 7, 8});
  // x, y, layer, level: each one step outside level 1 (1 x 1) of layer 1,
  // where clamping instead would read the texel above.
  const int32_t outside[][4] = {{1, 0, 1, 1}, {0, 1, 1, 1}, {-1, 0, 1, 1}, {0, -1, 1, 1},
                                {0, 0, 2, 1}, {0, 0, 1, 2}, {0, 0, 1, -1}};
  for (const auto& o : outside) {
    q.icoord[0] = o[0];
    q.icoord[1] = o[1];
    q.icoord[2] = o[2];
    q.level = o[3];
    expect_rgba(ref_sample(tex, s, q).value, {0, 0, 0, 0});
  }
}

// ---- Arrays and cubes -----------------------------------------------------

TEST(ReferenceArray, LayerRoundsHalfToEvenAndClamps) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kRGBA32_FLOAT, 1, 1, 4, 1);
  for (uint32_t l = 0; l < 4; ++l) ref_store_texel(tex, 0, l, 0, 0, {double(l), 0, 0, 1});
  SamplerDesc s;
  RefQuery q;
  q.op = RefOp::kLod;
  q.coord[0] = q.coord[1] = 0.5;
  const double layers[][2] = {{0.4, 0}, {0.5, 0}, {1.5, 2}, {2.5, 2}, {2.6, 3}, {-3, 0}, {9, 3}};
  for (const auto& l : layers) {
    q.coord[2] = l[0];
    EXPECT_EQ(ref_sample(tex, s, q).value[0], l[1]) << "layer coordinate " << l[0];
  }
  q.coord[2] = 1.5;
  EXPECT_TRUE(ref_sample(tex, s, q).near_boundary);
  q.coord[2] = 1.2;
  EXPECT_FALSE(ref_sample(tex, s, q).near_boundary);
}

TEST(ReferenceCube, FacesAndTexelsFollowTheTable) {
  // Texel (i, j) of face f is 100 f + 10 j + i.
  RefTexture tex = ref_make_texture(TextureType::kCube, Format::kRGBA32_FLOAT, 4, 4, 6, 1);
  for (uint32_t f = 0; f < 6; ++f) {
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) ref_store_texel(tex, 0, f, i, j, {100.0 * f + 10 * j + i, 0, 0, 1});
    }
  }
  SamplerDesc s;
  s.mag_filter = Filter::kNearest;
  RefQuery q;
  q.op = RefOp::kLod;
  auto at = [&](double x, double y, double z) {
    q.coord[0] = x;
    q.coord[1] = y;
    q.coord[2] = z;
    return ref_sample(tex, s, q).value[0];
  };
  // +X: s from -z, t from -y. (1, -0.9, -0.9): s = t = 0.95, texel (3, 3).
  EXPECT_EQ(at(1, -0.9, -0.9), 33);
  EXPECT_EQ(at(-1, -0.9, -0.9), 100 + 30 + 0);  // -X: s from +z
  EXPECT_EQ(at(0.9, 1, 0.9), 200 + 30 + 3);     // +Y: s from x, t from z
  EXPECT_EQ(at(0.9, -1, 0.9), 300 + 0 + 3);     // -Y: t from -z
  EXPECT_EQ(at(0.9, -0.9, 1), 400 + 30 + 3);    // +Z: s from x, t from -y
  EXPECT_EQ(at(0.9, -0.9, -1), 500 + 30 + 0);   // -Z: s from -x
  // LINEAR across +X's right edge (s = 1) into -Z's left column: at t's
  // texel-row centre, half of +X (3, 1) and half of -Z (0, 1).
  s.mag_filter = Filter::kLinear;
  EXPECT_DOUBLE_EQ(at(1, 0.25, -1), 0.5 * (13 + 510));
}

TEST(ReferenceCube, DerivativesUseTheQuotientRule) {
  RefTexture tex = ref_make_texture(TextureType::kCube, Format::kRGBA32_FLOAT, 16, 16, 6, 0);
  for (uint32_t d = 0; d < tex.levels; ++d) {
    for (uint32_t f = 0; f < 6; ++f) {
      for (uint32_t y = 0; y < mip_extent(16, d); ++y) {
        for (uint32_t x = 0; x < mip_extent(16, d); ++x) {
          ref_store_texel(tex, d, f, int32_t(x), int32_t(y), {double(d), 0, 0, 1});
        }
      }
    }
  }
  SamplerDesc s;
  RefQuery q;
  q.coord[0] = 1;  // the +X face centre, |ma| = 1
  // dz = 0.25 moves sc = -z by 0.25, s by 0.125: two texels of 16, lambda 1.
  q.ddx[2] = 0.25;
  q.ddy[1] = 0.25;
  EXPECT_DOUBLE_EQ(ref_sample(tex, s, q).value[0], 1);
  // Twice as far out, the same change of direction moves s half as much.
  q.coord[0] = 2;
  EXPECT_DOUBLE_EQ(ref_sample(tex, s, q).value[0], 0);
}

// ---- Flags and bad input --------------------------------------------------

TEST(ReferenceFlags, DecisionsNearTheirBoundariesAreFlagged) {
  RefTexture tex = ref_make_texture(TextureType::k2D, Format::kD32_FLOAT, 4, 4, 1, 1);
  ref_store_texel(tex, 0, 0, 1, 1, {0.5, 0, 0, 1});
  SamplerDesc s;
  s.mag_filter = Filter::kNearest;
  RefQuery q;
  q.op = RefOp::kLod;
  q.lod = -1;  // clear of the mag/min switch
  q.coord[0] = q.coord[1] = 0.375;  // texel (1, 1)'s centre
  EXPECT_FALSE(ref_sample(tex, s, q).near_boundary);
  q.coord[0] = 0.25 + 1e-6;  // on the edge between texels 0 and 1
  EXPECT_TRUE(ref_sample(tex, s, q).near_boundary);
  q.coord[0] = 0.375;
  s.compare_enable = q.compare = true;
  q.reference = 0.5 + 1e-6;
  EXPECT_TRUE(ref_sample(tex, s, q).near_boundary);
  q.reference = 0.6;
  EXPECT_FALSE(ref_sample(tex, s, q).near_boundary);

  RefTexture cube = ref_make_texture(TextureType::kCube, Format::kRGBA8_UNORM, 2, 2, 6, 1);
  RefQuery c;
  c.op = RefOp::kLod;
  c.coord[0] = 1;
  c.coord[1] = 1 - 1e-6;
  EXPECT_TRUE(ref_sample(cube, SamplerDesc{}, c).near_boundary);
}

TEST(ReferenceFlags, NonFiniteInputIsFlaggedNotFatal) {
  const RefTexture tex = level_valued();
  RefTexture cube = ref_make_texture(TextureType::kCube, Format::kRGBA8_UNORM, 2, 2, 6, 0);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(), 1e300};
  for (double b : bad) {
    for (RefOp op : {RefOp::kGrad, RefOp::kLod, RefOp::kBias, RefOp::kGather}) {
      for (int field = 0; field < 4; ++field) {
        RefQuery q;
        q.op = op;
        q.coord[0] = 0.5;
        q.coord[1] = 0.3;
        q.coord[2] = 0.2;
        q.ddx[0] = q.ddy[1] = 0.01;
        (field == 0 ? q.coord[0] : field == 1 ? q.ddx[0] : field == 2 ? q.lod : q.coord[2]) = b;
        // Which inputs matter: derivatives for kGrad and kBias (1e300 of
        // them overflows rho), the LOD for kLod and kBias (1e300 just
        // clamps), the layer coordinate not at all on a one-layer 2D texture.
        // A 1e300 u is beyond any texel; a 1e300 cube direction is fine.
        const bool finite = std::isfinite(b);
        const bool derivatives = op == RefOp::kGrad || op == RefOp::kBias;
        const bool lod = op == RefOp::kLod || op == RefOp::kBias;
        const bool flag_2d = field == 0 || (field == 1 && derivatives) || (field == 2 && lod && !finite);
        const bool flag_cube = (field == 0 && !finite) || (field == 1 && derivatives) ||
                               (field == 2 && lod && !finite) || (field == 3 && !finite);
        const std::string what = "op " + std::to_string(int(op)) + " field " + std::to_string(field) +
                                 " value " + std::to_string(b);
        if (flag_2d) {
          EXPECT_TRUE(ref_sample(tex, SamplerDesc{}, q).near_boundary) << what;
        }
        if (flag_cube) {
          EXPECT_TRUE(ref_sample(cube, SamplerDesc{}, q).near_boundary) << "cube " << what;
        }
      }
    }
  }
  RefQuery zero;  // a cube direction of zero has no face
  zero.op = RefOp::kLod;
  EXPECT_TRUE(ref_sample(cube, SamplerDesc{}, zero).near_boundary);
}

// Random queries of every kind on random 2D arrays and cubes: none fails
// an assertion, and each filtered value is a weighted mean of texels (and
// the border), so it lies within their range.
TEST(ReferenceFuzz, RandomQueriesStayWithinTheTexels) {
  const uint64_t seed = kSeed + 1;
  Rng rng(seed);
  for (int round = 0; round < 40; ++round) {
    const bool cube = round % 2 == 1;
    const uint32_t w = uint32_t(rng.range(1, 9)), h = cube ? w : uint32_t(rng.range(1, 9));
    RefTexture tex = ref_make_texture(cube ? TextureType::kCube : TextureType::k2D, Format::kRGBA32_FLOAT, w, h,
                                      cube ? 6 : uint32_t(rng.range(1, 3)), 0);
    for (uint32_t d = 0; d < tex.levels; ++d) {
      for (uint32_t l = 0; l < tex.layers; ++l) {
        for (uint32_t y = 0; y < mip_extent(h, d); ++y) {
          for (uint32_t x = 0; x < mip_extent(w, d); ++x) {
            ref_store_texel(tex, d, l, int32_t(x), int32_t(y),
                            {rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)});
          }
        }
      }
    }
    for (int n = 0; n < 500; ++n) {
      SamplerDesc s;
      s.mag_filter = rng.coin() ? Filter::kLinear : Filter::kNearest;
      s.min_filter = rng.coin() ? Filter::kLinear : Filter::kNearest;
      s.mipmap_mode = MipmapMode(rng.range(0, 2));
      s.address_u = AddressMode(rng.range(0, 4));
      s.address_v = AddressMode(rng.range(0, 4));
      s.border_color = {float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), 1.0f};
      s.lod_bias = float(rng.uniform(-2, 2));
      s.max_anisotropy = rng.coin() ? 1.0f : float(rng.range(2, 16));
      RefQuery q;
      q.op = RefOp(rng.range(0, 3));
      for (int c = 0; c < 3; ++c) {
        q.coord[c] = rng.uniform(-3, 3);
        q.ddx[c] = rng.uniform(-1, 1) * std::pow(2.0, rng.uniform(-8, 2));
        q.ddy[c] = rng.uniform(-1, 1) * std::pow(2.0, rng.uniform(-8, 2));
      }
      q.lod = rng.uniform(-3, 6);
      q.component = rng.range(0, 3);
      const RefResult r = ref_sample(tex, s, q);
      for (size_t c = 0; c < 4; ++c) {
        EXPECT_TRUE(r.value[c] >= -1e-12 && r.value[c] <= 1 + 1e-12)
            << "seed " << seed << " round " << round << " query " << n << " channel " << c << ": " << r.value[c];
      }
    }
  }
}

}  // namespace
}  // namespace tessera::test
