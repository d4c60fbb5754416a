// The drawing helpers' geometry (workbench/render/draw.h): segments clipped to a box by hand
// computed parameters, dashed and solid polylines cut to what is visible with the dash
// pattern of the whole line, and work bounded by the visible length, whatever the length
// outside (a 1 km dashed ray at a magnification of 10^5 px/m used to take minutes); the
// view's metres-to-pixels frame by hand (table corners and beacons for a given rectangle and
// scale, wide and tall), checked against where the off-screen renderer puts a mark; arcs;
// text measured, moved into its view or left out.
#include "workbench/render/draw.h"

#include <gtest/gtest.h>
#include <vtkGenericOpenGLRenderWindow.h>

#include <cmath>

#include "tests/render_test_util.h"
#include "workbench/render/offscreen.h"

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

TEST(Arc, PointsOnTheCircleFromStartToEnd) {
  // a quarter circle of radius 2 round (1, 1) in two segments.
  const std::vector<Vector2d> pts = Arc({1, 1}, 2.0, 0.0, M_PI / 2, 2);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_NEAR((pts[0] - Vector2d(3, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((pts[1] - Vector2d(1 + std::sqrt(2.0), 1 + std::sqrt(2.0))).norm(), 0, 1e-12);
  EXPECT_NEAR((pts[2] - Vector2d(1, 3)).norm(), 0, 1e-12);
  // clockwise when a1 < a0.
  EXPECT_NEAR((Arc({0, 0}, 1.0, 0.0, -M_PI / 2, 1)[1] - Vector2d(0, -1)).norm(), 0, 1e-12);
}

// a window of 400 x 300 pixels with one view in it.
class ViewFrame : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(window_.Init(400, 300, &why_)) << why_; }
  OffscreenWindow window_;
  std::string why_;
};

TEST_F(ViewFrame, TableCornersAndBeaconsSitWhereTheScaleSays) {
  // a 300 x 200 px rectangle at (50, 20) showing (1.5, 1) m at its centre, 100 px/m: the
  // 3 m x 2 m table fills it exactly, a beacon 62 mm outside a corner is 6.2 px outside.
  View v(window_.window(), 400, 300, PixelRect{50, 20, 300, 200}, {1.5, 1.0}, 100.0, Rgb{1, 1, 1});
  EXPECT_NEAR((v.ToPx({0, 0}) - Vector2d(0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((v.ToPx({3, 2}) - Vector2d(300, 200)).norm(), 0, 1e-12);
  EXPECT_NEAR((v.ToPx({3, 0}) - Vector2d(300, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((v.ToPx({-0.062, 2.062}) - Vector2d(-6.2, 206.2)).norm(), 0, 1e-9);
  EXPECT_NEAR((v.ToPx({3.062, 1.0}) - Vector2d(306.2, 100)).norm(), 0, 1e-9);
  EXPECT_NEAR((v.min_m() - Vector2d(0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((v.max_m() - Vector2d(3, 2)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(v.M(50.0), 0.5);
  EXPECT_DOUBLE_EQ(v.px_per_m(), 100.0);
}

TEST_F(ViewFrame, ATallViewKeepsOneScaleOnBothAxes) {
  // 100 x 300 px at 100 px/m: 1 m wide and 3 m high, never stretched to a shape.
  View v(window_.window(), 400, 300, PixelRect{0, 0, 100, 300}, {1.5, 1.0}, 100.0, Rgb{1, 1, 1});
  EXPECT_NEAR((v.min_m() - Vector2d(1.0, -0.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((v.max_m() - Vector2d(2.0, 2.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((v.ToPx({1.0, 0.0}) - Vector2d(0, 50)).norm(), 0, 1e-12);
}

// the centre of the pixels of colour (r, g, b) in window pixels from the bottom left; the
// number found in *count.
Vector2d ColourCentre(const RgbaImage& img, int r, int g, int b, int* count) {
  Vector2d sum(0, 0);
  *count = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.at(x, y);
      if (std::abs(p[0] - r) > 8 || std::abs(p[1] - g) > 8 || std::abs(p[2] - b) > 8) continue;
      sum += Vector2d(x + 0.5, img.height - y - 0.5);
      ++*count;
    }
  return *count > 0 ? Vector2d(sum / *count) : sum;
}

TEST_F(ViewFrame, TheRendererDrawsAMarkAtItsPixel) {
  // a wide view and a tall one side by side; a 6 px square in each at a table point.
  View wide(window_.window(), 400, 300, PixelRect{0, 50, 300, 200}, {1.5, 1.0}, 100.0, Rgb{1, 1, 1});
  View tall(window_.window(), 400, 300, PixelRect{300, 0, 100, 300}, {1.5, 1.0}, 100.0, Rgb{1, 1, 1});
  wide.Squares({{0.4, 1.7}}, 6.0, Rgb{1, 0, 0}, 0.0);
  tall.Squares({{1.2, 2.3}}, 6.0, Rgb{0, 0, 1}, 0.0);
  RgbaImage img;
  ASSERT_TRUE(window_.Render(&img, &why_)) << why_;
  int red = 0, blue = 0;
  const Vector2d red_at = ColourCentre(img, 255, 0, 0, &red), blue_at = ColourCentre(img, 0, 0, 255, &blue);
  EXPECT_EQ(red, 36);
  EXPECT_EQ(blue, 36);
  // (0.4, 1.7) m: (40, 170) px in the wide view, (0, 50) + that in the window.
  EXPECT_NEAR((red_at - (Vector2d(0, 50) + wide.ToPx({0.4, 1.7}))).norm(), 0, 0.5) << red_at.transpose();
  EXPECT_NEAR((red_at - Vector2d(40, 220)).norm(), 0, 0.5);
  // (1.2, 2.3) m: (20, 280) px in the tall view, (320, 280) in the window.
  EXPECT_NEAR((blue_at - Vector2d(320, 280)).norm(), 0, 0.5) << blue_at.transpose();
}

TEST_F(ViewFrame, TextIsMeasuredMovedIntoItsViewOrLeftOut) {
  View v(window_.window(), 400, 300, PixelRect{50, 20, 300, 200}, {1.5, 1.0}, 100.0, Rgb{1, 1, 1});
  std::vector<PlacedText> log;
  v.LogTexts(&log);
  TextStyle style;
  const Eigen::Vector2i size = TextSize("B1 (C1)", style);
  EXPECT_GT(size.x(), 0);
  EXPECT_GT(size.y(), 0);
  // twice the letters, about twice the width; twice the font size, about twice the height.
  EXPECT_NEAR(TextSize("B1 (C1)B1 (C1)", style).x(), 2 * size.x(), 3);
  TextStyle big = style;
  big.size_px = 2 * style.size_px;
  EXPECT_NEAR(TextSize("B1 (C1)", big).y(), 2 * size.y(), 3);

  // inside: where it was put, in window pixels.
  v.TextPx("B1 (C1)", 100, 100, style);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_FALSE(log[0].moved);
  EXPECT_FALSE(log[0].clipped);
  EXPECT_NEAR(log[0].x0, 50 + 100, 2);
  EXPECT_NEAR(log[0].y0, 20 + 100, 4);
  EXPECT_EQ(log[0].x1 - log[0].x0 + 1, size.x());
  // at the right edge: moved left until its last pixel is the view's.
  v.TextPx("B1 (C1)", 299, 100, style);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_TRUE(log[1].moved);
  EXPECT_EQ(log[1].x1, 50 + 299);
  // a beacon's label at a table point off the view is not drawn.
  v.Text("B1 (C1)", {-0.5, 1.0}, style);
  EXPECT_EQ(log.size(), 2u);
  // larger than the view: cut, and said so.
  std::string wide_text(80, 'W');
  v.TextPx(wide_text, 10, 100, style);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_TRUE(log[2].clipped);
}

}  // namespace
}  // namespace beams::render
