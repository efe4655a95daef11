// The referee for rasterizer tests: a scalar, double-precision triangle
// rasterizer written from the conventions alone, sharing no code with the
// pipeline. Takes window-space vertices; gives coverage, per-pixel depth and
// interpolated attributes that the pipeline's output is checked against.
#pragma once

#include <cstdint>
#include <vector>

namespace tessera::test {

// Window coordinates: x right, y down, pixel (px, py) covers
// [px, px + 1) x [py, py + 1) and is sampled at its centre.
struct RefVertex {
  double x = 0, y = 0;     // window position, pixels
  double z = 0;            // window depth, interpolated without perspective
  double w = 1;            // clip w, for perspective-correct attributes
  std::vector<double> attrs;
};

enum class RefInterp {
  Smooth,         // perspective-correct
  NoPerspective,  // linear in screen space
  Flat,           // vertex 0's value, the provoking vertex
};

struct RefTriangle {
  RefVertex v[3];
};

struct RefFragment {
  int x = 0, y = 0;
  double z = 0;
  std::vector<double> attrs;
};

// A window coordinate snapped to 1/256 pixel: floor(v * 256 + 0.5).
// Requires a finite v with |v * 256| < 2^62; edge functions are then exact
// in 128 bits for any pixel an int can name.
constexpr int kRefSubpixelBits = 8;
int64_t ref_snap(double v);

// Whether the centre of pixel (px, py) is inside, by exact integer edge
// functions and the top-left rule; independent of winding.
bool ref_covers(const RefTriangle& tri, int px, int py);

// Every covered pixel inside [0, width) x [0, height), row by row, with z and
// attribute i interpolated per modes[i] (modes.size() must equal the
// vertices' attrs.size()).
std::vector<RefFragment> ref_rasterize(const RefTriangle& tri, const std::vector<RefInterp>& modes,
                                       int width, int height);

// How many of `tris` cover each pixel, row-major, width * height entries.
std::vector<int> ref_coverage_count(const std::vector<RefTriangle>& tris, int width, int height);

}  // namespace tessera::test
