#include "engine/track.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>
#include <mutex>

#include "engine/odometry.h"
#include "engine/pose.h"
#include "engine/simulate.h"
#include "engine/thread_pool.h"
#include "engine/trajectory.h"
#include "engine/onboard/units.h"

namespace beams {

namespace {

// the filter re-localises with the compensated fix's covariance times this.
constexpr double kRelocaliseInflation = 4.0;
// a bearing this far from the prior's prediction is not the beacon (a ghost, a corrupted
// window); wide enough for a slip or a poor previous fix.
constexpr double kPriorGate_rad = 5.0 * kPi / 180.0;
// turns without a compensated fix before it re-localises without the prior (1 s).
constexpr int kLostTurns = 10;
// raw keeps the best assignment of windows to beacons when its normalised residual is below
// this fraction of the next best's (and the next best fails the outlier gate).
constexpr double kAssignmentRatio = 0.1;
// how far off the table an assignment's fit may fall and still compete (the robot is on
// the table; noise near a border may put a true fix a little outside).
constexpr double kOffTableMargin_m = 0.1;

// the variance of a bearing at a distance; a beacon out of range there gets its variance
// at the clamped minimum distance (it was seen, so it is in range somewhere near).
// the tracking floor (TrackingDef::bearing_sigma_floor_rad) is added for the least squares.
double Variance(const SceneDef& scene, int beacon, double distance_m) {
  const double v = ObservationVariance_rad2(scene, beacon, distance_m);
  return std::isfinite(v) ? v : ObservationVariance_rad2(scene, beacon, 0.0);
}

// Variance of the last few distances of each beacon, kept: a turn asks for the same ones
// several times (each assignment tried, the half diagonal without a guess), and the exact
// model's quadrature is the tracker's largest cost. The same numbers, computed once.
class VarianceMemo {
 public:
  explicit VarianceMemo(const SceneDef& scene) : scene_(scene), beacons_(scene.beacons.size()) {}

  double Variance(int beacon, double distance_m) {
    Kept& k = beacons_[static_cast<size_t>(beacon)];
    for (int i = 0; i < k.used; ++i)
      if (k.distance_m[static_cast<size_t>(i)] == distance_m) return k.variance_rad2[static_cast<size_t>(i)];
    const double v = beams::Variance(scene_, beacon, distance_m);
    k.distance_m[k.next] = distance_m;
    k.variance_rad2[k.next] = v;
    k.next = (k.next + 1) % kKept;
    k.used = std::min(k.used + 1, static_cast<int>(kKept));
    return v;
  }
  double FlooredVariance(int beacon, double distance_m) {
    const double floor = scene_.tracking.ekf.bearing_sigma_floor_rad;
    return Variance(beacon, distance_m) + floor * floor;
  }

 private:
  static constexpr size_t kKept = 8;
  struct Kept {
    std::array<double, kKept> distance_m{}, variance_rad2{};
    size_t next = 0;
    int used = 0;
  };
  const SceneDef& scene_;
  std::vector<Kept> beacons_;
};

// squared errors, accumulated.
struct ErrorSums {
  double position = 0.0, heading = 0.0;
  int n = 0;
  void Add(double p, double h) {
    position += p * p;
    heading += h * h;
    ++n;
  }
  double rms_position() const { return n > 0 ? std::sqrt(position / n) : 0.0; }
  double rms_heading() const { return n > 0 ? std::sqrt(heading / n) : 0.0; }
};

struct SummarySums {
  std::array<ErrorSums, kTrackMethods> all, rotating;
};

class RobotTracker {
 public:
  RobotTracker(const SceneDef& scene, int robot, double duration_s, int turns)
      : scene_(scene),
        robot_(robot),
        turns_(turns),
        trajectory_(scene.robots[static_cast<size_t>(robot)].pose, scene.robots[static_cast<size_t>(robot)].trajectory),
        run_(scene, robot),
        odometry_(scene, robot, trajectory_, duration_s + 3.0 * scene.sensor.turn_s()),
        ekf_(scene.robots[static_cast<size_t>(robot)].odometry, scene.tracking.ekf),
        options_(PoseOptionsFrom(scene)),
        consistency_(options_),
        variances_(scene) {
    consistency_.reject_outliers = false;
    // a EUROBOT robot starts at a known pose in its starting area.
    const EkfOptions& e = ekf_.options();
    const Eigen::Vector3d sigma(e.initial_sigma_m, e.initial_sigma_m, e.initial_heading_sigma_rad);
    ekf_.Initialise(trajectory_.PoseAt(0.0), sigma.cwiseAbs2().asDiagonal());
    compensated_.status = PoseStatus::kOk;
    compensated_.pose = trajectory_.PoseAt(0.0);
    compensated_.covariance = sigma.cwiseAbs2().asDiagonal();
    summary_.robot = robot;
    summary_.slips = odometry_.slips();
  }

