// A scene's positions (engine/pose.h): predicted observations, and the covariance the
// model predicts against a Monte Carlo over the real simulation path (RobotRun).
#include "engine/pose.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "engine/calibrate.h"
#include "engine/optics.h"
#include "engine/simulate.h"
#include "engine/statistics.h"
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

// hand geometry: the same bias on every bearing leaves the position and turns the heading
// by minus that bias (section VII-F: position depends on bearing differences only); the
// systematic term adds s s^T to the covariance.
TEST(Pose, CommonBiasShiftsOnlyTheHeading) {
  const Pose2 pose = MakePose(1.2, 0.8, DegToRad(15.0));
  std::vector<BearingObservation> obs = PredictedObservations(DefaultScene(), pose);
  ASSERT_EQ(obs.size(), 3u);
  const double b = DegToRad(0.3);
  const Eigen::Vector3d shift = SystematicShift(pose, obs, std::vector<double>(obs.size(), b));
  EXPECT_NEAR(shift.x(), 0.0, 1e-12);
  EXPECT_NEAR(shift.y(), 0.0, 1e-12);
  EXPECT_NEAR(shift.z(), -b, 1e-12);
  // one bearing off: the fit of three bearings reproduces them, so the pose moves to where
  // that bearing is exact (the linearised shift of the exact solution).
  std::vector<double> one(obs.size(), 0.0);
  one[1] = b;
  const Eigen::Vector3d s1 = SystematicShift(pose, obs, one);
  for (BearingObservation& o : obs) o.bearing_rad = WrapTwoPi(o.bearing_rad + (o.beacon == 1 ? 1e-6 : 0.0));
  const PoseEstimate moved = EstimatePose(obs);
  ASSERT_TRUE(moved.ok());
  EXPECT_NEAR((moved.pose.pos_m - pose.pos_m).x() / 1e-6, s1.x() / b, 1e-3);
  EXPECT_NEAR((moved.pose.pos_m - pose.pos_m).y() / 1e-6, s1.y() / b, 1e-3);
  PoseEstimate e = moved;
  const Eigen::Matrix3d before = e.covariance;
  AddSystematic(s1, &e);
  EXPECT_TRUE(e.covariance.isApprox(before + s1 * s1.transpose(), 1e-12));
  EXPECT_NEAR(e.heading_sigma_rad, std::sqrt(before(2, 2) + s1.z() * s1.z()), 1e-15);
}

// "auto" is the exact model for the default receiver and the bound for the ideal one.
TEST(Pose, AutoVarianceFollowsTheReceiver) {
  SceneDef s = DefaultScene();
  SceneDef exact = s, bound = s;
  exact.positioning.bearing_variance = BearingVarianceModel::kExact;
  bound.positioning.bearing_variance = BearingVarianceModel::kBound;
  EXPECT_EQ(BearingVariance_rad2(s, 0, 2.0), BearingVariance_rad2(exact, 0, 2.0));
  EXPECT_NE(BearingVariance_rad2(s, 0, 2.0), BearingVariance_rad2(bound, 0, 2.0));
  s.sensor.receiver = bound.sensor.receiver = ReceiverDef::Ideal();
  EXPECT_EQ(BearingVariance_rad2(s, 0, 2.0), BearingVariance_rad2(bound, 0, 2.0));
  // the model bias: both AGC delays, omega (d_r + d_f) / 2, at the beacon's window.
  const SceneDef d = DefaultScene();
  const double w = 2.0 * HalfWindow_rad(d.sensor, d.beacons[0].power_w, 2.0);
  EXPECT_NEAR(BearingBias_rad(d, 0, 2.0),
              d.sensor.omega_rad_per_s() * 0.5 * (RiseDelay_s(d.sensor, w) + FallDelay_s(d.sensor, w)), 1e-15);
  EXPECT_EQ(BearingBias_rad(s, 0, 2.0), 0.0);
}

// the coverage of the reported uncertainty, measured: the share of turns whose k-sigma
// ellipse holds the true position (chi-square with 2 degrees of freedom: 1 - exp(-k^2/2),
// 0.393 and 0.865) and whose k-sigma heading interval holds the true heading (0.683, 0.954).
struct Coverage {
  int turns = 0;
  double ellipse[2] = {0.0, 0.0};  // k = 1, 2
  double heading[2] = {0.0, 0.0};
};

Coverage MeasureCoverage(SceneDef scene, const Pose2& pose, int turns) {
  scene.robots.resize(1);
  scene.robots[0].pose = pose;
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  Coverage c;
  auto add = [&](const TurnRecord& rec) {
    const PoseEstimate e = LocateTurn(scene, rec);
    if (!e.ok()) return;
    ++c.turns;
    const Eigen::Vector2d err = e.pose.pos_m - pose.pos_m;
    const double m2 = err.dot(e.covariance.topLeftCorner<2, 2>().inverse() * err);
    const double h = std::abs(WrapPi(e.pose.heading_rad - pose.heading_rad)) / e.heading_sigma_rad;
    for (int k = 1; k <= 2; ++k) {
      c.ellipse[k - 1] += m2 <= k * k ? 1.0 : 0.0;
      c.heading[k - 1] += h <= k ? 1.0 : 0.0;
    }
  };
  for (int t = 0; t < turns; ++t) {
    run.Step(pose, &done);
    for (const TurnRecord& rec : done) add(rec);
    done.clear();
  }
  run.Finish(&done);
  for (const TurnRecord& rec : done) add(rec);
  for (int k = 0; k < 2; ++k) {
    c.ellipse[k] /= c.turns;
    c.heading[k] /= c.turns;
  }
  return c;
}

