// glTF 2.0 into a scene::Model (scene.hpp's load_gltf): the GLB container
// is checked here, the JSON is parsed by Debian's tinygltf, and everything
// the JSON says is validated and decoded by the code below: buffer views and
// accessors (every component type, normalization, strides, sparse), meshes,
// materials and textures, decoded images, nodes, skins, animations, cameras
// and KHR_lights_punctual. Called by load_scene and the fuzz target; nothing
// half-loaded escapes: any problem is an Error naming the file and the part.
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "present/whole_file.hpp"
#include "tessera/scene.hpp"

namespace tessera::scene {
namespace {

namespace tg = tinygltf;

// GLB (glTF 2.0 "Binary glTF"): a 12-byte header (magic, version, total
// length), then chunks of an 8-byte header (length, type) and data; all
// little-endian, chunk data 4-byte aligned.
constexpr uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr uint64_t kGlbHeaderBytes = 12;
constexpr uint64_t kChunkHeaderBytes = 8;

// tinygltf turns JSON into its Value tree recursively (extras, extensions),
// so a file nested thousands deep would exhaust the stack there. Real files
// nest under 10 levels.
constexpr int kMaxJsonDepth = 64;

// TEXCOORD_n, JOINTS_n, WEIGHTS_n and texCoord set numbers above this are
// ignored (with a warning) rather than grown into arrays.
constexpr uint32_t kMaxAttributeSet = 15;

const char* const kSupportedExtensions[] = {
    "KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_unlit",
    "KHR_lights_punctual",   "KHR_mesh_quantization",
};

bool supported_extension(const std::string& name) {
  return std::find(std::begin(kSupportedExtensions), std::end(kSupportedExtensions), name) !=
         std::end(kSupportedExtensions);
}

uint32_t read_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

std::string hex32(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", v);
  return text;
}

// A string from the file, cut to a length that keeps a message one line.
std::string quoted(std::string_view s) {
  constexpr size_t kMax = 60;
  if (s.size() <= kMax) return "'" + std::string(s) + "'";
  return "'" + std::string(s.substr(0, kMax)) + "...'";
}

std::string lines_joined(const std::string& text) {
  std::string out;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    if (!line.empty()) out += (out.empty() ? "" : "; ") + line;
    start = end + 1;
  }
  return out;
}

bool finite(double v) { return std::isfinite(v); }

// A number from the file as a message shows it: shortest round trip of
// its float, not std::to_string's six decimals.
std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// "first..end" of `length` bytes at `offset`; the end is computed without
// wrapping, as offsets come from the file.
std::string byte_range(uint64_t offset, uint64_t length) {
  const bool wraps = offset > std::numeric_limits<uint64_t>::max() - length;
  return std::to_string(offset) + ".." + (wraps ? std::string("beyond 2^64") : std::to_string(offset + length));
}

// URIs are percent-encoded (RFC 3986); tinygltf decodes them to find files,
// and so does this, to tell which file a failure was about.
std::string percent_decoded(const std::string& uri) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += char(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// tinygltf's GetBaseDir, but "/" for a file at the root.
std::string directory_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return {};
  return slash == 0 ? std::string("/") : path.substr(0, slash);
}

// ---------------------------------------------------------------------------
// Files: the .gltf or .glb itself, and the buffers and images it names.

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
  const Failure* failure_for(const std::string& uri) const {
    const std::string wanted = prefix() + percent_decoded(uri);
    for (const Failure& f : failures) {
      if (f.path == wanted) return &f;
    }
    return nullptr;
  }
};

// A file exists for tinygltf when the reader can open it: a FIFO, a
// directory or a file over the limit is a failure with the reader's reason.
bool fs_file_exists(const std::string& path, void* user) {
  auto* access = static_cast<FileAccess*>(user);
  if (!access->in_base_dir(path)) return false;
  detail::InputFile file;
  if (std::optional<detail::ReadFailure> failure = file.open(path, access->max_file_bytes)) {
    access->failures.push_back({path, failure->reason});
    return false;
  }
  return true;
}

