// ekf.h: the prediction and the bearing update against their closed forms (a beacon straight
// ahead at distance D), the innovation gate, convergence from an offset start on exact
// bearings, and the guards (no state yet, a beacon on the robot, bad options).
#include "engine/onboard/ekf.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;

// an EKF without the process floor, with the given odometry random walks.
PoseEkf Filter(double k_distance = 0.01, double gate = 4.0) {
  OdometryNoise odo;
  odo.distance_sigma_m_per_sqrt_m = k_distance;
  odo.yaw_sigma_rad_per_sqrt_rad = 0.0;
  odo.yaw_sigma_rad_per_sqrt_m = 0.0;
  EkfOptions o;
  o.process_sigma_m_per_sqrt_s = 0.0;
  o.process_sigma_rad_per_sqrt_s = 0.0;
  o.bearing_sigma_floor_rad = 0.0;
  o.gate_sigma = gate;
  return PoseEkf(odo, o);
}

TEST(Ekf, PredictionMovesTheStateAndGrowsTheCovariance) {
  // from the origin heading +x with only a heading uncertainty s_th, driving d metres:
  // the lateral variance becomes d^2 s_th^2 (the lever arm), the along-track one k^2 d.
  PoseEkf f = Filter(0.01);
  const double s_th = 0.02, d = 0.5;
  f.Initialise(Pose2{}, Eigen::Vector3d(0.0, 0.0, s_th * s_th).asDiagonal());
  f.Predict(Eigen::Vector3d(d, 0.0, 0.0), 1.0);
  EXPECT_NEAR(f.state().x(), d, kTolerance);
  EXPECT_NEAR(f.state().y(), 0.0, kTolerance);
  const Eigen::Matrix3d& p = f.covariance();
  EXPECT_NEAR(p(0, 0), 0.01 * 0.01 * d, kTolerance);
  EXPECT_NEAR(p(1, 1), d * d * s_th * s_th, kTolerance);
  EXPECT_NEAR(p(1, 2), d * s_th * s_th, kTolerance);
  EXPECT_NEAR(p(2, 2), s_th * s_th, kTolerance);
  // a body-frame increment turned by the heading: at +90 deg, forward is +y.
  f.Initialise(Pose2{{1.0, 1.0}, kPi / 2}, Eigen::Matrix3d::Zero());
  f.Predict(Eigen::Vector3d(2.0, 1.0, 0.25), 0.0);
  EXPECT_NEAR(f.state().x(), 0.0, kTolerance);
  EXPECT_NEAR(f.state().y(), 3.0, kTolerance);
  EXPECT_NEAR(f.state().z(), kPi / 2 + 0.25, kTolerance);
}

TEST(Ekf, BearingUpdateIsTheScalarKalmanGain) {
  // state at the origin heading 0, P = diag(sx^2, sy^2, st^2), beacon at (D, 0): H = (0,
  // -1/D, -1), S = sy^2/D^2 + st^2 + R, and a measured bearing eps moves y by -sy^2 eps /
  // (D S) and the heading by -st^2 eps / S.
  PoseEkf f = Filter();
  const double sx = 0.01, sy = 0.02, st = 0.01, d = 2.0, r = 1e-6, eps = 0.001;
  f.Initialise(Pose2{}, Eigen::Vector3d(sx * sx, sy * sy, st * st).asDiagonal());
  double z = 0.0;
  ASSERT_EQ(f.Update({d, 0.0}, eps, r, &z), EkfUpdate::kAccepted);
  const double s = sy * sy / (d * d) + st * st + r;
  EXPECT_NEAR(z, eps / std::sqrt(s), 1e-12);
  EXPECT_NEAR(f.state().x(), 0.0, kTolerance);
  EXPECT_NEAR(f.state().y(), -sy * sy * eps / (d * s), kTolerance);
  EXPECT_NEAR(WrapPi(f.state().z()), -st * st * eps / s, kTolerance);
  // the variance along the measured direction shrinks: st'^2 = st^2 (1 - st^2 / S).
  EXPECT_NEAR(f.covariance()(2, 2), st * st * (1.0 - st * st / s), 1e-15);
  EXPECT_NEAR(f.covariance()(0, 0), sx * sx, 1e-15);
}

