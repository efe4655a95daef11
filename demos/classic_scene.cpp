// The classic scene: meshes generated here, one draw per object, rendered
// with the Lit shader into RGBA8 with a D32F depth buffer; opaque objects
// first, then the transparent one, alpha-blended without depth writes.
#include "classic_scene.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "classic_shaders.hpp"

namespace tessera::demos {

namespace {

struct Vertex {
  Vec3f pos, normal, color;
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
};

Mesh make_floor(float half, int cells, Vec3f color) {
  Mesh m;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      float x = -half + 2 * half * float(i) / float(cells);
      float z = -half + 2 * half * float(j) / float(cells);
      m.vertices.push_back({{x, 0, z}, {0, 1, 0}, color});
    }
  }
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      uint32_t a = uint32_t(j * (cells + 1) + i), b = a + 1, c = a + uint32_t(cells) + 2, d = a + uint32_t(cells) + 1;
      // Counter-clockwise seen from above (+y).
      m.indices.insert(m.indices.end(), {a, d, c, a, c, b});
    }
  }
  return m;
}

Mesh make_cube(Vec3f color) {
  Mesh m;
  const Vec3f n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3f& f : n) {
    // Two axes spanning the face, so that (u, v, f) is right-handed.
    Vec3f u = std::abs(f.y) > 0.5f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    Vec3f v = cross(f, u);
    uint32_t base = uint32_t(m.vertices.size());
    const float s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : s) m.vertices.push_back({f * 0.5f + u * (0.5f * c[0]) + v * (0.5f * c[1]), f, color});
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

Mesh make_sphere(float radius, int slices, int stacks, Vec3f color) {
  Mesh m;
  for (int j = 0; j <= stacks; ++j) {
    double phi = kPi * j / stacks;
    for (int i = 0; i <= slices; ++i) {
      double theta = 2 * kPi * i / slices;
      Vec3f n{float(sin(phi) * cos(theta)), float(cos(phi)), float(-sin(phi) * sin(theta))};
      m.vertices.push_back({n * radius, n, color});
    }
  }
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      uint32_t a = uint32_t(j * (slices + 1) + i), b = a + 1, c = a + uint32_t(slices) + 2, d = a + uint32_t(slices) + 1;
      m.indices.insert(m.indices.end(), {a, d, c, a, c, b});
    }
  }
  return m;
}

Mesh make_torus(float major, float minor, int rings, int sides, Vec3f color) {
  Mesh m;
  for (int j = 0; j <= rings; ++j) {
    double u = 2 * kPi * j / rings;
    for (int i = 0; i <= sides; ++i) {
      double v = 2 * kPi * i / sides;
      Vec3f center{float(major * cos(u)), 0, float(major * sin(u))};
      Vec3f n{float(cos(v) * cos(u)), float(sin(v)), float(cos(v) * sin(u))};
      m.vertices.push_back({center + n * minor, n, color});
    }
  }
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < sides; ++i) {
      uint32_t a = uint32_t(j * (sides + 1) + i), b = a + 1, c = a + uint32_t(sides) + 2, d = a + uint32_t(sides) + 1;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  return m;
}

// The floor's texture: 256 x 256 stone tiles, four to a side, each with its
// own tint, grout between them and fine grain, so filtering shows: far
// away the grain must average out without moire, and the grout lines
// stay sharp only with anisotropic filtering. Integer hashing only, so
// the texels are the same everywhere.
std::vector<uint8_t> make_tiles() {
  constexpr int kSize = 256, kTile = 64;
  auto hash = [](uint32_t x) {
    x ^= x >> 16;
    x *= 0x7FEB352Du;
    x ^= x >> 15;
    x *= 0x846CA68Bu;
    return x ^ (x >> 16);
  };
  std::vector<uint8_t> t(size_t(kSize) * kSize * 4);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const int tx = x / kTile, ty = y / kTile, lx = x % kTile, ly = y % kTile;
      const bool grout = lx < 3 || ly < 3;
      const uint32_t tile = hash(uint32_t(tx * 7 + ty * 131 + 1));
      const int grain = int(hash(uint32_t(y * kSize + x) + 99) % 41) - 20;
      int r, g, b;
      if (grout) {
        r = 70, g = 66, b = 60;
      } else {
        const int tint = int(tile % 50);
        r = 190 - tint + grain, g = 176 - tint + grain, b = 150 - tint / 2 + grain;
      }
      uint8_t* p = &t[(size_t(y) * kSize + x) * 4];
      p[0] = uint8_t(std::clamp(r, 0, 255)), p[1] = uint8_t(std::clamp(g, 0, 255));
      p[2] = uint8_t(std::clamp(b, 0, 255)), p[3] = 255;
    }
  }
  return t;
}

