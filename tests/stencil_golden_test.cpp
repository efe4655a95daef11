// Golden images of the classic uses of the stencil buffer, 96 x 96 RGBA8
// with D24S8, each first checked against what it must show, worked out
// without the stencil buffer, then against tests/golden/NAME.png:
// - stencil_outline: a shape marks the stencil, and the same shape grown
//   draws only where it is unmarked, so a ring outlines the first. Checked
//   pixel by pixel against the two shapes rendered alone.
// - stencil_shadow_volume: z-pass shadow-volume counting. A floor at window
//   depth 0.5; three closed volumes drawn without colour or depth writes,
//   front faces incrementing and back faces decrementing where they pass
//   the depth test; then a dark quad where the count is not zero. One volume
//   straddles the floor, one lies wholly in front of it and one wholly
//   behind: only the first shades, exactly the pixels whose centre lies in
//   its cross-section at the floor's depth.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

#include "support/image_compare.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 96;
constexpr Tolerance kGoldenTol{.max_channel_diff = 1, .max_share_over = 0.0};

struct P {
  float x, y, z;  // window pixels, NDC depth
};

// Solid's attributes (a position) for triangles, and a draw of them.
DrawSpec solid(const std::vector<P>& tris, Vec4f color, PipelineDesc pd = {}) {
  DrawSpec d;
  d.program = Solid_program();
  d.pipeline = pd;
  d.pipeline.bindings[0].stride = 16;
  for (const P& p : tris) d.vertices.insert(d.vertices.end(), {p.x, p.y, p.z, 1.0f});
  d.uniforms.mvp = window_to_clip(kSize, kSize);
  d.uniforms.color = color;
  return d;
}

// Quad a b c d as two triangles, wound so that it faces the viewer when
// `front` (counter-clockwise on the target, whose y points down) and away
// otherwise.
void quad(std::vector<P>* out, P a, P b, P c, P d, bool front) {
  const float area2 = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  if ((area2 < 0) != front) std::swap(b, d);
  for (const P& p : {a, b, c, a, c, d}) out->push_back(p);
}

Image to_image(const Rendered& r) {
  Image img;
  img.width = img.height = kSize;
  img.channels = 4;
  if (!r.color.empty()) {
    img.pixels.resize(r.color[0].size());
    std::memcpy(img.pixels.data(), r.color[0].data(), img.pixels.size());
  }
  return img;
}

uint32_t at(const Image& img, uint32_t x, uint32_t y) {
  uint32_t v;
  std::memcpy(&v, img.pixels.data() + (size_t(y) * kSize + x) * 4, 4);
  return v;
}

constexpr uint32_t kBlue = 0xFFFF4010u, kYellow = 0xFF10E0F0u, kBack = 0xFF000000u;

// A quadrilateral rotated by about 20 degrees around (48, 48), of half-size s.
std::vector<P> diamond(float s) {
  const float c = 0.94f, n = 0.34f;
  const P k[4] = {{48 + (-s * c + s * n), 48 + (-s * n - s * c), 0}, {48 + (s * c + s * n), 48 + (s * n - s * c), 0},
                  {48 + (s * c - s * n), 48 + (s * n + s * c), 0}, {48 + (-s * c - s * n), 48 + (-s * n + s * c), 0}};
  std::vector<P> v;
  quad(&v, k[0], k[1], k[2], k[3], true);
  return v;
}

TEST(StencilGolden, OutlineAroundAShape) {
  auto dev = Device::create({.threads = 2});
  ASSERT_TRUE(dev.ok());
  const Vec4f blue{16 / 255.0f, 64 / 255.0f, 1, 1}, yellow{240 / 255.0f, 224 / 255.0f, 16 / 255.0f, 1};
  TargetSpec t{.width = kSize, .height = kSize, .depth = Format::kD24_UNORM_S8_UINT, .clear_color = {0, 0, 0, 1}};
  // Mark: always pass, write 1 where drawn.
  PipelineDesc mark;
  mark.stencil.enable = true;
  mark.stencil.front = mark.stencil.back = {.pass_op = StencilOp::kReplace, .compare = Compare::kAlways,
                                            .reference = 1};
  // Outline: the grown shape only where the stencil is not 1.
  PipelineDesc ring;
  ring.stencil.enable = true;
  ring.stencil.front = ring.stencil.back = {.compare = Compare::kNotEqual, .reference = 1};
  const DrawSpec draws[] = {solid(diamond(22), blue, mark), solid(diamond(28), yellow, ring)};
  const Image img = to_image(render(*dev, t, draws));
  ASSERT_EQ(img.pixels.size(), size_t(kSize) * kSize * 4);
  // Each shape alone, without the stencil buffer.
  TargetSpec plain{.width = kSize, .height = kSize, .clear_color = {0, 0, 0, 1}};
  const DrawSpec inner[] = {solid(diamond(22), blue)}, outer[] = {solid(diamond(28), yellow)};
  const Image a = to_image(render(*dev, plain, inner)), b = to_image(render(*dev, plain, outer));
  uint32_t ring_pixels = 0;
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const uint32_t want = at(a, x, y) == kBlue ? kBlue : at(b, x, y) == kYellow ? kYellow : kBack;
      ASSERT_EQ(at(img, x, y), want) << x << "," << y;
      ring_pixels += want == kYellow;
    }
  }
  EXPECT_GT(ring_pixels, 600u);
  EXPECT_TRUE(matches_golden(img, "stencil_outline", kGoldenTol));
}

