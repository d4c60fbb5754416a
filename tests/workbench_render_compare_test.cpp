// The comparison figure (workbench/render/compare_render.h): B - A per cell against hand
// values, the kinds of cells without a fix in one map, the difference scale, one colour
// scale for both maps, and the drawn pixels of the difference view where the values are
// known; nothing cut at 800 x 550.
#include "workbench/render/compare_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/scene.h"
#include "tests/cli_runner.h"
#include "tests/render_test_util.h"
#include "workbench/render/colour_map.h"

namespace beams::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PrecisionMap Grid(std::vector<double> values, int nx, int ny) {
  PrecisionMap m;
  m.nx = nx;
  m.ny = ny;
  m.cell_m = 0.5;
  m.values_mm = std::move(values);
  return m;
}

TEST(DifferenceMap, IsBMinusAWhereBothHaveAFixAndNamesTheOtherCells) {
  const PrecisionMap a = Grid({1.0, 2.0, 5.0, kNaN, 4.0, kNaN}, 3, 2);
  const PrecisionMap b = Grid({3.0, 1.5, 5.0, 2.0, kNaN, kNaN}, 3, 2);
  DifferenceMap d;
  std::string why;
  ASSERT_TRUE(DifferenceOf(a, b, &d, &why)) << why;
  EXPECT_DOUBLE_EQ(d.values_mm[0], 2.0);
  EXPECT_DOUBLE_EQ(d.values_mm[1], -0.5);
  EXPECT_DOUBLE_EQ(d.values_mm[2], 0.0);
  for (int k : {3, 4, 5}) EXPECT_TRUE(std::isnan(d.values_mm[static_cast<size_t>(k)])) << k;
  const std::vector<uint8_t> kinds = {kFixBoth, kFixBoth, kFixBoth, kFixBOnly, kFixAOnly, kFixNeither};
  EXPECT_EQ(d.cells, kinds);
  EXPECT_EQ(d.both, 3);
  EXPECT_EQ(d.b_only, 1);
  EXPECT_EQ(d.a_only, 1);
  EXPECT_EQ(d.neither, 1);
  EXPECT_EQ(d.lower, 1);
  EXPECT_EQ(d.higher, 1);
  EXPECT_DOUBLE_EQ(d.mean_mm, 1.5 / 3.0);
  // |B - A| = {2, 0.5, 0}: the nearest-rank 95th percentile of 3 values is the largest.
  EXPECT_DOUBLE_EQ(d.p95_abs_mm, 2.0);
  EXPECT_DOUBLE_EQ(DifferenceLimit_mm(d), 2.0);
}

TEST(DifferenceMap, LimitIsTheNext125NumberAndOneMmWhenNothingDiffers) {
  DifferenceMap d;
  d.p95_abs_mm = 3.2;
  EXPECT_DOUBLE_EQ(DifferenceLimit_mm(d), 5.0);
  d.p95_abs_mm = 0.0;
  EXPECT_DOUBLE_EQ(DifferenceLimit_mm(d), 1.0);
  d.p95_abs_mm = kNaN;  // no cell with a fix in both
  EXPECT_DOUBLE_EQ(DifferenceLimit_mm(d), 1.0);
}

TEST(DifferenceMap, RefusesMapsOnDifferentGrids) {
  const PrecisionMap a = Grid({1, 2, 3, 4, 5, 6}, 3, 2);
  PrecisionMap b = Grid({1, 2, 3, 4, 5, 6}, 2, 3);
  DifferenceMap d;
  std::string why;
  EXPECT_FALSE(DifferenceOf(a, b, &d, &why));
  EXPECT_NE(why.find("1.500 m x 1.000 m in 500 mm cells against 1.000 m x 1.500 m"), std::string::npos) << why;
  b = a;
  b.cell_m = 0.25;
  EXPECT_FALSE(DifferenceOf(a, b, &d, &why));
}

