// The depth test through the Device (fragment kernel, src/raster hierarchical
// depth, src/output tiles): all eight compare functions on D32_FLOAT and
// D24_UNORM_S8_UINT against a scalar model of which colour wins and what
// depth is stored, write masks, clears and loads, early test with late write
// (discard), late test (shader-written depth), hierarchical rejection and its
// statistics, and per-sample results where edges cross 4 x 4 blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 64;
constexpr uint32_t kD24Max = 0xFFFFFF;

template <class T>
T must(Result<T> r) {
  if (!r.ok()) throw std::runtime_error("unexpected error: " + r.error().message);
  return std::move(r).value();
}

Device make_device() { return must(Device::create({.threads = 2})); }

const char* compare_name(Compare c) {
  static const char* const names[] = {"Never",   "Less",     "Equal",        "LessEqual",
                                      "Greater", "NotEqual", "GreaterEqual", "Always"};
  return names[size_t(c)];
}

const Compare kAllCompares[] = {Compare::kNever,   Compare::kLess,     Compare::kEqual,
                                Compare::kLessEqual, Compare::kGreater, Compare::kNotEqual,
                                Compare::kGreaterEqual, Compare::kAlways};

// `fragment OP stored`, written from the enum's documented meaning.
template <class T>
bool passes(Compare c, T fragment, T stored) {
  switch (c) {
    case Compare::kNever: return false;
    case Compare::kLess: return fragment < stored;
    case Compare::kEqual: return fragment == stored;
    case Compare::kLessEqual: return fragment <= stored;
    case Compare::kGreater: return fragment > stored;
    case Compare::kNotEqual: return fragment != stored;
    case Compare::kGreaterEqual: return fragment >= stored;
    case Compare::kAlways: return true;
  }
  return false;
}

// A window depth in [0, 1] as D24 stores it: round(d * (2^24 - 1)).
uint32_t to_d24(double d) { return uint32_t(std::llround(d * kD24Max)); }

