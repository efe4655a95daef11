// Vertex fetch end to end, each checked on the pixels it produces: index
// types, DrawDesc.first, index offsets, base_vertex, strides, attribute
// offsets and formats, buffer view offsets, instancing and primitive
// restart. Colours are exact (bytes in, the same bytes out).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "draw_fixture.hpp"
#include "support/reference_raster.hpp"

namespace tessera::test {
namespace {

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

}  // namespace
}  // namespace tessera::test
