// Property test of the rasterizer's integer edge arithmetic at its limits: a
// 16384 x 16384 R8 target and triangles whose vertices reach across the
// +-32768 px guard band (long edges on the 64-bit in-block path, thin slivers,
// edges through rows of pixel centres), drawn through the Device with the
// Solid shader and compared pixel by pixel with an exact int64 edge-function
// reference written here, evaluated row by row as a span per row.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "support/reference_raster.hpp"
#include "support/render_helpers.hpp"
#include "support/test_shaders.hpp"

namespace tessera::test {
namespace {

constexpr uint32_t kSize = 16384;

// Vertex placement is exact: every window coordinate below is a multiple of
// 1/256 with |v| < 2^15. With w = 1 and window_to_clip(16384, 16384) the
// vertex shader forms x * 2^-13 (a power-of-two scale, exact) plus zeros
// plus -1: a multiple of 2^-21 below 5 in magnitude, 24 significant bits at
// most, so exact in float in any summation order (fused or not); y likewise
// with -2^-13 and +1. The viewport then computes clip * 8192 + 8192 =
// (v - 8192) + 8192: multiples of 2^-8 below 2^16, again exact. So the
// device snaps exactly v * 256, the integers the reference below uses.
struct Triangle {
  const char* name;
  std::array<std::array<double, 2>, 3> v;
};

// Triangles drawn in one pass: each pass clears, renders and is read back
// whole (256 MiB), so triangles that barely overlap share a pass and the
// reference is their union, row by row.
struct PassCase {
  std::vector<Triangle> triangles;
};

const PassCase kPasses[] = {
    // Spanning the guard band: every edge over 10900 px (64-bit path).
    {{{"guard-band wide", {{{-30000, -28000}, {32000, 100}, {500, 31000}}}}}},
    {{
        // Slivers under 3.25 px across and some 63000 px long: a few
        // pixels per column (row) across the whole target.
        {"horizontal sliver", {{{-31000.5, 8000.25}, {31999.75, 8003.5}, {-31000.5, 8001.0}}}},
        {"vertical sliver", {{{8000.125, -31000.0}, {8002.375, 31999.0}, {8001.0, -31000.0}}}},
        {"diagonal sliver", {{{-30000.0, -29999.5}, {31000.25, 31001.0}, {-29998.5, -30000.0}}}},
        // Every edge under 10922 px of |dx| + |dy|: the 32-bit in-block path.
        {"32-bit path", {{{100.5, 200.25}, {7000.75, 1500.5}, {3000.125, 6800.0}}}},
        // Every edge between 10923 and 21845 px of |dx| + |dy|: just past the
        // 32-bit limit, where a limit off by a factor of two would overflow.
        {"just past 32 bits", {{{1000.25, 1000.5}, {12500.75, 2000.125}, {3000.5, 12000.0}}}},
        // Vertices at the far ends of the guard band with 1/256 fractions;
        // the long edge (|A|, |B| near 2^24) cuts the target's top-left
        // corner (x + y < about 1000).
        {"guard-band corners", {{{32000.99609375, -31000.5}, {-31000.0, 32000.00390625}, {-32000.0, -32000.0}}}},
    }},
    // Edges through pixel centres over the whole target: column 0 and row 0
    // lie on the left and top edges (in), the diagonal centres with
    // px + py = 16383 on the right edge (out), at 64-bit edge lengths.
    {{{"centres on long edges", {{{0.5, 0.5}, {16383.5, 0.5}, {0.5, 16383.5}}}}}},
};

int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }  // b > 0
int64_t ceil_div(int64_t a, int64_t b) { return -floor_div(-a, b); }

// The exact reference: snapped positions X = 256 x (exact here), oriented so
// that twice the area is positive; edge i -> j is
//   E(x, y) = (Xj - Xi) (y - Yi) - (Yj - Yi) (x - Xi)   (> 0 inside),
// and a centre with E == 0 is in only on a top-left edge (dy < 0, or dy == 0
// and dx > 0, y pointing down). On row py, with x = 256 px + 128, E is
// linear in px, so each edge bounds px from one side: the covered pixels
// form one span [lo, hi]. All products stay below 2^49.
struct Span {
  int64_t lo, hi;  // inclusive; empty when lo > hi
};

class ExactTriangle {
 public:
  explicit ExactTriangle(const Triangle& t) {
    for (int i = 0; i < 3; ++i) x_[i] = ref_snap(t.v[i][0]), y_[i] = ref_snap(t.v[i][1]);
    const int64_t area2 = (x_[1] - x_[0]) * (y_[2] - y_[0]) - (x_[2] - x_[0]) * (y_[1] - y_[0]);
    if (area2 < 0) std::swap(x_[1], x_[2]), std::swap(y_[1], y_[2]);
  }

