// Rasterization rules end to end through the Device with the Solid shader
// into RGBA8: the top-left fill rule on hand-built cases in every vertex
// order and on lattice triangles against the reference rasterizer, the
// scissor, hierarchical depth (which must never change what per-pixel depth
// decides) and the facing of lines and points.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

// ---- Through the Device: Solid shader into RGBA8 ----

constexpr uint32_t kWhite = 0xFFFFFFFFu;  // Solid's default colour (1, 1, 1, 1)

Device make_device() {
  auto d = Device::create({});
  EXPECT_TRUE(bool(d)) << (d ? "" : d.error().message);
  return std::move(*d);
}

struct Point {
  float x, y, z = 0;
};

DrawSpec solid_draw(const std::vector<Point>& verts, uint32_t w, uint32_t h, Vec4f color = {1, 1, 1, 1}) {
  DrawSpec d;
  d.program = Solid_program();
  d.pipeline.bindings[0].stride = 4 * sizeof(float);
  for (const Point& p : verts) d.vertices.insert(d.vertices.end(), {p.x, p.y, p.z, 1.0f});
  d.uniforms.mvp = window_to_clip(w, h);
  d.uniforms.color = color;
  return d;
}

std::vector<uint32_t> to_pixels(const Rendered& r, uint32_t w, uint32_t h) {
  std::vector<uint32_t> px;
  if (r.color.empty() || r.color[0].size() != size_t(w) * h * 4) return px;
  px.resize(size_t(w) * h);
  std::memcpy(px.data(), r.color[0].data(), px.size() * 4);
  return px;
}

std::vector<uint32_t> render_solid(Device& dev, const std::vector<Point>& verts, uint32_t w, uint32_t h,
                                   Scissor scissor = {}, std::array<float, 4> clear = {0, 0, 0, 0}) {
  const DrawSpec d = solid_draw(verts, w, h);
  TargetSpec ts;
  ts.width = w, ts.height = h;
  ts.clear_color = clear;
  ts.scissor = scissor;
  return to_pixels(render(dev, ts, std::span(&d, 1)), w, h);
}

std::string picture_of(const std::vector<uint32_t>& px, uint32_t w, uint32_t h) {
  std::string s;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) s += px[size_t(y) * w + x] == kWhite ? '#' : px[size_t(y) * w + x] == 0 ? '.' : '?';
    s += '\n';
  }
  return s;
}

// A fill-rule case: a triangle in window pixels and the pixels it must
// cover in the top-left 12 x 12 of the target, drawn row by row ('#'
// covered); the rest of the target stays clear.
struct FillCase {
  const char* name;
  std::array<Point, 3> v;
  std::array<const char*, 12> expected;
};

