// Loaded scenes rendered through SceneRenderer: golden images of the
// sample models with --shading unlit (tests/golden/scenes, 160 x 120; the
// models' attribution is in tests/assets/gltf/ATTRIBUTION.md), animated
// models at two times that must differ, every model rendering, the same
// bytes for any thread count, and skinning and morphing in the vertex
// stage against a double-precision reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gltf_builder.hpp"
#include "support/image_compare.hpp"
#include "tessera/animation.hpp"
#include "tessera/device.hpp"
#include "tessera/scene.hpp"
#include "tessera/scene_render.hpp"

namespace tessera::scene {
namespace {

const std::string kAssets = TESSERA_TEST_ASSETS_DIR "/gltf/";
constexpr uint32_t kWidth = 160, kHeight = 120;
const test::Tolerance kGoldenTol{1, 0.0};

Result<Image> render(const std::string& file, const FrameOptions& frame, Shading shading = Shading::kUnlit,
                     uint32_t threads = 2) {
  auto model = load_scene(kAssets + file);
  if (!model) return model.error();
  auto device = Device::create({.threads = threads});
  if (!device) return device.error();
  RenderOptions options{.width = kWidth, .height = kHeight, .shading = shading};
  auto r = SceneRenderer::create(*device, *model, options);
  if (!r) return r.error();
  if (Status s = r->render(frame); !s) return s.error();
  return r->image();
}

// Pixels that differ from the background colour of the corners.
size_t covered(const Image& img) {
  size_t n = 0;
  const uint8_t* bg = img.row(0);
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const uint8_t* p = img.row(y) + 4 * x;
      if (p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2]) ++n;
    }
  return n;
}

struct GoldenCase {
  const char* golden;
  const char* file;
  float time = 0.0f;
  float yaw = 0.0f, pitch = 0.0f;  // the framing camera's orbit; 0, 0 is glTF's front view
};
void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.golden; }

class SceneGolden : public testing::TestWithParam<GoldenCase> {};

TEST_P(SceneGolden, MatchesTheGolden) {
  const GoldenCase& c = GetParam();
  auto img = render(c.file, {.time = c.time, .yaw = c.yaw, .pitch = c.pitch});
  ASSERT_TRUE(img.ok()) << img.error().message;
  // Something of the model is in view: at least 2% of the image.
  EXPECT_GT(covered(*img), size_t(kWidth * kHeight / 50)) << c.golden;
  EXPECT_TRUE(test::matches_golden(*img, std::string("scenes/") + c.golden, kGoldenTol));
}

INSTANTIATE_TEST_SUITE_P(
    Models, SceneGolden,
    testing::Values(GoldenCase{"box", "Box/glTF/Box.gltf", 0, 30, 20},
                    GoldenCase{"box_textured", "BoxTextured/glTF/BoxTextured.gltf", 0, 30, 20},
                    GoldenCase{"duck", "Duck/glTF-Binary/Duck.glb"},
                    GoldenCase{"texture_coordinate_test", "TextureCoordinateTest/glTF/TextureCoordinateTest.gltf"},
                    GoldenCase{"texture_settings_test", "TextureSettingsTest/glTF/TextureSettingsTest.gltf"},
                    GoldenCase{"orientation_test", "OrientationTest/glTF/OrientationTest.gltf", 0, 45, 30},
                    GoldenCase{"vertex_color_test", "VertexColorTest/glTF/VertexColorTest.gltf"},
                    GoldenCase{"multi_uv_test", "MultiUVTest/glTF/MultiUVTest.gltf"},
                    GoldenCase{"simple_sparse_accessor", "SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf"},
                    GoldenCase{"triangle_without_indices", "TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf"},
                    GoldenCase{"alpha_blend_mode_test", "AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf"},
                    GoldenCase{"cesium_man_t0", "CesiumMan/glTF/CesiumMan.gltf", 0.0f},
                    GoldenCase{"cesium_man_t1", "CesiumMan/glTF/CesiumMan.gltf", 0.5f},
                    GoldenCase{"rigged_simple_t0", "RiggedSimple/glTF/RiggedSimple.gltf", 0.0f},
                    GoldenCase{"rigged_simple_t1", "RiggedSimple/glTF/RiggedSimple.gltf", 1.0f},
                    GoldenCase{"animated_cube_t0", "AnimatedCube/glTF/AnimatedCube.gltf", 0.0f, 20, 25},
                    GoldenCase{"animated_cube_t1", "AnimatedCube/glTF/AnimatedCube.gltf", 0.25f, 20, 25},
                    // OBJ: two groups, a red material and a textured one at 75% opacity (BLEND).
                    GoldenCase{"obj_cube", "../obj/cube.obj", 0.0f, 30, 20}),
    [](const testing::TestParamInfo<GoldenCase>& param_info) { return std::string(param_info.param.golden); });

