// Predicted positioning error over the table (paper sections V-B and VII-F; docs/design.md
// "Positioning"). For each cell centre, the information matrix of the bearings to every
// usable beacon is summed in closed form (3x3: x, y, heading); a beacon is usable when it
// is in range (engine/optics.h HalfWindow_rad > 0) and its window does not merge with
// another beacon's (code collision: angular separation under the sum of the half windows
// plus the decoder's separation timeout). The per-bearing variance is the scene's model
// (engine/statistics.h BearingVariance_rad2: the code's bound p0 phi0^2 / 6 of eq. 22 or its
// exact variance under the receiver, plus the natural noise), or the scene's fixed sigma
// (positioning.bearing_sigma_deg). The bias a bearing keeps after the scene's correction
// (engine/pose.h RemainingBias_rad) enters as the systematic term s s^T of the pose shift it
// makes (SystematicShift, AddSystematic): the same error `beams locate` reports.
//
// The map's scalar: the 1-sigma semi-major axis of the position error ellipse, in mm
// (the heading being estimated too, i.e. the position block of the full 3x3 inverse, plus
// the systematic term); next to it the RMS position error sqrt(trace) of that block and the
// 1-sigma heading error in degrees. Cells with fewer than 3 usable beacons or a
// singular geometry (the robot on the circle through the beacons, or a semi-major axis
// above PositioningDef::singular_sigma_m) are flagged and hold NaN, never a huge number.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/scene.h"

namespace beams {

class ThreadPool;

// bit flags of one cell.
enum PrecisionCellFlag : uint8_t {
  kCellOk = 0,
  kCellTooFewBeacons = 1,  // fewer than 3 usable beacons (range, collisions)
  kCellSingular = 2,       // information matrix singular or sigma above singular_sigma_m
  kCellCollision = 4,      // two beacons' windows merge here (both dropped from the cell)
};

struct PrecisionMapOptions {
  double cell_m = 0.01;           // grid step (square cells over the table)
  double threshold_m = 0.005;     // summary: share of the table with a semi-major axis under this
  double singular_sigma_m = 1.0;  // a 1-sigma semi-major axis above this is flagged singular
  double bearing_sigma_rad = 0.0;  // > 0: one sigma for every bearing (overrides the model)
  double collision_margin_rad = 0.0;  // a pair closer than the collision limit plus this collides

  bool Validate(std::string* why) const;
};

// the options a scene asks for (its "positioning" section).
PrecisionMapOptions PrecisionMapOptionsFrom(const SceneDef& scene);

struct PrecisionSummary {
  int cells = 0;             // nx * ny
  int valid_cells = 0;       // not flagged too-few or singular
  int too_few_cells = 0;
  int singular_cells = 0;
  int collision_cells = 0;
  double mean_mm = 0.0;      // over valid cells (NaN when none)
  double p95_mm = 0.0;       // 95th percentile over valid cells (nearest rank)
  double max_mm = 0.0;
  double rms_mean_mm = 0.0;  // mean RMS position error over valid cells
  double threshold_mm = 0.0;
  double share_under_threshold = 0.0;  // valid cells <= threshold, over ALL cells
  double heading_mean_deg = 0.0;
  double heading_p95_deg = 0.0;
  double heading_max_deg = 0.0;
};

// row-major grid: cell (i, j) has centre origin + ((i + 0.5) cell, (j + 0.5) cell) and
// index j * nx + i (j along y).
struct PrecisionMap {
  Eigen::Vector2d origin_m{0.0, 0.0};  // lower-left corner of cell (0, 0)
  double cell_m = 0.01;
  int nx = 0;
  int ny = 0;
  std::vector<double> values_mm;         // 1-sigma semi-major axis (NaN when flagged)
  std::vector<double> rms_mm;            // RMS position error, sqrt(trace) (NaN when flagged)
  std::vector<double> heading_deg;       // 1-sigma heading error (NaN when flagged)
  std::vector<uint8_t> flags;            // PrecisionCellFlag bits
  PrecisionSummary summary;

  Eigen::Vector2d CellCentre(int i, int j) const {
    return origin_m + cell_m * Eigen::Vector2d(i + 0.5, j + 0.5);
  }
};

// the per-cell prediction, reusable without allocation (the placement optimiser calls it
// thousands of times with moved beacons): tables of weight and half window vs distance
// per beacon, built once (spread over `pool` when given: the same tables on any number of
// threads). At most 64 beacons per cell are considered.
class PrecisionEvaluator {
 public:
  PrecisionEvaluator(const SceneDef& scene, const PrecisionMapOptions& options, ThreadPool* pool = nullptr);

  // one cell at `p` with the beacons at `beacons_m` (as many as the scene has, same order):
  // returns the flags and writes the semi-major axis (m), heading sigma (rad) and, when
  // asked, the RMS position error sqrt(trace of the position covariance) (m).
  uint8_t Cell(const Eigen::Vector2d& p, const Eigen::Vector2d* beacons_m, double* semi_major_m,
               double* heading_sigma_rad, double* rms_m = nullptr) const;
  // the whole grid over the table into *map (buffers reused), summary included; the rows
  // spread over `pool` when given (the same numbers on any number of threads).
  void Compute(const Eigen::Vector2d* beacons_m, PrecisionMap* map, ThreadPool* pool = nullptr) const;

  // the variance model of beacon b at a distance, from the table (linear interpolation
  // over 8192 samples up to the range: within 1e-5 relative of ObservationVariance_rad2
  // below 95 % of the range for the bound, 3e-3 for the exact model); infinite out of range.
  double Variance_rad2(int b, double distance_m) const;
  int beacons() const { return static_cast<int>(max_range_m_.size()); }
  const PrecisionMapOptions& options() const { return options_; }

 private:
  // interpolated weight 1 / variance and half window of beacon b in range.
  double Weight(int b, double distance_m, double* half_rad) const;
  // interpolated remaining bias of beacon b in range (0 without a bias table).
  double Bias(int b, double distance_m) const;

  PrecisionMapOptions options_;
  int nx_ = 0, ny_ = 0;
  double separation_rad_ = 0.0;
  std::vector<double> max_range_m_;
  std::vector<double> max_half_rad_;                // widest half window (at the lens)
  std::vector<double> pair_cos_;                    // cos of the widest merging gap, per pair
  std::vector<double> table_step_m_;
  std::vector<std::vector<double>> weight_table_;   // per beacon: 1 / variance at k * step
  std::vector<std::vector<double>> half_table_;     // per beacon: half window at k * step
  std::vector<std::vector<double>> bias_table_;     // per beacon: remaining bias at k * step (empty: none)
  bool independent_bias_ = false;  // calibrated: each bearing's left bias has its own unknown sign
  mutable std::vector<double> scratch_;
};

// the map of a scene with its own beacons, on `threads` threads (0: every hardware thread).
PrecisionMap ComputePrecisionMap(const SceneDef& scene, const PrecisionMapOptions& options, int threads = 1);

// summary statistics of a computed grid (used by Compute).
PrecisionSummary Summarise(const PrecisionMap& map, double threshold_m, std::vector<double>* scratch);

}  // namespace beams
