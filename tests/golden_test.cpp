// Golden images for every topology (points of size 1 and 4, line list and
// strip, triangle list, strip and fan; indexed and not), polygon mode and
// culling mode: 96x96 RGBA8 scenes of a few coloured primitives. Each image is
// first checked independently of the pipeline's quads (triangles against the
// reference rasterizer, lines and points by their rules), then against
// tests/golden/NAME.png: max channel difference 1, no pixel over (kGoldenTol).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/image_compare.hpp"
#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 96;

// Rendering is deterministic, so goldens match exactly today; 1/255 leaves
// room for a legitimate change in how a colour rounds, and no more.
constexpr Tolerance kGoldenTol{.max_channel_diff = 1, .max_share_over = 0.0};

// Every coordinate in these scenes is a multiple of 1/4 px, so snapping to
// 1/256 px is exact and the float error of window_to_clip (2/96 is not a
// power of two) stays far below half a snapping step.
struct Vert {
  float x = 0, y = 0;
  std::array<uint8_t, 4> rgba{0, 0, 0, 255};
};

uint32_t pack(std::array<uint8_t, 4> c) {
  return uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 | uint32_t(c[3]) << 24;
}

uint32_t pixel(const Image& img, int x, int y) {
  const uint8_t* p = img.pixels.data() + (size_t(y) * img.width + size_t(x)) * 4;
  return pack({p[0], p[1], p[2], p[3]});
}

std::vector<float> vertex_floats(const std::vector<Vert>& verts) {
  std::vector<float> out;
  for (const Vert& v : verts) {
    out.insert(out.end(), {v.x, v.y, 0.0f, 1.0f});
    for (uint8_t c : v.rgba) out.push_back(float(c) / 255.0f);
  }
  return out;
}

struct Drawn {
  Image image;
  FrameStats stats;
};

// Draws `verts` (through `indices` when given) in one pass on a cleared
// (0, 0, 0, 0) target; pixel coordinates via window_to_clip.
Drawn draw_scene(Device& dev, const Program& program, const PipelineDesc& pipe,
                 const std::vector<Vert>& verts, const std::vector<uint32_t>& indices = {},
                 IndexType index_type = IndexType::kUint32) {
  DrawSpec d;
  d.program = program;
  d.pipeline = pipe;
  d.vertices = vertex_floats(verts);
  d.indices = indices;
  d.index_type = index_type;
  d.uniforms.mvp = window_to_clip(kSize, kSize);
  Rendered r = render(dev, TargetSpec{.width = kSize, .height = kSize}, std::span(&d, 1));
  Drawn out;
  out.stats = r.stats;
  out.image.width = kSize;
  out.image.height = kSize;
  out.image.channels = 4;
  if (!r.color.empty()) {
    out.image.pixels.resize(r.color[0].size());
    std::memcpy(out.image.pixels.data(), r.color[0].data(), r.color[0].size());
  } else {
    out.image.pixels.assign(size_t(kSize) * kSize * 4, 0);
  }
  return out;
}

// The same primitives from a reversed vertex buffer through an index buffer
// that restores the order: the image must not change.
Drawn draw_indexed(Device& dev, const Program& program, const PipelineDesc& pipe,
                   const std::vector<Vert>& verts, IndexType type) {
  std::vector<Vert> reversed(verts.rbegin(), verts.rend());
  std::vector<uint32_t> indices;
  for (size_t i = 0; i < verts.size(); ++i) indices.push_back(uint32_t(verts.size() - 1 - i));
  return draw_scene(dev, program, pipe, reversed, indices, type);
}

// Compares with the golden only when the independent checks above passed,
// so TESSERA_UPDATE_GOLDENS=1 never records an image known to be wrong.
void check_golden(const Image& img, const std::string& name) {
  if (::testing::Test::HasFailure()) {
    ADD_FAILURE() << "golden '" << name << "' neither compared nor written: the independent checks failed";
    return;
  }
  EXPECT_TRUE(matches_golden(img, name, kGoldenTol));
}

std::string at(int x, int y) {
  std::ostringstream s;
  s << "(" << x << ", " << y << ")";
  return s.str();
}

// ---------------------------------------------------------------------------
// Triangles: the reference rasterizer decides coverage, submission order
// decides overlaps, and colours follow the reference's interpolation.

