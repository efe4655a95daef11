// Property tests of the watertight rule: seeded random meshes whose
// triangles share edges (fans, jittered quad grids with random diagonals and
// windings, near the guard band, and through the near plane) are run through
// the front-end stages (clip, to_window, setup, rasterize_tile), counting each
// covered sample; every pixel inside a mesh must be covered exactly once and
// none outside at all. The Device must draw the same coverage, with no cracks.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "clip/clipper.hpp"
#include "raster/rasterizer.hpp"
#include "setup/triangle_setup.hpp"
#include "support/rng.hpp"
#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

using detail::ClipPlanes;
using detail::WinVertex;

constexpr uint32_t kSize = 256;  // the target, square
constexpr int kTile = 64;
constexpr double kTwoPi = 6.283185307179586;


// Clip-space vertices (each computed once, so shared vertices are shared bit
// for bit) and triangles indexing them.
struct Mesh {
  std::vector<std::array<float, 4>> clip;
  std::vector<std::array<uint32_t, 3>> tris;
};

// A triangle with random winding and a random first vertex.
void add_triangle(Rng& rng, Mesh& m, uint32_t a, uint32_t b, uint32_t c) {
  std::array<uint32_t, 3> t = rng.coin() ? std::array<uint32_t, 3>{a, b, c} : std::array<uint32_t, 3>{a, c, b};
  std::rotate(t.begin(), t.begin() + rng.range(0, 2), t.end());
  m.tris.push_back(t);
}

// Window pixels to clip space with the library's own matrix product, as an
// application would before drawing with an identity mvp. A lattice mesh
// rounds its vertices to half pixels first, so that pixel centres lie on its
// shared and outer edges and on its vertices, where the top-left rule
// decides; with the power-of-two target the product stays exact there.
std::array<float, 4> window_point(double x, double y, bool lattice) {
  static const Mat4f m = window_to_clip(kSize, kSize);
  if (lattice) x = std::nearbyint(x * 2) / 2, y = std::nearbyint(y * 2) / 2;
  const Vec4f c = m * Vec4f{float(x), float(y), 0.0f, 1.0f};
  return {c.x, c.y, c.z, c.w};
}

// Quads of a (nx + 1) x (ny + 1) vertex grid, each split along a random
// diagonal. Vertices jittered by at most 0.2 of a cell keep every quad convex
// (a corner and the diagonal between its neighbours move at most 0.28 + 0.28
// of a cell towards each other, under the 0.71 between them), so either
// diagonal gives two triangles of the quad's orientation.
void add_grid_triangles(Rng& rng, Mesh& m, int nx, int ny, uint32_t first) {
  auto id = [&](int i, int j) { return first + uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng.coin()) {
        add_triangle(rng, m, a, b, c), add_triangle(rng, m, a, c, d);
      } else {
        add_triangle(rng, m, a, b, d), add_triangle(rng, m, b, c, d);
      }
    }
  }
}

// A closed fan: rim vertices at increasing angles around a centre, gaps
// within [0.7, 1.3] of the mean (so under 2 rad for 6+ rim vertices: every
// fan triangle is convex at the centre) and radii >= 4 px, so snapping to
// 1/256 px cannot flip a triangle (on the half-pixel lattice, radii >= 20
// px keep each triangle's area of 28 px^2 or more above what moving its
// vertices by 0.35 px can change). `guard`: radii up to 29000 px, kept
// within +-30000 px.
Mesh make_fan(Rng& rng, bool guard, bool lattice) {
  Mesh m;
  const double cx = rng.uniform(-40, kSize + 40), cy = rng.uniform(-40, kSize + 40);
  m.clip.push_back(window_point(cx, cy, lattice));
  const int k = rng.range(6, 24);
  std::vector<double> gaps(static_cast<size_t>(k));
  double sum = 0;
  for (double& g : gaps) sum += g = rng.uniform(0.7, 1.3);
  double angle = rng.uniform(0, kTwoPi);
  for (int i = 0; i < k; ++i) {
    const double dx = std::cos(angle), dy = std::sin(angle);
    double r = guard ? rng.uniform(1000, 29000) : rng.uniform(lattice ? 20 : 4, 140);
    if (dx != 0) r = std::min(r, ((dx > 0 ? 30000 : -30000) - cx) / dx);
    if (dy != 0) r = std::min(r, ((dy > 0 ? 30000 : -30000) - cy) / dy);
    m.clip.push_back(window_point(cx + r * dx, cy + r * dy, lattice));
    angle += gaps[size_t(i)] / sum * kTwoPi;
  }
  for (int i = 0; i < k; ++i) add_triangle(rng, m, 0, uint32_t(1 + i), uint32_t(1 + (i + 1) % k));
  return m;
}

