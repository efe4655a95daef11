// The classic scene, a demonstration drawn straight through the Device
// (`tessera render --classic`): procedural geometry (a stone-tiled floor
// to the horizon, textured and mipmapped, a cube, spheres and a torus, and
// a glass ball blended over them) lit per pixel, seen in perspective with
// depth, in linear fog. Needs no files; the determinism test renders it.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "tessera/device.hpp"

namespace tessera::demos {

struct ClassicSceneOptions {
  uint32_t width = 1920;
  uint32_t height = 1080;
  // 1, or 2, 4 or 8 for multisampled targets resolved into the image.
  uint32_t samples = 1;
  Format color_format = Format::kRGBA8_UNORM;  // any colour format of the RGBA8 or float layouts
  // How the floor's texture is filtered (trilinear by default).
  SamplerDesc floor_sampler{};
  // PipelineDesc::affine for the opaque objects: the texture swims.
  bool affine = false;
};

// The scene's resources on a device: built once, then drawn any number of
// times (each frame is the same image).
class ClassicScene {
 public:
  static Result<ClassicScene> create(Device& device, const ClassicSceneOptions& options);
  ClassicScene(ClassicScene&&) noexcept;
  ClassicScene& operator=(ClassicScene&&) noexcept;
  ~ClassicScene();

  // One frame: clear, every draw, the pass run to completion (and the
  // multisampled colour resolved).
  Status render();
  Result<Image> image() const;  // 8-bit colour formats
  // The colour target as Device::read_texture gives it, in its format.
  Result<std::vector<std::byte>> texels() const;

 private:
  struct State;
  explicit ClassicScene(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// Renders one frame into a new RGBA8 image.
Result<Image> render_classic_scene(Device& device, const ClassicSceneOptions& options);

}  // namespace tessera::demos
