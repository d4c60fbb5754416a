// Least-squares pose (least_squares.h) against exact geometry, hand-computed information
// matrices, ToTal on three bearings, and the degenerate configurations.
#include "engine/onboard/least_squares.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "engine/onboard/total.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kPositionTolerance_m = 1e-9;
constexpr double kHeadingTolerance_rad = 1e-9;

std::vector<BearingObservation> Observe(const std::vector<Eigen::Vector2d>& beacons, const Pose2& pose,
                                        double sigma_rad) {
  std::vector<BearingObservation> obs;
  for (size_t i = 0; i < beacons.size(); ++i) {
    BearingObservation o;
    o.beacon_m = beacons[i];
    const Eigen::Vector2d d = beacons[i] - pose.pos_m;
    o.bearing_rad = WrapTwoPi(std::atan2(d.y(), d.x()) - pose.heading_rad);
    o.variance_rad2 = sigma_rad * sigma_rad;
    o.beacon = static_cast<int>(i);
    obs.push_back(o);
  }
  return obs;
}

Pose2 MakePose(double x, double y, double heading) {
  Pose2 p;
  p.pos_m = {x, y};
  p.heading_rad = heading;
  return p;
}

const std::vector<Eigen::Vector2d> kFour = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 2.062}, {3.062, -0.062}};

TEST(LeastSquares, RecoversRandomPosesExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(0.05, 2.95), y(0.05, 1.95), h(0.0, kTwoPi);
  for (int t = 0; t < 2000; ++t) {
    const Pose2 truth = MakePose(x(rng), y(rng), h(rng));
    const PoseEstimate e = EstimatePose(Observe(kFour, truth, DegToRad(0.05)));
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_LT((e.pose.pos_m - truth.pos_m).norm(), kPositionTolerance_m);
    EXPECT_LT(std::abs(WrapPi(e.pose.heading_rad - truth.heading_rad)), kHeadingTolerance_rad);
    EXPECT_EQ(e.used, 4);
  }
}

TEST(LeastSquares, AgreesWithTotalOnThreeBeacons) {
  // noisy bearings: with 3 bearings and 3 unknowns both solve them exactly.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, DegToRad(0.1));
  const std::vector<Eigen::Vector2d> b = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0}};
  for (int t = 0; t < 200; ++t) {
    std::vector<BearingObservation> obs = Observe(b, MakePose(1.0 + 0.005 * t, 0.7, 0.5), DegToRad(0.1));
    for (BearingObservation& o : obs) o.bearing_rad += noise(rng);
    const TotalResult total = Total({b[0], b[1], b[2]}, {obs[0].bearing_rad, obs[1].bearing_rad, obs[2].bearing_rad});
    const PoseEstimate e = EstimatePose(obs);
    ASSERT_TRUE(total.ok());
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_LT((e.pose.pos_m - total.pos_m).norm(), kPositionTolerance_m);
    EXPECT_LT(std::abs(WrapPi(e.pose.heading_rad - total.heading_rad)), 1e-8);
  }
}

TEST(LeastSquares, RejectsABearingThatDoesNotFit) {
  const std::vector<Eigen::Vector2d> b = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 2.062}, {3.062, -0.062}, {1.5, 2.062}};
  const Pose2 truth = MakePose(1.2, 0.8, 2.0);
  std::vector<BearingObservation> obs = Observe(b, truth, DegToRad(0.05));
  obs[2].bearing_rad += DegToRad(5.0);  // mis-decoded
  const PoseEstimate e = EstimatePose(obs);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_FALSE(e.inlier[2]);
  EXPECT_EQ(e.used, 4);
  EXPECT_LT((e.pose.pos_m - truth.pos_m).norm(), kPositionTolerance_m);
  // a ghost: a second window decoded as beacon 0 at a wrong bearing.
  std::vector<BearingObservation> ghost = Observe(b, truth, DegToRad(0.05));
  BearingObservation g = ghost[0];
  g.bearing_rad = WrapTwoPi(g.bearing_rad + 0.8);
  ghost.push_back(g);
  const PoseEstimate eg = EstimatePose(ghost);
  ASSERT_TRUE(eg.ok());
  EXPECT_FALSE(eg.inlier.back());
  EXPECT_LT((eg.pose.pos_m - truth.pos_m).norm(), kPositionTolerance_m);
}

TEST(LeastSquares, ABearingOffByHalfATurn) {
  const std::vector<Eigen::Vector2d> three = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0}};
  const Pose2 truth = MakePose(1.2, 0.7, 0.5);
  // three bearings, one turned by 180 deg: they meet modulo pi only, no pose.
  std::vector<BearingObservation> obs = Observe(three, truth, DegToRad(0.05));
  obs[2].bearing_rad += kPi;
  const PoseEstimate e = EstimatePose(obs);
  EXPECT_EQ(e.status, PoseStatus::kInconsistent);
  EXPECT_NE(e.message.find("180 deg"), std::string::npos) << e.message;
  // four: the triple without it wins, and the message names it (input order, from 1).
  std::vector<BearingObservation> four = Observe(kFour, truth, DegToRad(0.05));
  four[3].bearing_rad += kPi;
  const PoseEstimate f = EstimatePose(four);
  ASSERT_TRUE(f.ok()) << f.message;
  EXPECT_FALSE(f.inlier[3]);
  EXPECT_EQ(f.used, 3);
  EXPECT_LT((f.pose.pos_m - truth.pos_m).norm(), kPositionTolerance_m);
  EXPECT_NE(f.message.find("rejected as not fitting: bearing 4 (residual"), std::string::npos) << f.message;
  EXPECT_EQ(ToString(PoseStatus::kInconsistent), std::string("inconsistent"));
  PoseOptions bad;
  bad.total.max_residual_rad = -1.0;
  EXPECT_EQ(EstimatePose(four, bad).status, PoseStatus::kInvalidInput);
}

