// A scene image (docs/design.md "Rendering"): the layers of layers.h drawn
// from a SceneFrame (engine values) by VTK on the off-screen path. The table is a world
// view under a parallel camera (1 VTK unit = 1 m, z orders the layers), so a later
// interactive window can pick and drag in table coordinates; a side panel holds the legend,
// the colour bar and the insets, a title and a caption frame it. Sizes of marks and fonts
// are in pixels, fixed for a given image size, so frames are reproducible bit for bit.
#pragma once

#include <memory>
#include <string>

#include "workbench/render/image.h"
#include "workbench/render/layers.h"
#include "workbench/render/scene_frame.h"

namespace beams::render {

class OffscreenWindow;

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

  bool Validate(std::string* why) const;
};

// the options a scene's "render" section asks for; false and *why on a bad layer name.
bool RenderOptionsFrom(const SceneDef& scene, RenderOptions* options, std::string* why);

// what was drawn, for tests and reports.
struct RenderStats {
  int insets = 0;              // magnified views in the side panel
  double main_px_per_m = 0.0;  // scale of the table view
  double heat_min_mm = 0.0;    // colour bar range (when the heatmap is drawn)
  double heat_max_mm = 0.0;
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