  // false when `go` stopped the run (the turns stepped until then are all consumed).
  bool Run(std::vector<TrackTurn>* out, bool keep, const std::function<bool()>& go) {
    std::vector<TurnRecord> done;
    bool stopped = false;
    for (int k = 0; k < turns_ && !stopped; ++k) {
      stopped = !go();
      if (stopped) break;
      run_.Step(&done);
      for (const TurnRecord& rec : done) Consume(rec, out, keep);
      done.clear();
    }
    run_.Finish(&done);
    for (const TurnRecord& rec : done) Consume(rec, out, keep);
    return !stopped;
  }

  TrackSummary Summary() const {
    TrackSummary s = summary_;
    for (int m = 0; m < kTrackMethods; ++m) {
      MethodSummary& ms = s.methods[static_cast<size_t>(m)];
      ms.rms_position_m = sums_.all[static_cast<size_t>(m)].rms_position();
      ms.rms_heading_rad = sums_.all[static_cast<size_t>(m)].rms_heading();
      ms.rms_position_rotating_m = sums_.rotating[static_cast<size_t>(m)].rms_position();
      ms.rms_heading_rotating_rad = sums_.rotating[static_cast<size_t>(m)].rms_heading();
    }
    return s;
  }
  const SummarySums& sums() const { return sums_; }

 private:
  void Consume(const TurnRecord& rec, std::vector<TrackTurn>* out, bool keep) {
    TrackTurn t;
    t.robot = robot_;
    t.turn = rec.turn;
    t.time_s = TrackInstant_s(rec.start_s, scene_.sensor);
    const MotionState truth = trajectory_.At(t.time_s);
    t.truth = truth.pose;
    t.truth.heading_rad = WrapTwoPi(truth.pose.heading_rad);
    t.yaw_rate_rad_per_s = truth.yaw_rate_rad_per_s;
    t.speed_mps = truth.velocity_mps.norm();
    Collect(rec, &t);
    Raw(&t);
    Compensated(&t);
    Filter(&t);
    Account(t);
    if (keep) out->push_back(std::move(t));
  }

