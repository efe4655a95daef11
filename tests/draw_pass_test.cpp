// What a pass does with its draws, checked on the pixels: submission order
// (and pipelines created mid-pass), multiple and non-RGBA8 targets, D24S8
// packing, viewport, depth range, scissor, statistics and update_buffer.
// Colours are exact (bytes in, the same bytes out) unless a tolerance is
// stated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "draw_fixture.hpp"
#include "support/reference_raster.hpp"

namespace tessera::test {
namespace {

// ---------------------------------------------------------------------------
// Passes with several draws

TEST_F(Draw, DrawsInOnePassKeepSubmissionOrder) {
  // Eight overlapping rects on a 64x64 target in 16x16 tiles, one draw each,
  // no depth: every pixel shows the last rect covering it, on any tile.
  make_device({.threads = 2, .tile_size = 16});
  constexpr uint32_t kS = 64;
  const Rgba colours[8] = {
      kRed, kGreen, kBlue, kYellow, kCyan, kMagenta, {128, 64, 32, 255}, {255, 255, 255, 255}};
  std::vector<Expect> want;
  for (int i = 0; i < 8; ++i)
    want.push_back({Rect{3 + 6 * i, 2 + 5 * i, 30 + 4 * i, 26 + 4 * i}, colours[i]});
  std::vector<Buffer> vbs;
  for (const Expect& e : want) {
    std::vector<float> v;
    push_rect_list(v, e.rect, e.colour);
    vbs.push_back(buffer(v));
  }
  Texture color = texture(kS, kS, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(ClipColor_program(), {});
  const TestUniforms u = window_uniforms(kS, kS);
  std::vector<std::pair<Pipeline, DrawDesc>> draws;
  for (Buffer vb : vbs) {
    DrawDesc d;
    d.vertex_buffers[0] = {vb, 0};
    d.count = 6;
    d.uniforms = as_bytes(u);
    draws.push_back({pipe, d});
  }
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  run_pass(pass, draws);
  EXPECT_TRUE(pixels_are(read(color, kS * kS * 4), kS, kS, want));
  // Reversed, the first rect ends on top.
  std::reverse(draws.begin(), draws.end());
  std::reverse(want.begin(), want.end());
  run_pass(pass, draws);
  EXPECT_TRUE(pixels_are(read(color, kS * kS * 4), kS, kS, want));
}

// Renders two draws with a pipeline created between them, inside the pass,
// and says whether both landed. A pipeline created mid-pass must not
// disturb the draws already recorded.
bool pipelines_created_mid_pass_render() {
  auto dev = Device::create({.threads = 2});
  if (!dev) return false;
  std::vector<float> a, b;
  push_rect_list(a, kA, kRed);
  push_rect_list(b, kB, kGreen);
  auto va = dev->create_buffer({std::as_bytes(std::span(a))});
  auto vb = dev->create_buffer({std::as_bytes(std::span(b))});
  auto color = dev->create_texture({.width = kW, .height = kH});
  if (!va || !vb || !color) return false;
  TestUniforms u;
  u.mvp = window_to_clip(kW, kH);
  PassDesc pass;
  pass.color[0] = {.texture = *color, .clear_color = {0, 0, 0, 0}};
  if (!dev->begin_pass(pass)) return false;
  for (auto [buf, n] : {std::pair{*va, 1}, std::pair{*vb, 8}}) {
    // Several pipelines, so that the device's tables must grow.
    Pipeline p{};
    for (int i = 0; i < n; ++i) {
      auto made = dev->create_pipeline(ClipColor_program(), {});
      if (!made) return false;
      p = *made;
    }
    DrawDesc d;
    d.vertex_buffers[0] = {buf, 0};
    d.count = 6;
    d.uniforms = as_bytes(u);
    if (!dev->draw(p, d)) return false;
  }
  if (!dev->end_pass()) return false;
  std::vector<std::byte> px(kW * kH * 4);
  if (!dev->read_texture(*color, px)) return false;
  return pixels_are(px, kW, kH, {{kA, kRed}, {kB, kGreen}});
}

TEST_F(Draw, PipelinesCreatedDuringAPassLeaveEarlierDrawsIntact) {
  // In a child process, so that a crash fails this test alone.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(std::exit(pipelines_created_mid_pass_render() ? 0 : 1), ::testing::ExitedWithCode(0), "");
}

// ---------------------------------------------------------------------------
// Targets

TEST_F(Draw, MultipleRenderTargetsGetTheirOwnOutputs) {
  // Probe writes one varying smooth, no-perspective and flat to targets 0,
  // 1 and 2. Clip w of 1, 2 and 4 makes smooth and no-perspective differ.
  // Positions are exact binary fractions, so the reference sees the very
  // window coordinates the pipeline snaps. Tolerance: 1e-5 * max |value|.
  struct ClipVertex {
    float pos[4];
    float value[4];
  };
  const ClipVertex v[3] = {{{-0.75f, -0.75f, 0.0f, 1.0f}, {1, 2, 3, 4}},
                           {{1.5f, -1.0f, 0.0f, 2.0f}, {5, -6, 7, 8}},
                           {{-2.0f, 3.0f, 0.0f, 4.0f}, {-1, 0.5f, 9, 2}}};
  DrawSpec d{.program = Probe_program()};
  for (const ClipVertex& cv : v) {
    d.vertices.insert(d.vertices.end(), cv.pos, cv.pos + 4);
    d.vertices.insert(d.vertices.end(), cv.value, cv.value + 4);
  }
  d.uniforms.mvp = Mat4f::identity();
  const TargetSpec t{.width = kW,
                     .height = kH,
                     .color = Format::kRGBA32_FLOAT,
                     .color_count = 3,
                     .clear_color = {-7, -7, -7, -7}};
  Rendered r = render(dev(), t, std::span(&d, 1));
  ASSERT_EQ(r.color.size(), 3u);

  RefTriangle ref;
  for (int k = 0; k < 3; ++k) {
    const double w = v[k].pos[3];
    ref.v[k] = RefVertex{(v[k].pos[0] / w + 1) * kW / 2,
                         (1 - v[k].pos[1] / w) * kH / 2,
                         0.5,
                         w,
                         {v[k].value[0], v[k].value[1], v[k].value[2], v[k].value[3]}};
  }
  const RefInterp modes[3] = {RefInterp::Smooth, RefInterp::NoPerspective, RefInterp::Flat};
  double max_smooth_vs_linear = 0;
  for (int target = 0; target < 3; ++target) {
    SCOPED_TRACE("target " + std::to_string(target));
    std::vector<bool> covered(kW * kH, false);
    const auto frags = ref_rasterize(ref, std::vector<RefInterp>(4, modes[target]), int(kW), int(kH));
    ASSERT_GT(frags.size(), 50u);
    int bad = 0;
    for (const RefFragment& f : frags) {
      covered[size_t(f.y) * kW + size_t(f.x)] = true;
      for (int c = 0; c < 4; ++c) {
        const float got = rgba32f_at(r.color[size_t(target)], kW, uint32_t(f.x), uint32_t(f.y), c);
        if (std::fabs(got - f.attrs[size_t(c)]) > 1e-5 * 9 && ++bad <= 5)
          ADD_FAILURE() << "(" << f.x << ", " << f.y << ") channel " << c << ": " << got << ", reference "
                        << f.attrs[size_t(c)];
        if (target == 0)
          max_smooth_vs_linear =
              std::max(max_smooth_vs_linear,
                       std::fabs(double(got) - rgba32f_at(r.color[1], kW, uint32_t(f.x), uint32_t(f.y), c)));
      }
    }
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x)
        if (!covered[size_t(y) * kW + x] && rgba32f_at(r.color[size_t(target)], kW, x, y, 0) != -7.0f &&
            ++bad <= 5)
          ADD_FAILURE() << "(" << x << ", " << y << ") is written but not covered";
    EXPECT_EQ(bad, 0);
  }
  EXPECT_GT(max_smooth_vs_linear, 0.1) << "targets 0 and 1 should differ under perspective";
}

TEST_F(Draw, R8TargetStoresTheRedChannel) {
  std::vector<float> v;
  push_rect_list(v, kB, Rgba{102, 230, 25, 255});  // red 0.4
  DrawSpec d{.program = ClipColor_program(), .vertices = v};
  const TargetSpec t{.width = kW, .height = kH, .color = Format::kR8_UNORM, .clear_color = {0.2f, 1, 1, 1}};
  Rendered r = draw(d, t);
  ASSERT_EQ(r.color.size(), 1u);
  ASSERT_EQ(r.color[0].size(), size_t(kW) * kH);
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const uint8_t want = kB.contains(int(x), int(y)) ? 102 : 51;  // round(0.2 * 255) = 51
      bad += uint8_t(r.color[0][size_t(y) * kW + x]) != want;
    }
  EXPECT_EQ(bad, 0);
}

TEST_F(Draw, Rgba32fTargetKeepsFloatsUnclamped) {
  // A float target keeps any value, HDR ones outside [0, 1] included.
  const float c[4] = {0.1234567f, 3.5f, -1.25f, 1e6f};
  std::vector<float> v;
  const float x0 = float(kB.x0), y0 = float(kB.y0), x1 = float(kB.x1), y1 = float(kB.y1);
  for (auto [x, y] : {std::pair{x0, y0}, {x0, y1}, {x1, y1}, {x0, y0}, {x1, y1}, {x1, y0}})
    v.insert(v.end(), {x, y, 0.0f, 1.0f, c[0], c[1], c[2], c[3]});
  const TargetSpec t{
      .width = kW, .height = kH, .color = Format::kRGBA32_FLOAT, .clear_color = {-2, 0.5f, 7, 0}};
  Rendered r = draw({.program = ClipColor_program(), .vertices = v}, t);
  ASSERT_EQ(r.color.size(), 1u);
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x)
      for (int ch = 0; ch < 4; ++ch) {
        const float want = kB.contains(int(x), int(y)) ? c[ch] : t.clear_color[size_t(ch)];
        if (rgba32f_at(r.color[0], kW, x, y, ch) != want && ++bad <= 5)
          ADD_FAILURE() << "(" << x << ", " << y << ") channel " << ch << ": "
                        << rgba32f_at(r.color[0], kW, x, y, ch) << " want " << want;
      }
  EXPECT_EQ(bad, 0);
}

