// Tests of the reference rasterizer itself (tests/support/reference_raster),
// the referee of the pipeline's rasterizer tests: hand-built cases whose
// answer follows from the conventions alone (pixel centres on edges, the
// top-left rule, snapping, interpolation modes), and a seeded mesh property.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "support/reference_raster.hpp"

namespace tessera::test {
namespace {

RefVertex vtx(double x, double y, std::vector<double> attrs = {}, double w = 1.0, double z = 0.0) {
  RefVertex v;
  v.x = x;
  v.y = y;
  v.z = z;
  v.w = w;
  v.attrs = std::move(attrs);
  return v;
}

RefTriangle tri(RefVertex a, RefVertex b, RefVertex c) { return RefTriangle{{a, b, c}}; }

// The same triangle wound the other way, vertex 0 unchanged.
RefTriangle reversed(const RefTriangle& t) { return tri(t.v[0], t.v[2], t.v[1]); }

std::optional<RefFragment> fragment_at(const std::vector<RefFragment>& frags, int x, int y) {
  for (const RefFragment& f : frags) {
    if (f.x == x && f.y == y) return f;
  }
  return std::nullopt;
}

// The covered pixels of an 8 x 8 grid as rows of '#' and '.', for failure
// messages a reader can compare with the drawing in each test.
std::string coverage_picture(const RefTriangle& t) {
  std::string s;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) s += ref_covers(t, x, y) ? '#' : '.';
    s += '\n';
  }
  return s;
}

// ---- Snapping ----

TEST(RefSnap, RoundsToTheNearest256thWithHalvesUp) {
  EXPECT_EQ(ref_snap(0.0), 0);
  EXPECT_EQ(ref_snap(-0.0), 0);
  EXPECT_EQ(ref_snap(1.0), 256);
  EXPECT_EQ(ref_snap(1.5), 384);
  EXPECT_EQ(ref_snap(-2.25), -576);
  EXPECT_EQ(ref_snap(0.5 / 256), 1);    // half a step rounds up
  EXPECT_EQ(ref_snap(-0.5 / 256), 0);   // and so does minus half a step
  EXPECT_EQ(ref_snap(0.49 / 256), 0);
  EXPECT_EQ(ref_snap(-0.51 / 256), -1);
  EXPECT_EQ(ref_snap(1e6), 256000000);
}

// ---- Coverage: pixel centres exactly on edges ----
//
// Vertices on pixel centres (k + 0.5) put whole rows and columns of centres
// on the edges. In the pictures below, x grows right and y down.

// Right angle at the top left:   (1.5,1.5) ----- (5.5,1.5)
//                                    |          /
//                                    |       /
//                                (1.5,5.5)
// The horizontal edge is a top edge and the vertical one a left edge, so
// centres on them are in; centres on the hypotenuse (x + y = 7, the
// bottom-right edge) are out.
TEST(RefCovers, CentresOnTopAndLeftEdgesAreInOnTheHypotenuseOut) {
  const RefTriangle t = tri(vtx(1.5, 1.5), vtx(5.5, 1.5), vtx(1.5, 5.5));
  const std::string picture = coverage_picture(t);
  const std::string expected =
      "........\n"
      ".####...\n"
      ".###....\n"
      ".##.....\n"
      ".#......\n"
      "........\n"
      "........\n"
      "........\n";
  EXPECT_EQ(picture, expected);
  EXPECT_TRUE(ref_covers(t, 2, 1)) << "centre (2.5, 1.5) on the top edge";
  EXPECT_TRUE(ref_covers(t, 1, 3)) << "centre (1.5, 3.5) on the left edge";
  EXPECT_TRUE(ref_covers(t, 1, 1)) << "the top-left vertex, on both";
  EXPECT_FALSE(ref_covers(t, 3, 3)) << "centre (3.5, 3.5) on the hypotenuse";
  EXPECT_FALSE(ref_covers(t, 5, 1)) << "vertex (5.5, 1.5): top edge meets the hypotenuse";
  EXPECT_FALSE(ref_covers(t, 1, 5)) << "vertex (1.5, 5.5): left edge meets the hypotenuse";
  EXPECT_TRUE(ref_covers(t, 2, 3)) << "centre (2.5, 3.5), strictly inside";
}

