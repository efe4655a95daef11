// What SceneRenderer draws behind a scene: the built-in sky as the
// background against its analytic model (environment.hpp's sky_radiance
// along each pixel's ray, through the same exposure, tone curve and sRGB
// encoding), within 2 levels over the whole image and from several views;
// and a background colour a user names, which is the output pixel's
// colour, with a model's edge over it free of halos (tests/assets' Box).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "tessera/detail/srgb_tables.hpp"
#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/post.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::scene {
namespace {

// sRGB's encoding (IEC 61966-2-1) of a display-referred value, as a byte.
int srgb_byte(double l) {
  l = std::clamp(l, 0.0, 1.0);
  const double e = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
  return int(std::lround(255.0 * e));
}

// A scene with nothing in it: every pixel is background.
Model empty_model() {
  Model m;
  m.path = "empty";
  m.format = "test";
  m.scenes.push_back({});
  return m;
}

struct SkyView {
  float yaw, pitch;
};
void PrintTo(const SkyView& v, std::ostream* os) { *os << "yaw " << v.yaw << " pitch " << v.pitch; }

class SkyBackground : public ::testing::TestWithParam<SkyView> {};

// Every pixel of the sky against sky_radiance along the ray through the
// pixel's centre: the largest difference of a channel, in 8-bit levels,
// at most 2 (the half-float target and float rays round within 1).
TEST_P(SkyBackground, MatchesTheAnalyticSkyWithinTwoLevels) {
  constexpr uint32_t kW = 320, kH = 180;
  const Model model = empty_model();
  auto device = Device::create({.threads = 2});
  ASSERT_TRUE(device);
  auto r = SceneRenderer::create(*device, model, {.width = kW, .height = kH, .environment_background = true});
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(r->render({.yaw = GetParam().yaw, .pitch = GetParam().pitch}));
  const Image img = r->image().value();
  const CameraState& cam = r->camera();
  Mat4f inv;
  ASSERT_TRUE(invert(cam.proj * cam.view, &inv));
  int worst = 0;
  uint32_t worst_x = 0, worst_y = 0, over = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const float nx = (float(x) + 0.5f) / float(kW) * 2.0f - 1.0f;
      const float ny = 1.0f - (float(y) + 0.5f) / float(kH) * 2.0f;
      const Vec4f p = inv * Vec4f{nx, ny, 1.0f, 1.0f};
      const Vec3f dir{p.x - cam.eye.x * p.w, p.y - cam.eye.y * p.w, p.z - cam.eye.z * p.w};
      const Vec3f want = post::tone_map_reference(sky_radiance(SkyDesc{}, dir), {});
      const uint8_t* got = img.row(y) + 4 * x;
      const int w[3] = {srgb_byte(want.x), srgb_byte(want.y), srgb_byte(want.z)};
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(got[c]) - w[c]));
      over += d > 2;
      if (d > worst) worst = d, worst_x = x, worst_y = y;
    }
  EXPECT_LE(worst, 2) << "at pixel (" << worst_x << ", " << worst_y << "); " << over << " of " << kW * kH
                      << " pixels over 2";
}

INSTANTIATE_TEST_SUITE_P(Views, SkyBackground,
                         ::testing::Values(SkyView{0, 15}, SkyView{0, 0}, SkyView{90, 5}, SkyView{45, 40},
                                           SkyView{180, -10}, SkyView{-135, -60}, SkyView{30, 85}));


// ---- A background colour a user names -------------------------------------

const std::string kBox = TESSERA_TEST_ASSETS_DIR "/gltf/Box/glTF-Binary/Box.glb";
const float kGrey = tessera::detail::kSrgbDecode[128];  // #808080, as `tessera render` parses it

Result<Image> render_box(const RenderOptions& options, const FrameOptions& frame = {}) {
  auto model = load_scene(kBox);
  if (!model) return model.error();
  auto device = Device::create({.threads = 2});
  if (!device) return device.error();
  auto r = SceneRenderer::create(*device, *model, options);
  if (!r) return r.error();
  if (Status s = r->render(frame); !s) return s.error();
  return r->image();
}

