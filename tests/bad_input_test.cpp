// Bad input through the public API (Device, src/device/device.cpp): every
// invalid call returns an Error whose code and message name the problem, and
// every hostile primitive (NaN or infinite positions, zero area, indices past
// the buffer, huge coordinates, w = 0 or tiny) is dropped or clipped as a GPU
// would, never crashing or reading out of bounds. CI runs this binary under
// AddressSanitizer and UBSan, so targets stay 64 x 64 and nothing is slow.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 64;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr uint32_t kRed = 0xFF0000FFu;  // RGBA8 (1, 0, 0, 1) read back little-endian
constexpr uint32_t kClear = 0;          // render()'s default clear colour (0, 0, 0, 0)
const Vec4f kRedF{1, 0, 0, 1};

template <class T>
T must(Result<T> r) {
  if (!r.ok()) throw std::runtime_error("unexpected error: " + r.error().message);
  return std::move(r).value();
}

Device make_device(DeviceDesc desc = {.threads = 2}) { return must(Device::create(desc)); }

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The call failed with `code` and a message that mentions `needle` (case
// insensitive), i.e. one a user can act on.
template <class R>
::testing::AssertionResult fails_with(const R& r, ErrorCode code, std::string_view needle) {
  if (r.ok())
    return ::testing::AssertionFailure() << "succeeded; expected " << to_string(code) << " naming '"
                                         << needle << "'";
  const Error& e = r.error();
  if (e.code != code)
    return ::testing::AssertionFailure() << "code is " << to_string(e.code) << " (\"" << e.message
                                         << "\"), expected " << to_string(code);
  if (e.message.empty()) return ::testing::AssertionFailure() << "empty message";
  if (lower(e.message).find(lower(needle)) == std::string::npos)
    return ::testing::AssertionFailure() << "message \"" << e.message << "\" does not name '" << needle
                                         << "'";
  return ::testing::AssertionSuccess();
}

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

size_t count_pixels(const std::vector<std::byte>& px, uint32_t color) {
  size_t n = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) n += rgba8_at(px, kSize, x, y) == color;
  return n;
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

// ---- Validation of calls -------------------------------------------------------------

// One red triangle in clip space around the centre: {pos, colour} per vertex.
const std::array<float, 24> kTriangle = {
    -0.5f, -0.5f, 0, 1, 1, 0, 0, 1,  //
    0.5f,  -0.5f, 0, 1, 1, 0, 0, 1,  //
    0.0f,  0.5f,  0, 1, 1, 0, 0, 1,
};

// A device with a 64 x 64 colour target, a ClipColor pipeline and a buffer
// holding one triangle; draw_desc() is a valid draw of it.
class Calls : public ::testing::Test {
 protected:
  void SetUp() override {
    dev_.emplace(make_device());
    color_ = must(dev_->create_texture({.width = kSize, .height = kSize}));
    depth_ = must(dev_->create_texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT}));
    pipe_ = must(dev_->create_pipeline(ClipColor_program(), {}));
    vb_ = must(dev_->create_buffer({std::as_bytes(std::span(kTriangle))}));
    const uint32_t idx[3] = {0, 1, 2};
    ib_ = must(dev_->create_buffer({std::as_bytes(std::span(idx))}));
  }
  PassDesc pass() const {
    PassDesc p;
    p.color[0] = {.texture = color_};
    return p;
  }
  DrawDesc draw_desc() const {
    DrawDesc d;
    d.vertex_buffers[0] = {vb_, 0};
    d.count = 3;
    d.uniforms = as_bytes(uniforms_);
    return d;
  }
  DrawDesc indexed_desc() const {
    DrawDesc d = draw_desc();
    d.index_buffer = ib_;
    d.index_type = IndexType::kUint32;
    return d;
  }
  Device& dev() { return *dev_; }

  std::optional<Device> dev_;
  Texture color_, depth_;
  Pipeline pipe_;
  Buffer vb_, ib_;
  TestUniforms uniforms_{};
};