TEST_F(Draw, D24S8ReadsBackDepthAboveClearedStencil) {
  // Depth in the top 24 bits, stencil in the low 8; the stencil holds the
  // pass's clear_stencil (nothing writes stencil). Depth to 24 bits may give
  // either integer next to d * (2^24 - 1), as Vulkan allows; the rect at
  // z = 0.2 (depth 0.6, interpolated in float) may be off by 1.5 from it.
  std::vector<float> v;
  push_rect_list(v, kB, kRed, 0.2f);
  Buffer vb = buffer(v);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Texture ds = texture(kW, kH, Format::kD24_UNORM_S8_UINT);
  Pipeline pipe =
      pipeline(ClipColor_program(), {.depth = {.test = true, .write = true, .compare = Compare::kLess}});
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = 6;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  pass.depth = {.texture = ds, .clear = true, .clear_depth = 0.75f, .clear_stencil = 0x5A};
  run_pass(pass, {{pipe, d}});
  const auto px = read(ds, kW * kH * 4);
  ASSERT_EQ(px.size(), size_t(kW) * kH * 4);
  const double clear24 = 0.75 * 16777215.0, rect24 = 0.6 * 16777215.0;
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      uint32_t packed;
      std::memcpy(&packed, px.data() + (size_t(y) * kW + x) * 4, 4);
      const bool in = kB.contains(int(x), int(y));
      const double depth24 = double(packed >> 8);
      const bool ok = (packed & 0xFF) == 0x5A &&
                      (in ? std::fabs(depth24 - rect24) <= 1.5 : std::fabs(depth24 - clear24) < 1.0);
      if (!ok && ++bad <= 5)
        ADD_FAILURE() << "(" << x << ", " << y << "): 0x" << std::hex << packed << std::dec << ", want depth "
                      << (in ? rect24 : clear24) << " (24-bit) and stencil 0x5a";
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kB, kRed}}));
}

