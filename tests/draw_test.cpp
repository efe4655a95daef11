// Vertex fetch and draw parameters end to end, each checked on the pixels
// they produce: index types, DrawDesc.first, base_vertex, strides, attribute
// offsets and formats, buffer view offsets, instancing, primitive restart,
// submission order, multiple and non-RGBA8 targets, D24S8 packing, viewport,
// depth range, scissor, statistics and update_buffer. Colours are exact
// (bytes in, the same bytes out) unless a tolerance is stated.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kW = 32, kH = 32;
constexpr uint32_t kRestart32 = 0xFFFFFFFFu;

using Rgba = std::array<uint8_t, 4>;
constexpr Rgba kRed{255, 0, 0, 255}, kGreen{0, 255, 0, 255}, kBlue{0, 0, 255, 255};
constexpr Rgba kYellow{255, 255, 0, 255}, kCyan{0, 255, 255, 255}, kMagenta{255, 0, 255, 255};

uint32_t pack(Rgba c) {
  return uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 | uint32_t(c[3]) << 24;
}

// Pixel rectangle [x0, x1) x [y0, y1). Drawn as triangles with integer
// corners, it covers exactly those pixels: the top-left rule gives the
// shared diagonal's pixels to one triangle only.
struct Rect {
  int x0, y0, x1, y1;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

void push_vertex(std::vector<float>& out, float x, float y, Rgba c, float z = 0.0f) {
  out.insert(out.end(), {x, y, z, 1.0f, c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, c[3] / 255.0f});
}

// Two counter-clockwise (front by default) triangles, 6 vertices.
void push_rect_list(std::vector<float>& out, Rect r, Rgba c, float z = 0.0f) {
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  push_vertex(out, x0, y0, c, z), push_vertex(out, x0, y1, c, z), push_vertex(out, x1, y1, c, z);
  push_vertex(out, x0, y0, c, z), push_vertex(out, x1, y1, c, z), push_vertex(out, x1, y0, c, z);
}

// Four corners in perimeter order, for indices (0, 1, 2, 0, 2, 3) or a fan.
void push_rect_quad(std::vector<float>& out, Rect r, Rgba c) {
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  push_vertex(out, x0, y0, c), push_vertex(out, x0, y1, c), push_vertex(out, x1, y1, c),
      push_vertex(out, x1, y0, c);
}

// Four corners in strip order (a zigzag).
void push_rect_strip(std::vector<float>& out, Rect r, Rgba c) {
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  push_vertex(out, x0, y0, c), push_vertex(out, x0, y1, c), push_vertex(out, x1, y0, c),
      push_vertex(out, x1, y1, c);
}

const std::vector<uint32_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

struct Expect {
  Rect rect;
  Rgba colour;
};

// Each pixel of an RGBA8 read-back is the colour of the last listed rect
// containing it, else `background`.
::testing::AssertionResult pixels_are(const std::vector<std::byte>& px, uint32_t w, uint32_t h,
                                      const std::vector<Expect>& rects, Rgba background = {0, 0, 0, 0}) {
  if (px.size() != size_t(w) * h * 4)
    return ::testing::AssertionFailure() << "no image (" << px.size() << " bytes)";
  std::ostringstream bad;
  int mismatches = 0;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      uint32_t want = pack(background);
      for (const Expect& e : rects)
        if (e.rect.contains(int(x), int(y))) want = pack(e.colour);
      const uint32_t got = rgba8_at(px, w, x, y);
      if (got != want && ++mismatches <= 5)
        bad << "\n  (" << x << ", " << y << "): got 0x" << std::hex << got << ", want 0x" << want << std::dec;
    }
  }
  if (mismatches == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << mismatches << " pixels differ" << bad.str();
}

class Draw : public ::testing::Test {
 protected:
  void SetUp() override { make_device({.threads = 2}); }
  void make_device(const DeviceDesc& desc) {
    auto d = Device::create(desc);
    ASSERT_TRUE(d.ok()) << d.error().message;
    dev_.emplace(std::move(*d));
  }
  Device& dev() { return *dev_; }

  template <class T>
  Buffer buffer(const std::vector<T>& data) {
    auto b = dev().create_buffer({std::as_bytes(std::span(data))});
    if (!b) {
      ADD_FAILURE() << "create_buffer: " << b.error().message;
      return {};
    }
    return *b;
  }
  Texture texture(uint32_t w, uint32_t h, Format f) {
    auto t = dev().create_texture({.width = w, .height = h, .format = f});
    if (!t) {
      ADD_FAILURE() << "create_texture: " << t.error().message;
      return {};
    }
    return *t;
  }
  Pipeline pipeline(const Program& program, const PipelineDesc& desc) {
    auto p = dev().create_pipeline(program, desc);
    if (!p) {
      ADD_FAILURE() << "create_pipeline: " << p.error().message;
      return {};
    }
    return *p;
  }
  std::vector<std::byte> read(Texture t, size_t bytes) {
    std::vector<std::byte> out(bytes);
    if (Status s = dev().read_texture(t, out); !s) {
      ADD_FAILURE() << "read_texture: " << s.error().message;
      out.clear();
    }
    return out;
  }
  void check(Status s, const char* what) {
    if (!s) ADD_FAILURE() << what << ": " << s.error().message;
  }

