#include "workbench/render/scene_frame.h"

#include "engine/sweep.h"

namespace beams::render {

namespace {

// the accepted bearings of one turn, with the model's variance for each beacon.
std::vector<BearingObservation> AcceptedBearings(const SceneDef& scene, const TurnRecord& rec) {
  std::vector<BearingObservation> out;
  for (const Observation& o : rec.observations) {
    if (o.status != ObservationStatus::kOk) continue;
    BearingObservation b;
    b.beacon = o.beacon;
    b.beacon_m = scene.beacons[static_cast<size_t>(o.beacon)].pos_m;
    b.bearing_rad = o.phi_c_rad;
    b.variance_rad2 = ObservationVariance_rad2(scene, o.beacon, o.truth.distance_m);
    out.push_back(b);
  }
  return out;
}

}  // namespace

bool FrameOptions::Validate(std::string* why) const {
  if (turns < 1 || turns > 100000) {
    if (why) *why = "turns: expected 1..100000, found " + std::to_string(turns);
    return false;
  }
  if (!(ellipse_k_sigma > 0.0 && ellipse_k_sigma <= 10.0)) {
    if (why) *why = "ellipse_k_sigma: expected a number in (0, 10]";
    return false;
  }
  return true;
}

FrameOptions FrameOptionsFrom(const SceneDef& scene) {
  FrameOptions o;
  o.turns = scene.render.turns;
  o.ellipse_k_sigma = scene.render.ellipse_k_sigma;
  return o;
}

SceneFrame BuildSceneFrame(const SceneDef& scene, const FrameOptions& options) {
  SceneFrame frame;
  frame.scene = scene;
  frame.options = options;
  const SceneDef& s = frame.scene;
  PoseOptions pose_options;
  pose_options.ellipse_k_sigma = options.ellipse_k_sigma;
  pose_options.outlier_gate_sigma = s.positioning.outlier_gate_sigma;
  for (size_t r = 0; r < s.robots.size(); ++r) {
    RobotFrame rf;
    rf.robot = static_cast<int>(r);
    const Pose2& pose = s.robots[r].pose;
    rf.views = ViewBeacons(s, pose);
    // the robot stands still: every turn at its pose.
    RobotRun run(s, rf.robot);
    std::vector<TurnRecord> done;
    for (int t = 0; t < options.turns; ++t) run.Step(pose, &done);
    run.Finish(&done);
    for (TurnRecord& rec : done)
      if (rec.turn < options.turns) rf.turns.push_back(std::move(rec));
    if (options.estimates) {
      for (const TurnRecord& rec : rf.turns) {
        const std::vector<BearingObservation> obs = AcceptedBearings(s, rec);
        if (obs.size() < 3) {
          ++rf.failed_estimates;
          continue;
        }
        PoseEstimate est = EstimatePose(obs, pose_options);
        if (est.ok()) rf.estimates.push_back(std::move(est));
        else ++rf.failed_estimates;
      }
      Eigen::Matrix3d cov;
      const std::vector<BearingObservation> predicted = PredictedObservations(s, pose);
      if (predicted.size() < 3) {
        rf.predicted_status = PoseStatus::kTooFewBearings;
      } else if (!PredictCovariance(pose, predicted, &cov)) {
        rf.predicted_status = PoseStatus::kSingular;
      } else {
        rf.has_ellipse = true;
        rf.ellipse = EllipseFromCovariance(cov.topLeftCorner<2, 2>(), pose.pos_m, options.ellipse_k_sigma);
      }
    }
    frame.robots.push_back(std::move(rf));
  }
  if (options.precision_map) {
    frame.map = ComputePrecisionMap(s, PrecisionMapOptionsFrom(s));
    frame.has_map = true;
  }
  return frame;
}

}  // namespace beams::render
