// What the glTF loader's files share (private to src/scene): the GLB
// container (gltf_glb.cpp), checked accessors (gltf_accessors.cpp) and the
// Converter from a parsed tinygltf::Model into a scene::Model
// (gltf_convert.cpp, gltf_convert_mesh.cpp). gltf_loader.cpp reads the file,
// runs tinygltf over it and then these, for load_gltf and
// load_gltf_from_memory.
#pragma once

#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/scene.hpp"

namespace tessera::scene::gltf {

namespace tg = tinygltf;

// GLB (glTF 2.0 "Binary glTF"): a 12-byte header (magic, version, total
// length), then chunks of an 8-byte header (length, type) and data; all
// little-endian, chunk data 4-byte aligned.
constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"

// TEXCOORD_n, JOINTS_n, WEIGHTS_n and texCoord set numbers above this are
// ignored (with a warning) rather than grown into arrays.
constexpr uint32_t kMaxAttributeSet = 15;

inline uint32_t read_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// A string from the file, cut to a length that keeps a message one line.
std::string quoted(std::string_view s);

inline bool finite(double v) { return std::isfinite(v); }

// A number from the file as a message shows it: shortest round trip of
// its float, not std::to_string's six decimals.
std::string num(double v);

// "first..end" of `length` bytes at `offset`; the end is computed without
// wrapping, as offsets come from the file.
std::string byte_range(uint64_t offset, uint64_t length);

// ---------------------------------------------------------------------------
// The GLB container (gltf_glb.cpp), checked before tinygltf sees it
// (tinygltf 2.7's own checks let an unaligned JSON chunk through and
// miscount the BIN chunk's header).

struct GlbChunks {
  std::span<const uint8_t> json;
  std::span<const uint8_t> bin;
  bool has_bin = false;
  // True when the file is exactly a header, JSON and (optionally) BIN, the
  // only layout tinygltf reads; otherwise it gets a copy in that layout.
  bool plain = true;
};

// The header's length must equal the file's size. The specification
// defines it as the length of the whole file: a larger value means the file
// was cut short, a smaller one leaves bytes that belong to no chunk, which
// is how a corrupt header or two files run together look.
Result<GlbChunks> split_glb(std::span<const uint8_t> bytes, const std::string& file);

// A GLB of just the JSON and BIN chunks, for tinygltf.
std::vector<uint8_t> plain_glb(const GlbChunks& chunks);

// ---------------------------------------------------------------------------
// Files: the .gltf or .glb itself, and the buffers and images it names
// (gltf_loader.cpp).

// What tinygltf's file-system callbacks see: files are looked up only in
// the directory of the .gltf (tinygltf would also try the current
// directory), the size limit holds for every file, and every failure is
// kept so that the error can say which file and why.
struct FileAccess {
  std::string base_dir;
  uint64_t max_file_bytes = 0;
  struct Failure {
    std::string path, why;
  };
  std::vector<Failure> failures;

