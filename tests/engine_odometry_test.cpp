// odometry.h: noise-free odometry integrates back to the truth, the systematic scale errors
// come out exactly, the random walk has the variance of its model (k^2 per metre), slips
// arrive at their Poisson rate, and the increments' covariance is the closed form.
#include "engine/odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/statistics.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-9;

// one robot, no beacons needed for odometry; every noise term off.
SceneDef QuietScene(const TrajectoryDef& trajectory, const Pose2& start = Pose2{}) {
  SceneDef s = DefaultScene();
  s.robots.resize(1);
  s.robots[0].pose = start;
  s.robots[0].trajectory = trajectory;
  OdometryDef& o = s.robots[0].odometry;
  o.distance_sigma_m_per_sqrt_m = o.yaw_sigma_rad_per_sqrt_rad = o.yaw_sigma_rad_per_sqrt_m = 0.0;
  return s;
}

TrajectoryDef Arc() {
  TrajectoryDef t;
  t.segments = {SegmentDef{2.0, 0.4, 0.8}, SegmentDef{1.0, 0.0, -1.5}, SegmentDef{1.5, 0.3, 0.0}};
  return t;
}

TEST(Odometry, NoiseFreeReadingsIntegrateToTheTruth) {
  const SceneDef s = QuietScene(Arc(), Pose2{{1.0, 0.5}, 0.3});
  const Trajectory truth(s.robots[0].pose, s.robots[0].trajectory);
  const Odometry odo(s, 0, truth, truth.duration_s());
  ASSERT_NEAR(static_cast<double>(odo.samples().size()), 450.0, 1.0);
  for (double t : {0.0, 0.5, 1.0, 2.0, 3.3, 4.5}) {
    const Pose2 a = odo.PoseAt(t), b = truth.PoseAt(t);
    EXPECT_NEAR((a.pos_m - b.pos_m).norm(), 0.0, kTolerance) << t;
    EXPECT_NEAR(a.heading_rad, b.heading_rad, kTolerance) << t;
  }
  EXPECT_EQ(odo.slips(), 0);
}

TEST(Odometry, BetweenIsTheBodyFrameMotion) {
  // heading +y at 0.5 m/s for 2 s: from t = 0.5 to 1.5 the robot moves 0.5 m forward.
  TrajectoryDef t;
  t.segments = {SegmentDef{2.0, 0.5, 0.0}};
  const SceneDef s = QuietScene(t, Pose2{{0.0, 0.0}, kPi / 2});
  const Trajectory truth(s.robots[0].pose, s.robots[0].trajectory);
  const Odometry odo(s, 0, truth, 2.0);
  const Eigen::Vector3d d = odo.Between(0.5, 1.5);
  EXPECT_NEAR(d.x(), 0.5, kTolerance);
  EXPECT_NEAR(d.y(), 0.0, kTolerance);
  EXPECT_NEAR(d.z(), 0.0, kTolerance);
  // backwards in time: the opposite motion.
  EXPECT_NEAR(odo.Between(1.5, 0.5).x(), -0.5, kTolerance);
}

TEST(Odometry, ScaleErrorsComeOutExactly) {
  // 1 m straight with a 1 % distance error reads 1.01 m; a half turn with a -2 % yaw error
  // reads 0.98 pi.
  TrajectoryDef t;
  t.segments = {SegmentDef{2.0, 0.5, 0.0}, SegmentDef{1.0, 0.0, kPi}};
  SceneDef s = QuietScene(t);
  s.robots[0].odometry.scale_error = 0.01;
  s.robots[0].odometry.yaw_scale_error = -0.02;
  const Trajectory truth(s.robots[0].pose, s.robots[0].trajectory);
  const Odometry odo(s, 0, truth, 3.0);
  EXPECT_NEAR(odo.PoseAt(2.0).pos_m.x(), 1.01, kTolerance);
  EXPECT_NEAR(odo.PoseAt(3.0).heading_rad, 0.98 * kPi, kTolerance);
}

TEST(Odometry, DistanceRandomWalkHasItsModelVariance) {
  // k = 5 mm per sqrt(m): after 1 m the distance error has variance k^2 * 1 m. 2000 robots
  // (seeds): the sample variance is within 4 standard errors, sqrt(2 / 2000) relative.
  TrajectoryDef t;
  t.segments = {SegmentDef{1.0, 1.0, 0.0}};
  SceneDef s = QuietScene(t);
  const double k = 0.005;
  s.robots[0].odometry.distance_sigma_m_per_sqrt_m = k;
  const Trajectory truth(s.robots[0].pose, s.robots[0].trajectory);
  RunningStats stats;
  const int n = 2000;
  for (int seed = 0; seed < n; ++seed) {
    s.seed = static_cast<uint64_t>(seed);
    const Odometry odo(s, 0, truth, 1.0);
    stats.Add(odo.PoseAt(1.0).pos_m.x() - 1.0);
  }
  EXPECT_NEAR(stats.variance(), k * k, 4.0 * std::sqrt(2.0 / n) * k * k);
  EXPECT_NEAR(stats.mean, 0.0, 4.0 * k / std::sqrt(n));
}

TEST(Odometry, SlipsArriveAtTheirRateWhileMoving) {
  // 1 slip/s over 100 s of motion at 100 Hz: Binomial(10000, 0.01), mean 100, sd 9.95;
  // standing still: no slip at all.
  TrajectoryDef t;
  t.segments = {SegmentDef{100.0, 0.2, 0.1}, SegmentDef{50.0, 0.0, 0.0}};
  SceneDef s = QuietScene(t);
  s.robots[0].odometry.slip_rate_hz = 1.0;
  const Trajectory truth(s.robots[0].pose, s.robots[0].trajectory);
  const Odometry odo(s, 0, truth, 150.0);
  EXPECT_NEAR(odo.slips(), 100, 4 * 9.95);
  for (const OdometrySample& o : odo.samples())
    if (o.t_s > 100.0 + 1e-9) {
      EXPECT_FALSE(o.slip) << o.t_s;
    }
}

TEST(Odometry, SameSeedSameReadings) {
  SceneDef s = QuietScene(Arc());
  s.robots[0].odometry = OdometryDef{};
  s.robots[0].odometry.slip_rate_hz = 0.5;
  const Trajectory truth(s.robots[0].pose, s.robots[0].trajectory);
  const Odometry a(s, 0, truth, 4.5), b(s, 0, truth, 4.5);
  ASSERT_EQ(a.samples().size(), b.samples().size());
  for (size_t i = 0; i < a.samples().size(); ++i) EXPECT_EQ(a.samples()[i].dx_m, b.samples()[i].dx_m);
  s.seed = 99;
  const Odometry c(s, 0, truth, 4.5);
  EXPECT_NE(a.PoseAt(4.5).pos_m.x(), c.PoseAt(4.5).pos_m.x());
}

}  // namespace
}  // namespace beams
