// The glTF loader's accessors and primitives on small files built here, to
// what the specification says: every component type normalized and not,
// byte strides and offsets, index types, sparse accessors without a base,
// integer colours, joints and weights, every primitive mode and morph
// targets. Exact where the file holds the value, 1e-6 where a division
// produced it.
#include "gltf_load_fixture.hpp"

namespace tessera::scene::gltf_fixture {
namespace {

// -- small files built here --------------------------------------------------

// Three vertices of FLOAT VEC3 at byte 0 of the buffer, as accessor 0.
constexpr const char* kTrianglePositions = R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"})";

Bytes triangle_positions() {
  Bytes b;
  b.put_all<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
  return b;
}

// One primitive of positions (accessor 0) and TEXCOORD_0 (accessor 1) of
// the given component type, normalized or not, in a view with the given
// stride.
std::vector<float> texcoords_of(int component_type, bool normalized, const std::vector<uint8_t>& element_bytes,
                                int stride) {
  Bytes b = triangle_positions();
  const size_t uv_offset = b.align();
  b.data.insert(b.data.end(), element_bytes.begin(), element_bytes.end());
  const size_t uv_length = b.align() - uv_offset;
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": )" +
                            std::to_string(uv_offset) + R"(, "byteLength": )" + std::to_string(uv_length) +
                            (stride ? R"(, "byteStride": )" + std::to_string(stride) : std::string()) + R"(}],
      "accessors": [)" + kTrianglePositions +
                            R"(, {"bufferView": 1, "componentType": )" + std::to_string(component_type) +
                            R"(, "normalized": )" + (normalized ? "true" : "false") +
                            R"(, "count": 3, "type": "VEC2"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}}]}])";
  const Model m = load_memory_ok(glb_with(parts, b.data));
  std::vector<float> out;
  if (m.meshes.empty() || m.meshes[0].primitives.empty() || m.meshes[0].primitives[0].texcoords.empty()) return out;
  for (const Vec2f& uv : m.meshes[0].primitives[0].texcoords[0]) out.insert(out.end(), {uv.x, uv.y});
  return out;
}

template <class T>
std::vector<uint8_t> packed(std::initializer_list<T> values, size_t pad_each_to) {
  Bytes b;
  size_t n = 0;
  for (T v : values) {
    b.put(v);
    if (++n % 2 == 0) b.align(pad_each_to);
  }
  return b.data;
}

TEST(Accessors, NormalizedBytesMapAsTheSpecificationSays) {
  // BYTE: max(c / 127, -1), so -128 and -127 both give -1.
  const std::vector<float> s8 = texcoords_of(5120, true, packed<int8_t>({-128, -127, 0, 127, 64, -1}, 4), 4);
  EXPECT_EQ(s8, (std::vector<float>{-1, -1, 0, 1, float(64 / 127.0), float(-1 / 127.0)}));
  // UNSIGNED_BYTE: c / 255.
  const std::vector<float> u8 = texcoords_of(5121, true, packed<uint8_t>({0, 255, 128, 1, 51, 204}, 4), 4);
  EXPECT_EQ(u8, (std::vector<float>{0, 1, float(128 / 255.0), float(1 / 255.0), 0.2f, 0.8f}));
}

TEST(Accessors, NormalizedShortsMapAsTheSpecificationSays) {
  const std::vector<float> s16 = texcoords_of(5122, true, packed<int16_t>({-32768, -32767, 0, 32767, 16384, -1}, 4), 0);
  EXPECT_EQ(s16, (std::vector<float>{-1, -1, 0, 1, float(16384 / 32767.0), float(-1 / 32767.0)}));
  const std::vector<float> u16 = texcoords_of(5123, true, packed<uint16_t>({0, 65535, 32768, 1, 13107, 52428}, 4), 0);
  EXPECT_EQ(u16, (std::vector<float>{0, 1, float(32768 / 65535.0), float(1 / 65535.0), 0.2f, 0.8f}));
}

TEST(Accessors, UnnormalizedIntegersAreTheirValues) {
  // KHR_mesh_quantization's integer texture coordinates.
  EXPECT_EQ(texcoords_of(5120, false, packed<int8_t>({-128, 5, 0, 127, 1, -1}, 4), 4),
            (std::vector<float>{-128, 5, 0, 127, 1, -1}));
  EXPECT_EQ(texcoords_of(5123, false, packed<uint16_t>({0, 65535, 7, 1, 2, 3}, 4), 0),
            (std::vector<float>{0, 65535, 7, 1, 2, 3}));
  EXPECT_EQ(texcoords_of(5126, false, packed<float>({0.25f, -2, 1e-3f, 3, 4, 5}, 4), 0),
            (std::vector<float>{0.25f, -2, 1e-3f, 3, 4, 5}));
}

TEST(Accessors, StridesAndOffsetsSelectInterleavedFields) {
  // One view of 3 vertices x 24 bytes: [pad 4][position 12][uv 8]; the
  // view itself starts 8 bytes into the buffer.
  Bytes b;
  b.put_all<uint32_t>({0xDEADBEEF, 0xDEADBEEF});
  for (int v = 0; v < 3; ++v) {
    b.put<uint32_t>(0xCAFEF00D);
    b.put_all<float>({float(v), float(10 + v), float(20 + v)});
    b.put_all<float>({float(v) / 4, 1 - float(v) / 4});
  }
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteOffset": 8, "byteLength": 72, "byteStride": 24}],
      "accessors": [{"bufferView": 0, "byteOffset": 4, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 0, "byteOffset": 16, "componentType": 5126, "count": 3, "type": "VEC2"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "mode": 0}]}])";
  const Model m = load_memory_ok(glb_with(parts, b.data));
  ASSERT_EQ(m.meshes.size(), 1u);
  const Primitive& p = m.meshes[0].primitives[0];
  EXPECT_EQ(p.topology, Topology::kPointList);
  ASSERT_EQ(p.positions.size(), 3u);
  for (int v = 0; v < 3; ++v) {
    EXPECT_EQ(p.positions[size_t(v)].x, float(v));
    EXPECT_EQ(p.positions[size_t(v)].y, float(10 + v));
    EXPECT_EQ(p.positions[size_t(v)].z, float(20 + v));
    EXPECT_EQ(p.texcoords[0][size_t(v)].x, float(v) / 4);
    EXPECT_EQ(p.texcoords[0][size_t(v)].y, 1 - float(v) / 4);
  }
  EXPECT_EQ(p.bounds_min.y, 10.0f);
  EXPECT_EQ(p.bounds_max.z, 22.0f);
}