  // the accepted bearings of the turn in time order, and what the windows were.
  void Collect(const TurnRecord& rec, TrackTurn* t) {
    const Sweep& sweep = run_.sweep();
    auto add = [&](const Detection& d, WindowKind kind, bool matched) {
      if (d.status != DetectionStatus::kAccepted || d.id < 0 || d.id >= static_cast<int>(scene_.beacons.size())) return;
      TrackBearing b;
      b.beacon = d.id;
      b.time_s = sweep.TickTime_s(0.5 * (static_cast<double>(d.tick_r) + static_cast<double>(d.tick_f)));
      b.bearing_rad = CorrectBearing(scene_, d).bearing_rad;
      b.kind = kind;
      b.matched = matched;
      t->bearings.push_back(b);
    };
    std::vector<bool> seen(scene_.beacons.size(), false);
    auto visit = [&](const Observation& o) {
      if (!o.in_range) return;
      const bool accepted = o.status == ObservationStatus::kOk || o.status == ObservationStatus::kWrong;
      switch (o.truth.kind) {
        case WindowKind::kDirect:
          ++summary_.windows;
          if (o.truth.occluded) ++t->occluded;
          else if (!accepted) ++t->missed;
          if (o.status == ObservationStatus::kOk) seen[static_cast<size_t>(o.beacon)] = true;
          break;
        case WindowKind::kGhost:
          ++t->ghost_windows;
          t->ghosts_accepted += accepted;
          break;
        case WindowKind::kInterference:
          ++t->interference_windows;
          t->interference_accepted += accepted;
          break;
      }
      if (accepted) add(o.detection, o.truth.kind, true);
    };
    for (const Observation& o : rec.observations) visit(o);
    for (const Observation& o : rec.extra) visit(o);
    for (const Detection& d : rec.unmatched) add(d, WindowKind::kDirect, false);
    t->beacons_seen = static_cast<int>(std::count(seen.begin(), seen.end(), true));
    std::sort(t->bearings.begin(), t->bearings.end(),
              [](const TrackBearing& a, const TrackBearing& b) { return a.time_s < b.time_s; });
  }

  // least squares on the observations, variances at the distances from `guess` (or at the
  // table's half diagonal without one); the inliers are marked as used by `method`.
  // With `relative` (the odometry motion from the turn's instant to each bearing), each
  // variance also holds the odometry's heading uncertainty over that motion.
  PoseEstimate Solve(std::vector<BearingObservation>* obs, const Pose2* guess,
                     const std::vector<Eigen::Vector3d>* relative, const PoseOptions& options) const {
    const double nominal = 0.5 * std::hypot(scene_.table.width_m, scene_.table.height_m);
    const OdometryDef& odo = scene_.robots[static_cast<size_t>(robot_)].odometry;
    for (size_t i = 0; i < obs->size(); ++i) {
      BearingObservation& o = (*obs)[i];
      o.variance_rad2 = variances_.FlooredVariance(o.beacon, guess ? (o.beacon_m - guess->pos_m).norm() : nominal);
      if (relative) o.variance_rad2 += IncrementCovariance(odo, (*relative)[i])(2, 2);
    }
    return EstimatePose(*obs, options);
  }

  // With a prior pose (the odometry-aided methods): a bearing farther than kPriorGate_rad
  // from its predicted value is dropped, and a beacon decoded twice in one turn (its ghost,
  // or a second pass) keeps only the window nearest the prediction. Fewer than three
  // survivors: no fix (the caller may still accept a self-checking fix on every bearing).
  static std::vector<size_t> Associate(const std::vector<BearingObservation>& obs, const Pose2* prior) {
    std::vector<size_t> all(obs.size());
    for (size_t i = 0; i < obs.size(); ++i) all[i] = i;
    if (!prior) return all;
    std::vector<double> miss(obs.size());
    for (size_t i = 0; i < obs.size(); ++i) {
      const Eigen::Vector2d d = obs[i].beacon_m - prior->pos_m;
      miss[i] = std::abs(WrapPi(obs[i].bearing_rad - (std::atan2(d.y(), d.x()) - prior->heading_rad)));
    }
    std::vector<size_t> keep;
    for (size_t i = 0; i < obs.size(); ++i) {
      bool best = miss[i] <= kPriorGate_rad;
      for (size_t j = 0; j < obs.size() && best; ++j)
        if (j != i && obs[j].beacon == obs[i].beacon) best = miss[i] < miss[j] || (miss[i] == miss[j] && i < j);
      if (best) keep.push_back(i);
    }
    return keep;
  }

