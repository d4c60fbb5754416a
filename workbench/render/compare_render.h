// Two placements side by side (docs/rendering.md "Comparing placements"): the precision
// maps of scenes A and B on one colour scale, and their difference B - A on a diverging
// scale centred on 0 with its own colour bar; cells where one of them has no fix are shown
// apart from the difference. `beams render A --compare B` and `beams optimize --render`
// draw this figure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/precision_map.h"
#include "workbench/render/draw.h"
#include "workbench/render/image.h"
#include "workbench/render/scene_frame.h"
#include "workbench/render/scene_render.h"
#include "workbench/render/text_box.h"

namespace beams::render {

// which of the two maps has a fix in a cell.
enum DifferenceCell : uint8_t {
  kFixNeither = 0,
  kFixAOnly = 1,
  kFixBOnly = 2,
  kFixBoth = 3,
};

// B - A per cell of two maps on the same grid.
struct DifferenceMap {
  Eigen::Vector2d origin_m{0.0, 0.0};
  double cell_m = 0.01;
  int nx = 0;
  int ny = 0;
  std::vector<double> values_mm;  // b - a where both have a fix, NaN elsewhere
  std::vector<uint8_t> cells;     // DifferenceCell per cell
  int both = 0, a_only = 0, b_only = 0, neither = 0;  // cells of each kind
  int lower = 0, higher = 0;  // cells with a fix in both where B's error is below / above A's
  double mean_mm = 0.0;       // mean of B - A over the cells with a fix in both (NaN when none)
  double p95_abs_mm = 0.0;    // 95th percentile of |B - A| there (nearest rank; NaN when none)
};

// the difference of two maps; false and *why when their grids differ (origin, cell, size).
bool DifferenceOf(const PrecisionMap& a, const PrecisionMap& b, DifferenceMap* out, std::string* why);

// the difference colour bar runs from -limit to +limit mm: a 1-2-5 number at or above the
// 95th percentile of |B - A| (larger values are clamped to the ends), 1 mm when nothing
// differs.
double DifferenceLimit_mm(const DifferenceMap& d);

// what the comparison figure drew, for tests.
struct ComparisonStats {
  HeatScale scale;                // the one scale of maps A and B
  double difference_limit_mm = 0.0;
  DifferenceMap difference;
  PixelRect views[3];             // table views A, B, B - A (window pixels from the bottom left)
  double px_per_m = 0.0;          // their common scale ...
  Eigen::Vector2d centre_m{0.0, 0.0};  // ... and the table point at each view's centre
  std::vector<PlacedText> texts;  // every text drawn, where it ended up
};

// the figure of frames `a` and `b` (each with its precision map), titled with `a_label`
// and `b_label` (their file names), at options.width_px x options.height_px with
// options.heatmap_range (unset: one scale chosen from both maps) and options.transparent.
// False and *why when the maps' grids differ or the image cannot be drawn.
bool RenderComparison(const SceneFrame& a, const SceneFrame& b, const std::string& a_label, const std::string& b_label,
                      const RenderOptions& options, RgbaImage* image, std::string* why, ComparisonStats* stats = nullptr);

}  // namespace beams::render
