// `tessera info [FILE]`: what a glTF or OBJ file holds (nodes, meshes,
// primitives, materials, textures, skins, animations, cameras, lights,
// extensions), or without FILE the SIMD targets this build runs here.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli_options.hpp"
#include "tessera/device.hpp"
#include "tessera/scene.hpp"

namespace tessera::app {

namespace {

// What a glTF or OBJ file holds, as `tessera info FILE` prints it.
int info_file(const std::string& path) {
  auto loaded = scene::load_scene(path);
  if (!loaded) fail(loaded.error().message);
  const scene::Model& m = *loaded;
  uint64_t triangles = 0, vertices = 0, primitives = 0;
  std::map<Topology, uint64_t> modes;
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      ++primitives;
      vertices += p.vertex_count;
      const uint64_t n = p.indices.empty() ? p.vertex_count : p.indices.size();
      ++modes[p.topology];
      if (p.topology == Topology::kTriangleList) triangles += n / 3;
      if ((p.topology == Topology::kTriangleStrip || p.topology == Topology::kTriangleFan) && n >= 3) triangles += n - 2;
    }
  std::printf("%s: %s\n", path.c_str(), m.format.c_str());
  std::printf("scenes: %zu (default %d)\n", m.scenes.size(), m.default_scene);
  for (size_t i = 0; i < m.scenes.size(); ++i)
    std::printf("  scene %zu '%s': %zu root node(s)\n", i, m.scenes[i].name.c_str(), m.scenes[i].nodes.size());
  std::printf("nodes: %zu\n", m.nodes.size());
  std::printf("meshes: %zu, primitives: %llu, vertices: %llu, triangles: %llu\n", m.meshes.size(),
              (unsigned long long)primitives, (unsigned long long)vertices, (unsigned long long)triangles);
  for (size_t i = 0; i < m.meshes.size(); ++i) {
    const auto& mesh = m.meshes[i];
    std::printf("  mesh %zu '%s':", i, mesh.name.c_str());
    for (const auto& p : mesh.primitives) {
      std::printf(" [%u vertices, %zu indices, %zu UV set(s)%s%s%s%s, material %d", p.vertex_count, p.indices.size(),
                  p.texcoords.size(), p.normals.empty() ? "" : ", normals", p.colors.empty() ? "" : ", colours",
                  p.tangents.empty() ? "" : (p.tangents_generated ? ", tangents (generated)" : ", tangents"),
                  p.joints.empty() ? "" : ", skinned", p.material);
      if (!p.targets.empty()) std::printf(", %zu morph target(s)", p.targets.size());
      std::printf("]");
    }
    std::printf("\n");
  }
  static const char* kAlpha[] = {"OPAQUE", "MASK", "BLEND"};
  std::printf("materials: %zu\n", m.materials.size());
  for (size_t i = 0; i < m.materials.size(); ++i) {
    const auto& mat = m.materials[i];
    std::printf("  material %zu '%s': %s%s%s, base colour (%.3g %.3g %.3g %.3g)", i, mat.name.c_str(),
                kAlpha[int(mat.alpha_mode)], mat.double_sided ? ", double-sided" : "", mat.unlit ? ", unlit" : "",
                mat.base_color_factor.x, mat.base_color_factor.y, mat.base_color_factor.z, mat.base_color_factor.w);
    const std::pair<const char*, const scene::TextureUse*> uses[] = {
        {"base colour", &mat.base_color}, {"metallic-roughness", &mat.metallic_roughness}, {"normal", &mat.normal},
        {"occlusion", &mat.occlusion},    {"emissive", &mat.emissive},                     {"specular", &mat.specular},
        {"bump", &mat.bump}};
    for (const auto& [name, use] : uses)
      if (use->valid()) std::printf(", %s texture %d (UV %u)", name, use->texture, use->texcoord);
    std::printf("\n");
  }
  std::printf("textures: %zu, images: %zu\n", m.textures.size(), m.images.size());
  for (size_t i = 0; i < m.images.size(); ++i)
    std::printf("  image %zu '%s': %ux%u\n", i, m.images[i].name.c_str(), m.images[i].image.width,
                m.images[i].image.height);
  std::printf("skins: %zu\n", m.skins.size());
  for (size_t i = 0; i < m.skins.size(); ++i)
    std::printf("  skin %zu '%s': %zu joints\n", i, m.skins[i].name.c_str(), m.skins[i].joints.size());
  std::printf("animations: %zu\n", m.animations.size());
  for (size_t i = 0; i < m.animations.size(); ++i)
    std::printf("  animation %zu '%s': %.3f s (%.3f to %.3f), %zu channel(s)\n", i, m.animations[i].name.c_str(),
                m.animations[i].end - m.animations[i].start, m.animations[i].start, m.animations[i].end,
                m.animations[i].channels.size());
  std::printf("cameras: %zu\n", m.cameras.size());
  for (size_t i = 0; i < m.cameras.size(); ++i) {
    const auto& c = m.cameras[i];
    if (c.type == scene::Camera::Type::kPerspective)
      std::printf("  camera %zu '%s': perspective, yfov %.4g rad, znear %.4g, zfar %s\n", i, c.name.c_str(), c.yfov,
                  c.znear, c.zfar > 0 ? std::to_string(c.zfar).c_str() : "infinite");
    else
      std::printf("  camera %zu '%s': orthographic, xmag %.4g, ymag %.4g, znear %.4g, zfar %.4g\n", i,
                  c.name.c_str(), c.xmag, c.ymag, c.znear, c.zfar);
  }
  static const char* kLight[] = {"directional", "point", "spot"};
  std::printf("lights: %zu\n", m.lights.size());
  for (size_t i = 0; i < m.lights.size(); ++i)
    std::printf("  light %zu '%s': %s, intensity %.4g\n", i, m.lights[i].name.c_str(), kLight[int(m.lights[i].type)],
                m.lights[i].intensity);
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
    return s.empty() ? std::string("none") : s;
  };
  std::printf("extensions used: %s\n", list(m.extensions_used).c_str());
  std::printf("extensions not supported (ignored): %s\n", list(m.extensions_unsupported).c_str());
  for (const auto& w : m.warnings) std::printf("warning: %s\n", w.c_str());
  return 0;
}

int list_simd_targets() {
  std::printf("SIMD targets runnable here, widest first:");
  for (auto t : {SimdTarget::kAVX512, SimdTarget::kAVX2, SimdTarget::kSSE4, SimdTarget::kNEON}) {
    if (Device::create({.threads = 1, .simd = t})) std::printf(" %s", to_string(t));
  }
  std::printf("\n");
  return 0;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("info", "what a glTF or OBJ file holds, or the SIMD targets here");
  cmd->footer(
      "With a glTF or OBJ file: what was loaded from it (nodes, meshes,\n"
      "primitives, triangles, materials, textures, skins, animations, cameras,\n"
      "lights, extensions). Without: the SIMD targets this build has and this\n"
      "CPU runs.");
  cmd->add_option("FILE", *path, "the scene file")->type_name("");
  return [path, cmd] {
    refuse_extras(*cmd, "tessera info --help");
    return path->empty() ? list_simd_targets() : info_file(*path);
  };
}

}  // namespace tessera::app
