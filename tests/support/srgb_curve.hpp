// The sRGB transfer curve of IEC 61966-2-1 in double precision, written
// independently of the library's tables so that tests can check them:
// srgb_decode maps an encoded value in [0, 1] to linear, srgb_encode back.
#pragma once

#include <cmath>

namespace tessera::test {

inline double srgb_decode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
inline double srgb_encode(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

}  // namespace tessera::test