// The animation moves the picture: the two times of each animated model
// differ in many pixels, not in a stray one.
TEST(SceneAnimation, TwoTimesDiffer) {
  struct Pair {
    const char* file;
    float t0, t1;
    float yaw = 0, pitch = 0;
  };
  for (const Pair& p : {Pair{"CesiumMan/glTF/CesiumMan.gltf", 0.0f, 0.5f},
                        Pair{"RiggedSimple/glTF/RiggedSimple.gltf", 0.0f, 1.0f},
                        Pair{"AnimatedCube/glTF/AnimatedCube.gltf", 0.0f, 0.25f, 20, 25}}) {
    // (The cube turns 180 degrees a second about +Y: a quarter second is 45.)
    auto a = render(p.file, {.time = p.t0, .yaw = p.yaw, .pitch = p.pitch});
    auto b = render(p.file, {.time = p.t1, .yaw = p.yaw, .pitch = p.pitch});
    ASSERT_TRUE(a.ok() && b.ok()) << p.file;
    const test::ImageDiff d = test::compare_images(*a, *b);
    ASSERT_TRUE(d.comparable);
    EXPECT_GT(d.count_over(8), size_t(100)) << p.file << " looks the same at " << p.t0 << " and " << p.t1;
    // With the animation off both times give the rest pose, the same image.
    auto c = render(p.file, {.animation = -1, .time = p.t0, .yaw = p.yaw, .pitch = p.pitch});
    auto e = render(p.file, {.animation = -1, .time = p.t1, .yaw = p.yaw, .pitch = p.pitch});
    ASSERT_TRUE(c.ok() && e.ok());
    EXPECT_EQ(c->pixels, e->pixels) << p.file;
  }
}

// Every shared model renders with the default shading, shows something,
// and gives the same bytes on one thread and on three.
TEST(SceneRender, EveryModelRendersTheSameOnAnyThreadCount) {
  const char* files[] = {
      "AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf",
      "AnimatedCube/glTF/AnimatedCube.gltf",
      "Avocado/glTF/Avocado.gltf",
      "Box/glTF-Binary/Box.glb",
      "BoxTextured/glTF-Embedded/BoxTextured.gltf",
      "BoxVertexColors/glTF/BoxVertexColors.gltf",
      "Cameras/glTF/Cameras.gltf",
      "CesiumMan/glTF-Binary/CesiumMan.glb",
      "DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
      "Duck/glTF/Duck.gltf",
      "MetalRoughSpheresNoTextures/glTF/MetalRoughSpheresNoTextures.gltf",
      "MultiUVTest/glTF-Binary/MultiUVTest.glb",
      "NormalTangentTest/glTF/NormalTangentTest.gltf",
      "OrientationTest/glTF-Binary/OrientationTest.glb",
      "RiggedSimple/glTF-Binary/RiggedSimple.glb",
      "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
      "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb",
      "TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb",
      "Triangle/glTF/Triangle.gltf",
      "TriangleWithoutIndices/glTF-Embedded/TriangleWithoutIndices.gltf",
      "VertexColorTest/glTF-Binary/VertexColorTest.glb",
  };
  for (const char* f : files) {
    auto one = render(f, {.time = 0.25f}, Shading::kDefault, 1);
    ASSERT_TRUE(one.ok()) << f << ": " << one.error().message;
    EXPECT_GT(covered(*one), size_t(kWidth * kHeight / 100)) << f;
    auto three = render(f, {.time = 0.25f}, Shading::kDefault, 3);
    ASSERT_TRUE(three.ok()) << f;
    EXPECT_EQ(one->pixels, three->pixels) << f;
  }
}

TEST(SceneRender, FileCamerasAndOrbits) {
  // Cameras.gltf has a perspective and an orthographic camera; each shows
  // the model, and differently from the other and from the framing camera.
  auto framing = render("Cameras/glTF/Cameras.gltf", {});
  auto persp = render("Cameras/glTF/Cameras.gltf", {.camera = 0});
  auto ortho = render("Cameras/glTF/Cameras.gltf", {.camera = 1});
  ASSERT_TRUE(framing.ok() && persp.ok() && ortho.ok());
  EXPECT_GT(covered(*persp), size_t(100));
  EXPECT_GT(covered(*ortho), size_t(100));
  EXPECT_NE(persp->pixels, ortho->pixels);
  EXPECT_NE(persp->pixels, framing->pixels);
  auto missing = render("Cameras/glTF/Cameras.gltf", {.camera = 2});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("camera 2"), std::string::npos) << missing.error().message;
  // Turning the framing camera by 180 degrees about +Y shows the Box's back:
  // the same silhouette mirrored, so the covered pixel count matches.
  auto front = render("Box/glTF/Box.gltf", {.yaw = 30, .pitch = 20});
  auto back = render("Box/glTF/Box.gltf", {.yaw = 210, .pitch = 20});
  ASSERT_TRUE(front.ok() && back.ok());
  EXPECT_NEAR(double(covered(*front)), double(covered(*back)), 0.02 * covered(*front));
}

// ---- Skinning and morphing against a double-precision reference ---------------

// A model of loose points, each its own vertex, seen by an orthographic
// camera of half-height 1 from +Z: a point at world (x, y) lands on pixel
// ((x * aspect_fix + 1) / 2 * W, (1 - y) / 2 * H).
struct PointModel {
  Model model;
  std::vector<Vec3f> positions;
};

