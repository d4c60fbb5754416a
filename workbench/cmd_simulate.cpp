// `beams simulate`: the sweep and the decoder on a scene, per turn, robot and beacon, or
// a summary per robot and beacon; optionally the capture file of one robot's edges.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "engine/onboard/capture.h"
#include "engine/onboard_defs.h"
#include "engine/number_format.h"
#include "engine/simulate.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct SimulateOptions {
  std::string scene_path;
  int64_t turns = 10;
  std::optional<uint64_t> seed;
  Format format = Format::kTable;
  std::string edges_path;
  std::string robot;
  bool summary = false;
};

// running mean and variance (Welford).
struct ErrorStats {
  int64_t ok = 0, rejected = 0, missed = 0, wrong = 0;
  double mean = 0.0, m2 = 0.0;
  void Add(double x) {
    ++ok;
    const double d = x - mean;
    mean += d / static_cast<double>(ok);
    m2 += d * (x - mean);
  }
  double stddev() const { return ok > 1 ? std::sqrt(m2 / static_cast<double>(ok - 1)) : 0.0; }
};

class Printer {
 public:
  Printer(const SceneDef& scene, Format format) : scene_(scene), format_(format) {}

  void Header() {
    if (format_ == Format::kTable)
      fmt::format_to(std::back_inserter(buf_), "{:>6} {:<8} {:<8} {:<8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}  {}\n",
                     "turn", "robot", "beacon", "status", "true_deg", "phi_r_deg", "phi_f_deg", "phi_b_deg",
                     "phi_c_deg", "phi_w_deg", "error_deg", "note");
    if (format_ == Format::kCsv)
      buf_ += "turn,robot,beacon,status,true_deg,phi_r_deg,phi_f_deg,phi_b_deg,phi_c_deg,phi_w_deg,error_deg,window_deg,"
              "distance_m,bad_durations,reason\n";
  }

  void Record(const TurnRecord& rec) {
    const std::string& robot = scene_.robots[static_cast<size_t>(rec.robot)].name;
    for (const Observation& o : rec.observations) {
      const std::string& beacon = scene_.beacons[static_cast<size_t>(o.beacon)].name;
      const bool seen = o.status != ObservationStatus::kMissed;
      const Detection& d = o.detection;
      const char* status = ToString(o.status);
      const double true_deg = o.in_range ? RadToDeg(o.truth.bearing_rad) : NAN;
      if (format_ == Format::kJson) {
        fmt::format_to(std::back_inserter(buf_), "{{\"turn\":{},\"robot\":\"{}\",\"beacon\":\"{}\",\"status\":\"{}\"",
                       rec.turn, robot, beacon, status);
        Field("true_deg", o.in_range, true_deg);
        Field("phi_r_deg", seen, RadToDeg(d.phi_r_rad));
        Field("phi_f_deg", seen, RadToDeg(d.phi_f_rad));
        Field("phi_b_deg", seen, RadToDeg(d.phi_b_rad));
        Field("phi_c_deg", seen, RadToDeg(o.phi_c_rad));
        Field("phi_w_deg", seen, RadToDeg(d.phi_w_rad));
        Field("error_deg", seen, RadToDeg(o.error_rad));
        Field("window_deg", o.in_range, RadToDeg(o.truth.window_rad));
        Field("distance_m", o.in_range, o.truth.distance_m);
        if (seen) {
          fmt::format_to(std::back_inserter(buf_), ",\"decoder\":\"{}\",\"bad_durations\":{},\"code_hits\":[{}]",
                         ToString(d.status), d.bad_durations, fmt::join(d.code_hits, ","));
        }
        fmt::format_to(std::back_inserter(buf_), ",\"reason\":\"{}\"}}\n", Reason(o));
      } else if (format_ == Format::kCsv) {
        fmt::format_to(std::back_inserter(buf_), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", rec.turn, robot,
                       beacon, status, Cell(o.in_range, true_deg), Cell(seen, RadToDeg(d.phi_r_rad)),
                       Cell(seen, RadToDeg(d.phi_f_rad)), Cell(seen, RadToDeg(d.phi_b_rad)), Cell(seen, RadToDeg(o.phi_c_rad)),
                       Cell(seen, RadToDeg(d.phi_w_rad)), Cell(seen, RadToDeg(o.error_rad)),
                       Cell(o.in_range, RadToDeg(o.truth.window_rad)), Cell(o.in_range, o.truth.distance_m),
                       seen ? d.bad_durations : 0, Reason(o));
      } else {
        constexpr int k = kDegDecimals;
        fmt::format_to(std::back_inserter(buf_), "{:>6} {:<8} {:<8} {:<8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}  {}\n",
                       rec.turn, robot, beacon, status, Cell(o.in_range, true_deg, k),
                       Cell(seen, RadToDeg(d.phi_r_rad), k), Cell(seen, RadToDeg(d.phi_f_rad), k),
                       Cell(seen, RadToDeg(d.phi_b_rad), k), Cell(seen, RadToDeg(o.phi_c_rad), k), Cell(seen, RadToDeg(d.phi_w_rad), k),
                       Cell(seen, RadToDeg(o.error_rad), k), Reason(o));
      }
    }
    if (buf_.size() > (1 << 16)) Flush();
  }

