#include "engine/sweep.h"

#include <algorithm>
#include <cmath>

#include "engine/optics.h"
#include "engine/statistics.h"
#include "engine/onboard/units.h"

namespace beams {

namespace {

constexpr uint64_t kStreamBeaconPhase = 0xbeac0;
constexpr uint64_t kStreamRobotOffset = 0x0ff5e7;
constexpr uint64_t kStreamTurn = 0x7u;

// the crossing solver stops when a Newton step is below this.
constexpr double kCrossingTolerance_s = 1e-11;
constexpr int kCrossingIterations = 12;

// the mirror image of `p` in the line through a and b.
Eigen::Vector2d Mirror(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d u = (b - a).normalized();
  const Eigen::Vector2d foot = a + u * u.dot(p - a);
  return 2.0 * foot - p;
}

// the segment p-q passes within `radius` of c.
bool SegmentHitsDisc(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& c, double radius) {
  const Eigen::Vector2d d = q - p;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((c - p).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p + s * d - c).squaredNorm() < radius * radius;
}

// where the segment p-q crosses the segment a-b (parameter on a-b in [0, 1]), if it does.
bool SegmentsCross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b, Eigen::Vector2d* at) {
  const Eigen::Vector2d r = q - p, s = b - a;
  const double den = Cross(r, s);
  if (den == 0.0) return false;
  const double t = Cross(a - p, s) / den, u = Cross(a - p, r) / den;
  if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) return false;
  *at = a + u * s;
  return true;
}

// the bearing of a point from a moving robot (robot frame) and its rate of change.
struct Look {
  double bearing_rad = 0.0;  // unwrapped: atan2 minus the (unwrapped) heading
  double rate_rad_per_s = 0.0;
  double distance_m = 0.0;
};
Look LookAt(const MotionState& m, const Eigen::Vector2d& target) {
  const Eigen::Vector2d d = target - m.pose.pos_m;
  const double r2 = std::max(d.squaredNorm(), kMinDistance_m * kMinDistance_m);
  Look l;
  l.bearing_rad = std::atan2(d.y(), d.x()) - m.pose.heading_rad;
  l.rate_rad_per_s = (d.y() * m.velocity_mps.x() - d.x() * m.velocity_mps.y()) / r2 - m.yaw_rate_rad_per_s;
  l.distance_m = std::sqrt(r2);
  return l;
}

}  // namespace

const char* ToString(WindowKind kind) {
  switch (kind) {
    case WindowKind::kDirect: return "direct";
    case WindowKind::kGhost: return "ghost";
    case WindowKind::kInterference: return "interference";
  }
  return "direct";
}

BeaconView ViewBeacon(const SceneDef& scene, int beacon, const Pose2& pose) {
  const BeaconDef& b = scene.beacons[static_cast<size_t>(beacon)];
  BeaconView v;
  v.beacon = beacon;
  const Eigen::Vector2d d = b.pos_m - pose.pos_m;
  v.distance_m = d.norm();
  v.bearing_rad = WrapTwoPi(std::atan2(d.y(), d.x()) - pose.heading_rad);
  v.half_window_rad = HalfWindow_rad(scene.sensor, b.power_w, v.distance_m);
  return v;
}

std::vector<BeaconView> ViewBeacons(const SceneDef& scene, const Pose2& pose) {
  std::vector<BeaconView> views;
  for (size_t i = 0; i < scene.beacons.size(); ++i) views.push_back(ViewBeacon(scene, static_cast<int>(i), pose));
  return views;
}

double SeparationAngle_rad(const SensorDef& sensor) {
  return sensor.separation_bits * sensor.bit_s * sensor.omega_rad_per_s();
}

std::vector<ViewPair> PairsInRange(const std::vector<BeaconView>& views, double separation_rad) {
  std::vector<ViewPair> pairs;
  for (size_t a = 0; a < views.size(); ++a) {
    if (!views[a].in_range()) continue;
    for (size_t b = a + 1; b < views.size(); ++b) {
      if (!views[b].in_range()) continue;
      const double gap = std::abs(WrapPi(views[a].bearing_rad - views[b].bearing_rad));
      pairs.push_back({static_cast<int>(a), static_cast<int>(b),
                       WindowMargin_rad(gap, views[a].half_window_rad, views[b].half_window_rad, separation_rad)});
    }
  }
  return pairs;
}

