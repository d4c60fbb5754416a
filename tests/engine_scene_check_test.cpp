// engine/scene_check.h: each check on a tiny scene made to trip it, and the shipped
// EUROBOT scene clean.
#include "engine/scene_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/optics.h"

namespace beams {
namespace {

SceneDef Parse(const std::string& json) {
  const SceneLoadResult r = ParseScene(json, "inline.json");
  EXPECT_TRUE(r.ok) << r.message;
  return r.scene;
}

// three beacons around a 3 x 2 m table, in range everywhere and far apart in angle.
constexpr const char* kBeacons = R"("beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1.0}])";

std::vector<std::string> Paths(const std::vector<SceneWarning>& w) {
  std::vector<std::string> out;
  for (const SceneWarning& x : w) out.push_back(x.path);
  return out;
}

TEST(SceneCheck, ThreeBeaconsAroundTheTableAreClean) {
  EXPECT_TRUE(CheckScene(Parse(std::string("{") + kBeacons + R"(, "robots": [{"x_m": 1.0, "y_m": 0.7}]})")).empty());
}

TEST(SceneCheck, TheShippedEurobotSceneIsClean) {
  const SceneLoadResult r = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/eurobot.json");
  ASSERT_TRUE(r.ok) << r.message;
  const std::vector<SceneWarning> w = CheckScene(r.scene);
  EXPECT_TRUE(w.empty()) << w.front().path << ": " << w.front().message;
}

TEST(SceneCheck, ACoordinateInMillimetresIsNamed) {
  const std::vector<SceneWarning> w = CheckScene(Parse(
      R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3062, "y_m": 1.0}],
          "robots": [{"x_m": 1000, "y_m": 700}]})"));
  // the beacon in mm is not also reported out of range or off the table: one warning each.
  EXPECT_EQ(Paths(w), (std::vector<std::string>{"beacons[2].x_m", "robots[0].x_m", "robots[0].y_m"}));
  EXPECT_NE(w[0].message.find("3.062 m"), std::string::npos) << w[0].message;
}

TEST(SceneCheck, ATrueFarCoordinateIsNotTakenForMillimetres) {
  // 500 m / 1000 = 0.5 m would be on the table, but -50 m is just far: off the table only.
  const std::vector<SceneWarning> w = CheckScene(Parse(std::string("{") + kBeacons + R"(, "robots": [{"x_m": -50, "y_m": 1}]})"));
  EXPECT_EQ(Paths(w), std::vector<std::string>{"robots[0].x_m"});
  EXPECT_NE(w[0].message.find("off the"), std::string::npos);
}

TEST(SceneCheck, RobotsAndWaypointsOffTheTable) {
  const std::vector<SceneWarning> w = CheckScene(Parse(std::string("{") + kBeacons + R"(, "robots": [
      {"x_m": 1.0, "y_m": 2.5},
      {"x_m": 0.10, "y_m": 1.0, "radius_m": 0.15},
      {"x_m": 1.0, "y_m": 1.0, "trajectory": {"waypoints": [{"x_m": 2.0, "y_m": 1.0}, {"x_m": 3.4, "y_m": 1.0}]}}]})"));
  EXPECT_EQ(Paths(w), (std::vector<std::string>{"robots[0].y_m", "robots[1].radius_m", "robots[2].trajectory.waypoints[1].x_m"}));
  // the footprint of robot 2 reaches 0.15 - 0.10 = 0.05 m beyond the edge.
  EXPECT_NE(w[1].message.find("reaches 0.050 m"), std::string::npos) << w[1].message;
}

TEST(SceneCheck, ABeaconFarOutsideTheTable) {
  const std::vector<SceneWarning> w = CheckScene(Parse(
      R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 4.5, "y_m": 1.0}]})"));
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w[0].path, "beacons[2].x_m");
  EXPECT_NE(w[0].message.find("1.500 m outside"), std::string::npos) << w[0].message;
}

TEST(SceneCheck, OutOfRangeShareIsTheTableBeyondTheRangeCircle) {
  // one beacon at the corner of an 8 x 8 m table: in range inside the quarter disc of the
  // receiver's range R (engine/optics.h), out of range on the rest of the table.
  const SceneDef s = Parse(R"({"table": {"width_m": 8, "height_m": 8},
      "beacons": [{"x_m": 0, "y_m": 0}, {"x_m": 8, "y_m": 0.001}, {"x_m": 0.001, "y_m": 8}]})");
  const double r = MaxRange_m(s.sensor, s.beacons[0].power_w);
  ASSERT_LT(r, 8.0) << "the quarter disc must fit the table";
  const double expected = 1.0 - std::numbers::pi * r * r / 4.0 / 64.0;
  const std::vector<SceneWarning> w = CheckScene(s);
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w[0].path, "beacons[0].power_mw");
  // nodes every 2 cm: the boundary cells err by about perimeter x step / area.
  constexpr double kGridShareTolerance = 0.005;
  EXPECT_NEAR(w[0].table_share, expected, kGridShareTolerance);
}

TEST(SceneCheck, TwoBeaconsOnOneSpotMergeEverywhere) {
  const std::vector<SceneWarning> w = CheckScene(Parse(
      R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1.0},
                      {"x_m": 3.062, "y_m": 1.001}]})"));
  ASSERT_EQ(w.size(), 1u) << w.front().message;
  EXPECT_EQ(w[0].path, "beacons[2]");
  EXPECT_NE(w[0].message.find("B3 and B4 (beacons[3])"), std::string::npos) << w[0].message;
  EXPECT_DOUBLE_EQ(w[0].table_share, 1.0);
}

}  // namespace
}  // namespace beams
