// The one reader of whole input files: glTF, .bin and GLB files, OBJ and MTL
// files, and image files (PNG, JPEG, .hdr, EXR) are read through it, by the
// present library's loaders and by the scene loaders. Only a regular file is
// read; anything else (a FIFO, a directory, a device) is refused at once,
// without blocking, with an error naming the path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tessera/result.hpp"

namespace tessera::detail {

// Why a file could not be read, without its path ("No such file or
// directory", "not a regular file (a FIFO)", "it is N bytes, above the
// limit of M"), and the code that goes with it: kInvalidSize for a file
// over the limit, kOutOfMemory when its bytes cannot be allocated, kIo
// otherwise.
struct ReadFailure {
  ErrorCode code = ErrorCode::kIo;
  std::string reason;
};

// The largest image file the image loaders read (PNG, JPEG, .hdr, EXR):
// room for an uncompressed float RGBA EXR of 2^27 pixels (2 GiB and its
// offsets), the most hdr_image.cpp decodes.
constexpr uint64_t kMaxImageFileBytes = uint64_t(3) << 30;

// The one-line error for a failure: "cannot read 'PATH': REASON".
Error read_error(const std::string& path, const ReadFailure& failure);

// A regular file open for reading, and its size when it was opened. The
// two steps are apart so that a test can change the file between them.
class InputFile {
 public:
  InputFile() = default;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();

  // Opens `path` if it is a regular file of at most max_bytes: a FIFO, a
  // directory or a device is refused before any read (and never waited
  // on), with the reason.
  std::optional<ReadFailure> open(const std::string& path, uint64_t max_bytes);
  uint64_t size() const { return size_; }

  // Reads exactly size() bytes into `out`. A file that has shrunk or grown
  // since open() is a failure ("it changed while being read"): never bytes
  // past its end, nor more than size(). `out` is left empty on failure.
  std::optional<ReadFailure> read_all(std::vector<uint8_t>& out);
  std::optional<ReadFailure> read_all(std::string& out);

 private:
  template <class Bytes>
  std::optional<ReadFailure> read_into(Bytes& out);
  std::optional<ReadFailure> read_exactly(char* dst);

  int fd_ = -1;
  uint64_t size_ = 0;
};

// open() then read_all(), for the loaders.
std::optional<ReadFailure> read_whole_file(const std::string& path, uint64_t max_bytes, std::vector<uint8_t>& out);
std::optional<ReadFailure> read_whole_file(const std::string& path, uint64_t max_bytes, std::string& out);

// The same as a Result whose error is read_error's line.
Result<std::vector<uint8_t>> read_file_bytes(const std::string& path, uint64_t max_bytes);

}  // namespace tessera::detail
