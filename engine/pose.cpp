#include "engine/pose.h"

#include <Eigen/LU>
#include <cmath>

#include "engine/optics.h"
#include "engine/statistics.h"
#include "engine/sweep.h"
#include "engine/onboard/total.h"
#include "engine/onboard/units.h"

namespace beams {

double ObservationVariance_rad2(const SceneDef& scene, int beacon, double distance_m) {
  const double sigma = scene.positioning.bearing_sigma_rad;
  if (sigma > 0.0) {
    const BeaconDef& b = scene.beacons[static_cast<size_t>(beacon)];
    if (HalfWindow_rad(scene.sensor, b.power_w, distance_m) <= 0.0) return INFINITY;
    return sigma * sigma;
  }
  const double v = BearingVariance_rad2(scene, beacon, distance_m);
  if (scene.positioning.bias_correction != BiasCorrection::kCalibration || !std::isfinite(v)) return v;
  // the correction c(Phi_w) moves with the window's edge noise: var(Phi_b - c(Phi_w)) =
  // var(Phi_b) - 2 c' cov(Phi_b, Phi_w) + c'^2 var(Phi_w), cov = (sf^2 - sr^2) / 2.
  const BeaconDef& b = scene.beacons[static_cast<size_t>(beacon)];
  const double window = 2.0 * HalfWindow_rad(scene.sensor, b.power_w, distance_m);
  const BiasCorrectionResult c = Correct(scene.sensor.calibration, b.code, window);
  if (!c.ok()) return v;
  const double sr = RiseSigma_rad(scene.sensor, window), sf = FallSigma_rad(scene.sensor, window);
  return v - c.slope * (sf * sf - sr * sr) + c.slope * c.slope * (sr * sr + sf * sf);
}

std::vector<BearingObservation> PredictedObservations(const SceneDef& scene, const Pose2& pose) {
  const std::vector<BeaconView> views = ViewBeacons(scene, pose);
  std::vector<bool> merged(views.size(), false);
  for (const ViewPair& p : PairsInRange(views, SeparationAngle_rad(scene.sensor)))
    if (p.merge()) merged[static_cast<size_t>(p.a)] = merged[static_cast<size_t>(p.b)] = true;
  std::vector<BearingObservation> out;
  for (size_t i = 0; i < views.size(); ++i) {
    const BeaconView& v = views[i];
    if (!v.in_range() || merged[i]) continue;
    BearingObservation o;
    o.beacon_m = scene.beacons[i].pos_m;
    o.bearing_rad = v.bearing_rad;
    o.variance_rad2 = ObservationVariance_rad2(scene, static_cast<int>(i), v.distance_m);
    o.beacon = static_cast<int>(i);
    out.push_back(o);
  }
  return out;
}

namespace {

// TurnObservations, and the bias each bearing keeps after CorrectBearing.
std::vector<BearingObservation> Observations(const SceneDef& scene, const TurnRecord& turn, double distance_m,
                                             std::vector<double>* remaining_rad) {
  std::vector<BearingObservation> out;
  auto add = [&](const Detection& d) {
    if (d.status != DetectionStatus::kAccepted || d.id < 0 || d.id >= static_cast<int>(scene.beacons.size())) return;
    const CorrectedBearing c = CorrectBearing(scene, d);
    BearingObservation o;
    o.beacon = d.id;
    o.beacon_m = scene.beacons[static_cast<size_t>(d.id)].pos_m;
    o.bearing_rad = c.bearing_rad;
    o.variance_rad2 = ObservationVariance_rad2(scene, d.id, distance_m);
    out.push_back(o);
    if (remaining_rad) remaining_rad->push_back(c.remaining_bias_rad);
  };
  for (const Observation& o : turn.observations)
    if (o.status == ObservationStatus::kOk || o.status == ObservationStatus::kWrong) add(o.detection);
  for (const Detection& d : turn.unmatched) add(d);
  return out;
}

}  // namespace

std::vector<BearingObservation> TurnObservations(const SceneDef& scene, const TurnRecord& turn, double distance_m) {
  return Observations(scene, turn, distance_m, nullptr);
}

PoseOptions PoseOptionsFrom(const SceneDef& scene) {
  PoseOptions o;
  o.outlier_gate_sigma = scene.positioning.outlier_gate_sigma;
  o.ellipse_k_sigma = scene.positioning.ellipse_k_sigma;
  return o;
}

double RemainingBias_rad(const SceneDef& scene, int beacon, double distance_m) {
  if (scene.positioning.bearing_sigma_rad > 0.0) return 0.0;
  switch (scene.positioning.bias_correction) {
    case BiasCorrection::kModel: return 0.0;
    case BiasCorrection::kNone: return BearingBias_rad(scene, beacon, distance_m);
    case BiasCorrection::kCalibration: break;
  }
  const BeaconDef& b = scene.beacons[static_cast<size_t>(beacon)];
  const double window = 2.0 * HalfWindow_rad(scene.sensor, b.power_w, distance_m);
  const BiasCorrectionResult r = Correct(scene.sensor.calibration, b.code, window);
  return r.ok() ? r.bias_sigma_rad : BearingBias_rad(scene, beacon, distance_m);
}

CorrectedBearing CorrectBearing(const SceneDef& scene, const Detection& d) {
  CorrectedBearing c;
  c.bearing_rad = d.phi_b_rad;
  if (scene.positioning.bias_correction != BiasCorrection::kCalibration || d.id < 0 ||
      d.id >= static_cast<int>(scene.beacons.size()))
    return c;
  const Code& code = scene.beacons[static_cast<size_t>(d.id)].code;
  const BiasCorrectionResult r = Correct(scene.sensor.calibration, code, d.phi_w_rad);
  c.status = r.status;
  if (r.ok()) {
    c.bearing_rad = WrapTwoPi(d.phi_b_rad - r.bias_rad);
    c.remaining_bias_rad = r.bias_sigma_rad;
    return c;
  }
  // refused: the bias stays, as large as at the nearer end of the calibration.
  if (const CodeCalibration* t = scene.sensor.calibration.Find(code); t != nullptr && !t->knots.empty()) {
    const CalibrationKnot& end = d.phi_w_rad < t->knots.front().window_rad ? t->knots.front() : t->knots.back();
    c.remaining_bias_rad = std::abs(end.bias_rad) + end.bias_sigma_rad;
  }
  return c;
}

double PoseBearing_rad(const SceneDef& scene, const Observation& o) {
  const Detection& d = o.detection;
  switch (scene.positioning.bias_correction) {
    case BiasCorrection::kNone: return d.phi_b_rad;
    case BiasCorrection::kModel:
      return o.beacon >= 0 && o.in_range ? WrapTwoPi(d.phi_b_rad - BearingBias_rad(scene, o.beacon, o.truth.distance_m))
                                         : d.phi_b_rad;
    case BiasCorrection::kCalibration: break;
  }
  return CorrectBearing(scene, d).bearing_rad;
}

Eigen::Vector3d SystematicShift(const Pose2& pose, const std::vector<BearingObservation>& observations,
                                const std::vector<double>& bias_rad, const std::vector<bool>& use) {
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  bool any = false;
  for (size_t i = 0; i < observations.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const BearingObservation& o = observations[i];
    const Eigen::Vector2d d = o.beacon_m - pose.pos_m;
    const double r2 = d.squaredNorm();
    if (!(r2 > 0.0) || !(o.variance_rad2 > 0.0)) continue;
    const Eigen::Vector3d j(d.y() / r2, -d.x() / r2, -1.0);
    info += j * j.transpose() / o.variance_rad2;
    rhs += j * bias_rad[i] / o.variance_rad2;
    any = any || bias_rad[i] != 0.0;
  }
  if (!any) return Eigen::Vector3d::Zero();
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(info);
  if (!lu.isInvertible()) return Eigen::Vector3d::Zero();
  return lu.solve(rhs);
}

void AddSystematic(const Eigen::Vector3d& shift, PoseEstimate* e) {
  if (shift.isZero(0.0)) return;
  e->covariance += shift * shift.transpose();
  e->ellipse = EllipseFromCovariance(e->covariance.topLeftCorner<2, 2>(), e->pose.pos_m, e->ellipse.k_sigma);
  e->heading_sigma_rad = std::sqrt(e->covariance(2, 2));
}

void AddSystematicSpread(const Pose2& pose, const std::vector<BearingObservation>& observations,
                         const std::vector<double>& bias_rad, const std::vector<bool>& use, PoseEstimate* e) {
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  std::vector<double> one(bias_rad.size(), 0.0);
  for (size_t i = 0; i < bias_rad.size(); ++i) {
    if (bias_rad[i] == 0.0 || (!use.empty() && !use[i])) continue;
    one[i] = bias_rad[i];
    const Eigen::Vector3d s = SystematicShift(pose, observations, one, use);
    one[i] = 0.0;
    spread += s * s.transpose();
  }
  if (spread.isZero(0.0)) return;
  e->covariance += spread;
  e->ellipse = EllipseFromCovariance(e->covariance.topLeftCorner<2, 2>(), e->pose.pos_m, e->ellipse.k_sigma);
  e->heading_sigma_rad = std::sqrt(e->covariance(2, 2));
}

PoseEstimate LocateTurn(const SceneDef& scene, const TurnRecord& turn, const PoseOptions& options) {
  const double nominal = 0.5 * std::hypot(scene.table.width_m, scene.table.height_m);
  std::vector<double> remaining;
  std::vector<BearingObservation> obs = Observations(scene, turn, nominal, &remaining);
  // a beacon out of range at the nominal distance still has a finite variance from its fix.
  for (BearingObservation& o : obs)
    if (!std::isfinite(o.variance_rad2)) o.variance_rad2 = ObservationVariance_rad2(scene, o.beacon, 0.0);
  PoseEstimate first = EstimatePose(obs, options);
  if (!first.ok()) return first;
  const bool correct = scene.positioning.bias_correction == BiasCorrection::kModel;
  const bool calibrated = scene.positioning.bias_correction == BiasCorrection::kCalibration;
  std::vector<double> left(obs.size(), 0.0);
  for (size_t i = 0; i < obs.size(); ++i) {
    BearingObservation& o = obs[i];
    const double distance_m = (o.beacon_m - first.pose.pos_m).norm();
    const double v = ObservationVariance_rad2(scene, o.beacon, distance_m);
    if (std::isfinite(v)) o.variance_rad2 = v;
    if (correct) o.bearing_rad = WrapTwoPi(o.bearing_rad - BearingBias_rad(scene, o.beacon, distance_m));
    if (!calibrated) left[i] = RemainingBias_rad(scene, o.beacon, distance_m);
  }
  if (calibrated) left = remaining;
  PoseEstimate e = EstimatePose(obs, options);
  if (!e.ok()) return e;
  if (calibrated) AddSystematicSpread(e.pose, obs, left, e.inlier, &e);
  else AddSystematic(SystematicShift(e.pose, obs, left, e.inlier), &e);
  return e;
}

BearingFix FixFromBearings(const std::vector<BearingObservation>& observations) {
  BearingFix fix;
  if (observations.size() == 3) {
    const std::vector<BearingObservation>& o = observations;
    const TotalResult t = Total({o[0].beacon_m, o[1].beacon_m, o[2].beacon_m}, {o[0].bearing_rad, o[1].bearing_rad, o[2].bearing_rad});
    fix.method = "total";
    fix.ok = t.ok();
    fix.status = ToString(t.status);
    fix.message = t.message;
    if (fix.ok) {
      fix.pose = Pose2{t.pos_m, t.heading_rad};
      fix.reliability = t.reliability;
    }
    return fix;
  }
  const PoseEstimate e = EstimatePose(observations);
  fix.method = "least_squares";
  fix.ok = e.ok();
  fix.status = ToString(e.status);
  fix.message = e.message;
  if (fix.ok) fix.pose = e.pose;
  return fix;
}

}  // namespace beams