// Vertex positions of each triangle of a topology over n vertices, in
// Vulkan's order: strip triangle i is (i, i+1, i+2) with the last two
// swapped on odd i, fan triangle i is (i+1, i+2, 0).
std::vector<std::array<uint32_t, 3>> triangles_of(Topology t, uint32_t n) {
  std::vector<std::array<uint32_t, 3>> out;
  if (t == Topology::kTriangleList) {
    for (uint32_t i = 0; i + 3 <= n; i += 3) out.push_back({i, i + 1, i + 2});
  } else if (t == Topology::kTriangleStrip) {
    for (uint32_t i = 0; i + 3 <= n; ++i)
      out.push_back(i % 2 == 0 ? std::array{i, i + 1, i + 2} : std::array{i, i + 2, i + 1});
  } else if (t == Topology::kTriangleFan) {
    for (uint32_t i = 0; i + 3 <= n; ++i) out.push_back({i + 1, i + 2, 0});
  }
  return out;
}

using Tri = std::array<Vert, 3>;

std::vector<Tri> expand(Topology t, const std::vector<Vert>& verts) {
  std::vector<Tri> out;
  for (const auto& ids : triangles_of(t, uint32_t(verts.size())))
    out.push_back({verts[ids[0]], verts[ids[1]], verts[ids[2]]});
  return out;
}

// Twice the signed area in y-down window coordinates: negative is
// counter-clockwise as seen on screen, OpenGL's default front face.
double area2(const Tri& t) {
  return double(t[1].x - t[0].x) * double(t[2].y - t[0].y) -
         double(t[2].x - t[0].x) * double(t[1].y - t[0].y);
}

struct RefImage {
  std::vector<int> owner;  // index of the last triangle covering each pixel, -1: none
  std::vector<std::array<double, 4>> rgba;
};

RefImage reference_image(const std::vector<Tri>& tris, RefInterp mode) {
  RefImage ref;
  ref.owner.assign(size_t(kSize) * kSize, -1);
  ref.rgba.assign(size_t(kSize) * kSize, {0, 0, 0, 0});
  for (size_t k = 0; k < tris.size(); ++k) {
    RefTriangle rt;
    for (int i = 0; i < 3; ++i) {
      const Vert& v = tris[k][size_t(i)];
      rt.v[i] = RefVertex{v.x, v.y, 0.5, 1.0, {}};
      for (uint8_t c : v.rgba) rt.v[i].attrs.push_back(c / 255.0);
    }
    for (const RefFragment& f : ref_rasterize(rt, std::vector<RefInterp>(4, mode), int(kSize), int(kSize))) {
      const size_t p = size_t(f.y) * kSize + size_t(f.x);
      ref.owner[p] = int(k);
      for (int c = 0; c < 4; ++c) ref.rgba[p][size_t(c)] = f.attrs[size_t(c)];
    }
  }
  return ref;
}

// Coverage must match exactly (an uncovered pixel keeps the clear value);
// each covered channel within 1 of round(reference * 255): the pipeline
// interpolates in float, which can move a value across a rounding boundary.
::testing::AssertionResult matches_reference(const Image& img, const std::vector<Tri>& tris, RefInterp mode) {
  const RefImage ref = reference_image(tris, mode);
  std::ostringstream bad;
  int mismatches = 0, covered = 0;
  for (int y = 0; y < int(kSize); ++y) {
    for (int x = 0; x < int(kSize); ++x) {
      const size_t p = size_t(y) * kSize + size_t(x);
      const uint8_t* px = img.pixels.data() + p * 4;
      bool ok = true;
      if (ref.owner[p] < 0) {
        ok = px[0] == 0 && px[1] == 0 && px[2] == 0 && px[3] == 0;
      } else {
        ++covered;
        for (int c = 0; c < 4; ++c) {
          const int want = int(std::lround(std::clamp(ref.rgba[p][size_t(c)], 0.0, 1.0) * 255.0));
          ok = ok && std::abs(int(px[c]) - want) <= 1;
        }
      }
      if (!ok && ++mismatches <= 5) {
        bad << "\n  pixel " << at(x, y) << ": got " << int(px[0]) << "," << int(px[1]) << "," << int(px[2])
            << "," << int(px[3]) << ", reference "
            << (ref.owner[p] < 0 ? "uncovered" : "triangle " + std::to_string(ref.owner[p]));
      }
    }
  }
  if (covered == 0)
    return ::testing::AssertionFailure() << "the reference covers no pixel: the scene is wrong";
  if (mismatches == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << mismatches << " pixels differ from the reference rasterizer" << bad.str();
}

int count_colour(const Image& img, uint32_t colour) {
  int n = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) n += pixel(img, x, y) == colour;
  return n;
}

int ref_pixel_count(const Tri& t) {
  RefTriangle rt;
  for (int i = 0; i < 3; ++i) rt.v[i] = RefVertex{t[size_t(i)].x, t[size_t(i)].y, 0.5, 1.0, {}};
  int n = 0;
  for (int v : ref_coverage_count({rt}, int(kSize), int(kSize))) n += v;
  return n;
}

