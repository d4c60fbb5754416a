// trajectory.h: closed-form poses of arcs, straight legs and turns in place, checked against
// hand-computed geometry (a half circle of radius v / w, a 3-4-5 leg), the shorter way round
// for headings, standing still after the end, and the scene's "trajectory" section.
#include "engine/scene.h"
#include "engine/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;

RobotDef RobotAt(double x, double y, double heading_deg) {
  RobotDef r;
  r.pose.pos_m = {x, y};
  r.pose.heading_rad = DegToRad(heading_deg);
  return r;
}

TEST(Trajectory, StandingRobotStaysPut) {
  const Trajectory t(Pose2{{1.0, 2.0}, 0.5});
  for (double s : {-1.0, 0.0, 3.0, 1e6}) {
    const MotionState m = t.At(s);
    EXPECT_EQ(m.pose.pos_m, Eigen::Vector2d(1.0, 2.0));
    EXPECT_EQ(m.pose.heading_rad, 0.5);
    EXPECT_EQ(m.yaw_rate_rad_per_s, 0.0);
    EXPECT_EQ(m.velocity_mps.norm(), 0.0);
  }
  EXPECT_EQ(t.duration_s(), 0.0);
  EXPECT_TRUE(t.StillDuring(0.0, 10.0));
}

TEST(Trajectory, ArcIsAHalfCircleOfRadiusSpeedOverYawRate) {
  // v = 0.5 m/s, w = 1 rad/s for pi s from the origin heading +x: a half circle of radius
  // 0.5 m centred on (0, 0.5); a quarter of the way round at t = pi/2.
  RobotDef r = RobotAt(0.0, 0.0, 0.0);
  r.trajectory.segments.push_back(SegmentDef{kPi, 0.5, 1.0});
  const Trajectory t(r.pose, r.trajectory);
  EXPECT_NEAR(t.duration_s(), kPi, kTolerance);
  const MotionState q = t.At(kPi / 2);
  EXPECT_NEAR(q.pose.pos_m.x(), 0.5, kTolerance);
  EXPECT_NEAR(q.pose.pos_m.y(), 0.5, kTolerance);
  EXPECT_NEAR(q.pose.heading_rad, kPi / 2, kTolerance);
  EXPECT_NEAR(q.velocity_mps.x(), 0.0, kTolerance);
  EXPECT_NEAR(q.velocity_mps.y(), 0.5, kTolerance);
  EXPECT_NEAR(q.yaw_rate_rad_per_s, 1.0, kTolerance);
  const Pose2 end = t.PoseAt(kPi);
  EXPECT_NEAR(end.pos_m.x(), 0.0, kTolerance);
  EXPECT_NEAR(end.pos_m.y(), 1.0, kTolerance);
  EXPECT_NEAR(end.heading_rad, kPi, kTolerance);
  // after the end: standing at the end pose.
  const MotionState after = t.At(10.0);
  EXPECT_NEAR(after.pose.pos_m.y(), 1.0, kTolerance);
  EXPECT_EQ(after.yaw_rate_rad_per_s, 0.0);
  EXPECT_EQ(after.velocity_mps.norm(), 0.0);
}

TEST(Trajectory, SegmentsChainAndAStraightOneHasNoYaw) {
  // 2 s straight at 0.3 m/s, then a turn in place of +90 deg in 1 s, then 1 s at 0.2 m/s.
  RobotDef r = RobotAt(1.0, 1.0, 0.0);
  r.trajectory.segments = {SegmentDef{2.0, 0.3, 0.0}, SegmentDef{1.0, 0.0, kPi / 2}, SegmentDef{1.0, 0.2, 0.0}};
  const Trajectory t(r.pose, r.trajectory);
  EXPECT_NEAR(t.PoseAt(2.0).pos_m.x(), 1.6, kTolerance);
  EXPECT_NEAR(t.PoseAt(2.5).heading_rad, kPi / 4, kTolerance);
  EXPECT_NEAR(t.PoseAt(2.5).pos_m.x(), 1.6, kTolerance);
  const Pose2 end = t.PoseAt(4.0);
  EXPECT_NEAR(end.pos_m.x(), 1.6, kTolerance);
  EXPECT_NEAR(end.pos_m.y(), 1.2, kTolerance);
  EXPECT_FALSE(t.StillDuring(0.0, 1.0));
  EXPECT_TRUE(t.StillDuring(4.0, 9.0));
  EXPECT_NEAR(t.max_yaw_rate_rad_per_s(), kPi / 2, kTolerance);
  EXPECT_NEAR(t.max_speed_mps(), 0.3, kTolerance);
}

