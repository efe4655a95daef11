// Tangents the glTF loader generates (generate_tangents): along the
// direction u grows in, orthogonal to the normal, finite on degenerate UVs,
// in agreement with the tangents exporters wrote in the sample models, and
// only where a normal map needs them.
#include "gltf_load_fixture.hpp"

namespace tessera::scene::gltf_fixture {
namespace {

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
}  // namespace tessera::scene::gltf_fixture