// A closed volume between the rectangle `n` (x0, y0, x1, y1) at NDC depth
// zn and the larger `f` at zf (zn < zf), outward faces facing the viewer
// where they do: the near cap and the four sides face it, the far cap away.
void volume(std::vector<P>* out, std::array<float, 4> n, float zn, std::array<float, 4> f, float zf) {
  const P N[4] = {{n[0], n[1], zn}, {n[2], n[1], zn}, {n[2], n[3], zn}, {n[0], n[3], zn}};
  const P F[4] = {{f[0], f[1], zf}, {f[2], f[1], zf}, {f[2], f[3], zf}, {f[0], f[3], zf}};
  quad(out, N[0], N[1], N[2], N[3], true);
  quad(out, F[0], F[1], F[2], F[3], false);
  for (int i = 0; i < 4; ++i) quad(out, N[i], N[(i + 1) % 4], F[(i + 1) % 4], F[i], true);
}

TEST(StencilGolden, ShadowVolumeCounting) {
  auto dev = Device::create({.threads = 2});
  ASSERT_TRUE(dev.ok());
  TargetSpec t{.width = kSize, .height = kSize, .depth = Format::kD24_UNORM_S8_UINT, .clear_color = {0, 0, 0, 1}};
  // The floor: window depth 0.5 (NDC 0), depth written.
  std::vector<P> floor;
  quad(&floor, {0, 0, 0}, {96, 0, 0}, {96, 96, 0}, {0, 96, 0}, true);
  PipelineDesc floor_pd;
  floor_pd.depth = {.test = true, .write = true, .compare = Compare::kLess};
  // Volumes: caps at window depth 0.3 and 0.7 (NDC -0.4, 0.4), the far cap
  // 10 pixels wider each way, so the cross-section at 0.5 is the rectangle
  // halfway: [25, 75] x [25, 65], on pixel edges (no centre on its border).
  std::vector<P> volumes;
  volume(&volumes, {30, 30, 70, 60}, -0.4f, {20, 20, 80, 70}, 0.4f);
  volume(&volumes, {8, 50, 40, 88}, -0.9f, {4, 46, 44, 92}, -0.2f);  // wholly in front
  volume(&volumes, {56, 8, 90, 40}, 0.2f, {52, 4, 94, 44}, 0.9f);    // wholly behind
  PipelineDesc count;
  count.depth = {.test = true, .write = false, .compare = Compare::kLess};
  count.blend[0].write_mask = 0;
  count.stencil.enable = true;
  count.stencil.front = {.pass_op = StencilOp::kIncrementWrap, .compare = Compare::kAlways};
  count.stencil.back = {.pass_op = StencilOp::kDecrementWrap, .compare = Compare::kAlways};
  // Shade where the count is not zero.
  std::vector<P> screen;
  quad(&screen, {0, 0, -1}, {96, 0, -1}, {96, 96, -1}, {0, 96, -1}, true);
  PipelineDesc shade;
  shade.stencil.enable = true;
  shade.stencil.front = shade.stencil.back = {.compare = Compare::kNotEqual, .reference = 0};
  const Vec4f grey{0.75f, 0.75f, 0.7f, 1}, dark{0.2f, 0.2f, 0.25f, 1};
  const DrawSpec draws[] = {solid(floor, grey, floor_pd), solid(volumes, {1, 0, 0, 1}, count),
                            solid(screen, dark, shade)};
  const Image img = to_image(render(*dev, t, draws));
  ASSERT_EQ(img.pixels.size(), size_t(kSize) * kSize * 4);
  const uint32_t grey_px = at(img, 2, 2), dark_px = at(img, 50, 45);
  EXPECT_NE(grey_px, dark_px);
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const bool shadow = x >= 25 && x < 75 && y >= 25 && y < 65;
      ASSERT_EQ(at(img, x, y), shadow ? dark_px : grey_px) << x << "," << y;
    }
  }
  EXPECT_TRUE(matches_golden(img, "stencil_shadow_volume", kGoldenTol));
}

}  // namespace
}  // namespace tessera::test
