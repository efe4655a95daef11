// The glTF 2.0 loader (src/scene/gltf_loader.cpp) on the Khronos sample
// models in tests/assets/gltf, every variant of each, with facts read off
// their JSON and binaries; and on small files built here that exercise what
// the samples do not: every component type normalized and not, byte
// strides and offsets, sparse accessors without a base, every primitive
// mode, samplers, the KHR extensions, morph targets and animation outputs
// of integer types. Tolerances: decoded floats are compared exactly where
// the file holds the value, to 1e-6 where a division produced it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "gltf_builder.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

namespace fs = std::filesystem;
using test_gltf::Bytes;
using test_gltf::glb_with;

const fs::path kAssets = fs::path(TESSERA_TEST_ASSETS_DIR) / "gltf";

std::string asset(const std::string& relative) { return (kAssets / relative).string(); }

Model load_ok(const std::string& path) {
  Result<Model> model = load_gltf(path);
  EXPECT_TRUE(model.ok()) << path << ": " << (model.ok() ? "" : model.error().message);
  return model.ok() ? std::move(model).value() : Model{};
}

Model load_memory_ok(const std::vector<uint8_t>& bytes, const std::string& name = "memory.glb") {
  Result<Model> model = load_gltf_from_memory(test_gltf::as_bytes(bytes), name);
  EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error().message);
  return model.ok() ? std::move(model).value() : Model{};
}

// Every model variant in tests/assets/gltf.
const char* const kVariants[] = {
    "AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf",
    "AnimatedCube/glTF/AnimatedCube.gltf",
    "Avocado/glTF/Avocado.gltf",
    "Box/glTF-Binary/Box.glb",
    "Box/glTF-Embedded/Box.gltf",
    "Box/glTF/Box.gltf",
    "BoxTextured/glTF-Binary/BoxTextured.glb",
    "BoxTextured/glTF-Embedded/BoxTextured.gltf",
    "BoxTextured/glTF/BoxTextured.gltf",
    "BoxVertexColors/glTF-Binary/BoxVertexColors.glb",
    "BoxVertexColors/glTF/BoxVertexColors.gltf",
    "Cameras/glTF-Embedded/Cameras.gltf",
    "Cameras/glTF/Cameras.gltf",
    "CesiumMan/glTF-Binary/CesiumMan.glb",
    "CesiumMan/glTF/CesiumMan.gltf",
    "DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
    "Duck/glTF-Binary/Duck.glb",
    "Duck/glTF/Duck.gltf",
    "MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb",
    "MetalRoughSpheresNoTextures/glTF/MetalRoughSpheresNoTextures.gltf",
    "MultiUVTest/glTF-Binary/MultiUVTest.glb",
    "MultiUVTest/glTF/MultiUVTest.gltf",
    "NormalTangentTest/glTF/NormalTangentTest.gltf",
    "OrientationTest/glTF-Binary/OrientationTest.glb",
    "OrientationTest/glTF/OrientationTest.gltf",
    "RiggedSimple/glTF-Binary/RiggedSimple.glb",
    "RiggedSimple/glTF/RiggedSimple.gltf",
    "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
    "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
    "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb",
    "TextureCoordinateTest/glTF/TextureCoordinateTest.gltf",
    "TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb",
    "TextureSettingsTest/glTF/TextureSettingsTest.gltf",
    "Triangle/glTF-Embedded/Triangle.gltf",
    "Triangle/glTF/Triangle.gltf",
    "TriangleWithoutIndices/glTF-Embedded/TriangleWithoutIndices.gltf",
    "TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf",
    "VertexColorTest/glTF-Binary/VertexColorTest.glb",
    "VertexColorTest/glTF/VertexColorTest.gltf",
};

class EveryVariant : public testing::TestWithParam<const char*> {};

