// The benchmark scenes (docs/benchmarks.md) as data: each scene's
// vertices, indices, camera and pipeline state, built on the CPU from their
// formulas and with no OpenGL in them. gl_reference.cpp turns a SceneDesc into buffers, a program
// and state, and times it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace tessera::glref {

inline constexpr int kWidth = 1920;
inline constexpr int kHeight = 1080;

struct Vertex {
  float pos[3];    // object space; NDC for the screen-space quads
  float color[4];  // 0..1, alpha included
  float uv[2];     // texture coordinates, 1.0 = one crate width
};

struct Mesh {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
};

// Column-major, as glUniformMatrix4fv takes it without transposing.
using Mat4 = std::array<float, 16>;

enum class RateUnit { kMpixels, kMtriangles, kFrames };
enum class Shading { kColor, kTextureTimesColor, kTexture };
enum class Filter { kNearest, kBilinear, kTrilinear };

struct SceneDesc {
  const char* name;
  RateUnit unit;
  double work_per_frame;  // fragments written (fill scenes) or triangles; 0 otherwise
  Shading shading;
  Filter filter;          // ignored for Shading::kColor
  float max_anisotropy;   // 1 = isotropic
  bool depth_test;        // LESS with writes when on; off means no depth read or write
  bool blend;             // src * srcAlpha + dst * (1 - srcAlpha) on all channels
  bool cull_back;         // counter-clockwise front faces
  Mesh (*build)();
  Mat4 (*mvp)();
};

namespace detail {

inline Mat4 identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

// m[col * 4 + row], products in double and rounded to float once.
using Mat4d = std::array<double, 16>;

inline Mat4d multiply(const Mat4d& a, const Mat4d& b) {
  Mat4d r{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[col * 4 + k];
      r[col * 4 + row] = s;
    }
  }
  return r;
}

inline Mat4 to_float(const Mat4d& m) {
  Mat4 r{};
  for (int i = 0; i < 16; ++i) r[i] = float(m[i]);
  return r;
}

// gluPerspective: maps view-space z = -near to NDC -1 and z = -far to +1.
inline Mat4d perspective(double fovy_deg, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(fovy_deg * std::numbers::pi / 360.0);
  Mat4d m{};
  m[0] = f / aspect;
  m[5] = f;
  m[10] = (far + near) / (near - far);
  m[11] = -1.0;
  m[14] = 2.0 * far * near / (near - far);
  return m;
}

// gluLookAt given the forward direction instead of a target point; forward
// and up must be unit length and orthogonal.
inline Mat4d look_along(const std::array<double, 3>& eye, const std::array<double, 3>& fwd,
                        const std::array<double, 3>& up) {
  const std::array<double, 3> side = {fwd[1] * up[2] - fwd[2] * up[1], fwd[2] * up[0] - fwd[0] * up[2],
                                      fwd[0] * up[1] - fwd[1] * up[0]};
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  Mat4d m{};
  for (int c = 0; c < 3; ++c) {
    m[c * 4 + 0] = side[c];
    m[c * 4 + 1] = up[c];
    m[c * 4 + 2] = -fwd[c];
  }
  m[12] = -dot(side, eye);
  m[13] = -dot(up, eye);
  m[14] = dot(fwd, eye);
  m[15] = 1.0;
  return m;
}

// c_k = (32 k + 31, 255 - 32 k, 128, alpha) over 255.
inline std::array<float, 4> quad_color(int k, int alpha) {
  return {float(32 * k + 31) / 255.0f, float(255 - 32 * k) / 255.0f, 128.0f / 255.0f, float(alpha) / 255.0f};
}

enum class QuadColoring { kFlat, kCorners };

// `count` full-screen quads, quad k at NDC depth z(k), corners c0..c3 =
// (-1,-1), (1,-1), (1,1), (-1,1) as triangles (c0,c1,c2), (c0,c2,c3). The uv
// span of 7.5 x 4.21875 crate widths is 1920 x 1080 texels: a texel a pixel.
template <typename DepthOf>
Mesh screen_quads(int count, DepthOf depth_of, QuadColoring coloring, int alpha) {
  static constexpr float kCorner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  static constexpr float kUv[4][2] = {{0, 0}, {7.5f, 0}, {7.5f, 4.21875f}, {0, 4.21875f}};
  static constexpr float kCornerColor[4][4] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}};
  Mesh mesh;
  for (int k = 0; k < count; ++k) {
    const auto flat = quad_color(k % 8, alpha);
    const float z = depth_of(k);
    const uint32_t base = uint32_t(mesh.vertices.size());
    for (int c = 0; c < 4; ++c) {
      Vertex v{.pos = {kCorner[c][0], kCorner[c][1], z}, .color = {}, .uv = {kUv[c][0], kUv[c][1]}};
      const float* color = coloring == QuadColoring::kFlat ? flat.data() : kCornerColor[c];
      for (int i = 0; i < 4; ++i) v.color[i] = color[i];
      mesh.vertices.push_back(v);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
  }
  return mesh;
}

inline float fill_depth(int k) { return 0.5f - 0.05f * float(k); }
inline float depth_complexity_depth(int k) { return -0.9f + 0.1f * float(k); }

inline Mesh fill_flat_mesh() { return screen_quads(8, fill_depth, QuadColoring::kFlat, 255); }
inline Mesh fill_gouraud_mesh() { return screen_quads(8, fill_depth, QuadColoring::kCorners, 255); }
inline Mesh fill_blend_mesh() { return screen_quads(8, fill_depth, QuadColoring::kFlat, 128); }
inline Mesh depth_complexity_mesh() {
  return screen_quads(16, depth_complexity_depth, QuadColoring::kFlat, 255);
}

