// The conversion of a parsed glTF file's vertex data and motion
// (gltf_private.hpp's Converter): meshes and their primitives (topology,
// indices, every attribute set, morph targets, tangents), skins and their
// joints, and animations with their samplers. Run by Converter::run
// (gltf_convert.cpp) after the nodes and materials they refer to.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "scene/gltf_private.hpp"

namespace tessera::scene::gltf {
namespace {

// "TEXCOORD_3" with prefix "TEXCOORD_" -> 3; false for anything else.
bool set_number(const std::string& name, std::string_view prefix, uint32_t* set) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  uint64_t n = 0;
  for (size_t i = prefix.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || n > 1000000) return false;
    n = n * 10 + uint64_t(name[i] - '0');
  }
  *set = uint32_t(n);
  return true;
}

bool topology_for(int mode, Topology* out) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      *out = Topology::kPointList;
      return true;
    case TINYGLTF_MODE_LINE:
      *out = Topology::kLineList;
      return true;
    case TINYGLTF_MODE_LINE_LOOP:
    case TINYGLTF_MODE_LINE_STRIP:
      *out = Topology::kLineStrip;
      return true;
    case TINYGLTF_MODE_TRIANGLES:
      *out = Topology::kTriangleList;
      return true;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      *out = Topology::kTriangleStrip;
      return true;
    case TINYGLTF_MODE_TRIANGLE_FAN:
      *out = Topology::kTriangleFan;
      return true;
    default:
      return false;
  }
}

}  // namespace

// meshes ----------------------------------------------------------------------

// The number of morph targets of tinygltf mesh `mesh` (its primitives
// agree: convert_meshes checks).
size_t Converter::target_count(size_t mesh) const {
  const tg::Mesh& in = g_.meshes[mesh];
  return in.primitives.empty() ? 0 : in.primitives[0].targets.size();
}

Status Converter::convert_meshes() {
  for (size_t mi = 0; mi < g_.meshes.size(); ++mi) {
    const tg::Mesh& in = g_.meshes[mi];
    Mesh mesh;
    mesh.name = in.name;
    const size_t targets = target_count(mi);
    for (size_t pi = 0; pi < in.primitives.size(); ++pi) {
      const std::string name = "mesh " + std::to_string(mi) + " primitive " + std::to_string(pi);
      if (in.primitives[pi].targets.size() != targets) {
        return bad(name + " has " + std::to_string(in.primitives[pi].targets.size()) +
                   " morph targets but primitive 0 has " + std::to_string(targets) +
                   " (all primitives of a mesh must have the same number)");
      }
      Primitive prim;
      bool skipped = false;
      if (Status s = convert_primitive(in.primitives[pi], name, &prim, &skipped); !s) return s;
      if (!skipped) mesh.primitives.push_back(std::move(prim));
    }
    for (double w : in.weights) {
      if (!finite(w)) return bad("mesh " + std::to_string(mi) + " weights hold a NaN or infinite number");
      mesh.weights.push_back(float(w));
    }
    if (!mesh.weights.empty() && mesh.weights.size() != targets) {
      return bad("mesh " + std::to_string(mi) + " has " + std::to_string(mesh.weights.size()) + " weights but " +
                 std::to_string(targets) + " morph targets");
    }
    mesh.weights.resize(targets, 0.0f);  // glTF: absent weights are 0
    m_.meshes.push_back(std::move(mesh));
  }
  return {};
}

