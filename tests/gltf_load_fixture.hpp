// What the glTF loader tests share: the sample models' folder
// (tests/assets/gltf), and loading a file or bytes with the test failing on
// an error. Files are built with gltf_builder.hpp. Included by
// gltf_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "gltf_builder.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene::gltf_fixture {

namespace fs = std::filesystem;
using test_gltf::Bytes;
using test_gltf::glb_with;

inline const fs::path kAssets = fs::path(TESSERA_TEST_ASSETS_DIR) / "gltf";

inline std::string asset(const std::string& relative) { return (kAssets / relative).string(); }

inline Model load_ok(const std::string& path) {
  Result<Model> model = load_gltf(path);
  EXPECT_TRUE(model.ok()) << path << ": " << (model.ok() ? "" : model.error().message);
  return model.ok() ? std::move(model).value() : Model{};
}

inline Model load_memory_ok(const std::vector<uint8_t>& bytes, const std::string& name = "memory.glb") {
  Result<Model> model = load_gltf_from_memory(test_gltf::as_bytes(bytes), name);
  EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error().message);
  return model.ok() ? std::move(model).value() : Model{};
}

}  // namespace tessera::scene::gltf_fixture
