// Checks of a scene that loads but is probably a mistake (docs/scene-format.md "Checks";
// `beams scene check`, and every command that loads a scene prints them once): a
// coordinate that is plausible only in millimetres, a robot or waypoint off the table, a
// beacon far outside it, a beacon out of range of part of the table (the receiver's range
// model, engine/optics.h HalfWindow_rad), and two beacons whose windows merge somewhere on
// the table (the decoder cannot tell them apart there: engine/sweep.h PairsInRange).
#pragma once

#include <string>
#include <vector>

#include "engine/scene.h"

namespace beams {

struct SceneWarning {
  std::string path;     // the field, as the loader names it: "beacons[2].x_m"
  std::string message;  // what looks wrong, with the numbers
  double table_share = 0.0;  // range and merge warnings: the share of the table's nodes concerned
};

struct SceneCheckOptions {
  // the table is sampled on a grid of nodes at most this far apart (its corners included).
  double grid_m = 0.02;
  // a beacon farther than this outside the table is off the table.
  double beacon_off_table_m = 1.0;
};

// a coordinate (m) at least this large that would be near the table read as millimetres.
inline constexpr double kMillimetreSuspectM = 100.0;

// every warning, in the order of the scene's fields.
std::vector<SceneWarning> CheckScene(const SceneDef& scene, const SceneCheckOptions& options = {});

}  // namespace beams
