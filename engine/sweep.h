// The sweep of one robot's turret, event-based (docs/design.md "The engine"; paper sections
// IV-B to IV-D, VI-A, VII-E). Per turn and beacon in range: the true window [phi_R, phi_F]
// from geometry and optics, moved by natural noise and AGC delays, ANDed with the beacon's
// OOK emission (its code repeated forever from a random phase, optional clock drift); all
// beacons are ORed on the one IR channel, the receiver drops bursts it cannot see (AND
// hypothesis) and gaps it cannot see, jitters edges, and the capture module quantises them
// to timer ticks. There is no time step: every edge time is computed exactly.
// Motion (section VII-F): the robot may follow its trajectory (engine/trajectory.h);
// each window's instants solve "the turret points at the emitter" for the pose at that very
// instant, so the robot's yaw rate changes the turret's speed relative to the world. Section
// III: other robots' footprints block lines of sight (the window is reported occluded), shiny
// segments show ghost beacons at mirrored bearings (same code, attenuated power), and ambient
// IR sources add random bursts while in view.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/onboard/decoder.h"
#include "engine/rng.h"
#include "engine/scene.h"
#include "engine/trajectory.h"

namespace beams {

// one beacon as seen from a pose: bearing in the robot frame, distance, half window.
struct BeaconView {
  int beacon = 0;
  double bearing_rad = 0.0;      // phi_B, counter-clockwise from the heading, [0, 2 pi)
  double distance_m = 0.0;
  double half_window_rad = 0.0;  // 0 when out of range
  bool in_range() const { return half_window_rad > 0.0; }
};

BeaconView ViewBeacon(const SceneDef& scene, int beacon, const Pose2& pose);
std::vector<BeaconView> ViewBeacons(const SceneDef& scene, const Pose2& pose);

// the decoder's separation timeout as a turret angle (separation_bits bit durations).
double SeparationAngle_rad(const SensorDef& sensor);

// how far two windows stay apart: the bearing gap minus both half windows minus the
// separation timeout. Below 0 the decoder sees one compound window: the codes collide
// (section IV-D, Figure 11).
inline double WindowMargin_rad(double bearing_gap_rad, double half_a_rad, double half_b_rad, double separation_rad) {
  return bearing_gap_rad - half_a_rad - half_b_rad - separation_rad;
}
inline bool WindowsMerge(double bearing_gap_rad, double half_a_rad, double half_b_rad, double separation_rad) {
  return WindowMargin_rad(bearing_gap_rad, half_a_rad, half_b_rad, separation_rad) < 0.0;
}

// two beacons in range from one pose (a < b, indices into the views) and their margin.
struct ViewPair {
  int a = 0;
  int b = 0;
  double margin_rad = 0.0;
  bool merge() const { return margin_rad < 0.0; }
};
// every pair of views in range, in (a, b) order.
std::vector<ViewPair> PairsInRange(const std::vector<BeaconView>& views, double separation_rad);

// what made a window.
enum class WindowKind {
  kDirect,        // a beacon in line of sight
  kGhost,         // a beacon's mirror image in a reflector (same code, wrong bearing)
  kInterference,  // an ambient IR source (random bursts)
};
const char* ToString(WindowKind kind);

// one emitter's passage through the field of view in one turn (ground truth).
struct WindowTruth {
  int turn = 0;
  int beacon = 0;               // the beacon (direct or ghost); -1 for interference
  double bearing_rad = 0.0;     // true phi_B at time_s (robot frame)
  double window_rad = 0.0;      // true phi_F - phi_R (table frame: the optics' window)
  double distance_m = 0.0;      // optical path length
  int64_t tick_r = 0;           // true window edges in timer ticks (no noise)
  int64_t tick_f = 0;
  int64_t slack_ticks = 0;      // how far noise, AGC and the timeout may move the edges
  WindowKind kind = WindowKind::kDirect;
  int source = -1;              // the reflector (ghost) or the IR source (interference)
  double time_s = 0.0;          // scene time at which the turret points at the emitter
  bool occluded = false;        // a robot's footprint blocks the light: no window at all
  int occluder = -1;            // that robot
};

// one burst of carrier at the receiver input, in seconds.
struct Interval {
  double start_s = 0.0;
  double end_s = 0.0;
};

class Sweep {
 public:
  // `robot` selects the robot's start offset and random streams; the pose is per turn.
  Sweep(const SceneDef& scene, int robot);

