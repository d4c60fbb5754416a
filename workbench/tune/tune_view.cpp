#include "workbench/tune/tune_view.h"

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkHandleWidget.h>
#include <vtkInteractorStyle.h>
#include <vtkObjectFactory.h>
#include <vtkPointHandleRepresentation2D.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProperty2D.h>
#include <vtkRendererCollection.h>
#include <vtkSliderRepresentation2D.h>
#include <vtkSliderWidget.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>

#include "engine/number_format.h"
#include "engine/placement.h"
#include "engine/onboard/units.h"
#include "workbench/render/draw.h"
#include "workbench/render/offscreen.h"
#include "workbench/render/scene_render.h"
#include "workbench/render/style.h"

namespace beams::tune {

namespace {

using Eigen::Vector2d;

// an interactor style that does nothing: keys and mouse belong to the widgets and to
// TuneView (VTK's default style would quit on 'q', switch to wireframe on 'w'...).
class QuietStyle : public vtkInteractorStyle {
 public:
  static QuietStyle* New();
  vtkTypeMacro(QuietStyle, vtkInteractorStyle)
  void OnChar() override {}
};
vtkStandardNewMacro(QuietStyle)

constexpr render::Rgb kHandle{0.25, 0.25, 0.28};
constexpr render::Rgb kSelected{0.95, 0.45, 0.05};
constexpr render::Rgb kActive{0.85, 0.10, 0.10};
constexpr render::Rgb kRobotHandle{0.20, 0.32, 0.55};
constexpr render::Rgb kBox{1.0, 1.0, 1.0};

// the three sliders: range, snapping step, label format.
struct SliderSpec {
  const char* title;
  double min, max, step;
  const char* format;
};
// a slider's range grows to hold a value beyond it (typed, or in the scene: the session's
// limits are wider), so that it shows the value the HUD prints (%g).
constexpr SliderSpec kSliders[3] = {
    {"LED power of the selected beacon (mW)", 5.0, 300.0, 5.0, "%g mW"},
    {"code of the selected beacon (C1..Cn)", 1.0, 5.0, 1.0, "C%.0f"},
    {"lens area (mm\u00b2)", 10.0, 400.0, 5.0, "%g mm\u00b2"},
};

// slider layout (window pixels from the bottom-left corner, inside the side panel).
constexpr int kSliderRightPad = 26, kSliderLeftPad = 22;
// below the panel's legend and colour bar: a heading, then a slider every kSliderGapY
// pixels (value above the knob, title below); the legend gives way when they do not fit.
constexpr double kSliderHeadPx = 24, kSliderFirstPx = 34, kSliderGapY = 72, kSliderFootPx = 34;
constexpr double kSlidersPx = kSliderHeadPx + kSliderFirstPx + 2 * kSliderGapY + kSliderFootPx;
constexpr double kSliderLength = 0.014, kSliderWidth = 0.032, kTubeWidth = 0.008, kCapLength = 0.004,
                 kCapWidth = 0.032, kSliderTextHeight = 0.021;

// the heading knob sits this far beyond the robot's footprint.
constexpr double kKnobGapM = 0.09;
constexpr int kBeaconTolerancePx = 14;
constexpr double kNudgeM = 0.001, kBigNudgeM = 0.01, kPowerStepW = 0.010, kLensStepM2 = 10e-6;
constexpr double kTurnStepRad = 5.0 * kPi / 180.0;

vtkSmartPointer<vtkPolyData> CircleShape(double radius_px, bool cross) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  constexpr int kN = 32;
  lines->InsertNextCell(kN + 1);
  for (int k = 0; k <= kN; ++k) {
    const double a = kTwoPi * k / kN;
    lines->InsertCellPoint(pts->InsertNextPoint(radius_px * std::cos(a), radius_px * std::sin(a), 0.0));
  }
  if (cross) {
    const double c = 0.45 * radius_px;
    for (int axis = 0; axis < 2; ++axis) {
      lines->InsertNextCell(2);
      lines->InsertCellPoint(pts->InsertNextPoint(axis ? 0 : -c, axis ? -c : 0, 0));
      lines->InsertCellPoint(pts->InsertNextPoint(axis ? 0 : c, axis ? c : 0, 0));
    }
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetLines(lines);
  return poly;
}

struct Handle {
  vtkSmartPointer<vtkHandleWidget> widget;
  vtkSmartPointer<vtkPointHandleRepresentation2D> rep;
};

struct Slider {
  vtkSmartPointer<vtkSliderWidget> widget;
  vtkSmartPointer<vtkSliderRepresentation2D> rep;
};

// a handle at display pixel d. The representation keeps its display position as whole
// pixels (truncated) whenever it rebuilds itself, and it does so on some frames only: it
// is rebuilt at once, at d rounded, so every frame draws it at the same pixel.
void Place(const Handle& h, const Vector2d& d) {
  double p[3] = {d.x() + 0.5, d.y() + 0.5, 0.0};
  h.rep->SetDisplayPosition(p);
  h.rep->BuildRepresentation();
}

// the widgets' renderer shows window pixels one to one.
void AimCamera(vtkRenderer* renderer, int w, int h) {
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(0.5 * w, 0.5 * h, 0.0);
  cam->SetPosition(0.5 * w, 0.5 * h, 10.0);
  cam->SetParallelScale(0.5 * h);
  cam->SetClippingRange(1.0, 20.0);
}

double Snap(double v, const SliderSpec& s) { return std::clamp(std::round(v / s.step) * s.step, s.min, s.max); }

double Smooth(double t) { return t * t * (3.0 - 2.0 * t); }

}  // namespace

std::vector<std::pair<std::string, std::string>> HelpLines() {
  return {
      {"drag a beacon ring", "move the beacon (kept inside the allowed region)"},
      {"drag a robot", "move the robot (kept on the table)"},
      {"drag the robot's knob", "turn the robot"},
      {"sliders (right)", "LED power, code of the selected beacon; lens area"},
      {"Tab / 1-9", "select the next beacon / beacon N"},
      {"arrows", "nudge the selected beacon 1 mm (shift: 10 mm)"},
      {"c / C", "next / previous code of the selected beacon"},
      {"+ / -", "LED power of the selected beacon +/- 10 mW"},
      {"] / [", "lens area +/- 10 mm\u00b2"},
      {", / .", "turn the robot +/- 5\u00b0"},
      {"P / K / L", "type the power (mW) / code / lens area (mm\u00b2), Return"},
      {"s", "save the scene (atomic, same format)"},
      {"o", "run the optimizer and animate to its answer"},
      {"p", "write a PNG of this frame"},
      {"z / y", "undo / redo (also ctrl+z, ctrl+y)"},
      {"r", "reset to the scene as loaded"},
      {"m", "heatmap on / off"},
      {"h, ?, F1", "this help on / off"},
      {"q / Esc", "close (with unsaved changes: press again; they are kept in a recovery copy)"},
  };
}

bool ViewOptions::Validate(std::string* why) const {
  if (width_px < kMinWindowWidthPx || height_px < kMinWindowHeightPx || width_px > kMaxTuneWindowPx ||
      height_px > kMaxTuneWindowPx) {
    if (why)
      *why = "size: expected " + std::to_string(kMinWindowWidthPx) + ".." + std::to_string(kMaxTuneWindowPx) + " x " +
             std::to_string(kMinWindowHeightPx) + ".." + std::to_string(kMaxTuneWindowPx) + " pixels, found " +
             std::to_string(width_px) + "x" + std::to_string(height_px);
    return false;
  }
  if (animation_steps < 1 || animation_steps > 1000) {
    if (why) *why = "animation_steps: expected 1..1000";
    return false;
  }
  return true;
}

struct TuneView::Impl {
  render::SceneRenderer renderer;
  render::RenderOptions ro;
  render::RenderStats stats;
  FrameCache cache;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> iren;
  vtkSmartPointer<QuietStyle> style;
  vtkSmartPointer<vtkRenderer> widgets;  // persistent: the widgets' representations
  vtkSmartPointer<vtkRenderer> hud;      // drawn again with every frame
  vtkSmartPointer<vtkCallbackCommand> widget_cb, key_cb;
  std::vector<Handle> beacons, robots, knobs;
  Slider sliders[3];