TEST_F(Calls, ValidDrawSucceeds) {
  // The baseline every other test here changes one thing of.
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(dev().draw(pipe_, draw_desc()).ok());
  EXPECT_TRUE(dev().draw(pipe_, indexed_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  ASSERT_TRUE(dev().read_texture(color_, px).ok());
  EXPECT_EQ(rgba8_at(px, kSize, 32, 32), kRed);
}

TEST(DeviceDescValidation, BadTileSizesAreRejected) {
  for (uint32_t t : {17u, 200u, 8u, 15u, 144u, 1u}) {
    SCOPED_TRACE("tile size " + std::to_string(t));
    EXPECT_TRUE(fails_with(Device::create({.threads = 1, .tile_size = t}), ErrorCode::kInvalidArgument,
                           "tile size"));
  }
  for (uint32_t t : {16u, 128u, 64u}) EXPECT_TRUE(Device::create({.threads = 1, .tile_size = t}).ok());
}

TEST(DeviceDescValidation, AbsurdThreadCountIsRejected) {
  for (uint32_t n : {100000u, 257u, std::numeric_limits<uint32_t>::max()}) {
    SCOPED_TRACE("threads " + std::to_string(n));
    EXPECT_TRUE(fails_with(Device::create({.threads = n}), ErrorCode::kInvalidArgument, "threads"));
  }
}

TEST(DeviceDescValidation, TinyBinMemoryIsRejected) {
  EXPECT_TRUE(fails_with(Device::create({.threads = 1, .bin_memory = 1}), ErrorCode::kInvalidArgument,
                         "bin memory"));
}

TEST(DeviceDescValidation, SimdTargetAbsentOnThisCpuIsUnsupported) {
#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
  const SimdTarget absent = SimdTarget::kNEON;
#elif defined(__aarch64__) || defined(__arm__)
  const SimdTarget absent = SimdTarget::kAVX2;
#else
  GTEST_SKIP() << "no SIMD target is known to be absent on this architecture";
  const SimdTarget absent = SimdTarget::kBest;
#endif
  EXPECT_TRUE(fails_with(Device::create({.threads = 1, .simd = absent}), ErrorCode::kUnsupported,
                         to_string(absent)));
  // A value outside the enum names no target at all.
  EXPECT_TRUE(fails_with(Device::create({.threads = 1, .simd = SimdTarget(77)}), ErrorCode::kUnsupported,
                         "simd"));
  // The best target is a concrete one.
  Device best = make_device({.threads = 1});
  EXPECT_NE(best.simd_target(), SimdTarget::kBest);
}

TEST_F(Calls, BadTextureSizesAreRejected) {
  const std::pair<uint32_t, uint32_t> sizes[] = {{0, 0}, {16385, 1}, {1, 16385}, {0, 64}, {64, 0},
                                                 {0xFFFFFFFFu, 0xFFFFFFFFu}};
  for (auto [w, h] : sizes) {
    SCOPED_TRACE(std::to_string(w) + " x " + std::to_string(h));
    EXPECT_TRUE(fails_with(dev().create_texture({.width = w, .height = h}), ErrorCode::kInvalidSize,
                           std::to_string(w) + "x" + std::to_string(h)));
  }
  // The limits themselves are fine (thin, so they stay small).
  EXPECT_TRUE(dev().create_texture({.width = 16384, .height = 1, .format = Format::kR8_UNORM}).ok());
  EXPECT_TRUE(dev().create_texture({.width = 1, .height = 16384, .format = Format::kR8_UNORM}).ok());
  EXPECT_TRUE(fails_with(dev().create_texture({.width = 4, .height = 4, .format = Format::kUndefined}),
                         ErrorCode::kInvalidArgument, "format"));
}

TEST_F(Calls, EmptyBufferAndOutOfRangeUpdatesAreRejected) {
  EXPECT_TRUE(fails_with(dev().create_buffer({}), ErrorCode::kInvalidSize, "byte"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(vb_, kTriangle.size() * 4 - 2, four), ErrorCode::kInvalidSize,
                         "do not fit"));
  EXPECT_TRUE(fails_with(dev().update_buffer(vb_, std::numeric_limits<size_t>::max(), four),
                         ErrorCode::kInvalidSize, "do not fit"));
  EXPECT_TRUE(dev().update_buffer(vb_, kTriangle.size() * 4 - 4, four).ok());
}

TEST_F(Calls, VertexBufferTooSmallForOneElementIsRejected) {
  const float pos_only[4] = {0, 0, 0, 1};  // ClipColor reads 32 bytes per vertex
  const Buffer small = must(dev().create_buffer({std::as_bytes(std::span(pos_only))}));
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.vertex_buffers[0] = {small, 0};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "too small"));
  // An offset that leaves less than one element.
  d.vertex_buffers[0] = {vb_, kTriangle.size() * 4 - 16};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "too small"));
  d.vertex_buffers[0] = {vb_, std::numeric_limits<size_t>::max() - 15};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "too small"));
  // No buffer at all for the binding the attributes read.
  d.vertex_buffers[0] = {};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "no vertex buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, IndexRangePastTheIndexBufferIsRejected) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = indexed_desc();
  d.count = 6;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.count = 3, d.first = 1;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.first = 0xFFFFFFFFu;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.first = 0, d.index_offset = 4;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  d.index_offset = 0, d.index_type = IndexType::kUint16, d.count = 7;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "index buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, IndexOffsetThatOverflowsIsRejected) {
  // offset + 12 bytes wraps around to 8: still past the end of the buffer.
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = indexed_desc();
  d.index_offset = std::numeric_limits<size_t>::max() - 3;
  const Status s = dev().draw(pipe_, d);
  EXPECT_TRUE(fails_with(s, ErrorCode::kInvalidSize, "index buffer"));
  // An accepted draw would read before the buffer when the pass runs; the
  // device is dropped with the pass open instead, which runs nothing.
  if (!s.ok()) {
    EXPECT_TRUE(dev().end_pass().ok());
  }
}

