// The conversion of a parsed tinygltf::Model into a scene::Model, every
// part validated as it is converted (gltf_private.hpp's Converter): the
// required extensions, nodes and scenes, cameras, KHR_lights_punctual,
// samplers and textures, materials and their texture uses
// (KHR_texture_transform and the other supported extensions), and the
// images, decoded with the limits. Meshes, skins and animations are in
// gltf_convert_mesh.cpp. Run by load_gltf_from_memory.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scene/gltf_private.hpp"

namespace tessera::scene::gltf {
namespace {

const char* const kSupportedExtensions[] = {
    "KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_unlit",
    "KHR_lights_punctual",   "KHR_mesh_quantization",
};

bool supported_extension(const std::string& name) {
  return std::find(std::begin(kSupportedExtensions), std::end(kSupportedExtensions), name) !=
         std::end(kSupportedExtensions);
}

bool filter_mode(int gl, bool minify, Filter* filter, MipmapMode* mip) {
  switch (gl) {
    case -1:  // undefined: the renderer's choice, trilinear
    case TINYGLTF_TEXTURE_FILTER_LINEAR:
      *filter = Filter::kLinear;
      if (minify) *mip = gl == -1 ? MipmapMode::kLinear : MipmapMode::kNone;
      return true;
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
      *filter = Filter::kNearest;
      if (minify) *mip = MipmapMode::kNone;
      return true;
    default:
      break;
  }
  if (minify) {
    switch (gl) {
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
        *filter = Filter::kNearest;
        *mip = MipmapMode::kNearest;
        return true;
      case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
        *filter = Filter::kLinear;
        *mip = MipmapMode::kNearest;
        return true;
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
        *filter = Filter::kNearest;
        *mip = MipmapMode::kLinear;
        return true;
      case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
        *filter = Filter::kLinear;
        *mip = MipmapMode::kLinear;
        return true;
      default:
        break;
    }
  }
  return false;
}

bool wrap_mode(int gl, AddressMode* mode) {
  switch (gl) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT:
      *mode = AddressMode::kRepeat;
      return true;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
      *mode = AddressMode::kClampToEdge;
      return true;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
      *mode = AddressMode::kMirroredRepeat;
      return true;
    default:
      return false;
  }
}

}  // namespace

Status Converter::run() {
  if (Status s = check_extensions(); !s) return s;
  if (Status s = check_buffer_views(); !s) return s;
  if (Status s = convert_nodes(); !s) return s;
  if (Status s = convert_scenes(); !s) return s;
  if (Status s = convert_cameras(); !s) return s;
  if (Status s = convert_lights(); !s) return s;
  if (Status s = convert_textures(); !s) return s;
  if (Status s = convert_materials(); !s) return s;
  if (Status s = convert_meshes(); !s) return s;
  if (Status s = check_node_references(); !s) return s;
  if (Status s = convert_skins(); !s) return s;
  if (Status s = convert_animations(); !s) return s;
  return convert_images();
}

// extensions ------------------------------------------------------------------

Status Converter::check_extensions() {
  for (const std::string& name : g_.extensionsRequired) {
    if (!supported_extension(name)) {
      return make_error(ErrorCode::kUnsupported, file_ + ": the file requires extension " + quoted(name) +
                                                     ", which this loader does not support");
    }
  }
  for (const std::string& name : g_.extensionsUsed) {
    m_.extensions_used.push_back(name);
    if (!supported_extension(name)) m_.extensions_unsupported.push_back(name);
  }
  if (g_.asset.version.empty() || g_.asset.version[0] != '2') {
    return make_error(ErrorCode::kUnsupported,
                      file_ + ": asset.version is " + quoted(g_.asset.version) + ": only glTF 2.x is read");
  }
  return {};
}

// nodes and scenes ------------------------------------------------------------

Status Converter::numbers(const std::vector<double>& values, size_t expected, const std::string& what,
                          float* out) const {
  if (values.size() != expected) {
    return bad(what + " has " + std::to_string(values.size()) + " numbers, not " + std::to_string(expected));
  }
  for (size_t i = 0; i < expected; ++i) {
    if (!finite(values[i])) return bad(what + " holds a NaN or infinite number");
    out[i] = float(values[i]);
  }
  return {};
}

