// Rendering a loaded scene::Model (scene.hpp) on a Device: its meshes,
// textures and samplers made into GPU-side resources once, then any number
// of frames, each at a moment of an animation and from a camera: the
// file's own, or one that frames the scene's bounds, orbiting it by yaw and
// pitch. Opaque and MASK primitives draw first in the file's order, BLEND
// ones after them sorted back to front; double-sided materials are not
// culled. Skinning and morph targets run in the vertex stage.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "tessera/device.hpp"
#include "tessera/image.hpp"
#include "tessera/math.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {

// kUnlit: the base colour (sRGB-decoded texture times factor times vertex
// colour), no lighting: what the scene goldens use, so that later shading
// work does not move them. kDefault: until the shading issue, a Lambert
// term under the file's KHR_lights_punctual lights, or a default key and
// fill light with ambient when it has none, plus emission. Materials with
// KHR_materials_unlit are unlit in both.
enum class Shading : uint8_t { kDefault, kUnlit };

struct RenderOptions {
  uint32_t width = 1920;
  uint32_t height = 1080;
  uint32_t samples = 1;  // 1, 2, 4 or 8, resolved into the image
  Shading shading = Shading::kDefault;
  // When set, every texture is filtered with filter's mag_filter,
  // min_filter, mipmap_mode and max_anisotropy (the file's wrap modes
  // stay).
  bool override_filter = false;
  SamplerDesc filter{};
  // Linear RGBA; the image is sRGB-encoded.
  std::array<float, 4> background{0.05f, 0.05f, 0.06f, 1.0f};
  int32_t scene = -1;  // -1: the file's default scene
};

// Where one frame looks from and when.
struct FrameOptions {
  int32_t animation = 0;  // -1: none (the rest pose); past the file's count: none
  float time = 0.0f;      // seconds into the animation (clamped to its keys)
  int32_t camera = -1;    // a camera of the file; -1: the framing camera
  // The framing camera: the scene's bounds seen from yaw (degrees about +Y,
  // 0 looks down -Z from the +Z side, glTF's front) and pitch (degrees
  // above the horizon), at `distance` from their centre (0: as close as
  // shows all of them).
  float yaw = 0.0f;
  float pitch = 0.0f;
  float distance = 0.0f;
  // The framing camera frames the bounds at this animation time rather
  // than at `time`, so that a sequence keeps one camera (NaN: `time`).
  float framing_time = __builtin_nanf("");
};

// What a frame's camera was.
struct CameraState {
  Mat4f view;
  Mat4f proj;
  Vec3f eye;
  Vec3f center;      // what the framing camera looks at
  float distance = 0.0f;
};

class SceneRenderer {
 public:
  // `model` and `device` must outlive the renderer. Fails for sizes or
  // sample counts the device refuses, a scene index out of range, or
  // textures it cannot make.
  static Result<SceneRenderer> create(Device& device, const Model& model, const RenderOptions& options);
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;
  ~SceneRenderer();

  // One frame, run to completion. Fails for a camera index out of range or
  // one no node of the scene carries.
  Status render(const FrameOptions& frame);
  Result<Image> image() const;  // RGBA, sRGB-encoded
  const CameraState& camera() const;
  uint64_t triangles() const;  // drawn by the last frame (triangle primitives)

 private:
  struct State;
  explicit SceneRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace tessera::scene