// Right angle at the bottom right:             (5.5,1.5)
//                                            /    |
//                                         /       |
//                               (1.5,5.5) ----- (5.5,5.5)
// The vertical edge is a right edge and the horizontal one a bottom edge:
// centres on them are out. The hypotenuse is now a left edge: in.
TEST(RefCovers, CentresOnBottomAndRightEdgesAreOutOnTheHypotenuseIn) {
  const RefTriangle t = tri(vtx(5.5, 1.5), vtx(5.5, 5.5), vtx(1.5, 5.5));
  const std::string expected =
      "........\n"
      "........\n"
      "....#...\n"
      "...##...\n"
      "..###...\n"
      "........\n"
      "........\n"
      "........\n";
  EXPECT_EQ(coverage_picture(t), expected);
  EXPECT_FALSE(ref_covers(t, 5, 3)) << "centre (5.5, 3.5) on the right edge";
  EXPECT_FALSE(ref_covers(t, 3, 5)) << "centre (3.5, 5.5) on the bottom edge";
  EXPECT_FALSE(ref_covers(t, 5, 5)) << "the bottom-right vertex";
  EXPECT_TRUE(ref_covers(t, 3, 3)) << "centre (3.5, 3.5) on the hypotenuse";
  EXPECT_TRUE(ref_covers(t, 4, 4)) << "centre (4.5, 4.5) on the hypotenuse";
}

// A flat top and a flat bottom: the horizontal edge with the interior below
// it is a top edge (in), with the interior above it a bottom edge (out).
TEST(RefCovers, HorizontalEdgesAreInOnlyWhenTheyAreTopEdges) {
  const RefTriangle flat_top = tri(vtx(1.5, 1.5), vtx(5.5, 1.5), vtx(3.5, 5.5));
  const RefTriangle flat_bottom = tri(vtx(1.5, 5.5), vtx(3.5, 1.5), vtx(5.5, 5.5));
  for (int x = 2; x <= 4; ++x) {
    EXPECT_TRUE(ref_covers(flat_top, x, 1)) << "centre (" << x << ".5, 1.5) on a top edge";
    EXPECT_FALSE(ref_covers(flat_bottom, x, 5)) << "centre (" << x << ".5, 5.5) on a bottom edge";
  }
  EXPECT_TRUE(ref_covers(flat_top, 3, 3));
  EXPECT_TRUE(ref_covers(flat_bottom, 3, 3));
}

TEST(RefCovers, CoverageDoesNotDependOnWinding) {
  const std::vector<RefTriangle> cases = {
      tri(vtx(1.5, 1.5), vtx(5.5, 1.5), vtx(1.5, 5.5)),
      tri(vtx(5.5, 1.5), vtx(5.5, 5.5), vtx(1.5, 5.5)),
      tri(vtx(0.3, 7.1), vtx(3.9, 0.2), vtx(7.7, 4.4)),
  };
  for (const RefTriangle& t : cases) {
    const std::string picture = coverage_picture(t);
    EXPECT_NE(picture.find('#'), std::string::npos) << "covers nothing:\n" << picture;
    EXPECT_EQ(coverage_picture(reversed(t)), picture);
    EXPECT_EQ(coverage_picture(tri(t.v[1], t.v[2], t.v[0])), picture);
  }
}

// The top edge of the first triangle runs along y = 1.5, through the
// centres of row 1. Moved down by one 1/256 step the centres are above it;
// moved by less than half a step it snaps back onto them.
TEST(RefCovers, DecisionsUseSnappedPositions) {
  auto with_top_at = [](double y) { return tri(vtx(1.5, y), vtx(5.5, y), vtx(1.5, 5.5)); };
  EXPECT_TRUE(ref_covers(with_top_at(1.5), 2, 1));
  EXPECT_FALSE(ref_covers(with_top_at(1.5 + 1.0 / 256), 2, 1));
  EXPECT_TRUE(ref_covers(with_top_at(1.5 + 0.4 / 256), 2, 1));
  EXPECT_TRUE(ref_covers(with_top_at(1.5 - 1.0 / 256), 2, 1));
  EXPECT_FALSE(ref_covers(with_top_at(1.5 - 1.0 / 256), 2, 0));
}