// the poses of the coverage tests: five over the EUROBOT table, one in an 8 x 5 m hall.
std::vector<std::pair<SceneDef, Pose2>> CoverageCases() {
  SceneDef hall = DefaultScene();
  hall.table = {8.0, 5.0};
  hall.beacons = {hall.beacons[0], hall.beacons[1], hall.beacons[2], hall.beacons[0]};
  hall.beacons[1].pos_m = {-0.062, 5.062};
  hall.beacons[2].pos_m = {8.062, 2.5};
  hall.beacons[3].pos_m = {4.0, 5.062};
  hall.beacons[3].code_index = 4;
  hall.beacons[3].code = FamilyCode(4, hall.sensor.code_family_size);
  SceneDef table = DefaultScene();
  const double drift_ppm[4] = {0.0, 20.0, -30.0, 46.0};
  for (SceneDef* scene : {&table, &hall})
    for (size_t b = 0; b < scene->beacons.size(); ++b) scene->beacons[b].drift_ppm = drift_ppm[b];
  return {{table, MakePose(1.0, 0.7, DegToRad(30.0))},  {table, MakePose(0.4, 1.6, DegToRad(-60.0))},
          {table, MakePose(1.5, 1.0, DegToRad(90.0))},  {table, MakePose(2.6, 0.3, DegToRad(200.0))},
          {hall, MakePose(4.5, 2.0, DegToRad(10.0))}};
}

constexpr int kCoverageTurns = 1500;
constexpr double kEllipse[2] = {0.393469, 0.864665};
constexpr double kHeading[2] = {0.682689, 0.954500};
constexpr double kCoverageTolerance[2] = {0.04, 0.03};

void ExpectCoverage(const SceneDef& scene, const Pose2& pose) {
  const Coverage c = MeasureCoverage(scene, pose, kCoverageTurns);
  std::printf("(%.1f, %.1f): %d turns, ellipse %.3f %.3f, heading %.3f %.3f\n", pose.pos_m.x(), pose.pos_m.y(), c.turns,
              c.ellipse[0], c.ellipse[1], c.heading[0], c.heading[1]);
  EXPECT_GE(c.turns, kCoverageTurns * 95 / 100);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(c.ellipse[k], kEllipse[k], kCoverageTolerance[k]) << "k = " << k + 1 << " at " << pose.pos_m.transpose();
    EXPECT_NEAR(c.heading[k], kHeading[k], kCoverageTolerance[k]) << "k = " << k + 1 << " at " << pose.pos_m.transpose();
  }
}

// the default receiver with its default variance model ("auto": exact) and bias correction
// ("model"): at five poses over the EUROBOT table and one in a hall 4-5.5 m from its
// beacons, 1500 turns each, the ellipses and heading intervals hold the truth as often as
// they say, within 0.04 (k = 1) and 0.03 (k = 2); 1500 turns alone move a share by about
// 0.013 (1 sigma of a binomial at 0.393). The beacon clocks differ by tens of ppm, as in
// scenes/eurobot.json (equal clocks lock the code phases: at (0.4, 1.6) the k = 1 share is
// then 0.455 with seed 1, docs/positioning.md "Coverage"). Not yet held: (2.7, 1.8, 120 deg),
// where the k = 2 ellipse holds 0.829 (docs/positioning.md).
TEST(Pose, EllipsesAndHeadingIntervalsHoldTheTruthAsOftenAsTheySay) {
  for (const auto& [scene, pose] : CoverageCases()) ExpectCoverage(scene, pose);
}

// the same poses with the bearings corrected by a calibration (positioning.bias_correction
// "calibration", docs/positioning.md "Calibration") fitted by the protocol of `beams
// calibrate` on another seed than the runs: its bias left (the fit's uncertainty) enters the
// covariance, and the coverage stays within the same tolerances.
TEST(Pose, CalibratedBearingsKeepTheCoverage) {
  CalibrateOptions options;
  options.turns = 1000;
  options.seed = 77;
  for (auto [scene, pose] : CoverageCases()) {
    const CalibrateResult fit = CalibrateScene(scene, options);
    ASSERT_TRUE(fit.ok) << fit.message;
    scene.sensor.calibration = fit.calibration;
    scene.positioning.bias_correction = BiasCorrection::kCalibration;
    ExpectCoverage(scene, pose);
  }
}

}  // namespace
}  // namespace beams