// ---------------------------------------------------------------------------
// Viewport, depth range and scissor

TEST_F(Draw, ViewportSubRectangleAndDepthRange) {
  // The clip-space square [-1, 1]^2 fills exactly the viewport's pixels;
  // z_ndc = 0.5 maps into [min_depth, max_depth] = [0.25, 0.75] at
  // 0.25 + 0.75 * 0.5 = 0.625. Depth tolerance: 1e-6.
  std::vector<float> v;
  for (auto [x, y] :
       {std::pair{-1.0f, 1.0f}, {-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}})
    v.insert(v.end(), {x, y, 0.5f, 1.0f, 0.0f, 1.0f, 0.0f, 1.0f});
  DrawSpec d{.program = ClipColor_program(),
             .pipeline = {.depth = {.test = true, .write = true, .compare = Compare::kAlways}},
             .vertices = v};
  d.uniforms.mvp = Mat4f::identity();
  const Rect vp{6, 10, 22, 18};
  const TargetSpec t{
      .width = kW,
      .height = kH,
      .depth = Format::kD32_FLOAT,
      .clear_depth = 1.0f,
      .viewport = {.x = 6, .y = 10, .width = 16, .height = 8, .min_depth = 0.25f, .max_depth = 0.75f}};
  Rendered r = render(dev(), t, std::span(&d, 1));
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{vp, kGreen}}));
  ASSERT_EQ(r.depth.size(), size_t(kW) * kH * 4);
  int bad = 0;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      float z;
      std::memcpy(&z, r.depth.data() + (size_t(y) * kW + x) * 4, 4);
      const double want = vp.contains(int(x), int(y)) ? 0.625 : 1.0;
      if (std::fabs(z - want) > 1e-6 && ++bad <= 5)
        ADD_FAILURE() << "(" << x << ", " << y << "): depth " << z << ", want " << want;
    }
  EXPECT_EQ(bad, 0);
}