uint32_t pack(Vec4f c) {
  auto u8 = [](float v) { return uint32_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return u8(c.x) | u8(c.y) << 8 | u8(c.z) << 16 | u8(c.w) << 24;
}

// ---- Drawing axis-aligned quads at a constant depth ------------------------------------

struct Quad {
  float x0, y0, x1, y1;  // window pixels
  double depth;          // window depth, a dyadic value so that it is exact in float
  Vec4f color;
  bool covers(uint32_t x, uint32_t y) const {
    const double cx = x + 0.5, cy = y + 0.5;
    return cx >= x0 && cx < x1 && cy >= y0 && cy < y1;
  }
};

void push(std::vector<float>& v, float x, float y, double depth, Vec4f c) {
  // window_to_clip passes z through; window depth = z * 0.5 + 0.5.
  v.insert(v.end(), {x, y, float(2 * depth - 1), 1.0f, c.x, c.y, c.z, c.w});
}

std::vector<float> quad_vertices(const Quad& q) {
  std::vector<float> v;
  const float c[4][2] = {{q.x0, q.y0}, {q.x1, q.y0}, {q.x1, q.y1}, {q.x0, q.y1}};
  for (int i : {0, 1, 2, 0, 2, 3}) push(v, c[i][0], c[i][1], q.depth, q.color);
  return v;
}

DrawSpec quad_draw(const Quad& q, DepthState ds, Program program = ClipColor_program()) {
  DrawSpec d;
  d.program = program;
  d.pipeline.depth = ds;
  d.vertices = quad_vertices(q);
  d.uniforms.mvp = window_to_clip(kSize, kSize);
  return d;
}

// Pixels of a depth target as read_texture returns them: a float per pixel
// for D32, depth << 8 | stencil for D24S8.
struct DepthReader {
  Format format;
  const std::vector<std::byte>* bytes;
  uint32_t width;
  uint32_t raw(uint32_t x, uint32_t y) const {
    uint32_t v;
    std::memcpy(&v, bytes->data() + (size_t(y) * width + x) * 4, 4);
    return v;
  }
  float d32(uint32_t x, uint32_t y) const {
    float f;
    std::memcpy(&f, bytes->data() + (size_t(y) * width + x) * 4, 4);
    return f;
  }
};

// Stored depth equals `want`: exactly for D32 (all depths here are exact
// floats); for D24 within one unit of round(want * (2^24 - 1)), since Vulkan
// lets a conversion to fixed point pick either neighbour, with the stencil
// byte untouched.
::testing::AssertionResult depth_is(const DepthReader& r, uint32_t x, uint32_t y, double want,
                                    uint8_t stencil = 0) {
  if (r.format == Format::kD32_FLOAT) {
    const float got = r.d32(x, y);
    if (got == float(want)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "depth at (" << x << ", " << y << ") is " << got << ", expected "
                                         << want;
  }
  const uint32_t v = r.raw(x, y);
  const uint32_t d = v >> 8, expect = to_d24(want);
  if ((v & 0xFF) != stencil)
    return ::testing::AssertionFailure() << "stencil at (" << x << ", " << y << ") is " << (v & 0xFF)
                                         << ", expected " << int(stencil);
  if (d + 1 < expect || d > expect + 1) {
    char text[96];
    std::snprintf(text, sizeof text, "D24 depth at (%u, %u) is %u (read back 0x%08X), expected %u +- 1", x, y,
                  d, v, expect);
    return ::testing::AssertionFailure() << text;
  }
  return ::testing::AssertionSuccess();
}

// What a GPU leaves after drawing `quads` in order over a cleared target:
// per pixel, the colour that won and the stored depth. Comparisons happen at
// the target's precision (24-bit values for D24).
struct Expected {
  std::vector<uint32_t> color;
  std::vector<double> depth;
};

Expected model(Format format, double clear_depth, const std::vector<Quad>& quads, DepthState ds) {
  Expected e;
  e.color.assign(size_t(kSize) * kSize, 0);
  e.depth.assign(size_t(kSize) * kSize, clear_depth);
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const size_t i = size_t(y) * kSize + x;
      for (const Quad& q : quads) {
        if (!q.covers(x, y)) continue;
        if (ds.test) {
          const bool pass = format == Format::kD24_UNORM_S8_UINT
                                ? passes(ds.compare, to_d24(q.depth), to_d24(e.depth[i]))
                                : passes(ds.compare, float(q.depth), float(e.depth[i]));
          if (!pass) continue;
          if (ds.write) e.depth[i] = q.depth;
        }
        e.color[i] = pack(q.color);
      }
    }
  }
  return e;
}

// Compares a render with the model; reports the first few differences.
::testing::AssertionResult matches_model(const Rendered& r, Format format, const Expected& e) {
  if (r.color.size() != 1 || r.depth.size() != size_t(kSize) * kSize * 4)
    return ::testing::AssertionFailure() << "render failed";
  const DepthReader depth{format, &r.depth, kSize};
  size_t bad = 0;
  std::string text;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const size_t i = size_t(y) * kSize + x;
      const uint32_t got = rgba8_at(r.color[0], kSize, x, y);
      std::string why;
      if (got != e.color[i]) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "colour at (%u, %u) is 0x%08X, expected 0x%08X", x, y, got, e.color[i]);
        why = buf;
      } else if (auto d = depth_is(depth, x, y, e.depth[i]); !d) {
        why = d.message();
      }
      if (why.empty()) continue;
      if (bad++ < 6) text += why + "; ";
    }
  }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text << bad << " pixels wrong";
}

const Format kDepthFormats[] = {Format::kD32_FLOAT, Format::kD24_UNORM_S8_UINT};
const Vec4f kRedF{1, 0, 0, 1}, kGreenF{0, 1, 0, 1}, kBlueF{0, 0, 1, 1};

// ---- Compare functions ------------------------------------------------------------------

