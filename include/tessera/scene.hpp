// Scenes as files give them: glTF 2.0 (.gltf, .glb) and OBJ with MTL,
// loaded into one CPU-side model (src/scene). A Model holds everything the
// file says, decoded and validated: the node hierarchy, meshes as plain
// arrays of floats, materials, decoded images, samplers mapped to
// SamplerDesc, skins, animations, cameras and lights. Nothing here touches a
// Device; SceneRenderer (scene_render.hpp) makes GPU-side resources from a
// Model, and animation.hpp poses it at a time.
//
// Loading never trusts the file: every index, count, offset and length is
// checked before it is used, and a file that breaks the format is an Error
// (kMalformed, kIo or kUnsupported) whose message names the file and the
// problem; nothing is left half loaded.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/image.hpp"
#include "tessera/math.hpp"
#include "tessera/result.hpp"
#include "tessera/types.hpp"

namespace tessera::scene {

// A rotation as a unit quaternion (x, y, z, w), glTF's order.
struct Quat {
  float x = 0, y = 0, z = 0, w = 1;
};

// A node's local transform: a matrix, or translation, rotation and scale
// (M = T * R * S), as glTF gives either.
struct Trs {
  Vec3f translation{0, 0, 0};
  Quat rotation{};
  Vec3f scale{1, 1, 1};
};

struct Node {
  std::string name;
  int32_t parent = -1;  // -1: a root
  std::vector<uint32_t> children;
  bool has_matrix = false;  // matrix given instead of TRS (never animated)
  Mat4f matrix{};
  Trs trs{};
  int32_t mesh = -1;
  int32_t skin = -1;
  int32_t camera = -1;
  int32_t light = -1;  // KHR_lights_punctual
  std::vector<float> weights;  // morph weights; empty: the mesh's
};

// A texture a material uses: which texture, which UV set, and
// KHR_texture_transform (uv' = offset + R(rotation) * (scale * uv)).
struct TextureUse {
  int32_t texture = -1;  // -1: none
  uint32_t texcoord = 0;
  float scale = 1.0f;  // normalTexture.scale or occlusionTexture.strength; 1 otherwise
  bool has_transform = false;
  Vec2f offset{0, 0};
  float rotation = 0.0f;  // radians, counter-clockwise in UV space
  Vec2f uv_scale{1, 1};
  bool valid() const { return texture >= 0; }
};

enum class AlphaMode : uint8_t { kOpaque, kMask, kBlend };

// glTF 2.0 metallic-roughness, with KHR_materials_emissive_strength and
// KHR_materials_unlit. OBJ materials map onto it (diffuse as base colour,
// specular exponent to roughness, bump or normal map as the normal texture).
struct Material {
  std::string name;
  Vec4f base_color_factor{1, 1, 1, 1};
  TextureUse base_color;
  float metallic_factor = 1.0f;
  float roughness_factor = 1.0f;
  TextureUse metallic_roughness;
  TextureUse normal;
  TextureUse occlusion;
  TextureUse emissive;
  Vec3f emissive_factor{0, 0, 0};
  float emissive_strength = 1.0f;
  AlphaMode alpha_mode = AlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  bool unlit = false;
  // Blinn-Phong's own terms, which OBJ gives: the specular colour and its
  // map, and the exponent (Ns; 0: none given, the Phong shaders derive
  // both from metallic and roughness). A bump (height) map: its texels'
  // steps, times `scale`, tilt the normal.
  Vec3f specular_factor{0, 0, 0};
  float shininess = 0.0f;
  TextureUse specular;
  TextureUse bump;
  // A light map (baked light, Quake's), usually on TEXCOORD_1: it
  // replaces the indirect light of the Phong shading, times `scale`. OBJ's
  // map_Ka; glTF has none.
  TextureUse light_map;
};

// A decoded image (8-bit RGBA) and where it came from.
struct ImageData {
  std::string name;  // the file's uri, or "image N"
  Image image;
};

struct TextureData {
  int32_t image = -1;
  SamplerDesc sampler{};  // glTF sampler mapped to Tessera's filters and wrap modes
  bool sampler_given = false;  // false: the file left filtering to the renderer
};

// The vertex attributes of one primitive, de-interleaved and converted to
// float (normalized integers mapped as glTF says); each array is empty or
// holds vertex_count entries.
struct Primitive {
  Topology topology = Topology::kTriangleList;  // LINE_LOOP arrives as a closed strip
  uint32_t vertex_count = 0;
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;
  std::vector<Vec4f> tangents;  // w: bitangent sign
  bool tangents_generated = false;
  std::vector<std::vector<Vec2f>> texcoords;  // TEXCOORD_0, TEXCOORD_1, ...
  std::vector<Vec4f> colors;                  // COLOR_0, RGB given alpha 1
  // JOINTS_n / WEIGHTS_n sets, four influences each.
  std::vector<std::vector<std::array<uint16_t, 4>>> joints;
  std::vector<std::vector<Vec4f>> weights;
  std::vector<uint32_t> indices;  // empty: not indexed
  int32_t material = -1;          // -1: the default material
  struct Target {
    std::vector<Vec3f> positions, normals, tangents;  // deltas; each empty or vertex_count long
  };
  std::vector<Target> targets;
  Vec3f bounds_min{0, 0, 0}, bounds_max{0, 0, 0};  // of positions
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<float> weights;  // default morph weights, one per target
};

struct Skin {
  std::string name;
  std::vector<uint32_t> joints;        // node indices
  std::vector<Mat4f> inverse_bind;     // one per joint (identity when the file gives none)
  int32_t skeleton = -1;
};

struct Camera {
  std::string name;
  enum class Type : uint8_t { kPerspective, kOrthographic } type = Type::kPerspective;
  float yfov = 0.8f;          // radians
  float aspect = 0.0f;        // 0: the image's
  float znear = 0.01f;
  float zfar = 0.0f;          // 0: infinite (perspective only)
  float xmag = 1.0f, ymag = 1.0f;  // orthographic half-extents
};

// KHR_lights_punctual.
struct Light {
  std::string name;
  enum class Type : uint8_t { kDirectional, kPoint, kSpot } type = Type::kDirectional;
  Vec3f color{1, 1, 1};
  float intensity = 1.0f;
  float range = 0.0f;  // 0: infinite
  float inner_cone = 0.0f;
  float outer_cone = 0.7853982f;  // pi / 4
};

enum class Interpolation : uint8_t { kLinear, kStep, kCubicSpline };
enum class AnimPath : uint8_t { kTranslation, kRotation, kScale, kWeights };

struct AnimationSampler {
  std::vector<float> input;   // key times, seconds, increasing
  // Per key: `components` floats (3 translation and scale, 4 rotation, the
  // target count for weights); CUBICSPLINE keys hold in-tangent, value,
  // out-tangent, each `components` long.
  std::vector<float> output;
  uint32_t components = 0;
  Interpolation interpolation = Interpolation::kLinear;
};

struct AnimationChannel {
  uint32_t sampler = 0;
  uint32_t node = 0;
  AnimPath path = AnimPath::kTranslation;
};

struct Animation {
  std::string name;
  std::vector<AnimationSampler> samplers;
  std::vector<AnimationChannel> channels;
  float start = 0.0f, end = 0.0f;  // the first and last key time over all samplers
};

struct SceneRoots {
  std::string name;
  std::vector<uint32_t> nodes;
};

struct Model {
  std::string path;    // as given to the loader
  std::string format;  // "glTF", "glb" or "OBJ"
  std::vector<Node> nodes;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<TextureData> textures;
  std::vector<ImageData> images;
  std::vector<Skin> skins;
  std::vector<Camera> cameras;
  std::vector<Light> lights;
  std::vector<Animation> animations;
  std::vector<SceneRoots> scenes;
  int32_t default_scene = 0;  // when the file names none, scene 0
  std::vector<std::string> extensions_used;
  std::vector<std::string> extensions_unsupported;  // used (not required) but ignored here
  std::vector<std::string> warnings;
};

// Limits the loader enforces before allocating: a file asking for more is
// malformed, not a reason to run out of memory.
struct LoadLimits {
  uint64_t max_file_bytes = uint64_t(2) << 30;
  uint64_t max_vertices = 1u << 26;   // per primitive
  uint64_t max_indices = 1u << 28;    // per primitive
  uint32_t max_image_side = kMaxTextureSize;
  uint32_t max_joints = 1024;         // per skin
  uint32_t max_morph_targets = 64;    // per primitive
};

// glTF 2.0: a .gltf (JSON, buffers and images as files beside it or data
// URIs) or a .glb, chosen by the file's first bytes.
Result<Model> load_gltf(const std::string& path, const LoadLimits& limits = {});
// The same from bytes in memory; `path` names it in messages and is the
// base for relative URIs (for the fuzz target and tests).
Result<Model> load_gltf_from_memory(std::span<const std::byte> bytes, const std::string& path,
                                    const LoadLimits& limits = {});
// Wavefront OBJ with its MTL libraries; groups become nodes.
Result<Model> load_obj(const std::string& path, const LoadLimits& limits = {});
Result<Model> load_obj_from_memory(std::string_view obj, const std::string& path, const LoadLimits& limits = {});
// By extension: .gltf, .glb, .obj (case-insensitive).
Result<Model> load_scene(const std::string& path, const LoadLimits& limits = {});

// Tangents for a primitive that has positions, normals and texcoords[set]
// but no tangents, by MikkTSpace's conventions: per-triangle tangents from
// the UV derivatives, accumulated per vertex, orthogonalised against the
// normal, w = +-1 the bitangent's handedness.
void generate_tangents(Primitive& primitive, uint32_t set = 0);

}  // namespace tessera::scene
