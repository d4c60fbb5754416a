#include "workbench/render/scene_render.h"

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRendererCollection.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "engine/number_format.h"
#include "engine/optics.h"
#include "engine/onboard/units.h"
#include "workbench/render/colour_map.h"
#include "workbench/render/draw.h"
#include "workbench/render/motion_layers.h"
#include "workbench/render/offscreen.h"
#include "workbench/render/scene_parts.h"
#include "workbench/render/style.h"

namespace beams::render {

namespace parts {

using Eigen::Vector2d;

// depth of each layer (camera at z = 10 looking down): later layers are nearer.
constexpr double kZTable = 0.000, kZHeat = 0.001, kZGrid = 0.002, kZBorder = 0.003, kZFov = 0.004,
                 kZWindow = 0.005, kZRay = 0.006, kZRobot = 0.007, kZEllipse = 0.008, kZBeacon = 0.009,
                 kZFrame = 0.010;

constexpr Rgb kGridMinor{0.886, 0.867, 0.816};
constexpr Rgb kGridMajor{0.776, 0.749, 0.671};
constexpr Rgb kRobotColour{0.20, 0.32, 0.55};
constexpr Rgb kFovColour{0.95, 0.72, 0.15};
constexpr Rgb kTrueRay{0.15, 0.15, 0.15};
constexpr Rgb kRejected{0.80, 0.10, 0.10};
constexpr Rgb kEllipseColour{0.78, 0.08, 0.28};
constexpr Rgb kScatter{0.10, 0.10, 0.10};

Vector2d Dir(double a) { return {std::cos(a), std::sin(a)}; }

std::string Fmt(const char* f, double v) { return FormatPrintf(f, v); }

std::string Wrap(const std::string& text, const TextStyle& style, double width_px) {
  auto fits = [&](const std::string& line) { return TextSize(line, style).x() <= width_px; };
  // greedy: pieces joined by `sep` while the line fits.
  auto fill = [&](const std::vector<std::string>& pieces, const std::string& sep, std::vector<std::string>* lines) {
    std::string line;
    for (const std::string& p : pieces) {
      if (!line.empty() && fits(line + sep + p)) line += sep + p;
      else if (line.empty()) line = p;
      else lines->push_back(line), line = p;
    }
    if (!line.empty()) lines->push_back(line);
  };
  auto split = [](const std::string& t, const std::string& sep) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t at; (at = t.find(sep, start)) != std::string::npos; start = at + sep.size())
      if (at > start) out.push_back(t.substr(start, at - start));
    if (start < t.size()) out.push_back(t.substr(start));
    return out;
  };
  std::string out;
  for (const std::string& para : split(text, "\n")) {
    std::vector<std::string> fields;
    fill(split(para, "   "), "   ", &fields);
    for (const std::string& f : fields) {
      std::vector<std::string> lines;
      if (fits(f)) lines.push_back(f);
      else fill(split(f, " "), " ", &lines);
      for (const std::string& l : lines) out += (out.empty() ? "" : "\n") + l;
    }
  }
  return out;
}

// a magnified view of a small region: where it looks, how much it magnifies.
struct Inset {
  std::string title;
  std::string detail;  // second line
  Vector2d centre_m{0.0, 0.0};
  double half_m = 0.01;  // half the side of the square region shown
  PixelRect rect;
};

Rgb BeaconColour(int b) { return PaletteColour(b); }

// the turn whose windows and rays are drawn: the last one simulated.
const TurnRecord* LastTurn(const RobotFrame& rf) { return rf.turns.empty() ? nullptr : &rf.turns.back(); }

double TurretAngle(const Ctx& c, const RobotFrame& rf) {
  if (c.options.has_turret) return c.options.turret_rad;
  for (const BeaconView& v : rf.views)
    if (v.in_range()) return v.bearing_rad;
  return 0.0;
}

// ---- layers (each draws into one view) ----

void DrawTable(View& v, const Ctx& c) {
  const TableDef& t = c.frame.scene.table;
  const std::vector<Vector2d> rect = {{0, 0}, {t.width_m, 0}, {t.width_m, t.height_m}, {0, t.height_m}};
  v.Fill(rect, kTableFill, 1.0, kZTable);
  // grid: 0.1 m minor, 0.5 m major (coarser on a big hall).
  const double major = t.width_m > 6.0 ? 1.0 : 0.5, minor = major / 5.0;
  const bool heat = c.options.layers.has(Layer::kHeatmap) && c.frame.has_map;
  const double grid_opacity = heat ? 0.35 : 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double len = axis == 0 ? t.width_m : t.height_m, other = axis == 0 ? t.height_m : t.width_m;
    const int n = static_cast<int>(std::floor(len / minor + 1e-9));
    for (int i = 1; i <= n; ++i) {
      const double at = i * minor;
      if (at >= len - 1e-9) break;
      const bool is_major = std::abs(std::remainder(at, major)) < 1e-9;
      const Vector2d a = axis == 0 ? Vector2d(at, 0) : Vector2d(0, at);
      const Vector2d b = axis == 0 ? Vector2d(at, other) : Vector2d(other, at);
      v.Line({a, b}, heat ? Rgb{1, 1, 1} : (is_major ? kGridMajor : kGridMinor), is_major ? 1.5 : 1.0, kZGrid, 0.0,
             false, grid_opacity);
    }
  }
  v.Line(rect, kInk, 3.0 * c.m.s, kZBorder, 0.0, true);
  if (c.inset) return;
  // axis labels every major step, outside the table.
  TextStyle ts;
  ts.size_px = c.m.small;
  ts.colour = kMutedInk;
  // a tick label next to a beacon would be hidden by it: left out.
  auto clear = [&](const Vector2d& p) {
    for (const BeaconDef& b : c.frame.scene.beacons)
      if ((v.ToPx(b.pos_m) - v.ToPx(p)).norm() < 30.0 * c.m.s) return false;
    return true;
  };
  for (double x = major; x <= t.width_m + 1e-9; x += major) {
    ts.h = HAlign::kCentre;
    ts.v = VAlign::kTop;
    if (clear({x, 0.0})) v.Text(Fmt("%.1f", x), {x, 0.0}, ts, 0, -6 * c.m.s);
  }
  for (double y = major; y <= t.height_m + 1e-9; y += major) {
    ts.h = HAlign::kRight;
    ts.v = VAlign::kCentre;
    if (clear({0.0, y})) v.Text(Fmt("%.1f", y), {0.0, y}, ts, -8 * c.m.s, 0);
  }
  ts.h = HAlign::kLeft;
  ts.v = VAlign::kTop;
  v.Text("x (m)", {t.width_m, 0.0}, ts, 14 * c.m.s, -6 * c.m.s);
  ts.h = HAlign::kRight;
  ts.v = VAlign::kCentre;
  v.Text("y (m)", {0.0, t.height_m - 0.5 * major}, ts, -8 * c.m.s, 0);
}

