// Wheel odometry simulated from the true motion (paper section I-A: odometry is
// "very accurate for small offsets" but drifts "due to the integration step, uncertainty
// about the wheelbase, wheel slippage"). At rate_hz the true increment over one period, in
// the body frame at its start, is read with a random walk on the distance and on the angle
// (variances proportional to the distance driven and the angle turned), systematic scale
// errors, and slips: unmeasured jumps at Poisson instants while the robot moves. The
// readings are integrated from the (known) start pose into the dead-reckoned pose.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/scene.h"
#include "engine/trajectory.h"

namespace beams {

// one reading: the increment measured over one period, body frame at the period's start.
struct OdometrySample {
  double t_s = 0.0;            // end of the period
  double dx_m = 0.0;           // forward
  double dy_m = 0.0;           // to the left
  double dtheta_rad = 0.0;     // counter-clockwise
  bool slip = false;           // a slip happened in this period (not known to the robot)
};

class Odometry {
 public:
  // the readings of robot `robot` along `trajectory` over [0, duration_s]; seeded from
  // (scene seed, robot).
  Odometry(const SceneDef& scene, int robot, const Trajectory& trajectory, double duration_s);

  // the dead-reckoned pose at t_s (interpolated within a period; heading unwrapped).
  Pose2 PoseAt(double t_s) const;
  // the dead-reckoned motion from t0_s to t1_s in the body frame at t0_s: (dx, dy, dtheta).
  Eigen::Vector3d Between(double t0_s, double t1_s) const;

  const std::vector<OdometrySample>& samples() const { return samples_; }
  int slips() const { return slips_; }
  double period_s() const { return period_s_; }

 private:
  std::vector<OdometrySample> samples_;
  std::vector<Pose2> integrated_;  // dead-reckoned pose at k * period (k = 0 .. samples)
  double period_s_ = 0.01;
  int slips_ = 0;
};

}  // namespace beams
