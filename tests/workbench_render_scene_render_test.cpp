// Scene images (workbench/render/scene_render.h): the table view's scale puts the table
// border and the beacons where hand-computed geometry says, layers switch on and off,
// small things get insets, the heatmap shows its colours, and two renders are identical.
#include "workbench/render/scene_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "engine/scene.h"
#include "tests/cli_runner.h"
#include "tests/render_test_util.h"
#include "workbench/render/chart.h"
#include "workbench/render/colour_map.h"

namespace beams::render {
namespace {

using beams::testing::CountColour;

struct Rendered {
  RgbaImage img;
  RenderStats stats;
};

Rendered Render(const SceneDef& scene, const std::string& layers, int turns = 4, bool map = false) {
  FrameOptions fo;
  fo.turns = turns;
  fo.precision_map = map;
  RenderOptions ro;
  ro.width_px = 1000;
  ro.height_px = 700;
  std::string why;
  EXPECT_TRUE(ParseLayers({layers}, LayerSet(), &ro.layers, &why)) << why;
  SceneRenderer renderer;
  Rendered r;
  EXPECT_TRUE(renderer.Render(BuildSceneFrame(scene, fo), ro, &r.img, &why, &r.stats)) << why;
  return r;
}

// the image pixel (top row 0) of a table point when the view fills the window: without
// caption and panel, the view's centre is the middle of the bounds of table and beacons.
Eigen::Vector2i Pixel(const Rendered& r, const SceneDef& s, Eigen::Vector2d p) {
  Eigen::Vector2d lo(0, 0), hi(s.table.width_m, s.table.height_m);
  for (const BeaconDef& b : s.beacons) lo = lo.cwiseMin(b.pos_m), hi = hi.cwiseMax(b.pos_m);
  for (const RobotDef& rb : s.robots)
    lo = lo.cwiseMin(rb.pose.pos_m - Eigen::Vector2d::Constant(rb.radius_m)),
    hi = hi.cwiseMax(rb.pose.pos_m + Eigen::Vector2d::Constant(rb.radius_m));
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const double x = 0.5 * r.img.width + (p.x() - c.x()) * r.stats.main_px_per_m;
  const double y = 0.5 * r.img.height - (p.y() - c.y()) * r.stats.main_px_per_m;
  return {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
}

TEST(SceneRender, ScaleFitsTheTableWithMargins) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const SceneDef s = DefaultScene();
  const Rendered r = Render(s, "table");
  // bounds 3.124 m x 2.124 m (beacons 62 mm out), margins 150 px and 62 px at the scale
  // 0.4 + 0.6 min(1000 / 1600, 700 / 1100) = 0.775: min((1000 - 232.5) / 3.124, (700 - 96.1) / 2.124).
  const double k = 0.4 + 0.6 * 0.625;
  EXPECT_NEAR(r.stats.main_px_per_m, std::min((1000 - 2 * 150 * k) / 3.124, (700 - 2 * 62 * k) / 2.124), 1e-9);
  EXPECT_EQ(r.stats.insets, 0);
}

TEST(SceneRender, TableFillAndBorderSitWhereTheScaleSays) {
  const SceneDef s = DefaultScene();
  const Rendered r = Render(s, "table");
  const Eigen::Vector2i centre = Pixel(r, s, {1.5, 1.0});
  const uint8_t* p = r.img.at(centre.x() + 3, centre.y() + 3);  // off the grid lines
  EXPECT_NEAR(p[0], 249, 2);
  EXPECT_NEAR(p[1], 246, 2);
  EXPECT_NEAR(p[2], 239, 2);
  // the border (3 px of ink) crosses the left edge x = 0 of the table at mid-height.
  const Eigen::Vector2i edge = Pixel(r, s, {0.0, 0.9});
  int dark = 0;
  for (int dx = -3; dx <= 3; ++dx) dark += r.img.at(edge.x() + dx, edge.y())[0] < 60;
  EXPECT_GE(dark, 2);
  // outside the table: the hall colour.
  const Eigen::Vector2i out = Pixel(r, s, {-0.04, 0.9});
  EXPECT_NEAR(r.img.at(out.x(), out.y())[0], 236, 2);
}

TEST(SceneRender, BeaconsAreDrawnInTheirColourAtTheirPlace) {
  const SceneDef s = DefaultScene();
  const Rendered with = Render(s, "table,beacons"), without = Render(s, "table");
  for (size_t b = 0; b < s.beacons.size(); ++b) {
    const Eigen::Vector2i px = Pixel(with, s, s.beacons[b].pos_m);
    const Rgb c = PaletteColour(static_cast<int>(b));
    const uint8_t* p = with.img.at(px.x(), px.y());
    EXPECT_NEAR(p[0], std::round(c.r * 255), 3) << b;
    EXPECT_NEAR(p[1], std::round(c.g * 255), 3) << b;
    EXPECT_NEAR(p[2], std::round(c.b * 255), 3) << b;
    EXPECT_NE(without.img.at(px.x(), px.y())[1], p[1]);
  }
}

TEST(SceneRender, HeatmapLayerShowsTheColourScale) {
  const SceneDef s = DefaultScene();
  const Rendered r = Render(s, "table,heatmap", 1, true);
  EXPECT_GT(r.stats.heat_max_mm, r.stats.heat_min_mm);
  // the table's centre is well observed: its colour comes from the low half of the scale.
  const Eigen::Vector2i c = Pixel(r, s, {1.5, 1.0});
  const uint8_t* p = r.img.at(c.x() + 2, c.y() + 2);
  EXPECT_LT(p[1], 180);  // viridis' low half has green < 0.7
  EXPECT_GT(p[2], 80);   // and a strong blue
  const Rendered plain = Render(s, "table", 1, true);
  EXPECT_NE(plain.img.rgba, r.img.rgba);
}

TEST(SceneRender, TinyEllipseGetsAnInset) {
  // the default pose: a ~3 mm 3-sigma ellipse is ~1 px on the table view.
  const Rendered r = Render(DefaultScene(), "table,robots,ellipses,insets", 10);
  EXPECT_GE(r.stats.insets, 1);
  const Rendered none = Render(DefaultScene(), "table,robots,ellipses", 10);
  EXPECT_EQ(none.stats.insets, 0);
}

TEST(SceneRender, TwoRendersAreIdentical) {
  const SceneDef s = DefaultScene();
  const Rendered a = Render(s, "all", 6, true), b = Render(s, "all", 6, true);
  EXPECT_EQ(a.img.rgba, b.img.rgba);
}

// a scene file rendered as `beams render` does (robots on trajectories at the end of the run).
Rendered RenderFile(const std::string& name, int w, int h, const HeatmapRange& range = {}, bool transparent = false) {
  const SceneLoadResult loaded = LoadScene(beams::testing::SourcePath("scenes/" + name + ".json"));
  EXPECT_TRUE(loaded.ok) << loaded.message;
  const SceneDef& scene = loaded.scene;
  RenderOptions ro;
  std::string why;
  EXPECT_TRUE(RenderOptionsFrom(scene, &ro, &why)) << why;
  ro.width_px = w;
  ro.height_px = h;
  ro.heatmap_range = range;
  ro.transparent = transparent;
  FrameOptions fo = FrameOptionsFrom(scene);
  fo.precision_map = ro.layers.has(Layer::kHeatmap);
  fo.estimates = ro.layers.has(Layer::kEllipses);
  bool moving = false;
  for (const RobotDef& r : scene.robots) moving = moving || !r.trajectory.empty();
  const std::shared_ptr<const TrackResult> track = moving ? TrackForImages(scene) : nullptr;
  const double t = track ? track->duration_s : 0.0;
  SceneFrame frame = BuildSceneFrame(track ? SceneAtInstant(scene, t) : scene, fo);
  frame.motion = MotionOverlay{track, t};
  SceneRenderer renderer;
  Rendered r;
  EXPECT_TRUE(renderer.Render(frame, ro, &r.img, &why, &r.stats)) << why;
  return r;
}

const PlacedText* FindText(const RenderStats& stats, const std::string& text) {
  for (const PlacedText& t : stats.texts)
    if (t.text == text) return &t;
  return nullptr;
}

TEST(SceneLayout, NothingIsCutInTheMatchAt800x550) {
  const Rendered r = RenderFile("match", 800, 550);
  ASSERT_TRUE(r.stats.panel) << r.stats.layout_note;
  ASSERT_GT(r.stats.texts.size(), 30u);
  for (const PlacedText& t : r.stats.texts) {
    EXPECT_FALSE(t.clipped) << t.text;
    EXPECT_GE(t.x0, 0) << t.text;
    EXPECT_GE(t.y0, 0) << t.text;
    EXPECT_LT(t.x1, 800) << t.text;
    EXPECT_LT(t.y1, 550) << t.text;
    // the panel's texts fit it as laid out: none had to be pushed back from the edge.
    if (t.x0 >= r.stats.main_w_px) {
      EXPECT_FALSE(t.moved) << t.text;
    }
  }
  // every legend line is there, whole, in the panel.
  for (const char* entry : {"ghost light path, decoded as its beacon", "EKF (odometry + one bearing at a time)",
                            "beacon B4 (window, measured ray)"}) {
    const PlacedText* t = FindText(r.stats, entry);
    ASSERT_NE(t, nullptr) << entry;
    EXPECT_GE(t->x0, r.stats.main_w_px) << entry;
  }
}

TEST(SceneLayout, FontsScaleWithTheImage) {
  // the title's height follows the scale 0.4 + 0.6 k of k = min(w / 1600, h / 1100).
  const double small = FindText(RenderFile("eurobot", 800, 550).stats, "eurobot")->y1 -
                       FindText(RenderFile("eurobot", 800, 550).stats, "eurobot")->y0;
  const Rendered mid = RenderFile("eurobot", 1600, 1100), big = RenderFile("eurobot", 3200, 2200);
  const double h1 = FindText(mid.stats, "eurobot")->y1 - FindText(mid.stats, "eurobot")->y0;
  const double h2 = FindText(big.stats, "eurobot")->y1 - FindText(big.stats, "eurobot")->y0;
  EXPECT_NEAR(small / h1, 0.7, 0.08);
  EXPECT_NEAR(h2 / h1, 1.6, 0.1);
  for (const PlacedText& t : big.stats.texts) EXPECT_FALSE(t.clipped) << t.text;
}

TEST(SceneLayout, SmallImagesLeaveThePanelOutAndSaySo) {
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{400, 300}, std::pair{500, 340}}) {
    const Rendered r = RenderFile("match", w, h);
    EXPECT_FALSE(r.stats.panel) << w << "x" << h;
    EXPECT_NE(r.stats.layout_note.find("left out"), std::string::npos) << r.stats.layout_note;
    EXPECT_EQ(r.stats.main_w_px, w);
    EXPECT_GT(r.stats.main_px_per_m, 0.0);
    for (const PlacedText& t : r.stats.texts) EXPECT_FALSE(t.clipped) << w << "x" << h << ": " << t.text;
  }
  EXPECT_TRUE(RenderFile("match", 640, 440).stats.panel);
}