// a metric scale bar in the view's lower-right corner.
void DrawScaleBar(View& v, const Ctx& c, Rgb ink) {
  const double span_m = v.max_m().x() - v.min_m().x();
  const double len_m = NiceNumber(0.18 * span_m, false);
  const Vector2d end = v.max_m() + Vector2d(-v.M(16 * c.m.s), 0.0);
  const Vector2d right{end.x(), v.min_m().y() + v.M(18 * c.m.s)};
  const Vector2d left = right - Vector2d(len_m, 0.0);
  const double tick = v.M(5 * c.m.s);
  v.Line({left + Vector2d(0, tick), left, right, right + Vector2d(0, tick)}, ink, 2.0 * c.m.s, kZFrame);
  TextStyle ts;
  ts.size_px = c.m.small;
  ts.colour = ink;
  ts.h = HAlign::kCentre;
  ts.v = VAlign::kBottom;
  const std::string text = len_m >= 0.1 ? Fmt("%g m", len_m) : len_m >= 0.001 ? Fmt("%g mm", len_m * 1e3)
                                                                               : Fmt("%g \u00b5m", len_m * 1e6);
  v.Text(text, 0.5 * (left + right), ts, 0, 4 * c.m.s);
}

void DrawHeatmap(View& v, const Ctx& c) {
  const PrecisionMap& map = c.frame.map;
  std::vector<uint8_t> rgb;
  rgb.reserve(static_cast<size_t>(map.nx) * map.ny * 3);
  for (double val : map.values_mm) {
    const Rgb col = std::isfinite(val) ? MapColour(val, c.heat_lo, c.heat_hi, c.heat_log) : kNoFix;
    for (double ch : {col.r, col.g, col.b}) rgb.push_back(static_cast<uint8_t>(std::lround(std::clamp(ch, 0.0, 1.0) * 255.0)));
  }
  v.Image(rgb, map.nx, map.ny, map.origin_m, map.cell_m, kZHeat);
}

void DrawFov(View& v, const Ctx& c) {
  const SceneDef& s = c.frame.scene;
  double power = 0.0;
  for (const BeaconDef& b : s.beacons) power = std::max(power, b.power_w);
  const double range = MaxRange_m(s.sensor, power);
  for (const RobotFrame& rf : c.frame.robots) {
    const Pose2& pose = s.robots[static_cast<size_t>(rf.robot)].pose;
    const double a = pose.heading_rad + TurretAngle(c, rf), half = s.sensor.fov_sigma_rad;
    std::vector<Vector2d> cone = {pose.pos_m};
    for (const Vector2d& p : Arc(pose.pos_m, range, a - half, a + half, 16)) cone.push_back(p);
    v.Fill(cone, kFovColour, 0.30, kZFov);
    v.Line(cone, kFovColour, 1.5 * c.m.s, kZFov, 0.0, true);
    // the range limit around the robot.
    v.Circle(pose.pos_m, range, kFovColour, 1.5 * c.m.s, kZFov, 10 * c.m.s);
    if (c.inset) continue;
    TextStyle ts;
    ts.size_px = c.m.small;
    ts.colour = {0.55, 0.38, 0.0};
    ts.background_opacity = 0.75;
    // the label sits on the cone, inside the view, 45 % of the way out.
    const Vector2d lo = v.min_m(), hi = v.max_m();
    double t_max = range;
    const Vector2d d = Dir(a);
    for (int k = 0; k < 2; ++k) {
      if (std::abs(d[k]) < 1e-12) continue;
      const double bound = d[k] > 0 ? hi[k] : lo[k];
      t_max = std::min(t_max, (bound - pose.pos_m[k]) / d[k]);
    }
    const Vector2d at = pose.pos_m + 0.55 * t_max * d;
    ts.h = HAlign::kCentre;
    ts.v = VAlign::kBottom;
    v.Text("turret FOV \u00b1" + Fmt("%.2f", RadToDeg(half)) + "\u00b0 (1 sigma), range " + Fmt("%.2f", range) + " m", at,
           ts, 0, 10 * c.m.s);
  }
}

// true window wedge, measured window arc, per beacon of the last turn.
void DrawWindows(View& v, const Ctx& c) {
  const SceneDef& s = c.frame.scene;
  for (const RobotFrame& rf : c.frame.robots) {
    const TurnRecord* rec = LastTurn(rf);
    if (!rec) continue;
    const Pose2& pose = s.robots[static_cast<size_t>(rf.robot)].pose;
    for (const Observation& o : rec->observations) {
      if (!o.in_range) continue;
      const double d = o.truth.distance_m;
      const double a = pose.heading_rad + o.truth.bearing_rad, hw = 0.5 * o.truth.window_rad;
      const bool rejected = o.status == ObservationStatus::kRejected;
      const Rgb col = rejected ? kRejected : BeaconColour(o.beacon);
      std::vector<Vector2d> wedge = {pose.pos_m};
      for (const Vector2d& p : Arc(pose.pos_m, d, a - hw, a + hw, 24)) wedge.push_back(p);
      v.Fill(wedge, col, rejected ? 0.12 : 0.20, kZWindow);
      v.Line(wedge, col, 1.0 * c.m.s, kZWindow, rejected ? 6 * c.m.s : 0.0, true);
      if (o.status == ObservationStatus::kMissed) continue;
      // the measured window [Phi_r, Phi_f] as a thick arc just short of the beacon.
      const Detection& det = o.detection;
      double r0 = pose.heading_rad + det.phi_r_rad, r1 = pose.heading_rad + det.phi_f_rad;
      if (r1 < r0) r1 += kTwoPi;
      v.Line(Arc(pose.pos_m, d * 0.96, r0, r1, 24), col, 3.0 * c.m.s, kZWindow);
    }
  }
}