Status Converter::convert_nodes() {
  const size_t n = g_.nodes.size();
  m_.nodes.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const tg::Node& in = g_.nodes[i];
    Node& node = m_.nodes[i];
    const std::string name = "node " + std::to_string(i);
    node.name = in.name;
    node.mesh = in.mesh;
    node.skin = in.skin;
    node.camera = in.camera;
    if (!in.matrix.empty()) {
      float v[16] = {};
      if (Status s = numbers(in.matrix, 16, name + " matrix", v); !s) return s;
      node.has_matrix = true;
      // glTF stores matrices column by column, as Mat4f's m[column][row].
      for (int k = 0; k < 16; ++k) node.matrix.m[k / 4][k % 4] = v[k];
    }
    if (!in.translation.empty()) {
      if (Status s = numbers(in.translation, 3, name + " translation", &node.trs.translation.x); !s) return s;
    }
    if (!in.rotation.empty()) {
      float q[4] = {};
      if (Status s = numbers(in.rotation, 4, name + " rotation", q); !s) return s;
      node.trs.rotation = {q[0], q[1], q[2], q[3]};
    }
    if (!in.scale.empty()) {
      if (Status s = numbers(in.scale, 3, name + " scale", &node.trs.scale.x); !s) return s;
    }
    for (double w : in.weights) {
      if (!finite(w)) return bad(name + " weights hold a NaN or infinite number");
      node.weights.push_back(float(w));
    }
    if (auto it = in.extensions.find("KHR_lights_punctual"); it != in.extensions.end()) {
      // tinygltf asserts on Get() of a non-object.
      if (!it->second.IsObject() || !it->second.Get("light").IsInt()) {
        return bad(name + ": KHR_lights_punctual.light is not an integer");
      }
      const tg::Value& light = it->second.Get("light");
      node.light = light.GetNumberAsInt();
    }
    for (int child : in.children) {
      if (child < 0 || size_t(child) >= n) {
        return bad(name + " has child " + std::to_string(child) + " but the file has " + std::to_string(n) + " nodes");
      }
      if (size_t(child) == i) return bad(name + " lists itself as a child (a node cycle)");
      Node& c = m_.nodes[size_t(child)];
      if (c.parent >= 0) {
        return bad("node " + std::to_string(child) + " has two parents, nodes " + std::to_string(c.parent) + " and " +
                   std::to_string(i));
      }
      c.parent = int32_t(i);
      node.children.push_back(uint32_t(child));
    }
  }
  // With at most one parent each, a node that no walk down from a root
  // reaches lies on (or hangs below) a cycle.
  std::vector<uint8_t> reached(n, 0);
  std::vector<uint32_t> stack;
  for (size_t i = 0; i < n; ++i) {
    if (m_.nodes[i].parent < 0) stack.push_back(uint32_t(i));
  }
  while (!stack.empty()) {
    const uint32_t at = stack.back();
    stack.pop_back();
    reached[at] = 1;
    for (uint32_t child : m_.nodes[at].children) stack.push_back(child);
  }
  for (size_t i = 0; i < n; ++i) {
    if (!reached[i]) {
      // Walk up to the cycle itself, to name a node on it.
      size_t at = i;
      for (size_t steps = 0; steps < n; ++steps) at = size_t(m_.nodes[at].parent);
      return bad("the node hierarchy has a cycle through node " + std::to_string(at) +
                 " (each node's parent leads back to it)");
    }
  }
  return {};
}

