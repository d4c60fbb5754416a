// Closed forms of section VI (eqs. 10-24) against the paper's printed numbers (Table II theory
// column, section VI-B, the 14 % of eq. 22 vs eq. 18) and against hand-derived phase averages.
#include "engine/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/optics.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;
// the phase average is a midpoint rule over 1000 phases per bit.
constexpr double kPhaseAverageTolerance = 2e-3;

double Deg2(double rad2) { return RadToDeg(RadToDeg(rad2)); }

// true when `value` rounds to `printed` at the printed digits (3 significant digits).
bool PrintsAs(double value, double printed) {
  if (printed == 0.0) return std::abs(value) < 1e-15;
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - 2.0);
  return std::abs(value - printed) <= 0.5 * unit + 1e-15;
}

CodeTheory Theory(const char* name) {
  const SensorDef s;
  return ComputeCodeTheory(*NamedCode(name), s.bit_s, s.omega_rad_per_s());
}

TEST(Statistics, TableTwoTheoryColumnToThePrintedDigits) {
  struct Row {
    const char* code;
    double bias_w_deg, var_b_max_deg2;
  };
  for (const Row& r : {Row{"Ck", 0.0, 0.0}, Row{"C5", -1.85e-2, 3.43e-4}, Row{"C5b", -6.35e-2, 2.35e-3},
                       Row{"C5c", -1.25e-1, 6.94e-3}}) {
    const CodeTheory t = Theory(r.code);
    ASSERT_TRUE(t.valid) << r.code;
    EXPECT_TRUE(PrintsAs(RadToDeg(t.bias_w_rad), r.bias_w_deg)) << r.code << " " << RadToDeg(t.bias_w_rad);
    EXPECT_TRUE(PrintsAs(Deg2(t.var_b_max_rad2), r.var_b_max_deg2)) << r.code << " " << Deg2(t.var_b_max_rad2);
  }
}

TEST(Statistics, SectionSixBParameters) {
  // N1 = 10, N0 = 2, p0 = 1/6, phi0 = 0.111 deg for C5; 2/7, 0.222 and 3/8, 0.333 (VII-A).
  const CodeTheory c5 = Theory("C5"), c5b = Theory("C5b"), c5c = Theory("C5c");
  EXPECT_NEAR(c5.p0, 1.0 / 6.0, kTolerance);
  EXPECT_NEAR(c5b.p0, 2.0 / 7.0, kTolerance);
  EXPECT_NEAR(c5c.p0, 3.0 / 8.0, kTolerance);
  EXPECT_NEAR(c5.t0_s, 30.8e-6, kTolerance);
  EXPECT_NEAR(RadToDeg(c5.phi0_rad), 0.111, 5e-4);
  EXPECT_NEAR(RadToDeg(c5b.phi0_rad), 0.222, 5e-4);
  EXPECT_NEAR(RadToDeg(c5c.phi0_rad), 0.333, 5e-4);
  // eqs. 11, 14, 16, 24: the biases of Phi_r and Phi_f cancel in Phi_b and add in Phi_w.
  EXPECT_NEAR(c5.mean_r_offset_rad, -c5.mean_f_offset_rad, kTolerance);
  EXPECT_EQ(c5.mean_b_offset_rad, 0.0);
  EXPECT_NEAR(c5.bias_w_rad, c5.mean_f_offset_rad - c5.mean_r_offset_rad, kTolerance);
}

TEST(Statistics, BoundIsFourteenPercentAboveTheUncorrelatedVariance) {
  // eq. 22 vs eq. 18 for p0 = 1/6: (p0/6) / ((p0/3 - p0^2/4) / 2) = 8/7.
  const CodeTheory t = Theory("C5");
  EXPECT_NEAR(t.var_b_max_rad2 / t.var_b_uncorrelated_rad2, 8.0 / 7.0, 1e-12);
  EXPECT_EQ(std::lround(100.0 * (t.var_b_max_rad2 / t.var_b_uncorrelated_rad2 - 1.0)), 14);
}

TEST(Statistics, ConstantCodeHasNoCodeError) {
  const CodeTheory t = Theory("Ck");
  EXPECT_TRUE(t.valid);
  EXPECT_EQ(t.p0, 0.0);
  EXPECT_EQ(t.var_b_max_rad2, 0.0);
  EXPECT_EQ(t.bias_w_rad, 0.0);
}