void DrawRays(View& v, const Ctx& c) {
  const SceneDef& s = c.frame.scene;
  for (const RobotFrame& rf : c.frame.robots) {
    const Pose2& pose = s.robots[static_cast<size_t>(rf.robot)].pose;
    const TurnRecord* last = LastTurn(rf);
    if (!last) continue;
    // insets show the spread: every turn's measured ray, thin.
    if (c.inset)
      for (const TurnRecord& rec : rf.turns)
        for (const Observation& o : rec.observations)
          if (o.status == ObservationStatus::kOk)
            v.Line({pose.pos_m, pose.pos_m + 1.02 * o.truth.distance_m * Dir(pose.heading_rad + o.phi_c_rad)},
                   BeaconColour(o.beacon), 1.0, kZRay, 0.0, false, 0.45);
    for (const Observation& o : last->observations) {
      const BeaconDef& b = s.beacons[static_cast<size_t>(o.beacon)];
      const double d = (b.pos_m - pose.pos_m).norm();
      v.Line({pose.pos_m, b.pos_m}, kTrueRay, 1.2 * c.m.s, kZRay, 7 * c.m.s);
      if (o.status == ObservationStatus::kMissed || o.status == ObservationStatus::kWrong) continue;
      const bool rejected = o.status == ObservationStatus::kRejected;
      const Vector2d end = pose.pos_m + 1.04 * d * Dir(pose.heading_rad + o.phi_c_rad);
      v.Line({pose.pos_m, end}, rejected ? kRejected : BeaconColour(o.beacon), 2.0 * c.m.s, kZRay + 0.0001,
             rejected ? 4 * c.m.s : 0.0);
    }
  }
}

void DrawRobots(View& v, const Ctx& c) {
  const SceneDef& s = c.frame.scene;
  for (const RobotFrame& rf : c.frame.robots) {
    const RobotDef& r = s.robots[static_cast<size_t>(rf.robot)];
    const Vector2d p = r.pose.pos_m, d = Dir(r.pose.heading_rad), n{-d.y(), d.x()};
    if (c.inset) {
      // only the true position, as a cross of fixed pixel size.
      const double k = v.M(9);
      v.Line({p - k * d, p + k * d}, kRobotColour, 2.0, kZRobot);
      v.Line({p - k * n, p + k * n}, kRobotColour, 2.0, kZRobot);
      continue;
    }
    const double rad = std::max(r.radius_m, v.M(6));
    v.Disc(p, rad, kRobotColour, 0.18, kZRobot);
    v.Circle(p, rad, kRobotColour, 2.0 * c.m.s, kZRobot);
    // heading arrow.
    const Vector2d tip = p + 1.35 * rad * d;
    const double head = v.M(12 * c.m.s);
    v.Line({p, tip - 0.5 * head * d}, kRobotColour, 3.0 * c.m.s, kZRobot);
    v.Fill({tip, tip - head * d + 0.45 * head * n, tip - head * d - 0.45 * head * n}, kRobotColour, 1.0, kZRobot);
    v.Disc(p, v.M(3.5 * c.m.s), kRobotColour, 1.0, kZRobot);
    TextStyle ts;
    ts.size_px = c.m.label;
    ts.bold = true;
    ts.colour = kRobotColour;
    ts.h = HAlign::kCentre;
    ts.v = VAlign::kTop;
    ts.background_opacity = 0.7;
    v.Text(r.name + "  (" + Fmt("%.3f", p.x()) + ", " + Fmt("%.3f", p.y()) + ") m, " +
               Fmt("%.1f", RadToDeg(WrapTwoPi(r.pose.heading_rad))) + " deg",
           p - Vector2d(0, rad), ts, 0, -6 * c.m.s);
  }
}

void DrawEllipses(View& v, const Ctx& c) {
  for (const RobotFrame& rf : c.frame.robots) {
    std::vector<Vector2d> pts;
    for (const PoseEstimate& e : rf.estimates) pts.push_back(e.pose.pos_m);
    v.Squares(pts, c.inset ? 5.0 : 3.0, kScatter, kZEllipse);
    if (!rf.has_ellipse) continue;
    const ErrorEllipse& el = rf.ellipse;
    std::vector<Vector2d> ring;
    const Vector2d u = Dir(el.angle_rad), w{-u.y(), u.x()};
    for (int i = 0; i < 96; ++i) {
      const double t = kTwoPi * i / 96;
      ring.push_back(el.centre_m + el.semi_major_m * std::cos(t) * u + el.semi_minor_m * std::sin(t) * w);
    }
    v.Line(ring, kEllipseColour, 2.0 * c.m.s, kZEllipse + 0.0001, 0.0, true);
  }
}

void DrawBeacons(View& v, const Ctx& c) {
  const SceneDef& s = c.frame.scene;
  const Vector2d centre{0.5 * s.table.width_m, 0.5 * s.table.height_m};
  for (size_t b = 0; b < s.beacons.size(); ++b) {
    const BeaconDef& bd = s.beacons[b];
    const double r = v.M(c.m.beacon_px);
    v.Disc(bd.pos_m, r * 1.3, kInk, 1.0, kZBeacon);
    v.Disc(bd.pos_m, r, BeaconColour(static_cast<int>(b)), 1.0, kZBeacon + 0.0001);
    if (c.inset) continue;
    // label outside the table, away from its centre.
    Vector2d u = bd.pos_m - centre;
    u = u.norm() > 1e-9 ? u.normalized() : Vector2d(0, 1);
    TextStyle ts;
    ts.size_px = c.m.label;
    ts.bold = true;
    ts.colour = kInk;
    ts.h = u.x() > 0.35 ? HAlign::kLeft : u.x() < -0.35 ? HAlign::kRight : HAlign::kCentre;
    ts.v = u.y() > 0.35 ? VAlign::kBottom : u.y() < -0.35 ? VAlign::kTop : VAlign::kCentre;
    const double off = 14 * c.m.s;
    const double dx = ts.h == HAlign::kLeft ? off : ts.h == HAlign::kRight ? -off : 0.0;
    const double dy = ts.v == VAlign::kBottom ? off : ts.v == VAlign::kTop ? -off : 0.0;
    ts.background_opacity = 0.7;
    ts.background = kHall;
    const std::string code = CodeLabel(bd);
    const std::string text = bd.name + "  " + code + "\n" + BitString(bd.code);
    v.Text(text, bd.pos_m, ts, dx, dy);
  }
}

