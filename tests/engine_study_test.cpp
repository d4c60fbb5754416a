// The Monte Carlo study through Sweep + Decoder against the paper's simulated Table II column,
// the exact phase averages of engine/statistics.h, the Ck calibration targets of sections
// VII-F and VIII, and thread-count independence.
#include "engine/study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/optics.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

double Deg2(double rad2) { return RadToDeg(RadToDeg(rad2)); }

// acceptance (docs/validation.md): 5 % of the paper's simulated bias, 10 % of its max variance.
constexpr double kBiasTolerance = 0.05;
constexpr double kVarianceTolerance = 0.10;

StudySummary IdealSummary(const char* name, int windows, int turns) {
  const SensorDef sensor = IdealSensor(SensorDef{});
  StudyOptions o;
  o.turns = turns;
  o.threads = 2;
  const StudyResult r = RunStudy(sensor, *NamedCode(name), PaperWindows_rad(sensor, windows), o);
  EXPECT_TRUE(r.ok) << r.message;
  return Summarise(r);
}

TEST(Study, PaperWindowsFollowThePowerProtocol) {
  const SensorDef s;
  const std::vector<double> w = PaperWindows_rad(s, 100);
  ASSERT_EQ(w.size(), 100u);
  EXPECT_NEAR(w.front(), 2.0 * HalfWindow_rad(s, 4e-3, 1.0), 1e-12);
  EXPECT_NEAR(w.back(), 2.0 * HalfWindow_rad(s, 150e-3, 1.0), 1e-12);
  // the study scene's beacon makes exactly the requested window at 1 m.
  const SceneDef scene = StudyScene(s, *NamedCode("C5"), w[37], 1.0, 1);
  EXPECT_NEAR(2.0 * HalfWindow_rad(s, scene.beacons[0].power_w, 1.0), w[37], 1e-12);
}

TEST(Study, SimulationColumnMatchesThePaper) {
  struct Row {
    const char* code;
    double bias_w_deg, var_b_max_deg2;  // Table II, simulations
  };
  for (const Row& row : {Row{"C5", -1.78e-2, 3.36e-4}, Row{"C5b", -6.33e-2, 2.35e-3}, Row{"C5c", -1.22e-1, 6.80e-3}}) {
    const StudySummary s = IdealSummary(row.code, 60, 500);
    EXPECT_EQ(s.accepted, s.turns) << row.code;
    EXPECT_NEAR(RadToDeg(s.bias_w_rad) / row.bias_w_deg, 1.0, kBiasTolerance) << row.code;
    EXPECT_NEAR(Deg2(s.var_b_max_rad2) / row.var_b_max_deg2, 1.0, kVarianceTolerance) << row.code;
  }
}

TEST(Study, ConstantCodeHasNoCodeError) {
  const StudySummary s = IdealSummary("Ck", 10, 200);
  // only the tick quantisation is left: var <= 2 (tick^2 / 12) / 4.
  const double tick_rad = kTwoPi / 62400.0;
  EXPECT_LE(s.var_b_max_rad2, tick_rad * tick_rad / 24.0 * 1.2);
  EXPECT_LT(std::abs(s.bias_w_rad), tick_rad / 10.0);
}

TEST(Study, VarianceOscillatesWithTheWindowWithMaximaAtTheBound) {
  const SensorDef sensor = IdealSensor(SensorDef{});
  const Code c5 = *NamedCode("C5");
  const CodeTheory t = ComputeCodeTheory(c5, sensor.bit_s, sensor.omega_rad_per_s());
  StudyOptions o;
  o.turns = 1000;
  // two periods of the oscillation (6 bits = 0.666 deg).
  const std::vector<double> windows = WindowRange_rad(DegToRad(3.0), DegToRad(4.4), DegToRad(0.02));
  const StudyResult r = RunStudy(sensor, c5, windows, o);
  ASSERT_TRUE(r.ok);
  double lo = INFINITY, hi = 0.0;
  for (const WindowStudy& w : r.windows) {
    const double v = w.b.variance();
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    // the simulation follows the exact phase average, window by window.
    const WindowMoments m = PhaseAveragedMoments(c5, sensor.bit_s, sensor.omega_rad_per_s(), w.window_rad, 0.0, 200);
    EXPECT_NEAR(v, m.var_b_rad2, 0.12 * t.var_b_max_rad2) << RadToDeg(w.window_rad);
  }
  EXPECT_NEAR(hi / t.var_b_max_rad2, 1.0, kVarianceTolerance);
  EXPECT_LT(lo, 0.4 * t.var_b_max_rad2);
  // the plateau of the maxima sits at the bound: windows 13-17 bits mod 6 (3.4-3.8 deg).
  int plateau = 0;
  for (const WindowStudy& w : r.windows) {
    const double deg = RadToDeg(w.window_rad);
    if (deg < 3.5 || deg > 3.75) continue;
    ++plateau;
    EXPECT_NEAR(w.b.variance() / t.var_b_max_rad2, 1.0, kVarianceTolerance) << deg;
  }
  EXPECT_GT(plateau, 5);
}

