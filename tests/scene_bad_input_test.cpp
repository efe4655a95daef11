// Broken glTF files, made here (in memory or in a folder under
// TESSERA_TEST_OUTPUT_DIR): every one must give an Error whose message names
// the file and the problem, never a crash, an out-of-bounds read or an
// absurd allocation. The last tests cut and corrupt the small sample files
// at many places (seeded, so a failure can be replayed) and only ask that
// loading returns; the sanitizer build runs them to catch what a wrong
// bound would read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "gltf_builder.hpp"
#include "support/fifo.hpp"
#include "support/png_bytes.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;
using test_gltf::Bytes;
using test_gltf::glb_with;

const fs::path kAssets = fs::path(TESSERA_TEST_ASSETS_DIR) / "gltf";

// A fresh folder per test under the build's test output folder.
class SceneBadInput : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(TESSERA_TEST_OUTPUT_DIR) / "scene_bad_input" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::vector<uint8_t>& bytes) const {
    const fs::path p = dir_ / name;
    test_gltf::write_file(p, bytes);
    return p.string();
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    test_gltf::write_file(p, text);
    return p.string();
  }
  fs::path dir_;
};

// The load fails, with `code` when given, and its message holds every
// part (the file's name first, as every message must).
void expect_error(const Result<Model>& result, const std::vector<std::string>& parts, ErrorCode code = ErrorCode(-1)) {
  ASSERT_FALSE(result.ok()) << "loaded without error";
  const std::string& message = result.error().message;
  if (code != ErrorCode(-1)) {
    EXPECT_EQ(result.error().code, code) << message;
  }
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos) << "'" << message << "' lacks '" << part << "'";
  }
}

Result<Model> load_bytes(const std::vector<uint8_t>& bytes, const std::string& name = "broken.glb",
                         const LoadLimits& limits = {}) {
  return load_gltf_from_memory(test_gltf::as_bytes(bytes), name, limits);
}

void put_u32_at(std::vector<uint8_t>* bytes, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*bytes)[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// Three FLOAT VEC3 positions, as accessor 0 in buffer view 0.
Bytes positions() {
  Bytes b;
  b.put_all<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
  return b;
}
constexpr const char* kPositionView = R"({"buffer": 0, "byteLength": 36})";
constexpr const char* kPositionAccessor = R"({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"})";

std::string mesh_of(const std::string& primitive) { return R"("meshes": [{"primitives": [)" + primitive + "]}]"; }

// -- the GLB container ---------------------------------------------------------

// Box.glb: a 12-byte header, chunk 0 (JSON, 988 bytes) at 12, chunk 1 (BIN,
// 648 bytes) at 1008; 1664 bytes in all.
std::vector<uint8_t> box_glb() { return test_gltf::read_file(kAssets / "Box/glTF-Binary/Box.glb"); }

TEST_F(SceneBadInput, BoxGlbIsLaidOutAsTheseTestsAssume) {
  const std::vector<uint8_t> glb = box_glb();
  ASSERT_EQ(glb.size(), 1664u);
  EXPECT_EQ(glb[12], 988 % 256);
  EXPECT_EQ(glb[1008], 648 % 256);
  EXPECT_TRUE(load_bytes(glb).ok());
}

TEST_F(SceneBadInput, TruncatedGlbAtEveryPart) {
  const std::vector<uint8_t> glb = box_glb();
  struct Cut {
    size_t length;
    const char* phrase;
  };
  // The header's length (1664) no longer matches: every cut says so.
  const Cut cuts[] = {{5, "the header needs 12 bytes but the file has 5"},
                      {11, "the header needs 12 bytes"},
                      {12, "length is 1664 bytes but the file has 12 (truncated)"},
                      {16, "but the file has 16"},
                      {500, "but the file has 500"},
                      {1008, "but the file has 1008"},
                      {1012, "but the file has 1012"},
                      {1300, "but the file has 1300"},
                      {1663, "but the file has 1663"}};
  for (const Cut& cut : cuts) {
    SCOPED_TRACE(cut.length);
    const std::string path = write("Box.glb", std::vector<uint8_t>(glb.begin(), glb.begin() + long(cut.length)));
    expect_error(load_gltf(path), {path, cut.phrase}, ErrorCode::kMalformed);
  }
  // The same cuts with the header's length made to agree, so that the
  // chunks themselves are found short.
  const Cut chunk_cuts[] = {{16, "GLB chunk 0 is cut off: its 8-byte header starts at byte 12 but only 4 bytes follow"},
                            {500, "GLB chunk 0 claims 988 bytes but only 480 follow the chunk header"},
                            {1012, "GLB chunk 1 is cut off"},
                            {1300, "GLB chunk 1 claims 648 bytes but only 284 follow the chunk header"},
                            {1660, "GLB chunk 1 claims 648 bytes but only 644 follow"}};
  for (const Cut& cut : chunk_cuts) {
    SCOPED_TRACE(cut.length);
    std::vector<uint8_t> part(glb.begin(), glb.begin() + long(cut.length));
    put_u32_at(&part, 8, uint32_t(part.size()));
    const std::string path = write("Box.glb", part);
    expect_error(load_gltf(path), {path, cut.phrase}, ErrorCode::kMalformed);
  }
  // Cut right after the JSON chunk: a well-formed GLB whose buffer has no BIN chunk.
  std::vector<uint8_t> json_only(glb.begin(), glb.begin() + 1008);
  put_u32_at(&json_only, 8, 1008);
  expect_error(load_bytes(json_only, "Box.glb"), {"Box.glb", "buffer 0"});
}

