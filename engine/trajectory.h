// A robot's motion in continuous time (paper section VII-F: "the robot motion has
// the effect of modifying the real turning speed of the sensor"). A trajectory is a list of
// closed-form pieces compiled from the scene's waypoints or segments (engine/motion_def.h):
// straight legs at constant world velocity with a linearly changing heading, turns in
// place, and unicycle arcs (constant forward speed and yaw rate). The sweep asks for the
// pose and its rates at any instant, so each beacon is seen at its own instant.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/motion_def.h"
#include "engine/onboard/geometry.h"

namespace beams {

// the robot's pose and its time derivatives at one instant.
struct MotionState {
  Pose2 pose;                                // heading unwrapped (continuous in time)
  Eigen::Vector2d velocity_mps{0.0, 0.0};    // table frame
  double yaw_rate_rad_per_s = 0.0;
};

// one piece, in closed form over [start_s, end_s).
struct MotionPiece {
  double start_s = 0.0;
  double end_s = 0.0;
  Pose2 start;                               // heading unwrapped
  bool unicycle = false;                     // velocity along the heading (an arc) ...
  double speed_mps = 0.0;                    // ... at this forward speed
  Eigen::Vector2d velocity_mps{0.0, 0.0};    // else this constant table-frame velocity
  double yaw_rate_rad_per_s = 0.0;

  bool still() const;                        // no translation and no rotation
  MotionState At(double t_s) const;          // t_s in [start_s, end_s]
};

class Trajectory {
 public:
  // standing at `pose` forever.
  explicit Trajectory(const Pose2& pose = Pose2{});
  // the motion from a start pose (`def` must be valid, see ValidateTrajectory).
  Trajectory(const Pose2& start, const TrajectoryDef& def);

  MotionState At(double t_s) const;
  Pose2 PoseAt(double t_s) const { return At(t_s).pose; }
  // when the last piece ends (0 for a robot that stands still).
  double duration_s() const { return pieces_.empty() ? 0.0 : pieces_.back().end_s; }
  // the robot neither moves nor turns during [t0_s, t1_s].
  bool StillDuring(double t0_s, double t1_s) const;
  // the largest yaw rate and speed of any piece (bounds for the sweep's solver).
  double max_yaw_rate_rad_per_s() const { return max_yaw_rate_; }
  double max_speed_mps() const { return max_speed_; }
  const std::vector<MotionPiece>& pieces() const { return pieces_; }

 private:
  void Add(MotionPiece piece);
  size_t PieceAt(double t_s) const;

  Pose2 start_;
  std::vector<MotionPiece> pieces_;
  double max_yaw_rate_ = 0.0;
  double max_speed_ = 0.0;
};

// limits that keep the sweep's crossing solver monotonic (turret 62.9 rad/s).
inline constexpr double kMaxSpeed_mps = 5.0;
inline constexpr double kMaxYawRate_rad_per_s = 12.566370614359172;  // 720 deg/s

// a trajectory description is usable: speeds, durations and rates in range; false and *why.
bool ValidateTrajectory(const TrajectoryDef& def, std::string* why);

}  // namespace beams