  void Summary(const std::vector<std::vector<ErrorStats>>& stats) {
    if (format_ == Format::kTable)
      fmt::format_to(std::back_inserter(buf_), "{:<8} {:<8} {:>10} {:>10} {:>10} {:>6} {:>14} {:>14}\n", "robot",
                     "beacon", "detections", "rejections", "misses", "wrong", "mean_err_deg", "std_err_deg");
    if (format_ == Format::kCsv)
      buf_ += "robot,beacon,detections,rejections,misses,wrong,mean_error_deg,std_error_deg\n";
    for (size_t r = 0; r < stats.size(); ++r) {
      for (size_t b = 0; b < stats[r].size(); ++b) {
        const ErrorStats& s = stats[r][b];
        const std::string& robot = scene_.robots[r].name;
        const std::string& beacon = scene_.beacons[b].name;
        const double mean = RadToDeg(s.mean), sd = RadToDeg(s.stddev());
        if (format_ == Format::kJson)
          fmt::format_to(std::back_inserter(buf_),
                         "{{\"robot\":\"{}\",\"beacon\":\"{}\",\"detections\":{},\"rejections\":{},\"misses\":{},"
                         "\"wrong\":{},\"mean_error_deg\":{},\"std_error_deg\":{}}}\n",
                         robot, beacon, s.ok, s.rejected, s.missed, s.wrong, Cell(s.ok > 0, mean),
                         Cell(s.ok > 1, sd));
        else if (format_ == Format::kCsv)
          fmt::format_to(std::back_inserter(buf_), "{},{},{},{},{},{},{},{}\n", robot, beacon, s.ok, s.rejected,
                         s.missed, s.wrong, Cell(s.ok > 0, mean), Cell(s.ok > 1, sd));
        else
          fmt::format_to(std::back_inserter(buf_), "{:<8} {:<8} {:>10} {:>10} {:>10} {:>6} {:>14} {:>14}\n", robot,
                         beacon, s.ok, s.rejected, s.missed, s.wrong, Cell(s.ok > 0, mean, kDegDecimals),
                         Cell(s.ok > 1, sd, kDegDecimals));
      }
    }
  }

  void Flush() {
    WriteStdout(buf_);
    buf_.clear();
  }

 private:
  // a number in the output's format: full precision in JSON and CSV, `decimals` in a table.
  std::string Cell(bool valid, double v, int decimals = 0) const {
    if (format_ == Format::kJson) return valid ? FormatJson(v) : "null";
    if (format_ == Format::kCsv) return valid ? CsvNum(v) : "";
    return valid ? TableNum(v, decimals) : "-";
  }
  void Field(const char* name, bool valid, double v) {
    fmt::format_to(std::back_inserter(buf_), ",\"{}\":{}", name, Cell(valid, v));
  }
  std::string Reason(const Observation& o) const { return ObservationReason(scene_, o); }

