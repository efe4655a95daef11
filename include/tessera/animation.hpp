// Posing a scene::Model at a moment: sampling its animation channels
// (LINEAR, with quaternions by slerp; STEP; CUBICSPLINE), composing each
// node's local transform into world matrices, and the joint matrices and
// morph weights the vertex stage skins and morphs with. Scalar host code on
// a few hundred nodes; the per-vertex work runs in the vertex shader.
// Every transcendental used is the project's own (math.hpp), so a pose is
// the same bits on every machine.
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/math.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {

// Quaternion helpers (x, y, z, w).
Quat normalize(Quat q);
// Spherical linear interpolation along the shorter arc (q1 negated when
// dot(q0, q1) < 0), falling back to normalized lerp when the two are
// nearly equal; t in [0, 1].
Quat slerp(Quat q0, Quat q1, float t);
Mat4f to_matrix(const Trs& trs);  // T * R * S
// Reproducible inverse trigonometry on the project's own polynomials.
double acos(double x);   // x clamped to [-1, 1]
double atan2(double y, double x);

// The value of one sampler at time t (seconds), `components` floats into
// out: before the first key the first value, after the last the last
// (glTF's clamping); rotations (components 4 on a rotation channel)
// normalized after LINEAR (slerp) and CUBICSPLINE (Hermite, then normalize).
// `rotation` selects slerp for LINEAR.
void sample(const AnimationSampler& sampler, float t, bool rotation, float* out);

// A model's nodes at one moment.
struct Pose {
  std::vector<Trs> local;              // per node (a matrix node keeps its matrix)
  std::vector<Mat4f> world;            // per node: parent's world * local
  std::vector<std::vector<float>> weights;  // per node: morph weights (node's, else its mesh's)
};

// The model at rest: every node's own TRS or matrix, default weights,
// world matrices computed.
Pose rest_pose(const Model& model);
// Applies animation `index` at time t (its channels overwrite the rest
// values they target) and recomputes the world matrices.
void animate(const Model& model, uint32_t index, float t, Pose* pose);
// Recomputes world from local (parents before children; the loader
// guarantees the hierarchy is a forest).
void update_world(const Model& model, Pose* pose);

// Joint matrices of skin `skin` in pose: world(joint_i) * inverse_bind_i,
// which take a skinned vertex straight to world space (glTF ignores the
// mesh node's own transform for skinned meshes).
std::vector<Mat4f> joint_matrices(const Model& model, uint32_t skin, const Pose& pose);

// World-space bounds of every mesh in scene `scene` at pose, skinned
// meshes by their joints' movement of the vertices (exact: the skinning
// itself, in scalar code, only for bounds); false when the scene has no
// geometry.
bool scene_bounds(const Model& model, uint32_t scene, const Pose& pose, Vec3f* min, Vec3f* max);

}  // namespace tessera::scene