TEST(DivergingScale, IsBlueBelowWhiteAtTheMiddleRedAbove) {
  const Rgb lo = DivergingColourAt(0.0), mid = DivergingColourAt(0.5), hi = DivergingColourAt(1.0);
  EXPECT_GT(lo.b, lo.r + 0.3);
  EXPECT_GT(hi.r, hi.b + 0.25);
  EXPECT_NEAR(mid.r, 0.969, 1e-3);
  EXPECT_NEAR(mid.g, 0.969, 1e-3);
  EXPECT_NEAR(mid.b, 0.969, 1e-3);
  // CIE L* of an sRGB colour: equal steps from 0 look equal on both sides.
  auto lightness = [](const Rgb& c) {
    auto lin = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
    const double y = 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
    return 116.0 * (y > 0.008856 ? std::cbrt(y) : 7.787 * y + 16.0 / 116.0) - 16.0;
  };
  // lighter towards 0 on both sides, and symmetric: RdBu's classes differ by at most 4.1 L*
  // between t and 1 - t (at t = 0.1: 42.5 against 38.4).
  double last_lo = 0.0, last_hi = 0.0;
  for (double t : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}) {
    const double lo_side = lightness(DivergingColourAt(t)), hi_side = lightness(DivergingColourAt(1.0 - t));
    EXPECT_NEAR(lo_side, hi_side, 4.5) << t;
    EXPECT_GT(lo_side, last_lo) << t;
    EXPECT_GT(hi_side, last_hi) << t;
    last_lo = lo_side;
    last_hi = hi_side;
  }
  // clamped outside [0, 1].
  EXPECT_DOUBLE_EQ(DivergingColourAt(-3.0).b, lo.b);
  EXPECT_DOUBLE_EQ(DivergingColourAt(7.0).r, hi.r);
}

TEST(HeatScaleOfTwoMaps, CoversBothAndSaturatesAtTheLargerP95) {
  PrecisionMap a = Grid({1.0, 2.0, 3.0, 4.0}, 2, 2), b = Grid({10.0, 20.0, 30.0, 400.0}, 2, 2);
  a.summary.p95_mm = 4.0;
  b.summary.p95_mm = 30.0;
  // one map with every value and the larger 95th percentile gives the same scale.
  PrecisionMap merged = Grid({1.0, 2.0, 3.0, 4.0, 10.0, 20.0, 30.0, 400.0}, 8, 1);
  merged.summary.p95_mm = 30.0;
  const HeatScale two = ChooseHeatScale({&a, &b}, HeatmapRange{});
  const HeatScale one = ChooseHeatScale(merged, HeatmapRange{});
  EXPECT_DOUBLE_EQ(two.lo_mm, one.lo_mm);
  EXPECT_DOUBLE_EQ(two.hi_mm, one.hi_mm);
  EXPECT_EQ(two.log, one.log);
  // 1 .. min(400, 4 x 30): a log scale 1 .. 200 (1-2-5 at or above 120).
  EXPECT_DOUBLE_EQ(two.lo_mm, 1.0);
  EXPECT_DOUBLE_EQ(two.hi_mm, 200.0);
  EXPECT_TRUE(two.log);
  HeatmapRange fixed;
  fixed.set = true;
  fixed.min_mm = 0.0;
  fixed.max_mm = 20.0;
  const HeatScale f = ChooseHeatScale({&a, &b}, fixed);
  EXPECT_TRUE(f.fixed);
  EXPECT_DOUBLE_EQ(f.hi_mm, 20.0);
}

SceneDef Load(const std::string& name) {
  const SceneLoadResult r = LoadScene(beams::testing::SourcePath("scenes/" + name));
  EXPECT_TRUE(r.ok) << r.message;
  return r.scene;
}

SceneFrame MapFrame(const SceneDef& s) {
  FrameOptions fo;
  fo.turns = 1;
  fo.estimates = false;
  fo.precision_map = true;
  return BuildSceneFrame(s, fo);
}

// the image pixel (top row 0) of a table point in view k.
const uint8_t* PixelAt(const RgbaImage& img, const ComparisonStats& st, int k, const Eigen::Vector2d& p) {
  const PixelRect& r = st.views[k];
  const double x = r.x + 0.5 * r.w + (p.x() - st.centre_m.x()) * st.px_per_m;
  const double y_up = r.y + 0.5 * r.h + (p.y() - st.centre_m.y()) * st.px_per_m;
  return img.at(static_cast<int>(std::floor(x)), img.height - 1 - static_cast<int>(std::floor(y_up)));
}