TEST(Statistics, UnequalOffRunsAreFlaggedNotComputed) {
  std::string why;
  const Code code = *ParseCode("1101100", &why);  // OFF runs of 1 and 2 bits
  const SensorDef s;
  const CodeTheory t = ComputeCodeTheory(code, s.bit_s, s.omega_rad_per_s());
  EXPECT_FALSE(t.valid);
  EXPECT_NE(t.note.find("differ"), std::string::npos) << t.note;
  EXPECT_EQ(t.var_b_max_rad2, 0.0);
  EXPECT_EQ(t.bias_w_rad, 0.0);
}

TEST(Statistics, PhaseAverageMatchesEquationsTwelveAndTwentyFour) {
  // whatever the window, Phi_r and Phi_f have the moments of eqs. 11-15 and Phi_w the bias of 24.
  const SensorDef s;
  const Code c5 = *NamedCode("C5");
  const CodeTheory t = Theory("C5");
  for (double w_deg : {2.0, 3.3, 5.55, 8.0}) {
    const WindowMoments m = PhaseAveragedMoments(c5, s.bit_s, s.omega_rad_per_s(), DegToRad(w_deg));
    EXPECT_NEAR(m.seen_fraction, 1.0, kTolerance);
    EXPECT_NEAR(m.mean_r_rad / t.mean_r_offset_rad, 1.0, kPhaseAverageTolerance) << w_deg;
    EXPECT_NEAR(m.mean_f_rad / t.mean_f_offset_rad, 1.0, kPhaseAverageTolerance) << w_deg;
    EXPECT_NEAR(m.var_r_rad2 / t.var_r_rad2, 1.0, kPhaseAverageTolerance) << w_deg;
    EXPECT_NEAR(m.var_f_rad2 / t.var_f_rad2, 1.0, kPhaseAverageTolerance) << w_deg;
    EXPECT_NEAR(m.mean_w_rad / t.bias_w_rad, 1.0, kPhaseAverageTolerance) << w_deg;
    EXPECT_NEAR(m.mean_b_rad / t.phi0_rad, 0.0, kPhaseAverageTolerance) << w_deg;
  }
}

TEST(Statistics, PhaseAverageOscillatesBetweenHandDerivedValues) {
  const SensorDef s;
  const Code c5 = *NamedCode("C5");
  const CodeTheory t = Theory("C5");
  const double bit_rad = s.omega_rad_per_s() * s.bit_s;
  auto var_b = [&](double bits) { return PhaseAveragedMoments(c5, s.bit_s, s.omega_rad_per_s(), bits * bit_rad).var_b_rad2; };
  // W = 13 bits: an error on Phi_r excludes one on Phi_f (the OFF bits are 6 apart): the bound.
  EXPECT_NEAR(var_b(13.0) / t.var_b_max_rad2, 1.0, kPhaseAverageTolerance);
  EXPECT_NEAR(var_b(15.0) / t.var_b_max_rad2, 1.0, kPhaseAverageTolerance);
  // W = 12 bits: both edges fall at the same place of an OFF bit, at u in (0, 1):
  // e_b = (1 - 2u) phi0 / 2 with probability p0 = 1/6, so var = p0 phi0^2 / 12 = phi0^2 / 72.
  EXPECT_NEAR(var_b(12.0) / (t.phi0_rad * t.phi0_rad / 72.0), 1.0, kPhaseAverageTolerance);
  // never above the bound.
  for (double bits = 10.0; bits < 40.0; bits += 0.37) EXPECT_LE(var_b(bits), t.var_b_max_rad2 * (1.0 + 1e-3)) << bits;
}

