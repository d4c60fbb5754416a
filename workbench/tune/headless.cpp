#include "workbench/tune/headless.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "engine/number_format.h"
#include "engine/onboard/units.h"
#include "workbench/render/image.h"

namespace beams::tune {

namespace {

using Eigen::Vector2d;

// mouse moves between press and release, like a hand would make.
constexpr int kDragSteps = 8;
// a robot's heading knob is dragged this far from the robot (a longer lever: finer angle).
constexpr double kTurnLeverM = 0.8;

Eigen::Vector2i Px(const Vector2d& p) { return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))}; }

// press at `from`, move in steps, release at `to` (window pixels).
void Drag(TuneView& view, const Eigen::Vector2i& from, const Eigen::Vector2i& to) {
  view.MouseMove(from.x(), from.y());
  view.MouseButton(true, from.x(), from.y());
  for (int k = 1; k <= kDragSteps; ++k) {
    const double t = static_cast<double>(k) / kDragSteps;
    view.MouseMove(static_cast<int>(std::lround(from.x() + t * (to.x() - from.x()))),
                   static_cast<int>(std::lround(from.y() + t * (to.y() - from.y()))));
  }
  view.MouseButton(false, to.x(), to.y());
}

void Press(TuneView& view, const char* name) {
  KeySpec k;
  std::string why;
  if (ParseKey(name, &k, &why)) view.Key(k);
}

void Type(TuneView& view, const std::string& text) {
  for (char c : text) {
    KeySpec k;
    if (KeyFromChar(c, &k)) view.Key(k);
  }
}

// select beacon b the way a person would: its number key, or Tab until it is selected.
void SelectBeacon(TuneView& view, int b) {
  const int n = static_cast<int>(view.session().scene().beacons.size());
  if (b < 9) {
    Type(view, std::to_string(b + 1));
    return;
  }
  for (int k = 0; k < n && view.session().selected() != b; ++k) Press(view, "Tab");
}

std::string Where(const Vector2d& p) { return "(" + FormatSignificant(p.x()) + ", " + FormatSignificant(p.y()) + ")"; }

std::string PxText(const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
  return "[press " + std::to_string(a.x()) + "," + std::to_string(a.y()) + " release " + std::to_string(b.x()) + "," +
         std::to_string(b.y()) + "]";
}

}  // namespace

std::string HudLine(TuneView& view) {
  const SceneDef& scene = view.session().scene();
  const Hud& hud = view.hud();
  const PrecisionSummary& s = hud.summary;
  const BeaconDef& b = scene.beacons[static_cast<size_t>(view.session().selected())];
  std::string line = "hud: worst_mm=" + FormatSignificant(s.max_mm) + " p95_mm=" + FormatSignificant(s.p95_mm) + " mean_mm=" + FormatSignificant(s.mean_mm) +
                     " grid_mm=" + FormatSignificant(hud.cell_mm) + " coarse=" + (hud.coarse ? "1" : "0") +
                     " collision_cells=" + std::to_string(s.collision_cells) + " no_fix_cells=" + std::to_string(hud.no_fix_cells) +
                     " no_fix_collision_cells=" + std::to_string(hud.no_fix_collision_cells) +
                     " heat_min_mm=" + FormatSignificant(view.heat_min_mm()) + " heat_max_mm=" + FormatSignificant(view.heat_max_mm()) +
                     " bar_min_mm=" + FormatSignificant(view.bar_min_mm()) + " bar_max_mm=" + FormatSignificant(view.bar_max_mm()) +
                     " selected=" + b.name + " power_mw=" + FormatSignificant(b.power_w * 1e3) +
                     " slider_power_mw=" + FormatSignificant(view.SliderValue(SliderKind::kPower)) +
                     " lens_mm2=" + FormatSignificant(scene.sensor.lens_area_m2 * 1e6) +
                     " slider_lens_mm2=" + FormatSignificant(view.SliderValue(SliderKind::kLens)) +
                     " window=" + std::to_string(view.width_px()) + "x" + std::to_string(view.height_px()) +
                     " widget_offset_px=" + FormatFixed(view.WidgetOffsetPx(), 2);
  for (size_t r = 0; r < hud.robots.size(); ++r) {
    const RobotHud& h = hud.robots[r];
    line += " " + scene.robots[r].name + ".visible=" + std::to_string(h.visible) + "/" + std::to_string(h.beacons) + " " +
            scene.robots[r].name + ".collisions=" + std::to_string(h.collisions.size());
  }
  return line;
}