// Every case's expectation is worked out by hand from the conventions: pixel
// (px, py) is sampled at (px + 0.5, py + 0.5), snapped positions are
// floor(v * 256 + 0.5) / 256, and a centre exactly on an edge is in only for
// a top edge (horizontal, interior below) or a left edge (interior to its
// right, not horizontal).
const FillCase kFillCases[] = {
    // Top edge y = 2.5 (in: row 2), left edge x = 2.5 (in: column 2), the
    // diagonal x + y = 11 is a right edge (out: centres with px + py = 10).
    // So px >= 2, py >= 2, px + py <= 9. Vertex (2, 2) is on the top and
    // left edges: in; vertices (8, 2) and (2, 8) touch the diagonal: out.
    {"top-left corner",
     {{{2.5f, 2.5f}, {8.5f, 2.5f}, {2.5f, 8.5f}}},
     {"............", "............", "..######....", "..#####.....", "..####......", "..###.......",
      "..##........", "..#.........", "............", "............", "............", "............"}},
    // The other half of the square [2.5, 8.5]^2: bottom edge y = 8.5 (out:
    // row 8), right edge x = 8.5 (out: column 8), the diagonal is now a left
    // edge (in: px + py = 10). So px <= 7, py <= 7, px + py >= 10; with the
    // case above it covers rows and columns 2..7 exactly once. All three
    // vertex centres are on a bottom or right edge: out.
    {"bottom-right corner",
     {{{8.5f, 8.5f}, {2.5f, 8.5f}, {8.5f, 2.5f}}},
     {"............", "............", "............", ".......#....", "......##....", ".....###....",
      "....####....", "...#####....", "............", "............", "............", "............"}},
    // Apex up: left edge from (1.5, 9.5) to (5.5, 1.5) is in, right edge out,
    // bottom edge y = 9.5 out (row 9 empty). Row py spans centres with
    // 5.5 - (cy - 1.5) / 2 <= cx < 5.5 + (cy - 1.5) / 2; in odd rows centres
    // lie on both slanted edges (left one in, right one out). The apex (5, 1)
    // lies on both: out.
    {"apex up, bottom edge",
     {{{5.5f, 1.5f}, {1.5f, 9.5f}, {9.5f, 9.5f}}},
     {"............", "............", ".....#......", "....##......", "....###.....", "...####.....",
      "...#####....", "..######....", "..#######...", "............", "............", "............"}},
    // Apex down: top edge y = 2.5 in (row 2 from centre 1.5, on the left edge,
    // to 8.5; 9.5 is on the right edge: out). Row py spans
    // 1.5 + (cy - 2.5) / 2 <= cx < 9.5 - (cy - 2.5) / 2; apex (5, 10): out.
    {"apex down, top edge",
     {{{1.5f, 2.5f}, {9.5f, 2.5f}, {5.5f, 10.5f}}},
     {"............", "............", ".########...", "..#######...", "..######....", "...#####....",
      "...####.....", "....###.....", "....##......", ".....#......", "............", "............"}},
    // One pixel: the top-left vertex's centre (4, 4) is on the top and left
    // edges; (5, 4) and (4, 5) touch the diagonal right edge.
    {"only its top-left vertex",
     {{{4.5f, 4.5f}, {5.5f, 4.5f}, {4.5f, 5.5f}}},
     {"............", "............", "............", "............", "....#.......", "............",
      "............", "............", "............", "............", "............", "............"}},
    // The other half of that pixel square: every vertex centre is on its
    // bottom or right edge, so a triangle of area 1/2 covers nothing.
    {"covers none of its vertices",
     {{{5.5f, 5.5f}, {4.5f, 5.5f}, {5.5f, 4.5f}}},
     {"............", "............", "............", "............", "............", "............",
      "............", "............", "............", "............", "............", "............"}},
    // The first case moved by -1/512 px: v * 256 + 0.5 lands on an integer,
    // which floor keeps, so every vertex snaps back onto 2.5 or 8.5 and the
    // picture is the first case's.
    {"half a step below snaps up",
     {{{2.5f - 1.0f / 512, 2.5f - 1.0f / 512},
       {8.5f - 1.0f / 512, 2.5f - 1.0f / 512},
       {2.5f - 1.0f / 512, 8.5f - 1.0f / 512}}},
     {"............", "............", "..######....", "..#####.....", "..####......", "..###.......",
      "..##........", "..#.........", "............", "............", "............", "............"}},
    // The first case moved by +1/512 px: it snaps to +1/256, so the top and
    // left edges pass just below / right of row and column 2's centres (out)
    // and the diagonal, now x + y = 11 + 2/256, has the centres with
    // px + py = 10 strictly inside. So px >= 3, py >= 3, px + py <= 10.
    {"half a step above snaps up",
     {{{2.5f + 1.0f / 512, 2.5f + 1.0f / 512},
       {8.5f + 1.0f / 512, 2.5f + 1.0f / 512},
       {2.5f + 1.0f / 512, 8.5f + 1.0f / 512}}},
     {"............", "............", "............", "...#####....", "...####.....", "...###......",
      "...##.......", "...#........", "............", "............", "............", "............"}},
    // A vertical left edge x = 3.5 (in: column 3) and a long right edge from
    // (7.5, 1.5) to (3.5, 10.5) (out), crossing block boundaries; row cy
    // covers 3.5 <= cx < 3.5 + 4 (10.5 - cy) / 9, and the right edge meets
    // pixel centres only at its ends, (7, 1) and (3, 10), both out. The top
    // edge y = 1.5 has row 1's centres 3.5 .. 6.5 in.
    {"vertical left edge, long right edge",
     {{{3.5f, 1.5f}, {7.5f, 1.5f}, {3.5f, 10.5f}}},
     {"............", "...####.....", "...####.....", "...####.....", "...###......", "...###......",
      "...##.......", "...##.......", "...#........", "...#........", "............", "............"}},
};

