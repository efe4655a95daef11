// The shader of loaded scenes (scene_shader.cpp) and its uniforms: one
// program for every glTF and OBJ primitive, with skinning and morph targets
// in the vertex stage and the base-colour shading that issue 6 asks for
// (unlit, or a simple Lambert under the file's or a default light set).
#pragma once

#include <cstdint>

#include "tessera/math.hpp"
#include "tessera/program.hpp"

namespace tessera::scene::detail {

inline constexpr uint32_t kMaxSceneLights = 8;
inline constexpr uint32_t kMaxShaderMorphTargets = 64;  // LoadLimits::max_morph_targets

// The vertex layout every scene draw uses: one interleaved buffer of these
// (missing attributes filled with their defaults), so that one pipeline
// layout serves every primitive. vertex_id is the vertex's index as a
// float, which the morph targets are gathered by (exact below 2^24).
struct SceneVertex {
  float position[3];
  float normal[3];
  float uv0[2];
  float uv1[2];
  float color[4];
  float joints0[4];
  float weights0[4];
  float joints1[4];
  float weights1[4];
  float vertex_id;
};
inline constexpr uint32_t kSceneVertexFloats = sizeof(SceneVertex) / 4;

// Uniform flags.
inline constexpr uint32_t kFlagUnlit = 1;           // base colour only
inline constexpr uint32_t kFlagBaseTexture = 2;     // texture 0 is the base colour
inline constexpr uint32_t kFlagBaseUv1 = 4;         // ... read with TEXCOORD_1
inline constexpr uint32_t kFlagEmissiveTexture = 8; // texture 1 is the emissive map
inline constexpr uint32_t kFlagEmissiveUv1 = 16;
inline constexpr uint32_t kFlagSkinned = 32;        // joints0 / weights0
inline constexpr uint32_t kFlagSkinned8 = 64;       // and joints1 / weights1
inline constexpr uint32_t kFlagFlatNormals = 128;   // no normals: the face's, from derivatives
inline constexpr uint32_t kFlagOpaque = 256;        // alpha written as 1
inline constexpr uint32_t kFlagMask = 512;          // discarded below alpha_cutoff, then opaque

struct SceneLight {
  Vec4f position;   // w = 0: a direction towards the light; w = 1: a point
  Vec4f color;      // rgb: colour times intensity; w: range (0: infinite)
  Vec4f spot;       // xyz: the spot's direction (where it points); w: cone scale (0: no cone)
  Vec4f spot_offset;  // x: cone offset (KHR_lights_punctual's lightAngleScale / Offset)
};

struct SceneUniforms {
  Mat4f view_proj;
  Mat4f model;          // identity for skinned draws (joints carry the node)
  Mat4f normal_matrix;  // inverse transpose of model's upper 3 x 3
  Vec4f eye;
  Vec4f base_color_factor;
  // KHR_texture_transform of the base colour and emissive textures as two
  // rows of a 2 x 3 affine matrix each: u' = r0 . (u, v, 1), v' = r1 . (u, v, 1).
  Vec4f base_uv_row0{1, 0, 0, 0}, base_uv_row1{0, 1, 0, 0};
  Vec4f emissive_uv_row0{1, 0, 0, 0}, emissive_uv_row1{0, 1, 0, 0};
  Vec4f emissive;  // rgb: factor times strength
  Vec4f ambient;
  uint32_t flags = 0;
  uint32_t light_count = 0;
  uint32_t joint_count = 0;
  uint32_t morph_count = 0;
  float alpha_cutoff = 0.5f;
  float pad_[3] = {};
  SceneLight lights[kMaxSceneLights];
  // Read by address while the pass runs, as a GPU shader reads a storage
  // buffer through its device address: the caller keeps them alive until
  // end_pass. joints: joint_count column-major matrices. morph_targets[k]:
  // per vertex (position delta xyz, normal delta xyz) of an active target,
  // morph_weights[k] its weight.
  const Mat4f* joints = nullptr;
  const float* morph_targets[kMaxShaderMorphTargets] = {};
  float morph_weights[kMaxShaderMorphTargets] = {};
};

Program Scene_program();

}  // namespace tessera::scene::detail
