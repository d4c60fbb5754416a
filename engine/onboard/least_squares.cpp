#include "least_squares.h"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "total.h"
#include "units.h"

namespace beams {

namespace {

// spots closer than this are one spot.
constexpr double kSameSpot_m = 1e-9;

// residual (measured - predicted) of one bearing, wrapped to [-pi, pi), and its gradient
// of the predicted bearing with respect to (x, y, heading).
double Residual(const Pose2& pose, const BearingObservation& o, Eigen::Vector3d* gradient) {
  const Eigen::Vector2d d = o.beacon_m - pose.pos_m;
  const double r2 = d.squaredNorm();
  if (gradient) *gradient = Eigen::Vector3d(d.y() / r2, -d.x() / r2, -1.0);
  return WrapPi(o.bearing_rad - (std::atan2(d.y(), d.x()) - pose.heading_rad));
}

// normal equations over the used observations: H = J^T W J, g = J^T W r, chi2 = r^T W r.
double Normal(const Pose2& pose, const std::vector<BearingObservation>& obs, const std::vector<bool>& use,
              Eigen::Matrix3d* h, Eigen::Vector3d* g) {
  if (h) h->setZero();
  if (g) g->setZero();
  double chi2 = 0.0;
  for (size_t i = 0; i < obs.size(); ++i) {
    if (!use[i]) continue;
    Eigen::Vector3d j;
    const double r = Residual(pose, obs[i], &j);
    const double w = 1.0 / obs[i].variance_rad2;
    chi2 += w * r * r;
    if (h) *h += w * j * j.transpose();
    if (g) *g += w * r * j;
  }
  return chi2;
}

Pose2 Moved(const Pose2& p, const Eigen::Vector3d& step) {
  Pose2 q;
  q.pos_m = p.pos_m + step.head<2>();
  q.heading_rad = WrapTwoPi(p.heading_rad + step.z());
  return q;
}

struct Fit {
  Pose2 pose;
  double chi2 = 0.0;
  Eigen::Matrix3d normal;  // H at pose over the used observations
  int iterations = 0;
  bool converged = false;
};

// the same bits: two poses whose normal equations are the same numbers.
bool Same(const Pose2& a, const Pose2& b) {
  return std::bit_cast<uint64_t>(a.pos_m.x()) == std::bit_cast<uint64_t>(b.pos_m.x()) &&
         std::bit_cast<uint64_t>(a.pos_m.y()) == std::bit_cast<uint64_t>(b.pos_m.y()) &&
         std::bit_cast<uint64_t>(a.heading_rad) == std::bit_cast<uint64_t>(b.heading_rad);
}

// Levenberg-Marquardt from `start` on the used observations.
Fit Refine(const Pose2& start, const std::vector<BearingObservation>& obs, const std::vector<bool>& use,
           const PoseOptions& opt) {
  Fit f;
  f.pose = start;
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  f.chi2 = Normal(f.pose, obs, use, &h, &g);
  double lambda = 1e-9;
  // the last trial refused: chi2 only decreases, so the same trial again is refused again.
  Pose2 refused;
  double refused_chi2 = 0.0;
  bool has_refused = false;
  for (f.iterations = 0; f.iterations < opt.max_iterations; ++f.iterations) {
    Eigen::Matrix3d a = h;
    a.diagonal() *= 1.0 + lambda;
    const Eigen::Vector3d step = a.ldlt().solve(g);
    if (!step.allFinite()) break;
    const Pose2 trial = Moved(f.pose, step);
    // the normal equations at the trial too: kept when it is taken (one atan2 per bearing).
    Eigen::Matrix3d trial_h;
    Eigen::Vector3d trial_g;
    const double chi2 = has_refused && Same(trial, refused) ? refused_chi2 : Normal(trial, obs, use, &trial_h, &trial_g);
    const double size = std::hypot(step.x(), step.y(), step.z());
    if (chi2 <= f.chi2) {
      f.pose = trial;
      f.chi2 = chi2;
      h = trial_h;
      g = trial_g;
      lambda = std::max(lambda * 0.1, 1e-15);
      if (size < opt.step_tolerance_m) {
        f.converged = true;
        break;
      }
    } else {
      refused = trial;
      refused_chi2 = chi2;
      has_refused = true;
      if (size < opt.step_tolerance_m) {
        f.converged = true;
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e12) break;
    }
  }
  f.normal = h;
  return f;
}

// the used observations fit: every |residual| within gate sigmas.
std::vector<bool> Gate(const Pose2& pose, const std::vector<BearingObservation>& obs, double gate) {
  std::vector<bool> in(obs.size());
  for (size_t i = 0; i < obs.size(); ++i)
    in[i] = std::abs(Residual(pose, obs[i], nullptr)) <= gate * std::sqrt(obs[i].variance_rad2);
  return in;
}

// an angle in degrees for a message, 0.1 deg.
std::string FormatDeg(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", RadToDeg(rad));
  return text;
}

int Count(const std::vector<bool>& v) { return static_cast<int>(std::count(v.begin(), v.end(), true)); }

// distinct beacon spots among the used observations, up to 3 (enough to decide).
int DistinctSpots(const std::vector<BearingObservation>& obs, const std::vector<bool>& use,
                  std::vector<Eigen::Vector2d>* spots) {
  spots->clear();
  for (size_t i = 0; i < obs.size(); ++i) {
    if (!use[i]) continue;
    bool fresh = true;
    for (const Eigen::Vector2d& s : *spots) fresh = fresh && (s - obs[i].beacon_m).norm() > kSameSpot_m;
    if (fresh) spots->push_back(obs[i].beacon_m);
  }
  return static_cast<int>(spots->size());
}

bool Collinear(const std::vector<Eigen::Vector2d>& spots) {
  if (spots.size() < 3) return true;
  double scale = 0.0;
  for (const Eigen::Vector2d& s : spots) scale = std::max(scale, (s - spots[0]).norm());
  // the spot farthest from spots[0] defines the line.
  size_t far = 0;
  for (size_t i = 1; i < spots.size(); ++i)
    if ((spots[i] - spots[0]).norm() >= scale) far = i;
  const Eigen::Vector2d u = (spots[far] - spots[0]) / scale;
  for (const Eigen::Vector2d& s : spots) {
    const Eigen::Vector2d d = s - spots[0];
    if (std::abs(u.x() * d.y() - u.y() * d.x()) > 1e-9 * scale) return false;
  }
  return true;
}

// smallest / largest eigenvalue of the information matrix scaled to a unit diagonal.
double Condition(const Eigen::Matrix3d& h) {
  const Eigen::Vector3d d = h.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::Matrix3d c = d.asDiagonal() * h * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev.maxCoeff() > 0.0)) return 0.0;
  return std::max(0.0, ev.minCoeff()) / ev.maxCoeff();
}

