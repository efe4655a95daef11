// The stencil test through the Device against a scalar model written from
// types.hpp's definition: every compare function with every op in each of
// the fail, depth-fail and pass slots, two-sided (front and back cells get
// different states), random compare and write masks and references, over
// random stored stencil and depth. Run with the tests early (nothing can
// drop a fragment after shading) and late (an alpha test drops some: those
// change nothing). Also a shadow-volume style count, depth-fail ops on
// fragments hierarchical depth could reject, and the states that must be
// refused.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 16, kCell = 4, kPerRow = kSize / kCell, kCells = kPerRow * kPerRow;

template <class T>
T must(Result<T> r) {
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? *r : T{};
}

struct Cell {
  float z_ndc;  // k / 16 - 0.5: window depth k / 32 + 0.25, exact in float
  std::array<float, 4> color;
  bool flip;  // the other winding
};

// Two triangles per cell, all corners carrying the cell's colour twice
// (DualColor's attributes) at the cell's depth.
std::vector<float> cell_vertices(const std::vector<Cell>& cells) {
  std::vector<float> v;
  for (uint32_t i = 0; i < cells.size(); ++i) {
    const float x0 = float((i % kPerRow) * kCell), y0 = float((i / kPerRow) * kCell);
    const float corners[4][2] = {{x0, y0}, {x0 + kCell, y0}, {x0 + kCell, y0 + kCell}, {x0, y0 + kCell}};
    static constexpr int kOrder[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 2, 1, 0, 3, 2}};
    for (int k : kOrder[cells[i].flip ? 1 : 0]) {
      v.insert(v.end(), {corners[k][0], corners[k][1], cells[i].z_ndc, 1.0f});
      v.insert(v.end(), cells[i].color.begin(), cells[i].color.end());
      v.insert(v.end(), cells[i].color.begin(), cells[i].color.end());
    }
  }
  return v;
}

struct Targets {
  std::vector<std::byte> color, depth;  // read_texture layouts; depth is (d24 << 8) | stencil
  FrameStats stats;
};

Targets draw(const std::vector<Cell>& cells, const PipelineDesc& pd, const Targets& before) {
  Targets out;
  auto dev = Device::create({.threads = 2});
  EXPECT_TRUE(dev.ok());
  if (!dev) return out;
  const Texture color = must(dev->create_texture({.width = kSize, .height = kSize}));
  const Texture depth =
      must(dev->create_texture({.width = kSize, .height = kSize, .format = Format::kD24_UNORM_S8_UINT}));
  EXPECT_TRUE(dev->write_texture(color, before.color).ok());
  EXPECT_TRUE(dev->write_texture(depth, before.depth).ok());
  auto pipe = dev->create_pipeline(DualColor_program(), pd);
  EXPECT_TRUE(pipe.ok()) << pipe.error().message;
  if (!pipe) return out;
  const std::vector<float> v = cell_vertices(cells);
  const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(v))}));
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear = false};
  pass.depth = {.texture = depth, .clear = false};
  EXPECT_TRUE(dev->begin_pass(pass).ok());
  TestUniforms u;
  u.mvp = window_to_clip(kSize, kSize);
  DrawDesc dd;
  dd.vertex_buffers[0] = {vb, 0};
  dd.count = uint32_t(v.size() / 12);
  dd.uniforms = as_bytes(u);
  EXPECT_TRUE(dev->draw(*pipe, dd).ok());
  EXPECT_TRUE(dev->end_pass().ok());
  out.color.resize(before.color.size());
  out.depth.resize(before.depth.size());
  EXPECT_TRUE(dev->read_texture(color, out.color).ok());
  EXPECT_TRUE(dev->read_texture(depth, out.depth).ok());
  out.stats = dev->stats();
  return out;
}

bool compare(Compare c, uint32_t a, uint32_t b) {
  switch (c) {
    case Compare::kNever: return false;
    case Compare::kLess: return a < b;
    case Compare::kEqual: return a == b;
    case Compare::kLessEqual: return a <= b;
    case Compare::kGreater: return a > b;
    case Compare::kNotEqual: return a != b;
    case Compare::kGreaterEqual: return a >= b;
    case Compare::kAlways: return true;
  }
  return false;
}

