// Named pipes for the tests of the file readers: a FIFO made at a path and
// removed again, and a call that must return at once, run on a thread with
// a deadline, so that a reader that waits on the pipe fails the test
// instead of hanging it. Used by whole_file_test and the loaders' tests.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <future>
#include <string>

namespace tessera::test {

class Fifo {
 public:
  explicit Fifo(std::string path) : path_(std::move(path)) {
    ::unlink(path_.c_str());
    made_ = ::mkfifo(path_.c_str(), 0600) == 0;
    EXPECT_TRUE(made_) << "mkfifo " << path_ << ": " << std::strerror(errno);
  }
  Fifo(const Fifo&) = delete;
  Fifo& operator=(const Fifo&) = delete;
  ~Fifo() { ::unlink(path_.c_str()); }
  const std::string& path() const { return path_; }

  // Opens and closes the write end, so that a reader blocked opening the
  // pipe gets in and then sees its end: how a test gets its thread back.
  void release_readers() const {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }

 private:
  std::string path_;
  bool made_ = false;
};

// Runs `call` and returns its result, failing the test when it takes more
// than `limit` (a reader waiting on `fifo`); the pipe is then released,
// pushing bytes nowhere, so the thread ends and the test goes on.
template <class Call>
auto returns_promptly(const Fifo& fifo, Call call, std::chrono::seconds limit = std::chrono::seconds(5)) {
  auto result = std::async(std::launch::async, std::move(call));
  if (result.wait_for(limit) != std::future_status::ready) {
    ADD_FAILURE() << "reading " << fifo.path() << " waited on the pipe for more than " << limit.count() << " s";
    while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) fifo.release_readers();
  }
  return result.get();
}

}  // namespace tessera::test
