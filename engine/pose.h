// A scene's positions (paper sections I-B, V-B): the bearing observations a scene predicts
// from a pose, those of a simulated turn, and the pose of a turn as a robot computes it with
// the onboard least squares (engine/onboard/least_squares.h). The per-bearing variance
// comes from the code (the bound p0 phi0^2 / 6 of eq. 22 or the exact phase average under
// the receiver, positioning.bearing_variance) plus the natural noise (engine/statistics.h
// BearingVariance_rad2), or from the scene.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "engine/onboard/least_squares.h"
#include "engine/scene.h"
#include "engine/simulate.h"

namespace beams {

// the bearing observations a scene predicts from `pose`: every beacon in range whose window
// does not merge with another's, exact bearings, variance from ObservationVariance_rad2.
std::vector<BearingObservation> PredictedObservations(const SceneDef& scene, const Pose2& pose);

// the variance model of one bearing: BearingVariance_rad2 or the scene's override.
double ObservationVariance_rad2(const SceneDef& scene, int beacon, double distance_m);

// the accepted detections of one simulated turn (engine/simulate.h) as observations: the
// beacon is the decoded id (a mis-decoded or ghost window is kept: rejection is the
// estimator's job), the variance is the model's at `distance_m` from every beacon.
std::vector<BearingObservation> TurnObservations(const SceneDef& scene, const TurnRecord& turn, double distance_m);

// the bias a bearing keeps after the scene's correction (positioning.bias_correction): 0 when
// the model's bias is subtracted, the model's bias when it is not, the calibration's own
// uncertainty at the window the beacon makes at that distance when it is calibrated; 0 when
// the scene gives one sigma for every bearing (positioning.bearing_sigma_deg: that sigma is
// the bearing's whole error, a hypothesis to compare placements with).
double RemainingBias_rad(const SceneDef& scene, int beacon, double distance_m);

// one accepted bearing as the pose uses it with positioning.bias_correction "calibration":
// Phi_b less the calibration's bias at the measured window Phi_w (what a robot can do). A
// window outside the calibration's is not corrected, and its whole bias, taken as the end
// knot's, stays. Other corrections leave Phi_b as it is (the model's needs a distance:
// LocateTurn). `remaining_bias_rad` is what is left: the fit's uncertainty when corrected.
struct CorrectedBearing {
  double bearing_rad = 0.0;
  double remaining_bias_rad = 0.0;
  CorrectionStatus status = CorrectionStatus::kUnknownCode;  // of the calibration, when used
};
CorrectedBearing CorrectBearing(const SceneDef& scene, const Detection& detection);

// the bearing a simulated observation's pose uses (Observation::phi_c_rad): calibrated as
// CorrectBearing, less the model's bias at the true distance with "model", Phi_b with "none".
double PoseBearing_rad(const SceneDef& scene, const Observation& observation);

// the pose change that biases on the bearings make, to first order: (J^T W J)^-1 J^T W b,
// over the observations with `use` (all when empty); (x m, y m, heading rad).
Eigen::Vector3d SystematicShift(const Pose2& pose, const std::vector<BearingObservation>& observations,
                                const std::vector<double>& bias_rad, const std::vector<bool>& use = {});

// adds the systematic term s s^T of a shift to the estimate's covariance, ellipse and heading
// sigma (a remaining bias is a fixed error, not noise: docs/positioning.md "Coverage").
void AddSystematic(const Eigen::Vector3d& shift, PoseEstimate* estimate);
// the same for biases of unknown sign, independent between bearings: the covariance of the
// shift, sum over the bearings of s_i s_i^T with s_i the shift of bias_rad[i] alone.
void AddSystematicSpread(const Pose2& pose, const std::vector<BearingObservation>& observations,
                         const std::vector<double>& bias_rad, const std::vector<bool>& use, PoseEstimate* estimate);

// the pose of one turn as a robot would compute it: a first fit with the variances at the
// table's half diagonal, then a second with the variances at the distances from that fit and
// the bearings corrected by the model's bias there, or by the calibration's at the measured
// windows from the start (positioning.bias_correction); the bias left enters the covariance
// as a systematic term.
PoseEstimate LocateTurn(const SceneDef& scene, const TurnRecord& turn, const PoseOptions& options = {});

// the pose options a scene asks for (its "positioning" section).
PoseOptions PoseOptionsFrom(const SceneDef& scene);

// a pose from bearings alone, as `beams triangulate` and the Python module's
// beams.triangulate give it: ToTal for 3 observations (engine/onboard/total.h, with its
// reliability), least squares for more (the variances as given).
struct BearingFix {
  bool ok = false;
  const char* method = "";    // "total" or "least_squares"
  const char* status = "";    // the method's status (ToString of TotalStatus or PoseStatus)
  std::string message;        // one line for humans
  Pose2 pose;                 // heading in [0, 2 pi); valid when ok
  double reliability = NAN;   // ToTal's 1/|D| in m^-2; NaN for least squares or no fix
};
BearingFix FixFromBearings(const std::vector<BearingObservation>& observations);

}  // namespace beams