  // One pass: the draws in order, pipelines and buffers made beforehand.
  FrameStats run_pass(const PassDesc& pass, const std::vector<std::pair<Pipeline, DrawDesc>>& draws) {
    dev().reset_stats();
    check(dev().begin_pass(pass), "begin_pass");
    for (const auto& [pipe, desc] : draws) check(dev().draw(pipe, desc), "draw");
    check(dev().end_pass(), "end_pass");
    return dev().stats();
  }

  // A single-draw render through the shared helper.
  Rendered draw(DrawSpec d, TargetSpec t = TargetSpec{.width = kW, .height = kH}) {
    d.uniforms.mvp = window_to_clip(t.width, t.height);
    return render(dev(), t, std::span(&d, 1));
  }

  TestUniforms window_uniforms(uint32_t w = kW, uint32_t h = kH) {
    TestUniforms u;
    u.mvp = window_to_clip(w, h);
    return u;
  }

 private:
  std::optional<Device> dev_;
};

const Rect kA{2, 3, 12, 9}, kB{16, 4, 30, 14}, kC{5, 18, 20, 29};

// ---------------------------------------------------------------------------
// Indices

TEST_F(Draw, Uint16IndicesSelectTheirVertices) {
  // 400 vertices: quad B at 300..303, everything else a far-away decoy quad
  // A, so a misread index (8 bits, or pairs read as 32 bits) shows.
  std::vector<float> v;
  for (int i = 0; i < 100; ++i) push_rect_quad(v, kA, kRed);
  std::vector<float> b;
  push_rect_quad(b, kB, kGreen);
  std::copy(b.begin(), b.end(), v.begin() + 300 * kPosColorFloats);
  DrawSpec d{.program = ClipColor_program(),
             .vertices = v,
             .indices = {300, 301, 302, 300, 302, 303},
             .index_type = IndexType::kUint16};
  Rendered r = draw(d);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{kB, kGreen}}));
}

TEST_F(Draw, Uint32IndicesReachPast65535) {
  // Quad B at 70000..70003; a decoy quad A at 70000 - 65536 = 4464, where
  // indices truncated to 16 bits would land.
  constexpr uint32_t kBase = 70000, kDecoy = kBase - 65536;
  std::vector<float> v(size_t(kBase + 4) * kPosColorFloats, 0.0f);
  std::vector<float> a, b;
  push_rect_quad(a, kA, kRed);
  push_rect_quad(b, kB, kGreen);
  std::copy(a.begin(), a.end(), v.begin() + kDecoy * kPosColorFloats);
  std::copy(b.begin(), b.end(), v.begin() + kBase * kPosColorFloats);
  std::vector<uint32_t> idx;
  for (uint32_t i : kQuadIndices) idx.push_back(kBase + i);
  Rendered r =
      draw({.program = ClipColor_program(), .vertices = v, .indices = idx, .index_type = IndexType::kUint32});
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{kB, kGreen}}));
}

TEST_F(Draw, FirstSkipsIndicesOfEitherType) {
  // Indices of quad A then quad B; first = 6 starts at B's.
  std::vector<float> v;
  push_rect_quad(v, kA, kRed);
  push_rect_quad(v, kB, kGreen);
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
  for (IndexType t : {IndexType::kUint16, IndexType::kUint32}) {
    SCOPED_TRACE(t == IndexType::kUint16 ? "16-bit" : "32-bit");
    Rendered b = draw({.program = ClipColor_program(),
                       .vertices = v,
                       .indices = idx,
                       .index_type = t,
                       .first = 6,
                       .count = 6});
    ASSERT_EQ(b.color.size(), 1u);
    EXPECT_TRUE(pixels_are(b.color[0], kW, kH, {{kB, kGreen}}));
    Rendered a = draw({.program = ClipColor_program(),
                       .vertices = v,
                       .indices = idx,
                       .index_type = t,
                       .first = 0,
                       .count = 6});
    ASSERT_EQ(a.color.size(), 1u);
    EXPECT_TRUE(pixels_are(a.color[0], kW, kH, {{kA, kRed}}));
  }
}

TEST_F(Draw, IndexOffsetIsInBytes) {
  // index_offset moves the start of the index data by bytes, before first.
  std::vector<float> v;
  push_rect_quad(v, kA, kRed);
  push_rect_quad(v, kB, kGreen);
  push_rect_quad(v, kC, kBlue);
  const std::vector<uint16_t> idx = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 9, 10, 8, 10, 11};
  Buffer vb = buffer(v), ib = buffer(idx);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(ClipColor_program(), {});
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.index_buffer = ib;
  d.index_type = IndexType::kUint16;
  d.index_offset = 6 * sizeof(uint16_t);  // skips quad A's indices
  d.first = 6;                            // then quad B's
  d.count = 6;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  run_pass(pass, {{pipe, d}});
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kC, kBlue}}));
}

