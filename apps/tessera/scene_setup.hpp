// What `tessera render FILE` and `tessera view FILE` share: the options
// that choose how a scene renders (size, camera, animation, filter, MSAA,
// threads, shading, environment, output transform, wireframe, affine),
// defined once for both commands' CLI11 parsers, and the scene they name
// made ready: the file or the built-in scene, its environment, the
// animation and camera checked.
#pragma once

#include <CLI/CLI.hpp>

#include <array>
#include <string>

#include "tessera/device.hpp"
#include "tessera/environment.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::app {

struct SceneSetup {
  scene::RenderOptions options;
  scene::FrameOptions frame;
  DeviceDesc device;
  std::string env_file;  // --env: a file, "sky", "none" or empty (the sky)
  bool animation_given = false;
  bool shading_given = false;
  bool orbit_given = false;
  bool background_given = false;
  // Set by load_scene_setup: the built-in scene's per-material shading.
  scene::BuiltinScene builtin;
  bool is_builtin = false;
};

// The defaults both commands start from (the background #3e3e44).
SceneSetup default_scene_setup();

// The group the shared options appear under in --help.
inline constexpr const char* kSceneOptionsGroup = "Render options";
// Adds the shared options to `cmd`, each storing into *setup, which must
// outlive parsing; a bad value ends parsing with one line.
void add_scene_options(CLI::App& cmd, SceneSetup* setup);
// After parsing: which of the options whose defaults depend on the scene
// were given.
void note_given_options(const CLI::App& cmd, SceneSetup* setup);

// Loads `path` (empty: the built-in scene) into *model and the environment
// --env names into *environment, filling in the defaults that depend on
// the scene (the built-in scene's shading, pitch and sky background, the
// file's first animation) and pointing setup->options at them. Fails with
// one line for a file that does not load or an animation or camera the
// file lacks.
void load_scene_setup(const std::string& path, SceneSetup* setup, scene::Model* model,
                      scene::Environment* environment);

// 2^ev, computed without libm so that it is the same everywhere.
float exp2_stops(float ev);

}  // namespace tessera::app
