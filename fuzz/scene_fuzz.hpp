// Shared by the scene loaders' libFuzzer targets (gltf_fuzz.cpp,
// obj_fuzz.cpp): a private empty directory to name the input from, so that
// every relative reference a fuzzed file makes fails cleanly, and the
// oracle run on each outcome. A loaded Model must keep what scene.hpp and
// animation.hpp promise the code downstream (every index in range, every
// array as long as its count, the node hierarchy a forest), and posing it
// must not crash; an error must name the file. A broken promise aborts, so
// libFuzzer records the input as a crash.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "tessera/animation.hpp"
#include "tessera/scene.hpp"

namespace tessera::fuzz {

// A fresh directory under $TMPDIR (mkdtemp), one per fuzzing process, so
// that parallel jobs never see each other's files; removed at exit. The
// loaders resolve references against the input's path, and here they find
// only what the target itself writes (obj_fuzz's MTL file) or nothing.
inline const std::string& private_dir() {
  // Never destroyed, so that the atexit handler can still read it.
  static const std::string& dir = *new std::string([] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/tessera-fuzz-XXXXXX";
    if (!::mkdtemp(pattern.data())) {
      std::perror("tessera fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(private_dir(), ignored);
    });
    return pattern;
  }());
  return dir;
}

[[noreturn]] inline void broken(const std::string& what) {
  std::fprintf(stderr, "tessera fuzz: broken promise: %s\n", what.c_str());
  std::abort();
}

inline void expect(bool holds, const std::string& what) {
  if (!holds) broken(what);
}

inline bool in_range(int64_t index, size_t size) { return index >= 0 && uint64_t(index) < size; }
inline bool none_or_in_range(int64_t index, size_t size) { return index == -1 || in_range(index, size); }

template <class Array>
void expect_count(const Array& array, uint32_t count, const std::string& what) {
  expect(array.empty() || array.size() == count,
         what + " holds " + std::to_string(array.size()) + " entries for " + std::to_string(count) +
             " vertices");
}

inline void check_texture_use(const scene::Model& model, const scene::TextureUse& use,
                              const std::string& what) {
  expect(none_or_in_range(use.texture, model.textures.size()),
         what + " names texture " + std::to_string(use.texture));
}

// The nodes: indices in range, parent and children agreeing, and no cycle
// (animation.hpp's update_world relies on the hierarchy being a forest).
inline void check_nodes(const scene::Model& model) {
  const size_t n = model.nodes.size();
  for (size_t i = 0; i < n; ++i) {
    const scene::Node& node = model.nodes[i];
    const std::string name = "node " + std::to_string(i);
    expect(none_or_in_range(node.parent, n), name + " has parent " + std::to_string(node.parent));
    expect(none_or_in_range(node.mesh, model.meshes.size()), name + " has mesh " + std::to_string(node.mesh));
    expect(none_or_in_range(node.skin, model.skins.size()), name + " has skin " + std::to_string(node.skin));
    expect(none_or_in_range(node.camera, model.cameras.size()),
           name + " has camera " + std::to_string(node.camera));
    expect(none_or_in_range(node.light, model.lights.size()), name + " has light " + std::to_string(node.light));
    for (uint32_t child : node.children) {
      expect(child < n, name + " has child " + std::to_string(child));
      expect(model.nodes[child].parent == int64_t(i),
             name + " lists child " + std::to_string(child) + ", whose parent is " +
                 std::to_string(model.nodes[child].parent));
    }
    if (node.parent >= 0) {
      const auto& siblings = model.nodes[size_t(node.parent)].children;
      size_t listed = 0;
      for (uint32_t c : siblings) listed += c == i;
      expect(listed == 1, name + " appears " + std::to_string(listed) + " times among its parent's children");
    }
    // A chain of parents longer than the node count has a cycle.
    int64_t up = node.parent;
    for (size_t steps = 0; up >= 0; ++steps) {
      expect(steps < n, name + " is on a cycle of parents");
      up = model.nodes[size_t(up)].parent;
    }
    if (!node.weights.empty()) {
      expect(node.mesh >= 0 && node.weights.size() == model.meshes[size_t(node.mesh)].weights.size(),
             name + " has " + std::to_string(node.weights.size()) + " morph weights, its mesh another count");
    }
  }
}