  // the drag going on: what, which, and the pointer's offset from the thing grabbed.
  enum class Drag { kNone, kBeacon, kRobot, kKnob, kSlider } drag = Drag::kNone;
  int drag_index = -1;
  Vector2d grab_px{0.0, 0.0};
  int robot = 0;  // the robot the turn keys act on
  double sliders_top = 0.0;  // top of the sliders' area (window pixels from the bottom)
  bool help = false;
  bool confirm_close = false;  // q pressed once with unsaved changes
  std::string scale_source;    // where the session's colour scale comes from
  bool composed = false;
  bool layers_changed = false;

  enum class Entry { kNone, kPower, kCode, kLens } entry = Entry::kNone;
  std::string entry_text;

  std::future<PlacementResult> optimizer;
  std::vector<Vector2d> anim_from, anim_to;
  int anim_step = 0;  // > 0 while animating
  std::string anim_note;
  int png_counter = 0;

  explicit Impl(const AnalysisOptions& a) : cache(a) {}

  int W() const { return ro.width_px; }
  int H() const { return ro.height_px; }
  // VTK display pixels (from the bottom-left corner) of a table point, and back.
  Vector2d Display(const Vector2d& p) const {
    const double ppm = stats.main_px_per_m;
    return {stats.main_x_px + 0.5 * stats.main_w_px + (p.x() - stats.main_centre_m.x()) * ppm,
            stats.main_y_px + 0.5 * stats.main_h_px + (p.y() - stats.main_centre_m.y()) * ppm};
  }
  Vector2d World(const Vector2d& d) const {
    const double ppm = stats.main_px_per_m;
    return {stats.main_centre_m.x() + (d.x() - stats.main_x_px - 0.5 * stats.main_w_px) / ppm,
            stats.main_centre_m.y() + (d.y() - stats.main_y_px - 0.5 * stats.main_h_px) / ppm};
  }
  Vector2d EventPx() const { return {double(iren->GetEventPosition()[0]), double(iren->GetEventPosition()[1])}; }
  // the slider's ends in display pixels.
  void SliderEnds(int k, Vector2d* p1, Vector2d* p2) const {
    const double y = sliders_top - kSliderHeadPx - kSliderFirstPx - kSliderGapY * k;
    const double x0 = W() - static_cast<double>(stats.main_w_px < W() ? W() - stats.main_x_px - stats.main_w_px : 0);
    *p1 = {x0 + kSliderLeftPad, y};
    *p2 = {double(W() - kSliderRightPad), y};
  }
};

TuneView::TuneView(Session* session, ViewOptions options)
    : session_(session), options_(std::move(options)), impl_(std::make_unique<Impl>(options_.analysis)) {}

TuneView::~TuneView() {
  // widgets let go of the interactor before the window goes away.
  for (auto* list : {&impl_->beacons, &impl_->robots, &impl_->knobs})
    for (Handle& h : *list) h.widget->Off();
  for (Slider& s : impl_->sliders)
    if (s.widget) s.widget->Off();
}

vtkRenderWindowInteractor* TuneView::interactor() { return impl_->iren; }
const Hud& TuneView::hud() const { return impl_->cache.hud(); }
double TuneView::px_per_m() const { return impl_->stats.main_px_per_m; }

Eigen::Vector2d TuneView::ToWindowPx(const Vector2d& p_m) const {
  const Vector2d d = impl_->Display(p_m);
  return {d.x(), impl_->H() - 1 - d.y()};
}

Eigen::Vector2d TuneView::HeadingKnobPx(int robot) const {
  const RobotDef& r = session_->scene().robots[static_cast<size_t>(robot)];
  const Vector2d dir(std::cos(r.pose.heading_rad), std::sin(r.pose.heading_rad));
  return ToWindowPx(r.pose.pos_m + (r.radius_m + kKnobGapM) * dir);
}

Eigen::Vector2d TuneView::SliderKnobPx(SliderKind kind, double value) const {
  // vtkSliderRepresentation2D's geometry: the knob's centre moves between the end caps.
  const int k = static_cast<int>(kind);
  const double min = impl_->sliders[k].rep->GetMinimumValue(), max = impl_->sliders[k].rep->GetMaximumValue();
  Vector2d p1, p2;
  impl_->SliderEnds(k, &p1, &p2);
  const double t = std::clamp((value - min) / (max - min), 0.0, 1.0);
  const double sx = impl_->W(), length = (p2 - p1).norm();
  const double x = 0.5 * (p1.x() + p2.x()) - 0.5 * length + sx * (kCapLength + 0.5 * kSliderLength) +
                   t * (length - sx * (2.0 * kCapLength + kSliderLength));
  return {x, impl_->H() - 1 - p1.y()};
}

bool TuneView::Init(std::string* why) {
  if (!options_.Validate(why)) return false;
  Impl& m = *impl_;
  const SceneDef& s = session_->scene();
  if (!render::RenderOptionsFrom(s, &m.ro, why)) return false;
  m.ro.width_px = options_.width_px;
  m.ro.height_px = options_.height_px;
  m.ro.layers = render::LayerSet::All().set(render::Layer::kInsets, false);
  // the view stays still: the table, the allowed region and where things start.
  Vector2d lo{0.0, 0.0}, hi{s.table.width_m, s.table.height_m};
  const PlacementDef& pl = s.placement;
  if (pl.region == PlacementRegion::kBand) lo.array() -= pl.band_outer_m, hi.array() += pl.band_outer_m;
  for (const Vector2d& p : pl.region == PlacementRegion::kPolygon ? pl.polygon_m : pl.candidates_m)
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const BeaconDef& b : s.beacons) lo = lo.cwiseMin(b.pos_m), hi = hi.cwiseMax(b.pos_m);
  m.ro.view_min_m = lo;
  m.ro.view_max_m = hi;

