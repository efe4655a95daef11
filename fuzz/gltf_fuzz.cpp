// libFuzzer target for the glTF loader: the input is the bytes of a .glb or
// a .gltf (load_gltf_from_memory tells them apart by their first bytes),
// named as a file in an empty private directory, so that external buffer
// and image URIs fail cleanly. Each outcome goes through the oracle of
// scene_fuzz.hpp. Built and run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <span>

#include "scene_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = tessera::fuzz::private_dir() + "/fuzz.glb";
  const tessera::scene::LoadLimits limits{};
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  tessera::fuzz::check_outcome(tessera::scene::load_gltf_from_memory(bytes, path, limits), path, limits);
  return 0;
}