PoseEstimate Fail(PoseStatus status, std::string message, size_t n) {
  PoseEstimate e;
  e.status = status;
  e.message = std::move(message);
  e.inlier.assign(n, false);
  return e;
}

}  // namespace

bool PoseOptions::Validate(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations: expected >= 1");
  if (!(step_tolerance_m > 0.0)) return fail("step_tolerance_m: expected > 0");
  if (!(outlier_gate_sigma > 0.0)) return fail("outlier_gate_sigma: expected > 0");
  if (!(ellipse_k_sigma > 0.0)) return fail("ellipse_k_sigma: expected > 0");
  if (!(singular_condition > 0.0 && singular_condition < 1.0)) return fail("singular_condition: expected in (0, 1)");
  std::string total_why;
  if (!total.Validate(&total_why)) {
    if (why) *why = "total." + total_why;
    return false;
  }
  return true;
}

const char* ToString(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk: return "ok";
    case PoseStatus::kTooFewBearings: return "too_few_bearings";
    case PoseStatus::kInvalidInput: return "invalid_input";
    case PoseStatus::kCoincidentBeacons: return "coincident_beacons";
    case PoseStatus::kCollinear: return "collinear";
    case PoseStatus::kSingular: return "singular";
    case PoseStatus::kNoConvergence: return "no_convergence";
    case PoseStatus::kInconsistent: return "inconsistent";
  }
  return "invalid_input";
}

