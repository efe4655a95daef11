// SceneRenderer (scene_render.hpp): a Model's primitives as interleaved
// vertex buffers of SceneVertex, its images as textures (sRGB for colours,
// linear for data), the environment's maps, and per frame a pose, a camera,
// a depth pass per shadowed light, one pass of draws into the HDR target,
// and the tone map into the image.
#include "tessera/scene_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <tuple>

#include "scene/scene_shader.hpp"
#include "tessera/animation.hpp"
#include "tessera/environment.hpp"
#include "tessera/post.hpp"

namespace tessera::scene {

namespace {

using detail::SceneUniforms;
using detail::SceneVertex;

Error error(ErrorCode code, const std::string& message) { return make_error(code, message); }

Vec3f transform_point(const Mat4f& m, Vec3f p) {
  const Vec4f r = m * Vec4f{p.x, p.y, p.z, 1.0f};
  return {r.x, r.y, r.z};
}

float length(Vec3f v) { return std::sqrt(dot(v, v)); }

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

// OpenGL's projections, clip z in [-w, w] as perspective() gives it.
Mat4f infinite_perspective(float fovy, float aspect, float near_z) {
  const float f = float(1.0 / tessera::tan(double(fovy) * 0.5));
  Mat4f p;
  p.m[0][0] = f / aspect;
  p.m[1][1] = f;
  p.m[2][2] = -1.0f;
  p.m[2][3] = -1.0f;
  p.m[3][2] = -2.0f * near_z;
  p.m[3][3] = 0.0f;
  return p;
}

Mat4f orthographic(float xmag, float ymag, float near_z, float far_z) {
  Mat4f p;
  p.m[0][0] = 1.0f / xmag;
  p.m[1][1] = 1.0f / ymag;
  p.m[2][2] = -2.0f / (far_z - near_z);
  p.m[3][2] = -(far_z + near_z) / (far_z - near_z);
  return p;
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

// The Blinn-Phong exponent of a GGX roughness (brdf.hpp's phong_shininess).
float phong_shininess(float roughness) {
  const float r = std::clamp(roughness, 0.03f, 1.0f);
  const float a2 = r * r * r * r;
  return std::clamp(2.0f / a2 - 2.0f, 1.0f, 8192.0f);
}

// World to shadow-map texture coordinates: clip space through the
// viewport's mapping (x right, y down, depth from 0 to 1).
Mat4f shadow_bias() {
  Mat4f b;
  b.m[0][0] = 0.5f, b.m[3][0] = 0.5f;
  b.m[1][1] = -0.5f, b.m[3][1] = 0.5f;
  b.m[2][2] = 0.5f, b.m[3][2] = 0.5f;
  return b;
}

struct DrawItem {
  uint32_t mesh, primitive, node;
  float depth;  // view-space distance of the bounds' centre, for sorting BLEND
  bool blend;
};

}  // namespace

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
  scene::EnvironmentTextures env{};
  bool has_env = false;
  SunLight sun{};
  Texture white;
  Sampler env_sampler, lut_sampler, shadow_sampler;
  std::optional<post::ToneMapper> tone_mapper;
  std::vector<ShadowMap> shadow_maps;
  std::vector<detail::SceneLight> frame_lights;
  std::vector<std::vector<GpuPrimitive>> meshes;
  std::vector<Texture> image_textures;  // per image: [2 i] linear, [2 i + 1] sRGB; invalid until used
  std::map<PipelineKey, Pipeline> pipelines;
  CameraState camera;
  uint64_t triangles = 0;
  // The framing camera's bounds and the moment they were taken at.
  bool bounds_valid = false;
  int32_t bounds_animation = -1;
  float bounds_time = 0.0f;
  Vec3f bounds_lo, bounds_hi;
  // Per-frame data the shader reads by address until end_pass.
  std::vector<std::vector<Mat4f>> frame_joints;