TEST(DepthCompare, AllFunctionsBothFormatsMatchTheModel) {
  Device dev = make_device();
  // A first, then B overlapping it in the middle; clear depth 0.5. The
  // pairs put B behind, in front of, level with A, A behind the clear
  // value, and both on it.
  const double clear = 0.5;
  const double pairs[][2] = {{0.25, 0.375}, {0.375, 0.25}, {0.375, 0.375}, {0.625, 0.25}, {0.5, 0.5}};
  for (Format format : kDepthFormats) {
    for (Compare cmp : kAllCompares) {
      for (const auto& pair : pairs) {
        SCOPED_TRACE(std::string(to_string(format)) + " " + compare_name(cmp) + " A at " +
                     std::to_string(pair[0]) + ", B at " + std::to_string(pair[1]));
        const std::vector<Quad> quads = {{8, 8, 40, 40, pair[0], kRedF}, {24, 24, 56, 56, pair[1], kGreenF}};
        const DepthState ds{.test = true, .write = true, .compare = cmp};
        const DrawSpec draws[] = {quad_draw(quads[0], ds), quad_draw(quads[1], ds)};
        const Rendered r = render(dev, {.depth = format, .clear_depth = float(clear)}, draws);
        EXPECT_TRUE(matches_model(r, format, model(format, clear, quads, ds)));
      }
    }
  }
}

TEST(DepthCompare, ModelIsNotTrivial) {
  // The model itself tells the functions apart on these quads: Less and
  // Greater leave different images when B is in front.
  const std::vector<Quad> quads = {{8, 8, 40, 40, 0.375, kRedF}, {24, 24, 56, 56, 0.25, kGreenF}};
  const Expected less = model(Format::kD32_FLOAT, 0.5, quads, {.test = true, .compare = Compare::kLess});
  const Expected greater = model(Format::kD32_FLOAT, 0.5, quads, {.test = true, .compare = Compare::kGreater});
  EXPECT_NE(less.color, greater.color);
  EXPECT_EQ(less.color[size_t(30) * kSize + 30], pack(kGreenF));
}

TEST(DepthCompare, D24TreatsDepthsCloserThanOneUnitAsEqual) {
  // 0.5 and 0.5 + 2^-24 are different floats but the same 24-bit depth:
  // Equal passes and Less fails on D24, the opposite of D32.
  Device dev = make_device();
  const double close = 0.5 + std::ldexp(1.0, -24);
  ASSERT_EQ(to_d24(close), to_d24(0.5));
  for (Format format : kDepthFormats) {
    for (Compare cmp : {Compare::kEqual, Compare::kGreater}) {
      SCOPED_TRACE(std::string(to_string(format)) + " " + compare_name(cmp));
      const std::vector<Quad> quads = {{0, 0, 64, 64, close, kRedF}};
      const DepthState ds{.test = true, .write = true, .compare = cmp};
      const DrawSpec draws[] = {quad_draw(quads[0], ds)};
      const Rendered r = render(dev, {.depth = format, .clear_depth = 0.5f}, draws);
      ASSERT_EQ(r.color.size(), 1u);
      const bool d24 = format == Format::kD24_UNORM_S8_UINT;
      const bool visible = cmp == Compare::kEqual ? d24 : !d24;
      EXPECT_EQ(rgba8_at(r.color[0], kSize, 10, 10), visible ? pack(kRedF) : 0u);
      EXPECT_TRUE(matches_model(r, format, model(format, 0.5, quads, ds)));
    }
  }
}

// ---- Write mask, test off, clears and loads ---------------------------------------------

TEST(DepthState, WriteMaskOffKeepsTheStoredDepth) {
  Device dev = make_device();
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    // Both quads pass against the untouched clear value, so B (behind A)
    // still covers A where they overlap.
    const std::vector<Quad> quads = {{8, 8, 40, 40, 0.25, kRedF}, {24, 24, 56, 56, 0.375, kGreenF}};
    const DepthState ds{.test = true, .write = false, .compare = Compare::kLess};
    const DrawSpec draws[] = {quad_draw(quads[0], ds), quad_draw(quads[1], ds)};
    const Rendered r = render(dev, {.depth = format, .clear_depth = 0.5f}, draws);
    const Expected e = model(format, 0.5, quads, ds);
    EXPECT_EQ(e.color[size_t(30) * kSize + 30], pack(kGreenF));
    EXPECT_TRUE(matches_model(r, format, e));
  }
}

