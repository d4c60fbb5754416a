// The snapshot metric (workbench/render/snapshot.h). It must catch what VTK 9.1's default
// vtkRegressionTestImage threshold lets through: a changed digit in a
// label, a beacon moved by 5 mm, a changed colour (white turned pink), each rendered for
// real on the off-screen path, while an unchanged re-render compares equal.
#include "workbench/render/snapshot.h"

#include <gtest/gtest.h>

#include "engine/scene.h"
#include "tests/render_test_util.h"
#include "workbench/render/chart.h"
#include "workbench/render/scene_frame.h"
#include "workbench/render/scene_render.h"

namespace beams::render {
namespace {

RgbaImage Solid(int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  RgbaImage img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<size_t>(w) * h * 4);
  for (size_t i = 0; i < img.rgba.size(); i += 4) img.rgba[i] = r, img.rgba[i + 1] = g, img.rgba[i + 2] = b, img.rgba[i + 3] = 255;
  return img;
}

TEST(CompareImages, CountsPixelsAboveTheChannelThreshold) {
  const CompareOptions opt;  // 4/255, 0 pixels
  RgbaImage a = Solid(10, 8, 100, 100, 100), b = a;
  CompareResult r = CompareImages(a, b, opt);
  EXPECT_TRUE(r.same);
  EXPECT_EQ(r.differing_pixels, 0);
  EXPECT_EQ(r.max_channel_difference, 0);
  b.at(3, 2)[1] = 104;  // exactly at the threshold: equal
  r = CompareImages(a, b, opt);
  EXPECT_TRUE(r.same);
  EXPECT_EQ(r.max_channel_difference, 4);
  b.at(7, 5)[2] = 105;  // one above: one differing pixel
  r = CompareImages(a, b, opt);
  EXPECT_FALSE(r.same);
  EXPECT_EQ(r.differing_pixels, 1);
  EXPECT_EQ(r.bbox_x0, 7);
  EXPECT_EQ(r.bbox_y1, 5);
  // mean over 10*8*4 channels: (4 + 5) / 320.
  EXPECT_DOUBLE_EQ(r.mean_abs_difference, 9.0 / 320.0);
  CompareOptions loose;
  loose.max_differing_pixels = 1;
  EXPECT_TRUE(CompareImages(a, b, loose).same);
  EXPECT_NE(r.Describe(opt).find("1 pixels differ"), std::string::npos) << r.Describe(opt);
}

TEST(CompareImages, DifferentSizesNeverCompareEqual) {
  const CompareResult r = CompareImages(Solid(10, 8, 0, 0, 0), Solid(8, 10, 0, 0, 0), {});
  EXPECT_FALSE(r.same_size);
  EXPECT_FALSE(r.same);
  EXPECT_EQ(DiffImage(Solid(10, 8, 0, 0, 0), Solid(8, 10, 0, 0, 0), {}).width, 10);
}

TEST(DiffImage, MarksDifferingPixelsRed) {
  RgbaImage a = Solid(20, 20, 255, 255, 255), b = a;
  b.at(10, 10)[0] = 0;
  const RgbaImage d = DiffImage(a, b, {});
  EXPECT_EQ(d.at(10, 10)[0], 255);
  EXPECT_LT(d.at(10, 10)[2], 10);
  EXPECT_EQ(d.at(0, 0)[0], d.at(0, 0)[2]);  // unchanged pixels are grey
}

// the default scene, table and beacons only (nothing random), rendered to a frame.
RgbaImage RenderTableAndBeacons(const SceneDef& scene, const std::string& layers) {
  FrameOptions fo;
  fo.turns = 1;
  fo.estimates = false;
  RenderOptions ro;
  std::string why;
  EXPECT_TRUE(ParseLayers({layers}, LayerSet(), &ro.layers, &why)) << why;
  SceneRenderer renderer;
  RgbaImage img;
  EXPECT_TRUE(renderer.Render(BuildSceneFrame(scene, fo), ro, &img, &why)) << why;
  return img;
}

TEST(SnapshotMetric, UnchangedRenderComparesEqual) {
  const SceneDef s = DefaultScene();
  const CompareResult r = CompareImages(RenderTableAndBeacons(s, "table,beacons,caption"),
                                        RenderTableAndBeacons(s, "table,beacons,caption"), {});
  EXPECT_TRUE(r.same) << r.Describe({});
  EXPECT_EQ(r.max_channel_difference, 0);
}

TEST(SnapshotMetric, CatchesOneChangedDigitInALabel) {
  SceneDef a = DefaultScene(), b = DefaultScene();
  a.description = "window 1.25 deg";
  b.description = "window 1.26 deg";
  const CompareResult r = CompareImages(RenderTableAndBeacons(a, "table,caption"), RenderTableAndBeacons(b, "table,caption"), {});
  EXPECT_FALSE(r.same) << r.Describe({});
  EXPECT_GT(r.differing_pixels, 5);
}

TEST(SnapshotMetric, CatchesABeaconMovedByFiveMillimetres) {
  SceneDef a = DefaultScene(), b = DefaultScene();
  b.beacons[2].pos_m.y() += 0.005;
  // B3 moves along y inside the bounds set by B1 and B2: the view itself does not change.
  const CompareResult r = CompareImages(RenderTableAndBeacons(a, "table,beacons"), RenderTableAndBeacons(b, "table,beacons"), {});
  EXPECT_FALSE(r.same) << r.Describe({});
  EXPECT_GT(r.differing_pixels, 0);
}

TEST(SnapshotMetric, CatchesWhiteTurnedPink) {
  ChartDef d;
  d.title = "colour";
  d.x_range = {true, 0.0, 1.0};
  d.y_range = {true, 0.0, 1.0};
  ChartSeries s;
  s.xs = {0.0, 1.0};
  s.ys = {0.5, 0.5};
  s.width_px = 6.0;
  s.colour = {1.0, 1.0, 1.0};
  d.series.push_back(s);
  RgbaImage white, pink;
  std::string why;
  ASSERT_TRUE(RenderChart(d, 400, 300, &white, &why)) << why;
  d.series[0].colour = {1.0, 0.75, 0.8};
  ASSERT_TRUE(RenderChart(d, 400, 300, &pink, &why)) << why;
  const CompareResult r = CompareImages(white, pink, {});
  EXPECT_FALSE(r.same) << r.Describe({});
  EXPECT_GE(r.max_channel_difference, 60);  // 255 -> 191 in green
}

}  // namespace
}  // namespace beams::render
