// Precision map (engine/precision_map.h) against the 3x3 inverse of engine/pose.h, a
// hand-computed symmetric geometry, hand-made grids for the summary, and the RMS error of
// the real chain (`beams locate`).
#include "engine/precision_map.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "engine/calibrate.h"
#include "engine/pose.h"
#include "engine/simulate.h"
#include "engine/statistics.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kRelativeTolerance = 1e-5;

TEST(PrecisionMap, GridCoversTheTable) {
  const PrecisionMap m = ComputePrecisionMap(DefaultScene(), PrecisionMapOptions{});
  EXPECT_EQ(m.nx, 300);
  EXPECT_EQ(m.ny, 200);
  EXPECT_EQ(m.values_mm.size(), 60000u);
  EXPECT_EQ(m.flags.size(), 60000u);
  EXPECT_NEAR(m.CellCentre(0, 0).x(), 0.005, 1e-15);
  EXPECT_NEAR(m.CellCentre(299, 199).y(), 1.995, 1e-12);
}

TEST(PrecisionMap, CellsMatchTheFullInverse) {
  const SceneDef s = DefaultScene();
  const PrecisionMap m = ComputePrecisionMap(s, PrecisionMapOptions{});
  for (const auto& [i, j] : {std::pair{100, 70}, {3, 3}, {290, 190}, {150, 100}, {10, 190}}) {
    const size_t k = static_cast<size_t>(j) * m.nx + i;
    ASSERT_EQ(m.flags[k], kCellOk);
    Pose2 pose;
    pose.pos_m = m.CellCentre(i, j);
    Eigen::Matrix3d c;
    ASSERT_TRUE(PredictCovariance(pose, PredictedObservations(s, pose), &c));
    const ErrorEllipse e = EllipseFromCovariance(c.topLeftCorner<2, 2>(), pose.pos_m, 1.0);
    EXPECT_NEAR(m.values_mm[k], 1e3 * e.semi_major_m, kRelativeTolerance * m.values_mm[k]);
    EXPECT_NEAR(m.heading_deg[k], RadToDeg(std::sqrt(c(2, 2))), kRelativeTolerance * m.heading_deg[k]);
  }
}

// at a cell centre: the exact bearings and the plain predicted covariance (no bias term).
struct CellPrediction {
  bool ok = false;
  std::vector<BearingObservation> observations;
  PoseEstimate estimate;
};
CellPrediction PredictCell(const SceneDef& s, const Eigen::Vector2d& centre_m) {
  CellPrediction c;
  c.estimate.pose.pos_m = centre_m;
  c.observations = PredictedObservations(s, c.estimate.pose);
  c.ok = PredictCovariance(c.estimate.pose, c.observations, &c.estimate.covariance);
  return c;
}

// cell k of the map against a pose estimate: RMS (the root of the position block's trace),
// semi-major axis and heading sigma.
void ExpectCellIs(const PrecisionMap& m, size_t k, const PoseEstimate& e) {
  const double rms_m = std::sqrt(e.covariance.topLeftCorner<2, 2>().trace());
  EXPECT_NEAR(m.rms_mm[k], 1e3 * rms_m, kRelativeTolerance * m.rms_mm[k]);
  EXPECT_NEAR(m.values_mm[k], 1e3 * e.ellipse.semi_major_m, kRelativeTolerance * m.values_mm[k]);
  EXPECT_NEAR(m.heading_deg[k], RadToDeg(e.heading_sigma_rad), kRelativeTolerance * m.heading_deg[k]);
}