TEST_F(Calls, HugeVertexRangeIsRejected) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.first = 0xFFFFFFF0u, d.count = 0x20;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidSize, "2^32"));
  EXPECT_TRUE(dev().end_pass().ok());
}

// More vertex outputs than a pass can index: a clear error from end_pass,
// never an allocation failure escaping the library.
TEST_F(Calls, HugeInstanceCountIsRejectedAtEndPass) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.instance_count = 0x40000000u;
  ASSERT_TRUE(dev().draw(pipe_, d).ok());
  EXPECT_TRUE(fails_with(dev().end_pass(), ErrorCode::kInvalidSize, "instances"));
}

TEST_F(Calls, UniformsOfTheWrongSizeAreRejected) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  const std::byte few[8] = {};
  d.uniforms = few;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidArgument, "uniforms"));
  d.uniforms = {};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidArgument, "uniforms"));
  std::vector<std::byte> more(sizeof(TestUniforms) + 4);
  d.uniforms = more;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidArgument,
                         std::to_string(sizeof(TestUniforms)) + " bytes"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, DestroyedResourcesAreStale) {
  const Buffer vb2 = must(dev().create_buffer({std::as_bytes(std::span(kTriangle))}));
  const Pipeline pipe2 = must(dev().create_pipeline(ClipColor_program(), {}));
  const Texture tex2 = must(dev().create_texture({.width = kSize, .height = kSize}));
  ASSERT_TRUE(dev().destroy(vb2).ok());
  ASSERT_TRUE(dev().destroy(pipe2).ok());
  ASSERT_TRUE(dev().destroy(tex2).ok());

  EXPECT_TRUE(fails_with(dev().destroy(vb2), ErrorCode::kInvalidHandle, "buffer"));
  EXPECT_TRUE(fails_with(dev().destroy(pipe2), ErrorCode::kInvalidHandle, "pipeline"));
  EXPECT_TRUE(fails_with(dev().destroy(tex2), ErrorCode::kInvalidHandle, "texture"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(vb2, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(fails_with(dev().read_texture(tex2, px), ErrorCode::kInvalidHandle, "texture"));
  EXPECT_TRUE(fails_with(dev().read_image(tex2), ErrorCode::kInvalidHandle, "texture"));

  PassDesc p = pass();
  p.color[0].texture = tex2;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidHandle, "colour attachment 0"));
  p = pass();
  p.depth.texture = tex2;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidHandle, "depth attachment"));

  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(fails_with(dev().draw(pipe2, draw_desc()), ErrorCode::kInvalidHandle, "pipeline"));
  DrawDesc d = draw_desc();
  d.vertex_buffers[0] = {vb2, 0};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidHandle, "vertex buffer 0"));
  d = indexed_desc();
  d.index_buffer = vb2;
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidHandle, "index buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, ReusedSlotDoesNotRevivePreviousHandle) {
  const Buffer old_buf = must(dev().create_buffer({std::as_bytes(std::span(kTriangle))}));
  ASSERT_TRUE(dev().destroy(old_buf).ok());
  const Buffer new_buf = must(dev().create_buffer({std::as_bytes(std::span(kTriangle))}));
  EXPECT_NE(new_buf, old_buf);
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(old_buf, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  EXPECT_TRUE(dev().update_buffer(new_buf, 0, four).ok());

  const Texture old_tex = must(dev().create_texture({.width = 4, .height = 4}));
  ASSERT_TRUE(dev().destroy(old_tex).ok());
  const Texture new_tex = must(dev().create_texture({.width = 8, .height = 8}));
  std::vector<std::byte> px16(4 * 4 * 4);
  EXPECT_TRUE(fails_with(dev().read_texture(old_tex, px16), ErrorCode::kInvalidHandle, "texture"));
  std::vector<std::byte> px64(8 * 8 * 4);
  EXPECT_TRUE(dev().read_texture(new_tex, px64).ok());
}