TEST(Accessors, IndicesOfEveryUnsignedTypeAndQuantizedPositions) {
  for (int type : {5121, 5123, 5125}) {
    SCOPED_TRACE(type);
    Bytes b;
    // SHORT positions, not normalized (KHR_mesh_quantization), padded to 8 bytes a vertex.
    for (int16_t v : {-3, 0, 7, 100, 0, 0, 0, -200, 5}) b.put(v);
    b.align(2);
    const size_t positions_end = b.size();
    const size_t index_offset = b.align(4);
    for (uint32_t i : {2u, 1u, 0u, 0u, 2u, 1u}) {
      if (type == 5121) b.put(uint8_t(i));
      if (type == 5123) b.put(uint16_t(i));
      if (type == 5125) b.put(i);
    }
    b.align();
    const std::string parts = R"("extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "bufferViews": [{"buffer": 0, "byteLength": )" +
                              std::to_string(positions_end) + R"(},
                        {"buffer": 0, "byteOffset": )" +
                              std::to_string(index_offset) + R"(, "byteLength": )" +
                              std::to_string(b.size() - index_offset) + R"(}],
        "accessors": [{"bufferView": 0, "componentType": 5122, "count": 3, "type": "VEC3"},
                      {"bufferView": 1, "componentType": )" +
                              std::to_string(type) + R"(, "count": 6, "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 5}]}])";
    const Model m = load_memory_ok(glb_with(parts, b.data));
    ASSERT_EQ(m.meshes.size(), 1u);
    const Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.topology, Topology::kTriangleStrip);
    EXPECT_EQ(p.indices, (std::vector<uint32_t>{2, 1, 0, 0, 2, 1}));
    EXPECT_EQ(p.positions[0].x, -3.0f);
    EXPECT_EQ(p.positions[1].x, 100.0f);
    EXPECT_EQ(p.positions[2].y, -200.0f);
    EXPECT_EQ(m.extensions_used, std::vector<std::string>{"KHR_mesh_quantization"});
    EXPECT_TRUE(m.extensions_unsupported.empty());
  }
}