TEST(DepthState, TestOffWritesNoDepth) {
  Device dev = make_device();
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    // write = true is ignored without the test, as in Vulkan; draw order wins.
    const std::vector<Quad> quads = {{8, 8, 40, 40, 0.375, kRedF}, {24, 24, 56, 56, 0.625, kGreenF}};
    const DepthState ds{.test = false, .write = true, .compare = Compare::kLess};
    const DrawSpec draws[] = {quad_draw(quads[0], ds), quad_draw(quads[1], ds)};
    const Rendered r = render(dev, {.depth = format, .clear_depth = 0.5f}, draws);
    EXPECT_TRUE(matches_model(r, format, model(format, 0.5, quads, ds)));
  }
}

// Clears a depth target to `clear` (and the stencil to `stencil`) in a pass
// that also draws `quads` with `ds`; returns what read_texture gives.
std::vector<std::byte> clear_and_draw(Device& dev, Texture color, Texture depth, float clear, uint8_t stencil,
                                      bool do_clear, const std::vector<Quad>& quads, DepthState ds) {
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 0}};
  pass.depth = {.texture = depth, .clear = do_clear, .clear_depth = clear, .clear_stencil = stencil};
  std::vector<std::byte> out(size_t(kSize) * kSize * 4);
  if (Status s = dev.begin_pass(pass); !s) {
    ADD_FAILURE() << s.error().message;
    return out;
  }
  std::vector<Buffer> buffers;
  std::optional<Pipeline> pipe;
  if (!quads.empty()) {
    PipelineDesc pd;
    pd.depth = ds;
    auto p = dev.create_pipeline(ClipColor_program(), pd);
    if (!p) {
      ADD_FAILURE() << p.error().message;
    } else {
      pipe = *p;
    }
  }
  const TestUniforms u{.mvp = window_to_clip(kSize, kSize)};
  for (const Quad& q : quads) {
    if (!pipe) break;
    const std::vector<float> v = quad_vertices(q);
    auto b = dev.create_buffer({std::as_bytes(std::span(v))});
    if (!b) continue;
    buffers.push_back(*b);
    DrawDesc d;
    d.vertex_buffers[0] = {*b, 0};
    d.count = 6;
    d.uniforms = as_bytes(u);
    EXPECT_TRUE(dev.draw(*pipe, d).ok());
  }
  EXPECT_TRUE(dev.end_pass().ok());
  EXPECT_TRUE(dev.read_texture(depth, out).ok());
  for (Buffer b : buffers) (void)dev.destroy(b);
  if (pipe) (void)dev.destroy(*pipe);
  return out;
}

TEST(DepthState, ClearValuesAreStored) {
  Device dev = make_device();
  const Texture color = must(dev.create_texture({.width = kSize, .height = kSize}));
  for (Format format : kDepthFormats) {
    const Texture depth = must(dev.create_texture({.width = kSize, .height = kSize, .format = format}));
    for (float clear : {0.0f, 0.3f, 0.5f, 0.75f, 1.0f}) {
      SCOPED_TRACE(std::string(to_string(format)) + " cleared to " + std::to_string(clear));
      const uint8_t stencil = 0x5A;
      const std::vector<std::byte> out = clear_and_draw(dev, color, depth, clear, stencil, true, {}, {});
      const DepthReader r{format, &out, kSize};
      for (auto [x, y] : {std::pair{0u, 0u}, std::pair{63u, 63u}, std::pair{17u, 40u}})
        EXPECT_TRUE(depth_is(r, x, y, clear, format == Format::kD24_UNORM_S8_UINT ? stencil : 0));
    }
    (void)dev.destroy(depth);
  }
}

TEST(DepthState, DepthOneIsStoredAsTheLargestValue) {
  // A fragment at the far plane (depth 1) over a target cleared to 0.5
  // must read back as 1.0, for D24 as 0xFFFFFF.
  Device dev = make_device();
  const Texture color = must(dev.create_texture({.width = kSize, .height = kSize}));
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const Texture depth = must(dev.create_texture({.width = kSize, .height = kSize, .format = format}));
    const std::vector<std::byte> out =
        clear_and_draw(dev, color, depth, 0.5f, 0, true, {{0, 0, 64, 64, 1.0, kRedF}},
                       {.test = true, .write = true, .compare = Compare::kAlways});
    const DepthReader r{format, &out, kSize};
    EXPECT_TRUE(depth_is(r, 5, 5, 1.0));
    if (format == Format::kD24_UNORM_S8_UINT) {
      EXPECT_EQ(r.raw(5, 5) >> 8, kD24Max);
    }
    (void)dev.destroy(depth);
  }
}

