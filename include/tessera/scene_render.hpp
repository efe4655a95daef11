// Rendering a loaded scene::Model (scene.hpp) on a Device: its meshes,
// textures and samplers made into GPU-side resources once, then any number
// of frames, each at a moment of an animation and from a camera: the
// file's own, or one that frames the scene's bounds, orbiting it by yaw and
// pitch. Shadow maps render first, one pass per shadowed light; then
// opaque and MASK primitives draw in the file's order, BLEND ones after
// them sorted back to front, into a linear HDR target cleared to
// transparent, which the tone map turns into the image over the
// background colour. Double-sided materials are not culled. Skinning and
// morph targets run in the vertex stage.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>
#include <string>

#include "tessera/device.hpp"
#include "tessera/image.hpp"
#include "tessera/environment.hpp"
#include "tessera/math.hpp"
#include "tessera/post.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {

// The shading ladder, each a built-in shader (src/scene/*_shader.cpp):
// kFlat: one colour per triangle, lit with the face normal; kGouraud: lit
// per vertex and interpolated; kPhong: Blinn-Phong per pixel with light,
// bump, specular, roughness and occlusion maps and shadows; kPbr: glTF
// 2.0's metallic-roughness BRDF with every map of the material, shadows
// and image-based light. kUnlit: the base colour (sRGB-decoded texture
// times factor times vertex colour), no lighting and no tone map: what the
// scene goldens use. kDefault is kPbr. Materials with KHR_materials_unlit
// are unlit under every model.
enum class Shading : uint8_t { kDefault, kUnlit, kFlat, kGouraud, kPhong, kPbr };
// The names `tessera render --shading` takes: default, unlit, flat,
// gouraud, phong, pbr. False for any other.
bool shading_from_name(const std::string& name, Shading* out);
const char* to_string(Shading s);

struct RenderOptions {
  uint32_t width = 1920;
  uint32_t height = 1080;
  uint32_t samples = 1;  // 1, 2, 4 or 8, resolved into the image
  Shading shading = Shading::kDefault;
  // Per material (index into Model::materials), a shading model that
  // overrides `shading` where it is not kDefault: how the built-in scene
  // shows the whole ladder in one frame. Shorter than the materials: the
  // rest take `shading`. Must outlive the renderer.
  std::span<const Shading> material_shading;
  // When set, every texture is filtered with filter's mag_filter,
  // min_filter, mipmap_mode and max_anisotropy (the file's wrap modes
  // stay).
  bool override_filter = false;
  SamplerDesc filter{};
  // The colour of the output pixels the scene leaves empty: display-
  // referred linear RGBA, straight alpha, each in [0, 1] (so #808080
  // comes out as 128, 128, 128). Not scene radiance: the scene renders
  // over transparent, goes through the tone map, and is then composited
  // over this colour in display space (post::ToneMapDesc::composite), so
  // a model's edges blend into it without a halo. The environment as the
  // background (environment_background) is scene radiance instead.
  std::array<float, 4> background{0.05f, 0.05f, 0.06f, 1.0f};
  int32_t scene = -1;  // -1: the file's default scene
  // Image-based light: a prefiltered environment (environment.hpp), such
  // as one made from an .hdr or .exr file; it must outlive the renderer.
  // Without one, `sky` gives the built-in procedural sky, prefiltered once
  // at create, whose sun becomes the light of files that have none.
  // Neither: a constant ambient, and a key and a fill light fixed to the
  // camera for files without lights.
  const Environment* environment = nullptr;
  bool sky = true;
  float environment_intensity = 1.0f;  // scales the environment's light
  // Draw the environment (sky or file) behind the scene instead of
  // `background`, as seen through the camera (ignored without one).
  bool environment_background = false;
  // Shadow maps for directional and spot lights (up to 7), under kPhong
  // and kPbr: depth rendered from the light with a slope-scaled bias, read
  // with a 3 x 3 percentage-closer filter. Directional maps cover the
  // scene's bounds.
  bool shadows = true;
  uint32_t shadow_map_size = 2048;  // 16..8192
  // The output transform: the scene renders into linear RGBA16F, then
  // exposure (a linear factor), the curve and sRGB encoding make the image.
  // Each tile is resolved, tone mapped and encoded as the pass stores it,
  // so the HDR frame stays in the tiles; keep_linear also stores it (and
  // resolves it) for linear(), with a separate tone-map pass over it: the
  // same image, slower.
  float exposure = 1.0f;
  post::ToneMap tone_map = post::ToneMap::kAces;
  bool keep_linear = false;
  // Every triangle's edges drawn over the shaded scene, one pixel wide in
  // wireframe_color (linear RGB, through the output transform like the
  // scene), hidden where a surface is in front of them and on culled back
  // faces.
  bool wireframe = false;
  std::array<float, 3> wireframe_color{0.05f, 1.0f, 0.25f};
  // PipelineDesc::affine for the scene's draws: texture coordinates and
  // the other varyings interpolated linearly on the screen, as the first
  // texture mappers did, so textures swim on surfaces seen at an angle.
  bool affine = false;
};

