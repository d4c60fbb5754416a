#include "engine/trajectory.h"

#include <algorithm>
#include <cmath>

#include "engine/onboard/units.h"

namespace beams {

namespace {

// below this yaw rate an arc is computed as a straight line (no division by the rate).
constexpr double kStraightYawRate_rad_per_s = 1e-9;

}  // namespace

bool MotionPiece::still() const {
  const double v = unicycle ? std::abs(speed_mps) : velocity_mps.norm();
  return v == 0.0 && yaw_rate_rad_per_s == 0.0;
}

MotionState MotionPiece::At(double t_s) const {
  const double tau = t_s - start_s;
  MotionState m;
  m.yaw_rate_rad_per_s = yaw_rate_rad_per_s;
  m.pose.heading_rad = start.heading_rad + yaw_rate_rad_per_s * tau;
  if (!unicycle) {
    m.velocity_mps = velocity_mps;
    m.pose.pos_m = start.pos_m + velocity_mps * tau;
    return m;
  }
  const double h0 = start.heading_rad, h = m.pose.heading_rad;
  m.velocity_mps = speed_mps * Eigen::Vector2d(std::cos(h), std::sin(h));
  // the arc of radius v / w, or the straight line when the yaw rate is (almost) zero.
  if (std::abs(yaw_rate_rad_per_s) < kStraightYawRate_rad_per_s) {
    m.pose.pos_m = start.pos_m + speed_mps * tau * Eigen::Vector2d(std::cos(h0), std::sin(h0));
  } else {
    const double r = speed_mps / yaw_rate_rad_per_s;
    m.pose.pos_m = start.pos_m + r * Eigen::Vector2d(std::sin(h) - std::sin(h0), std::cos(h0) - std::cos(h));
  }
  return m;
}

Trajectory::Trajectory(const Pose2& pose) : start_(pose) {}

void Trajectory::Add(MotionPiece piece) {
  if (!(piece.end_s > piece.start_s)) return;
  max_yaw_rate_ = std::max(max_yaw_rate_, std::abs(piece.yaw_rate_rad_per_s));
  max_speed_ = std::max(max_speed_, piece.unicycle ? std::abs(piece.speed_mps) : piece.velocity_mps.norm());
  pieces_.push_back(piece);
}

Trajectory::Trajectory(const Pose2& start, const TrajectoryDef& def) : start_(start) {
  Pose2 at = start;
  double t = 0.0;
  // each piece starts where the previous one ended.
  auto push = [&](MotionPiece p) {
    p.start_s = t;
    p.start = at;
    Add(p);
    const MotionState end = p.At(p.end_s);
    t = p.end_s;
    at = end.pose;
  };
  auto turn_to = [&](double heading_rad) {
    const double turn = WrapPi(heading_rad - at.heading_rad);
    if (turn == 0.0) return;
    MotionPiece p;
    p.yaw_rate_rad_per_s = std::copysign(def.turn_rate_rad_per_s, turn);
    p.end_s = t + std::abs(turn) / def.turn_rate_rad_per_s;
    const double target = at.heading_rad + turn;
    push(p);
    at.heading_rad = target;  // exactly the target (unwrapped), no rounding drift
  };
  for (const SegmentDef& s : def.segments) {
    MotionPiece p;
    p.unicycle = true;
    p.speed_mps = s.speed_mps;
    p.yaw_rate_rad_per_s = s.yaw_rate_rad_per_s;
    p.end_s = t + s.duration_s;
    push(p);
  }
  for (const WaypointDef& w : def.waypoints) {
    const Eigen::Vector2d leg = w.pos_m - at.pos_m;
    const double length = leg.norm();
    if (length > 0.0) {
      if (!w.has_heading) turn_to(std::atan2(leg.y(), leg.x()));
      MotionPiece p;
      const double duration = length / w.speed_mps;
      const double turn = w.has_heading ? WrapPi(w.heading_rad - at.heading_rad) : 0.0;
      const double heading = at.heading_rad + turn;
      p.velocity_mps = leg / duration;
      p.yaw_rate_rad_per_s = turn / duration;
      p.end_s = t + duration;
      push(p);
      at.pos_m = w.pos_m;  // exactly the waypoint and heading
      at.heading_rad = heading;
    } else if (w.has_heading) {
      turn_to(w.heading_rad);
    }
    if (w.wait_s > 0.0) {
      MotionPiece p;
      p.end_s = t + w.wait_s;
      push(p);
    }
  }
}

size_t Trajectory::PieceAt(double t_s) const {
  // the last piece that starts at or before t_s.
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t_s,
                                   [](double t, const MotionPiece& p) { return t < p.start_s; });
  return static_cast<size_t>(it - pieces_.begin()) - 1;
}

MotionState Trajectory::At(double t_s) const {
  if (pieces_.empty() || t_s <= pieces_.front().start_s) {
    MotionState m;
    m.pose = pieces_.empty() ? start_ : pieces_.front().start;
    return m;
  }
  const MotionPiece& p = pieces_[PieceAt(t_s)];
  if (t_s >= p.end_s) {
    // past the end of the piece (only after the last one): standing where it ended.
    MotionState m;
    m.pose = p.At(p.end_s).pose;
    return m;
  }
  return p.At(t_s);
}

bool Trajectory::StillDuring(double t0_s, double t1_s) const {
  if (pieces_.empty() || t1_s <= pieces_.front().start_s || t0_s >= pieces_.back().end_s) return true;
  size_t i = t0_s <= pieces_.front().start_s ? 0 : PieceAt(t0_s);
  for (; i < pieces_.size() && pieces_[i].start_s < t1_s; ++i)
    if (pieces_[i].end_s > t0_s && !pieces_[i].still()) return false;
  return true;
}

bool ValidateTrajectory(const TrajectoryDef& def, std::string* why) {
  auto fail = [&](std::string text) {
    if (why) *why = std::move(text);
    return false;
  };
  if (!def.waypoints.empty() && !def.segments.empty()) return fail("waypoints or segments, not both");
  if (!(def.turn_rate_rad_per_s > 0.0 && def.turn_rate_rad_per_s <= kMaxYawRate_rad_per_s))
    return fail("turn_rate: expected in (0, 720] deg/s");
  for (size_t i = 0; i < def.segments.size(); ++i) {
    const SegmentDef& s = def.segments[i];
    const std::string at = "segments[" + std::to_string(i) + "]";
    if (!(s.duration_s > 0.0 && std::isfinite(s.duration_s))) return fail(at + ".duration_s: expected > 0");
    if (!(std::abs(s.speed_mps) <= kMaxSpeed_mps)) return fail(at + ".speed_mps: expected in [-5, 5]");
    if (!(std::abs(s.yaw_rate_rad_per_s) <= kMaxYawRate_rad_per_s))
      return fail(at + ".yaw_rate_deg_s: expected in [-720, 720]");
  }
  for (size_t i = 0; i < def.waypoints.size(); ++i) {
    const WaypointDef& w = def.waypoints[i];
    const std::string at = "waypoints[" + std::to_string(i) + "]";
    if (!w.pos_m.allFinite()) return fail(at + ": expected a finite position");
    if (!(w.speed_mps > 0.0 && w.speed_mps <= kMaxSpeed_mps)) return fail(at + ".speed_mps: expected in (0, 5]");
    if (!(w.wait_s >= 0.0 && std::isfinite(w.wait_s))) return fail(at + ".wait_s: expected >= 0");
  }
  return true;
}

}  // namespace beams