TEST(ComparisonFigure, DrawsTheDifferenceOnItsScaleAndBothMapsOnOne) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const SceneFrame a = MapFrame(Load("eurobot.json")), b = MapFrame(Load("optimized.json"));
  RenderOptions ro;
  ro.width_px = 800;
  ro.height_px = 550;
  RgbaImage img;
  ComparisonStats st;
  std::string why;
  ASSERT_TRUE(RenderComparison(a, b, "eurobot.json", "optimized.json", ro, &img, &why, &st)) << why;
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 550);
  const HeatScale both = ChooseHeatScale({&a.map, &b.map}, HeatmapRange{});
  EXPECT_DOUBLE_EQ(st.scale.lo_mm, both.lo_mm);
  EXPECT_DOUBLE_EQ(st.scale.hi_mm, both.hi_mm);
  EXPECT_FALSE(st.scale.fixed);
  EXPECT_DOUBLE_EQ(st.difference_limit_mm, DifferenceLimit_mm(st.difference));
  // cell centres between grid lines: the drawn colour is the value's on each scale.
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.05, 1.05), Eigen::Vector2d(0.35, 1.65), Eigen::Vector2d(2.25, 0.45)}) {
    const int i = static_cast<int>(p.x() / a.map.cell_m), j = static_cast<int>(p.y() / a.map.cell_m);
    const size_t cell = static_cast<size_t>(j) * a.map.nx + i;
    ASSERT_TRUE(std::isfinite(a.map.values_mm[cell]) && std::isfinite(b.map.values_mm[cell]));
    const double d = b.map.values_mm[cell] - a.map.values_mm[cell];
    const Rgb want = DivergingColourAt(0.5 + 0.5 * d / st.difference_limit_mm);
    const uint8_t* got = PixelAt(img, st, 2, p);
    EXPECT_NEAR(got[0], want.r * 255, 3) << p.transpose();
    EXPECT_NEAR(got[1], want.g * 255, 3) << p.transpose();
    EXPECT_NEAR(got[2], want.b * 255, 3) << p.transpose();
    const Rgb want_a = MapColour(a.map.values_mm[cell], st.scale.lo_mm, st.scale.hi_mm, st.scale.log);
    const uint8_t* got_a = PixelAt(img, st, 0, p);
    EXPECT_NEAR(got_a[1], want_a.g * 255, 3) << p.transpose();
  }
  for (const PlacedText& t : st.texts) EXPECT_FALSE(t.clipped) << t.text;
}

TEST(ComparisonFigure, ASceneAgainstItselfDiffersNowhereAndAFixedRangeIsKept) {
  const SceneFrame a = MapFrame(Load("eurobot.json"));
  RenderOptions ro;
  ro.width_px = 640;
  ro.height_px = 440;
  ro.heatmap_range.set = true;
  ro.heatmap_range.min_mm = 0.0;
  ro.heatmap_range.max_mm = 20.0;
  RgbaImage img;
  ComparisonStats st;
  std::string why;
  ASSERT_TRUE(RenderComparison(a, a, "a.json", "a.json", ro, &img, &why, &st)) << why;
  EXPECT_TRUE(st.scale.fixed);
  EXPECT_DOUBLE_EQ(st.scale.hi_mm, 20.0);
  EXPECT_EQ(st.difference.lower + st.difference.higher, 0);
  EXPECT_EQ(st.difference.a_only + st.difference.b_only, 0);
  EXPECT_DOUBLE_EQ(st.difference_limit_mm, 1.0);
  const Rgb mid = DivergingColourAt(0.5);
  const uint8_t* p = PixelAt(img, st, 2, {1.05, 1.05});
  EXPECT_NEAR(p[0], mid.r * 255, 3);
  EXPECT_NEAR(p[2], mid.b * 255, 3);
}

}  // namespace
}  // namespace beams::render