// How far the framing camera stands when FrameOptions::distance is 0.
enum class Framing : uint8_t {
  // The bounds' sphere (radius half their diagonal) fits the narrower field
  // of view, as model viewers frame a model: the whole scene shows from any
  // direction, and at the default pitch a box shows its top face.
  kSphere,
  // As close as keeps the bounds' eight corners in view with a 5% margin
  // (never inside their sphere): a wide or flat scene fills the frame.
  kCorners,
};

// Where one frame looks from and when.
struct FrameOptions {
  int32_t animation = 0;  // -1: none (the rest pose); past the file's count: none
  float time = 0.0f;      // seconds into the animation (clamped to its keys)
  int32_t camera = -1;    // a camera of the file; -1: the framing camera
  // The framing camera: the scene's bounds seen from yaw (degrees about +Y,
  // 0 looks down -Z from the +Z side, glTF's front) and pitch (degrees
  // above the horizon), at `distance` from their centre (0: as `framing`
  // says). Both angles are absolute: yaw 0, pitch 0 looks straight
  // along -Z. The default pitch looks from a little above, as model
  // viewers do: straight from the front, a cube would show one face as a
  // flat square and a horizontal plane only its edge.
  float yaw = 0.0f;
  float pitch = 15.0f;
  float distance = 0.0f;
  Framing framing = Framing::kSphere;
  // The framing camera frames the bounds at this animation time rather
  // than at `time`, so that a sequence keeps one camera (NaN: `time`).
  float framing_time = __builtin_nanf("");
  // The point the framing camera looks at and orbits (NaN: the centre of
  // the bounds), as a viewer pans it.
  Vec3f target{__builtin_nanf(""), __builtin_nanf(""), __builtin_nanf("")};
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

  // Takes new options for the frames after it, remaking only what they
  // change: the targets for a new size or sample count, the samplers for
  // a new filter, the environment for a new one; the shading, the output
  // transform, the wireframe and affine switches cost nothing. The
  // scene's meshes and textures stay. Fails as create does, and then
  // keeps the old options.
  Status configure(const RenderOptions& options);
  const RenderOptions& options() const;

  // One frame, run to completion. Fails for a camera index out of range or
  // one no node of the scene carries.
  Status render(const FrameOptions& frame);
  Result<Image> image() const;  // RGBA, sRGB-encoded
  // The same into *out, reusing its memory when it already has the size
  // (a viewer reads every frame).
  Status read_image(Image* out) const;
  // The camera render(frame) would use, without rendering: the pose at
  // frame.time, the file's camera or the framing camera and its distance.
  Result<CameraState> frame_camera(const FrameOptions& frame);
  // The frame before the output transform: linear RGBA floats, rows top
  // to bottom (resolved when multisampled), as the RGBA16F target holds it:
  // colour premultiplied by coverage, (0, 0, 0, 0) where the scene leaves
  // the background colour. Only with RenderOptions::keep_linear.
  Result<std::vector<float>> linear() const;
  const CameraState& camera() const;
  uint64_t triangles() const;  // drawn by the last frame (triangle primitives)

 private:
  struct State;
  explicit SceneRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The built-in scene of `tessera render` without a file: the shading
// ladder side by side on a tiled floor under the built-in sky, left to
// right a sphere shaded flat, one Gouraud, one Blinn-Phong per pixel, and
// a tiled, normal-mapped PBR sphere, all casting shadows from the sun.
// Made in code (procedural meshes and textures); render it with its
// material_shading, seen from `pitch` degrees above and framed by its
// corners (the row of spheres is wide and low).
struct BuiltinScene {
  Model model;
  std::vector<Shading> material_shading;
  float pitch = 0.0f;
  Framing framing = Framing::kCorners;
};
Result<BuiltinScene> builtin_scene();

}  // namespace tessera::scene
