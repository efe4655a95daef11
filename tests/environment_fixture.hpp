// What the environment lighting tests share: vector helpers in double,
// points spread over the sphere, equirectangular images made from a
// radiance function, and their irradiance by brute force in double.
// Included by environment_*_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "tessera/device.hpp"
#include "tessera/environment.hpp"

namespace tessera::scene::environment_fixture {

namespace fs = std::filesystem;
inline constexpr double kPiD = 3.14159265358979323846;

inline double luminance(Vec3f c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }
inline double length(Vec3f v) { return std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z); }
inline Vec3f unit(Vec3f v) {
  const double l = length(v);
  return {float(v.x / l), float(v.y / l), float(v.z / l)};
}

// n points spread evenly over the sphere (a Fibonacci lattice).
inline std::vector<Vec3f> sphere_points(int n) {
  std::vector<Vec3f> out;
  const double golden = kPiD * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - y * y);
    out.push_back({float(r * std::cos(golden * i)), float(y), float(r * std::sin(golden * i))});
  }
  return out;
}

// The direction of an equirectangular pixel centre, as environment.hpp says.
inline Vec3f equirect_dir(double u, double v) {
  const double phi = (u - 0.5) * 2.0 * kPiD, theta = v * kPiD;
  return {float(std::sin(phi) * std::sin(theta)), float(std::cos(theta)), float(-std::cos(phi) * std::sin(theta))};
}

template <class F>
inline ImageF make_equirect(uint32_t w, uint32_t h, F radiance) {
  ImageF img{w, h, std::vector<float>(size_t(w) * h * 4)};
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const Vec3f c = radiance(equirect_dir((x + 0.5) / w, (y + 0.5) / h));
      float* p = &img.pixels[(size_t(y) * w + x) * 4];
      p[0] = c.x;
      p[1] = c.y;
      p[2] = c.z;
      p[3] = 1.0f;
    }
  }
  return img;
}

// E(n) / pi of an equirectangular image by brute force in double: every
// pixel, its exact solid angle, the clamped cosine at its centre.
inline Vec3f brute_irradiance(const ImageF& img, Vec3f n) {
  double acc[3] = {0, 0, 0};
  for (uint32_t y = 0; y < img.height; ++y) {
    const double omega = 2.0 * kPiD / img.width *
                         (std::cos(kPiD * y / img.height) - std::cos(kPiD * (y + 1.0) / img.height));
    for (uint32_t x = 0; x < img.width; ++x) {
      const Vec3f d = equirect_dir((x + 0.5) / img.width, (y + 0.5) / img.height);
      const double c = double(d.x) * n.x + double(d.y) * n.y + double(d.z) * n.z;
      if (c <= 0) continue;
      const float* p = &img.pixels[(size_t(y) * img.width + x) * 4];
      for (int k = 0; k < 3; ++k) acc[k] += p[k] * c * omega;
    }
  }
  return {float(acc[0] / kPiD), float(acc[1] / kPiD), float(acc[2] / kPiD)};
}

}  // namespace tessera::scene::environment_fixture
