// Square grids over the table (precision maps, heatmaps, the placement search): how many
// cells a grid has, and the largest grid beams accepts. A map keeps about 25 bytes per
// cell (value, heading, flag, a sort buffer), so kMaxGridCells = 1e7 bounds one map near
// 250 MB: 1 mm cells over the 3 m x 2 m EUROBOT table (6e6 cells) fit, a 0.1 mm grid
// (6e8 cells, 15 GB) is refused up front (engine/scene.h limits).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace beams {

inline constexpr int64_t kMaxGridCells = 10'000'000;
// the table sizes a scene may give (each side).
inline constexpr double kMinTable_m = 0.1;
inline constexpr double kMaxTable_m = 1000.0;

// cells of `cell_m` needed to cover `length_m` (at least one; a double: no overflow).
inline double GridCellsAlong(double length_m, double cell_m) {
  return std::max(1.0, std::ceil(length_m / cell_m - 1e-9));
}

// false (with a reason naming the cell count and the limit) when a `cell_m` grid over a
// width x height table has more than kMaxGridCells cells.
inline bool GridFits(double width_m, double height_m, double cell_m, std::string* why) {
  const double nx = GridCellsAlong(width_m, cell_m), ny = GridCellsAlong(height_m, cell_m);
  if (nx * ny <= static_cast<double>(kMaxGridCells)) return true;
  if (why) {
    char text[256];
    std::snprintf(text, sizeof text, "a %g mm grid over the %g m x %g m table has %.0f x %.0f = %.3g cells; at most %.0e",
                  cell_m * 1e3, width_m, height_m, nx, ny, nx * ny, static_cast<double>(kMaxGridCells));
    *why = text;
  }
  return false;
}

}  // namespace beams
