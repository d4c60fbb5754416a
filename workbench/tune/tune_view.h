// The interactive view of `beams tune` (docs/design.md "Rendering": the interactive
// workbench is Qt-free). It draws the scene with the one off-screen render path
// (workbench/render/scene_render.h) and adds, on top, VTK widgets on a
// vtkGenericRenderWindowInteractor: a handle per beacon and per robot (position, heading
// knob), three sliders (LED power and code of the selected beacon, lens area), the HUD and
// the help overlay. Mouse and keys come in as window pixels and key names — from the SDL
// window (workbench/tune/sdl_window.h) or from a headless script — and go through the
// interactor, so both drive the very same widgets; the widgets' callbacks edit the
// Session (workbench/tune/session.h).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "workbench/render/image.h"
#include "workbench/tune/analysis.h"
#include "workbench/tune/script.h"
#include "workbench/tune/session.h"

class vtkObject;
class vtkRenderWindowInteractor;

namespace beams::tune {

struct ViewOptions {
  int width_px = 1024;  // kMinWindowWidthPx..kMaxTuneWindowPx (workbench/tune/script.h)
  int height_px = 683;
  std::string png_dir = ".";  // where the PNG key writes
  AnalysisOptions analysis;
  int animation_steps = 24;   // frames of the optimizer's animation

  bool Validate(std::string* why) const;
};

class TuneView {
 public:
  explicit TuneView(Session* session, ViewOptions options = {});
  ~TuneView();
  TuneView(const TuneView&) = delete;
  TuneView& operator=(const TuneView&) = delete;

  // the off-screen window, the interactor, the widgets and the first frame's layout;
  // false and *why (e.g. no OSMesa context).
  bool Init(std::string* why);

  // input in window pixels from the top-left corner, as a window system gives them.
  void MouseMove(int x, int y, bool ctrl = false, bool shift = false);
  void MouseButton(bool down, int x, int y, bool ctrl = false, bool shift = false);
  void Key(const KeySpec& key);

  // time passes: the optimizer's result is collected and its animation advances one step.
  void Tick();
  // the optimizer is running or its answer is being animated.
  bool busy() const;

  // a new window size (kMinWindowWidthPx x kMinWindowHeightPx at least): the table, the
  // panel and every widget are laid out again at once. False and *why otherwise.
  bool Resize(int width_px, int height_px, std::string* why);
  int width_px() const;
  int height_px() const;

  // the current frame, drawn again when anything visible changed (*changed says so).
  bool Frame(render::RgbaImage* image, bool* changed, std::string* why);
  bool frame_stale() const { return stale_ != kStaleNone; }

  // where things are, in window pixels from the top-left corner (for scripts).
  Eigen::Vector2d ToWindowPx(const Eigen::Vector2d& p_m) const;
  Eigen::Vector2d HeadingKnobPx(int robot) const;
  Eigen::Vector2d SliderKnobPx(SliderKind kind, double value) const;
  double px_per_m() const;
  // how far (pixels) the farthest widget is from where the frame's layout puts it: its
  // beacon, robot, heading knob or slider track (0 when every widget follows the layout).
  double WidgetOffsetPx() const;
  // the value a slider shows (mW, code index, mm2).
  double SliderValue(SliderKind kind) const;
  // the heatmap's colour scale, one for the whole session: the scene's
  // render.heatmap_range_mm, else the scale of the first map.
  double heat_min_mm() const;
  double heat_max_mm() const;
  // the colour bar of the last frame drawn (it shows the scale above).
  double bar_min_mm() const;
  double bar_max_mm() const;
  // "colour scale 0-200 mm for the session (the first map's)".
  std::string HeatScaleText() const;

  // the frame's analysis (HUD numbers) as of the last Frame or Refresh.
  const Hud& hud() const;
  // bring the analysis up to date without drawing (headless `hud`).
  void Refresh();

  bool close_requested() const { return close_requested_; }
  const std::string& message() const { return message_; }
  // a message on the status line (and to on_message).
  void Say(const std::string& message);
  // every message (saved, undo, optimizer...) is also handed to this, if set.
  std::function<void(const std::string&)> on_message;

  vtkRenderWindowInteractor* interactor();
  Session& session() { return *session_; }

 private:
  struct Impl;
  enum Stale { kStaleNone = 0, kStaleOverlay = 1, kStaleScene = 2 };
  void SetCode(int beacon, int code_index);
  void WidgetEvent(vtkObject* caller, unsigned long event);
  void OnKey();
  void EntryKey(const std::string& sym, char code);
  void StartOptimizer();
  void SyncWidgets();
  bool Layout(std::string* why);
  bool ComposeScene(std::string* why);
  void PlaceWidgets();
  void ComposeOverlay();
  void Save();

  Session* session_;
  ViewOptions options_;
  std::unique_ptr<Impl> impl_;
  unsigned stale_ = kStaleScene;
  bool close_requested_ = false;
  std::string message_;
};

// the text of the help overlay: every key and mouse action, one per line ("key  action").
std::vector<std::pair<std::string, std::string>> HelpLines();

}  // namespace beams::tune