// ---- side panel ----

struct LegendEntry {
  enum Kind { kLine, kDashed, kFill, kSquare, kDot } kind;
  Rgb colour;
  std::string text;
};

std::vector<LegendEntry> LegendEntries(const Ctx& c) {
  const LayerSet& L = c.options.layers;
  std::vector<LegendEntry> e;
  const double k = c.frame.options.ellipse_k_sigma;
  if (L.has(Layer::kBeacons))
    for (size_t b = 0; b < c.frame.scene.beacons.size(); ++b)
      e.push_back({LegendEntry::kDot, BeaconColour(static_cast<int>(b)),
                   "beacon " + c.frame.scene.beacons[b].name + " (window, measured ray)"});
  if (L.has(Layer::kRobots)) e.push_back({LegendEntry::kFill, kRobotColour, "robot footprint and heading"});
  if (L.has(Layer::kFov)) e.push_back({LegendEntry::kFill, kFovColour, "turret field of view, range limit"});
  if (L.has(Layer::kWindows)) e.push_back({LegendEntry::kLine, kInk, "true window (wedge), measured (arc)"});
  if (L.has(Layer::kRays)) e.push_back({LegendEntry::kDashed, kTrueRay, "true bearing"});
  if (L.has(Layer::kWindows) || L.has(Layer::kRays))
    e.push_back({LegendEntry::kDashed, kRejected, "rejected window / bearing"});
  if (L.has(Layer::kEllipses)) {
    e.push_back({LegendEntry::kLine, kEllipseColour, Fmt("%g", k) + "-sigma error ellipse (predicted)"});
    e.push_back({LegendEntry::kSquare, kScatter, "pose estimate, one per turn"});
  }
  if (L.has(Layer::kHeatmap) && c.frame.has_map) e.push_back({LegendEntry::kFill, kNoFix, "no fix (< 3 beacons, singular)"});
  for (const MotionLegend& m : MotionLegendEntries(L.has(Layer::kTrajectories) && c.frame.motion.has(), L.has(Layer::kShadows),
                                                   L.has(Layer::kGhosts) && !c.frame.scene.reflectors.empty()))
    e.push_back({static_cast<LegendEntry::Kind>(m.kind), Rgb{m.r, m.g, m.b}, m.text});
  return e;
}

// the legend's rows: their height in pixels for a font size.
double LegendRow(const Ctx& c) { return std::max(22 * c.m.s * c.legend_px / c.m.small, 1.25 * c.legend_px); }

// the width the legend needs at a font size: swatch, gap and the widest entry.
double LegendWidth(const std::vector<LegendEntry>& entries, const Metrics& m, int font_px) {
  TextStyle ts;
  ts.size_px = font_px;
  double w = 0.0;
  for (const LegendEntry& e : entries) w = std::max(w, static_cast<double>(TextSize(e.text, ts).x()));
  return 38 * m.s + w;
}

// draws the legend from the top `y` down; returns the y below it.
double DrawLegend(View& page, const Ctx& c, double x, double y) {
  const std::vector<LegendEntry> entries = LegendEntries(c);
  if (entries.empty()) return y;
  const double row = LegendRow(c), sw = 28 * c.m.s;
  TextStyle head;
  head.size_px = c.m.body;
  head.bold = true;
  head.v = VAlign::kTop;
  page.TextPx("Legend", x, y, head);
  y -= 22 * c.m.s + 4 * c.m.s;
  TextStyle ts;
  ts.size_px = c.legend_px;
  ts.v = VAlign::kCentre;
  for (const LegendEntry& e : entries) {
    const double cy = y - 0.5 * row, hh = std::min(7 * c.m.s, 0.4 * row);
    const Vector2d a{x, cy}, b{x + sw, cy};
    switch (e.kind) {
      case LegendEntry::kLine: page.Line({a, b}, e.colour, 3.0 * c.m.s, 0.5); break;
      case LegendEntry::kDashed: page.Line({a, b}, e.colour, 2.0 * c.m.s, 0.5, 6 * c.m.s); break;
      case LegendEntry::kFill:
        page.Fill({{x, cy - hh}, {x + sw, cy - hh}, {x + sw, cy + hh}, {x, cy + hh}}, e.colour, 0.6, 0.5);
        break;
      case LegendEntry::kSquare: page.Squares({{x + 0.5 * sw, cy}}, 5.0 * c.m.s, e.colour, 0.5); break;
      case LegendEntry::kDot: page.Disc({x + 0.5 * sw, cy}, std::min(c.m.beacon_px, 0.45 * row), e.colour, 1.0, 0.5); break;
    }
    page.TextPx(e.text, x + sw + 10 * c.m.s, cy, ts);
    y -= row;
  }
  return y - 8 * c.m.s;
}

// the colour bar's summary under it: the map's figures and where its scale comes from.
std::string ColourBarNote(const Ctx& c) {
  const PrecisionSummary& sum = c.frame.map.summary;
  const std::string scale = c.heat_fixed ? "fixed scale " + Fmt("%g", c.heat_lo) + "-" + Fmt("%g", c.heat_hi) + " mm"
                                         : "scale of this map, saturating at " + Fmt("%g", c.heat_hi) + " mm";
  return "mean " + Fmt("%.2f", sum.mean_mm) + " mm, 95 % " + Fmt("%.2f", sum.p95_mm) + " mm, max " + Fmt("%.1f", sum.max_mm) +
         " mm\n" + Fmt("%.0f", 100.0 * sum.share_under_threshold) + " % of the table under " + Fmt("%g", sum.threshold_mm) +
         " mm (" + Fmt("%g", c.frame.map.cell_m * 1e3) + " mm cells)\n" + scale;
}