template <class T>
std::span<const std::byte> bytes(const std::vector<T>& v) {
  return std::as_bytes(std::span<const T>(v));
}

struct Object {
  Mesh mesh;
  Mat4f model;
  Vec4f params;
  bool index16 = false;
  float opacity = 1.0f;  // below 1: blended over the opaque objects, after them
};

}  // namespace

struct ClassicScene::State {
  struct Draw {
    Buffer vb, ib;
    IndexType type;
    uint32_t count;
    LitUniforms u;
    bool transparent;
  };
  Device* device = nullptr;
  Texture color{}, depth{};
  Texture tiles{};
  Sampler floor_sampler{};
  Texture resolved{};  // multisampled scenes: the image
  uint32_t width = 0, height = 0;
  Format format = Format::kRGBA8_UNORM;
  Pipeline pipe{}, glass{};
  std::array<float, 4> sky{};
  std::vector<Draw> draws;

  ~State() {
    if (device == nullptr) return;
    for (const Draw& d : draws) {
      (void)device->destroy(d.vb);
      (void)device->destroy(d.ib);
    }
    (void)device->destroy(pipe);
    (void)device->destroy(glass);
    (void)device->destroy(color);
    (void)device->destroy(depth);
    (void)device->destroy(tiles);
    (void)device->destroy(floor_sampler);
    if (resolved.valid()) (void)device->destroy(resolved);
  }
};

ClassicScene::ClassicScene(std::unique_ptr<State> state) : state_(std::move(state)) {}
ClassicScene::ClassicScene(ClassicScene&&) noexcept = default;
ClassicScene& ClassicScene::operator=(ClassicScene&&) noexcept = default;
ClassicScene::~ClassicScene() = default;

Result<ClassicScene> ClassicScene::create(Device& device, const ClassicSceneOptions& options) {
  auto st = std::make_unique<State>();
  st->device = &device;
  if (!is_color_format(options.color_format) || options.color_format == Format::kR8_UNORM)
    return make_error(ErrorCode::kInvalidArgument, std::string("the classic scene renders to RGBA colour, not ") +
                                                       to_string(options.color_format));
  auto color = device.create_texture({.width = options.width, .height = options.height,
                                      .format = options.color_format, .samples = options.samples});
  if (!color) return color.error();
  st->color = *color;
  st->width = options.width, st->height = options.height, st->format = options.color_format;
  auto depth = device.create_texture({.width = options.width, .height = options.height,
                                      .format = Format::kD32_FLOAT, .samples = options.samples});
  if (!depth) return depth.error();
  st->depth = *depth;
  if (options.samples > 1) {
    auto resolved = device.create_texture({.width = options.width, .height = options.height,
                                           .format = options.color_format});
    if (!resolved) return resolved.error();
    st->resolved = *resolved;
  }
  // The floor's tiles, with their full mip chain.
  const std::vector<uint8_t> tiles = make_tiles();
  auto tex = device.create_texture({.width = 256, .height = 256, .format = Format::kRGBA8_UNORM, .mip_levels = 0});
  if (!tex) return tex.error();
  st->tiles = *tex;
  if (Status s = device.write_texture(st->tiles, bytes(tiles)); !s) return s.error();
  if (Status s = device.generate_mipmaps(st->tiles); !s) return s.error();
  auto smp = device.create_sampler(options.floor_sampler);
  if (!smp) return smp.error();
  st->floor_sampler = *smp;
  // Linear fog into the sky colour from 12 to 70 units from the eye: the
  // floor reaches the horizon before it fades.
  const std::array<float, 4> sky{0.45f, 0.6f, 0.8f, 1.0f};
  const Fog fog{.mode = FogMode::kLinear, .color = {sky[0], sky[1], sky[2]}, .start = 12.0f, .end = 70.0f};
  PipelineDesc opaque{.cull = Cull::kBack, .depth = {.test = true, .compare = Compare::kLess}};
  opaque.fog = fog;
  opaque.affine = options.affine;
  auto pipe = device.create_pipeline(Lit_program(), opaque);
  if (!pipe) return pipe.error();
  st->pipe = *pipe;
  // Transparent objects: blended over what is behind them, tested against
  // the opaque depth but not writing it.
  PipelineDesc glass = opaque;
  glass.depth.write = false;
  glass.blend[0] = kBlendAlpha;
  auto glass_pipe = device.create_pipeline(Lit_program(), glass);
  if (!glass_pipe) return glass_pipe.error();
  st->glass = *glass_pipe;
  st->sky = sky;

  std::vector<Object> objects;
  // The floor: 160 units a side in 1-unit cells, tiles 2 units across
  // (params.w: the texture's repeat per unit).
  objects.push_back({make_floor(80.0f, 160, {1.0f, 1.0f, 1.0f}), Mat4f::identity(), {0.0f, 0.1f, 16, 0.5f}});
  objects.push_back({make_cube({0.85f, 0.25f, 0.2f}),
                     translate({-1.7f, 0.6f, 0.2f}) * rotate(radians(30), {0, 1, 0}) * scale({1.2f, 1.2f, 1.2f}),
                     {0, 0.4f, 32, 0}, true});
  objects.push_back({make_sphere(0.85f, 64, 32, {0.2f, 0.45f, 0.9f}), translate({1.1f, 0.85f, 0.6f}),
                     {0, 0.6f, 64, 0}});
  objects.push_back({make_torus(0.9f, 0.3f, 64, 32, {0.95f, 0.75f, 0.25f}),
                     translate({0.2f, 0.9f, -2.2f}) * rotate(radians(60), normalize({1, 0, 0.4f})),
                     {0, 0.8f, 48, 0}});
  objects.push_back({make_sphere(0.35f, 32, 16, {0.3f, 0.8f, 0.4f}), translate({-0.3f, 0.35f, 1.6f}),
                     {0, 0.5f, 32, 0}});
  // A glass ball in front of the cube and the green ball, drawn last.
  objects.push_back({make_sphere(0.7f, 64, 32, {0.65f, 0.9f, 1.0f}), translate({-1.0f, 0.75f, 2.0f}),
                     {0, 0.9f, 96, 0}, false, 0.4f});

  const float aspect = float(options.width) / float(options.height);
  const Vec3f eye{0.0f, 3.0f, 6.5f};
  const Mat4f view_proj = perspective(radians(45), aspect, 0.1f, 100.0f) *
                          look_at(eye, {0.0f, 0.4f, -0.3f}, {0, 1, 0});
  const Vec3f light = normalize({0.5f, 1.0f, 0.35f});
  for (const Object& o : objects) {
    auto vb = device.create_buffer({bytes(o.mesh.vertices)});
    if (!vb) return vb.error();
    Result<Buffer> ib = Buffer{};
    if (o.index16) {
      std::vector<uint16_t> i16(o.mesh.indices.begin(), o.mesh.indices.end());
      ib = device.create_buffer({bytes(i16)});
    } else {
      ib = device.create_buffer({bytes(o.mesh.indices)});
    }
    if (!ib) {
      (void)device.destroy(*vb);
      return ib.error();
    }
    LitUniforms u;
    u.view_proj = view_proj;
    u.model = o.model;
    u.light_dir = {light.x, light.y, light.z, 0};
    u.eye = {eye.x, eye.y, eye.z, 1};
    u.base_color = {1, 1, 1, o.opacity};
    u.params = o.params;
    st->draws.push_back({*vb, *ib, o.index16 ? IndexType::kUint16 : IndexType::kUint32,
                         uint32_t(o.mesh.indices.size()), u, o.opacity < 1.0f});
  }
  return ClassicScene(std::move(st));
}

