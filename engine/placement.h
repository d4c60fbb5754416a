// Beacon placement (paper section V-B; docs/design.md "Who uses it"): choose where N beacons go
// inside an allowed region (the EUROBOT supports' band just outside the table, a simple
// polygon, or a list of candidate spots) to minimise the worst case, the 95th percentile or
// the mean of the precision map (engine/precision_map.h), under two constraints everywhere
// on the table: at least 3 beacons in range, and no two beacons' windows merging (their
// angular separation under the sum of the half windows plus the decoder's separation
// timeout: their codes would collide) or coming closer than the collision margin (1 deg by
// default, kDefaultCollisionMargin_rad; 0 allowed). Deterministic: coordinate descent over a fixed
// candidate set from fixed starts, then a shrinking pattern search (a short candidate list,
// at most 5000 combinations, is searched whole); the start placement is kept unless
// something feasible and better is found on the fine grid.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/precision_map.h"
#include "engine/progress.h"
#include "engine/scene.h"

namespace beams {

// the region of a placement definition is usable: false with the reason otherwise.
bool ValidateRegion(const PlacementDef& def, std::string* why);

// is p inside the allowed region (within 1e-9 m)?
bool InRegion(const SceneDef& scene, const PlacementDef& def, const Eigen::Vector2d& p);

struct PlacementOptions {
  PlacementObjective objective = PlacementObjective::kP95;
  int beacons = 0;               // 0: as many as the scene has
  double search_grid_m = 0.05;   // map cell during the search
  double final_grid_m = 0.01;    // map cell of the reported numbers
  double candidate_step_m = 0.1;   // spacing of the candidate spots in a band or polygon
  int max_sweeps = 6;            // coordinate-descent sweeps per start
  int starts = 4;                // deterministic starting placements besides the scene's
  double collision_margin_rad = kDefaultCollisionMargin_rad;  // keep every pair's bearing gap this far above the collision limit (0 allowed)
  int threads = 1;               // worker threads (0: every hardware thread); the result is the same on any

  bool Validate(std::string* why) const;
};

// the options a scene asks for (its "placement" section).
PlacementOptions PlacementOptionsFrom(const SceneDef& scene);

// what one placement gives.
struct PlacementScore {
  bool feasible = false;
  std::string violation;          // the first constraint broken, for humans
  double objective_mm = 0.0;      // the chosen objective (flagged cells count as singular_sigma_m)
  PrecisionSummary summary;       // on the grid it was scored on
  double min_separation_margin_rad = 0.0;  // worst (separation - collision limit) on the table
  int min_visible = 0;            // fewest beacons in range anywhere on the table
  bool circle_crosses_table = false;  // 3 beacons whose circle crosses the table (singular there)
};

// constraints and objective of one placement on a grid of `grid_m` (plus the table border
// every mm for collisions); with kMax and 3 beacons whose circle crosses the table, the
// objective is singular_sigma_m. On `threads` threads (0: every hardware thread).
PlacementScore ScorePlacement(const SceneDef& scene, const std::vector<Eigen::Vector2d>& beacons_m,
                              PlacementObjective objective, double grid_m,
                              double collision_margin_rad = kDefaultCollisionMargin_rad,
                              int threads = 1);

enum class PlacementStatus { kOk, kInvalidRegion, kInvalidOptions, kNoFeasible };
const char* ToString(PlacementStatus status);

struct PlacementResult {
  PlacementStatus status = PlacementStatus::kOk;
  std::string message;
  PlacementScore original;                // the scene's own beacons, as they are
  std::vector<Eigen::Vector2d> start_m;   // the starting placement (the scene's, completed to N)
  std::vector<Eigen::Vector2d> best_m;    // the optimum (== start when nothing beat it)
  PlacementScore start;                   // both on options.final_grid_m
  PlacementScore best;
  int evaluations = 0;                    // maps computed during the search
  double seconds = 0.0;
  bool stopped = false;                   // the progress callback asked to stop: best is the best so far
};

// optimise the placement of the scene's beacons under scene.placement's region.
// `progress` (engine/progress.h) counts the starting placements searched; when it returns
// false the search stops and the result is the best placement found so far.
PlacementResult OptimizePlacement(const SceneDef& scene, const PlacementOptions& options, const ProgressFn& progress = {});

// the scene with its beacons moved to `beacons_m` (codes and powers kept, new beacons
// get the next free code of the family).
SceneDef WithBeacons(const SceneDef& scene, const std::vector<Eigen::Vector2d>& beacons_m);

}  // namespace beams