  const SceneDef& scene_;
  Format format_;
  std::string buf_;
};

int RunSimulate(const SimulateOptions& opt) {
  SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  if (opt.seed) scene.seed = *opt.seed;
  if (scene.robots.empty()) throw InputError(opt.scene_path + ": robots: expected at least one robot, found none");
  int edge_robot = 0;
  if (!opt.robot.empty()) {
    edge_robot = -1;
    for (size_t r = 0; r < scene.robots.size(); ++r)
      if (scene.robots[r].name == opt.robot) edge_robot = static_cast<int>(r);
    if (edge_robot < 0) throw InputError("--robot: expected a robot of " + opt.scene_path + ", found \"" + opt.robot + "\"");
  }
  std::optional<AtomicFile> capture;
  if (!opt.edges_path.empty()) {
    capture.emplace(opt.edges_path);
    WriteCaptureHeader(capture->stream(), MakeCaptureHeader(scene.sensor, scene.robots[static_cast<size_t>(edge_robot)].name));
  }

  std::vector<std::vector<ErrorStats>> stats(scene.robots.size(), std::vector<ErrorStats>(scene.beacons.size()));
  Printer printer(scene, opt.format);
  if (!opt.summary) printer.Header();
  auto on_turn = [&](const TurnRecord& rec) {
    for (const Observation& o : rec.observations) {
      ErrorStats& s = stats[static_cast<size_t>(rec.robot)][static_cast<size_t>(o.beacon)];
      switch (o.status) {
        case ObservationStatus::kOk: s.Add(o.error_rad); break;
        case ObservationStatus::kRejected: ++s.rejected; break;
        case ObservationStatus::kMissed: ++s.missed; break;
        case ObservationStatus::kWrong: ++s.wrong; break;
      }
    }
    if (!opt.summary) printer.Record(rec);
  };
  CatchInterrupt catching;
  Progress progress("beams simulate", opt.turns, "turns");
  SceneRunHooks hooks;
  if (capture) {
    hooks.edge_robot = edge_robot;
    hooks.on_edges = [&](const std::vector<Edge>& edges) {
      for (const Edge& e : edges) WriteCaptureEdge(capture->stream(), e);
    };
  }
  hooks.progress = [&](int64_t done, int64_t total) {
    if (done % 256 == 0 || done == total) progress.Set(done);  // a clock read per call
    return !Interrupted();
  };
  const int64_t turns = RunScene(scene, opt.turns, on_turn, hooks);
  if (opt.summary) printer.Summary(stats);
  printer.Flush();
  if (turns < opt.turns)
    return ReportInterrupted(std::to_string(turns) + " of " + std::to_string(opt.turns) + " turns done" +
                             (opt.summary ? ", the summary above covers them" : ", each printed above"));
  if (capture) {
    capture->Commit();
    std::fprintf(stderr, "beams simulate: wrote %s\n", opt.edges_path.c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  AddCommand(app, "simulate", "simulate the sweep and decode every window, per turn, robot and beacon",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<SimulateOptions>();
               cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
               cmd->add_option("--turns", opt->turns, "number of turns of the turret (one turn = 0.0998 s)")
                   ->check(CLI::Range(int64_t{1}, int64_t{1000000000}))
                   ->default_val(10);
               cmd->add_option("--seed", opt->seed, "random seed (overrides the scene's seed)");
               AddFormatOption(cmd, &opt->format);
               cmd->add_option("--edges", opt->edges_path,
                               "also write the receiver edges as a capture file (CSV tick,level, docs/capture-format.md)");
               cmd->add_option("--robot", opt->robot, "robot whose edges --edges writes (default: the first)");
               cmd->add_flag("--summary", opt->summary,
                             "one line per robot and beacon: detections, rejections, misses, error mean and std (deg)");
               return [opt] { return RunSimulate(*opt); };
             });
}

}  // namespace beams::cli