// with the bias kept (positioning.bias_correction "none") the cell is the full inverse plus
// the systematic term of engine/pose.h (SystematicShift, AddSystematic); the RMS error is
// the square root of the trace of the position block.
TEST(PrecisionMap, CellsCarryTheSystematicTermOfTheRemainingBias) {
  SceneDef s = DefaultScene();
  s.positioning.bias_correction = BiasCorrection::kNone;
  const PrecisionMap m = ComputePrecisionMap(s, PrecisionMapOptionsFrom(s));
  const PrecisionMap corrected = ComputePrecisionMap(DefaultScene(), PrecisionMapOptionsFrom(DefaultScene()));
  for (const auto& [i, j] : {std::pair{100, 70}, {3, 3}, {290, 190}, {150, 100}, {10, 190}}) {
    const size_t k = static_cast<size_t>(j) * m.nx + i;
    ASSERT_EQ(m.flags[k], kCellOk);
    const CellPrediction cell = PredictCell(s, m.CellCentre(i, j));
    ASSERT_TRUE(cell.ok);
    const Pose2& pose = cell.estimate.pose;
    const std::vector<BearingObservation>& obs = cell.observations;
    PoseEstimate e = cell.estimate;
    const double trace_without = e.covariance.topLeftCorner<2, 2>().trace();
    std::vector<double> bias;
    for (const BearingObservation& o : obs) bias.push_back(BearingBias_rad(s, o.beacon, (o.beacon_m - pose.pos_m).norm()));
    const Eigen::Vector3d shift = SystematicShift(pose, obs, bias);
    ASSERT_GT(shift.head<2>().norm(), 1e-5);  // the AGC's bias moves the fix by tenths of a mm or more
    AddSystematic(shift, &e);
    ExpectCellIs(m, k, e);
    // corrected: no systematic term, the plain inverse.
    EXPECT_NEAR(corrected.rms_mm[k], 1e3 * std::sqrt(trace_without), kRelativeTolerance * corrected.rms_mm[k]);
  }
}

// calibrated: what the correction leaves has an unknown sign bearing by bearing, so each
// cell gains one s s^T per bearing (engine/pose.h AddSystematicSpread), not one common shift.
TEST(PrecisionMap, CalibratedCellsCarryOneSpreadTermPerBearing) {
  SceneDef s = DefaultScene();
  const CalibrationLoadResult shipped = LoadCalibration(std::string(BEAMS_SOURCE_DIR) + "/scenes/calibration/default_receiver.json");
  ASSERT_TRUE(shipped.ok) << shipped.message;
  s.sensor.calibration = shipped.calibration;
  s.positioning.bias_correction = BiasCorrection::kCalibration;
  const PrecisionMap m = ComputePrecisionMap(s, PrecisionMapOptionsFrom(s));
  for (const auto& [i, j] : {std::pair{100, 70}, {3, 3}, {290, 190}, {150, 100}, {10, 190}}) {
    const size_t k = static_cast<size_t>(j) * m.nx + i;
    ASSERT_EQ(m.flags[k], kCellOk);
    const CellPrediction cell = PredictCell(s, m.CellCentre(i, j));
    ASSERT_TRUE(cell.ok);
    const Pose2& pose = cell.estimate.pose;
    const std::vector<BearingObservation>& obs = cell.observations;
    PoseEstimate e = cell.estimate;
    std::vector<double> left;
    for (const BearingObservation& o : obs) left.push_back(RemainingBias_rad(s, o.beacon, (o.beacon_m - pose.pos_m).norm()));
    ASSERT_GT(*std::min_element(left.begin(), left.end()), 0.0);  // every window inside the calibration
    const Eigen::Matrix3d plain = e.covariance;
    AddSystematicSpread(pose, obs, left, {}, &e);
    ASSERT_GT((e.covariance - plain).norm(), 0.0);
    // a common shift of the same biases gives another answer: the test tells them apart.
    PoseEstimate common = e;
    common.covariance = plain;
    AddSystematic(SystematicShift(pose, obs, left), &common);
    const double spread_trace = e.covariance.topLeftCorner<2, 2>().trace();
    const double common_trace = common.covariance.topLeftCorner<2, 2>().trace();
    ASSERT_GT(std::abs(common_trace - spread_trace), 10 * kRelativeTolerance * spread_trace);
    ExpectCellIs(m, k, e);
  }
}

