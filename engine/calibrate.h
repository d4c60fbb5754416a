// The bias calibration of a receiver (docs/positioning.md "Calibration"): per code, the
// bias of Phi_b and its spread against the measured window Phi_w (engine/onboard/
// calibration.h), fitted from turns at known poses. Simulated, the protocol is the one of
// Figure 18: the robot steps away from a beacon, one window step at a time, from the window
// at `near_m` until the decoder loses the beacon; each step is a study window (engine/
// study.h: the same sweep, receiver and decoder, stationary phases). The receiver's noise and
// AGC depend on the window only, so the steps are taken at 1 m with the power that gives each
// window. From captures, each capture is one pose with its true bearing. Also the JSON form
// of a calibration (a file or a scene's inline `sensor.calibration`).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/json_reader.h"
#include "engine/onboard/calibration.h"
#include "engine/onboard/decoder.h"
#include "engine/progress.h"
#include "engine/scene.h"

namespace beams {

struct CalibrateOptions {
  int turns = 1000;                                          // turns per window step
  uint64_t seed = 1;
  int threads = 2;
  double near_m = 0.1;                                       // the closest step (largest window)
  double window_step_rad = 0.1 * 3.14159265358979323846 / 180.0;  // window between steps
  double lost_share = 0.5;  // a step where fewer turns than this share decode the beacon ends the walk

  bool Validate(std::string* why) const;
};

// one code's table from the protocol: `power_w` is the beacon's LED power (it sets the
// window at near_m); steps stop at the first one with accepted < lost_share * turns.
// `stopped` is set when progress asked to stop (the table is then empty).
CodeCalibration CalibrateCode(const SensorDef& sensor, const Code& code, const std::string& label, double power_w,
                              const CalibrateOptions& options, const ProgressFn& progress = {}, bool* stopped = nullptr);

// one table per distinct code of the scene's beacons (the largest power of the beacons with
// that code); the scene's receiver named in `receiver`.
struct CalibrateResult {
  bool ok = false;
  std::string message;
  Calibration calibration;
  bool stopped = false;
};
CalibrateResult CalibrateScene(const SceneDef& scene, const CalibrateOptions& options, const ProgressFn& progress = {});

// the window steps of the protocol for a beacon of `power_w`: from the window at near_m down
// by window_step_rad while above 0.
std::vector<double> CalibrationWindows_rad(const SensorDef& sensor, double power_w, const CalibrateOptions& options);

// one capture at a known pose: the accepted detections within `tolerance_rad` of
// `true_bearing_rad` (robot frame), by decoded beacon.
struct CaptureSample {
  int beacon = -1;
  double true_bearing_rad = 0.0;
  std::vector<double> window_rad;  // measured Phi_w of each detection
  std::vector<double> error_rad;   // Phi_b - true bearing
};
// adds a detection to the sample of its capture when it is accepted and near the bearing.
void AddCaptureDetection(const Detection& d, double true_bearing_rad, double tolerance_rad, int beacons,
                         std::vector<CaptureSample>* samples);
// the tables from capture samples (one point per sample), codes from the scene's beacons.
Calibration CalibrateFromCaptures(const SceneDef& scene, const std::vector<CaptureSample>& samples);

// the receiver of a scene as one line (what a calibration was measured with).
std::string ReceiverSummary(const SensorDef& sensor);

// JSON: {"receiver": ..., "codes": [{"code", "bits", "window_min_deg", "window_max_deg",
// "knots": [{"window_deg", "bias_deg", "bias_sigma_deg", "sigma_deg", "samples"}]}]};
// throws JsonError naming the field.
Calibration ReadCalibration(JsonReader r);
std::string CalibrationToJson(const Calibration& calibration);

struct CalibrationLoadResult {
  bool ok = false;
  Calibration calibration;
  std::string message;  // "FILE: JSON.PATH: expected ..., found ..." when !ok
};
CalibrationLoadResult ParseCalibration(std::string_view json_text, std::string_view source);
CalibrationLoadResult LoadCalibration(const std::string& path);

}  // namespace beams