Model point_scene(Primitive prim) {
  Model m;
  m.path = "points";
  m.format = "test";
  prim.topology = Topology::kPointList;
  prim.vertex_count = uint32_t(prim.positions.size());
  prim.bounds_min = {-1, -1, -1}, prim.bounds_max = {1, 1, 1};
  m.meshes.push_back({.name = "points", .primitives = {prim}});
  m.cameras.push_back({.name = "ortho", .type = Camera::Type::kOrthographic, .znear = 0.1f, .zfar = 10.0f,
                       .xmag = 1.0f, .ymag = 1.0f});
  Node mesh_node{.name = "mesh"};
  mesh_node.mesh = 0;
  Node cam{.name = "camera"};
  cam.camera = 0;
  cam.trs.translation = {0, 0, 5};
  m.nodes = {mesh_node, cam};
  m.scenes.push_back({.name = "s", .nodes = {0, 1}});
  return m;
}

// The pixel a world point lands on in a square image of side n.
std::pair<int, int> pixel_of(double x, double y, int n) {
  return {int(std::floor((x + 1.0) * 0.5 * n)), int(std::floor((1.0 - y) * 0.5 * n))};
}

void expect_points_at(const Image& img, const std::vector<std::pair<double, double>>& expected) {
  const int n = int(img.width);
  for (size_t i = 0; i < expected.size(); ++i) {
    auto [px, py] = pixel_of(expected[i].first, expected[i].second, n);
    bool lit = false;
    // The point's pixel or a neighbour (a point on a pixel edge may round
    // either way); no other point lies within two pixels.
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = px + dx, y = py + dy;
        if (x < 0 || y < 0 || x >= n || y >= n) continue;
        if (img.row(uint32_t(y))[4 * x] > 128) lit = true;
      }
    EXPECT_TRUE(lit) << "point " << i << " expected near pixel (" << px << ", " << py << ")";
  }
}

Result<Image> render_model(const Model& m, const FrameOptions& f) {
  auto device = Device::create({.threads = 2});
  if (!device) return device.error();
  auto r = SceneRenderer::create(*device, m, {.width = 128, .height = 128, .shading = Shading::kUnlit,
                                              .background = {0, 0, 0, 1}});
  if (!r) return r.error();
  if (Status s = r->render(f); !s) return s.error();
  return r->image();
}

TEST(SceneSkinning, PointsLandWhereADoubleReferenceSkinsThem) {
  // Two joints: joint 0 rotated 30 degrees about Z and moved, joint 1
  // scaled and moved; each point weighted differently between them.
  Primitive prim;
  std::vector<std::array<double, 4>> weights;
  for (int i = 0; i < 12; ++i) {
    const double a = i * 0.5;
    prim.positions.push_back({float(0.5 * tessera::cos(a)), float(0.5 * tessera::sin(a)), 0.0f});
    const double w0 = (i % 4) / 3.0;
    weights.push_back({w0, 1.0 - w0, 0, 0});
  }
  prim.joints.resize(1);
  prim.weights.resize(1);
  for (const auto& w : weights) {
    prim.joints[0].push_back({0, 1, 0, 0});
    prim.weights[0].push_back({float(w[0]), float(w[1]), 0, 0});
  }
  Model m = point_scene(prim);
  Node j0{.name = "j0"}, j1{.name = "j1"};
  const double half = 15.0 * kPi / 180.0;
  j0.trs.rotation = {0, 0, float(tessera::sin(half)), float(tessera::cos(half))};
  j0.trs.translation = {0.2f, -0.1f, 0};
  j1.trs.scale = {1.4f, 0.8f, 1.0f};
  j1.trs.translation = {-0.15f, 0.2f, 0};
  m.nodes.push_back(j0);
  m.nodes.push_back(j1);
  m.scenes[0].nodes.push_back(2);
  m.scenes[0].nodes.push_back(3);
  m.nodes[0].skin = 0;
  m.skins.push_back({.name = "skin", .joints = {2, 3}, .inverse_bind = {Mat4f::identity(), Mat4f::identity()}});
  auto img = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(img.ok()) << img.error().message;
  // The reference: world(j) * inverse_bind(j) in double, blended by weight.
  std::vector<std::pair<double, double>> expected;
  const double c = std::cos(2 * half), s = std::sin(2 * half);
  for (size_t i = 0; i < prim.positions.size(); ++i) {
    const double x = prim.positions[i].x, y = prim.positions[i].y;
    const double x0 = c * x - s * y + 0.2, y0 = s * x + c * y - 0.1;
    const double x1 = 1.4 * x - 0.15, y1 = 0.8 * y + 0.2;
    const double w = double(prim.weights[0][i].x);
    expected.push_back({w * x0 + (1 - w) * x1, w * y0 + (1 - w) * y1});
  }
  expect_points_at(*img, expected);
  // And the rest positions are not what was drawn (the skin moved them).
  size_t unmoved = 0;
  for (size_t i = 0; i < prim.positions.size(); ++i) {
    auto [ex, ey] = pixel_of(expected[i].first, expected[i].second, 128);
    auto [rx, ry] = pixel_of(prim.positions[i].x, prim.positions[i].y, 128);
    if (std::abs(ex - rx) <= 2 && std::abs(ey - ry) <= 2) ++unmoved;
  }
  EXPECT_LT(unmoved, prim.positions.size() / 2);
}

