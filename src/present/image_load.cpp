// load_image and decode_image: read a PNG or a JPEG, told apart by their
// first bytes rather than by the file name, through load_png or load_jpeg
// (or their in-memory twins). For applications that take an image file from
// the user, and for the scene loaders' embedded images; the pipeline never
// calls this.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "present/image_decode.hpp"
#include "present/input_file.hpp"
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

}  // namespace

Result<Image> load_image(const std::string& path) {
  uint8_t head[sizeof kPngSignature] = {};
  size_t got = 0;
  {
    Result<detail::FilePtr> opened = detail::open_for_reading(path);
    if (!opened) return opened.error();
    std::FILE* file = opened->get();
    got = std::fread(head, 1, sizeof head, file);
    if (std::ferror(file)) {
      const int err = errno;
      return make_error(ErrorCode::kIo, "cannot read '" + path + "': " + std::strerror(err));
    }
  }
  if (got == 0) {
    return make_error(ErrorCode::kMalformed, "'" + path + "' is empty: not a PNG or JPEG file");
  }
  if (starts_with(head, got, kPngSignature)) return load_png(path);
  if (starts_with(head, got, kJpegSignature)) return load_jpeg(path);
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
