// Positioning while moving (paper section VII-F: "the rotation is responsible for
// the most part of the error", and correcting the angles for the motion "is the task of the
// positioning algorithm"). Every robot of a scene follows its trajectory; its sweep, decoder
// (engine/simulate.h) and odometry (engine/odometry.h) run over the match, and three
// methods estimate its pose once per turn, at the turn's middle instant:
//   raw          the turn's bearings triangulated as if taken at one instant (engine/pose.h),
//                one window per beacon when an ID repeats (a ghost carries its beacon's
//                code): the assignment whose fit has clearly the least residual, else none;
//   compensated  each bearing re-referenced to that instant with the odometry's relative
//                motion (heading change added, beacon moved by the translation), then the
//                same least squares with outlier rejection;
//   ekf          engine/ekf.h, odometry prediction and one bearing update at a time, gated.
// Errors are against the trajectory's truth; RMS per method over the run and over the
// turns where the robot rotates. Ghost and interference windows are counted as such.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/onboard/ekf.h"
#include "engine/pose.h"
#include "engine/progress.h"
#include "engine/scene.h"

namespace beams {

enum class TrackMethod { kRaw = 0, kCompensated, kEkf };
inline constexpr int kTrackMethods = 3;
const char* ToString(TrackMethod method);

struct TrackOptions {
  int robot = -1;           // -1: every robot of the scene
  double duration_s = 0.0;  // 0: the scene's tracking.duration_s, else the longest trajectory
  bool keep_turns = true;   // keep the per-turn estimates (false: summaries only)
  int threads = 0;          // robots tracked at once (0: every hardware thread); the same numbers on any

  bool Validate(std::string* why) const;
};

// one accepted bearing of a turn, as the robot has it, and what it really was.
struct TrackBearing {
  int beacon = -1;           // the decoded id
  double time_s = 0.0;       // when Phi_b was measured (scene time)
  double bearing_rad = 0.0;  // Phi_b, robot frame at time_s
  WindowKind kind = WindowKind::kDirect;  // truth: direct, ghost or interference
  bool matched = true;       // false: a window no emitter explains (noise)
  std::array<bool, kTrackMethods> used{};  // in the pose of that method
};

struct MethodEstimate {
  bool ok = false;
  std::string status;            // "ok", a pose status, or why there is no estimate
                                 // ("ambiguous": raw found two assignments fitting alike)
  Pose2 pose;
  double position_error_m = 0.0;
  double heading_error_rad = 0.0;  // wrapped to [-pi, pi)
};

struct TrackTurn {
  int robot = 0;
  int turn = 0;
  double time_s = 0.0;               // the instant every method estimates
  Pose2 truth;
  double yaw_rate_rad_per_s = 0.0;   // true, at time_s
  double speed_mps = 0.0;
  int beacons_seen = 0;              // distinct beacons with an accepted direct window
  int occluded = 0;                  // beacon windows blocked by a robot
  int missed = 0;                    // beacons in range with no accepted window
  int ghost_windows = 0;             // ghost windows in view
  int ghosts_accepted = 0;           // ... decoded as their beacon (at the wrong bearing)
  int interference_windows = 0;
  int interference_accepted = 0;     // decoded as some beacon (must not happen)
  std::vector<TrackBearing> bearings;
  std::array<MethodEstimate, kTrackMethods> methods;
};

struct MethodSummary {
  int estimates = 0;
  int failures = 0;
  double rms_position_m = 0.0;
  double rms_heading_rad = 0.0;
  double max_position_m = 0.0;
  int rotating_estimates = 0;          // turns with |yaw rate| >= tracking.rotating
  double rms_position_rotating_m = 0.0;
  double rms_heading_rotating_rad = 0.0;
  int ghosts_used = 0;                 // ghost bearings in a pose of this method
  int ghosts_used_four_visible = 0;    // ... in turns with >= 4 beacons seen
};

struct TrackSummary {
  int robot = -1;                      // -1: every robot together
  int turns = 0;
  int windows = 0;                     // direct beacon windows in view or occluded
  int occluded = 0;
  int missed = 0;
  int ghost_windows = 0;
  int ghosts_accepted = 0;
  int interference_windows = 0;
  int interference_accepted = 0;
  int slips = 0;                       // odometry slips
  std::array<MethodSummary, kTrackMethods> methods;
};

struct TrackResult {
  bool ok = false;
  std::string message;
  double duration_s = 0.0;
  int turns_per_robot = 0;
  std::vector<TrackTurn> turns;        // robot-major, then turn order (keep_turns)
  std::vector<TrackSummary> robots;    // one per tracked robot
  TrackSummary all;                    // every tracked robot together
  bool stopped = false;                // the progress callback asked to stop: summaries cover the turns run
};

// what one run may hold (engine/scene.h limits), refused up front with a message: the odometry
// readings of the tracked robots (duration x rate_hz each, ~64 bytes a reading, kept for
// the re-referencing), and the per-turn records kept for the output (~2.6 kB a robot-turn
// with its JSON; keep_turns = false keeps none).
inline constexpr double kMaxOdometryReadings = 1e7;
inline constexpr double kMaxKeptTrackTurns = 2e5;

// `progress` (engine/progress.h) counts robot-turns; when it returns false the run stops
// there and the summaries cover the turns run so far (of the robots started by then: the
// robots are independent and tracked on `threads` at once, each its own numbers).
TrackResult Track(const SceneDef& scene, const TrackOptions& options = {}, const ProgressFn& progress = {});

// the instant a turn's estimates refer to: the middle of the turn.
inline double TrackInstant_s(double turn_start_s, const SensorDef& sensor) { return turn_start_s + 0.5 * sensor.turn_s(); }

}  // namespace beams