TEST(Accessors, SparseWithoutABufferViewStartsFromZeros) {
  Bytes b;
  b.put_all<uint16_t>({1, 3});
  b.put_all<float>({1, 2, 3, 4, 5, 6});
  const std::string parts =
      R"("bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": 24}],
      "accessors": [{"componentType": 5126, "count": 4, "type": "VEC3",
                     "sparse": {"count": 2, "indices": {"bufferView": 0, "componentType": 5123},
                                "values": {"bufferView": 1}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 1}]}])";
  const Model m = load_memory_ok(glb_with(parts, b.data));
  ASSERT_EQ(m.meshes.size(), 1u);
  const Primitive& p = m.meshes[0].primitives[0];
  EXPECT_EQ(p.topology, Topology::kLineList);
  ASSERT_EQ(p.positions.size(), 4u);
  const float expected[4][3] = {{0, 0, 0}, {1, 2, 3}, {0, 0, 0}, {4, 5, 6}};
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(p.positions[size_t(v)].x, expected[v][0]);
    EXPECT_EQ(p.positions[size_t(v)].y, expected[v][1]);
    EXPECT_EQ(p.positions[size_t(v)].z, expected[v][2]);
  }
}

TEST(Accessors, ColoursJointsAndWeightsOfIntegerTypes) {
  Bytes b = triangle_positions();
  const size_t colors = b.align();
  for (uint16_t c : {0, 65535, 32768, 65535, 0, 0, 13107, 13107, 13107}) b.put(c);  // USHORT VEC3
  const size_t joints = b.align();
  for (uint8_t j : {0, 1, 2, 3, 4, 5, 6, 7, 255, 0, 1, 2}) b.put(j);  // UBYTE VEC4
  const size_t weights = b.align();
  for (uint8_t w : {255, 0, 0, 0, 128, 127, 0, 0, 51, 51, 51, 102}) b.put(w);  // UBYTE VEC4 normalized
  const size_t end = b.align();
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteLength": 36},
        {"buffer": 0, "byteOffset": )" +
                            std::to_string(colors) + R"(, "byteLength": 18},
        {"buffer": 0, "byteOffset": )" +
                            std::to_string(joints) + R"(, "byteLength": 12},
        {"buffer": 0, "byteOffset": )" +
                            std::to_string(weights) + R"(, "byteLength": )" + std::to_string(end - weights) + R"(}],
      "accessors": [)" + kTrianglePositions +
                            R"(,
        {"bufferView": 1, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5121, "count": 3, "type": "VEC4"},
        {"bufferView": 3, "componentType": 5121, "normalized": true, "count": 3, "type": "VEC4"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1, "JOINTS_0": 2, "WEIGHTS_0": 3}}]}])";
  const Model m = load_memory_ok(glb_with(parts, b.data));
  ASSERT_EQ(m.meshes.size(), 1u);
  const Primitive& p = m.meshes[0].primitives[0];
  ASSERT_EQ(p.colors.size(), 3u);
  EXPECT_EQ(p.colors[0].x, 0.0f);
  EXPECT_EQ(p.colors[0].y, 1.0f);
  EXPECT_EQ(p.colors[0].z, float(32768 / 65535.0));
  EXPECT_EQ(p.colors[0].w, 1.0f);  // VEC3: alpha 1
  EXPECT_EQ(p.colors[2].x, 0.2f);
  ASSERT_EQ(p.joints.size(), 1u);
  EXPECT_EQ(p.joints[0][2], (std::array<uint16_t, 4>{255, 0, 1, 2}));
  ASSERT_EQ(p.weights.size(), 1u);
  EXPECT_EQ(p.weights[0][0].x, 1.0f);
  EXPECT_EQ(p.weights[0][1].x, float(128 / 255.0));
  EXPECT_EQ(p.weights[0][2].w, 0.4f);
}

