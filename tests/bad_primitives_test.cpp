// Hostile primitives through the public API: NaN or infinite positions,
// zero area, indices and base vertices past the buffer, huge coordinates,
// w = 0 or tiny, and a scissor far outside. Each is dropped or clipped as a
// GPU would, never crashing or reading out of bounds; what survives is
// checked pixel by pixel against the reference rasterizer's coverage.
// CI runs this under AddressSanitizer and UBSan, so targets stay 64 x 64.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "bad_input.hpp"
#include "support/reference_raster.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

// Pixel coordinates of the 64 x 64 target to clip space with w = 1, for
// draws with mvp = identity. Multiples of 1/4 pixel map back exactly.
float clip_x(float px) { return px * (2.0f / kSize) - 1.0f; }
float clip_y(float py) { return 1.0f - py * (2.0f / kSize); }

void push_clip(std::vector<float>& v, float x, float y, float z, float w, Vec4f c = kRedF) {
  v.insert(v.end(), {x, y, z, w, c.x, c.y, c.z, c.w});
}
void push_px(std::vector<float>& v, float px, float py, Vec4f c = kRedF) {
  push_clip(v, clip_x(px), clip_y(py), 0.0f, 1.0f, c);
}

RefTriangle ref_tri(double x0, double y0, double x1, double y1, double x2, double y2) {
  RefTriangle t;
  t.v[0].x = x0, t.v[0].y = y0;
  t.v[1].x = x1, t.v[1].y = y1;
  t.v[2].x = x2, t.v[2].y = y2;
  return t;
}

void push_tri_px(std::vector<float>& v, const RefTriangle& t) {
  for (const RefVertex& p : t.v) push_px(v, float(p.x), float(p.y));
}

DrawSpec clip_draw(std::vector<float> verts) {
  DrawSpec d;
  d.program = ClipColor_program();
  d.vertices = std::move(verts);
  d.uniforms.mvp = Mat4f::identity();  // positions are clip coordinates
  return d;
}

// The RGBA8 image is `color` exactly where `inside(x, y)` and the clear
// colour elsewhere.
template <class F>
::testing::AssertionResult image_is(const std::vector<std::byte>& px, uint32_t w, uint32_t h, F&& inside,
                                    uint32_t color = kRed) {
  if (px.size() != size_t(w) * h * 4) return ::testing::AssertionFailure() << "no image read back";
  size_t bad = 0;
  ::testing::AssertionResult out = ::testing::AssertionSuccess();
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const uint32_t want = inside(int(x), int(y)) ? color : kClear;
      const uint32_t got = rgba8_at(px, w, x, y);
      if (got == want) continue;
      if (bad++ < 8) {
        if (bad == 1) out = ::testing::AssertionFailure();
        char text[80];
        std::snprintf(text, sizeof text, "pixel (%u, %u) is 0x%08X, expected 0x%08X; ", x, y, got, want);
        out << text;
      }
    }
  }
  if (bad) out << bad << " pixels differ";
  return out;
}

::testing::AssertionResult image_is_coverage(const std::vector<std::byte>& px,
                                             const std::vector<RefTriangle>& tris) {
  const std::vector<int> cov = ref_coverage_count(tris, kSize, kSize);
  return image_is(px, kSize, kSize, [&](int x, int y) { return cov[size_t(y) * kSize + x] > 0; });
}

// ---- Hostile primitives ------------------------------------------------------------

// Two triangles that must survive whatever else is in the draw.
const RefTriangle kLeft = ref_tri(4, 4, 28, 6, 10, 40);
const RefTriangle kRight = ref_tri(36, 20, 60, 10, 58, 58);

