// The viewer's overlay: what the pipeline did for the last frame (frames
// per second, the front and back end's milliseconds, fill and texturing
// rates, triangles) and the live settings, as lines of text drawn by
// Tessera's own bitmap font (text.hpp) on a translucent panel over the
// frame's top-left corner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tessera/image.hpp"
#include "tessera/types.hpp"
#include "viewer_controls.hpp"

namespace tessera::viewer {

struct OverlayInfo {
  std::string scene;  // the file's name, or "built-in scene"
  uint32_t threads = 1;
  SimdTarget simd = SimdTarget::kBest;
  double fps = 0.0;       // frames shown per second, over the last half second or so
  double frame_ms = 0.0;  // the last frame, render to image
  FrameStats stats;       // the last frame's (all its passes)
  uint64_t triangles = 0;
  ViewerSettings settings;
  bool animated = false;
  float time = 0.0f;      // seconds into the animation
  std::string message;    // the last error or screenshot, shown until replaced
};

// The overlay's text, a line an entry.
std::vector<std::string> overlay_lines(const OverlayInfo& info);

// Draws the lines on `image` (RGBA): scale 2 from 1024 pixels wide, else 1.
void draw_overlay(Image& image, const OverlayInfo& info);

}  // namespace tessera::viewer