  Span row(int64_t py) const {
    Span s{0, int64_t(kSize) - 1};
    const int64_t cy = py * 256 + 128;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      const int64_t dx = x_[j] - x_[i], dy = y_[j] - y_[i];
      const int64_t bias = (dy < 0 || (dy == 0 && dx > 0)) ? 0 : 1;
      // E - bias = k - 256 dy px, with k the value at px = 0.
      const int64_t k = dx * (cy - y_[i]) - dy * (128 - x_[i]) - bias;
      if (dy == 0) {
        if (k < 0) return Span{1, 0};
      } else if (dy > 0) {
        s.hi = std::min(s.hi, floor_div(k, 256 * dy));
      } else {
        s.lo = std::max(s.lo, ceil_div(-k, -256 * dy));
      }
    }
    return s;
  }

 private:
  int64_t x_[3], y_[3];
};

TEST(EdgeArithmetic, GuardBandTrianglesMatchExactEdgeFunctions) {
#ifndef NDEBUG
  GTEST_SKIP() << "Release only";
#endif
  auto created = Device::create({});
  ASSERT_TRUE(bool(created)) << created.error().message;
  Device dev = std::move(*created);
  auto target = dev.create_texture({.width = kSize, .height = kSize, .format = Format::kR8_UNORM});
  ASSERT_TRUE(bool(target)) << target.error().message;
  std::vector<std::byte> pixels(size_t(kSize) * kSize);

  uint64_t covered_total = 0;
  std::vector<uint8_t> expected(kSize);
  for (const PassCase& pc : kPasses) {
    SCOPED_TRACE(pc.triangles.front().name);
    TestUniforms u;
    u.mvp = window_to_clip(kSize, kSize);  // colour (1, 1, 1, 1), params.x = 0: R = 255
    std::vector<float> verts;
    for (const Triangle& t : pc.triangles)
      for (const auto& p : t.v) verts.insert(verts.end(), {float(p[0]), float(p[1]), 0.0f, 1.0f});
    auto vb = dev.create_buffer({std::as_bytes(std::span(verts))});
    ASSERT_TRUE(bool(vb)) << vb.error().message;
    PipelineDesc pd;
    pd.bindings[0].stride = 4 * sizeof(float);
    auto pipe = dev.create_pipeline(Solid_program(), pd);
    ASSERT_TRUE(bool(pipe)) << pipe.error().message;

    PassDesc pass;
    pass.color[0] = {.texture = *target, .clear = true, .clear_color = {0, 0, 0, 0}};
    ASSERT_TRUE(bool(dev.begin_pass(pass)));
    DrawDesc dd;
    dd.vertex_buffers[0] = {*vb, 0};
    dd.count = uint32_t(verts.size() / 4);
    dd.uniforms = as_bytes(u);
    ASSERT_TRUE(bool(dev.draw(*pipe, dd)));
    ASSERT_TRUE(bool(dev.end_pass()));
    ASSERT_TRUE(bool(dev.read_texture(*target, pixels)));
    (void)dev.destroy(*pipe);
    (void)dev.destroy(*vb);

    std::vector<ExactTriangle> exact;
    std::vector<RefTriangle> refs;
    for (const Triangle& t : pc.triangles) {
      exact.emplace_back(t);
      RefTriangle ref;
      for (int i = 0; i < 3; ++i) ref.v[i].x = t.v[i][0], ref.v[i].y = t.v[i][1];
      refs.push_back(ref);
    }
    int bad_rows = 0;
    std::vector<uint64_t> covered(pc.triangles.size(), 0);
    for (int64_t py = 0; py < int64_t(kSize) && bad_rows < 5; ++py) {
      std::fill(expected.begin(), expected.end(), uint8_t(0));
      for (size_t k = 0; k < exact.size(); ++k) {
        const Span s = exact[k].row(py);
        if (s.lo > s.hi) continue;
        covered[k] += uint64_t(s.hi - s.lo + 1);
        std::fill(expected.begin() + s.lo, expected.begin() + s.hi + 1, uint8_t(255));
        // The reference rasterizer (128-bit, per pixel) agrees at the
        // span's ends, so this reference cannot drift from the conventions.
        const int lo = int(s.lo), hi = int(s.hi), y = int(py);
        ASSERT_TRUE(ref_covers(refs[k], lo, y) && ref_covers(refs[k], hi, y)) << pc.triangles[k].name << " row " << py;
        ASSERT_FALSE(lo > 0 && ref_covers(refs[k], lo - 1, y)) << pc.triangles[k].name << " row " << py;
        ASSERT_FALSE(hi + 1 < int(kSize) && ref_covers(refs[k], hi + 1, y)) << pc.triangles[k].name << " row " << py;
      }
      const auto* row = reinterpret_cast<const uint8_t*>(pixels.data()) + size_t(py) * kSize;
      if (std::memcmp(row, expected.data(), kSize) != 0) {
        const auto diff = std::mismatch(expected.begin(), expected.end(), row);
        ++bad_rows;
        ADD_FAILURE() << "row " << py << ": pixel " << (diff.first - expected.begin()) << " is " << int(*diff.second)
                      << ", exact edge functions say " << int(*diff.first);
      }
    }
    for (size_t k = 0; k < covered.size(); ++k) {
      EXPECT_GT(covered[k], 0u) << pc.triangles[k].name;
      covered_total += covered[k];
    }
  }
  EXPECT_GT(covered_total, uint64_t(kSize) * kSize / 2);
}

}  // namespace
}  // namespace tessera::test