TEST(BadPrimitives, NonFinitePositionsDropOnlyTheirTriangle) {
  Device dev = make_device();
  std::vector<float> v;
  push_tri_px(v, kLeft);
  // A screen-covering triangle per bad value and component, the bad
  // component on a different vertex each time; drawn, any would show.
  const float bad_values[] = {kNaN, kInf, -kInf};
  int culled = 0, k = 0;
  for (float bad : bad_values) {
    for (int comp = 0; comp < 4; ++comp, ++k) {
      for (int i = 0; i < 3; ++i) {
        float pos[4] = {i == 1 ? 3.0f : -1.5f, i == 2 ? 3.0f : -1.5f, 0.0f, 1.0f};
        if (i == k % 3) pos[comp] = bad;
        push_clip(v, pos[0], pos[1], pos[2], pos[3], Vec4f{0, 1, 0, 1});
      }
      ++culled;
    }
  }
  push_tri_px(v, kRight);
  const DrawSpec draws[] = {clip_draw(v)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_is_coverage(r.color[0], {kLeft, kRight}));
  EXPECT_EQ(r.stats.primitives_in, uint64_t(culled + 2));
  EXPECT_EQ(r.stats.primitives_culled, uint64_t(culled));
}

TEST(BadPrimitives, NonFiniteVertexSharedThroughIndicesDropsOnlyItsTriangles) {
  Device dev = make_device();
  std::vector<float> v;
  push_tri_px(v, kLeft);                       // 0, 1, 2
  push_clip(v, kNaN, 0.0f, 0.0f, 1.0f);        // 3
  push_tri_px(v, kRight);                      // 4, 5, 6
  DrawSpec d = clip_draw(v);
  d.indices = {0, 1, 2, 0, 3, 6, 3, 4, 5, 4, 5, 6, 3, 3, 3};
  const DrawSpec draws[] = {d};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_is_coverage(r.color[0], {kLeft, kRight}));
  EXPECT_EQ(r.stats.primitives_culled, 3u);
}

TEST(BadPrimitives, ZeroAreaTrianglesProduceNoPixelsAndCountAsCulled) {
  Device dev = make_device();
  std::vector<float> v;
  const float tris[][6] = {
      {20, 20, 20, 20, 20, 20},          // one point three times
      {5, 10, 30, 10, 50, 10},           // collinear, horizontal
      {0, 0, 32, 32, 64, 64},            // collinear, diagonal through pixel centres' grid
      {10, 10, 50, 50, 30, 30},          // collinear, middle vertex last
      {10, 10, 50, 50, 30.001f, 30},     // collinear once snapped to 1/256 px
      {12, 3, 12, 60, 12, 33},           // collinear, vertical
  };
  for (const auto& t : tris)
    for (int i = 0; i < 3; ++i) push_px(v, t[2 * i], t[2 * i + 1]);
  const DrawSpec draws[] = {clip_draw(v)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_EQ(count_pixels(r.color[0], kClear), size_t(kSize) * kSize);
  EXPECT_EQ(r.stats.primitives_in, std::size(tris));
  EXPECT_EQ(r.stats.primitives_culled, std::size(tris));
  EXPECT_EQ(r.stats.fragments_shaded, 0u);
  EXPECT_EQ(r.stats.pixels_written, 0u);
}

// Vertices 0-2 are kLeft, 3-5 kRight: six vertices in the buffer.
std::vector<float> six_vertices() {
  std::vector<float> v;
  push_tri_px(v, kLeft);
  push_tri_px(v, kRight);
  return v;
}

TEST(BadPrimitives, IndexPastTheVertexBufferDropsOnlyThatTriangle) {
  Device dev = make_device();
  for (IndexType type : {IndexType::kUint32, IndexType::kUint16}) {
    SCOPED_TRACE(type == IndexType::kUint32 ? "uint32 indices" : "uint16 indices");
    DrawSpec d = clip_draw(six_vertices());
    d.index_type = type;
    const uint32_t huge = type == IndexType::kUint32 ? 0xFFFFFFFEu : 0xFFFEu;
    d.indices = {0, 1, 2, 3, 4, 6, 3, 4, 5, huge, 0, 1, 0, 7, 1};
    const DrawSpec draws[] = {d};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_TRUE(image_is_coverage(r.color[0], {kLeft, kRight}));
    EXPECT_EQ(r.stats.primitives_in, 5u);
    EXPECT_EQ(r.stats.primitives_culled, 3u);
  }
}

TEST(BadPrimitives, NegativeBaseVertexDropsTrianglesWithNegativeIds) {
  Device dev = make_device();
  DrawSpec d = clip_draw(six_vertices());
  // Ids (-1, 0, 1) are dropped; (0, 1, 2) is kLeft; (-1, 2, 4) is dropped.
  d.indices = {0, 1, 2, 1, 2, 3, 0, 3, 5};
  d.base_vertex = -1;
  const DrawSpec draws[] = {d};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_is_coverage(r.color[0], {kLeft}));
  EXPECT_EQ(r.stats.primitives_culled, 2u);
}