TEST_F(Draw, BaseVertexPositiveAndNegative) {
  // Quads A, B, C at vertices 0, 4, 8.
  std::vector<float> v;
  push_rect_quad(v, kA, kRed);
  push_rect_quad(v, kB, kGreen);
  push_rect_quad(v, kC, kBlue);
  struct Case {
    uint32_t first_vertex;  // of the quad the indices name
    int32_t base_vertex;
    Expect want;
  };
  const Case cases[] = {{0, 4, {kB, kGreen}},
                        {0, 8, {kC, kBlue}},
                        {8, -4, {kB, kGreen}},
                        {8, -8, {kA, kRed}},
                        {4, 0, {kB, kGreen}}};
  for (IndexType t : {IndexType::kUint16, IndexType::kUint32}) {
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(t == IndexType::kUint16 ? "16-bit" : "32-bit") + " indices from " +
                   std::to_string(c.first_vertex) + ", base_vertex " + std::to_string(c.base_vertex));
      std::vector<uint32_t> idx;
      for (uint32_t i : kQuadIndices) idx.push_back(c.first_vertex + i);
      Rendered r = draw({.program = ClipColor_program(),
                         .vertices = v,
                         .indices = idx,
                         .index_type = t,
                         .base_vertex = c.base_vertex});
      ASSERT_EQ(r.color.size(), 1u);
      EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {c.want}));
    }
  }
}

TEST_F(Draw, NonIndexedFirstSkipsVertices) {
  std::vector<float> v;
  push_rect_list(v, kA, kRed);
  push_rect_list(v, kB, kGreen);
  Rendered b = draw({.program = ClipColor_program(), .vertices = v, .first = 6, .count = 6});
  ASSERT_EQ(b.color.size(), 1u);
  EXPECT_TRUE(pixels_are(b.color[0], kW, kH, {{kB, kGreen}}));
  Rendered a = draw({.program = ClipColor_program(), .vertices = v, .first = 0, .count = 6});
  ASSERT_EQ(a.color.size(), 1u);
  EXPECT_TRUE(pixels_are(a.color[0], kW, kH, {{kA, kRed}}));
}

// ---------------------------------------------------------------------------
// Vertex layout

// 24 bytes a vertex: a NaN pad, RGBA8 colour at 4, a NaN pad, x and y at 12,
// a NaN pad; positions read as Float32x2 must get z = 0 and w = 1.
struct PackedVertex {
  float pad0;
  uint8_t rgba[4];
  float pad1;
  float x, y;
  float pad2;
};
static_assert(sizeof(PackedVertex) == 24);

PipelineDesc packed_layout() {
  PipelineDesc p;
  p.bindings[0] = {.stride = sizeof(PackedVertex)};
  p.attributes[0] = {.binding = 0, .format = VertexFormat::kFloat32x2, .offset = offsetof(PackedVertex, x)};
  p.attributes[1] = {.binding = 0, .format = VertexFormat::kUnorm8x4, .offset = offsetof(PackedVertex, rgba)};
  p.attribute_count = 2;
  p.depth = {.test = true, .write = true, .compare = Compare::kAlways};
  return p;
}

