// libFuzzer target for the OBJ loader. The input is an OBJ file, optionally
// followed by a line "#tessera-fuzz-mtl" and an MTL file: that part is
// written to fuzz.mtl in the target's private directory (and removed when
// absent, so one input never sees the last one's), beside the OBJ's own
// name, so that `mtllib fuzz.mtl` fuzzes the MTL parser too. The marker is
// an OBJ comment, so OBJ-only seeds need no marker. The directory also
// holds a valid 2 x 2 PNG, fuzz.png, for the MTL's texture maps to name.
// Built and run by scripts/fuzz.sh, whose seeds join each test asset's
// .obj and .mtl so and point their maps at fuzz.png.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "scene_fuzz.hpp"

namespace {

constexpr std::string_view kMtlMarker = "\n#tessera-fuzz-mtl\n";

// 2 x 2 RGBA, 8 bits, one IDAT (fuzz/seeds/make_seeds.py's PNG).
constexpr unsigned char kPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
    0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x72, 0xb6, 0x0d, 0x24, 0x00, 0x00, 0x00,
    0x15, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8, 0xcf, 0xc0, 0xf0, 0x1f, 0x0c, 0x81, 0x74, 0xc3, 0xff,
    0xff, 0xff, 0x19, 0x00, 0x46, 0x4e, 0x08, 0x79, 0xb3, 0xa2, 0x43, 0xde, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45,
    0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

void write_or_remove(const std::string& path, std::string_view contents, bool present) {
  if (!present) {
    std::remove(path.c_str());
    return;
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file || std::fwrite(contents.data(), 1, contents.size(), file) != contents.size() || std::fclose(file) != 0) {
    std::perror(("obj_fuzz: writing " + path).c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = tessera::fuzz::private_dir();
  static const std::string obj_path = dir + "/fuzz.obj";
  static const std::string mtl_path = dir + "/fuzz.mtl";
  static const bool png_written = [] {
    write_or_remove(dir + "/fuzz.png", std::string_view(reinterpret_cast<const char*>(kPng), sizeof kPng), true);
    return true;
  }();
  (void)png_written;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t marker = input.find(kMtlMarker);
  const bool has_mtl = marker != std::string_view::npos;
  const std::string_view obj = has_mtl ? input.substr(0, marker) : input;
  write_or_remove(mtl_path, has_mtl ? input.substr(marker + kMtlMarker.size()) : std::string_view(), has_mtl);
  const tessera::scene::LoadLimits limits{};
  tessera::fuzz::check_outcome(tessera::scene::load_obj_from_memory(obj, obj_path, limits), obj_path, limits);
  return 0;
}
