// The OBJ + MTL loader (src/scene/obj_loader.cpp, obj_parser.cpp,
// mtl_parser.cpp): the cube in
// tests/assets/obj (groups, two materials, a texture), vertex
// de-duplication, the UV flip, triangulated polygons, vertex colours, lines
// and the MTL mapping, from files this test writes; and broken files, each
// of which must give an error naming the file and the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "support/fifo.hpp"
#include "tessera/image.hpp"
#include "tessera/math.hpp"
#include "tessera/scene.hpp"

namespace {

namespace fs = std::filesystem;
using tessera::Image;
using tessera::Vec2f;
using tessera::Vec3f;
using namespace tessera::scene;

const std::string kAssets = std::string(TESSERA_TEST_ASSETS_DIR) + "/obj";

// A fresh directory per test under the build tree's test output.
std::string test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(TESSERA_TEST_OUTPUT_DIR) / "obj_load_test" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void write_file(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

// A w x h RGBA image whose texel (x, y) is (x, y, value, alpha).
void write_png(const std::string& path, uint32_t w, uint32_t h, uint8_t value, uint8_t alpha = 255) {
  Image image;
  image.width = w;
  image.height = h;
  image.pixels.resize(size_t(w) * h * 4);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      uint8_t* p = image.row(y) + size_t(x) * 4;
      p[0] = uint8_t(x);
      p[1] = uint8_t(y);
      p[2] = value;
      p[3] = alpha;
    }
  }
  fs::create_directories(fs::path(path).parent_path());
  ASSERT_TRUE(tessera::save_png(image, path).ok()) << path;
}

Model load_ok(std::string_view obj, const std::string& path, const LoadLimits& limits = {}) {
  tessera::Result<Model> model = load_obj_from_memory(obj, path, limits);
  EXPECT_TRUE(model.ok()) << model.error().message;
  return model.ok() ? std::move(model).value() : Model{};
}

// The error of a load that must fail; its message must name `path`.
std::string load_error(std::string_view obj, const std::string& path, const LoadLimits& limits = {}) {
  tessera::Result<Model> model = load_obj_from_memory(obj, path, limits);
  EXPECT_FALSE(model.ok());
  if (model.ok()) return "";
  EXPECT_NE(model.error().message.find(path), std::string::npos) << model.error().message;
  return model.error().message;
}

const Primitive& only_primitive(const Model& model) {
  static const Primitive none;
  EXPECT_EQ(model.meshes.size(), 1u);
  if (model.meshes.size() != 1) return none;
  EXPECT_EQ(model.meshes[0].primitives.size(), 1u);
  return model.meshes[0].primitives.empty() ? none : model.meshes[0].primitives[0];
}

// Sum of the triangles' areas, with sign, seen down +z.
double signed_area_xy(const Primitive& p) {
  double area = 0;
  for (size_t i = 0; i + 2 < p.indices.size(); i += 3) {
    const Vec3f a = p.positions[p.indices[i]], b = p.positions[p.indices[i + 1]], c = p.positions[p.indices[i + 2]];
    area += 0.5 * (double(b.x - a.x) * (c.y - a.y) - double(c.x - a.x) * (b.y - a.y));
  }
  return area;
}