// the position errors of the turns `beams locate` computes standing at `pose`: the real
// chain (sweep, receiver, decoder) into LocateTurn, `turns` turns. `full`: the fixes that
// used `bearings` bearings (none rejected by the gate).
struct Located {
  int fixes = 0;
  int full = 0;
  double rms_m = NAN;       // over every fix
  double full_rms_m = NAN;  // over the full fixes
};
Located LocateStanding(SceneDef scene, const Pose2& pose, int turns, int bearings) {
  scene.robots.resize(1);
  scene.robots[0].pose = pose;
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  double sum_m2 = 0.0, full_m2 = 0.0;
  Located out;
  auto add = [&](const TurnRecord& rec) {
    const PoseEstimate e = LocateTurn(scene, rec, PoseOptionsFrom(scene));
    if (!e.ok()) return;
    ++out.fixes;
    const double e2 = (e.pose.pos_m - pose.pos_m).squaredNorm();
    sum_m2 += e2;
    if (e.used != bearings) return;
    ++out.full;
    full_m2 += e2;
  };
  for (int t = 0; t < turns; ++t) {
    run.Step(pose, &done);
    for (const TurnRecord& rec : done) add(rec);
    done.clear();
  }
  run.Finish(&done);
  for (const TurnRecord& rec : done) add(rec);
  if (out.fixes > 0) out.rms_m = std::sqrt(sum_m2 / out.fixes);
  if (out.full > 0) out.full_rms_m = std::sqrt(full_m2 / out.full);
  return out;
}

// what the map predicts is what `beams locate` measures: the map's RMS position error,
// sqrt(trace) of the position covariance with the systematic term of the bias left, against
// the RMS of the located position errors over 1500 turns, within 10 % (1500 turns move an
// RMS by about 1/sqrt(2 * 1500) = 1.8 %), at five poses over scenes/eurobot.json and one in
// a hall 3.1-5.5 m from its 4 beacons. With the default bias correction ("model") over every
// fix; without ("none": the bias stays, the systematic term carries it) over the fixes that
// kept every bearing: the bias takes some residuals near the outlier gate, and the rare turn
// that loses a bearing to it is a gross error no covariance describes (docs/positioning.md
// "Precision map"); those turns stay under 1 %.
TEST(PrecisionMap, PredictsTheRmsErrorLocateMeasures) {
  constexpr int kTurns = 1500;
  constexpr double kTolerance = 0.10;
  constexpr double kMostGated = 0.01;
  const SceneLoadResult loaded = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/eurobot.json");
  ASSERT_TRUE(loaded.ok) << loaded.message;
  SceneDef hall = loaded.scene;
  hall.table = {8.0, 5.0};
  hall.beacons.push_back(hall.beacons[0]);
  hall.beacons[1].pos_m = {-0.062, 5.062};
  hall.beacons[2].pos_m = {8.062, 2.5};
  hall.beacons[3].pos_m = {4.0, 5.062};
  hall.beacons[3].name = "B4";
  hall.beacons[3].code_index = 4;
  hall.beacons[3].code = FamilyCode(4, hall.sensor.code_family_size);
  hall.beacons[3].drift_ppm = 46.0;
  struct Case {
    const SceneDef* scene;
    double x_m, y_m, heading_deg;
  };
  const Case cases[] = {{&loaded.scene, 1.0, 0.7, 30.0}, {&loaded.scene, 0.4, 1.6, -60.0}, {&loaded.scene, 1.5, 1.0, 90.0},
                        {&loaded.scene, 2.6, 0.3, 200.0}, {&loaded.scene, 2.7, 1.8, 120.0}, {&hall, 4.5, 2.0, 10.0}};
  for (BiasCorrection correction : {BiasCorrection::kModel, BiasCorrection::kNone}) {
    for (const Case& c : cases) {
      SceneDef scene = *c.scene;
      scene.positioning.bias_correction = correction;
      Pose2 pose;
      pose.pos_m = {c.x_m, c.y_m};
      pose.heading_rad = DegToRad(c.heading_deg);
      const PrecisionEvaluator eval(scene, PrecisionMapOptionsFrom(scene));
      std::vector<Eigen::Vector2d> beacons;
      double farthest_m = 0.0;
      for (const BeaconDef& b : scene.beacons) {
        beacons.push_back(b.pos_m);
        farthest_m = std::max(farthest_m, (b.pos_m - pose.pos_m).norm());
      }
      double semi_m, heading_rad, predicted_m;
      ASSERT_EQ(eval.Cell(pose.pos_m, beacons.data(), &semi_m, &heading_rad, &predicted_m), kCellOk);
      const int bearings = static_cast<int>(PredictedObservations(scene, pose).size());
      const Located l = LocateStanding(scene, pose, kTurns, bearings);
      const bool model = correction == BiasCorrection::kModel;
      const double measured_m = model ? l.rms_m : l.full_rms_m;
      std::printf("%s (%.1f, %.1f, %.0f deg), %.1f m to the farthest beacon: predicted %.3f mm, measured %.3f mm "
                  "(%d fixes, %d with all %d bearings: %.3f mm)\n",
                  ToString(correction), c.x_m, c.y_m, c.heading_deg, farthest_m, 1e3 * predicted_m, 1e3 * l.rms_m, l.fixes,
                  l.full, bearings, 1e3 * l.full_rms_m);
      EXPECT_GE(l.fixes, kTurns * 95 / 100);
      if (model) {
        EXPECT_EQ(l.full, l.fixes);
      }
      EXPECT_GE(l.full, (1.0 - kMostGated) * l.fixes);
      EXPECT_NEAR(measured_m / predicted_m, 1.0, kTolerance)
          << ToString(correction) << " at (" << c.x_m << ", " << c.y_m << ", " << c.heading_deg << " deg)";
    }
  }
}