TEST(FillRule, HandBuiltCasesInEveryVertexOrder) {
  Device dev = make_device();
  // A power of two, so window_to_clip and the viewport transform are exact
  // (x * 2/16 - 1, then * 8 + 8) and the half-step snapping cases stay ties.
  constexpr uint32_t kSize = 16;
  // Three rotations of each winding: the rule may not depend on which vertex
  // comes first or on the orientation.
  constexpr int kOrders[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (const FillCase& c : kFillCases) {
    for (const auto& order : kOrders) {
      SCOPED_TRACE(std::string(c.name) + ", order " + std::to_string(order[0]) + std::to_string(order[1]) +
                   std::to_string(order[2]));
      const std::vector<Point> verts = {c.v[order[0]], c.v[order[1]], c.v[order[2]]};
      const std::vector<uint32_t> px = render_solid(dev, verts, kSize, kSize);
      ASSERT_EQ(px.size(), size_t(kSize) * kSize);
      RefTriangle ref;
      for (int i = 0; i < 3; ++i) ref.v[i].x = verts[i].x, ref.v[i].y = verts[i].y;
      int wrong = 0, wrong_ref = 0;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const bool want = y < 12 && x < 12 && c.expected[y][x] == '#';
          const uint32_t got = px[size_t(y) * kSize + x];
          wrong += got != (want ? kWhite : 0u);
          wrong_ref += ref_covers(ref, int(x), int(y)) != want;
        }
      }
      std::string expected;
      for (const char* row : c.expected) expected += std::string(row) + "\n";
      EXPECT_EQ(wrong, 0) << "rendered:\n" << picture_of(px, kSize, kSize) << "expected:\n" << expected;
      // The hand-worked picture and the reference rasterizer must agree too,
      // or one of them misreads the conventions.
      EXPECT_EQ(wrong_ref, 0) << "the reference disagrees with the hand-worked picture";
    }
  }
}

// Seeded triangles through the Device on the pixel-centre and snapping
// lattice (coordinates that are multiples of 1/4 and 1/256 px, so many
// centres lie exactly on edges and vertices), each whole image against the
// reference, in both windings. With a power-of-two target and coordinates on
// the 1/256 grid, x * 2/w - 1 and the viewport's inverse are exact in float,
// so the device snaps exactly the positions the reference is given.
TEST(FillRule, LatticeTrianglesMatchTheReferenceInBothWindings) {
  Device dev = make_device();
  constexpr uint32_t kW = 64, kH = 32;  // powers of two: exact transforms
  int failures = 0;
  for (uint64_t seed = 1; seed <= 60 && failures < 3; ++seed) {
    Rng rng(seed * 31337);
    std::vector<Point> verts;
    const double step = (seed % 2) ? 0.25 : 1.0 / 256;
    for (int i = 0; i < 3; ++i) {
      const double x = std::floor(rng.uniform(-6, kW + 6) / step) * step;
      const double y = std::floor(rng.uniform(-6, kH + 6) / step) * step;
      verts.push_back({float(x), float(y)});
    }
    for (int winding = 0; winding < 2; ++winding) {
      if (winding == 1) std::swap(verts[1], verts[2]);
      const std::vector<uint32_t> px = render_solid(dev, verts, kW, kH);
      ASSERT_EQ(px.size(), size_t(kW) * kH);
      RefTriangle ref;
      for (int i = 0; i < 3; ++i) ref.v[i].x = verts[i].x, ref.v[i].y = verts[i].y;
      for (uint32_t y = 0; y < kH; ++y) {
        for (uint32_t x = 0; x < kW; ++x) {
          const uint32_t want = ref_covers(ref, int(x), int(y)) ? kWhite : 0u;
          if (px[size_t(y) * kW + x] != want) {
            ++failures;
            ADD_FAILURE() << "seed " << seed << " winding " << winding << ": pixel (" << x << ", " << y << ") is 0x"
                          << std::hex << px[size_t(y) * kW + x] << ", reference 0x" << want << "\n"
                          << picture_of(px, kW, kH);
            y = kH;
            break;
          }
        }
      }
    }
  }
}

