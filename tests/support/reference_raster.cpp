// The reference rasterizer (see reference_raster.hpp): snapped integer
// positions, exact 128-bit edge functions at pixel centres, the top-left
// rule, and double-precision interpolation. Deliberately one pixel at a time
// with no incremental stepping, so each decision can be checked by hand.
#include "support/reference_raster.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tessera::test {
namespace {

// 128 bits: a snapped coordinate is below 2^62 and a pixel centre below
// 2^40, so a difference is below 2^63 and an edge function below 2^127.
__extension__ using i128 = __int128;

constexpr int64_t kSubpixel = int64_t(1) << kRefSubpixelBits;
constexpr int64_t kHalfPixel = kSubpixel / 2;

// The triangle with area2 > 0: when the input runs the other way, vertices
// 1 and 2 trade places. orig[k] is the input index of position k, so vertex
// 0, the provoking vertex, stays at position 0.
struct Oriented {
  i128 x[3], y[3];
  i128 area2 = 0;
  int orig[3] = {0, 1, 2};
};

Oriented orient(const RefTriangle& tri) {
  Oriented t;
  for (int k = 0; k < 3; ++k) {
    t.x[k] = ref_snap(tri.v[k].x);
    t.y[k] = ref_snap(tri.v[k].y);
  }
  t.area2 = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
  if (t.area2 < 0) {
    std::swap(t.x[1], t.x[2]);
    std::swap(t.y[1], t.y[2]);
    std::swap(t.orig[1], t.orig[2]);
    t.area2 = -t.area2;
  }
  return t;
}

// Edge k runs from position k to position (k + 1) % 3; the vertex opposite
// it is position (k + 2) % 3.
i128 edge_value(const Oriented& t, int k, i128 px, i128 py) {
  const int i = k;
  const int j = (k + 1) % 3;
  return (t.x[j] - t.x[i]) * (py - t.y[i]) - (t.y[j] - t.y[i]) * (px - t.x[i]);
}

// D3D's top-left rule in y-down coordinates for an edge of a triangle with
// area2 > 0: a top edge is horizontal with the interior below it, which
// here means it runs towards +x; a left edge runs up (towards -y).
bool is_top_left(const Oriented& t, int k) {
  const int j = (k + 1) % 3;
  const i128 dx = t.x[j] - t.x[k];
  const i128 dy = t.y[j] - t.y[k];
  return dy < 0 || (dy == 0 && dx > 0);
}

i128 centre_fx(int p) { return i128(p) * kSubpixel + kHalfPixel; }

bool covers(const Oriented& t, int px, int py) {
  if (t.area2 == 0) return false;
  const i128 cx = centre_fx(px);
  const i128 cy = centre_fx(py);
  for (int k = 0; k < 3; ++k) {
    const i128 e = edge_value(t, k, cx, cy);
    if (e < 0 || (e == 0 && !is_top_left(t, k))) return false;
  }
  return true;
}

// floor(a / 256) for any sign: >> on a negative value is arithmetic (C++20).
int64_t floor_to_pixel(i128 fx) { return int64_t(fx >> kRefSubpixelBits); }

// Calls fn(px, py) for each covered pixel inside the image, row by row. The
// loop bounds are the pixels whose centres lie in the snapped bounding box,
// clamped to the image; covers() alone decides.
template <class Fn>
void for_each_covered(const Oriented& t, int width, int height, Fn&& fn) {
  if (t.area2 == 0 || width <= 0 || height <= 0) return;
  const i128 min_x = std::min({t.x[0], t.x[1], t.x[2]});
  const i128 max_x = std::max({t.x[0], t.x[1], t.x[2]});
  const i128 min_y = std::min({t.y[0], t.y[1], t.y[2]});
  const i128 max_y = std::max({t.y[0], t.y[1], t.y[2]});
  const int64_t x0 = std::max<int64_t>(0, floor_to_pixel(min_x - kHalfPixel));
  const int64_t x1 = std::min<int64_t>(width - 1, floor_to_pixel(max_x - kHalfPixel));
  const int64_t y0 = std::max<int64_t>(0, floor_to_pixel(min_y - kHalfPixel));
  const int64_t y1 = std::min<int64_t>(height - 1, floor_to_pixel(max_y - kHalfPixel));
  for (int64_t py = y0; py <= y1; ++py) {
    for (int64_t px = x0; px <= x1; ++px) {
      if (covers(t, int(px), int(py))) fn(int(px), int(py));
    }
  }
}

}  // namespace

int64_t ref_snap(double v) {
  const double scaled = v * double(kSubpixel);
  assert(std::isfinite(scaled) && std::fabs(scaled) < 0x1p62 &&
         "ref_snap: coordinate outside what the reference handles exactly");
  return int64_t(std::floor(scaled + 0.5));
}

bool ref_covers(const RefTriangle& tri, int px, int py) { return covers(orient(tri), px, py); }

std::vector<RefFragment> ref_rasterize(const RefTriangle& tri, const std::vector<RefInterp>& modes,
                                       int width, int height) {
  for (const RefVertex& v : tri.v) {
    assert(v.attrs.size() == modes.size() && "ref_rasterize: one mode per attribute");
    assert(v.w != 0.0 && "ref_rasterize: clip w of 0 has no perspective division");
    (void)v;
  }
  const Oriented t = orient(tri);
  const double area2 = double(t.area2);
  std::vector<RefFragment> out;

  for_each_covered(t, width, height, [&](int px, int py) {
    // lambda[i] weights input vertex i: the edge function of the edge
    // opposite it, over area2, so the three sum to 1.
    double lambda[3];
    for (int k = 0; k < 3; ++k) {
      const int opposite = t.orig[(k + 2) % 3];
      lambda[opposite] = double(edge_value(t, k, centre_fx(px), centre_fx(py))) / area2;
    }

    RefFragment f;
    f.x = px;
    f.y = py;
    for (int i = 0; i < 3; ++i) f.z += lambda[i] * tri.v[i].z;
    f.attrs.resize(modes.size());
    for (size_t a = 0; a < modes.size(); ++a) {
      switch (modes[a]) {
        case RefInterp::Flat:
          f.attrs[a] = tri.v[0].attrs[a];
          break;
        case RefInterp::NoPerspective:
          for (int i = 0; i < 3; ++i) f.attrs[a] += lambda[i] * tri.v[i].attrs[a];
          break;
        case RefInterp::Smooth: {
          // Attributes are linear in clip space, so a / w and 1 / w are
          // linear on screen; their ratio recovers a.
          double num = 0, den = 0;
          for (int i = 0; i < 3; ++i) {
            num += lambda[i] * tri.v[i].attrs[a] / tri.v[i].w;
            den += lambda[i] / tri.v[i].w;
          }
          f.attrs[a] = num / den;
          break;
        }
      }
    }
    out.push_back(std::move(f));
  });
  return out;
}

std::vector<int> ref_coverage_count(const std::vector<RefTriangle>& tris, int width, int height) {
  std::vector<int> count(size_t(std::max(width, 0)) * size_t(std::max(height, 0)), 0);
  for (const RefTriangle& tri : tris) {
    for_each_covered(orient(tri), width, height,
                     [&](int px, int py) { ++count[size_t(py) * size_t(width) + size_t(px)]; });
  }
  return count;
}

}  // namespace tessera::test