// near the beacons' circle the errors bend along it (docs/positioning.md "Coverage"): on the
// circle every bearing difference is constant (inscribed angles), so the weak direction of the
// fix follows an arc of about the circle's radius R, and an error u along the major axis comes
// with a sagitta u^2 / (2 R) towards the centre. The linear covariance misses that second-order
// term: across the major axis the errors then have the mean lambda_max / (2 R) and the variance
// lambda_min + lambda_max^2 / (2 R^2) (u normal). At (2.7, 1.8, 120 deg), 0.15 m inside the
// circle of scenes/eurobot.json (R = 1.74 m by hand below), the ellipse is 31.5 by 0.71 mm and
// the sagitta adds a third to the minor variance: why the k = 2 ellipse holds 0.83, not 0.865.
TEST(PrecisionMap, AtTheBeaconCircleTheErrorsBendAlongIt) {
  constexpr int kTurns = 1500;
  constexpr double kVarianceTolerance = 0.10;  // 1500 samples of a kurtosis-3.7 spread: 4 % 1-sigma
  constexpr double kMeanTolerance = 0.20;      // the mean: 7 % 1-sigma
  const SceneLoadResult loaded = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/eurobot.json");
  ASSERT_TRUE(loaded.ok) << loaded.message;
  SceneDef scene = loaded.scene;
  Pose2 pose;
  pose.pos_m = {2.7, 1.8};
  pose.heading_rad = DegToRad(120.0);
  scene.robots.resize(1);
  scene.robots[0].pose = pose;
  // the circle through the three beacons: centre where the perpendicular bisectors meet.
  const Eigen::Vector2d a = scene.beacons[0].pos_m, b = scene.beacons[1].pos_m, c = scene.beacons[2].pos_m;
  const double d = 2.0 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
  const Eigen::Vector2d centre((a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) + c.squaredNorm() * (a.y() - b.y())) / d,
                               (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) + c.squaredNorm() * (b.x() - a.x())) / d);
  const double radius_m = (a - centre).norm();
  Eigen::Matrix3d at_truth;
  ASSERT_TRUE(PredictCovariance(pose, PredictedObservations(scene, pose), &at_truth));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(at_truth.topLeftCorner<2, 2>());
  const double lambda_min = eig.eigenvalues()[0], lambda_max = eig.eigenvalues()[1];
  Eigen::Vector2d minor = eig.eigenvectors().col(0);
  if (minor.dot(centre - pose.pos_m) < 0.0) minor = -minor;  // towards the centre
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  RunningStats across;
  auto add = [&](const TurnRecord& rec) {
    const PoseEstimate e = LocateTurn(scene, rec, PoseOptionsFrom(scene));
    if (e.ok()) across.Add((e.pose.pos_m - pose.pos_m).dot(minor));
  };
  for (int t = 0; t < kTurns; ++t) {
    run.Step(pose, &done);
    for (const TurnRecord& rec : done) add(rec);
    done.clear();
  }
  run.Finish(&done);
  for (const TurnRecord& rec : done) add(rec);
  ASSERT_GE(across.count, kTurns * 95 / 100);
  const double bent_mean_m = lambda_max / (2.0 * radius_m);
  const double bent_variance_m2 = lambda_min + lambda_max * lambda_max / (2.0 * radius_m * radius_m);
  std::printf("R %.3f m; across the major axis: mean %.3f mm (bent %.3f), sigma %.3f mm (linear %.3f, bent %.3f)\n",
              radius_m, 1e3 * across.mean, 1e3 * bent_mean_m, 1e3 * std::sqrt(across.variance()), 1e3 * std::sqrt(lambda_min),
              1e3 * std::sqrt(bent_variance_m2));
  EXPECT_NEAR(radius_m, 1.7425, 1e-4);
  EXPECT_NEAR(across.mean / bent_mean_m, 1.0, kMeanTolerance);
  EXPECT_NEAR(across.variance() / bent_variance_m2, 1.0, kVarianceTolerance);
  EXPECT_GT(across.variance() / lambda_min, 1.0 + 2.0 * kVarianceTolerance);  // the linear term alone is short
}