TEST_F(SceneBadInput, WrongMagicIsNotAGlb) {
  std::vector<uint8_t> glb = box_glb();
  glb[3] = 'X';
  const std::string path = write("Box.glb", glb);
  expect_error(load_gltf(path), {path, "neither a GLB (magic 'glTF') nor a JSON object"}, ErrorCode::kMalformed);
}

TEST_F(SceneBadInput, WrongGlbVersion) {
  for (uint32_t version : {1u, 3u, 0xFFFFFFFFu}) {
    std::vector<uint8_t> glb = box_glb();
    put_u32_at(&glb, 4, version);
    const std::string path = write("Box.glb", glb);
    expect_error(load_gltf(path), {path, "GLB version " + std::to_string(version), "only version 2"},
                 ErrorCode::kUnsupported);
  }
}

TEST_F(SceneBadInput, ChunkLengthsPastTheEnd) {
  std::vector<uint8_t> glb = box_glb();
  put_u32_at(&glb, 12, 9000);
  expect_error(load_bytes(glb, "Box.glb"), {"Box.glb", "GLB chunk 0 claims 9000 bytes but only 1644 follow"});
  glb = box_glb();
  put_u32_at(&glb, 12, 0xFFFFFFFC);
  expect_error(load_bytes(glb, "Box.glb"), {"Box.glb", "GLB chunk 0 claims 4294967292 bytes"});
  glb = box_glb();
  put_u32_at(&glb, 1008, 652);
  expect_error(load_bytes(glb, "Box.glb"), {"Box.glb", "GLB chunk 1 claims 652 bytes but only 648 follow"});
  glb = box_glb();
  put_u32_at(&glb, 12, 987);  // and the rest misaligned
  expect_error(load_bytes(glb, "Box.glb"), {"Box.glb", "987 bytes long", "multiple of 4"});
  glb = box_glb();
  put_u32_at(&glb, 16, 0x004E4942);  // chunk 0 typed BIN
  expect_error(load_bytes(glb, "Box.glb"), {"Box.glb", "the first chunk must be JSON"});
}

TEST_F(SceneBadInput, JsonChunkThatIsNotJson) {
  expect_error(load_bytes(test_gltf::make_glb("{\"asset\": {\"version\": \"2.0\"", {}), "a.glb"),
               {"a.glb", "the JSON chunk is not valid JSON"}, ErrorCode::kMalformed);
  expect_error(load_bytes(test_gltf::make_glb("hello, world", {}), "b.glb"),
               {"b.glb", "the JSON chunk is not valid JSON"}, ErrorCode::kMalformed);
  expect_error(load_bytes(test_gltf::make_glb("{\"asset\": [1, 2}", {}), "c.glb"), {"c.glb", "not valid JSON"});
  const std::string path = write("scene.gltf", std::string("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{]}"));
  expect_error(load_gltf(path), {path, "is not valid JSON"}, ErrorCode::kMalformed);
  const std::string text = write("text.gltf", std::string("# not JSON at all\n"));
  expect_error(load_gltf(text), {text, "not a glTF file"}, ErrorCode::kMalformed);
  // Valid JSON, but not glTF: no asset.
  expect_error(load_bytes(test_gltf::make_glb("{\"nodes\": []}", {}), "d.glb"), {"d.glb", "asset"});
}

TEST_F(SceneBadInput, JsonNestedTooDeep) {
  std::string json = R"({"asset": {"version": "2.0"}, "extras": )";
  for (int i = 0; i < 100000; ++i) json += '[';
  for (int i = 0; i < 100000; ++i) json += ']';
  json += "}";
  expect_error(load_bytes(test_gltf::make_glb(json, {}), "deep.glb"), {"deep.glb", "more than 64 deep"});
}

// -- files a .gltf names -------------------------------------------------------

TEST_F(SceneBadInput, MissingBinNamesTheFileAndTheBuffer) {
  fs::copy_file(kAssets / "Box/glTF/Box.gltf", dir_ / "Box.gltf");
  const std::string path = (dir_ / "Box.gltf").string();
  expect_error(load_gltf(path), {path, "buffer 0 refers to", "Box0.bin", "No such file"}, ErrorCode::kIo);
}