// ---- Scissor ----

// Pixels outside the scissor keep the clear colour; inside, coverage is the
// reference's. Scissors inside the target, across its edges, and one pixel.
TEST(Scissor, PixelsOutsideAreNeverWritten) {
  Device dev = make_device();
  constexpr uint32_t kW = 128, kH = 64;  // powers of two: exact transforms
  const uint32_t kClear = 0xFF0000FFu;  // (1, 0, 0, 1): red, opaque
  const Scissor scissors[] = {
      {.x = 9, .y = 13, .width = 30, .height = 21},
      {.x = 16, .y = 16, .width = 16, .height = 16},  // block- and tile-aligned
      {.x = -10, .y = 40, .width = 40, .height = 100},  // across the left and bottom edges
      {.x = 100, .y = -5, .width = 1000, .height = 20},  // across the right and top edges
      {.x = 33, .y = 47, .width = 1, .height = 1},
  };
  int failures = 0;
  for (uint64_t seed = 1; seed <= 40 && failures < 3; ++seed) {
    Rng rng(seed * 2654435761u);
    std::vector<Point> verts;
    // Triangles from small to twice the target, many crossing the scissor.
    const double reach = (seed % 3 == 0) ? 2000 : 60;
    // On the 1/256 grid, so the device and the reference see the same positions.
    auto grid = [](double v) { return float(std::floor(v * 256) / 256); };
    for (int i = 0; i < 3; ++i)
      verts.push_back({grid(rng.uniform(-reach, kW + reach)), grid(rng.uniform(-reach, kH + reach))});
    const Scissor sc = scissors[seed % std::size(scissors)];
    const std::vector<uint32_t> px = render_solid(dev, verts, kW, kH, sc, {1, 0, 0, 1});
    ASSERT_EQ(px.size(), size_t(kW) * kH);
    RefTriangle ref;
    for (int i = 0; i < 3; ++i) ref.v[i].x = verts[i].x, ref.v[i].y = verts[i].y;
    for (uint32_t y = 0; y < kH; ++y) {
      for (uint32_t x = 0; x < kW; ++x) {
        const bool inside = int64_t(x) >= sc.x && int64_t(x) < sc.x + int64_t(sc.width) && int64_t(y) >= sc.y &&
                            int64_t(y) < sc.y + int64_t(sc.height);
        const uint32_t want = inside && ref_covers(ref, int(x), int(y)) ? kWhite : kClear;
        if (px[size_t(y) * kW + x] != want) {
          ++failures;
          ADD_FAILURE() << "seed " << seed << ", scissor (" << sc.x << ", " << sc.y << ") " << sc.width << " x "
                        << sc.height << ": pixel (" << x << ", " << y << ") is 0x" << std::hex
                        << px[size_t(y) * kW + x] << ", expected 0x" << want;
          y = kH;
          break;
        }
      }
    }
  }
}

// ---- Hierarchical depth ----

// Depth of the background quad A at pixel column px: A spans the 64 x 64
// target with window depth 0.25 at x = 0 and 0.75 at x = 64, so at the
// centre 0.25 + (px + 0.5) / 128: multiples of 2^-8, exact in float, and the
// plane's slope (1/128) and every product the kernel forms are exact too.
double background_depth(int px) { return 0.25 + (px + 0.5) / 128.0; }

// The quantisation of a D24 target, as the fragment kernel computes it in
// float: round(z * (2^24 - 1)).
int64_t d24(double z) {
  const float scaled = float(z) * 16777215.0f;
  return int64_t(scaled + 0.5f);
}

