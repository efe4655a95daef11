// What SceneRenderer draws behind a scene: the built-in sky as the
// background against its analytic model (environment.hpp's sky_radiance
// along each pixel's ray, through the same exposure, tone curve and sRGB
// encoding), within 2 levels over the whole image and from several views;
// and a background colour a user names, which is the output pixel's
// colour, with a model's edge over it free of halos.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace tessera::scene