TEST_F(Calls, DefaultConstructedHandlesAreRejected) {
  EXPECT_TRUE(fails_with(dev().destroy(Buffer{}), ErrorCode::kInvalidHandle, "buffer"));
  EXPECT_TRUE(fails_with(dev().destroy(Texture{}), ErrorCode::kInvalidHandle, "texture"));
  EXPECT_TRUE(fails_with(dev().destroy(Pipeline{}), ErrorCode::kInvalidHandle, "pipeline"));
  std::vector<std::byte> px(4);
  EXPECT_TRUE(fails_with(dev().read_texture(Texture{}, px), ErrorCode::kInvalidHandle, "texture"));
  EXPECT_TRUE(fails_with(dev().read_image(Texture{}), ErrorCode::kInvalidHandle, "texture"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(Buffer{}, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  PassDesc p = pass();
  p.color[0].texture = Texture{};
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidHandle, "colour attachment 0"));

  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(fails_with(dev().draw(Pipeline{}, draw_desc()), ErrorCode::kInvalidHandle, "pipeline"));
  DrawDesc d = indexed_desc();
  d.index_buffer = Buffer{};
  EXPECT_TRUE(fails_with(dev().draw(pipe_, d), ErrorCode::kInvalidHandle, "index buffer"));
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, HandlesFromAnotherDeviceAreRejected) {
  // The other device holds nothing, so no slot matches.
  Device other = make_device({.threads = 1});
  EXPECT_TRUE(fails_with(other.destroy(vb_), ErrorCode::kInvalidHandle, "buffer"));
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(fails_with(other.read_texture(color_, px), ErrorCode::kInvalidHandle, "texture"));
  PassDesc p = pass();
  EXPECT_TRUE(fails_with(other.begin_pass(p), ErrorCode::kInvalidHandle, "colour attachment 0"));
}

TEST_F(Calls, HandlesFromAnotherDeviceAreRejectedWhenItsSlotsAreTaken) {
  // The other device creates the same kinds of resources in the same order,
  // so its tables have live entries at the indices this device's handles
  // name. A handle still belongs to the device that made it: using it on
  // another is a foreign handle (ErrorCode::kInvalidHandle), not silently
  // that device's own resource.
  Device other = make_device({.threads = 1});
  const Texture other_color = must(other.create_texture({.width = kSize, .height = kSize}));
  (void)must(other.create_texture({.width = kSize, .height = kSize, .format = Format::kD32_FLOAT}));
  (void)must(other.create_pipeline(ClipColor_program(), {}));
  (void)must(other.create_buffer({std::as_bytes(std::span(kTriangle))}));

  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  EXPECT_TRUE(fails_with(other.read_texture(color_, px), ErrorCode::kInvalidHandle, "texture"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(other.update_buffer(vb_, 0, four), ErrorCode::kInvalidHandle, "buffer"));
  PassDesc p;
  p.color[0] = {.texture = other_color};
  ASSERT_TRUE(other.begin_pass(p).ok());
  EXPECT_TRUE(fails_with(other.draw(pipe_, draw_desc()), ErrorCode::kInvalidHandle, "pipeline"));
  EXPECT_TRUE(other.end_pass().ok());
}

// Creating resources while a pass is open is allowed (only destroy and
// update_buffer are refused), so draws recorded before must survive the
// device's resource tables growing. Run in a child process: the failure this
// guards against is a use after free that can crash the whole binary.
[[noreturn]] void draw_while_creating_resources_mid_pass() {
  bool ok = false;
  try {
    Device dev = make_device({.threads = 1});
    const Texture color = must(dev.create_texture({.width = kSize, .height = kSize}));
    const Buffer vb = must(dev.create_buffer({std::as_bytes(std::span(kTriangle))}));
    const Pipeline first = must(dev.create_pipeline(ClipColor_program(), {}));
    const TestUniforms u{};
    DrawDesc d;
    d.vertex_buffers[0] = {vb, 0};
    d.count = 3;
    d.uniforms = as_bytes(u);
    PassDesc p;
    p.color[0] = {.texture = color};
    ok = dev.begin_pass(p).ok() && dev.draw(first, d).ok();
    for (int i = 0; i < 16; ++i) {
      (void)must(dev.create_pipeline(ClipColor_program(), {}));
      (void)must(dev.create_texture({.width = 4, .height = 4}));
      (void)must(dev.create_buffer({std::as_bytes(std::span(kTriangle))}));
    }
    ok = ok && dev.end_pass().ok();
    std::vector<std::byte> px(size_t(kSize) * kSize * 4);
    ok = ok && dev.read_texture(color, px).ok();
    ok = ok && rgba8_at(px, kSize, 32, 32) == kRed && rgba8_at(px, kSize, 0, 0) == 0xFF000000u;
    if (!ok) std::fprintf(stderr, "the draw recorded before the new resources did not render\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
  std::exit(ok ? 0 : 1);
}

TEST(ResourceLifetime, CreatingResourcesInsideAPassKeepsRecordedDrawsValid) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(draw_while_creating_resources_mid_pass(), ::testing::ExitedWithCode(0), "");
}

TEST_F(Calls, CallsOutOfOrderAreInvalidState) {
  EXPECT_TRUE(fails_with(dev().draw(pipe_, draw_desc()), ErrorCode::kInvalidState, "no pass"));
  EXPECT_TRUE(fails_with(dev().end_pass(), ErrorCode::kInvalidState, "no pass"));
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  EXPECT_TRUE(fails_with(dev().begin_pass(pass()), ErrorCode::kInvalidState, "already"));
  // Resources in use by the open pass stay put.
  EXPECT_TRUE(fails_with(dev().destroy(vb_), ErrorCode::kInvalidState, "inside a pass"));
  EXPECT_TRUE(fails_with(dev().destroy(color_), ErrorCode::kInvalidState, "inside a pass"));
  EXPECT_TRUE(fails_with(dev().destroy(pipe_), ErrorCode::kInvalidState, "inside a pass"));
  const std::byte four[4] = {};
  EXPECT_TRUE(fails_with(dev().update_buffer(vb_, 0, four), ErrorCode::kInvalidState, "inside a pass"));
  // The first pass is still open and works.
  EXPECT_TRUE(dev().draw(pipe_, draw_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  EXPECT_TRUE(fails_with(dev().end_pass(), ErrorCode::kInvalidState, "no pass"));
  // A pass that failed to begin is not open.
  PassDesc bad = pass();
  bad.color_count = 0;
  EXPECT_FALSE(dev().begin_pass(bad).ok());
  EXPECT_TRUE(fails_with(dev().draw(pipe_, draw_desc()), ErrorCode::kInvalidState, "no pass"));
}

TEST_F(Calls, AttachmentsOfDifferentSizesAreRejected) {
  const Texture small_depth =
      must(dev().create_texture({.width = 32, .height = 64, .format = Format::kD32_FLOAT}));
  const Texture small_color = must(dev().create_texture({.width = 64, .height = 32}));
  PassDesc p = pass();
  p.depth.texture = small_depth;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidSize, "differ in size"));
  p = pass();
  p.color_count = 2;
  p.color[1] = {.texture = small_color};
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidSize, "differ in size"));
}

TEST_F(Calls, AttachmentFormatsMustFitTheirRole) {
  PassDesc p = pass();
  p.color[0].texture = depth_;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "colour attachment 0 has format"));
  const Texture d24 =
      must(dev().create_texture({.width = kSize, .height = kSize, .format = Format::kD24_UNORM_S8_UINT}));
  p.color[0].texture = d24;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "D24_UNORM_S8_UINT"));
  p = pass();
  p.depth.texture = color_;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "depth attachment has format"));
}