struct HizCase {
  const char* name;
  Compare compare;
  float clear_depth;
  // Window depth of the occluder B at the top and bottom rows (linear in y
  // between its vertices at y = 0 and y = 64).
  double z_top, z_bottom;
};

// Window depth -> the z of a vertex under window_to_clip (z_win = z * 0.5 + 0.5).
float clip_z(double z_win) { return float(2.0 * z_win - 1.0); }

std::vector<Point> quad(double z_top_left, double z_top_right, double z_bottom_left, double z_bottom_right) {
  // Two triangles over [0, 64]^2 sharing the diagonal.
  const Point tl{0, 0, clip_z(z_top_left)}, tr{64, 0, clip_z(z_top_right)};
  const Point bl{0, 64, clip_z(z_bottom_left)}, br{64, 64, clip_z(z_bottom_right)};
  return {tl, tr, bl, tr, br, bl};
}

// A draws the background, then B is depth-tested against it. Per pixel, B
// wins exactly where its depth compares true against A's (the clear loses
// to A everywhere). The cases put B just beyond or exactly at a block's
// stored bound, where a hierarchical test that is not conservative would
// reject a block that still has passing pixels.
TEST(HierarchicalDepth, NeverChangesThePerPixelResult) {
  Device dev = make_device();
  constexpr uint32_t kSize = 64;
  // Block columns 40..43 hold A at 0.56640625 .. 0.58984375 (max at px 43);
  // block 36..39 at 0.53515625 (min at px 36) .. 0.55859375.
  const double a43 = background_depth(43), a36 = background_depth(36);
  const HizCase cases[] = {
      // Just nearer than the block's maximum: only column 43 of that block
      // passes, and every column right of it.
      {"less, just below a block maximum", Compare::kLess, 1.0f, a43 - 0x1p-24, a43 - 0x1p-24},
      // Equal to the block's maximum: LESS_EQUAL passes at column 43 itself.
      {"less-equal, at a block maximum", Compare::kLessEqual, 1.0f, a43, a43},
      {"less, equal to a block maximum fails", Compare::kLess, 1.0f, a43, a43},
      // Just farther than the block's minimum with GREATER: column 36 and
      // everything left of it.
      {"greater, just above a block minimum", Compare::kGreater, 0.0f, a36 + 0x1p-24, a36 + 0x1p-24},
      {"greater-equal, at a block minimum", Compare::kGreaterEqual, 0.0f, a36, a36},
      // Sloped in y (0.625 - (py + 0.5) / 256 at the centres, exact): B wins
      // in a diagonal band, many blocks partly, and never ties with A since
      // py = 94.5 - 2 px has no integer solution.
      {"less, sloped across blocks", Compare::kLess, 1.0f, 0.625, 0.375},
      {"greater, sloped across blocks", Compare::kGreater, 0.0f, 0.625, 0.375},
  };
  const uint32_t kA = 0xFF00FF00u;  // (0, 1, 0, 1): green
  for (Format depth_format : {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT}) {
    for (const HizCase& c : cases) {
      SCOPED_TRACE(std::string(c.name) + (depth_format == Format::kD32_FLOAT ? ", D32F" : ", D24S8"));
      DrawSpec draws[2] = {solid_draw(quad(0.25, 0.75, 0.25, 0.75), kSize, kSize, {0, 1, 0, 1}),
                           solid_draw(quad(c.z_top, c.z_top, c.z_bottom, c.z_bottom), kSize, kSize)};
      for (DrawSpec& d : draws) d.pipeline.depth = {.test = true, .write = true, .compare = c.compare};
      // A must cover everything whatever the clear: ALWAYS for A.
      draws[0].pipeline.depth.compare = Compare::kAlways;
      TargetSpec ts;
      ts.width = ts.height = kSize;
      ts.depth = depth_format;
      ts.clear_depth = c.clear_depth;
      const std::vector<uint32_t> px = to_pixels(render(dev, ts, draws), kSize, kSize);
      ASSERT_EQ(px.size(), size_t(kSize) * kSize);
      int wins = 0, losses = 0, wrong = 0;
      std::string first_wrong;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const double za = background_depth(int(x));
          const double zb = c.z_top + (c.z_bottom - c.z_top) * (y + 0.5) / 64.0;
          // Both depths are exact floats (see background_depth and the case
          // comments), so the comparison here is the kernel's.
          const bool d24f = depth_format == Format::kD24_UNORM_S8_UINT;
          const int cmp = d24f ? (d24(zb) < d24(za) ? -1 : d24(zb) > d24(za) ? 1 : 0)
                               : (float(zb) < float(za) ? -1 : float(zb) > float(za) ? 1 : 0);
          bool pass = false;
          switch (c.compare) {
            case Compare::kLess: pass = cmp < 0; break;
            case Compare::kLessEqual: pass = cmp <= 0; break;
            case Compare::kGreater: pass = cmp > 0; break;
            case Compare::kGreaterEqual: pass = cmp >= 0; break;
            default: break;
          }
          (pass ? wins : losses) += 1;
          const uint32_t want = pass ? kWhite : kA;
          if (px[size_t(y) * kSize + x] != want && wrong++ == 0) {
            std::ostringstream s;
            s << "pixel (" << x << ", " << y << ") is 0x" << std::hex << px[size_t(y) * kSize + x] << ", expected 0x"
              << want << std::dec << " (A " << za << ", B " << zb << ")";
            first_wrong = s.str();
          }
        }
      }
      EXPECT_EQ(wrong, 0) << first_wrong;
      // Each case has both outcomes, so neither "all pass" nor "all fail"
      // slips through.
      EXPECT_GT(wins, 0);
      EXPECT_GT(losses, 0);
    }
  }
}