TEST_F(Draw, StridedAttributesWithPaddingOffsetsAndFormats) {
  // Two triangles of a rect with different colours; which pixel belongs to
  // which triangle the reference decides (the shared diagonal).
  const float nan = std::nanf("");
  const Rect r{3, 2, 27, 21};
  const float x0 = float(r.x0), y0 = float(r.y0), x1 = float(r.x1), y1 = float(r.y1);
  const Rgba c1{10, 130, 250, 255}, c2{201, 7, 99, 128};
  auto pv = [&](float x, float y, Rgba c) {
    return PackedVertex{nan, {c[0], c[1], c[2], c[3]}, nan, x, y, nan};
  };
  const std::vector<PackedVertex> v = {pv(x0, y0, c1), pv(x0, y1, c1), pv(x1, y1, c1),
                                       pv(x0, y0, c2), pv(x1, y1, c2), pv(x1, y0, c2)};
  Buffer vb = buffer(v);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Texture depth = texture(kW, kH, Format::kD32_FLOAT);
  Pipeline pipe = pipeline(ClipColor_program(), packed_layout());
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = 6;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  pass.depth = {.texture = depth, .clear_depth = 1.0f};
  run_pass(pass, {{pipe, d}});
  const auto px = read(color, kW * kH * 4);
  const auto dp = read(depth, kW * kH * 4);
  ASSERT_FALSE(px.empty());
  ASSERT_FALSE(dp.empty());

  RefTriangle t1, t2;
  t1.v[0] = {x0, y0}, t1.v[1] = {x0, y1}, t1.v[2] = {x1, y1};
  t2.v[0] = {x0, y0}, t2.v[1] = {x1, y1}, t2.v[2] = {x1, y0};
  int mismatches = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      const bool in1 = ref_covers(t1, int(x), int(y)), in2 = ref_covers(t2, int(x), int(y));
      ASSERT_FALSE(in1 && in2);
      const uint32_t want = in2 ? pack(c2) : in1 ? pack(c1) : 0u;
      float z;
      std::memcpy(&z, dp.data() + (size_t(y) * kW + x) * 4, 4);
      // z = 0 maps to depth 0.5; a missing z or w would not.
      const float want_z = in1 || in2 ? 0.5f : 1.0f;
      if ((rgba8_at(px, kW, x, y) != want || z != want_z) && ++mismatches <= 5)
        ADD_FAILURE() << "(" << x << ", " << y << "): colour 0x" << std::hex << rgba8_at(px, kW, x, y)
                      << " want 0x" << want << std::dec << ", depth " << z << " want " << want_z;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST_F(Draw, VertexBufferViewOffsetIsInBytes) {
  // 20 bytes of NaN, then rect B's six vertices: offset 20 starts there.
  std::vector<float> v(5, std::nanf(""));
  push_rect_list(v, kB, kMagenta);
  Buffer vb = buffer(v);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(ClipColor_program(), {});
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 5 * sizeof(float)};
  d.count = 6;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  run_pass(pass, {{pipe, d}});
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kB, kMagenta}}));
}

// ---------------------------------------------------------------------------
// Instancing

TEST_F(Draw, InstancingAdvancesPerInstanceAttributes) {
  // Binding 0: a 6x5 rect's positions (per vertex); binding 1 per instance:
  // {offset, colour}. Instance i draws the rect moved by its offset, in its
  // colour.
  const Rect base{1, 2, 7, 7};
  std::vector<float> pos;
  const float bx0 = float(base.x0), by0 = float(base.y0), bx1 = float(base.x1), by1 = float(base.y1);
  for (auto [x, y] : {std::pair{bx0, by0}, {bx0, by1}, {bx1, by1}, {bx0, by0}, {bx1, by1}, {bx1, by0}})
    pos.insert(pos.end(), {x, y, 0.0f, 1.0f});
  const int offsets[4][2] = {{0, 0}, {10, 3}, {20, 20}, {4, 14}};
  const Rgba colours[4] = {kRed, kGreen, kBlue, kYellow};
  std::vector<float> inst;
  for (int i = 0; i < 4; ++i) {
    inst.insert(inst.end(), {float(offsets[i][0]), float(offsets[i][1]), 0.0f, 0.0f});
    for (uint8_t c : colours[i]) inst.push_back(c / 255.0f);
  }
  PipelineDesc pd;
  pd.bindings[0] = {.stride = 16};
  pd.bindings[1] = {.stride = 32, .per_instance = true};
  pd.attributes[0] = {.binding = 0, .format = VertexFormat::kFloat32x4, .offset = 0};   // pos
  pd.attributes[1] = {.binding = 1, .format = VertexFormat::kFloat32x4, .offset = 16};  // color
  pd.attributes[2] = {.binding = 1, .format = VertexFormat::kFloat32x4, .offset = 0};   // offset
  pd.attribute_count = 3;
  Buffer vb = buffer(pos), ib = buffer(inst);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(Instanced_program(), pd);
  const TestUniforms u = window_uniforms();
  auto moved = [&](int i) {
    return Rect{base.x0 + offsets[i][0], base.y0 + offsets[i][1], base.x1 + offsets[i][0],
                base.y1 + offsets[i][1]};
  };
  struct Case {
    uint32_t first_instance, instance_count;
  };
  for (Case c : {Case{0, 3}, Case{1, 3}, Case{0, 4}}) {
    SCOPED_TRACE("instances " + std::to_string(c.first_instance) + " + " + std::to_string(c.instance_count));
    DrawDesc d;
    d.vertex_buffers[0] = {vb, 0};
    d.vertex_buffers[1] = {ib, 0};
    d.count = 6;
    d.instance_count = c.instance_count;
    d.first_instance = c.first_instance;
    d.uniforms = as_bytes(u);
    PassDesc pass;
    pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
    const FrameStats s = run_pass(pass, {{pipe, d}});
    std::vector<Expect> want;
    for (uint32_t i = c.first_instance; i < c.first_instance + c.instance_count; ++i)
      want.push_back({moved(int(i)), colours[i]});
    EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, want));
    EXPECT_EQ(s.primitives_in, 2u * c.instance_count);
  }
}

// ---------------------------------------------------------------------------
// Primitive restart