TEST(BadPrimitives, BaseVertexBeyondEveryIdDrawsNothing) {
  Device dev = make_device();
  for (int32_t base : {std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::min(), 6, -6}) {
    SCOPED_TRACE("base_vertex " + std::to_string(base));
    DrawSpec d = clip_draw(six_vertices());
    d.indices = {0, 1, 2, 3, 4, 5, 0xFFFFFFFEu, 1, 2};
    d.base_vertex = base;
    const DrawSpec draws[] = {d};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_EQ(count_pixels(r.color[0], kClear), size_t(kSize) * kSize);
    EXPECT_EQ(r.stats.pixels_written, 0u);
  }
}

TEST(BadPrimitives, VertexCountPastTheBufferDropsTheTrianglesThatReachPastIt) {
  Device dev = make_device();
  DrawSpec d = clip_draw(six_vertices());
  d.count = 12;  // two triangles in the buffer, two more past its end
  const DrawSpec draws[] = {d};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_is_coverage(r.color[0], {kLeft, kRight}));
  EXPECT_LE(r.stats.vertices_shaded, 6u);
}

// Huge clip coordinates must be clipped (guard band) and leave exactly the
// visible part. The triangles' visible edges lie on x = 0 or y = +-1, so
// every intersection the clipper makes is exact in float arithmetic when
// new vertices land on the plane they were cut by.
TEST(BadPrimitives, HugeCoordinatesAreClippedToTheVisibleHalf) {
  Device dev = make_device();
  for (float h : {1e30f, 1e38f, -1e38f, -1e30f}) {
    SCOPED_TRACE("coordinate " + std::to_string(h));
    std::vector<float> v;
    // Edge (0, -|h|) - (0, |h|) is the line x = 0; the third vertex at
    // (h, 0) puts the other edges far off screen: h > 0 covers x >= 0.
    const float a = std::fabs(h);
    push_clip(v, 0.0f, -a, 0.0f, 1.0f);
    push_clip(v, 0.0f, a, 0.0f, 1.0f);
    push_clip(v, h, 0.0f, 0.0f, 1.0f);
    const DrawSpec draws[] = {clip_draw(v)};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    // NDC x = 0 is window x = 32; pixel centres are never on it.
    EXPECT_TRUE(image_is(r.color[0], kSize, kSize, [&](int x, int) { return h > 0 ? x >= 32 : x < 32; }));
    EXPECT_EQ(r.stats.primitives_clipped, 1u);
  }
}

TEST(BadPrimitives, HugeCoordinatesCoveringTheScreenFillItAll) {
  Device dev = make_device();
  for (float h : {1e30f, 1e38f, 3e38f}) {
    SCOPED_TRACE("coordinate " + std::to_string(h));
    std::vector<float> v;
    // Edges on x = -1 and y = -1 and a far-away hypotenuse.
    push_clip(v, -1.0f, -1.0f, 0.0f, 1.0f);
    push_clip(v, h, -1.0f, 0.0f, 1.0f);
    push_clip(v, -1.0f, h, 0.0f, 1.0f);
    const DrawSpec draws[] = {clip_draw(v)};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_TRUE(image_is(r.color[0], kSize, kSize, [](int, int) { return true; }));
  }
}

TEST(BadPrimitives, HomogeneousScaleByHugeFactorsDrawsTheSameTriangle) {
  // (x, y, z, w) and s * (x, y, z, w) are the same point. s up to 1e37
  // keeps 1 / w a normal float; s = 1e-30 puts w below the clipper's w
  // epsilon (1e-6).
  Device dev = make_device();
  const RefTriangle t = ref_tri(6.25, 3.5, 57.75, 21.25, 19.5, 60.75);
  for (float s : {1e37f, 1e-30f, 1e30f}) {
    SCOPED_TRACE("scale " + std::to_string(s));
    std::vector<float> v;
    for (const RefVertex& p : t.v)
      push_clip(v, clip_x(float(p.x)) * s, clip_y(float(p.y)) * s, 0.0f, s);
    const DrawSpec draws[] = {clip_draw(v)};
    const Rendered r = render(dev, {}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    if (s >= 1.0f) {
      EXPECT_TRUE(image_is_coverage(r.color[0], {t}));
    } else {
      // w = 1e-30 is in front of the eye but inside the library's w epsilon;
      // dropping it is allowed, drawing anything but the triangle is not.
      const std::vector<int> cov = ref_coverage_count({t}, kSize, kSize);
      size_t outside = 0;
      for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x)
          outside += rgba8_at(r.color[0], kSize, x, y) != kClear && cov[size_t(y) * kSize + x] == 0;
      EXPECT_EQ(outside, 0u);
    }
  }
}

