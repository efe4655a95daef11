// load_scene (scene.hpp): a scene file by its extension, .gltf and .glb to
// load_gltf (which then tells the two apart by content), .obj to load_obj.
// What `tessera render FILE` and `tessera info FILE` call.
#include <string>

#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot);
  for (char& c : ext) {
    if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  }
  return ext;
}

}  // namespace

Result<Model> load_scene(const std::string& path, const LoadLimits& limits) {
  const std::string ext = lower_extension(path);
  if (ext == ".gltf" || ext == ".glb") return load_gltf(path, limits);
  if (ext == ".obj") return load_obj(path, limits);
  return make_error(ErrorCode::kUnsupported, "'" + path + "': unknown scene format" +
                                                 (ext.empty() ? "" : " '" + ext + "'") +
                                                 ": the extensions accepted are .gltf, .glb and .obj");
}

}  // namespace tessera::scene
