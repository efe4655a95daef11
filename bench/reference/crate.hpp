// The "crate" texture of docs/benchmarks.md and its mip chain, computed
// on the CPU exactly as defined there (integer formulas, integer 2 x 2 box
// filter rounding half up), so OpenGL samples the same texels Tessera does. Used by
// gl_reference.cpp, which uploads every level itself instead of trusting
// glGenerateMipmap's filter.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace tessera::glref {

struct TextureLevel {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // row y = 0 first (v = 0), 4 bytes a texel
};

inline constexpr int kCrateSize = 256;

inline TextureLevel make_crate() {
  TextureLevel level{.width = kCrateSize, .height = kCrateSize,
                     .rgba = std::vector<uint8_t>(size_t(kCrateSize) * kCrateSize * 4)};
  for (int y = 0; y < kCrateSize; ++y) {
    for (int x = 0; x < kCrateSize; ++x) {
      const bool border = x < 8 || x >= 248 || y < 8 || y >= 248;
      const bool diag = std::abs(x - y) < 6 || std::abs(x + y - 255) < 6;
      const int grain = ((x * 7 + y * 13) % 17) * 2;
      const bool plank = (y / 32) % 2 == 0;
      int r = 0, g = 0, b = 0;
      if (border || diag) {
        r = 90, g = 55, b = 25;
      } else if (plank) {
        r = 180 - grain, g = 120 - grain, b = 60 - grain / 2;
      } else {
        r = 150 - grain, g = 95 - grain, b = 45 - grain / 2;
      }
      uint8_t* texel = &level.rgba[(size_t(y) * kCrateSize + x) * 4];
      texel[0] = uint8_t(r);
      texel[1] = uint8_t(g);
      texel[2] = uint8_t(b);
      texel[3] = 255;
    }
  }
  return level;
}

// Level n + 1 from level n: each channel (a + b + c + d + 2) / 4 over the
// 2 x 2 block. The crate is square and a power of two, so every level halves
// both sides exactly down to 1 x 1.
inline TextureLevel downsample(const TextureLevel& src) {
  TextureLevel dst{.width = src.width / 2, .height = src.height / 2, .rgba = {}};
  dst.rgba.resize(size_t(dst.width) * dst.height * 4);
  auto at = [&](int x, int y, int c) { return int(src.rgba[(size_t(y) * src.width + x) * 4 + c]); };
  for (int y = 0; y < dst.height; ++y) {
    for (int x = 0; x < dst.width; ++x) {
      for (int c = 0; c < 4; ++c) {
        const int sum = at(2 * x, 2 * y, c) + at(2 * x + 1, 2 * y, c) + at(2 * x, 2 * y + 1, c) +
                        at(2 * x + 1, 2 * y + 1, c);
        dst.rgba[(size_t(y) * dst.width + x) * 4 + c] = uint8_t((sum + 2) / 4);
      }
    }
  }
  return dst;
}

// Levels 0 (256 x 256) to 8 (1 x 1).
inline std::vector<TextureLevel> make_crate_mip_chain() {
  std::vector<TextureLevel> chain;
  chain.push_back(make_crate());
  while (chain.back().width > 1) chain.push_back(downsample(chain.back()));
  return chain;
}

}  // namespace tessera::glref
