// The drawing helpers' geometry (workbench/render/draw.h): segments clipped to a box by hand
// computed parameters, dashed and solid polylines cut to what is visible with the dash
// pattern of the whole line, and work bounded by the visible length, whatever the length
// outside (a 1 km dashed ray at a magnification of 10^5 px/m used to take minutes).
#include "workbench/render/draw.h"

#include <gtest/gtest.h>

#include <cmath>

namespace beams::render {
namespace {

using Eigen::Vector2d;

TEST(ClipSegment, KeepsThePartInsideTheBox) {
  double t0 = -1, t1 = -1;
  // from (-1, 0.5) to (3, 0.5) through the unit box: x in [0, 1] is t in [0.25, 0.5].
  ASSERT_TRUE(ClipSegment({-1, 0.5}, {3, 0.5}, {0, 0}, {1, 1}, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.25);
  EXPECT_DOUBLE_EQ(t1, 0.5);
  // a diagonal entering through the bottom and leaving through the right side.
  ASSERT_TRUE(ClipSegment({0.5, -0.5}, {2.5, 1.5}, {0, 0}, {1, 1}, &t0, &t1));
  EXPECT_DOUBLE_EQ(t0, 0.25);  // y = 0
  EXPECT_DOUBLE_EQ(t1, 0.25);  // x = 1 at the same point: the corner (1, 0)
  // inside: untouched; outside or parallel and off: none.
  ASSERT_TRUE(ClipSegment({0.2, 0.2}, {0.8, 0.9}, {0, 0}, {1, 1}, &t0, &t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(t1, 1.0);
  EXPECT_FALSE(ClipSegment({2, 0}, {3, 1}, {0, 0}, {1, 1}, &t0, &t1));
  EXPECT_FALSE(ClipSegment({-1, 2}, {3, 2}, {0, 0}, {1, 1}, &t0, &t1));
}

TEST(VisiblePieces, SolidLineIsCutAtTheBox) {
  const auto pieces = VisiblePieces({{-1, 0.5}, {0.5, 0.5}, {0.5, 3}}, 0.0, 0.0, {0, 0}, {1, 1});
  // one run: (0, 0.5) -> corner (0.5, 0.5) -> (0.5, 1).
  ASSERT_EQ(pieces.size(), 1u);
  ASSERT_EQ(pieces[0].size(), 3u);
  EXPECT_NEAR((pieces[0][0] - Vector2d(0, 0.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((pieces[0][1] - Vector2d(0.5, 0.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((pieces[0][2] - Vector2d(0.5, 1)).norm(), 0, 1e-12);
}

TEST(VisiblePieces, DashesKeepThePatternOfTheWholeLine) {
  // dashes 0.3 on, 0.2 off from x = -1: on over [-1, -0.7], [-0.5, -0.2], [0, 0.3], [0.5, 0.8], ...
  const auto pieces = VisiblePieces({{-1, 0.5}, {4, 0.5}}, 0.3, 0.2, {0.1, 0}, {1.1, 1});
  // inside x in [0.1, 1.1]: [0.1, 0.3], [0.5, 0.8], [1.0, 1.1].
  ASSERT_EQ(pieces.size(), 3u);
  const double expected[3][2] = {{0.1, 0.3}, {0.5, 0.8}, {1.0, 1.1}};
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(pieces[k].size(), 2u);
    EXPECT_NEAR(pieces[k][0].x(), expected[k][0], 1e-12) << k;
    EXPECT_NEAR(pieces[k][1].x(), expected[k][1], 1e-12) << k;
  }
}

TEST(VisiblePieces, ADashRunsRoundACorner) {
  // 0.6 on from the start: the first dash turns the corner at (0.5, 0).
  const auto pieces = VisiblePieces({{0, 0}, {0.5, 0}, {0.5, 1}}, 0.6, 0.4, {-1, -1}, {2, 2});
  ASSERT_EQ(pieces.size(), 2u);
  ASSERT_EQ(pieces[0].size(), 3u);
  EXPECT_NEAR((pieces[0][2] - Vector2d(0.5, 0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR(pieces[1].front().y(), 0.5, 1e-12);  // next dash from length 1.0
}

TEST(VisiblePieces, WorkIsBoundedByWhatIsVisible) {
  // a 1 km ray with 10 um dashes through a 1 mm box: about 50 dashes, not 5e7.
  const auto pieces = VisiblePieces({{0, 0}, {1000, 0}}, 10e-6, 10e-6, {500, -0.001}, {500.001, 0.001});
  EXPECT_GE(pieces.size(), 49u);
  EXPECT_LE(pieces.size(), 51u);
  // nothing inside, nothing drawn; degenerate dash lengths draw solid, never loop.
  EXPECT_TRUE(VisiblePieces({{0, 0}, {1000, 0}}, 1e-6, 1e-6, {0, 1}, {1, 2}).empty());
  EXPECT_EQ(VisiblePieces({{0, 0}, {1, 0}}, -0.1, -0.1, {-1, -1}, {2, 2}).size(), 1u);
  EXPECT_EQ(VisiblePieces({{0, 0}, {1, 0}}, NAN, 0.1, {-1, -1}, {2, 2}).size(), 1u);
}

}  // namespace
}  // namespace beams::render