TEST(RefCovers, ZeroAreaCoversNothing) {
  const RefTriangle collinear = tri(vtx(0.5, 0.5), vtx(3.5, 3.5), vtx(6.5, 6.5));
  const RefTriangle point = tri(vtx(2.5, 2.5), vtx(2.5, 2.5), vtx(2.5, 2.5));
  // Distinct doubles that snap to one position.
  const RefTriangle tiny = tri(vtx(2.5, 2.5), vtx(2.5 + 1e-4, 2.5), vtx(2.5, 2.5 + 1e-4));
  for (const RefTriangle& t : {collinear, point, tiny}) {
    EXPECT_EQ(coverage_picture(t).find('#'), std::string::npos) << coverage_picture(t);
    EXPECT_TRUE(ref_rasterize(t, {}, 8, 8).empty());
  }
}

// ---- Coverage: shared edges ----

// A square split along a diagonal that passes exactly through the centres
// (k + 0.5, k + 0.5): each of those belongs to exactly one of the two.
TEST(RefCoverageCount, TwoTrianglesOfASquareCoverEachPixelOnce) {
  const RefVertex a = vtx(0, 0), b = vtx(8, 0), c = vtx(8, 8), d = vtx(0, 8);
  for (bool flip_winding : {false, true}) {
    for (bool other_diagonal : {false, true}) {
      std::vector<RefTriangle> tris = other_diagonal
                                          ? std::vector<RefTriangle>{tri(a, b, d), tri(b, c, d)}
                                          : std::vector<RefTriangle>{tri(a, b, c), tri(a, c, d)};
      if (flip_winding) tris[1] = reversed(tris[1]);
      const std::vector<int> count = ref_coverage_count(tris, 10, 10);
      ASSERT_EQ(count.size(), 100u);
      for (int y = 0; y < 10; ++y) {
        for (int x = 0; x < 10; ++x) {
          EXPECT_EQ(count[size_t(y) * 10 + size_t(x)], (x < 8 && y < 8) ? 1 : 0)
              << "pixel (" << x << ", " << y << "), flip " << flip_winding << ", other diagonal "
              << other_diagonal;
        }
      }
    }
  }
}

// A mesh tiling the whole image: border vertices on the image frame,
// interior vertices jittered to arbitrary (non-grid) positions, each cell
// split on a random diagonal and each triangle given a random winding. Every
// pixel centre lies strictly inside the frame, so each is covered once.
TEST(RefCoverageCount, JitteredMeshCoversEachPixelExactlyOnce) {
  constexpr int kWidth = 40, kHeight = 30, kCells = 6;
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    // Under a quarter of a cell each way keeps every cell a convex quad, so
    // either diagonal splits it into two triangles inside it.
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    std::vector<RefVertex> grid;
    for (int j = 0; j <= kCells; ++j) {
      for (int i = 0; i <= kCells; ++i) {
        double x = double(kWidth) * i / kCells;
        double y = double(kHeight) * j / kCells;
        if (i > 0 && i < kCells) x += jitter(rng) * kWidth / kCells;
        if (j > 0 && j < kCells) y += jitter(rng) * kHeight / kCells;
        grid.push_back(vtx(x, y));
      }
    }
    auto at = [&](int i, int j) { return grid[size_t(j) * (kCells + 1) + size_t(i)]; };
    std::vector<RefTriangle> tris;
    for (int j = 0; j < kCells; ++j) {
      for (int i = 0; i < kCells; ++i) {
        const RefVertex p00 = at(i, j), p10 = at(i + 1, j), p01 = at(i, j + 1),
                        p11 = at(i + 1, j + 1);
        if (rng() & 1) {
          tris.push_back(tri(p00, p10, p11));
          tris.push_back(tri(p00, p11, p01));
        } else {
          tris.push_back(tri(p00, p10, p01));
          tris.push_back(tri(p10, p11, p01));
        }
      }
    }
    for (RefTriangle& t : tris) {
      if (rng() & 1) t = reversed(t);
    }
    const std::vector<int> count = ref_coverage_count(tris, kWidth, kHeight);
    int wrong = 0;
    for (size_t p = 0; p < count.size(); ++p) {
      if (count[p] != 1 && wrong++ < 5) {
        ADD_FAILURE() << "pixel (" << p % kWidth << ", " << p / kWidth << ") covered "
                      << count[p] << " times";
      }
    }
    EXPECT_EQ(wrong, 0);
  }
}

