#include "engine/pose.h"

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
  return BearingVariance_rad2(scene, beacon, distance_m);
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

std::vector<BearingObservation> TurnObservations(const SceneDef& scene, const TurnRecord& turn, double distance_m) {
  std::vector<BearingObservation> out;
  auto add = [&](const Detection& d) {
    if (d.status != DetectionStatus::kAccepted || d.id < 0 || d.id >= static_cast<int>(scene.beacons.size())) return;
    BearingObservation o;
    o.beacon = d.id;
    o.beacon_m = scene.beacons[static_cast<size_t>(d.id)].pos_m;
    o.bearing_rad = d.phi_b_rad;
    o.variance_rad2 = ObservationVariance_rad2(scene, d.id, distance_m);
    out.push_back(o);
  };
  for (const Observation& o : turn.observations)
    if (o.status == ObservationStatus::kOk || o.status == ObservationStatus::kWrong) add(o.detection);
  for (const Detection& d : turn.unmatched) add(d);
  return out;
}

PoseOptions PoseOptionsFrom(const SceneDef& scene) {
  PoseOptions o;
  o.outlier_gate_sigma = scene.positioning.outlier_gate_sigma;
  o.ellipse_k_sigma = scene.positioning.ellipse_k_sigma;
  return o;
}

PoseEstimate LocateTurn(const SceneDef& scene, const TurnRecord& turn, const PoseOptions& options) {
  const double nominal = 0.5 * std::hypot(scene.table.width_m, scene.table.height_m);
  std::vector<BearingObservation> obs = TurnObservations(scene, turn, nominal);
  // a beacon out of range at the nominal distance still has a finite variance from its fix.
  for (BearingObservation& o : obs)
    if (!std::isfinite(o.variance_rad2)) o.variance_rad2 = ObservationVariance_rad2(scene, o.beacon, 0.0);
  PoseEstimate first = EstimatePose(obs, options);
  if (!first.ok()) return first;
  for (BearingObservation& o : obs) {
    const double v = ObservationVariance_rad2(scene, o.beacon, (o.beacon_m - first.pose.pos_m).norm());
    if (std::isfinite(v)) o.variance_rad2 = v;
  }
  return EstimatePose(obs, options);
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