// A jittered grid over the target; `guard`: cells of 500 px and more, the
// grid spanning up to +-30000 px with an edge often crossing the target. On
// the lattice, cells of 10 px or more keep quads convex (a margin of 1.4 px
// against moves of 0.35 px per vertex).
Mesh make_grid(Rng& rng, bool guard, bool lattice) {
  Mesh m;
  const int nx = rng.range(2, 12), ny = rng.range(2, 12);
  auto span = [&](int n, double* origin, double* cell) {
    if (guard) {
      const double w = rng.uniform(1000, 59000);
      *origin = rng.uniform(std::max(-30000.0, 50 - w), std::min(200.0, 30000 - w));
      *cell = w / n;
    } else {
      *cell = rng.uniform(lattice ? 10 : 2, 40);
      *origin = rng.uniform(20 - *cell * n, kSize - 20);
    }
  };
  double x0, cw, y0, ch;
  span(nx, &x0, &cw);
  span(ny, &y0, &ch);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      // Clamped into +-30000 px: only outer vertices move, and they stay
      // within their jitter box (the grid starts and ends inside the band).
      const double x = std::clamp(x0 + cw * (i + rng.uniform(-0.2, 0.2)), -30000.0, 30000.0);
      const double y = std::clamp(y0 + ch * (j + rng.uniform(-0.2, 0.2)), -30000.0, 30000.0);
      m.clip.push_back(window_point(x, y, lattice));
    }
  }
  add_grid_triangles(rng, m, nx, ny, 0);
  return m;
}

// ---- The front-end stages, as src/device/front_end.cpp chains them ----

struct Stages {
  detail::ViewportTransform vt{.scale_x = kSize * 0.5f, .offset_x = kSize * 0.5f,
                               .scale_y = -(kSize * 0.5f), .offset_y = kSize * 0.5f,
                               .scale_z = 0.5f, .offset_z = 0.5f};
  ClipPlanes planes = detail::make_clip_planes(0, 0, float(kSize), float(kSize), nullptr, 0);
  detail::SetupParams params{.scissor = {0, 0, int32_t(kSize), int32_t(kSize)}};
};

struct ClipStats {
  uint64_t clipped = 0;       // triangles that went through clip_triangle
  uint64_t near_clipped = 0;  // ... with a vertex behind the near plane
  uint64_t guard_clipped = 0; // ... with a vertex beyond the guard band
};

// Adds the samples triangle `win` covers to `count` (row-major, kSize^2).
void rasterize_into(const Stages& st, const WinVertex win[3], std::vector<int>& count) {
  detail::TriangleSetup tri{};
  if (detail::setup_triangle(win, st.params, false, nullptr, &tri) != detail::SetupResult::kEmitted) return;
  constexpr uint32_t nb = kTile / detail::kBlockSize;
  detail::Block blocks[nb * nb];
  for (int ty = 0; ty < int(kSize) / kTile; ++ty) {
    for (int tx = 0; tx < int(kSize) / kTile; ++tx) {
      const detail::TileRect rect{tx * kTile, ty * kTile, nb, nb};
      detail::RasterCounters counters;
      const uint32_t n = detail::rasterize_tile(tri, rect, detail::HizView{}, blocks, &counters);
      for (uint32_t k = 0; k < n; ++k) {
        const int px = rect.x0 + blocks[k].bx * detail::kBlockSize, py = rect.y0 + blocks[k].by * detail::kBlockSize;
        for (int l = 0; l < detail::kBlockPixels; ++l) {
          if (blocks[k].mask & (1u << l))
            ++count[size_t(py + detail::kBlockLaneY[l]) * kSize + size_t(px + detail::kBlockLaneX[l])];
        }
      }
    }
  }
}