// Triangle A (-0.5, -0.5), B (0.5, -0.5) and a third vertex with w = 0 (or
// tiny) in direction +y: a point at infinity straight up, so the in-front
// part is the strip x in [-0.5, 0.5] NDC above y = -0.5, window x in
// [16, 48) and rows 0..47.
void expect_strip_above_ab(float w_third) {
  Device dev = make_device();
  std::vector<float> v;
  push_clip(v, -0.5f, -0.5f, 0.0f, 1.0f);
  push_clip(v, 0.5f, -0.5f, 0.0f, 1.0f);
  push_clip(v, 0.0f, 1.0f, 0.0f, w_third);
  const DrawSpec draws[] = {clip_draw(v)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(image_is(r.color[0], kSize, kSize, [](int x, int y) { return x >= 16 && x < 48 && y < 48; }));
  EXPECT_EQ(r.stats.primitives_clipped, 1u);
}

TEST(BadPrimitives, WZeroAtOneVertexDrawsTheInFrontPart) { expect_strip_above_ab(0.0f); }
TEST(BadPrimitives, TinyWAtOneVertexDrawsTheInFrontPart) { expect_strip_above_ab(1e-30f); }
TEST(BadPrimitives, NegativeZeroWAtOneVertexDrawsTheInFrontPart) { expect_strip_above_ab(-0.0f); }

TEST(BadPrimitives, AllZeroVertexDrawsNothing) {
  // (0, 0, 0, 0) is no point at all; clipping leaves a degenerate polygon.
  Device dev = make_device();
  std::vector<float> v;
  push_clip(v, -0.5f, -0.5f, 0.0f, 1.0f);
  push_clip(v, 0.5f, -0.5f, 0.0f, 1.0f);
  push_clip(v, 0.0f, 0.0f, 0.0f, 0.0f);
  const DrawSpec draws[] = {clip_draw(v)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_EQ(count_pixels(r.color[0], kClear), size_t(kSize) * kSize);
}

TEST(BadPrimitives, TriangleEntirelyBehindTheEyeIsCulled) {
  Device dev = make_device();
  std::vector<float> v;
  push_clip(v, -0.5f, -0.5f, 0.0f, -1.0f);
  push_clip(v, 0.5f, -0.5f, 0.0f, -1.0f);
  push_clip(v, 0.0f, 0.5f, 0.0f, -1e-30f);
  const DrawSpec draws[] = {clip_draw(v)};
  const Rendered r = render(dev, {}, draws);
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_EQ(count_pixels(r.color[0], kClear), size_t(kSize) * kSize);
  EXPECT_EQ(r.stats.primitives_culled, 1u);
}

TEST(BadPrimitives, ScissorFarOutsideTheTargetDrawsNothing) {
  Device dev = make_device();
  std::vector<float> v;
  push_tri_px(v, kLeft);
  const DrawSpec draws[] = {clip_draw(v)};
  const Scissor scissors[] = {
      {.x = std::numeric_limits<int32_t>::min(), .y = 0, .width = 100, .height = 100},
      {.x = 100000, .y = 100000, .width = std::numeric_limits<uint32_t>::max(), .height = 5},
      {.x = 0, .y = std::numeric_limits<int32_t>::max(), .width = 64, .height = 0xFFFFFFFFu},
  };
  for (const Scissor& s : scissors) {
    const Rendered r = render(dev, {.scissor = s}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_EQ(count_pixels(r.color[0], kClear), size_t(kSize) * kSize);
  }
}

}  // namespace
}  // namespace tessera::test