  // one colour scale for the session: the scene's, else the first map's.
  m.cache.Update(s, session_->TakeTouched(), false);
  if (m.ro.heatmap_range.set) {
    m.scale_source = "render.heatmap_range_mm";
  } else {
    const render::HeatScale h = render::ChooseHeatScale(m.cache.frame().map, {});
    m.ro.heatmap_range.set = true;
    m.ro.heatmap_range.min_mm = h.lo_mm;
    m.ro.heatmap_range.max_mm = h.hi_mm;
    m.scale_source = "the first map's";
  }
  // the first frame's layout gives the table-to-pixel mapping and room for the sliders.
  if (!Layout(why)) return false;
  vtkGenericOpenGLRenderWindow* win = m.renderer.window()->window();

  m.widgets = vtkSmartPointer<vtkRenderer>::New();
  m.widgets->SetPreserveColorBuffer(1);
  m.widgets->SetViewport(0, 0, 1, 1);
  AimCamera(m.widgets, m.W(), m.H());
  win->AddRenderer(m.widgets);

  m.style = vtkSmartPointer<QuietStyle>::New();
  m.iren = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  m.iren->SetRenderWindow(win);
  m.iren->SetInteractorStyle(m.style);
  m.iren->EnableRenderOff();  // frames are drawn by Frame(), once per batch of events
  m.iren->UpdateSize(m.W(), m.H());
  m.iren->Initialize();

  m.widget_cb = vtkSmartPointer<vtkCallbackCommand>::New();
  m.widget_cb->SetClientData(this);
  m.widget_cb->SetCallback([](vtkObject* caller, unsigned long event, void* self, void*) {
    static_cast<TuneView*>(self)->WidgetEvent(caller, event);
  });
  m.key_cb = vtkSmartPointer<vtkCallbackCommand>::New();
  m.key_cb->SetClientData(this);
  m.key_cb->SetCallback([](vtkObject*, unsigned long, void* self, void*) { static_cast<TuneView*>(self)->OnKey(); });
  m.iren->AddObserver(vtkCommand::KeyPressEvent, m.key_cb, 1.0f);

  auto make_handle = [&](double radius_px, bool cross, int tolerance_px, render::Rgb colour) {
    Handle h;
    h.rep = vtkSmartPointer<vtkPointHandleRepresentation2D>::New();
    h.rep->SetCursorShape(CircleShape(radius_px, cross));
    h.rep->SetTolerance(tolerance_px);
    h.rep->GetProperty()->SetColor(colour.r, colour.g, colour.b);
    h.rep->GetProperty()->SetLineWidth(2.0);
    h.rep->GetSelectedProperty()->SetColor(kActive.r, kActive.g, kActive.b);
    h.rep->GetSelectedProperty()->SetLineWidth(3.0);
    h.widget = vtkSmartPointer<vtkHandleWidget>::New();
    h.widget->SetInteractor(m.iren);
    h.widget->SetDefaultRenderer(m.widgets);
    h.widget->SetCurrentRenderer(m.widgets);
    h.widget->SetRepresentation(h.rep);
    h.widget->SetPriority(0.6f);
    for (unsigned long e : {vtkCommand::StartInteractionEvent, vtkCommand::InteractionEvent, vtkCommand::EndInteractionEvent})
      h.widget->AddObserver(e, m.widget_cb);
    h.widget->On();
    return h;
  };
  for (size_t b = 0; b < s.beacons.size(); ++b) m.beacons.push_back(make_handle(13.0, false, kBeaconTolerancePx, kHandle));
  for (size_t r = 0; r < s.robots.size(); ++r) {
    m.robots.push_back(make_handle(5.0, true, 8, kRobotHandle));
    m.knobs.push_back(make_handle(7.0, false, 10, kRobotHandle));
  }
  for (int k = 0; k < 3; ++k) {
    const SliderSpec& spec = kSliders[k];
    Slider& sl = m.sliders[k];
    sl.rep = vtkSmartPointer<vtkSliderRepresentation2D>::New();
    sl.rep->SetMinimumValue(spec.min);
    sl.rep->SetMaximumValue(k == 1 ? s.sensor.code_family_size : spec.max);
    sl.rep->SetTitleText(spec.title);
    sl.rep->SetLabelFormat(spec.format);
    sl.rep->GetPoint1Coordinate()->SetCoordinateSystemToDisplay();
    sl.rep->GetPoint2Coordinate()->SetCoordinateSystemToDisplay();
    sl.rep->SetSliderLength(kSliderLength);
    sl.rep->SetSliderWidth(kSliderWidth);
    sl.rep->SetTubeWidth(kTubeWidth);
    sl.rep->SetEndCapLength(kCapLength);
    sl.rep->SetEndCapWidth(kCapWidth);
    sl.rep->SetTitleHeight(kSliderTextHeight);
    sl.rep->SetLabelHeight(kSliderTextHeight);
    render::SetFont(sl.rep->GetTitleProperty(), 13, render::kMutedInk, false);
    render::SetFont(sl.rep->GetLabelProperty(), 13, render::kInk, true);
    sl.rep->GetSliderProperty()->SetColor(kSelected.r, kSelected.g, kSelected.b);
    sl.rep->GetSelectedProperty()->SetColor(kActive.r, kActive.g, kActive.b);
    sl.rep->GetTubeProperty()->SetColor(0.55, 0.55, 0.58);
    sl.rep->GetCapProperty()->SetColor(0.40, 0.40, 0.43);
    sl.widget = vtkSmartPointer<vtkSliderWidget>::New();
    sl.widget->SetInteractor(m.iren);
    sl.widget->SetDefaultRenderer(m.widgets);
    sl.widget->SetCurrentRenderer(m.widgets);
    sl.widget->SetRepresentation(sl.rep);
    sl.widget->SetAnimationModeToJump();
    for (unsigned long e : {vtkCommand::StartInteractionEvent, vtkCommand::InteractionEvent, vtkCommand::EndInteractionEvent})
      sl.widget->AddObserver(e, m.widget_cb);
    sl.widget->On();
  }
  PlaceWidgets();
  // one frame now: the sliders' tube and caps, which they pick against, come from the
  // render pipeline.
  render::RgbaImage first;
  bool changed = false;
  return Frame(&first, &changed, why);
}