Sweep::Sweep(const SceneDef& scene, int robot) : scene_(scene), robot_(robot) {
  const double turn_s = scene.sensor.turn_s();
  Rng offset_rng(StreamSeed(scene.seed, kStreamRobotOffset, static_cast<uint64_t>(robot)));
  offset_s_ = offset_rng.Uniform() * turn_s;
  for (size_t i = 0; i < scene.beacons.size(); ++i) {
    const BeaconDef& b = scene.beacons[i];
    const double bit = scene.sensor.bit_s * (1.0 + 1e-6 * b.drift_ppm);
    Rng rng(StreamSeed(scene.seed, kStreamBeaconPhase, i));
    bit_s_.push_back(bit);
    phase_s_.push_back(rng.Uniform() * bit * static_cast<double>(b.code.bits.size()));
    // per bit of the code: how many bits from it on keep its value (cyclic; the length for
    // a constant code).
    const size_t n = b.code.bits.size();
    std::vector<int> left(n, 0);
    for (size_t k = 0; k < n; ++k)
      while (left[k] < static_cast<int>(n) && b.code.bits[(k + static_cast<size_t>(left[k])) % n] == b.code.bits[k]) ++left[k];
    run_left_.push_back(std::move(left));
  }
  pending_.reserve(256);
  runs_.reserve(256);
  // what the turret can see: the beacons, their images in the reflectors, the IR sources.
  for (size_t i = 0; i < scene.beacons.size(); ++i)
    emitters_.push_back(Emitter{scene.beacons[i].pos_m, scene.beacons[i].power_w, static_cast<int>(i),
                                WindowKind::kDirect, -1});
  for (size_t m = 0; m < scene.reflectors.size(); ++m) {
    const ReflectorDef& r = scene.reflectors[m];
    for (size_t i = 0; i < scene.beacons.size(); ++i)
      emitters_.push_back(Emitter{Mirror(scene.beacons[i].pos_m, r.a_m, r.b_m), r.reflectivity * scene.beacons[i].power_w,
                                  static_cast<int>(i), WindowKind::kGhost, static_cast<int>(m)});
  }
  for (size_t k = 0; k < scene.ir_sources.size(); ++k)
    emitters_.push_back(Emitter{scene.ir_sources[k].pos_m, scene.ir_sources[k].power_w, -1, WindowKind::kInterference,
                                static_cast<int>(k)});
  for (const RobotDef& r : scene.robots) trajectories_.emplace_back(r.pose, r.trajectory);
  window_models_.resize(emitters_.size());
  still_views_.resize(emitters_.size());
}

int64_t Sweep::ToTick(double t_s) const {
  // floor without the library call: truncate, then step down below zero (same value).
  const double ticks = (t_s - offset_s_) * scene_.sensor.timer_hz;
  if (!(std::abs(ticks) < 0x1p62)) return static_cast<int64_t>(std::floor(ticks));
  const int64_t whole = static_cast<int64_t>(ticks);
  return static_cast<double>(whole) > ticks ? whole - 1 : whole;
}

void Sweep::EmitBursts(int beacon, double start_s, double end_s) {
  // the code's ON runs that overlap [start, end], a run at a time.
  const Code& code = scene_.beacons[static_cast<size_t>(beacon)].code;
  const std::vector<int>& left = run_left_[static_cast<size_t>(beacon)];
  const double bit = bit_s_[static_cast<size_t>(beacon)];
  const double phase = phase_s_[static_cast<size_t>(beacon)];
  const int64_t length = static_cast<int64_t>(code.bits.size());
  int64_t i = static_cast<int64_t>(std::floor((start_s + phase) / bit));
  size_t pos = static_cast<size_t>(((i % length) + length) % length);
  bool on = code.bits[pos] != 0;
  double bit_start = static_cast<double>(i) * bit - phase;
  while (bit_start < end_s) {
    // a constant code is one endless run.
    const int run = left[pos];
    const double next_start = run < length ? static_cast<double>(i + run) * bit - phase : end_s;
    if (on) pending_.push_back(Interval{std::max(start_s, bit_start), std::min(next_start, end_s)});
    i += run;
    pos += static_cast<size_t>(run);
    if (pos >= code.bits.size()) pos -= code.bits.size();
    on = !on;
    bit_start = next_start;
  }
}

void Sweep::Turn(const Pose2& pose, std::vector<Edge>* edges, std::vector<WindowTruth>* truths) {
  TurnOf(Trajectory(pose), edges, truths);
}

void Sweep::Turn(std::vector<Edge>* edges, std::vector<WindowTruth>* truths) {
  TurnOf(trajectories_[static_cast<size_t>(robot_)], edges, truths);
}

