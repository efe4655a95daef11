// The benchmark scenes (bench_scenes.hpp), each generated exactly as
// docs/benchmarks.md defines it.
#include "bench_scenes.hpp"

#include <cmath>

#include "bench_shaders.hpp"
#include "model_scenes.hpp"
#include "crate.hpp"

namespace tessera::bench {

namespace {

constexpr uint32_t kWidth = 1920, kHeight = 1080;

struct Vertex {
  float x, y, z;
  float r, g, b, a;
};

// Colour of quad k: (32k + 31, 255 - 32k, 128, 255) / 255.
Vertex colored(float x, float y, float z, int k) {
  return {x, y, z, float(32 * k + 31) / 255.0f, float(255 - 32 * k) / 255.0f, 128.0f / 255.0f, 1.0f};
}

// A full-screen quad at NDC depth z as triangles (c0, c1, c2), (c0, c2, c3),
// corners (-1,-1), (1,-1), (1,1), (-1,1).
void add_quad(std::vector<Vertex>* out, const Vertex corners[4]) {
  for (int i : {0, 1, 2, 0, 2, 3}) out->push_back(corners[i]);
}

// A scene's kWidth x kHeight RGBA8 target, a D32F depth target where it
// tests depth, and the pass that clears both (the scenes' common rules) and
// stores colour alone.
struct FrameTargets {
  Texture color{}, depth{};

  Status create(Device& device, bool with_depth) {
    auto c = device.create_texture({.width = kWidth, .height = kHeight, .format = Format::kRGBA8_UNORM});
    if (!c) return c.error();
    color = *c;
    if (with_depth) {
      auto d = device.create_texture({.width = kWidth, .height = kHeight, .format = Format::kD32_FLOAT});
      if (!d) return d.error();
      depth = *d;
    }
    return {};
  }
  PassDesc clearing_pass() const {
    PassDesc pass;
    pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 1}};
    // Depth is transient: only the pass reads it, as on a tiling GPU.
    if (depth.valid()) pass.depth = {.texture = depth, .clear = true, .clear_depth = 1.0f, .store = false};
    return pass;
  }
};

class GeometryScene : public BenchScene {
 public:
  Status prepare(Device& device) override {
    if (Status s = targets_.create(device, depth_test_); !s) return s;
    auto vb = device.create_buffer({std::as_bytes(std::span(vertices_))});
    if (!vb) return vb.error();
    vb_ = *vb;
    if (!indices_.empty()) {
      auto ib = device.create_buffer({std::as_bytes(std::span(indices_))});
      if (!ib) return ib.error();
      ib_ = *ib;
    }
    auto p = device.create_pipeline(VertexColor_program(), pipeline_);
    if (!p) return p.error();
    pipe_ = *p;
    return {};
  }

  Status frame(Device& device) override {
    if (Status s = device.begin_pass(targets_.clearing_pass()); !s) return s;
    DrawDesc d;
    d.vertex_buffers[0] = {vb_, 0};
    if (!indices_.empty()) {
      d.index_buffer = ib_;
      d.index_type = IndexType::kUint32;
      d.count = uint32_t(indices_.size());
    } else {
      d.count = uint32_t(vertices_.size());
    }
    d.uniforms = as_bytes(uniforms_);
    if (Status s = device.draw(pipe_, d); !s) return s;
    return device.end_pass();
  }

  Result<Image> image(Device& device) const override { return device.read_image(targets_.color); }

 protected:
  std::vector<Vertex> vertices_;
  std::vector<uint32_t> indices_;
  PipelineDesc pipeline_;
  BenchUniforms uniforms_;
  bool depth_test_ = false;

 private:
  FrameTargets targets_;
  Buffer vb_{}, ib_{};
  Pipeline pipe_{};
};

class FillFlat : public GeometryScene {
 public:
  FillFlat() {
    for (int k = 0; k < 8; ++k) {
      const float z = 0.5f - 0.05f * float(k);
      const Vertex c[4] = {colored(-1, -1, z, k), colored(1, -1, z, k), colored(1, 1, z, k), colored(-1, 1, z, k)};
      add_quad(&vertices_, c);
    }
  }
};