TEST_P(EveryVariant, LoadsWithEverythingDecoded) {
  const std::string path = asset(GetParam());
  Result<Model> loaded = load_gltf(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Model& model = loaded.value();
  EXPECT_EQ(model.format, fs::path(path).extension() == ".glb" ? "glb" : "glTF");
  EXPECT_FALSE(model.meshes.empty());
  EXPECT_FALSE(model.scenes.empty());
  for (const Mesh& mesh : model.meshes) {
    for (const Primitive& p : mesh.primitives) {
      EXPECT_EQ(p.positions.size(), p.vertex_count);
      EXPECT_TRUE(p.normals.empty() || p.normals.size() == p.vertex_count);
      EXPECT_TRUE(p.tangents.empty() || p.tangents.size() == p.vertex_count);
      for (uint32_t index : p.indices) ASSERT_LT(index, p.vertex_count);
    }
  }
  for (const ImageData& image : model.images) {
    EXPECT_GT(image.image.width, 0u);
    EXPECT_EQ(image.image.pixels.size(), size_t(image.image.width) * image.image.height * 4);
  }
  for (const TextureData& texture : model.textures) {
    EXPECT_GE(texture.image, 0);
    EXPECT_LT(texture.image, int32_t(model.images.size()));
  }
}

INSTANTIATE_TEST_SUITE_P(Assets, EveryVariant, testing::ValuesIn(kVariants),
                         [](const testing::TestParamInfo<const char*>& param) {
                           std::string name = param.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

// The list above names every .gltf and .glb the folder holds, so a model
// added without being listed fails here.
TEST(Assets, TheVariantListCoversTheFolder) {
  std::set<std::string> listed(std::begin(kVariants), std::end(kVariants));
  std::set<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(kAssets)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") found.insert(fs::relative(entry.path(), kAssets).generic_string());
  }
  EXPECT_EQ(listed, found);
}

// -- facts from the sample files ---------------------------------------------

TEST(SampleModels, BoxHasOneCubeOf24VerticesAnd36Indices) {
  const Model box = load_ok(asset("Box/glTF/Box.gltf"));
  ASSERT_EQ(box.meshes.size(), 1u);
  ASSERT_EQ(box.meshes[0].primitives.size(), 1u);
  const Primitive& p = box.meshes[0].primitives[0];
  EXPECT_EQ(p.topology, Topology::kTriangleList);
  EXPECT_EQ(p.vertex_count, 24u);
  EXPECT_EQ(p.indices.size(), 36u);
  EXPECT_EQ(p.normals.size(), 24u);
  for (float v : {p.bounds_min.x, p.bounds_min.y, p.bounds_min.z}) EXPECT_EQ(v, -0.5f);
  for (float v : {p.bounds_max.x, p.bounds_max.y, p.bounds_max.z}) EXPECT_EQ(v, 0.5f);
  // Box.gltf: node 0 holds the Z-up to Y-up matrix, node 1 (its child) the mesh.
  ASSERT_EQ(box.nodes.size(), 2u);
  EXPECT_TRUE(box.nodes[0].has_matrix);
  EXPECT_EQ(box.nodes[0].matrix.m[1][2], -1.0f);  // column 1, row 2 of [1,0,0,0, 0,0,-1,0, ...]
  EXPECT_EQ(box.nodes[1].parent, 0);
  EXPECT_EQ(box.nodes[1].mesh, 0);
  ASSERT_EQ(box.scenes.size(), 1u);
  EXPECT_EQ(box.scenes[0].nodes, std::vector<uint32_t>{0});
  ASSERT_EQ(box.materials.size(), 1u);
  EXPECT_FLOAT_EQ(box.materials[0].base_color_factor.x, 0.8f);
  EXPECT_EQ(box.materials[0].metallic_factor, 0.0f);
}

TEST(SampleModels, BoxVariantsGiveTheSameGeometry) {
  const Model a = load_ok(asset("Box/glTF/Box.gltf"));
  const Model b = load_ok(asset("Box/glTF-Binary/Box.glb"));
  const Model c = load_ok(asset("Box/glTF-Embedded/Box.gltf"));
  for (const Model* m : {&b, &c}) {
    ASSERT_EQ(m->meshes.size(), 1u);
    const Primitive& p = m->meshes[0].primitives[0];
    const Primitive& ref = a.meshes[0].primitives[0];
    EXPECT_EQ(p.indices, ref.indices);
    ASSERT_EQ(p.positions.size(), ref.positions.size());
    for (size_t i = 0; i < p.positions.size(); ++i) {
      EXPECT_EQ(p.positions[i].x, ref.positions[i].x);
      EXPECT_EQ(p.positions[i].y, ref.positions[i].y);
      EXPECT_EQ(p.positions[i].z, ref.positions[i].z);
      EXPECT_EQ(p.normals[i].z, ref.normals[i].z);
    }
  }
  EXPECT_EQ(a.format, "glTF");
  EXPECT_EQ(b.format, "glb");
}

TEST(SampleModels, BoxTexturedSamplesItsBaseColourAsTheSamplerSays) {
  for (const char* variant : {"BoxTextured/glTF/BoxTextured.gltf", "BoxTextured/glTF-Binary/BoxTextured.glb",
                              "BoxTextured/glTF-Embedded/BoxTextured.gltf"}) {
    SCOPED_TRACE(variant);
    const Model m = load_ok(asset(variant));
    ASSERT_EQ(m.materials.size(), 1u);
    const TextureUse& base = m.materials[0].base_color;
    ASSERT_EQ(base.texture, 0);
    EXPECT_EQ(base.texcoord, 0u);
    ASSERT_EQ(m.textures.size(), 1u);
    const TextureData& t = m.textures[0];
    // sampler 0: magFilter 9729 (LINEAR), minFilter 9986 (NEAREST_MIPMAP_LINEAR), wrap 10497 (REPEAT).
    EXPECT_TRUE(t.sampler_given);
    EXPECT_EQ(t.sampler.mag_filter, Filter::kLinear);
    EXPECT_EQ(t.sampler.min_filter, Filter::kNearest);
    EXPECT_EQ(t.sampler.mipmap_mode, MipmapMode::kLinear);
    EXPECT_EQ(t.sampler.address_u, AddressMode::kRepeat);
    EXPECT_EQ(t.sampler.address_v, AddressMode::kRepeat);
    ASSERT_EQ(m.images.size(), 1u);
    EXPECT_EQ(m.images[0].image.width, 256u);  // CesiumLogoFlat.png
    EXPECT_EQ(m.images[0].image.height, 256u);
    EXPECT_EQ(m.meshes[0].primitives[0].texcoords.size(), 1u);
  }
}

TEST(SampleModels, TriangleWithoutIndicesHasThreeVerticesAndNoIndices) {
  for (const char* variant : {"TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf",
                              "TriangleWithoutIndices/glTF-Embedded/TriangleWithoutIndices.gltf"}) {
    const Model m = load_ok(asset(variant));
    ASSERT_EQ(m.meshes.size(), 1u);
    const Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.vertex_count, 3u);
    EXPECT_TRUE(p.indices.empty());
    EXPECT_EQ(p.material, -1);
  }
}

TEST(SampleModels, SimpleSparseAccessorSubstitutesThreePositions) {
  for (const char* variant : {"SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
                              "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"}) {
    SCOPED_TRACE(variant);
    const Model m = load_ok(asset(variant));
    const Primitive& p = m.meshes[0].primitives[0];
    ASSERT_EQ(p.vertex_count, 14u);
    // The base: x = 0..6 along y = 0, then again along y = 1. The sparse
    // part (indices 8, 10, 12) moves three of the second row up.
    const Vec3f sparse[3] = {{1, 2, 0}, {3, 3, 0}, {5, 4, 0}};
    for (uint32_t v = 0; v < 14; ++v) {
      Vec3f expected{float(v % 7), float(v / 7), 0};
      if (v == 8) expected = sparse[0];
      if (v == 10) expected = sparse[1];
      if (v == 12) expected = sparse[2];
      EXPECT_EQ(p.positions[v].x, expected.x) << "vertex " << v;
      EXPECT_EQ(p.positions[v].y, expected.y) << "vertex " << v;
      EXPECT_EQ(p.positions[v].z, expected.z) << "vertex " << v;
    }
    EXPECT_EQ(p.bounds_max.y, 4.0f);  // the accessor's max: [6, 4, 0]
    EXPECT_EQ(p.bounds_max.x, 6.0f);
  }
}

TEST(SampleModels, MultiUVTestHasTwoUvSetsAndTexturesOnEach) {
  for (const char* variant : {"MultiUVTest/glTF/MultiUVTest.gltf", "MultiUVTest/glTF-Binary/MultiUVTest.glb"}) {
    const Model m = load_ok(asset(variant));
    const Primitive& p = m.meshes[0].primitives[0];
    ASSERT_EQ(p.texcoords.size(), 2u);
    EXPECT_EQ(p.texcoords[0].size(), p.vertex_count);
    EXPECT_EQ(p.texcoords[1].size(), p.vertex_count);
    const Material& mat = m.materials[0];
    EXPECT_EQ(mat.base_color.texture, 0);
    EXPECT_EQ(mat.base_color.texcoord, 0u);
    EXPECT_EQ(mat.emissive.texture, 1);
    EXPECT_EQ(mat.emissive.texcoord, 1u);
    EXPECT_EQ(mat.emissive_factor.x, 1.0f);
    // Its sampler is {}: filters left to the renderer.
    EXPECT_FALSE(m.textures[0].sampler_given);
    EXPECT_EQ(m.textures[0].sampler.mipmap_mode, MipmapMode::kLinear);
  }
}

TEST(SampleModels, TextureSettingsTestMapsTheWrapModes) {
  const Model m = load_ok(asset("TextureSettingsTest/glTF/TextureSettingsTest.gltf"));
  ASSERT_EQ(m.textures.size(), 9u);
  // textures 0..5 use samplers 3, 4, 2, 1, 1, 2: (wrapS, wrapT) of
  // sampler 1 = (REPEAT, CLAMP), 2 = (CLAMP, REPEAT), 3 = (REPEAT, MIRROR), 4 = (MIRROR, REPEAT).
  const std::pair<AddressMode, AddressMode> expected[6] = {
      {AddressMode::kRepeat, AddressMode::kMirroredRepeat}, {AddressMode::kMirroredRepeat, AddressMode::kRepeat},
      {AddressMode::kClampToEdge, AddressMode::kRepeat},    {AddressMode::kRepeat, AddressMode::kClampToEdge},
      {AddressMode::kRepeat, AddressMode::kClampToEdge},    {AddressMode::kClampToEdge, AddressMode::kRepeat},
  };
  for (int t = 0; t < 6; ++t) {
    EXPECT_EQ(m.textures[size_t(t)].sampler.address_u, expected[t].first) << "texture " << t;
    EXPECT_EQ(m.textures[size_t(t)].sampler.address_v, expected[t].second) << "texture " << t;
  }
  EXPECT_EQ(m.textures[8].image, 2);
  EXPECT_TRUE(m.materials[7].double_sided);   // DoubleSidedMaterial
  EXPECT_FALSE(m.materials[8].double_sided);  // SingleSidedMaterial
}

TEST(SampleModels, VertexColorTestDecodesColour0) {
  for (const char* variant :
       {"VertexColorTest/glTF/VertexColorTest.gltf", "VertexColorTest/glTF-Binary/VertexColorTest.glb"}) {
    const Model m = load_ok(asset(variant));
    ASSERT_EQ(m.meshes.size(), 2u);
    EXPECT_TRUE(m.meshes[0].primitives[0].colors.empty());
    const Primitive& p = m.meshes[1].primitives[0];
    ASSERT_EQ(p.colors.size(), 48u);
    // Accessor 10 (FLOAT VEC4): min [0, 0, 0, 1], max [1, 1, 1, 1]; its
    // first vertex is 128/255 grey.
    EXPECT_EQ(p.colors[0].x, 0.501960813999176f);
    EXPECT_EQ(p.colors[0].w, 1.0f);
    float lo = 1, hi = 0;
    for (const Vec4f& c : p.colors) {
      EXPECT_EQ(c.w, 1.0f);
      lo = std::min({lo, c.x, c.y, c.z});
      hi = std::max({hi, c.x, c.y, c.z});
    }
    EXPECT_EQ(lo, 0.0f);
    EXPECT_EQ(hi, 1.0f);
  }
}

TEST(SampleModels, CesiumManHasA19JointSkinAndA2SecondWalk) {
  for (const char* variant : {"CesiumMan/glTF/CesiumMan.gltf", "CesiumMan/glTF-Binary/CesiumMan.glb"}) {
    SCOPED_TRACE(variant);
    const Model m = load_ok(asset(variant));
    ASSERT_EQ(m.skins.size(), 1u);
    const Skin& skin = m.skins[0];
    EXPECT_EQ(skin.joints.size(), 19u);
    EXPECT_EQ(skin.skeleton, 3);
    ASSERT_EQ(skin.inverse_bind.size(), 19u);
    // Accessor 82, matrix 0, column-major as in the file.
    EXPECT_EQ(skin.inverse_bind[0].m[0][0], 0.9971418380737305f);
    EXPECT_EQ(skin.inverse_bind[0].m[0][2], 0.07555299252271652f);
    EXPECT_EQ(skin.inverse_bind[0].m[3][2], -0.6770592331886292f);
    EXPECT_EQ(skin.inverse_bind[0].m[3][3], 1.0f);
    ASSERT_EQ(m.animations.size(), 1u);
    const Animation& anim = m.animations[0];
    EXPECT_EQ(anim.channels.size(), 57u);
    EXPECT_EQ(anim.samplers.size(), 57u);
    // Every input accessor: 48 keys, min 0.04166661947965622, max 2.
    EXPECT_EQ(anim.start, 0.04166661947965622f);
    EXPECT_EQ(anim.end, 2.0f);
    for (const AnimationChannel& c : anim.channels) {
      const AnimationSampler& s = anim.samplers[c.sampler];
      EXPECT_EQ(s.input.size(), 48u);
      EXPECT_EQ(s.components, c.path == AnimPath::kRotation ? 4u : 3u);
      EXPECT_EQ(s.output.size(), 48u * s.components);
    }
    const Primitive& p = m.meshes[0].primitives[0];
    ASSERT_EQ(p.joints.size(), 1u);
    ASSERT_EQ(p.weights.size(), 1u);
    EXPECT_EQ(p.joints[0].size(), p.vertex_count);
    for (const auto& j : p.joints[0]) {
      for (uint16_t k : j) ASSERT_LT(k, 19u);
    }
    int skinned = 0;
    for (const Node& n : m.nodes) skinned += n.skin == 0 && n.mesh == 0;
    EXPECT_EQ(skinned, 1);
  }
}

TEST(SampleModels, AnimatedCubeRotatesOverTwoSeconds) {
  const Model m = load_ok(asset("AnimatedCube/glTF/AnimatedCube.gltf"));
  ASSERT_EQ(m.animations.size(), 1u);
  const Animation& anim = m.animations[0];
  EXPECT_EQ(anim.name, "animation_AnimatedCube");
  ASSERT_EQ(anim.channels.size(), 1u);
  EXPECT_EQ(anim.channels[0].path, AnimPath::kRotation);
  EXPECT_EQ(anim.channels[0].node, 0u);
  const AnimationSampler& s = anim.samplers[0];
  EXPECT_EQ(s.interpolation, Interpolation::kLinear);
  EXPECT_EQ(s.input, (std::vector<float>{0, 1, 2}));
  EXPECT_EQ(s.components, 4u);
  ASSERT_EQ(s.output.size(), 12u);
  // Key 1 is the half turn about y: (0, 1, 0, -4.37e-8) in the file.
  EXPECT_EQ(s.output[5], 1.0f);
  EXPECT_EQ(anim.start, 0.0f);
  EXPECT_EQ(anim.end, 2.0f);
}

TEST(SampleModels, RiggedSimpleHasTwoJointsAndAnimatesTheSecond) {
  for (const char* variant : {"RiggedSimple/glTF/RiggedSimple.gltf", "RiggedSimple/glTF-Binary/RiggedSimple.glb"}) {
    const Model m = load_ok(asset(variant));
    ASSERT_EQ(m.skins.size(), 1u);
    EXPECT_EQ(m.skins[0].joints, (std::vector<uint32_t>{3, 4}));
    EXPECT_EQ(m.skins[0].skeleton, 3);
    EXPECT_EQ(m.nodes[4].parent, 3);
    EXPECT_FALSE(m.nodes[4].has_matrix);
    EXPECT_EQ(m.nodes[4].trs.translation.z, 4.187077045440674f);
    EXPECT_EQ(m.nodes[4].trs.rotation.w, -0.9999999403953552f);
    EXPECT_TRUE(m.nodes[3].has_matrix);
    EXPECT_EQ(m.nodes[3].matrix.m[3][2], -4.1803297996521f);
    ASSERT_EQ(m.animations.size(), 1u);
    EXPECT_EQ(m.animations[0].channels.size(), 3u);
    for (const AnimationChannel& c : m.animations[0].channels) EXPECT_EQ(c.node, 4u);
    EXPECT_EQ(m.animations[0].end, 2.083333015441895f);
  }
}

TEST(SampleModels, CamerasHasAPerspectiveAndAnOrthographicCamera) {
  for (const char* variant : {"Cameras/glTF/Cameras.gltf", "Cameras/glTF-Embedded/Cameras.gltf"}) {
    const Model m = load_ok(asset(variant));
    ASSERT_EQ(m.cameras.size(), 2u);
    const Camera& p = m.cameras[0];
    EXPECT_EQ(p.type, Camera::Type::kPerspective);
    EXPECT_EQ(p.yfov, 0.7f);
    EXPECT_EQ(p.aspect, 1.0f);
    EXPECT_EQ(p.znear, 0.01f);
    EXPECT_EQ(p.zfar, 100.0f);
    const Camera& o = m.cameras[1];
    EXPECT_EQ(o.type, Camera::Type::kOrthographic);
    EXPECT_EQ(o.xmag, 1.0f);
    EXPECT_EQ(o.ymag, 1.0f);
    EXPECT_EQ(o.zfar, 100.0f);
    EXPECT_EQ(m.nodes[1].camera, 0);
    EXPECT_EQ(m.nodes[2].camera, 1);
    EXPECT_EQ(m.nodes[2].trs.translation.z, 3.0f);
  }
}

TEST(SampleModels, AlphaBlendModeTestHasEveryAlphaMode) {
  const Model m = load_ok(asset("AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf"));
  ASSERT_EQ(m.materials.size(), 6u);
  EXPECT_EQ(m.materials[0].alpha_mode, AlphaMode::kOpaque);  // MatBed: no alphaMode
  EXPECT_FALSE(m.materials[0].double_sided);
  EXPECT_EQ(m.materials[1].alpha_mode, AlphaMode::kBlend);
  EXPECT_EQ(m.materials[2].alpha_mode, AlphaMode::kMask);
  EXPECT_EQ(m.materials[2].alpha_cutoff, 0.25f);
  EXPECT_EQ(m.materials[3].alpha_mode, AlphaMode::kMask);
  EXPECT_EQ(m.materials[3].alpha_cutoff, 0.75f);
  EXPECT_EQ(m.materials[4].alpha_mode, AlphaMode::kMask);
  EXPECT_EQ(m.materials[4].alpha_cutoff, 0.5f);  // the default
  EXPECT_EQ(m.materials[5].alpha_mode, AlphaMode::kOpaque);
  EXPECT_TRUE(m.materials[5].double_sided);
  // The file gives its own tangents: none are generated.
  for (const Mesh& mesh : m.meshes) {
    for (const Primitive& p : mesh.primitives) EXPECT_FALSE(p.tangents_generated);
  }
}

TEST(SampleModels, DamagedHelmetHasFiveTexturesAndGeneratedTangents) {
  const Model m = load_ok(asset("DamagedHelmet/glTF-Binary/DamagedHelmet.glb"));
  ASSERT_EQ(m.materials.size(), 1u);
  const Material& mat = m.materials[0];
  EXPECT_EQ(mat.base_color.texture, 0);
  EXPECT_EQ(mat.metallic_roughness.texture, 1);
  EXPECT_EQ(mat.emissive.texture, 2);
  EXPECT_EQ(mat.occlusion.texture, 3);
  EXPECT_EQ(mat.normal.texture, 4);
  ASSERT_EQ(m.images.size(), 5u);
  for (const ImageData& image : m.images) {
    EXPECT_EQ(image.image.width, 2048u);
    EXPECT_EQ(image.image.height, 2048u);
  }
  const Primitive& p = m.meshes[0].primitives[0];
  ASSERT_TRUE(p.tangents_generated);
  ASSERT_EQ(p.tangents.size(), p.vertex_count);
  int flipped = 0;
  for (size_t i = 0; i < p.tangents.size(); ++i) {
    const Vec4f t = p.tangents[i];
    ASSERT_TRUE(t.w == 1.0f || t.w == -1.0f) << "vertex " << i;
    flipped += t.w < 0;
    const double len = std::sqrt(double(t.x) * t.x + double(t.y) * t.y + double(t.z) * t.z);
    ASSERT_NEAR(len, 1.0, 1e-5) << "vertex " << i;
    const Vec3f n = p.normals[i];
    const double nlen = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
    ASSERT_NEAR((double(n.x) * t.x + double(n.y) * t.y + double(n.z) * t.z) / nlen, 0.0, 1e-5) << "vertex " << i;
  }
  // The helmet's UV layout mirrors parts of it: both handednesses occur.
  EXPECT_GT(flipped, 0);
  EXPECT_LT(size_t(flipped), p.tangents.size());
}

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

TEST(Materials, SamplersMapEveryFilterAndWrapMode) {
  struct Case {
    int mag, min, wrap_s, wrap_t;
    Filter mag_filter, min_filter;
    MipmapMode mip;
    AddressMode u, v;
  };
  const Case cases[] = {
      {9728, 9728, 33071, 33648, Filter::kNearest, Filter::kNearest, MipmapMode::kNone, AddressMode::kClampToEdge,
       AddressMode::kMirroredRepeat},
      {9729, 9729, 10497, 33071, Filter::kLinear, Filter::kLinear, MipmapMode::kNone, AddressMode::kRepeat,
       AddressMode::kClampToEdge},
      {9728, 9984, 33648, 10497, Filter::kNearest, Filter::kNearest, MipmapMode::kNearest, AddressMode::kMirroredRepeat,
       AddressMode::kRepeat},
      {9729, 9985, 10497, 10497, Filter::kLinear, Filter::kLinear, MipmapMode::kNearest, AddressMode::kRepeat,
       AddressMode::kRepeat},
      {9729, 9986, 10497, 10497, Filter::kLinear, Filter::kNearest, MipmapMode::kLinear, AddressMode::kRepeat,
       AddressMode::kRepeat},
      {9728, 9987, 10497, 10497, Filter::kNearest, Filter::kLinear, MipmapMode::kLinear, AddressMode::kRepeat,
       AddressMode::kRepeat},
  };
  std::string samplers, textures;
  for (const Case& c : cases) {
    samplers += std::string(samplers.empty() ? "" : ",") + R"({"magFilter": )" + std::to_string(c.mag) +
                R"(, "minFilter": )" + std::to_string(c.min) + R"(, "wrapS": )" + std::to_string(c.wrap_s) +
                R"(, "wrapT": )" + std::to_string(c.wrap_t) + "}";
    textures += std::string(textures.empty() ? "" : ",") + R"({"sampler": )" + std::to_string(&c - cases) + "}";
  }
  textures += R"(, {}, {"sampler": 6})";
  samplers += R"(, {"wrapS": 33071})";
  const Model m = load_memory_ok(glb_with(R"("samplers": [)" + samplers + R"(], "textures": [)" + textures + "]", {}),
                                 "samplers.glb");
  ASSERT_EQ(m.textures.size(), 8u);
  for (size_t i = 0; i < 6; ++i) {
    const SamplerDesc& s = m.textures[i].sampler;
    EXPECT_TRUE(m.textures[i].sampler_given);
    EXPECT_EQ(s.mag_filter, cases[i].mag_filter) << i;
    EXPECT_EQ(s.min_filter, cases[i].min_filter) << i;
    EXPECT_EQ(s.mipmap_mode, cases[i].mip) << i;
    EXPECT_EQ(s.address_u, cases[i].u) << i;
    EXPECT_EQ(s.address_v, cases[i].v) << i;
  }
  // No sampler, and a sampler without filters: trilinear, repeat (but the wrap the file gives).
  for (size_t i : {6u, 7u}) {
    EXPECT_FALSE(m.textures[i].sampler_given);
    EXPECT_EQ(m.textures[i].sampler.mag_filter, Filter::kLinear);
    EXPECT_EQ(m.textures[i].sampler.min_filter, Filter::kLinear);
    EXPECT_EQ(m.textures[i].sampler.mipmap_mode, MipmapMode::kLinear);
    EXPECT_EQ(m.textures[i].sampler.address_v, AddressMode::kRepeat);
  }
  EXPECT_EQ(m.textures[6].sampler.address_u, AddressMode::kRepeat);
  EXPECT_EQ(m.textures[7].sampler.address_u, AddressMode::kClampToEdge);
  EXPECT_EQ(m.textures[6].image, -1);
}

TEST(Materials, KhrExtensionsAreRead) {
  const std::string parts = R"("extensionsUsed": ["KHR_texture_transform", "KHR_materials_emissive_strength",
                                     "KHR_materials_unlit", "KHR_lights_punctual", "EXT_something_else"],
      "textures": [{}, {}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 0.75], "metallicFactor": 0.1,
                       "roughnessFactor": 0.9,
                       "baseColorTexture": {"index": 1, "texCoord": 1, "extensions": {"KHR_texture_transform":
                           {"offset": [0.5, -1], "rotation": 1.5, "scale": [2, 3], "texCoord": 2}}}},
                     "normalTexture": {"index": 0, "scale": 0.5},
                     "occlusionTexture": {"index": 1, "strength": 0.3,
                                          "extensions": {"KHR_texture_transform": {"scale": [4, 4]}}},
                     "emissiveFactor": [1, 0.5, 0],
                     "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 5},
                                    "KHR_materials_unlit": {}},
                     "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": true}],
      "extensions": {"KHR_lights_punctual": {"lights": [
          {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 20, "range": 10,
           "spot": {"innerConeAngle": 0.1, "outerConeAngle": 0.5}},
          {"type": "point"}, {"type": "directional", "intensity": 3}]}},
      "nodes": [{"extensions": {"KHR_lights_punctual": {"light": 2}}}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}])";
  const Model m = load_memory_ok(glb_with(parts, {}));
  ASSERT_EQ(m.materials.size(), 1u);
  const Material& mat = m.materials[0];
  EXPECT_EQ(mat.base_color_factor.y, 0.25f);
  EXPECT_EQ(mat.base_color_factor.w, 0.75f);
  EXPECT_EQ(mat.metallic_factor, 0.1f);
  EXPECT_EQ(mat.roughness_factor, 0.9f);
  EXPECT_EQ(mat.base_color.texture, 1);
  EXPECT_TRUE(mat.base_color.has_transform);
  EXPECT_EQ(mat.base_color.texcoord, 2u);  // the transform's texCoord overrides the textureInfo's
  EXPECT_EQ(mat.base_color.offset.x, 0.5f);
  EXPECT_EQ(mat.base_color.offset.y, -1.0f);
  EXPECT_EQ(mat.base_color.rotation, 1.5f);
  EXPECT_EQ(mat.base_color.uv_scale.y, 3.0f);
  EXPECT_EQ(mat.normal.texture, 0);
  EXPECT_EQ(mat.normal.scale, 0.5f);
  EXPECT_FALSE(mat.normal.has_transform);
  EXPECT_EQ(mat.occlusion.scale, 0.3f);
  EXPECT_TRUE(mat.occlusion.has_transform);
  EXPECT_EQ(mat.occlusion.uv_scale.x, 4.0f);
  EXPECT_EQ(mat.occlusion.offset.x, 0.0f);
  EXPECT_FALSE(mat.metallic_roughness.valid());
  EXPECT_EQ(mat.emissive_factor.y, 0.5f);
  EXPECT_EQ(mat.emissive_strength, 5.0f);
  EXPECT_TRUE(mat.unlit);
  EXPECT_EQ(mat.alpha_mode, AlphaMode::kMask);
  EXPECT_EQ(mat.alpha_cutoff, 0.3f);
  EXPECT_TRUE(mat.double_sided);

  ASSERT_EQ(m.lights.size(), 3u);
  EXPECT_EQ(m.lights[0].type, Light::Type::kSpot);
  EXPECT_EQ(m.lights[0].color.y, 0.5f);
  EXPECT_EQ(m.lights[0].intensity, 20.0f);
  EXPECT_EQ(m.lights[0].range, 10.0f);
  EXPECT_EQ(m.lights[0].inner_cone, 0.1f);
  EXPECT_EQ(m.lights[0].outer_cone, 0.5f);
  EXPECT_EQ(m.lights[1].type, Light::Type::kPoint);
  EXPECT_EQ(m.lights[1].color.x, 1.0f);
  EXPECT_EQ(m.lights[1].range, 0.0f);
  EXPECT_EQ(m.lights[2].type, Light::Type::kDirectional);
  EXPECT_EQ(m.lights[2].intensity, 3.0f);
  EXPECT_EQ(m.nodes[0].light, 2);
  EXPECT_EQ(m.nodes[1].light, 0);

  EXPECT_EQ(m.extensions_used.size(), 5u);
  EXPECT_EQ(m.extensions_unsupported, std::vector<std::string>{"EXT_something_else"});
}