TEST_F(Calls, PassWithoutAttachmentsIsRejected) {
  PassDesc p;
  p.color_count = 0;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "at least one attachment"));
  p.color_count = 9;
  EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "colour attachments"));
  // One colour attachment declared but none given.
  EXPECT_TRUE(fails_with(dev().begin_pass(PassDesc{}), ErrorCode::kInvalidHandle, "colour attachment 0"));
}

TEST_F(Calls, DepthOnlyPassWorks) {
  PassDesc p;
  p.color_count = 0;
  p.depth = {.texture = depth_, .clear = true, .clear_depth = 1.0f};
  ASSERT_TRUE(dev().begin_pass(p).ok());
  PipelineDesc pd;
  pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  const Pipeline pipe = must(dev().create_pipeline(ClipColor_program(), pd));
  EXPECT_TRUE(dev().draw(pipe, draw_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  std::vector<float> depth(size_t(kSize) * kSize);
  ASSERT_TRUE(dev().read_texture(depth_, std::as_writable_bytes(std::span(depth))).ok());
  EXPECT_EQ(depth[size_t(32) * kSize + 32], 0.5f);  // z = 0 -> depth 0.5
  EXPECT_EQ(depth[0], 1.0f);
}

TEST_F(Calls, BadClearDepthIsRejected) {
  for (float d : {kNaN, -0.5f, 2.0f, kInf}) {
    PassDesc p = pass();
    p.depth = {.texture = depth_, .clear = true, .clear_depth = d};
    EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "clear depth"));
  }
}