class FillGouraud : public GeometryScene {
 public:
  FillGouraud() {
    for (int k = 0; k < 8; ++k) {
      const float z = 0.5f - 0.05f * float(k);
      const Vertex c[4] = {{-1, -1, z, 1, 0, 0, 1}, {1, -1, z, 0, 1, 0, 1}, {1, 1, z, 0, 0, 1, 1}, {-1, 1, z, 1, 1, 1, 1}};
      add_quad(&vertices_, c);
    }
  }
};

// Beyond the scenes' common definition: fill_blend's quads and blending (alpha 128, src x
// srcAlpha + dst x (1 - srcAlpha) on all four channels) with fill_flat's
// colour c_k instead of the texel times c_k.
class FillBlendFlat : public GeometryScene {
 public:
  FillBlendFlat() {
    for (int k = 0; k < 8; ++k) {
      const float z = 0.5f - 0.05f * float(k);
      Vertex c[4] = {colored(-1, -1, z, k), colored(1, -1, z, k), colored(1, 1, z, k), colored(-1, 1, z, k)};
      for (Vertex& v : c) v.a = 128.0f / 255.0f;
      add_quad(&vertices_, c);
    }
    pipeline_.blend[0] = {.enable = true,
                          .src_color = BlendFactor::kSrcAlpha,
                          .dst_color = BlendFactor::kOneMinusSrcAlpha,
                          .src_alpha = BlendFactor::kSrcAlpha,
                          .dst_alpha = BlendFactor::kOneMinusSrcAlpha};
  }
};

class DepthComplexity : public GeometryScene {
 public:
  DepthComplexity() {
    for (int k = 0; k < 16; ++k) {
      const float z = -0.9f + 0.1f * float(k);
      const int ck = k % 8;
      const Vertex c[4] = {colored(-1, -1, z, ck), colored(1, -1, z, ck), colored(1, 1, z, ck), colored(-1, 1, z, ck)};
      add_quad(&vertices_, c);
    }
    depth_test_ = true;
    pipeline_.depth = {.test = true, .write = true, .compare = Compare::kLess};
  }
};

class ManyTris : public GeometryScene {
 public:
  ManyTris() {
    vertices_.reserve(1001 * 501);
    for (int j = 0; j <= 500; ++j) {
      for (int i = 0; i <= 1000; ++i) {
        const double x = -1.6 + 3.2 * i / 1000.0, y = -0.9 + 1.8 * j / 500.0;
        const double z = -2.0 + 0.05 * sin(10 * x) * cos(10 * y);
        vertices_.push_back({float(x), float(y), float(z), float(i) / 1000.0f, float(j) / 500.0f,
                             128.0f / 255.0f, 1.0f});
      }
    }
    indices_.reserve(6u * 1000 * 500);
    for (uint32_t j = 0; j < 500; ++j) {
      for (uint32_t i = 0; i < 1000; ++i) {
        const uint32_t a = j * 1001 + i, b = a + 1, c = a + 1002, d = a + 1001;
        indices_.insert(indices_.end(), {a, b, c, a, c, d});
      }
    }
    depth_test_ = true;
    pipeline_.depth = {.test = true, .write = true, .compare = Compare::kLess};
    pipeline_.cull = Cull::kBack;
    pipeline_.front_face = FrontFace::kCounterClockwise;
    uniforms_.mvp = perspective(radians(48.455f), 16.0f / 9.0f, 0.1f, 10.0f);
  }
};

// The benchmark crate (bench/reference/crate.hpp) as a texture, its chain
// (where asked) made by generate_mipmaps, whose 2 x 2 box rounds as the
// crate's own chain does.
Result<Texture> make_crate(Device& device, bool mipmaps) {
  const glref::TextureLevel crate = glref::make_crate();
  auto t = device.create_texture({.width = uint32_t(crate.width), .height = uint32_t(crate.height),
                                  .format = Format::kRGBA8_UNORM, .mip_levels = mipmaps ? 0u : 1u});
  if (!t) return t.error();
  if (Status s = device.write_texture(*t, std::as_bytes(std::span(crate.rgba))); !s) return s.error();
  if (mipmaps)
    if (Status s = device.generate_mipmaps(*t); !s) return s.error();
  return *t;
}

