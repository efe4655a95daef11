// The one reader of input files (src/present/whole_file.hpp) and the image
// loaders on top of it: a regular file is read exactly; a FIFO, a directory,
// a device and a missing file are errors naming the path, returned at once
// (a FIFO is never waited on); a file that shrinks or grows between the
// size query and the read is an error, never bytes past its end.
#include "present/whole_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "support/fifo.hpp"
#include "tessera/environment.hpp"
#include "tessera/image.hpp"

namespace {

namespace fs = std::filesystem;
using tessera::ErrorCode;
using tessera::detail::InputFile;
using tessera::detail::read_error;
using tessera::detail::read_file_bytes;
using tessera::detail::read_whole_file;
using tessera::detail::ReadFailure;
using tessera::test::Fifo;
using tessera::test::returns_promptly;

class WholeFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(TESSERA_TEST_OUTPUT_DIR) / "whole_file_test" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = path(name);
    std::ofstream out(p, std::ios::binary);
    out << bytes;
    EXPECT_TRUE(out.good()) << p;
    return p;
  }

  fs::path dir_;
};

// The failure's one-line error holds the path and `reason_part`.
void expect_failure(const std::optional<ReadFailure>& failure, const std::string& path, ErrorCode code,
                    const std::string& reason_part) {
  ASSERT_TRUE(failure.has_value()) << path << " was read";
  EXPECT_EQ(failure->code, code) << failure->reason;
  EXPECT_NE(failure->reason.find(reason_part), std::string::npos) << failure->reason;
  const std::string line = read_error(path, *failure).message;
  EXPECT_EQ(line, "cannot read '" + path + "': " + failure->reason);
}

std::string pattern(size_t n) {
  std::string s(n, '\0');
  for (size_t i = 0; i < n; ++i) s[i] = char(i * 131 + 7);
  return s;
}

TEST_F(WholeFile, ReadsARegularFileExactly) {
  const std::string bytes = pattern(70000);  // more than one read() of a pipe buffer
  const std::string p = write("data.bin", bytes);
  std::string text;
  EXPECT_FALSE(read_whole_file(p, bytes.size(), text).has_value());
  EXPECT_EQ(text, bytes);
  std::vector<uint8_t> raw;
  EXPECT_FALSE(read_whole_file(p, bytes.size(), raw).has_value());
  EXPECT_EQ(std::string(raw.begin(), raw.end()), bytes);
  const tessera::Result<std::vector<uint8_t>> result = read_file_bytes(p, bytes.size());
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result.value(), raw);
}

TEST_F(WholeFile, EmptyFileIsEmpty) {
  const std::string p = write("empty", "");
  std::string text = "stale";
  EXPECT_FALSE(read_whole_file(p, 0, text).has_value());
  EXPECT_TRUE(text.empty());
}

TEST_F(WholeFile, OverTheLimitIsRefusedBeforeReading) {
  const std::string p = write("big", pattern(101));
  std::string text;
  expect_failure(read_whole_file(p, 100, text), p, ErrorCode::kInvalidSize, "it is 101 bytes, above the limit of 100");
  EXPECT_TRUE(text.empty());
}

TEST_F(WholeFile, FifoIsRefusedAtOnce) {
  const Fifo fifo(path("pipe.obj"));
  std::string text;
  const std::optional<ReadFailure> failure =
      returns_promptly(fifo, [&] { return read_whole_file(fifo.path(), 1 << 20, text); });
  expect_failure(failure, fifo.path(), ErrorCode::kIo, "not a regular file (a FIFO)");
  EXPECT_TRUE(text.empty());
}

TEST_F(WholeFile, DirectoryDeviceAndMissingFile) {
  std::string text;
  expect_failure(read_whole_file(dir_.string(), 1 << 20, text), dir_.string(), ErrorCode::kIo, "Is a directory");
  expect_failure(read_whole_file("/dev/zero", 1 << 20, text), "/dev/zero", ErrorCode::kIo,
                 "not a regular file (a character device)");
  const std::string missing = path("nothing.gltf");
  expect_failure(read_whole_file(missing, 1 << 20, text), missing, ErrorCode::kIo, "No such file or directory");
}

// The file is cut between open() (which took its size) and read_all(): the
// read finds the end early and says so, rather than returning the stale
// size's worth of bytes.
TEST_F(WholeFile, FileThatShrinksWhileReadIsAnError) {
  const std::string p = write("shrinks.bin", pattern(4096));
  InputFile file;
  ASSERT_FALSE(file.open(p, 1 << 20).has_value());
  ASSERT_EQ(file.size(), 4096u);
  fs::resize_file(p, 1000);
  std::vector<uint8_t> out;
  expect_failure(file.read_all(out), p, ErrorCode::kIo, "it changed while being read");
  EXPECT_TRUE(out.empty());
}

// Bytes appended after open(): the read stops at the size it allocated for
// and reports the change instead of taking a cut prefix as the file.
TEST_F(WholeFile, FileThatGrowsWhileReadIsAnError) {
  const std::string p = write("grows.bin", pattern(4096));
  InputFile file;
  ASSERT_FALSE(file.open(p, 1 << 20).has_value());
  {
    std::ofstream more(p, std::ios::binary | std::ios::app);
    more << pattern(100);
  }
  std::string out;
  expect_failure(file.read_all(out), p, ErrorCode::kIo, "it changed while being read");
  EXPECT_TRUE(out.empty());
}

// The image loaders read through the same reader.
TEST_F(WholeFile, ImageLoadersRefuseAFifoAtOnce) {
  const Fifo fifo(path("pipe.png"));
  for (const char* which : {"load_image", "load_png", "load_jpeg", "load_hdr_image"}) {
    SCOPED_TRACE(which);
    auto message_of = [](const auto& result) { return result.ok() ? std::string("loaded") : result.error().message; };
    const std::string message = returns_promptly(fifo, [&] {
      const std::string w = which;
      if (w == "load_image") return message_of(tessera::load_image(fifo.path()));
      if (w == "load_png") return message_of(tessera::load_png(fifo.path()));
      if (w == "load_jpeg") return message_of(tessera::load_jpeg(fifo.path()));
      return message_of(tessera::load_hdr_image(fifo.path()));
    });
    EXPECT_EQ(message, "cannot read '" + fifo.path() + "': not a regular file (a FIFO)");
  }
}

}  // namespace
