// Building the pipeline's error messages: an Error from a code and its
// text, and sizes written as the messages write them ("640x360"). Used by
// the device layer's validation and the blitter.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "tessera/result.hpp"

namespace tessera::detail {

inline Error invalid(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

inline std::string size_text(uint32_t w, uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace tessera::detail
