// Posing (src/scene/animation.cpp) against double-precision references:
// rest poses and morph weights, world matrices through a hierarchy (and
// parent cycles that must not hang), channels overwriting their targets,
// joint matrices and skinning, scene bounds on small models built here,
// and the AnimatedCube sample file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "animation_reference.hpp"

namespace tessera::scene {
namespace {

// ---- poses ------------------------------------------------------------------

TEST(Pose, RestPoseWeightsComeFromTheNodeTheMeshOrZeros) {
  Model model;
  Mesh mesh;
  mesh.primitives.resize(2);
  mesh.primitives[0].targets.resize(2);
  mesh.primitives[1].targets.resize(3);
  mesh.weights = {0.5f, 0.25f, 0.125f};
  Mesh bare = mesh;
  bare.weights.clear();
  model.meshes = {mesh, bare};
  model.nodes.resize(4);
  model.nodes[0].mesh = 0;
  model.nodes[0].weights = {1, 2, 3};
  model.nodes[1].mesh = 0;
  model.nodes[2].mesh = 1;
  model.nodes[3].mesh = 7;  // out of range: no mesh
  const Pose pose = rest_pose(model);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(pose.weights[1], (std::vector<float>{0.5f, 0.25f, 0.125f}));
  EXPECT_EQ(pose.weights[2], (std::vector<float>{0, 0, 0}));
  EXPECT_TRUE(pose.weights[3].empty());
}

// Three nodes stored child first: 0 is a child of 2, 2 a child of 1, 1 a
// root; node 3 a matrix node under 0.
Model hierarchy() {
  Model model;
  model.nodes.resize(4);
  Node& leaf = model.nodes[0];
  Node& root = model.nodes[1];
  Node& middle = model.nodes[2];
  root.children = {2};
  middle.parent = 1;
  middle.children = {0};
  leaf.parent = 2;
  leaf.children = {3};
  root.trs = {{1, 2, 3}, to_float(axis_angle(0, 1, 0, 0.7)), {2, 2, 2}};
  middle.trs = {{0, 1.5f, 0}, to_float(dnormalize({0.2, 0.1, -0.4, 0.9})), {1, 0.5f, 3}};
  leaf.trs = {{-0.5f, 0, 2}, to_float(axis_angle(1, 0, 0, -1.1)), {0.75f, 0.75f, 1.25f}};
  Node& fixed = model.nodes[3];
  fixed.parent = 0;
  fixed.has_matrix = true;
  fixed.matrix = to_matrix({{4, 5, 6}, to_float(axis_angle(0, 0, 1, 0.4)), {1, 1, 1}});
  fixed.trs.translation = {100, 100, 100};  // ignored: the matrix wins
  return model;
}

TEST(Pose, WorldMatricesThroughThreeLevelsMatchDoubleReference) {
  const Model model = hierarchy();
  const Pose pose = rest_pose(model);
  ASSERT_EQ(pose.world.size(), 4u);
  const Dm root = ref_trs(model.nodes[1].trs);
  const Dm middle = dmul(root, ref_trs(model.nodes[2].trs));
  const Dm leaf = dmul(middle, ref_trs(model.nodes[0].trs));
  const Dm fixed = dmul(leaf, dm(model.nodes[3].matrix));
  // Entries up to about 20; three float products each add a few ulps.
  expect_matrix_near(pose.world[1], root, 2e-6, "root");
  expect_matrix_near(pose.world[2], middle, 4e-6, "middle");
  expect_matrix_near(pose.world[0], leaf, 1e-5, "leaf");
  expect_matrix_near(pose.world[3], fixed, 2e-5, "matrix node");
}

TEST(Pose, ParentCyclesAndBadParentsDoNotHang) {
  Model model;
  model.nodes.resize(3);
  model.nodes[0].parent = 1;
  model.nodes[1].parent = 0;
  model.nodes[2].parent = 99;
  for (Node& n : model.nodes) n.trs.translation = {1, 0, 0};
  const Pose pose = rest_pose(model);
  ASSERT_EQ(pose.world.size(), 3u);
  for (const Mat4f& m : pose.world) EXPECT_TRUE(std::isfinite(m.m[3][0]));
  EXPECT_EQ(pose.world[2].m[3][0], 1.0f);  // a parent out of range: a root
}

TEST(Pose, AnimateOverwritesOnlyTheChannelsTargets) {
  Model model = hierarchy();
  Animation anim;
  anim.samplers.push_back(make_sampler({0, 1}, {0, 0, 0, 10, 20, 30}, 3, Interpolation::kLinear));
  anim.samplers.push_back(make_sampler({0, 1}, {1, 1, 1, 3, 3, 3}, 3, Interpolation::kLinear));
  anim.channels.push_back({.sampler = 0, .node = 2, .path = AnimPath::kTranslation});
  anim.channels.push_back({.sampler = 1, .node = 3, .path = AnimPath::kScale});  // a matrix node: ignored
  anim.channels.push_back({.sampler = 5, .node = 0, .path = AnimPath::kScale});  // bad sampler: skipped
  anim.channels.push_back({.sampler = 1, .node = 40, .path = AnimPath::kScale});  // bad node: skipped
  anim.channels.push_back({.sampler = 0, .node = 0, .path = AnimPath::kRotation});  // 3 floats for a rotation: skipped
  model.animations.push_back(anim);

  Pose pose = rest_pose(model);
  const Trs custom{{7, 8, 9}, {}, {1, 1, 1}};
  pose.local[1] = custom;  // an application's own change to a node the animation leaves alone
  animate(model, 0, 0.5f, &pose);
  EXPECT_EQ(pose.local[2].translation.x, 5.0f);
  EXPECT_EQ(pose.local[2].translation.y, 10.0f);
  EXPECT_EQ(pose.local[2].translation.z, 15.0f);
  // Node 2's rotation and scale stay its own.
  EXPECT_TRUE(same_bits(pose.local[2].rotation, model.nodes[2].trs.rotation));
  EXPECT_EQ(pose.local[2].scale.z, 3.0f);
  EXPECT_EQ(pose.local[1].translation.x, 7.0f);
  EXPECT_TRUE(same_bits(pose.local[0].rotation, model.nodes[0].trs.rotation));
  EXPECT_EQ(pose.local[0].scale.x, 0.75f);
  EXPECT_EQ(pose.local[3].scale.x, 1.0f);
  // The world matrices follow the new locals.
  const Dm root = ref_trs(custom);
  Trs middle = model.nodes[2].trs;
  middle.translation = {5, 10, 15};
  expect_matrix_near(pose.world[2], dmul(root, ref_trs(middle)), 1e-5, "animated middle");
  expect_matrix_near(pose.world[3],
                     dmul(dmul(dmul(root, ref_trs(middle)), ref_trs(model.nodes[0].trs)), dm(model.nodes[3].matrix)),
                     4e-5, "matrix node under it");
  // An animation index out of range changes nothing but still updates world.
  Pose before = pose;
  animate(model, 3, 0.5f, &pose);
  EXPECT_EQ(pose.local[2].translation.x, before.local[2].translation.x);
}

TEST(Pose, WeightsChannel) {
  Model model;
  Mesh mesh;
  mesh.primitives.resize(1);
  mesh.primitives[0].targets.resize(2);
  mesh.weights = {0.5f, 0.25f};
  model.meshes.push_back(mesh);
  model.nodes.resize(2);
  model.nodes[0].mesh = 0;
  model.nodes[1].mesh = 0;
  model.nodes[1].has_matrix = true;  // weights of a matrix node animate all the same
  Animation anim;
  anim.samplers.push_back(make_sampler({0, 1, 2}, {0, 0, 1, 0.5f, 0, 1}, 2, Interpolation::kLinear));
  anim.samplers.push_back(make_sampler({0, 1}, {1, 1, 1, 3, 3, 3}, 3, Interpolation::kStep));
  anim.channels.push_back({.sampler = 0, .node = 0, .path = AnimPath::kWeights});
  anim.channels.push_back({.sampler = 0, .node = 1, .path = AnimPath::kWeights});
  model.animations.push_back(anim);
  Pose pose = rest_pose(model);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.5f, 0.25f}));
  animate(model, 0, 0.25f, &pose);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.25f, 0.125f}));
  EXPECT_EQ(pose.weights[1], (std::vector<float>{0.25f, 0.125f}));
  animate(model, 0, 1.5f, &pose);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{0.5f, 0.75f}));
  // A sampler with more components than the node has weights fills what there is.
  model.animations[0].channels = {{.sampler = 1, .node = 0, .path = AnimPath::kWeights}};
  animate(model, 0, 5.0f, &pose);
  EXPECT_EQ(pose.weights[0], (std::vector<float>{3, 3}));
}

