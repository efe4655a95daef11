// The glTF loader on small files built here, to what the specification
// says: samplers' filters and wrap modes, the KHR extensions, animation
// outputs of integer types and cubic splines, scenes and the default one,
// and telling a GLB from a glTF by its bytes, not its name.
#include "gltf_load_fixture.hpp"

namespace tessera::scene::gltf_fixture {
namespace {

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

}  // namespace
}  // namespace tessera::scene::gltf_fixture
