// `beams track`: every robot of a scene on its trajectory, its sweep, decoder and odometry
// over the run, and the pose per turn by the three methods of engine/track.h (raw
// triangulation, odometry-compensated triangulation, EKF) against the truth; then the RMS
// position and heading error of each method, over the run and while the robot rotates,
// and what the ghosts and the IR interference did.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "engine/number_format.h"
#include "engine/track.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/json_documents.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct TrackCliOptions {
  std::string scene_path;
  std::optional<uint64_t> seed;
  std::optional<double> duration_s;
  std::string robot;
  Format format = Format::kTable;
  bool summary = false;
  int threads = 0;  // 0: every hardware thread
};

constexpr TrackMethod kMethods[kTrackMethods] = {TrackMethod::kRaw, TrackMethod::kCompensated, TrackMethod::kEkf};

// JSON: full precision, null when the value does not exist.
std::string JsonNum(bool valid, double v) { return valid ? FormatJson(v) : "null"; }
std::string JsonNum(double v) { return FormatJson(v); }

std::string TurnJson(const SceneDef& scene, const TrackTurn& t) {
  std::string s = fmt::format(
      "{{\"robot\":\"{}\",\"turn\":{},\"time_s\":{},\"truth\":{{\"x_m\":{},\"y_m\":{},\"heading_deg\":{}}},"
      "\"yaw_rate_deg_s\":{},\"speed_mps\":{},\"beacons_seen\":{},\"occluded\":{},\"missed\":{},"
      "\"ghost_windows\":{},\"ghosts_accepted\":{},\"interference_windows\":{},\"interference_accepted\":{},"
      "\"bearings\":[",
      scene.robots[static_cast<size_t>(t.robot)].name, t.turn, JsonNum(t.time_s), JsonNum(t.truth.pos_m.x()),
      JsonNum(t.truth.pos_m.y()), JsonNum(RadToDeg(t.truth.heading_rad)), JsonNum(RadToDeg(t.yaw_rate_rad_per_s)),
      JsonNum(t.speed_mps), t.beacons_seen, t.occluded, t.missed, t.ghost_windows, t.ghosts_accepted,
      t.interference_windows, t.interference_accepted);
  for (size_t i = 0; i < t.bearings.size(); ++i) {
    const TrackBearing& b = t.bearings[i];
    s += fmt::format("{}{{\"beacon\":\"{}\",\"time_s\":{},\"bearing_deg\":{},\"kind\":\"{}\",\"matched\":{},"
                     "\"used\":{{\"raw\":{},\"compensated\":{},\"ekf\":{}}}}}",
                     i ? "," : "", scene.beacons[static_cast<size_t>(b.beacon)].name, JsonNum(b.time_s),
                     JsonNum(RadToDeg(b.bearing_rad)), ToString(b.kind), b.matched, b.used[0], b.used[1], b.used[2]);
  }
  s += "],\"methods\":{";
  for (int m = 0; m < kTrackMethods; ++m) {
    const MethodEstimate& e = t.methods[static_cast<size_t>(m)];
    s += fmt::format("{}\"{}\":{{\"ok\":{},\"status\":\"{}\",\"x_m\":{},\"y_m\":{},\"heading_deg\":{},"
                     "\"position_error_mm\":{},\"heading_error_deg\":{}}}",
                     m ? "," : "", ToString(kMethods[m]), e.ok, e.status, JsonNum(e.ok, e.pose.pos_m.x()),
                     JsonNum(e.ok, e.pose.pos_m.y()), JsonNum(e.ok, RadToDeg(e.pose.heading_rad)),
                     JsonNum(e.ok, 1e3 * e.position_error_m), JsonNum(e.ok, RadToDeg(e.heading_error_rad)));
  }
  return s + "}}";
}

