// libFuzzer target for the OBJ loader. The input is an OBJ file, optionally
// followed by a line "#tessera-fuzz-mtl" and an MTL file: that part is
// written to fuzz.mtl in the target's private directory (and removed when
// absent, so one input never sees the last one's), beside the OBJ's own
// name, so that `mtllib fuzz.mtl` fuzzes the MTL parser too. The marker is
// an OBJ comment, so OBJ-only seeds need no marker. Built and run by
// scripts/fuzz.sh; its seeds join each test asset's .obj and .mtl so.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "scene_fuzz.hpp"

namespace {

constexpr std::string_view kMtlMarker = "\n#tessera-fuzz-mtl\n";

void write_or_remove(const std::string& path, std::string_view contents, bool present) {
  if (!present) {
    std::remove(path.c_str());
    return;
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file || std::fwrite(contents.data(), 1, contents.size(), file) != contents.size() || std::fclose(file) != 0) {
    std::perror("obj_fuzz: writing fuzz.mtl");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = tessera::fuzz::private_dir();
  static const std::string obj_path = dir + "/fuzz.obj";
  static const std::string mtl_path = dir + "/fuzz.mtl";
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t marker = input.find(kMtlMarker);
  const bool has_mtl = marker != std::string_view::npos;
  const std::string_view obj = has_mtl ? input.substr(0, marker) : input;
  write_or_remove(mtl_path, has_mtl ? input.substr(marker + kMtlMarker.size()) : std::string_view(), has_mtl);
  const tessera::scene::LoadLimits limits{};
  tessera::fuzz::check_outcome(tessera::scene::load_obj_from_memory(obj, obj_path, limits), obj_path, limits);
  return 0;
}