TEST(DepthState, PassWithoutClearLoadsThePreviousDepth) {
  Device dev = make_device();
  const Texture color = must(dev.create_texture({.width = kSize, .height = kSize}));
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const Texture depth = must(dev.create_texture({.width = kSize, .height = kSize, .format = format}));
    const DepthState less{.test = true, .write = true, .compare = Compare::kLess};
    (void)clear_and_draw(dev, color, depth, 0.25f, 0, true, {}, {});
    // Left half behind the loaded 0.25 (rejected), right half in front.
    const std::vector<std::byte> out = clear_and_draw(
        dev, color, depth, 1.0f, 0, false, {{0, 0, 32, 64, 0.375, kRedF}, {32, 0, 64, 64, 0.125, kRedF}}, less);
    const DepthReader r{format, &out, kSize};
    EXPECT_TRUE(depth_is(r, 10, 10, 0.25));
    EXPECT_TRUE(depth_is(r, 50, 10, 0.125));
    std::vector<std::byte> px(size_t(kSize) * kSize * 4);
    ASSERT_TRUE(dev.read_texture(color, px).ok());
    EXPECT_EQ(rgba8_at(px, kSize, 10, 10), 0u);
    EXPECT_EQ(rgba8_at(px, kSize, 50, 10), pack(kRedF));
    (void)dev.destroy(depth);
  }
}

// ---- Early test with late write, late test ------------------------------------------------

// A checkerboard of `cell`-pixel squares in front (depth 0.25) drawn with the
// Discard shader: red squares (colour.x = 1) are kept, blue ones
// (colour.x = 0 < params.x = 0.5) discarded. Then a green full-screen quad
// behind (0.75) with Less: it must show, and set depth, exactly where the
// front squares were discarded.
void expect_discard_writes_no_depth(Format format, float cell) {
  Device dev = make_device();
  const DepthState less{.test = true, .write = true, .compare = Compare::kLess};
  std::vector<Quad> front;
  for (float y = 0; y < kSize; y += cell)
    for (float x = 0; x < kSize; x += cell) {
      const bool keep = (int(x / cell) + int(y / cell)) % 2 == 0;
      front.push_back({x, y, std::min(x + cell, float(kSize)), std::min(y + cell, float(kSize)), 0.25,
                       keep ? kRedF : kBlueF});
    }
  DrawSpec discard;
  discard.program = Discard_program();
  discard.pipeline.depth = less;
  for (const Quad& q : front) {
    const std::vector<float> v = quad_vertices(q);
    discard.vertices.insert(discard.vertices.end(), v.begin(), v.end());
  }
  discard.uniforms.mvp = window_to_clip(kSize, kSize);
  discard.uniforms.params = {0.5f, 0, 0, 0};
  const Quad back{0, 0, 64, 64, 0.75, kGreenF};
  const DrawSpec draws[] = {discard, quad_draw(back, less)};
  const Rendered r = render(dev, {.depth = format}, draws);

  std::vector<Quad> kept = {};
  for (const Quad& q : front)
    if (q.color.x == 1) kept.push_back(q);
  kept.push_back(back);
  EXPECT_TRUE(matches_model(r, format, model(format, 1.0, kept, less)));
}

TEST(DepthLateWrite, DiscardedFragmentsWriteNoDepthBlockAligned) {
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    expect_discard_writes_no_depth(format, 8);
  }
}

TEST(DepthLateWrite, DiscardedFragmentsWriteNoDepthAcrossBlocks) {
  // 6 and 3 pixel squares split 4 x 4 blocks and 2 x 2 quads.
  for (Format format : kDepthFormats) {
    for (float cell : {6.0f, 3.0f}) {
      SCOPED_TRACE(std::string(to_string(format)) + ", squares of " + std::to_string(cell));
      expect_discard_writes_no_depth(format, cell);
    }
  }
}