double DrawBar(View& page, const Ctx& c, double x, double y, double w, const std::string& title,
               const std::function<Rgb(double)>& colour_at, const std::vector<std::pair<double, std::string>>& ticks,
               const std::string& note_text) {
  TextStyle head;
  head.size_px = c.m.body;
  head.bold = true;
  head.v = VAlign::kTop;
  page.TextPx(title, x, y, head);
  y -= 26 * c.m.s;
  const double h = 18 * c.m.s;
  const int n = 128;
  std::vector<Vector2d> lo, hi;
  std::vector<Rgb> col;
  for (int i = 0; i < n; ++i) {
    const double t0 = static_cast<double>(i) / n, t1 = static_cast<double>(i + 1) / n;
    lo.push_back({x + t0 * w, y - h});
    hi.push_back({x + t1 * w, y});
    col.push_back(colour_at((t0 + t1) / 2));
  }
  page.Cells(lo, hi, col, 0.5);
  page.Line({{x, y - h}, {x + w, y - h}, {x + w, y}, {x, y}}, kInk, 1.0, 0.6, 0.0, true);
  TextStyle ts;
  ts.size_px = c.m.small;
  ts.h = HAlign::kCentre;
  ts.v = VAlign::kTop;
  for (const auto& [f, label] : ticks) {
    const double px = x + f * w;
    page.Line({{px, y - h}, {px, y - h - 5 * c.m.s}}, kInk, 1.0, 0.6);
    page.TextPx(label, px, y - h - 7 * c.m.s, ts);
  }
  y -= h + 26 * c.m.s;
  TextStyle note;
  note.size_px = c.legend_px;
  note.colour = kMutedInk;
  note.v = VAlign::kTop;
  const std::string text = Wrap(note_text, note, w);
  page.TextPx(text, x, y, note);
  return y - TextSize(text, note).y() - 10 * c.m.s;
}

// the heatmap's colour bar (viridis, the map's scale) with its summary; returns the y below it.
double DrawColourBar(View& page, const Ctx& c, double x, double y, double w) {
  std::vector<std::pair<double, std::string>> ticks;
  for (double t : MapTicks(c.heat_lo, c.heat_hi, c.heat_log))
    ticks.emplace_back(MapFraction(t, c.heat_lo, c.heat_hi, c.heat_log), Fmt("%g", t));
  return DrawBar(page, c, x, y, w, "1-sigma position error (mm)", MapColourAt, ticks, ColourBarNote(c));
}

// the insets worth showing: robot 0's ellipse and scatter, the beacon whose window or
// ray error is smallest on screen, a rejected window.
std::vector<Inset> ChooseInsets(const Ctx& c, double main_ppm) {
  std::vector<Inset> out;
  const LayerSet& L = c.options.layers;
  if (c.frame.robots.empty()) return out;
  const RobotFrame& rf = c.frame.robots.front();
  const SceneDef& s = c.frame.scene;
  const RobotDef& robot = s.robots[static_cast<size_t>(rf.robot)];
  if (L.has(Layer::kEllipses) && (rf.has_ellipse || !rf.estimates.empty())) {
    double half = rf.has_ellipse ? rf.ellipse.semi_major_m * 1.25 : 0.0;
    for (const PoseEstimate& e : rf.estimates) half = std::max(half, 1.15 * (e.pose.pos_m - robot.pose.pos_m).cwiseAbs().maxCoeff());
    half = std::max(half, 0.5e-3);
    if (half * main_ppm < 40.0)
      out.push_back({robot.name + " position", Fmt("%g", c.frame.options.ellipse_k_sigma) + "-sigma ellipse, " +
                         std::to_string(rf.estimates.size()) + " estimates, semi-axes " +
                         Fmt("%.2f", rf.ellipse.semi_major_m * 1e3) + " x " + Fmt("%.2f", rf.ellipse.semi_minor_m * 1e3) + " mm",
                     robot.pose.pos_m, half, {}});
  }
  if ((L.has(Layer::kWindows) || L.has(Layer::kRays)) && !rf.turns.empty()) {
    const TurnRecord& last = rf.turns.back();
    // candidates: a rejected window first, then the smallest window on screen.
    int rejected = -1, smallest = -1;
    double smallest_px = std::numeric_limits<double>::infinity();
    for (const Observation& o : last.observations) {
      if (!o.in_range) continue;
      if (o.status == ObservationStatus::kRejected && rejected < 0) rejected = o.beacon;
      const double px = o.truth.window_rad * o.truth.distance_m * main_ppm;
      if (o.status == ObservationStatus::kOk && px < smallest_px) smallest_px = px, smallest = o.beacon;
    }
    for (int b : {smallest, rejected}) {
      if (b < 0) continue;
      const Observation& o = last.observations[static_cast<size_t>(b)];
      const double d = o.truth.distance_m, w = o.truth.window_rad * d;
      double err = 0.0, last_err_rad = 0.0;
      for (const TurnRecord& rec : rf.turns) {
        const Observation& q = rec.observations[static_cast<size_t>(b)];
        if (q.status == ObservationStatus::kMissed) continue;
        last_err_rad = q.error_rad;
        err = std::max(err, std::abs(last_err_rad) * d);
      }
      const double half = std::clamp(std::max(4.0 * err, 0.003), 0.003, std::max(0.003, 0.8 * w));
      out.push_back({s.beacons[static_cast<size_t>(b)].name + (o.status == ObservationStatus::kRejected ? " (rejected)" : "") +
                         " rays at the beacon",
                     "window " + Fmt("%.2f", RadToDeg(o.truth.window_rad)) + "\u00b0 at " + Fmt("%.2f", d) +
                         " m, bearing error " + Fmt("%+.3f", RadToDeg(last_err_rad)) + "\u00b0",
                     s.beacons[static_cast<size_t>(b)].pos_m, half, {}});
    }
  }
  if (out.size() > 3) out.resize(3);
  return out;
}