Status Converter::convert_scenes() {
  for (size_t s = 0; s < g_.scenes.size(); ++s) {
    SceneRoots roots;
    roots.name = g_.scenes[s].name;
    std::vector<uint8_t> listed(m_.nodes.size(), 0);
    for (int node : g_.scenes[s].nodes) {
      const std::string name = "scene " + std::to_string(s);
      if (node < 0 || size_t(node) >= m_.nodes.size()) {
        return bad(name + " lists node " + std::to_string(node) + " but the file has " +
                   std::to_string(m_.nodes.size()));
      }
      if (m_.nodes[size_t(node)].parent >= 0) {
        return bad(name + " lists node " + std::to_string(node) + " as a root, but it is a child of node " +
                   std::to_string(m_.nodes[size_t(node)].parent));
      }
      if (listed[size_t(node)]) return bad(name + " lists node " + std::to_string(node) + " twice");
      listed[size_t(node)] = 1;
      roots.nodes.push_back(uint32_t(node));
    }
    m_.scenes.push_back(std::move(roots));
  }
  if (g_.defaultScene >= 0 && size_t(g_.defaultScene) >= g_.scenes.size()) {
    return bad("the default scene is " + std::to_string(g_.defaultScene) + " but the file has " +
               std::to_string(g_.scenes.size()) + " scenes");
  }
  m_.default_scene = g_.defaultScene >= 0 ? g_.defaultScene : 0;
  if (m_.scenes.empty() && !m_.nodes.empty()) {
    // glTF lets a file have nodes and no scene; the renderer always draws
    // a scene, so one is made of every root.
    SceneRoots all;
    for (size_t i = 0; i < m_.nodes.size(); ++i) {
      if (m_.nodes[i].parent < 0) all.nodes.push_back(uint32_t(i));
    }
    m_.scenes.push_back(std::move(all));
    warn("no scenes: scene 0 is made of every root node");
  }
  return {};
}

// Node references to meshes, skins, cameras and lights, once all exist.
Status Converter::check_node_references() const {
  for (size_t i = 0; i < m_.nodes.size(); ++i) {
    const Node& node = m_.nodes[i];
    const std::string name = "node " + std::to_string(i);
    auto in_range = [&](int32_t index, size_t size, const char* what) -> Status {
      if (index < -1 || (index >= 0 && size_t(index) >= size)) {
        return bad(name + " refers to " + what + " " + std::to_string(index) + " but the file has " +
                   std::to_string(size));
      }
      return {};
    };
    if (Status s = in_range(node.mesh, m_.meshes.size(), "mesh"); !s) return s;
    if (Status s = in_range(node.skin, g_.skins.size(), "skin"); !s) return s;
    if (Status s = in_range(node.camera, m_.cameras.size(), "camera"); !s) return s;
    if (Status s = in_range(node.light, m_.lights.size(), "light"); !s) return s;
    if (!node.weights.empty()) {
      const size_t targets = node.mesh >= 0 ? target_count(size_t(node.mesh)) : 0;
      if (node.weights.size() != targets) {
        return bad(name + " has " + std::to_string(node.weights.size()) + " morph weights but its mesh has " +
                   std::to_string(targets) + " morph targets");
      }
    }
  }
  return {};
}

// cameras and lights ----------------------------------------------------------

Status Converter::convert_cameras() {
  for (size_t i = 0; i < g_.cameras.size(); ++i) {
    const tg::Camera& in = g_.cameras[i];
    const std::string name = "camera " + std::to_string(i);
    Camera cam;
    cam.name = in.name;
    if (in.type == "perspective") {
      const tg::PerspectiveCamera& p = in.perspective;
      if (!finite(p.yfov) || !finite(p.znear) || !finite(p.zfar) || !finite(p.aspectRatio)) {
        return bad(name + " holds a NaN or infinite number");
      }
      if (p.yfov <= 0 || p.yfov >= kPi) return bad(name + " has yfov " + num(p.yfov));
      if (p.znear <= 0) return bad(name + " has znear " + num(p.znear) + ": it must be above 0");
      if (p.zfar != 0 && p.zfar <= p.znear) {
        return bad(name + " has zfar " + num(p.zfar) + ", not beyond znear " + num(p.znear));
      }
      if (p.aspectRatio < 0) return bad(name + " has aspectRatio " + num(p.aspectRatio));
      cam.type = Camera::Type::kPerspective;
      cam.yfov = float(p.yfov);
      cam.aspect = float(p.aspectRatio);
      cam.znear = float(p.znear);
      cam.zfar = float(p.zfar);
    } else {
      const tg::OrthographicCamera& o = in.orthographic;
      if (!finite(o.xmag) || !finite(o.ymag) || !finite(o.znear) || !finite(o.zfar)) {
        return bad(name + " holds a NaN or infinite number");
      }
      if (o.xmag == 0 || o.ymag == 0) return bad(name + " has xmag or ymag 0");
      if (o.znear < 0 || o.zfar <= o.znear) {
        return bad(name + " has znear " + num(o.znear) + " and zfar " + num(o.zfar) +
                   ": they must be 0 <= znear < zfar");
      }
      cam.type = Camera::Type::kOrthographic;
      cam.xmag = float(o.xmag);
      cam.ymag = float(o.ymag);
      cam.znear = float(o.znear);
      cam.zfar = float(o.zfar);
    }
    m_.cameras.push_back(cam);
  }
  return {};
}