TEST(Trajectory, WaypointWithoutHeadingTurnsInPlaceThenDrives) {
  // from the origin heading +x to (0, 3) at 1 m/s with a 90 deg/s turn rate: 1 s turning
  // (pi/2 at pi/2 rad/s), then 3 s along +y.
  RobotDef r = RobotAt(0.0, 0.0, 0.0);
  r.trajectory.turn_rate_rad_per_s = kPi / 2;
  WaypointDef w;
  w.pos_m = {0.0, 3.0};
  w.speed_mps = 1.0;
  r.trajectory.waypoints.push_back(w);
  const Trajectory t(r.pose, r.trajectory);
  EXPECT_NEAR(t.duration_s(), 4.0, kTolerance);
  const MotionState turning = t.At(0.5);
  EXPECT_NEAR(turning.pose.heading_rad, kPi / 4, kTolerance);
  EXPECT_NEAR(turning.pose.pos_m.norm(), 0.0, kTolerance);
  EXPECT_NEAR(turning.yaw_rate_rad_per_s, kPi / 2, kTolerance);
  const MotionState driving = t.At(2.5);
  EXPECT_NEAR(driving.pose.pos_m.y(), 1.5, kTolerance);
  EXPECT_NEAR(driving.pose.heading_rad, kPi / 2, kTolerance);
  EXPECT_NEAR(driving.velocity_mps.y(), 1.0, kTolerance);
  EXPECT_EQ(driving.yaw_rate_rad_per_s, 0.0);
}

TEST(Trajectory, WaypointWithHeadingTurnsWhileDrivingAThreeFourFiveLeg) {
  // (0, 0) heading 0 to (4, 3) at 1 m/s, arriving at 90 deg: a 5 s leg at (0.8, 0.6) m/s
  // with the heading growing by pi/2 over 5 s.
  RobotDef r = RobotAt(0.0, 0.0, 0.0);
  WaypointDef w;
  w.pos_m = {4.0, 3.0};
  w.speed_mps = 1.0;
  w.has_heading = true;
  w.heading_rad = kPi / 2;
  w.wait_s = 2.0;
  r.trajectory.waypoints.push_back(w);
  const Trajectory t(r.pose, r.trajectory);
  EXPECT_NEAR(t.duration_s(), 7.0, kTolerance);
  const MotionState m = t.At(2.5);
  EXPECT_NEAR(m.pose.pos_m.x(), 2.0, kTolerance);
  EXPECT_NEAR(m.pose.pos_m.y(), 1.5, kTolerance);
  EXPECT_NEAR(m.pose.heading_rad, kPi / 4, kTolerance);
  EXPECT_NEAR(m.velocity_mps.x(), 0.8, kTolerance);
  EXPECT_NEAR(m.yaw_rate_rad_per_s, kPi / 10, kTolerance);
  // the wait: standing at the waypoint.
  EXPECT_TRUE(t.StillDuring(5.0, 7.0));
  EXPECT_NEAR(t.PoseAt(6.0).pos_m.x(), 4.0, kTolerance);
}

TEST(Trajectory, HeadingsGoTheShorterWayAndStayContinuous) {
  // from 350 deg to a heading of 10 deg: +20 deg, not -340 deg; the heading is unwrapped.
  RobotDef r = RobotAt(0.0, 0.0, 350.0);
  r.trajectory.turn_rate_rad_per_s = DegToRad(20.0);
  WaypointDef w;
  w.pos_m = {0.0, 0.0};
  w.has_heading = true;
  w.heading_rad = DegToRad(10.0);
  r.trajectory.waypoints.push_back(w);
  const Trajectory t(r.pose, r.trajectory);
  EXPECT_NEAR(t.duration_s(), 1.0, 1e-9);
  EXPECT_NEAR(t.PoseAt(1.0).heading_rad, DegToRad(370.0), 1e-12);
  EXPECT_NEAR(t.PoseAt(0.5).heading_rad, DegToRad(360.0), 1e-12);
}