TEST(SceneMorphing, PointsMoveByTheWeightedDeltas) {
  Primitive prim;
  Primitive::Target t0, t1;
  for (int i = 0; i < 10; ++i) {
    prim.positions.push_back({-0.8f + 0.16f * float(i), 0.0f, 0.0f});
    t0.positions.push_back({0.0f, 0.5f, 0.0f});
    t1.positions.push_back({0.05f, -0.06f * float(i), 0.0f});
  }
  prim.targets = {t0, t1};
  Model m = point_scene(prim);
  m.meshes[0].weights = {0.3f, 0.0f};
  m.nodes[0].weights = {0.6f, 1.5f};  // the node's weights win over the mesh's
  auto img = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(img.ok()) << img.error().message;
  std::vector<std::pair<double, double>> expected;
  for (int i = 0; i < 10; ++i)
    expected.push_back({-0.8 + 0.16 * i + 1.5 * 0.05, 0.6 * 0.5 + 1.5 * -0.06 * i});
  expect_points_at(*img, expected);
}


// ---- Materials and lights on a hand-built quad ----------------------------------

// A quad filling an orthographic view exactly: world (x, y) in [-1, 1]^2 at
// z = 0, facing +Z, uv = ((x + 1) / 2, (1 - y) / 2), so pixel (px, py) of an
// n x n image samples uv ((px + 0.5) / n, (py + 0.5) / n).
Model quad_scene() {
  Primitive prim;
  prim.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  prim.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  prim.texcoords = {{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
  prim.indices = {0, 1, 2, 0, 2, 3};
  prim.material = 0;
  Model m = point_scene(prim);
  m.meshes[0].primitives[0].topology = Topology::kTriangleList;
  m.materials.push_back({.name = "quad"});
  return m;
}

const uint8_t* pixel(const Image& img, uint32_t x, uint32_t y) { return img.row(y) + 4 * x; }

TEST(SceneMaterials, TextureTransformMovesTheTexture) {
  // A 2 x 2 texture: red, green on top; blue, white below. Nearest, repeat.
  Model m = quad_scene();
  m.images.push_back({.name = "checker", .image = Image{.width = 2, .height = 2, .channels = 4,
                                                         .pixels = {255, 0, 0, 255, 0, 255, 0, 255,  //
                                                                    0, 0, 255, 255, 255, 255, 255, 255}}});
  SamplerDesc nearest{.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNone};
  m.textures.push_back({.image = 0, .sampler = nearest, .sampler_given = true});
  m.materials[0].base_color = TextureUse{.texture = 0};
  auto plain = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  auto expect_rgb = [](const Image& img, uint32_t x, uint32_t y, std::array<int, 3> rgb, const char* what) {
    const uint8_t* p = pixel(img, x, y);
    EXPECT_EQ((std::array<int, 3>{p[0], p[1], p[2]}), rgb) << what << " at (" << x << ", " << y << ")";
  };
  expect_rgb(*plain, 10, 10, {255, 0, 0}, "plain");
  expect_rgb(*plain, 100, 10, {0, 255, 0}, "plain");
  expect_rgb(*plain, 10, 100, {0, 0, 255}, "plain");
  expect_rgb(*plain, 100, 100, {255, 255, 255}, "plain");
  // Offset u by half: the columns swap.
  m.materials[0].base_color.has_transform = true;
  m.materials[0].base_color.offset = {0.5f, 0.0f};
  auto shifted = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(shifted.ok());
  expect_rgb(*shifted, 10, 10, {0, 255, 0}, "offset");
  expect_rgb(*shifted, 100, 10, {255, 0, 0}, "offset");
  // Scale u by 2: the two columns twice across.
  m.materials[0].base_color.offset = {0, 0};
  m.materials[0].base_color.uv_scale = {2.0f, 1.0f};
  auto scaled = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(scaled.ok());
  expect_rgb(*scaled, 10, 10, {255, 0, 0}, "scale");
  expect_rgb(*scaled, 40, 10, {0, 255, 0}, "scale");
  expect_rgb(*scaled, 74, 10, {255, 0, 0}, "scale");
  expect_rgb(*scaled, 104, 100, {255, 255, 255}, "scale");
  // Rotate by a quarter turn: u' = v, v' = -u, so the top-left quarter
  // (u, v < 0.5) reads u' < 0.5 and v' in (-0.5, 0], which repeats to the
  // lower row: blue.
  m.materials[0].base_color.uv_scale = {1, 1};
  m.materials[0].base_color.rotation = float(kPi / 2);
  auto rotated = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(rotated.ok());
  expect_rgb(*rotated, 10, 10, {0, 0, 255}, "rotation");
  expect_rgb(*rotated, 10, 100, {255, 255, 255}, "rotation");
}

// sRGB byte of a linear value (the reference; the pipeline rounds the same
// curve from tables).
int srgb_byte(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  const double e = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
  return int(std::lround(e * 255));
}

// Blinn-Phong with no specular colour (an OBJ-style material: Ns given,
// Ks 0) is Lambert: albedo / pi * E * N.L. No sky, no tone map.
Result<Image> render_lit(const Model& lit) {
  Model m = lit;
  m.materials[0].shininess = 10.0f;
  m.materials[0].specular_factor = {0, 0, 0};
  m.materials[0].metallic_factor = 0.0f;
  auto device = Device::create({.threads = 2});
  if (!device) return device.error();
  auto r = SceneRenderer::create(*device, m, {.width = 128, .height = 128, .shading = Shading::kPhong,
                                              .background = {0, 0, 0, 1}, .sky = false,
                                              .tone_map = post::ToneMap::kNone});
  if (!r) return r.error();
  if (Status s = r->render({.animation = -1, .camera = 0}); !s) return s.error();
  return r->image();
}

TEST(SceneLights, PunctualLightsFollowLambertAndTheirFalloff) {
  // A white quad under one KHR_lights_punctual light (ambient 0.03 beside
  // the file's lights): lit = 0.03 + colour * intensity * N.L * attenuation / pi.
  Model m = quad_scene();
  m.lights.push_back({.name = "sun", .type = Light::Type::kDirectional, .intensity = 0.5f});
  Node sun{.name = "sun"};
  sun.light = 0;  // pointing down its -Z: straight at the quad
  m.nodes.push_back(sun);
  m.scenes[0].nodes.push_back(uint32_t(m.nodes.size() - 1));
  auto front = render_lit(m);
  ASSERT_TRUE(front.ok()) << front.error().message;
  EXPECT_NEAR(pixel(*front, 64, 64)[0], srgb_byte(0.03 + 0.5 / kPi), 1);
  EXPECT_NEAR(pixel(*front, 3, 120)[0], srgb_byte(0.03 + 0.5 / kPi), 1);  // the same everywhere
  // Turned to point along +Z, it lights the quad's back: only ambient.
  m.nodes.back().trs.rotation = {0, 1, 0, 0};
  auto back = render_lit(m);
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(pixel(*back, 64, 64)[0], srgb_byte(0.03), 1);
  // A point light one unit in front of the centre: 1 / d^2 and N.L.
  m.lights[0] = {.name = "bulb", .type = Light::Type::kPoint, .intensity = 0.8f};
  m.nodes.back().trs = Trs{.translation = {0, 0, 1}};
  auto point = render_lit(m);
  ASSERT_TRUE(point.ok());
  for (auto [px, py] : {std::pair{64u, 64u}, std::pair{100u, 30u}, std::pair{2u, 125u}}) {
    const double x = (px + 0.5) / 64.0 - 1.0, y = 1.0 - (py + 0.5) / 64.0;
    const double d2 = x * x + y * y + 1.0;
    const double lit = 0.03 + 0.8 * (1.0 / std::sqrt(d2)) / d2 / kPi;
    EXPECT_NEAR(pixel(*point, px, py)[0], srgb_byte(lit), 2) << px << ", " << py;
  }
  // With a range of 1.2 the window clamp(1 - (d / r)^4, 0, 1)^2 darkens the
  // corners to ambient (d^2 = 3 there, past the range).
  m.lights[0].range = 1.2f;
  auto ranged = render_lit(m);
  ASSERT_TRUE(ranged.ok());
  EXPECT_NEAR(pixel(*ranged, 1, 1)[0], srgb_byte(0.03), 1);
  const double w = 1.0 - std::pow(1.0 / 1.2, 4);
  EXPECT_NEAR(pixel(*ranged, 64, 64)[0], srgb_byte(0.03 + 0.8 * w * w / kPi), 2);
}


TEST(SceneMaterials, BlendDrawsFarToNearWhateverTheFileOrder) {
  // Two half-transparent quads, a near red one listed first and a far blue
  // one behind it: drawn far to near, the centre is red over blue over
  // black; in the file's order it would be blue over red (BLEND draws test
  // depth but do not write it).
  Model m = quad_scene();
  Primitive far = m.meshes[0].primitives[0];
  for (Vec3f& p : far.positions) p.z = -1.0f;
  far.bounds_min = {-1, -1, -1}, far.bounds_max = {1, 1, -1};
  far.material = 1;
  m.meshes[0].primitives[0].bounds_min = {-1, -1, 0}, m.meshes[0].primitives[0].bounds_max = {1, 1, 0};
  m.meshes[0].primitives.push_back(far);
  m.materials[0] = {.name = "red", .base_color_factor = {1, 0, 0, 0.5f}, .alpha_mode = AlphaMode::kBlend};
  m.materials.push_back({.name = "blue", .base_color_factor = {0, 0, 1, 0.5f}, .alpha_mode = AlphaMode::kBlend});
  auto img = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(img.ok()) << img.error().message;
  // Linear: blue 0.5 over black, then red 0.5 over that: (0.5, 0, 0.25).
  const uint8_t* p = pixel(*img, 64, 64);
  EXPECT_NEAR(p[0], srgb_byte(0.5), 1);
  EXPECT_EQ(p[1], 0);
  EXPECT_NEAR(p[2], srgb_byte(0.25), 1);
  // MASK: a cutoff above the alpha discards the quad; below it, opaque.
  m.meshes[0].primitives.pop_back();
  m.materials[0] = {.name = "mask", .base_color_factor = {1, 1, 1, 0.4f}, .alpha_mode = AlphaMode::kMask,
                    .alpha_cutoff = 0.5f};
  auto cut = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(cut.ok());
  EXPECT_EQ(pixel(*cut, 64, 64)[0], 0);
  m.materials[0].alpha_cutoff = 0.3f;
  auto kept = render_model(m, {.animation = -1, .camera = 0});
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(pixel(*kept, 64, 64)[0], 255);
  EXPECT_EQ(pixel(*kept, 64, 64)[3], 255);  // MASK writes opaque alpha
}

// The frame goes from the tiles straight into the image through the
// output transform (ColorAttachment::output); keep_linear stores the HDR
// frame, resolves it and tone-maps it in a pass of its own. Both give the
// same bytes, with every sample count, shading rung and the sky behind.
TEST(SceneOutput, TheImageIsTheSameWithTheHdrFrameKept) {
  for (const char* file : {"Duck/glTF-Binary/Duck.glb", "BoxTextured/glTF-Binary/BoxTextured.glb"}) {
    auto model = load_scene(kAssets + file);
    ASSERT_TRUE(model) << model.error().message;
    auto device = Device::create({.threads = 2});
    ASSERT_TRUE(device);
    for (uint32_t samples : {1u, 2u, 4u, 8u})
      for (Shading shading : {Shading::kUnlit, Shading::kPbr, Shading::kPhong}) {
        RenderOptions o{.width = 97, .height = 75, .samples = samples, .shading = shading};
        o.background = samples == 2 ? std::array<float, 4>{0.2f, 0.3f, 0.9f, 0.5f} : std::array<float, 4>{0.5f, 0.5f, 0.5f, 1};
        o.environment_background = samples == 8;
        o.exposure = samples == 4 ? 1.7f : 1.0f;
        Image images[2];
        for (int kept = 0; kept < 2; ++kept) {
          o.keep_linear = kept == 1;
          auto r = SceneRenderer::create(*device, *model, o);
          ASSERT_TRUE(r) << r.error().message;
          ASSERT_TRUE(r->render({.yaw = 30.0f, .pitch = 20.0f}));
          images[kept] = r->image().value();
          const auto linear = r->linear();
          EXPECT_EQ(linear.ok(), o.keep_linear);
          if (!linear.ok()) {
            EXPECT_EQ(linear.error().code, ErrorCode::kInvalidState);
          }
        }
        EXPECT_GT(covered(images[0]), size_t(97 * 75 / 50)) << file;
        EXPECT_TRUE(images[0].pixels == images[1].pixels) << file << ", " << samples << " samples, " << to_string(shading);
      }
  }
}

// What `tessera view` changes while it runs: configure() takes new
// options, remaking only their parts, and a frame afterwards is the same,
// byte for byte, as from a renderer made with those options.
TEST(SceneConfigure, AFrameAfterConfigureIsTheFrameOfAFreshRenderer) {
  auto model = load_scene(kAssets + "BoxTextured/glTF-Binary/BoxTextured.glb");
  ASSERT_TRUE(model) << model.error().message;
  auto device = Device::create({.threads = 2});
  ASSERT_TRUE(device);
  const FrameOptions frame{.yaw = 35.0f, .pitch = 25.0f};
  RenderOptions base{.width = kWidth, .height = kHeight};
  auto fresh = [&](const RenderOptions& o) -> Image {
    auto r = SceneRenderer::create(*device, *model, o);
    EXPECT_TRUE(r) << r.error().message;
    EXPECT_TRUE(r->render(frame));
    return r->image().value();
  };
  auto live = SceneRenderer::create(*device, *model, base);
  ASSERT_TRUE(live) << live.error().message;
  std::vector<RenderOptions> steps;
  RenderOptions o = base;
  o.width = 96, o.height = 64;  // new targets
  steps.push_back(o);
  o.override_filter = true;  // new samplers
  o.filter = {.mag_filter = Filter::kNearest, .min_filter = Filter::kNearest, .mipmap_mode = MipmapMode::kNone};
  steps.push_back(o);
  o.samples = 4;
  o.shading = Shading::kPhong;
  steps.push_back(o);
  o.wireframe = true;
  o.affine = true;
  o.sky = false;  // a new environment: none
  steps.push_back(o);
  steps.push_back(base);
  Image previous;
  for (size_t i = 0; i < steps.size(); ++i) {
    ASSERT_TRUE(live->configure(steps[i])) << i;
    ASSERT_TRUE(live->render(frame));
    auto img = live->image();
    ASSERT_TRUE(img);
    EXPECT_EQ(img->width, steps[i].width);
    EXPECT_EQ(img->height, steps[i].height);
    const Image want = fresh(steps[i]);
    EXPECT_TRUE(img->pixels == want.pixels) << "step " << i;
    EXPECT_FALSE(img->pixels == previous.pixels) << "step " << i << " changed nothing";
    Image into;
    ASSERT_TRUE(live->read_image(&into));
    EXPECT_TRUE(into.pixels == img->pixels && into.width == img->width && into.height == img->height);
    previous = *img;
  }
}

TEST(SceneConfigure, RefusedOptionsLeaveTheRendererAsItWas) {
  auto model = load_scene(kAssets + "Box/glTF-Binary/Box.glb");
  ASSERT_TRUE(model);
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device);
  const RenderOptions base{.width = 64, .height = 48};
  auto r = SceneRenderer::create(*device, *model, base);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->render({}));
  const Image before = r->image().value();
  RenderOptions bad = base;
  bad.width = 0;
  EXPECT_EQ(r->configure(bad).error().code, ErrorCode::kInvalidSize);
  bad = base;
  bad.samples = 3;
  EXPECT_FALSE(r->configure(bad));
  bad = base;
  bad.wireframe_color = {0, std::nanf(""), 0};
  EXPECT_FALSE(r->configure(bad));
  bad = base;
  bad.scene = 7;
  EXPECT_FALSE(r->configure(bad));
  EXPECT_EQ(r->options().width, 64u);
  EXPECT_EQ(r->options().samples, 1u);
  ASSERT_TRUE(r->render({}));
  EXPECT_TRUE(r->image()->pixels == before.pixels);
}