// A primitive without POSITION is skipped with a warning, as the
// specification says a client should ("unless positions are provided by
// other means", none of which this loader supports).
Status Converter::convert_primitive(const tg::Primitive& in, const std::string& name, Primitive* out, bool* skipped) {
  if (!topology_for(in.mode, &out->topology)) return bad(name + " has mode " + std::to_string(in.mode));
  const auto position = in.attributes.find("POSITION");
  if (position == in.attributes.end()) {
    warn(name + " has no POSITION: skipped");
    *skipped = true;
    return {};
  }
  if (in.material < -1 || (in.material >= 0 && size_t(in.material) >= m_.materials.size())) {
    return bad(name + " refers to material " + std::to_string(in.material) + " but the file has " +
               std::to_string(m_.materials.size()));
  }
  out->material = in.material;

  CheckedAccessor pos;
  if (Status s = check_accessor(position->second, name + " POSITION", {TINYGLTF_TYPE_VEC3}, Values::kReal,
                                limits_.max_vertices, &pos);
      !s) {
    return s;
  }
  const uint64_t vertices = pos.count;
  if (vertices > std::numeric_limits<uint32_t>::max()) {
    return too_big(name + " has " + std::to_string(vertices) + " vertices");
  }
  out->vertex_count = uint32_t(vertices);
  if (Status s = read_vectors(position->second, name + " POSITION", {TINYGLTF_TYPE_VEC3}, Values::kReal, vertices,
                              &out->positions);
      !s) {
    return s;
  }
  for (size_t v = 0; v < out->positions.size(); ++v) {
    const Vec3f p = out->positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return bad(name + " POSITION of vertex " + std::to_string(v) + " is NaN or infinite");
    }
  }
  if (!out->positions.empty()) {
    out->bounds_min = out->bounds_max = out->positions[0];
    for (const Vec3f& p : out->positions) {
      out->bounds_min = {std::min(out->bounds_min.x, p.x), std::min(out->bounds_min.y, p.y),
                         std::min(out->bounds_min.z, p.z)};
      out->bounds_max = {std::max(out->bounds_max.x, p.x), std::max(out->bounds_max.y, p.y),
                         std::max(out->bounds_max.z, p.z)};
    }
  }

  for (const auto& [semantic, index] : in.attributes) {
    const std::string use = name + " " + semantic;
    uint32_t set = 0;
    Status s;
    if (semantic == "POSITION") {
      continue;
    } else if (semantic == "NORMAL") {
      s = read_vectors(index, use, {TINYGLTF_TYPE_VEC3}, Values::kReal, vertices, &out->normals);
    } else if (semantic == "TANGENT") {
      s = read_vectors(index, use, {TINYGLTF_TYPE_VEC4}, Values::kReal, vertices, &out->tangents);
    } else if (semantic == "COLOR_0") {
      s = read_vectors(index, use, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, Values::kReal, vertices, &out->colors);
    } else if (set_number(semantic, "TEXCOORD_", &set) || set_number(semantic, "JOINTS_", &set) ||
               set_number(semantic, "WEIGHTS_", &set)) {
      if (set > kMaxAttributeSet) {
        warn(use + ": set numbers above " + std::to_string(kMaxAttributeSet) + " are ignored");
        continue;
      }
      if (semantic[0] == 'T') {
        if (out->texcoords.size() <= set) out->texcoords.resize(set + 1);
        s = read_vectors(index, use, {TINYGLTF_TYPE_VEC2}, Values::kReal, vertices, &out->texcoords[set]);
      } else if (semantic[0] == 'W') {
        if (out->weights.size() <= set) out->weights.resize(set + 1);
        s = read_vectors(index, use, {TINYGLTF_TYPE_VEC4}, Values::kReal, vertices, &out->weights[set]);
      } else {
        if (out->joints.size() <= set) out->joints.resize(set + 1);
        s = read_joints(index, use, vertices, &out->joints[set]);
      }
    } else {
      continue;  // COLOR_1.., application-specific (_NAME) and unknown semantics
    }
    if (!s) return s;
  }

  if (in.targets.size() > limits_.max_morph_targets) {
    return too_big(name + " has " + std::to_string(in.targets.size()) + " morph targets, above the limit of " +
                   std::to_string(limits_.max_morph_targets));
  }
  for (size_t t = 0; t < in.targets.size(); ++t) {
    Primitive::Target target;
    for (const auto& [semantic, index] : in.targets[t]) {
      const std::string use = name + " target " + std::to_string(t) + " " + semantic;
      std::vector<Vec3f>* deltas = semantic == "POSITION"  ? &target.positions
                                   : semantic == "NORMAL"  ? &target.normals
                                   : semantic == "TANGENT" ? &target.tangents
                                                           : nullptr;
      if (!deltas) continue;
      if (Status s = read_vectors(index, use, {TINYGLTF_TYPE_VEC3}, Values::kReal, vertices, deltas); !s) return s;
      for (size_t v = 0; v < deltas->size(); ++v) {
        const Vec3f d = (*deltas)[v];
        if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) {
          return bad(use + " of vertex " + std::to_string(v) + " is NaN or infinite");
        }
      }
    }
    out->targets.push_back(std::move(target));
  }

  if (in.indices >= 0) {
    CheckedAccessor c;
    if (Status s = check_accessor(in.indices, name + " indices", {TINYGLTF_TYPE_SCALAR}, Values::kUnsigned,
                                  limits_.max_indices, &c);
        !s) {
      return s;
    }
    if (Status s = decode_integers(c, &out->indices); !s) return s;
    for (size_t k = 0; k < out->indices.size(); ++k) {
      if (out->indices[k] >= vertices) {
        return bad(name + ": index " + std::to_string(k) + " is " + std::to_string(out->indices[k]) +
                   " but the primitive has " + std::to_string(vertices) + " vertices");
      }
    }
  } else if (in.indices < -1) {
    return bad(name + " has indices accessor " + std::to_string(in.indices));
  }
  if (in.mode == TINYGLTF_MODE_LINE_LOOP) {
    // A loop becomes a strip that comes back to its first vertex.
    const uint64_t loop = (out->indices.empty() ? vertices : out->indices.size()) + 1;
    if (loop > limits_.max_indices) {
      return too_big(name + " as a closed line strip needs " + std::to_string(loop) + " indices, above the limit of " +
                     std::to_string(limits_.max_indices));
    }
    if (out->indices.empty()) {
      out->indices.resize(size_t(vertices));
      for (uint32_t v = 0; v < vertices; ++v) out->indices[v] = v;
    }
    out->indices.push_back(out->indices.front());
  }

  if (out->material >= 0 && out->tangents.empty() && !out->normals.empty()) {
    const TextureUse& normal = m_.materials[size_t(out->material)].normal;
    if (normal.valid() && normal.texcoord < out->texcoords.size() && !out->texcoords[normal.texcoord].empty()) {
      generate_tangents(*out, normal.texcoord);
    }
  }
  return {};
}