uint32_t apply(StencilOp op, uint32_t s, uint32_t ref) {
  switch (op) {
    case StencilOp::kKeep: return s;
    case StencilOp::kZero: return 0;
    case StencilOp::kReplace: return ref;
    case StencilOp::kIncrementClamp: return s == 255 ? 255 : s + 1;
    case StencilOp::kDecrementClamp: return s == 0 ? 0 : s - 1;
    case StencilOp::kInvert: return ~s & 0xFF;
    case StencilOp::kIncrementWrap: return (s + 1) & 0xFF;
    case StencilOp::kDecrementWrap: return (s - 1) & 0xFF;
  }
  return s;
}

uint32_t d24_of(float window_z) { return uint32_t(window_z * 16777215.0f + 0.5f); }

uint32_t word(const std::vector<std::byte>& v, size_t i) {
  uint32_t w;
  std::memcpy(&w, v.data() + 4 * i, 4);
  return w;
}

// Which cells the pipeline sees as front-facing: drawn once with the Solid
// shader's facing colours.
std::vector<bool> front_cells(const std::vector<Cell>& cells) {
  auto dev = Device::create({.threads = 1});
  EXPECT_TRUE(dev.ok());
  std::vector<float> v;
  const std::vector<float> all = cell_vertices(cells);
  for (size_t k = 0; k < all.size(); k += 12) v.insert(v.end(), all.begin() + long(k), all.begin() + long(k) + 4);
  DrawSpec d;
  d.program = Solid_program();
  d.vertices = v;
  d.count = uint32_t(v.size() / 4);
  d.uniforms.mvp = window_to_clip(kSize, kSize);
  d.uniforms.params.x = 1;
  TargetSpec t;
  t.width = t.height = kSize;
  const DrawSpec draws[] = {d};
  const Rendered r = render(*dev, t, draws);
  std::vector<bool> front(kCells);
  for (uint32_t i = 0; i < kCells; ++i)
    front[i] = rgba8_at(r.color[0], kSize, (i % kPerRow) * kCell + 1, (i / kPerRow) * kCell + 1) == 0xFF0000FFu;
  return front;
}

StencilFace random_face(Rng& rng, uint32_t c, uint32_t o) {
  StencilFace f;
  f.compare = Compare(c);
  f.fail_op = StencilOp(o);
  f.depth_fail_op = StencilOp((o + 3) % kStencilOpCount);
  f.pass_op = StencilOp((o + 5) % kStencilOpCount);
  f.compare_mask = rng.coin() ? 0xFF : uint8_t(rng.next());
  f.write_mask = rng.coin() ? 0xFF : uint8_t(rng.next());
  f.reference = rng.coin() ? 0 : uint8_t(rng.next());
  return f;
}

