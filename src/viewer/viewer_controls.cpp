// ViewerControls (viewer_controls.hpp): the viewer's key and mouse bindings
// and the orbit camera's moves.
#include "viewer_controls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "filter_names.hpp"
#include "tessera/math.hpp"

namespace tessera::viewer {

namespace {

// The framing camera's axes from yaw and pitch, as SceneRenderer places
// it: `back` from the target towards the eye, `right` and `up` across the
// view.
struct ViewAxes {
  Vec3f back, right, up;
};
ViewAxes view_axes(float yaw, float pitch) {
  const double y = double(yaw) * 3.14159265358979323846 / 180.0;
  const double p = double(pitch) * 3.14159265358979323846 / 180.0;
  const Vec3f back{float(tessera::cos(p) * tessera::sin(y)), float(tessera::sin(p)),
                   float(tessera::cos(p) * tessera::cos(y))};
  const Vec3f right = normalize(cross(Vec3f{0, 1, 0}, back));
  return {back, right, cross(back, right)};
}

// Index i + step in a cycle of n.
uint32_t cycle(uint32_t i, int step, size_t n) { return uint32_t((int64_t(i) + step + int64_t(n)) % int64_t(n)); }

}  // namespace

ViewerControls::ViewerControls(const OrbitCamera& home, const ViewerSettings& settings)
    : home_(home), camera_(home), settings_(settings) {}

void ViewerControls::orbit(float yaw_degrees, float pitch_degrees) {
  camera_.file_camera = -1;
  // Yaw stays in [-180, 180) so that it prints short and loses no
  // precision however long the user turns.
  float yaw = camera_.yaw + yaw_degrees;
  yaw -= 360.0f * std::floor((yaw + 180.0f) / 360.0f);
  camera_.yaw = yaw;
  camera_.pitch = std::clamp(camera_.pitch + pitch_degrees, -89.0f, 89.0f);
}

void ViewerControls::pan(float dx_pixels, float dy_pixels) {
  camera_.file_camera = -1;
  // Scene units per pixel at the target's distance: the view's height
  // there is 2 d tan(fovy / 2).
  const double half = double(kFramingFovyDegrees) * 3.14159265358979323846 / 360.0;
  const float per_pixel = float(2.0 * double(camera_.distance) * tessera::tan(half) / double(settings_.height));
  const ViewAxes a = view_axes(camera_.yaw, camera_.pitch);
  // The scene follows the pointer: the target moves the other way.
  camera_.target = camera_.target - a.right * (dx_pixels * per_pixel) + a.up * (dy_pixels * per_pixel);
}

void ViewerControls::zoom(float steps) {
  camera_.file_camera = -1;
  const float d = camera_.distance * float(std::pow(double(kZoomStep), double(steps)));
  // Within a millionth and a million times where it started.
  camera_.distance = std::clamp(d, home_.distance * 1e-6f, home_.distance * 1e6f);
}

void ViewerControls::reset() { camera_ = home_; }

ViewerCommand ViewerControls::handle(const InputEvent& e) {
  using Type = InputEvent::Type;
  switch (e.type) {
    case Type::kQuit: return ViewerCommand::kQuit;
    case Type::kResize:
      settings_.width = std::clamp(e.width, 1u, 16384u);
      settings_.height = std::clamp(e.height, 1u, 16384u);
      return ViewerCommand::kNone;
    case Type::kMouseDown:
      dragging_ = e.button != MouseButton::kNone;
      return ViewerCommand::kNone;
    case Type::kMouseUp:
      dragging_ = false;
      return ViewerCommand::kNone;
    case Type::kMouseMove: {
      if (!dragging_ || e.buttons == 0 || (e.dx == 0 && e.dy == 0)) return ViewerCommand::kNone;
      const bool pans = (e.buttons & (button_bit(MouseButton::kRight) | button_bit(MouseButton::kMiddle))) != 0 ||
                        (e.modifiers & kModShift) != 0;
      if (pans) {
        pan(float(e.dx), float(e.dy));
      } else {
        orbit(-float(e.dx) * kOrbitDragDegrees, float(e.dy) * kOrbitDragDegrees);
      }
      return ViewerCommand::kNone;
    }
    case Type::kWheel:
      if (e.dy != 0) zoom(float(e.dy));
      return ViewerCommand::kNone;
    case Type::kKeyDown: break;
    default: return ViewerCommand::kNone;
  }
  const bool shift = (e.modifiers & kModShift) != 0;
  const int step = shift ? -1 : 1;
  // Printable keys are their characters (window.hpp), hence the integer.
  switch (uint32_t(e.key)) {
    case uint32_t(Key::kLeft):
    case uint32_t(Key::kRight): {
      const float sign = e.key == Key::kRight ? 1.0f : -1.0f;
      if (shift) pan(-sign * kPanKeyPixels, 0.0f);
      else orbit(sign * kOrbitKeyDegrees, 0.0f);
      break;
    }
    case uint32_t(Key::kUp):
    case uint32_t(Key::kDown): {
      const float sign = e.key == Key::kUp ? 1.0f : -1.0f;
      if (shift) pan(0.0f, sign * kPanKeyPixels);
      else orbit(0.0f, sign * kOrbitKeyDegrees);
      break;
    }
    case uint32_t(Key::kPageUp):
    case uint32_t(Key::kKeypadPlus):
    case '=':
      zoom(1.0f);
      break;
    case uint32_t(Key::kPageDown):
    case uint32_t(Key::kKeypadMinus):
    case '-':
      zoom(-1.0f);
      break;
    case uint32_t(Key::kHome):
    case 'r':
      if (!e.repeat) reset();
      break;
    case 'f':
      settings_.filter = cycle(settings_.filter, step, kFilterNames.size());
      break;
    case 's':
      settings_.shading = cycle(settings_.shading, step, kShadingCycle.size());
      break;
    case 'm': {
      const auto* at = std::find(kSampleCycle.begin(), kSampleCycle.end(), settings_.samples);
      const uint32_t i = at == kSampleCycle.end() ? 0 : uint32_t(at - kSampleCycle.begin());
      settings_.samples = kSampleCycle[cycle(i, step, kSampleCycle.size())];
      break;
    }
    case 'w':
      if (!e.repeat) settings_.wireframe = !settings_.wireframe;
      break;
    case 'a':
      if (!e.repeat) settings_.affine = !settings_.affine;
      break;
    case 'h':
    case uint32_t(Key::kF1):
      if (!e.repeat) settings_.overlay = !settings_.overlay;
      break;
    case uint32_t(Key::kSpace):
      if (!e.repeat) settings_.paused = !settings_.paused;
      break;
    case 'p':
    case uint32_t(Key::kF12):
      return e.repeat ? ViewerCommand::kNone : ViewerCommand::kScreenshot;
    case 'q':
    case uint32_t(Key::kEscape):
      return ViewerCommand::kQuit;
    default: break;
  }
  return ViewerCommand::kNone;
}

scene::RenderOptions ViewerControls::render_options(const scene::RenderOptions& base) const {
  scene::RenderOptions o = base;
  o.width = settings_.width;
  o.height = settings_.height;
  o.samples = settings_.samples;
  o.wireframe = settings_.wireframe;
  o.affine = settings_.affine;
  o.shading = kShadingCycle[settings_.shading];
  if (settings_.shading != 0) o.material_shading = {};
  if (settings_.filter == 0) {
    o.override_filter = false;
  } else {
    o.override_filter = true;
    (void)sampler_for_filter(kFilterNames[settings_.filter], &o.filter);
  }
  return o;
}

scene::FrameOptions ViewerControls::frame_options(const scene::FrameOptions& base) const {
  scene::FrameOptions f = base;
  f.camera = camera_.file_camera;
  f.yaw = camera_.yaw;
  f.pitch = camera_.pitch;
  f.distance = camera_.distance;
  f.target = camera_.target;
  return f;
}

std::string ViewerControls::render_arguments() const {
  char buf[256];
  std::string s;
  std::snprintf(buf, sizeof buf, "--size %ux%u", settings_.width, settings_.height);
  s += buf;
  if (camera_.file_camera >= 0) {
    s += " --camera " + std::to_string(camera_.file_camera);
  } else {
    // %.9g: every float prints to the decimal that reads back as itself.
    std::snprintf(buf, sizeof buf, " --orbit %.9g,%.9g,%.9g --target %.9g,%.9g,%.9g", double(camera_.yaw),
                  double(camera_.pitch), double(camera_.distance), double(camera_.target.x),
                  double(camera_.target.y), double(camera_.target.z));
    s += buf;
  }
  if (settings_.filter != 0) s += std::string(" --filter ") + kFilterNames[settings_.filter];
  if (settings_.shading != 0) s += std::string(" --shading ") + scene::to_string(kShadingCycle[settings_.shading]);
  if (settings_.samples != 1) s += " --msaa " + std::to_string(settings_.samples);
  if (settings_.wireframe) s += " --wireframe";
  if (settings_.affine) s += " --affine";
  return s;
}

}  // namespace tessera::viewer