// #808080 is (128, 128, 128) in every pixel the scene leaves, whatever the
// tone curve, exposure, shading or sample count: a display colour, not
// radiance through the curve (it was (104, 104, 104) under ACES).
TEST(NamedBackground, IsTheOutputPixelsColour) {
  struct Case {
    const char* what;
    RenderOptions o;
  };
  const RenderOptions base{.width = 96, .height = 72, .background = {kGrey, kGrey, kGrey, 1}};
  RenderOptions bright = base, reinhard = base, unlit = base, msaa = base;
  bright.exposure = 4.0f;
  reinhard.tone_map = post::ToneMap::kReinhard;
  unlit.shading = Shading::kUnlit;
  msaa.samples = 4;
  for (const Case& c : {Case{"aces", base}, Case{"exposure 2 EV", bright}, Case{"reinhard", reinhard},
                        Case{"unlit", unlit}, Case{"msaa 4", msaa}}) {
    auto img = render_box(c.o);
    ASSERT_TRUE(img.ok()) << c.what << ": " << img.error().message;
    size_t grey = 0;
    for (uint32_t y = 0; y < img->height; ++y)
      for (uint32_t x = 0; x < img->width; ++x) {
        const uint8_t* p = img->row(y) + 4 * x;
        grey += p[0] == 128 && p[1] == 128 && p[2] == 128 && p[3] == 255;
      }
    // The corners are background; so is the most of the image the cube
    // leaves.
    for (uint32_t corner : {0u, img->width - 1})
      for (uint32_t row : {0u, img->height - 1}) {
        const uint8_t* p = img->row(row) + 4 * corner;
        EXPECT_TRUE(p[0] == 128 && p[1] == 128 && p[2] == 128 && p[3] == 255)
            << c.what << ": corner (" << corner << ", " << row << ") is " << int(p[0]) << ", " << int(p[1]) << ", "
            << int(p[2]) << ", " << int(p[3]);
      }
    EXPECT_GT(grey, size_t(96 * 72 / 3)) << c.what;
  }
  // A transparent background leaves alpha 0 there, and the cube opaque.
  RenderOptions clear = base;
  clear.background = {0, 0, 0, 0};
  auto img = render_box(clear);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->row(0)[3], 0);
  EXPECT_EQ(img->row(36)[4 * 48 + 3], 255);
  // Outside 0..1 it is not a display colour.
  auto bad = render_box({.width = 8, .height = 8, .background = {0, 1.5f, 0, 1}});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("background"), std::string::npos) << bad.error().message;
}

// Across a silhouette with MSAA, each channel moves monotonically from the
// background's value to the model's: partly covered pixels lie between the
// two, never brighter or darker than both (no halo). The default view's
// slanted sides cross pixels at every coverage; flat shading gives the
// face one colour a triangle.
TEST(NamedBackground, AnEdgeOverItHasAMonotonicProfile) {
  for (uint32_t samples : {4u, 8u}) {
    for (const std::array<float, 4>& bg :
         {std::array<float, 4>{kGrey, kGrey, kGrey, 1}, std::array<float, 4>{1, 1, 1, 1}}) {
      constexpr uint32_t kW = 160, kH = 120;
      auto img = render_box({.width = kW, .height = kH, .samples = samples, .shading = Shading::kFlat,
                             .background = bg});
      ASSERT_TRUE(img.ok()) << img.error().message;
      const uint8_t* back = img->row(0);
      // The middle half of the box's rows: there the three pixels inside
      // the edge lie on its front face, while near its top they reach the
      // top face, a colour of its own.
      uint32_t top = kH, bottom = 0;
      for (uint32_t y = 0; y < kH; ++y) {
        const uint8_t* row = img->row(y);
        for (uint32_t x = 0; x < kW; ++x) {
          if (!std::equal(row + 4 * x, row + 4 * x + 3, back)) {
            top = std::min(top, y), bottom = std::max(bottom, y);
            break;
          }
        }
      }
      ASSERT_LT(top + 8, bottom) << "the box should cover many rows";
      const uint32_t quarter = (bottom - top) / 4;
      uint32_t rows = 0;
      for (uint32_t y = top + quarter; y < bottom - quarter; ++y) {
        const uint8_t* row = img->row(y);
        uint32_t edge = 0;  // the first pixel that is not background
        while (edge < kW / 2 && std::equal(row + 4 * edge, row + 4 * edge + 3, back)) ++edge;
        if (edge == 0 || edge + 4 >= kW / 2) continue;
        ++rows;
        const uint8_t* inside = row + 4 * (edge + 3);
        for (int c = 0; c < 3; ++c) {
          const int from = back[c], to = inside[c];
          int last = from;
          for (uint32_t x = edge - 1; x <= edge + 3; ++x) {
            const int v = row[4 * x + c];
            const bool between = v >= std::min(from, to) && v <= std::max(from, to);
            const bool onward = to >= from ? v >= last : v <= last;
            EXPECT_TRUE(between && onward) << samples << " samples, row " << y << " pixel " << x << " channel " << c
                                           << ": " << v << " after " << last << ", from " << from << " to " << to;
            last = v;
          }
        }
      }
      EXPECT_GT(rows, quarter) << "the left edge should cross most rows";
    }
  }
}

}  // namespace
}  // namespace tessera::scene