TEST_F(SceneBadInput, BufferWithoutAUriInAGltf) {
  const std::string json = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4}]})";
  expect_error(load_gltf_from_memory(test_gltf::as_bytes(std::vector<uint8_t>(json.begin(), json.end())), "nouri.gltf"),
               {"nouri.gltf", "buffer 0 has no uri"});
}

TEST_F(SceneBadInput, BinOfTheWrongSize) {
  fs::copy_file(kAssets / "Box/glTF/Box.gltf", dir_ / "Box.gltf");
  std::vector<uint8_t> bin = test_gltf::read_file(kAssets / "Box/glTF/Box0.bin");
  bin.resize(bin.size() - 4);
  write("Box0.bin", bin);
  const std::string path = (dir_ / "Box.gltf").string();
  expect_error(load_gltf(path), {path, "buffer 0", "Box0.bin"});
}

TEST_F(SceneBadInput, MissingImageFileNamesTheImage) {
  for (const char* f : {"BoxTextured.gltf", "BoxTextured0.bin"})
    fs::copy_file(kAssets / "BoxTextured/glTF" / f, dir_ / f);
  const std::string path = (dir_ / "BoxTextured.gltf").string();
  expect_error(load_gltf(path), {path, "image 0 refers to 'CesiumLogoFlat.png', which cannot be read", "No such file"},
               ErrorCode::kIo);
}

TEST_F(SceneBadInput, ImageThatIsNotAnImage) {
  for (const char* f : {"BoxTextured.gltf", "BoxTextured0.bin"})
    fs::copy_file(kAssets / "BoxTextured/glTF" / f, dir_ / f);
  write("CesiumLogoFlat.png", std::string("this is not a PNG"));
  const std::string path = (dir_ / "BoxTextured.gltf").string();
  expect_error(load_gltf(path), {path, "image 0", "CesiumLogoFlat.png", "not a PNG or JPEG"}, ErrorCode::kMalformed);
  // A PNG cut short.
  std::vector<uint8_t> png = test_gltf::read_file(kAssets / "BoxTextured/glTF/CesiumLogoFlat.png");
  png.resize(png.size() / 2);
  write("CesiumLogoFlat.png", png);
  expect_error(load_gltf(path), {path, "image 0", "not a valid PNG"}, ErrorCode::kMalformed);
}

TEST_F(SceneBadInput, FilesAreLookedUpBesideTheGltfOnly) {
  // A .gltf in a subfolder naming a .bin that exists only in the current
  // directory's sense of the name: not found.
  fs::create_directories(dir_ / "sub");
  fs::copy_file(kAssets / "Box/glTF/Box.gltf", dir_ / "sub" / "Box.gltf");
  const fs::path cwd = fs::current_path();
  fs::copy_file(kAssets / "Box/glTF/Box0.bin", dir_ / "Box0.bin");
  fs::current_path(dir_);
  Result<Model> m = load_gltf((dir_ / "sub" / "Box.gltf").string());
  fs::current_path(cwd);
  expect_error(m, {"Box.gltf", "Box0.bin"}, ErrorCode::kIo);
}

// -- accessors and buffer views ----------------------------------------------------

TEST_F(SceneBadInput, AccessorPastItsBufferView) {
  const std::string parts = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}], )" +
                            mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(
      load_bytes(glb_with(parts, positions().data), "past.glb"),
      {"past.glb", "accessor 0 (mesh 0 primitive 0 POSITION) reads bytes 0..48 of buffer view 0, which holds 36"},
      ErrorCode::kMalformed);
  // By its byteOffset alone.
  const std::string offset = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
      "accessors": [{"bufferView": 0, "byteOffset": 4, "componentType": 5126, "count": 3, "type": "VEC3"}], )" +
                             mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(load_bytes(glb_with(offset, positions().data), "offset.glb"), {"offset.glb", "reads bytes 4..40"});
  // A byteOffset near 2^64 must not wrap around.
  const std::string wrap = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
      "accessors": [{"bufferView": 0, "byteOffset": 18446744073709551612, "componentType": 5126, "count": 3, "type": "VEC3"}], )" +
                           mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(load_bytes(glb_with(wrap, positions().data), "wrap.glb"),
               {"wrap.glb", "of buffer view 0, which holds 36"});
}

TEST_F(SceneBadInput, BufferViewPastItsBuffer) {
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteOffset": 8, "byteLength": 36}],
      "accessors": [)" + std::string(kPositionAccessor) +
                            "], " + mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(load_bytes(glb_with(parts, positions().data), "view.glb"),
               {"view.glb", "buffer view 0 spans bytes 8..44 of buffer 0, which holds 36"}, ErrorCode::kMalformed);
  const std::string no_buffer = R"("bufferViews": [{"buffer": 3, "byteLength": 36}])";
  expect_error(load_bytes(glb_with(no_buffer, positions().data), "view.glb"),
               {"view.glb", "buffer view 0 refers to buffer 3 but the file has 1"});
}

