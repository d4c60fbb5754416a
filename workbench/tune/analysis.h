// What `beams tune` shows about the scene being edited: the frame of
// the scene layer (workbench/render/scene_frame.h: turns, rays, ellipses, heatmap) kept up
// to date incrementally — the robots' turns are simulated again only when a beacon, a
// robot or the optics changed, the precision map (engine/precision_map.h) only when the
// beacons or the optics changed — and the HUD numbers: worst / 95 % / mean predicted
// 1-sigma position error over the table (the same map as `beams map`), beacons in range of
// each robot and code collisions (engine/sweep.h PairsInRange). While a drag is going on
// the map may be computed on a coarser grid; the HUD says which grid it shows.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/scene.h"
#include "workbench/render/scene_frame.h"

namespace beams::tune {

struct AnalysisOptions {
  double coarse_cell_m = 0.04;  // the map's cell while dragging
  int drag_turns = 0;           // > 0: fewer simulated turns while dragging
};

struct RobotHud {
  std::string name;
  int visible = 0;   // beacons in range of the robot
  int beacons = 0;
  std::vector<std::pair<int, int>> collisions;  // beacon pairs whose windows merge at the robot
};

struct Hud {
  bool has_map = false;
  bool coarse = false;       // the map is the coarse one (a drag is going on)
  double cell_mm = 0.0;
  PrecisionSummary summary;  // worst = max_mm, 95 % = p95_mm, mean = mean_mm
  int no_fix_cells = 0;            // cells without a fix (fewer than 3 usable beacons, singular)
  int no_fix_collision_cells = 0;  // of those, the cells where two beacons' windows merge
  std::vector<RobotHud> robots;

  // "worst 12.3 mm  95 % 5.12 mm  mean 2.31 mm", the HUD's first line; with cells that
  // have no fix, "worst 12.3 mm + no fix in 412 cells (300 where codes collide)  ...".
  std::string ErrorLine() const;
  // one line per robot: "R1 sees 3/3 beacons, no collision".
  std::string RobotLine(const SceneDef& scene, size_t robot) const;
};

class FrameCache {
 public:
  explicit FrameCache(AnalysisOptions options = {}) : options_(options) {}

  // bring the frame up to date with `scene`; `touched` (workbench/tune/session.h) says
  // what changed since the last call, `dragging` asks for the coarse map.
  const render::SceneFrame& Update(const SceneDef& scene, unsigned touched, bool dragging);
  const render::SceneFrame& frame() const { return frame_; }
  const Hud& hud() const { return hud_; }
  // work done by the last Update (tests, bench).
  bool last_simulated() const { return last_simulated_; }
  bool last_mapped() const { return last_mapped_; }

 private:
  AnalysisOptions options_;
  render::SceneFrame frame_;
  Hud hud_;
  bool has_frame_ = false;
  bool map_coarse_ = false;
  bool robots_coarse_ = false;
  bool last_simulated_ = false;
  bool last_mapped_ = false;
};

}  // namespace beams::tune