Status Converter::read_joints(int index, const std::string& use, uint64_t vertices,
                              std::vector<std::array<uint16_t, 4>>* out) const {
  CheckedAccessor c;
  if (Status s = check_accessor(index, use, {TINYGLTF_TYPE_VEC4}, Values::kJointIndex, limits_.max_vertices, &c); !s) {
    return s;
  }
  if (c.count != vertices) {
    return bad("accessor " + std::to_string(index) + " (" + use + ") has " + std::to_string(c.count) +
               " elements but the primitive has " + std::to_string(vertices) + " vertices");
  }
  std::vector<uint32_t> values;
  if (Status s = decode_integers(c, &values); !s) return s;
  out->resize(size_t(c.count));
  for (size_t i = 0; i < out->size(); ++i) {
    for (int k = 0; k < 4; ++k) (*out)[i][size_t(k)] = uint16_t(values[i * 4 + size_t(k)]);
  }
  return {};
}

// skins -----------------------------------------------------------------------

Status Converter::convert_skins() {
  for (size_t i = 0; i < g_.skins.size(); ++i) {
    const tg::Skin& in = g_.skins[i];
    const std::string name = "skin " + std::to_string(i);
    Skin skin;
    skin.name = in.name;
    if (in.joints.empty()) return bad(name + " has no joints");
    if (in.joints.size() > limits_.max_joints) {
      return too_big(name + " has " + std::to_string(in.joints.size()) + " joints, above the limit of " +
                     std::to_string(limits_.max_joints));
    }
    for (int joint : in.joints) {
      if (joint < 0 || size_t(joint) >= m_.nodes.size()) {
        return bad(name + " has joint node " + std::to_string(joint) + " but the file has " +
                   std::to_string(m_.nodes.size()) + " nodes");
      }
      skin.joints.push_back(uint32_t(joint));
    }
    if (in.skeleton < -1 || (in.skeleton >= 0 && size_t(in.skeleton) >= m_.nodes.size())) {
      return bad(name + " has skeleton node " + std::to_string(in.skeleton) + " but the file has " +
                 std::to_string(m_.nodes.size()) + " nodes");
    }
    skin.skeleton = in.skeleton;
    if (in.inverseBindMatrices >= 0) {
      const std::string use = name + " inverseBindMatrices";
      CheckedAccessor c;
      if (Status s =
              check_accessor(in.inverseBindMatrices, use, {TINYGLTF_TYPE_MAT4}, Values::kFloat, limits_.max_joints, &c);
          !s) {
        return s;
      }
      if (c.count < skin.joints.size()) {
        return bad("accessor " + std::to_string(in.inverseBindMatrices) + " (" + use + ") has " +
                   std::to_string(c.count) + " matrices for " + std::to_string(skin.joints.size()) + " joints");
      }
      std::vector<float> m;
      if (Status s = decode_floats(c, &m); !s) return s;
      skin.inverse_bind.resize(skin.joints.size());
      for (size_t j = 0; j < skin.joints.size(); ++j) {
        for (int k = 0; k < 16; ++k) {
          const float v = m[j * 16 + size_t(k)];
          if (!std::isfinite(v)) return bad(use + " matrix " + std::to_string(j) + " is NaN or infinite");
          skin.inverse_bind[j].m[k / 4][k % 4] = v;
        }
      }
    } else {
      skin.inverse_bind.assign(skin.joints.size(), Mat4f::identity());
    }
    m_.skins.push_back(std::move(skin));
  }
  return {};
}