// The wireframe overlay draws the edges of the faces in front, in its
// colour, over the shaded image and nowhere else.
TEST(SceneRender, WireframeDrawsTheVisibleEdgesInItsColour) {
  auto model = load_scene(kAssets + "Box/glTF-Binary/Box.glb");
  ASSERT_TRUE(model);
  auto device = Device::create({.threads = 2});
  ASSERT_TRUE(device);
  RenderOptions o{.width = kWidth, .height = kHeight, .shading = Shading::kUnlit};
  o.wireframe_color = {1.0f, 0.0f, 1.0f};
  const FrameOptions frame{.yaw = 30.0f, .pitch = 20.0f};
  auto plain = SceneRenderer::create(*device, *model, o);
  ASSERT_TRUE(plain);
  ASSERT_TRUE(plain->render(frame));
  const Image a = plain->image().value();
  o.wireframe = true;
  auto wired = SceneRenderer::create(*device, *model, o);
  ASSERT_TRUE(wired);
  ASSERT_TRUE(wired->render(frame));
  const Image b = wired->image().value();
  size_t changed = 0, magenta = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    if (std::equal(&a.pixels[i], &a.pixels[i] + 3, &b.pixels[i])) continue;
    ++changed;
    magenta += b.pixels[i] == 255 && b.pixels[i + 1] == 0 && b.pixels[i + 2] == 255;
  }
  // Three faces face the camera: nine edges and three diagonals of
  // roughly 40 pixels each; the six hidden faces' edges behind them add
  // nothing. Every changed pixel is the wire's colour.
  EXPECT_GT(changed, 250u);
  EXPECT_LT(changed, 1200u);
  EXPECT_EQ(magenta, changed);
  // From straight ahead only the front face shows: across its middle rows
  // the wire crosses at its left and right edges and its diagonal; the
  // hidden faces' edges, which perspective would put inside it, are not
  // drawn.
  auto front = SceneRenderer::create(*device, *model, o);
  ASSERT_TRUE(front);
  ASSERT_TRUE(front->render({}));
  const Image f = front->image().value();
  auto wire = [&](uint32_t x, uint32_t y) {
    const uint8_t* p = f.row(y) + 4 * x;
    return p[0] == 255 && p[1] == 0 && p[2] == 255;
  };
  for (uint32_t y = kHeight * 3 / 8; y < kHeight * 5 / 8; ++y) {
    uint32_t runs = 0;
    for (uint32_t x = 0; x < kWidth; ++x) runs += wire(x, y) && (x == 0 || !wire(x - 1, y));
    EXPECT_EQ(runs, 3u) << "row " << y;
  }
}

