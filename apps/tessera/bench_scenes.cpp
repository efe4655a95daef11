// The benchmark scenes (bench_scenes.hpp), each generated exactly as
// SCENES.md defines it.
#include "bench_scenes.hpp"

#include <cmath>

#include "bench_shaders.hpp"

namespace tessera::app {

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

class GeometryScene : public BenchScene {
 public:
  Status prepare(Device& device) override {
    auto c = device.create_texture({.width = kWidth, .height = kHeight, .format = Format::kRGBA8_UNORM});
    if (!c) return c.error();
    color_ = *c;
    if (depth_test_) {
      auto d = device.create_texture({.width = kWidth, .height = kHeight, .format = Format::kD32_FLOAT});
      if (!d) return d.error();
      depth_ = *d;
    }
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
    PassDesc pass;
    pass.color[0] = {.texture = color_, .clear = true, .clear_color = {0, 0, 0, 1}};
    if (depth_test_) pass.depth = {.texture = depth_, .clear = true, .clear_depth = 1.0f};
    if (Status s = device.begin_pass(pass); !s) return s;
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

  Texture color() const override { return color_; }

 protected:
  std::vector<Vertex> vertices_;
  std::vector<uint32_t> indices_;
  PipelineDesc pipeline_;
  BenchUniforms uniforms_;
  bool depth_test_ = false;

 private:
  Texture color_{}, depth_{};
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

// Not in SCENES.md: fill_blend's quads and blending (alpha 128, src x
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

constexpr double kFillFragments = 8.0 * kWidth * kHeight;

}  // namespace

const std::vector<BenchSceneInfo>& bench_scenes() {
  static const std::vector<BenchSceneInfo> scenes = {
      {"fill_flat", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_gouraud", RateUnit::kMpixels, true, "", kFillFragments},
      {"fill_tex_nearest", RateUnit::kMpixels, false, "textures", kFillFragments},
      {"fill_tex_bilinear", RateUnit::kMpixels, false, "textures", kFillFragments},
      {"fill_blend", RateUnit::kMpixels, false, "textures and blending", kFillFragments},
      {"fill_blend_flat", RateUnit::kMpixels, true, "", kFillFragments},
      {"depth_complexity", RateUnit::kFrames, true, "", 0},
      {"landscape_nearest", RateUnit::kFrames, false, "textures", 0},
      {"landscape_bilinear", RateUnit::kFrames, false, "textures", 0},
      {"landscape_trilinear", RateUnit::kFrames, false, "textures and mipmaps", 0},
      {"landscape_aniso16", RateUnit::kFrames, false, "anisotropic filtering", 0},
      {"many_tris", RateUnit::kMtriangles, true, "", 1e6},
  };
  return scenes;
}

std::unique_ptr<BenchScene> make_bench_scene(const std::string& name) {
  if (name == "fill_flat") return std::make_unique<FillFlat>();
  if (name == "fill_gouraud") return std::make_unique<FillGouraud>();
  if (name == "fill_blend_flat") return std::make_unique<FillBlendFlat>();
  if (name == "depth_complexity") return std::make_unique<DepthComplexity>();
  if (name == "many_tris") return std::make_unique<ManyTris>();
  return nullptr;
}

}  // namespace tessera::app
