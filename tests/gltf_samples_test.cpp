// The glTF 2.0 loader (src/scene/gltf_loader.cpp) on the Khronos sample
// models in tests/assets/gltf, every variant of each, against facts read
// off their JSON and binaries: geometry, sparse accessors, UV sets,
// samplers, colours, skins, animations, cameras, alpha modes and generated
// tangents. Floats are compared exactly where the file holds the value.
#include "gltf_load_fixture.hpp"

namespace tessera::scene::gltf_fixture {
namespace {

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

}  // namespace
}  // namespace tessera::scene::gltf_fixture
