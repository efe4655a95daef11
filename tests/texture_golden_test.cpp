// The landscape_* benchmark scenes (docs/benchmarks.md) at 320 x 180
// (same camera, 16:9, near 0.1, far 3000): the crate floor to the horizon
// through each of the four filters. Each image is checked against what its filter must give,
// then against tests/golden/landscape_FILTER.png (max channel difference 1,
// no pixel over), and all four are scored against a ground truth made by
// the renderer itself: the floor rendered kSupersample times larger through
// level 0 bilinear and box-averaged in double, as bench/gt_landscape.png
// is defined. Anisotropic filtering must come closest to it far away,
// where the filters differ most.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "bench_shaders.hpp"
#include "crate.hpp"
#include "support/image_compare.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kWidth = 320, kHeight = 180;
// 8 x 8 samples a pixel: the 2560 x 1440 ground truth renders in about
// 0.3 s in release. Its regular grid aliases against the planks near the
// horizon: against bench/gt_landscape.png box-averaged 6 x 6 to this
// size it is 58 dB near but only 40 dB in the far band, so it understates
// the best filter's far PSNR (aniso16: 38 dB here, 42.5 dB against the
// exact one). 16 x 16 costs five times as long and gains 0.2 dB there, so
// the asserted gaps (3 dB against 6 measured) carry the margin instead.
constexpr uint32_t kSupersample = 8;

// Rendering is deterministic, so goldens match exactly today; 1/255 leaves
// room for a legitimate change in how a colour rounds, and no more.
constexpr Tolerance kGoldenTol{.max_channel_diff = 1, .max_share_over = 0.0};

struct Filtering {
  const char* scene;  // the benchmark scene's name, and the golden's
  Filter filter;
  MipmapMode mips;
  float anisotropy;
};

constexpr Filtering kNearest{"landscape_nearest", Filter::kNearest, MipmapMode::kNone, 1.0f};
constexpr Filtering kBilinear{"landscape_bilinear", Filter::kLinear, MipmapMode::kNone, 1.0f};
constexpr Filtering kTrilinear{"landscape_trilinear", Filter::kLinear, MipmapMode::kLinear, 1.0f};
constexpr Filtering kAniso16{"landscape_aniso16", Filter::kLinear, MipmapMode::kLinear, 16.0f};
constexpr std::array<Filtering, 4> kFilterings{kNearest, kBilinear, kTrilinear, kAniso16};

// Names a parameter in GoogleTest's messages instead of dumping its bytes.
void PrintTo(const Filtering& f, std::ostream* os) { *os << f.scene; }

// TexturedColor's attributes: position, colour (white, so the fragment is
// the texel), uv.
struct TexVertex {
  float x, y, z;
  float r, g, b, a;
  float u, v;
};

// The floor y = 0, x in [-1000, 1000], z in [-2000, 10], uv = (x / 2, z / 2),
// as the benchmark's two triangles. It passes behind the camera, so the near
// plane clips it.
constexpr std::array<TexVertex, 4> kFloor{{
    {-1000, 0, 10, 1, 1, 1, 1, -500, 5},
    {1000, 0, 10, 1, 1, 1, 1, 500, 5},
    {1000, 0, -2000, 1, 1, 1, 1, 500, -1000},
    {-1000, 0, -2000, 1, 1, 1, 1, -500, -1000},
}};
constexpr std::array<uint32_t, 6> kFloorIndices{0, 1, 2, 0, 2, 3};

// The crate, with its full chain from generate_mipmaps when `mipmaps`.
Result<Texture> make_crate(Device& device, bool mipmaps) {
  const glref::TextureLevel crate = glref::make_crate();
  auto t = device.create_texture({.width = uint32_t(crate.width), .height = uint32_t(crate.height),
                                  .format = Format::kRGBA8_UNORM, .mip_levels = mipmaps ? 0u : 1u});
  if (!t) return t.error();
  const TextureRegion level0{.width = uint32_t(crate.width), .height = uint32_t(crate.height)};
  if (Status s = device.write_texture(*t, level0, std::as_bytes(std::span(crate.rgba))); !s) return s.error();
  if (mipmaps)
    if (Status s = device.generate_mipmaps(*t); !s) return s.error();
  return *t;
}