inline void check_primitive(const scene::Model& model, const scene::Primitive& p, const std::string& name,
                            const scene::LoadLimits& limits) {
  const uint32_t count = p.vertex_count;
  expect(count <= limits.max_vertices, name + " has " + std::to_string(count) + " vertices, over the limit");
  expect(p.indices.size() <= limits.max_indices, name + " has more indices than the limit");
  expect_count(p.positions, count, name + " positions");
  expect_count(p.normals, count, name + " normals");
  expect_count(p.tangents, count, name + " tangents");
  expect_count(p.colors, count, name + " colors");
  for (size_t s = 0; s < p.texcoords.size(); ++s)
    expect_count(p.texcoords[s], count, name + " TEXCOORD_" + std::to_string(s));
  for (size_t s = 0; s < p.joints.size(); ++s) expect_count(p.joints[s], count, name + " JOINTS_" + std::to_string(s));
  for (size_t s = 0; s < p.weights.size(); ++s)
    expect_count(p.weights[s], count, name + " WEIGHTS_" + std::to_string(s));
  expect(p.targets.size() <= limits.max_morph_targets, name + " has more morph targets than the limit");
  for (size_t t = 0; t < p.targets.size(); ++t) {
    const std::string target = name + " target " + std::to_string(t);
    expect_count(p.targets[t].positions, count, target + " positions");
    expect_count(p.targets[t].normals, count, target + " normals");
    expect_count(p.targets[t].tangents, count, target + " tangents");
  }
  for (size_t i = 0; i < p.indices.size(); ++i)
    expect(p.indices[i] < count, name + " index " + std::to_string(i) + " is " + std::to_string(p.indices[i]) +
                                     ", of " + std::to_string(count) + " vertices");
  expect(none_or_in_range(p.material, model.materials.size()),
         name + " has material " + std::to_string(p.material));
  // Joint indices past the skin's joints are not a broken promise: the
  // scene shader clamps them to the last joint (scene_shader.cpp).
}

inline uint32_t expected_components(const scene::Model& model, const scene::AnimationChannel& channel) {
  switch (channel.path) {
    case scene::AnimPath::kTranslation:
    case scene::AnimPath::kScale:
      return 3;
    case scene::AnimPath::kRotation:
      return 4;
    case scene::AnimPath::kWeights: {
      const scene::Node& node = model.nodes[channel.node];
      return node.mesh < 0 ? 0 : uint32_t(model.meshes[size_t(node.mesh)].weights.size());
    }
  }
  return 0;
}

inline void check_animations(const scene::Model& model) {
  for (size_t a = 0; a < model.animations.size(); ++a) {
    const scene::Animation& animation = model.animations[a];
    const std::string name = "animation " + std::to_string(a);
    for (size_t s = 0; s < animation.samplers.size(); ++s) {
      const scene::AnimationSampler& sampler = animation.samplers[s];
      const std::string sname = name + " sampler " + std::to_string(s);
      const uint64_t per_key =
          uint64_t(sampler.components) * (sampler.interpolation == scene::Interpolation::kCubicSpline ? 3 : 1);
      expect(sampler.output.size() == sampler.input.size() * per_key,
             sname + " has " + std::to_string(sampler.output.size()) + " output floats for " +
                 std::to_string(sampler.input.size()) + " keys of " + std::to_string(per_key));
      for (size_t k = 0; k < sampler.input.size(); ++k) {
        expect(std::isfinite(sampler.input[k]), sname + " key time " + std::to_string(k) + " is not finite");
        expect(k == 0 || sampler.input[k - 1] < sampler.input[k],
               sname + " key times do not increase at " + std::to_string(k));
      }
    }
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const scene::AnimationChannel& channel = animation.channels[c];
      const std::string cname = name + " channel " + std::to_string(c);
      expect(channel.sampler < animation.samplers.size(), cname + " has sampler " + std::to_string(channel.sampler));
      expect(channel.node < model.nodes.size(), cname + " targets node " + std::to_string(channel.node));
      expect(animation.samplers[channel.sampler].components == expected_components(model, channel),
             cname + " samples " + std::to_string(animation.samplers[channel.sampler].components) +
                 " components for a path of " + std::to_string(expected_components(model, channel)));
    }
    expect(!(animation.end < animation.start), name + " ends before it starts");
  }
}