TEST(DepthLateTest, ShaderWrittenDepthDecides) {
  Device dev = make_device();
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const DepthState less{.test = true, .write = true, .compare = Compare::kLess};
    // Background at 0.5. Left: interpolated depth 0.05 (in front) but the
    // shader writes 0.75 (behind): hidden. Right: interpolated 0.95 (behind)
    // but written 0.25 (in front): shown, and 0.25 stored.
    const Quad back{0, 0, 64, 64, 0.5, kGreenF};
    const Quad left{0, 0, 32, 64, 0.05, Vec4f{1, 0, 0, 0.75f}};
    const Quad right{32, 0, 64, 64, 0.95, Vec4f{0, 0, 1, 0.25f}};
    const DrawSpec draws[] = {quad_draw(back, less), quad_draw(left, less, DepthOut_program()),
                              quad_draw(right, less, DepthOut_program())};
    const Rendered r = render(dev, {.depth = format}, draws);
    // The model with the written depths in place of the interpolated ones.
    Quad left_written = left, right_written = right;
    left_written.depth = 0.75;
    right_written.depth = 0.25;
    EXPECT_TRUE(matches_model(r, format, model(format, 1.0, {back, left_written, right_written}, less)));
  }
}

TEST(DepthLateTest, ShaderWrittenDepthGradient) {
  Device dev = make_device();
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const DepthState less{.test = true, .write = true, .compare = Compare::kLess};
    // Interpolated depth 0.95 everywhere (behind the 0.5 background); the
    // written depth is colour.w, 0 at the left edge to 1 at the right, i.e.
    // (x + 0.5) / 64 at pixel x: in front for x <= 31.
    DrawSpec grad;
    grad.program = DepthOut_program();
    grad.pipeline.depth = less;
    grad.uniforms.mvp = window_to_clip(kSize, kSize);
    const float c[4][3] = {{0, 0, 0}, {64, 0, 1}, {64, 64, 1}, {0, 64, 0}};
    for (int i : {0, 1, 2, 0, 2, 3}) push(grad.vertices, c[i][0], c[i][1], 0.95, Vec4f{0, 0, 1, c[i][2]});
    const DrawSpec draws[] = {quad_draw({0, 0, 64, 64, 0.5, kGreenF}, less), grad};
    const Rendered r = render(dev, {.depth = format}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    const DepthReader depth{format, &r.depth, kSize};
    for (uint32_t y = 0; y < kSize; y += 7) {
      for (uint32_t x = 0; x < kSize; ++x) {
        const double written = (x + 0.5) / 64;
        const bool front = written < 0.5;
        const uint32_t want = front ? pack(Vec4f{0, 0, 1, float(written)}) : pack(kGreenF);
        ASSERT_EQ(rgba8_at(r.color[0], kSize, x, y), want) << "at (" << x << ", " << y << ")";
        ASSERT_TRUE(depth_is(depth, x, y, front ? written : 0.5));
      }
    }
  }
}

// ---- Hierarchical depth ---------------------------------------------------------------------

// 16 full-screen layers at depths 1/32 .. 16/32 on a target whose size leaves
// partial tiles and blocks; layer i has red (i + 1) / 16.
struct Layers {
  static constexpr uint32_t kW = 100, kH = 76, kCount = 16;
  static Vec4f color(int i) { return Vec4f{float(i + 1) / 16, 0, 0, 1}; }
  static double depth(int i) { return double(i + 1) / 32; }
  static Rendered draw(Device& dev, Format format, bool front_to_back) {
    std::vector<DrawSpec> draws;
    for (int k = 0; k < int(kCount); ++k) {
      const int i = front_to_back ? k : int(kCount) - 1 - k;
      DrawSpec d;
      d.program = ClipColor_program();
      d.pipeline.depth = {.test = true, .write = true, .compare = Compare::kLess};
      const float c[4][2] = {{0, 0}, {float(kW), 0}, {float(kW), float(kH)}, {0, float(kH)}};
      for (int v : {0, 1, 2, 0, 2, 3}) push(d.vertices, c[v][0], c[v][1], depth(i), color(i));
      d.uniforms.mvp = window_to_clip(kW, kH);
      draws.push_back(std::move(d));
    }
    return render(dev, {.width = kW, .height = kH, .depth = format}, draws);
  }
};

