// An extended Kalman filter on the pose (x, y, heading) that fuses wheel odometry with each
// bearing as it arrives (paper section II-B3: an EKF "can take advantage of one angle at a
// time"; section I-A: odometry and global positioning "are generally combined in a Kalman
// filter"). Prediction composes the odometry increment (geometry.h Compose) with its random
// walk covariance plus a floor for what the model lacks (scale errors, slips); the update
// is the bearing model of least_squares.h, atan2(beacon - position) - heading, with an
// innovation gate: a bearing whose normalised innovation exceeds gate_sigma is not used
// (a ghost at a mirrored bearing, a mis-decoded window).
#pragma once

#include <Eigen/Core>
#include <string>

#include "geometry.h"
#include "units.h"

namespace beams {

// what the filter knows of the wheel odometry: random walks whose variances grow with the
// distance driven and the angle turned (the simulation's OdometryDef adds scale errors and
// slips, which a filter cannot know).
struct OdometryNoise {
  double distance_sigma_m_per_sqrt_m = 0.003;  // 3 mm after 1 m
  double yaw_sigma_rad_per_sqrt_rad = 0.01;    // 0.57 deg per sqrt(rad) turned
  double yaw_sigma_rad_per_sqrt_m = 0.003;     // 0.17 deg per sqrt(m) driven
};

// the covariance of a body-frame increment (dx, dy, dtheta) under that model.
Eigen::Matrix3d IncrementCovariance(const OdometryNoise& noise, const Eigen::Vector3d& increment);

struct EkfOptions {
  double gate_sigma = 4.0;                      // |innovation| / sqrt(S) above this: gated
  double bearing_sigma_floor_rad = DegToRad(0.1);  // added in quadrature to every bearing sigma
  double initial_sigma_m = 0.01;                // start pose, 1 sigma
  double initial_heading_sigma_rad = DegToRad(1.0);
  int reset_after = 8;                          // consecutive gated bearings: re-localise
  double process_sigma_m_per_sqrt_s = 0.002;    // floor of the position random walk
  double process_sigma_rad_per_sqrt_s = DegToRad(0.2);  // floor of the heading random walk

  bool Validate(std::string* why) const;
};

enum class EkfUpdate {
  kAccepted,       // the bearing corrected the state
  kGated,          // its innovation was outside the gate: not used
  kUninitialised,  // no state yet
  kDegenerate,     // beacon on the robot, or a non-finite input: not used
};
const char* ToString(EkfUpdate update);

class PoseEkf {
 public:
  PoseEkf(const OdometryNoise& odometry, const EkfOptions& options);

  void Initialise(const Pose2& pose, const Eigen::Matrix3d& covariance);
  // move the state by a body-frame odometry increment (dx, dy, dtheta) taken over dt_s.
  void Predict(const Eigen::Vector3d& increment, double dt_s);
  // one bearing (robot frame, CCW) to a beacon at beacon_m with the model's variance;
  // *normalised gets |innovation| / sqrt(S) when not null.
  EkfUpdate Update(const Eigen::Vector2d& beacon_m, double bearing_rad, double variance_rad2,
                   double* normalised = nullptr);

  bool initialised() const { return initialised_; }
  Pose2 pose() const;
  const Eigen::Vector3d& state() const { return x_; }
  const Eigen::Matrix3d& covariance() const { return p_; }
  int consecutive_gated() const { return gated_run_; }
  const EkfOptions& options() const { return options_; }

 private:
  OdometryNoise odometry_;
  EkfOptions options_;
  bool initialised_ = false;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();  // heading unwrapped
  Eigen::Matrix3d p_ = Eigen::Matrix3d::Identity();
  int gated_run_ = 0;
};

}  // namespace beams
