// Fog through the Device against its formulas (types.hpp), evaluated here in
// double with the standard library: linear, exp and exp2 over a quad whose
// clip w grows from 1 to 4 across the target (so the fog distance is the
// perspective-correct w per pixel), and table fog over a quad whose depth
// runs from 0 to 1. RGBA8 results may differ from the formula by one step:
// the kernel's exp is the project's own (relative error under 2e-7) and
// its sums round in float. Alpha is never fogged; bad fog state is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "support/render_helpers.hpp"
#include "support/rng.hpp"
#include "support/test_shaders.hpp"
#include "tessera/device.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kW = 64, kH = 8;
const float kColor[4] = {1.0f, 0.5f, 0.25f, 0.75f};
const std::array<float, 3> kFogColor{0.0f, 0.2f, 1.0f};

// A quad covering the target: NDC x from -1 to 1 with clip w from w_left to
// w_right, NDC depth from z_left to z_right; the colour kColor everywhere.
std::vector<float> quad(float w_left, float w_right, float z_left, float z_right) {
  const float c[4][4] = {{-1, -1, z_left, w_left}, {1, -1, z_right, w_right}, {1, 1, z_right, w_right},
                         {-1, 1, z_left, w_left}};
  std::vector<float> v;
  for (int k : {0, 1, 2, 0, 2, 3}) {
    const float w = c[k][3];
    v.insert(v.end(), {c[k][0] * w, c[k][1] * w, c[k][2] * w, w});
    v.insert(v.end(), std::begin(kColor), std::end(kColor));
  }
  return v;
}

std::vector<std::byte> render_fog(const Fog& fog, const std::vector<float>& vertices) {
  auto dev = Device::create({.threads = 2});
  EXPECT_TRUE(dev.ok());
  DrawSpec draw;
  draw.program = ClipColor_program();
  draw.pipeline.fog = fog;
  draw.vertices = vertices;
  TargetSpec target;
  target.width = kW;
  target.height = kH;
  const DrawSpec draws[] = {draw};
  const Rendered r = render(*dev, target, draws);
  return r.color.empty() ? std::vector<std::byte>{} : r.color[0];
}

// Checks each pixel against the fog factor `factor(x)` of its column.
template <class F>
void expect_fogged(const std::vector<std::byte>& img, F factor, const char* what) {
  ASSERT_EQ(img.size(), size_t(kW) * kH * 4);
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      const double f = std::clamp(factor(x), 0.0, 1.0);
      const uint32_t got = rgba8_at(img, kW, x, y);
      for (int c = 0; c < 4; ++c) {
        const double want = c == 3 ? kColor[3] : f * kColor[c] + (1 - f) * kFogColor[size_t(c)];
        const int want_byte = int(std::floor(want * 255.0 + 0.5));
        const int got_byte = int((got >> (8 * c)) & 0xFF);
        ASSERT_LE(std::abs(got_byte - want_byte), c == 3 ? 0 : 1)
            << what << " pixel " << x << "," << y << " channel " << c << " factor " << f;
      }
    }
  }
}

// 1/w is affine in screen space; the distance is its reciprocal.
double distance_at(uint32_t x, double w_left, double w_right) {
  const double s = (x + 0.5) / kW;
  return 1.0 / (1.0 / w_left + (1.0 / w_right - 1.0 / w_left) * s);
}

TEST(Fog, LinearExpAndExp2FollowTheirFormulas) {
  const auto v = quad(1.0f, 4.0f, 0.0f, 0.0f);
  {
    const Fog fog{.mode = FogMode::kLinear, .color = kFogColor, .start = 1.5f, .end = 3.5f};
    expect_fogged(render_fog(fog, v), [](uint32_t x) { return (3.5 - distance_at(x, 1, 4)) / (3.5 - 1.5); },
                  "linear");
  }
  {
    const Fog fog{.mode = FogMode::kExp, .color = kFogColor, .density = 0.6f};
    expect_fogged(render_fog(fog, v), [](uint32_t x) { return std::exp(-0.6 * distance_at(x, 1, 4)); }, "exp");
  }
  {
    const Fog fog{.mode = FogMode::kExp2, .color = kFogColor, .density = 0.4f};
    expect_fogged(render_fog(fog, v),
                  [](uint32_t x) { return std::exp(-std::pow(0.4 * distance_at(x, 1, 4), 2.0)); }, "exp2");
  }
}