  // simulate the next turn at `pose`: appends the edges that are final (no later turn can
  // change them) and the truth of every beacon in range. Other robots stand on their
  // trajectories (their start poses when they have none).
  void Turn(const Pose2& pose, std::vector<Edge>* edges, std::vector<WindowTruth>* truths);
  // the next turn with the robot on its trajectory (RobotDef::trajectory), in continuous time.
  void Turn(std::vector<Edge>* edges, std::vector<WindowTruth>* truths);
  // the remaining edges (end of the run).
  void Flush(std::vector<Edge>* edges);

  int turn() const { return turn_; }
  // no edge appended later can have a tick before this one.
  int64_t horizon_tick() const { return horizon_tick_; }
  // ticks counted from the robot's first zero-switch pass.
  int64_t ToTick(double t_s) const;
  // the scene time at the centre of a (fractional) tick.
  double TickTime_s(double tick) const { return offset_s_ + (tick + 0.5) / scene_.sensor.timer_hz; }
  // the scene time at which turn `turn` starts (the turret at its zero switch).
  double TurnStart_s(int turn) const { return offset_s_ + turn * scene_.sensor.turn_s(); }
  // every robot's motion (occluders, and this robot's own for Turn without a pose).
  const std::vector<Trajectory>& trajectories() const { return trajectories_; }

 private:
  // a light source the turret can see: a beacon, a beacon's mirror image, an IR source.
  struct Emitter {
    Eigen::Vector2d pos_m{0.0, 0.0};  // where the light seems to come from
    double power_w = 0.0;             // attenuated by the reflectivity for a ghost
    int beacon = -1;                  // whose code it emits; -1: random bursts
    WindowKind kind = WindowKind::kDirect;
    int source = -1;                  // reflector or IR source index
  };
  // one crossing of an emitter: nominal edges and centre (s), rates (rad/s), what is seen.
  struct Crossing {
    double rise_s = 0.0, centre_s = 0.0, fall_s = 0.0;
    double rise_rate = 0.0, fall_rate = 0.0;  // turret speed relative to the emitter
    double bearing_rad = 0.0, half_window_rad = 0.0, distance_m = 0.0;
    Eigen::Vector2d robot_m{0.0, 0.0};  // the robot at the centre instant
  };

  void TurnOf(const Trajectory& own, std::vector<Edge>* edges, std::vector<WindowTruth>* truths);
  // the crossings of one emitter during the turn starting at t0: one when the robot is
  // still (closed form), zero to two when it turns (Newton on the crossing equation).
  int Crossings(const Trajectory& own, bool still, const Emitter& e, double t0, Crossing out[2]);
  // the light path of an emitter seen from `robot_m` is open; *blocker is the robot in the way.
  bool Visible(const Emitter& e, const Eigen::Vector2d& robot_m, double t_s, int* blocker) const;
  void EmitWindow(const Emitter& e, const Crossing& c, Rng* rng, double* widest_half_s,
                  std::vector<WindowTruth>* truths);
  void EmitBursts(int beacon, double start_s, double end_s);
  void EmitRandomBursts(const IrSourceDef& source, double start_s, double end_s, Rng* rng);
  void Finalise(std::vector<Interval>* runs, Rng* rng, std::vector<Edge>* edges) const;

  // the noise and AGC model of one emitter's last window (EmitWindow).
  struct WindowModel {
    double window_rad = -1.0;
    double rise_sigma_rad = 0.0, fall_sigma_rad = 0.0, rise_delay_s = 0.0, fall_delay_s = 0.0;
  };

  // an emitter seen from the pose of the last still turn (Crossings).
  struct StillView {
    bool valid = false;
    Pose2 pose;
    double distance_m = 0.0, half_window_rad = 0.0, bearing_rad = 0.0;
    double centre_after_s = 0.0;  // the window's centre after the turn's start
  };

  const SceneDef& scene_;
  int robot_ = 0;
  int turn_ = 0;
  double offset_s_ = 0.0;  // robot's turn 0 starts at this global time
  std::vector<double> phase_s_;
  std::vector<double> bit_s_;
  std::vector<std::vector<int>> run_left_;  // per beacon and code bit: bits left in its run
  std::vector<Interval> pending_;
  std::vector<Interval> runs_;
  int64_t horizon_tick_ = INT64_MIN;
  std::vector<Emitter> emitters_;        // beacons, then ghosts, then IR sources
  std::vector<Trajectory> trajectories_;  // one per scene robot
  std::vector<WindowModel> window_models_;  // one per emitter
  std::vector<StillView> still_views_;      // one per emitter
};

}  // namespace beams