struct TexVertex {
  float x, y, z;
  float r, g, b, a;
  float u, v;
};

// The crate through TexturedColor (the fill-rate quads: texel x c_k) or
// Textured (the landscape floor: the texel alone).
class TexturedScene : public BenchScene {
 public:
  Status prepare(Device& device) override {
    if (Status s = targets_.create(device, pipeline_.depth.test); !s) return s;
    auto t = make_crate(device, sampler_.mipmap_mode != MipmapMode::kNone);
    if (!t) return t.error();
    texture_ = *t;
    auto smp = device.create_sampler(sampler_);
    if (!smp) return smp.error();
    sampler_handle_ = *smp;
    // Textured's attributes are TexVertex without the colour.
    std::vector<float> plain;
    for (const TexVertex& v : vertices_) plain.insert(plain.end(), {v.x, v.y, v.z, v.u, v.v});
    auto vb = colored_ ? device.create_buffer({std::as_bytes(std::span(vertices_))})
                       : device.create_buffer({std::as_bytes(std::span(plain))});
    if (!vb) return vb.error();
    vb_ = *vb;
    auto ib = device.create_buffer({std::as_bytes(std::span(indices_))});
    if (!ib) return ib.error();
    ib_ = *ib;
    auto p = device.create_pipeline(colored_ ? TexturedColor_program() : Textured_program(), pipeline_);
    if (!p) return p.error();
    pipe_ = *p;
    return {};
  }

  Status frame(Device& device) override {
    if (Status s = device.begin_pass(targets_.clearing_pass()); !s) return s;
    DrawDesc d;
    d.vertex_buffers[0] = {vb_, 0};
    d.index_buffer = ib_;
    d.index_type = IndexType::kUint32;
    d.count = uint32_t(indices_.size());
    d.uniforms = as_bytes(uniforms_);
    d.textures[0] = texture_;
    d.samplers[0] = sampler_handle_;
    if (Status s = device.draw(pipe_, d); !s) return s;
    return device.end_pass();
  }

  Result<Image> image(Device& device) const override { return device.read_image(targets_.color); }

 protected:
  void add_vertex(const TexVertex& v) { vertices_.push_back(v); }
  std::vector<TexVertex> vertices_;
  std::vector<uint32_t> indices_;
  bool colored_ = true;  // TexturedColor, else Textured (the colour unused)
  PipelineDesc pipeline_;
  SamplerDesc sampler_;
  BenchUniforms uniforms_;

 private:
  FrameTargets targets_;
  Texture texture_{};
  Sampler sampler_handle_{};
  Buffer vb_{}, ib_{};
  Pipeline pipe_{};
};

// fill_tex_nearest, fill_tex_bilinear and fill_blend: 8 full-screen quads,
// uv (0,0) .. (7.5, 4.21875) so a texel is a pixel, colour c_k.
class FillTextured : public TexturedScene {
 public:
  FillTextured(Filter filter, bool blend) {
    static constexpr float kCorner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    static constexpr float kUv[4][2] = {{0, 0}, {7.5f, 0}, {7.5f, 4.21875f}, {0, 4.21875f}};
    for (int k = 0; k < 8; ++k) {
      const float z = 0.5f - 0.05f * float(k);
      const uint32_t base = uint32_t(vertices_.size());
      for (int c = 0; c < 4; ++c) {
        const Vertex col = colored(kCorner[c][0], kCorner[c][1], z, k);
        add_vertex({col.x, col.y, col.z, col.r, col.g, col.b, blend ? 128.0f / 255.0f : 1.0f, kUv[c][0], kUv[c][1]});
      }
      for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices_.push_back(base + i);
    }
    sampler_ = {.mag_filter = filter, .min_filter = filter, .mipmap_mode = MipmapMode::kNone};
    if (blend) pipeline_.blend[0] = kBlendAlpha;
  }
};

