#include "engine/simulate.h"

#include <algorithm>
#include <deque>

#include "engine/onboard/units.h"
#include "engine/onboard_defs.h"
#include "engine/pose.h"

namespace beams {

const char* ToString(ObservationStatus status) {
  switch (status) {
    case ObservationStatus::kOk: return "ok";
    case ObservationStatus::kRejected: return "rejected";
    case ObservationStatus::kMissed: return "missed";
    case ObservationStatus::kWrong: return "wrong";
  }
  return "missed";
}

namespace {

// an observation as new, its detection's buffers kept.
void Reset(Observation* o) {
  o->status = ObservationStatus::kMissed;
  o->in_range = false;
  o->truth = WindowTruth{};
  o->phi_c_rad = o->error_rad = 0.0;
  Detection& d = o->detection;
  d.tick_r = d.tick_f = 0;
  d.phi_r_rad = d.phi_f_rad = d.phi_b_rad = d.phi_w_rad = 0.0;
  d.id = -1;
  d.status = DetectionStatus::kUnknown;
  d.bursts = d.bad_durations = 0;
  d.code_hits.clear();
  d.reason.clear();
}

}  // namespace

RobotRun::RobotRun(const SceneDef& scene, int robot)
    : scene_(scene), robot_(robot), sweep_(scene, robot), decoder_(MakeDecoderDef(scene)) {}

void RobotRun::Match(const Detection& d) {
  // every window the detection overlaps; a rejected window spoils them all, an accepted one
  // goes to one: a window of the decoded beacon if any (direct first), else the nearest.
  // (the windows in range and not occluded whose widened ticks overlap it, in scan order)
  hits_.clear();
  for (const TurnReach& turn : reach_) {
    const std::vector<Reach>& r = turn.by_lo;
    size_t k = static_cast<size_t>(
        std::upper_bound(r.begin(), r.end(), d.tick_f, [](int64_t t, const Reach& e) { return t < e.lo; }) - r.begin());
    while (k > 0 && r[k - 1].lo >= d.tick_r - turn.widest) {
      --k;
      if (r[k].hi >= d.tick_r) hits_.push_back(r[k]);
    }
  }
  std::sort(hits_.begin(), hits_.end(), [](const Reach& a, const Reach& b) { return a.order < b.order; });
  matches_.clear();
  for (const Reach& h : hits_) matches_.push_back(h.o);
  if (matches_.empty()) {
    if (!pending_.empty()) pending_.back().unmatched.push_back(d);
    return;
  }
  auto assign = [&](Observation& o) {
    // an emitter keeps its best window: an accepted one over a rejected one.
    if (o.status == ObservationStatus::kOk) return;
    if (o.status == ObservationStatus::kRejected && d.status != DetectionStatus::kAccepted) return;
    o.detection = d;
    if (d.status != DetectionStatus::kAccepted) o.status = ObservationStatus::kRejected;
    else o.status = d.id == o.beacon ? ObservationStatus::kOk : ObservationStatus::kWrong;
    o.phi_c_rad = PoseBearing_rad(scene_, o);
    o.error_rad = WrapPi(o.phi_c_rad - o.truth.bearing_rad);
  };
  if (d.status != DetectionStatus::kAccepted || matches_.size() == 1) {
    for (Observation* o : matches_) assign(*o);
    return;
  }
  const double centre = 0.5 * static_cast<double>(d.tick_r + d.tick_f);
  auto rank = [&](const Observation* o) {
    const double off = std::abs(0.5 * static_cast<double>(o->truth.tick_r + o->truth.tick_f) - centre);
    const int kind = o->beacon == d.id ? (o->truth.kind == WindowKind::kDirect ? 0 : 1) : 2;
    return std::pair{kind, off};
  };
  assign(**std::min_element(matches_.begin(), matches_.end(),
                            [&](const Observation* a, const Observation* b) { return rank(a) < rank(b); }));
}

void RobotRun::Release(int64_t horizon_tick, std::vector<TurnRecord>* done) {
  while (!pending_.empty() && pending_end_.front() < horizon_tick) {
    done->push_back(std::move(pending_.front()));
    pending_.pop_front();
    reach_.pop_front();
    pending_end_.erase(pending_end_.begin());
  }
}

void RobotRun::Step(const Pose2& pose, std::vector<TurnRecord>* done, std::vector<Edge>* edges) {
  const int turn = sweep_.turn();
  edges_.clear();
  truths_.clear();
  sweep_.Turn(pose, &edges_, &truths_);
  Ingest(turn, done, edges);
}

void RobotRun::Step(std::vector<TurnRecord>* done, std::vector<Edge>* edges) {
  const int turn = sweep_.turn();
  edges_.clear();
  truths_.clear();
  sweep_.Turn(&edges_, &truths_);
  Ingest(turn, done, edges);
}

void RobotRun::Ingest(int turn, std::vector<TurnRecord>* done, std::vector<Edge>* edges) {
  TurnRecord rec;
  if (!spare_.empty()) {
    rec = std::move(spare_.back());
    spare_.pop_back();
    for (Observation& o : rec.observations) Reset(&o);
    rec.extra.clear();
    rec.unmatched.clear();
  }
  rec.turn = turn;
  rec.robot = robot_;
  rec.start_s = sweep_.TurnStart_s(turn);
  rec.observations.resize(scene_.beacons.size());
  const double ticks_per_turn = scene_.sensor.steps_per_turn;
  int64_t end = static_cast<int64_t>((turn + 1) * ticks_per_turn);
  for (size_t b = 0; b < rec.observations.size(); ++b) rec.observations[b].beacon = static_cast<int>(b);
  for (const WindowTruth& t : truths_) {
    // a beacon's first direct pass goes to its slot, anything else to the extra list.
    Observation* o = nullptr;
    if (t.kind == WindowKind::kDirect && !rec.observations[static_cast<size_t>(t.beacon)].in_range) {
      o = &rec.observations[static_cast<size_t>(t.beacon)];
    } else {
      o = &rec.extra.emplace_back();
      o->beacon = t.beacon;
    }
    o->in_range = true;
    o->truth = t;
    end = std::max(end, t.tick_f + t.slack_ticks);
  }
  std::sort(rec.extra.begin(), rec.extra.end(),
            [](const Observation& a, const Observation& b) { return a.truth.time_s < b.truth.time_s; });
  pending_.push_back(std::move(rec));
  TurnReach& reach = reach_.emplace_back();
  auto add = [&](Observation& o) {
    const uint64_t order = next_order_++;
    const WindowTruth& t = o.truth;
    if (!o.in_range || t.occluded) return;
    reach.by_lo.push_back(Reach{t.tick_r - t.slack_ticks, t.tick_f + t.slack_ticks, order, &o});
    reach.widest = std::max(reach.widest, reach.by_lo.back().hi - reach.by_lo.back().lo);
  };
  for (Observation& o : pending_.back().observations) add(o);
  for (Observation& o : pending_.back().extra) add(o);
  std::sort(reach.by_lo.begin(), reach.by_lo.end(), [](const Reach& a, const Reach& b) { return a.lo < b.lo; });
  pending_end_.push_back(end + static_cast<int64_t>(decoder_.def().timeout_ticks) + 1);

  detections_.clear();
  for (const Edge& e : edges_) decoder_.Push(e, &detections_);
  decoder_.AdvanceTo(sweep_.horizon_tick(), &detections_);
  for (const Detection& d : detections_) Match(d);
  if (edges) edges->insert(edges->end(), edges_.begin(), edges_.end());
  Release(sweep_.horizon_tick() - static_cast<int64_t>(decoder_.def().timeout_ticks) - 1, done);
}

void RobotRun::Finish(std::vector<TurnRecord>* done, std::vector<Edge>* edges) {
  edges_.clear();
  sweep_.Flush(&edges_);
  detections_.clear();
  for (const Edge& e : edges_) decoder_.Push(e, &detections_);
  decoder_.Flush(&detections_);
  for (const Detection& d : detections_) Match(d);
  if (edges) edges->insert(edges->end(), edges_.begin(), edges_.end());
  Release(INT64_MAX, done);
}

std::string ObservationReason(const SceneDef& scene, const Observation& o) {
  if (o.status == ObservationStatus::kMissed) return o.in_range ? "no window seen" : "out of range";
  if (o.status == ObservationStatus::kWrong) return "accepted as " + scene.beacons[static_cast<size_t>(o.detection.id)].name;
  return o.detection.reason;
}

int64_t RunScene(const SceneDef& scene, int64_t turns, const std::function<void(const TurnRecord&)>& on_turn,
                 const SceneRunHooks& hooks) {
  const size_t robots = scene.robots.size();
  std::vector<RobotRun> runs;
  for (size_t r = 0; r < robots; ++r) runs.emplace_back(scene, static_cast<int>(r));
  std::vector<std::deque<TurnRecord>> ready(robots);
  std::vector<TurnRecord> done;
  std::vector<Edge> edges;
  int64_t run = turns;  // the turns that come out: all, or those before a stop
  auto collect = [&](size_t r) {
    for (TurnRecord& rec : done)
      if (rec.turn < run) ready[r].push_back(std::move(rec));
    done.clear();
    if (static_cast<int>(r) == hooks.edge_robot && hooks.on_edges) hooks.on_edges(edges);
    edges.clear();
  };
  auto drain = [&] {
    while (true) {
      for (const auto& q : ready)
        if (q.empty()) return;
      for (size_t r = 0; r < robots; ++r) {
        on_turn(ready[r].front());
        runs[r].Recycle(std::move(ready[r].front()));  // its buffers serve a later turn
        ready[r].pop_front();
      }
    }
  };
  auto edges_of = [&](size_t r) { return static_cast<int>(r) == hooks.edge_robot ? &edges : nullptr; };
  for (int64_t turn = 0; turn < turns; ++turn) {
    for (size_t r = 0; r < robots; ++r) {
      runs[r].Step(scene.robots[r].pose, &done, edges_of(r));
      collect(r);
    }
    drain();
    if (hooks.progress && !hooks.progress(turn + 1, turns) && turn + 1 < turns) {
      run = turn + 1;
      break;
    }
  }
  for (size_t r = 0; r < robots; ++r) {
    runs[r].Finish(&done, edges_of(r));
    collect(r);
  }
  drain();
  return run;
}

}  // namespace beams