TEST_F(SceneBadInput, ByteStrideSmallerThanTheElement) {
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteLength": 36, "byteStride": 8}],
      "accessors": [)" + std::string(kPositionAccessor) +
                            "], " + mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(load_bytes(glb_with(parts, positions().data), "stride.glb"),
               {"stride.glb", "accessor 0", "byteStride 8, smaller than the 12-byte element"}, ErrorCode::kMalformed);
}

TEST_F(SceneBadInput, AccessorTypesThatDoNotFit) {
  const std::string vec2 = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC2"}], )" +
                           mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(load_bytes(glb_with(vec2, positions().data), "type.glb"), {"type.glb", "is VEC2, not VEC3"});
  const std::string norm = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
      "accessors": [{"bufferView": 0, "componentType": 5126, "normalized": true, "count": 3, "type": "VEC3"}], )" +
                           mesh_of(R"({"attributes": {"POSITION": 0}})");
  expect_error(load_bytes(glb_with(norm, positions().data), "norm.glb"), {"norm.glb", "FLOAT and normalized"});
  const std::string float_indices = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
      "accessors": [)" + std::string(kPositionAccessor) +
                                    R"(, {"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"}], )" +
                                    mesh_of(R"({"attributes": {"POSITION": 0}, "indices": 1})");
  expect_error(load_bytes(glb_with(float_indices, positions().data), "idx.glb"),
               {"idx.glb", "mesh 0 primitive 0 indices", "FLOAT, which this use does not accept"});
}

TEST_F(SceneBadInput, IndicesPastTheVertexCount) {
  Bytes b = positions();
  b.put_all<uint16_t>({0, 1, 3});
  const std::string parts = R"("bufferViews": [)" + std::string(kPositionView) +
                            R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "accessors": [)" + std::string(kPositionAccessor) +
                            R"(, {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}], )" +
                            mesh_of(R"({"attributes": {"POSITION": 0}, "indices": 1})");
  expect_error(load_bytes(glb_with(parts, b.data), "indices.glb"),
               {"indices.glb", "mesh 0 primitive 0: index 2 is 3 but the primitive has 3 vertices"},
               ErrorCode::kMalformed);
}

TEST_F(SceneBadInput, NanOrInfinityInPositions) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Bytes b;
    b.put_all<float>({0, 0, 0, 1, bad, 0, 0, 1, 0});
    const std::string parts = R"("bufferViews": [)" + std::string(kPositionView) + R"(], "accessors": [)" +
                              std::string(kPositionAccessor) + "], " +
                              mesh_of(R"({"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 0}})");
    expect_error(load_bytes(glb_with(parts, b.data), "nan.glb"),
                 {"nan.glb", "mesh 0 primitive 0 POSITION of vertex 1 is NaN or infinite"}, ErrorCode::kMalformed);
  }
}

TEST_F(SceneBadInput, SparseAccessorsOutOfBounds) {
  Bytes b = positions();
  b.put_all<uint16_t>({0, 7});  // index 7 of a 3-element accessor
  b.put_all<float>({1, 1, 1, 2, 2, 2});
  const std::string views =
      R"("bufferViews": [)" + std::string(kPositionView) +
      R"(, {"buffer": 0, "byteOffset": 36, "byteLength": 4}, {"buffer": 0, "byteOffset": 40, "byteLength": 24}], )";
  auto sparse = [&](const std::string& s) {
    return views + R"("accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "sparse": )" +
           s + "}], " + mesh_of(R"({"attributes": {"POSITION": 0}})");
  };
  expect_error(load_bytes(glb_with(sparse(R"({"count": 2, "indices": {"bufferView": 1, "componentType": 5123},
                                             "values": {"bufferView": 2}})"),
                                   b.data),
                          "sparse.glb"),
               {"sparse.glb", "sparse index 1 is 7 but the accessor has 3 elements"});
  expect_error(load_bytes(glb_with(sparse(R"({"count": 3, "indices": {"bufferView": 1, "componentType": 5123},
                                             "values": {"bufferView": 2}})"),
                                   b.data),
                          "sparse.glb"),
               {"sparse.glb", "sparse indices read bytes 0..6 of buffer view 1, which holds 4"});
  expect_error(load_bytes(glb_with(sparse(R"({"count": 2, "indices": {"bufferView": 1, "componentType": 5123},
                                             "values": {"bufferView": 2, "byteOffset": 4}})"),
                                   b.data),
                          "sparse.glb"),
               {"sparse.glb", "sparse values read bytes 4..28 of buffer view 2, which holds 24"});
  expect_error(load_bytes(glb_with(sparse(R"({"count": 9, "indices": {"bufferView": 1, "componentType": 5123},
                                             "values": {"bufferView": 2}})"),
                                   b.data),
                          "sparse.glb"),
               {"sparse.glb", "sparse.count 9"});
}

