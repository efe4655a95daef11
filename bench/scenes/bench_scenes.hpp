// The reference benchmark scenes of docs/benchmarks.md, built from their
// formulas, so the same frames can be rendered by Tessera and by any other
// renderer and compared; and the scene_* scenes, real models
// (model_scenes.hpp). A scene whose stage does
// not exist yet is listed as unavailable, never approximated.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tessera/device.hpp"
#include "tessera/image.hpp"
#include "tessera/math.hpp"

namespace tessera::bench {

enum class RateUnit { kMpixels, kMtriangles, kFrames };

class BenchScene {
 public:
  virtual ~BenchScene() = default;
  // Creates geometry and targets; called once before timing.
  virtual Status prepare(Device& device) = 0;
  // One frame: clear, every draw, and the pass run to completion.
  virtual Status frame(Device& device) = 0;
  // The last frame's image.
  virtual Result<Image> image(Device& device) const = 0;
};

struct BenchSceneInfo {
  const char* name;
  RateUnit unit;
  bool available;
  const char* missing;  // what it waits for, when not available
  double work_per_frame;  // fragments written (fill scenes) or triangles; 0 otherwise
};

const std::vector<BenchSceneInfo>& bench_scenes();
// The landscape_* camera: (0, 1.5, 0), 12 degrees below the horizon, fovy
// 60, 16:9, near 0.1, far 3000.
Mat4f landscape_mvp();
// Where the scene_* scenes read their glTF models: the source tree's
// tests/assets/gltf.
std::string default_models_dir();
// The scene named, or nullptr for an unknown or unavailable one; the
// scene_* models are read from models_dir when prepared.
std::unique_ptr<BenchScene> make_bench_scene(const std::string& name,
                                             const std::string& models_dir = default_models_dir());

}  // namespace tessera::bench
