// The JSON documents of `beams locate` and `beams track` (--format json), as text, for the
// commands and for the Python module (python/beams_module.cpp), which hands them out as
// dicts: one writer, the same numbers everywhere. Full precision, null when a value does
// not exist (engine/number_format.h FormatJson).
#pragma once

#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <string>

#include "engine/pose.h"
#include "engine/simulate.h"
#include "engine/onboard/units.h"
#include "engine/track.h"

namespace beams::cli {

// one JSON Lines record of `beams locate`: a robot's turn, its estimate against the truth
// (`bearings`: the turn's accepted bearings), no newline.
std::string LocateJson(const SceneDef& scene, const TurnRecord& rec, const PoseEstimate& e, int bearings);

// per robot: how often the reported uncertainty holds the truth (docs/positioning.md
// "Coverage"): the k-sigma ellipse (chi-square, 2 degrees of freedom) and heading interval.
struct LocateCoverage {
  // the nominal shares for k = 1, 2: 1 - exp(-k^2/2) for the ellipse, erf(k / sqrt 2) for
  // the heading.
  static inline const double kNominalEllipse[2] = {1.0 - std::exp(-0.5), 1.0 - std::exp(-2.0)};
  static inline const double kNominalHeading[2] = {std::erf(1.0 / std::sqrt(2.0)), std::erf(2.0 / std::sqrt(2.0))};

  int64_t turns = 0;
  int64_t fixes = 0;
  int64_t ellipse[2] = {0, 0};  // k = 1, 2
  int64_t heading[2] = {0, 0};
  double error_mm_sum = 0.0;
  double error_mm2_sum = 0.0;  // squared position errors: the RMS error `beams map` predicts

  void Add(const PoseEstimate& e, const Pose2& truth) {
    ++turns;
    if (!e.ok()) return;
    ++fixes;
    const Eigen::Vector2d err = e.pose.pos_m - truth.pos_m;
    error_mm_sum += 1e3 * err.norm();
    error_mm2_sum += 1e6 * err.squaredNorm();
    const double m2 = err.dot(e.covariance.topLeftCorner<2, 2>().inverse() * err);
    const double h = std::abs(WrapPi(e.pose.heading_rad - truth.heading_rad)) / e.heading_sigma_rad;
    for (int k = 1; k <= 2; ++k) {
      ellipse[k - 1] += m2 <= k * k ? 1 : 0;
      heading[k - 1] += h <= k ? 1 : 0;
    }
  }
};

// one line of `beams locate --summary --format json`: robot `robot`'s coverage, no newline.
std::string LocateSummaryJson(const SceneDef& scene, size_t robot, const LocateCoverage& c);

// the whole `beams track --format json` document: per-turn records, per-robot and overall
// summaries, with a final newline.
std::string TrackJson(const SceneDef& scene, const TrackResult& r);

}  // namespace beams::cli