TEST(PrecisionMap, SymmetricFourBeaconsByHand) {
  // a 1 m table, cells of 1/3 m (centre cell at (0.5, 0.5)), 4 beacons 1 m from it at
  // 0, 90, 180, 270 degrees, one sigma for all: covariance sigma^2 diag(1/2, 1/2, 1/4).
  SceneDef s = DefaultScene();
  s.table.width_m = s.table.height_m = 1.0;
  s.beacons.resize(3);
  s.beacons.push_back(s.beacons[0]);
  const Eigen::Vector2d spots[4] = {{1.5, 0.5}, {0.5, 1.5}, {-0.5, 0.5}, {0.5, -0.5}};
  for (int b = 0; b < 4; ++b) {
    s.beacons[static_cast<size_t>(b)].pos_m = spots[b];
    s.beacons[static_cast<size_t>(b)].code = FamilyCode(b + 1, 5);
  }
  PrecisionMapOptions o;
  o.cell_m = 1.0 / 3.0;
  o.bearing_sigma_rad = DegToRad(0.1);
  const PrecisionMap m = ComputePrecisionMap(s, o);
  ASSERT_EQ(m.nx, 3);
  const size_t centre = 1 * 3 + 1;
  EXPECT_EQ(m.flags[centre], kCellOk);
  EXPECT_NEAR(m.values_mm[centre], 1e3 * DegToRad(0.1) / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.heading_deg[centre], 0.05, 1e-9);
}

TEST(PrecisionMap, VarianceTableMatchesTheModel) {
  // the "exact" model wiggles with the window (the code's phase average, least smoothed by
  // the natural noise close to the beacons), so the distance table follows it less closely
  // than the smooth bound: 1.9e-3 at worst.
  constexpr double kExactModelTolerance = 3e-3;
  for (const auto& [model, tolerance] : {std::pair{BearingVarianceModel::kBound, kRelativeTolerance},
                                         {BearingVarianceModel::kExact, kExactModelTolerance}}) {
    SceneDef s = DefaultScene();
    s.positioning.bearing_variance = model;
    const PrecisionEvaluator eval(s, PrecisionMapOptions{});
    for (double d = 0.05; d < 5.0; d += 0.0123) {
      for (int b = 0; b < 3; ++b) {
        const double exact = ObservationVariance_rad2(s, b, d);
        EXPECT_NEAR(eval.Variance_rad2(b, d), exact, tolerance * exact) << ToString(model) << " d " << d;
      }
    }
    EXPECT_TRUE(std::isinf(eval.Variance_rad2(0, 100.0)));
  }
}