  ~State() {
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
  Status make_targets(const RenderOptions& o) {
    auto make = [&](Format format, uint32_t samples, Texture* out) -> Status {
      auto t = device->create_texture({.width = o.width, .height = o.height, .format = format, .samples = samples});
      if (!t) return t.error();
      *out = *t;
      return {};
    };
    Status s = make(Format::kRGBA16_FLOAT, o.samples, &color);
    if (s) s = make(Format::kD32_FLOAT, o.samples, &depth);
    if (s && o.samples > 1) s = make(Format::kRGBA16_FLOAT, 1, &resolved);
    if (s) s = make(Format::kRGBA8_SRGB, 1, &final_image);
    return s;
  }
  void destroy_targets() {
    for (Texture* t : {&color, &depth, &resolved, &final_image})
      if (t->valid()) (void)device->destroy(*t), *t = Texture{};
  }

  // The samplers of the file's textures (and of the white one), with the
  // options' filter when it overrides theirs.
  Status make_samplers(const RenderOptions& o) {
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
  void destroy_samplers() {
    for (Sampler s : samplers) (void)device->destroy(s);
    samplers.clear();
    if (default_sampler.valid()) (void)device->destroy(default_sampler), default_sampler = Sampler{};
  }

  // The environment: the caller's, or the built-in sky and its sun; and
  // the background pipeline that draws it.
  Status make_lighting(const RenderOptions& o) {
    if (o.environment == nullptr && !o.sky) return {};
    Result<Environment> sky = Environment{};
    const Environment* e = o.environment;
    if (e == nullptr) {
      sky = prefilter_sky(SkyDesc{});
      if (!sky) return sky.error();
      e = &*sky;
      sun = sky_sun(SkyDesc{});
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
  void destroy_lighting() {
    if (sky_pipeline.valid()) (void)device->destroy(sky_pipeline), sky_pipeline = Pipeline{};
    if (sky_triangle.valid()) (void)device->destroy(sky_triangle), sky_triangle = Buffer{};
    for (Texture* t : {&env.specular, &env.brdf_lut})
      if (t->valid()) (void)device->destroy(*t), *t = Texture{};
    env = {};
    has_env = false;
    sun = {};
  }

  Result<Pipeline> pipeline(const PipelineKey& key) {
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
    if (key.blend && !key.wire) d.blend[0] = kBlendAlpha;
    auto p = device->create_pipeline(programs[size_t(key.program)], d);
    if (!p) return p.error();
    pipelines.emplace(key, *p);
    return *p;
  }

  Result<Texture> image_texture(int32_t image, bool srgb) {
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

  Status upload(const Primitive& prim, GpuPrimitive* out) {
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

  // The world position of the node carrying camera `index` in the scene.
  int32_t camera_node(int32_t index) const {
    std::vector<uint32_t> stack(model->scenes[scene].nodes.rbegin(), model->scenes[scene].nodes.rend());
    while (!stack.empty()) {
      const uint32_t n = stack.back();
      stack.pop_back();
      if (model->nodes[n].camera == index) return int32_t(n);
      for (auto it = model->nodes[n].children.rbegin(); it != model->nodes[n].children.rend(); ++it) stack.push_back(*it);
    }
    return -1;
  }

  Status set_camera(const FrameOptions& f, const Pose& pose) {
    const float aspect = float(options.width) / float(options.height);
    if (f.camera >= 0) {
      if (size_t(f.camera) >= model->cameras.size())
        return error(ErrorCode::kInvalidArgument,
                     model->path + ": camera " + std::to_string(f.camera) + " asked for, but the file has " +
                         std::to_string(model->cameras.size()));
      const int32_t node = camera_node(f.camera);
      if (node < 0)
        return error(ErrorCode::kInvalidArgument, model->path + ": camera " + std::to_string(f.camera) +
                                                      " is on no node of scene " + std::to_string(scene));
      const Mat4f& world = pose.world[size_t(node)];
      // The camera looks down its local -Z; its node's scale is ignored.
      const Vec3f eye{world.m[3][0], world.m[3][1], world.m[3][2]};
      const Vec3f fwd = normalize(Vec3f{-world.m[2][0], -world.m[2][1], -world.m[2][2]});
      const Vec3f up = normalize(Vec3f{world.m[1][0], world.m[1][1], world.m[1][2]});
      camera.view = look_at(eye, eye + fwd, up);
      camera.eye = eye;
      camera.center = eye + fwd;
      const Camera& c = model->cameras[size_t(f.camera)];
      if (c.type == Camera::Type::kPerspective) {
        // The image's aspect, not the file's: the picture is not stretched.
        camera.proj = c.zfar > c.znear ? perspective(c.yfov, aspect, c.znear, c.zfar)
                                       : infinite_perspective(c.yfov, aspect, c.znear);
      } else {
        camera.proj = orthographic(c.ymag * aspect, c.ymag, c.znear, c.zfar > c.znear ? c.zfar : c.znear + 1000.0f);
      }
      return {};
    }
    // The framing camera, on the bounds at the framing time (kept while the
    // animation and that time stay: a sequence computes them once).
    const bool animated = f.animation >= 0 && size_t(f.animation) < model->animations.size();
    const int32_t anim = animated ? f.animation : -1;
    const float when = !animated ? 0.0f : std::isnan(f.framing_time) ? f.time : f.framing_time;
    if (!bounds_valid || bounds_animation != anim || !(bounds_time == when)) {
      Pose framing_pose;
      const Pose* bounds_pose = &pose;
      if (animated && !(when == f.time)) {
        framing_pose = rest_pose(*model);
        animate(*model, uint32_t(anim), when, &framing_pose);
        bounds_pose = &framing_pose;
      }
      if (!scene_bounds(*model, scene, *bounds_pose, &bounds_lo, &bounds_hi))
        bounds_lo = {-1, -1, -1}, bounds_hi = {1, 1, 1};
      bounds_valid = true;
      bounds_animation = anim;
      bounds_time = when;
    }
    const Vec3f lo = bounds_lo, hi = bounds_hi;
    const Vec3f mid = (lo + hi) * 0.5f;
    const bool targeted = std::isfinite(f.target.x) && std::isfinite(f.target.y) && std::isfinite(f.target.z);
    const Vec3f c = targeted ? f.target : mid;
    float r = length(hi - lo) * 0.5f;
    if (!(r > 1e-6f)) r = 1.0f;
    const float fovy = radians(45.0f);
    const double t = tessera::tan(double(fovy) * 0.5);
    const double th = t * aspect;
    const float pitch = std::clamp(f.pitch, -89.0f, 89.0f);
    const double yaw_r = radians(f.yaw), pitch_r = radians(pitch);
    const Vec3f dir{float(tessera::cos(pitch_r) * tessera::sin(yaw_r)), float(tessera::sin(pitch_r)),
                    float(tessera::cos(pitch_r) * tessera::cos(yaw_r))};
    // As close as keeps the eight corners of the bounds inside the view
    // from this direction (5% margin), and never inside the bounding sphere.
    const Vec3f right = normalize(cross(Vec3f{0, 1, 0}, dir));
    const Vec3f up = cross(dir, right);
    double fit = double(r) * 1.01;
    for (int k = 0; k < 8; ++k) {
      const Vec3f corner{(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
      const Vec3f p = corner - c;
      const double z = dot(p, dir);
      fit = std::max({fit, z + std::abs(dot(p, right)) / th * 1.05, z + std::abs(dot(p, up)) / t * 1.05});
    }
    const float d = f.distance > 0.0f ? f.distance : float(fit);
    camera.eye = c + dir * d;
    camera.center = c;
    camera.distance = d;
    camera.view = look_at(camera.eye, c, Vec3f{0, 1, 0});
    // Near and far around the bounds as seen from the eye (the distance
    // to their centre is d unless the target moved off it).
    const float dc = targeted ? length(camera.eye - mid) : d;
    const float near_z = std::max(dc - r * 1.5f, d * 0.002f);
    const float far_z = std::max(dc + r * 1.5f, near_z * 2.0f);
    camera.proj = perspective(fovy, aspect, near_z, far_z);
    return {};
  }
};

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

namespace {

// The texture slot and colour space of each material map.
struct MapSlot {
  const TextureUse Material::*use;
  uint32_t slot;
  bool srgb;
  uint32_t flag;
};
constexpr MapSlot kMapSlots[] = {
    {&Material::base_color, detail::kSlotBase, true, detail::kFlagBaseTexture},
    {&Material::emissive, detail::kSlotEmissive, true, detail::kFlagEmissiveTexture},
    {&Material::metallic_roughness, detail::kSlotMetalRough, false, detail::kFlagMetalRoughTexture},
    {&Material::normal, detail::kSlotNormal, false, detail::kFlagNormalTexture},
    {&Material::occlusion, detail::kSlotOcclusion, false, detail::kFlagOcclusionTexture},
    {&Material::light_map, detail::kSlotLightMap, true, detail::kFlagLightMap},
    {&Material::specular, detail::kSlotSpecular, true, detail::kFlagSpecularTexture},
    // A height map where there is no normal map.
    {&Material::bump, detail::kSlotNormal, false, detail::kFlagBumpTexture},
};

// The options' values that no device call checks.
Status validate(const RenderOptions& o) {
  if (o.width == 0 || o.height == 0 || o.width > kMaxRenderTargetSize || o.height > kMaxRenderTargetSize)
    return error(ErrorCode::kInvalidSize,
                 "scene image size " + std::to_string(o.width) + "x" + std::to_string(o.height) + " is outside 1..16384");
  for (const auto& c : o.background)
    if (!std::isfinite(c)) return error(ErrorCode::kInvalidArgument, "background colour must be finite");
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

}  // namespace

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
  const int32_t scene = options.scene >= 0 ? options.scene : model.default_scene;
  if (scene < 0 || size_t(scene) >= model.scenes.size())
    return error(ErrorCode::kInvalidArgument, model.path + ": scene " + std::to_string(scene) +
                                                  " asked for, but the file has " + std::to_string(model.scenes.size()));
  st->scene = uint32_t(scene);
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
  const SamplerDesc clamp_linear{.address_u = AddressMode::kClampToEdge, .address_v = AddressMode::kClampToEdge};
  auto es = device.create_sampler(clamp_linear);
  if (!es) return es.error();
  st->env_sampler = *es;
  SamplerDesc lut = clamp_linear;
  lut.mipmap_mode = MipmapMode::kNearest;
  auto ls = device.create_sampler(lut);
  if (!ls) return ls.error();
  st->lut_sampler = *ls;
  const SamplerDesc shadow{.mipmap_mode = MipmapMode::kNearest,
                           .address_u = AddressMode::kClampToBorder,
                           .address_v = AddressMode::kClampToBorder,
                           .border_color = {1, 1, 1, 1},
                           .compare_enable = true,
                           .compare = Compare::kLessEqual};
  auto ss = device.create_sampler(shadow);
  if (!ss) return ss.error();
  st->shadow_sampler = *ss;
  if (Status s = st->make_lighting(options); !s) return s.error();

  // The images the shaders sample, made now (textures cannot be written
  // while a pass is open), in the colour space of their use.
  st->image_textures.resize(model.images.size() * 2);
  for (const Material& mat : model.materials)
    for (const MapSlot& m : kMapSlots) {
      const TextureUse& use = mat.*m.use;
      if (!use.valid() || size_t(use.texture) >= model.textures.size()) continue;
      const int32_t image = model.textures[size_t(use.texture)].image;
      if (image < 0) continue;
      if (auto t = st->image_texture(image, m.srgb); !t) return t.error();
    }
  st->meshes.resize(model.meshes.size());
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    st->meshes[m].resize(model.meshes[m].primitives.size());
    for (size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
      if (Status s = st->upload(model.meshes[m].primitives[p], &st->meshes[m][p]); !s) return s.error();
  }
  return SceneRenderer(std::move(st));
}

Status SceneRenderer::configure(const RenderOptions& options) {
  State& st = *state_;
  if (Status s = validate(options); !s) return s;
  const Model& model = *st.model;
  const int32_t scene = options.scene >= 0 ? options.scene : model.default_scene;
  if (scene < 0 || size_t(scene) >= model.scenes.size())
    return error(ErrorCode::kInvalidArgument, model.path + ": scene " + std::to_string(scene) +
                                                  " asked for, but the file has " + std::to_string(model.scenes.size()));
  const RenderOptions& old = st.options;
  const bool targets = options.width != old.width || options.height != old.height || options.samples != old.samples;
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
    }
    if (scene != int32_t(st.scene)) st.bounds_valid = false;
    st.scene = uint32_t(scene);
    st.options = options;
  }
  // `fresh` now holds whichever parts are not in use and destroys them.
  return made;
}

const RenderOptions& SceneRenderer::options() const { return state_->options; }

namespace {

// The draw of one primitive: uniforms and bindings for its material.
struct PreparedDraw {
  SceneUniforms u;
  DrawDesc draw;
  ShaderModel program;
  bool cull, mirrored, blend, casts;
  size_t item;  // into the frame's items
};

}  // namespace

Status SceneRenderer::render(const FrameOptions& frame) {
  State& st = *state_;
  const Model& model = *st.model;
  Device& device = *st.device;
  Pose pose = rest_pose(model);
  if (frame.animation >= 0 && size_t(frame.animation) < model.animations.size())
    animate(model, uint32_t(frame.animation), frame.time, &pose);
  if (Status s = st.set_camera(frame, pose); !s) return s;
  const Mat4f view_proj = st.camera.proj * st.camera.view;

  // The draws: every primitive of every node of the scene, depth first.
  std::vector<DrawItem> items;
  std::vector<uint32_t> stack(model.scenes[st.scene].nodes.rbegin(), model.scenes[st.scene].nodes.rend());
  while (!stack.empty()) {
    const uint32_t n = stack.back();
    stack.pop_back();
    const Node& node = model.nodes[n];
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    if (node.mesh < 0) continue;
    const Mesh& mesh = model.meshes[size_t(node.mesh)];
    for (uint32_t p = 0; p < mesh.primitives.size(); ++p) {
      const Primitive& prim = mesh.primitives[p];
      if (st.meshes[size_t(node.mesh)][p].count == 0) continue;
      const bool blend = prim.material >= 0 && model.materials[size_t(prim.material)].alpha_mode == AlphaMode::kBlend;
      const Vec3f centre = transform_point(pose.world[n], (prim.bounds_min + prim.bounds_max) * 0.5f);
      const Vec3f eye_space = transform_point(st.camera.view, centre);
      items.push_back({uint32_t(node.mesh), p, n, -eye_space.z, blend});
    }
  }
  // Opaque and MASK in the file's order, then BLEND far to near.
  std::stable_partition(items.begin(), items.end(), [](const DrawItem& d) { return !d.blend; });
  auto first_blend = std::find_if(items.begin(), items.end(), [](const DrawItem& d) { return d.blend; });
  std::stable_sort(first_blend, items.end(), [](const DrawItem& a, const DrawItem& b) { return a.depth > b.depth; });

  // Lights: the file's; else the sky's sun; else a key and a fill light
  // fixed to the camera.
  std::vector<detail::SceneLight>& lights = st.frame_lights;
  lights.clear();
  std::vector<bool> spot_or_sun;  // may cast a shadow
  {
    std::vector<uint32_t> lit(model.scenes[st.scene].nodes.begin(), model.scenes[st.scene].nodes.end());
    for (size_t i = 0; i < lit.size(); ++i) {
      const Node& node = model.nodes[lit[i]];
      for (uint32_t c : node.children) lit.push_back(c);
      if (node.light < 0 || size_t(node.light) >= model.lights.size()) continue;
      const Light& L = model.lights[size_t(node.light)];
      const Mat4f& w = pose.world[lit[i]];
      detail::SceneLight o{};
      const Vec3f fwd = normalize(Vec3f{-w.m[2][0], -w.m[2][1], -w.m[2][2]});  // lights point down local -Z
      o.color = {L.color.x * L.intensity, L.color.y * L.intensity, L.color.z * L.intensity, L.range};
      if (L.type == Light::Type::kDirectional) {
        o.position = {-fwd.x, -fwd.y, -fwd.z, 0};
      } else {
        o.position = {w.m[3][0], w.m[3][1], w.m[3][2], 1};
        if (L.type == Light::Type::kSpot) {
          const float ci = float(tessera::cos(L.inner_cone)), co = float(tessera::cos(L.outer_cone));
          const float scale = 1.0f / std::max(0.001f, ci - co);
          o.spot = {fwd.x, fwd.y, fwd.z, scale};
          o.params.x = -co * scale;
        }
      }
      lights.push_back(o);
      spot_or_sun.push_back(L.type != Light::Type::kPoint);
    }
  }
  SceneUniforms base{};
  base.view_proj = view_proj;
  base.eye = {st.camera.eye.x, st.camera.eye.y, st.camera.eye.z, 1};
  if (st.camera.proj.m[3][3] == 1.0f) {
    // Orthographic: every ray has the one direction, towards -view's z.
    const Mat4f& v = st.camera.view;
    base.eye = {v.m[0][2], v.m[1][2], v.m[2][2], 0};
  }
  if (st.has_env) {
    base.flags |= detail::kFlagEnvironment;
    const float k = st.options.environment_intensity;
    for (size_t i = 0; i < 9; ++i) {
      const Vec3f& c = st.env.irradiance_sh[i];
      base.irradiance_sh[i] = {c.x * k, c.y * k, c.z * k, 0};
    }
    base.env_max_lod = float(st.env.levels - 1);
    base.env_intensity = k;
  }
  if (lights.empty()) {
    if (st.has_env && st.options.environment == nullptr) {
      const Vec3f d = st.sun.direction, c = st.sun.color;
      lights.push_back({{d.x, d.y, d.z, 0}, {c.x, c.y, c.z, 0}, {}, {0, -1, 0, 0}, {}});
      spot_or_sun.push_back(true);
    } else if (!st.has_env) {
      // Over the viewer's left shoulder, and a weaker fill from the right,
      // with a constant ambient.
      const Mat4f& v = st.camera.view;  // rows of its 3 x 3: right, up, back
      const Vec3f right{v.m[0][0], v.m[1][0], v.m[2][0]}, up{v.m[0][1], v.m[1][1], v.m[2][1]},
          back{v.m[0][2], v.m[1][2], v.m[2][2]};
      const Vec3f key = normalize(right * -0.45f + up * 0.65f + back * 0.6f);
      const Vec3f fill = normalize(right * 0.7f + up * -0.1f + back * 0.5f);
      const float pi = float(kPi);
      lights.push_back({{key.x, key.y, key.z, 0}, {0.75f * pi, 0.75f * pi, 0.72f * pi, 0}, {}, {0, -1, 0, 0}, {}});
      lights.push_back({{fill.x, fill.y, fill.z, 0}, {0.22f * pi, 0.23f * pi, 0.26f * pi, 0}, {}, {0, -1, 0, 0}, {}});
      spot_or_sun.push_back(false);
      spot_or_sun.push_back(false);
      base.ambient = {0.18f, 0.18f, 0.2f, 0};
    }
  } else if (!st.has_env) {
    base.ambient = {0.03f, 0.03f, 0.03f, 0};
  }

  // Each primitive's uniforms and bindings.
  std::vector<PreparedDraw> draws;
  draws.reserve(items.size());
  st.frame_joints.clear();
  st.frame_joints.reserve(items.size());
  bool any_shadow_receiver = false;
  for (const DrawItem& item : items) {
    const Node& node = model.nodes[item.node];
    const Primitive& prim = model.meshes[item.mesh].primitives[item.primitive];
    const GpuPrimitive& gp = st.meshes[item.mesh][item.primitive];
    static const Material kDefaultMaterial{};
    const Material& mat = prim.material >= 0 ? model.materials[size_t(prim.material)] : kDefaultMaterial;
    PreparedDraw pd{};
    pd.u = base;
    SceneUniforms& u = pd.u;
    const bool skinned = node.skin >= 0 && size_t(node.skin) < model.skins.size() && gp.joint_sets > 0;
    const Mat4f& world = pose.world[item.node];
    pd.mirrored = determinant3(world) < 0.0f;
    if (skinned) {
      st.frame_joints.push_back(joint_matrices(model, uint32_t(node.skin), pose));
      const auto& joints = st.frame_joints.back();
      if (joints.empty()) continue;
      u.joints = joints.data();
      u.joint_count = uint32_t(joints.size());
      u.flags |= detail::kFlagSkinned | (gp.joint_sets > 1 ? detail::kFlagSkinned8 : 0);
      u.model = Mat4f::identity();
      u.normal_matrix = Mat4f::identity();
      pd.mirrored = determinant3(joints[0]) < 0.0f;
    } else {
      u.model = world;
      u.normal_matrix = normal_matrix(world);
    }
    if (!gp.morph.empty()) {
      const std::vector<float>& w = pose.weights[item.node];
      for (size_t t = 0; t < gp.morph.size() && t < w.size(); ++t) {
        if (w[t] == 0.0f || u.morph_count >= detail::kMaxShaderMorphTargets) continue;
        u.morph_targets[u.morph_count] = gp.morph[t].data();
        u.morph_weights[u.morph_count] = w[t];
        ++u.morph_count;
      }
    }
    Shading shading = st.options.shading;
    if (prim.material >= 0 && size_t(prim.material) < st.options.material_shading.size() &&
        st.options.material_shading[size_t(prim.material)] != Shading::kDefault)
      shading = st.options.material_shading[size_t(prim.material)];
    if (mat.unlit) shading = Shading::kUnlit;
    pd.program = shading == Shading::kFlat      ? ShaderModel::kFlat
                 : shading == Shading::kGouraud ? ShaderModel::kGouraud
                 : shading == Shading::kPhong   ? ShaderModel::kPhong
                                                : ShaderModel::kPbr;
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
    DrawDesc& draw = pd.draw;
    for (uint32_t i = 0; i < kMaxTextureBindings; ++i) {
      draw.textures[i] = st.white;
      draw.samplers[i] = st.default_sampler;
    }
    bool failed_bind = false;
    Status bind_status;
    for (const MapSlot& m : kMapSlots) {
      const TextureUse& use = mat.*m.use;
      if (!use.valid() || size_t(use.texture) >= model.textures.size()) continue;
      if (m.flag == detail::kFlagBumpTexture && (u.flags & detail::kFlagNormalTexture) != 0) continue;
      // An emissive map times a black factor adds nothing: not sampled.
      if (m.flag == detail::kFlagEmissiveTexture && u.emissive.x == 0.0f && u.emissive.y == 0.0f &&
          u.emissive.z == 0.0f)
        continue;
      // Normal and height maps need tangents to place them.
      if ((m.flag == detail::kFlagNormalTexture || m.flag == detail::kFlagBumpTexture) &&
          prim.tangents.size() != prim.vertex_count)
        continue;
      const TextureData& td = model.textures[size_t(use.texture)];
      if (td.image < 0) continue;
      auto tex = st.image_texture(td.image, m.srgb);
      if (!tex) {
        bind_status = tex.error();
        failed_bind = true;
        break;
      }
      draw.textures[m.slot] = *tex;
      draw.samplers[m.slot] = st.samplers[size_t(use.texture)];
      u.flags |= m.flag;
      uv_rows(use, &u.uv_row0[m.slot], &u.uv_row1[m.slot]);
      u.uv_row0[m.slot].w = use.texcoord == 1 ? 1.0f : 0.0f;
    }
    if (failed_bind) return bind_status;
    if (st.has_env) {
      draw.textures[detail::kSlotEnvironment] = st.env.specular;
      draw.samplers[detail::kSlotEnvironment] = st.env_sampler;
      draw.textures[detail::kSlotBrdfLut] = st.env.brdf_lut;
      draw.samplers[detail::kSlotBrdfLut] = st.lut_sampler;
    }
    pd.cull = !mat.double_sided;
    pd.blend = item.blend;
    pd.casts = !item.blend && prim.topology >= Topology::kTriangleList && !mat.unlit;
    pd.item = size_t(&item - items.data());
    if (shading == Shading::kPhong || shading == Shading::kPbr) any_shadow_receiver = true;
    draws.push_back(pd);
  }

  // Shadow maps: a depth pass from each directional and spot light, over
  // the bounds of the scene as posed now.
  uint32_t shadow_count = 0;
  if (st.options.shadows && any_shadow_receiver) {
    Vec3f lo{-1, -1, -1}, hi{1, 1, 1};
    if (!scene_bounds(model, st.scene, pose, &lo, &hi)) lo = {-1, -1, -1}, hi = {1, 1, 1};
    const Vec3f centre = (lo + hi) * 0.5f;
    const float radius = std::max(length(hi - lo) * 0.5f, 1e-4f);
    for (size_t li = 0; li < lights.size() && shadow_count < detail::kMaxShadowMaps; ++li) {
      if (!spot_or_sun[li]) continue;
      detail::SceneLight& L = lights[li];
      const uint32_t size = L.position.w == 0.0f ? st.options.shadow_map_size
                                                 : std::max(16u, st.options.shadow_map_size / 2);
      Mat4f light_view, light_proj;
      float texel_world;
      if (L.position.w == 0.0f) {
        const Vec3f l = normalize(Vec3f{L.position.x, L.position.y, L.position.z});
        const Vec3f up = std::abs(l.y) > 0.99f ? Vec3f{0, 0, 1} : Vec3f{0, 1, 0};
        light_view = look_at(centre + l * (radius * 2.0f), centre, up);
        // The eight corners of the bounds in the light's view.
        float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f, z0 = 1e30f, z1 = -1e30f;
        for (int k = 0; k < 8; ++k) {
          const Vec3f c = transform_point(light_view, {(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y,
                                                       (k & 4) ? hi.z : lo.z});
          x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
          z0 = std::min(z0, c.z), z1 = std::max(z1, c.z);
        }
        const float half = std::max(x1 - x0, y1 - y0) * 0.5f * 1.02f;
        const float cx = (x0 + x1) * 0.5f, cy = (y0 + y1) * 0.5f;
        light_proj = orthographic(half, half, -z1 - radius * 0.02f, -z0 + radius * 0.02f);
        light_proj = light_proj * translate({-cx, -cy, 0});
        texel_world = 2.0f * half / float(size);
      } else {
        const Vec3f p{L.position.x, L.position.y, L.position.z};
        const Vec3f dir = normalize(Vec3f{L.spot.x, L.spot.y, L.spot.z});
        const Vec3f up = std::abs(dir.y) > 0.99f ? Vec3f{0, 0, 1} : Vec3f{0, 1, 0};
        light_view = look_at(p, p + dir, up);
        // The cone's half angle from its offset and scale: cos(outer) =
        // -offset / scale.
        const float cos_outer = std::clamp(-L.params.x / L.spot.w, 0.05f, 1.0f);
        const double outer = scene::acos(cos_outer);
        const float fovy = float(std::min(2.0 * outer + 0.05, 3.0));
        const float dist = length(centre - p);
        const float far_z = dist + radius;
        const float near_z = std::max(far_z * 0.002f, dist - radius);
        light_proj = perspective(fovy, 1.0f, near_z, far_z);
        texel_world = 2.0f * float(tessera::tan(fovy * 0.5)) * std::max(dist, near_z) / float(size);
      }
      if (shadow_count >= st.shadow_maps.size()) {
        auto t = device.create_texture({.width = size, .height = size, .format = Format::kD32_FLOAT});
        if (!t) return t.error();
        st.shadow_maps.push_back({*t, size});
      } else if (st.shadow_maps[shadow_count].size != size) {
        (void)device.destroy(st.shadow_maps[shadow_count].depth);
        auto t = device.create_texture({.width = size, .height = size, .format = Format::kD32_FLOAT});
        if (!t) return t.error();
        st.shadow_maps[shadow_count] = {*t, size};
      }
      const Mat4f light_vp = light_proj * light_view;
      PassDesc pass{};
      pass.color_count = 0;
      pass.depth = DepthAttachment{.texture = st.shadow_maps[shadow_count].depth, .clear = true, .clear_depth = 1.0f};
      if (Status s = device.begin_pass(pass); !s) return s;
      Status failed;
      for (size_t d = 0; d < draws.size() && failed; ++d) {
        const PreparedDraw& pd = draws[d];
        if (!pd.casts) continue;
        const DrawItem& item = items[pd.item];
        const Primitive& prim = model.meshes[item.mesh].primitives[item.primitive];
        const GpuPrimitive& gp = st.meshes[item.mesh][item.primitive];
        SceneUniforms u = pd.u;
        u.view_proj = light_vp;
        u.flags |= detail::kFlagDepthOnly;
        // Only MASK's cutout needs the base colour's alpha in a depth pass.
        if ((u.flags & detail::kFlagMask) == 0) u.flags &= ~detail::kFlagBaseTexture;
        u.light_count = 0;
        auto pipe = st.pipeline({ShaderModel::kPbr, prim.topology, pd.cull, pd.mirrored, false, true});
        if (!pipe) {
          failed = pipe.error();
          break;
        }
        DrawDesc draw = pd.draw;
        draw.vertex_buffers[0] = {gp.vertices, 0};
        if (gp.indexed) {
          draw.index_buffer = gp.indices;
          draw.index_type = IndexType::kUint32;
        }
        draw.count = gp.count;
        draw.uniforms = as_bytes(u);
        failed = device.draw(*pipe, draw);
      }
      Status ended = device.end_pass();
      if (!failed) return failed;
      if (!ended) return ended;
      L.shadow = shadow_bias() * light_vp;
      L.params.y = float(shadow_count);
      L.params.z = texel_world * 1.5f;
      L.params.w = 1.0f / float(size);
      ++shadow_count;
    }
  }

  PassDesc pass{};
  pass.color[0] = ColorAttachment{.texture = st.color, .clear = true, .clear_color = st.options.background};
  pass.depth = DepthAttachment{.texture = st.depth, .clear = true, .clear_depth = 1.0f, .store = false};
  if (Status s = device.begin_pass(pass); !s) return s;
  st.triangles = 0;
  Status failed;
  detail::SkyUniforms sky_u{};
  if (st.sky_pipeline.valid()) {
    if (!invert(view_proj, &sky_u.inv_view_proj)) sky_u.inv_view_proj = Mat4f::identity();
    sky_u.eye = {st.camera.eye.x, st.camera.eye.y, st.camera.eye.z, 1};
    sky_u.intensity = st.options.environment_intensity;
    DrawDesc draw{};
    draw.vertex_buffers[0] = {st.sky_triangle, 0};
    draw.count = 3;
    draw.textures[0] = st.env.specular;
    draw.samplers[0] = st.env_sampler;
    draw.uniforms = as_bytes(sky_u);
    failed = device.draw(st.sky_pipeline, draw);
  }
  for (size_t d = 0; d < draws.size() && failed; ++d) {
    PreparedDraw& pd = draws[d];
    const DrawItem& item = items[pd.item];
    const Primitive& prim = model.meshes[item.mesh].primitives[item.primitive];
    const GpuPrimitive& gp = st.meshes[item.mesh][item.primitive];
    SceneUniforms& u = pd.u;
    u.lights = lights.data();
    u.light_count = uint32_t(lights.size());
    for (uint32_t k = 0; k < shadow_count; ++k) {
      pd.draw.textures[detail::kSlotShadow0 + k] = st.shadow_maps[k].depth;
      pd.draw.samplers[detail::kSlotShadow0 + k] = st.shadow_sampler;
    }
    auto pipe = st.pipeline({pd.program, prim.topology, pd.cull, pd.mirrored, pd.blend, false, st.options.affine});
    if (!pipe) {
      failed = pipe.error();
      break;
    }
    DrawDesc& draw = pd.draw;
    draw.vertex_buffers[0] = {gp.vertices, 0};
    if (gp.indexed) {
      draw.index_buffer = gp.indices;
      draw.index_type = IndexType::kUint32;
    }
    draw.count = gp.count;
    draw.uniforms = as_bytes(u);
    if (Status s = device.draw(*pipe, draw); !s) {
      failed = s;
      break;
    }
    if (prim.topology == Topology::kTriangleList) st.triangles += gp.count / 3;
    if ((prim.topology == Topology::kTriangleStrip || prim.topology == Topology::kTriangleFan) && gp.count >= 3)
      st.triangles += gp.count - 2;
  }
  // The wireframe: each triangle primitive again, its edges in one
  // unlit colour, posed and culled as it was drawn.
  for (size_t d = 0; d < draws.size() && failed && st.options.wireframe; ++d) {
    const PreparedDraw& pd = draws[d];
    const DrawItem& item = items[pd.item];
    const Primitive& prim = model.meshes[item.mesh].primitives[item.primitive];
    if (prim.topology < Topology::kTriangleList) continue;
    SceneUniforms u = pd.u;
    u.flags = (u.flags & (detail::kFlagSkinned | detail::kFlagSkinned8)) | detail::kFlagUnlit | detail::kFlagOpaque |
              detail::kFlagConstantColor;
    const auto& c = st.options.wireframe_color;
    u.base_color_factor = {c[0], c[1], c[2], 1.0f};
    auto pipe = st.pipeline({ShaderModel::kPbr, prim.topology, pd.cull, pd.mirrored, false, false,
                             st.options.affine, true});
    if (!pipe) {
      failed = pipe.error();
      break;
    }
    DrawDesc draw = pd.draw;
    draw.uniforms = as_bytes(u);
    failed = device.draw(*pipe, draw);
  }
  Status ended = device.end_pass();
  if (!failed) return failed;
  if (!ended) return ended;
  if (st.options.samples > 1)
    if (Status s = device.resolve(st.color, st.resolved); !s) return s;
  const bool unlit = st.options.shading == Shading::kUnlit;
  return st.tone_mapper->apply(st.options.samples > 1 ? st.resolved : st.color, st.final_image,
                               {.exposure = unlit ? 1.0f : st.options.exposure,
                                .curve = unlit ? post::ToneMap::kNone : st.options.tone_map});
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
  Pose pose = rest_pose(*st.model);
  if (frame.animation >= 0 && size_t(frame.animation) < st.model->animations.size())
    animate(*st.model, uint32_t(frame.animation), frame.time, &pose);
  const CameraState last = st.camera;
  const Status s = st.set_camera(frame, pose);
  const CameraState made = st.camera;
  st.camera = last;
  if (!s) return s.error();
  return made;
}

Result<std::vector<float>> SceneRenderer::linear() const {
  const State& st = *state_;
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