std::string SummaryJson(const std::string& robot, const TrackSummary& s) {
  std::string out = fmt::format(
      "{{\"robot\":\"{}\",\"turns\":{},\"windows\":{},\"occluded\":{},\"missed\":{},\"ghost_windows\":{},"
      "\"ghosts_accepted\":{},\"interference_windows\":{},\"interference_accepted\":{},\"slips\":{},\"methods\":{{",
      robot, s.turns, s.windows, s.occluded, s.missed, s.ghost_windows, s.ghosts_accepted, s.interference_windows,
      s.interference_accepted, s.slips);
  for (int m = 0; m < kTrackMethods; ++m) {
    const MethodSummary& ms = s.methods[static_cast<size_t>(m)];
    out += fmt::format(
        "{}\"{}\":{{\"estimates\":{},\"failures\":{},\"rms_position_mm\":{},\"rms_heading_deg\":{},"
        "\"max_position_mm\":{},\"rotating_estimates\":{},\"rms_position_rotating_mm\":{},"
        "\"rms_heading_rotating_deg\":{},\"ghosts_used\":{},\"ghosts_used_four_visible\":{}}}",
        m ? "," : "", ToString(kMethods[m]), ms.estimates, ms.failures, JsonNum(ms.estimates > 0, 1e3 * ms.rms_position_m),
        JsonNum(ms.estimates > 0, RadToDeg(ms.rms_heading_rad)), JsonNum(ms.estimates > 0, 1e3 * ms.max_position_m),
        ms.rotating_estimates, JsonNum(ms.rotating_estimates > 0, 1e3 * ms.rms_position_rotating_m),
        JsonNum(ms.rotating_estimates > 0, RadToDeg(ms.rms_heading_rotating_rad)), ms.ghosts_used,
        ms.ghosts_used_four_visible);
  }
  return out + "}}";
}

std::string Cell(bool valid, double v, int decimals) { return valid ? TableNum(v, decimals) : "-"; }

void PrintTable(const SceneDef& scene, const TrackResult& r, bool summary_only) {
  std::string out;
  if (!summary_only) {
    out += fmt::format("{:>5} {:<8} {:>8} {:>7} {:>7} {:>8} {:>9} {:>4} {:>6} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8}\n",
                       "turn", "robot", "time_s", "x_m", "y_m", "hdg_deg", "yaw_deg_s", "seen", "ghosts", "raw_mm",
                       "comp_mm", "ekf_mm", "raw_deg", "comp_deg", "ekf_deg");
    for (const TrackTurn& t : r.turns) {
      const auto& m = t.methods;
      out += fmt::format("{:>5} {:<8} {:>8} {:>7} {:>7} {:>8} {:>9} {:>4} {:>6} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8}\n",
                         t.turn, scene.robots[static_cast<size_t>(t.robot)].name, TableNum(t.time_s, kSDecimals),
                         TableNum(t.truth.pos_m.x(), kMDecimals), TableNum(t.truth.pos_m.y(), kMDecimals),
                         TableHeadingDeg(t.truth.heading_rad), TableNum(RadToDeg(t.yaw_rate_rad_per_s), kDegPerSDecimals),
                         t.beacons_seen, t.ghosts_accepted, Cell(m[0].ok, 1e3 * m[0].position_error_m, kMmDecimals),
                         Cell(m[1].ok, 1e3 * m[1].position_error_m, kMmDecimals),
                         Cell(m[2].ok, 1e3 * m[2].position_error_m, kMmDecimals),
                         Cell(m[0].ok, RadToDeg(m[0].heading_error_rad), kDegDecimals),
                         Cell(m[1].ok, RadToDeg(m[1].heading_error_rad), kDegDecimals),
                         Cell(m[2].ok, RadToDeg(m[2].heading_error_rad), kDegDecimals));
      if (out.size() > (1 << 16)) {
        WriteStdout(out);
        out.clear();
      }
    }
    out += "\n";
  }
  out += fmt::format("{:<8} {:<12} {:>9} {:>8} {:>10} {:>9} {:>9} {:>10} {:>10} {:>10} {:>7} {:>9}\n", "robot",
                     "method", "estimates", "failures", "rms_mm", "rms_deg", "rotating", "rot_rms_mm", "rot_rms_deg",
                     "max_mm", "ghosts", "ghosts_4+");
  auto rows = [&](const std::string& name, const TrackSummary& s) {
    for (int m = 0; m < kTrackMethods; ++m) {
      const MethodSummary& ms = s.methods[static_cast<size_t>(m)];
      out += fmt::format("{:<8} {:<12} {:>9} {:>8} {:>10} {:>9} {:>9} {:>10} {:>10} {:>10} {:>7} {:>9}\n", name,
                         ToString(kMethods[m]), ms.estimates, ms.failures,
                         Cell(ms.estimates > 0, 1e3 * ms.rms_position_m, kMmDecimals),
                         Cell(ms.estimates > 0, RadToDeg(ms.rms_heading_rad), kDegDecimals), ms.rotating_estimates,
                         Cell(ms.rotating_estimates > 0, 1e3 * ms.rms_position_rotating_m, kMmDecimals),
                         Cell(ms.rotating_estimates > 0, RadToDeg(ms.rms_heading_rotating_rad), kDegDecimals),
                         Cell(ms.estimates > 0, 1e3 * ms.max_position_m, kMmDecimals), ms.ghosts_used,
                         ms.ghosts_used_four_visible);
    }
  };
  for (const TrackSummary& s : r.robots) rows(scene.robots[static_cast<size_t>(s.robot)].name, s);
  if (r.robots.size() > 1) rows("all", r.all);
  const TrackSummary& a = r.all;
  out += fmt::format(
      "\nwindows {}: occluded {}, missed {}; ghost windows {}, decoded as beacons {}, used in a pose: raw {}, "
      "compensated {}, ekf {}; IR windows {}, accepted {}; odometry slips {}\n",
      a.windows, a.occluded, a.missed, a.ghost_windows, a.ghosts_accepted, a.methods[0].ghosts_used,
      a.methods[1].ghosts_used, a.methods[2].ghosts_used, a.interference_windows, a.interference_accepted, a.slips);
  WriteStdout(out);
}