// animations ------------------------------------------------------------------

Status Converter::convert_animations() {
  for (size_t ai = 0; ai < g_.animations.size(); ++ai) {
    const tg::Animation& in = g_.animations[ai];
    const std::string aname = "animation " + std::to_string(ai);
    Animation anim;
    anim.name = in.name;
    // What each sampler's channels need: components per key and the
    // element type; 0 while no channel uses it.
    std::vector<uint32_t> components(in.samplers.size(), 0);
    std::vector<int> element(in.samplers.size(), 0);
    for (size_t ci = 0; ci < in.channels.size(); ++ci) {
      const tg::AnimationChannel& ch = in.channels[ci];
      const std::string name = aname + " channel " + std::to_string(ci);
      AnimationChannel channel;
      uint32_t comps = 0;
      int type = 0;
      if (ch.target_path == "translation" || ch.target_path == "scale") {
        channel.path = ch.target_path == "scale" ? AnimPath::kScale : AnimPath::kTranslation;
        comps = 3;
        type = TINYGLTF_TYPE_VEC3;
      } else if (ch.target_path == "rotation") {
        channel.path = AnimPath::kRotation;
        comps = 4;
        type = TINYGLTF_TYPE_VEC4;
      } else if (ch.target_path == "weights") {
        channel.path = AnimPath::kWeights;
        type = TINYGLTF_TYPE_SCALAR;
      } else {
        warn(name + " animates " + quoted(ch.target_path) + ", which this loader ignores");
        continue;
      }
      if (ch.target_node < 0 || size_t(ch.target_node) >= m_.nodes.size()) {
        return bad(name + " targets node " + std::to_string(ch.target_node) + " but the file has " +
                   std::to_string(m_.nodes.size()) + " nodes");
      }
      if (ch.sampler < 0 || size_t(ch.sampler) >= in.samplers.size()) {
        return bad(name + " uses sampler " + std::to_string(ch.sampler) + " but the animation has " +
                   std::to_string(in.samplers.size()));
      }
      const Node& node = m_.nodes[size_t(ch.target_node)];
      if (channel.path == AnimPath::kWeights) {
        comps = node.mesh >= 0 ? uint32_t(target_count(size_t(node.mesh))) : 0;
        if (comps == 0) {
          return bad(name + " animates the weights of node " + std::to_string(ch.target_node) +
                     ", which has no mesh with morph targets");
        }
      } else if (node.has_matrix) {
        return bad(name + " animates node " + std::to_string(ch.target_node) +
                   ", which has a matrix (only TRS nodes may be animated)");
      }
      const size_t s = size_t(ch.sampler);
      if (components[s] != 0 && (components[s] != comps || element[s] != type)) {
        return bad(name + " uses sampler " + std::to_string(s) + " for " + ch.target_path +
                   ", but another channel uses it for a different kind of value");
      }
      components[s] = comps;
      element[s] = type;
      channel.sampler = uint32_t(s);
      channel.node = uint32_t(ch.target_node);
      anim.channels.push_back(channel);
    }
    bool any_key = false;
    for (size_t si = 0; si < in.samplers.size(); ++si) {
      AnimationSampler sampler;
      if (Status s = convert_sampler(in.samplers[si], aname + " sampler " + std::to_string(si), components[si],
                                     element[si], &sampler);
          !s) {
        return s;
      }
      const float first = sampler.input.front(), last = sampler.input.back();
      anim.start = any_key ? std::min(anim.start, first) : first;
      anim.end = any_key ? std::max(anim.end, last) : last;
      any_key = true;
      anim.samplers.push_back(std::move(sampler));
    }
    m_.animations.push_back(std::move(anim));
  }
  return {};
}