TEST(SceneRender, OpaqueByDefaultTransparentOnRequest) {
  const Rendered opaque = RenderFile("eurobot", 640, 440), clear = RenderFile("eurobot", 640, 440, {}, true);
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{639, 0}, std::pair{0, 439}, std::pair{639, 439}, std::pair{300, 12}}) {
    EXPECT_EQ(opaque.img.at(x, y)[3], 255) << x << "," << y;
    EXPECT_EQ(clear.img.at(x, y)[3], 0) << x << "," << y;
  }
  // the page is white where it is opaque; the table keeps its colour and alpha either way.
  EXPECT_EQ(opaque.img.at(0, 0)[0], 255);
  const int cx = opaque.stats.main_x_px + opaque.stats.main_w_px / 2 + 3;
  const int cy = 439 - (opaque.stats.main_y_px + opaque.stats.main_h_px / 2) + 3;  // top row 0
  EXPECT_EQ(clear.img.at(cx, cy)[3], 255);
  EXPECT_NEAR(opaque.img.at(cx, cy)[0], 249, 2);
  // the title's ink is dark on the opaque page: readable on any viewer.
  const PlacedText* title = FindText(opaque.stats, "eurobot");
  ASSERT_NE(title, nullptr);
  int dark = 0;
  for (int y = 439 - title->y1; y <= 439 - title->y0; ++y)
    for (int x = title->x0; x <= title->x1; ++x) dark += opaque.img.at(x, y)[0] < 100 && opaque.img.at(x, y)[3] == 255;
  EXPECT_GT(dark, 40);
}