void expect_nearest_layer_everywhere(const Rendered& r, Format format) {
  ASSERT_EQ(r.color.size(), 1u);
  const DepthReader depth{format, &r.depth, Layers::kW};
  for (uint32_t y = 0; y < Layers::kH; ++y) {
    for (uint32_t x = 0; x < Layers::kW; ++x) {
      ASSERT_EQ(rgba8_at(r.color[0], Layers::kW, x, y), pack(Layers::color(0))) << "at (" << x << ", " << y << ")";
      ASSERT_TRUE(depth_is(depth, x, y, Layers::depth(0)));
    }
  }
}

TEST(DepthHierarchical, FrontToBackShadesOnlyTheNearestLayer) {
  Device dev = make_device();
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const Rendered r = Layers::draw(dev, format, true);
    expect_nearest_layer_everywhere(r, format);
    const uint64_t pixels = uint64_t(Layers::kW) * Layers::kH;
    // Every hidden sample is rejected before shading, once.
    EXPECT_EQ(r.stats.fragments_shaded, pixels);
    EXPECT_EQ(r.stats.fragments_depth_rejected, (Layers::kCount - 1) * pixels);
    EXPECT_EQ(r.stats.pixels_written, pixels);
  }
}

TEST(DepthHierarchical, BackToFrontShadesEveryLayer) {
  Device dev = make_device();
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const Rendered r = Layers::draw(dev, format, false);
    expect_nearest_layer_everywhere(r, format);
    const uint64_t pixels = uint64_t(Layers::kW) * Layers::kH;
    EXPECT_EQ(r.stats.fragments_shaded, Layers::kCount * pixels);
    EXPECT_EQ(r.stats.fragments_depth_rejected, 0u);
    EXPECT_EQ(r.stats.pixels_written, Layers::kCount * pixels);
  }
}

// ---- Per-sample results where edges cross blocks --------------------------------------------

RefVertex ref_vertex(double x, double y, double z) {
  RefVertex v;
  v.x = x, v.y = y, v.z = z;
  return v;
}

struct EdgeCase {
  Compare compare;
  float clear;
  double occluder_depth;
};

// An occluder whose edges cut through 4 x 4 blocks, then a triangle whose
// edges cut other blocks. Each sample must follow its own depth: the
// triangle shows exactly where the reference covers it and (for a triangle
// behind) the occluder does not, and every hidden sample counts once.
TEST(DepthBlockEdges, TriangleBehindPartlyOccludedBlocks) {
  Device dev = make_device();
  const Quad occluder{5.25f, 3.5f, 37.75f, 50.25f, 0, kRedF};
  const RefTriangle tri{{ref_vertex(2.5, 60.25, 0.5), ref_vertex(61.75, 45.5, 0.5), ref_vertex(30.25, 1.75, 0.5)}};
  // Less towards 0 and its reversed-depth mirror Greater towards 1, which
  // use the block bounds the other way round.
  // Clear values short of 1 and 0 keep this test off the D24 handling of
  // depth 1 (DepthOneIsStoredAsTheLargestValue).
  const EdgeCase cases[] = {{Compare::kLess, 0.875f, 0.25}, {Compare::kGreater, 0.125f, 0.75}};
  for (Format format : kDepthFormats) {
    for (const EdgeCase& ec : cases) {
      SCOPED_TRACE(std::string(to_string(format)) + " " + compare_name(ec.compare));
      const DepthState ds{.test = true, .write = true, .compare = ec.compare};
      Quad occ = occluder;
      occ.depth = ec.occluder_depth;
      DrawSpec t;
      t.program = ClipColor_program();
      t.pipeline.depth = ds;
      for (const RefVertex& v : tri.v) push(t.vertices, float(v.x), float(v.y), v.z, kGreenF);
      t.uniforms.mvp = window_to_clip(kSize, kSize);
      const DrawSpec draws[] = {quad_draw(occ, ds), t};
      const Rendered r = render(dev, {.depth = format, .clear_depth = ec.clear}, draws);
      ASSERT_EQ(r.color.size(), 1u);
      const DepthReader depth{format, &r.depth, kSize};
      uint64_t hidden = 0, visible = 0, occluded_px = 0;
      for (uint32_t y = 0; y < kSize; ++y) {
        for (uint32_t x = 0; x < kSize; ++x) {
          const bool in_occ = occ.covers(x, y), in_tri = ref_covers(tri, int(x), int(y));
          occluded_px += in_occ;
          hidden += in_occ && in_tri;
          visible += !in_occ && in_tri;
          const uint32_t want = in_occ ? pack(kRedF) : in_tri ? pack(kGreenF) : 0u;
          ASSERT_EQ(rgba8_at(r.color[0], kSize, x, y), want) << "at (" << x << ", " << y << ")";
          const double d = in_occ ? occ.depth : in_tri ? 0.5 : ec.clear;
          ASSERT_TRUE(depth_is(depth, x, y, d));
        }
      }
      ASSERT_GT(hidden, 100u);
      EXPECT_EQ(r.stats.fragments_depth_rejected, hidden);
      EXPECT_EQ(r.stats.fragments_shaded, occluded_px + visible);
      EXPECT_EQ(r.stats.pixels_written, occluded_px + visible);
    }
  }
}