// The floor through `f` on a width x height RGBA8 target with D32F depth;
// fails the calling test and returns an empty image on any device error.
Image render_landscape(Device& device, const Filtering& f, uint32_t width, uint32_t height) {
  auto fail = [](const Error& e) {
    ADD_FAILURE() << e.message;
    return Image{};
  };
  auto color = device.create_texture({.width = width, .height = height, .format = Format::kRGBA8_UNORM});
  if (!color) return fail(color.error());
  auto depth = device.create_texture({.width = width, .height = height, .format = Format::kD32_FLOAT});
  if (!depth) return fail(depth.error());
  auto crate = make_crate(device, f.mips != MipmapMode::kNone);
  if (!crate) return fail(crate.error());
  auto sampler = device.create_sampler(
      {.mag_filter = f.filter, .min_filter = f.filter, .mipmap_mode = f.mips, .max_anisotropy = f.anisotropy});
  if (!sampler) return fail(sampler.error());
  auto vb = device.create_buffer({std::as_bytes(std::span(kFloor))});
  if (!vb) return fail(vb.error());
  auto ib = device.create_buffer({std::as_bytes(std::span(kFloorIndices))});
  if (!ib) return fail(ib.error());
  PipelineDesc pd;
  pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  auto pipe = device.create_pipeline(bench::TexturedColor_program(), pd);
  if (!pipe) return fail(pipe.error());

  const bench::BenchUniforms uniforms{.mvp = bench::landscape_mvp()};
  PassDesc pass;
  pass.color[0] = {.texture = *color, .clear = true, .clear_color = {0, 0, 0, 1}};
  pass.depth = {.texture = *depth, .clear = true, .clear_depth = 1.0f};
  if (Status s = device.begin_pass(pass); !s) return fail(s.error());
  DrawDesc d;
  d.vertex_buffers[0] = {*vb, 0};
  d.index_buffer = *ib;
  d.index_type = IndexType::kUint32;
  d.count = uint32_t(kFloorIndices.size());
  d.uniforms = as_bytes(uniforms);
  d.textures[0] = *crate;
  d.samplers[0] = *sampler;
  if (Status s = device.draw(*pipe, d); !s) return fail(s.error());
  if (Status s = device.end_pass(); !s) return fail(s.error());
  auto image = device.read_image(*color);
  if (!image) return fail(image.error());
  for (Texture t : {*color, *depth, *crate}) (void)device.destroy(t);
  (void)device.destroy(*sampler);
  (void)device.destroy(*vb);
  (void)device.destroy(*ib);
  (void)device.destroy(*pipe);
  return *image;
}

const uint8_t* pixel(const Image& img, uint32_t x, uint32_t y) {
  return img.pixels.data() + (size_t(y) * img.width + x) * img.channels;
}

// bench/landscape_bands.py's horizon: the PNG row holding the horizon of a camera
// pitched 12 degrees down with fovy 60, floor(H/2 (1 - tan 12 / tan 30));
// 56 of 180 rows. The rows of the band [first, end) it bounds.
uint32_t horizon_row(uint32_t height) {
  const double ndc_y = std::tan(12.0 * std::numbers::pi / 180.0) / std::tan(30.0 * std::numbers::pi / 180.0);
  return uint32_t(std::floor(double(height) / 2.0 * (1.0 - ndc_y)));
}

struct Band {
  const char* name;
  uint32_t first, end;
};

// bench/landscape_bands.py's bands: whole, near (the lower half) and far (the horizon
// down to the middle).
std::array<Band, 3> bands(uint32_t height) {
  return {{{"whole", 0, height}, {"near", height / 2, height}, {"far", horizon_row(height), height / 2}}};
}

// The ground truth: per pixel of the small image, RGB in 0..255 as doubles.
struct Truth {
  uint32_t width = 0, height = 0;
  std::vector<double> rgb;
};