TEST(Pose, AnimateOnAPoseOfTheWrongSizeStartsFromRest) {
  const Model model = hierarchy();
  Pose pose;
  animate(model, 0, 0.0f, &pose);
  ASSERT_EQ(pose.local.size(), 4u);
  ASSERT_EQ(pose.world.size(), 4u);
  expect_matrix_near(pose.world[1], ref_trs(model.nodes[1].trs), 2e-6, "root");
}

// ---- skinning -----------------------------------------------------------------

// A 3-joint chain stored out of order (joint 0 is node 2, joint 1 node 0,
// joint 2 node 1) under an unjointed root (node 3), a skinned mesh on node 4
// whose own transform glTF ignores, and a rotation animation on joints 0
// and 1.
struct SkinnedChain {
  Model model;
  std::vector<Dq> k0, k1;  // joint 0's and joint 1's rotation keys
  std::vector<float> times = {0, 1, 2.5f};
};

SkinnedChain skinned_chain() {
  SkinnedChain c;
  Model& m = c.model;
  m.nodes.resize(5);
  Node& base = m.nodes[3];
  Node& j0 = m.nodes[2];
  Node& j1 = m.nodes[0];
  Node& j2 = m.nodes[1];
  base.children = {2};
  base.trs = {{0, -1, 0}, to_float(axis_angle(0, 1, 0, 0.3)), {1, 1, 1}};
  j0.parent = 3;
  j0.children = {0};
  j1.parent = 2;
  j1.children = {1};
  j2.parent = 0;
  j1.trs.translation = {0, 1, 0};
  j2.trs.translation = {0, 1.25f, 0};
  j2.trs.scale = {1.5f, 1.5f, 1.5f};
  Node& body = m.nodes[4];
  body.mesh = 0;
  body.skin = 0;
  body.trs.translation = {50, 50, 50};  // must not move the skinned vertices

  Skin skin;
  skin.joints = {2, 0, 1};
  // Inverse bind matrices: the inverses of the joints' rest world matrices.
  const Dm w3 = ref_trs(base.trs);
  const Dm w0 = dmul(w3, ref_trs(j0.trs));
  const Dm w1 = dmul(w0, ref_trs(j1.trs));
  const Dm w2 = dmul(w1, ref_trs(j2.trs));
  for (const Dm& w : {w0, w1, w2}) skin.inverse_bind.push_back(to_float(dinvert_affine(w)));
  m.skins.push_back(skin);

  Mesh mesh;
  Primitive prim;
  prim.positions = {{0.1f, 0.2f, 0}, {0.3f, 1.1f, -0.2f}, {-0.2f, 1.9f, 0.4f}, {0, 2.6f, 0.1f}, {0.5f, 0.5f, 0.5f}};
  prim.vertex_count = uint32_t(prim.positions.size());
  prim.joints = {{{0, 1, 0, 0}, {0, 1, 2, 0}, {1, 2, 0, 0}, {2, 1, 0, 0}, {0, 1, 2, 0}}};
  prim.weights = {
      {{1, 0, 0, 0}, {0.5f, 0.3f, 0.2f, 0}, {0.6f, 0.4f, 0, 0}, {0.9f, 0.1f, 0, 0}, {0.25f, 0.25f, 0.25f, 0.25f}}};
  mesh.primitives.push_back(prim);
  m.meshes.push_back(mesh);
  m.scenes.push_back({.name = "chain", .nodes = {3, 4}});

  c.k0 = {axis_angle(0, 0, 1, 0), axis_angle(0, 0, 1, 0.8), axis_angle(0, 0, 1, -0.4)};
  c.k1 = {axis_angle(1, 0, 0, 0.2), axis_angle(1, 0, 0, 1.3), axis_angle(0.6, 0, 0.8, 0.5)};
  Animation anim;
  for (const auto* keys : {&c.k0, &c.k1}) {
    std::vector<float> out;
    for (const Dq& q : *keys) out.insert(out.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
    anim.samplers.push_back(make_sampler(c.times, out, 4, Interpolation::kLinear));
  }
  anim.channels.push_back({.sampler = 0, .node = 2, .path = AnimPath::kRotation});
  anim.channels.push_back({.sampler = 1, .node = 0, .path = AnimPath::kRotation});
  m.animations.push_back(anim);
  return c;
}

// The skinned chain's joint matrices at t, all in double from the keys.
std::vector<Dm> reference_joints(const SkinnedChain& c, double t) {
  auto key_rotation = [&](const std::vector<Dq>& keys) {
    const size_t k = t < c.times[1] ? 0 : 1;
    const double u = (t - c.times[k]) / (double(c.times[k + 1]) - c.times[k]);
    return ref_slerp(dq(to_float(keys[k])), dq(to_float(keys[k + 1])), u);
  };
  const Model& m = c.model;
  Trs j0 = m.nodes[2].trs, j1 = m.nodes[0].trs;
  const Dm w3 = ref_trs(m.nodes[3].trs);
  auto trs_with = [](const Trs& trs, Dq q) {
    return ref_trs({trs.translation.x, trs.translation.y, trs.translation.z}, q,
                   {trs.scale.x, trs.scale.y, trs.scale.z});
  };
  const Dm w0 = dmul(w3, trs_with(j0, key_rotation(c.k0)));
  const Dm w1 = dmul(w0, trs_with(j1, key_rotation(c.k1)));
  const Dm w2 = dmul(w1, ref_trs(m.nodes[1].trs));
  std::vector<Dm> out;
  const Dm worlds[3] = {w0, w1, w2};
  for (int i = 0; i < 3; ++i) out.push_back(dmul(worlds[i], dm(m.skins[0].inverse_bind[size_t(i)])));
  return out;
}

std::vector<Dv> reference_skinned(const Primitive& prim, const std::vector<Dm>& joints) {
  std::vector<Dv> out;
  for (size_t v = 0; v < prim.positions.size(); ++v) {
    const Dv p{prim.positions[v].x, prim.positions[v].y, prim.positions[v].z};
    const float w[4] = {prim.weights[0][v].x, prim.weights[0][v].y, prim.weights[0][v].z, prim.weights[0][v].w};
    Dv q;
    for (int k = 0; k < 4; ++k) {
      const Dv r = dapply(joints[prim.joints[0][v][size_t(k)]], p);
      q = {q.x + w[k] * r.x, q.y + w[k] * r.y, q.z + w[k] * r.z};
    }
    out.push_back(q);
  }
  return out;
}

// Joint matrices within 2e-6 of the double reference (entries below about
// 3, a handful of float roundings through three levels), skinned positions
// within 5e-6 (coordinates below 4; the four weighted products add a few
// float roundings more).
TEST(Skinning, JointMatricesAndSkinnedVerticesMatchDoubleReference) {
  const SkinnedChain c = skinned_chain();
  const Primitive& prim = c.model.meshes[0].primitives[0];
  for (float t : {0.0f, 0.4f, 1.0f, 1.7f, 2.5f, 4.0f}) {
    SCOPED_TRACE(testing::Message() << "t " << t);
    Pose pose = rest_pose(c.model);
    animate(c.model, 0, t, &pose);
    const std::vector<Mat4f> joints = joint_matrices(c.model, 0, pose);
    ASSERT_EQ(joints.size(), 3u);
    const std::vector<Dm> want = reference_joints(c, std::min(double(t), 2.5));
    for (size_t i = 0; i < 3; ++i) expect_matrix_near(joints[i], want[i], 2e-6, "joint");

    const std::vector<Dv> want_pos = reference_skinned(prim, want);
    for (size_t v = 0; v < prim.positions.size(); ++v) {
      const Vec4f p{prim.positions[v].x, prim.positions[v].y, prim.positions[v].z, 1};
      const float w[4] = {prim.weights[0][v].x, prim.weights[0][v].y, prim.weights[0][v].z, prim.weights[0][v].w};
      Vec4f q{0, 0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const Vec4f r = joints[prim.joints[0][v][size_t(k)]] * p;
        q = {q.x + w[k] * r.x, q.y + w[k] * r.y, q.z + w[k] * r.z, 0};
      }
      EXPECT_NEAR(q.x, want_pos[v].x, 5e-6) << "vertex " << v;
      EXPECT_NEAR(q.y, want_pos[v].y, 5e-6) << "vertex " << v;
      EXPECT_NEAR(q.z, want_pos[v].z, 5e-6) << "vertex " << v;
    }
  }
  // At rest the joint matrices are the identity: the bind pose.
  const Pose rest = rest_pose(c.model);
  for (const Mat4f& j : joint_matrices(c.model, 0, rest)) expect_matrix_near(j, Dm{}, 1e-6, "rest joint");
  EXPECT_TRUE(joint_matrices(c.model, 1, rest).empty());
}

TEST(Skinning, SkinWithJointsOutOfRangeOrNoInverseBinds) {
  SkinnedChain c = skinned_chain();
  c.model.skins[0].joints.push_back(1000);
  c.model.skins[0].inverse_bind.resize(2);
  const Pose pose = rest_pose(c.model);
  const std::vector<Mat4f> joints = joint_matrices(c.model, 0, pose);
  ASSERT_EQ(joints.size(), 4u);
  expect_matrix_near(joints[2], dm(pose.world[1]), 0, "no inverse bind: the world matrix");
  expect_matrix_near(joints[3], Dm{}, 0, "a joint outside the model: identity");
}

// ---- bounds -------------------------------------------------------------------

TEST(Bounds, SkinnedMeshAtAPoseMatchesTheReferenceSkinning) {
  const SkinnedChain c = skinned_chain();
  Pose pose = rest_pose(c.model);
  animate(c.model, 0, 1.7f, &pose);
  const std::vector<Dv> want = reference_skinned(c.model.meshes[0].primitives[0], reference_joints(c, 1.7));
  Dv lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (const Dv& p : want) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  Vec3f mn, mx;
  ASSERT_TRUE(scene_bounds(c.model, 0, pose, &mn, &mx));
  EXPECT_NEAR(mn.x, lo.x, 5e-6);
  EXPECT_NEAR(mn.y, lo.y, 5e-6);
  EXPECT_NEAR(mn.z, lo.z, 5e-6);
  EXPECT_NEAR(mx.x, hi.x, 5e-6);
  EXPECT_NEAR(mx.y, hi.y, 5e-6);
  EXPECT_NEAR(mx.z, hi.z, 5e-6);
}

TEST(Bounds, StaticAndMorphedMeshes) {
  Model model;
  Mesh mesh;
  Primitive prim;
  prim.positions = {{-1, -1, -1}, {1, 1, 1}, {0, 0, 0}};
  prim.vertex_count = 3;
  prim.targets.resize(2);
  prim.targets[0].positions = {{0, 0, 0}, {2, 0, 0}, {0, 0, 0}};  // moves vertex 1 along x
  prim.targets[1].positions = {{0, 0, 0}, {0, 0, 0}, {0, -8, 0}};  // moves vertex 2 down
  mesh.primitives.push_back(prim);
  mesh.weights = {0.5f, 0.25f};
  model.meshes.push_back(mesh);
  model.nodes.resize(2);
  model.nodes[0].children = {1};
  model.nodes[0].trs.translation = {10, 0, 0};
  model.nodes[1].parent = 0;
  model.nodes[1].mesh = 0;
  model.nodes[1].trs.scale = {2, 2, 2};
  model.scenes.push_back({.name = "s", .nodes = {0}});
  model.scenes.push_back({.name = "empty", .nodes = {}});
  const Pose pose = rest_pose(model);
  Vec3f mn, mx;
  ASSERT_TRUE(scene_bounds(model, 0, pose, &mn, &mx));
  // Vertex 1 at (1 + 0.5*2) * 2 + 10 = 14 in x; vertex 2 at -8*0.25*2 = -4 in y.
  EXPECT_FLOAT_EQ(mn.x, 8);
  EXPECT_FLOAT_EQ(mx.x, 14);
  EXPECT_FLOAT_EQ(mn.y, -4);
  EXPECT_FLOAT_EQ(mx.y, 2);
  EXPECT_FLOAT_EQ(mn.z, -2);
  EXPECT_FLOAT_EQ(mx.z, 2);
  // A scene with no geometry, and one that does not exist.
  EXPECT_FALSE(scene_bounds(model, 1, pose, &mn, &mx));
  EXPECT_FALSE(scene_bounds(model, 2, pose, &mn, &mx));
  Model none;
  none.nodes.resize(1);
  none.scenes.push_back({.name = "n", .nodes = {0, 5}});
  EXPECT_FALSE(scene_bounds(none, 0, rest_pose(none), &mn, &mx));
}

// ---- a real file ----------------------------------------------------------------

// The glTF sample AnimatedCube: one LINEAR rotation channel on node 0, keys
// at 0, 1 and 2 s: the identity, a half turn about y and a full turn
// (written as (0, 1, 0, -4.37e-8) and (0, -8.74e-8, 0, -1)).
TEST(RealFile, AnimatedCubeRotatesAsItsKeysSay) {
  Result<Model> loaded = load_gltf(TESSERA_TEST_ASSETS_DIR "/gltf/AnimatedCube/glTF/AnimatedCube.gltf");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const Model& model = loaded.value();
  ASSERT_EQ(model.animations.size(), 1u);
  ASSERT_FALSE(model.nodes.empty());
  const Animation& anim = model.animations[0];
  ASSERT_EQ(anim.channels.size(), 1u);
  EXPECT_EQ(anim.channels[0].path, AnimPath::kRotation);
  EXPECT_EQ(anim.channels[0].node, 0u);
  const AnimationSampler& s = anim.samplers.at(anim.channels[0].sampler);

  Pose pose = rest_pose(model);
  animate(model, 0, 1.0f, &pose);
  const Quat half_turn = pose.local[0].rotation;
  EXPECT_TRUE(same_bits(half_turn, Quat{0.0f, 1.0f, 0.0f, -4.371138828673793e-08f}));
  // The half turn about y flips x and z.
  EXPECT_NEAR(pose.world[0].m[0][0], -1.0f, 1e-6);
  EXPECT_NEAR(pose.world[0].m[2][2], -1.0f, 1e-6);

  // Halfway to it: dot(key 0, key 1) = -4.4e-8 < 0, so the shorter arc runs
  // to -key 1, a quarter turn the negative way.
  animate(model, 0, 0.5f, &pose);
  const Quat quarter = pose.local[0].rotation;
  EXPECT_FALSE(same_bits(quarter, half_turn));
  auto key = [&](size_t k) {
    return Dq{s.output.at(4 * k), s.output.at(4 * k + 1), s.output.at(4 * k + 2), s.output.at(4 * k + 3)};
  };
  expect_quat_near(quarter, ref_slerp(key(0), key(1), 0.5), kSlerpTol);
  expect_quat_near(quarter, axis_angle(0, 1, 0, -kPi / 2), kSlerpTol);
  // After the last key, the last key.
  animate(model, 0, 7.0f, &pose);
  EXPECT_TRUE(same_bits(pose.local[0].rotation, Quat{0.0f, -8.742277657347586e-08f, 0.0f, -1.0f}));

  // The unit cube's bounds at the quarter turn: rotated 90 degrees about y, still +-1.
  animate(model, 0, 0.5f, &pose);
  Vec3f mn, mx;
  ASSERT_TRUE(scene_bounds(model, uint32_t(model.default_scene), pose, &mn, &mx));
  EXPECT_NEAR(mn.x, -1.0f, 2e-6);
  EXPECT_NEAR(mx.y, 1.0f, 2e-6);
  EXPECT_NEAR(mx.z, 1.0f, 2e-6);
}

}  // namespace
}  // namespace tessera::scene