  // What tinygltf's JoinPath puts before a name in base_dir.
  std::string prefix() const { return base_dir.empty() || base_dir.back() == '/' ? base_dir : base_dir + "/"; }
  bool in_base_dir(const std::string& path) const { return path.compare(0, prefix().size(), prefix()) == 0; }
  // `path` as the file names it, without base_dir.
  std::string relative(const std::string& path) const {
    return in_base_dir(path) ? path.substr(prefix().size()) : path;
  }
  // The failure about `uri` (as the file writes it), or null.
  const Failure* failure_for(const std::string& uri) const;
};

// ---------------------------------------------------------------------------
// Accessors (gltf_accessors.cpp).

uint32_t component_bytes(int type);
const char* component_name(int type);
const char* type_name(int type);
uint32_t type_components(int type);
// One component as a double: exact for every glTF component type.
double raw_component(const uint8_t* p, int type);
// glTF's normalized integers ("Animations" and "Meshes"): unsigned c / max,
// signed max(c / max, -1) so that both -128 and -127 give -1.
float normalized_value(double c, int type);

// What a use of an accessor accepts.
enum class Values : uint8_t {
  kFloat,      // FLOAT only (key times, inverse bind matrices)
  kReal,       // FLOAT or any integer type: normalized ones mapped to [0, 1] or [-1, 1], others as
               // their values (KHR_mesh_quantization)
  kUnsigned,   // UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, not normalized (indices)
  kJointIndex  // UNSIGNED_BYTE or UNSIGNED_SHORT, not normalized (JOINTS_n)
};

// An accessor whose every byte read has been checked to lie inside its
// buffer views.
struct CheckedAccessor {
  int component_type = 0;
  bool normalized = false;
  uint32_t components = 0;
  uint64_t count = 0;
  const uint8_t* data = nullptr;  // null: zeros (no bufferView)
  uint64_t stride = 0;
  // Sparse substitution: `sparse_count` indices (strictly increasing, each
  // below count) and as many tightly packed elements.
  uint64_t sparse_count = 0;
  const uint8_t* sparse_indices = nullptr;
  int sparse_index_type = 0;
  const uint8_t* sparse_values = nullptr;

  uint64_t sparse_index(uint64_t i) const {
    const uint32_t size = component_bytes(sparse_index_type);
    return uint64_t(raw_component(sparse_indices + i * size, sparse_index_type));
  }
};

// Buffer views and accessors of a parsed file, checked before any byte is
// read; the base of the Converter.
class Accessors {
 public:
  Accessors(const std::string& file, const LoadLimits& limits, const tg::Model& g)
      : file_(file), limits_(limits), g_(g) {}

 protected:
  Error bad(const std::string& what) const { return make_error(ErrorCode::kMalformed, file_ + ": " + what); }
  Error too_big(const std::string& what) const { return make_error(ErrorCode::kInvalidSize, file_ + ": " + what); }

  // Every buffer view inside its buffer, with a valid stride.
  Status check_buffer_views() const;

  const uint8_t* view_data(size_t view) const {
    const tg::BufferView& v = g_.bufferViews[view];
    return g_.buffers[size_t(v.buffer)].data.data() + v.byteOffset;
  }

  // Checks accessor `index`, used as `use`, against `types` (its allowed
  // element types), `values` and `max_count`, and every byte it reads
  // against its buffer views; `out` then reads it safely.
  Status check_accessor(int index, const std::string& use, std::initializer_list<int> types, Values values,
                        uint64_t max_count, CheckedAccessor* out) const;

  Status check_sparse(const tg::Accessor& a, const std::string& name, uint64_t element, CheckedAccessor* c) const;

  // Calls store(element, component, raw) for every component of every
  // element, the base first and then the sparse substitutions over it (a
  // base without a buffer view is zeros, which the caller's arrays start
  // as, so it is skipped). `raw` is the component as stored, exact in a
  // double.
  template <class Store>
  static void for_each_component(const CheckedAccessor& c, Store store) {
    const uint32_t csize = component_bytes(c.component_type);
    if (c.data) {
      for (uint64_t i = 0; i < c.count; ++i) {
        const uint8_t* element = c.data + i * c.stride;
        for (uint32_t k = 0; k < c.components; ++k)
          store(size_t(i), k, raw_component(element + k * csize, c.component_type));
      }
    }
    for (uint64_t i = 0; i < c.sparse_count; ++i) {
      const uint8_t* element = c.sparse_values + i * c.components * csize;
      const size_t at = size_t(c.sparse_index(i));
      for (uint32_t k = 0; k < c.components; ++k) store(at, k, raw_component(element + k * csize, c.component_type));
    }
  }

  static float as_float(const CheckedAccessor& c, double raw) {
    return c.normalized ? normalized_value(raw, c.component_type) : float(raw);
  }

  // Makes `out` `size` long, or says it cannot.
  template <class T>
  static Status allocate(std::vector<T>* out, uint64_t size, const T& fill) {
    try {
      out->assign(size_t(size), fill);
    } catch (const std::bad_alloc&) {
      return make_error(ErrorCode::kOutOfMemory,
                        "out of memory decoding an accessor of " + std::to_string(size) + " values");
    }
    return {};
  }