TEST(Statistics, AndHypothesisLengthensTheOffPeriod) {
  // bursts under 0.56 bit are not seen (VII-E): a rise in the last 0.56 bit of a 5-bit burst
  // waits for the next one: E{Phi_r} - phi_R = (1/6)(1/2) + (0.56/6)(0.28 + 1) bits.
  const SensorDef s;
  const Code c5 = *NamedCode("C5");
  const double bit_rad = s.omega_rad_per_s() * s.bit_s;
  const WindowMoments m = PhaseAveragedMoments(c5, s.bit_s, s.omega_rad_per_s(), 30.0 * bit_rad, 0.56 * s.bit_s);
  const double expected_bits = 1.0 / 12.0 + 0.56 / 6.0 * (0.28 + 1.0);
  EXPECT_NEAR(m.mean_r_rad / bit_rad, expected_bits, 1e-3);
  EXPECT_NEAR(m.mean_f_rad / bit_rad, -expected_bits, 1e-3);
}

// a brute-force phase average written out for the 4-bit code 1101 seen in a loop: its
// bursts are [4k - 1, 4k + 2) (3 bits, the last bit joins the next period's first two);
// a clipped burst under `min_bits` is not seen. Midpoint rule over `phases` phases.
struct BruteForce {
  double var_r_bits2 = 0.0, var_b_bits2 = 0.0, mean_r_bits = 0.0, seen = 0.0;
};
BruteForce BruteForce1101(double window_bits, double min_bits, int phases) {
  RunningStats r, b;
  for (int k = 0; k < phases; ++k) {
    const double x = 4.0 * (k + 0.5) / phases, end = x + window_bits;
    double first = NAN, last = NAN;
    for (int period = 0; 4.0 * period - 1.0 < end; ++period) {
      const double start = std::max(x, 4.0 * period - 1.0), stop = std::min(end, 4.0 * period + 2.0);
      if (stop - start < min_bits || stop <= start) continue;
      if (std::isnan(first)) first = start;
      last = stop;
    }
    if (std::isnan(first)) continue;
    r.Add(first - x);
    b.Add(0.5 * (first - x + last - end));
  }
  return {r.population_variance(), b.population_variance(), r.mean, static_cast<double>(r.count) / phases};
}

TEST(Statistics, ExactPhaseAverageMatchesABruteForceLoop) {
  // relative, for a midpoint rule of 400 000 phases over errors with jumps.
  constexpr double kBruteForceTolerance = 1e-4;
  std::string why;
  const Code code = *ParseCode("1101", &why);
  for (double min_bits : {0.0, 0.56}) {
    for (double window_bits : {0.4, 0.8, 2.3, 3.7, 5.75, 9.1, 13.4}) {
      const BruteForce ref = BruteForce1101(window_bits, min_bits, 400000);
      const WindowMoments m = ExactPhaseAveragedMoments(code, 1.0, 1.0, window_bits, min_bits);
      EXPECT_NEAR(m.seen_fraction, ref.seen, kBruteForceTolerance) << window_bits << " " << min_bits;
      EXPECT_NEAR(m.mean_r_rad, ref.mean_r_bits, kBruteForceTolerance * std::abs(ref.mean_r_bits) + 1e-12) << window_bits;
      EXPECT_NEAR(m.var_r_rad2, ref.var_r_bits2, kBruteForceTolerance * ref.var_r_bits2 + 1e-12) << window_bits;
      EXPECT_NEAR(m.var_b_rad2, ref.var_b_bits2, kBruteForceTolerance * ref.var_b_bits2 + 1e-12) << window_bits;
    }
  }
  // by hand, ideal receiver: Phi_r errs only when the window opens in the OFF bit, at u in
  // (0, 1), by 1 - u: mean 1/8, E{e^2} = 1/12. With W = 4 bits it closes in the OFF bit too,
  // Phi_f errs by -u, so e_b = (1 - 2u) / 2 with probability 1/4: var 1/48.
  const WindowMoments ideal = ExactPhaseAveragedMoments(code, 1.0, 1.0, 4.0);
  EXPECT_NEAR(ideal.mean_r_rad, 1.0 / 8.0, kTolerance);
  EXPECT_NEAR(ideal.var_r_rad2, 1.0 / 12.0 - 1.0 / 64.0, kTolerance);
  EXPECT_NEAR(ideal.var_b_rad2, 1.0 / 48.0, kTolerance);
}