// Coverage counts of a mesh: each triangle culled when wholly outside one
// plane, clipped when it crosses one, divided by w and set up, then
// rasterized over every tile of the target.
std::vector<int> stage_coverage(const Stages& st, const Mesh& m, ClipStats* stats) {
  std::vector<int> count(size_t(kSize) * kSize, 0);
  for (const auto& t : m.tris) {
    const float* v[3] = {m.clip[t[0]].data(), m.clip[t[1]].data(), m.clip[t[2]].data()};
    uint32_t oc_and = ~0u, oc_or = 0;
    for (const float* p : v) {
      const uint32_t oc = detail::clip_outcode(p, st.planes);
      oc_and &= oc, oc_or |= oc;
    }
    if (oc_and != 0) continue;
    if (oc_or == 0) {
      const WinVertex win[3] = {detail::to_window(v[0], st.vt, nullptr), detail::to_window(v[1], st.vt, nullptr),
                                detail::to_window(v[2], st.vt, nullptr)};
      rasterize_into(st, win, count);
      continue;
    }
    ++stats->clipped;
    if (oc_or & (1u << detail::kClipNear)) ++stats->near_clipped;
    if (oc_or & (0xFu << detail::kClipGuardLeft)) ++stats->guard_clipped;
    float poly[detail::kMaxClipVertices * 4];
    const int n = detail::clip_triangle(v[0], v[1], v[2], 4, st.planes, oc_or, poly);
    WinVertex win[detail::kMaxClipVertices];
    for (int k = 0; k < n; ++k) win[k] = detail::to_window(poly + 4 * k, st.vt, nullptr);
    for (int k = 1; k + 1 < n; ++k) {
      const WinVertex fan[3] = {win[0], win[k], win[k + 1]};
      rasterize_into(st, fan, count);
    }
  }
  return count;
}

// ---- The outline of a mesh that needs no clipping, exactly ----

enum class Where : uint8_t { kOutside, kInside, kOnBoundary };

int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }  // b > 0
int64_t ceil_div(int64_t a, int64_t b) { return -floor_div(-a, b); }