TEST_F(Calls, BadViewportsAreRejected) {
  const Viewport bad[] = {
      {.x = kNaN, .y = 0, .width = 64, .height = 64},
      {.x = 0, .y = 0, .width = kNaN, .height = 64},
      {.x = 0, .y = 0, .width = 64, .height = kNaN},
      {.x = 0, .y = 0, .width = 0, .height = 64},   // zero width, height given
      {.x = 0, .y = 0, .width = 64, .height = 0},
      {.x = 0, .y = 0, .width = -64, .height = 64},
      {.x = 0, .y = 0, .width = 64, .height = -1},
      {.x = 0, .y = 0, .width = 1e9f, .height = 64},
      {.x = 0, .y = 0, .width = 64, .height = 1e9f},
      {.x = 1e9f, .y = 0, .width = 64, .height = 64},
      {.x = 0, .y = -1e9f, .width = 64, .height = 64},
      {.x = 0, .y = 0, .width = kInf, .height = 64},
  };
  for (const Viewport& vp : bad) {
    SCOPED_TRACE("viewport " + std::to_string(vp.x) + ", " + std::to_string(vp.y) + ", " +
                 std::to_string(vp.width) + " x " + std::to_string(vp.height));
    PassDesc p = pass();
    p.viewport = vp;
    EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "viewport"));
  }
  const Viewport bad_depth[] = {
      {.min_depth = -1, .max_depth = 1},
      {.min_depth = 0, .max_depth = 2},
      {.min_depth = kNaN, .max_depth = 1},
  };
  for (const Viewport& vp : bad_depth) {
    PassDesc p = pass();
    p.viewport = vp;
    EXPECT_TRUE(fails_with(dev().begin_pass(p), ErrorCode::kInvalidArgument, "depth range"));
  }
  // A viewport hanging off the target is fine.
  PassDesc p = pass();
  p.viewport = {.x = -100, .y = 30, .width = 200, .height = 300};
  ASSERT_TRUE(dev().begin_pass(p).ok());
  EXPECT_TRUE(dev().draw(pipe_, draw_desc()).ok());
  EXPECT_TRUE(dev().end_pass().ok());
}