TEST(Statistics, ExactPhaseAverageAgreesWithTheSampledOne) {
  const SensorDef s;
  const double bit_rad = s.omega_rad_per_s() * s.bit_s;
  for (int i = 1; i <= 5; ++i) {
    for (double bits : {7.3, 30.7, 59.41}) {
      const WindowMoments e = ExactPhaseAveragedMoments(FamilyCode(i, 5), s.bit_s, s.omega_rad_per_s(), bits * bit_rad, 0.56 * s.bit_s);
      const WindowMoments p = PhaseAveragedMoments(FamilyCode(i, 5), s.bit_s, s.omega_rad_per_s(), bits * bit_rad, 0.56 * s.bit_s);
      EXPECT_NEAR(e.var_b_rad2, p.var_b_rad2, kPhaseAverageTolerance * e.var_b_rad2) << "C" << i << " " << bits;
      EXPECT_NEAR(e.mean_f_rad, p.mean_f_rad, kPhaseAverageTolerance * std::abs(e.mean_f_rad)) << "C" << i << " " << bits;
      // the mean error of Phi_b vanishes (what CodeVarianceTable relies on).
      EXPECT_NEAR(e.mean_b_rad / bit_rad, 0.0, kTolerance) << "C" << i << " " << bits;
    }
  }
}

TEST(Statistics, CodeVarianceTableInterpolatesAndRepeats) {
  // linear interpolation on 1/64 bit, relative to the largest value: 6e-3 at worst, on the
  // cusps where a clipped burst crosses the visible minimum (the natural noise smooths them).
  constexpr double kTableTolerance = 7e-3;
  const Code c2 = FamilyCode(2, 5);
  const CodeVarianceTable table(c2, 0.56);
  double largest = 0.0;
  for (double bits = 0.0; bits < 36.0; bits += 0.1) largest = std::max(largest, table.Variance_bits2(bits));
  for (double bits = 0.013; bits < 40.0; bits += 0.00731)
    EXPECT_NEAR(table.Variance_bits2(bits), ExactPhaseAveragedMoments(c2, 1.0, 1.0, bits, 0.56).var_b_rad2,
                kTableTolerance * largest) << bits;
  // from two code lengths (24 bits) on, the variance repeats every code length.
  for (double bits : {24.3, 29.9, 35.5})
    EXPECT_NEAR(ExactPhaseAveragedMoments(c2, 1.0, 1.0, bits, 0.56).var_b_rad2,
                ExactPhaseAveragedMoments(c2, 1.0, 1.0, bits + 36.0, 0.56).var_b_rad2, 1e-12) << bits;
  EXPECT_NEAR(table.Variance_bits2(59.41), ExactPhaseAveragedMoments(c2, 1.0, 1.0, 59.41, 0.56).var_b_rad2,
              kTableTolerance * largest);
}

TEST(Statistics, ExactModelAveragesOverTheNoisyWindow) {
  // the reference: 801 normal nodes every sigma / 100 on the exact phase average.
  constexpr double kQuadratureTolerance = 1e-3;
  SceneDef scene = DefaultScene();
  scene.positioning.bearing_variance = BearingVarianceModel::kExact;
  const SensorDef& s = scene.sensor;
  for (double w_deg : {3.3, 5.72, 6.56, 8.37}) {
    const double w = DegToRad(w_deg);
    const double sigma = std::hypot(RiseSigma_rad(s, w), FallSigma_rad(s, w));
    double sum = 0.0, weights = 0.0;
    for (int k = -400; k <= 400; ++k) {
      const double u = k / 100.0, g = std::exp(-0.5 * u * u);
      sum += g * ExactPhaseAveragedMoments(scene.beacons[1].code, s.bit_s, s.omega_rad_per_s(), w + u * sigma,
                                           s.receiver.min_burst_fraction * s.bit_s).var_b_rad2;
      weights += g;
    }
    const double code = CodeVarianceB_rad2(s, scene.beacons[1].code, w);
    EXPECT_NEAR(code, sum / weights, kQuadratureTolerance * code) << w_deg;
    const double distance = DistanceForWindow_m(s, scene.beacons[1].power_w, w);
    EXPECT_NEAR(BearingVariance_rad2(scene, 1, distance), code + NaturalVarianceB_rad2(s, w), 1e-6 * code) << w_deg;
  }
}

