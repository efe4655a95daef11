// The viewer's input handling without a window (src/viewer/
// viewer_controls.hpp): keys and mouse events into the orbit camera and
// the live settings, checked against what SceneRenderer then frames (a
// pan moves the scene with the pointer, an orbit moves the eye the way the
// key says), the options it hands the renderer and the `tessera render`
// line it prints; and the overlay's text and where it draws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tessera/device.hpp"
#include "tessera/scene_render.hpp"
#include "viewer_controls.hpp"
#include "viewer_overlay.hpp"

namespace tessera::viewer {
namespace {

constexpr OrbitCamera kHome{.yaw = 0.0f, .pitch = 0.0f, .distance = 10.0f, .target = {1, 2, 3}};

InputEvent key(Key k, uint8_t mods = 0, bool repeat = false) {
  InputEvent e;
  e.type = InputEvent::Type::kKeyDown;
  e.key = k;
  e.modifiers = mods;
  e.repeat = repeat;
  return e;
}
InputEvent mouse(InputEvent::Type type, MouseButton b) {
  InputEvent e;
  e.type = type;
  e.button = b;
  return e;
}
InputEvent move(int32_t dx, int32_t dy, uint8_t buttons, uint8_t mods = 0) {
  InputEvent e;
  e.type = InputEvent::Type::kMouseMove;
  e.dx = dx, e.dy = dy;
  e.buttons = buttons;
  e.modifiers = mods;
  return e;
}
InputEvent wheel(int32_t clicks) {
  InputEvent e;
  e.type = InputEvent::Type::kWheel;
  e.dy = clicks;
  return e;
}

TEST(ViewerControls, ArrowKeysOrbitByTheirStepAndPitchStopsShortOfThePoles) {
  ViewerControls c(kHome, {});
  c.handle(key(Key::kRight));
  c.handle(key(Key::kRight));
  EXPECT_FLOAT_EQ(c.camera().yaw, 2 * kOrbitKeyDegrees);
  c.handle(key(Key::kLeft));
  EXPECT_FLOAT_EQ(c.camera().yaw, kOrbitKeyDegrees);
  c.handle(key(Key::kUp));
  EXPECT_FLOAT_EQ(c.camera().pitch, kOrbitKeyDegrees);
  for (int i = 0; i < 20; ++i) c.handle(key(Key::kUp));
  EXPECT_FLOAT_EQ(c.camera().pitch, 89.0f);
  for (int i = 0; i < 40; ++i) c.handle(key(Key::kDown));
  EXPECT_FLOAT_EQ(c.camera().pitch, -89.0f);
  // Orbiting leaves the distance and the target.
  EXPECT_FLOAT_EQ(c.camera().distance, kHome.distance);
  EXPECT_FLOAT_EQ(c.camera().target.y, kHome.target.y);
}

TEST(ViewerControls, YawWrapsIntoOneTurn) {
  ViewerControls c(kHome, {});
  for (int i = 0; i < 19; ++i) c.handle(key(Key::kRight));  // 190 degrees
  EXPECT_FLOAT_EQ(c.camera().yaw, -170.0f);
  for (int i = 0; i < 38; ++i) c.handle(key(Key::kLeft));
  EXPECT_FLOAT_EQ(c.camera().yaw, 170.0f);
  EXPECT_GE(c.camera().yaw, -180.0f);
  EXPECT_LT(c.camera().yaw, 180.0f);
}

TEST(ViewerControls, LeftDragOrbitsOnlyWhileAButtonIsDown) {
  ViewerControls c(kHome, {});
  const uint8_t left = button_bit(MouseButton::kLeft);
  c.handle(move(50, 0, left));  // no press seen: the pointer just passes
  EXPECT_FLOAT_EQ(c.camera().yaw, 0.0f);
  c.handle(mouse(InputEvent::Type::kMouseDown, MouseButton::kLeft));
  c.handle(move(25, 0, left));
  c.handle(move(0, 10, left));
  // Dragging right turns the scene right: the eye goes left.
  EXPECT_FLOAT_EQ(c.camera().yaw, -25 * kOrbitDragDegrees);
  EXPECT_FLOAT_EQ(c.camera().pitch, 10 * kOrbitDragDegrees);
  c.handle(mouse(InputEvent::Type::kMouseUp, MouseButton::kLeft));
  c.handle(move(25, 0, 0));
  EXPECT_FLOAT_EQ(c.camera().yaw, -25 * kOrbitDragDegrees);
}

TEST(ViewerControls, RightMiddleAndShiftDragPan) {
  ViewerSettings s;
  s.height = 500;
  // Scene units per pixel at the target: 2 d tan(22.5 deg) / height.
  const float per_pixel = float(2.0 * 10.0 * std::tan(22.5 * 3.14159265358979323846 / 180.0) / 500.0);
  struct Case {
    MouseButton button;
    uint8_t mods;
  };
  for (const Case& k : {Case{MouseButton::kRight, 0}, Case{MouseButton::kMiddle, 0},
                        Case{MouseButton::kLeft, kModShift}}) {
    ViewerControls c(kHome, s);
    c.handle(mouse(InputEvent::Type::kMouseDown, k.button));
    c.handle(move(20, -30, button_bit(k.button), k.mods));
    // Seen from +Z (yaw 0, pitch 0): right is +X, up +Y; the target moves
    // against the pointer so that the scene follows it.
    EXPECT_NEAR(c.camera().target.x, 1.0f - 20 * per_pixel, 1e-5f);
    EXPECT_NEAR(c.camera().target.y, 2.0f - 30 * per_pixel, 1e-5f);
    EXPECT_NEAR(c.camera().target.z, 3.0f, 1e-6f);
    EXPECT_FLOAT_EQ(c.camera().yaw, 0.0f);
  }
}

TEST(ViewerControls, WheelAndKeysZoomByTheirStepWithinLimits) {
  ViewerControls c(kHome, {});
  c.handle(wheel(2));
  EXPECT_NEAR(c.camera().distance, 10.0f * kZoomStep * kZoomStep, 1e-5f);
  c.handle(wheel(-2));
  EXPECT_NEAR(c.camera().distance, 10.0f, 1e-5f);
  for (Key k : {key_of('='), Key::kPageUp, Key::kKeypadPlus}) {
    ViewerControls z(kHome, {});
    z.handle(key(k));
    EXPECT_NEAR(z.camera().distance, 10.0f * kZoomStep, 1e-5f);
  }
  for (Key k : {key_of('-'), Key::kPageDown, Key::kKeypadMinus}) {
    ViewerControls z(kHome, {});
    z.handle(key(k));
    EXPECT_NEAR(z.camera().distance, 10.0f / kZoomStep, 1e-4f);
  }
  for (int i = 0; i < 1000; ++i) c.handle(wheel(10));
  EXPECT_GT(c.camera().distance, 0.0f);
  EXPECT_NEAR(c.camera().distance, 10.0f * 1e-6f, 1e-9f);
}

TEST(ViewerControls, ResetReturnsHomeIncludingTheFilesCamera) {
  OrbitCamera home = kHome;
  home.file_camera = 2;
  ViewerControls c(home, {});
  c.handle(key(Key::kRight));
  EXPECT_EQ(c.camera().file_camera, -1);  // moving leaves the file's camera for the orbit
  c.handle(key(Key::kUp, kModShift));
  c.handle(wheel(3));
  c.handle(key(key_of('r')));
  EXPECT_EQ(c.camera().file_camera, 2);
  EXPECT_FLOAT_EQ(c.camera().yaw, home.yaw);
  EXPECT_FLOAT_EQ(c.camera().distance, home.distance);
  EXPECT_FLOAT_EQ(c.camera().target.y, home.target.y);
  c.handle(key(Key::kLeft));
  c.handle(key(Key::kHome));
  EXPECT_FLOAT_EQ(c.camera().yaw, home.yaw);
}

TEST(ViewerControls, SettingKeysCycleAndToggle) {
  ViewerControls c(kHome, {});
  for (uint32_t i = 1; i <= kFilterNames.size(); ++i) {
    c.handle(key(key_of('f')));
    EXPECT_EQ(c.settings().filter, i % kFilterNames.size());
  }
  c.handle(key(key_of('f'), kModShift));
  EXPECT_EQ(c.settings().filter, kFilterNames.size() - 1);  // back from "file" to aniso16
  c.handle(key(key_of('s')));
  EXPECT_EQ(kShadingCycle[c.settings().shading], scene::Shading::kFlat);
  c.handle(key(key_of('s'), kModShift));
  c.handle(key(key_of('s'), kModShift));
  EXPECT_EQ(kShadingCycle[c.settings().shading], scene::Shading::kUnlit);
  for (uint32_t want : {2u, 4u, 8u, 1u}) {
    c.handle(key(key_of('m')));
    EXPECT_EQ(c.settings().samples, want);
  }
  c.handle(key(key_of('m'), kModShift));
  EXPECT_EQ(c.settings().samples, 8u);
  c.handle(key(key_of('w')));
  c.handle(key(key_of('a')));
  c.handle(key(key_of('h')));
  c.handle(key(Key::kSpace));
  EXPECT_TRUE(c.settings().wireframe);
  EXPECT_TRUE(c.settings().affine);
  EXPECT_FALSE(c.settings().overlay);
  EXPECT_TRUE(c.settings().paused);
  // A held key's repeats do not flip a switch back and forth.
  c.handle(key(key_of('w'), 0, true));
  c.handle(key(Key::kF1, 0, true));
  EXPECT_TRUE(c.settings().wireframe);
  EXPECT_FALSE(c.settings().overlay);
  c.handle(key(Key::kF1));
  EXPECT_TRUE(c.settings().overlay);
  // Setting keys leave the camera.
  EXPECT_FLOAT_EQ(c.camera().yaw, kHome.yaw);
}

TEST(ViewerControls, CommandsAndResize) {
  ViewerControls c(kHome, {});
  EXPECT_EQ(c.handle(key(key_of('p'))), ViewerCommand::kScreenshot);
  EXPECT_EQ(c.handle(key(Key::kF12)), ViewerCommand::kScreenshot);
  EXPECT_EQ(c.handle(key(key_of('p'), 0, true)), ViewerCommand::kNone);
  EXPECT_EQ(c.handle(key(key_of('q'))), ViewerCommand::kQuit);
  EXPECT_EQ(c.handle(key(Key::kEscape)), ViewerCommand::kQuit);
  InputEvent quit;
  quit.type = InputEvent::Type::kQuit;
  EXPECT_EQ(c.handle(quit), ViewerCommand::kQuit);
  EXPECT_EQ(c.handle(key(key_of('x'))), ViewerCommand::kNone);
  EXPECT_EQ(c.handle(key(Key::kUnknown)), ViewerCommand::kNone);
  InputEvent resize;
  resize.type = InputEvent::Type::kResize;
  resize.width = 800, resize.height = 0;
  c.handle(resize);
  EXPECT_EQ(c.settings().width, 800u);
  EXPECT_EQ(c.settings().height, 1u);
  resize.width = 100000, resize.height = 300;
  c.handle(resize);
  EXPECT_EQ(c.settings().width, 16384u);
  EXPECT_EQ(c.settings().height, 300u);
}

TEST(ViewerControls, RenderOptionsFollowTheSettings) {
  ViewerSettings s{.width = 320, .height = 200};
  ViewerControls c(kHome, s);
  const scene::Shading ladder[] = {scene::Shading::kFlat, scene::Shading::kPbr};
  scene::RenderOptions base;
  base.material_shading = ladder;
  base.exposure = 2.0f;
  scene::RenderOptions o = c.render_options(base);
  EXPECT_FALSE(o.override_filter);
  EXPECT_EQ(o.shading, scene::Shading::kDefault);
  EXPECT_EQ(o.material_shading.size(), 2u);  // the built-in ladder stays under "default"
  EXPECT_EQ(o.width, 320u);
  EXPECT_EQ(o.height, 200u);
  EXPECT_FLOAT_EQ(o.exposure, 2.0f);
  for (int i = 0; i < 7; ++i) c.handle(key(key_of('f')));  // aniso16
  for (int i = 0; i < 3; ++i) c.handle(key(key_of('s')));  // phong
  c.handle(key(key_of('m')));
  c.handle(key(key_of('m')));
  c.handle(key(key_of('w')));
  c.handle(key(key_of('a')));
  o = c.render_options(base);
  EXPECT_TRUE(o.override_filter);
  EXPECT_EQ(o.filter.max_anisotropy, 16.0f);
  EXPECT_EQ(o.filter.mipmap_mode, MipmapMode::kLinear);
  EXPECT_EQ(o.shading, scene::Shading::kPhong);
  EXPECT_TRUE(o.material_shading.empty());
  EXPECT_EQ(o.samples, 4u);
  EXPECT_TRUE(o.wireframe);
  EXPECT_TRUE(o.affine);
  c.handle(key(key_of('f')));  // file
  c.handle(key(key_of('f')));  // nearest
  o = c.render_options(base);
  EXPECT_EQ(o.filter.mag_filter, Filter::kNearest);
  EXPECT_EQ(o.filter.mipmap_mode, MipmapMode::kNone);
}

TEST(ViewerControls, RenderArgumentsReadBackToTheSameCamera) {
  ViewerControls c(kHome, {.width = 640, .height = 360});
  c.handle(key(Key::kRight));
  c.handle(wheel(1));
  c.handle(key(Key::kLeft, kModShift));
  c.handle(key(key_of('f')));
  c.handle(key(key_of('f')));
  c.handle(key(key_of('w')));
  const std::string line = c.render_arguments();
  float yaw = 0, pitch = 0, distance = 0, x = 0, y = 0, z = 0;
  char filter[32] = {};
  ASSERT_EQ(std::sscanf(line.c_str(), "--size 640x360 --orbit %g,%g,%g --target %g,%g,%g --filter %31s", &yaw,
                        &pitch, &distance, &x, &y, &z, filter),
            7)
      << line;
  EXPECT_EQ(yaw, c.camera().yaw);
  EXPECT_EQ(pitch, c.camera().pitch);
  EXPECT_EQ(distance, c.camera().distance);
  EXPECT_EQ(x, c.camera().target.x);
  EXPECT_EQ(y, c.camera().target.y);
  EXPECT_EQ(z, c.camera().target.z);
  EXPECT_STREQ(filter, "bilinear");
  EXPECT_NE(line.find(" --wireframe"), std::string::npos);
  EXPECT_EQ(line.find("--msaa"), std::string::npos);
  EXPECT_EQ(line.find("--affine"), std::string::npos);
  OrbitCamera on_file = kHome;
  on_file.file_camera = 1;
  EXPECT_EQ(ViewerControls(on_file, {}).render_arguments(), "--size 1280x720 --camera 1");
}

// The controls' camera through SceneRenderer::frame_camera: the eye where
// the orbit puts it, and a pan that keeps the point under the pointer.
class ViewerCamera : public ::testing::Test {
 protected:
  void SetUp() override {
    auto made = scene::builtin_scene();
    ASSERT_TRUE(made) << made.error().message;
    model_ = std::move(made->model);
    auto device = Device::create({.threads = 1});
    ASSERT_TRUE(device);
    device_.emplace(std::move(*device));
    auto r = scene::SceneRenderer::create(*device_, model_, {.width = 400, .height = 300, .sky = false});
    ASSERT_TRUE(r) << r.error().message;
    renderer_.emplace(std::move(*r));
  }
  // Where `p` lands in the window, in pixels from the top left.
  static Vec3f window_of(const scene::CameraState& cam, Vec3f p, float w, float h) {
    const Vec4f c = cam.proj * (cam.view * Vec4f{p.x, p.y, p.z, 1.0f});
    return {(c.x / c.w * 0.5f + 0.5f) * w, (0.5f - c.y / c.w * 0.5f) * h, c.z / c.w};
  }
  scene::Model model_;
  std::optional<Device> device_;
  std::optional<scene::SceneRenderer> renderer_;
};

TEST_F(ViewerCamera, OrbitPlacesTheEyeAndPanMovesTheSceneWithThePointer) {
  auto framed = renderer_->frame_camera({});
  ASSERT_TRUE(framed);
  const OrbitCamera home{.distance = framed->distance, .target = framed->center};
  ViewerControls c(home, {.width = 400, .height = 300});
  c.handle(key(Key::kRight));
  c.handle(key(Key::kUp));
  auto cam = renderer_->frame_camera(c.frame_options({}));
  ASSERT_TRUE(cam);
  // Yaw 10, pitch 10: the eye to the right of +Z and above the target.
  const Vec3f off = cam->eye - home.target;
  EXPECT_GT(off.x, 0.0f);
  EXPECT_GT(off.y, 0.0f);
  EXPECT_NEAR(std::sqrt(dot(off, off)), home.distance, home.distance * 1e-5f);
  EXPECT_NEAR(off.y / home.distance, std::sin(10.0 * 3.14159265358979323846 / 180.0), 1e-5);

  // A point at the target's depth, under the pointer before a drag, is
  // under it after: it moved by the drag's pixels.
  const Vec3f p = home.target;
  const Vec3f before = window_of(*cam, p, 400, 300);
  c.handle(mouse(InputEvent::Type::kMouseDown, MouseButton::kRight));
  c.handle(move(37, -21, button_bit(MouseButton::kRight)));
  auto panned = renderer_->frame_camera(c.frame_options({}));
  ASSERT_TRUE(panned);
  const Vec3f after = window_of(*panned, p, 400, 300);
  EXPECT_NEAR(after.x - before.x, 37.0f, 0.05f);
  EXPECT_NEAR(after.y - before.y, -21.0f, 0.05f);
}

TEST(ViewerOverlay, LinesGiveTheRatesAndTheSettings) {
  OverlayInfo info;
  info.scene = "Box.glb";
  info.threads = 2;
  info.fps = 12.5;
  info.frame_ms = 10.0;
  info.stats.pixels_written = 1000000;
  info.stats.texels_fetched = 25000000;
  info.stats.front_end_ms = 1.25;
  info.stats.back_end_ms = 8.5;
  info.triangles = 1234567;
  info.settings = {.filter = 7, .shading = 2, .samples = 4, .wireframe = true, .affine = true, .width = 640,
                   .height = 360};
  std::string all;
  for (const std::string& l : overlay_lines(info)) all += l + "\n";
  for (const char* want : {"Box.glb", "640x360", "2 threads", "12.5 fps", "front end 1.2 ms", "back end 8.5 ms",
                           "100.0 Mpixels/s", "2500.0 Mtexels/s", "1,234,567 triangles", "filter aniso16",
                           "shading gouraud", "MSAA 4x", "wireframe on", "affine"})
    EXPECT_NE(all.find(want), std::string::npos) << want << " not in\n" << all;
  info.settings.affine = false;
  info.animated = true;
  info.time = 1.5f;
  all.clear();
  for (const std::string& l : overlay_lines(info)) all += l + "\n";
  EXPECT_NE(all.find("perspective-correct"), std::string::npos);
  EXPECT_NE(all.find("t 1.50 s"), std::string::npos);
}

TEST(ViewerOverlay, DrawsItsPanelInTheTopLeftCornerOnly) {
  for (uint32_t width : {640u, 1280u}) {
    Image img{.width = width, .height = 400, .channels = 4};
    img.pixels.assign(size_t(width) * 400 * 4, 200);
    OverlayInfo info;
    info.scene = "built-in scene";
    draw_overlay(img, info);
    uint32_t right = 0, bottom = 0, white = 0;
    for (uint32_t y = 0; y < img.height; ++y)
      for (uint32_t x = 0; x < img.width; ++x) {
        const uint8_t* p = img.row(y) + 4 * x;
        if (p[0] == 200 && p[1] == 200 && p[2] == 200) continue;
        right = std::max(right, x), bottom = std::max(bottom, y);
        white += p[0] == 255 ? 1 : 0;
        EXPECT_LT(p[0], 200 + 56);
      }
    EXPECT_GT(white, 500u);  // text
    EXPECT_GT(right, width / 3);
    EXPECT_LT(right, width);
    EXPECT_LT(bottom, img.height / 2) << width;
    // Scale 2 from 1024 pixels wide: a taller panel.
    if (width == 1280) {
      EXPECT_GT(bottom, 100u);
    }
  }
}

}  // namespace
}  // namespace tessera::viewer