bool TuneView::ComposeScene(std::string* why) {
  Impl& m = *impl_;
  const render::RenderStats before = m.stats;
  if (!m.renderer.Compose(m.cache.frame(), m.ro, why, &m.stats)) return false;
  m.composed = true;
  m.layers_changed = false;
  // the layout moved (a new size, the heatmap on or off): the widgets follow at once.
  const bool moved = before.main_px_per_m != m.stats.main_px_per_m || before.main_x_px != m.stats.main_x_px ||
                     before.main_y_px != m.stats.main_y_px || before.main_w_px != m.stats.main_w_px ||
                     before.main_h_px != m.stats.main_h_px || m.sliders_top != m.stats.panel_free_top_px;
  m.sliders_top = m.stats.panel_free_top_px;
  // the widgets' renderer back in the window (Compose drops every renderer), so that they
  // build their shapes against the window's size.
  if (m.widgets) m.renderer.window()->window()->AddRenderer(m.widgets);
  if (moved && m.iren) PlaceWidgets();
  return true;
}

bool TuneView::Layout(std::string* why) {
  Impl& m = *impl_;
  // the legend gives way when the sliders would not fit under it.
  m.ro.layers.set(render::Layer::kLegend, true);
  if (!ComposeScene(why)) return false;
  if (m.stats.panel_free_top_px - m.stats.panel_bottom_px < kSlidersPx) {
    m.ro.layers.set(render::Layer::kLegend, false);
    if (!ComposeScene(why)) return false;
  }
  if (m.iren) PlaceWidgets();
  return true;
}

void TuneView::PlaceWidgets() {
  Impl& m = *impl_;
  AimCamera(m.widgets, m.W(), m.H());
  m.iren->UpdateSize(m.W(), m.H());
  const SceneDef& s = session_->scene();
  for (size_t r = 0; r < m.robots.size(); ++r)
    m.robots[r].rep->SetTolerance(std::clamp(static_cast<int>(std::lround(s.robots[r].radius_m * m.stats.main_px_per_m)), 8, 100));
  for (int k = 0; k < 3; ++k) {
    Vector2d p1, p2;
    m.SliderEnds(k, &p1, &p2);
    m.sliders[k].rep->GetPoint1Coordinate()->SetValue(p1.x(), p1.y());
    m.sliders[k].rep->GetPoint2Coordinate()->SetValue(p2.x(), p2.y());
    // the representation rebuilds on its own changes only, not its coordinates'.
    m.sliders[k].rep->Modified();
  }
  SyncWidgets();
}

bool TuneView::Resize(int width_px, int height_px, std::string* why) {
  ViewOptions o = options_;
  o.width_px = width_px;
  o.height_px = height_px;
  if (!o.Validate(why)) return false;
  options_ = o;
  Impl& m = *impl_;
  if (m.ro.width_px == width_px && m.ro.height_px == height_px) return true;
  m.ro.width_px = width_px;
  m.ro.height_px = height_px;
  if (!Layout(why)) return false;
  stale_ |= kStaleOverlay;
  Say("window " + std::to_string(width_px) + "x" + std::to_string(height_px) + ": laid out again");
  return true;
}

double TuneView::WidgetOffsetPx() const {
  const Impl& m = *impl_;
  const SceneDef& s = session_->scene();
  double worst = 0.0;
  auto off = [&](const Handle& h, const Vector2d& p_m) {
    double d[3];
    h.rep->GetDisplayPosition(d);
    worst = std::max(worst, (Vector2d(d[0], d[1]) - m.Display(p_m) - Vector2d(0.5, 0.5)).norm());
  };
  for (size_t b = 0; b < m.beacons.size(); ++b) off(m.beacons[b], s.beacons[b].pos_m);
  for (size_t r = 0; r < m.robots.size(); ++r) {
    const RobotDef& robot = s.robots[r];
    off(m.robots[r], robot.pose.pos_m);
    const Vector2d dir(std::cos(robot.pose.heading_rad), std::sin(robot.pose.heading_rad));
    off(m.knobs[r], robot.pose.pos_m + (robot.radius_m + kKnobGapM) * dir);
  }
  for (int k = 0; k < 3; ++k) {
    Vector2d p1, p2;
    m.SliderEnds(k, &p1, &p2);
    const double* a = m.sliders[k].rep->GetPoint1Coordinate()->GetValue();
    const double* b = m.sliders[k].rep->GetPoint2Coordinate()->GetValue();
    worst = std::max({worst, (Vector2d(a[0], a[1]) - p1).norm(), (Vector2d(b[0], b[1]) - p2).norm()});
  }
  return worst;
}

int TuneView::width_px() const { return impl_->W(); }
int TuneView::height_px() const { return impl_->H(); }
double TuneView::SliderValue(SliderKind kind) const { return impl_->sliders[static_cast<int>(kind)].rep->GetValue(); }
double TuneView::heat_min_mm() const { return impl_->ro.heatmap_range.min_mm; }
double TuneView::heat_max_mm() const { return impl_->ro.heatmap_range.max_mm; }
double TuneView::bar_min_mm() const { return impl_->stats.heat_min_mm; }
double TuneView::bar_max_mm() const { return impl_->stats.heat_max_mm; }

std::string TuneView::HeatScaleText() const {
  const render::HeatmapRange& r = impl_->ro.heatmap_range;
  return "colour scale " + FormatSignificant(r.min_mm) + "-" + FormatSignificant(r.max_mm) + " mm" + (r.log() ? " (log)" : "") +
         " for the whole session (" + impl_->scale_source + ")";
}

void TuneView::Say(const std::string& message) {
  message_ = message;
  stale_ |= kStaleOverlay;
  if (on_message) on_message(message);
}

void TuneView::Save() {
  std::string msg;
  if (session_->Save(&msg)) return Say(msg);
  // the edits stay in the session, and a recovery copy is written where it can be.
  std::string kept;
  session_->WriteRecovery(&kept);
  Say("NOT saved: " + msg + "; " + kept);
}