int Sweep::Crossings(const Trajectory& own, bool still, const Emitter& e, double t0, Crossing out[2]) {
  const SensorDef& s = scene_.sensor;
  const double omega = s.omega_rad_per_s();
  const double power = e.power_w;
  if (still) {
    // closed form: the turret meets the emitter at its bearing, the window is symmetric;
    // all but the turn's start is kept while the robot stays at one pose.
    const Pose2 pose = own.PoseAt(t0);
    StillView& v = still_views_[static_cast<size_t>(&e - emitters_.data())];
    if (!(v.pose.pos_m == pose.pos_m && v.pose.heading_rad == pose.heading_rad && v.valid)) {
      const Eigen::Vector2d d = e.pos_m - pose.pos_m;
      v.valid = true;
      v.pose = pose;
      v.distance_m = d.norm();
      v.half_window_rad = HalfWindow_rad(s, power, v.distance_m);
      v.bearing_rad = WrapTwoPi(std::atan2(d.y(), d.x()) - pose.heading_rad);
      v.centre_after_s = WrapTwoPi(v.bearing_rad - s.zero_reference_rad) / omega;
    }
    Crossing& c = out[0];
    c.distance_m = v.distance_m;
    c.half_window_rad = v.half_window_rad;
    if (!(c.half_window_rad > 0.0)) return 0;
    c.bearing_rad = v.bearing_rad;
    c.centre_s = t0 + v.centre_after_s;
    const double half_s = c.half_window_rad / omega;
    c.rise_s = c.centre_s - half_s;
    c.fall_s = c.centre_s + half_s;
    c.rise_rate = c.fall_rate = omega;
    c.robot_m = pose.pos_m;
    return 1;
  }
  // moving: F(t) = omega (t - t0) - (beta(t) - beta(t0)) grows monotonically (the turret
  // outruns every bearing rate); the centre of crossing j solves F = a + 2 pi j and its
  // edges F = a + 2 pi j -+ h(d(t)), by Newton with F' = omega - beta'(t).
  const Look l0 = LookAt(own.At(t0), e.pos_m);
  const double a = WrapTwoPi(l0.bearing_rad - s.zero_reference_rad);
  const double turn_s = s.turn_s();
  const Look l1 = LookAt(own.At(t0 + turn_s), e.pos_m);
  const double advance = kTwoPi - WrapPi(l1.bearing_rad - l0.bearing_rad);
  // from the guess *t: F(t) = target + side * h(d(t)), side -1 rise, 0 centre, +1 fall.
  auto solve = [&](double target, double side, double* t, Look* look) {
    for (int it = 0; it < kCrossingIterations; ++it) {
      *look = LookAt(own.At(*t), e.pos_m);
      const double h = side == 0.0 ? 0.0 : HalfWindow_rad(s, power, look->distance_m);
      const double f = omega * (*t - t0) - WrapPi(look->bearing_rad - l0.bearing_rad) - (target + side * h);
      const double step = f / (omega - look->rate_rad_per_s);
      *t -= step;
      if (std::abs(step) < kCrossingTolerance_s) break;
    }
    *look = LookAt(own.At(*t), e.pos_m);
  };
  int n = 0;
  for (int j = 0; j < 2; ++j) {
    const double target = a + kTwoPi * j;
    if (!(target < advance)) break;
    Crossing& c = out[n];
    Look look;
    c.centre_s = t0 + target / omega;
    solve(target, 0.0, &c.centre_s, &look);
    c.distance_m = look.distance_m;
    c.half_window_rad = HalfWindow_rad(s, power, c.distance_m);
    if (!(c.half_window_rad > 0.0)) continue;
    c.bearing_rad = WrapTwoPi(look.bearing_rad);
    c.robot_m = own.PoseAt(c.centre_s).pos_m;
    const double half_s = c.half_window_rad / (omega - look.rate_rad_per_s);
    c.rise_s = c.centre_s - half_s;
    solve(target, -1.0, &c.rise_s, &look);
    c.rise_rate = omega - look.rate_rad_per_s;
    c.fall_s = c.centre_s + half_s;
    solve(target, 1.0, &c.fall_s, &look);
    c.fall_rate = omega - look.rate_rad_per_s;
    ++n;
  }
  return n;
}

