// The built-in scene shaders and what they share: one vertex layout, one
// uniforms struct and one set of texture slots, so that SceneRenderer can
// draw any primitive with any shading model. Each shading model is a
// shader of its own, written on the public shader API:
//   Flat     (flat_gouraud_shaders.cpp)  one colour per triangle, lit with the face normal
//   Gouraud  (flat_gouraud_shaders.cpp)  lit per vertex, the colour interpolated
//   Phong    (phong_shader.cpp)          Blinn-Phong per pixel, with light, bump, specular and AO maps
//   Pbr      (pbr_shader.cpp)            glTF 2.0 metallic-roughness with every map, image-based
//                                        light and shadow maps; also the unlit path and the depth-only
//                                        pass of shadow maps
//   Sky      (sky_shader.cpp)            the environment as the background
// Skinning and morph targets (scene_vertex.inl) run in every one's vertex
// stage.
#pragma once

#include <cstdint>

#include "tessera/math.hpp"
#include "tessera/program.hpp"

namespace tessera::scene::detail {

inline constexpr uint32_t kMaxShaderMorphTargets = 64;  // LoadLimits::max_morph_targets
inline constexpr uint32_t kMaxShadowMaps = 7;

// The vertex layout every scene draw uses: one interleaved buffer of these
// (missing attributes filled with their defaults), so that one pipeline
// layout serves every primitive. vertex_id is the vertex's index as a
// float, which the morph targets are gathered by (exact below 2^24).
struct SceneVertex {
  float position[3];
  float normal[3];
  float tangent[4];  // xyz, w the bitangent's sign; zero without a normal map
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

// Texture slots (DrawDesc::textures[i]); a material's maps each have their
// own, and slots without a map hold a 1 x 1 white texture.
inline constexpr uint32_t kSlotBase = 0;          // sRGB base colour, alpha in A
inline constexpr uint32_t kSlotEmissive = 1;      // sRGB
inline constexpr uint32_t kSlotMetalRough = 2;    // linear: G roughness, B metallic
inline constexpr uint32_t kSlotNormal = 3;        // linear: a tangent-space normal map, or a height map (R)
inline constexpr uint32_t kSlotOcclusion = 4;     // linear: R
inline constexpr uint32_t kSlotLightMap = 5;      // sRGB light map, on its own UV set
inline constexpr uint32_t kSlotSpecular = 6;      // sRGB specular colour (Blinn-Phong)
inline constexpr uint32_t kSlotEnvironment = 7;   // RGBA16F octahedral radiance, one level per roughness
inline constexpr uint32_t kSlotBrdfLut = 8;       // RGBA16F split-sum scale (R) and bias (G)
inline constexpr uint32_t kSlotShadow0 = 9;       // D32F shadow maps, kMaxShadowMaps of them
inline constexpr uint32_t kMaterialMaps = 7;      // slots 0..6 have a texture transform

// Uniform flags.
inline constexpr uint32_t kFlagUnlit = 1u << 0;          // base colour only
inline constexpr uint32_t kFlagBaseTexture = 1u << 1;
inline constexpr uint32_t kFlagEmissiveTexture = 1u << 2;
inline constexpr uint32_t kFlagMetalRoughTexture = 1u << 3;
inline constexpr uint32_t kFlagNormalTexture = 1u << 4;  // slot 3 is a normal map (needs tangents)
inline constexpr uint32_t kFlagBumpTexture = 1u << 5;    // slot 3 is a height map
inline constexpr uint32_t kFlagOcclusionTexture = 1u << 6;
inline constexpr uint32_t kFlagLightMap = 1u << 7;
inline constexpr uint32_t kFlagSpecularTexture = 1u << 8;
inline constexpr uint32_t kFlagSkinned = 1u << 9;        // joints0 / weights0
inline constexpr uint32_t kFlagSkinned8 = 1u << 10;      // and joints1 / weights1
inline constexpr uint32_t kFlagFlatNormals = 1u << 11;   // no normals: the face's, from derivatives
inline constexpr uint32_t kFlagOpaque = 1u << 12;        // alpha written as 1
inline constexpr uint32_t kFlagMask = 1u << 13;          // discarded below alpha_cutoff, then opaque
inline constexpr uint32_t kFlagEnvironment = 1u << 14;   // image-based light from slots 7 and 8
inline constexpr uint32_t kFlagDepthOnly = 1u << 15;     // a shadow-map pass: only MASK's discard
inline constexpr uint32_t kFlagSpecularFromMetal = 1u << 16;  // Blinn-Phong's ks from base and metallic
inline constexpr uint32_t kFlagConstantColor = 1u << 17;  // vertex colours ignored: the wireframe's one colour

// A punctual light (KHR_lights_punctual), in world space.
struct SceneLight {
  Vec4f position;     // w = 0: the direction towards the light; w = 1: a point
  Vec4f color;        // rgb: colour times intensity; w: range (0: infinite)
  Vec4f spot;         // xyz: the direction the spot points; w: cone scale (0: no cone)
  // x: cone offset (KHR_lights_punctual's lightAngleScale / Offset);
  // y: the shadow map's slot past kSlotShadow0, or -1 for none;
  // z: normal offset in world units (the receiver moves along its normal
  // before the lookup, against acne on slopes); w: one shadow-map texel in
  // texture coordinates (the PCF taps' spacing).
  Vec4f params{0, -1, 0, 0};
  Mat4f shadow;  // world to shadow-map (u, v, depth), perspective for spots
};

struct SceneUniforms {
  Mat4f view_proj;
  Mat4f model;          // identity for skinned draws (joints carry the node)
  Mat4f normal_matrix;  // inverse transpose of model's upper 3 x 3
  Vec4f eye;
  Vec4f base_color_factor{1, 1, 1, 1};
  Vec4f emissive;  // rgb: factor times strength
  // x metallic, y roughness, z normal scale (normal map) or bump height
  // (height map, in UV units), w occlusion strength.
  Vec4f material{1, 1, 1, 1};
  Vec4f specular{0, 0, 0, 32};  // Blinn-Phong: rgb ks, w the exponent
  Vec4f ambient;   // rgb: constant ambient radiance without an environment; w: light-map scale
  // KHR_texture_transform of each material map (slots 0..6) as two rows of
  // a 2 x 3 affine matrix: u' = r0 . (u, v, 1), v' = r1 . (u, v, 1); r0.w
  // is the UV set (0 or 1).
  Vec4f uv_row0[kMaterialMaps] = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0},
                                  {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  Vec4f uv_row1[kMaterialMaps] = {{0, 1, 0, 0}, {0, 1, 0, 0}, {0, 1, 0, 0}, {0, 1, 0, 0},
                                  {0, 1, 0, 0}, {0, 1, 0, 0}, {0, 1, 0, 0}};
  // The environment's diffuse light: order-2 spherical harmonics of E / pi
  // (environment.hpp's basis), times the environment's intensity.
  Vec4f irradiance_sh[9] = {};
  uint32_t flags = 0;
  uint32_t light_count = 0;
  uint32_t joint_count = 0;
  uint32_t morph_count = 0;
  float alpha_cutoff = 0.5f;
  float env_max_lod = 0;      // the environment's last level (roughness 1)
  float env_intensity = 1.0f; // scales the specular environment
  float pad_ = 0;
  // Read by address while the pass runs, as a GPU shader reads a storage
  // buffer through its device address: the caller keeps them alive until
  // end_pass. lights: light_count of them. joints: joint_count
  // column-major matrices. morph_targets[k]: per vertex (position delta
  // xyz, normal delta xyz, tangent delta xyz) of an active target,
  // morph_weights[k] its weight.
  const SceneLight* lights = nullptr;
  const Mat4f* joints = nullptr;
  const float* morph_targets[kMaxShaderMorphTargets] = {};
  float morph_weights[kMaxShaderMorphTargets] = {};
};
inline constexpr uint32_t kMorphFloats = 9;  // per vertex and target

// The environment as the background (sky_shader.cpp): a full-screen
// triangle (attribute: its NDC corner) at the far plane.
struct SkyUniforms {
  Mat4f inv_view_proj;
  Vec4f eye;
  float lod = 0.75f;    // the environment level shown (0: the sharpest; a little blur hides its texels)
  float intensity = 1;  // the environment's intensity
  // 1: the built-in sky, evaluated per pixel in closed form from the terms
  // below (sky_model.hpp's SkyModel, in float), not read from the map. The
  // map's texels (about 1.4 degrees at the horizon) blur the horizon's
  // 2-degree blend into the ground, and bilinear filtering cannot follow
  // the octahedral parametrisation's creases (the meridians x = 0 and
  // z = 0, where |x| and |z| change sign): across a crease it leaves a
  // ridge a texel wide, brightest where the sky's gradient is steep.
  uint32_t analytic = 0;
  float haze = 0;
  Vec4f sun;  // xyz: the unit direction towards the sun
  Vec4f zenith, horizon, band, glow_wide, glow_tight, ground;  // rgb
};

Program Sky_program();
Program Flat_program();
Program Gouraud_program();
Program Phong_program();
Program Pbr_program();

}  // namespace tessera::scene::detail