// Line and point primitives are front-facing, whatever way the quads that
// draw them wind; lines and points of the polygon modes face as their
// polygon does (Solid draws front red, back blue).
TEST(Facing, LinesAndPointsFaceAsTheirPrimitive) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  constexpr uint32_t kW = 32;
  const uint32_t red = 0xFF0000FFu, blue = 0xFFFF0000u;
  auto count = [](const std::vector<uint32_t>& px, uint32_t c) { return std::count(px.begin(), px.end(), c); };
  // Segments and points in every direction.
  std::vector<Point> lines = {{4, 4}, {28, 6}, {28, 10}, {4, 8}, {10, 30}, {12, 2}, {20, 2}, {18, 30}};
  for (Topology topo : {Topology::kLineList, Topology::kPointList}) {
    DrawSpec d = solid_draw(lines, kW, kW);
    d.pipeline.topology = topo;
    d.pipeline.point_size = 3.0f;
    d.uniforms.params.x = 1.0f;
    TargetSpec ts{.width = kW, .height = kW};
    const auto px = to_pixels(render(*dev, ts, std::span(&d, 1)), kW, kW);
    EXPECT_GT(count(px, red), 20) << int(topo);
    EXPECT_EQ(count(px, blue), 0) << int(topo);
  }
  // One triangle each way round: counter-clockwise as the target shows it
  // (y down) is front, as for filled triangles.
  const std::vector<Point> ccw = {{4, 4}, {4, 28}, {28, 4}}, cw = {{4, 4}, {28, 4}, {4, 28}};
  for (PolygonMode mode : {PolygonMode::kLine, PolygonMode::kPoint}) {
    for (int k = 0; k < 2; ++k) {
      DrawSpec d = solid_draw(k == 0 ? ccw : cw, kW, kW);
      d.pipeline.polygon_mode = mode;
      d.pipeline.point_size = 3.0f;
      d.uniforms.params.x = 1.0f;
      TargetSpec ts{.width = kW, .height = kW};
      const auto px = to_pixels(render(*dev, ts, std::span(&d, 1)), kW, kW);
      const uint32_t want = k == 0 ? red : blue, other = k == 0 ? blue : red;
      EXPECT_GT(count(px, want), 8) << int(mode) << " " << k;
      EXPECT_EQ(count(px, other), 0) << int(mode) << " " << k;
    }
  }
}

}  // namespace
}  // namespace tessera::test