TEST_F(Draw, PrimitiveRestartSplitsStripsAndFans) {
  // Two quads of four vertices each, separated by restart indices (also one
  // leading, one doubled, one trailing): each run makes its own two
  // triangles, and nothing joins the quads.
  for (Topology topo : {Topology::kTriangleStrip, Topology::kTriangleFan}) {
    std::vector<float> v;
    if (topo == Topology::kTriangleStrip) {
      push_rect_strip(v, kA, kCyan);
      push_rect_strip(v, kC, kYellow);
    } else {
      push_rect_quad(v, kA, kCyan);
      push_rect_quad(v, kC, kYellow);
    }
    for (IndexType t : {IndexType::kUint16, IndexType::kUint32}) {
      SCOPED_TRACE(std::string(topo == Topology::kTriangleStrip ? "strip" : "fan") +
                   (t == IndexType::kUint16 ? ", 16-bit" : ", 32-bit"));
      // render() narrows the indices for 16 bits, so 0xFFFFFFFF becomes 0xFFFF.
      const uint32_t R = kRestart32;
      const std::vector<uint32_t> idx = {R, 0, 1, 2, 3, R, R, 4, 5, 6, 7, R};
      Rendered r = draw({.program = ClipColor_program(),
                         .pipeline = {.topology = topo, .primitive_restart = true},
                         .vertices = v,
                         .indices = idx,
                         .index_type = t});
      ASSERT_EQ(r.color.size(), 1u);
      EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{kA, kCyan}, {kC, kYellow}}));
      EXPECT_EQ(r.stats.primitives_in, 4u) << "two triangles per run";
      EXPECT_EQ(r.stats.pixels_written, uint64_t(10 * 6 + 15 * 11));
    }
  }
}

// ---------------------------------------------------------------------------
// Passes with several draws