// the world layers, in order, into one view.
void DrawWorld(View& v, const Ctx& c) {
  const LayerSet& L = c.options.layers;
  if (L.has(Layer::kTable)) DrawTable(v, c);
  if (L.has(Layer::kHeatmap) && c.frame.has_map) DrawHeatmap(v, c);
  if (L.has(Layer::kFov)) DrawFov(v, c);
  if (L.has(Layer::kWindows)) DrawWindows(v, c);
  if (L.has(Layer::kShadows)) DrawShadows(v, c.frame.scene, c.frame.motion, c.m.s, kZFov + 0.0002);
  if (L.has(Layer::kTrajectories)) DrawTrajectories(v, c.frame.scene, c.frame.motion, c.m.s, kZFov + 0.0005);
  if (L.has(Layer::kRays)) DrawRays(v, c);
  if (L.has(Layer::kGhosts)) DrawGhostRays(v, c.frame.scene, c.frame.motion, c.m.s, kZRay + 0.0003);
  if (L.has(Layer::kRobots)) DrawRobots(v, c);
  if (L.has(Layer::kEllipses)) DrawEllipses(v, c);
  if (L.has(Layer::kBeacons)) DrawBeacons(v, c);
}

std::string CaptionText(const SceneFrame& f) {
  const SceneDef& s = f.scene;
  std::string codes;
  for (const BeaconDef& b : s.beacons)
    codes += (codes.empty() ? "" : ", ") + CodeLabel(b);
  double pmin = 1e9, pmax = 0;
  for (const BeaconDef& b : s.beacons) pmin = std::min(pmin, b.power_w), pmax = std::max(pmax, b.power_w);
  const std::string power = pmin == pmax ? Fmt("%g mW", pmin * 1e3) : Fmt("%g", pmin * 1e3) + "-" + Fmt("%g mW", pmax * 1e3);
  std::string line1 = "scene " + s.name + "   seed " + std::to_string(s.seed) + "   " + std::to_string(f.options.turns) +
                      " turns   table " + Fmt("%.2f", s.table.width_m) + " m x " + Fmt("%.2f", s.table.height_m) + " m   " +
                      std::to_string(s.beacons.size()) + " beacons (" + codes + " of Nc = " +
                      std::to_string(s.sensor.code_family_size) + ", " + power + ")";
  // detections per beacon over the turns of robot 0.
  std::string counts;
  if (!f.robots.empty()) {
    const RobotFrame& rf = f.robots.front();
    for (size_t b = 0; b < s.beacons.size(); ++b) {
      int ok = 0, rej = 0;
      for (const TurnRecord& rec : rf.turns) {
        ok += rec.observations[b].status == ObservationStatus::kOk;
        rej += rec.observations[b].status == ObservationStatus::kRejected;
      }
      counts += "   " + s.beacons[b].name + " " + std::to_string(ok) + " ok" + (rej ? ", " + std::to_string(rej) + " rejected" : "");
    }
  }
  const SensorDef& d = s.sensor;
  std::string line2 = Fmt("%.3f turn/s", 1.0 / d.turn_s()) + ", " + std::to_string(d.steps_per_turn) + " steps/turn, lens " +
                      Fmt("%.1f mm2", d.lens_area_m2 * 1e6) + ", threshold " + Fmt("%.1f nW", d.threshold_w * 1e9) +
                      ", FOV sigma " + Fmt("%.2f deg", RadToDeg(d.fov_sigma_rad)) + "   detections (" +
                      (f.robots.empty() ? std::string("-") : s.robots.front().name) + "):" + counts;
  return line1 + "\n" + line2;
}

Bands LayoutBands(const Metrics& m, int width_px, const std::string& title, const std::string& description,
                  const std::string& caption) {
  Bands b;
  b.title = title;
  b.title_style.size_px = m.title;
  b.title_style.bold = true;
  b.title_style.v = VAlign::kCentre;
  b.description_style.size_px = m.body;
  b.description_style.colour = kMutedInk;
  b.description_style.v = VAlign::kCentre;
  b.caption_style.size_px = m.small;
  b.caption_style.colour = kMutedInk;
  b.caption_style.v = VAlign::kCentre;
  b.description_x = m.pad + TextSize(title, b.title_style).x() + 18 * m.s;
  b.description = Wrap(description, b.description_style, width_px - b.description_x - m.pad);
  b.caption = Wrap(caption, b.caption_style, width_px - 2.0 * m.pad);
  b.title_h = std::max(m.title_h, static_cast<int>(std::lround(TextSize(b.description, b.description_style).y() + 30 * m.s)));
  b.caption_h = std::max(m.caption_h, static_cast<int>(std::lround(TextSize(b.caption, b.caption_style).y() + 24 * m.s)));
  return b;
}

void DrawBands(View& page, const Metrics& m, int height_px, const Bands& b) {
  page.TextPx(b.title, m.pad, height_px - 0.5 * b.title_h, b.title_style);
  if (!b.description.empty()) page.TextPx(b.description, b.description_x, height_px - 0.5 * b.title_h, b.description_style);
  page.TextPx(b.caption, m.pad, 0.5 * b.caption_h, b.caption_style);
}

}  // namespace parts

using namespace parts;

std::string WrapText(const std::string& text, const TextStyle& style, double width_px) { return Wrap(text, style, width_px); }

bool HeatmapRange::Validate(std::string* why) const {
  if (!set || (std::isfinite(min_mm) && std::isfinite(max_mm) && min_mm >= 0.0 && max_mm > min_mm)) return true;
  if (why) *why = "heatmap range: expected MIN_MM,MAX_MM with 0 <= MIN_MM < MAX_MM, found " + Fmt("%g", min_mm) + "," + Fmt("%g", max_mm);
  return false;
}

HeatScale ChooseHeatScale(const PrecisionMap& map, const HeatmapRange& range) { return ChooseHeatScale({&map}, range); }