ErrorEllipse EllipseFromCovariance(const Eigen::Matrix2d& c, const Eigen::Vector2d& centre_m, double k_sigma) {
  ErrorEllipse e;
  e.centre_m = centre_m;
  e.k_sigma = k_sigma;
  // closed-form eigen decomposition of a symmetric 2x2 matrix.
  const double a = c(0, 0), b = 0.5 * (c(0, 1) + c(1, 0)), d = c(1, 1);
  const double mean = 0.5 * (a + d), half = std::hypot(0.5 * (a - d), b);
  const double l1 = mean + half, l2 = std::max(0.0, mean - half);
  e.semi_major_m = k_sigma * std::sqrt(std::max(0.0, l1));
  e.semi_minor_m = k_sigma * std::sqrt(l2);
  double angle = 0.5 * std::atan2(2.0 * b, a - d);
  if (angle <= -0.5 * kPi) angle += kPi;
  e.angle_rad = angle;
  return e;
}

Eigen::Matrix3d BearingInformation(const Pose2& pose, const std::vector<BearingObservation>& observations) {
  Eigen::Matrix3d h;
  Normal(pose, observations, std::vector<bool>(observations.size(), true), &h, nullptr);
  return h;
}

bool PredictCovariance(const Pose2& pose, const std::vector<BearingObservation>& observations,
                       Eigen::Matrix3d* covariance, double singular_condition) {
  if (observations.size() < 3) return false;
  const Eigen::Matrix3d h = BearingInformation(pose, observations);
  if (!(Condition(h) > singular_condition)) return false;
  *covariance = h.inverse();
  return covariance->allFinite();
}

