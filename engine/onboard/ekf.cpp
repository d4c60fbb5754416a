#include "ekf.h"

#include <cmath>

#include "units.h"

namespace beams {

Eigen::Matrix3d IncrementCovariance(const OdometryNoise& def, const Eigen::Vector3d& inc) {
  const double ds = std::hypot(inc.x(), inc.y()), dtheta = std::abs(inc.z());
  const double kd = def.distance_sigma_m_per_sqrt_m;
  const double kr = def.yaw_sigma_rad_per_sqrt_rad, km = def.yaw_sigma_rad_per_sqrt_m;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  // the random walk along the direction of travel (body frame), and on the angle.
  if (ds > 0.0) {
    const Eigen::Vector2d u(inc.x() / ds, inc.y() / ds);
    q.topLeftCorner<2, 2>() = kd * kd * ds * u * u.transpose();
  }
  q(2, 2) = kr * kr * dtheta + km * km * ds;
  return q;
}

bool EkfOptions::Validate(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(gate_sigma > 0.0)) return fail("gate_sigma: expected > 0");
  if (!(bearing_sigma_floor_rad >= 0.0)) return fail("bearing_sigma_floor_rad: expected >= 0");
  if (!(initial_sigma_m > 0.0)) return fail("initial_sigma_m: expected > 0");
  if (!(initial_heading_sigma_rad > 0.0)) return fail("initial_heading_sigma_rad: expected > 0");
  if (reset_after < 1) return fail("reset_after: expected >= 1");
  if (!(process_sigma_m_per_sqrt_s >= 0.0)) return fail("process_sigma_m_per_sqrt_s: expected >= 0");
  if (!(process_sigma_rad_per_sqrt_s >= 0.0)) return fail("process_sigma_rad_per_sqrt_s: expected >= 0");
  return true;
}

const char* ToString(EkfUpdate update) {
  switch (update) {
    case EkfUpdate::kAccepted: return "accepted";
    case EkfUpdate::kGated: return "gated";
    case EkfUpdate::kUninitialised: return "uninitialised";
    case EkfUpdate::kDegenerate: return "degenerate";
  }
  return "degenerate";
}

PoseEkf::PoseEkf(const OdometryNoise& odometry, const EkfOptions& options) : odometry_(odometry), options_(options) {}

void PoseEkf::Initialise(const Pose2& pose, const Eigen::Matrix3d& covariance) {
  x_ = Eigen::Vector3d(pose.pos_m.x(), pose.pos_m.y(), pose.heading_rad);
  p_ = covariance;
  initialised_ = true;
  gated_run_ = 0;
}

Pose2 PoseEkf::pose() const {
  Pose2 p;
  p.pos_m = x_.head<2>();
  p.heading_rad = WrapTwoPi(x_.z());
  return p;
}

void PoseEkf::Predict(const Eigen::Vector3d& inc, double dt_s) {
  if (!initialised_) return;
  const double c = std::cos(x_.z()), s = std::sin(x_.z());
  // x' = x + R(theta) (dx, dy), theta' = theta + dtheta; F and G its Jacobians.
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 2) = -s * inc.x() - c * inc.y();
  f(1, 2) = c * inc.x() - s * inc.y();
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  g.topLeftCorner<2, 2>() << c, -s, s, c;
  const double dt = std::abs(dt_s);
  Eigen::Matrix3d floor = Eigen::Matrix3d::Zero();
  floor(0, 0) = floor(1, 1) = options_.process_sigma_m_per_sqrt_s * options_.process_sigma_m_per_sqrt_s * dt;
  floor(2, 2) = options_.process_sigma_rad_per_sqrt_s * options_.process_sigma_rad_per_sqrt_s * dt;
  x_.head<2>() += g.topLeftCorner<2, 2>() * inc.head<2>();
  x_.z() += inc.z();
  p_ = f * p_ * f.transpose() + g * IncrementCovariance(odometry_, inc) * g.transpose() + floor;
}

EkfUpdate PoseEkf::Update(const Eigen::Vector2d& beacon_m, double bearing_rad, double variance_rad2,
                          double* normalised) {
  if (!initialised_) return EkfUpdate::kUninitialised;
  const Eigen::Vector2d d = beacon_m - x_.head<2>();
  const double r2 = d.squaredNorm();
  if (!(r2 > 1e-12) || !std::isfinite(bearing_rad) || !(variance_rad2 > 0.0) || !std::isfinite(variance_rad2))
    return EkfUpdate::kDegenerate;
  // innovation of the bearing model and its variance S = H P H^T + R.
  const Eigen::RowVector3d h(d.y() / r2, -d.x() / r2, -1.0);
  const double innovation = WrapPi(bearing_rad - (std::atan2(d.y(), d.x()) - x_.z()));
  const double floor = options_.bearing_sigma_floor_rad;
  const double s = (h * p_ * h.transpose())(0, 0) + variance_rad2 + floor * floor;
  const double z = std::abs(innovation) / std::sqrt(s);
  if (normalised) *normalised = z;
  if (z > options_.gate_sigma) {
    ++gated_run_;
    return EkfUpdate::kGated;
  }
  gated_run_ = 0;
  // Joseph form keeps P symmetric and positive.
  const Eigen::Vector3d k = p_ * h.transpose() / s;
  x_ += k * innovation;
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity() - k * h;
  p_ = a * p_ * a.transpose() + k * (s - (h * p_ * h.transpose())(0, 0)) * k.transpose();
  return EkfUpdate::kAccepted;
}

}  // namespace beams
