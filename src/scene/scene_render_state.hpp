// SceneRenderer's state and the steps of a frame, shared by the renderer's
// units: scene_render.cpp (create, configure, and the frame: the draw list,
// the materials, the main pass and the wireframe overlay),
// scene_upload.cpp (the model's buffers and textures, targets, samplers,
// the environment, pipelines), scene_camera.cpp (the file's cameras and the
// framing camera), scene_lights.cpp (the frame's lights and shadow passes).
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene_shader.hpp"
#include "tessera/animation.hpp"
#include "tessera/environment.hpp"
#include "tessera/post.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::scene::detail {

inline Error error(ErrorCode code, const std::string& message) { return make_error(code, message); }

inline Vec3f transform_point(const Mat4f& m, Vec3f p) {
  const Vec4f r = m * Vec4f{p.x, p.y, p.z, 1.0f};
  return {r.x, r.y, r.z};
}

inline float length(Vec3f v) { return std::sqrt(dot(v, v)); }

// OpenGL's orthographic projection, clip z in [-w, w] as perspective()
// gives it.
inline Mat4f orthographic(float xmag, float ymag, float near_z, float far_z) {
  Mat4f p;
  p.m[0][0] = 1.0f / xmag;
  p.m[1][1] = 1.0f / ymag;
  p.m[2][2] = -2.0f / (far_z - near_z);
  p.m[3][2] = -(far_z + near_z) / (far_z - near_z);
  return p;
}

struct GpuPrimitive {
  Buffer vertices;
  Buffer indices;
  uint32_t count = 0;  // indices, or vertices when not indexed
  bool indexed = false;
  bool has_normals = false;
  uint32_t joint_sets = 0;  // 0, 1 or 2
  // Per morph target: (position delta, normal delta) per vertex.
  std::vector<std::vector<float>> morph;
};

// A draw of the primitive's buffers: its vertices, indices if it has
// them, and their count.
inline void bind_geometry(const GpuPrimitive& gp, DrawDesc* draw) {
  draw->vertex_buffers[0] = {gp.vertices, 0};
  if (gp.indexed) {
    draw->index_buffer = gp.indices;
    draw->index_type = IndexType::kUint32;
  }
  draw->count = gp.count;
}

// The four programs of the ladder (unlit draws with kPbr).
enum class ShaderModel : uint8_t { kFlat, kGouraud, kPhong, kPbr };

struct PipelineKey {
  ShaderModel program;
  Topology topology;
  bool cull;
  bool clockwise;
  bool blend;
  bool shadow;  // a depth-only pass from a light: slope-scaled bias, no culling
  bool affine = false;  // RenderOptions::affine
  bool wire = false;    // the wireframe overlay: edges, pulled towards the eye, tested, not written
  auto operator<=>(const PipelineKey&) const = default;
};

// One shadow map: its depth texture and side, kept from frame to frame.
struct ShadowMap {
  Texture depth;
  uint32_t size = 0;
};

struct DrawItem {
  uint32_t mesh, primitive, node;
  float depth;  // view-space distance of the bounds' centre, for sorting BLEND
  bool blend;
};

// The draw of one primitive: uniforms and bindings for its material.
struct PreparedDraw {
  SceneUniforms u;
  DrawDesc draw;
  ShaderModel program;
  bool cull, mirrored, blend, casts;
  size_t item;  // into the frame's items
};

// The texture slot and colour space of each material map.
struct MapSlot {
  const TextureUse Material::*use;
  uint32_t slot;
  bool srgb;
  uint32_t flag;
};
inline constexpr MapSlot kMapSlots[] = {
    {&Material::base_color, kSlotBase, true, kFlagBaseTexture},
    {&Material::emissive, kSlotEmissive, true, kFlagEmissiveTexture},
    {&Material::metallic_roughness, kSlotMetalRough, false, kFlagMetalRoughTexture},
    {&Material::normal, kSlotNormal, false, kFlagNormalTexture},
    {&Material::occlusion, kSlotOcclusion, false, kFlagOcclusionTexture},
    {&Material::light_map, kSlotLightMap, true, kFlagLightMap},
    {&Material::specular, kSlotSpecular, true, kFlagSpecularTexture},
    // A height map where there is no normal map.
    {&Material::bump, kSlotNormal, false, kFlagBumpTexture},
};