// ---------------------------------------------------------------------------
// Lines and points, checked by their rules rather than by the quads the
// pipeline builds: an x-major line lights exactly one pixel in each column
// whose centre lies in [min x, max x) of its ends, no other pixel, and that
// pixel's centre is within half a pixel (vertically) of the ideal line; a
// y-major line the same with rows. A point of size s lights the pixels whose
// centres lie in [c - s/2, c + s/2) on both axes.

struct Seg {
  float ax, ay, bx, by;
  bool x_major() const { return std::fabs(bx - ax) >= std::fabs(by - ay); }
};

// Segments of one colour that claim disjoint columns (x-major) or rows
// (y-major), as an x- or y-monotone strip does.
::testing::AssertionResult is_aliased_line(const Image& img, uint32_t colour, const std::vector<Seg>& segs) {
  const bool x_major = segs.front().x_major();
  // major coordinate -> ideal minor coordinate at the pixel centre
  std::map<int, double> ideal;
  for (const Seg& s : segs) {
    if (s.x_major() != x_major) return ::testing::AssertionFailure() << "scene error: mixed major axes";
    const double a = x_major ? s.ax : s.ay, b = x_major ? s.bx : s.by;
    const double am = x_major ? s.ay : s.ax, bm = x_major ? s.by : s.bx;
    const double lo = std::min(a, b), hi = std::max(a, b);
    for (int i = 0; i < int(kSize); ++i) {
      const double c = i + 0.5;
      if (c < lo || c >= hi) continue;
      if (ideal.count(i)) return ::testing::AssertionFailure() << "scene error: segments share " << i;
      ideal[i] = am + (c - a) * (bm - am) / (b - a);
    }
  }
  std::map<int, std::vector<int>> lit;  // major coordinate -> minor coordinates lit
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x)
      if (pixel(img, x, y) == colour) lit[x_major ? x : y].push_back(x_major ? y : x);
  const char* major = x_major ? "column" : "row";
  for (const auto& [i, minors] : lit) {
    if (!ideal.count(i))
      return ::testing::AssertionFailure()
             << major << " " << i << " is lit but outside the line's half-open extent";
  }
  for (const auto& [i, m] : ideal) {
    auto it = lit.find(i);
    const size_t n = it == lit.end() ? 0 : it->second.size();
    if (n != 1)
      return ::testing::AssertionFailure()
             << major << " " << i << " has " << n << " lit pixels, not exactly 1";
    const double centre = it->second[0] + 0.5;
    if (std::fabs(centre - m) > 0.5)
      return ::testing::AssertionFailure() << major << " " << i << ": lit pixel at " << it->second[0]
                                           << " is more than half a pixel from the line (" << m << ")";
  }
  return ::testing::AssertionSuccess();
}

struct PointSpec {
  float x, y;
  float size;
};

bool in_square(const PointSpec& p, int x, int y) {
  const double h = p.size * 0.5;
  return x + 0.5 >= p.x - h && x + 0.5 < p.x + h && y + 0.5 >= p.y - h && y + 0.5 < p.y + h;
}

// The pixels of `colour` are exactly the union of the points' squares,
// clipped to the image.
::testing::AssertionResult is_point_set(const Image& img, uint32_t colour,
                                        const std::vector<PointSpec>& points) {
  int expected = 0;
  for (int y = 0; y < int(kSize); ++y) {
    for (int x = 0; x < int(kSize); ++x) {
      const bool want =
          std::any_of(points.begin(), points.end(), [&](const PointSpec& p) { return in_square(p, x, y); });
      expected += want;
      if (want != (pixel(img, x, y) == colour))
        return ::testing::AssertionFailure() << "pixel " << at(x, y) << (want ? " is not lit" : " is lit")
                                             << " but should " << (want ? "be" : "not be");
    }
  }
  if (expected == 0) return ::testing::AssertionFailure() << "scene error: no pixel expected";
  return ::testing::AssertionSuccess();
}

// Distinct opaque colours, so each primitive can be found by its colour.
constexpr std::array<std::array<uint8_t, 4>, 8> kPalette{{
    {255, 64, 64, 255},
    {64, 255, 64, 255},
    {80, 120, 255, 255},
    {255, 220, 40, 255},
    {40, 230, 230, 255},
    {230, 60, 230, 255},
    {255, 140, 0, 255},
    {200, 200, 200, 255},
}};

class Golden : public ::testing::Test {
 protected:
  void SetUp() override {
    auto d = Device::create({.threads = 2});
    ASSERT_TRUE(d.ok()) << d.error().message;
    dev_.emplace(std::move(*d));
  }
  Device& dev() { return *dev_; }

 private:
  std::optional<Device> dev_;
};

// ---------------------------------------------------------------------------
// Points

