// Small helpers the hand-parsed subcommands (render, view) share: whole
// numbers, sizes and SIMD target names.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli_options.hpp"
#include "tessera/types.hpp"

namespace tessera::app {

// A decimal number 0..max with nothing else in the string.
inline bool parse_uint(const char* s, uint32_t max, uint32_t* out) {
  if (*s == '\0') return false;
  uint64_t v = 0;
  for (const char* p = s; *p; ++p) {
    if (*p < '0' || *p > '9') return false;
    v = v * 10 + uint64_t(*p - '0');
    if (v > max) return false;
  }
  *out = uint32_t(v);
  return true;
}

// --size's value: WxH, each 1..16384; fails with the option's one line.
inline void parse_size(const std::string& v, uint32_t* width, uint32_t* height) {
  const size_t x = v.find('x');
  uint32_t w = 0, h = 0;
  if (x == std::string::npos || !parse_uint(v.substr(0, x).c_str(), 16384, &w) ||
      !parse_uint(v.substr(x + 1).c_str(), 16384, &h) || w == 0 || h == 0)
    fail("--size takes WxH with each between 1 and 16384, not '" + v + "'");
  *width = w, *height = h;
}

inline bool parse_simd(const std::string& v, SimdTarget* out) {
  if (v == "best") *out = SimdTarget::kBest;
  else if (v == "avx512") *out = SimdTarget::kAVX512;
  else if (v == "avx2") *out = SimdTarget::kAVX2;
  else if (v == "sse4") *out = SimdTarget::kSSE4;
  else if (v == "neon") *out = SimdTarget::kNEON;
  else return false;
  return true;
}

// `tessera render FILE ...` (scene_commands.cpp); argv holds the options
// after the file name.
int render_file(const std::string& path, int argc, char** argv);
// `tessera view [FILE] ...` (view_command.cpp); path empty: the built-in scene.
int view_file(const std::string& path, int argc, char** argv);

}  // namespace tessera::app