// Each k x k block of `big` averaged into one pixel.
Truth box_downsample(const Image& big, uint32_t k) {
  Truth t{.width = big.width / k, .height = big.height / k, .rgb = {}};
  t.rgb.assign(size_t(t.width) * t.height * 3, 0.0);
  for (uint32_t y = 0; y < big.height; ++y)
    for (uint32_t x = 0; x < big.width; ++x)
      for (int c = 0; c < 3; ++c)
        t.rgb[(size_t(y / k) * t.width + x / k) * 3 + size_t(c)] += double(pixel(big, x, y)[c]);
  for (double& v : t.rgb) v /= double(k) * double(k);
  return t;
}

// 10 log10(255^2 / MSE) over R, G and B of rows [first, end), as
// bench/landscape_bands.py computes it (against a ground truth kept in double).
double psnr(const Image& img, const Truth& truth, const Band& band) {
  double sse = 0.0;
  for (uint32_t y = band.first; y < band.end; ++y)
    for (uint32_t x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(pixel(img, x, y)[c]) - truth.rgb[(size_t(y) * truth.width + x) * 3 + size_t(c)];
        sse += d * d;
      }
  const double samples = 3.0 * img.width * (band.end - band.first);
  return sse == 0.0 ? INFINITY : 10.0 * std::log10(255.0 * 255.0 * samples / sse);
}

// generate_mipmaps gives the benchmark's crate chain, level by level, so the
// trilinear and anisotropic goldens record filtering of the specified
// texels.
TEST(TextureGolden, CrateChainIsTheSpecifiedOne) {
  auto device = Device::create();
  ASSERT_TRUE(device.ok()) << device.error().message;
  auto crate = make_crate(*device, true);
  ASSERT_TRUE(crate.ok()) << crate.error().message;
  const std::vector<glref::TextureLevel> chain = glref::make_crate_mip_chain();
  ASSERT_EQ(chain.size(), full_mip_count(256, 256));
  for (uint32_t level = 0; level < chain.size(); ++level) {
    SCOPED_TRACE("level " + std::to_string(level));
    const glref::TextureLevel& want = chain[level];
    std::vector<std::byte> got(want.rgba.size());
    const TextureRegion region{.level = level, .width = uint32_t(want.width), .height = uint32_t(want.height)};
    ASSERT_TRUE(device->read_texture(*crate, region, got).ok());
    EXPECT_EQ(std::memcmp(got.data(), want.rgba.data(), got.size()), 0);
  }
}

// Above the horizon only the clear colour; from two rows below it every
// pixel is floor (opaque, not black: no crate texel is). The horizon row and
// the one under it are left out, where the floor's last far-away triangle
// edge may or may not cover a pixel centre.
void expect_floor_and_sky(const Image& img) {
  const uint32_t horizon = horizon_row(img.height);
  size_t bad_sky = 0, bad_floor = 0;
  for (uint32_t y = 0; y < img.height; ++y) {
    for (uint32_t x = 0; x < img.width; ++x) {
      const uint8_t* p = pixel(img, x, y);
      const bool black = p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 255;
      if (y < horizon && !black) ++bad_sky;
      if (y > horizon + 1 && (black || p[3] != 255)) ++bad_floor;
    }
  }
  EXPECT_EQ(bad_sky, 0u) << "pixels drawn above the horizon row " << horizon;
  EXPECT_EQ(bad_floor, 0u) << "floor pixels missing below the horizon row " << horizon;
}

// Each filter's image first meets what the filter must give, then the
// golden. The goldens are written with TESSERA_UPDATE_GOLDENS=1, and only
// when those checks pass.
class LandscapeGolden : public ::testing::TestWithParam<Filtering> {};

