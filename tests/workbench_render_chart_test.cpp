// Charts on the off-screen path (workbench/render/chart.h): a frame comes out with the
// requested size, the curves and bound lines are drawn in their colours where the axes put
// them, and bad definitions are refused with a reason.
#include "workbench/render/chart.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "tests/render_test_util.h"

namespace beams::render {
namespace {

using beams::testing::CountColour;

ChartDef TwoCurves() {
  ChartDef d;
  d.title = "variance of Phi_b";
  d.x_label = "window (deg)";
  d.y_label = "var (deg^2)";
  ChartSeries a;
  a.name = "rising";
  a.xs = {0.0, 1.0, 2.0, 3.0};
  a.ys = {0.0, 1.0, 2.0, 3.0};
  a.colour = {1.0, 0.0, 0.0};
  d.series.push_back(a);
  d.x_range = {true, 0.0, 3.0};
  d.y_range = {true, 0.0, 4.0};
  return d;
}

TEST(RenderChart, FrameHasTheRequestedSizeWithoutDisplay) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  RgbaImage img;
  std::string why;
  ASSERT_TRUE(RenderChart(TwoCurves(), 640, 400, &img, &why)) << why;
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 400);
  EXPECT_EQ(img.rgba.size(), 640u * 400u * 4u);
}

TEST(RenderChart, CurveAndBoundLineAppearInTheirColours) {
  ChartDef d = TwoCurves();
  RgbaImage plain, with_line;
  std::string why;
  ASSERT_TRUE(RenderChart(d, 640, 400, &plain, &why)) << why;
  EXPECT_GT(CountColour(plain, 255, 0, 0, 40), 100);  // the red curve, 2 px wide, ~400 px long
  EXPECT_EQ(CountColour(plain, 0, 0, 255, 40), 0);
  d.hlines.push_back({"bound", 3.5, {0.0, 0.0, 1.0}, false, 2.0});
  ASSERT_TRUE(RenderChart(d, 640, 400, &with_line, &why)) << why;
  // a solid horizontal line across the plot area (at least half the width, 2 px high).
  EXPECT_GT(CountColour(with_line, 0, 0, 255, 40), 640);
}

TEST(RenderChart, BoundLineSitsAtItsValue) {
  // y = 2 on a 0..4 axis is the middle of the plot area: the blue row is between the red
  // curve's row at x = 0 (y = 0) and the top.
  ChartDef d = TwoCurves();
  d.series.clear();
  d.hlines.push_back({"low", 1.0, {0.0, 0.0, 1.0}, false, 2.0});
  d.hlines.push_back({"high", 3.0, {0.0, 0.8, 0.0}, false, 2.0});
  RgbaImage img;
  std::string why;
  ASSERT_TRUE(RenderChart(d, 640, 400, &img, &why)) << why;
  auto row_of = [&](int r, int g, int b) {
    int best = -1, best_count = 0;
    for (int y = 0; y < img.height; ++y) {
      int n = 0;
      for (int x = 0; x < img.width; ++x) {
        const uint8_t* p = img.at(x, y);
        if (std::abs(p[0] - r) < 40 && std::abs(p[1] - g) < 40 && std::abs(p[2] - b) < 40) ++n;
      }
      if (n > best_count) best = y, best_count = n;
    }
    return best;
  };
  const int low = row_of(0, 0, 255), high = row_of(0, 204, 0);
  ASSERT_GE(low, 0);
  ASSERT_GE(high, 0);
  EXPECT_LT(high, low);  // images are top row first: larger y values are higher up
}

TEST(RenderChartPng, WritesThePngOfTheFrameAndNoTemporaryFile) {
  ChartDef d = TwoCurves();
  d.series[0].dashed = true;
  d.series[0].markers = true;
  d.hlines.push_back({"bound p0 phi0^2/6", 3.5});
  d.vlines.push_back({"limit", 2.5, {0.0, 0.6, 0.0}});
  d.caption = "seed 1, 4 points";
  const std::string dir = std::string(BEAMS_BINARY_DIR) + "/render-test-output";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/chart.png";
  std::string why;
  ASSERT_TRUE(RenderChartPng(d, path, 800, 500, &why)) << why;
  RgbaImage frame, read;
  ASSERT_TRUE(RenderChart(d, 800, 500, &frame, &why)) << why;
  ASSERT_TRUE(ReadPng(path, &read, &why)) << why;
  EXPECT_EQ(read.width, 800);
  EXPECT_EQ(read.rgba, frame.rgba);
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  EXPECT_FALSE(RenderChartPng(d, dir + "/no-such-folder/chart.png", 800, 500, &why));
  EXPECT_NE(why.find("no-such-folder"), std::string::npos) << why;
}

