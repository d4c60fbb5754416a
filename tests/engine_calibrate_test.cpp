// The bias calibration (engine/onboard/calibration.h, engine/calibrate.h): the fit against
// a known monotone bias, its refusal outside the windows it saw, its JSON, the scene's
// sensor.calibration, and the accuracy targets of section VII-F once corrected.
#include "engine/calibrate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/onboard/units.h"
#include "engine/optics.h"
#include "engine/pose.h"
#include "engine/study.h"

namespace beams {
namespace {

// an AGC-like bias (deg): flat below a saturation window, then falling as 1 / window.
double KnownBias_deg(double window_deg) { return 0.1 + 0.27 * 3.29 / std::max(window_deg, 3.29); }

// points every 0.1 deg over 1-12 deg, each the mean of `samples` bearings of spread 0.07 deg.
std::vector<CalibrationPoint> SyntheticPoints(std::mt19937_64* rng, int64_t samples) {
  std::normal_distribution<double> normal;
  std::vector<CalibrationPoint> points;
  const double sigma_deg = 0.07;
  for (double w = 1.0; w <= 12.0 + 1e-9; w += 0.1) {
    CalibrationPoint p;
    p.window_rad = DegToRad(w);
    p.window_sd_rad = DegToRad(0.05);
    p.sigma_rad = DegToRad(sigma_deg);
    p.samples = samples;
    p.bias_rad = DegToRad(KnownBias_deg(w) + normal(*rng) * sigma_deg / std::sqrt(static_cast<double>(samples)));
    points.push_back(p);
  }
  return points;
}

TEST(Calibration, FitRecoversAKnownMonotoneBiasWithinItsStatedUncertainty) {
  std::mt19937_64 rng(5);
  int inside_2 = 0, total = 0;
  double worst_z = 0.0, worst_w = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const CodeCalibration t = FitCodeCalibration("C1", {1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0}, SyntheticPoints(&rng, 1000));
    std::string why;
    ASSERT_TRUE(t.Validate(&why)) << why;
    double last = INFINITY;
    for (double w = 1.0; w <= 12.0; w += 0.013) {
      const BiasCorrectionResult r = Evaluate(t, DegToRad(w));
      ASSERT_TRUE(r.ok()) << w;
      // monotone (non-increasing, like the data) and smooth: no step above the noise.
      EXPECT_LE(r.bias_rad, last + 1e-15) << w;
      last = r.bias_rad;
      const double z = std::abs(RadToDeg(r.bias_rad) - KnownBias_deg(w)) / RadToDeg(r.bias_sigma_rad);
      inside_2 += z <= 2.0;
      ++total;
      // between knots the stated uncertainty is about the standard error of one point: less
      // where points pool on a flat bias, more where they pool on a slope, never far more.
      if (DegToRad(w) <= t.knots.back().window_rad) {
        EXPECT_LE(RadToDeg(r.bias_sigma_rad), 3.0 * 0.07 / std::sqrt(1000.0)) << w;
      }
      if (z > worst_z) {
        worst_z = z;
        worst_w = w;
      }
    }
  }
  const double share = static_cast<double>(inside_2) / total;
  std::printf("share within 2 sigma %.3f, worst %.2f sigma at %.3f deg\n", share, worst_z, worst_w);
  // a normal error is within 2 sigma 95.4 % of the time (measured: 0.976 over these 20 fits).
  // The tail is a little heavier: a pair pooled on a slope is off by up to half the slope
  // times its span, which its standard error does not hold (measured worst: 4.8 sigma).
  EXPECT_GE(share, 0.93);
  EXPECT_LE(worst_z, 5.5);
}

TEST(Calibration, RefusesWindowsOutsideThoseItSaw) {
  std::mt19937_64 rng(1);
  const Code c1{"C1", {1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0}};
  Calibration cal;
  cal.codes.push_back(FitCodeCalibration("C1", c1.bits, SyntheticPoints(&rng, 500)));
  const CodeCalibration& t = cal.codes.front();
  // the seen windows: the points' range widened by three spreads of Phi_w.
  EXPECT_NEAR(RadToDeg(t.window_min_rad), 1.0 - 0.15, 1e-9);
  EXPECT_NEAR(RadToDeg(t.window_max_rad), 12.0 + 0.15, 1e-9);
  EXPECT_EQ(Correct(cal, c1, t.window_min_rad * (1.0 - 1e-9)).status, CorrectionStatus::kOutOfRange);
  EXPECT_EQ(Correct(cal, c1, t.window_max_rad * (1.0 + 1e-9)).status, CorrectionStatus::kOutOfRange);
  EXPECT_EQ(Correct(cal, c1, DegToRad(0.2)).bias_rad, 0.0);
  EXPECT_TRUE(Correct(cal, c1, t.window_min_rad).ok());
  EXPECT_TRUE(Correct(cal, c1, t.window_max_rad).ok());
  // beyond the end knot: its value, the uncertainty grown by the end slope (0 on a flat end).
  const BiasCorrectionResult end = Correct(cal, c1, t.window_max_rad);
  EXPECT_EQ(end.bias_rad, t.knots.back().bias_rad);
  EXPECT_GE(end.bias_sigma_rad, t.knots.back().bias_sigma_rad);
  // a rotation of the code is the same code in a loop; another code has no table.
  const Code rotated{"C1", {1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 1, 0}};
  EXPECT_TRUE(Correct(cal, rotated, DegToRad(5.0)).ok());
  EXPECT_EQ(Correct(cal, Code{"C2", {1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 0}}, DegToRad(5.0)).status,
            CorrectionStatus::kUnknownCode);
}

TEST(Calibration, JsonRoundTripAndMessages) {
  std::mt19937_64 rng(2);
  Calibration cal;
  cal.receiver = "default";
  cal.codes.push_back(FitCodeCalibration("C1", {1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0}, SyntheticPoints(&rng, 300)));
  cal.codes.push_back(FitCodeCalibration("C2", {1, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 0}, SyntheticPoints(&rng, 300)));
  const CalibrationLoadResult back = ParseCalibration(CalibrationToJson(cal), "cal.json");
  ASSERT_TRUE(back.ok) << back.message;
  EXPECT_EQ(back.calibration.receiver, "default");
  ASSERT_EQ(back.calibration.codes.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const CodeCalibration &a = cal.codes[i], &b = back.calibration.codes[i];
    EXPECT_EQ(a.code, b.code);
    EXPECT_EQ(a.bits, b.bits);
    EXPECT_NEAR(a.window_min_rad, b.window_min_rad, 1e-11 * a.window_min_rad);
    EXPECT_NEAR(a.window_max_rad, b.window_max_rad, 1e-11 * a.window_max_rad);
    ASSERT_EQ(a.knots.size(), b.knots.size());
    for (size_t k = 0; k < a.knots.size(); ++k) {
      EXPECT_NEAR(a.knots[k].window_rad, b.knots[k].window_rad, 1e-11 * a.knots[k].window_rad);
      EXPECT_NEAR(a.knots[k].bias_rad, b.knots[k].bias_rad, 1e-11 * std::abs(a.knots[k].bias_rad));
      EXPECT_NEAR(a.knots[k].bias_sigma_rad, b.knots[k].bias_sigma_rad, 1e-11 * a.knots[k].bias_sigma_rad);
      EXPECT_EQ(a.knots[k].samples, b.knots[k].samples);
    }
  }
  const CalibrationLoadResult bad = ParseCalibration(
      R"({"codes": [{"code": "C1", "bits": "1011", "window_min_deg": 1, "window_max_deg": 5, "knots": [
           {"window_deg": 2, "bias_deg": 0.3, "bias_sigma_deg": 0.001, "sigma_deg": 0.07, "samples": 10},
           {"window_deg": 3, "bias_deg": 0.2, "bias_sigma_deg": 0.001, "sigma_deg": 0.07, "samples": 10},
           {"window_deg": 4, "bias_deg": 0.25, "bias_sigma_deg": 0.001, "sigma_deg": 0.07, "samples": 10}]}]})",
      "cal.json");
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.message, "cal.json: codes[0]: expected a valid calibration table, found C1: knots[2].bias: expected a "
                         "monotone bias over the windows");
  const CalibrationLoadResult no_bits = ParseCalibration(R"({"codes": [{"code": "C1", "window_min_deg": 1}]})", "c.json");
  EXPECT_EQ(no_bits.message, "c.json: codes[0].bits: expected the code's bit string (0 and 1, at least one 1), found \"\"");
}

