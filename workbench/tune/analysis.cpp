#include "workbench/tune/analysis.h"

#include <cmath>
#include <cstdio>

#include "engine/number_format.h"
#include "engine/pose.h"
#include "engine/precision_map.h"
#include "engine/sweep.h"
#include "engine/onboard/units.h"
#include "workbench/tune/session.h"

namespace beams::tune {

namespace {

// the HUD's millimetres: two decimals (10 um), "-" when there is no value.
std::string Mm(double v) { return std::isfinite(v) ? FormatFixed(v, 2) : "-"; }

RobotHud RobotNumbers(const SceneDef& s, const render::RobotFrame& rf) {
  RobotHud h;
  h.name = s.robots[static_cast<size_t>(rf.robot)].name;
  h.beacons = static_cast<int>(rf.views.size());
  const double sep = SeparationAngle_rad(s.sensor);
  for (const BeaconView& v : rf.views) h.visible += v.in_range() ? 1 : 0;
  for (const ViewPair& p : PairsInRange(rf.views, sep))
    if (p.merge()) h.collisions.emplace_back(p.a, p.b);
  return h;
}

}  // namespace

std::string Hud::ErrorLine() const {
  if (!has_map) return "no precision map";
  const PrecisionSummary& s = summary;
  std::string worst = "worst " + Mm(s.max_mm) + " mm";
  if (no_fix_cells > 0)
    worst += " + no fix in " + std::to_string(no_fix_cells) + " cells (" + std::to_string(no_fix_collision_cells) +
             " where codes collide)";
  return worst + "   95 % " + Mm(s.p95_mm) + " mm   mean " + Mm(s.mean_mm) + " mm";
}

std::string Hud::RobotLine(const SceneDef& scene, size_t robot) const {
  const RobotHud& r = robots[robot];
  std::string line = r.name + " sees " + std::to_string(r.visible) + "/" + std::to_string(r.beacons) + " beacons, ";
  if (r.collisions.empty()) return line + "no collision";
  line += "collision";
  for (const auto& [a, b] : r.collisions)
    line += " " + scene.beacons[static_cast<size_t>(a)].name + "/" + scene.beacons[static_cast<size_t>(b)].name;
  return line;
}

const render::SceneFrame& FrameCache::Update(const SceneDef& scene, unsigned touched, bool dragging) {
  const bool want_coarse_map = dragging && options_.coarse_cell_m > 0.0;
  const bool want_coarse_robots = dragging && options_.drag_turns > 0;
  last_simulated_ = !has_frame_ || touched != kTouchedNone || robots_coarse_ != want_coarse_robots;
  last_mapped_ = !has_frame_ || (touched & (kTouchedBeacons | kTouchedOptics)) || map_coarse_ != want_coarse_map;
  if (last_simulated_) {
    render::FrameOptions fo = render::FrameOptionsFrom(scene);
    fo.precision_map = false;
    if (want_coarse_robots) fo.turns = std::min(fo.turns, options_.drag_turns);
    render::SceneFrame f = render::BuildSceneFrame(scene, fo);
    frame_.scene = std::move(f.scene);
    frame_.options = f.options;
    frame_.robots = std::move(f.robots);
    robots_coarse_ = want_coarse_robots;
  } else {
    frame_.scene = scene;
  }
  if (last_mapped_) {
    PrecisionMapOptions mo = PrecisionMapOptionsFrom(scene);
    if (want_coarse_map) mo.cell_m = std::max(mo.cell_m, options_.coarse_cell_m);
    frame_.map = ComputePrecisionMap(scene, mo);
    frame_.has_map = true;
    map_coarse_ = want_coarse_map;
  }
  has_frame_ = true;
  hud_.has_map = frame_.has_map;
  hud_.coarse = map_coarse_;
  hud_.cell_mm = frame_.map.cell_m * 1e3;
  hud_.summary = frame_.map.summary;
  hud_.no_fix_cells = hud_.no_fix_collision_cells = 0;
  for (uint8_t f : frame_.map.flags) {
    if (!(f & (kCellTooFewBeacons | kCellSingular))) continue;
    ++hud_.no_fix_cells;
    if ((f & kCellTooFewBeacons) && (f & kCellCollision)) ++hud_.no_fix_collision_cells;
  }
  hud_.robots.clear();
  for (const render::RobotFrame& rf : frame_.robots) hud_.robots.push_back(RobotNumbers(frame_.scene, rf));
  return frame_;
}

}  // namespace beams::tune