TEST(Fog, TableIsIndexedByWindowDepth) {
  Rng rng(64);
  Fog fog{.mode = FogMode::kTable, .color = kFogColor};
  for (float& f : fog.table) f = float(rng.uniform(0, 1));
  // NDC depth -1 to 1 with w = 1: window depth (x + 0.5) / 64 at pixel x.
  const auto img = render_fog(fog, quad(1.0f, 1.0f, -1.0f, 1.0f));
  expect_fogged(img,
                [&](uint32_t x) {
                  const double pos = (x + 0.5) / kW * 63.0;
                  const int i = std::min(int(pos), 62);
                  return fog.table[size_t(i)] + (fog.table[size_t(i) + 1] - fog.table[size_t(i)]) * (pos - i);
                },
                "table");
}

// Per-vertex fog: the factors at the quad's left (w = 1) and right (w = 4)
// vertices, interpolated perspective-correctly, which for exp fog is not
// the per-pixel factor of the interpolated distance.
TEST(Fog, PerVertexInterpolatesTheVertexFactors) {
  const auto v = quad(1.0f, 4.0f, 0.0f, 0.0f);
  auto interpolated = [](double f_left, double f_right, uint32_t x) {
    const double s = (x + 0.5) / kW, wl = 1.0, wr = 4.0;
    return (f_left / wl * (1 - s) + f_right / wr * s) / (1 / wl * (1 - s) + 1 / wr * s);
  };
  Fog fog{.mode = FogMode::kExp, .color = kFogColor, .density = 0.6f, .per_vertex = true};
  const auto per_vertex = render_fog(fog, v);
  expect_fogged(per_vertex, [&](uint32_t x) { return interpolated(std::exp(-0.6), std::exp(-2.4), x); },
                "exp per vertex");
  fog.per_vertex = false;
  const auto per_pixel = render_fog(fog, v);
  int most = 0;
  for (size_t i = 0; i < per_pixel.size(); ++i)
    most = std::max(most, std::abs(int(per_pixel[i]) - int(per_vertex[i])));
  EXPECT_GT(most, 4) << "exp fog per vertex should differ visibly from per pixel";
  // Linear fog clamps at each vertex first: start and end both inside the
  // quad's distances, so the vertex factors are 1 and 0.
  const Fog linear{.mode = FogMode::kLinear, .color = kFogColor, .start = 1.5f, .end = 3.5f, .per_vertex = true};
  expect_fogged(render_fog(linear, v), [&](uint32_t x) { return interpolated(1.0, 0.0, x); }, "linear per vertex");
  // Table fog from the vertices' window depths.
  Rng rng(65);
  Fog table{.mode = FogMode::kTable, .color = kFogColor, .per_vertex = true};
  for (float& f : table.table) f = float(rng.uniform(0, 1));
  expect_fogged(render_fog(table, quad(1.0f, 1.0f, -1.0f, 1.0f)),
                [&](uint32_t x) {
                  const double s = (x + 0.5) / kW;
                  return table.table[0] * (1 - s) + table.table[63] * s;
                },
                "table per vertex");
}

TEST(Fog, BadStateIsRefused) {
  auto dev = Device::create({.threads = 1});
  ASSERT_TRUE(dev.ok());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  PipelineDesc pd;
  pd.fog = {.mode = FogMode::kLinear, .start = 2, .end = 2};
  EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  pd.fog = {.mode = FogMode::kExp, .density = nan};
  EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  pd.fog = {.mode = FogMode::kTable};
  pd.fog.table[9] = nan;
  EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
  pd.fog = {.mode = FogMode(7)};
  EXPECT_FALSE(dev->create_pipeline(ClipColor_program(), pd).ok());
}

}  // namespace
}  // namespace tessera::test
