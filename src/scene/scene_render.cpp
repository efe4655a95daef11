// SceneRenderer (scene_render.hpp): create and configure, and per frame
// render's steps in order: the pose, the camera and the draw list; the
// lights (scene_lights.cpp); each draw's material as uniforms and
// bindings; the shadow passes (scene_lights.cpp); one pass into the HDR
// target (the background, the draws, the wireframe overlay); and the tone
// map into the image. The GPU-side resources are scene_upload.cpp's.
#include "tessera/scene_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

#include "scene/scene_render_state.hpp"

namespace tessera::scene {

using detail::DrawItem;
using detail::error;
using detail::Frame;
using detail::GpuPrimitive;
using detail::PreparedDraw;
using detail::SceneUniforms;
using detail::ShaderModel;
using detail::transform_point;

namespace {

// The inverse transpose of m's upper 3 x 3 (as a Mat4f), for normals.
Mat4f normal_matrix(const Mat4f& m) {
  Mat4f inv;
  if (!invert(m, &inv)) return m;
  Mat4f r = transpose(inv);
  for (int i = 0; i < 3; ++i) r.m[3][i] = r.m[i][3] = 0.0f;
  r.m[3][3] = 1.0f;
  return r;
}

float determinant3(const Mat4f& m) {
  const auto& a = m.m;
  return a[0][0] * (a[1][1] * a[2][2] - a[2][1] * a[1][2]) - a[1][0] * (a[0][1] * a[2][2] - a[2][1] * a[0][2]) +
         a[2][0] * (a[0][1] * a[1][2] - a[1][1] * a[0][2]);
}

// KHR_texture_transform as two rows of a 2 x 3 matrix: T * R * S.
void uv_rows(const TextureUse& t, Vec4f* r0, Vec4f* r1) {
  if (!t.has_transform) {
    *r0 = {1, 0, 0, 0};
    *r1 = {0, 1, 0, 0};
    return;
  }
  const float c = float(tessera::cos(t.rotation)), s = float(tessera::sin(t.rotation));
  // The extension's matrix: [c s; -s c] * diag(scale), then the offset.
  *r0 = {c * t.uv_scale.x, s * t.uv_scale.y, t.offset.x, 0};
  *r1 = {-s * t.uv_scale.x, c * t.uv_scale.y, t.offset.y, 0};
}

// The Blinn-Phong exponent of a GGX roughness (brdf.hpp's phong_shininess).
float phong_shininess(float roughness) {
  const float r = std::clamp(roughness, 0.03f, 1.0f);
  const float a2 = r * r * r * r;
  return std::clamp(2.0f / a2 - 2.0f, 1.0f, 8192.0f);
}

// A material's factors as uniforms, for the shading model it is drawn with.
void material_uniforms(const Material& mat, const GpuPrimitive& gp, Shading shading, SceneUniforms* out) {
  SceneUniforms& u = *out;
  if (shading == Shading::kUnlit) u.flags |= detail::kFlagUnlit;
  if (!gp.has_normals) u.flags |= detail::kFlagFlatNormals;
  if (mat.alpha_mode == AlphaMode::kOpaque) u.flags |= detail::kFlagOpaque;
  if (mat.alpha_mode == AlphaMode::kMask) {
    u.flags |= detail::kFlagMask;
    u.alpha_cutoff = mat.alpha_cutoff;
  }
  u.base_color_factor = mat.base_color_factor;
  const float es = mat.emissive_strength;
  u.emissive = {mat.emissive_factor.x * es, mat.emissive_factor.y * es, mat.emissive_factor.z * es, 0};
  u.material = {mat.metallic_factor, mat.roughness_factor, mat.normal.valid() ? mat.normal.scale : mat.bump.scale,
                mat.occlusion.valid() ? mat.occlusion.scale : 1.0f};
  if (mat.shininess > 0.0f) {
    // OBJ's Blinn-Phong material as the file gives it.
    u.specular = {mat.specular_factor.x, mat.specular_factor.y, mat.specular_factor.z, mat.shininess};
  } else {
    // A metallic-roughness material: the shaders take the reflectance
    // from the base colour and the metal per texel; the exponent from
    // the roughness factor.
    u.specular = {0.04f, 0.04f, 0.04f, phong_shininess(mat.roughness_factor)};
    u.flags |= detail::kFlagSpecularFromMetal;
  }
  u.ambient.w = mat.light_map.valid() ? mat.light_map.scale : 1.0f;
}

// The options' values that no device call checks.
Status validate(const RenderOptions& o) {
  if (o.width == 0 || o.height == 0 || o.width > kMaxRenderTargetSize || o.height > kMaxRenderTargetSize)
    return error(ErrorCode::kInvalidSize,
                 "scene image size " + std::to_string(o.width) + "x" + std::to_string(o.height) + " is outside 1..16384");
  for (const auto& c : o.background)
    if (!(c >= 0.0f && c <= 1.0f))
      return error(ErrorCode::kInvalidArgument, "background colour channels must be within 0..1");
  for (const auto& c : o.wireframe_color)
    if (!std::isfinite(c)) return error(ErrorCode::kInvalidArgument, "wireframe colour must be finite");
  if (!(o.exposure > 0.0f) || !std::isfinite(o.exposure))
    return error(ErrorCode::kInvalidArgument, "exposure must be finite and above 0");
  if (!(o.environment_intensity >= 0.0f) || !std::isfinite(o.environment_intensity))
    return error(ErrorCode::kInvalidArgument, "environment intensity must be finite and at least 0");
  if (o.shadow_map_size < 16 || o.shadow_map_size > 8192)
    return error(ErrorCode::kInvalidSize, "shadow map size " + std::to_string(o.shadow_map_size) + " is outside 16..8192");
  return {};
}

// The scene the options name, or the file's default one.
Result<uint32_t> scene_index(const Model& model, const RenderOptions& o) {
  const int32_t scene = o.scene >= 0 ? o.scene : model.default_scene;
  if (scene < 0 || size_t(scene) >= model.scenes.size())
    return error(ErrorCode::kInvalidArgument, model.path + ": scene " + std::to_string(scene) +
                                                  " asked for, but the file has " + std::to_string(model.scenes.size()));
  return uint32_t(scene);
}

}  // namespace

SceneRenderer::SceneRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;
SceneRenderer::~SceneRenderer() = default;

bool shading_from_name(const std::string& name, Shading* out) {
  static constexpr std::pair<const char*, Shading> kNames[] = {
      {"default", Shading::kDefault}, {"unlit", Shading::kUnlit},   {"flat", Shading::kFlat},
      {"gouraud", Shading::kGouraud}, {"phong", Shading::kPhong}, {"pbr", Shading::kPbr}};
  for (const auto& [n, s] : kNames)
    if (name == n) {
      *out = s;
      return true;
    }
  return false;
}

const char* to_string(Shading s) {
  switch (s) {
    case Shading::kDefault: return "default";
    case Shading::kUnlit: return "unlit";
    case Shading::kFlat: return "flat";
    case Shading::kGouraud: return "gouraud";
    case Shading::kPhong: return "phong";
    case Shading::kPbr: return "pbr";
  }
  return "?";
}

Result<SceneRenderer> SceneRenderer::create(Device& device, const Model& model, const RenderOptions& options) {
  auto st = std::make_unique<State>();
  st->device = &device;
  st->model = &model;
  st->options = options;
  st->programs[size_t(ShaderModel::kFlat)] = detail::Flat_program();
  st->programs[size_t(ShaderModel::kGouraud)] = detail::Gouraud_program();
  st->programs[size_t(ShaderModel::kPhong)] = detail::Phong_program();
  st->programs[size_t(ShaderModel::kPbr)] = detail::Pbr_program();
  if (model.scenes.empty()) return error(ErrorCode::kInvalidArgument, model.path + ": the file has no scene");
  auto scene = scene_index(model, options);
  if (!scene) return scene.error();
  st->scene = *scene;
  if (Status s = validate(options); !s) return s.error();
  if (Status s = st->make_targets(options); !s) return s.error();
  auto tone_mapper = post::ToneMapper::create(device);
  if (!tone_mapper) return tone_mapper.error();
  st->tone_mapper.emplace(std::move(*tone_mapper));

  Image white{.width = 1, .height = 1, .channels = 4, .pixels = {255, 255, 255, 255}};
  auto w = texture_from_image(device, white, {.srgb = false, .mipmaps = false});
  if (!w) return w.error();
  st->white = *w;
  if (Status s = st->make_samplers(options); !s) return s.error();
  if (Status s = st->make_fixed_samplers(); !s) return s.error();
  if (Status s = st->make_lighting(options); !s) return s.error();
  if (Status s = st->upload_model(); !s) return s.error();
  return SceneRenderer(std::move(st));
}

Status SceneRenderer::configure(const RenderOptions& options) {
  State& st = *state_;
  if (Status s = validate(options); !s) return s;
  auto scene = scene_index(*st.model, options);
  if (!scene) return scene.error();
  const RenderOptions& old = st.options;
  const bool targets = options.width != old.width || options.height != old.height ||
                       options.samples != old.samples || options.keep_linear != old.keep_linear;
  const auto filter_key = [](const RenderOptions& o) {
    return std::make_tuple(o.override_filter, o.filter.mag_filter, o.filter.min_filter, o.filter.mipmap_mode,
                           o.filter.max_anisotropy);
  };
  const bool filters = filter_key(options) != filter_key(old);
  const bool lighting = options.environment != old.environment || options.sky != old.sky ||
                        options.environment_background != old.environment_background;
  // Each part is made anew beside the old one, which is destroyed only
  // once every new part is made: a failure leaves the renderer as it was.
  State fresh;
  fresh.device = st.device;
  fresh.model = st.model;
  Status made;
  if (targets) made = fresh.make_targets(options);
  if (made && filters) made = fresh.make_samplers(options);
  if (made && lighting) made = fresh.make_lighting(options);
  if (made) {
    if (targets) {
      std::swap(st.color, fresh.color), std::swap(st.depth, fresh.depth);
      std::swap(st.resolved, fresh.resolved), std::swap(st.final_image, fresh.final_image);
    }
    if (filters) std::swap(st.samplers, fresh.samplers), std::swap(st.default_sampler, fresh.default_sampler);
    if (lighting) {
      std::swap(st.sky_pipeline, fresh.sky_pipeline), std::swap(st.sky_triangle, fresh.sky_triangle);
      std::swap(st.env, fresh.env), std::swap(st.has_env, fresh.has_env), std::swap(st.sun, fresh.sun);
      std::swap(st.sky_model, fresh.sky_model);
    }
    if (*scene != st.scene) st.bounds_valid = false;
    st.scene = *scene;
    st.options = options;
  }
  // `fresh` now holds whichever parts are not in use and destroys them.
  return made;
}

const RenderOptions& SceneRenderer::options() const { return state_->options; }

Status SceneRenderer::render(const FrameOptions& frame) {
  State& st = *state_;
  Frame f;
  if (Status s = st.collect(frame, &f); !s) return s;
  st.collect_lights(&f);
  if (Status s = st.prepare_draws(&f); !s) return s;
  if (Status s = st.render_shadow_maps(&f); !s) return s;
  if (Status s = st.render_main_pass(&f); !s) return s;
  return st.output_transform();
}

// The frame's animation at its time (the rest pose without one).
Pose SceneRenderer::State::pose_at(const FrameOptions& frame) const {
  Pose pose = rest_pose(*model);
  if (frame.animation >= 0 && size_t(frame.animation) < model->animations.size())
    animate(*model, uint32_t(frame.animation), frame.time, &pose);
  return pose;
}

// The pose at the frame's time, the camera, the uniforms every draw
// starts from, and the draws: every primitive of every node of the scene,
// depth first.
Status SceneRenderer::State::collect(const FrameOptions& frame, Frame* f) {
  f->pose = pose_at(frame);
  if (Status s = set_camera(frame, f->pose); !s) return s;
  f->view_proj = camera.proj * camera.view;

  std::vector<DrawItem>& items = f->items;
  std::vector<uint32_t> stack(model->scenes[scene].nodes.rbegin(), model->scenes[scene].nodes.rend());
  while (!stack.empty()) {
    const uint32_t n = stack.back();
    stack.pop_back();
    const Node& node = model->nodes[n];
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    if (node.mesh < 0) continue;
    const Mesh& mesh = model->meshes[size_t(node.mesh)];
    for (uint32_t p = 0; p < mesh.primitives.size(); ++p) {
      const Primitive& prim = mesh.primitives[p];
      if (meshes[size_t(node.mesh)][p].count == 0) continue;
      const bool blend =
          prim.material >= 0 && model->materials[size_t(prim.material)].alpha_mode == AlphaMode::kBlend;
      const Vec3f centre = transform_point(f->pose.world[n], (prim.bounds_min + prim.bounds_max) * 0.5f);
      const Vec3f eye_space = transform_point(camera.view, centre);
      items.push_back({uint32_t(node.mesh), p, n, -eye_space.z, blend});
    }
  }
  // Opaque and MASK in the file's order, then BLEND far to near.
  std::stable_partition(items.begin(), items.end(), [](const DrawItem& d) { return !d.blend; });
  auto first_blend = std::find_if(items.begin(), items.end(), [](const DrawItem& d) { return d.blend; });
  std::stable_sort(first_blend, items.end(), [](const DrawItem& a, const DrawItem& b) { return a.depth > b.depth; });

  SceneUniforms& base = f->base;
  base = SceneUniforms{};
  base.view_proj = f->view_proj;
  base.eye = {camera.eye.x, camera.eye.y, camera.eye.z, 1};
  if (camera.proj.m[3][3] == 1.0f) {
    // Orthographic: every ray has the one direction, towards -view's z.
    const Mat4f& v = camera.view;
    base.eye = {v.m[0][2], v.m[1][2], v.m[2][2], 0};
  }
  if (has_env) {
    base.flags |= detail::kFlagEnvironment;
    const float k = options.environment_intensity;
    for (size_t i = 0; i < 9; ++i) {
      const Vec3f& c = env.irradiance_sh[i];
      base.irradiance_sh[i] = {c.x * k, c.y * k, c.z * k, 0};
    }
    base.env_max_lod = float(env.levels - 1);
    base.env_intensity = k;
  }
  return {};
}

// Each primitive's uniforms and bindings: its pose (skinning or the
// node's matrix, morph weights), its shading model and its material.
Status SceneRenderer::State::prepare_draws(Frame* f) {
  f->draws.clear();
  f->draws.reserve(f->items.size());
  // Reserved: the draws' uniforms point into these until the pass ends.
  frame_joints.clear();
  frame_joints.reserve(f->items.size());
  f->any_shadow_receiver = false;
  for (const DrawItem& item : f->items) {
    const Primitive& prim = model->meshes[item.mesh].primitives[item.primitive];
    static const Material kDefaultMaterial{};
    const Material& mat = prim.material >= 0 ? model->materials[size_t(prim.material)] : kDefaultMaterial;
    PreparedDraw pd{};
    pd.u = f->base;
    if (!pose_draw(*f, item, &pd)) continue;
    Shading shading = options.shading;
    if (prim.material >= 0 && size_t(prim.material) < options.material_shading.size() &&
        options.material_shading[size_t(prim.material)] != Shading::kDefault)
      shading = options.material_shading[size_t(prim.material)];
    if (mat.unlit) shading = Shading::kUnlit;
    pd.program = shading == Shading::kFlat      ? ShaderModel::kFlat
                 : shading == Shading::kGouraud ? ShaderModel::kGouraud
                 : shading == Shading::kPhong   ? ShaderModel::kPhong
                                                : ShaderModel::kPbr;
    material_uniforms(mat, meshes[item.mesh][item.primitive], shading, &pd.u);
    if (Status s = bind_maps(mat, prim, &pd); !s) return s;
    pd.cull = !mat.double_sided;
    pd.blend = item.blend;
    pd.casts = !item.blend && prim.topology >= Topology::kTriangleList && !mat.unlit;
    pd.item = size_t(&item - f->items.data());
    if (shading == Shading::kPhong || shading == Shading::kPbr) f->any_shadow_receiver = true;
    f->draws.push_back(pd);
  }
  return {};
}

// The node's transform or its skin's joints, and the active morph
// targets, into pd's uniforms. False when the skin has no joints: the
// primitive is not drawn.
bool SceneRenderer::State::pose_draw(const Frame& f, const DrawItem& item, PreparedDraw* pd) {
  const Node& node = model->nodes[item.node];
  const GpuPrimitive& gp = meshes[item.mesh][item.primitive];
  SceneUniforms& u = pd->u;
  const bool skinned = node.skin >= 0 && size_t(node.skin) < model->skins.size() && gp.joint_sets > 0;
  const Mat4f& world = f.pose.world[item.node];
  pd->mirrored = determinant3(world) < 0.0f;
  if (skinned) {
    frame_joints.push_back(joint_matrices(*model, uint32_t(node.skin), f.pose));
    const auto& joints = frame_joints.back();
    if (joints.empty()) return false;
    u.joints = joints.data();
    u.joint_count = uint32_t(joints.size());
    u.flags |= detail::kFlagSkinned | (gp.joint_sets > 1 ? detail::kFlagSkinned8 : 0);
    u.model = Mat4f::identity();
    u.normal_matrix = Mat4f::identity();
    pd->mirrored = determinant3(joints[0]) < 0.0f;
  } else {
    u.model = world;
    u.normal_matrix = normal_matrix(world);
  }
  if (!gp.morph.empty()) {
    const std::vector<float>& w = f.pose.weights[item.node];
    for (size_t t = 0; t < gp.morph.size() && t < w.size(); ++t) {
      if (w[t] == 0.0f || u.morph_count >= detail::kMaxShaderMorphTargets) continue;
      u.morph_targets[u.morph_count] = gp.morph[t].data();
      u.morph_weights[u.morph_count] = w[t];
      ++u.morph_count;
    }
  }
  return true;
}

// The material's maps into their slots (the white texture where there is
// none), and the environment's.
Status SceneRenderer::State::bind_maps(const Material& mat, const Primitive& prim, PreparedDraw* pd) {
  SceneUniforms& u = pd->u;
  DrawDesc& draw = pd->draw;
  for (uint32_t i = 0; i < kMaxTextureBindings; ++i) {
    draw.textures[i] = white;
    draw.samplers[i] = default_sampler;
  }
  for (const detail::MapSlot& m : detail::kMapSlots) {
    const TextureUse& use = mat.*m.use;
    if (!use.valid() || size_t(use.texture) >= model->textures.size()) continue;
    if (m.flag == detail::kFlagBumpTexture && (u.flags & detail::kFlagNormalTexture) != 0) continue;
    // An emissive map times a black factor adds nothing: not sampled.
    if (m.flag == detail::kFlagEmissiveTexture && u.emissive.x == 0.0f && u.emissive.y == 0.0f &&
        u.emissive.z == 0.0f)
      continue;
    // Normal and height maps need tangents to place them.
    if ((m.flag == detail::kFlagNormalTexture || m.flag == detail::kFlagBumpTexture) &&
        prim.tangents.size() != prim.vertex_count)
      continue;
    const TextureData& td = model->textures[size_t(use.texture)];
    if (td.image < 0) continue;
    auto tex = image_texture(td.image, m.srgb);
    if (!tex) return tex.error();
    draw.textures[m.slot] = *tex;
    draw.samplers[m.slot] = samplers[size_t(use.texture)];
    u.flags |= m.flag;
    uv_rows(use, &u.uv_row0[m.slot], &u.uv_row1[m.slot]);
    u.uv_row0[m.slot].w = use.texcoord == 1 ? 1.0f : 0.0f;
  }
  if (has_env) {
    draw.textures[detail::kSlotEnvironment] = env.specular;
    draw.samplers[detail::kSlotEnvironment] = env_sampler;
    draw.textures[detail::kSlotBrdfLut] = env.brdf_lut;
    draw.samplers[detail::kSlotBrdfLut] = lut_sampler;
  }
  return {};
}

// The output transform of the options: exposure and the curve, composited
// over the background colour; unlit shading shows the base colours as they
// are.
ToneMapDesc SceneRenderer::State::tone_map_desc() const {
  const bool unlit = options.shading == Shading::kUnlit;
  return {.exposure = unlit ? 1.0f : options.exposure,
          .curve = unlit ? post::ToneMap::kNone : options.tone_map,
          .composite = true,
          .background = options.background};
}

// One pass into the HDR target: the background, the draws, the overlay.
// Without keep_linear the target's tiles go straight into the image
// through the output transform, and the target itself is never stored.
Status SceneRenderer::State::render_main_pass(Frame* f) {
  PassDesc pass{};
  // Cleared to transparent: the output transform lays the background
  // colour under the tone-mapped scene.
  pass.color[0] = ColorAttachment{.texture = color, .clear = true, .clear_color = {0, 0, 0, 0}};
  if (!options.keep_linear) {
    pass.color[0].store = false;
    pass.color[0].output = final_image;
    pass.color[0].output_transform = tone_map_desc();
  }
  pass.depth = DepthAttachment{.texture = depth, .clear = true, .clear_depth = 1.0f, .store = false};
  if (Status s = device->begin_pass(pass); !s) return s;
  triangles = 0;
  Status failed = draw_background(*f);
  if (failed) failed = draw_scene(f);
  if (failed && options.wireframe) failed = draw_wireframe(*f);
  Status ended = device->end_pass();
  if (!failed) return failed;
  return ended;
}

// The environment behind the scene: one triangle over the view, each
// pixel's ray through the inverse view-projection.
Status SceneRenderer::State::draw_background(const Frame& f) {
  if (!sky_pipeline.valid()) return {};
  detail::SkyUniforms sky_u = sky_model;
  if (!invert(f.view_proj, &sky_u.inv_view_proj)) sky_u.inv_view_proj = Mat4f::identity();
  sky_u.eye = {camera.eye.x, camera.eye.y, camera.eye.z, 1};
  sky_u.intensity = options.environment_intensity;
  DrawDesc draw{};
  draw.vertex_buffers[0] = {sky_triangle, 0};
  draw.count = 3;
  draw.textures[0] = env.specular;
  draw.samplers[0] = env_sampler;
  draw.uniforms = as_bytes(sky_u);
  return device->draw(sky_pipeline, draw);
}

// Every prepared draw with the frame's lights and shadow maps; counts the
// triangles drawn. The draws keep these bindings for the overlay.
Status SceneRenderer::State::draw_scene(Frame* f) {
  for (PreparedDraw& pd : f->draws) {
    const DrawItem& item = f->items[pd.item];
    const Primitive& prim = model->meshes[item.mesh].primitives[item.primitive];
    const GpuPrimitive& gp = meshes[item.mesh][item.primitive];
    SceneUniforms& u = pd.u;
    u.lights = frame_lights.data();
    u.light_count = uint32_t(frame_lights.size());
    for (uint32_t k = 0; k < f->shadow_count; ++k) {
      pd.draw.textures[detail::kSlotShadow0 + k] = shadow_maps[k].depth;
      pd.draw.samplers[detail::kSlotShadow0 + k] = shadow_sampler;
    }
    auto pipe = pipeline({pd.program, prim.topology, pd.cull, pd.mirrored, pd.blend, false, options.affine});
    if (!pipe) return pipe.error();
    DrawDesc& draw = pd.draw;
    detail::bind_geometry(gp, &draw);
    draw.uniforms = as_bytes(u);
    if (Status s = device->draw(*pipe, draw); !s) return s;
    if (prim.topology == Topology::kTriangleList) triangles += gp.count / 3;
    if ((prim.topology == Topology::kTriangleStrip || prim.topology == Topology::kTriangleFan) && gp.count >= 3)
      triangles += gp.count - 2;
  }
  return {};
}

// The wireframe: each triangle primitive again, its edges in one unlit
// colour, posed and culled as it was drawn.
Status SceneRenderer::State::draw_wireframe(const Frame& f) {
  for (const PreparedDraw& pd : f.draws) {
    const DrawItem& item = f.items[pd.item];
    const Primitive& prim = model->meshes[item.mesh].primitives[item.primitive];
    if (prim.topology < Topology::kTriangleList) continue;
    SceneUniforms u = pd.u;
    u.flags = (u.flags & (detail::kFlagSkinned | detail::kFlagSkinned8)) | detail::kFlagUnlit | detail::kFlagOpaque |
              detail::kFlagConstantColor;
    const auto& c = options.wireframe_color;
    u.base_color_factor = {c[0], c[1], c[2], 1.0f};
    auto pipe =
        pipeline({ShaderModel::kPbr, prim.topology, pd.cull, pd.mirrored, false, false, options.affine, true});
    if (!pipe) return pipe.error();
    DrawDesc draw = pd.draw;
    draw.uniforms = as_bytes(u);
    if (Status s = device->draw(*pipe, draw); !s) return s;
  }
  return {};
}

// With keep_linear: the HDR target, resolved when multisampled, through
// the output transform into the image (without it the pass did that).
Status SceneRenderer::State::output_transform() {
  if (!options.keep_linear) return {};
  if (options.samples > 1)
    if (Status s = device->resolve(color, resolved); !s) return s;
  return tone_mapper->apply(options.samples > 1 ? resolved : color, final_image, tone_map_desc());
}

Result<Image> SceneRenderer::image() const { return state_->device->read_image(state_->final_image); }

Status SceneRenderer::read_image(Image* out) const {
  const State& st = *state_;
  out->width = st.options.width;
  out->height = st.options.height;
  out->channels = 4;
  out->pixels.resize(size_t(out->width) * out->height * 4);
  return st.device->read_texture(st.final_image, std::as_writable_bytes(std::span(out->pixels)));
}

Result<CameraState> SceneRenderer::frame_camera(const FrameOptions& frame) {
  State& st = *state_;
  const Pose pose = st.pose_at(frame);
  const CameraState last = st.camera;
  const Status s = st.set_camera(frame, pose);
  const CameraState made = st.camera;
  st.camera = last;
  if (!s) return s.error();
  return made;
}

Result<std::vector<float>> SceneRenderer::linear() const {
  const State& st = *state_;
  if (!st.options.keep_linear)
    return error(ErrorCode::kInvalidState,
                 "linear: the frame stays in the tiles; set RenderOptions::keep_linear to keep it");
  const size_t n = size_t(st.options.width) * st.options.height * 4;
  std::vector<std::byte> halves(n * 2);
  if (Status s = st.device->read_texture(st.options.samples > 1 ? st.resolved : st.color, halves); !s)
    return s.error();
  std::vector<float> out(n);
  for (size_t i = 0; i < n; ++i) {
    uint16_t h;
    std::memcpy(&h, &halves[i * 2], 2);
    out[i] = half_to_float(h);
  }
  return out;
}

const CameraState& SceneRenderer::camera() const { return state_->camera; }
uint64_t SceneRenderer::triangles() const { return state_->triangles; }

}  // namespace tessera::scene