TEST_F(Calls, BadPipelineDescsAreRejected) {
  const Program prog = ClipColor_program();
  PipelineDesc pd;
  pd.clip_plane_count = 9;
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "clip planes"));
  pd = {};
  pd.clip_plane_count = 8;
  EXPECT_TRUE(dev().create_pipeline(prog, pd).ok());

  pd = {};
  pd.attribute_count = 1;  // ClipColor has two attributes
  pd.bindings[0].stride = 32;
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "2 attributes"));
  pd.attribute_count = 17;
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "attributes"));

  pd = {};
  pd.attribute_count = 2;
  pd.bindings[0].stride = 32;
  pd.attributes[0] = {.binding = 0, .format = VertexFormat::kFloat32x4, .offset = 0};
  pd.attributes[1] = {.binding = 9, .format = VertexFormat::kFloat32x4, .offset = 16};
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "binding 9"));
  pd.attributes[1] = {.binding = 0, .format = VertexFormat(42), .offset = 16};
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "format"));

  for (float size : {0.0f, kNaN, -1.0f, kInf, 2000.0f}) {
    SCOPED_TRACE("point size " + std::to_string(size));
    pd = {};
    pd.point_size = size;
    EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "point size"));
  }

  pd = {};
  pd.topology = Topology(42);
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "enum"));
  pd = {};
  pd.depth.compare = Compare(9);
  EXPECT_TRUE(fails_with(dev().create_pipeline(prog, pd), ErrorCode::kInvalidArgument, "enum"));
  EXPECT_TRUE(fails_with(dev().create_pipeline(Program{}, {}), ErrorCode::kInvalidArgument, "program"));
}

TEST_F(Calls, ReadTextureNeedsTheExactSize) {
  const size_t need = size_t(kSize) * kSize * 4;
  for (size_t n : {size_t(0), need - 1, need + 1, need / 2}) {
    std::vector<std::byte> out(n);
    EXPECT_TRUE(fails_with(dev().read_texture(color_, out), ErrorCode::kInvalidSize,
                           "needs " + std::to_string(need) + " bytes"));
  }
  std::vector<std::byte> out(need);
  EXPECT_TRUE(dev().read_texture(color_, out).ok());
}

TEST_F(Calls, ReadImageOfDepthTextureIsRejected) {
  EXPECT_TRUE(fails_with(dev().read_image(depth_), ErrorCode::kInvalidArgument, "D32_FLOAT"));
  const Texture d24 =
      must(dev().create_texture({.width = 8, .height = 8, .format = Format::kD24_UNORM_S8_UINT}));
  EXPECT_TRUE(fails_with(dev().read_image(d24), ErrorCode::kInvalidArgument, "read_texture"));
  EXPECT_TRUE(dev().read_image(color_).ok());
}

TEST_F(Calls, EmptyDrawsAreAcceptedAndDrawNothing) {
  ASSERT_TRUE(dev().begin_pass(pass()).ok());
  DrawDesc d = draw_desc();
  d.count = 0;
  EXPECT_TRUE(dev().draw(pipe_, d).ok());
  d = draw_desc();
  d.instance_count = 0;
  EXPECT_TRUE(dev().draw(pipe_, d).ok());
  d = draw_desc();
  d.count = 2;  // not even one triangle
  EXPECT_TRUE(dev().draw(pipe_, d).ok());
  EXPECT_TRUE(dev().end_pass().ok());
  std::vector<std::byte> px(size_t(kSize) * kSize * 4);
  ASSERT_TRUE(dev().read_texture(color_, px).ok());
  EXPECT_EQ(count_pixels(px, 0xFF000000u), size_t(kSize) * kSize);  // cleared to (0, 0, 0, 1)
}

}  // namespace
}  // namespace tessera::test