// `components` and `element` as the channels need them; 0 for a sampler
// no channel uses, which is read as its output accessor says.
Status Converter::convert_sampler(const tg::AnimationSampler& in, const std::string& name, uint32_t components,
                                  int element, AnimationSampler* out) const {
  if (in.interpolation == "LINEAR") {
    out->interpolation = Interpolation::kLinear;
  } else if (in.interpolation == "STEP") {
    out->interpolation = Interpolation::kStep;
  } else if (in.interpolation == "CUBICSPLINE") {
    out->interpolation = Interpolation::kCubicSpline;
  } else {
    return bad(name + " has interpolation " + quoted(in.interpolation) + ", not LINEAR, STEP or CUBICSPLINE");
  }
  CheckedAccessor input;
  if (Status s = check_accessor(in.input, name + " input", {TINYGLTF_TYPE_SCALAR}, Values::kFloat, limits_.max_indices,
                                &input);
      !s) {
    return s;
  }
  if (Status s = decode_floats(input, &out->input); !s) return s;
  for (size_t k = 0; k < out->input.size(); ++k) {
    if (!std::isfinite(out->input[k])) return bad(name + " input time " + std::to_string(k) + " is NaN or infinite");
    if (k > 0 && !(out->input[k] > out->input[k - 1])) {
      return bad(name + " input times are not strictly increasing: key " + std::to_string(k) + " is at " +
                 num(out->input[k]) + " s, key " + std::to_string(k - 1) + " at " + num(out->input[k - 1]) + " s");
    }
  }
  if (element == 0) {
    if (in.output < 0 || size_t(in.output) >= g_.accessors.size()) {
      return bad(name + " output refers to accessor " + std::to_string(in.output) + " but the file has " +
                 std::to_string(g_.accessors.size()));
    }
    element = g_.accessors[size_t(in.output)].type;
    components = type_components(element);
    if (components == 0 || components > 4) return bad(name + " output is " + type_name(element));
  }
  CheckedAccessor output;
  if (Status s = check_accessor(in.output, name + " output", {element}, Values::kReal, limits_.max_indices, &output);
      !s) {
    return s;
  }
  const uint64_t per_key = out->interpolation == Interpolation::kCubicSpline ? 3 : 1;
  const uint64_t expected = input.count * per_key * (element == TINYGLTF_TYPE_SCALAR ? components : 1);
  if (output.count != expected) {
    return bad(name + " has " + std::to_string(input.count) + " key times but " + std::to_string(output.count) +
               " output elements; " + std::to_string(expected) + " expected");
  }
  if (Status s = decode_floats(output, &out->output); !s) return s;
  for (size_t k = 0; k < out->output.size(); ++k) {
    if (!std::isfinite(out->output[k])) return bad(name + " output value " + std::to_string(k) + " is NaN or infinite");
  }
  out->components = components;
  return {};
}

}  // namespace tessera::scene::gltf