// a chart whose data reach every corner of the plot (as the study's curves do: a curve over
// the whole x range, bound lines across it): the legend box sits outside the axes'
// rectangle, and no sample of any curve or line falls inside it. The layout is the one
// RenderChart used; the legend's grey frame is found in the image where the layout says.
TEST(RenderChart, LegendCoversNoDataPoint) {
  ChartDef d;
  d.title = "Variance of Phi_b, ideal receiver";
  d.x_label = "true angular window phi_W (deg)";
  d.y_label = "var Phi_b (deg^2)";
  ChartSeries wave, exact;
  for (int k = 0; k <= 700; ++k) {
    const double x = 1.0 + 0.01 * k;
    wave.xs.push_back(x);
    wave.ys.push_back(std::sin(3.0 * x) * std::sin(3.0 * x));
    exact.xs.push_back(x);
    exact.ys.push_back(1.0 - wave.ys.back());
  }
  wave.name = "Monte Carlo, ideal receiver";
  exact.name = "exact phase average, ideal receiver";
  exact.colour = {0.0, 0.6, 0.4};
  exact.dashed = true;
  d.series = {wave, exact};
  d.hlines.push_back({"bound, ideal receiver: p0 phi0^2 / 6 (eq. 22)", 0.95});
  d.hlines.push_back({"uncorrelated, ideal receiver (eq. 18)", 0.05, {0.9, 0.6, 0.0}});
  d.caption = "code C5, 100 turns per window, seed 1";
  RgbaImage img;
  ChartLayout layout;
  std::string why;
  ASSERT_TRUE(RenderChart(d, 900, 560, &img, &why, &layout)) << why;
  const ChartRect& box = layout.legend;
  ASSERT_GT(box.x1 - box.x0, 50.0);
  ASSERT_GT(box.y1 - box.y0, 4 * 10.0);  // four entries
  EXPECT_GE(box.x0, 0.0);
  EXPECT_GE(box.y0, 0.0);
  EXPECT_LE(box.x1, 900.0);
  // below the axes, not over them.
  EXPECT_LT(box.y1, layout.axes.y0);
  for (const ChartSeries& c : d.series)
    for (size_t i = 0; i < c.xs.size(); ++i)
      EXPECT_FALSE(box.Contains(layout.PixelX(c.xs[i]), layout.PixelY(c.ys[i]))) << c.name << " point " << i;
  for (const ChartLine& l : d.hlines)
    for (double x = layout.x_min; x <= layout.x_max; x += 0.001 * (layout.x_max - layout.x_min))
      EXPECT_FALSE(box.Contains(layout.PixelX(x), layout.PixelY(l.value))) << l.name;
  // the legend's frame (grey 160) along its top edge, rows counted from the top.
  int best = 0;
  for (int dy = -2; dy <= 2; ++dy) {
    const int row = img.height - 1 - static_cast<int>(std::lround(box.y1)) + dy;
    if (row < 0 || row >= img.height) continue;
    int grey = 0;
    for (int x = static_cast<int>(box.x0) + 2; x < static_cast<int>(box.x1) - 2; ++x) {
      const uint8_t* p = img.at(x, row);
      grey += std::abs(p[0] - 160) < 30 && std::abs(p[1] - 160) < 30 && std::abs(p[2] - 160) < 30 ? 1 : 0;
    }
    best = std::max(best, grey);
  }
  EXPECT_GT(best, 0.8 * (box.x1 - box.x0 - 4));
}

TEST(ChartDef, ValidateRefusesBadSeries) {
  std::string why;
  ChartDef d = TwoCurves();
  EXPECT_TRUE(d.Validate(&why)) << why;
  d.series[0].ys.pop_back();
  EXPECT_FALSE(d.Validate(&why));
  EXPECT_NE(why.find("as many xs as ys"), std::string::npos) << why;
  d = TwoCurves();
  d.log_y = true;
  d.y_range = {};
  EXPECT_FALSE(d.Validate(&why));  // y = 0 on a log axis
  EXPECT_NE(why.find("log"), std::string::npos) << why;
  d = TwoCurves();
  d.x_range = {true, 2.0, 2.0};
  EXPECT_FALSE(d.Validate(&why));
  RgbaImage img;
  EXPECT_FALSE(RenderChart(d, 640, 400, &img, &why));
}

}  // namespace
}  // namespace beams::render