  // the least squares on the kept bearings; the inliers are marked used by `method`.
  PoseEstimate Fit(const std::vector<BearingObservation>& obs, const std::vector<size_t>& keep, const Pose2* guess,
                   const std::vector<Eigen::Vector3d>* relative, const PoseOptions& options, TrackMethod method,
                   TrackTurn* t) const {
    std::vector<BearingObservation> kept;
    std::vector<Eigen::Vector3d> rel;
    for (size_t i : keep) {
      kept.push_back(obs[i]);
      if (relative) rel.push_back((*relative)[i]);
    }
    const PoseEstimate e = Solve(&kept, guess, relative ? &rel : nullptr, options);
    for (TrackBearing& b : t->bearings) b.used[static_cast<size_t>(method)] = false;
    if (e.ok())
      for (size_t k = 0; k < keep.size(); ++k) t->bearings[keep[k]].used[static_cast<size_t>(method)] = e.inlier[k];
    return e;
  }

  // distinct beacons among the bearings a method used.
  int DistinctUsed(const TrackTurn& t, TrackMethod method) const {
    std::vector<bool> seen(scene_.beacons.size(), false);
    for (const TrackBearing& b : t.bearings)
      if (b.used[static_cast<size_t>(method)]) seen[static_cast<size_t>(b.beacon)] = true;
    return static_cast<int>(std::count(seen.begin(), seen.end(), true));
  }

  void Record(const PoseEstimate& e, TrackMethod method, TrackTurn* t) {
    MethodEstimate& m = t->methods[static_cast<size_t>(method)];
    m.ok = e.ok();
    m.status = e.ok() ? "ok" : ToString(e.status);
    if (e.ok()) m.pose = e.pose;
  }

  std::vector<BearingObservation> Observations(const TrackTurn& t) const {
    std::vector<BearingObservation> obs;
    obs.reserve(t.bearings.size());
    for (const TrackBearing& b : t.bearings) {
      BearingObservation o;
      o.beacon = b.beacon;
      o.beacon_m = scene_.beacons[static_cast<size_t>(b.beacon)].pos_m;
      o.bearing_rad = b.bearing_rad;
      obs.push_back(o);
    }
    return obs;
  }

  // one window per beacon when a beacon is decoded twice (a ghost carries its beacon's code;
  // a second pass; an IR burst): every such assignment of the four or more distinct beacons
  // is fitted without rejection (variances at the table's half diagonal; a fit that does not
  // settle on an observable pose, or settles off the table, does not compete), and the one with the least normalised
  // residual (chi2 per degree of freedom) is kept when the next best fails the outlier gate
  // and the best is below kAssignmentRatio of it. Scale-free: while the robot turns even the
  // real bearings disagree by the turn's rotation, so a sigma gate on the best would reject
  // them. False, with why: two assignments fit alike ("ambiguous"), or none fits (its
  // status). Fewer than four distinct beacons, or no repeat: every bearing, as before (three
  // bearings have no redundancy to choose with).
  bool Assign(const std::vector<BearingObservation>& obs, std::vector<size_t>* keep, std::string* why,
              TrackTurn* t) const {
    std::vector<std::vector<size_t>> windows;  // per distinct beacon, its bearings
    std::vector<int> slot(scene_.beacons.size(), -1);
    for (size_t i = 0; i < obs.size(); ++i) {
      int& s = slot[static_cast<size_t>(obs[i].beacon)];
      if (s < 0) {
        s = static_cast<int>(windows.size());
        windows.emplace_back();
      }
      windows[static_cast<size_t>(s)].push_back(i);
    }
    keep->resize(obs.size());
    for (size_t i = 0; i < obs.size(); ++i) (*keep)[i] = i;
    if (windows.size() < 4 || windows.size() == obs.size()) return true;
    // a mixed-radix count over the choices, keeping the two least residuals.
    const double dof = static_cast<double>(windows.size()) - 3.0;
    std::vector<size_t> choice(windows.size(), 0), pick(windows.size());
    double best = INFINITY, second = INFINITY;
    for (;;) {
      for (size_t g = 0; g < windows.size(); ++g) pick[g] = windows[g][choice[g]];
      const PoseEstimate e = Fit(obs, pick, nullptr, nullptr, consistency_, TrackMethod::kRaw, t);
      const bool on_table = e.pose.pos_m.x() > -kOffTableMargin_m && e.pose.pos_m.y() > -kOffTableMargin_m &&
                            e.pose.pos_m.x() < scene_.table.width_m + kOffTableMargin_m &&
                            e.pose.pos_m.y() < scene_.table.height_m + kOffTableMargin_m;
      const double residual = e.ok() && on_table ? e.chi2 / dof : INFINITY;
      if (!e.ok()) *why = ToString(e.status);
      if (residual < best) {
        second = best;
        best = residual;
        *keep = pick;
      } else {
        second = std::min(second, residual);
      }
      size_t g = 0;
      while (g < windows.size() && ++choice[g] == windows[g].size()) choice[g++] = 0;
      if (g == windows.size()) break;
    }
    if (!std::isfinite(best)) return false;
    const double gate = options_.outlier_gate_sigma;
    *why = "ambiguous";
    return second > gate * gate && best < kAssignmentRatio * second;
  }