TEST(Ekf, GateKeepsAFarBearingOutAndCountsTheRun) {
  PoseEkf f = Filter(0.01, 4.0);
  f.Initialise(Pose2{}, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
  const Eigen::Vector3d before = f.state();
  // sqrt(S) ~ 0.012 rad: 10 deg is ~15 sigmas.
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(f.Update({2.0, 0.0}, DegToRad(10.0), 1e-6), EkfUpdate::kGated);
    EXPECT_EQ(f.consecutive_gated(), i);
  }
  EXPECT_EQ(f.state(), before);
  EXPECT_EQ(f.Update({2.0, 0.0}, DegToRad(0.1), 1e-6), EkfUpdate::kAccepted);
  EXPECT_EQ(f.consecutive_gated(), 0);
}

TEST(Ekf, ConvergesFromAnOffsetStartOnExactBearings) {
  // the robot stands at (1, 0.7) heading 30 deg; the filter starts 5 cm and 2 deg off.
  const Pose2 truth{{1.0, 0.7}, DegToRad(30.0)};
  const Eigen::Vector2d beacons[] = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0}, {1.5, 2.062}};
  PoseEkf f = Filter();
  f.Initialise(Pose2{{1.03, 0.66}, DegToRad(32.0)}, Eigen::Vector3d(0.01, 0.01, 0.003).asDiagonal());
  for (int round = 0; round < 20; ++round) {
    for (const Eigen::Vector2d& b : beacons) {
      const Eigen::Vector2d d = b - truth.pos_m;
      ASSERT_EQ(f.Update(b, std::atan2(d.y(), d.x()) - truth.heading_rad, 1e-6), EkfUpdate::kAccepted);
    }
  }
  EXPECT_LT((f.pose().pos_m - truth.pos_m).norm(), 1e-4);
  EXPECT_LT(std::abs(WrapPi(f.pose().heading_rad - truth.heading_rad)), 1e-4);
}

TEST(Ekf, GuardsAndOptions) {
  PoseEkf f = Filter();
  EXPECT_EQ(f.Update({1.0, 0.0}, 0.0, 1e-6), EkfUpdate::kUninitialised);
  f.Initialise(Pose2{{1.0, 0.0}, 0.0}, Eigen::Matrix3d::Identity() * 1e-4);
  EXPECT_EQ(f.Update({1.0, 0.0}, 0.0, 1e-6), EkfUpdate::kDegenerate);
  EXPECT_EQ(f.Update({2.0, 0.0}, NAN, 1e-6), EkfUpdate::kDegenerate);
  EXPECT_EQ(f.Update({2.0, 0.0}, 0.0, 0.0), EkfUpdate::kDegenerate);
  std::string why;
  EkfOptions o;
  EXPECT_TRUE(o.Validate(&why));
  o.gate_sigma = 0.0;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("gate_sigma"), std::string::npos);
  o = EkfOptions{};
  o.reset_after = 0;
  EXPECT_FALSE(o.Validate(&why));
}

TEST(Ekf, IncrementCovarianceIsTheClosedForm) {
  OdometryNoise d;
  d.distance_sigma_m_per_sqrt_m = 0.01;
  d.yaw_sigma_rad_per_sqrt_rad = 0.02;
  d.yaw_sigma_rad_per_sqrt_m = 0.005;
  // a 3-4-5 increment (ds = 0.05 m along (0.8, 0.6)) with a 0.1 rad turn.
  const Eigen::Matrix3d q = IncrementCovariance(d, Eigen::Vector3d(0.04, 0.03, -0.1));
  const double var_s = 0.01 * 0.01 * 0.05;
  EXPECT_NEAR(q(0, 0), var_s * 0.64, 1e-15);
  EXPECT_NEAR(q(0, 1), var_s * 0.48, 1e-15);
  EXPECT_NEAR(q(1, 1), var_s * 0.36, 1e-15);
  EXPECT_NEAR(q(2, 2), 0.02 * 0.02 * 0.1 + 0.005 * 0.005 * 0.05, 1e-15);
  EXPECT_EQ(q(0, 2), 0.0);
  // no motion: no uncertainty.
  EXPECT_EQ(IncrementCovariance(d, Eigen::Vector3d::Zero()).norm(), 0.0);
}

}  // namespace
}  // namespace beams