TEST(PrecisionMap, FlagsTooFewBeaconsOutOfRange) {
  SceneDef s = DefaultScene();
  s.beacons[2].power_w = 0.01;  // range about 2.2 m: the far side of the table loses it
  const PrecisionMap m = ComputePrecisionMap(s, PrecisionMapOptions{});
  EXPECT_GT(m.summary.too_few_cells, 0);
  for (size_t k = 0; k < m.flags.size(); ++k)
    if (m.flags[k] & kCellTooFewBeacons) {
      EXPECT_TRUE(std::isnan(m.values_mm[k]));
    }
  // the cell at (0.005, 0.005) is 3.07 m from beacon 3: out of range.
  EXPECT_TRUE(m.flags[0] & kCellTooFewBeacons);
}

TEST(PrecisionMap, SingularZoneIsFlaggedNotHuge) {
  // the EUROBOT default: the circle through the beacons crosses the table near x = 3.
  PrecisionMapOptions o;
  o.singular_sigma_m = 0.05;
  const PrecisionMap m = ComputePrecisionMap(DefaultScene(), o);
  EXPECT_GT(m.summary.singular_cells, 0);
  for (size_t k = 0; k < m.values_mm.size(); ++k) {
    if (m.flags[k] & kCellSingular) {
      EXPECT_TRUE(std::isnan(m.values_mm[k]));
    } else if (!std::isnan(m.values_mm[k])) {
      EXPECT_LE(m.values_mm[k], 50.0);
    }
  }
  // the circle: centre (1.3195, 1), radius 1.7425; it meets y = 0 at x = 2.747.
  const int i = static_cast<int>(2.747 / 0.01), j = 0;
  EXPECT_TRUE(m.flags[static_cast<size_t>(j) * m.nx + i] & kCellSingular);
  EXPECT_LE(m.summary.max_mm, 50.0);
}

TEST(PrecisionMap, CodeCollisionDropsBothBeacons) {
  // two beacons 0.2 m apart along the bottom side: seen in one direction from the table
  // border beyond them, where their windows merge.
  SceneDef s = DefaultScene();
  s.beacons[0].pos_m = {2.6, -0.062};
  s.beacons[1].pos_m = {2.8, -0.062};
  s.beacons[2].pos_m = {1.5, 2.062};
  s.beacons.push_back(s.beacons[0]);
  s.beacons[3].pos_m = {-0.062, 1.0};
  s.beacons[3].code = FamilyCode(4, 5);
  const PrecisionMap m = ComputePrecisionMap(s, PrecisionMapOptions{});
  EXPECT_GT(m.summary.collision_cells, 0);
  // at the border cell (0.005, 0.005) the pair is 0.4 degrees apart: collided, 2 left.
  EXPECT_TRUE(m.flags[0] & kCellCollision);
  EXPECT_TRUE(m.flags[0] & kCellTooFewBeacons);
}

TEST(PrecisionMap, SummaryOfAHandMadeGrid) {
  PrecisionMap m;
  m.nx = 5;
  m.ny = 4;
  for (int k = 0; k < 20; ++k) {
    m.values_mm.push_back(k + 1.0);  // 1..20 mm
    m.heading_deg.push_back(0.1 * (k + 1));
    m.flags.push_back(kCellOk);
  }
  m.values_mm[19] = NAN;
  m.heading_deg[19] = NAN;
  m.flags[19] = kCellSingular;  // 19 valid cells: 1..19
  std::vector<double> scratch;
  const PrecisionSummary s = Summarise(m, 0.0055, &scratch);
  EXPECT_EQ(s.valid_cells, 19);
  EXPECT_EQ(s.singular_cells, 1);
  EXPECT_DOUBLE_EQ(s.mean_mm, 10.0);
  EXPECT_DOUBLE_EQ(s.max_mm, 19.0);
  EXPECT_DOUBLE_EQ(s.p95_mm, 19.0);   // nearest rank ceil(0.95 * 19) = 19
  EXPECT_DOUBLE_EQ(s.share_under_threshold, 5.0 / 20.0);  // 1..5 mm of 20 cells
  EXPECT_NEAR(s.heading_max_deg, 1.9, 1e-12);
}

TEST(PrecisionMap, OptionsValidate) {
  PrecisionMapOptions o;
  std::string why;
  EXPECT_TRUE(o.Validate(&why));
  o.cell_m = 0.0;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace beams