  // (a) the turn's bearings as if taken at one instant: nothing but the bearings, their
  // variances and the beacon map; the choice of one window per beacon and the positioning's
  // outlier rejection face the ghosts.
  void Raw(TrackTurn* t) {
    const std::vector<BearingObservation> obs = Observations(*t);
    std::vector<size_t> keep;
    std::string why;
    if (!Assign(obs, &keep, &why, t)) {
      for (TrackBearing& b : t->bearings) b.used[static_cast<size_t>(TrackMethod::kRaw)] = false;
      MethodEstimate& m = t->methods[static_cast<size_t>(TrackMethod::kRaw)];
      m.ok = false;
      m.status = why;
      return;
    }
    // variances at the table's half diagonal, then at the distances from that first fit.
    PoseEstimate e = Fit(obs, keep, nullptr, nullptr, options_, TrackMethod::kRaw, t);
    if (e.ok()) e = Fit(obs, keep, &e.pose, nullptr, options_, TrackMethod::kRaw, t);
    Record(e, TrackMethod::kRaw, t);
  }

  // (b) each bearing re-referenced to the turn's instant with the odometry's relative motion:
  // the heading change since that instant is added to the bearing, and the beacon is moved
  // back by the robot's translation (turned into the table frame with the heading guess).
  // The prior is the previous compensated fix moved by the odometry to this instant.
  void Compensated(TrackTurn* t) {
    const MethodEstimate& raw = t->methods[static_cast<size_t>(TrackMethod::kRaw)];
    Pose2 prior;
    const bool has_prior = compensated_.ok();
    if (has_prior) prior = Compose(compensated_.pose, odometry_.Between(compensated_time_s_, t->time_s));
    // two passes: the second with the heading and the distances of the first.
    auto run = [&](const Pose2* gate) {
      Pose2 guess = gate ? *gate : (raw.ok ? raw.pose : odometry_.PoseAt(t->time_s));
      bool has_guess = gate || raw.ok;
      PoseEstimate e;
      for (int pass = 0; pass < 2; ++pass) {
        std::vector<BearingObservation> obs = Observations(*t);
        std::vector<Eigen::Vector3d> rel(obs.size());
        const double c = std::cos(guess.heading_rad), s = std::sin(guess.heading_rad);
        for (size_t i = 0; i < obs.size(); ++i) {
          rel[i] = odometry_.Between(t->time_s, t->bearings[i].time_s);
          obs[i].bearing_rad = WrapTwoPi(obs[i].bearing_rad + rel[i].z());
          obs[i].beacon_m -= Eigen::Vector2d(c * rel[i].x() - s * rel[i].y(), s * rel[i].x() + c * rel[i].y());
        }
        e = Fit(obs, Associate(obs, gate), has_guess ? &guess : nullptr, &rel, options_, TrackMethod::kCompensated, t);
        if (!e.ok()) break;
        guess = e.pose;
        has_guess = true;
      }
      return e;
    };
    PoseEstimate e = run(has_prior ? &prior : nullptr);
    lost_turns_ = e.ok() ? 0 : lost_turns_ + 1;
    // lost for a while (the prior fits nothing): re-localise on every bearing, but only on a
    // consensus that checks itself (four distinct beacons: three always fit exactly).
    if (lost_turns_ >= kLostTurns) {
      const PoseEstimate free = run(nullptr);
      if (free.ok() && DistinctUsed(*t, TrackMethod::kCompensated) >= 4) {
        e = free;
        lost_turns_ = 0;
      } else {
        for (TrackBearing& b : t->bearings) b.used[static_cast<size_t>(TrackMethod::kCompensated)] = false;
      }
    }
    Record(e, TrackMethod::kCompensated, t);
    if (e.ok()) {
      compensated_ = e;
      compensated_time_s_ = t->time_s;
    }
  }