TEST(Trajectory, ValidateNamesTheBadField) {
  std::string why;
  TrajectoryDef d;
  EXPECT_TRUE(ValidateTrajectory(d, &why));
  d.waypoints.push_back(WaypointDef{});
  d.segments.push_back(SegmentDef{});
  EXPECT_FALSE(ValidateTrajectory(d, &why));
  EXPECT_NE(why.find("not both"), std::string::npos);
  d.waypoints.clear();
  d.segments[0].duration_s = 0.0;
  EXPECT_FALSE(ValidateTrajectory(d, &why));
  EXPECT_NE(why.find("segments[0].duration_s"), std::string::npos);
  d.segments[0] = SegmentDef{1.0, 0.0, 2.0 * kMaxYawRate_rad_per_s};
  EXPECT_FALSE(ValidateTrajectory(d, &why));
}

TEST(TrajectoryScene, ParsesWaypointsAndSegments) {
  const SceneLoadResult r = ParseScene(R"({"beacons": [{"x_m": 0, "y_m": 0}], "robots": [
      {"x_m": 0, "y_m": 0, "trajectory": {"turn_rate_deg_s": 90,
        "waypoints": [{"x_m": 0, "y_m": 3, "speed_mps": 1, "wait_s": 1}, {"x_m": 1, "y_m": 3, "heading_deg": 0}]}},
      {"x_m": 1, "y_m": 1, "trajectory": {"segments": [{"duration_s": 2, "speed_mps": 0.3, "yaw_rate_deg_s": -45}]}}]})",
                                       "t.json");
  ASSERT_TRUE(r.ok) << r.message;
  const TrajectoryDef& a = r.scene.robots[0].trajectory;
  ASSERT_EQ(a.waypoints.size(), 2u);
  EXPECT_NEAR(a.turn_rate_rad_per_s, kPi / 2, kTolerance);
  EXPECT_FALSE(a.waypoints[0].has_heading);
  EXPECT_TRUE(a.waypoints[1].has_heading);
  EXPECT_EQ(a.waypoints[0].wait_s, 1.0);
  EXPECT_EQ(a.waypoints[1].speed_mps, 0.5);  // the default
  const TrajectoryDef& b = r.scene.robots[1].trajectory;
  ASSERT_EQ(b.segments.size(), 1u);
  EXPECT_NEAR(b.segments[0].yaw_rate_rad_per_s, -kPi / 4, kTolerance);
  // the same trajectory as the hand-built one: 1 s turning, 3 s driving, 1 s waiting.
  EXPECT_NEAR(Trajectory(r.scene.robots[0].pose, r.scene.robots[0].trajectory).PoseAt(5.0).pos_m.y(), 3.0, kTolerance);
  // it survives the round trip through SceneToJson.
  const SceneLoadResult again = ParseScene(SceneToJson(r.scene), "again.json");
  ASSERT_TRUE(again.ok) << again.message;
  EXPECT_EQ(SceneToJson(again.scene), SceneToJson(r.scene));
}

TEST(TrajectoryScene, BadFieldsNameTheirPath) {
  struct Case {
    const char* trajectory;
    const char* path;
  };
  const Case cases[] = {
      {R"({"waypoints": [{"x_m": 1, "y_m": 1}], "segments": [{"duration_s": 1}]})", "robots[0].trajectory.segments"},
      {R"({"waypoints": [{"x_m": 1, "y_m": 1, "speed_mps": 0}]})", "robots[0].trajectory.waypoints[0].speed_mps"},
      {R"({"waypoints": [{"x_m": 1}]})", "robots[0].trajectory.waypoints[0].y_m"},
      {R"({"segments": [{"duration_s": 1, "yaw_rate_deg_s": 1000}]})", "robots[0].trajectory.segments[0].yaw_rate_deg_s"},
      {R"({"segments": [{"duration_s": 1, "speeed_mps": 1}]})", "robots[0].trajectory.segments[0]"},
      {R"({"waypoints": [{"x_m": 0.01, "y_m": 0, "speed_mps": 5, "heading_deg": 179}]})", "robots[0].trajectory.waypoints"},
  };
  for (const Case& c : cases) {
    const std::string text = std::string(R"({"beacons": [{"x_m": 0, "y_m": 0}], "robots": [{"x_m": 0, "y_m": 0, "trajectory": )") +
                             c.trajectory + "}]}";
    const SceneLoadResult r = ParseScene(text, "bad.json");
    EXPECT_FALSE(r.ok) << c.trajectory;
    EXPECT_NE(r.message.find(std::string("bad.json: ") + c.path), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace beams