Status Converter::convert_lights() {
  constexpr double kHalfPi = kPi / 2 + 1e-6;  // the cones' upper bound, with room for rounding in files
  for (size_t i = 0; i < g_.lights.size(); ++i) {
    const tg::Light& in = g_.lights[i];
    const std::string name = "light " + std::to_string(i);
    Light light;
    light.name = in.name;
    if (in.type == "directional") {
      light.type = Light::Type::kDirectional;
    } else if (in.type == "point") {
      light.type = Light::Type::kPoint;
    } else if (in.type == "spot") {
      light.type = Light::Type::kSpot;
    } else {
      return bad(name + " has type " + quoted(in.type) + ", not directional, point or spot");
    }
    if (!in.color.empty()) {
      if (Status s = numbers(in.color, 3, name + " color", &light.color.x); !s) return s;
    }
    if (!finite(in.intensity) || in.intensity < 0) return bad(name + " has intensity " + num(in.intensity));
    if (!finite(in.range) || in.range < 0) return bad(name + " has range " + num(in.range));
    light.intensity = float(in.intensity);
    light.range = float(in.range);
    if (light.type == Light::Type::kSpot) {
      const double inner = in.spot.innerConeAngle, outer = in.spot.outerConeAngle;
      if (!finite(inner) || !finite(outer) || inner < 0 || outer > kHalfPi || inner > outer) {
        return bad(name + " has cone angles " + num(inner) + " and " + num(outer) +
                   ": they must be 0 <= inner <= outer <= pi/2");
      }
      light.inner_cone = float(inner);
      light.outer_cone = float(outer);
    }
    m_.lights.push_back(light);
  }
  return {};
}

// textures and materials ------------------------------------------------------

Status Converter::convert_textures() {
  for (size_t i = 0; i < g_.textures.size(); ++i) {
    const tg::Texture& in = g_.textures[i];
    const std::string name = "texture " + std::to_string(i);
    TextureData tex;
    if (in.source >= 0 && size_t(in.source) >= g_.images.size()) {
      return bad(name + " has source image " + std::to_string(in.source) + " but the file has " +
                 std::to_string(g_.images.size()));
    }
    if (in.source < -1) return bad(name + " has source image " + std::to_string(in.source));
    if (in.source < 0) warn(name + " has no source image (or only one an extension gives): it samples as white");
    tex.image = in.source;
    if (in.sampler >= 0) {
      if (size_t(in.sampler) >= g_.samplers.size()) {
        return bad(name + " has sampler " + std::to_string(in.sampler) + " but the file has " +
                   std::to_string(g_.samplers.size()));
      }
      const tg::Sampler& s = g_.samplers[size_t(in.sampler)];
      const std::string sname = "sampler " + std::to_string(in.sampler);
      MipmapMode unused = MipmapMode::kNone;
      if (!filter_mode(s.magFilter, false, &tex.sampler.mag_filter, &unused)) {
        return bad(sname + " has magFilter " + std::to_string(s.magFilter) + ", not 9728 or 9729");
      }
      if (!filter_mode(s.minFilter, true, &tex.sampler.min_filter, &tex.sampler.mipmap_mode)) {
        return bad(sname + " has minFilter " + std::to_string(s.minFilter) + ", not 9728, 9729 or 9984..9987");
      }
      if (!wrap_mode(s.wrapS, &tex.sampler.address_u)) {
        return bad(sname + " has wrapS " + std::to_string(s.wrapS) + ", not 10497, 33071 or 33648");
      }
      if (!wrap_mode(s.wrapT, &tex.sampler.address_v)) {
        return bad(sname + " has wrapT " + std::to_string(s.wrapT) + ", not 10497, 33071 or 33648");
      }
      tex.sampler_given = s.magFilter != -1 || s.minFilter != -1;
    } else if (in.sampler < -1) {
      return bad(name + " has sampler " + std::to_string(in.sampler));
    }
    m_.textures.push_back(tex);
  }
  return {};
}