void point_test(Device& dev, const std::vector<PointSpec>& points, float size, const std::string& golden) {
  std::vector<Vert> verts;
  for (size_t i = 0; i < points.size(); ++i)
    verts.push_back({points[i].x, points[i].y, kPalette[i % kPalette.size()]});
  const PipelineDesc pipe{.topology = Topology::kPointList, .point_size = size};
  const Drawn plain = draw_scene(dev, ClipColor_program(), pipe, verts);
  const Drawn indexed = draw_indexed(dev, ClipColor_program(), pipe, verts, IndexType::kUint16);
  EXPECT_TRUE(images_identical(plain.image, indexed.image));
  for (size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    EXPECT_TRUE(is_point_set(plain.image, pack(kPalette[i % kPalette.size()]), {points[i]}));
  }
  EXPECT_EQ(plain.stats.primitives_in, points.size());
  check_golden(plain.image, golden);
}

TEST_F(Golden, PointListSize1) {
  // Centres on pixel centres, on pixel corners (a tie: the square's
  // top-left edges keep the pixel up and to the left) and in between.
  std::vector<PointSpec> pts = {{10.5f, 10.5f, 1}, {30.0f, 12.0f, 1}, {50.25f, 20.75f, 1},
                                {70.5f, 40.0f, 1}, {20.0f, 60.5f, 1}, {47.75f, 47.25f, 1},
                                {85.5f, 85.5f, 1}, {0.5f, 95.5f, 1}};
  point_test(dev(), pts, 1.0f, "points_size1");
}

TEST_F(Golden, PointListSize4) {
  // Size 4 on a pixel corner covers a 4x4 pixel-aligned square; on a pixel
  // centre its edges fall on pixel centres and the half-open rule still
  // gives 4x4; one point straddles the image border and is clipped there.
  std::vector<PointSpec> pts = {{12.0f, 12.0f, 4}, {40.5f, 14.5f, 4},  {70.25f, 20.75f, 4},
                                {20.0f, 50.5f, 4}, {50.75f, 50.0f, 4}, {80.0f, 70.0f, 4},
                                {1.0f, 94.0f, 4},  {45.5f, 82.25f, 4}};
  point_test(dev(), pts, 4.0f, "points_size4");
}

// ---------------------------------------------------------------------------
// Lines

TEST_F(Golden, LineList) {
  // Lines in both directions along both axes, exactly horizontal and
  // vertical ones on pixel boundaries (ties for the top-left rule), a 45
  // degree one (x-major by the >= rule) and ends on pixel centres.
  const std::vector<Seg> segs = {
      {6.25f, 10.5f, 60.75f, 25.25f},  // x-major, left to right, down
      {90.5f, 30.5f, 40.5f, 38.0f},    // x-major, right to left, ends on centres
      {10.5f, 40.25f, 22.75f, 90.5f},  // y-major, downwards
      {80.25f, 92.0f, 70.0f, 45.5f},   // y-major, upwards
      {30.0f, 50.0f, 60.0f, 50.0f},    // horizontal on a pixel boundary
      {50.0f, 60.0f, 50.0f, 85.0f},    // vertical on a pixel boundary
      {30.5f, 60.5f, 45.5f, 75.5f},    // 45 degrees
  };
  std::vector<Vert> verts;
  for (size_t i = 0; i < segs.size(); ++i) {
    verts.push_back({segs[i].ax, segs[i].ay, kPalette[i]});
    verts.push_back({segs[i].bx, segs[i].by, kPalette[i]});
  }
  const PipelineDesc pipe{.topology = Topology::kLineList};
  const Drawn plain = draw_scene(dev(), ClipColor_program(), pipe, verts);
  const Drawn indexed = draw_indexed(dev(), ClipColor_program(), pipe, verts, IndexType::kUint16);
  EXPECT_TRUE(images_identical(plain.image, indexed.image));
  int lit = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    SCOPED_TRACE("line " + std::to_string(i));
    EXPECT_TRUE(is_aliased_line(plain.image, pack(kPalette[i]), {segs[i]}));
    lit += count_colour(plain.image, pack(kPalette[i]));
  }
  // Nothing but the lines, and no pixel written twice.
  EXPECT_EQ(count_colour(plain.image, 0), int(kSize * kSize) - lit);
  EXPECT_EQ(plain.stats.pixels_written, uint64_t(lit));
  check_golden(plain.image, "line_list");
}