TEST_F(Draw, DrawsInOnePassKeepSubmissionOrder) {
  // Eight overlapping rects on a 64x64 target in 16x16 tiles, one draw each,
  // no depth: every pixel shows the last rect covering it, on any tile.
  make_device({.threads = 2, .tile_size = 16});
  constexpr uint32_t kS = 64;
  const Rgba colours[8] = {
      kRed, kGreen, kBlue, kYellow, kCyan, kMagenta, {128, 64, 32, 255}, {255, 255, 255, 255}};
  std::vector<Expect> want;
  for (int i = 0; i < 8; ++i)
    want.push_back({Rect{3 + 6 * i, 2 + 5 * i, 30 + 4 * i, 26 + 4 * i}, colours[i]});
  std::vector<Buffer> vbs;
  for (const Expect& e : want) {
    std::vector<float> v;
    push_rect_list(v, e.rect, e.colour);
    vbs.push_back(buffer(v));
  }
  Texture color = texture(kS, kS, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(ClipColor_program(), {});
  const TestUniforms u = window_uniforms(kS, kS);
  std::vector<std::pair<Pipeline, DrawDesc>> draws;
  for (Buffer vb : vbs) {
    DrawDesc d;
    d.vertex_buffers[0] = {vb, 0};
    d.count = 6;
    d.uniforms = as_bytes(u);
    draws.push_back({pipe, d});
  }
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  run_pass(pass, draws);
  EXPECT_TRUE(pixels_are(read(color, kS * kS * 4), kS, kS, want));
  // Reversed, the first rect ends on top.
  std::reverse(draws.begin(), draws.end());
  std::reverse(want.begin(), want.end());
  run_pass(pass, draws);
  EXPECT_TRUE(pixels_are(read(color, kS * kS * 4), kS, kS, want));
}

// Renders two draws with a pipeline created between them, inside the pass,
// and says whether both landed. A pipeline created mid-pass must not
// disturb the draws already recorded.
bool pipelines_created_mid_pass_render() {
  auto dev = Device::create({.threads = 2});
  if (!dev) return false;
  std::vector<float> a, b;
  push_rect_list(a, kA, kRed);
  push_rect_list(b, kB, kGreen);
  auto va = dev->create_buffer({std::as_bytes(std::span(a))});
  auto vb = dev->create_buffer({std::as_bytes(std::span(b))});
  auto color = dev->create_texture({.width = kW, .height = kH});
  if (!va || !vb || !color) return false;
  TestUniforms u;
  u.mvp = window_to_clip(kW, kH);
  PassDesc pass;
  pass.color[0] = {.texture = *color, .clear_color = {0, 0, 0, 0}};
  if (!dev->begin_pass(pass)) return false;
  for (auto [buf, n] : {std::pair{*va, 1}, std::pair{*vb, 8}}) {
    // Several pipelines, so that the device's tables must grow.
    Pipeline p{};
    for (int i = 0; i < n; ++i) {
      auto made = dev->create_pipeline(ClipColor_program(), {});
      if (!made) return false;
      p = *made;
    }
    DrawDesc d;
    d.vertex_buffers[0] = {buf, 0};
    d.count = 6;
    d.uniforms = as_bytes(u);
    if (!dev->draw(p, d)) return false;
  }
  if (!dev->end_pass()) return false;
  std::vector<std::byte> px(kW * kH * 4);
  if (!dev->read_texture(*color, px)) return false;
  return pixels_are(px, kW, kH, {{kA, kRed}, {kB, kGreen}});
}

TEST_F(Draw, PipelinesCreatedDuringAPassLeaveEarlierDrawsIntact) {
  // In a child process, so that a crash fails this test alone.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(pipelines_created_mid_pass_render() ? 0 : 1), ::testing::ExitedWithCode(0), "");
}

// ---------------------------------------------------------------------------
// Targets

TEST_F(Draw, MultipleRenderTargetsGetTheirOwnOutputs) {
  // Probe writes one varying smooth, no-perspective and flat to targets 0,
  // 1 and 2. Clip w of 1, 2 and 4 makes smooth and no-perspective differ.
  // Positions are exact binary fractions, so the reference sees the very
  // window coordinates the pipeline snaps. Tolerance: 1e-5 * max |value|.
  struct ClipVertex {
    float pos[4];
    float value[4];
  };
  const ClipVertex v[3] = {{{-0.75f, -0.75f, 0.0f, 1.0f}, {1, 2, 3, 4}},
                           {{1.5f, -1.0f, 0.0f, 2.0f}, {5, -6, 7, 8}},
                           {{-2.0f, 3.0f, 0.0f, 4.0f}, {-1, 0.5f, 9, 2}}};
  DrawSpec d{.program = Probe_program()};
  for (const ClipVertex& cv : v) {
    d.vertices.insert(d.vertices.end(), cv.pos, cv.pos + 4);
    d.vertices.insert(d.vertices.end(), cv.value, cv.value + 4);
  }
  d.uniforms.mvp = Mat4f::identity();
  const TargetSpec t{.width = kW,
                     .height = kH,
                     .color = Format::kRGBA32_FLOAT,
                     .color_count = 3,
                     .clear_color = {-7, -7, -7, -7}};
  Rendered r = render(dev(), t, std::span(&d, 1));
  ASSERT_EQ(r.color.size(), 3u);

  RefTriangle ref;
  for (int k = 0; k < 3; ++k) {
    const double w = v[k].pos[3];
    ref.v[k] = RefVertex{(v[k].pos[0] / w + 1) * kW / 2,
                         (1 - v[k].pos[1] / w) * kH / 2,
                         0.5,
                         w,
                         {v[k].value[0], v[k].value[1], v[k].value[2], v[k].value[3]}};
  }
  const RefInterp modes[3] = {RefInterp::Smooth, RefInterp::NoPerspective, RefInterp::Flat};
  double max_smooth_vs_linear = 0;
  for (int target = 0; target < 3; ++target) {
    SCOPED_TRACE("target " + std::to_string(target));
    std::vector<bool> covered(kW * kH, false);
    const auto frags = ref_rasterize(ref, std::vector<RefInterp>(4, modes[target]), int(kW), int(kH));
    ASSERT_GT(frags.size(), 50u);
    int bad = 0;
    for (const RefFragment& f : frags) {
      covered[size_t(f.y) * kW + size_t(f.x)] = true;
      for (int c = 0; c < 4; ++c) {
        const float got = rgba32f_at(r.color[size_t(target)], kW, uint32_t(f.x), uint32_t(f.y), c);
        if (std::fabs(got - f.attrs[size_t(c)]) > 1e-5 * 9 && ++bad <= 5)
          ADD_FAILURE() << "(" << f.x << ", " << f.y << ") channel " << c << ": " << got << ", reference "
                        << f.attrs[size_t(c)];
        if (target == 0)
          max_smooth_vs_linear =
              std::max(max_smooth_vs_linear,
                       std::fabs(double(got) - rgba32f_at(r.color[1], kW, uint32_t(f.x), uint32_t(f.y), c)));
      }
    }
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x)
        if (!covered[size_t(y) * kW + x] && rgba32f_at(r.color[size_t(target)], kW, x, y, 0) != -7.0f &&
            ++bad <= 5)
          ADD_FAILURE() << "(" << x << ", " << y << ") is written but not covered";
    EXPECT_EQ(bad, 0);
  }
  EXPECT_GT(max_smooth_vs_linear, 0.1) << "targets 0 and 1 should differ under perspective";
}

TEST_F(Draw, R8TargetStoresTheRedChannel) {
  std::vector<float> v;
  push_rect_list(v, kB, Rgba{102, 230, 25, 255});  // red 0.4
  DrawSpec d{.program = ClipColor_program(), .vertices = v};
  const TargetSpec t{.width = kW, .height = kH, .color = Format::kR8_UNORM, .clear_color = {0.2f, 1, 1, 1}};
  Rendered r = draw(d, t);
  ASSERT_EQ(r.color.size(), 1u);
  ASSERT_EQ(r.color[0].size(), size_t(kW) * kH);
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const uint8_t want = kB.contains(int(x), int(y)) ? 102 : 51;  // round(0.2 * 255) = 51
      bad += uint8_t(r.color[0][size_t(y) * kW + x]) != want;
    }
  EXPECT_EQ(bad, 0);
}