// The floor y = 0 from x = -1000 to 1000 and z = 10 to -2000, uv = (x / 2,
// z / 2), seen from (0, 1.5, 0) 12 degrees below the horizon.
class Landscape : public TexturedScene {
 public:
  Landscape(Filter filter, MipmapMode mips, float anisotropy) {
    static constexpr float kCorner[4][2] = {{-1000, 10}, {1000, 10}, {1000, -2000}, {-1000, -2000}};
    for (const auto& c : kCorner) add_vertex({c[0], 0, c[1], 1, 1, 1, 1, c[0] / 2, c[1] / 2});
    colored_ = false;  // fragment colour = the sampled texel
    indices_ = {0, 1, 2, 0, 2, 3};
    sampler_ = {.mag_filter = filter, .min_filter = filter, .mipmap_mode = mips, .max_anisotropy = anisotropy};
    pipeline_.depth = {.test = true, .write = true, .compare = Compare::kLess};
    uniforms_.mvp = landscape_mvp();
  }
};

constexpr double kFillFragments = 8.0 * kWidth * kHeight;

}  // namespace

Mat4f landscape_mvp() {
  const float pitch = radians(12.0f);
  const Mat4f view = look_at(Vec3f{0, 1.5f, 0}, Vec3f{0, 1.5f - std::sin(pitch), -std::cos(pitch)},
                             Vec3f{0, std::cos(pitch), -std::sin(pitch)});
  return perspective(radians(60.0f), 16.0f / 9.0f, 0.1f, 3000.0f) * view;
}

const std::vector<BenchSceneInfo>& bench_scenes() {
  static const std::vector<BenchSceneInfo> scenes = {
      {"fill_flat", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_gouraud", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_tex_nearest", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_tex_bilinear", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_blend", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_blend_flat", RateUnit::kMpixels, true, "", kFillFragments},
      {"depth_complexity", RateUnit::kFrames, true, "", 0},
      {"landscape_nearest", RateUnit::kFrames, true, "", 0},
      {"landscape_bilinear", RateUnit::kFrames, true, "", 0},
      {"landscape_trilinear", RateUnit::kFrames, true, "", 0},
      {"landscape_aniso16", RateUnit::kFrames, true, "", 0},
      {"many_tris", RateUnit::kMtriangles, true, "", 1e6},
  };
  static const std::vector<BenchSceneInfo> all = [] {
    std::vector<BenchSceneInfo> v = scenes;
    for (const ModelSceneSpec& m : model_scene_specs()) v.push_back({m.name, RateUnit::kFrames, true, "", 0});
    return v;
  }();
  return all;
}

std::unique_ptr<BenchScene> make_bench_scene(const std::string& name, const std::string& models_dir) {
  for (const ModelSceneSpec& m : model_scene_specs())
    if (name == m.name) return make_model_scene(m, models_dir);
  if (name == "fill_flat") return std::make_unique<FillFlat>();
  if (name == "fill_gouraud") return std::make_unique<FillGouraud>();
  if (name == "fill_blend_flat") return std::make_unique<FillBlendFlat>();
  if (name == "depth_complexity") return std::make_unique<DepthComplexity>();
  if (name == "many_tris") return std::make_unique<ManyTris>();
  if (name == "fill_tex_nearest") return std::make_unique<FillTextured>(Filter::kNearest, false);
  if (name == "fill_tex_bilinear") return std::make_unique<FillTextured>(Filter::kLinear, false);
  if (name == "fill_blend") return std::make_unique<FillTextured>(Filter::kLinear, true);
  if (name == "landscape_nearest") return std::make_unique<Landscape>(Filter::kNearest, MipmapMode::kNone, 1.0f);
  if (name == "landscape_bilinear") return std::make_unique<Landscape>(Filter::kLinear, MipmapMode::kNone, 1.0f);
  if (name == "landscape_trilinear")
    return std::make_unique<Landscape>(Filter::kLinear, MipmapMode::kLinear, 1.0f);
  if (name == "landscape_aniso16")
    return std::make_unique<Landscape>(Filter::kLinear, MipmapMode::kLinear, 16.0f);
  return nullptr;
}

}  // namespace tessera::bench
