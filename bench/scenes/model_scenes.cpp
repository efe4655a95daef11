// The scene_* benchmark scenes (model_scenes.hpp). A model's frame: the
// rest pose, seen from the front (yaw 0, pitch 0) by the framing camera
// (vertical field of view 45 degrees, at r / sin(half the narrower field of
// view) from the centre of the bounds, r half their diagonal), lit by the
// built-in sky's image-based light, no shadow maps, over #808080, ACES.
// The built-in scene renders as `tessera render` shows it, shadows and sky
// included.
#include "model_scenes.hpp"

#include <cmath>
#include <optional>

#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::bench {

namespace {

constexpr uint32_t kWidth = 1920, kHeight = 1080;

// An sRGB byte's display-referred linear value (IEC 61966-2-1).
float srgb_to_linear(uint8_t b) {
  const double c = b / 255.0;
  return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

class ModelScene : public BenchScene {
 public:
  ModelScene(const ModelSceneSpec& spec, std::string models_dir) : spec_(spec), dir_(std::move(models_dir)) {}

  Status prepare(Device& device) override {
    scene::RenderOptions options{.width = kWidth, .height = kHeight, .samples = spec_.samples};
    if (*spec_.file == '\0') {
      auto made = scene::builtin_scene();
      if (!made) return made.error();
      builtin_ = std::move(*made);
      model_ = std::move(builtin_.model);
      options.material_shading = builtin_.material_shading;
      options.environment_background = true;
      frame_.pitch = builtin_.pitch;
      frame_.framing = builtin_.framing;
    } else {
      auto loaded = scene::load_scene(dir_ + "/" + spec_.file);
      if (!loaded)
        return make_error(loaded.error().code, loaded.error().message + " (tessera bench --models DIR names "
                                                                        "the directory of the glTF sample models)");
      model_ = std::move(*loaded);
      options.shadows = false;
      const float grey = srgb_to_linear(0x80);
      options.background = {grey, grey, grey, 1.0f};
      frame_ = {.animation = -1, .yaw = 0.0f, .pitch = 0.0f};
    }
    auto r = scene::SceneRenderer::create(device, model_, options);
    if (!r) return r.error();
    renderer_.emplace(std::move(*r));
    return {};
  }

  Status frame(Device&) override { return renderer_->render(frame_); }

  Result<Image> image(Device&) const override { return renderer_->image(); }

 private:
  ModelSceneSpec spec_;
  std::string dir_;
  scene::BuiltinScene builtin_;
  scene::Model model_;
  scene::FrameOptions frame_;
  std::optional<scene::SceneRenderer> renderer_;
};

}  // namespace

const std::vector<ModelSceneSpec>& model_scene_specs() {
  static const std::vector<ModelSceneSpec> specs = {
      {"scene_damaged_helmet", "DamagedHelmet/glTF-Binary/DamagedHelmet.glb", 1},
      {"scene_damaged_helmet_msaa4", "DamagedHelmet/glTF-Binary/DamagedHelmet.glb", 4},
      {"scene_duck", "Duck/glTF-Binary/Duck.glb", 1},
      {"scene_duck_msaa4", "Duck/glTF-Binary/Duck.glb", 4},
      {"scene_cesium_man", "CesiumMan/glTF/CesiumMan.gltf", 1},
      {"scene_cesium_man_msaa4", "CesiumMan/glTF/CesiumMan.gltf", 4},
      {"scene_builtin", "", 1},
      {"scene_builtin_msaa4", "", 4},
  };
  return specs;
}

std::string default_models_dir() { return TESSERA_BENCH_MODELS_DIR; }

std::unique_ptr<BenchScene> make_model_scene(const ModelSceneSpec& spec, const std::string& models_dir) {
  return std::make_unique<ModelScene>(spec, models_dir);
}

}  // namespace tessera::bench