// Affine texturing bends the texture on faces seen at an angle and leaves
// a face square to the view as it was.
TEST(SceneRender, AffineTexturingDiffersOnlyWhereDepthVariesAcrossAFace) {
  auto model = load_scene(kAssets + "BoxTextured/glTF-Binary/BoxTextured.glb");
  ASSERT_TRUE(model);
  auto device = Device::create({.threads = 2});
  ASSERT_TRUE(device);
  RenderOptions o{.width = kWidth, .height = kHeight, .shading = Shading::kUnlit};
  auto differing = [&](const FrameOptions& frame) {
    RenderOptions p = o;
    auto r0 = SceneRenderer::create(*device, *model, p);
    p.affine = true;
    auto r1 = SceneRenderer::create(*device, *model, p);
    EXPECT_TRUE(r0 && r1);
    EXPECT_TRUE(r0->render(frame) && r1->render(frame));
    const Image a = r0->image().value(), b = r1->image().value();
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); i += 4) n += !std::equal(&a.pixels[i], &a.pixels[i] + 3, &b.pixels[i]);
    return n;
  };
  EXPECT_GT(differing({.yaw = 40.0f, .pitch = 30.0f}), 300u);
  // Square on: 1/w is the same at the face's corners, so nothing swims
  // (a pixel or two may round the other way).
  EXPECT_LT(differing({.pitch = 0.0f}), 20u);
}

