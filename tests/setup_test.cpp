// The SIMD triangle setup against the scalar one it mirrors: for seeded
// random triangles (all windings, slivers, degenerate and culled ones, every
// interpolation mode; large ones and small ones, which take the lanes'
// 32-bit edge path, mixed in the same groups), every compiled target gives
// the scalar result and the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/simd_targets.hpp"
#include "setup/setup_simd.hpp"
#include "setup/triangle_setup.hpp"

namespace tessera::detail {
namespace {

TEST(SetupSimd, MatchesScalarSetupOnEveryTarget) {
  constexpr uint32_t kVary = 5;
  constexpr uint32_t kVertices = 3 * 64;
  const Interp interp[kVary] = {Interp::kSmooth, Interp::kFlat, Interp::kNoPerspective, Interp::kSmooth,
                                Interp::kFlat};
  const size_t record = setup_bytes(kVary);
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> ndc(-1.5f, 1.5f), wd(0.2f, 8.0f), val(-50.0f, 50.0f);
    // SoA vertices: x, y, z, w, then the varyings; some triangles collapse
    // to a line or a point so the culled paths run too.
    const size_t stride = kVertices + 16;
    std::vector<float> soa((4 + kVary) * stride, 0.0f);
    for (uint32_t v = 0; v < kVertices; ++v) {
      const float w = wd(rng);
      float x = ndc(rng), y = ndc(rng);
      if (seed % 2 == 0) {
        // Small triangles (the lanes' 32-bit path) with some larger ones
        // mixed into the same groups: vertices near the triangle's first.
        const uint32_t t = v / 3;
        const float reach = t % 5 == 0 ? 0.3f : t % 5 == 1 ? 0.002f : 0.08f;
        if (v % 3 != 0) {
          x = soa[0 * stride + 3 * t] / soa[3 * stride + 3 * t] + ndc(rng) * reach;
          y = soa[1 * stride + 3 * t] / soa[3 * stride + 3 * t] + ndc(rng) * reach;
        }
        // On a 2-pixel grid: horizontal and vertical edges, for the
        // top-left rule's ties.
        if (t % 5 == 3) x = std::round(x * 160.0f) / 160.0f, y = std::round(y * 90.0f) / 90.0f;
      }
      if (v % 3 == 2 && v % 7 == 0) x = soa[0 * stride + v - 1] / soa[3 * stride + v - 1], y = soa[1 * stride + v - 1] / soa[3 * stride + v - 1];
      soa[0 * stride + v] = x * w;
      soa[1 * stride + v] = y * w;
      soa[2 * stride + v] = ndc(rng) * 0.5f * w;
      soa[3 * stride + v] = w;
      for (uint32_t k = 0; k < kVary; ++k) soa[(4 + k) * stride + v] = val(rng);
    }
    SetupParams params;
    params.viewport = {.scale_x = 320, .offset_x = 320, .scale_y = -180, .offset_y = 180, .scale_z = 0.5f, .offset_z = 0.5f};
    params.scissor = {0, 0, 640, 360};
    params.cull = seed % 3 == 0 ? Cull::kBack : seed % 3 == 1 ? Cull::kFront : Cull::kNone;
    params.front_face = seed % 2 ? FrontFace::kClockwise : FrontFace::kCounterClockwise;
    params.varying_count = kVary;
    params.interp = interp;

    // The scalar reference, triangle by triangle.
    const uint32_t tris = kVertices / 3;
    std::vector<std::byte> expected(tris * record);
    std::vector<SetupResult> expected_results(tris);
    std::vector<float> varyings(kVertices * kVary);
    for (uint32_t t = 0; t < tris; ++t) {
      WinVertex wv[3];
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = 3 * t + uint32_t(k);
        float pos[4];
        for (int c = 0; c < 4; ++c) pos[c] = soa[size_t(c) * stride + v];
        for (uint32_t j = 0; j < kVary; ++j) varyings[v * kVary + j] = soa[(4 + j) * stride + v];
        wv[k] = to_window(pos, params.viewport, &varyings[v * kVary]);
      }
      expected_results[t] = setup_triangle(wv, params, true, nullptr,
                                           reinterpret_cast<TriangleSetup*>(expected.data() + t * record));
    }
    int emitted = 0;
    for (SetupResult r : expected_results) emitted += r == SetupResult::kEmitted;
    EXPECT_GT(emitted, 5);

    for (int64_t target : runnable_targets()) {
      SCOPED_TRACE(to_string(simd_target_of(target)));
      SetupGroupFn fn = setup_group_for(target);
      ASSERT_NE(fn, nullptr);
      for (uint32_t first = 0; first < tris; first += kSetupGroup) {
        SetupGroup g;
        g.vertices = soa.data();
        g.stride = stride;
        g.count = std::min<uint32_t>(kSetupGroup, tris - first - (first / kSetupGroup) % 3);  // ragged groups
        if (g.count == 0) continue;
        for (uint32_t i = 0; i < g.count; ++i)
          for (int k = 0; k < 3; ++k) g.slots[i][k] = 3 * (first + i) + uint32_t(k);
        std::vector<std::byte> got(g.count * record);
        SetupResult results[kSetupGroup];
        fn(g, params, got.data(), record, results);
        for (uint32_t i = 0; i < g.count; ++i) {
          ASSERT_EQ(int(results[i]), int(expected_results[first + i])) << "triangle " << first + i;
          if (results[i] != SetupResult::kEmitted) continue;
          ASSERT_EQ(std::memcmp(got.data() + i * record, expected.data() + (first + i) * record, record), 0)
              << "triangle " << first + i << " differs from the scalar setup";
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::detail
