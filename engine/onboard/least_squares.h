// Pose from N >= 3 bearings (paper sections I-B, V-B): weighted least squares on
// (x, y, heading) by Levenberg-Marquardt, started from the best ToTal fix of all beacon
// triples (total.h) that reproject within their tolerance; a bearing that does not fit (a
// ghost or a mis-decoded beacon) is rejected by a consensus over the triples and a sigma
// gate, and named in the message. The covariance is the
// linearisation (J^T W J)^-1 with W = diag(1 / sigma_i^2), sigma_i the caller's model of each
// bearing (engine/pose.h gives the scene's). The error ellipse of the position block has
// k-sigma semi-axes k sqrt(lambda) along the eigenvectors.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry.h"
#include "total.h"

namespace beams {

// one accepted bearing: where its beacon is, what was measured, how noisy it is.
struct BearingObservation {
  Eigen::Vector2d beacon_m{0.0, 0.0};  // table frame
  double bearing_rad = 0.0;            // relative to the robot heading, CCW
  double variance_rad2 = 1e-6;         // var of the bearing (> 0)
  int beacon = -1;                     // the caller's beacon index, for reports
};

struct PoseOptions {
  int max_iterations = 50;            // Levenberg-Marquardt iterations
  double step_tolerance_m = 1e-13;    // stop when the step is below this (heading scaled by 1 m)
  bool reject_outliers = true;        // consensus over triples + sigma gate (needs N >= 4)
  double outlier_gate_sigma = 5.0;    // |residual| > gate * sigma: the bearing does not fit
  double ellipse_k_sigma = 1.0;       // semi-axes of the reported ellipse, in sigmas
  double singular_condition = 1e-12;  // smallest / largest eigenvalue of the normalised
                                      // information matrix under which the fix is degenerate
  TotalOptions total;                 // the triples' starts: a triple off its own fix is skipped

  bool Validate(std::string* why) const;
};

enum class PoseStatus {
  kOk,
  kTooFewBearings,     // fewer than 3 bearings (or fewer than 3 left after rejection)
  kInvalidInput,       // NaN or infinite values, variance <= 0
  kCoincidentBeacons,  // fewer than 3 distinct beacon spots
  kCollinear,          // robot on the line of collinear beacons: position not observable
  kSingular,           // robot on the circle through the beacons (information matrix singular)
  kNoConvergence,      // the iterations did not settle
  kInconsistent,       // no triple of bearings is of one pose (total.h: a half-turn error)
};
const char* ToString(PoseStatus status);

// the k-sigma ellipse of a 2-D position covariance (plain value, drawn by workbench/).
struct ErrorEllipse {
  Eigen::Vector2d centre_m{0.0, 0.0};
  double semi_major_m = 0.0;  // k sqrt(largest eigenvalue)
  double semi_minor_m = 0.0;  // k sqrt(smallest eigenvalue)
  double angle_rad = 0.0;     // major axis from the table's x axis, (-pi/2, pi/2]
  double k_sigma = 1.0;
};

struct PoseEstimate {
  PoseStatus status = PoseStatus::kOk;
  std::string message;                                // one line for humans
  Pose2 pose;                                         // heading in [0, 2 pi)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x m, y m, heading rad)
  ErrorEllipse ellipse;                               // position, options.ellipse_k_sigma
  double heading_sigma_rad = 0.0;
  std::vector<bool> inlier;                           // per observation, in input order
  int used = 0;                                       // bearings in the final fit
  int iterations = 0;
  double chi2 = 0.0;                                  // sum of (residual / sigma)^2, inliers
  bool ok() const { return status == PoseStatus::kOk; }
};

PoseEstimate EstimatePose(const std::vector<BearingObservation>& observations, const PoseOptions& options = {});

// the information matrix J^T W J of bearings from `pose` to the given beacons (x, y, heading).
Eigen::Matrix3d BearingInformation(const Pose2& pose, const std::vector<BearingObservation>& observations);

// the predicted covariance at a known pose: (J^T W J)^-1; false when singular.
bool PredictCovariance(const Pose2& pose, const std::vector<BearingObservation>& observations,
                       Eigen::Matrix3d* covariance, double singular_condition = 1e-12);

// the k-sigma ellipse of a 2x2 covariance.
ErrorEllipse EllipseFromCovariance(const Eigen::Matrix2d& covariance, const Eigen::Vector2d& centre_m, double k_sigma);

}  // namespace beams