TEST(Calibration, SceneNamesItsCalibrationByFileOrInline) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "beams-calibration-scene";
  std::filesystem::create_directories(dir / "cal");
  CalibrateOptions options;
  options.turns = 50;
  const CalibrateResult fit = CalibrateScene(DefaultScene(), options);
  ASSERT_TRUE(fit.ok) << fit.message;
  ASSERT_EQ(fit.calibration.codes.size(), 3u);
  std::ofstream(dir / "cal" / "rx.json") << CalibrationToJson(fit.calibration);
  const std::string beacons = R"("beacons": [{"x_m": 0, "y_m": 0}, {"x_m": 3, "y_m": 0}, {"x_m": 0, "y_m": 2}])";
  std::ofstream(dir / "scene.json") << R"({"sensor": {"calibration": "cal/rx.json"}, )" << beacons << "}";
  const SceneLoadResult by_file = LoadScene((dir / "scene.json").string());
  ASSERT_TRUE(by_file.ok) << by_file.message;
  EXPECT_EQ(by_file.scene.positioning.bias_correction, BiasCorrection::kCalibration);
  EXPECT_EQ(by_file.scene.sensor.calibration.codes.size(), 3u);
  // the scene written back holds the calibration inline and loads the same.
  const SceneLoadResult inline_back = ParseScene(SceneToJson(by_file.scene), "back.json");
  ASSERT_TRUE(inline_back.ok) << inline_back.message;
  EXPECT_EQ(inline_back.scene.sensor.calibration.codes[2].knots.size(), fit.calibration.codes[2].knots.size());
  // "model" still chosen explicitly.
  const SceneLoadResult model = ParseScene(
      R"({"sensor": {"calibration": )" + CalibrationToJson(fit.calibration) + "}, " + beacons +
          R"(, "positioning": {"bias_correction": "model"}})",
      "m.json");
  ASSERT_TRUE(model.ok) << model.message;
  EXPECT_EQ(model.scene.positioning.bias_correction, BiasCorrection::kModel);
  const SceneLoadResult none = ParseScene("{" + beacons + R"(, "positioning": {"bias_correction": "calibration"}})", "n.json");
  EXPECT_EQ(none.message, "n.json: positioning.bias_correction: expected \"model\" or \"none\" unless sensor.calibration "
                          "names a calibration, found \"calibration\" without one");
  const SceneLoadResult missing = ParseScene(R"({"sensor": {"calibration": "cal/none.json"}, )" + beacons + "}",
                                             (dir / "x.json").string());
  EXPECT_NE(missing.message.find("sensor.calibration: expected a readable calibration file, found "), std::string::npos)
      << missing.message;
  const SceneLoadResult four = ParseScene(R"({"sensor": {"calibration": "cal/rx.json"}, "beacons": [{"x_m": 0, "y_m": 0},
      {"x_m": 3, "y_m": 0}, {"x_m": 0, "y_m": 2}, {"x_m": 3, "y_m": 2}]})",
                                          (dir / "y.json").string());
  EXPECT_NE(four.message.find("sensor.calibration: expected a table for every beacon's code (beacons[3] has C4)"),
            std::string::npos)
      << four.message;
  std::filesystem::remove_all(dir);
}