TEST_F(Draw, Rgba32fTargetKeepsFloatsUnclamped) {
  // A float target keeps any value, HDR ones outside [0, 1] included.
  const float c[4] = {0.1234567f, 3.5f, -1.25f, 1e6f};
  std::vector<float> v;
  const float x0 = float(kB.x0), y0 = float(kB.y0), x1 = float(kB.x1), y1 = float(kB.y1);
  for (auto [x, y] : {std::pair{x0, y0}, {x0, y1}, {x1, y1}, {x0, y0}, {x1, y1}, {x1, y0}})
    v.insert(v.end(), {x, y, 0.0f, 1.0f, c[0], c[1], c[2], c[3]});
  const TargetSpec t{
      .width = kW, .height = kH, .color = Format::kRGBA32_FLOAT, .clear_color = {-2, 0.5f, 7, 0}};
  Rendered r = draw({.program = ClipColor_program(), .vertices = v}, t);
  ASSERT_EQ(r.color.size(), 1u);
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x)
      for (int ch = 0; ch < 4; ++ch) {
        const float want = kB.contains(int(x), int(y)) ? c[ch] : t.clear_color[size_t(ch)];
        if (rgba32f_at(r.color[0], kW, x, y, ch) != want && ++bad <= 5)
          ADD_FAILURE() << "(" << x << ", " << y << ") channel " << ch << ": "
                        << rgba32f_at(r.color[0], kW, x, y, ch) << " want " << want;
      }
  EXPECT_EQ(bad, 0);
}

TEST_F(Draw, D24S8ReadsBackDepthAboveClearedStencil) {
  // Depth in the top 24 bits, stencil in the low 8; the stencil holds the
  // pass's clear_stencil (nothing writes stencil). Depth to 24 bits may give
  // either integer next to d * (2^24 - 1), as Vulkan allows; the rect at
  // z = 0.2 (depth 0.6, interpolated in float) may be off by 1.5 from it.
  std::vector<float> v;
  push_rect_list(v, kB, kRed, 0.2f);
  Buffer vb = buffer(v);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Texture ds = texture(kW, kH, Format::kD24_UNORM_S8_UINT);
  Pipeline pipe =
      pipeline(ClipColor_program(), {.depth = {.test = true, .write = true, .compare = Compare::kLess}});
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = 6;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  pass.depth = {.texture = ds, .clear = true, .clear_depth = 0.75f, .clear_stencil = 0x5A};
  run_pass(pass, {{pipe, d}});
  const auto px = read(ds, kW * kH * 4);
  ASSERT_EQ(px.size(), size_t(kW) * kH * 4);
  const double clear24 = 0.75 * 16777215.0, rect24 = 0.6 * 16777215.0;
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      uint32_t packed;
      std::memcpy(&packed, px.data() + (size_t(y) * kW + x) * 4, 4);
      const bool in = kB.contains(int(x), int(y));
      const double depth24 = double(packed >> 8);
      const bool ok = (packed & 0xFF) == 0x5A &&
                      (in ? std::fabs(depth24 - rect24) <= 1.5 : std::fabs(depth24 - clear24) < 1.0);
      if (!ok && ++bad <= 5)
        ADD_FAILURE() << "(" << x << ", " << y << "): 0x" << std::hex << packed << std::dec << ", want depth "
                      << (in ? rect24 : clear24) << " (24-bit) and stencil 0x5a";
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kB, kRed}}));
}

// ---------------------------------------------------------------------------
// Viewport, depth range and scissor

TEST_F(Draw, ViewportSubRectangleAndDepthRange) {
  // The clip-space square [-1, 1]^2 fills exactly the viewport's pixels;
  // z_ndc = 0.5 maps into [min_depth, max_depth] = [0.25, 0.75] at
  // 0.25 + 0.75 * 0.5 = 0.625. Depth tolerance: 1e-6.
  std::vector<float> v;
  for (auto [x, y] :
       {std::pair{-1.0f, 1.0f}, {-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}})
    v.insert(v.end(), {x, y, 0.5f, 1.0f, 0.0f, 1.0f, 0.0f, 1.0f});
  DrawSpec d{.program = ClipColor_program(),
             .pipeline = {.depth = {.test = true, .write = true, .compare = Compare::kAlways}},
             .vertices = v};
  d.uniforms.mvp = Mat4f::identity();
  const Rect vp{6, 10, 22, 18};
  const TargetSpec t{
      .width = kW,
      .height = kH,
      .depth = Format::kD32_FLOAT,
      .clear_depth = 1.0f,
      .viewport = {.x = 6, .y = 10, .width = 16, .height = 8, .min_depth = 0.25f, .max_depth = 0.75f}};
  Rendered r = render(dev(), t, std::span(&d, 1));
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{vp, kGreen}}));
  ASSERT_EQ(r.depth.size(), size_t(kW) * kH * 4);
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      float z;
      std::memcpy(&z, r.depth.data() + (size_t(y) * kW + x) * 4, 4);
      const double want = vp.contains(int(x), int(y)) ? 0.625 : 1.0;
      if (std::fabs(z - want) > 1e-6 && ++bad <= 5)
        ADD_FAILURE() << "(" << x << ", " << y << "): depth " << z << ", want " << want;
    }
  EXPECT_EQ(bad, 0);
}