// What one frame draws, filled by render's steps in turn.
struct Frame {
  Pose pose;
  Mat4f view_proj;
  std::vector<DrawItem> items;  // opaque and MASK in the file's order, then BLEND far to near
  std::vector<bool> spot_or_sun;  // per light of State::frame_lights: may cast a shadow
  SceneUniforms base{};           // what every draw's uniforms start from
  std::vector<PreparedDraw> draws;
  bool any_shadow_receiver = false;
  uint32_t shadow_count = 0;  // shadow maps rendered, the first of State::shadow_maps
};

}  // namespace tessera::scene::detail

namespace tessera::scene {

struct SceneRenderer::State {
  Device* device = nullptr;
  const Model* model = nullptr;
  RenderOptions options;
  uint32_t scene = 0;
  Program programs[4];
  // What configure() remakes when the options change: the targets, the
  // samplers and the lighting (make_targets, make_samplers, make_lighting).
  Texture color, depth, resolved, final_image;
  std::vector<Sampler> samplers;  // per texture
  Sampler default_sampler;
  Pipeline sky_pipeline;
  Buffer sky_triangle;
  detail::SkyUniforms sky_model{};  // the background's uniforms but the camera's
  scene::EnvironmentTextures env{};
  bool has_env = false;
  SunLight sun{};
  Texture white;
  Sampler env_sampler, lut_sampler, shadow_sampler;
  std::optional<post::ToneMapper> tone_mapper;
  std::vector<detail::ShadowMap> shadow_maps;
  std::vector<detail::SceneLight> frame_lights;
  std::vector<std::vector<detail::GpuPrimitive>> meshes;
  std::vector<Texture> image_textures;  // per image: [2 i] linear, [2 i + 1] sRGB; invalid until used
  std::map<detail::PipelineKey, Pipeline> pipelines;
  CameraState camera;
  uint64_t triangles = 0;
  // The framing camera's bounds and the moment they were taken at.
  bool bounds_valid = false;
  int32_t bounds_animation = -1;
  float bounds_time = 0.0f;
  Vec3f bounds_lo, bounds_hi;
  // Per-frame data the shader reads by address until end_pass.
  std::vector<std::vector<Mat4f>> frame_joints;

  ~State();

  // scene_upload.cpp: the GPU-side resources.
  Status make_targets(const RenderOptions& o);
  void destroy_targets();
  Status make_samplers(const RenderOptions& o);
  void destroy_samplers();
  Status make_lighting(const RenderOptions& o);
  void destroy_lighting();
  Status make_fixed_samplers();
  Result<Pipeline> pipeline(const detail::PipelineKey& key);
  Result<Texture> image_texture(int32_t image, bool srgb);
  Status upload(const Primitive& prim, detail::GpuPrimitive* out);
  Status upload_model();

  // scene_camera.cpp: the camera of a frame.
  int32_t camera_node(int32_t index) const;
  Status set_camera(const FrameOptions& f, const Pose& pose);

  // The steps of render(), in order. scene_render.cpp: the pose, the
  // camera and the draw list.
  Pose pose_at(const FrameOptions& frame) const;
  Status collect(const FrameOptions& frame, detail::Frame* f);
  // scene_lights.cpp: the frame's lights (frame_lights) and the uniforms
  // every draw shares.
  void collect_lights(detail::Frame* f);
  // scene_render.cpp: each draw's material, uniforms and bindings.
  Status prepare_draws(detail::Frame* f);
  bool pose_draw(const detail::Frame& f, const detail::DrawItem& item, detail::PreparedDraw* pd);
  Status bind_maps(const Material& mat, const Primitive& prim, detail::PreparedDraw* pd);
  // scene_lights.cpp: a depth pass per shadowed light.
  Status render_shadow_maps(detail::Frame* f);
  Status draw_shadow_casters(const detail::Frame& f, Texture depth_map, const Mat4f& light_vp);
  // scene_render.cpp: the pass into the HDR target (the background, the
  // draws, the wireframe overlay), then the output transform.
  Status render_main_pass(detail::Frame* f);
  Status draw_background(const detail::Frame& f);
  Status draw_scene(detail::Frame* f);
  Status draw_wireframe(const detail::Frame& f);
  ToneMapDesc tone_map_desc() const;
  Status output_transform();
};

}  // namespace tessera::scene