Status ClassicScene::render() {
  Device& device = *state_->device;
  PassDesc pass;
  pass.color[0] = {.texture = state_->color, .clear = true, .clear_color = state_->sky};
  pass.depth = {.texture = state_->depth, .clear = true, .clear_depth = 1.0f};
  if (Status s = device.begin_pass(pass); !s) return s;
  for (const State::Draw& d : state_->draws) {
    DrawDesc dd;
    dd.vertex_buffers[0] = {d.vb, 0};
    dd.index_buffer = d.ib;
    dd.index_type = d.type;
    dd.count = d.count;
    dd.uniforms = as_bytes(d.u);
    dd.textures[0] = state_->tiles;
    dd.samplers[0] = state_->floor_sampler;
    if (Status s = device.draw(d.transparent ? state_->glass : state_->pipe, dd); !s) {
      (void)device.end_pass();
      return s;
    }
  }
  if (Status s = device.end_pass(); !s) return s;
  if (state_->resolved.valid()) return device.resolve(state_->color, state_->resolved);
  return {};
}

Result<Image> ClassicScene::image() const {
  return state_->device->read_image(state_->resolved.valid() ? state_->resolved : state_->color);
}

Result<std::vector<std::byte>> ClassicScene::texels() const {
  std::vector<std::byte> out(size_t(state_->width) * state_->height * bytes_per_pixel(state_->format));
  const Texture image = state_->resolved.valid() ? state_->resolved : state_->color;
  if (Status s = state_->device->read_texture(image, out); !s) return s.error();
  return out;
}

Result<Image> render_classic_scene(Device& device, const ClassicSceneOptions& options) {
  auto scene = ClassicScene::create(device, options);
  if (!scene) return scene.error();
  if (Status s = scene->render(); !s) return s.error();
  return scene->image();
}

}  // namespace tessera::demos
