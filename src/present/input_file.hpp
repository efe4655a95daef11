// Opening an image file for reading, shared by the JPEG reader and by
// load_image's format sniffing: a missing, unreadable or non-regular path
// becomes an Error naming the path and the system's reason.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "tessera/result.hpp"

namespace tessera::detail {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Opens `path` for binary reading. fopen succeeds on a directory on Linux
// and only the first read fails, so a directory is refused here, with the
// message EISDIR gives, before any decoder sees it.
Result<FilePtr> open_for_reading(const std::string& path);

}  // namespace tessera::detail