  // (c) the filter: odometry up to each bearing, one update per bearing, the state at the
  // turn's instant; after too many gated bearings in a row it re-localises on (b).
  void Filter(TrackTurn* t) {
    bool reported = false;
    auto report = [&] {
      Advance(t->time_s);
      MethodEstimate& m = t->methods[static_cast<size_t>(TrackMethod::kEkf)];
      m.ok = ekf_.initialised();
      m.status = m.ok ? "ok" : "uninitialised";
      m.pose = ekf_.pose();
      reported = true;
    };
    for (TrackBearing& b : t->bearings) {
      if (!reported && b.time_s > t->time_s) report();
      Advance(b.time_s);
      const Eigen::Vector2d& beacon = scene_.beacons[static_cast<size_t>(b.beacon)].pos_m;
      const double variance = variances_.Variance(b.beacon, (beacon - ekf_.state().head<2>()).norm());
      b.used[static_cast<size_t>(TrackMethod::kEkf)] = ekf_.Update(beacon, b.bearing_rad, variance) == EkfUpdate::kAccepted;
    }
    if (!reported) report();
    if (ekf_.consecutive_gated() >= ekf_.options().reset_after && compensated_.ok() &&
        compensated_time_s_ == t->time_s) {
      const Pose2 now = Compose(compensated_.pose, odometry_.Between(t->time_s, ekf_time_s_));
      ekf_.Initialise(now, kRelocaliseInflation * compensated_.covariance);
    }
  }

  void Advance(double t_s) {
    if (t_s <= ekf_time_s_) return;
    ekf_.Predict(odometry_.Between(ekf_time_s_, t_s), t_s - ekf_time_s_);
    ekf_time_s_ = t_s;
  }

  void Account(TrackTurn& t) {
    ++summary_.turns;
    summary_.occluded += t.occluded;
    summary_.missed += t.missed;
    summary_.ghost_windows += t.ghost_windows;
    summary_.ghosts_accepted += t.ghosts_accepted;
    summary_.interference_windows += t.interference_windows;
    summary_.interference_accepted += t.interference_accepted;
    const bool rotating = std::abs(t.yaw_rate_rad_per_s) >= scene_.tracking.rotating_rad_per_s;
    for (int m = 0; m < kTrackMethods; ++m) {
      MethodEstimate& e = t.methods[static_cast<size_t>(m)];
      MethodSummary& ms = summary_.methods[static_cast<size_t>(m)];
      if (!e.ok) {
        ++ms.failures;
        continue;
      }
      e.position_error_m = (e.pose.pos_m - t.truth.pos_m).norm();
      e.heading_error_rad = WrapPi(e.pose.heading_rad - t.truth.heading_rad);
      ++ms.estimates;
      ms.max_position_m = std::max(ms.max_position_m, e.position_error_m);
      sums_.all[static_cast<size_t>(m)].Add(e.position_error_m, e.heading_error_rad);
      if (rotating) {
        ++ms.rotating_estimates;
        sums_.rotating[static_cast<size_t>(m)].Add(e.position_error_m, e.heading_error_rad);
      }
      for (const TrackBearing& b : t.bearings) {
        if (b.kind != WindowKind::kGhost || !b.used[static_cast<size_t>(m)]) continue;
        ++ms.ghosts_used;
        if (t.beacons_seen >= 4) ++ms.ghosts_used_four_visible;
      }
    }
  }

