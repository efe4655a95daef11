// Reading whole input files (see whole_file.hpp): open without blocking,
// refuse what is not a regular file, read exactly the size fstat gave, and
// turn every failure into a reason a user can act on.
#include "present/whole_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

namespace tessera::detail {
namespace {

// What a file that is not regular is, for the message.
const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

ReadFailure from_errno(int err) { return {ErrorCode::kIo, std::strerror(err)}; }

ReadFailure changed() { return {ErrorCode::kIo, "it changed while being read"}; }

// The failure of a stat or fstat call (its result and what it filled in),
// or of a file that is not regular.
std::optional<ReadFailure> refused(int stat_result, const struct stat& info) {
  if (stat_result != 0) return from_errno(errno);
  if (S_ISDIR(info.st_mode)) return from_errno(EISDIR);
  if (!S_ISREG(info.st_mode)) {
    return ReadFailure{ErrorCode::kIo, std::string("not a regular file (") + kind_of(info.st_mode) + ")"};
  }
  return std::nullopt;
}

template <class Bytes>
std::optional<ReadFailure> open_and_read(const std::string& path, uint64_t max_bytes, Bytes& out) {
  out.clear();
  InputFile file;
  if (std::optional<ReadFailure> failure = file.open(path, max_bytes)) return failure;
  return file.read_all(out);
}

}  // namespace

Error read_error(const std::string& path, const ReadFailure& failure) {
  return make_error(failure.code, "cannot read '" + path + "': " + failure.reason);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

// A file that is not regular is refused from stat, before it is opened
// (opening a device can have effects of its own); the open file is
// checked again, in case the path changed in between, and opened
// non-blocking so that a FIFO put there meanwhile cannot block it.
std::optional<ReadFailure> InputFile::open(const std::string& path, uint64_t max_bytes) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  size_ = 0;
  struct stat info {};
  if (std::optional<ReadFailure> failure = refused(::stat(path.c_str(), &info), info)) return failure;
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return from_errno(errno);
  if (std::optional<ReadFailure> failure = refused(::fstat(fd_, &info), info)) return failure;
  const uint64_t size = uint64_t(info.st_size);
  if (size > max_bytes) {
    return ReadFailure{ErrorCode::kInvalidSize,
                       "it is " + std::to_string(size) + " bytes, above the limit of " + std::to_string(max_bytes)};
  }
  size_ = size;
  return std::nullopt;
}

// Reads size_ bytes, then one more to see that the file ended there: a
// file that grew would otherwise be taken cut, as if complete.
std::optional<ReadFailure> InputFile::read_exactly(char* dst) {
  if (fd_ < 0) return from_errno(EBADF);
  uint64_t done = 0;
  while (done < size_) {
    const ssize_t got = ::read(fd_, dst + done, size_t(size_ - done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return from_errno(errno);
    if (got == 0) return changed();
    done += uint64_t(got);
  }
  char extra = 0;
  for (;;) {
    const ssize_t got = ::read(fd_, &extra, 1);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return from_errno(errno);
    if (got > 0) return changed();
    return std::nullopt;
  }
}

template <class Bytes>
std::optional<ReadFailure> InputFile::read_into(Bytes& out) {
  out.clear();
  try {
    out.resize(size_t(size_));
  } catch (const std::bad_alloc&) {
    return ReadFailure{ErrorCode::kOutOfMemory, "cannot allocate " + std::to_string(size_) + " bytes for it"};
  }
  if (std::optional<ReadFailure> failure = read_exactly(reinterpret_cast<char*>(out.data()))) {
    out.clear();
    return failure;
  }
  return std::nullopt;
}

std::optional<ReadFailure> InputFile::read_all(std::vector<uint8_t>& out) { return read_into(out); }

std::optional<ReadFailure> InputFile::read_all(std::string& out) { return read_into(out); }

std::optional<ReadFailure> read_whole_file(const std::string& path, uint64_t max_bytes, std::vector<uint8_t>& out) {
  return open_and_read(path, max_bytes, out);
}

std::optional<ReadFailure> read_whole_file(const std::string& path, uint64_t max_bytes, std::string& out) {
  return open_and_read(path, max_bytes, out);
}

Result<std::vector<uint8_t>> read_file_bytes(const std::string& path, uint64_t max_bytes) {
  std::vector<uint8_t> bytes;
  if (std::optional<ReadFailure> failure = read_whole_file(path, max_bytes, bytes)) return read_error(path, *failure);
  return bytes;
}

}  // namespace tessera::detail
