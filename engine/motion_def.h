// The scene's description of motion and of the table's optical nuisances (paper
// sections III and VII-F): robot trajectories (waypoints with speeds, or segments with
// linear and yaw rates), wheel odometry with noise and slip, shiny segments that mirror the
// beacons, ambient IR sources, and how `beams track` runs. Plain value structs with the
// defaults documented in docs/scene-format.md; held by SceneDef/RobotDef (engine/scene.h).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/onboard/ekf.h"
#include "engine/onboard/units.h"

namespace beams {

// one waypoint of a robot's path (engine/trajectory.h): the robot drives in a straight line
// to it at speed_mps. With a heading it turns while driving (the heading is interpolated
// along the leg, the shorter way); without one it first turns in place to face the leg.
struct WaypointDef {
  Eigen::Vector2d pos_m{0.0, 0.0};
  double speed_mps = 0.5;    // on the leg that ends here, > 0
  bool has_heading = false;  // heading_rad is the heading at arrival
  double heading_rad = 0.0;
  double wait_s = 0.0;       // standing still here before the next leg
};

// a piece of unicycle motion from where the previous one ended: constant forward speed
// (along the heading) and constant yaw rate, so the path is an arc.
struct SegmentDef {
  double duration_s = 1.0;
  double speed_mps = 0.0;
  double yaw_rate_rad_per_s = 0.0;
};

// a robot's motion from its start pose (RobotDef::pose): waypoints or segments, not both.
// Empty: the robot stands still. After its last piece the robot stands still.
struct TrajectoryDef {
  std::vector<WaypointDef> waypoints;
  std::vector<SegmentDef> segments;
  double turn_rate_rad_per_s = kPi;  // turning in place between legs
  bool empty() const { return waypoints.empty() && segments.empty(); }
};

// the robot's wheel odometry (engine/odometry.h): increments sampled at rate_hz from the
// true motion, with random walks (variance proportional to the distance travelled and the
// angle turned), systematic scale errors, and slips (unmeasured jumps) at random instants.
struct OdometryDef : OdometryNoise {  // the random walks (engine/onboard/ekf.h)
  double rate_hz = 100.0;
  double scale_error = 0.0;                    // distances read (1 + scale_error) long
  double yaw_scale_error = 0.0;                // rotations read (1 + yaw_scale_error) large
  double slip_rate_hz = 0.0;                   // slips per second while the robot moves
  double slip_distance_sigma_m = 0.01;         // per slip, along the heading
  double slip_yaw_sigma_rad = DegToRad(2.0);
};

// a shiny segment (e.g. a border, section III): a beacon on its front side (the robot's
// side) shows a ghost at its mirror image, with the same code and `reflectivity` of its power.
struct ReflectorDef {
  std::string name;
  Eigen::Vector2d a_m{0.0, 0.0};
  Eigen::Vector2d b_m{0.0, 0.0};
  double reflectivity = 0.3;  // (0, 1]
};

// an ambient IR source (section III): while it is in the turret's view (its window is
// computed as a beacon's of the same power) the receiver sees random bursts.
struct IrSourceDef {
  std::string name;
  Eigen::Vector2d pos_m{0.0, 0.0};
  double power_w = 0.1;
  double burst_rate_hz = 20000.0;  // Poisson arrivals while in view
  double burst_min_s = 10e-6;      // burst durations uniform in [min, max]
  double burst_max_s = 200e-6;
};

// how `beams track` runs a scene (engine/track.h) and its filter (engine/onboard/ekf.h).
// ekf.bearing_sigma_floor_rad is added in quadrature to every bearing's model sigma by all
// three methods: what the variance model lacks, chiefly the AGC bias that varies with the
// window (VII-F, 0.23 deg).
struct TrackingDef {
  double duration_s = 0.0;                          // 0: the longest trajectory
  double rotating_rad_per_s = DegToRad(30.0);       // "while it rotates"
  EkfOptions ekf;
};

}  // namespace beams