  const SceneDef& scene_;
  int robot_;
  int turns_;
  Trajectory trajectory_;
  RobotRun run_;
  Odometry odometry_;
  PoseEkf ekf_;
  PoseOptions options_;
  PoseOptions consistency_;       // options_ without the outlier rejection (raw's assignments)
  mutable VarianceMemo variances_;  // a cache: Solve stays const
  double ekf_time_s_ = 0.0;
  PoseEstimate compensated_;      // the last compensated fix that was ok (the start pose
  double compensated_time_s_ = 0.0;  // at first) and its instant: the prior, with odometry
  int lost_turns_ = 0;               // consecutive turns without a compensated fix
  TrackSummary summary_;
  SummarySums sums_;
};

// the summary of several robots: counts added, RMS over every estimate.
TrackSummary Merge(const std::vector<TrackSummary>& robots, const std::vector<SummarySums>& sums) {
  TrackSummary all;
  SummarySums total;
  for (size_t r = 0; r < robots.size(); ++r) {
    const TrackSummary& s = robots[r];
    all.turns += s.turns;
    all.windows += s.windows;
    all.occluded += s.occluded;
    all.missed += s.missed;
    all.ghost_windows += s.ghost_windows;
    all.ghosts_accepted += s.ghosts_accepted;
    all.interference_windows += s.interference_windows;
    all.interference_accepted += s.interference_accepted;
    all.slips += s.slips;
    for (size_t m = 0; m < kTrackMethods; ++m) {
      MethodSummary& a = all.methods[m];
      const MethodSummary& b = s.methods[m];
      a.estimates += b.estimates;
      a.failures += b.failures;
      a.rotating_estimates += b.rotating_estimates;
      a.ghosts_used += b.ghosts_used;
      a.ghosts_used_four_visible += b.ghosts_used_four_visible;
      a.max_position_m = std::max(a.max_position_m, b.max_position_m);
      for (auto [into, from] : {std::pair{&total.all[m], &sums[r].all[m]}, std::pair{&total.rotating[m], &sums[r].rotating[m]}}) {
        into->position += from->position;
        into->heading += from->heading;
        into->n += from->n;
      }
    }
  }
  for (size_t m = 0; m < kTrackMethods; ++m) {
    all.methods[m].rms_position_m = total.all[m].rms_position();
    all.methods[m].rms_heading_rad = total.all[m].rms_heading();
    all.methods[m].rms_position_rotating_m = total.rotating[m].rms_position();
    all.methods[m].rms_heading_rotating_rad = total.rotating[m].rms_heading();
  }
  return all;
}

// the message of a run over one of the limits: a printf format of three numbers.
std::string LimitMessage(const char* format, double duration_s, double count, double limit) {
  char text[256];
  std::snprintf(text, sizeof text, format, duration_s, count, limit);
  return text;
}

}  // namespace

const char* ToString(TrackMethod method) {
  switch (method) {
    case TrackMethod::kRaw: return "raw";
    case TrackMethod::kCompensated: return "compensated";
    case TrackMethod::kEkf: return "ekf";
  }
  return "raw";
}

bool TrackOptions::Validate(std::string* why) const {
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    if (why) *why = "duration_s: expected a finite value >= 0";
    return false;
  }
  return true;
}