TEST(Statistics, BoundHoldsOnlyWithoutTheAndHypothesis) {
  // eq. 22 bounds the code variance when every burst is seen; with the AND hypothesis a
  // clipped burst is lost and an edge errs by up to 1.56 bits: the bound no longer holds.
  SensorDef s;
  s.receiver.natural_noise = false;
  double largest_ratio = 0.0;
  for (int i = 1; i <= 5; ++i) {
    const double bound = ComputeCodeTheory(FamilyCode(i, 5), s.bit_s, s.omega_rad_per_s()).var_b_max_rad2;
    for (double w_deg = 2.0; w_deg < 15.0; w_deg += 0.0137) {
      s.receiver.and_hypothesis = false;
      EXPECT_LE(CodeVarianceB_rad2(s, FamilyCode(i, 5), DegToRad(w_deg)), bound * (1.0 + 1e-3)) << i << " " << w_deg;
      s.receiver.and_hypothesis = true;
      largest_ratio = std::max(largest_ratio, CodeVarianceB_rad2(s, FamilyCode(i, 5), DegToRad(w_deg)) / bound);
    }
  }
  EXPECT_GT(largest_ratio, 3.5);  // 3.8: var of 1.30e-3 deg^2 against 3.43e-4
}

TEST(Statistics, NaturalNoiseScalesWithTheWindow) {
  SensorDef s;
  const double ref = s.noise.reference_window_rad;
  const double e = s.noise.window_exponent;
  EXPECT_NEAR(FallSigma_rad(s, 2.0 * ref), s.noise.fall_sigma_rad * std::pow(0.5, e), kTolerance);
  EXPECT_NEAR(RiseSigma_rad(s, 3.0 * ref), s.noise.rise_sigma_rad * std::pow(1.0 / 3.0, e), kTolerance);
  const double w = 4.0 * ref;
  EXPECT_NEAR(NaturalVarianceB_rad2(s, w),
              (std::pow(RiseSigma_rad(s, w), 2) + std::pow(FallSigma_rad(s, w), 2)) / 4.0, kTolerance);
  s.receiver.natural_noise = false;
  s.receiver.agc = false;
  EXPECT_EQ(RiseSigma_rad(s, ref), 0.0);
  EXPECT_EQ(RiseDelay_s(s, ref), 0.0);
}

// below the saturation window the AGC is at full gain: sigma and delay stay at their value
// there however small the window (docs/model.md "A physical range limit").
TEST(Statistics, NoiseAndDelayAreBoundedAsTheWindowVanishes) {
  SensorDef s;
  const double sat = s.noise.saturation_window_rad;
  const double at_sat = s.noise.rise_sigma_rad * std::pow(s.noise.reference_window_rad / sat, s.noise.window_exponent);
  const double delay_at_sat =
      s.agc.rise_delay_s * std::pow(s.agc.reference_window_rad / s.agc.saturation_window_rad, s.agc.window_exponent);
  for (double w : {sat, 0.5 * sat, 1e-3 * sat, 0.0}) {
    EXPECT_NEAR(RiseSigma_rad(s, w), at_sat, kTolerance) << w;
    EXPECT_NEAR(RiseDelay_s(s, w), delay_at_sat, 1e-15) << w;
    EXPECT_NEAR(FallDelay_s(s, w), delay_at_sat, 1e-15) << w;
  }
  // the bias of Phi_b the delays make, omega (d_r + d_f) / 2, stays under 1 deg at any window.
  EXPECT_LT(RadToDeg(s.omega_rad_per_s() * delay_at_sat), 1.0);
  s.noise.saturation_window_rad = s.agc.saturation_window_rad = 0.0;
  EXPECT_GT(RiseDelay_s(s, 1e-3 * sat), 100.0 * delay_at_sat);
}

TEST(Statistics, RunningStatsIsWelford) {
  RunningStats r;
  EXPECT_EQ(r.variance(), 0.0);
  for (double x : {3.0, 4.0, 5.0}) r.Add(x);  // mean 4, sample variance 1, population 2/3
  EXPECT_NEAR(r.mean, 4.0, kTolerance);
  EXPECT_NEAR(r.variance(), 1.0, kTolerance);
  EXPECT_NEAR(r.population_variance(), 2.0 / 3.0, kTolerance);
}

}  // namespace
}  // namespace beams