TEST_F(SceneBadInput, AbsurdCountsAreRefusedBeforeAllocating) {
  // 2^31 positions in a 36-byte view, and 2^31 without a view (zeros,
  // which would need 24 GiB).
  for (const char* view : {R"("bufferView": 0, )", ""}) {
    const std::string parts = R"("bufferViews": [)" + std::string(kPositionView) + R"(],
        "accessors": [{)" + std::string(view) +
                              R"("componentType": 5126, "count": 2147483648, "type": "VEC3"}], )" +
                              mesh_of(R"({"attributes": {"POSITION": 0}})");
    expect_error(load_bytes(glb_with(parts, positions().data), "huge.glb"),
                 {"huge.glb", "accessor 0", "2147483648 elements, above the limit of 67108864"},
                 ErrorCode::kInvalidSize);
  }
  // Limits the caller sets.
  Bytes b = positions();
  const std::string parts =
      R"("bufferViews": [)" + std::string(kPositionView) + R"(], "accessors": [)" + std::string(kPositionAccessor) +
      "], " + mesh_of(R"({"attributes": {"POSITION": 0}, "targets": [{"POSITION": 0}, {"POSITION": 0}]})") +
      R"(, "nodes": [{}, {}], "skins": [{"joints": [0, 1]}])";
  expect_error(load_bytes(glb_with(parts, b.data), "limits.glb", {.max_vertices = 2}),
               {"limits.glb", "3 elements, above the limit of 2"}, ErrorCode::kInvalidSize);
  expect_error(load_bytes(glb_with(parts, b.data), "limits.glb", {.max_morph_targets = 1}),
               {"limits.glb", "2 morph targets, above the limit of 1"}, ErrorCode::kInvalidSize);
  expect_error(load_bytes(glb_with(parts, b.data), "limits.glb", {.max_joints = 1}),
               {"limits.glb", "skin 0 has 2 joints, above the limit of 1"}, ErrorCode::kInvalidSize);
  expect_error(load_bytes(glb_with(parts, b.data), "limits.glb", {.max_file_bytes = 100}),
               {"limits.glb", "above the limit of 100"}, ErrorCode::kInvalidSize);
  EXPECT_TRUE(load_bytes(glb_with(parts, b.data), "limits.glb").ok());
}

// A PNG header claiming width x height RGBA8, then an empty IEND: a
// decoder that allocated from the header would ask for width * height * 4
// bytes.
std::vector<uint8_t> png_header(uint32_t width, uint32_t height) {
  std::vector<uint8_t> png = test::png_header_only(width, height);
  test::put_be32(png, 0);
  for (char c : {'I', 'E', 'N', 'D'}) png.push_back(uint8_t(c));
  test::put_be32(png, test::crc32(png.data() + png.size() - 4, 4));
  return png;
}

TEST_F(SceneBadInput, HugeImageDimensionsAreRefusedFromTheHeader) {
  const std::vector<uint8_t> png = png_header(100000, 100000);
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteLength": )" + std::to_string(png.size()) +
                            R"(}], "images": [{"bufferView": 0, "mimeType": "image/png"}])";
  expect_error(load_bytes(glb_with(parts, png), "image.glb"),
               {"image.glb", "image 0", "100000 x 100000 pixels", "the limit is 16384"}, ErrorCode::kInvalidSize);
  // The same from a data URI in a .gltf, with a limit the caller sets.
  const std::vector<uint8_t> small = png_header(300, 20);
  const std::string json =
      R"({"asset": {"version": "2.0"}, "images": [{"uri": ")" + test_gltf::data_uri(small, "image/png") + R"("}]})";
  expect_error(load_gltf_from_memory(test_gltf::as_bytes(std::vector<uint8_t>(json.begin(), json.end())), "image.gltf",
                                     {.max_image_side = 256}),
               {"image.gltf", "image 0", "300 x 20 pixels", "the limit is 256"}, ErrorCode::kInvalidSize);
  // An image in a buffer view that is itself past the buffer.
  const std::string past = R"("bufferViews": [{"buffer": 0, "byteOffset": 4, "byteLength": )" +
                           std::to_string(png.size()) + R"(}], "images": [{"bufferView": 0, "mimeType": "image/png"}])";
  expect_error(load_bytes(glb_with(past, png), "image.glb"), {"image.glb", "buffer view 0 spans bytes"});
}

// -- nodes, skins, animations, extensions ------------------------------------------

TEST_F(SceneBadInput, NodeCycles) {
  expect_error(load_bytes(glb_with(R"("nodes": [{"children": [1]}, {"children": [0]}])", {}), "cycle.glb"),
               {"cycle.glb", "cycle through node"}, ErrorCode::kMalformed);
  expect_error(load_bytes(glb_with(R"("nodes": [{"children": [0]}])", {}), "self.glb"),
               {"self.glb", "node 0 lists itself as a child"});
  // A root with a tree, and a three-node cycle beside it.
  expect_error(load_bytes(glb_with(R"("nodes": [{"children": [1]}, {}, {"children": [3]}, {"children": [4]},
                                               {"children": [2]}])",
                                   {}),
                          "cycle.glb"),
               {"cycle.glb", "cycle through node"});
}