TrackResult Track(const SceneDef& scene, const TrackOptions& options, const ProgressFn& progress) {
  TrackResult result;
  std::string why;
  if (!options.Validate(&why)) {
    result.message = "track options: " + why;
    return result;
  }
  if (scene.robots.empty()) {
    result.message = "robots: expected at least one robot, found none";
    return result;
  }
  if (options.robot >= static_cast<int>(scene.robots.size())) {
    result.message = "robot: expected an index below " + std::to_string(scene.robots.size()) + ", found " +
                     std::to_string(options.robot);
    return result;
  }
  const EkfOptions ekf = scene.tracking.ekf;
  if (!ekf.Validate(&why)) {
    result.message = "tracking: " + why;
    return result;
  }
  // how long: the option, the scene's tracking section, else the longest trajectory.
  double duration = options.duration_s > 0.0 ? options.duration_s : scene.tracking.duration_s;
  if (!(duration > 0.0))
    for (const RobotDef& r : scene.robots) duration = std::max(duration, Trajectory(r.pose, r.trajectory).duration_s());
  const double turn_s = scene.sensor.turn_s();
  // the run's size, checked before anything is allocated.
  double readings = 0.0;
  const double tracked = options.robot >= 0 ? 1.0 : static_cast<double>(scene.robots.size());
  for (size_t r = 0; r < scene.robots.size(); ++r)
    if (options.robot < 0 || static_cast<int>(r) == options.robot)
      readings += std::ceil(duration * scene.robots[r].odometry.rate_hz);
  if (readings > kMaxOdometryReadings) {
    result.message = LimitMessage(
        "tracking.duration_s (or --duration): %g s of odometry at the robots' rate_hz is %.3g readings; at most %.0e "
        "(a shorter run, fewer robots or a lower odometry.rate_hz)",
        duration, readings, kMaxOdometryReadings);
    return result;
  }
  const double kept = tracked * std::floor(duration / turn_s);
  if (options.keep_turns && kept > kMaxKeptTrackTurns) {
    result.message = LimitMessage(
        "tracking.duration_s (or --duration): %g s is %.3g robot-turns to keep; at most %.0e with per-turn output "
        "(--summary keeps none)",
        duration, kept, kMaxKeptTrackTurns);
    return result;
  }
  result.turns_per_robot = std::max(1, static_cast<int>(std::floor(duration / turn_s)));
  result.duration_s = std::max(duration, turn_s);

  // each robot on its own (its sweep, odometry and trackers; the shared tables give the same
  // values whoever fills them), results in robot order.
  std::vector<int> robots;
  for (size_t r = 0; r < scene.robots.size(); ++r)
    if (options.robot < 0 || static_cast<int>(r) == options.robot) robots.push_back(static_cast<int>(r));
  struct Part {
    bool started = false, stopped = false;
    std::vector<TrackTurn> turns;
    TrackSummary summary;
    SummarySums sums;
  };
  std::vector<Part> parts(robots.size());
  const int64_t total = static_cast<int64_t>(tracked) * result.turns_per_robot;
  std::mutex progress_mutex;  // one progress call at a time
  int64_t started_turns = 0;  // robot-turns begun, every robot together
  std::atomic<bool> stop{false};
  auto go = [&] {
    if (stop.load()) return false;
    if (!progress) return true;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    if (!stop.load() && !progress(started_turns++, total)) stop.store(true);
    return !stop.load();
  };
  ThreadPool pool(std::min(ResolveThreads(options.threads), static_cast<int>(robots.size())));
  pool.For(robots.size(), [&](size_t i, int) {
    if (stop.load()) return;
    Part& part = parts[i];
    part.started = true;
    RobotTracker tracker(scene, robots[i], result.duration_s, result.turns_per_robot);
    part.stopped = !tracker.Run(&part.turns, options.keep_turns, go);
    part.summary = tracker.Summary();
    part.sums = tracker.sums();
  });
  std::vector<SummarySums> sums;
  for (Part& part : parts) {
    if (!part.started) continue;
    result.stopped = result.stopped || part.stopped;
    result.turns.insert(result.turns.end(), std::make_move_iterator(part.turns.begin()),
                        std::make_move_iterator(part.turns.end()));
    result.robots.push_back(part.summary);
    sums.push_back(part.sums);
  }
  if (progress && !result.stopped) progress(total, total);
  result.all = Merge(result.robots, sums);
  result.ok = true;
  result.message = "ok";
  return result;
}

}  // namespace beams
