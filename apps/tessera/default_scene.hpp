// The built-in default scene of `tessera render`: procedural geometry (a
// checkered floor, a cube, spheres and a torus) lit per pixel, seen in
// perspective with depth. Needs no files; tests render it too.
#pragma once

#include <cstdint>

#include "tessera/device.hpp"

namespace tessera::app {

struct DefaultSceneOptions {
  uint32_t width = 1920;
  uint32_t height = 1080;
};

// Renders one frame into a new RGBA8 image.
Result<Image> render_default_scene(Device& device, const DefaultSceneOptions& options);

}  // namespace tessera::app