// Each pixel centre against the mesh's boundary (edges used by one
// triangle), in the snapped 1/256 px coordinates setup uses: even-odd
// crossings of a ray towards +x, exact in int64 (coordinates below 2^23,
// products below 2^49); centres exactly on a boundary edge are kOnBoundary.
// With uses_wanted = 2 the same walk over the shared edges marks the centres
// on them (kOnBoundary) and nothing else is meaningful.
std::vector<Where> classify(const Stages& st, const Mesh& m, int uses_wanted = 1) {
  std::vector<int64_t> sx(m.clip.size()), sy(m.clip.size());
  for (size_t i = 0; i < m.clip.size(); ++i) {
    const WinVertex w = detail::to_window(m.clip[i].data(), st.vt, nullptr);
    sx[i] = ref_snap(w.x), sy[i] = ref_snap(w.y);
  }
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (const auto& t : m.tris)
    for (int e = 0; e < 3; ++e) ++uses[std::minmax(t[e], t[(e + 1) % 3])];
  std::vector<std::pair<uint32_t, uint32_t>> boundary;
  for (const auto& [edge, n] : uses)
    if (n == uses_wanted) boundary.push_back(edge);

  std::vector<Where> where(size_t(kSize) * kSize, Where::kOutside);
  std::vector<int64_t> firsts;  // per crossing: the first pixel whose centre is not left of it
  for (int py = 0; py < int(kSize); ++py) {
    const int64_t cy = int64_t(py) * 256 + 128;
    Where* row = where.data() + size_t(py) * kSize;
    firsts.clear();
    std::vector<int64_t> on_edge;
    for (const auto& [a, b] : boundary) {
      const int64_t xa = sx[a], ya = sy[a], xb = sx[b], yb = sy[b];
      if (cy < std::min(ya, yb) || cy > std::max(ya, yb)) continue;
      if (ya == yb) {  // horizontal, on this row: its centres are on the boundary
        const int64_t lo = ceil_div(std::min(xa, xb) - 128, 256), hi = floor_div(std::max(xa, xb) - 128, 256);
        for (int64_t px = std::max<int64_t>(lo, 0); px <= std::min<int64_t>(hi, kSize - 1); ++px)
          on_edge.push_back(px);
        continue;
      }
      // Crossing at x = num / den (den > 0).
      const int64_t den = std::abs(yb - ya);
      const int64_t num = (yb > ya) ? xa * den + (cy - ya) * (xb - xa) : xb * den + (cy - yb) * (xa - xb);
      const int64_t off = num - 128 * den;  // 256 * den * px == off for a centre on the edge
      if (off % (256 * den) == 0) on_edge.push_back(off / (256 * den));
      // Half-open in y, so a vertex on the row counts once.
      if ((ya > cy) != (yb > cy)) firsts.push_back(ceil_div(off, 256 * den));
    }
    std::sort(firsts.begin(), firsts.end());
    size_t passed = 0;  // crossings not right of the current centre
    for (int px = 0; px < int(kSize); ++px) {
      while (passed < firsts.size() && firsts[passed] <= px) ++passed;
      const size_t right = firsts.size() - passed;
      row[px] = (right % 2 == 1) ? Where::kInside : Where::kOutside;
    }
    for (int64_t px : on_edge)
      if (px >= 0 && px < int64_t(kSize)) row[px] = Where::kOnBoundary;
  }
  return where;
}

std::string pixel_report(const char* what, int x, int y, int count) {
  std::ostringstream s;
  s << what << " pixel (" << x << ", " << y << ") covered " << count << " times";
  return s.str();
}

// ---- The Device: draws a mesh with the Solid shader and an identity mvp ----

constexpr uint32_t kWhite = 0xFFFFFFFFu;

Device make_device() {
  auto d = Device::create({});
  EXPECT_TRUE(bool(d)) << (d ? "" : d.error().message);
  return std::move(*d);
}

// The mesh's clip-space positions go in unchanged (identity mvp: every
// product is by 1 or 0, so exact), so the Device sees the same vertices the
// stage-level count did.
std::vector<uint32_t> device_image(Device& dev, const Mesh& m) {
  DrawSpec d;
  d.program = Solid_program();
  d.pipeline.bindings[0].stride = 4 * sizeof(float);
  for (const auto& c : m.clip) d.vertices.insert(d.vertices.end(), c.begin(), c.end());
  for (const auto& t : m.tris) d.indices.insert(d.indices.end(), t.begin(), t.end());
  TargetSpec ts;
  ts.width = ts.height = kSize;
  const Rendered r = render(dev, ts, std::span(&d, 1));
  std::vector<uint32_t> px;
  if (r.color.empty() || r.color[0].size() != size_t(kSize) * kSize * 4) return px;
  px.resize(size_t(kSize) * kSize);
  std::memcpy(px.data(), r.color[0].data(), px.size() * 4);
  return px;
}

// The Device draws exactly the pixels the stages counted, so no pixel
// inside the mesh is left at the clear colour (a crack) and none outside is
// touched. Returns the first difference, or empty.
std::string compare_device(const std::vector<uint32_t>& img, const std::vector<int>& count,
                           const std::vector<Where>* where) {
  if (img.size() != count.size()) return "no image";
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const size_t i = size_t(y) * kSize + x;
      if (where != nullptr && (*where)[i] == Where::kInside && img[i] == 0)
        return pixel_report("crack: inside", int(x), int(y), 0) + " by the Device";
      if (img[i] != (count[i] > 0 ? kWhite : 0u)) {
        std::ostringstream s;
        s << "Device pixel (" << x << ", " << y << ") is 0x" << std::hex << img[i] << std::dec
          << " but the stages covered it " << count[i] << " times";
        return s.str();
      }
    }
  }
  return "";
}