TEST_F(Golden, LineStrip) {
  // An x-monotone strip of x-major segments and a y-monotone strip of
  // y-major ones: a shared vertex ends one segment (excluded) and starts the
  // next (included), so each column (row) keeps exactly one pixel and no
  // pixel is written twice.
  const std::vector<Vert> a = {{4.25f, 20.0f, kPalette[0]},
                               {30.5f, 40.75f, kPalette[0]},
                               {58.0f, 16.5f, kPalette[0]},
                               {92.75f, 30.25f, kPalette[0]}};
  const std::vector<Vert> b = {
      {10.25f, 48.0f, kPalette[2]}, {35.5f, 76.25f, kPalette[2]}, {20.0f, 93.5f, kPalette[2]}};
  auto segs_of = [](const std::vector<Vert>& v) {
    std::vector<Seg> s;
    for (size_t i = 0; i + 1 < v.size(); ++i) s.push_back({v[i].x, v[i].y, v[i + 1].x, v[i + 1].y});
    return s;
  };
  const PipelineDesc pipe{.topology = Topology::kLineStrip};
  Image combined;
  uint64_t written = 0;
  int lit = 0;
  for (const auto* strip : {&a, &b}) {
    const Drawn plain = draw_scene(dev(), ClipColor_program(), pipe, *strip);
    const Drawn indexed = draw_indexed(dev(), ClipColor_program(), pipe, *strip, IndexType::kUint32);
    EXPECT_TRUE(images_identical(plain.image, indexed.image));
    const uint32_t colour = pack((*strip)[0].rgba);
    EXPECT_TRUE(is_aliased_line(plain.image, colour, segs_of(*strip)));
    const int n = count_colour(plain.image, colour);
    EXPECT_EQ(plain.stats.pixels_written, uint64_t(n)) << "a pixel of the strip was written twice";
    EXPECT_EQ(plain.stats.primitives_in, strip->size() - 1);
    written += plain.stats.pixels_written;
    lit += n;
    if (combined.pixels.empty()) {
      combined = plain.image;
    } else {
      for (size_t i = 0; i < combined.pixels.size(); i += 4)
        if (plain.image.pixels[i + 3] != 0) std::copy_n(&plain.image.pixels[i], 4, &combined.pixels[i]);
    }
  }
  // Both strips as one indexed draw, split by primitive restart: the
  // union of the two images, and still no pixel written twice.
  std::vector<Vert> both = a;
  both.insert(both.end(), b.begin(), b.end());
  std::vector<uint32_t> indices;
  for (uint32_t i = 0; i < a.size(); ++i) indices.push_back(i);
  indices.push_back(0xFFFFFFFFu);
  for (uint32_t i = 0; i < b.size(); ++i) indices.push_back(uint32_t(a.size()) + i);
  const Drawn one_draw =
      draw_scene(dev(), ClipColor_program(), {.topology = Topology::kLineStrip, .primitive_restart = true},
                 both, indices, IndexType::kUint32);
  const Image& one_pass = one_draw.image;
  EXPECT_TRUE(images_identical(one_pass, combined));
  EXPECT_EQ(one_draw.stats.pixels_written, written);
  EXPECT_EQ(count_colour(one_pass, 0), int(kSize * kSize) - lit);
  check_golden(one_pass, "line_strip");
}

// ---------------------------------------------------------------------------
// Triangles

void triangle_topology_test(Device& dev, Topology topo, const Program& program, RefInterp mode,
                            const std::vector<Vert>& verts, const std::string& golden) {
  const PipelineDesc pipe{.topology = topo};
  const Drawn plain = draw_scene(dev, program, pipe, verts);
  const Drawn indexed = draw_indexed(dev, program, pipe, verts, IndexType::kUint32);
  EXPECT_TRUE(images_identical(plain.image, indexed.image));
  const std::vector<Tri> tris = expand(topo, verts);
  EXPECT_TRUE(matches_reference(plain.image, tris, mode));
  EXPECT_EQ(plain.stats.primitives_in, tris.size());
  EXPECT_EQ(plain.stats.primitives_culled, 0u);
  check_golden(plain.image, golden);
}

TEST_F(Golden, TriangleList) {
  // Smooth colour; both windings; the third triangle overlaps the first and,
  // drawn later, wins where they overlap.
  const std::vector<Vert> v = {
      {6.5f, 8.25f, {255, 0, 0, 255}},      {50.75f, 14.0f, {0, 255, 0, 255}},
      {20.0f, 52.5f, {0, 0, 255, 255}},     {88.0f, 6.0f, {255, 255, 0, 255}},
      {60.25f, 40.5f, {0, 255, 255, 255}},  {92.5f, 60.75f, {255, 0, 255, 255}},
      {30.0f, 30.0f, {255, 255, 255, 255}}, {70.5f, 88.25f, {40, 40, 160, 255}},
      {8.75f, 80.0f, {160, 90, 20, 255}},
  };
  triangle_topology_test(dev(), Topology::kTriangleList, ClipColor_program(), RefInterp::Smooth, v,
                         "triangle_list");
}

