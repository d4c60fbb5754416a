// One robot's measurement run: the sweep's edges go through the decoder, and each
// detection is matched to the beacon whose true window it overlaps, so every turn and
// beacon gets a status (docs/design.md data flow: Sweep -> Decoder -> Detection).
// Streams turn by turn: memory does not grow with the number of turns. A robot may stand at
// a given pose or follow its trajectory; windows of ghosts, of IR sources and a
// beacon's second pass in one turn (the robot turning with the turret) are kept apart.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "engine/onboard/decoder.h"
#include "engine/progress.h"
#include "engine/scene.h"
#include "engine/sweep.h"

namespace beams {

enum class ObservationStatus {
  kOk,        // accepted with the beacon's own code
  kRejected,  // a window was seen but the decoder rejected it
  kMissed,    // no window (out of range, occluded, or nothing the receiver could see)
  kWrong,     // accepted with another beacon's code (must never happen)
};
const char* ToString(ObservationStatus status);

struct Observation {
  int beacon = 0;
  ObservationStatus status = ObservationStatus::kMissed;
  bool in_range = false;
  WindowTruth truth;      // valid when in_range
  Detection detection;    // valid unless kMissed
  double phi_c_rad = 0;   // the bearing the pose uses: Phi_b corrected for its bias
                          // (positioning.bias_correction, engine/pose.h PoseBearing_rad)
  double error_rad = 0;   // phi_c - true bearing, wrapped to [-pi, pi), when detected
};

// why an observation is what it is, one line: the decoder's reason when seen, "no window
// seen" or "out of range" when missed, "accepted as <beacon>" when wrong.
std::string ObservationReason(const SceneDef& scene, const Observation& o);

struct TurnRecord {
  int turn = 0;
  int robot = 0;
  double start_s = 0.0;                   // scene time of the turn's zero-switch pass
  std::vector<Observation> observations;  // one per beacon, in beacon order (first pass)
  std::vector<Observation> extra;         // ghosts, interference, second passes (by time)
  std::vector<Detection> unmatched;       // windows that overlap no emitter (noise)
};

class RobotRun {
 public:
  RobotRun(const SceneDef& scene, int robot);

  // simulate one more turn at `pose`; turns that are complete come out in order. The
  // turn's final edges are appended to *edges when it is not null.
  void Step(const Pose2& pose, std::vector<TurnRecord>* done, std::vector<Edge>* edges = nullptr);
  // one more turn with the robot on its trajectory (RobotDef::trajectory).
  void Step(std::vector<TurnRecord>* done, std::vector<Edge>* edges = nullptr);
  // end of the run: every pending turn comes out.
  void Finish(std::vector<TurnRecord>* done, std::vector<Edge>* edges = nullptr);

  // a record that came out, handed back once used: its buffers serve a later turn.
  void Recycle(TurnRecord&& record) { spare_.push_back(std::move(record)); }

  const Sweep& sweep() const { return sweep_; }

 private:
  void Ingest(int turn, std::vector<TurnRecord>* done, std::vector<Edge>* edges);
  void Match(const Detection& d);
  void Release(int64_t horizon_tick, std::vector<TurnRecord>* done);

  const SceneDef& scene_;
  int robot_ = 0;
  Sweep sweep_;
  Decoder decoder_;
  std::deque<TurnRecord> pending_;
  std::vector<int64_t> pending_end_;  // last tick that may still matter, per pending turn
  std::vector<Edge> edges_;
  std::vector<WindowTruth> truths_;
  std::vector<Detection> detections_;
  // the windows of one pending turn a detection may overlap, by first tick (Match).
  struct Reach {
    int64_t lo = 0, hi = 0;  // the truth's ticks widened by its slack
    uint64_t order = 0;      // position in the scan order (turns, then observations, then extra)
    Observation* o = nullptr;
  };
  struct TurnReach {
    std::vector<Reach> by_lo;
    int64_t widest = 0;  // largest hi - lo
  };
  std::deque<TurnReach> reach_;  // one per pending turn
  uint64_t next_order_ = 0;
  std::vector<Reach> hits_;            // scratch of Match
  std::vector<Observation*> matches_;  // scratch of Match
  std::vector<TurnRecord> spare_;      // recycled records
};

// every robot of the scene at its pose for `turns` turns, all advancing turn by turn (the
// `beams simulate` and `beams locate` run): each turn's records come out through on_turn in
// turn order, robots in scene order, a turn once every robot has it; memory does not grow
// with the number of turns.
struct SceneRunHooks {
  int edge_robot = -1;                                      // >= 0: this robot's edges ...
  std::function<void(const std::vector<Edge>&)> on_edges;   // ... as they become final
  ProgressFn progress;  // after each turn (turns done, turns); false stops after that turn
};
// the number of turns run: `turns`, or fewer when progress stopped the run.
int64_t RunScene(const SceneDef& scene, int64_t turns, const std::function<void(const TurnRecord&)>& on_turn,
                 const SceneRunHooks& hooks = {});

}  // namespace beams