TEST(Animations, IntegerRotationsDecodeAndCubicSplineHasThreeValuesAKey) {
  Bytes b;
  b.put_all<float>({0, 0.5f, 1.5f});                                             // times
  for (int16_t c : {0, 0, 0, 32767, 0, 32767, 0, 0, -32768, 0, 0, 0}) b.put(c);  // rotations, SHORT normalized
  b.put_all<float>({0, 0, 0, 1, 2, 3, 0, 0, 0,  // key 0: in-tangent, value, out-tangent
                    0, 0, 0, 4, 5, 6, 0, 0, 0, 0, 0, 0, 7, 8, 9, 0, 0, 0});
  const std::string parts =
      R"("bufferViews": [{"buffer": 0, "byteLength": 12}, {"buffer": 0, "byteOffset": 12, "byteLength": 24},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 108}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"},
                    {"bufferView": 1, "componentType": 5122, "normalized": true, "count": 3, "type": "VEC4"},
                    {"bufferView": 2, "componentType": 5126, "count": 9, "type": "VEC3"}],
      "nodes": [{}],
      "animations": [{"name": "spin", "samplers": [{"input": 0, "output": 1, "interpolation": "STEP"},
                                                   {"input": 0, "output": 2, "interpolation": "CUBICSPLINE"}],
                      "channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}},
                                   {"sampler": 1, "target": {"node": 0, "path": "translation"}}]}])";
  const Model m = load_memory_ok(glb_with(parts, b.data));
  ASSERT_EQ(m.animations.size(), 1u);
  const Animation& a = m.animations[0];
  EXPECT_EQ(a.name, "spin");
  EXPECT_EQ(a.start, 0.0f);
  EXPECT_EQ(a.end, 1.5f);
  ASSERT_EQ(a.samplers.size(), 2u);
  EXPECT_EQ(a.samplers[0].interpolation, Interpolation::kStep);
  EXPECT_EQ(a.samplers[0].components, 4u);
  EXPECT_EQ(a.samplers[0].output, (std::vector<float>{0, 0, 0, 1, 0, 1, 0, 0, -1, 0, 0, 0}));
  EXPECT_EQ(a.samplers[1].interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(a.samplers[1].components, 3u);
  ASSERT_EQ(a.samplers[1].output.size(), 27u);
  EXPECT_EQ(a.samplers[1].output[12], 4.0f);
  EXPECT_EQ(a.channels[1].path, AnimPath::kTranslation);
}