void TuneView::SetCode(int beacon, int code_index) {
  const int wanted = std::clamp(code_index, 1, session_->scene().sensor.code_family_size);
  const int got = session_->SetCode(beacon, wanted);
  const SceneDef& s = session_->scene();
  const int owner = session_->CodeOwner(beacon, wanted);
  if (got != wanted && owner >= 0)
    Say("C" + std::to_string(wanted) + " is " + s.beacons[static_cast<size_t>(owner)].name +
        "'s code: two beacons cannot share one");
  else
    Say(s.beacons[static_cast<size_t>(beacon)].name + " code C" + std::to_string(got));
}

void TuneView::SyncWidgets() {
  Impl& m = *impl_;
  const SceneDef& s = session_->scene();
  for (size_t b = 0; b < m.beacons.size(); ++b) {
    Place(m.beacons[b], m.Display(s.beacons[b].pos_m));
    const render::Rgb c = static_cast<int>(b) == session_->selected() ? kSelected : kHandle;
    m.beacons[b].rep->GetProperty()->SetColor(c.r, c.g, c.b);
    m.beacons[b].rep->GetProperty()->SetLineWidth(static_cast<int>(b) == session_->selected() ? 3.0 : 2.0);
  }
  for (size_t r = 0; r < m.robots.size(); ++r) {
    const RobotDef& robot = s.robots[r];
    Place(m.robots[r], m.Display(robot.pose.pos_m));
    const Vector2d dir(std::cos(robot.pose.heading_rad), std::sin(robot.pose.heading_rad));
    Place(m.knobs[r], m.Display(robot.pose.pos_m + (robot.radius_m + kKnobGapM) * dir));
  }
  const BeaconDef& b = s.beacons[static_cast<size_t>(session_->selected())];
  const double values[3] = {b.power_w * 1e3, static_cast<double>(std::max(1, b.code_index)), s.sensor.lens_area_m2 * 1e6};
  for (int k = 0; k < 3; ++k) {
    if (m.drag == Impl::Drag::kSlider && m.drag_index == k) continue;
    vtkSliderRepresentation2D* rep = m.sliders[k].rep;
    if (k != 1) {
      rep->SetMinimumValue(std::min(kSliders[k].min, values[k]));
      rep->SetMaximumValue(std::max(kSliders[k].max, values[k]));
    }
    rep->SetValue(values[k]);
  }
  m.sliders[0].rep->SetTitleText(("LED power of " + b.name + " (mW)").c_str());
  m.sliders[1].rep->SetTitleText(("code of " + b.name + " (C1..C" + std::to_string(s.sensor.code_family_size) + ")").c_str());
  // the sliders pick against their knob: build it now, not only when a frame is drawn.
  for (Slider& sl : m.sliders) sl.rep->BuildRepresentation();
}

void TuneView::WidgetEvent(vtkObject* caller, unsigned long event) {
  Impl& m = *impl_;
  using Drag = Impl::Drag;
  // which widget: a beacon, a robot, a knob or a slider.
  Drag kind = Drag::kNone;
  int index = -1;
  for (auto [list, k] : {std::pair{&m.beacons, Drag::kBeacon}, {&m.robots, Drag::kRobot}, {&m.knobs, Drag::kKnob}})
    for (size_t i = 0; i < list->size(); ++i)
      if ((*list)[i].widget.GetPointer() == caller) kind = k, index = static_cast<int>(i);
  for (int k = 0; k < 3; ++k)
    if (m.sliders[k].widget.GetPointer() == caller) kind = Drag::kSlider, index = k;
  if (kind == Drag::kNone) return;
  const SceneDef& s = session_->scene();

  if (event == vtkCommand::StartInteractionEvent) {
    m.drag = kind;
    m.drag_index = index;
    std::string label;
    if (kind == Drag::kBeacon) {
      session_->Select(index);
      m.grab_px = m.Display(s.beacons[static_cast<size_t>(index)].pos_m) - m.EventPx();
      label = "move " + s.beacons[static_cast<size_t>(index)].name;
    } else if (kind == Drag::kRobot || kind == Drag::kKnob) {
      m.robot = index;
      const RobotDef& r = s.robots[static_cast<size_t>(index)];
      m.grab_px = kind == Drag::kRobot ? Vector2d(m.Display(r.pose.pos_m) - m.EventPx()) : Vector2d::Zero();
      label = (kind == Drag::kRobot ? "move " : "turn ") + r.name;
    } else {
      label = index == 2 ? "lens area" : std::string(index == 0 ? "power of " : "code of ") +
                                             s.beacons[static_cast<size_t>(session_->selected())].name;
    }
    session_->Begin(label);
    SyncWidgets();
    stale_ |= kStaleOverlay;
  }
  if (event == vtkCommand::InteractionEvent || event == vtkCommand::EndInteractionEvent) {
    const Vector2d target = m.World(m.EventPx() + m.grab_px);
    if (kind == Drag::kBeacon) {
      session_->MoveBeacon(index, target);
    } else if (kind == Drag::kRobot) {
      session_->MoveRobot(index, target);
    } else if (kind == Drag::kKnob) {
      const Vector2d d = target - s.robots[static_cast<size_t>(index)].pose.pos_m;
      if (d.norm() > 1e-6) session_->TurnRobot(index, std::atan2(d.y(), d.x()));
    } else {
      SliderSpec range = kSliders[index];
      range.min = m.sliders[index].rep->GetMinimumValue();
      range.max = m.sliders[index].rep->GetMaximumValue();
      const double v = Snap(m.sliders[index].rep->GetValue(), range);
      m.sliders[index].rep->SetValue(v);
      const int sel = session_->selected();
      if (index == 0) session_->SetPower(sel, v * 1e-3);
      else if (index == 1 && event == vtkCommand::EndInteractionEvent) SetCode(sel, static_cast<int>(v));
      else if (index == 1) session_->SetCode(sel, static_cast<int>(v));
      else session_->SetLens(v * 1e-6);
    }
    SyncWidgets();
    stale_ |= kStaleScene;
  }
  if (event == vtkCommand::EndInteractionEvent) {
    const bool changed = session_->in_group();
    session_->End();
    m.drag = Drag::kNone;
    m.drag_index = -1;
    SyncWidgets();
    stale_ |= kStaleScene;
    if (changed && kind == Drag::kBeacon) {
      const BeaconDef& b = s.beacons[static_cast<size_t>(index)];
      Say(b.name + " at (" + FormatPrintf("%.4f", b.pos_m.x()) + ", " + FormatPrintf("%.4f", b.pos_m.y()) + ") m");
    } else if (changed && kind == Drag::kRobot) {
      const RobotDef& r = s.robots[static_cast<size_t>(index)];
      Say(r.name + " at (" + FormatPrintf("%.4f", r.pose.pos_m.x()) + ", " + FormatPrintf("%.4f", r.pose.pos_m.y()) + ") m");
    } else if (changed && kind == Drag::kKnob) {
      const RobotDef& r = s.robots[static_cast<size_t>(index)];
      Say(r.name + " heading " + FormatPrintf("%.1f", RadToDeg(r.pose.heading_rad)) + " deg");
    } else if (changed && kind == Drag::kSlider) {
      const BeaconDef& b = s.beacons[static_cast<size_t>(session_->selected())];
      if (index != 1) Say(index == 0 ? b.name + " LED power " + FormatPrintf("%g", b.power_w * 1e3) + " mW"
                                     : "lens area " + FormatPrintf("%g", s.sensor.lens_area_m2 * 1e6) + " mm2");
    }
  }
}

