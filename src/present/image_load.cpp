// load_image and decode_image: read a PNG or a JPEG, told apart by their
// first bytes rather than by the file name, with the decoders load_png and
// load_jpeg use (load_image reads the file once, through whole_file.hpp).
// For applications that take an image file from
// the user, and for the scene loaders' embedded images; the pipeline never
// calls this.
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "present/image_decode.hpp"
#include "present/whole_file.hpp"
#include "tessera/image.hpp"

namespace tessera {
namespace {

// PNG's 8-byte signature (PNG spec 5.2) and JPEG's SOI marker followed by
// the 0xFF that starts the next marker: every JPEG starts with these three.
constexpr uint8_t kPngSignature[8] = {0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr uint8_t kJpegSignature[3] = {0xFF, 0xD8, 0xFF};

template <size_t N>
bool starts_with(const uint8_t* bytes, size_t size, const uint8_t (&signature)[N]) {
  return size >= N && std::memcmp(bytes, signature, N) == 0;
}

// load_image has no side limit of its own: the decoders' 16384, as
// load_png and load_jpeg have.
constexpr uint32_t kMaxSide = std::numeric_limits<uint32_t>::max();

}  // namespace

Result<Image> load_image(const std::string& path) {
  Result<std::vector<uint8_t>> bytes = detail::read_file_bytes(path, detail::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  const std::vector<uint8_t>& data = *bytes;
  if (data.empty()) {
    return make_error(ErrorCode::kMalformed, "'" + path + "' is empty: not a PNG or JPEG file");
  }
  if (starts_with(data.data(), data.size(), kPngSignature)) return detail::decode_png(data, path, kMaxSide);
  if (starts_with(data.data(), data.size(), kJpegSignature)) return detail::decode_jpeg(data, path, kMaxSide);
  return make_error(ErrorCode::kMalformed,
                    "'" + path + "' is not a PNG or JPEG file (it starts with neither signature)");
}

Result<Image> decode_image(std::span<const std::byte> bytes, const std::string& name, uint32_t max_side) {
  const std::span<const uint8_t> data(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (data.empty()) {
    return make_error(ErrorCode::kMalformed, "'" + name + "' is empty: not a PNG or JPEG image");
  }
  if (starts_with(data.data(), data.size(), kPngSignature)) return detail::decode_png(data, name, max_side);
  if (starts_with(data.data(), data.size(), kJpegSignature)) return detail::decode_jpeg(data, name, max_side);
  return make_error(ErrorCode::kMalformed,
                    "'" + name + "' is not a PNG or JPEG image (it starts with neither signature)");
}

}  // namespace tessera