int RunTrack(const TrackCliOptions& opt) {
  SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  if (opt.seed) scene.seed = *opt.seed;
  if (scene.robots.empty()) throw InputError(opt.scene_path + ": robots: expected at least one robot, found none");
  TrackOptions to;
  if (opt.duration_s) to.duration_s = *opt.duration_s;
  if (!opt.robot.empty()) {
    for (size_t r = 0; r < scene.robots.size(); ++r)
      if (scene.robots[r].name == opt.robot) to.robot = static_cast<int>(r);
    if (to.robot < 0) {
      std::string names;
      for (const RobotDef& r : scene.robots) names += (names.empty() ? "" : ", ") + r.name;
      throw InputError("--robot: expected a robot of " + opt.scene_path + " (" + names + "), found \"" + opt.robot + "\"");
    }
  }
  to.keep_turns = !opt.summary;
  to.threads = opt.threads;
  CatchInterrupt catching;
  Progress progress("beams track", 0, "robot-turns");
  const TrackResult r = Track(scene, to, [&](int64_t done, int64_t total) {
    progress.SetTotal(total);
    progress.Set(done);
    return !Interrupted();
  });
  if (!r.ok) throw InputError(opt.scene_path + ": " + r.message);
  if (opt.format == Format::kJson) {
    WriteStdout(TrackJson(scene, r));
  } else {
    PrintTable(scene, r, opt.summary);
  }
  if (r.stopped) return ReportInterrupted(progress.DoneText() + "; the summary above covers them");
  return kExitOk;
}

}  // namespace

std::string TrackJson(const SceneDef& scene, const TrackResult& r) {
  std::string out = fmt::format("{{\"scene\":\"{}\",\"seed\":{},\"duration_s\":{},\"turns_per_robot\":{},\"turns\":[",
                                scene.name, scene.seed, JsonNum(r.duration_s), r.turns_per_robot);
  for (size_t i = 0; i < r.turns.size(); ++i) out += (i ? ",\n" : "\n") + TurnJson(scene, r.turns[i]);
  out += "],\n\"robots\":[";
  for (size_t i = 0; i < r.robots.size(); ++i)
    out += (i ? "," : "") + SummaryJson(scene.robots[static_cast<size_t>(r.robots[i].robot)].name, r.robots[i]);
  return out + "],\n\"summary\":" + SummaryJson("all", r.all) + "}\n";
}

void RegisterTrack(CLI::App& app) {
  AddCommand(app, "track",
             "robots on their trajectories: pose per turn by raw triangulation, odometry-compensated "
             "triangulation and EKF, with RMS errors against the truth",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<TrackCliOptions>();
               cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
               cmd->add_option("--seed", opt->seed, "random seed (overrides the scene's seed)");
               cmd->add_option("--duration", opt->duration_s,
                               "seconds to run (default: the scene's tracking.duration_s, else the longest trajectory)")
                   ->check(CLI::Range(1e-3, 1e5));
               cmd->add_option("--robot", opt->robot, "track only this robot (the others still move and occlude)");
               AddFormatOption(cmd, &opt->format, /*with_csv=*/false);
               cmd->add_flag("--summary", opt->summary, "only the RMS summary, no per-turn lines");
               cmd->add_option("--threads", opt->threads,
                               "worker threads, one robot each at a time (0: all hardware threads; same output on any)")
                   ->check(CLI::Range(0, 1024))
                   ->default_val(0);
               return [opt] { return RunTrack(*opt); };
             });
}

}  // namespace beams::cli