void TuneView::MouseMove(int x, int y, bool ctrl, bool shift) {
  Impl& m = *impl_;
  m.iren->SetEventInformation(x, m.H() - 1 - y, ctrl, shift);
  m.iren->MouseMoveEvent();
}

void TuneView::MouseButton(bool down, int x, int y, bool ctrl, bool shift) {
  Impl& m = *impl_;
  // no new drag while the optimizer's answer is coming in.
  if (down && busy()) return;
  m.iren->SetEventInformation(x, m.H() - 1 - y, ctrl, shift);
  if (down) m.iren->LeftButtonPressEvent();
  else m.iren->LeftButtonReleaseEvent();
}

void TuneView::Key(const KeySpec& key) {
  Impl& m = *impl_;
  m.iren->SetKeyEventInformation(key.ctrl, key.shift, key.code, 0, key.sym.c_str());
  m.iren->KeyPressEvent();
  m.iren->CharEvent();
  m.iren->KeyReleaseEvent();
}

void TuneView::EntryKey(const std::string& sym, char code) {
  Impl& m = *impl_;
  if (sym == "Escape") {
    m.entry = Impl::Entry::kNone;
    Say("typing cancelled");
    return;
  }
  if (sym == "BackSpace") {
    if (!m.entry_text.empty()) m.entry_text.pop_back();
  } else if (sym == "Return") {
    const Impl::Entry what = m.entry;
    m.entry = Impl::Entry::kNone;
    char* end = nullptr;
    const double v = std::strtod(m.entry_text.c_str(), &end);
    if (m.entry_text.empty() || end != m.entry_text.c_str() + m.entry_text.size() || !std::isfinite(v)) {
      Say("not a number: \"" + m.entry_text + "\"");
      return;
    }
    const int sel = session_->selected();
    const BeaconDef& b = session_->scene().beacons[static_cast<size_t>(sel)];
    // a value outside the limits is clamped, and the message says so.
    auto clamped = [](double typed, double lo, double hi, const char* unit) {
      return typed < lo || typed > hi ? " (" + FormatPrintf("%g", typed) + " " + unit + " is outside " + FormatPrintf("%g", lo) +
                                            ".." + FormatPrintf("%g", hi) + " " + unit + ": clamped)"
                                      : std::string();
    };
    if (what == Impl::Entry::kPower) {
      const double got = session_->SetPower(sel, v * 1e-3) * 1e3;
      Say(b.name + " LED power " + FormatPrintf("%g", got) + " mW" + clamped(v, kMinPowerW * 1e3, kMaxPowerW * 1e3, "mW"));
    } else if (what == Impl::Entry::kCode) {
      const int nc = session_->scene().sensor.code_family_size;
      SetCode(sel, static_cast<int>(std::lround(v)));
      if (v < 1 || v > nc) Say(message_ + " (code " + FormatPrintf("%g", v) + " is outside C1..C" + std::to_string(nc) + ": clamped)");
    } else {
      const double got = session_->SetLens(v * 1e-6) * 1e6;
      Say("lens area " + FormatPrintf("%g", got) + " mm2" + clamped(v, kMinLensM2 * 1e6, kMaxLensM2 * 1e6, "mm2"));
    }
    SyncWidgets();
    stale_ |= kStaleScene;
    return;
  } else if ((code >= '0' && code <= '9') || code == '.') {
    if (m.entry_text.size() < 12) m.entry_text += code;
  }
  stale_ |= kStaleOverlay;
}