// No expansion of ~ or environment variables: a path in a file is a path.
std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* access = static_cast<FileAccess*>(user);
  if (std::optional<detail::ReadFailure> failure = detail::read_whole_file(path, access->max_file_bytes, *out)) {
    access->failures.push_back({path, failure->reason});
    if (err) *err += failure->reason;
    return false;
  }
  return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the loader writes no files";
  return false;
}

// tinygltf's image callback: keeps the encoded bytes of an image given by
// a URI (file or data), decoded later with the limits. An image in a buffer
// view is left alone here: tinygltf hands over a pointer it computed from
// the view's offset without checking it against the buffer, so those bytes
// are taken from the view only once it has been validated.
bool keep_encoded_image(tg::Image* image, const int, std::string* err, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  if (bytes == nullptr || size <= 0) {
    if (err) *err += "an image's data is empty or over 2 GiB\n";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// The deepest nesting of objects and arrays, strings skipped, stopping
// once past `limit`.
int json_depth(std::span<const uint8_t> text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const uint8_t c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return deepest;
}

// ---------------------------------------------------------------------------
// The GLB container, checked before tinygltf sees it (tinygltf 2.7's own
// checks let an unaligned JSON chunk through and miscount the BIN chunk's
// header).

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
Result<GlbChunks> split_glb(std::span<const uint8_t> bytes, const std::string& file) {
  auto bad = [&](const std::string& what) { return make_error(ErrorCode::kMalformed, file + ": " + what); };
  if (bytes.size() < kGlbHeaderBytes) {
    return bad("truncated GLB: the header needs 12 bytes but the file has " + std::to_string(bytes.size()));
  }
  if (read_u32(bytes.data()) != kGlbMagic) return bad("not a GLB file: the magic is not 'glTF'");
  const uint32_t version = read_u32(bytes.data() + 4);
  if (version != 2) {
    return make_error(ErrorCode::kUnsupported,
                      file + ": GLB version " + std::to_string(version) + ": only version 2 (glTF 2.0) is read");
  }
  const uint64_t length = read_u32(bytes.data() + 8);
  if (length != bytes.size()) {
    return bad("the GLB header's length is " + std::to_string(length) + " bytes but the file has " +
               std::to_string(bytes.size()) + (length > bytes.size() ? " (truncated)" : ""));
  }

  GlbChunks chunks;
  uint64_t offset = kGlbHeaderBytes;
  for (uint32_t index = 0; offset < length; ++index) {
    const std::string name = "GLB chunk " + std::to_string(index);
    if (length - offset < kChunkHeaderBytes) {
      return bad(name + " is cut off: its 8-byte header starts at byte " + std::to_string(offset) + " but only " +
                 std::to_string(length - offset) + " bytes follow");
    }
    const uint64_t chunk_length = read_u32(bytes.data() + offset);
    const uint32_t type = read_u32(bytes.data() + offset + 4);
    const uint64_t available = length - offset - kChunkHeaderBytes;
    if (chunk_length > available) {
      return bad(name + " claims " + std::to_string(chunk_length) + " bytes but only " + std::to_string(available) +
                 " follow the chunk header");
    }
    if (chunk_length % 4 != 0) {
      return bad(name + " is " + std::to_string(chunk_length) +
                 " bytes long: chunks must be padded to a multiple of 4 bytes");
    }
    const std::span<const uint8_t> data = bytes.subspan(size_t(offset + kChunkHeaderBytes), size_t(chunk_length));
    if (index == 0) {
      if (type != kChunkJson) return bad(name + " has type " + hex32(type) + ": the first chunk must be JSON");
      if (chunk_length == 0) return bad(name + " (JSON) is empty");
      chunks.json = data;
    } else if (type == kChunkBin) {
      if (index != 1) return bad(name + " is a BIN chunk: only the second chunk may be BIN");
      chunks.bin = data;
      chunks.has_bin = chunk_length != 0;
      // tinygltf refuses an empty BIN chunk, which the specification allows.
      if (chunk_length == 0) chunks.plain = false;
    } else if (type == kChunkJson) {
      return bad(name + " is a second JSON chunk");
    } else {
      chunks.plain = false;  // unknown chunks are ignored, as the specification says
    }
    offset += kChunkHeaderBytes + chunk_length;
  }
  if (chunks.json.empty()) return bad("the GLB file has no chunks: a JSON chunk must follow the header");
  return chunks;
}

void put_u32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}

// A GLB of just the JSON and BIN chunks, for tinygltf.
std::vector<uint8_t> plain_glb(const GlbChunks& chunks) {
  std::vector<uint8_t> out;
  const uint64_t total = kGlbHeaderBytes + kChunkHeaderBytes + chunks.json.size() +
                         (chunks.has_bin ? kChunkHeaderBytes + chunks.bin.size() : 0);
  out.reserve(size_t(total));
  put_u32(&out, kGlbMagic);
  put_u32(&out, 2);
  put_u32(&out, uint32_t(total));
  put_u32(&out, uint32_t(chunks.json.size()));
  put_u32(&out, kChunkJson);
  out.insert(out.end(), chunks.json.begin(), chunks.json.end());
  if (chunks.has_bin) {
    put_u32(&out, uint32_t(chunks.bin.size()));
    put_u32(&out, kChunkBin);
    out.insert(out.end(), chunks.bin.begin(), chunks.bin.end());
  }
  return out;
}

// ---------------------------------------------------------------------------
// Accessors.

uint32_t component_bytes(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;  // INT and DOUBLE are not glTF 2.0 accessor types
  }
}