// A number member of an extension object: absent leaves *out; present
// and not a finite number is an error.
Status Converter::ext_number(const tg::Value& object, const char* key, const std::string& what, float* out) const {
  if (!object.Has(key)) return {};
  const tg::Value& v = object.Get(key);
  if (!v.IsNumber() || !finite(v.GetNumberAsDouble())) return bad(what + " " + key + " is not a number");
  *out = float(v.GetNumberAsDouble());
  return {};
}

Status Converter::ext_vec2(const tg::Value& object, const char* key, const std::string& what, Vec2f* out) const {
  if (!object.Has(key)) return {};
  const tg::Value& v = object.Get(key);
  if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber() ||
      !finite(v.Get(0).GetNumberAsDouble()) || !finite(v.Get(1).GetNumberAsDouble())) {
    return bad(what + " " + key + " is not two numbers");
  }
  *out = {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
  return {};
}

Status Converter::texture_use(const std::string& what, int index, int texcoord, double scale,
                              const tg::ExtensionMap& ext, TextureUse* out) const {
  if (index == -1) return {};
  if (index < 0 || size_t(index) >= m_.textures.size()) {
    return bad(what + " refers to texture " + std::to_string(index) + " but the file has " +
               std::to_string(m_.textures.size()));
  }
  if (texcoord < 0 || uint32_t(texcoord) > kMaxAttributeSet) {
    return bad(what + " has texCoord " + std::to_string(texcoord));
  }
  if (!finite(scale)) return bad(what + " has a NaN or infinite scale or strength");
  out->texture = index;
  out->texcoord = uint32_t(texcoord);
  out->scale = float(scale);
  if (auto it = ext.find("KHR_texture_transform"); it != ext.end()) {
    const tg::Value& t = it->second;
    const std::string name = what + " KHR_texture_transform";
    out->has_transform = true;
    if (!t.IsObject()) return {};  // {}: the identity
    if (Status s = ext_vec2(t, "offset", name, &out->offset); !s) return s;
    if (Status s = ext_number(t, "rotation", name, &out->rotation); !s) return s;
    if (Status s = ext_vec2(t, "scale", name, &out->uv_scale); !s) return s;
    if (t.Has("texCoord")) {
      const tg::Value& v = t.Get("texCoord");
      if (!v.IsInt() || v.GetNumberAsInt() < 0 || uint32_t(v.GetNumberAsInt()) > kMaxAttributeSet) {
        return bad(name + " texCoord is not a set number");
      }
      out->texcoord = uint32_t(v.GetNumberAsInt());
    }
  }
  return {};
}