TEST_F(SceneBadInput, NodeWithTwoParents) {
  expect_error(load_bytes(glb_with(R"("nodes": [{"children": [2]}, {"children": [2]}, {}])", {}), "parents.glb"),
               {"parents.glb", "node 2 has two parents, nodes 0 and 1"}, ErrorCode::kMalformed);
}

TEST_F(SceneBadInput, ReferencesOutOfRange) {
  expect_error(load_bytes(glb_with(R"("nodes": [{"children": [5]}])", {}), "child.glb"),
               {"child.glb", "node 0 has child 5 but the file has 1 nodes"});
  expect_error(load_bytes(glb_with(R"("nodes": [{"children": [-1]}])", {}), "child.glb"), {"child.glb", "child -1"});
  expect_error(load_bytes(glb_with(R"("nodes": [{}], "scenes": [{"nodes": [1]}])", {}), "scene.glb"),
               {"scene.glb", "scene 0 lists node 1"});
  expect_error(load_bytes(glb_with(R"("nodes": [{}], "scenes": [{"nodes": [0]}], "scene": 2)", {}), "scene.glb"),
               {"scene.glb", "default scene is 2"});
  expect_error(load_bytes(glb_with(R"("nodes": [{"mesh": 0}])", {}), "mesh.glb"),
               {"mesh.glb", "node 0 refers to mesh 0 but the file has 0"});
  expect_error(load_bytes(glb_with(R"("nodes": [{"camera": 4}])", {}), "camera.glb"), {"camera.glb", "camera 4"});
  expect_error(
      load_bytes(glb_with(R"("nodes": [{"extensions": {"KHR_lights_punctual": {"light": 0}}}])", {}), "light.glb"),
      {"light.glb", "light 0 but the file has 0"});
  expect_error(load_bytes(glb_with(R"("textures": [{"source": 2}])", {}), "tex.glb"), {"tex.glb", "source image 2"});
  expect_error(
      load_bytes(glb_with(R"("textures": [{}], "materials": [{"normalTexture": {"index": 1}}])", {}), "mat.glb"),
      {"mat.glb", "material 0 normalTexture refers to texture 1 but the file has 1"});
  expect_error(load_bytes(glb_with(R"("samplers": [{"magFilter": 9984}], "textures": [{"sampler": 0}])", {}), "s.glb"),
               {"s.glb", "sampler 0 has magFilter 9984"});
  const std::string material = R"("bufferViews": [)" + std::string(kPositionView) + R"(], "accessors": [)" +
                               std::string(kPositionAccessor) + "], " +
                               mesh_of(R"({"attributes": {"POSITION": 0}, "material": 3})");
  expect_error(load_bytes(glb_with(material, positions().data), "m.glb"), {"m.glb", "refers to material 3"});
  const std::string accessor = R"("bufferViews": [)" + std::string(kPositionView) + R"(], "accessors": [)" +
                               std::string(kPositionAccessor) + "], " +
                               mesh_of(R"({"attributes": {"POSITION": 0, "NORMAL": 9}})");
  expect_error(load_bytes(glb_with(accessor, positions().data), "a.glb"),
               {"a.glb", "mesh 0 primitive 0 NORMAL refers to accessor 9 but the file has 1"});
}

TEST_F(SceneBadInput, UnsupportedRequiredExtension) {
  const std::string parts = R"("extensionsUsed": ["KHR_draco_mesh_compression"],
      "extensionsRequired": ["KHR_draco_mesh_compression"])";
  expect_error(load_bytes(glb_with(parts, {}), "draco.glb"),
               {"draco.glb", "requires extension 'KHR_draco_mesh_compression'"}, ErrorCode::kUnsupported);
  // Used but not required: loaded, and listed as ignored.
  Result<Model> used = load_bytes(glb_with(R"("extensionsUsed": ["KHR_draco_mesh_compression"])", {}), "draco.glb");
  ASSERT_TRUE(used.ok()) << used.error().message;
  EXPECT_EQ(used->extensions_unsupported, std::vector<std::string>{"KHR_draco_mesh_compression"});
}

// Times in view 0 (3 floats), outputs in view 1 (3 VEC3).
std::string animation_file(const std::string& times_and_sampler, Bytes* b) {
  b->put_all<float>({0, 1, 2, 0, 0, 0, 1, 1, 1, 2, 2, 2});
  return R"("bufferViews": [{"buffer": 0, "byteLength": 12}, {"buffer": 0, "byteOffset": 12, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}],
      "nodes": [{}], "animations": [)" +
         times_and_sampler + "]";
}

TEST_F(SceneBadInput, AnimationSamplerWithDecreasingTimes) {
  Bytes b;
  const std::string parts = animation_file(R"({"samplers": [{"input": 0, "output": 1}],
      "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]})",
                                           &b);
  b.data[4 * 2] = 0;  // times 0, 1, then 2 -> 0 (the float 2.0f is 00 00 00 40: clear its high byte)
  b.data[4 * 2 + 3] = 0;
  expect_error(load_bytes(glb_with(parts, b.data), "anim.glb"),
               {"anim.glb", "animation 0 sampler 0 input times are not strictly increasing: key 2"},
               ErrorCode::kMalformed);
}