void TuneView::OnKey() {
  Impl& m = *impl_;
  const std::string sym = m.iren->GetKeySym() ? m.iren->GetKeySym() : "";
  const char code = m.iren->GetKeyCode();
  const bool ctrl = m.iren->GetControlKey() != 0, shift = m.iren->GetShiftKey() != 0;
  if (m.entry != Impl::Entry::kNone) return EntryKey(sym, code);
  if (sym == "h" || sym == "question" || sym == "F1") {
    m.help = !m.help;
    stale_ |= kStaleOverlay;
    return;
  }
  if (sym == "q" || sym == "Escape") {
    // unsaved changes: the first q asks, the second closes (they are kept in the recovery copy).
    if (session_->dirty() && !m.confirm_close) {
      m.confirm_close = true;
      const std::string where = session_->recovery_written().empty() ? session_->RecoveryPath() : session_->recovery_written();
      Say("unsaved changes: " + std::string(sym == "q" ? "q" : "Esc") + " again closes (they are kept in " + where +
          "), s saves");
      return;
    }
    close_requested_ = true;
    return;
  }
  m.confirm_close = false;
  // nothing else while a drag or the optimizer's animation is going on.
  if (m.drag != Impl::Drag::kNone || busy()) return;
  const SceneDef& s = session_->scene();
  const int sel = session_->selected();
  const int nb = static_cast<int>(s.beacons.size());
  const BeaconDef& b = s.beacons[static_cast<size_t>(sel)];
  unsigned stale = kStaleScene;
  if (sym == "Tab") {
    session_->Select((sel + (shift ? nb - 1 : 1)) % nb);
    Say("selected " + s.beacons[static_cast<size_t>(session_->selected())].name);
  } else if (code >= '1' && code <= '9' && !ctrl) {
    if (code - '1' < nb) session_->Select(code - '1');
    Say("selected " + s.beacons[static_cast<size_t>(session_->selected())].name);
  } else if (sym == "Left" || sym == "Right" || sym == "Up" || sym == "Down") {
    const double step = shift ? kBigNudgeM : kNudgeM;
    const Vector2d d = sym == "Left" ? Vector2d(-step, 0) : sym == "Right" ? Vector2d(step, 0)
                       : sym == "Up" ? Vector2d(0, step) : Vector2d(0, -step);
    const Vector2d q = session_->MoveBeacon(sel, b.pos_m + d);
    Say(b.name + " at (" + FormatPrintf("%.4f", q.x()) + ", " + FormatPrintf("%.4f", q.y()) + ") m");
  } else if (sym == "c" || sym == "C") {
    // the next (previous) code of the family that no other beacon emits.
    const int nc = s.sensor.code_family_size;
    int i = std::max(1, b.code_index);
    for (int k = 0; k < nc; ++k) {
      i = (i - 1 + (sym == "C" ? nc - 1 : 1)) % nc + 1;
      if (session_->CodeOwner(sel, i) < 0) break;
    }
    Say(b.name + " code C" + std::to_string(session_->SetCode(sel, i)));
  } else if (sym == "plus" || sym == "equal" || sym == "minus") {
    const double p = session_->SetPower(sel, b.power_w + (sym == "minus" ? -kPowerStepW : kPowerStepW));
    Say(b.name + " LED power " + FormatPrintf("%g", p * 1e3) + " mW");
  } else if (sym == "bracketright" || sym == "bracketleft") {
    const double a = session_->SetLens(s.sensor.lens_area_m2 + (sym == "bracketleft" ? -kLensStepM2 : kLensStepM2));
    Say("lens area " + FormatPrintf("%g", a * 1e6) + " mm2");
  } else if ((sym == "comma" || sym == "period") && !s.robots.empty()) {
    const RobotDef& r = s.robots[static_cast<size_t>(m.robot)];
    const double h = session_->TurnRobot(m.robot, r.pose.heading_rad + (sym == "comma" ? kTurnStepRad : -kTurnStepRad));
    Say(r.name + " heading " + FormatPrintf("%.1f", RadToDeg(h)) + " deg");
  } else if (sym == "P" || sym == "K" || sym == "L") {
    m.entry = sym == "P" ? Impl::Entry::kPower : sym == "K" ? Impl::Entry::kCode : Impl::Entry::kLens;
    m.entry_text.clear();
    stale = kStaleOverlay;
  } else if (sym == "s") {
    Save();
    stale = kStaleOverlay;
  } else if (sym == "o") {
    StartOptimizer();
    stale = kStaleOverlay;
  } else if (sym == "p") {
    render::RgbaImage image;
    bool changed = false;
    std::string why;
    const std::string name = session_->scene().name + "-tune-" + FormatPrintf("%03.0f", ++m.png_counter) + ".png";
    const std::string path = (std::filesystem::path(options_.png_dir) / name).string();
    if (Frame(&image, &changed, &why) && render::WritePng(path, image, &why)) Say("wrote " + path);
    else Say("PNG not written: " + why);
    stale = kStaleOverlay;
  } else if ((sym == "z" && !shift) || sym == "y" || (sym == "Z" || (sym == "z" && shift))) {
    const bool redo = sym == "y" || sym == "Z" || (sym == "z" && shift);
    const std::string label = redo ? session_->redo_label() : session_->undo_label();
    const bool done = redo ? session_->Redo() : session_->Undo();
    Say(done ? std::string(redo ? "redo: " : "undo: ") + label : std::string(redo ? "nothing to redo" : "nothing to undo"));
  } else if (sym == "r") {
    session_->Reset();
    Say("reset to the scene as loaded");
  } else if (sym == "m") {
    const bool on = !m.ro.layers.has(render::Layer::kHeatmap);
    m.ro.layers.set(render::Layer::kHeatmap, on);
    // the table and the panel move: lay out and place every widget now.
    std::string why;
    if (!Layout(&why)) m.layers_changed = true;
    Say(on ? "heatmap on" : "heatmap off");
  } else {
    return;
  }
  SyncWidgets();
  stale_ |= stale;
}

void TuneView::StartOptimizer() {
  Impl& m = *impl_;
  if (busy()) return;
  const SceneDef scene = session_->scene();
  PlacementOptions po = PlacementOptionsFrom(scene);
  po.beacons = static_cast<int>(scene.beacons.size());
  m.optimizer = std::async(std::launch::async, [scene, po] { return OptimizePlacement(scene, po); });
  Say(std::string("optimizer running (") + ToString(po.objective) + " objective)...");
}

bool TuneView::busy() const { return impl_->optimizer.valid() || impl_->anim_step > 0; }

void TuneView::Tick() {
  Impl& m = *impl_;
  if (m.optimizer.valid() && m.optimizer.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    const PlacementResult r = m.optimizer.get();
    if (r.status != PlacementStatus::kOk) {
      Say(std::string("optimizer: ") + r.message);
      return;
    }
    m.anim_from.clear();
    for (const BeaconDef& b : session_->scene().beacons) m.anim_from.push_back(b.pos_m);
    m.anim_to = r.best_m;
    if (m.anim_to == m.anim_from) {
      Say("optimizer: this placement is already the best found");
      return;
    }
    m.anim_note = std::string("optimizer (") + ToString(PlacementOptionsFrom(session_->scene()).objective) + "): " +
                  FormatPrintf("%.3g", r.original.objective_mm) + " -> " + FormatPrintf("%.3g", r.best.objective_mm) + " mm, " +
                  std::to_string(r.evaluations) + " maps in " + FormatPrintf("%.1f", r.seconds) + " s";
    session_->Begin("optimize");
    m.anim_step = 1;
    Say("animating to the optimizer's answer...");
  }
  if (m.anim_step <= 0) return;
  const int n = options_.animation_steps;
  const double t = Smooth(static_cast<double>(m.anim_step) / n);
  std::vector<Vector2d> at(m.anim_from.size());
  for (size_t b = 0; b < at.size(); ++b) at[b] = m.anim_step >= n ? m.anim_to[b] : (1 - t) * m.anim_from[b] + t * m.anim_to[b];
  session_->PlaceBeacons(at);
  if (m.anim_step >= n) {
    m.anim_step = 0;
    session_->End();
    Say(m.anim_note);
  } else {
    ++m.anim_step;
  }
  SyncWidgets();
  stale_ |= kStaleScene;
}

void TuneView::Refresh() {
  Impl& m = *impl_;
  const bool dragging = m.drag != Impl::Drag::kNone || m.anim_step > 0;
  m.cache.Update(session_->scene(), session_->TakeTouched(), dragging);
  if (m.cache.last_simulated() || m.cache.last_mapped()) m.composed = false;
}