TEST(Study, ExperimentLikeCkMatchesItsCalibrationTargets) {
  // calibrated on Ck alone: max var(Phi_b) 3.93e-3 deg^2 (Table II), std 0.023 deg at the
  // largest window (VIII), the bias of Phi_b within 0.23 deg (VII-F), Phi_w unbiased.
  const SensorDef sensor;
  StudyOptions o;
  o.turns = 1000;
  const std::vector<double> windows = PaperWindows_rad(sensor, 12);
  const StudyResult r = RunStudy(sensor, *NamedCode("Ck"), windows, o);
  ASSERT_TRUE(r.ok);
  const StudySummary s = Summarise(r);
  EXPECT_NEAR(Deg2(s.var_b_max_rad2) / 3.93e-3, 1.0, 0.15);
  EXPECT_NEAR(RadToDeg(std::sqrt(r.windows.back().b.variance())) / 0.023, 1.0, 0.15);
  EXPECT_NEAR(RadToDeg(s.bias_b_range_rad()) / 0.23, 1.0, 0.1);
  EXPECT_LT(std::abs(RadToDeg(s.bias_w_rad)), 0.005);
}

TEST(Study, SameNumbersForOneAndTwoThreads) {
  const SensorDef sensor;  // the experiment-like receiver: every random stream is used
  const std::vector<double> windows = PaperWindows_rad(sensor, 7);
  StudyOptions one;
  one.turns = 60;
  one.threads = 1;
  StudyOptions two = one;
  two.threads = 2;
  const StudyResult a = RunStudy(sensor, *NamedCode("C5b"), windows, one);
  const StudyResult b = RunStudy(sensor, *NamedCode("C5b"), windows, two);
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_EQ(a.windows.size(), b.windows.size());
  for (size_t i = 0; i < a.windows.size(); ++i) {
    const WindowStudy &x = a.windows[i], &y = b.windows[i];
    EXPECT_EQ(x.accepted, y.accepted);
    EXPECT_EQ(x.rejected, y.rejected);
    for (auto [p, q] : {std::pair{&x.r, &y.r}, std::pair{&x.f, &y.f}, std::pair{&x.b, &y.b}, std::pair{&x.w, &y.w}}) {
      EXPECT_EQ(p->count, q->count);
      EXPECT_EQ(p->mean, q->mean);  // bit-identical
      EXPECT_EQ(p->m2, q->m2);
    }
  }
  // another seed gives other numbers.
  StudyOptions other = one;
  other.seed = 2;
  const StudyResult c = RunStudy(sensor, *NamedCode("C5b"), windows, other);
  EXPECT_NE(c.windows[0].b.mean, a.windows[0].b.mean);
}

TEST(Study, ProgressIsReportedOncePerWindow) {
  StudyOptions o;
  o.turns = 5;
  int calls = 0, last = 0;
  const StudyResult r = RunStudy(IdealSensor(SensorDef{}), *NamedCode("C5"), PaperWindows_rad(SensorDef{}, 9), o,
                                 [&](int64_t done, int64_t total) {
                                   ++calls;
                                   last = static_cast<int>(done);
                                   EXPECT_EQ(total, 9);
                                   return true;
                                 });
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(calls, 9);
  EXPECT_EQ(last, 9);
}

TEST(Study, ProgressCanStopTheStudy) {
  StudyOptions o;
  o.turns = 5;
  o.threads = 1;
  const StudyResult r = RunStudy(IdealSensor(SensorDef{}), *NamedCode("C5"), PaperWindows_rad(SensorDef{}, 9), o,
                                 [](int64_t done, int64_t) { return done < 3; });
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.stopped);
  // one worker: the third window asks to stop, the six after it never run.
  for (size_t i = 0; i < r.windows.size(); ++i) EXPECT_EQ(r.windows[i].turns, i < 3 ? 5 : 0) << "window " << i;
}

TEST(Study, BadOptionsAreRefused) {
  StudyOptions o;
  o.turns = 1;
  std::string why;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("turns"), std::string::npos);
  const StudyResult r = RunStudy(SensorDef{}, *NamedCode("C5"), {DegToRad(3.0)}, o);
  EXPECT_FALSE(r.ok);
  StudyOptions good;
  const StudyResult bad_window = RunStudy(SensorDef{}, *NamedCode("C5"), {-1.0}, good);
  EXPECT_FALSE(bad_window.ok);
  EXPECT_NE(bad_window.message.find("windows"), std::string::npos);
}

TEST(Study, StationaryDriftStepsThePhaseByTheR2Fraction) {
  const SensorDef s;
  const Code c5 = *NamedCode("C5");
  const double ppm = StationaryDrift_ppm(s, c5);
  const double periods = s.turn_s() / (s.bit_s * (1.0 + 1e-6 * ppm) * 6.0);  // C5 is 111110 twice
  const double frac = periods - std::floor(periods);
  EXPECT_TRUE(std::abs(frac - kPhaseStep) < 1e-9 || std::abs(frac - (1.0 - kPhaseStep)) < 1e-9) << frac;
  EXPECT_EQ(StationaryDrift_ppm(s, *NamedCode("Ck")), 0.0);
}

}  // namespace
}  // namespace beams
