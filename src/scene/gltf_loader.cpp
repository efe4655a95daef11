// glTF 2.0 into a scene::Model (scene.hpp's load_gltf and
// load_gltf_from_memory): the file is read whole, a GLB's container checked
// (gltf_glb.cpp), the JSON parsed by Debian's tinygltf with file access
// kept to the file's own directory, and everything the JSON says validated
// and decoded by the Converter (gltf_convert.cpp, gltf_convert_mesh.cpp,
// over gltf_accessors.cpp). Called by load_scene and the fuzz target;
// nothing half-loaded escapes: any problem is an Error naming the file and
// the part.
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "present/whole_file.hpp"
#include "scene/gltf_private.hpp"

namespace tessera::scene::gltf {
namespace {

// tinygltf turns JSON into its Value tree recursively (extras, extensions),
// so a file nested thousands deep would exhaust the stack there. Real files
// nest under 10 levels.
constexpr int kMaxJsonDepth = 64;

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

// Appended piece by piece: GCC 12 warns of an overlapping memcpy (a false
// -Wrestrict) in "'" + std::string(s) + "'" once the function is not
// file-local.
std::string quoted(std::string_view s) {
  constexpr size_t kMax = 60;
  std::string out = "'";
  out += s.substr(0, kMax);
  if (s.size() > kMax) out += "...";
  out += '\'';
  return out;
}

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

std::string byte_range(uint64_t offset, uint64_t length) {
  const bool wraps = offset > std::numeric_limits<uint64_t>::max() - length;
  return std::to_string(offset) + ".." + (wraps ? std::string("beyond 2^64") : std::to_string(offset + length));
}

const FileAccess::Failure* FileAccess::failure_for(const std::string& uri) const {
  const std::string wanted = prefix() + percent_decoded(uri);
  for (const Failure& f : failures) {
    if (f.path == wanted) return &f;
  }
  return nullptr;
}

}  // namespace tessera::scene::gltf

namespace tessera::scene {

using namespace gltf;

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