TEST_F(Draw, ViewportBoundsPrimitivesLargerThanIt) {
  // The clip volume is the viewport: a triangle reaching far outside
  // [-1, 1]^2 may light no pixel outside the viewport, guard band or not.
  std::vector<float> v;
  for (auto [x, y] : {std::pair{-3.0f, 3.0f}, {-3.0f, -3.0f}, {3.0f, 0.0f}})
    v.insert(v.end(), {x, y, 0.0f, 1.0f, 1.0f, 0.0f, 0.0f, 1.0f});
  DrawSpec d{.program = ClipColor_program(), .vertices = v};
  d.uniforms.mvp = Mat4f::identity();
  const TargetSpec t{.width = kW, .height = kH, .viewport = {.x = 6, .y = 10, .width = 16, .height = 8}};
  Rendered r = render(dev(), t, std::span(&d, 1));
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{Rect{6, 10, 22, 18}, kRed}}));
}

TEST_F(Draw, ScissorLimitsWritesToItsRectangle) {
  std::vector<float> v;
  push_rect_list(v, Rect{0, 0, int(kW), int(kH)}, kBlue);
  struct Case {
    Scissor scissor;
    Rect visible;
  };
  const Case cases[] = {{{.x = 10, .y = 5, .width = 13, .height = 9}, {10, 5, 23, 14}},
                        {{.x = -4, .y = 20, .width = 10, .height = 40}, {0, 20, 6, int(kH)}}};  // clamped
  for (const Case& c : cases) {
    SCOPED_TRACE("scissor at " + std::to_string(c.scissor.x) + ", " + std::to_string(c.scissor.y));
    TargetSpec t{.width = kW, .height = kH, .scissor = c.scissor};
    Rendered r = draw({.program = ClipColor_program(), .vertices = v}, t);
    ASSERT_EQ(r.color.size(), 1u);
    EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{c.visible, kBlue}}));
    const Rect& s = c.visible;
    EXPECT_EQ(r.stats.pixels_written, uint64_t((s.x1 - s.x0) * (s.y1 - s.y0)));
  }
}

// ---------------------------------------------------------------------------
// Statistics and buffer updates

TEST_F(Draw, StatsCountPrimitivesCulledAndPixelsWritten) {
  // With back-face culling: a front-facing 8x6 rect (two triangles, kept),
  // a back-facing triangle, a zero-area one and one beside the target.
  std::vector<float> v;
  push_rect_list(v, Rect{4, 4, 12, 10}, kRed);
  push_vertex(v, 20, 4, kGreen), push_vertex(v, 28, 4, kGreen), push_vertex(v, 20, 12, kGreen);  // clockwise
  push_vertex(v, 20, 20, kBlue), push_vertex(v, 24, 24, kBlue), push_vertex(v, 28, 28, kBlue);   // collinear
  push_vertex(v, 40, 4, kCyan), push_vertex(v, 40, 12, kCyan), push_vertex(v, 48, 12, kCyan);    // off target
  Rendered r = draw({.program = ClipColor_program(), .pipeline = {.cull = Cull::kBack}, .vertices = v});
  ASSERT_EQ(r.color.size(), 1u);
  EXPECT_TRUE(pixels_are(r.color[0], kW, kH, {{Rect{4, 4, 12, 10}, kRed}}));
  EXPECT_EQ(r.stats.primitives_in, 5u);
  EXPECT_EQ(r.stats.primitives_culled, 3u);
  EXPECT_EQ(r.stats.primitives_clipped, 0u);
  EXPECT_EQ(r.stats.pixels_written, 48u);
  EXPECT_EQ(r.stats.fragments_shaded, 48u);
}

TEST_F(Draw, UpdateBufferChangesTheNextPass) {
  // Rects A and B in one buffer; replacing B's six vertices (at a byte
  // offset) with rect C moves what the second pass draws.
  std::vector<float> v;
  push_rect_list(v, kA, kRed);
  push_rect_list(v, kB, kGreen);
  Buffer vb = buffer(v);
  Texture color = texture(kW, kH, Format::kRGBA8_UNORM);
  Pipeline pipe = pipeline(ClipColor_program(), {});
  const TestUniforms u = window_uniforms();
  DrawDesc d;
  d.vertex_buffers[0] = {vb, 0};
  d.count = 12;
  d.uniforms = as_bytes(u);
  PassDesc pass;
  pass.color[0] = {.texture = color, .clear_color = {0, 0, 0, 0}};
  run_pass(pass, {{pipe, d}});
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kA, kRed}, {kB, kGreen}}));

  std::vector<float> c;
  push_rect_list(c, kC, kBlue);
  check(dev().update_buffer(vb, 6 * kPosColorFloats * sizeof(float), std::as_bytes(std::span(c))),
        "update_buffer");
  run_pass(pass, {{pipe, d}});
  EXPECT_TRUE(pixels_are(read(color, kW * kH * 4), kW, kH, {{kA, kRed}, {kC, kBlue}}));
}

}  // namespace
}  // namespace tessera::test