void TuneView::ComposeOverlay() {
  Impl& m = *impl_;
  vtkGenericOpenGLRenderWindow* win = m.renderer.window()->window();
  if (m.hud) m.renderer.window()->DropRenderer(m.hud);
  win->GetRenderers()->RemoveItem(m.widgets);
  // the widgets over the scene, the HUD and the help over the widgets.
  win->AddRenderer(m.widgets);
  const int W = m.W(), H = m.H();
  render::View page(win, W, H, {0, 0, W, H}, {0.5 * W, 0.5 * H}, 1.0, render::kPaper);
  m.hud = page.renderer();
  m.hud->SetPreserveColorBuffer(1);
  const SceneDef& s = session_->scene();
  const Hud& hud = m.cache.hud();
  const double x0 = m.stats.main_x_px + 12, top = m.stats.main_y_px + m.stats.main_h_px - 10;

  // the HUD: the map's numbers, its grid and colour scale, what each robot sees, the
  // selection; wrapped to the table view (left of the help hint).
  const int text_px = W >= 1000 ? 14 : 12;
  std::string text = hud.ErrorLine() + "\n" +
                     (hud.coarse ? "coarse " + FormatPrintf("%.0f", hud.cell_mm) + " mm grid while dragging"
                                 : FormatPrintf("%.0f", hud.cell_mm) + " mm grid, as beams map") +
                     (m.ro.layers.has(render::Layer::kHeatmap) ? ";   " + HeatScaleText() : "");
  for (size_t r = 0; r < hud.robots.size(); ++r) text += "\n" + hud.RobotLine(s, r);
  const BeaconDef& b = s.beacons[static_cast<size_t>(session_->selected())];
  text += "\nselected " + b.name + ": " + CodeLabel(b) + ", " +
          FormatPrintf("%g", b.power_w * 1e3) + " mW   lens " + FormatPrintf("%g", s.sensor.lens_area_m2 * 1e6) + " mm\u00b2" +
          (session_->dirty() ? "   * unsaved changes" : "");
  render::TextStyle ts;
  ts.size_px = text_px;
  ts.v = render::VAlign::kTop;
  ts.background = kBox;
  ts.background_opacity = 0.88;
  const double hint_w = render::TextSize("h: help", ts).x() + 24.0;
  page.TextPx(render::WrapText(text, ts, m.stats.main_w_px - 24.0 - hint_w), x0, top, ts);

  // the status line: the last message, or the value being typed.
  std::string status = message_;
  if (m.entry != Impl::Entry::kNone) {
    const char* what = m.entry == Impl::Entry::kPower ? "LED power of " : m.entry == Impl::Entry::kCode ? "code index of " : "";
    status = std::string("type the ") + what + (m.entry == Impl::Entry::kLens ? "lens area (mm\u00b2)" : b.name + (m.entry == Impl::Entry::kPower ? " (mW)" : "")) +
             ": " + m.entry_text + "_   (Return applies, Esc cancels)";
  }
  render::TextStyle st;
  st.size_px = text_px;
  st.bold = m.entry != Impl::Entry::kNone;
  st.v = render::VAlign::kBottom;
  st.background = kBox;
  st.background_opacity = status.empty() ? 0.0 : 0.88;
  if (!status.empty()) page.TextPx(render::WrapText(status, st, m.stats.main_w_px - 24.0), x0, m.stats.main_y_px + 10, st);
  render::TextStyle hint = st;
  hint.bold = false;
  hint.h = render::HAlign::kRight;
  hint.v = render::VAlign::kTop;
  hint.colour = render::kMutedInk;
  hint.background_opacity = 0.0;
  page.TextPx("h: help", m.stats.main_x_px + m.stats.main_w_px - 12, top, hint);

  // the sliders' heading in the side panel.
  Vector2d p1, p2;
  m.SliderEnds(0, &p1, &p2);
  render::TextStyle head;
  head.size_px = text_px + 1;
  head.bold = true;
  head.v = render::VAlign::kTop;
  const std::string heading = "Tune (drag, or keys: see h)";
  page.TextPx(render::TextSize(heading, head).x() <= p2.x() - p1.x() + 16 ? heading : "Tune (keys: h)", p1.x() - 8,
              m.sliders_top - 2, head);

  // the help overlay: every key.
  if (m.help) {
    const std::vector<std::pair<std::string, std::string>> lines = HelpLines();
    const double row = 19, w = std::min(640.0, m.stats.main_w_px - 40.0);
    const double h = row * (static_cast<double>(lines.size()) + 2.5);
    const double cx = m.stats.main_x_px + 0.5 * m.stats.main_w_px, cy = m.stats.main_y_px + 0.5 * m.stats.main_h_px;
    const double left = cx - 0.5 * w, right = cx + 0.5 * w, low = cy - 0.5 * h, high = cy + 0.5 * h;
    page.Fill({{left, low}, {right, low}, {right, high}, {left, high}}, kBox, 0.94, 0.5);
    page.Line({{left, low}, {right, low}, {right, high}, {left, high}}, render::kInk, 1.5, 0.6, 0.0, true);
    render::TextStyle title;
    title.size_px = 16;
    title.bold = true;
    title.v = render::VAlign::kTop;
    page.TextPx("beams tune: mouse and keys", left + 16, high - 10, title);
    render::TextStyle k;
    k.size_px = 14;
    k.bold = true;
    k.v = render::VAlign::kTop;
    render::TextStyle d = k;
    d.bold = false;
    for (size_t i = 0; i < lines.size(); ++i) {
      const double y = high - 10 - row * (static_cast<double>(i) + 1.5);
      page.TextPx(lines[i].first, left + 16, y, k);
      page.TextPx(lines[i].second, left + 16 + 0.36 * w, y, d);
    }
  }
}

bool TuneView::Frame(render::RgbaImage* image, bool* changed, std::string* why) {
  Impl& m = *impl_;
  *changed = false;
  if (stale_ & kStaleScene) Refresh();
  if ((!m.composed || m.layers_changed) && !ComposeScene(why)) return false;
  ComposeOverlay();
  if (!m.renderer.window()->Render(image, why)) return false;
  // what the window shows has no alpha: frames and snapshots are opaque like it.
  for (size_t k = 3; k < image->rgba.size(); k += 4) image->rgba[k] = 255;
  stale_ = kStaleNone;
  *changed = true;
  return true;
}

}  // namespace beams::tune