// Floor y = 0, x in {-1000, 1000}, z in {-2000, 10}, uv = (x / 2, z / 2);
// white vertices, so the colour is the texel.
inline Mesh landscape_mesh() {
  static constexpr float kCorner[4][2] = {{-1000, 10}, {1000, 10}, {1000, -2000}, {-1000, -2000}};
  Mesh mesh;
  for (const auto& c : kCorner) {
    mesh.vertices.push_back(
        Vertex{.pos = {c[0], 0, c[1]}, .color = {1, 1, 1, 1}, .uv = {c[0] / 2, c[1] / 2}});
  }
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

inline Mat4 landscape_mvp() {
  const double pitch = 12.0 * std::numbers::pi / 180.0;
  const Mat4d view = look_along({0, 1.5, 0}, {0, -std::sin(pitch), -std::cos(pitch)},
                                {0, std::cos(pitch), -std::sin(pitch)});
  return to_float(multiply(perspective(60.0, 16.0 / 9.0, 0.1, 3000.0), view));
}

inline constexpr int kGridCellsX = 1000;
inline constexpr int kGridCellsY = 500;

// Vertex (i, j) at index j * 1001 + i; cell (i, j) is triangles (a, b, c)
// and (a, c, d), counter-clockwise seen from the camera at the origin.
inline Mesh many_tris_mesh() {
  Mesh mesh;
  mesh.vertices.reserve(size_t(kGridCellsX + 1) * (kGridCellsY + 1));
  for (int j = 0; j <= kGridCellsY; ++j) {
    for (int i = 0; i <= kGridCellsX; ++i) {
      const double x = -1.6 + 3.2 * i / kGridCellsX;
      const double y = -0.9 + 1.8 * j / kGridCellsY;
      const double z = -2.0 + 0.05 * std::sin(10.0 * x) * std::cos(10.0 * y);
      mesh.vertices.push_back(Vertex{.pos = {float(x), float(y), float(z)},
                                     .color = {float(i) / kGridCellsX, float(j) / kGridCellsY,
                                               128.0f / 255.0f, 1.0f},
                                     .uv = {0, 0}});
    }
  }
  mesh.indices.reserve(size_t(kGridCellsX) * kGridCellsY * 6);
  const uint32_t row = kGridCellsX + 1;
  for (uint32_t j = 0; j < uint32_t(kGridCellsY); ++j) {
    for (uint32_t i = 0; i < uint32_t(kGridCellsX); ++i) {
      const uint32_t a = j * row + i, b = a + 1, c = a + row + 1, d = a + row;
      for (uint32_t v : {a, b, c, a, c, d}) mesh.indices.push_back(v);
    }
  }
  return mesh;
}

inline Mat4 many_tris_mvp() { return to_float(perspective(48.455, 16.0 / 9.0, 0.1, 10.0)); }

}  // namespace detail

inline constexpr double kFillFragments = 8.0 * kWidth * kHeight;

inline const std::vector<SceneDesc>& scenes() {
  using namespace detail;
  static const std::vector<SceneDesc> list = {
      {"fill_flat", RateUnit::kMpixels, kFillFragments, Shading::kColor, Filter::kNearest, 1, false, false,
       false, fill_flat_mesh, identity},
      {"fill_gouraud", RateUnit::kMpixels, kFillFragments, Shading::kColor, Filter::kNearest, 1, false,
       false, false, fill_gouraud_mesh, identity},
      {"fill_tex_nearest", RateUnit::kMpixels, kFillFragments, Shading::kTextureTimesColor, Filter::kNearest,
       1, false, false, false, fill_flat_mesh, identity},
      {"fill_tex_bilinear", RateUnit::kMpixels, kFillFragments, Shading::kTextureTimesColor,
       Filter::kBilinear, 1, false, false, false, fill_flat_mesh, identity},
      {"fill_blend", RateUnit::kMpixels, kFillFragments, Shading::kTextureTimesColor, Filter::kBilinear, 1,
       false, true, false, fill_blend_mesh, identity},
      // Added to the original set: fill_blend with the flat colour c_k instead
      // of the texel times it, so blending is measured before textures exist.
      {"fill_blend_flat", RateUnit::kMpixels, kFillFragments, Shading::kColor, Filter::kNearest, 1, false,
       true, false, fill_blend_mesh, identity},
      {"depth_complexity", RateUnit::kFrames, 0, Shading::kColor, Filter::kNearest, 1, true, false, false,
       depth_complexity_mesh, identity},
      {"landscape_nearest", RateUnit::kFrames, 0, Shading::kTexture, Filter::kNearest, 1, true, false, false,
       landscape_mesh, landscape_mvp},
      {"landscape_bilinear", RateUnit::kFrames, 0, Shading::kTexture, Filter::kBilinear, 1, true, false,
       false, landscape_mesh, landscape_mvp},
      {"landscape_trilinear", RateUnit::kFrames, 0, Shading::kTexture, Filter::kTrilinear, 1, true, false,
       false, landscape_mesh, landscape_mvp},
      {"landscape_aniso16", RateUnit::kFrames, 0, Shading::kTexture, Filter::kTrilinear, 16, true, false,
       false, landscape_mesh, landscape_mvp},
      {"many_tris", RateUnit::kMtriangles, double(kGridCellsX) * kGridCellsY * 2, Shading::kColor,
       Filter::kNearest, 1, true, false, true, many_tris_mesh, many_tris_mvp},
  };
  return list;
}

}  // namespace tessera::glref