Status Converter::convert_materials() {
  for (size_t i = 0; i < g_.materials.size(); ++i) {
    const tg::Material& in = g_.materials[i];
    const tg::PbrMetallicRoughness& pbr = in.pbrMetallicRoughness;
    const std::string name = "material " + std::to_string(i);
    Material mat;
    mat.name = in.name;
    if (Status s = numbers(pbr.baseColorFactor, 4, name + " baseColorFactor", &mat.base_color_factor.x); !s) return s;
    if (Status s = numbers(in.emissiveFactor, 3, name + " emissiveFactor", &mat.emissive_factor.x); !s) return s;
    if (!finite(pbr.metallicFactor) || !finite(pbr.roughnessFactor) || !finite(in.alphaCutoff)) {
      return bad(name + " holds a NaN or infinite factor");
    }
    mat.metallic_factor = float(pbr.metallicFactor);
    mat.roughness_factor = float(pbr.roughnessFactor);
    const struct {
      const char* what;
      int index, texcoord;
      double scale;
      const tg::ExtensionMap& ext;
      TextureUse* out;
    } uses[] = {
        {"baseColorTexture", pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, 1.0,
         pbr.baseColorTexture.extensions, &mat.base_color},
        {"metallicRoughnessTexture", pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, 1.0,
         pbr.metallicRoughnessTexture.extensions, &mat.metallic_roughness},
        {"normalTexture", in.normalTexture.index, in.normalTexture.texCoord, in.normalTexture.scale,
         in.normalTexture.extensions, &mat.normal},
        {"occlusionTexture", in.occlusionTexture.index, in.occlusionTexture.texCoord, in.occlusionTexture.strength,
         in.occlusionTexture.extensions, &mat.occlusion},
        {"emissiveTexture", in.emissiveTexture.index, in.emissiveTexture.texCoord, 1.0, in.emissiveTexture.extensions,
         &mat.emissive},
    };
    for (const auto& use : uses) {
      if (Status s = texture_use(name + " " + use.what, use.index, use.texcoord, use.scale, use.ext, use.out); !s) {
        return s;
      }
    }
    if (in.alphaMode == "OPAQUE") {
      mat.alpha_mode = AlphaMode::kOpaque;
    } else if (in.alphaMode == "MASK") {
      mat.alpha_mode = AlphaMode::kMask;
    } else if (in.alphaMode == "BLEND") {
      mat.alpha_mode = AlphaMode::kBlend;
    } else {
      return bad(name + " has alphaMode " + quoted(in.alphaMode) + ", not OPAQUE, MASK or BLEND");
    }
    if (in.alphaCutoff < 0) return bad(name + " has alphaCutoff " + num(in.alphaCutoff));
    mat.alpha_cutoff = float(in.alphaCutoff);
    mat.double_sided = in.doubleSided;
    if (auto it = in.extensions.find("KHR_materials_emissive_strength"); it != in.extensions.end()) {
      if (it->second.IsObject()) {
        if (Status s = ext_number(it->second, "emissiveStrength", name + " KHR_materials_emissive_strength",
                                  &mat.emissive_strength);
            !s) {
          return s;
        }
      }
      if (mat.emissive_strength < 0) return bad(name + " has a negative emissiveStrength");
    }
    mat.unlit = in.extensions.count("KHR_materials_unlit") != 0;
    m_.materials.push_back(std::move(mat));
  }
  return {};
}

// images ----------------------------------------------------------------------

Status Converter::convert_images() {
  for (size_t i = 0; i < g_.images.size(); ++i) {
    const tg::Image& in = g_.images[i];
    const std::string name = "image " + std::to_string(i);
    ImageData data;
    const bool data_uri = in.uri.compare(0, 5, "data:") == 0;
    data.name = !in.uri.empty() && !data_uri ? in.uri : name;
    std::span<const std::byte> bytes;
    if (in.bufferView >= 0) {
      if (size_t(in.bufferView) >= g_.bufferViews.size()) {
        return bad(name + " refers to buffer view " + std::to_string(in.bufferView) + " but the file has " +
                   std::to_string(g_.bufferViews.size()));
      }
      bytes = {reinterpret_cast<const std::byte*>(view_data(size_t(in.bufferView))),
               size_t(g_.bufferViews[size_t(in.bufferView)].byteLength)};
    } else if (!in.image.empty()) {
      bytes = std::as_bytes(std::span(in.image));
    } else if (data_uri) {
      return bad(name + " has a data URI that is not base64 PNG or JPEG data");
    } else {
      const FileAccess::Failure* failure = access_ ? access_->failure_for(in.uri) : nullptr;
      return make_error(ErrorCode::kIo,
                        file_ + ": " + name + " refers to " + quoted(in.uri) +
                            ", which cannot be read: " + (failure ? failure->why : std::string("no such file")));
    }
    Result<Image> decoded = decode_image(bytes, data.name, limits_.max_image_side);
    if (!decoded) {
      // decode_image's message names data.name, which is "image N" when the file gives no uri.
      const std::string which = data.name == name ? std::string() : name + ": ";
      return make_error(decoded.error().code, file_ + ": " + which + decoded.error().message);
    }
    data.image = std::move(decoded).value();
    m_.images.push_back(std::move(data));
  }
  return {};
}

}  // namespace tessera::scene::gltf