TEST(SceneRender, AFixedHeatmapRangeColoursEveryCellOnThatScale) {
  HeatmapRange range;
  range.set = true;
  range.min_mm = 0.0;
  range.max_mm = 50.0;
  const Rendered r = RenderFile("heatmap", 1000, 700, range);
  EXPECT_TRUE(r.stats.heat_fixed);
  EXPECT_FALSE(r.stats.heat_log);
  EXPECT_EQ(r.stats.heat_min_mm, 0.0);
  EXPECT_EQ(r.stats.heat_max_mm, 50.0);
  // the cell at the view's centre has the colour of its value on 0..50 mm.
  const SceneDef scene = LoadScene(beams::testing::SourcePath("scenes/heatmap.json")).scene;
  FrameOptions fo = FrameOptionsFrom(scene);
  fo.precision_map = true;
  const SceneFrame frame = BuildSceneFrame(scene, fo);
  const Eigen::Vector2d at = r.stats.main_centre_m + Eigen::Vector2d(0.013, 0.017);  // off the grid lines
  const int i = static_cast<int>(std::floor((at.x() - frame.map.origin_m.x()) / frame.map.cell_m));
  const int j = static_cast<int>(std::floor((at.y() - frame.map.origin_m.y()) / frame.map.cell_m));
  const double value = frame.map.values_mm[static_cast<size_t>(j) * frame.map.nx + i];
  const Rgb want = MapColour(value, 0.0, 50.0, false);
  const int px = r.stats.main_x_px + r.stats.main_w_px / 2 + static_cast<int>(std::lround(0.013 * r.stats.main_px_per_m));
  const int py = 699 - (r.stats.main_y_px + r.stats.main_h_px / 2 + static_cast<int>(std::lround(0.017 * r.stats.main_px_per_m)));
  const uint8_t* p = r.img.at(px, py);
  EXPECT_NEAR(p[0], want.r * 255, 3) << value;
  EXPECT_NEAR(p[1], want.g * 255, 3) << value;
  EXPECT_NEAR(p[2], want.b * 255, 3) << value;
  // 1..100 mm spans more than 20x: a logarithmic bar.
  range.min_mm = 1.0;
  range.max_mm = 100.0;
  EXPECT_TRUE(RenderFile("heatmap", 1000, 700, range).stats.heat_log);
  range.min_mm = 60.0;
  range.max_mm = 50.0;
  std::string why;
  RenderOptions bad;
  bad.heatmap_range = range;
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_NE(why.find("0 <= MIN_MM < MAX_MM"), std::string::npos) << why;
}

TEST(SceneRender, RefusesBadSizes) {
  RenderOptions ro;
  ro.width_px = 100;
  std::string why;
  EXPECT_FALSE(ro.Validate(&why));
  EXPECT_NE(why.find("100x1100"), std::string::npos) << why;
}

}  // namespace
}  // namespace beams::render
