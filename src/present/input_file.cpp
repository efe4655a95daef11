// Opening image files for reading (see input_file.hpp): one place that
// turns open failures into errors naming the path and strerror.
#include "present/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace tessera::detail {

Result<FilePtr> open_for_reading(const std::string& path) {
  auto open_error = [&](int err) {
    return make_error(ErrorCode::kIo, "cannot open '" + path + "': " + std::strerror(err));
  };
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) return open_error(errno);
  struct stat info {};
  if (::fstat(::fileno(file.get()), &info) != 0) return open_error(errno);
  if (S_ISDIR(info.st_mode)) return open_error(EISDIR);
  return file;
}

}  // namespace tessera::detail