TEST_F(SceneBadInput, AnimationsThatDoNotFit) {
  auto check = [](const std::string& animation, const std::vector<std::string>& parts) {
    Bytes b;
    const std::string json = animation_file(animation, &b);
    expect_error(load_bytes(glb_with(json, b.data), "anim.glb"), parts);
  };
  check(
      R"({"samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 0, "target": {"node": 3, "path": "scale"}}]})",
      {"anim.glb", "channel 0 targets node 3"});
  check(
      R"({"samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 2, "target": {"node": 0, "path": "scale"}}]})",
      {"anim.glb", "channel 0 uses sampler 2"});
  check(
      R"({"samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}]})",
      {"anim.glb", "sampler 0 output", "is VEC3, not VEC4"});
  check(R"({"samplers": [{"input": 0, "output": 1, "interpolation": "CUBICSPLINE"}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]})",
        {"anim.glb", "3 key times but 3 output elements; 9 expected"});
  check(R"({"samplers": [{"input": 0, "output": 1, "interpolation": "SMOOTH"}], "channels": []})",
        {"anim.glb", "interpolation 'SMOOTH'"});
  check(
      R"({"samplers": [{"input": 0, "output": 1}], "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]})",
      {"anim.glb", "no mesh with morph targets"});
}

TEST_F(SceneBadInput, SkinJointOutOfRange) {
  expect_error(load_bytes(glb_with(R"("nodes": [{}], "skins": [{"joints": [0, 7]}])", {}), "skin.glb"),
               {"skin.glb", "skin 0 has joint node 7 but the file has 1 nodes"}, ErrorCode::kMalformed);
  expect_error(load_bytes(glb_with(R"("nodes": [{}], "skins": [{"joints": [0], "skeleton": 4}])", {}), "skin.glb"),
               {"skin.glb", "skeleton node 4"});
  // Fewer inverse bind matrices than joints.
  Bytes b;
  for (int i = 0; i < 16; ++i) b.put(i % 5 == 0 ? 1.0f : 0.0f);
  const std::string parts = R"("bufferViews": [{"buffer": 0, "byteLength": 64}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 1, "type": "MAT4"}],
      "nodes": [{}, {}], "skins": [{"joints": [0, 1], "inverseBindMatrices": 0}])";
  expect_error(load_bytes(glb_with(parts, b.data), "skin.glb"), {"skin.glb", "1 matrices for 2 joints"});
}

TEST_F(SceneBadInput, CamerasAndLightsOutOfRange) {
  expect_error(
      load_bytes(glb_with(R"("cameras": [{"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}}])", {}),
                 "cam.glb"),
      {"cam.glb", "camera 0 has yfov"});
  expect_error(load_bytes(glb_with(R"("cameras": [{"type": "orthographic",
                                       "orthographic": {"xmag": 1, "ymag": 1, "znear": 5, "zfar": 1}}])",
                                   {}),
                          "cam.glb"),
               {"cam.glb", "camera 0 has znear"});
  expect_error(
      load_bytes(glb_with(R"("extensions": {"KHR_lights_punctual": {"lights": [{"type": "area"}]}})", {}), "light.glb"),
      {"light.glb", "light 0 has type 'area'"});
  expect_error(load_bytes(glb_with(R"("extensions": {"KHR_lights_punctual": {"lights": [
                                       {"type": "spot", "spot": {"innerConeAngle": 1.0, "outerConeAngle": 0.5}}]}})",
                                   {}),
                          "light.glb"),
               {"light.glb", "cone angles"});
}

// -- the file itself ---------------------------------------------------------------

TEST_F(SceneBadInput, EmptyFile) {
  const std::string path = write("empty.glb", std::vector<uint8_t>{});
  expect_error(load_gltf(path), {path, "the file is empty"}, ErrorCode::kMalformed);
  expect_error(load_scene(path), {path, "the file is empty"});
}

TEST_F(SceneBadInput, DirectoryInsteadOfAFile) {
  fs::create_directories(dir_ / "folder.gltf");
  const std::string path = (dir_ / "folder.gltf").string();
  expect_error(load_gltf(path), {path, "Is a directory"}, ErrorCode::kIo);
  expect_error(load_scene(path), {path, "Is a directory"}, ErrorCode::kIo);
}