// The framing camera looks at FrameOptions::target when it is given, and
// frame_camera tells the camera a frame would have without rendering it.
TEST(SceneRender, TargetMovesTheFramingCameraAndFrameCameraPredictsIt) {
  auto model = load_scene(kAssets + "Box/glTF-Binary/Box.glb");
  ASSERT_TRUE(model);
  auto device = Device::create({.threads = 1});
  ASSERT_TRUE(device);
  auto r = SceneRenderer::create(*device, *model, {.width = 64, .height = 48});
  ASSERT_TRUE(r);
  FrameOptions frame{.yaw = 20.0f, .pitch = 10.0f};
  auto predicted = r->frame_camera(frame);
  ASSERT_TRUE(predicted);
  ASSERT_TRUE(r->render(frame));
  EXPECT_EQ(std::memcmp(&predicted->view, &r->camera().view, sizeof(Mat4f)), 0);
  EXPECT_EQ(std::memcmp(&predicted->proj, &r->camera().proj, sizeof(Mat4f)), 0);
  EXPECT_EQ(predicted->distance, r->camera().distance);
  const Image centred = r->image().value();
  frame.target = predicted->center + Vec3f{0.5f, 0.0f, 0.0f};
  frame.distance = predicted->distance;
  auto moved = r->frame_camera(frame);
  ASSERT_TRUE(moved);
  EXPECT_EQ(moved->center.x, frame.target.x);
  EXPECT_NEAR(moved->eye.x - predicted->eye.x, 0.5f, 1e-5f);
  // frame_camera leaves the last frame's camera alone.
  EXPECT_EQ(std::memcmp(&predicted->view, &r->camera().view, sizeof(Mat4f)), 0);
  ASSERT_TRUE(r->render(frame));
  EXPECT_FALSE(r->image()->pixels == centred.pixels);
  // A file camera that is not there is an error here too.
  EXPECT_FALSE(r->frame_camera({.camera = 3}));
}