TEST_F(Draw, ViewportBoundsPrimitivesLargerThanIt) {
  // The clip volume is the viewport: a triangle reaching far outside
  // [-1, 1]^2 may light no pixel outside the viewport, guard band or not.
  std::vector<float> v;
  for (auto [x, y] : {std::pair{-3.0f, 3.0f}, {-3.0f, -3.0f}, {3.0f, 0.0f}})
    v.insert(v.end(), {x, y, 0.0f, 1.0f, 1.0f, 0.0f, 0.0f, 1.0f});
  DrawSpec d{.program = ClipColor_program(), .vertices = v};
  d.uniforms.mvp = Mat4f::identity();
  const TargetSpec t{.width = kW, .height = kH, .viewport = {.x = 6, .y = 10, .width = 16, .height = 8}};
  Rendered r = render(dev(), t, std::span(&d, 1));
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{Rect{6, 10, 22, 18}, kRed}}));
}

TEST_F(Draw, ScissorLimitsWritesToItsRectangle) {
  std::vector<float> v;
  push_rect_list(v, Rect{0, 0, int(kW), int(kH)}, kBlue);
  struct Case {
    Scissor scissor;
    Rect visible;
  };
  const Case cases[] = {{{.x = 10, .y = 5, .width = 13, .height = 9}, {10, 5, 23, 14}},
                        {{.x = -4, .y = 20, .width = 10, .height = 40}, {0, 20, 6, int(kH)}}};  // clamped
  for (const Case& c : cases) {
    SCOPED_TRACE("scissor at " + std::to_string(c.scissor.x) + ", " + std::to_string(c.scissor.y));
    TargetSpec t{.width = kW, .height = kH, .scissor = c.scissor};
    Rendered r = draw({.program = ClipColor_program(), .vertices = v}, t);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{c.visible, kBlue}}));
    const Rect& s = c.visible;
    EXPECT_EQ(r.stats.pixels_written, uint64_t((s.x1 - s.x0) * (s.y1 - s.y0)));
  }
}

// ---------------------------------------------------------------------------
// Statistics and buffer updates

TEST_F(Draw, StatsCountPrimitivesCulledAndPixelsWritten) {
  // With back-face culling: a front-facing 8x6 rect (two triangles, kept),
  // a back-facing triangle, a zero-area one and one beside the target.
  std::vector<float> v;
  push_rect_list(v, Rect{4, 4, 12, 10}, kRed);
  push_vertex(v, 20, 4, kGreen), push_vertex(v, 28, 4, kGreen), push_vertex(v, 20, 12, kGreen);  // clockwise
  push_vertex(v, 20, 20, kBlue), push_vertex(v, 24, 24, kBlue), push_vertex(v, 28, 28, kBlue);   // collinear
  push_vertex(v, 40, 4, kCyan), push_vertex(v, 40, 12, kCyan), push_vertex(v, 48, 12, kCyan);    // off target
  Rendered r = draw({.program = ClipColor_program(), .pipeline = {.cull = Cull::kBack}, .vertices = v});
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{Rect{4, 4, 12, 10}, kRed}}));
  EXPECT_EQ(r.stats.primitives_in, 5u);
  EXPECT_EQ(r.stats.primitives_culled, 3u);
  EXPECT_EQ(r.stats.primitives_clipped, 0u);
  EXPECT_EQ(r.stats.pixels_written, 48u);
  EXPECT_EQ(r.stats.fragments_shaded, 48u);
}

TEST_F(Draw, UpdateBufferChangesTheNextPass) {
  // Rects A and B in one buffer; replacing B's six vertices (at a byte
  // offset) with rect C moves what the second pass draws.
  std::vector<float> v;
  push_rect_list(v, kA, kRed);
  push_rect_list(v, kB, kGreen);
  Buffer vb = buffer(v);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(ClipColor_program(), {});
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = 12;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  run_pass(pass, {{pipe, d}});
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kA, kRed}, {kB, kGreen}}));

  std::vector<float> c;
  push_rect_list(c, kC, kBlue);
  check(dev().update_buffer(vb, 6 * kPosColorFloats * sizeof(float), std::as_bytes(std::span(c))),
        "update_buffer");
  run_pass(pass, {{pipe, d}});
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kA, kRed}, {kC, kBlue}}));
}

}  // namespace
}  // namespace tessera::test