TEST(LeastSquares, DegenerateAndBadInput) {
  const Pose2 truth = MakePose(1.0, 1.0, 0.0);
  EXPECT_EQ(EstimatePose(Observe({{0, 0}, {3, 0}}, truth, 1e-3)).status, PoseStatus::kTooFewBearings);
  std::vector<BearingObservation> nan = Observe(kFour, truth, 1e-3);
  nan[1].bearing_rad = NAN;
  EXPECT_EQ(EstimatePose(nan).status, PoseStatus::kInvalidInput);
  std::vector<BearingObservation> zero = Observe(kFour, truth, 1e-3);
  zero[0].variance_rad2 = 0.0;
  EXPECT_EQ(EstimatePose(zero).status, PoseStatus::kInvalidInput);
  EXPECT_EQ(EstimatePose(Observe({{0, 0}, {0, 0}, {3, 0}}, truth, 1e-3)).status, PoseStatus::kCoincidentBeacons);
  // robot on the line of collinear beacons.
  EXPECT_EQ(EstimatePose(Observe({{0, 0}, {1, 0}, {2, 0}, {3, 0}}, MakePose(5.0, 0.0, 0.3), 1e-3)).status,
            PoseStatus::kCollinear);
  // robot on the circle through 3 beacons.
  std::vector<Eigen::Vector2d> circle;
  for (int i = 0; i < 3; ++i) circle.emplace_back(std::cos(DegToRad(120.0 * i)), std::sin(DegToRad(120.0 * i)));
  EXPECT_EQ(EstimatePose(Observe(circle, MakePose(std::cos(1.0), std::sin(1.0), 0.0), 1e-3)).status, PoseStatus::kSingular);
  EXPECT_FALSE(EstimatePose(Observe(circle, MakePose(0.2, 0.1, 0.0), 1e-3)).message.empty());
}

TEST(LeastSquares, CovarianceOfFourBeaconsAroundTheRobot) {
  // beacons at distance 1 at 0, 90, 180, 270 degrees: gradients (0,-1,-1), (1,0,-1),
  // (0,1,-1), (-1,0,-1), so J^T J = diag(2, 2, 4) / sigma^2.
  const double sigma = 1e-3;
  const Pose2 p = MakePose(0.0, 0.0, 0.7);
  const std::vector<BearingObservation> obs = Observe({{1, 0}, {0, 1}, {-1, 0}, {0, -1}}, p, sigma);
  const Eigen::Matrix3d h = BearingInformation(p, obs);
  EXPECT_NEAR(h(0, 0), 2.0 / (sigma * sigma), 1e-6);
  EXPECT_NEAR(h(1, 1), 2.0 / (sigma * sigma), 1e-6);
  EXPECT_NEAR(h(2, 2), 4.0 / (sigma * sigma), 1e-6);
  EXPECT_NEAR(h(0, 1), 0.0, 1e-6);
  EXPECT_NEAR(h(0, 2), 0.0, 1e-6);
  const PoseEstimate e = EstimatePose(obs);
  ASSERT_TRUE(e.ok());
  EXPECT_NEAR(e.covariance(0, 0), 0.5 * sigma * sigma, 1e-15);
  EXPECT_NEAR(e.covariance(2, 2), 0.25 * sigma * sigma, 1e-15);
  EXPECT_NEAR(e.ellipse.semi_major_m, sigma / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.ellipse.semi_minor_m, sigma / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.heading_sigma_rad, 0.5 * sigma, 1e-12);
}

TEST(LeastSquares, EllipseFromCovariance) {
  const ErrorEllipse e = EllipseFromCovariance((Eigen::Matrix2d() << 4.0, 0.0, 0.0, 1.0).finished(), {1.0, 2.0}, 2.0);
  EXPECT_DOUBLE_EQ(e.semi_major_m, 4.0);
  EXPECT_DOUBLE_EQ(e.semi_minor_m, 2.0);
  EXPECT_DOUBLE_EQ(e.angle_rad, 0.0);
  EXPECT_EQ(e.centre_m, Eigen::Vector2d(1.0, 2.0));
  // rotate diag(4, 1) by 30 degrees.
  const double a = DegToRad(30.0);
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const ErrorEllipse f = EllipseFromCovariance(r * Eigen::Vector2d(4.0, 1.0).asDiagonal() * r.transpose(), {0, 0}, 1.0);
  EXPECT_NEAR(f.semi_major_m, 2.0, 1e-12);
  EXPECT_NEAR(f.semi_minor_m, 1.0, 1e-12);
  EXPECT_NEAR(f.angle_rad, a, 1e-12);
  // major axis along y: angle pi/2, in (-pi/2, pi/2].
  EXPECT_NEAR(EllipseFromCovariance((Eigen::Matrix2d() << 1.0, 0.0, 0.0, 9.0).finished(), {0, 0}, 1.0).angle_rad,
              kPi / 2.0, 1e-12);
}

}  // namespace
}  // namespace beams