TEST(Calibration, CorrectsABearingByTheBiasAtItsMeasuredWindow) {
  SceneDef scene = DefaultScene();
  CalibrateOptions options;
  options.turns = 200;
  scene.sensor.calibration = CalibrateScene(scene, options).calibration;
  scene.positioning.bias_correction = BiasCorrection::kCalibration;
  Detection d;
  d.status = DetectionStatus::kAccepted;
  d.id = 1;
  d.phi_b_rad = DegToRad(100.0);
  d.phi_w_rad = DegToRad(5.0);
  const CorrectedBearing c = CorrectBearing(scene, d);
  const BiasCorrectionResult r = Correct(scene.sensor.calibration, scene.beacons[1].code, d.phi_w_rad);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(c.status, CorrectionStatus::kOk);
  EXPECT_NEAR(c.bearing_rad, d.phi_b_rad - r.bias_rad, 1e-15);
  EXPECT_EQ(c.remaining_bias_rad, r.bias_sigma_rad);
  // the model's bias at 5 deg (the AGC delays, docs/model.md) is what the fit found.
  const double distance = DistanceForWindow_m(scene.sensor, scene.beacons[1].power_w, d.phi_w_rad);
  EXPECT_NEAR(RadToDeg(r.bias_rad), RadToDeg(BearingBias_rad(scene, 1, distance)), 0.01);
  // a window the calibration never saw is refused: Phi_b unchanged, the end knot's bias left.
  d.phi_w_rad = DegToRad(0.2);
  const CorrectedBearing far = CorrectBearing(scene, d);
  EXPECT_EQ(far.status, CorrectionStatus::kOutOfRange);
  EXPECT_EQ(far.bearing_rad, d.phi_b_rad);
  EXPECT_GT(far.remaining_bias_rad, DegToRad(0.3));
  // other corrections leave Phi_b to LocateTurn.
  scene.positioning.bias_correction = BiasCorrection::kModel;
  EXPECT_EQ(CorrectBearing(scene, d).bearing_rad, d.phi_b_rad);
}