TEST(Stencil, EveryCompareAndOpTwoSidedEarlyAndLate) {
  Rng rng(0x57E9C11);
  std::vector<Cell> cells(kCells);
  for (uint32_t i = 0; i < kCells; ++i) {
    cells[i].z_ndc = float(rng.range(0, 16)) / 16.0f - 0.5f;
    cells[i].color = {float(rng.uniform(0, 1)), float(rng.uniform(0, 1)), float(rng.uniform(0, 1)),
                      float(rng.range(0, 4)) / 4.0f};
    cells[i].flip = (i + i / kPerRow) % 2 == 1;
  }
  const std::vector<bool> front = front_cells(cells);
  size_t fronts = 0;
  for (bool f : front) fronts += f;
  ASSERT_GT(fronts, 0u);
  ASSERT_LT(fronts, size_t(kCells));

  Targets before;
  before.color.resize(size_t(kSize) * kSize * 4);
  before.depth.resize(size_t(kSize) * kSize * 4);
  for (auto& b : before.color) b = std::byte(rng.next() & 0xFF);
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) {
    // Stored depth around the cells' (0.25 to 0.75) so LESS goes both ways;
    // stencil values include the clamps' edges.
    const uint32_t d24 = d24_of(float(rng.uniform(0.2, 0.8)));
    const uint32_t s = rng.range(0, 5) == 0 ? (rng.coin() ? 0u : 255u) : uint32_t(rng.next() & 0xFF);
    const uint32_t w = (d24 << 8) | s;
    std::memcpy(before.depth.data() + 4 * i, &w, 4);
  }

  for (bool late : {false, true}) {
    for (uint32_t c = 0; c <= uint32_t(Compare::kAlways); ++c) {
      for (uint32_t o = 0; o < kStencilOpCount; ++o) {
        PipelineDesc pd;
        pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
        pd.stencil.enable = true;
        pd.stencil.front = random_face(rng, c, o);
        pd.stencil.back = random_face(rng, (c + 3) % 8, (o + 1) % kStencilOpCount);
        // Late: the alpha test drops cells of alpha 0.25 or less first.
        if (late) pd.alpha_test = {.enable = true, .compare = Compare::kGreater, .reference = 0.25f};
        const Targets got = draw(cells, pd, before);
        ASSERT_EQ(got.depth.size(), before.depth.size());
        uint64_t stencil_failed = 0, depth_failed = 0;
        for (uint32_t y = 0; y < kSize; ++y) {
          for (uint32_t x = 0; x < kSize; ++x) {
            const size_t i = size_t(y) * kSize + x;
            const uint32_t ci = (y / kCell) * kPerRow + x / kCell;
            const Cell& cell = cells[ci];
            const StencilFace& f = front[ci] ? pd.stencil.front : pd.stencil.back;
            const uint32_t old_word = word(before.depth, i), s = old_word & 0xFF, stored_d = old_word >> 8;
            const uint32_t frag_d = d24_of(cell.z_ndc * 0.5f + 0.5f);
            uint32_t want_word = old_word, want_color = word(before.color, i);
            const bool dropped = late && !(cell.color[3] > 0.25f);
            if (!dropped) {
              const bool s_pass = compare(f.compare, f.reference & f.compare_mask, s & f.compare_mask);
              const bool d_pass = frag_d < stored_d;
              const StencilOp op = !s_pass ? f.fail_op : !d_pass ? f.depth_fail_op : f.pass_op;
              stencil_failed += !s_pass;
              depth_failed += s_pass && !d_pass;
              const uint32_t ns = (apply(op, s, f.reference) & f.write_mask) | (s & ~uint32_t(f.write_mask) & 0xFF);
              const uint32_t nd = s_pass && d_pass ? frag_d : stored_d;
              want_word = (nd << 8) | ns;
              if (s_pass && d_pass) {
                want_color = 0;
                for (int k = 0; k < 4; ++k)
                  want_color |= uint32_t(uint32_t(cell.color[size_t(k)] * 255.0f + 0.5f)) << (8 * k);
              }
            }
            ASSERT_EQ(word(got.depth, i), want_word)
                << (late ? "late" : "early") << " compare " << c << " ops " << o << " pixel " << x << "," << y
                << (front[ci] ? " front" : " back") << " stored stencil " << s;
            ASSERT_EQ(word(got.color, i), want_color) << (late ? "late" : "early") << " compare " << c << " ops "
                                                      << o << " pixel " << x << "," << y;
          }
        }
        EXPECT_EQ(got.stats.fragments_stencil_rejected, stencil_failed);
        EXPECT_EQ(got.stats.fragments_depth_rejected, depth_failed);
      }
    }
  }
}

// Shadow-volume style counting: overlapping quads incrementing through
// their front faces and decrementing through their back faces leave, per
// pixel, (front layers - back layers) mod 256; colour and depth untouched.
TEST(Stencil, CountsLayersLikeAShadowVolume) {
  auto dev = Device::create({.threads = 2});
  ASSERT_TRUE(dev.ok());
  const Texture color = must(dev->create_texture({.width = kSize, .height = kSize}));
  const Texture depth =
      must(dev->create_texture({.width = kSize, .height = kSize, .format = Format::kD24_UNORM_S8_UINT}));
  PipelineDesc pd;
  pd.depth = {.test = true, .write = false, .compare = Compare::kLess};
  pd.stencil.enable = true;
  pd.stencil.front.pass_op = StencilOp::kIncrementWrap;
  pd.stencil.back.pass_op = StencilOp::kDecrementWrap;
  pd.blend[0].write_mask = 0;  // stencil only
  auto pipe = dev->create_pipeline(DualColor_program(), pd);
  ASSERT_TRUE(pipe.ok()) << pipe.error().message;
  // Quad k covers columns [k, 16) and rows [0, 16 - k); even quads wind one
  // way, odd ones the other.
  std::vector<float> v;
  for (int k = 0; k < 6; ++k) {
    const float x0 = float(k), x1 = 16, y0 = 0, y1 = float(16 - k);
    const float corners[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    static constexpr int kOrder[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 2, 1, 0, 3, 2}};
    for (int i : kOrder[k % 2]) {
      v.insert(v.end(), {corners[i][0], corners[i][1], 0.0f, 1.0f});
      v.insert(v.end(), {1, 1, 1, 1, 1, 1, 1, 1});
    }
  }
  const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(v))}));
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear = true, .clear_color = {0, 0, 0, 1}};
  pass.depth = {.texture = depth, .clear = true, .clear_depth = 1.0f, .clear_stencil = 10};
  ASSERT_TRUE(dev->begin_pass(pass).ok());
  TestUniforms u;
  u.mvp = window_to_clip(kSize, kSize);
  DrawDesc dd;
  dd.vertex_buffers[0] = {vb, 0};
  dd.count = uint32_t(v.size() / 12);
  dd.uniforms = as_bytes(u);
  ASSERT_TRUE(dev->draw(*pipe, dd).ok());
  ASSERT_TRUE(dev->end_pass().ok());
  std::vector<std::byte> d(size_t(kSize) * kSize * 4), c(d.size());
  ASSERT_TRUE(dev->read_texture(depth, d).ok());
  ASSERT_TRUE(dev->read_texture(color, c).ok());
  // Which winding is front: the first quad covers everything, so pixel
  // (0, 0) holds 10 +- 1.
  const int first = int(word(d, 0) & 0xFF) - 10;
  ASSERT_TRUE(first == 1 || first == -1) << "stencil at (0, 0): " << (word(d, 0) & 0xFF);
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      int count = 10;
      for (int k = 0; k < 6; ++k)
        if (x >= uint32_t(k) && y < uint32_t(16 - k)) count += (k % 2 == 0) ? first : -first;
      const uint32_t w = word(d, size_t(y) * kSize + x);
      ASSERT_EQ(w & 0xFF, uint32_t(count & 0xFF)) << "pixel " << x << "," << y;
      ASSERT_EQ(w >> 8, 0xFFFFFFu) << "depth written at " << x << "," << y;
      ASSERT_EQ(word(c, size_t(y) * kSize + x), 0xFF000000u) << "colour written at " << x << "," << y;
    }
  }
}