TEST_P(LandscapeGolden, MatchesGolden) {
  const Filtering& f = GetParam();
  auto device = Device::create();
  ASSERT_TRUE(device.ok()) << device.error().message;
  const Image img = render_landscape(*device, f, kWidth, kHeight);
  ASSERT_EQ(img.width, kWidth);
  ASSERT_EQ(img.channels, 4u);
  expect_floor_and_sky(img);

  // Level 0 holds every colour NEAREST can return; the other filters stay
  // within the range of the crate's channels, since every filter here is a
  // weighted average of texels.
  const glref::TextureLevel crate = glref::make_crate();
  std::set<uint32_t> texels;
  std::array<uint8_t, 3> lo{255, 255, 255}, hi{0, 0, 0};
  for (size_t i = 0; i < crate.rgba.size(); i += 4) {
    texels.insert(uint32_t(crate.rgba[i]) | uint32_t(crate.rgba[i + 1]) << 8 | uint32_t(crate.rgba[i + 2]) << 16);
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], crate.rgba[i + size_t(c)]);
      hi[c] = std::max(hi[c], crate.rgba[i + size_t(c)]);
    }
  }
  size_t not_a_texel = 0, out_of_range = 0;
  for (uint32_t y = horizon_row(kHeight) + 2; y < kHeight; ++y) {
    for (uint32_t x = 0; x < kWidth; ++x) {
      const uint8_t* p = pixel(img, x, y);
      if (!texels.contains(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16)) ++not_a_texel;
      for (int c = 0; c < 3; ++c)
        if (p[c] < lo[c] || p[c] > hi[c]) ++out_of_range;
    }
  }
  if (f.filter == Filter::kNearest) {
    EXPECT_EQ(not_a_texel, 0u) << "NEAREST returned colours the crate lacks";
  }
  EXPECT_EQ(out_of_range, 0u) << "channels outside the crate's range";

  if (::testing::Test::HasFailure()) {
    ADD_FAILURE() << "golden '" << f.scene << "' neither compared nor written: the checks above failed";
    return;
  }
  EXPECT_TRUE(matches_golden(img, f.scene, kGoldenTol));
}

INSTANTIATE_TEST_SUITE_P(Filters, LandscapeGolden, ::testing::ValuesIn(kFilterings),
                         [](const auto& p) { return std::string(p.param.scene).substr(10); });

// Against the supersampled ground truth, far band: anisotropic filtering
// is at least 3 dB closer than trilinear (its footprint follows the
// floor's stretch instead of blurring across it), and trilinear beats both
// filters without mipmaps, which alias there. Every PSNR is printed.
TEST(TextureGolden, AnisotropicIsClosestToGroundTruthFarAway) {
  auto device = Device::create();
  ASSERT_TRUE(device.ok()) << device.error().message;
  const Image big = render_landscape(*device, kBilinear, kWidth * kSupersample, kHeight * kSupersample);
  ASSERT_EQ(big.width, kWidth * kSupersample);
  const Truth truth = box_downsample(big, kSupersample);

  std::array<std::array<double, 3>, kFilterings.size()> db{};
  std::printf("PSNR (dB) against %ux supersampled level-0 bilinear, %u x %u, horizon row %u\n",
              kSupersample, kWidth, kHeight, horizon_row(kHeight));
  std::printf("| scene | whole | near | far |\n|---|---|---|---|\n");
  for (size_t i = 0; i < kFilterings.size(); ++i) {
    const Image img = render_landscape(*device, kFilterings[i], kWidth, kHeight);
    ASSERT_EQ(img.width, kWidth);
    const auto b = bands(kHeight);
    for (size_t j = 0; j < b.size(); ++j) db[i][j] = psnr(img, truth, b[j]);
    std::printf("| %s | %.2f | %.2f | %.2f |\n", kFilterings[i].scene, db[i][0], db[i][1], db[i][2]);
  }
  constexpr size_t kFar = 2;
  const double nearest = db[0][kFar], bilinear = db[1][kFar], trilinear = db[2][kFar], aniso = db[3][kFar];
  EXPECT_GE(aniso, trilinear + 3.0) << "aniso16 far " << aniso << " dB, trilinear far " << trilinear << " dB";
  EXPECT_GT(trilinear, nearest) << "trilinear far " << trilinear << " dB, nearest far " << nearest << " dB";
  EXPECT_GT(trilinear, bilinear) << "trilinear far " << trilinear << " dB, bilinear far " << bilinear << " dB";
}

}  // namespace
}  // namespace tessera::test