// Everything a successfully loaded Model promises.
inline void check_model(const scene::Model& model, const std::string& path, const scene::LoadLimits& limits) {
  expect(model.path == path, "the model's path is '" + model.path + "', not the one given");
  check_nodes(model);
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const scene::Mesh& mesh = model.meshes[m];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const std::string name = "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      check_primitive(model, mesh.primitives[p], name, limits);
      expect(mesh.primitives[p].targets.size() == mesh.weights.size(),
             name + " has " + std::to_string(mesh.primitives[p].targets.size()) + " morph targets and its mesh " +
                 std::to_string(mesh.weights.size()) + " weights");
    }
  }
  for (size_t i = 0; i < model.materials.size(); ++i) {
    const scene::Material& m = model.materials[i];
    const std::string name = "material " + std::to_string(i);
    for (const scene::TextureUse* use : {&m.base_color, &m.metallic_roughness, &m.normal, &m.occlusion, &m.emissive,
                                         &m.specular, &m.bump})
      check_texture_use(model, *use, name);
  }
  for (size_t i = 0; i < model.textures.size(); ++i)
    expect(none_or_in_range(model.textures[i].image, model.images.size()),
           "texture " + std::to_string(i) + " has image " + std::to_string(model.textures[i].image));
  for (size_t i = 0; i < model.images.size(); ++i) {
    const Image& image = model.images[i].image;
    const std::string name = "image " + std::to_string(i);
    expect(image.width <= limits.max_image_side && image.height <= limits.max_image_side, name + " is over the limit");
    expect(image.channels == 4, name + " has " + std::to_string(image.channels) + " channels, not RGBA");
    expect(image.pixels.size() == uint64_t(image.width) * image.height * image.channels,
           name + " holds " + std::to_string(image.pixels.size()) + " bytes for its size");
  }
  for (size_t i = 0; i < model.skins.size(); ++i) {
    const scene::Skin& skin = model.skins[i];
    const std::string name = "skin " + std::to_string(i);
    expect(skin.joints.size() <= limits.max_joints, name + " has more joints than the limit");
    expect(skin.inverse_bind.size() == skin.joints.size(), name + " has an inverse bind matrix count unlike its joints'");
    for (uint32_t j : skin.joints) expect(j < model.nodes.size(), name + " has joint node " + std::to_string(j));
    expect(none_or_in_range(skin.skeleton, model.nodes.size()), name + " has skeleton " + std::to_string(skin.skeleton));
  }
  check_animations(model);
  for (size_t s = 0; s < model.scenes.size(); ++s)
    for (uint32_t node : model.scenes[s].nodes)
      expect(node < model.nodes.size(), "scene " + std::to_string(s) + " has node " + std::to_string(node));
  expect(model.scenes.empty() || in_range(model.default_scene, model.scenes.size()),
         "the default scene is " + std::to_string(model.default_scene));
}

// What the renderer does with a model before drawing it: the rest pose,
// each animation at its start, middle and end (and outside them), every
// skin's joint matrices and every scene's bounds. Only crashes and
// sanitizer reports count here; the values are animation_test's business.
inline void pose_model(const scene::Model& model) {
  scene::Pose pose = scene::rest_pose(model);
  for (uint32_t a = 0; a < model.animations.size(); ++a) {
    const scene::Animation& animation = model.animations[a];
    for (float t : {animation.start - 1.0f, animation.start, 0.5f * (animation.start + animation.end), animation.end,
                    animation.end + 1.0f})
      scene::animate(model, a, t, &pose);
  }
  for (uint32_t s = 0; s < model.skins.size(); ++s) (void)scene::joint_matrices(model, s, pose);
  for (uint32_t s = 0; s < model.scenes.size(); ++s) {
    Vec3f lo, hi;
    (void)scene::scene_bounds(model, s, pose, &lo, &hi);
  }
}

// The oracle for one outcome of a load of `path` (a file in private_dir()).
inline void check_outcome(const Result<scene::Model>& loaded, const std::string& path,
                          const scene::LoadLimits& limits) {
  // TESSERA_FUZZ_VERBOSE=1 says what became of each input, to see how deep
  // a seed gets.
  static const bool verbose = std::getenv("TESSERA_FUZZ_VERBOSE") != nullptr;
  if (verbose) {
    if (loaded) {
      const scene::Model& m = loaded.value();
      std::fprintf(stderr, "tessera fuzz: loaded %zu nodes, %zu meshes, %zu materials, %zu images, %zu skins, "
                   "%zu animations, %zu warnings\n", m.nodes.size(), m.meshes.size(), m.materials.size(),
                   m.images.size(), m.skins.size(), m.animations.size(), m.warnings.size());
      for (const std::string& w : m.warnings) std::fprintf(stderr, "tessera fuzz:   warning: %s\n", w.c_str());
    } else {
      std::fprintf(stderr, "tessera fuzz: error: %s\n", loaded.error().message.c_str());
    }
  }
  if (!loaded) {
    const std::string file = std::filesystem::path(path).stem().string();
    expect(loaded.error().message.find(file) != std::string::npos,
           "the error '" + loaded.error().message + "' does not name the file");
    return;
  }
  check_model(loaded.value(), path, limits);
  pose_model(loaded.value());
}

}  // namespace tessera::fuzz