TEST(RefRasterize, KeepsOnlyPixelsInsideTheImage) {
  // Covers the whole 4 x 3 image and much outside it.
  const RefTriangle t = tri(vtx(-3, -2), vtx(20, -2), vtx(-3, 30));
  const std::vector<RefFragment> frags = ref_rasterize(t, {}, 4, 3);
  EXPECT_EQ(frags.size(), 12u);
  for (const RefFragment& f : frags) {
    EXPECT_TRUE(f.x >= 0 && f.x < 4 && f.y >= 0 && f.y < 3) << f.x << ", " << f.y;
  }
  EXPECT_TRUE(ref_covers(t, -1, -1)) << "outside the image but inside the triangle";
}

// ---- Interpolation ----

// v0 = (0, 0), v1 = (16, 0), v2 = (0, 16); at the centre (7.5, 0.5) of pixel
// (7, 0) the barycentrics are l1 = 7.5/16, l2 = 0.5/16, l0 = 1/2. With the
// attribute (0, 1, 0) and w = (1, 3, 1):
//   no perspective: l1 = 15/32
//   smooth:         (l1 / 3) / (l0 + l1 / 3 + l2) = (5/32) / (22/32) = 5/22
TEST(RefRasterize, SmoothIsPerspectiveCorrectAndNoPerspectiveIsLinear) {
  const RefTriangle t =
      tri(vtx(0, 0, {0, 0}, 1.0), vtx(16, 0, {1, 1}, 3.0), vtx(0, 16, {0, 0}, 1.0));
  const std::vector<RefFragment> frags =
      ref_rasterize(t, {RefInterp::Smooth, RefInterp::NoPerspective}, 16, 16);
  const std::optional<RefFragment> f = fragment_at(frags, 7, 0);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->attrs[0], 5.0 / 22.0, 1e-15);
  EXPECT_NEAR(f->attrs[1], 15.0 / 32.0, 1e-15);

  // The same with the winding reversed: values follow the vertices.
  const std::optional<RefFragment> r = fragment_at(
      ref_rasterize(reversed(t), {RefInterp::Smooth, RefInterp::NoPerspective}, 16, 16), 7, 0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->attrs[0], 5.0 / 22.0, 1e-15);
  EXPECT_NEAR(r->attrs[1], 15.0 / 32.0, 1e-15);

  // In general smooth = l1 / (3 - 2 l1), below the linear l1 wherever
  // 0 < l1 < 1, which holds at every covered centre of this triangle.
  ASSERT_GT(frags.size(), 100u);
  for (const RefFragment& g : frags) {
    EXPECT_LT(g.attrs[0], g.attrs[1] - 1e-3) << "pixel (" << g.x << ", " << g.y << ")";
    EXPECT_NEAR(g.attrs[0], g.attrs[1] / (3.0 - 2.0 * g.attrs[1]), 1e-12);
  }
}