bool Sweep::Visible(const Emitter& e, const Eigen::Vector2d& robot_m, double t_s, int* blocker) const {
  // the legs of the light path: straight, or via the reflection point on the reflector.
  Eigen::Vector2d legs[3] = {robot_m, e.pos_m, e.pos_m};
  int points = 2;
  if (e.kind == WindowKind::kGhost) {
    const ReflectorDef& r = scene_.reflectors[static_cast<size_t>(e.source)];
    const Eigen::Vector2d& beacon = scene_.beacons[static_cast<size_t>(e.beacon)].pos_m;
    // the beacon and the robot on the reflecting side, the line of sight through the segment.
    const double side_robot = Cross(r.b_m - r.a_m, robot_m - r.a_m), side_beacon = Cross(r.b_m - r.a_m, beacon - r.a_m);
    if (!(side_robot * side_beacon > 0.0)) return false;
    if (!SegmentsCross(robot_m, e.pos_m, r.a_m, r.b_m, &legs[1])) return false;
    legs[2] = beacon;
    points = 3;
  }
  for (size_t k = 0; k < trajectories_.size(); ++k) {
    if (static_cast<int>(k) == robot_) continue;
    const Eigen::Vector2d c = trajectories_[k].PoseAt(t_s).pos_m;
    const double radius = scene_.robots[k].radius_m;
    for (int i = 0; i + 1 < points; ++i) {
      if (SegmentHitsDisc(legs[i], legs[i + 1], c, radius)) {
        *blocker = static_cast<int>(k);
        return false;
      }
    }
  }
  return true;
}

void Sweep::EmitWindow(const Emitter& e, const Crossing& c, Rng* rng, double* widest_half_s,
                       std::vector<WindowTruth>* truths) {
  const SensorDef& s = scene_.sensor;
  int blocker = -1;
  const bool open = Visible(e, c.robot_m, c.centre_s, &blocker);
  // a ghost out of its reflector's view is no window; a blocked beacon is reported occluded.
  if (!open && blocker < 0) return;
  if (!open && e.kind != WindowKind::kDirect) return;
  const double window = 2.0 * c.half_window_rad;
  double rise = c.rise_s, fall = c.fall_s;
  if (open) {
    // the four window powers of the noise and AGC models, again only when the window changed.
    WindowModel& m = window_models_[static_cast<size_t>(&e - emitters_.data())];
    if (!(m.window_rad == window)) {
      m.window_rad = window;
      m.rise_sigma_rad = RiseSigma_rad(s, window);
      m.fall_sigma_rad = FallSigma_rad(s, window);
      m.rise_delay_s = RiseDelay_s(s, window);
      m.fall_delay_s = FallDelay_s(s, window);
    }
    rise += rng->Normal() * m.rise_sigma_rad / c.rise_rate + m.rise_delay_s;
    fall += rng->Normal() * m.fall_sigma_rad / c.fall_rate + m.fall_delay_s;
  }
  *widest_half_s = std::max({*widest_half_s, c.centre_s - rise, fall - c.centre_s});
  const double moved_s = std::max(std::abs(rise - c.rise_s), std::abs(fall - c.fall_s));
  const double slack_s = 2.0 * moved_s + (s.separation_bits + 2.0) * s.bit_s;
  WindowTruth t{turn_, e.beacon, c.bearing_rad, window, c.distance_m, ToTick(c.rise_s), ToTick(c.fall_s),
                static_cast<int64_t>(std::ceil(slack_s * s.timer_hz))};
  t.kind = e.kind;
  t.source = e.source;
  t.time_s = c.centre_s;
  t.occluded = !open;
  t.occluder = blocker;
  truths->push_back(t);
  if (!open || !(fall > rise)) return;
  if (e.beacon >= 0) EmitBursts(e.beacon, rise, fall);
  else EmitRandomBursts(scene_.ir_sources[static_cast<size_t>(e.source)], rise, fall, rng);
}

void Sweep::EmitRandomBursts(const IrSourceDef& source, double start_s, double end_s, Rng* rng) {
  // Poisson arrivals, uniform durations, clipped to the window.
  double t = start_s - std::log(1.0 - rng->Uniform()) / source.burst_rate_hz;
  while (t < end_s) {
    const double length = source.burst_min_s + rng->Uniform() * (source.burst_max_s - source.burst_min_s);
    pending_.push_back(Interval{t, std::min(end_s, t + length)});
    t += length - std::log(1.0 - rng->Uniform()) / source.burst_rate_hz;
  }
}