TEST(Primitives, LineLoopBecomesAClosedStrip) {
  for (bool indexed : {false, true}) {
    Bytes b = triangle_positions();
    b.put_all<uint16_t>({2, 0, 1});
    const std::string parts =
        R"("bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [)" +
        std::string(kTrianglePositions) +
        R"(, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 2)" +
        (indexed ? R"(, "indices": 1)" : "") + "}]}]";
    const Model m = load_memory_ok(glb_with(parts, b.data));
    ASSERT_EQ(m.meshes.size(), 1u);
    const Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.topology, Topology::kLineStrip);
    EXPECT_EQ(p.indices, indexed ? (std::vector<uint32_t>{2, 0, 1, 2}) : (std::vector<uint32_t>{0, 1, 2, 0}));
  }
}

TEST(Primitives, EveryModeMapsToItsTopology) {
  const Topology expected[7] = {Topology::kPointList,  Topology::kLineList,     Topology::kLineStrip,
                                Topology::kLineStrip,  Topology::kTriangleList, Topology::kTriangleStrip,
                                Topology::kTriangleFan};
  for (int mode = 0; mode < 7; ++mode) {
    const std::string parts =
        R"("bufferViews": [{"buffer": 0, "byteLength": 36}], "accessors": [)" + std::string(kTrianglePositions) +
        R"(], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": )" + std::to_string(mode) + "}]}]";
    const Model m = load_memory_ok(glb_with(parts, triangle_positions().data));
    ASSERT_EQ(m.meshes.size(), 1u);
    EXPECT_EQ(m.meshes[0].primitives[0].topology, expected[mode]) << "mode " << mode;
  }
}

TEST(Primitives, APrimitiveWithoutPositionIsSkippedWithAWarning) {
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteLength": 36}], "accessors": [)" +
                            std::string(kTrianglePositions) +
                            R"(], "meshes": [{"primitives": [{"attributes": {"NORMAL": 0}},
                                                              {"attributes": {"POSITION": 0}}]}])";
  const Model m = load_memory_ok(glb_with(parts, triangle_positions().data), "skip.glb");
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(m.meshes[0].primitives.size(), 1u);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("primitive 0 has no POSITION"), std::string::npos) << m.warnings[0];
}

TEST(Primitives, MorphTargetsAndWeights) {
  Bytes b = triangle_positions();
  b.put_all<float>({0, 0, 1, 0, 0, 2, 0, 0, 3});  // target 0 POSITION deltas
  b.put_all<float>({1, 0, 0, 0, 1, 0, 0, 0, 1});  // target 1 NORMAL deltas
  b.put_all<float>({0, 0, 1, 0, 0, 1, 0, 0, 1});  // normals
  const std::string parts =
      R"("bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
        {"buffer": 0, "byteOffset": 72, "byteLength": 36}, {"buffer": 0, "byteOffset": 108, "byteLength": 36}],
      "accessors": [)" +
      std::string(kTrianglePositions) + R"(,
        {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC3"},
        {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 3},
                                  "targets": [{"POSITION": 1}, {"NORMAL": 2}]}], "weights": [0.25, 0.5]}],
      "nodes": [{"mesh": 0, "weights": [1, 0]}], "scenes": [{"nodes": [0]}], "scene": 0)";
  const Model m = load_memory_ok(glb_with(parts, b.data));
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(m.meshes[0].weights, (std::vector<float>{0.25f, 0.5f}));
  const Primitive& p = m.meshes[0].primitives[0];
  ASSERT_EQ(p.targets.size(), 2u);
  EXPECT_EQ(p.targets[0].positions.size(), 3u);
  EXPECT_EQ(p.targets[0].positions[2].z, 3.0f);
  EXPECT_TRUE(p.targets[0].normals.empty());
  EXPECT_EQ(p.targets[1].normals[1].y, 1.0f);
  EXPECT_EQ(m.nodes[0].weights, (std::vector<float>{1, 0}));
  EXPECT_TRUE(m.warnings.empty());
}

}  // namespace
}  // namespace tessera::scene::gltf_fixture
