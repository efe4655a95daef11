// The scene_* benchmark scenes (docs/benchmarks.md): real glTF models and
// the built-in scene, each rendered by scene::SceneRenderer as `tessera
// render` renders it, at 1920 x 1080 with 1 and 4 samples. They measure
// what users bring (loading is in prepare, not timed), and
// bench/compare_threejs.py draws the same models, cameras and sample counts
// with three.js for comparison.
#pragma once

#include <memory>
#include <string>

#include "bench_scenes.hpp"

namespace tessera::bench {

// The models: `file` under the models directory (tests/assets/gltf of the
// source tree unless `tessera bench --models` names another), empty for
// the built-in scene.
struct ModelSceneSpec {
  const char* name;
  const char* file;
  uint32_t samples;
};
const std::vector<ModelSceneSpec>& model_scene_specs();

// The scene of `spec`, its model read from `models_dir`.
std::unique_ptr<BenchScene> make_model_scene(const ModelSceneSpec& spec, const std::string& models_dir);

}  // namespace tessera::bench
