// workbench/render/scene_frame.h: what a scene image shows, against values computed without
// it: beacon bearings and distances by hand geometry, one record per requested turn, an
// estimate or a counted failure for every turn, the predicted ellipse at the true pose
// scaled by its k sigma, the estimates inside it as often as a 2-D Gaussian would be, and
// a robot that sees two beacons gets no ellipse and no estimate.
#include "workbench/render/scene_frame.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/onboard/units.h"

namespace beams::render {
namespace {

SceneDef Eurobot() {
  SceneDef s = DefaultScene();
  s.robots[0].pose = Pose2{{1.2, 0.7}, DegToRad(30.0)};
  return s;
}

TEST(SceneFrame, BeaconViewsAreTheHandGeometryOfTheTruePose) {
  const SceneDef s = Eurobot();
  FrameOptions o;
  o.turns = 2;
  const SceneFrame f = BuildSceneFrame(s, o);
  ASSERT_EQ(f.robots.size(), 1u);
  ASSERT_EQ(f.robots[0].views.size(), s.beacons.size());
  for (size_t b = 0; b < s.beacons.size(); ++b) {
    const Eigen::Vector2d d = s.beacons[b].pos_m - Eigen::Vector2d(1.2, 0.7);
    const BeaconView& v = f.robots[0].views[b];
    EXPECT_EQ(v.beacon, static_cast<int>(b));
    EXPECT_NEAR(v.distance_m, d.norm(), 1e-12);
    // counter-clockwise from the heading (30 deg), in [0, 360).
    EXPECT_NEAR(v.bearing_rad, WrapTwoPi(std::atan2(d.y(), d.x()) - DegToRad(30.0)), 1e-12) << b;
    EXPECT_TRUE(v.in_range()) << b;
  }
}

TEST(SceneFrame, EveryTurnGivesAnEstimateOrACountedFailure) {
  const SceneDef s = Eurobot();
  for (const int turns : {1, 7, 40}) {
    FrameOptions o;
    o.turns = turns;
    const SceneFrame f = BuildSceneFrame(s, o);
    const RobotFrame& r = f.robots[0];
    ASSERT_EQ(r.turns.size(), static_cast<size_t>(turns));
    for (int t = 0; t < turns; ++t) EXPECT_EQ(r.turns[static_cast<size_t>(t)].turn, t);
    EXPECT_EQ(static_cast<int>(r.estimates.size()) + r.failed_estimates, turns);
    EXPECT_EQ(r.failed_estimates, 0) << "three beacons in range, accepted every turn";
    EXPECT_FALSE(f.has_map);
  }
  // without estimates: the turns only.
  FrameOptions o;
  o.turns = 5;
  o.estimates = false;
  const SceneFrame f = BuildSceneFrame(s, o);
  EXPECT_EQ(f.robots[0].turns.size(), 5u);
  EXPECT_TRUE(f.robots[0].estimates.empty());
  EXPECT_FALSE(f.robots[0].has_ellipse);
}

TEST(SceneFrame, TheEllipseIsAtTheTruePoseScaledByItsSigmas) {
  const SceneDef s = Eurobot();
  FrameOptions o;
  o.turns = 1;
  o.ellipse_k_sigma = 1.0;
  const RobotFrame one = BuildSceneFrame(s, o).robots[0];
  o.ellipse_k_sigma = 3.0;
  const RobotFrame three = BuildSceneFrame(s, o).robots[0];
  ASSERT_TRUE(one.has_ellipse);
  ASSERT_TRUE(three.has_ellipse);
  EXPECT_EQ(three.predicted_status, PoseStatus::kOk);
  EXPECT_EQ(three.ellipse.centre_m, Eigen::Vector2d(1.2, 0.7));
  EXPECT_NEAR(three.ellipse.semi_major_m, 3.0 * one.ellipse.semi_major_m, 1e-15);
  EXPECT_NEAR(three.ellipse.semi_minor_m, 3.0 * one.ellipse.semi_minor_m, 1e-15);
  EXPECT_DOUBLE_EQ(three.ellipse.k_sigma, 3.0);
  EXPECT_GE(three.ellipse.semi_major_m, three.ellipse.semi_minor_m);
  // millimetres at the middle of a 3 m x 2 m table (docs/positioning.md).
  EXPECT_GT(one.ellipse.semi_major_m, 1e-4);
  EXPECT_LT(one.ellipse.semi_major_m, 1e-2);
}

TEST(SceneFrame, EstimatesFallInsideThePredictedEllipseAsAGaussianWould) {
  const SceneDef s = Eurobot();
  FrameOptions o;
  o.turns = 400;
  o.ellipse_k_sigma = 2.0;
  const RobotFrame r = BuildSceneFrame(s, o).robots[0];
  ASSERT_TRUE(r.has_ellipse);
  ASSERT_EQ(r.estimates.size(), 400u);
  // inside the 2-sigma ellipse: 1 - exp(-2) = 86.5 % of a 2-D Gaussian.
  const ErrorEllipse& e = r.ellipse;
  const Eigen::Vector2d major(std::cos(e.angle_rad), std::sin(e.angle_rad));
  const Eigen::Vector2d minor(-major.y(), major.x());
  int inside = 0;
  for (const PoseEstimate& est : r.estimates) {
    const Eigen::Vector2d d = est.pose.pos_m - e.centre_m;
    const double u = d.dot(major) / e.semi_major_m, v = d.dot(minor) / e.semi_minor_m;
    inside += u * u + v * v <= 1.0;
  }
  // binomial spread of 400 draws at p = 0.865: sigma 1.7 %; 4 sigma either side.
  const double share = inside / 400.0;
  EXPECT_NEAR(share, 1.0 - std::exp(-2.0), 0.07) << inside << " of 400";
}

TEST(SceneFrame, ARobotSeeingTwoBeaconsHasNoFix) {
  SceneDef s = Eurobot();
  s.beacons.resize(2);
  FrameOptions o;
  o.turns = 6;
  const RobotFrame r = BuildSceneFrame(s, o).robots[0];
  EXPECT_EQ(r.turns.size(), 6u);
  EXPECT_TRUE(r.estimates.empty());
  EXPECT_EQ(r.failed_estimates, 6);
  EXPECT_FALSE(r.has_ellipse);
  EXPECT_EQ(r.predicted_status, PoseStatus::kTooFewBearings);
}

TEST(SceneFrame, TheMapIsTheSceneGrid) {
  SceneDef s = Eurobot();
  s.positioning.grid_m = 0.1;
  FrameOptions o;
  o.turns = 1;
  o.precision_map = true;
  const SceneFrame f = BuildSceneFrame(s, o);
  ASSERT_TRUE(f.has_map);
  EXPECT_EQ(f.map.summary.cells, 30 * 20);
  EXPECT_DOUBLE_EQ(f.map.cell_m, 0.1);
}

TEST(SceneFrame, OptionsComeFromTheRenderSectionAndAreChecked) {
  SceneDef s = Eurobot();
  s.render.turns = 12;
  s.render.ellipse_k_sigma = 2.5;
  const FrameOptions o = FrameOptionsFrom(s);
  EXPECT_EQ(o.turns, 12);
  EXPECT_EQ(o.ellipse_k_sigma, 2.5);
  std::string why;
  EXPECT_TRUE(o.Validate(&why)) << why;
  for (const int turns : {0, 100001}) {
    FrameOptions bad;
    bad.turns = turns;
    EXPECT_FALSE(bad.Validate(&why));
    EXPECT_EQ(why, "turns: expected 1..100000, found " + std::to_string(turns));
  }
  for (const double k : {0.0, 10.5, static_cast<double>(NAN)}) {
    FrameOptions bad;
    bad.ellipse_k_sigma = k;
    EXPECT_FALSE(bad.Validate(&why)) << k;
    EXPECT_EQ(why, "ellipse_k_sigma: expected a number in (0, 10]");
  }
}

TEST(SceneFrame, TheSameSeedGivesTheSameFrame) {
  SceneDef s = Eurobot();
  FrameOptions o;
  o.turns = 10;
  const RobotFrame a = BuildSceneFrame(s, o).robots[0];
  const RobotFrame b = BuildSceneFrame(s, o).robots[0];
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (size_t k = 0; k < a.estimates.size(); ++k) EXPECT_EQ(a.estimates[k].pose.pos_m, b.estimates[k].pose.pos_m);
  s.seed = 2;
  const RobotFrame c = BuildSceneFrame(s, o).robots[0];
  EXPECT_NE(a.estimates[0].pose.pos_m, c.estimates[0].pose.pos_m);
}

}  // namespace
}  // namespace beams::render