TEST_F(Golden, TriangleStrip) {
  // A zigzag ribbon of five triangles with smooth colour along it.
  const std::vector<Vert> v = {
      {6.0f, 20.5f, {255, 0, 0, 255}},     {10.25f, 74.0f, {255, 128, 0, 255}},
      {24.5f, 14.75f, {255, 255, 0, 255}}, {30.0f, 80.25f, {0, 255, 0, 255}},
      {50.75f, 22.0f, {0, 255, 255, 255}}, {58.5f, 86.5f, {0, 0, 255, 255}},
      {88.25f, 40.0f, {255, 0, 255, 255}},
  };
  triangle_topology_test(dev(), Topology::kTriangleStrip, ClipColor_program(), RefInterp::Smooth, v,
                         "triangle_strip");
  // Vulkan's order gives every strip triangle the winding of the first
  // (counter-clockwise here): back culling keeps all, front culling none.
  const std::vector<Tri> tris = expand(Topology::kTriangleStrip, v);
  for (const Tri& t : tris) ASSERT_LT(area2(t), 0.0);
  const Drawn all = draw_scene(dev(), ClipColor_program(), {.topology = Topology::kTriangleStrip}, v);
  const Drawn back =
      draw_scene(dev(), ClipColor_program(), {.topology = Topology::kTriangleStrip, .cull = Cull::kBack}, v);
  const Drawn front =
      draw_scene(dev(), ClipColor_program(), {.topology = Topology::kTriangleStrip, .cull = Cull::kFront}, v);
  EXPECT_TRUE(images_identical(back.image, all.image));
  EXPECT_EQ(count_colour(front.image, 0), int(kSize * kSize));
  EXPECT_EQ(front.stats.primitives_culled, tris.size());
}

TEST_F(Golden, TriangleFan) {
  // Six wedges of three quarters of a disc, flat-shaded: wedge i takes the
  // colour of its first vertex, rim vertex i + 1, so the centre's and the
  // last rim vertex's colours (white, grey) must appear nowhere.
  const std::vector<Vert> v = {
      {48.0f, 48.0f, {255, 255, 255, 255}}, {88.0f, 48.0f, kPalette[0]},
      {76.25f, 76.25f, kPalette[1]},        {48.0f, 88.0f, kPalette[2]},
      {19.75f, 76.25f, kPalette[3]},        {8.0f, 48.0f, kPalette[4]},
      {19.75f, 19.75f, kPalette[5]},        {48.0f, 8.0f, {128, 128, 128, 255}},
  };
  triangle_topology_test(dev(), Topology::kTriangleFan, FlatColor_program(), RefInterp::Flat, v,
                         "triangle_fan");
  const Drawn d = draw_scene(dev(), FlatColor_program(), {.topology = Topology::kTriangleFan}, v);
  EXPECT_EQ(count_colour(d.image, pack(v[0].rgba)), 0);
  EXPECT_EQ(count_colour(d.image, pack(v[7].rgba)), 0);
  for (int i = 1; i <= 6; ++i)
    EXPECT_GT(count_colour(d.image, pack(v[size_t(i)].rgba)), 100) << "wedge " << i - 1;
}

// ---------------------------------------------------------------------------
// Polygon modes: one counter-clockwise and one clockwise triangle, each
// flat-shaded by its first vertex, filled, as edges and as vertices.

const std::vector<Vert>& polygon_scene() {
  static const std::vector<Vert> v = {
      {12.5f, 10.5f, kPalette[6]}, {14.25f, 80.75f, {0, 0, 255, 255}}, {44.0f, 40.25f, {0, 255, 0, 255}},
      {54.5f, 12.0f, kPalette[4]}, {90.25f, 30.5f, {255, 0, 0, 255}},  {60.75f, 85.25f, {255, 255, 0, 255}},
  };
  return v;
}

TEST_F(Golden, PolygonModeFill) {
  const std::vector<Vert>& v = polygon_scene();
  const Drawn d = draw_scene(dev(), FlatColor_program(), {.polygon_mode = PolygonMode::kFill}, v);
  EXPECT_TRUE(matches_reference(d.image, expand(Topology::kTriangleList, v), RefInterp::Flat));
  check_golden(d.image, "polygon_fill");
}

std::vector<Seg> edges_of(const Tri& t) {
  return {
      {t[0].x, t[0].y, t[1].x, t[1].y}, {t[1].x, t[1].y, t[2].x, t[2].y}, {t[2].x, t[2].y, t[0].x, t[0].y}};
}