ReplayResult ReplayScript(TuneView& view, const Script& script, const std::string& source, const std::string& out_dir,
                          std::FILE* log, const std::function<bool()>& stop) {
  ReplayResult result;
  Session& session = view.session();
  int line = 0;
  view.on_message = [&](const std::string& m) { std::fprintf(log, "  %s:%d: %s\n", source.c_str(), line, m.c_str()); };
  for (const ScriptCommand& c : script.commands) {
    if (stop && stop()) {
      result.interrupted = true;
      break;
    }
    line = c.line;
    const SceneDef& s = session.scene();
    std::string note;
    switch (c.op) {
      case ScriptOp::kDragBeacon: {
        const Vector2d before = s.beacons[static_cast<size_t>(c.index)].pos_m;
        const Eigen::Vector2i a = Px(view.ToWindowPx(before)), b = Px(view.ToWindowPx({c.x, c.y}));
        Drag(view, a, b);
        note = s.beacons[static_cast<size_t>(c.index)].name + " " + Where(before) + " -> " +
               Where(s.beacons[static_cast<size_t>(c.index)].pos_m) + " m " + PxText(a, b);
        break;
      }
      case ScriptOp::kDragRobot: {
        const Vector2d before = s.robots[static_cast<size_t>(c.index)].pose.pos_m;
        const Eigen::Vector2i a = Px(view.ToWindowPx(before)), b = Px(view.ToWindowPx({c.x, c.y}));
        Drag(view, a, b);
        note = s.robots[static_cast<size_t>(c.index)].name + " " + Where(before) + " -> " +
               Where(s.robots[static_cast<size_t>(c.index)].pose.pos_m) + " m " + PxText(a, b);
        break;
      }
      case ScriptOp::kRotateRobot: {
        const RobotDef& r = s.robots[static_cast<size_t>(c.index)];
        const double a_rad = DegToRad(c.x);
        const Eigen::Vector2i a = Px(view.HeadingKnobPx(c.index));
        const Eigen::Vector2i b = Px(view.ToWindowPx(r.pose.pos_m + kTurnLeverM * Vector2d(std::cos(a_rad), std::sin(a_rad))));
        Drag(view, a, b);
        note = r.name + " heading " + FormatSignificant(RadToDeg(s.robots[static_cast<size_t>(c.index)].pose.heading_rad)) + " deg " + PxText(a, b);
        break;
      }
      case ScriptOp::kDragPixels: {
        const Eigen::Vector2i a(static_cast<int>(c.x), static_cast<int>(c.y)), b(static_cast<int>(c.to_x), static_cast<int>(c.to_y));
        Drag(view, a, b);
        note = PxText(a, b);
        break;
      }
      case ScriptOp::kClick: {
        const int x = static_cast<int>(c.x), y = static_cast<int>(c.y);
        view.MouseMove(x, y);
        view.MouseButton(true, x, y);
        view.MouseButton(false, x, y);
        break;
      }
      case ScriptOp::kSlider: {
        const BeaconDef& b = s.beacons[static_cast<size_t>(session.selected())];
        const double now = c.slider == SliderKind::kPower ? b.power_w * 1e3
                           : c.slider == SliderKind::kCode ? std::max(1, b.code_index)
                                                           : s.sensor.lens_area_m2 * 1e6;
        const Eigen::Vector2i from = Px(view.SliderKnobPx(c.slider, now)), to = Px(view.SliderKnobPx(c.slider, c.value));
        Drag(view, from, to);
        note = std::string(ToString(c.slider)) + " slider " + PxText(from, to);
        break;
      }
      case ScriptOp::kSetPower:
      case ScriptOp::kSetCode:
        SelectBeacon(view, c.index);
        Type(view, c.op == ScriptOp::kSetPower ? "P" : "K");
        Type(view, FormatSignificant(c.value));
        Press(view, "Return");
        break;
      case ScriptOp::kSetLens:
        Type(view, "L");
        Type(view, FormatSignificant(c.value));
        Press(view, "Return");
        break;
      case ScriptOp::kKey: view.Key(c.key); break;
      case ScriptOp::kOptimize: Press(view, "o"); break;
      case ScriptOp::kSnapshot: {
        render::RgbaImage image;
        bool changed = false;
        std::string why;
        const std::string path = (std::filesystem::path(out_dir) / c.file).string();
        if (!view.Frame(&image, &changed, &why) || !render::WritePng(path, image, &why)) {
          result.ok = false;
          result.error = source + ":" + std::to_string(c.line) + ": " + c.text + ": " + why;
          return result;
        }
        note = "wrote " + path;
        break;
      }
      case ScriptOp::kResize: {
        std::string why;
        if (!view.Resize(static_cast<int>(c.x), static_cast<int>(c.y), &why)) {
          result.ok = false;
          result.error = source + ":" + std::to_string(c.line) + ": " + c.text + ": " + why;
          return result;
        }
        break;
      }
      case ScriptOp::kHud: break;
      case ScriptOp::kClose: result.closed = true; break;
    }
    // the optimizer's thread and its animation run to their end before the next line.
    while (view.busy()) {
      view.Tick();
      if (view.busy()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::fprintf(log, "%s:%d: %s%s\n", source.c_str(), c.line, c.text.c_str(), note.empty() ? "" : (": " + note).c_str());
    if (c.op == ScriptOp::kHud) {
      view.Refresh();
      std::fprintf(log, "%s\n", HudLine(view).c_str());
    }
    ++result.lines_done;
    if (result.closed || view.close_requested()) {
      result.closed = true;
      break;
    }
  }
  std::fflush(log);
  return result;
}

}  // namespace beams::tune