// Meshes that need no clipping: every centre inside the outline is covered
// exactly once, on it at most once, outside it never.
TEST(Watertight, MeshesCoverEveryInsidePixelExactlyOnce) {
  const Stages st;
  Device dev = make_device();
  struct Kind {
    const char* name;
    bool fan, guard;
    int count;
  } kinds[] = {{"fan", true, false, 120}, {"grid", false, false, 120}, {"guard-band fan", true, true, 60},
               {"guard-band grid", false, true, 60}};
  int failures = 0;
  for (const Kind& kind : kinds) {
    uint64_t inside_total = 0, boundary_total = 0, shared_total = 0;
    for (int i = 0; i < kind.count && failures < 5; ++i) {
      const uint64_t seed = uint64_t(i) * 4 + uint64_t(&kind - kinds) + 1;
      Rng rng(seed * 0x2545F4914F6CDD1Dull);
      // Every other ordinary mesh on the half-pixel lattice.
      const bool lattice = !kind.guard && i % 2 == 0;
      const Mesh m = kind.fan ? make_fan(rng, kind.guard, lattice) : make_grid(rng, kind.guard, lattice);
      ClipStats cs;
      const std::vector<int> count = stage_coverage(st, m, &cs);
      const std::vector<Where> where = classify(st, m);
      const std::vector<Where> on_shared = classify(st, m, 2);
      shared_total += uint64_t(std::count(on_shared.begin(), on_shared.end(), Where::kOnBoundary));
      std::string problem;
      if (cs.clipped != 0) problem = "a triangle needed clipping; the outline check assumes none";
      for (uint32_t y = 0; y < kSize && problem.empty(); ++y) {
        for (uint32_t x = 0; x < kSize && problem.empty(); ++x) {
          const size_t p = size_t(y) * kSize + x;
          switch (where[p]) {
            case Where::kInside:
              ++inside_total;
              if (count[p] != 1) problem = pixel_report("inside", int(x), int(y), count[p]);
              break;
            case Where::kOnBoundary:
              ++boundary_total;
              if (count[p] > 1) problem = pixel_report("on the outline", int(x), int(y), count[p]);
              break;
            case Where::kOutside:
              if (count[p] != 0) problem = pixel_report("outside", int(x), int(y), count[p]);
              break;
          }
        }
      }
      if (problem.empty()) problem = compare_device(device_image(dev, m), count, &where);
      if (!problem.empty()) {
        ++failures;
        ADD_FAILURE() << kind.name << " mesh, seed " << seed << " (" << m.tris.size() << " triangles): " << problem;
      }
    }
    // Not vacuous: the meshes cover the target, and (on the lattice)
    // centres do land on shared edges, where exactly-once is decided by the
    // top-left rule, and on the outline.
    EXPECT_GT(inside_total, 100000u) << kind.name;
    if (!kind.guard) {
      EXPECT_GT(shared_total, 200u) << kind.name;
      EXPECT_GT(boundary_total, 200u) << kind.name;
    }
  }
}

