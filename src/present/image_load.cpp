// load_image: reads a PNG or a JPEG, told apart by their first bytes rather
// than by the file name, through load_png or load_jpeg. For applications
// that take an image file from the user; the pipeline never calls this.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "present/input_file.hpp"
#include "tessera/image.hpp"

namespace tessera {
namespace {

// PNG's 8-byte signature (PNG spec 5.2) and JPEG's SOI marker followed by
// the 0xFF that starts the next marker: every JPEG starts with these three.
constexpr uint8_t kPngSignature[8] = {0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr uint8_t kJpegSignature[3] = {0xFF, 0xD8, 0xFF};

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
  if (got >= sizeof kPngSignature && std::memcmp(head, kPngSignature, sizeof kPngSignature) == 0) {
    return load_png(path);
  }
  if (got >= sizeof kJpegSignature && std::memcmp(head, kJpegSignature, sizeof kJpegSignature) == 0) {
    return load_jpeg(path);
  }
  return make_error(ErrorCode::kMalformed,
                    "'" + path + "' is not a PNG or JPEG file (it starts with neither signature)");
}

}  // namespace tessera