// A named pipe as the .glb, as a .gltf's .bin or as its image: refused at
// once, naming the file, never waited on.
TEST_F(SceneBadInput, FifoWhereAFileIsExpected) {
  {
    const test::Fifo glb((dir_ / "pipe.glb").string());
    expect_error(test::returns_promptly(glb, [&] { return load_scene(glb.path()); }),
                 {"cannot read '" + glb.path() + "': not a regular file (a FIFO)"}, ErrorCode::kIo);
  }
  fs::copy_file(kAssets / "Box/glTF/Box.gltf", dir_ / "Box.gltf");
  const std::string path = (dir_ / "Box.gltf").string();
  {
    const test::Fifo bin((dir_ / "Box0.bin").string());
    expect_error(test::returns_promptly(bin, [&] { return load_gltf(path); }),
                 {path, "buffer 0 refers to 'Box0.bin', which cannot be read: not a regular file (a FIFO)"},
                 ErrorCode::kIo);
  }
  for (const char* f : {"BoxTextured.gltf", "BoxTextured0.bin"})
    fs::copy_file(kAssets / "BoxTextured/glTF" / f, dir_ / f);
  const std::string textured = (dir_ / "BoxTextured.gltf").string();
  const test::Fifo image((dir_ / "CesiumLogoFlat.png").string());
  expect_error(test::returns_promptly(image, [&] { return load_gltf(textured); }),
               {textured, "image 0 refers to 'CesiumLogoFlat.png', which cannot be read: not a regular file (a FIFO)"},
               ErrorCode::kIo);
}

TEST_F(SceneBadInput, MissingFile) {
  const std::string path = (dir_ / "nothing.glb").string();
  expect_error(load_gltf(path), {path, "No such file"}, ErrorCode::kIo);
}

// -- robustness: cut and corrupted sample files ---------------------------------

// The small samples: .glb, .gltf with a .bin and an image beside it, and
// .gltf with everything in data URIs. Each is loaded from memory under its
// own path, so that its files resolve.
const char* const kSmallSamples[] = {
    "Box/glTF-Binary/Box.glb",
    "Box/glTF/Box.gltf",
    "BoxTextured/glTF-Binary/BoxTextured.glb",
    "BoxTextured/glTF/BoxTextured.gltf",
    "BoxVertexColors/glTF-Binary/BoxVertexColors.glb",
    "Cameras/glTF-Embedded/Cameras.gltf",
    "RiggedSimple/glTF-Binary/RiggedSimple.glb",
    "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
    "Triangle/glTF-Embedded/Triangle.gltf",
    "TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf",
};

// Loading returns, and an error message names the file.
void loads_or_fails_cleanly(const std::vector<uint8_t>& bytes, const std::string& path, const std::string& trial) {
  const Result<Model> m = load_gltf_from_memory(test_gltf::as_bytes(bytes), path);
  if (m.ok()) {
    for (const Mesh& mesh : m->meshes) {
      for (const Primitive& p : mesh.primitives) {
        ASSERT_EQ(p.positions.size(), p.vertex_count) << trial;
        for (uint32_t index : p.indices) ASSERT_LT(index, p.vertex_count) << trial;
      }
    }
  } else {
    ASSERT_NE(m.error().message.find(path), std::string::npos) << trial << ": " << m.error().message;
  }
}

TEST(SceneRobustness, CutSampleFilesLoadOrFailCleanly) {
  for (const char* sample : kSmallSamples) {
    const std::string path = (kAssets / sample).string();
    const std::vector<uint8_t> bytes = test_gltf::read_file(path);
    ASSERT_FALSE(bytes.empty()) << path;
    ASSERT_TRUE(load_gltf_from_memory(test_gltf::as_bytes(bytes), path).ok()) << path;
    // Every length in the first 64 bytes, then 64 spread over the rest.
    std::vector<size_t> cuts;
    for (size_t n = 0; n < std::min<size_t>(64, bytes.size()); ++n) cuts.push_back(n);
    for (size_t k = 1; k <= 64; ++k) cuts.push_back(bytes.size() * k / 65);
    for (size_t n : cuts) {
      loads_or_fails_cleanly(std::vector<uint8_t>(bytes.begin(), bytes.begin() + long(n)), path,
                             std::string(sample) + " cut to " + std::to_string(n));
    }
  }
}

TEST(SceneRobustness, CorruptedSampleFilesLoadOrFailCleanly) {
  const uint32_t seed = 20261101;
  SCOPED_TRACE("seed " + std::to_string(seed));
  uint32_t state = seed;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (const char* sample : kSmallSamples) {
    const std::string path = (kAssets / sample).string();
    const std::vector<uint8_t> valid = test_gltf::read_file(path);
    ASSERT_FALSE(valid.empty()) << path;
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<uint8_t> bytes = valid;
      // One byte changed, sometimes to a digit (so counts and indices in
      // the JSON change rather than break it), sometimes to anything.
      const size_t at = next() % bytes.size();
      const uint32_t r = next();
      bytes[at] = r % 2 ? uint8_t('0' + r / 2 % 10) : uint8_t(r >> 4);
      loads_or_fails_cleanly(bytes, path,
                             std::string(sample) + " trial " + std::to_string(trial) + ": byte " + std::to_string(at));
    }
  }
}

}  // namespace
}  // namespace tessera::scene