const char* component_name(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    default:
      return "an unknown component type";
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "an unknown type";
  }
}

uint32_t type_components(int type) {
  const int32_t n = tg::GetNumComponentsInType(uint32_t(type));
  return n > 0 ? uint32_t(n) : 0;
}

// One component as a double: exact for every glTF component type.
double raw_component(const uint8_t* p, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return double(int8_t(p[0]));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return double(p[0]);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return double(int16_t(uint16_t(p[0] | p[1] << 8)));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return double(uint16_t(p[0] | p[1] << 8));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return double(read_u32(p));
    default: {
      const uint32_t bits = read_u32(p);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      return double(f);
    }
  }
}

// glTF's normalized integers ("Animations" and "Meshes"): unsigned c / max,
// signed max(c / max, -1) so that both -128 and -127 give -1.
float normalized_value(double c, int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return float(std::max(c / 127.0, -1.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return float(c / 255.0);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return float(std::max(c / 32767.0, -1.0));
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return float(c / 65535.0);
    default:
      return float(c);
  }
}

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

// ---------------------------------------------------------------------------
// The conversion of a parsed tinygltf::Model.

class Converter {
 public:
  Converter(const std::string& file, const LoadLimits& limits, const tg::Model& g, Model* out)
      : file_(file), limits_(limits), g_(g), m_(*out) {}

  Status run() {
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

 private:
  Error bad(const std::string& what) const { return make_error(ErrorCode::kMalformed, file_ + ": " + what); }
  Error too_big(const std::string& what) const { return make_error(ErrorCode::kInvalidSize, file_ + ": " + what); }
  void warn(const std::string& what) { m_.warnings.push_back(file_ + ": " + what); }

  // -- extensions ----------------------------------------------------------

  Status check_extensions() {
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

  // -- buffer views and accessors -------------------------------------------

  Status check_buffer_views() {
    for (size_t i = 0; i < g_.bufferViews.size(); ++i) {
      const tg::BufferView& view = g_.bufferViews[i];
      const std::string name = "buffer view " + std::to_string(i);
      if (view.buffer < 0 || size_t(view.buffer) >= g_.buffers.size()) {
        return bad(name + " refers to buffer " + std::to_string(view.buffer) + " but the file has " +
                   std::to_string(g_.buffers.size()));
      }
      const uint64_t held = g_.buffers[size_t(view.buffer)].data.size();
      const uint64_t offset = view.byteOffset, length = view.byteLength;
      if (length == 0) return bad(name + " has byteLength 0");
      if (offset > held || length > held - offset) {
        return bad(name + " spans bytes " + byte_range(offset, length) + " of buffer " + std::to_string(view.buffer) +
                   ", which holds " + std::to_string(held));
      }
      if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0)) {
        return bad(name + " has byteStride " + std::to_string(view.byteStride) +
                   ": it must be a multiple of 4 from 4 to 252");
      }
    }
    return {};
  }

  const uint8_t* view_data(size_t view) const {
    const tg::BufferView& v = g_.bufferViews[view];
    return g_.buffers[size_t(v.buffer)].data.data() + v.byteOffset;
  }

  // Checks accessor `index`, used as `use`, against `types` (its allowed
  // element types), `values` and `max_count`, and every byte it reads
  // against its buffer views; `out` then reads it safely.
  Status check_accessor(int index, const std::string& use, std::initializer_list<int> types, Values values,
                        uint64_t max_count, CheckedAccessor* out) const {
    if (index < 0 || size_t(index) >= g_.accessors.size()) {
      return bad(use + " refers to accessor " + std::to_string(index) + " but the file has " +
                 std::to_string(g_.accessors.size()));
    }
    const tg::Accessor& a = g_.accessors[size_t(index)];
    const std::string name = "accessor " + std::to_string(index) + " (" + use + ")";
    if (std::find(types.begin(), types.end(), a.type) == types.end()) {
      std::string allowed;
      for (int t : types) allowed += (allowed.empty() ? "" : " or ") + std::string(type_name(t));
      return bad(name + " is " + type_name(a.type) + ", not " + allowed);
    }
    const uint32_t csize = component_bytes(a.componentType);
    if (csize == 0) return bad(name + " has component type " + std::to_string(a.componentType));
    const int ct = a.componentType;
    const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool is_unsigned = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (a.normalized && (is_float || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
      return bad(name + " is " + component_name(ct) + " and normalized, which glTF does not allow");
    }
    bool accepted = false;
    switch (values) {
      case Values::kFloat:
        accepted = is_float;
        break;
      case Values::kReal:
        accepted = true;
        break;
      case Values::kUnsigned:
        accepted = is_unsigned && !a.normalized;
        break;
      case Values::kJointIndex:
        accepted = !a.normalized &&
                   (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
        break;
    }
    if (!accepted) {
      return bad(name + " is " + (a.normalized ? "normalized " : "") + component_name(ct) +
                 ", which this use does not accept");
    }
    // Matrices of 1- and 2-byte components pad their columns; the only
    // matrices read here are MAT4 FLOAT, where no padding arises.
    if ((a.type == TINYGLTF_TYPE_MAT2 || a.type == TINYGLTF_TYPE_MAT3 || a.type == TINYGLTF_TYPE_MAT4) && !is_float) {
      return bad(name + " is a matrix of " + component_name(ct) + ", which this loader does not read");
    }
    const uint64_t count = a.count;
    if (count == 0) return bad(name + " has count 0");
    if (count > max_count) {
      return too_big(name + " has " + std::to_string(count) + " elements, above the limit of " +
                     std::to_string(max_count));
    }
    const uint32_t components = type_components(a.type);
    const uint64_t element = uint64_t(csize) * components;

    CheckedAccessor c;
    c.component_type = ct;
    c.normalized = a.normalized;
    c.components = components;
    c.count = count;
    if (a.bufferView >= 0) {
      if (size_t(a.bufferView) >= g_.bufferViews.size()) {
        return bad(name + " refers to buffer view " + std::to_string(a.bufferView) + " but the file has " +
                   std::to_string(g_.bufferViews.size()));
      }
      const tg::BufferView& view = g_.bufferViews[size_t(a.bufferView)];
      const uint64_t stride = view.byteStride != 0 ? view.byteStride : element;
      if (stride < element) {
        return bad(name + ": buffer view " + std::to_string(a.bufferView) + " has byteStride " +
                   std::to_string(stride) + ", smaller than the " + std::to_string(element) + "-byte element");
      }
      // With count under 2^48 (whatever limits the caller set) and stride
      // at most 252, the span below cannot overflow 64 bits.
      if (count > (uint64_t(1) << 48)) return too_big(name + " has " + std::to_string(count) + " elements");
      const uint64_t offset = a.byteOffset;
      const uint64_t span = (count - 1) * stride + element;
      if (offset > view.byteLength || span > view.byteLength - offset) {
        return bad(name + " reads bytes " + byte_range(offset, span) + " of buffer view " +
                   std::to_string(a.bufferView) + ", which holds " + std::to_string(view.byteLength));
      }
      c.data = view_data(size_t(a.bufferView)) + offset;
      c.stride = stride;
    }
    if (a.sparse.isSparse) {
      if (Status s = check_sparse(a, name, element, &c); !s) return s;
    }
    *out = c;
    return {};
  }

  Status check_sparse(const tg::Accessor& a, const std::string& name, uint64_t element, CheckedAccessor* c) const {
    const int64_t count = a.sparse.count;
    if (count < 1 || uint64_t(count) > c->count) {
      return bad(name + " has sparse.count " + std::to_string(count) + ": it must be 1.." + std::to_string(c->count));
    }
    const int index_type = a.sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      return bad(name + " has sparse indices of component type " + std::to_string(index_type) +
                 ": they must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    }
    auto locate = [&](const char* what, int view, int offset, uint64_t bytes, const uint8_t** data) -> Status {
      if (view < 0 || size_t(view) >= g_.bufferViews.size()) {
        return bad(name + ": sparse " + what + " refer to buffer view " + std::to_string(view) + " but the file has " +
                   std::to_string(g_.bufferViews.size()));
      }
      const uint64_t length = g_.bufferViews[size_t(view)].byteLength;
      if (offset < 0 || uint64_t(offset) > length || bytes > length - uint64_t(offset)) {
        return bad(name + ": sparse " + what + " read bytes " + byte_range(uint64_t(int64_t(offset)), bytes) +
                   " of buffer view " + std::to_string(view) + ", which holds " + std::to_string(length));
      }
      *data = view_data(size_t(view)) + offset;
      return {};
    };
    if (Status s = locate("indices", a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                          uint64_t(count) * component_bytes(index_type), &c->sparse_indices);
        !s) {
      return s;
    }
    if (Status s = locate("values", a.sparse.values.bufferView, a.sparse.values.byteOffset, uint64_t(count) * element,
                          &c->sparse_values);
        !s) {
      return s;
    }
    c->sparse_count = uint64_t(count);
    c->sparse_index_type = index_type;
    for (uint64_t i = 0; i < c->sparse_count; ++i) {
      const uint64_t at = c->sparse_index(i);
      if (at >= c->count) {
        return bad(name + ": sparse index " + std::to_string(i) + " is " + std::to_string(at) +
                   " but the accessor has " + std::to_string(c->count) + " elements");
      }
      if (i > 0 && at <= c->sparse_index(i - 1)) {
        return bad(name + ": sparse indices are not strictly increasing (index " + std::to_string(i) + " is " +
                   std::to_string(at) + ")");
      }
    }
    return {};
  }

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
  static Status decode_floats(const CheckedAccessor& c, std::vector<float>* out) {
    if (Status s = allocate(out, c.count * c.components, 0.0f); !s) return s;
    for_each_component(c, [&](size_t i, uint32_t k, double raw) { (*out)[i * c.components + k] = as_float(c, raw); });
    return {};
  }

  // The accessor's integers (indices, joints), count x components.
  static Status decode_integers(const CheckedAccessor& c, std::vector<uint32_t>* out) {
    if (Status s = allocate(out, c.count * c.components, 0u); !s) return s;
    for_each_component(c, [&](size_t i, uint32_t k, double raw) { (*out)[i * c.components + k] = uint32_t(raw); });
    return {};
  }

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

  // -- nodes and scenes -----------------------------------------------------

  Status numbers(const std::vector<double>& values, size_t expected, const std::string& what, float* out) const {
    if (values.size() != expected) {
      return bad(what + " has " + std::to_string(values.size()) + " numbers, not " + std::to_string(expected));
    }
    for (size_t i = 0; i < expected; ++i) {
      if (!finite(values[i])) return bad(what + " holds a NaN or infinite number");
      out[i] = float(values[i]);
    }
    return {};
  }

  Status convert_nodes() {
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
          return bad(name + " has child " + std::to_string(child) + " but the file has " + std::to_string(n) +
                     " nodes");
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

  Status convert_scenes() {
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
  Status check_node_references() const {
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

  // -- cameras and lights ---------------------------------------------------

  Status convert_cameras() {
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

  Status convert_lights() {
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

  // -- textures and materials -----------------------------------------------

  static bool filter_mode(int gl, bool minify, Filter* filter, MipmapMode* mip) {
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

  static bool wrap_mode(int gl, AddressMode* mode) {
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

  Status convert_textures() {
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
  Status ext_number(const tg::Value& object, const char* key, const std::string& what, float* out) const {
    if (!object.Has(key)) return {};
    const tg::Value& v = object.Get(key);
    if (!v.IsNumber() || !finite(v.GetNumberAsDouble())) return bad(what + " " + key + " is not a number");
    *out = float(v.GetNumberAsDouble());
    return {};
  }

  Status ext_vec2(const tg::Value& object, const char* key, const std::string& what, Vec2f* out) const {
    if (!object.Has(key)) return {};
    const tg::Value& v = object.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber() ||
        !finite(v.Get(0).GetNumberAsDouble()) || !finite(v.Get(1).GetNumberAsDouble())) {
      return bad(what + " " + key + " is not two numbers");
    }
    *out = {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
    return {};
  }

  Status texture_use(const std::string& what, int index, int texcoord, double scale, const tg::ExtensionMap& ext,
                     TextureUse* out) const {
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

  Status convert_materials() {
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

  // -- meshes ---------------------------------------------------------------

  // The number of morph targets of tinygltf mesh `mesh` (its primitives
  // agree: convert_meshes checks).
  size_t target_count(size_t mesh) const {
    const tg::Mesh& in = g_.meshes[mesh];
    return in.primitives.empty() ? 0 : in.primitives[0].targets.size();
  }

  // "TEXCOORD_3" with prefix "TEXCOORD_" -> 3; false for anything else.
  static bool set_number(const std::string& name, std::string_view prefix, uint32_t* set) {
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
    uint64_t n = 0;
    for (size_t i = prefix.size(); i < name.size(); ++i) {
      if (name[i] < '0' || name[i] > '9' || n > 1000000) return false;
      n = n * 10 + uint64_t(name[i] - '0');
    }
    *set = uint32_t(n);
    return true;
  }

  Status convert_meshes() {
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

  static bool topology_for(int mode, Topology* out) {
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

  // A primitive without POSITION is skipped with a warning, as the
  // specification says a client should ("unless positions are provided by
  // other means", none of which this loader supports).
  Status convert_primitive(const tg::Primitive& in, const std::string& name, Primitive* out, bool* skipped) {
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
        return too_big(name + " as a closed line strip needs " + std::to_string(loop) +
                       " indices, above the limit of " + std::to_string(limits_.max_indices));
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

  Status read_joints(int index, const std::string& use, uint64_t vertices,
                     std::vector<std::array<uint16_t, 4>>* out) const {
    CheckedAccessor c;
    if (Status s = check_accessor(index, use, {TINYGLTF_TYPE_VEC4}, Values::kJointIndex, limits_.max_vertices, &c);
        !s) {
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

  // -- skins ----------------------------------------------------------------

  Status convert_skins() {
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
        if (Status s = check_accessor(in.inverseBindMatrices, use, {TINYGLTF_TYPE_MAT4}, Values::kFloat,
                                      limits_.max_joints, &c);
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

  // -- animations -----------------------------------------------------------

  Status convert_animations() {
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
  Status convert_sampler(const tg::AnimationSampler& in, const std::string& name, uint32_t components, int element,
                         AnimationSampler* out) const {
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
    if (Status s = check_accessor(in.input, name + " input", {TINYGLTF_TYPE_SCALAR}, Values::kFloat,
                                  limits_.max_indices, &input);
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
      if (!std::isfinite(out->output[k]))
        return bad(name + " output value " + std::to_string(k) + " is NaN or infinite");
    }
    out->components = components;
    return {};
  }

  // -- images ---------------------------------------------------------------

  Status convert_images() {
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

 public:
  const FileAccess* access_ = nullptr;

 private:
  const std::string& file_;
  const LoadLimits& limits_;
  const tg::Model& g_;
  Model& m_;
};

// tinygltf's message for a failed parse, with the file named and the
// part tinygltf failed in, where that can be told.
Error parse_error(const std::string& file, bool glb, const std::string& err, const tg::Model& g,
                  const FileAccess& access) {
  const std::string text = lines_joined(err);
  if (text.compare(0, 15, "[json.exception") == 0) {
    return make_error(ErrorCode::kMalformed,
                      file + ": " + (glb ? "the JSON chunk" : "the file") + " is not valid JSON (" + text + ")");
  }
  if (!glb && text.find("'uri' is missing") != std::string::npos) {
    return make_error(ErrorCode::kMalformed, file + ": buffer " + std::to_string(g.buffers.size()) +
                                                 " has no uri (only a .glb's buffer may leave it out)");
  }
  if (text.find("File not found") != std::string::npos || text.find("File read error") != std::string::npos) {
    // tinygltf stops at the first buffer it cannot load, after keeping
    // the ones before it.
    const std::string which = "buffer " + std::to_string(g.buffers.size());
    if (!access.failures.empty()) {
      const FileAccess::Failure& f = access.failures.front();
      return make_error(ErrorCode::kIo, file + ": " + which + " refers to " + quoted(access.relative(f.path)) +
                                            ", which cannot be read: " + f.why);
    }
    return make_error(ErrorCode::kIo, file + ": " + which + " cannot be loaded: " + text);
  }
  // ParseBuffer's messages: a size mismatch, a bad data URI, a GLB buffer
  // with no BIN chunk or one too short.
  if (text.find("Buffer") != std::string::npos || text.find("File size mismatch") != std::string::npos ||
      text.find("BIN chunk") != std::string::npos) {
    return make_error(ErrorCode::kMalformed,
                      file + ": buffer " + std::to_string(g.buffers.size()) + " cannot be loaded: " + text);
  }
  return make_error(ErrorCode::kMalformed,
                    file + ": not a valid glTF file: " + (text.empty() ? "unknown error" : text));
}

}  // namespace

Result<Model> load_gltf_from_memory(std::span<const std::byte> bytes, const std::string& path,
                                    const LoadLimits& limits) {
  const std::span<const uint8_t> data(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (data.empty()) return make_error(ErrorCode::kMalformed, path + ": the file is empty");
  if (data.size() > limits.max_file_bytes) {
    return make_error(ErrorCode::kInvalidSize, path + ": " + std::to_string(data.size()) +
                                                   " bytes, above the limit of " +
                                                   std::to_string(limits.max_file_bytes));
  }
  // tinygltf takes lengths as unsigned int.
  if (data.size() > std::numeric_limits<uint32_t>::max()) {
    return make_error(ErrorCode::kInvalidSize, path + ": glTF files of 4 GiB or more are not read");
  }
  const bool glb = data.size() >= 4 && read_u32(data.data()) == kGlbMagic;

  std::span<const uint8_t> json = data;
  std::vector<uint8_t> plain;
  std::span<const uint8_t> glb_bytes = data;
  if (glb) {
    Result<GlbChunks> chunks = split_glb(data, path);
    if (!chunks) return chunks.error();
    json = chunks->json;
    if (!chunks->plain) {
      try {
        plain = plain_glb(*chunks);
      } catch (const std::bad_alloc&) {
        return make_error(ErrorCode::kOutOfMemory, path + ": out of memory");
      }
      glb_bytes = plain;
    }
  }
  size_t first = 0;
  while (first < json.size() &&
         (json[first] == ' ' || json[first] == '\t' || json[first] == '\n' || json[first] == '\r')) {
    ++first;
  }
  // A UTF-8 byte order mark, which JSON parsers skip, may come first.
  if (json.size() - first >= 3 && json[first] == 0xEF && json[first + 1] == 0xBB && json[first + 2] == 0xBF) first += 3;
  if (first == json.size() || json[first] != '{') {
    return make_error(ErrorCode::kMalformed,
                      path + (glb ? ": the JSON chunk is not valid JSON (it does not start with '{')"
                                  : ": not a glTF file: it is neither a GLB (magic 'glTF') nor a JSON object"));
  }
  if (json_depth(json, kMaxJsonDepth) > kMaxJsonDepth) {
    return make_error(ErrorCode::kMalformed, path + ": the JSON nests objects and arrays more than " +
                                                 std::to_string(kMaxJsonDepth) + " deep");
  }

  FileAccess access;
  access.base_dir = directory_of(path);
  access.max_file_bytes = limits.max_file_bytes;
  tg::TinyGLTF parser;
  parser.SetFsCallbacks(tg::FsCallbacks{&fs_file_exists, &fs_expand, &fs_read, &fs_write, &access});
  // With a callback of its own, tinygltf decodes nothing (and
  // SetPreserveImageChannels has no effect): images are decoded below.
  parser.SetImageLoader(&keep_encoded_image, nullptr);

  tg::Model g;
  std::string err, warn;
  Model model;
  model.path = path;
  model.format = glb ? "glb" : "glTF";
  try {
    const bool parsed = glb ? parser.LoadBinaryFromMemory(&g, &err, &warn, glb_bytes.data(), unsigned(glb_bytes.size()),
                                                          access.base_dir)
                            : parser.LoadASCIIFromString(&g, &err, &warn, reinterpret_cast<const char*>(json.data()),
                                                         unsigned(json.size()), access.base_dir);
    if (!parsed) return parse_error(path, glb, err, g, access);
    Converter converter(path, limits, g, &model);
    converter.access_ = &access;
    if (Status s = converter.run(); !s) return s.error();
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kOutOfMemory, path + ": out of memory while loading");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kMalformed, path + ": not a valid glTF file: " + e.what());
  }
  return model;
}

Result<Model> load_gltf(const std::string& path, const LoadLimits& limits) {
  std::vector<uint8_t> bytes;
  if (std::optional<detail::ReadFailure> failure = detail::read_whole_file(path, limits.max_file_bytes, bytes)) {
    return detail::read_error(path, *failure);
  }
  return load_gltf_from_memory(std::as_bytes(std::span(bytes)), path, limits);
}

}  // namespace tessera::scene
