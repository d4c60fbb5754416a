// A scene's positions (engine/pose.h): predicted observations, and the covariance the
// model predicts against a Monte Carlo over the real simulation path (RobotRun).
#include "engine/pose.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "engine/simulate.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kMonteCarloTolerance = 0.10;  // eigenvalues within 10 % (docs/positioning.md)

Pose2 MakePose(double x, double y, double heading) {
  Pose2 p;
  p.pos_m = {x, y};
  p.heading_rad = heading;
  return p;
}

// hand geometry: the robot at (1, 1) heading 0 sees (0, 0), (3, 0), (0, 4) and (3, 4) at
// -135 deg, atan2(-1, 2), atan2(3, -1) and atan2(3, 2).
TEST(Pose, FixFromBearingsIsTotalForThreeAndLeastSquaresForMore) {
  const Eigen::Vector2d spots[4] = {{0, 0}, {3, 0}, {0, 4}, {3, 4}};
  const double bearings_rad[4] = {DegToRad(-135.0), std::atan2(-1.0, 2.0), std::atan2(3.0, -1.0), std::atan2(3.0, 2.0)};
  std::vector<BearingObservation> obs;
  for (int i = 0; i < 4; ++i) obs.push_back({spots[i], bearings_rad[i], 1e-6, i});
  const std::vector<BearingObservation> three(obs.begin(), obs.begin() + 3);
  const BearingFix total = FixFromBearings(three);
  ASSERT_TRUE(total.ok) << total.message;
  EXPECT_STREQ(total.method, "total");
  EXPECT_STREQ(total.status, "ok");
  EXPECT_NEAR((total.pose.pos_m - Eigen::Vector2d(1, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::remainder(total.pose.heading_rad, 2 * kPi), 0.0, 1e-12);
  EXPECT_GT(total.reliability, 0.0);
  const BearingFix lsq = FixFromBearings(obs);
  ASSERT_TRUE(lsq.ok) << lsq.message;
  EXPECT_STREQ(lsq.method, "least_squares");
  EXPECT_NEAR((lsq.pose.pos_m - Eigen::Vector2d(1, 1)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(lsq.reliability));
  // the robot on the circle through the three beacons: no fix, the reason named.
  const BearingFix none = FixFromBearings({{{0, 0}, DegToRad(-135.0), 1e-6, 0}, {{2, 0}, DegToRad(-90.0), 1e-6, 1},
                                           {{0, 2}, DegToRad(180.0), 1e-6, 2}});
  EXPECT_FALSE(none.ok);
  EXPECT_STREQ(none.status, "on_circle");
}

TEST(Pose, PredictedObservationsSkipBeaconsOutOfRange) {
  SceneDef s = DefaultScene();
  s.beacons[2].power_w = 1e-4;  // range about 0.22 m
  const std::vector<BearingObservation> obs = PredictedObservations(s, MakePose(1.0, 1.0, 0.0));
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs[0].beacon, 0);
  EXPECT_EQ(obs[1].beacon, 1);
  Eigen::Matrix3d c;
  EXPECT_FALSE(PredictCovariance(MakePose(1.0, 1.0, 0.0), obs, &c));
}

// the default scene with a 4th beacon at the free band corner (C4).
SceneDef FourBeaconScene() {
  SceneDef scene = DefaultScene();
  scene.beacons.push_back(scene.beacons[0]);
  scene.beacons[3].name = "B4";
  scene.beacons[3].pos_m = {3.062, -0.062};
  scene.beacons[3].code_index = 4;
  scene.beacons[3].code = FamilyCode(4, scene.sensor.code_family_size);
  return scene;
}

// 10 000 turns of the real chain (sweep, receiver, decoder, LocateTurn) standing at `pose`:
// the eigenvalues of the sample covariance of the estimated positions over those of the
// covariance predicted from the scene's per-bearing variance model, smallest first. The
// AGC delays only shift each bearing by a constant (a bias, no variance), so they stay on:
// the comparison is about spread, around the mean.
Eigen::Vector2d MonteCarloEigenvalueRatios(SceneDef scene, const Pose2& pose) {
  constexpr int kTurns = 10000;
  scene.robots[0].pose = pose;
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  std::vector<Eigen::Vector2d> fixes;
  for (int t = 0; t < kTurns; ++t) {
    run.Step(pose, &done);
    for (const TurnRecord& rec : done) {
      const PoseEstimate e = LocateTurn(scene, rec);
      if (e.ok() && e.used == 4) fixes.push_back(e.pose.pos_m);
    }
    done.clear();
  }
  EXPECT_GT(fixes.size(), 9000u);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& f : fixes) mean += f;
  mean /= static_cast<double>(fixes.size());
  Eigen::Matrix2d sample = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& f : fixes) sample += (f - mean) * (f - mean).transpose();
  sample /= static_cast<double>(fixes.size() - 1);
  // the bias is small against the table (the AGC shifts every bearing a little).
  EXPECT_LT((mean - pose.pos_m).norm(), 0.02);
  Eigen::Matrix3d predicted;
  EXPECT_TRUE(PredictCovariance(pose, PredictedObservations(scene, pose), &predicted));
  const Eigen::Vector2d ls = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(sample).eigenvalues();
  const Eigen::Vector2d lp = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(predicted.topLeftCorner<2, 2>()).eigenvalues();
  return ls.cwiseQuotient(lp);
}

// the closed forms of section VI assume every burst and gap is seen: the eq. 22 bound holds
// with the AND hypothesis and the gap merging off (with them on, the position covariance is
// 1.5x the bound's prediction, docs/positioning.md).
TEST(Pose, MonteCarloMatchesThePredictedCovariance) {
  SceneDef scene = FourBeaconScene();
  scene.sensor.receiver.and_hypothesis = false;
  scene.sensor.receiver.merge_gaps = false;
  const Eigen::Vector2d ratios = MonteCarloEigenvalueRatios(scene, MakePose(1.4, 0.9, DegToRad(20.0)));
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(ratios[k], 1.0, kMonteCarloTolerance) << "eigenvalue " << k;
}

// the default receiver (AND hypothesis, gap merging) and the "exact" variance model, at three
// poses. The beacons' clocks differ by a few tens of ppm, as real oscillators do: with equal
// clocks the codes (all 12 bits long) keep their relative phases for ever, the code errors
// of one turn's bearings are then functions of one phase and correlated, which no
// per-bearing variance can express (ratios 0.82-1.14 over seeds, docs/positioning.md).
TEST(Pose, MonteCarloMatchesTheExactModelWithTheDefaultReceiver) {
  SceneDef scene = FourBeaconScene();
  scene.positioning.bearing_variance = BearingVarianceModel::kExact;
  const double drift_ppm[4] = {0.0, 20.0, -30.0, 46.0};
  for (int b = 0; b < 4; ++b) scene.beacons[static_cast<size_t>(b)].drift_ppm = drift_ppm[b];
  for (const Pose2& pose : {MakePose(1.4, 0.9, DegToRad(20.0)), MakePose(0.8, 0.6, DegToRad(-70.0)),
                            MakePose(2.1, 1.3, DegToRad(135.0))}) {
    const Eigen::Vector2d ratios = MonteCarloEigenvalueRatios(scene, pose);
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(ratios[k], 1.0, kMonteCarloTolerance) << "eigenvalue " << k << " at " << pose.pos_m.transpose();
  }
}

}  // namespace
}  // namespace beams
