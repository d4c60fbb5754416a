// The Monte Carlo study of the code statistics over angular windows (paper section VII-B to
// VII-F, Table II, Figures 14-18): for one code and one true window, a one-beacon scene at
// 1 m whose LED power gives that window (the paper varies the power at 1 m), N turns driven
// through the same Sweep and Decoder as `simulate`, and the streamed mean and variance of
// the errors of Phi_r, Phi_f, Phi_b and Phi_w of the accepted detections (Welford, memory
// constant in N). Windows run in parallel; each is seeded from (seed, code, window index),
// so the numbers do not depend on the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/onboard/code.h"
#include "engine/progress.h"
#include "engine/scene.h"
#include "engine/statistics.h"

namespace beams {

struct StudyOptions {
  int turns = 1000;           // turns per window (the paper takes 1000 measurements)
  uint64_t seed = 1;
  int threads = 2;            // worker threads over windows (>= 1)
  double distance_m = 1.0;    // beacon distance; the power sets the window (VII-B)
  // with the nominal clocks one turn is 249600/77 bits, so only 77 emission phases ever
  // occur at a window, and the window sits at one fixed place within a timer tick. true:
  // the beacon's clock is offset (StationaryDrift_ppm) so that its phase steps by a fixed
  // irrational fraction of the code period each turn, and the robot's heading steps by
  // another fraction of one tick (the two steps of the R2 sequence): a low-discrepancy
  // sampling of the stationary phase that section VI-C assumes, with the tick quantisation
  // zero-mean. false: nominal clock, fixed heading.
  bool stationary = true;
  // when set, each accepted Phi_b is also corrected by this calibration at its measured
  // window (WindowStudy::c); the table must outlive the study.
  const CodeCalibration* correction = nullptr;

  bool Validate(std::string* why) const;
};

// one window of the study: errors relative to the truth, in radians.
struct WindowStudy {
  double window_rad = 0.0;  // true window phi_W = phi_F - phi_R
  double power_w = 0.0;     // LED power that gives it at StudyOptions::distance_m
  int64_t turns = 0;
  int64_t accepted = 0;     // windows decoded as the beacon's code (the statistics' samples)
  int64_t rejected = 0;     // windows seen but rejected by the decoder
  RunningStats r;           // Phi_r - phi_R
  RunningStats f;           // Phi_f - phi_F
  RunningStats b;           // Phi_b - phi_B
  RunningStats w;           // Phi_w - phi_W
  RunningStats c;           // Phi_b - bias(Phi_w) - phi_B with StudyOptions::correction
  int64_t refused = 0;      // corrections refused (Phi_w outside the calibration's windows)
};

struct StudyResult {
  bool ok = false;
  std::string message;  // why not ok
  Code code;
  std::vector<WindowStudy> windows;  // in the order of the requested windows
  bool stopped = false;              // the progress callback asked to stop: some windows were not run
};

// the sensor of the ideal receiver of section VII-C: natural noise, edge jitter, AGC, AND
// hypothesis and gap merging all off (the code's OFF periods are the only error).
SensorDef IdealSensor(const SensorDef& sensor);

// the one-beacon scene of a study window: robot at the origin facing +x, the beacon at
// `distance_m` behind it (bearing pi, away from the turn boundary) with the power that
// gives `window_rad`.
SceneDef StudyScene(const SensorDef& sensor, const Code& code, double window_rad, double distance_m, uint64_t seed,
                    double drift_ppm = 0.0);

// the smallest beacon clock offset (ppm) that makes the emission phase at a fixed turret
// angle advance each turn by kPhaseStep (or 1 - kPhaseStep) of the code's primitive
// period; 0 for a constant code.
inline constexpr double kPhaseStep = 0.7548776662466927;    // 1 / plastic number (R2)
inline constexpr double kHeadingStep = 0.5698402909980532;  // 1 / plastic number^2 (R2)
double StationaryDrift_ppm(const SensorDef& sensor, const Code& code);

// the seed of window `index` of `code`'s study.
uint64_t StudyWindowSeed(uint64_t seed, const Code& code, int index);

// one window: `turns` turns through Sweep + Decoder.
WindowStudy RunStudyWindow(const SensorDef& sensor, const Code& code, double window_rad, int index,
                           const StudyOptions& options);

// every window, in parallel over options.threads; `progress` (optional, engine/progress.h)
// is called after each finished window; when it returns false the windows not started yet
// are skipped (result.stopped, their turns 0).
StudyResult RunStudy(const SensorDef& sensor, const Code& code, const std::vector<double>& windows_rad,
                     const StudyOptions& options, const ProgressFn& progress = {});

// `count` windows evenly spaced from the window of `min_power_w` to that of `max_power_w`
// at `distance_m` (the paper's protocol: 100 powers in 4-150 mW at 1 m, chosen for an
// approximately linear increase of the window, VII-B). Empty if a power is out of range.
std::vector<double> PaperWindows_rad(const SensorDef& sensor, int count, double distance_m = 1.0,
                                     double min_power_w = 4e-3, double max_power_w = 150e-3);

// `from`, `from + step`, ... up to `to` (inclusive within step / 1000).
std::vector<double> WindowRange_rad(double from_rad, double to_rad, double step_rad);

// the summary of Table II for one code: the mean bias of Phi_w over the windows and the
// largest variance of Phi_b; the range of the mean of Phi_b (the accuracy of VII-F).
struct StudySummary {
  double bias_w_rad = 0.0;
  double var_b_max_rad2 = 0.0;
  double var_b_max_window_rad = 0.0;  // where the largest variance was seen
  double bias_b_min_rad = 0.0;
  double bias_b_max_rad = 0.0;
  int64_t accepted = 0;
  int64_t turns = 0;
  double bias_b_range_rad() const { return bias_b_max_rad - bias_b_min_rad; }
  // the same for the corrected bearings (StudyOptions::correction), else 0.
  double corrected_min_rad = 0.0;
  double corrected_max_rad = 0.0;
  double var_c_max_rad2 = 0.0;
  int64_t refused = 0;
  double corrected_range_rad() const { return corrected_max_rad - corrected_min_rad; }
};
StudySummary Summarise(const StudyResult& result);

}  // namespace beams