  // The accessor as floats, count x components.
  static Status decode_floats(const CheckedAccessor& c, std::vector<float>* out);

  // The accessor's integers (indices, joints), count x components.
  static Status decode_integers(const CheckedAccessor& c, std::vector<uint32_t>* out);

  template <class V>
  static void set_component(V& v, uint32_t k, float f) {
    if (k == 0) v.x = f;
    if (k == 1) v.y = f;
    if constexpr (requires { v.z; }) {
      if (k == 2) v.z = f;
    }
    if constexpr (requires { v.w; }) {
      if (k == 3) v.w = f;
    }
  }

  // Reads a vertex attribute of `vertices` elements straight into
  // Vec2f/Vec3f/Vec4f (no float array in between, so a big attribute is
  // allocated once); a VEC3 read into Vec4f (COLOR_0) gets w = 1.
  template <class V>
  Status read_vectors(int index, const std::string& use, std::initializer_list<int> types, Values values,
                      uint64_t vertices, std::vector<V>* out) const {
    CheckedAccessor c;
    if (Status s = check_accessor(index, use, types, values, limits_.max_vertices, &c); !s) return s;
    if (c.count != vertices) {
      return bad("accessor " + std::to_string(index) + " (" + use + ") has " + std::to_string(c.count) +
                 " elements but the primitive has " + std::to_string(vertices) + " vertices");
    }
    V fill{};
    if constexpr (requires { fill.w; }) fill.w = c.components < 4 ? 1.0f : 0.0f;
    if (Status s = allocate(out, c.count, fill); !s) return s;
    for_each_component(c, [&](size_t i, uint32_t k, double raw) { set_component((*out)[i], k, as_float(c, raw)); });
    return {};
  }

  const std::string& file_;
  const LoadLimits& limits_;
  const tg::Model& g_;
};

// ---------------------------------------------------------------------------
// The conversion of a parsed tinygltf::Model: run() validates and converts
// every part, in an order where each part's references are already known.

class Converter : private Accessors {
 public:
  Converter(const std::string& file, const LoadLimits& limits, const tg::Model& g, Model* out)
      : Accessors(file, limits, g), m_(*out) {}

  Status run();

  const FileAccess* access_ = nullptr;

 private:
  void warn(const std::string& what) { m_.warnings.push_back(file_ + ": " + what); }

  // gltf_convert.cpp: extensions, nodes and scenes, cameras and lights,
  // textures and materials, images.
  Status check_extensions();
  Status numbers(const std::vector<double>& values, size_t expected, const std::string& what, float* out) const;
  Status convert_nodes();
  Status convert_scenes();
  Status check_node_references() const;
  Status convert_cameras();
  Status convert_lights();
  Status convert_textures();
  Status ext_number(const tg::Value& object, const char* key, const std::string& what, float* out) const;
  Status ext_vec2(const tg::Value& object, const char* key, const std::string& what, Vec2f* out) const;
  Status texture_use(const std::string& what, int index, int texcoord, double scale, const tg::ExtensionMap& ext,
                     TextureUse* out) const;
  Status convert_materials();
  Status convert_images();

  // gltf_convert_mesh.cpp: meshes and their primitives, skins, animations.
  size_t target_count(size_t mesh) const;
  Status convert_meshes();
  Status convert_primitive(const tg::Primitive& in, const std::string& name, Primitive* out, bool* skipped);
  Status read_joints(int index, const std::string& use, uint64_t vertices,
                     std::vector<std::array<uint16_t, 4>>* out) const;
  Status convert_skins();
  Status convert_animations();
  Status convert_sampler(const tg::AnimationSampler& in, const std::string& name, uint32_t components, int element,
                         AnimationSampler* out) const;

  Model& m_;
};

}  // namespace tessera::scene::gltf
