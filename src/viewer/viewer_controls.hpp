// What the viewer's keys and mouse do, apart from any window: InputEvents
// (window.hpp) in, an orbit camera and the live settings out, plus the
// commands the viewer carries out (a screenshot, quitting). `tessera view`
// feeds it the window's events on its main thread; the tests feed it
// events they make.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "tessera/math.hpp"
#include "tessera/scene_render.hpp"
#include "tessera/window.hpp"

namespace tessera::viewer {

// The framing camera of scene::FrameOptions as the viewer moves it: turned
// yaw degrees about +Y and raised pitch degrees, at distance from target.
struct OrbitCamera {
  float yaw = 0.0f;
  float pitch = 0.0f;  // -89..89
  float distance = 1.0f;
  Vec3f target{};
  // The file's camera while the user has not moved; -1: the orbit.
  int32_t file_camera = -1;
};

// The texture filters the viewer cycles through; kFilterNames[0], "file",
// keeps each texture's own sampler.
inline constexpr std::array<const char*, 8> kFilterNames = {"file",     "nearest", "bilinear", "trilinear",
                                                            "aniso2",   "aniso4",  "aniso8",   "aniso16"};
// The shading models it cycles through; kDefault shows the file as
// `tessera render` would (the built-in scene's ladder, else PBR).
inline constexpr std::array<scene::Shading, 6> kShadingCycle = {
    scene::Shading::kDefault, scene::Shading::kFlat, scene::Shading::kGouraud,
    scene::Shading::kPhong,   scene::Shading::kPbr,  scene::Shading::kUnlit};
inline constexpr std::array<uint32_t, 4> kSampleCycle = {1, 2, 4, 8};

struct ViewerSettings {
  uint32_t filter = 0;   // index into kFilterNames
  uint32_t shading = 0;  // index into kShadingCycle
  uint32_t samples = 1;  // one of kSampleCycle
  bool wireframe = false;
  bool affine = false;
  bool overlay = true;
  bool paused = false;  // the animation's clock stopped
  uint32_t width = 1280, height = 720;  // the window's, which the frame follows
  auto operator<=>(const ViewerSettings&) const = default;
};

// What handle() asks of the viewer beyond drawing the next frame with the
// new camera and settings.
enum class ViewerCommand : uint8_t { kNone, kScreenshot, kQuit };

// Degrees per key press and per pixel dragged; the zoom factor per wheel
// click or key press; the framing camera's vertical field of view, which
// turns pixels into scene units for panning.
inline constexpr float kOrbitKeyDegrees = 10.0f;
inline constexpr float kOrbitDragDegrees = 0.4f;
inline constexpr float kPanKeyPixels = 40.0f;
inline constexpr float kZoomStep = 0.9f;
inline constexpr float kFramingFovyDegrees = 45.0f;

class ViewerControls {
 public:
  // `home` is where the reset key returns; settings.width and height the
  // window's size.
  ViewerControls(const OrbitCamera& home, const ViewerSettings& settings);

  ViewerCommand handle(const InputEvent& event);

  const OrbitCamera& camera() const { return camera_; }
  const ViewerSettings& settings() const { return settings_; }

  // The camera moves, each as one key press or drag step does.
  void orbit(float yaw_degrees, float pitch_degrees);
  // Moves the target across the view by window pixels (right, down).
  void pan(float dx_pixels, float dy_pixels);
  // Multiplies the distance by kZoomStep per step (negative: away).
  void zoom(float steps);
  void reset();
  // Puts the settings back, as after options the renderer refused.
  void set_settings(const ViewerSettings& settings) { settings_ = settings; }

  // The settings' options for the renderer: filter, shading, samples,
  // wireframe, affine and the size over `base` (the command line's).
  scene::RenderOptions render_options(const scene::RenderOptions& base) const;
  // The camera as a frame's options over `base` (its animation and time).
  scene::FrameOptions frame_options(const scene::FrameOptions& base) const;
  // The options of `tessera render` that draw the same frame: --size,
  // the camera, and each live setting that differs from the default.
  std::string render_arguments() const;

 private:
  OrbitCamera home_, camera_;
  ViewerSettings settings_;
  bool dragging_ = false;
};

}  // namespace tessera::viewer