// scenes/calibration/default_receiver.json is the default receiver's: a fresh fit on another
// seed agrees with it within their joint uncertainty over the windows both saw.
TEST(Calibration, ShippedCalibrationIsTheDefaultReceivers) {
  const CalibrationLoadResult shipped = LoadCalibration(std::string(BEAMS_SOURCE_DIR) + "/scenes/calibration/default_receiver.json");
  ASSERT_TRUE(shipped.ok) << shipped.message;
  SceneDef scene = DefaultScene();
  CalibrateOptions options;
  options.turns = 1000;
  options.seed = 3;
  const CalibrateResult fresh = CalibrateScene(scene, options);
  ASSERT_TRUE(fresh.ok) << fresh.message;
  int checked = 0, within = 0;
  for (const CodeCalibration& f : fresh.calibration.codes) {
    const CodeCalibration* s = shipped.calibration.Find(Code{f.code, f.bits});
    ASSERT_NE(s, nullptr) << f.code;
    for (double w = DegToRad(1.0); w < DegToRad(11.9); w += DegToRad(0.05)) {
      const BiasCorrectionResult a = Evaluate(*s, w), b = Evaluate(f, w);
      if (!a.ok() || !b.ok()) continue;
      ++checked;
      within += std::abs(a.bias_rad - b.bias_rad) <= 3.0 * std::hypot(a.bias_sigma_rad, b.bias_sigma_rad);
    }
  }
  EXPECT_GT(checked, 500);
  // 3 joint sigmas hold 99.7 % of normal differences; the pooled pairs' heavier tail (above)
  // leaves a little less.
  EXPECT_GE(static_cast<double>(within) / checked, 0.97) << within << " of " << checked;
}

// section VII-F: over the paper's windows (4-150 mW at 1 m) the bias of Phi_b ranges over
// 0.23 deg and the error sqrt(var + range^2) is 0.24 deg. Corrected by a calibration fitted
// on another seed than the evaluation, the range is at most 0.05 deg for every code and the
// error at most 0.09 deg for Ck and C5 (`beams study accuracy`, docs/positioning.md).
TEST(Calibration, CorrectedAccuracyMeetsTheTargets) {
  const SensorDef sensor = DefaultScene().sensor;
  const std::vector<double> windows = PaperWindows_rad(sensor, 100);
  StudyOptions so;
  so.turns = 1000;
  so.seed = 1;
  CalibrateOptions co;
  co.turns = 1000;
  co.seed = 2;
  for (const char* name : {"Ck", "C5", "C5b", "C5c"}) {
    const Code code = *NamedCode(name);
    const CodeCalibration table = CalibrateCode(sensor, code, name, BeaconDef{}.power_w, co);
    ASSERT_FALSE(table.knots.empty()) << name;
    StudyOptions corrected = so;
    corrected.correction = &table;
    const StudySummary s = Summarise(RunStudy(sensor, code, windows, corrected));
    const double range = RadToDeg(s.corrected_range_rad());
    const double error = std::sqrt(RadToDeg(RadToDeg(s.var_c_max_rad2)) + range * range);
    std::printf("%s: raw range %.4f deg, corrected range %.4f deg, error %.4f deg, refused %lld\n", name,
                RadToDeg(s.bias_b_range_rad()), range, error, static_cast<long long>(s.refused));
    EXPECT_GT(RadToDeg(s.bias_b_range_rad()), 0.2) << name;  // the bias is there before
    EXPECT_LE(range, 0.05) << name;
    EXPECT_EQ(s.refused, 0) << name;
    if (std::string(name) == "Ck" || std::string(name) == "C5") {
      EXPECT_LE(error, 0.09) << name;
    }
  }
}

}  // namespace
}  // namespace beams