TEST(ObjLoad, CubeHasAShapePerGroupAndAPrimitivePerMaterial) {
  const std::string path = kAssets + "/cube.obj";
  tessera::Result<Model> loaded = load_obj(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Model& model = *loaded;
  EXPECT_EQ(model.format, "OBJ");
  EXPECT_EQ(model.path, path);

  ASSERT_EQ(model.materials.size(), 2u);
  EXPECT_EQ(model.materials[0].name, "red");
  EXPECT_EQ(model.materials[1].name, "wood");

  ASSERT_EQ(model.nodes.size(), 2u);
  EXPECT_EQ(model.nodes[0].name, "sides");
  EXPECT_EQ(model.nodes[1].name, "caps");
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.scenes[0].nodes, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(model.default_scene, 0);

  ASSERT_EQ(model.meshes.size(), 2u);
  ASSERT_EQ(model.nodes[0].mesh, 0);
  ASSERT_EQ(model.nodes[1].mesh, 1);
  const Mesh& sides = model.meshes[0];
  const Mesh& caps = model.meshes[1];
  ASSERT_EQ(sides.primitives.size(), 2u);
  ASSERT_EQ(caps.primitives.size(), 1u);
  EXPECT_EQ(sides.primitives[0].material, 0);
  EXPECT_EQ(sides.primitives[1].material, 1);
  EXPECT_EQ(caps.primitives[0].material, 1);  // usemtl carries over into the next group

  for (const Mesh* mesh : {&sides, &caps}) {
    for (const Primitive& p : mesh->primitives) {
      // Each face has its own normal, so faces share no (v, vt, vn): four
      // vertices and two triangles per quad.
      const size_t quads = 2;
      EXPECT_EQ(p.topology, tessera::Topology::kTriangleList);
      EXPECT_EQ(p.vertex_count, 4 * quads);
      EXPECT_EQ(p.positions.size(), p.vertex_count);
      EXPECT_EQ(p.normals.size(), p.vertex_count);
      ASSERT_EQ(p.texcoords.size(), 1u);
      EXPECT_EQ(p.texcoords[0].size(), p.vertex_count);
      EXPECT_TRUE(p.colors.empty());
      ASSERT_EQ(p.indices.size(), 6 * quads);
      // Triangulation keeps the winding: counter-clockwise about the normal.
      for (size_t i = 0; i < p.indices.size(); i += 3) {
        ASSERT_LT(p.indices[i + 2], p.vertex_count);
        const Vec3f a = p.positions[p.indices[i]], b = p.positions[p.indices[i + 1]], c = p.positions[p.indices[i + 2]];
        const Vec3f n = tessera::cross(b - a, c - a);
        const Vec3f given = p.normals[p.indices[i]];
        EXPECT_GT(n.x * given.x + n.y * given.y + n.z * given.z, 0.0f) << "triangle " << i / 3;
      }
      EXPECT_EQ(p.bounds_min.x, -1.0f);
      EXPECT_EQ(p.bounds_max.x, 1.0f);
    }
  }

  // The front quad 1/1/1 2/2/1 3/3/1 4/4/1, split on its 2-4 diagonal:
  // corners 1, 2 and 4, then 2, 3 and 4, numbered as first met.
  const Primitive& red = sides.primitives[0];
  EXPECT_EQ(std::vector<uint32_t>(red.indices.begin(), red.indices.begin() + 6),
            (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(red.positions[0].x, -1.0f);
  EXPECT_EQ(red.positions[0].y, -1.0f);
  EXPECT_EQ(red.positions[2].y, 1.0f);
  // vt 0 0 is the image's bottom-left: v' = 1 - v.
  EXPECT_EQ(red.texcoords[0][0].x, 0.0f);
  EXPECT_EQ(red.texcoords[0][0].y, 1.0f);
  EXPECT_EQ(red.texcoords[0][1].x, 1.0f);
  EXPECT_EQ(red.texcoords[0][1].y, 1.0f);
  EXPECT_EQ(red.texcoords[0][2].y, 0.0f);  // vt 0 1: the top row

  const Material& m_red = model.materials[0];
  EXPECT_FLOAT_EQ(m_red.base_color_factor.x, 0.8f);
  EXPECT_FLOAT_EQ(m_red.base_color_factor.y, 0.1f);
  EXPECT_FLOAT_EQ(m_red.base_color_factor.w, 1.0f);
  EXPECT_EQ(m_red.alpha_mode, AlphaMode::kOpaque);
  EXPECT_FLOAT_EQ(m_red.specular_factor.x, 0.5f);
  EXPECT_FLOAT_EQ(m_red.roughness_factor, std::sqrt(std::sqrt(2.0f / 100.0f)));
  EXPECT_FLOAT_EQ(m_red.shininess, 98.0f);
  EXPECT_EQ(m_red.metallic_factor, 0.0f);
  EXPECT_FALSE(m_red.base_color.valid());

  const Material& wood = model.materials[1];
  EXPECT_FLOAT_EQ(wood.base_color_factor.w, 0.75f);  // Tr 0.25
  EXPECT_EQ(wood.alpha_mode, AlphaMode::kBlend);
  EXPECT_FLOAT_EQ(wood.roughness_factor, 1.0f);  // Ns 0
  ASSERT_TRUE(wood.base_color.valid());
  ASSERT_EQ(model.textures.size(), 1u);
  ASSERT_EQ(model.images.size(), 1u);
  EXPECT_EQ(model.textures[size_t(wood.base_color.texture)].image, 0);
  EXPECT_FALSE(model.textures[0].sampler_given);
  EXPECT_EQ(model.textures[0].sampler.address_u, tessera::AddressMode::kRepeat);
  EXPECT_EQ(model.textures[0].sampler.mipmap_mode, tessera::MipmapMode::kLinear);
  EXPECT_EQ(model.images[0].name, "checker.png");
  const Image& image = model.images[0].image;
  ASSERT_EQ(image.width, 4u);
  ASSERT_EQ(image.height, 2u);
  ASSERT_EQ(image.channels, 4u);
  EXPECT_EQ(image.row(0)[0], 255);          // top-left red
  EXPECT_EQ(image.row(1)[3 * 4 + 3], 128);  // bottom-right alpha
  EXPECT_TRUE(model.warnings.empty()) << model.warnings[0];
}

TEST(ObjLoad, SharedCornersBecomeOneVertex) {
  // Two quads sharing the edge 2-5, with the same vt there: 6 vertices.
  // Vertex 1 is met again with another vt, which makes a seventh.
  const Model model = load_ok(
      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
      "vt 0 0\nvt 0.5 0\nvt 1 0\nvt 0 1\nvt 0.5 1\nvt 1 1\nvt 0.25 0.75\n"
      "f 1/1 2/2 5/5 4/4\nf 2/2 3/3 6/6 5/5\nf 1/7 2/2 5/5\n",
      "grid.obj");
  const Primitive& p = only_primitive(model);
  EXPECT_EQ(p.vertex_count, 7u);
  EXPECT_EQ(p.indices.size(), 15u);
  EXPECT_TRUE(p.normals.empty());  // none given: the renderer derives flat ones
  ASSERT_EQ(p.texcoords.size(), 1u);
  EXPECT_EQ(p.texcoords[0][6].x, 0.25f);
  EXPECT_EQ(p.texcoords[0][6].y, 0.25f);
  EXPECT_EQ(p.positions[6].x, 0.0f);
  EXPECT_EQ(p.material, -1);
  EXPECT_EQ(model.nodes.size(), 1u);
  EXPECT_EQ(model.nodes[0].name, "");
}

TEST(ObjLoad, RelativeIndicesCountBackFromTheLastVertex) {
  const Model model = load_ok("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf 2 3 -1\n", "relative.obj");
  const Primitive& p = only_primitive(model);
  ASSERT_EQ(p.indices.size(), 6u);
  EXPECT_EQ(p.positions[p.indices[0]].x, 0.0f);
  EXPECT_EQ(p.positions[p.indices[5]].x, 5.0f);
}

TEST(ObjLoad, QuadsAndPolygonsAreTriangulated) {
  // A convex hexagon and a concave L of six corners (area 3), both
  // counter-clockwise: n - 2 triangles each, covering the polygon.
  const Model hexagon =
      load_ok("v 2 0 0\nv 1 1.7 0\nv -1 1.7 0\nv -2 0 0\nv -1 -1.7 0\nv 1 -1.7 0\nf 1 2 3 4 5 6\n", "hexagon.obj");
  const Primitive& h = only_primitive(hexagon);
  EXPECT_EQ(h.indices.size(), 12u);
  EXPECT_EQ(h.vertex_count, 6u);
  EXPECT_NEAR(signed_area_xy(h), 2 * 2 * 1.7 + 2 * 1.7, 1e-5);

  const Model ell = load_ok("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n", "ell.obj");
  const Primitive& l = only_primitive(ell);
  EXPECT_EQ(l.indices.size(), 12u);
  EXPECT_NEAR(signed_area_xy(l), 3.0, 1e-6);

  const Model quad = load_ok("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "quad.obj");
  EXPECT_EQ(only_primitive(quad).indices.size(), 6u);
  EXPECT_NEAR(signed_area_xy(only_primitive(quad)), 1.0, 1e-6);
}

TEST(ObjLoad, VertexColoursWhenEveryVertexHasThem) {
  const Model model = load_ok("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n", "colours.obj");
  const Primitive& p = only_primitive(model);
  ASSERT_EQ(p.colors.size(), 3u);
  EXPECT_EQ(p.colors[0].x, 1.0f);
  EXPECT_EQ(p.colors[1].y, 1.0f);
  EXPECT_EQ(p.colors[2].z, 0.5f);
  EXPECT_EQ(p.colors[2].w, 1.0f);

  const Model some = load_ok("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n", "some_colours.obj");
  EXPECT_TRUE(only_primitive(some).colors.empty());
}

TEST(ObjLoad, NumbersAreReadExactly) {
  // 0.1 and 1.5e-05 are not exact in binary; the nearest float is expected,
  // and a '+' sign (which exporters write) is read.
  const Model model = load_ok("v 0.1 1.5e-05 +3.25\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "exact.obj");
  const Primitive& p = only_primitive(model);
  EXPECT_EQ(p.positions[0].x, 0.1f);
  EXPECT_EQ(p.positions[0].y, 1.5e-05f);
  EXPECT_EQ(p.positions[0].z, 3.25f);
  EXPECT_EQ(p.bounds_min.y, 0.0f);
  EXPECT_EQ(p.bounds_max.z, 3.25f);
}

TEST(ObjLoad, NormalsAreNormalisedAndDroppedWhenPartial) {
  const Model model = load_ok("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nf 1//1 2//1 3//1\n", "normals.obj");
  const Primitive& p = only_primitive(model);
  ASSERT_EQ(p.normals.size(), 3u);
  EXPECT_EQ(p.normals[0].z, 1.0f);

  const Model partial = load_ok("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3//1\n", "partial.obj");
  EXPECT_TRUE(only_primitive(partial).normals.empty());
  EXPECT_FALSE(partial.warnings.empty());
}

TEST(ObjLoad, LinesBecomeLineListsWithoutCopies) {
  // Each line once, however many usemtl lines the group has (a loader
  // that copies a group's lines at each usemtl would give more).
  const Model model = load_ok(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "g wire\nl 1 2 3\nusemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\nl 4 1\n"
      "g onlylines\nl 2 4\np 1\n",
      "lines.obj");
  ASSERT_EQ(model.nodes.size(), 3u);
  EXPECT_EQ(model.nodes[0].name, "wire");  // the faces
  EXPECT_EQ(model.meshes[0].primitives.at(0).topology, tessera::Topology::kTriangleList);
  EXPECT_EQ(model.meshes[0].primitives.at(0).indices.size(), 6u);
  EXPECT_EQ(model.nodes[1].name, "wire");  // its lines
  const Primitive& wire = model.meshes[size_t(model.nodes[1].mesh)].primitives.at(0);
  EXPECT_EQ(wire.topology, tessera::Topology::kLineList);
  EXPECT_EQ(wire.indices.size(), 6u);  // 1-2, 2-3, 4-1
  EXPECT_EQ(wire.vertex_count, 4u);
  EXPECT_EQ(model.nodes[2].name, "onlylines");
  const Primitive& only = model.meshes[size_t(model.nodes[2].mesh)].primitives.at(0);
  EXPECT_EQ(only.indices.size(), 2u);
  bool points_warned = false;
  for (const std::string& w : model.warnings) points_warned |= w.find("point") != std::string::npos;
  EXPECT_TRUE(points_warned);
}

TEST(ObjLoad, MtlMapsOntoTheMaterial) {
  const std::string dir = test_dir();
  write_png(dir + "/tex/diffuse.png", 4, 4, 10);
  write_png(dir + "/tex/spec.png", 2, 2, 20);
  write_png(dir + "/tex/bump.png", 2, 2, 30);
  write_png(dir + "/tex/normal.png", 2, 2, 40);
  write_png(dir + "/tex/glow.png", 2, 2, 50);
  write_png(dir + "/tex/mask.png", 2, 2, 60);  // red channel = x: 0 and 1
  write_file(dir + "/mats/scene.mtl",
             "newmtl full\n"
             "Kd 0.5 0.25 1\nKs 0.1 0.2 0.3\nKe 2 1 0\nNs 10\nd 0.5\nPr 0.3\nPm 0.9\n"
             "map_Kd -s 2 3 1 -o 0.5 0.25 0 ..\\tex\\diffuse.png\n"
             "map_Ks ../tex/spec.png\n"
             "map_bump -bm 0.25 ../tex/bump.png\n"
             "norm ../tex/normal.png\n"
             "map_Ke ../tex/glow.png\n"
             "\n"
             "newmtl plain\n"
             "map_Kd -clamp on ../tex/diffuse.png\n"
             "map_Kn ../tex/normal.png\n"
             "map_d ../tex/mask.png\n"
             "\n"
             "newmtl dark\n"
             "Kd 0 0 0\n");
  const std::string obj = dir + "/scene.obj";
  write_file(obj,
             "mtllib mats\\scene.mtl\n"
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
             "usemtl full\nf 1/1/1 2/2/1 3/3/1\n"
             "usemtl plain\nf 1/1/1 3/3/1 2/2/1\n"
             "usemtl nosuch\nf 1 2 3\n");
  tessera::Result<Model> loaded = load_obj(obj);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Model& model = *loaded;
  ASSERT_EQ(model.materials.size(), 3u);

  const Material& full = model.materials[0];
  EXPECT_EQ(full.base_color_factor.x, 0.5f);
  EXPECT_EQ(full.base_color_factor.z, 1.0f);
  EXPECT_EQ(full.base_color_factor.w, 0.5f);
  EXPECT_EQ(full.alpha_mode, AlphaMode::kBlend);
  EXPECT_FLOAT_EQ(full.specular_factor.z, 0.3f);
  EXPECT_FLOAT_EQ(full.roughness_factor, 0.3f);  // Pr wins over Ns
  EXPECT_FLOAT_EQ(full.metallic_factor, 0.9f);
  EXPECT_EQ(full.emissive_factor.x, 1.0f);  // Ke 2 1 0: hue and strength
  EXPECT_EQ(full.emissive_factor.y, 0.5f);
  EXPECT_EQ(full.emissive_strength, 2.0f);
  ASSERT_TRUE(full.base_color.valid());
  ASSERT_TRUE(full.specular.valid());
  ASSERT_TRUE(full.bump.valid());
  ASSERT_TRUE(full.normal.valid());
  ASSERT_TRUE(full.emissive.valid());
  EXPECT_EQ(full.bump.scale, 0.25f);
  // -s 2 3 -o 0.5 0.25 with v flipped: offset (0.5, 1 - 0.25 - 3).
  EXPECT_TRUE(full.base_color.has_transform);
  EXPECT_EQ(full.base_color.uv_scale.x, 2.0f);
  EXPECT_EQ(full.base_color.uv_scale.y, 3.0f);
  EXPECT_EQ(full.base_color.offset.x, 0.5f);
  EXPECT_EQ(full.base_color.offset.y, -2.25f);
  EXPECT_FALSE(full.specular.has_transform);
  auto image_of = [&](const TextureUse& use) -> const ImageData& {
    return model.images.at(size_t(model.textures.at(size_t(use.texture)).image));
  };
  EXPECT_EQ(image_of(full.base_color).name, "../tex/diffuse.png");  // backslashes turned round
  EXPECT_EQ(image_of(full.base_color).image.width, 4u);
  EXPECT_EQ(image_of(full.specular).image.row(0)[2], 20);
  EXPECT_EQ(image_of(full.bump).image.row(0)[2], 30);
  EXPECT_EQ(image_of(full.normal).image.row(0)[2], 40);
  EXPECT_EQ(image_of(full.emissive).image.row(0)[2], 50);

  const Material& plain = model.materials[1];
  EXPECT_EQ(plain.base_color_factor.x, 1.0f);  // no Kd: the texture as it is
  EXPECT_EQ(plain.metallic_factor, 0.0f);
  EXPECT_FLOAT_EQ(plain.roughness_factor, 1.0f);  // no Ns: fully rough
  ASSERT_TRUE(plain.normal.valid());              // map_Kn
  EXPECT_EQ(image_of(plain.normal).image.row(0)[2], 40);
  // map_d: the diffuse image with the mask's red channel as its alpha,
  // the mask (2 x 2) sampled nearest over the 4 x 4 image; cut out.
  EXPECT_EQ(plain.alpha_mode, AlphaMode::kMask);
  ASSERT_TRUE(plain.base_color.valid());
  const Image& cut = image_of(plain.base_color).image;
  ASSERT_EQ(cut.width, 4u);
  EXPECT_EQ(cut.row(0)[0 * 4 + 3], 0);
  EXPECT_EQ(cut.row(0)[3 * 4 + 3], 1);
  EXPECT_EQ(cut.row(3)[1 * 4 + 0], 1);  // colour from the diffuse image
  EXPECT_EQ(cut.row(3)[1 * 4 + 2], 10);
  EXPECT_EQ(model.textures.at(size_t(plain.base_color.texture)).sampler.address_u, tessera::AddressMode::kClampToEdge);

  EXPECT_EQ(model.materials[2].base_color_factor.x, 0.0f);  // Kd 0 given

  // diffuse, spec, bump, normal, glow, mask, and diffuse with the mask.
  EXPECT_EQ(model.images.size(), 7u);
  ASSERT_EQ(model.meshes.size(), 1u);
  const Mesh& mesh = model.meshes[0];
  ASSERT_EQ(mesh.primitives.size(), 3u);
  EXPECT_EQ(mesh.primitives[0].material, 0);
  EXPECT_EQ(mesh.primitives[1].material, 1);
  EXPECT_EQ(mesh.primitives[2].material, -1);  // unknown name: a warning and the default
  bool unknown_warned = false;
  for (const std::string& w : model.warnings) unknown_warned |= w.find("nosuch") != std::string::npos;
  EXPECT_TRUE(unknown_warned);
  // Normal and bump maps get tangents (MikkTSpace-style, generate_tangents).
  EXPECT_EQ(mesh.primitives[0].tangents.size(), mesh.primitives[0].vertex_count);
  EXPECT_TRUE(mesh.primitives[0].tangents_generated);
  EXPECT_TRUE(mesh.primitives[2].tangents.empty());
}

// The MTL statements as this loader's parser reads them: Tr when no d,
// d over Tr (with a warning), options before a file name whose -s gives
// two numbers only, and a usemtl before any mtllib naming no material.
TEST(ObjLoad, MtlStatementsAndWhereUsemtlCounts) {
  const std::string dir = test_dir();
  write_png(dir + "/wood grain.png", 2, 2, 10);
  write_file(dir + "/m.mtl",
             "newmtl glass\nTr 0.25\n"
             "newmtl both\nd 0.5\nTr 0.9\n"
             "newmtl wood\nmap_Kd -s 2 3 -clamp on wood grain.png\n");
  write_file(dir + "/m.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n"
             "usemtl wood\nf 1/1 2/1 3/1\n"
             "mtllib m.mtl\ng later\nf 1/1 3/1 2/1\n"
             "f 1 2\n");
  tessera::Result<Model> loaded = load_obj(dir + "/m.obj");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Model& model = *loaded;
  ASSERT_EQ(model.materials.size(), 3u);
  EXPECT_EQ(model.materials[0].base_color_factor.w, 0.75f);
  EXPECT_EQ(model.materials[1].base_color_factor.w, 0.5f);
  const tessera::scene::Material& wood = model.materials[2];
  ASSERT_TRUE(wood.base_color.valid());
  EXPECT_EQ(model.images[size_t(model.textures[size_t(wood.base_color.texture)].image)].name, "wood grain.png");
  EXPECT_EQ(wood.base_color.uv_scale.x, 2.0f);
  EXPECT_EQ(wood.base_color.uv_scale.y, 3.0f);
  EXPECT_EQ(model.textures[size_t(wood.base_color.texture)].sampler.address_u, tessera::AddressMode::kClampToEdge);
  // The usemtl came before the mtllib: the faces of both groups have the
  // default material.
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.nodes[1].name, "later");
  for (const tessera::scene::Mesh& mesh : model.meshes) {
    ASSERT_EQ(mesh.primitives.size(), 1u);
    EXPECT_EQ(mesh.primitives[0].material, -1);
  }
  auto warned = [&](const std::string& part) {
    for (const std::string& w : model.warnings) {
      if (w.find(part) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(warned("m.mtl: line 5: material 'both' gives both d and Tr; d is used"));
  EXPECT_TRUE(warned("line 5: usemtl 'wood' names a material before any mtllib"));
  EXPECT_TRUE(warned("line 10: a face with fewer than three corners, skipped"));
}

// A number in an MTL that is not one is an error naming the OBJ, the MTL,
// the line and the word (not a silent 0).
TEST(ObjBadInput, MtlNumberThatIsNotOne) {
  const std::string dir = test_dir();
  write_file(dir + "/bad.mtl", "newmtl a\nKd 0.5 0.5 0.5\nnewmtl b\nKd 0.5 half 0.5\n");
  write_file(dir + "/bad.obj", "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  tessera::Result<Model> model = load_obj(dir + "/bad.obj");
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.error().code, tessera::ErrorCode::kMalformed);
  EXPECT_EQ(model.error().message, dir + "/bad.obj: mtllib 'bad.mtl' (line 1): line 4: Kd: 'half' is not a number");
}

TEST(ObjLoad, TextureNamedByAnAbsoluteForeignPathIsFoundBesideTheMtl) {
  const std::string dir = test_dir();
  write_png(dir + "/wood.png", 2, 2, 7);
  write_file(dir + "/a.mtl", "newmtl m\nmap_Kd C:\\Users\\artist\\textures\\wood.png\n");
  write_file(dir + "/a.obj", "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
  tessera::Result<Model> loaded = load_obj(dir + "/a.obj");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_EQ(loaded->images.size(), 1u);
  EXPECT_EQ(loaded->images[0].image.row(1)[2], 7);
  EXPECT_FALSE(loaded->warnings.empty());
}

TEST(ObjLoad, EveryMtllibIsRead) {
  // Not only the first file of an mtllib line that can be read.
  const std::string dir = test_dir();
  write_file(dir + "/one.mtl", "newmtl first\nKd 1 0 0\n");
  write_file(dir + "/sub/two.mtl", "newmtl second\nKd 0 1 0\n");
  write_file(dir + "/two.obj", std::string("mtllib one.mtl sub/two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n") +
                                   "o A\nusemtl first\nf 1 2 3\no B\nusemtl second\nf 1 3 2\n");
  tessera::Result<Model> loaded = load_obj(dir + "/two.obj");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_EQ(loaded->materials.size(), 2u);
  ASSERT_EQ(loaded->nodes.size(), 2u);
  EXPECT_EQ(loaded->nodes[0].name, "A");
  EXPECT_EQ(loaded->nodes[1].name, "B");
  EXPECT_EQ(loaded->meshes.at(1).primitives.at(0).material, 1);
  EXPECT_EQ(loaded->materials[1].base_color_factor.y, 1.0f);
}

// ---- Broken input: an error naming the file and the problem, never a crash.

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjBadInput, FaceIndexPastTheVertexCount) {
  const std::string e = load_error(std::string(kTriangle) + "f 1 2 9\n", "past.obj");
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  EXPECT_NE(e.find("vertex 9"), std::string::npos) << e;
  const std::string t = load_error(std::string(kTriangle) + "vt 0 0\nf 1/1 2/2 3/1\n", "past_vt.obj");
  EXPECT_NE(t.find("texture coordinate 2"), std::string::npos) << t;
  const std::string n = load_error(std::string(kTriangle) + "f 1//1 2//1 3//1\n", "past_vn.obj");
  EXPECT_NE(n.find("normal 1"), std::string::npos) << n;
  const std::string r = load_error(std::string(kTriangle) + "f -1 -2 -4\n", "relative.obj");
  EXPECT_NE(r.find("vertex -4"), std::string::npos) << r;
  // A vertex defined only after the face that names it.
  const std::string f = load_error("v 0 0 0\nv 1 0 0\nf 1 2 3 4\nv 0 1 0\nv 1 1 0\n", "forward.obj");
  EXPECT_NE(f.find("line 3"), std::string::npos) << f;
  const std::string huge = load_error(std::string(kTriangle) + "f 1 2 99999999999999999999\n", "huge.obj");
  EXPECT_NE(huge.find("line 4"), std::string::npos) << huge;
}

TEST(ObjBadInput, ZeroIndex) {
  const std::string e = load_error(std::string(kTriangle) + "f 0 1 2\n", "zero.obj");
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  EXPECT_NE(e.find("counts from 1"), std::string::npos) << e;
}

TEST(ObjBadInput, MalformedCorners) {
  for (const char* face : {"f 1 2 3/\n", "f 1 2 /3\n", "f 1 2 3//\n", "f 1 2 3/1/1/1\n", "f 1 2 x\n", "f 1 2 1.5\n"}) {
    const std::string e = load_error(std::string(kTriangle) + "vt 0 0\nvn 0 0 1\n" + face, "corner.obj");
    EXPECT_NE(e.find("line 6"), std::string::npos) << face << ": " << e;
  }
}

TEST(ObjBadInput, NonFiniteOrGarbledCoordinates) {
  const std::string nan = load_error("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj");
  EXPECT_NE(nan.find("line 2"), std::string::npos) << nan;
  EXPECT_NE(nan.find("vertex 2"), std::string::npos) << nan;
  EXPECT_NE(nan.find("'nan'"), std::string::npos) << nan;
  for (const char* v : {"v 1.#QNAN 0 0\n", "v inf 0 0\n", "v 1e39 0 0\n", "v 1e999 0 0\n", "v 1,5 0 0\n", "v 1 2\n",
                        "vn 0 nan 1\n", "vt 0.5 -inf\n"}) {
    const std::string e = load_error(std::string(kTriangle) + v + "f 1 2 3\n", "bad_number.obj");
    EXPECT_NE(e.find("line 4"), std::string::npos) << v << ": " << e;
  }
}

TEST(ObjBadInput, MissingMtl) {
  const std::string dir = test_dir();
  write_file(dir + "/m.obj", std::string("mtllib missing.mtl\n") + kTriangle + "usemtl x\nf 1 2 3\n");
  tessera::Result<Model> model = load_obj(dir + "/m.obj");
  ASSERT_FALSE(model.ok());
  const std::string& e = model.error().message;
  EXPECT_NE(e.find(dir + "/m.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.mtl"), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;
  EXPECT_EQ(model.error().code, tessera::ErrorCode::kIo);
}

TEST(ObjBadInput, MissingTexture) {
  const std::string dir = test_dir();
  write_file(dir + "/t.mtl", "newmtl wood\nmap_Kd textures/oak.png\n");
  write_file(dir + "/t.obj", std::string("mtllib t.mtl\n") + kTriangle + "usemtl wood\nf 1 2 3\n");
  tessera::Result<Model> model = load_obj(dir + "/t.obj");
  ASSERT_FALSE(model.ok());
  const std::string& e = model.error().message;
  EXPECT_NE(e.find(dir + "/t.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("'wood'"), std::string::npos) << e;
  EXPECT_NE(e.find("textures/oak.png"), std::string::npos) << e;

  // A texture that is there but is no image.
  write_file(dir + "/textures/oak.png", "not a png");
  tessera::Result<Model> garbled = load_obj(dir + "/t.obj");
  ASSERT_FALSE(garbled.ok());
  EXPECT_NE(garbled.error().message.find("oak.png"), std::string::npos) << garbled.error().message;
}

TEST(ObjBadInput, BinaryGarbage) {
  std::mt19937 rng(6);
  std::string bytes(4096, '\0');
  for (char& c : bytes) c = char(rng());
  bytes[100] = '\0';
  const std::string e = load_error(bytes, "garbage.obj");
  EXPECT_NE(e.find("not a text file"), std::string::npos) << e;
  // The same without NUL bytes: no faces, or a line it cannot read.
  for (char& c : bytes) c = c == '\0' ? 'x' : c;
  load_error(bytes, "garbage.obj");
  // Random lines of OBJ keywords and numbers, seeded: each either loads or
  // fails with the file's name; the loop checks neither crashes.
  const char* words[] = {"v", "vt", "vn", "f",   "l",    "p",     "g",   "o",   "usemtl", "mtllib", "s", "t",
                         "1", "-1", "0",  "2/1", "1//1", "3/2/1", "nan", "1e9", "#",      " ",      "\\"};
  for (int trial = 0; trial < 200; ++trial) {
    std::string obj = kTriangle;
    for (int line = 0; line < 20; ++line) {
      const int n = int(rng() % 6);
      for (int w = 0; w < n; ++w) obj += std::string(words[rng() % std::size(words)]) + " ";
      obj += rng() % 2 ? "\n" : "\r\n";
    }
    obj += "f 1 2 3\n";
    tessera::Result<Model> model = load_obj_from_memory(obj, "random.obj");
    if (!model.ok()) {
      EXPECT_NE(model.error().message.find("random.obj"), std::string::npos) << model.error().message;
    }
  }
}

TEST(ObjBadInput, EmptyOrNoFaces) {
  EXPECT_NE(load_error("", "empty.obj").find("no faces"), std::string::npos);
  EXPECT_NE(load_error("# nothing\n\n", "comments.obj").find("no faces"), std::string::npos);
  EXPECT_NE(load_error(std::string(kTriangle), "points_only.obj").find("no faces"), std::string::npos);
  EXPECT_NE(load_error(std::string(kTriangle) + "f 1 2\n", "degenerate.obj").find("no faces"), std::string::npos);
  const std::string dir = test_dir();
  write_file(dir + "/empty.obj", "");
  tessera::Result<Model> model = load_obj(dir + "/empty.obj");
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.error().message.find("empty.obj: no faces"), std::string::npos) << model.error().message;
}

TEST(ObjBadInput, DirectoryAndNonexistentPaths) {
  const std::string dir = test_dir();
  tessera::Result<Model> directory = load_obj(dir);
  ASSERT_FALSE(directory.ok());
  EXPECT_NE(directory.error().message.find(dir), std::string::npos) << directory.error().message;
  EXPECT_NE(directory.error().message.find("directory"), std::string::npos) << directory.error().message;

  tessera::Result<Model> missing = load_obj(dir + "/nope.obj");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("nope.obj"), std::string::npos) << missing.error().message;
  EXPECT_EQ(missing.error().code, tessera::ErrorCode::kIo);

  tessera::Result<Model> device = load_obj("/dev/zero");
  ASSERT_FALSE(device.ok());
  EXPECT_NE(device.error().message.find("/dev/zero"), std::string::npos) << device.error().message;
}

TEST(ObjBadInput, LimitsAndHugeFaces) {
  LoadLimits few;
  few.max_vertices = 3;
  const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  EXPECT_NE(load_error(quad, "limits.obj", few).find("max_vertices"), std::string::npos);
  LoadLimits short_indices;
  short_indices.max_indices = 5;
  EXPECT_NE(load_error(quad, "limits.obj", short_indices).find("max_indices"), std::string::npos);
  LoadLimits small_file;
  small_file.max_file_bytes = 10;
  EXPECT_NE(load_error(quad, "limits.obj", small_file).find("max_file_bytes"), std::string::npos);

  std::string big = "v 0 0 0\nv 1 0 0\nv 1 1 0\nf";
  for (int i = 0; i < 300; ++i) big.append(i % 3 == 0 ? " 1" : i % 3 == 1 ? " 2" : " 3");
  const std::string e = load_error(big + "\n", "big_face.obj");
  EXPECT_NE(e.find("300 corners"), std::string::npos) << e;
}

TEST(ObjBadInput, MtlThatIsADirectoryOrBinary) {
  const std::string dir = test_dir();
  fs::create_directories(dir + "/dir.mtl");
  write_file(dir + "/a.obj", std::string("mtllib dir.mtl\n") + kTriangle + "f 1 2 3\n");
  tessera::Result<Model> a = load_obj(dir + "/a.obj");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("dir.mtl"), std::string::npos) << a.error().message;
  write_file(dir + "/bin.mtl", std::string("newmtl x\0Kd 1 1 1\n", 18));
  write_file(dir + "/b.obj", std::string("mtllib bin.mtl\n") + kTriangle + "f 1 2 3\n");
  tessera::Result<Model> b = load_obj(dir + "/b.obj");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("bin.mtl"), std::string::npos) << b.error().message;
}

// A named pipe where a file is expected, as the OBJ, an MTL or a texture,
// and a texture path that is a directory: each an error naming the path,
// returned at once rather than waiting for a writer.
TEST(ObjBadInput, FifoOrDirectoryWhereAFileIsExpected) {
  const std::string dir = test_dir();
  {
    const tessera::test::Fifo obj(dir + "/pipe.obj");
    const tessera::Result<Model> model =
        tessera::test::returns_promptly(obj, [&] { return load_scene(obj.path()); });
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error().code, tessera::ErrorCode::kIo);
    EXPECT_EQ(model.error().message, "cannot read '" + obj.path() + "': not a regular file (a FIFO)");
  }
  {
    const tessera::test::Fifo mtl(dir + "/pipe.mtl");
    write_file(dir + "/m.obj", std::string("mtllib pipe.mtl\n") + kTriangle + "f 1 2 3\n");
    const tessera::Result<Model> model =
        tessera::test::returns_promptly(mtl, [&] { return load_scene(dir + "/m.obj"); });
    ASSERT_FALSE(model.ok());
    EXPECT_EQ(model.error().code, tessera::ErrorCode::kIo);
    const std::string& e = model.error().message;
    EXPECT_NE(e.find(dir + "/m.obj: mtllib 'pipe.mtl' (line 1)"), std::string::npos) << e;
    EXPECT_NE(e.find(mtl.path() + "': not a regular file (a FIFO)"), std::string::npos) << e;
  }
  write_file(dir + "/t.obj", std::string("mtllib t.mtl\n") + kTriangle + "usemtl wood\nf 1 2 3\n");
  {
    const tessera::test::Fifo texture(dir + "/pipe.png");
    write_file(dir + "/t.mtl", "newmtl wood\nmap_Kd pipe.png\n");
    const tessera::Result<Model> model =
        tessera::test::returns_promptly(texture, [&] { return load_scene(dir + "/t.obj"); });
    ASSERT_FALSE(model.ok());
    const std::string& e = model.error().message;
    EXPECT_NE(e.find("'wood'"), std::string::npos) << e;
    EXPECT_NE(e.find(texture.path() + "': not a regular file (a FIFO)"), std::string::npos) << e;
  }
  fs::create_directories(dir + "/textures/oak.png");
  write_file(dir + "/t.mtl", "newmtl wood\nmap_Kd textures/oak.png\n");
  const tessera::Result<Model> model = load_scene(dir + "/t.obj");
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.error().code, tessera::ErrorCode::kIo);
  const std::string& e = model.error().message;
  EXPECT_NE(e.find("map_Kd 'textures/oak.png'"), std::string::npos) << e;
  EXPECT_NE(e.find(dir + "/textures/oak.png': Is a directory"), std::string::npos) << e;
}

}  // namespace
