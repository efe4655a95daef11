// The GLB container of glTF 2.0 ("Binary glTF"), checked before tinygltf
// sees it: split_glb finds the JSON and BIN chunks in a file's bytes and
// refuses any layout the specification does not allow; plain_glb rewrites
// a valid file with other chunks into the plain layout tinygltf reads.
// Called by load_gltf_from_memory (gltf_loader.cpp).
#include <string>
#include <vector>

#include "scene/gltf_private.hpp"

namespace tessera::scene::gltf {
namespace {

constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr uint64_t kGlbHeaderBytes = 12;
constexpr uint64_t kChunkHeaderBytes = 8;

std::string hex32(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", v);
  return text;
}

void put_u32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}

}  // namespace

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

}  // namespace tessera::scene::gltf
