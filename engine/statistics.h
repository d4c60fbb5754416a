// Closed forms of the code statistics (paper section VI, eqs. 10-24) for any code whose OFF
// runs share one duration, their exact phase averages at a window, and the per-bearing
// variance model used by positioning: the code's bound p0 phi0^2 / 6 (eq. 22) or its exact
// variance under the receiver (AND hypothesis, VII-E), plus the natural noise of the window
// edges.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/onboard/code.h"
#include "engine/scene.h"

namespace beams {

// running mean and variance (Welford): constant memory, one pass.
struct RunningStats {
  int64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;

  void Add(double x) {
    ++count;
    const double d = x - mean;
    mean += d / static_cast<double>(count);
    m2 += d * (x - mean);
  }
  // unbiased sample variance; 0 below two samples.
  double variance() const { return count > 1 ? m2 / static_cast<double>(count - 1) : 0.0; }
  // variance of the samples as a whole population (exact averages over a grid).
  double population_variance() const { return count > 0 ? m2 / static_cast<double>(count) : 0.0; }
};

struct CodeTheory {
  bool valid = true;       // false when the OFF runs differ in length (outside the theory)
  std::string note;        // why not valid
  double p0 = 0.0;         // share of zeros (VI-B)
  double t0_s = 0.0;       // OFF duration T0
  double phi0_rad = 0.0;   // OFF angle omega T0 (eq. 8)
  double mean_r_offset_rad = 0.0;  // E{Phi_r} - phi_R = p0 phi0 / 2 (eq. 11)
  double var_r_rad2 = 0.0;         // p0 phi0^2/3 - p0^2 phi0^2/4 (eq. 12)
  double mean_f_offset_rad = 0.0;  // E{Phi_f} - phi_F = -p0 phi0 / 2 (eq. 14)
  double var_f_rad2 = 0.0;         // eq. 15, equal to var_r
  double mean_b_offset_rad = 0.0;  // E{Phi_b} - phi_B = 0 (eq. 16)
  double var_b_uncorrelated_rad2 = 0.0;  // var_r / 2 (eq. 18)
  double cov_rf_max_rad2 = 0.0;          // p0^2 phi0^2 / 4 (from eqs. 19-21)
  double var_b_max_rad2 = 0.0;           // p0 phi0^2 / 6 (eq. 22)
  double bias_w_rad = 0.0;               // E{Phi_w} - phi_W = -p0 phi0 (eq. 24)
};

CodeTheory ComputeCodeTheory(const Code& code, double bit_s, double omega_rad_per_s);

// the exact moments of the errors of Phi_r, Phi_f, Phi_b and Phi_w at one true window,
// averaged over the emission phase (uniform, stationary: section VI-C), for the receiver of
// section VI-A (output = code AND window) where bursts shorter than `min_burst_s` are not seen
// (the AND hypothesis of VII-E; 0 for the ideal receiver). No natural noise. The numerical
// reference for eqs. 11-24 at a given window: var_b oscillates with the window between the
// uncorrelated value and the bound p0 phi0^2 / 6. `samples_per_bit` phases per bit (midpoint).
struct WindowMoments {
  double seen_fraction = 0.0;  // share of phases with at least one visible burst
  double mean_r_rad = 0.0;     // E{Phi_r} - phi_R
  double var_r_rad2 = 0.0;
  double mean_f_rad = 0.0;     // E{Phi_f} - phi_F
  double var_f_rad2 = 0.0;
  double mean_b_rad = 0.0;     // E{Phi_b} - phi_B
  double var_b_rad2 = 0.0;
  double mean_w_rad = 0.0;     // E{Phi_w} - phi_W
  double var_w_rad2 = 0.0;
};
WindowMoments PhaseAveragedMoments(const Code& code, double bit_s, double omega_rad_per_s, double window_rad,
                                   double min_burst_s = 0.0, int samples_per_bit = 1000);
// the same moments without sampling: between the phases where a window edge crosses a bit
// boundary or clips a burst to exactly `min_burst_s`, every error is linear in the phase,
// so the average is a sum of closed-form integrals (about 4 pieces per code bit).
WindowMoments ExactPhaseAveragedMoments(const Code& code, double bit_s, double omega_rad_per_s, double window_rad,
                                        double min_burst_s = 0.0);

// natural noise: sigma of the rising and falling window edge at a true window (NoiseDef);
// 0 when the scene turns natural noise off.
double RiseSigma_rad(const SensorDef& sensor, double window_rad);
double FallSigma_rad(const SensorDef& sensor, double window_rad);

// AGC delays of the first and last edge at a window (AgcDef); 0 when off.
double RiseDelay_s(const SensorDef& sensor, double window_rad);
double FallDelay_s(const SensorDef& sensor, double window_rad);

// variance of Phi_b from natural noise alone: (sigma_r^2 + sigma_f^2) / 4.
double NaturalVarianceB_rad2(const SensorDef& sensor, double window_rad);

// var(Phi_b) of a code's errors against the window, in bit units (bits^2 against bits):
// exact phase averages (ExactPhaseAveragedMoments) on a grid, linearly interpolated. From
// two code lengths on, the first and the last visible burst no longer interact and the
// variance is periodic in the window (period: the code length), so the grid spans three.
// The mean error of Phi_b is 0 at every window (checked), so the variance is all it takes.
// Each grid point is computed on first use (a run sees a few windows of the grid) and kept;
// the same value whichever thread computes it first.
struct CodeVarianceTableOptions {
  double step_bits = 1.0 / 64.0;  // window grid, > 0
};

class CodeVarianceTable {
 public:
  CodeVarianceTable(const Code& code, double min_burst_bits, const CodeVarianceTableOptions& options = {});