TEST(DepthBlockEdges, SlopedTriangleThroughAnOccluder) {
  // The triangle's depth runs from 0 to 1 across the screen, so it passes
  // through the occluder (0.5): blocks hold samples on both sides, and each
  // must be decided by its own interpolated depth.
  Device dev = make_device();
  const Quad occluder{5.25f, 3.5f, 57.75f, 50.25f, 0.5, kRedF};
  const RefTriangle tri{{ref_vertex(1.25, 62.5, 0.0), ref_vertex(63.5, 40.25, 1.0), ref_vertex(20.75, 0.5, 0.25)}};
  for (Format format : kDepthFormats) {
    SCOPED_TRACE(to_string(format));
    const DepthState ds{.test = true, .write = true, .compare = Compare::kLess};
    DrawSpec t;
    t.program = ClipColor_program();
    t.pipeline.depth = ds;
    for (const RefVertex& v : tri.v) push(t.vertices, float(v.x), float(v.y), v.z, kGreenF);
    t.uniforms.mvp = window_to_clip(kSize, kSize);
    const DrawSpec draws[] = {quad_draw(occluder, ds), t};
    const Rendered r = render(dev, {.depth = format}, draws);
    ASSERT_EQ(r.color.size(), 1u);
    std::vector<double> tri_z(size_t(kSize) * kSize, -1);
    for (const RefFragment& f : ref_rasterize(tri, {}, kSize, kSize)) tri_z[size_t(f.y) * kSize + f.x] = f.z;
    size_t checked_both_sides = 0;
    for (uint32_t y = 0; y < kSize; ++y) {
      for (uint32_t x = 0; x < kSize; ++x) {
        const double z = tri_z[size_t(y) * kSize + x];
        const bool in_occ = occluder.covers(x, y), in_tri = z >= 0;
        // Float plane evaluation is good to ~1e-6; closer calls may go
        // either way (D24 units are 6e-8, so its rounding stays inside too).
        if (in_occ && in_tri && std::fabs(z - 0.5) < 1e-5) continue;
        const bool tri_wins = in_tri && (!in_occ || z < 0.5);
        const uint32_t want = tri_wins ? pack(kGreenF) : in_occ ? pack(kRedF) : 0u;
        ASSERT_EQ(rgba8_at(r.color[0], kSize, x, y), want) << "at (" << x << ", " << y << "), z " << z;
        checked_both_sides += in_occ && in_tri;
      }
    }
    EXPECT_GT(checked_both_sides, 500u);
  }
}

}  // namespace
}  // namespace tessera::test