TEST(Scenes, AFileWithoutScenesGetsOneOfEveryRoot) {
  const Model m = load_memory_ok(glb_with(R"("nodes": [{"children": [2]}, {}, {}])", {}), "roots.glb");
  ASSERT_EQ(m.scenes.size(), 1u);
  EXPECT_EQ(m.scenes[0].nodes, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(m.nodes[2].parent, 0);
  EXPECT_EQ(m.default_scene, 0);
}

TEST(Scenes, TheDefaultSceneIsTheFilesChoice) {
  const Model m =
      load_memory_ok(glb_with(R"("nodes": [{}, {}], "scenes": [{"nodes": [0]}, {"nodes": [1]}], "scene": 1)", {}));
  EXPECT_EQ(m.default_scene, 1);
  ASSERT_EQ(m.scenes.size(), 2u);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(Formats, AGlbIsToldByItsBytesAndAGltfTooWhateverTheName) {
  const std::vector<uint8_t> glb = test_gltf::read_file(asset("Box/glTF-Binary/Box.glb"));
  const Model a = load_memory_ok(glb, "named-like-json.gltf");
  EXPECT_EQ(a.format, "glb");
  const std::vector<uint8_t> json = test_gltf::read_file(asset("Box/glTF-Embedded/Box.gltf"));
  const Model b = load_memory_ok(json, "named-like-binary.glb");
  EXPECT_EQ(b.format, "glTF");
}

TEST(Formats, LoadSceneChoosesByExtension) {
  Result<Model> m = load_scene(asset("Box/glTF-Binary/Box.glb"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->meshes.size(), 1u);
  // Case-insensitive: a copy named BOX.GLB.
  const fs::path dir = fs::path(TESSERA_TEST_OUTPUT_DIR) / "gltf_load_test";
  fs::create_directories(dir);
  fs::copy_file(asset("Box/glTF-Binary/Box.glb"), dir / "BOX.GLB", fs::copy_options::overwrite_existing);
  Result<Model> upper = load_scene((dir / "BOX.GLB").string());
  EXPECT_TRUE(upper.ok()) << upper.error().message;
  Result<Model> unknown = load_scene("scene.fbx");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(unknown.error().message.find("scene.fbx"), std::string::npos);
  EXPECT_NE(unknown.error().message.find(".gltf, .glb and .obj"), std::string::npos);
}

TEST(Formats, UnknownGlbChunksAreIgnored) {
  // Box.glb with a chunk of an unknown type appended.
  std::vector<uint8_t> glb = test_gltf::read_file(asset("Box/glTF-Binary/Box.glb"));
  test_gltf::put_u32(&glb, 8);
  test_gltf::put_u32(&glb, 0x12345678);
  for (int i = 0; i < 8; ++i) glb.push_back(0xAB);
  const uint32_t total = uint32_t(glb.size());
  std::memcpy(glb.data() + 8, &total, 4);
  const Model m = load_memory_ok(glb);
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_EQ(m.meshes[0].primitives[0].vertex_count, 24u);
}

// -- tangents -----------------------------------------------------------------

// A quad of two triangles in the z = 0 plane, normal +z, with the given UVs.
Primitive quad(const Vec2f (&uv)[4]) {
  Primitive p;
  p.vertex_count = 4;
  p.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  p.normals.assign(4, Vec3f{0, 0, 1});
  p.texcoords = {std::vector<Vec2f>(std::begin(uv), std::end(uv))};
  p.indices = {0, 1, 2, 0, 2, 3};
  return p;
}

TEST(Tangents, FollowTheDirectionUGrowsIn) {
  // An upright image on the quad: u along +x, and glTF's v down the image,
  // so along -y. Tangent +x; the bitangent, cross(n, t) * w, must point up
  // the image (+y, where v decreases): cross(+z, +x) = +y, so w = +1.
  Primitive p = quad({{0, 1}, {1, 1}, {1, 0}, {0, 0}});
  generate_tangents(p);
  ASSERT_TRUE(p.tangents_generated);
  for (const Vec4f& t : p.tangents) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6);
    EXPECT_NEAR(t.y, 0.0f, 1e-6);
    EXPECT_EQ(t.w, 1.0f);
  }
  // The image flipped vertically on the quad: v along +y, so w = -1.
  Primitive mirrored = quad({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  generate_tangents(mirrored);
  for (const Vec4f& t : mirrored.tangents) {
    EXPECT_NEAR(t.x, 1.0f, 1e-6);
    EXPECT_EQ(t.w, -1.0f);
  }
  // u along +y: tangent +y.
  Primitive turned = quad({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  generate_tangents(turned);
  for (const Vec4f& t : turned.tangents) EXPECT_NEAR(t.y, 1.0f, 1e-6);
}

TEST(Tangents, AreOrthogonalisedAgainstTheNormal) {
  Primitive p = quad({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const float s = float(1 / std::sqrt(2.0));
  p.normals.assign(4, Vec3f{s, 0, s});  // tilted towards +x
  generate_tangents(p);
  for (const Vec4f& t : p.tangents) {
    EXPECT_NEAR(t.x * s + t.z * s, 0.0, 1e-6);
    EXPECT_NEAR(std::sqrt(t.x * t.x + t.y * t.y + t.z * t.z), 1.0, 1e-6);
    EXPECT_GT(t.x, 0.5f);
  }
}

TEST(Tangents, DegenerateUvsGiveAnOrthogonalUnitTangentNotNan) {
  Primitive p = quad({{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}});
  p.normals[3] = {0, 0, 0};  // a zero normal too
  generate_tangents(p);
  ASSERT_EQ(p.tangents.size(), 4u);
  for (const Vec4f& t : p.tangents) {
    ASSERT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z));
    EXPECT_NEAR(std::sqrt(t.x * t.x + t.y * t.y + t.z * t.z), 1.0, 1e-6);
    EXPECT_NEAR(t.z, 0.0, 1e-6);  // orthogonal to +z (the zero normal counts as +z)
    EXPECT_TRUE(t.w == 1.0f || t.w == -1.0f);
  }
}

// Files that give their own MikkTSpace tangents: regenerating them from
// positions, normals and UVs gives the same handedness at every vertex and
// the same directions to within a few degrees (the file's are per corner
// before welding; these are angle-weighted per vertex).
TEST(Tangents, AgreeWithTheTangentsExportersWrote) {
  for (const char* variant : {"Avocado/glTF/Avocado.gltf", "AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf"}) {
    SCOPED_TRACE(variant);
    const Model m = load_ok(asset(variant));
    size_t vertices = 0;
    for (const Mesh& mesh : m.meshes) {
      for (const Primitive& given : mesh.primitives) {
        ASSERT_FALSE(given.tangents.empty());
        Primitive regenerated = given;
        regenerated.tangents.clear();
        generate_tangents(regenerated, 0);
        ASSERT_EQ(regenerated.tangents.size(), given.tangents.size());
        for (size_t i = 0; i < given.tangents.size(); ++i) {
          const Vec4f a = given.tangents[i], b = regenerated.tangents[i];
          EXPECT_EQ(a.w, b.w) << "vertex " << i;
          EXPECT_GT(a.x * b.x + a.y * b.y + a.z * b.z, 0.95f) << "vertex " << i;
        }
        vertices += given.tangents.size();
      }
    }
    EXPECT_GT(vertices, 100u);
  }
}

TEST(Tangents, AreGeneratedOnlyWhereANormalMapNeedsThem) {
  // NormalTangentTest has a normal texture and no TANGENT; Avocado has TANGENT.
  const Model generated = load_ok(asset("NormalTangentTest/glTF/NormalTangentTest.gltf"));
  EXPECT_TRUE(generated.meshes[0].primitives[0].tangents_generated);
  const Model given = load_ok(asset("Avocado/glTF/Avocado.gltf"));
  EXPECT_FALSE(given.meshes[0].primitives[0].tangents_generated);
  EXPECT_FALSE(given.meshes[0].primitives[0].tangents.empty());
  const Model none = load_ok(asset("Duck/glTF-Binary/Duck.glb"));  // no normal texture
  EXPECT_TRUE(none.meshes[0].primitives[0].tangents.empty());
}

}  // namespace
}  // namespace tessera::scene