// Every pixel of `colour` lies on the aliased line of some edge (inside its
// half-open extent, within half a pixel across), and every column (row) of
// each x-major (y-major) edge has such a pixel. Edges share columns, so the
// one-per-column rule is checked by LineList, not here.
::testing::AssertionResult is_wireframe(const Image& img, uint32_t colour, const std::vector<Seg>& edges) {
  auto on_edge = [](const Seg& s, int x, int y) {
    const bool xm = s.x_major();
    const double a = xm ? s.ax : s.ay, b = xm ? s.bx : s.by;
    const double am = xm ? s.ay : s.ax, bm = xm ? s.by : s.bx;
    const double c = (xm ? x : y) + 0.5, cm = (xm ? y : x) + 0.5;
    if (c < std::min(a, b) || c >= std::max(a, b)) return false;
    return std::fabs(cm - (am + (c - a) * (bm - am) / (b - a))) <= 0.5;
  };
  for (int y = 0; y < int(kSize); ++y) {
    for (int x = 0; x < int(kSize); ++x) {
      if (pixel(img, x, y) != colour) continue;
      if (std::none_of(edges.begin(), edges.end(), [&](const Seg& s) { return on_edge(s, x, y); }))
        return ::testing::AssertionFailure() << "pixel " << at(x, y) << " is lit but on no edge";
    }
  }
  for (size_t e = 0; e < edges.size(); ++e) {
    const Seg& s = edges[e];
    const bool xm = s.x_major();
    for (int i = 0; i < int(kSize); ++i) {
      const double a = xm ? s.ax : s.ay, b = xm ? s.bx : s.by;
      if (i + 0.5 < std::min(a, b) || i + 0.5 >= std::max(a, b)) continue;
      bool found = false;
      for (int j = 0; j < int(kSize) && !found; ++j) {
        const int x = xm ? i : j, y = xm ? j : i;
        found = pixel(img, x, y) == colour && on_edge(s, x, y);
      }
      if (!found)
        return ::testing::AssertionFailure()
               << "edge " << e << " has no pixel in " << (xm ? "column " : "row ") << i;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST_F(Golden, PolygonModeLine) {
  const std::vector<Vert>& v = polygon_scene();
  const Drawn d = draw_scene(dev(), FlatColor_program(), {.polygon_mode = PolygonMode::kLine}, v);
  const std::vector<Tri> tris = expand(Topology::kTriangleList, v);
  int lit = 0;
  for (size_t k = 0; k < tris.size(); ++k) {
    SCOPED_TRACE("triangle " + std::to_string(k));
    const uint32_t colour = pack(tris[k][0].rgba);
    EXPECT_TRUE(is_wireframe(d.image, colour, edges_of(tris[k])));
    lit += count_colour(d.image, colour);
  }
  EXPECT_EQ(count_colour(d.image, 0), int(kSize * kSize) - lit) << "pixels of other colours";
  // The same as a line list of the edges v0v1, v1v2, v2v0, each carrying
  // the triangle's provoking colour.
  std::vector<Vert> lines;
  for (const Tri& t : tris) {
    for (int e = 0; e < 3; ++e) {
      lines.push_back({t[size_t(e)].x, t[size_t(e)].y, t[0].rgba});
      lines.push_back({t[size_t((e + 1) % 3)].x, t[size_t((e + 1) % 3)].y, t[0].rgba});
    }
  }
  const Drawn as_lines = draw_scene(dev(), FlatColor_program(), {.topology = Topology::kLineList}, lines);
  EXPECT_TRUE(images_identical(d.image, as_lines.image));
  check_golden(d.image, "polygon_line");
}

TEST_F(Golden, PolygonModePoint) {
  const std::vector<Vert>& v = polygon_scene();
  const Drawn d =
      draw_scene(dev(), FlatColor_program(), {.polygon_mode = PolygonMode::kPoint, .point_size = 3.0f}, v);
  const std::vector<Tri> tris = expand(Topology::kTriangleList, v);
  int lit = 0;
  for (size_t k = 0; k < tris.size(); ++k) {
    SCOPED_TRACE("triangle " + std::to_string(k));
    const uint32_t colour = pack(tris[k][0].rgba);
    std::vector<PointSpec> pts;
    for (const Vert& p : tris[k]) pts.push_back({p.x, p.y, 3.0f});
    EXPECT_TRUE(is_point_set(d.image, colour, pts));
    lit += count_colour(d.image, colour);
  }
  EXPECT_EQ(count_colour(d.image, 0), int(kSize * kSize) - lit) << "pixels of other colours";
  check_golden(d.image, "polygon_point");
}

TEST_F(Golden, PolygonModesLineAndPointAreCulledByFacing) {
  // Triangle 0 is counter-clockwise (front by default), triangle 1 clockwise.
  const std::vector<Vert>& v = polygon_scene();
  const std::vector<Tri> tris = expand(Topology::kTriangleList, v);
  ASSERT_LT(area2(tris[0]), 0.0);
  ASSERT_GT(area2(tris[1]), 0.0);
  for (PolygonMode mode : {PolygonMode::kLine, PolygonMode::kPoint}) {
    SCOPED_TRACE(mode == PolygonMode::kLine ? "line mode" : "point mode");
    const Drawn back = draw_scene(dev(), FlatColor_program(),
                                  {.polygon_mode = mode, .cull = Cull::kBack, .point_size = 3.0f}, v);
    const Drawn front = draw_scene(dev(), FlatColor_program(),
                                   {.polygon_mode = mode, .cull = Cull::kFront, .point_size = 3.0f}, v);
    EXPECT_GT(count_colour(back.image, pack(tris[0][0].rgba)), 0);
    EXPECT_EQ(count_colour(back.image, pack(tris[1][0].rgba)), 0);
    EXPECT_EQ(count_colour(front.image, pack(tris[0][0].rgba)), 0);
    EXPECT_GT(count_colour(front.image, pack(tris[1][0].rgba)), 0);
  }
}

// ---------------------------------------------------------------------------
// Culling: two counter-clockwise and two clockwise triangles, one per
// quadrant, flat colours, under every cull mode and front face.

const std::vector<Vert>& cull_scene() {
  static const std::vector<Vert> v = {
      {8.5f, 6.25f, kPalette[0]},   {10.75f, 40.5f, kPalette[7]},  {42.0f, 20.0f, kPalette[7]},    // CCW
      {54.25f, 8.0f, kPalette[1]},  {90.5f, 14.75f, kPalette[7]},  {60.0f, 42.5f, kPalette[7]},    // CW
      {6.0f, 54.5f, kPalette[2]},   {40.75f, 60.25f, kPalette[7]}, {20.5f, 90.0f, kPalette[7]},    // CW
      {88.0f, 52.25f, kPalette[3]}, {58.5f, 60.0f, kPalette[7]},   {80.25f, 91.75f, kPalette[7]},  // CCW
  };
  return v;
}

struct CullCase {
  Cull cull;
  FrontFace front;
  const char* golden;  // (front, CW) culls what (back, CCW) does, and so on
};

void PrintTo(const CullCase& c, std::ostream* os) { *os << c.golden; }

class GoldenCull : public Golden, public ::testing::WithParamInterface<CullCase> {};

TEST_P(GoldenCull, KeepsExactlyTheExpectedTriangles) {
  const CullCase c = GetParam();
  const std::vector<Vert>& v = cull_scene();
  const std::vector<Tri> tris = expand(Topology::kTriangleList, v);
  std::vector<Tri> kept;
  uint64_t culled = 0;
  for (size_t k = 0; k < tris.size(); ++k) {
    const bool ccw = area2(tris[k]) < 0;
    const bool front = c.front == FrontFace::kCounterClockwise ? ccw : !ccw;
    const bool keep =
        c.cull == Cull::kNone || (c.cull == Cull::kBack && front) || (c.cull == Cull::kFront && !front);
    if (keep) kept.push_back(tris[k]);
    culled += !keep;
  }
  const Drawn d = draw_scene(dev(), FlatColor_program(), {.cull = c.cull, .front_face = c.front}, v);
  for (size_t k = 0; k < tris.size(); ++k) {
    const bool keep = std::find_if(kept.begin(), kept.end(),
                                   [&](const Tri& t) { return t[0].rgba == tris[k][0].rgba; }) != kept.end();
    EXPECT_EQ(count_colour(d.image, pack(tris[k][0].rgba)), keep ? ref_pixel_count(tris[k]) : 0)
        << "triangle " << k << (keep ? " should be kept" : " should be culled");
  }
  if (!kept.empty()) {
    EXPECT_TRUE(matches_reference(d.image, kept, RefInterp::Flat));
  }
  EXPECT_EQ(d.stats.primitives_culled, culled);
  EXPECT_EQ(d.stats.primitives_in, tris.size());
  check_golden(d.image, c.golden);
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, GoldenCull,
    ::testing::Values(CullCase{Cull::kNone, FrontFace::kCounterClockwise, "cull_none"},
                      CullCase{Cull::kNone, FrontFace::kClockwise, "cull_none"},
                      CullCase{Cull::kBack, FrontFace::kCounterClockwise, "cull_keep_ccw"},
                      CullCase{Cull::kFront, FrontFace::kClockwise, "cull_keep_ccw"},
                      CullCase{Cull::kFront, FrontFace::kCounterClockwise, "cull_keep_cw"},
                      CullCase{Cull::kBack, FrontFace::kClockwise, "cull_keep_cw"}),
    [](const ::testing::TestParamInfo<CullCase>& param_info) {
      const CullCase& c = param_info.param;
      std::string s = c.cull == Cull::kNone ? "None" : c.cull == Cull::kBack ? "Back" : "Front";
      return s + (c.front == FrontFace::kCounterClockwise ? "FrontCCW" : "FrontCW");
    });

}  // namespace
}  // namespace tessera::test