TEST(RefRasterize, SmoothEqualsNoPerspectiveWhenWIsConstant) {
  const double w = 2.5;
  const RefTriangle t = tri(vtx(0.7, 1.2, {3.0, -1.0}, w), vtx(14.2, 2.9, {-2.0, 5.0}, w),
                            vtx(4.4, 13.6, {0.5, 9.0}, w));
  const std::vector<RefFragment> smooth =
      ref_rasterize(t, {RefInterp::Smooth, RefInterp::Smooth}, 16, 16);
  const std::vector<RefFragment> linear =
      ref_rasterize(t, {RefInterp::NoPerspective, RefInterp::NoPerspective}, 16, 16);
  ASSERT_EQ(smooth.size(), linear.size());
  ASSERT_GT(smooth.size(), 40u);
  for (size_t i = 0; i < smooth.size(); ++i) {
    ASSERT_EQ(smooth[i].x, linear[i].x);
    ASSERT_EQ(smooth[i].y, linear[i].y);
    for (size_t a = 0; a < 2; ++a) EXPECT_NEAR(smooth[i].attrs[a], linear[i].attrs[a], 1e-12);
  }
}

// Interpolating a constant gives that constant in every mode, whatever w.
TEST(RefRasterize, ConstantAttributesStayConstant) {
  const RefTriangle t =
      tri(vtx(0, 0, {4.25}, 0.1), vtx(16, 0, {4.25}, 7.0), vtx(0, 16, {4.25}, 2.0));
  for (RefInterp mode : {RefInterp::Smooth, RefInterp::NoPerspective, RefInterp::Flat}) {
    for (const RefFragment& f : ref_rasterize(t, {mode}, 16, 16)) {
      EXPECT_NEAR(f.attrs[0], 4.25, 1e-12) << "pixel (" << f.x << ", " << f.y << ")";
    }
  }
}

// At a pixel centre that is a vertex, every mode gives that vertex's value
// (flat: vertex 0's, which is this vertex).
TEST(RefRasterize, AVertexOnAPixelCentreGetsItsOwnValues) {
  const RefTriangle t = tri(vtx(1.5, 1.5, {10, 20}, 2.0, 0.25), vtx(9.5, 1.5, {30, 40}, 5.0, 0.5),
                            vtx(1.5, 9.5, {50, 60}, 1.0, 0.75));
  const std::optional<RefFragment> f =
      fragment_at(ref_rasterize(t, {RefInterp::Smooth, RefInterp::NoPerspective}, 16, 16), 1, 1);
  ASSERT_TRUE(f.has_value()) << "the top-left vertex's pixel is covered";
  EXPECT_NEAR(f->attrs[0], 10.0, 1e-12);
  EXPECT_NEAR(f->attrs[1], 20.0, 1e-12);
  EXPECT_NEAR(f->z, 0.25, 1e-15);
}

TEST(RefRasterize, FlatUsesVertexZero) {
  const RefTriangle t =
      tri(vtx(0, 0, {3.0}, 1.0), vtx(12, 1, {7.0}, 2.0), vtx(2, 12, {11.0}, 4.0));
  const std::vector<RefTriangle> variants = {t, reversed(t)};
  for (const RefTriangle& v : variants) {
    const std::vector<RefFragment> frags = ref_rasterize(v, {RefInterp::Flat}, 16, 16);
    ASSERT_GT(frags.size(), 20u);
    for (const RefFragment& f : frags) EXPECT_EQ(f.attrs[0], 3.0);
  }
  // Rotating the vertex order makes another vertex the provoking one.
  for (const RefFragment& f : ref_rasterize(tri(t.v[1], t.v[2], t.v[0]), {RefInterp::Flat}, 16, 16)) {
    EXPECT_EQ(f.attrs[0], 7.0);
  }
}

// Depth is interpolated in screen space even when w varies: at pixel (7, 0)
// of the triangle above, z = (0, 1, 0) gives l1 = 15/32, not 5/22.
TEST(RefRasterize, DepthIsLinearInScreenSpace) {
  const RefTriangle t = tri(vtx(0, 0, {}, 1.0, 0.0), vtx(16, 0, {}, 3.0, 1.0),
                            vtx(0, 16, {}, 1.0, 0.0));
  const std::optional<RefFragment> f = fragment_at(ref_rasterize(t, {}, 16, 16), 7, 0);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->z, 15.0 / 32.0, 1e-15);
}

}  // namespace
}  // namespace tessera::test
