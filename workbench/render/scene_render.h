// A scene image (docs/rendering.md "Scene layers", "Layout"): the layers of layers.h drawn
// from a SceneFrame (engine values) by VTK on the off-screen path. The table is a world
// view under a parallel camera (1 VTK unit = 1 m, z orders the layers), so an interactive
// window can pick and drag in table coordinates; a side panel holds the legend, the colour
// bar and the insets, a title and a caption frame it. Fonts and marks scale with the image
// size, every text is measured so that none is cut by an edge, and sizes are whole pixels
// fixed for a given image size, so frames are reproducible bit for bit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "workbench/render/image.h"
#include "workbench/render/layers.h"
#include "workbench/render/scene_frame.h"
#include "workbench/render/text_box.h"

namespace beams::render {

class OffscreenWindow;

// a fixed colour scale for the heatmap, in mm, so that images of different placements
// compare by eye: set, 0 <= min_mm < max_mm; logarithmic when min_mm > 0 and max_mm is more
// than 20 times min_mm, linear otherwise. Unset: each image takes its scale from its map.
struct HeatmapRange {
  bool set = false;
  double min_mm = 0.0;
  double max_mm = 0.0;

  bool log() const { return set && min_mm > 0.0 && max_mm > 20.0 * min_mm; }
  bool Validate(std::string* why) const;
};

// the scale a heatmap is drawn with: `range` when it is set, else a readable 1-2-5 range
// around the map's values (saturating at 4x its 95th percentile).
struct HeatScale {
  double lo_mm = 0.0, hi_mm = 1.0;
  bool log = false;
  bool fixed = false;  // from a HeatmapRange
};
HeatScale ChooseHeatScale(const PrecisionMap& map, const HeatmapRange& range);
// one scale for several maps (figures that compare them): `range` when it is set, else the
// range around all their values, saturating at 4x the largest 95th percentile.
HeatScale ChooseHeatScale(const std::vector<const PrecisionMap*>& maps, const HeatmapRange& range);

struct TextStyle;  // workbench/render/draw.h
// `text` in lines no wider than `width_px` (the captions' wrapping: between fields "   ",
// else between words; line breaks kept).
std::string WrapText(const std::string& text, const TextStyle& style, double width_px);

struct RenderOptions {
  int width_px = 1600;
  int height_px = 1100;
  LayerSet layers = LayerSet::Default();
  bool has_turret = false;   // field-of-view cone at turret_rad (robot frame) ...
  double turret_rad = 0.0;   // ... else pointing at the first beacon in range
  // a box with view_max_m > view_min_m: the table view fits it instead of the table,
  // beacons and robots (the interactive workbench keeps its view still during a drag).
  Eigen::Vector2d view_min_m{0.0, 0.0};
  Eigen::Vector2d view_max_m{0.0, 0.0};
  HeatmapRange heatmap_range;  // the heatmap's colour scale (unset: from the map)
  bool transparent = false;    // false: every pixel opaque; true: the page and hall backgrounds left at alpha 0

  bool Validate(std::string* why) const;
};

// the options a scene's "render" section asks for (layers, size, turret, heatmap range);
// false and *why on a bad layer name.
bool RenderOptionsFrom(const SceneDef& scene, RenderOptions* options, std::string* why);

// what was drawn, for tests and reports.
struct RenderStats {
  int insets = 0;              // magnified views in the side panel
  double main_px_per_m = 0.0;  // scale of the table view
  double heat_min_mm = 0.0;    // colour bar range (when the heatmap is drawn)
  double heat_max_mm = 0.0;
  bool heat_log = false;       // logarithmic colour bar
  bool heat_fixed = false;     // the range was fixed (HeatmapRange), not taken from the map
  bool panel = false;          // the side panel (legend, colour bar, insets) was drawn
  std::string layout_note;     // why a part was left out, e.g. the panel of a small image
  std::vector<PlacedText> texts;  // every text drawn, where it ended up
  // the table view: its rectangle in window pixels (from the bottom-left corner) and the
  // table point at its centre, so a window can pick in table coordinates.
  int main_x_px = 0, main_y_px = 0, main_w_px = 0, main_h_px = 0;
  Eigen::Vector2d main_centre_m{0.0, 0.0};
  // the side panel is empty between these heights (window pixels from the bottom) below
  // its legend and colour bar (insets go there), for a window's own controls.
  double panel_free_top_px = 0.0;
  double panel_bottom_px = 0.0;
};

// keeps its off-screen window between frames (the second frame reuses the context).
class SceneRenderer {
 public:
  SceneRenderer();
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // draw one frame; false and *why on failure (bad options, no GL context).
  bool Render(const SceneFrame& frame, const RenderOptions& options, RgbaImage* image, std::string* why,
              RenderStats* stats = nullptr);
  // Render without the drawing: the frame's renderers are built in window(), so a caller
  // can add its own on top (widgets, a HUD) and then render the window itself.
  bool Compose(const SceneFrame& frame, const RenderOptions& options, std::string* why, RenderStats* stats = nullptr);

  // the window of the last frame (for an interactor); null before the first frame.
  OffscreenWindow* window();

 private:
  std::unique_ptr<OffscreenWindow> window_;
};

}  // namespace beams::render