  // the variance at any window >= 0 (0 below the shortest visible burst); thread safe.
  double Variance_bits2(double window_bits) const;

 private:
  double At(size_t k) const;  // grid point k, computed on first use

  Code code_;
  double min_burst_bits_ = 0.0;
  double step_bits_ = 0.0;
  double inverse_step_ = 0.0;  // 1 / step when exact (a power of two), else 0
  double length_bits_ = 0.0;
  size_t points_ = 0;  // k = 0 .. 3 lengths / step
  std::unique_ptr<std::atomic<double>[]> var_bits2_;  // at k * step; NaN until computed
};

// the table of a code under the sensor's receiver (AND hypothesis on: min_burst_fraction
// bits; gap merging does not move the outer edges of a window), built on first use and kept
// for the process; thread safe.
const CodeVarianceTable& SharedCodeVarianceTable(const Code& code, const SensorDef& sensor);

// the code part of var(Phi_b) under the sensor's receiver at a true window, the "exact"
// model: the table's variance averaged over the window the receiver sees, the true one
// moved apart by the AGC's delay difference and spread by the natural noise of the two
// edges (normal, variance sigma_r^2 + sigma_f^2).
double CodeVarianceB_rad2(const SensorDef& sensor, const Code& code, double window_rad);

// the variance of one bearing for positioning: the code part (scene.positioning.bearing_variance:
// the bound p0 phi0^2 / 6 of eq. 22, or CodeVarianceB_rad2; "auto" is the exact one unless
// the receiver is ideal) plus the natural noise at the window the beacon makes at
// `distance_m`. Infinite when out of range.
double BearingVariance_rad2(const SceneDef& scene, int beacon, double distance_m);

// the model's bias of Phi_b at a true window: both edges late by the AGC, omega (d_r + d_f)/2
// (section VII-F); the code and the noise add none (eq. 16, symmetric noise).
double BiasB_rad(const SensorDef& sensor, double window_rad);
// the bias of one bearing at the window its beacon makes at `distance_m`; 0 out of range.
double BearingBias_rad(const SceneDef& scene, int beacon, double distance_m);

}  // namespace beams
