// The bias calibration a robot carries (paper section VII-F: the bias of Phi_b comes from
// the AGC and should be cancelled): per code, the bias of Phi_b and its spread as functions of
// the measured window Phi_w, a proxy for the received power. The table is fitted from turns
// at known poses over the whole working range of windows (engine/calibrate.h, as Figure 18
// was measured); between knots a monotone piecewise cubic (PCHIP, Fritsch-Carlson) gives a
// smooth monotone bias. Outside the windows the fit saw it refuses: no extrapolation.
// docs/positioning.md "Calibration".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "code.h"

namespace beams {

// one knot of a code's table: the windows measured near it and what the bearing did there.
struct CalibrationKnot {
  double window_rad = 0.0;      // mean measured Phi_w of the knot's samples
  double bias_rad = 0.0;        // mean of Phi_b - phi_B
  double bias_sigma_rad = 0.0;  // standard error of that mean (the fit's own uncertainty)
  double sigma_rad = 0.0;       // standard deviation of Phi_b - phi_B (one bearing's noise)
  int64_t samples = 0;          // accepted bearings behind the knot
};

struct CodeCalibration {
  std::string code;                 // the code as people name it ("C3", "Ck", bits of a user code)
  std::vector<uint8_t> bits;        // its bits (matched in a loop: any rotation)
  double window_min_rad = 0.0;      // the measured windows seen: corrections refused outside
  double window_max_rad = 0.0;
  std::vector<CalibrationKnot> knots;  // increasing window, monotone bias

  bool Validate(std::string* why) const;
};

struct Calibration {
  std::string receiver;  // free text: the receiver it was measured with
  std::vector<CodeCalibration> codes;

  bool empty() const { return codes.empty(); }
  // the table of `code` (any rotation of its bits), or nullptr.
  const CodeCalibration* Find(const Code& code) const;
  bool Validate(std::string* why) const;
};

enum class CorrectionStatus {
  kOk,
  kOutOfRange,   // the window is outside the windows the fit saw: nothing is corrected
  kUnknownCode,  // no table for the code
};
const char* ToString(CorrectionStatus status);

struct BiasCorrectionResult {
  CorrectionStatus status = CorrectionStatus::kUnknownCode;
  double bias_rad = 0.0;        // subtract from Phi_b (0 unless ok)
  double bias_sigma_rad = 0.0;  // uncertainty of that bias (the bias left after correction)
  double sigma_rad = 0.0;       // the bearing's spread at this window
  double slope = 0.0;           // d bias / d window there (0 beyond the end knots)
  bool ok() const { return status == CorrectionStatus::kOk; }
};

// the table at a measured window: PCHIP between knots, the end knot's value between the
// last knot and the edge of the seen windows (its uncertainty grown by the end slope times
// the distance), refused outside.
BiasCorrectionResult Evaluate(const CodeCalibration& table, double window_rad);

// the correction of one bearing of `code` with measured window `window_rad`.
BiasCorrectionResult Correct(const Calibration& calibration, const Code& code, double window_rad);

// what a fit starts from: the bearings of one known pose (or one step of the protocol),
// summarised.
struct CalibrationPoint {
  double window_rad = 0.0;      // mean measured Phi_w
  double window_sd_rad = 0.0;   // spread of the measured Phi_w
  double bias_rad = 0.0;        // mean of Phi_b - phi_B
  double sigma_rad = 0.0;       // standard deviation of Phi_b - phi_B
  int64_t samples = 0;          // >= 2
};

// the monotone fit of one code: points sorted by window, the direction of monotony from the
// weighted slope, weighted isotonic regression (pool adjacent violators, weights 1 / se^2),
// one knot per pooled block; the seen windows are the points' range widened by three
// spreads of Phi_w at each end. Points with fewer than 2 samples are skipped.
CodeCalibration FitCodeCalibration(const std::string& name, const std::vector<uint8_t>& bits,
                                   std::vector<CalibrationPoint> points);

}  // namespace beams