HeatScale ChooseHeatScale(const std::vector<const PrecisionMap*>& maps, const HeatmapRange& range) {
  HeatScale h;
  if (range.set) {
    h.lo_mm = range.min_mm;
    h.hi_mm = range.max_mm;
    h.log = range.log();
    h.fixed = true;
    return h;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0, p95 = 0.0;
  for (const PrecisionMap* map : maps) {
    for (double v : map->values_mm)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (map->summary.p95_mm > p95) p95 = map->summary.p95_mm;
  }
  if (!(hi > 0)) lo = 0.1, hi = 1.0;
  // near-singular cells would stretch the scale: it saturates at 4x the 95th percentile.
  if (p95 > 0) hi = std::min(hi, 4.0 * p95);
  ChooseMapRange(lo, hi, &h.lo_mm, &h.hi_mm, &h.log);
  return h;
}

bool RenderOptions::Validate(std::string* why) const {
  if (width_px < 320 || height_px < 240 || width_px > 8192 || height_px > 8192) {
    if (why)
      *why = "size: expected WIDTHxHEIGHT with 320..8192 x 240..8192 pixels, found " + std::to_string(width_px) + "x" +
             std::to_string(height_px);
    return false;
  }
  return heatmap_range.Validate(why);
}

bool RenderOptionsFrom(const SceneDef& scene, RenderOptions* options, std::string* why) {
  RenderOptions o;
  o.width_px = scene.render.width_px;
  o.height_px = scene.render.height_px;
  o.has_turret = scene.render.has_turret;
  o.turret_rad = scene.render.turret_rad;
  o.heatmap_range.set = scene.render.has_heatmap_range;
  o.heatmap_range.min_mm = scene.render.heatmap_min_mm;
  o.heatmap_range.max_mm = scene.render.heatmap_max_mm;
  if (!ParseLayers(scene.render.layers, LayerSet::Default(), &o.layers, why)) return false;
  *options = o;
  return true;
}

SceneRenderer::SceneRenderer() = default;
SceneRenderer::~SceneRenderer() = default;

OffscreenWindow* SceneRenderer::window() { return window_.get(); }

bool SceneRenderer::Render(const SceneFrame& frame, const RenderOptions& options, RgbaImage* image, std::string* why,
                           RenderStats* stats) {
  if (!Compose(frame, options, why, stats) || !window_->Render(image, why)) return false;
  // backgrounds are cleared to alpha 0: opaque images cover them, transparent ones keep them.
  if (!options.transparent) MakeOpaque(image);
  return true;
}

bool SceneRenderer::Compose(const SceneFrame& frame, const RenderOptions& options, std::string* why, RenderStats* stats) {
  if (!options.Validate(why)) return false;
  const int W = options.width_px, H = options.height_px;
  if (!window_) window_ = std::make_unique<OffscreenWindow>();
  if (!window_->Init(W, H, why)) return false;
  vtkGenericOpenGLRenderWindow* win = window_->window();
  // a new frame: drop the previous frame's renderers.
  window_->DropRenderer(nullptr);

  const Metrics m(W, H);
  Ctx c{frame, options, m};
  c.legend_px = m.small;
  const LayerSet& L = options.layers;
  const SceneDef& s = frame.scene;
  const bool heat = L.has(Layer::kHeatmap) && frame.has_map;
  if (heat) {
    const HeatScale scale = ChooseHeatScale(frame.map, options.heatmap_range);
    c.heat_lo = scale.lo_mm;
    c.heat_hi = scale.hi_mm;
    c.heat_log = scale.log;
    c.heat_fixed = scale.fixed;
  }
  std::vector<PlacedText> texts;
  std::string note;

  // title and caption: wrapped to the width, their bands as tall as their lines.
  const Bands bands = LayoutBands(m, W, s.name, s.description, CaptionText(frame));
  const bool captions = L.has(Layer::kCaption);
  const int title_h = captions ? bands.title_h : 0;
  const int caption_h = captions ? bands.caption_h : 0;

  // the side panel: as wide as the legend needs (a quarter of the image at least, up to
  // 36 %), the legend's font smaller when even that is too narrow; left out when the table
  // would keep less than 240 px or the legend would need a font under 8 px.
  bool panel = L.has(Layer::kLegend) || L.has(Layer::kInsets) || heat;
  int panel_w = 0;
  if (panel) {
    const std::vector<LegendEntry> entries = L.has(Layer::kLegend) ? LegendEntries(c) : std::vector<LegendEntry>{};
    const double floor_w = std::min(0.25 * W, 460 * m.s), cap_w = 0.36 * W;
    double need = entries.empty() ? 0.0 : LegendWidth(entries, m, c.legend_px) + 2.0 * m.pad;
    while (need > cap_w && c.legend_px > 8) need = LegendWidth(entries, m, --c.legend_px) + 2.0 * m.pad;
    panel_w = static_cast<int>(std::lround(std::min(std::max(need, floor_w), cap_w)));
    if (need > cap_w || W - panel_w < 240) {
      panel = false;
      panel_w = 0;
      note = "the legend, colour bar and insets are left out at " + std::to_string(W) + "x" + std::to_string(H) +
             " (the table would be too small); give --size 640x440 or more to see them";
    }
  }

  // the page: panel, title and caption in window pixels.
  View page(win, W, H, {0, 0, W, H}, {0.5 * W, 0.5 * H}, 1.0, kPaper);
  page.LogTexts(&texts);
  // the table view: everything that matters, with room for labels around it.
  const PixelRect main{0, caption_h, W - panel_w, H - title_h - caption_h};
  Vector2d lo{0, 0}, hi{s.table.width_m, s.table.height_m};
  for (const BeaconDef& b : s.beacons) lo = lo.cwiseMin(b.pos_m), hi = hi.cwiseMax(b.pos_m);
  for (const RobotDef& r : s.robots)
    lo = lo.cwiseMin(r.pose.pos_m - Vector2d::Constant(r.radius_m)), hi = hi.cwiseMax(r.pose.pos_m + Vector2d::Constant(r.radius_m));
  if ((options.view_max_m.array() > options.view_min_m.array()).all()) lo = options.view_min_m, hi = options.view_max_m;
  // margins for the labels around the table, never more than a fifth of the view.
  const double mx = std::min(150 * m.s, 0.2 * main.w), my = std::min(62 * m.s, 0.2 * main.h);
  const Vector2d ext = (hi - lo).cwiseMax(1e-3);
  const double ppm = std::min((main.w - 2 * mx) / ext.x(), (main.h - 2 * my) / ext.y());
  View world(win, W, H, main, 0.5 * (lo + hi), ppm, kHall);
  world.LogTexts(&texts);
  DrawWorld(world, c);
  DrawScaleBar(world, c, kInk);

  if (captions) DrawBands(page, m, H, bands);

  // the side panel: legend, colour bar, insets.
  std::vector<Inset> insets;
  double panel_free_top = 0.0;
  if (panel) {
    const double px0 = W - panel_w, x = px0 + m.pad, w = panel_w - 2.0 * m.pad;
    page.Fill({{px0, caption_h}, {double(W), double(caption_h)}, {double(W), double(H - title_h)}, {px0, double(H - title_h)}},
              kPanel, 1.0, 0.1);
    page.Line({{px0, double(caption_h)}, {px0, double(H - title_h)}}, {0.8, 0.8, 0.8}, 1.0, 0.2);
    double y = H - title_h - m.pad;
    if (L.has(Layer::kLegend)) y = DrawLegend(page, c, x, y);
    if (heat) y = DrawColourBar(page, c, x, y, w);
    panel_free_top = y;
    if (L.has(Layer::kInsets)) {
      insets = ChooseInsets(c, ppm);
      TextStyle head;
      head.size_px = m.small;
      head.bold = true;
      head.v = VAlign::kBottom;
      TextStyle detail = head;
      detail.bold = false;
      detail.colour = kMutedInk;
      // each inset's two text lines, wrapped to the panel; the squares share what is left.
      std::vector<std::string> heads, details;
      double text_h = 0.0;
      for (size_t k = 0; k < insets.size(); ++k) {
        const double half = insets[k].half_m;
        heads.push_back(Wrap(std::to_string(k + 1) + ". " + insets[k].title + ", magnified x" +
                                 Fmt("%.0f", (std::min(w, 1e9) / (2.0 * half)) / ppm),
                             head, w));
        details.push_back(Wrap(insets[k].detail, detail, w));
        text_h = std::max(text_h, TextSize(heads.back(), head).y() + TextSize(details.back(), detail).y() + 8 * m.s);
      }
      const double avail = y - caption_h - m.pad;
      const int n = static_cast<int>(insets.size());
      if (n > 0) {
        const double side = std::min(w, avail / n - text_h - m.pad);
        if (side < 80) insets.clear();
        for (int k = 0; k < static_cast<int>(insets.size()); ++k) {
          Inset& in = insets[static_cast<size_t>(k)];
          const int sz = static_cast<int>(side), iw = static_cast<int>(w);
          const int top = static_cast<int>(y - text_h);
          in.rect = {static_cast<int>(x), top - sz, iw, sz};
          // the magnification of the square actually drawn.
          const std::string head_text = Wrap(std::to_string(k + 1) + ". " + in.title + ", magnified x" +
                                                 Fmt("%.0f", (sz / (2.0 * in.half_m)) / ppm),
                                             head, w);
          const double detail_h = TextSize(details[static_cast<size_t>(k)], detail).y();
          page.TextPx(details[static_cast<size_t>(k)], x, top + 3 * m.s, detail);
          page.TextPx(head_text, x, top + 3 * m.s + detail_h + 3 * m.s, head);
          page.Line({{double(in.rect.x - 1), double(in.rect.y - 1)}, {double(in.rect.x + iw + 1), double(in.rect.y - 1)},
                     {double(in.rect.x + iw + 1), double(in.rect.y + sz + 1)}, {double(in.rect.x - 1), double(in.rect.y + sz + 1)}},
                    kFrameInk, 2.0, 0.6, 0.0, true);
          y = in.rect.y - m.pad;
        }
      }
    }
  }
  // insets: the world again, magnified; their regions marked on the table view.
  for (size_t k = 0; k < insets.size(); ++k) {
    const Inset& in = insets[k];
    Ctx ci = c;
    ci.inset = true;
    View v(win, W, H, in.rect, in.centre_m, in.rect.h / (2.0 * in.half_m), kHall);
    v.LogTexts(&texts);
    DrawWorld(v, ci);
    DrawScaleBar(v, ci, kInk);
    const double h = std::max(in.half_m, world.M(7)), hw = std::max(in.half_m * in.rect.w / in.rect.h, world.M(7));
    const Vector2d a = in.centre_m - Vector2d(hw, h), b = in.centre_m + Vector2d(hw, h);
    world.Line({a, {b.x(), a.y()}, b, {a.x(), b.y()}}, kFrameInk, 1.5 * m.s, kZFrame, 0.0, true);
    TextStyle ts;
    ts.size_px = m.small;
    ts.bold = true;
    ts.colour = kFrameInk;
    ts.background_opacity = 0.75;
    ts.background = kHall;
    // the number sits at the corner facing the table's centre, clear of beacon labels.
    const Vector2d towards = Vector2d(0.5 * s.table.width_m, 0.5 * s.table.height_m) - in.centre_m;
    const bool right = towards.x() >= 0, up = towards.y() >= 0;
    ts.h = right ? HAlign::kLeft : HAlign::kRight;
    ts.v = up ? VAlign::kBottom : VAlign::kTop;
    world.Text(std::to_string(k + 1), {right ? b.x() : a.x(), up ? b.y() : a.y()}, ts, right ? 3 : -3, up ? 3 : -3);
  }
  if (stats) {
    stats->insets = static_cast<int>(insets.size());
    stats->main_px_per_m = ppm;
    stats->heat_min_mm = heat ? c.heat_lo : 0.0;
    stats->heat_max_mm = heat ? c.heat_hi : 0.0;
    stats->heat_log = heat && c.heat_log;
    stats->heat_fixed = heat && c.heat_fixed;
    stats->panel = panel;
    stats->layout_note = note;
    stats->texts = std::move(texts);
    stats->main_x_px = main.x;
    stats->main_y_px = main.y;
    stats->main_w_px = main.w;
    stats->main_h_px = main.h;
    stats->main_centre_m = 0.5 * (lo + hi);
    stats->panel_free_top_px = panel ? panel_free_top : 0.0;
    stats->panel_bottom_px = caption_h;
  }
  return true;
}

}  // namespace beams::render
