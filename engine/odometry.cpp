#include "engine/odometry.h"

#include <algorithm>
#include <cmath>

#include "engine/rng.h"
#include "engine/onboard/units.h"

namespace beams {

namespace {

constexpr uint64_t kStreamOdometry = 0x0d0e7;

}  // namespace

Odometry::Odometry(const SceneDef& scene, int robot, const Trajectory& trajectory, double duration_s) {
  const OdometryDef& def = scene.robots[static_cast<size_t>(robot)].odometry;
  period_s_ = 1.0 / def.rate_hz;
  Rng rng(StreamSeed(scene.seed, kStreamOdometry, static_cast<uint64_t>(robot)));
  const int64_t n = static_cast<int64_t>(std::ceil(std::max(0.0, duration_s) / period_s_));
  samples_.reserve(static_cast<size_t>(n));
  integrated_.reserve(static_cast<size_t>(n) + 1);
  Pose2 truth = trajectory.PoseAt(0.0);
  integrated_.push_back(truth);
  for (int64_t k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) * period_s_;
    const Pose2 next = trajectory.PoseAt(t);
    // the true increment in the body frame at the period's start.
    const double c = std::cos(truth.heading_rad), s = std::sin(truth.heading_rad);
    const Eigen::Vector2d d = next.pos_m - truth.pos_m;
    const Eigen::Vector2d body(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    const double dtheta = WrapPi(next.heading_rad - truth.heading_rad);
    const double ds = body.norm();
    // scale errors, then the random walks along the travel and on the angle.
    OdometrySample o;
    o.t_s = t;
    Eigen::Vector2d measured = body * (1.0 + def.scale_error);
    if (ds > 0.0) measured += body / ds * (rng.Normal() * def.distance_sigma_m_per_sqrt_m * std::sqrt(ds));
    double turn = dtheta * (1.0 + def.yaw_scale_error);
    const double yaw_var = def.yaw_sigma_rad_per_sqrt_rad * def.yaw_sigma_rad_per_sqrt_rad * std::abs(dtheta) +
                           def.yaw_sigma_rad_per_sqrt_m * def.yaw_sigma_rad_per_sqrt_m * ds;
    turn += rng.Normal() * std::sqrt(yaw_var);
    // a slip while moving: the wheels report what did not happen.
    const bool moving = ds > 0.0 || dtheta != 0.0;
    if (moving && def.slip_rate_hz > 0.0 && rng.Uniform() < def.slip_rate_hz * period_s_) {
      measured.x() += rng.Normal() * def.slip_distance_sigma_m;
      turn += rng.Normal() * def.slip_yaw_sigma_rad;
      o.slip = true;
      ++slips_;
    }
    o.dx_m = measured.x();
    o.dy_m = measured.y();
    o.dtheta_rad = turn;
    samples_.push_back(o);
    integrated_.push_back(Compose(integrated_.back(), Eigen::Vector3d(o.dx_m, o.dy_m, o.dtheta_rad)));
    truth = next;
  }
}

Pose2 Odometry::PoseAt(double t_s) const {
  if (t_s <= 0.0 || samples_.empty()) return integrated_.front();
  const double k = t_s / period_s_;
  const size_t i = static_cast<size_t>(std::floor(k));
  if (i >= samples_.size()) return integrated_.back();
  // the fraction of period i's increment done by t_s.
  const double f = k - static_cast<double>(i);
  const OdometrySample& o = samples_[i];
  return Compose(integrated_[i], Eigen::Vector3d(f * o.dx_m, f * o.dy_m, f * o.dtheta_rad));
}

Eigen::Vector3d Odometry::Between(double t0_s, double t1_s) const {
  const Pose2 a = PoseAt(t0_s), b = PoseAt(t1_s);
  const double c = std::cos(a.heading_rad), s = std::sin(a.heading_rad);
  const Eigen::Vector2d d = b.pos_m - a.pos_m;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), b.heading_rad - a.heading_rad};
}

}  // namespace beams