// Planar jittered grids through the near plane under a perspective mvp, some
// reaching past the guard band: the fine mesh, clipped triangle by triangle,
// must cover what the whole (its outline as two triangles, clipped the same
// way) covers. The clip edges of the pieces are computed separately, so
// pixels within one pixel of the outline may differ; elsewhere the count
// must be exactly the whole's (1 inside, 0 outside), and nowhere above 1.
TEST(Watertight, ClippedMeshesThroughTheNearPlane) {
  const Stages st;
  Device dev = make_device();
  const Mat4f proj = perspective(radians(90.0f), 1.0f, 0.1f, 50.0f);
  auto clip_of = [&](Vec3f p) {
    const Vec4f c = proj * Vec4f{p.x, p.y, p.z, 1.0f};
    return std::array<float, 4>{c.x, c.y, c.z, c.w};
  };
  ClipStats total;
  uint64_t inside_total = 0;
  int failures = 0;
  for (uint64_t seed = 1; seed <= 60 && failures < 5; ++seed) {
    Rng rng(seed * 0x9E3779B97F4A7C15ull + 17);
    // A plane through a point on the near plane (z = -0.1 in view space)
    // close to the axis, tilted at random but not through the eye.
    const Vec3f c{float(rng.uniform(-0.06, 0.06)), float(rng.uniform(-0.06, 0.06)), -0.1f};
    Vec3f n;
    do {
      n = normalize(Vec3f{float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))});
    } while (std::fabs(n.z) > 0.95f || std::fabs(dot(n, c)) < 0.02f);
    const Vec3f u_axis = normalize(cross(n, std::fabs(n.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0}));
    const Vec3f v_axis = cross(n, u_axis);
    const double half = rng.uniform(0.5, 30);
    const int nx = rng.range(2, 10), ny = rng.range(2, 10);

    // Interior vertices jitter freely (0.2 of a cell), boundary ones only
    // along the boundary, so the outline stays the square [-half, half]^2.
    Mesh fine;
    for (int j = 0; j <= ny; ++j) {
      for (int i = 0; i <= nx; ++i) {
        const double ju = (i == 0 || i == nx) ? 0 : rng.uniform(-0.2, 0.2);
        const double jv = (j == 0 || j == ny) ? 0 : rng.uniform(-0.2, 0.2);
        const float u = float(-half + 2 * half * (i + ju) / nx), v = float(-half + 2 * half * (j + jv) / ny);
        fine.clip.push_back(clip_of(c + u_axis * u + v_axis * v));
      }
    }
    add_grid_triangles(rng, fine, nx, ny, 0);
    Mesh whole;
    const uint32_t corners[4] = {0, uint32_t(nx), uint32_t((nx + 1) * ny + nx), uint32_t((nx + 1) * ny)};
    for (uint32_t k : corners) whole.clip.push_back(fine.clip[k]);
    add_triangle(rng, whole, 0, 1, 2);
    add_triangle(rng, whole, 0, 2, 3);

    ClipStats cs, unused;
    const std::vector<int> count = stage_coverage(st, fine, &cs);
    const std::vector<int> ref = stage_coverage(st, whole, &unused);
    total.clipped += cs.clipped, total.near_clipped += cs.near_clipped, total.guard_clipped += cs.guard_clipped;
    std::string problem;
    for (int y = 0; y < int(kSize) && problem.empty(); ++y) {
      for (int x = 0; x < int(kSize) && problem.empty(); ++x) {
        const int got = count[size_t(y) * kSize + size_t(x)];
        if (got > 1) problem = pixel_report("overlap:", x, y, got);
        bool all_in = true, all_out = true;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = std::clamp(x + dx, 0, int(kSize) - 1), yy = std::clamp(y + dy, 0, int(kSize) - 1);
            const int r = ref[size_t(yy) * kSize + size_t(xx)];
            all_in = all_in && r == 1;
            all_out = all_out && r == 0;
          }
        }
        inside_total += all_in;
        if (all_in && got != 1) problem = pixel_report("inside (a crack):", x, y, got);
        if (all_out && got != 0) problem = pixel_report("outside:", x, y, got);
      }
    }
    if (problem.empty()) problem = compare_device(device_image(dev, fine), count, nullptr);
    if (!problem.empty()) {
      ++failures;
      ADD_FAILURE() << "clipped grid, seed " << seed << " (" << nx << " x " << ny << " cells, half size " << half
                    << "): " << problem;
    }
  }
  // The meshes did need clipping, at the near plane and at the guard band.
  EXPECT_GT(total.near_clipped, 200u);
  EXPECT_GT(total.guard_clipped, 20u);
  EXPECT_GT(inside_total, 100000u);
}

}  // namespace
}  // namespace tessera::test
