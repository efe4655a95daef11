// What the bad-input tests share: a 64 x 64 target's constants, a device
// made for them, must() (which throws, so a death test's child reports it),
// fails_with (the code expected and a message naming the fault, case
// insensitive) and a pixel count. Included by bad_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "support/render_helpers.hpp"
#include "tessera/device.hpp"

namespace tessera::test {

inline constexpr uint32_t kSize = 64;
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr uint32_t kRed = 0xFF0000FFu;  // RGBA8 (1, 0, 0, 1) read back little-endian
inline constexpr uint32_t kClear = 0;          // render()'s default clear colour (0, 0, 0, 0)
const Vec4f kRedF{1, 0, 0, 1};

// Throws rather than failing softly: a death test's child process reports
// the message and exits non-zero.
template <class T>
T must(Result<T> r) {
  if (!r.ok()) throw std::runtime_error("unexpected error: " + r.error().message);
  return std::move(r).value();
}

inline Device make_device(DeviceDesc desc = {.threads = 2}) { return must(Device::create(desc)); }

inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The call failed with `code` and a message that mentions `needle` (case
// insensitive), i.e. one a user can act on.
template <class R>
::testing::AssertionResult fails_with(const R& r, ErrorCode code, std::string_view needle) {
  if (r.ok())
    return ::testing::AssertionFailure() << "succeeded; expected " << to_string(code) << " naming '"
                                         << needle << "'";
  const Error& e = r.error();
  if (e.code != code)
    return ::testing::AssertionFailure() << "code is " << to_string(e.code) << " (\"" << e.message
                                         << "\"), expected " << to_string(code);
  if (e.message.empty()) return ::testing::AssertionFailure() << "empty message";
  if (lower(e.message).find(lower(needle)) == std::string::npos)
    return ::testing::AssertionFailure() << "message \"" << e.message << "\" does not name '" << needle
                                         << "'";
  return ::testing::AssertionSuccess();
}

inline size_t count_pixels(const std::vector<std::byte>& px, uint32_t color) {
  size_t n = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) n += rgba8_at(px, kSize, x, y) == color;
  return n;
}

}  // namespace tessera::test