void Sweep::TurnOf(const Trajectory& own, std::vector<Edge>* edges, std::vector<WindowTruth>* truths) {
  const SensorDef& s = scene_.sensor;
  const double turn_s = s.turn_s();
  const double turn_start = offset_s_ + turn_ * turn_s;
  Rng rng(StreamSeed(scene_.seed, kStreamTurn, static_cast<uint64_t>(robot_), static_cast<uint64_t>(turn_)));
  const bool still = own.StillDuring(turn_start - turn_s, turn_start + 2.0 * turn_s);

  // each emitter in range: its true window, moved by natural noise and the AGC.
  double widest_half_s = 0.0;
  Crossing crossings[2];
  for (const Emitter& e : emitters_) {
    const int n = Crossings(own, still, e, turn_start, crossings);
    for (int i = 0; i < n; ++i) EmitWindow(e, crossings[i], &rng, &widest_half_s, truths);
  }

  // the next turn's windows start after the horizon: edges before it are final.
  const double margin = std::min(0.9 * turn_s, 1.5 * widest_half_s + 20.0 * s.bit_s + s.receiver.min_gap_s + 1e-3);
  const double horizon = turn_start + turn_s - margin;
  std::sort(pending_.begin(), pending_.end(),
            [](const Interval& a, const Interval& b) { return a.start_s < b.start_s; });
  // OR of all beacons on the one channel.
  runs_.clear();
  for (const Interval& iv : pending_) {
    if (!runs_.empty() && iv.start_s <= runs_.back().end_s) runs_.back().end_s = std::max(runs_.back().end_s, iv.end_s);
    else runs_.push_back(iv);
  }
  size_t cut = 0;
  while (cut < runs_.size() && runs_[cut].end_s < horizon) ++cut;
  pending_.assign(runs_.begin() + static_cast<std::ptrdiff_t>(cut), runs_.end());
  runs_.resize(cut);
  Finalise(&runs_, &rng, edges);
  // a burst that straddles the horizon is still to come: the decoder must not close its
  // window at the horizon (that cut windows in two), so the horizon stops at its start,
  // less the edge jitter it may get.
  double final_s = horizon;
  if (!pending_.empty())
    final_s = std::min(final_s, pending_.front().start_s - 8.0 * s.noise.edge_rise_jitter_s - s.tick_s());
  horizon_tick_ = std::max(horizon_tick_, ToTick(final_s));
  ++turn_;
}

void Sweep::Flush(std::vector<Edge>* edges) {
  Rng rng(StreamSeed(scene_.seed, kStreamTurn, static_cast<uint64_t>(robot_), static_cast<uint64_t>(turn_)));
  runs_ = pending_;
  pending_.clear();
  Finalise(&runs_, &rng, edges);
}

void Sweep::Finalise(std::vector<Interval>* runs, Rng* rng, std::vector<Edge>* edges) const {
  const SensorDef& s = scene_.sensor;
  const ReceiverDef& rx = s.receiver;
  // AND hypothesis: a burst shorter than the visible minimum does not trigger the receiver.
  if (rx.and_hypothesis) {
    const double min_burst = rx.min_burst_fraction * s.bit_s;
    std::erase_if(*runs, [&](const Interval& iv) { return iv.end_s - iv.start_s < min_burst; });
  }
  // gaps shorter than the receiver minimum are not seen: the bursts merge.
  if (rx.merge_gaps && !runs->empty()) {
    size_t w = 0;
    for (size_t r = 1; r < runs->size(); ++r) {
      if ((*runs)[r].start_s - (*runs)[w].end_s < rx.min_gap_s) (*runs)[w].end_s = (*runs)[r].end_s;
      else (*runs)[++w] = (*runs)[r];
    }
    runs->resize(w + 1);
  }
  // edge jitter, then the capture module latches timer ticks.
  for (const Interval& iv : *runs) {
    double start = iv.start_s, end = iv.end_s;
    if (rx.edge_jitter) {
      start += rng->Normal() * s.noise.edge_rise_jitter_s;
      end += rng->Normal() * s.noise.edge_fall_jitter_s;
    }
    const int64_t rise = ToTick(start), fall = ToTick(end);
    // a burst inside one tick is latched as two edges on that tick (only the receiver without
    // the AND hypothesis lets one through); jitter that swaps the edges loses the burst.
    if (fall < rise) continue;
    if (!edges->empty() && edges->back().level == 0 && rise <= edges->back().tick) {
      // jitter closed the gap: the two bursts are one.
      edges->back().tick = fall;
      continue;
    }
    edges->push_back(Edge{rise, 1});
    edges->push_back(Edge{fall, 0});
  }
}

}  // namespace beams