PoseEstimate EstimatePose(const std::vector<BearingObservation>& obs, const PoseOptions& opt) {
  const size_t n = obs.size();
  std::string why;
  if (!opt.Validate(&why)) return Fail(PoseStatus::kInvalidInput, "pose options: " + why, n);
  if (n < 3)
    return Fail(PoseStatus::kTooFewBearings, "expected at least 3 bearings, found " + std::to_string(n), n);
  for (size_t i = 0; i < n; ++i) {
    const BearingObservation& o = obs[i];
    if (!o.beacon_m.allFinite() || !std::isfinite(o.bearing_rad))
      return Fail(PoseStatus::kInvalidInput, "bearing " + std::to_string(i) + ": expected finite numbers, found NaN or infinity", n);
    if (!(o.variance_rad2 > 0.0) || !std::isfinite(o.variance_rad2))
      return Fail(PoseStatus::kInvalidInput, "bearing " + std::to_string(i) + ": expected a finite variance > 0", n);
  }
  std::vector<bool> all(n, true);
  std::vector<Eigen::Vector2d> spots;
  if (DistinctSpots(obs, all, &spots) < 3)
    return Fail(PoseStatus::kCoincidentBeacons,
                "expected bearings to at least 3 distinct beacon spots, found " + std::to_string(spots.size()), n);

  // start: the ToTal fix of every triple of distinct spots; the best has the most bearings
  // within the gate, then the smallest chi2 over them (all bearings when not rejecting).
  const double gate = opt.reject_outliers ? opt.outlier_gate_sigma : INFINITY;
  bool found = false, inconsistent = false;
  Pose2 start;
  int best_count = -1;
  double best_chi2 = INFINITY;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      for (size_t k = j + 1; k < n; ++k) {
        const TotalResult t = Total({obs[i].beacon_m, obs[j].beacon_m, obs[k].beacon_m},
                                    {obs[i].bearing_rad, obs[j].bearing_rad, obs[k].bearing_rad}, opt.total);
        inconsistent = inconsistent || t.status == TotalStatus::kInconsistent;
        if (!t.ok()) continue;
        Pose2 p;
        p.pos_m = t.pos_m;
        p.heading_rad = t.heading_rad;
        // the gate and chi2 over the bearings within it, one residual each.
        int count = 0;
        double chi2 = 0.0;
        for (size_t m = 0; m < n; ++m) {
          const double r = Residual(p, obs[m], nullptr);
          if (!(std::abs(r) <= gate * std::sqrt(obs[m].variance_rad2))) continue;
          ++count;
          chi2 += 1.0 / obs[m].variance_rad2 * r * r;
        }
        if (count > best_count || (count == best_count && chi2 < best_chi2)) {
          best_count = count;
          best_chi2 = chi2;
          start = p;
          found = true;
        }
      }
    }
  }
  if (!found) {
    if (inconsistent)
      return Fail(PoseStatus::kInconsistent,
                  "no three bearings are of one pose: each triple's fix reprojects a bearing more than " +
                      FormatDeg(opt.total.max_residual_rad) + " deg off (a bearing off by 180 deg?)",
                  n);
    if (Collinear(spots))
      return Fail(PoseStatus::kCollinear, "the robot is on the line of collinear beacons: position not observable", n);
    return Fail(PoseStatus::kSingular, "the robot is on the circle through the beacons: position not observable", n);
  }

  // refine on the bearings that fit, re-gate at the refined pose, until the set settles.
  std::vector<bool> use = Gate(start, obs, gate);
  if (Count(use) < 3) use = all;
  Fit fit;
  int total_iterations = 0;
  bool settled = false;  // `use` is the set fit was refined on
  for (int round = 0; round < 4; ++round) {
    fit = Refine(start, obs, use, opt);
    total_iterations += fit.iterations;
    std::vector<bool> next = Gate(fit.pose, obs, gate);
    settled = next == use || Count(next) < 3;
    if (settled) break;
    use = std::move(next);
    start = fit.pose;
  }

  PoseEstimate e;
  e.pose = fit.pose;
  e.inlier = use;
  e.used = Count(use);
  e.iterations = total_iterations;
  e.chi2 = fit.chi2;
  Eigen::Matrix3d h = fit.normal;
  if (!settled) Normal(fit.pose, obs, use, &h, nullptr);
  DistinctSpots(obs, use, &spots);
  if (!(Condition(h) > opt.singular_condition)) {
    e.status = Collinear(spots) ? PoseStatus::kCollinear : PoseStatus::kSingular;
    e.message = e.status == PoseStatus::kCollinear
                    ? "the robot is on the line of collinear beacons: position not observable"
                    : "the robot is on the circle through the beacons: position not observable";
    return e;
  }
  e.covariance = h.inverse();
  e.ellipse = EllipseFromCovariance(e.covariance.topLeftCorner<2, 2>(), e.pose.pos_m, opt.ellipse_k_sigma);
  e.heading_sigma_rad = std::sqrt(std::max(0.0, e.covariance(2, 2)));
  if (!fit.converged) {
    e.status = PoseStatus::kNoConvergence;
    e.message = "Levenberg-Marquardt did not converge in " + std::to_string(opt.max_iterations) + " iterations";
    return e;
  }
  e.status = PoseStatus::kOk;
  e.message = "ok";
  for (size_t i = 0; i < n; ++i) {
    if (use[i]) continue;
    e.message += (e.message == "ok" ? "; rejected as not fitting: bearing " : ", bearing ") + std::to_string(i + 1) +
                 " (residual " + FormatDeg(Residual(fit.pose, obs[i], nullptr)) + " deg)";
  }
  return e;
}

}  // namespace beams