// ---- The framing camera's default view ----------------------------------

// The covered (not the corner's colour) pixels of the first and of the
// last row that has any.
void silhouette_ends(const Image& img, uint32_t* top_width, uint32_t* bottom_width) {
  const uint8_t* bg = img.row(0);
  *top_width = *bottom_width = 0;
  for (uint32_t y = 0; y < img.height; ++y) {
    uint32_t n = 0;
    for (uint32_t x = 0; x < img.width; ++x) {
      const uint8_t* p = img.row(y) + 4 * x;
      n += !(p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2]);
    }
    if (n == 0) continue;
    if (*top_width == 0) *top_width = n;
    *bottom_width = n;
  }
}

// By default the framing camera looks from 15 degrees above, so a cube is
// seen in depth, its top face showing: the silhouette's first row is then
// the top face's far edge and its last the front face's near bottom edge,
// so the last is the wider. Straight from the front (an explicit pitch of
// 0, which stays absolute) it is a flat square; and framed as close as its
// corners allow, the eye stayed below the top face's plane and the top
// row was the front face's near top edge, the wider one.
TEST(SceneFraming, ByDefaultACubeIsSeenFromAbove) {
  EXPECT_EQ(FrameOptions{}.pitch, 15.0f);
  auto above = render("Box/glTF-Binary/Box.glb", {});
  auto level = render("Box/glTF-Binary/Box.glb", {.pitch = 0.0f});
  ASSERT_TRUE(above.ok() && level.ok());
  uint32_t top = 0, bottom = 0;
  silhouette_ends(*level, &top, &bottom);
  EXPECT_GT(top, kWidth / 4);
  EXPECT_EQ(top, bottom) << "seen level, the cube is a square";
  silhouette_ends(*above, &top, &bottom);
  EXPECT_GT(bottom, top + 4) << "seen from above, the top face's far edge is narrower than the near bottom edge";
}

// A horizontal plane (as Khronos' TwoSidedPlane), a .glb made here: seen
// level it is edge-on and covers nothing; by default it shows its face.
TEST(SceneFraming, ByDefaultAHorizontalPlaneIsSeen) {
  test_gltf::Bytes b;
  b.put_all<float>({-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1});  // positions
  b.put_all<float>({0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0});      // normals
  b.put_all<uint16_t>({0, 2, 1, 0, 3, 2});
  const std::string parts = R"("scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "materials": [{"doubleSided": true, "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.2, 1]}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                      {"buffer": 0, "byteOffset": 96, "byteLength": 12}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                     "min": [-1, 0, -1], "max": [1, 0, 1]},
                    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
                    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}])";
  const std::vector<uint8_t> glb = test_gltf::glb_with(parts, b.data);
  auto model = load_gltf_from_memory(test_gltf::as_bytes(glb), "plane.glb");
  ASSERT_TRUE(model) << model.error().message;
  auto covered_from = [&](const FrameOptions& frame) -> size_t {
    auto img = render_model(*model, frame);
    EXPECT_TRUE(img.ok());
    return img.ok() ? covered(*img) : 0;
  };
  EXPECT_EQ(covered_from({.pitch = 0.0f}), 0u);
  EXPECT_GT(covered_from({}), size_t(128 * 128 / 10));
}

}  // namespace
}  // namespace tessera::scene