// Fragments hidden behind the stored depth still run their depth-fail op:
// hierarchical depth must not skip their blocks.
TEST(Stencil, HiddenFragmentsStillRunTheirDepthFailOp) {
  std::vector<Cell> cells(kCells);
  for (auto& c : cells) c = {0.0f, {1, 1, 1, 1}, false};  // window depth 0.5
  Targets before;
  before.color.assign(size_t(kSize) * kSize * 4, std::byte(0));
  before.depth.resize(size_t(kSize) * kSize * 4);
  const uint32_t near_word = (d24_of(0.1f) << 8) | 7;
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) std::memcpy(before.depth.data() + 4 * i, &near_word, 4);
  PipelineDesc pd;
  pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  pd.stencil.enable = true;
  pd.stencil.front.depth_fail_op = pd.stencil.back.depth_fail_op = StencilOp::kIncrementWrap;
  const Targets got = draw(cells, pd, before);
  for (size_t i = 0; i < size_t(kSize) * kSize; ++i) ASSERT_EQ(word(got.depth, i), near_word + 1) << "pixel " << i;
  EXPECT_EQ(got.stats.fragments_depth_rejected, uint64_t(kSize) * kSize);
}

TEST(Stencil, StatesThatCannotWorkAreRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  PipelineDesc pd;
  pd.stencil.enable = true;
  pd.stencil.back.depth_fail_op = StencilOp(8);
  EXPECT_FALSE(dev->create_pipeline(DualColor_program(), pd).ok());
  pd.stencil.back.depth_fail_op = StencilOp::kKeep;
  pd.stencil.front.compare = Compare(9);
  EXPECT_FALSE(dev->create_pipeline(DualColor_program(), pd).ok());
  pd.stencil.front.compare = Compare::kEqual;
  auto pipe = dev->create_pipeline(DualColor_program(), pd);
  ASSERT_TRUE(pipe.ok());
  // A stencil test without a stencil buffer: D32F has none.
  const Texture color = must(dev->create_texture({.width = 8, .height = 8}));
  const Texture depth = must(dev->create_texture({.width = 8, .height = 8, .format = Format::kD32_FLOAT}));
  PassDesc pass;
  pass.color[0].texture = color;
  pass.depth.texture = depth;
  ASSERT_TRUE(dev->begin_pass(pass).ok());
  const std::vector<float> tri(36, 0.5f);
  const Buffer vb = must(dev->create_buffer({.data = std::as_bytes(std::span(tri))}));
  TestUniforms u;
  DrawDesc dd;
  dd.vertex_buffers[0] = {vb, 0};
  dd.count = 3;
  dd.uniforms = as_bytes(u);
  auto s = dev->draw(*pipe, dd);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("stencil buffer"), std::string::npos) << s.error().message;
  ASSERT_TRUE(dev->end_pass().ok());
}

}  // namespace
}  // namespace tessera::test
