// Unwraps a Result in a test: a failed one fails the calling test with its
// message and gives a default value, so the test goes on to its assertions
// rather than crashing. Used by the device-level test suites.
#pragma once

#include <gtest/gtest.h>

#include <utility>

#include "tessera/result.hpp"

namespace tessera::test {

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? std::move(r).value() : T{};
}

}  // namespace tessera::test
