// SceneRenderer's GPU-side resources (scene_render_state.hpp): the model's
// primitives as interleaved vertex buffers of SceneVertex (and their morph
// targets), its images as textures (sRGB for colours, linear for data) and
// samplers, the HDR and depth targets, the environment's maps and the
// background's pipeline, and the scene pipelines by key. Made by create
// and configure (scene_render.cpp); pipelines on first use in a frame.
#include <cstring>

#include "scene/scene_render_state.hpp"
#include "scene/sky_model.hpp"

namespace tessera::scene {

using detail::error;
using detail::GpuPrimitive;
using detail::PipelineKey;
using detail::SceneVertex;
using detail::ShaderModel;
using detail::ShadowMap;

SceneRenderer::State::~State() {
  if (device == nullptr) return;
  for (auto& m : meshes)
    for (auto& p : m) {
      (void)device->destroy(p.vertices);
      if (p.indexed) (void)device->destroy(p.indices);
    }
  for (Texture t : image_textures)
    if (t.valid()) (void)device->destroy(t);
  for (auto& [k, p] : pipelines) (void)device->destroy(p);
  destroy_targets();
  destroy_samplers();
  destroy_lighting();
  for (Sampler s : {env_sampler, lut_sampler, shadow_sampler})
    if (s.valid()) (void)device->destroy(s);
  for (ShadowMap& m : shadow_maps) (void)device->destroy(m.depth);
  if (white.valid()) (void)device->destroy(white);
  tone_mapper.reset();
}

// The HDR target (resolved when multisampled), its depth and the image,
// at the options' size and sample count.
Status SceneRenderer::State::make_targets(const RenderOptions& o) {
  auto make = [&](Format format, uint32_t samples, Texture* out) -> Status {
    auto t = device->create_texture({.width = o.width, .height = o.height, .format = format, .samples = samples});
    if (!t) return t.error();
    *out = *t;
    return {};
  };
  Status s = make(Format::kRGBA16_FLOAT, o.samples, &color);
  if (s) s = make(Format::kD32_FLOAT, o.samples, &depth);
  if (s && o.samples > 1 && o.keep_linear) s = make(Format::kRGBA16_FLOAT, 1, &resolved);
  if (s) s = make(Format::kRGBA8_SRGB, 1, &final_image);
  return s;
}

void SceneRenderer::State::destroy_targets() {
  for (Texture* t : {&color, &depth, &resolved, &final_image})
    if (t->valid()) (void)device->destroy(*t), *t = Texture{};
}

// The samplers of the file's textures (and of the white one), with the
// options' filter when it overrides theirs.
Status SceneRenderer::State::make_samplers(const RenderOptions& o) {
  auto ds = device->create_sampler(o.override_filter ? o.filter : SamplerDesc{});
  if (!ds) return ds.error();
  default_sampler = *ds;
  for (const TextureData& t : model->textures) {
    SamplerDesc s = t.sampler;
    if (o.override_filter) {
      s.mag_filter = o.filter.mag_filter;
      s.min_filter = o.filter.min_filter;
      s.mipmap_mode = o.filter.mipmap_mode;
      s.max_anisotropy = o.filter.max_anisotropy;
    }
    auto made = device->create_sampler(s);
    if (!made) return error(made.error().code, model->path + ": sampler: " + made.error().message);
    samplers.push_back(*made);
  }
  return {};
}

void SceneRenderer::State::destroy_samplers() {
  for (Sampler s : samplers) (void)device->destroy(s);
  samplers.clear();
  if (default_sampler.valid()) (void)device->destroy(default_sampler), default_sampler = Sampler{};
}

// The environment: the caller's, or the built-in sky and its sun; and
// the background pipeline that draws it.
Status SceneRenderer::State::make_lighting(const RenderOptions& o) {
  if (o.environment == nullptr && !o.sky) return {};
  Result<Environment> sky = Environment{};
  const Environment* e = o.environment;
  if (e == nullptr) {
    sky = prefilter_sky(SkyDesc{});
    if (!sky) return sky.error();
    e = &*sky;
    sun = sky_sun(SkyDesc{});
    // The background evaluates the sky itself (SkyUniforms::analytic).
    const detail::SkyModel m = detail::make_sky_model(SkyDesc{});
    auto rgb = [](const double (&c)[3]) { return Vec4f{float(c[0]), float(c[1]), float(c[2]), 0.0f}; };
    sky_model.analytic = 1;
    sky_model.haze = float(m.haze);
    sky_model.sun = rgb(m.sun);
    sky_model.zenith = rgb(m.zenith), sky_model.horizon = rgb(m.horizon), sky_model.band = rgb(m.band);
    sky_model.glow_wide = rgb(m.glow_wide), sky_model.glow_tight = rgb(m.glow_tight);
    sky_model.ground = rgb(m.ground);
  }
  auto up = scene::upload(*device, *e);
  if (!up) return up.error();
  env = *up;
  has_env = true;
  if (!o.environment_background) return {};
  // One triangle over the whole view, drawn first, neither testing nor
  // writing depth.
  const float corners[6] = {-1, -1, 3, -1, -1, 3};
  auto tri = device->create_buffer({.data = std::as_bytes(std::span(corners))});
  if (!tri) return tri.error();
  sky_triangle = *tri;
  PipelineDesc d{};
  d.bindings[0] = VertexBinding{.stride = 8};
  d.attributes[0] = VertexAttribute{.binding = 0, .format = VertexFormat::kFloat32x2, .offset = 0};
  d.attribute_count = 1;
  auto pipe = device->create_pipeline(detail::Sky_program(), d);
  if (!pipe) return pipe.error();
  sky_pipeline = *pipe;
  return {};
}

void SceneRenderer::State::destroy_lighting() {
  if (sky_pipeline.valid()) (void)device->destroy(sky_pipeline), sky_pipeline = Pipeline{};
  if (sky_triangle.valid()) (void)device->destroy(sky_triangle), sky_triangle = Buffer{};
  for (Texture* t : {&env.specular, &env.brdf_lut})
    if (t->valid()) (void)device->destroy(*t), *t = Texture{};
  env = {};
  has_env = false;
  sun = {};
  sky_model = {};
}

Result<Pipeline> SceneRenderer::State::pipeline(const PipelineKey& key) {
  if (auto it = pipelines.find(key); it != pipelines.end()) return it->second;
  PipelineDesc d{};
  d.topology = key.topology;
  d.cull = key.cull && !key.shadow ? Cull::kBack : Cull::kNone;
  d.front_face = key.clockwise ? FrontFace::kClockwise : FrontFace::kCounterClockwise;
  d.depth = DepthState{.test = true, .write = !key.blend, .compare = Compare::kLess};
  // Shadow casters move back by their slope (and a little more), so a
  // lit surface's own depth does not shadow it.
  if (key.shadow) d.depth.bias = DepthBias{.enable = true, .constant = 4.0f, .slope = 1.5f};
  d.affine = key.affine;
  if (key.wire) {
    // An edge's one-pixel quad reaches half a pixel into the triangles
    // beside it, whose depth may fall away faster than along the edge:
    // twice the slope, and a few steps more, keeps it in front of them.
    d.polygon_mode = PolygonMode::kLine;
    d.depth = DepthState{.test = true, .write = false, .compare = Compare::kLessEqual};
    d.depth.bias = DepthBias{.enable = true, .constant = -8.0f, .slope = -2.0f};
  }
  d.bindings[0] = VertexBinding{.stride = sizeof(SceneVertex)};
  const struct {
    uint32_t offset;
    VertexFormat format;
  } attrs[] = {
      {offsetof(SceneVertex, position), VertexFormat::kFloat32x3},
      {offsetof(SceneVertex, normal), VertexFormat::kFloat32x3},
      {offsetof(SceneVertex, tangent), VertexFormat::kFloat32x4},
      {offsetof(SceneVertex, uv0), VertexFormat::kFloat32x2},
      {offsetof(SceneVertex, uv1), VertexFormat::kFloat32x2},
      {offsetof(SceneVertex, color), VertexFormat::kFloat32x4},
      {offsetof(SceneVertex, joints0), VertexFormat::kFloat32x4},
      {offsetof(SceneVertex, weights0), VertexFormat::kFloat32x4},
      {offsetof(SceneVertex, joints1), VertexFormat::kFloat32x4},
      {offsetof(SceneVertex, weights1), VertexFormat::kFloat32x4},
      {offsetof(SceneVertex, vertex_id), VertexFormat::kFloat32x1},
  };
  for (uint32_t i = 0; i < std::size(attrs); ++i)
    d.attributes[i] = VertexAttribute{.binding = 0, .format = attrs[i].format, .offset = attrs[i].offset};
  d.attribute_count = uint32_t(std::size(attrs));
  // "Over" with coverage in alpha (a + dst.a (1 - a)), so that the
  // target holds colour premultiplied by coverage over its transparent
  // clear, as output_transform composites it.
  if (key.blend && !key.wire)
    d.blend[0] = BlendState{.enable = true,
                            .src_color = BlendFactor::kSrcAlpha,
                            .dst_color = BlendFactor::kOneMinusSrcAlpha,
                            .src_alpha = BlendFactor::kOne,
                            .dst_alpha = BlendFactor::kOneMinusSrcAlpha};
  auto p = device->create_pipeline(programs[size_t(key.program)], d);
  if (!p) return p.error();
  pipelines.emplace(key, *p);
  return *p;
}

Result<Texture> SceneRenderer::State::image_texture(int32_t image, bool srgb) {
  if (image < 0 || size_t(image) >= model->images.size())
    return error(ErrorCode::kInvalidArgument, model->path + ": texture image " + std::to_string(image) + " out of range");
  Texture& t = image_textures[size_t(image) * 2 + (srgb ? 1 : 0)];
  if (!t.valid()) {
    auto made = texture_from_image(*device, model->images[size_t(image)].image, {.srgb = srgb, .mipmaps = true});
    if (!made)
      return error(made.error().code, model->path + ": image '" + model->images[size_t(image)].name +
                                          "': " + made.error().message);
    t = *made;
  }
  return t;
}

Status SceneRenderer::State::upload(const Primitive& prim, GpuPrimitive* out) {
  const uint32_t n = prim.vertex_count;
  if (prim.positions.size() != n) return {};  // nothing to draw; out->count stays 0
  std::vector<SceneVertex> v(n);
  out->has_normals = prim.normals.size() == n;
  const size_t uv_sets = prim.texcoords.size();
  const bool colors = prim.colors.size() == n;
  const bool tangents = prim.tangents.size() == n;
  out->joint_sets = 0;
  for (size_t s = 0; s < 2 && s < prim.joints.size() && s < prim.weights.size(); ++s)
    if (prim.joints[s].size() == n && prim.weights[s].size() == n) out->joint_sets = uint32_t(s + 1);
  if (!prim.targets.empty() && n > (1u << 24))
    return error(ErrorCode::kUnsupported, model->path + ": a morphed primitive has " + std::to_string(n) +
                                              " vertices; at most 2^24");
  for (uint32_t i = 0; i < n; ++i) {
    SceneVertex& o = v[i];
    std::memset(&o, 0, sizeof o);
    o.position[0] = prim.positions[i].x, o.position[1] = prim.positions[i].y, o.position[2] = prim.positions[i].z;
    if (out->has_normals) o.normal[0] = prim.normals[i].x, o.normal[1] = prim.normals[i].y, o.normal[2] = prim.normals[i].z;
    if (tangents) {
      const Vec4f& t = prim.tangents[i];
      o.tangent[0] = t.x, o.tangent[1] = t.y, o.tangent[2] = t.z, o.tangent[3] = t.w;
    }
    if (uv_sets > 0 && prim.texcoords[0].size() == n) o.uv0[0] = prim.texcoords[0][i].x, o.uv0[1] = prim.texcoords[0][i].y;
    if (uv_sets > 1 && prim.texcoords[1].size() == n) o.uv1[0] = prim.texcoords[1][i].x, o.uv1[1] = prim.texcoords[1][i].y;
    const Vec4f c = colors ? prim.colors[i] : Vec4f{1, 1, 1, 1};
    o.color[0] = c.x, o.color[1] = c.y, o.color[2] = c.z, o.color[3] = c.w;
    for (uint32_t s = 0; s < out->joint_sets; ++s) {
      float* j = s == 0 ? o.joints0 : o.joints1;
      float* w = s == 0 ? o.weights0 : o.weights1;
      const Vec4f& wt = prim.weights[s][i];
      for (int k = 0; k < 4; ++k) j[k] = float(prim.joints[s][i][size_t(k)]);
      w[0] = wt.x, w[1] = wt.y, w[2] = wt.z, w[3] = wt.w;
    }
    o.vertex_id = float(i);
  }
  auto vb = device->create_buffer({.data = std::as_bytes(std::span(v))});
  if (!vb) return vb.error();
  out->vertices = *vb;
  if (!prim.indices.empty()) {
    auto ib = device->create_buffer({.data = std::as_bytes(std::span(prim.indices))});
    if (!ib) return ib.error();
    out->indices = *ib;
    out->indexed = true;
    out->count = uint32_t(prim.indices.size());
  } else {
    out->count = n;
  }
  for (const Primitive::Target& t : prim.targets) {
    constexpr size_t k = detail::kMorphFloats;
    std::vector<float> d(size_t(n) * k, 0.0f);
    for (size_t i = 0; i < n; ++i) {
      float* o = &d[i * k];
      if (t.positions.size() == n) o[0] = t.positions[i].x, o[1] = t.positions[i].y, o[2] = t.positions[i].z;
      if (t.normals.size() == n) o[3] = t.normals[i].x, o[4] = t.normals[i].y, o[5] = t.normals[i].z;
      if (t.tangents.size() == n) o[6] = t.tangents[i].x, o[7] = t.tangents[i].y, o[8] = t.tangents[i].z;
    }
    out->morph.push_back(std::move(d));
  }
  return {};
}

// The samplers of the environment, the BRDF table and the shadow maps.
Status SceneRenderer::State::make_fixed_samplers() {
  const SamplerDesc clamp_linear{.address_u = AddressMode::kClampToEdge, .address_v = AddressMode::kClampToEdge};
  auto es = device->create_sampler(clamp_linear);
  if (!es) return es.error();
  env_sampler = *es;
  SamplerDesc lut = clamp_linear;
  lut.mipmap_mode = MipmapMode::kNearest;
  auto ls = device->create_sampler(lut);
  if (!ls) return ls.error();
  lut_sampler = *ls;
  const SamplerDesc shadow{.mipmap_mode = MipmapMode::kNearest,
                           .address_u = AddressMode::kClampToBorder,
                           .address_v = AddressMode::kClampToBorder,
                           .border_color = {1, 1, 1, 1},
                           .compare_enable = true,
                           .compare = Compare::kLessEqual};
  auto ss = device->create_sampler(shadow);
  if (!ss) return ss.error();
  shadow_sampler = *ss;
  return {};
}

// The images the shaders sample, made now (textures cannot be written
// while a pass is open), in the colour space of their use; and every
// primitive's buffers.
Status SceneRenderer::State::upload_model() {
  image_textures.resize(model->images.size() * 2);
  for (const Material& mat : model->materials)
    for (const detail::MapSlot& m : detail::kMapSlots) {
      const TextureUse& use = mat.*m.use;
      if (!use.valid() || size_t(use.texture) >= model->textures.size()) continue;
      const int32_t image = model->textures[size_t(use.texture)].image;
      if (image < 0) continue;
      if (auto t = image_texture(image, m.srgb); !t) return t.error();
    }
  meshes.resize(model->meshes.size());
  for (size_t m = 0; m < model->meshes.size(); ++m) {
    meshes[m].resize(model->meshes[m].primitives.size());
    for (size_t p = 0; p < model->meshes[m].primitives.size(); ++p)
      if (Status s = upload(model->meshes[m].primitives[p], &meshes[m][p]); !s) return s;
  }
  return {};
}

}  // namespace tessera::scene
