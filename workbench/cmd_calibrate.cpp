// `beams calibrate SCENE -o calibration.json`: the bias of Phi_b against the measured window,
// per code of the scene's beacons (docs/positioning.md "Calibration"), simulated with the
// scene's receiver by the protocol of Figure 18 (the robot steps away from each beacon until
// it is lost) or from captures at known poses (--capture FILE --true-deg DEG, repeatable).
// The table is written atomically; a summary per code goes to stdout.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <thread>

#include "engine/calibrate.h"
#include "engine/onboard/capture.h"
#include "engine/onboard/units.h"
#include "engine/onboard_defs.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

// a capture's detections count for the bearing within this of its true bearing.
constexpr double kCaptureTolerance_deg = 1.0;

struct CalibrateCommand {
  std::string scene_path;
  std::string out_path;
  int turns = 1000;
  uint64_t seed = 0;
  bool has_seed = false;
  int threads = 0;
  double near_m = 0.1;
  double window_step_deg = 0.1;
  std::vector<std::string> captures;
  std::vector<double> true_deg;
};

Calibration FromCaptures(const CalibrateCommand& opt, const SceneDef& scene) {
  if (opt.captures.size() != opt.true_deg.size())
    throw InputError(fmt::format("--true-deg: expected one per --capture ({} captures), found {}", opt.captures.size(),
                                 opt.true_deg.size()));
  std::vector<CaptureSample> samples;
  CaptureOptions co;
  co.timer_hz = scene.sensor.timer_hz;
  for (size_t i = 0; i < opt.captures.size(); ++i) {
    const std::string& path = opt.captures[i];
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot read the capture file");
    CaptureReader reader(in, path, co);
    Decoder decoder(MakeDecoderDef(scene));
    std::vector<Detection> detections;
    const double truth = WrapTwoPi(DegToRad(opt.true_deg[i]));
    const size_t before = samples.size();
    auto take = [&] {
      for (const Detection& d : detections)
        AddCaptureDetection(d, truth, DegToRad(kCaptureTolerance_deg), static_cast<int>(scene.beacons.size()), &samples);
      detections.clear();
    };
    Edge edge;
    while (reader.Next(&edge)) {
      decoder.Push(edge, &detections);
      take();
    }
    if (!reader.error().empty()) throw InputError(reader.error());
    decoder.Flush(&detections);
    take();
    bool enough = false;
    for (size_t k = before; k < samples.size(); ++k) enough = enough || samples[k].error_rad.size() >= 2;
    if (!enough)
      throw InputError(fmt::format("{}: expected at least 2 accepted windows within {} deg of --true-deg {}, found {}", path,
                                   kCaptureTolerance_deg, opt.true_deg[i], samples.size() > before ? "1" : "none"));
  }
  return CalibrateFromCaptures(scene, samples);
}

int Run(const CalibrateCommand& opt) {
  const SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  if (opt.out_path.empty()) throw InputError("-o/--output: expected a calibration file name");
  Calibration calibration;
  if (!opt.captures.empty() || !opt.true_deg.empty()) {
    calibration = FromCaptures(opt, scene);
  } else {
    CalibrateOptions co;
    co.turns = opt.turns;
    co.seed = opt.has_seed ? opt.seed : scene.seed;
    co.threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    co.near_m = opt.near_m;
    co.window_step_rad = DegToRad(opt.window_step_deg);
    std::string why;
    if (!co.Validate(&why)) throw InputError("--turns/--near-m/--window-step-deg: " + why);
    CatchInterrupt catching;
    Progress progress("beams calibrate", 0, "window steps");
    const CalibrateResult r = CalibrateScene(scene, co, [&](int64_t done, int64_t total) {
      progress.SetTotal(total);
      progress.Set(done);
      return !Interrupted();
    });
    if (r.stopped) return ReportInterrupted(progress.DoneText() + "; " + opt.out_path + " was not written");
    if (!r.ok) throw InputError(opt.scene_path + ": " + r.message);
    calibration = r.calibration;
  }
  std::string why;
  if (!calibration.Validate(&why)) throw RuntimeFailure("the fitted calibration is not valid: " + why);
  WriteFileAtomically(opt.out_path, CalibrationToJson(calibration));
  std::string out = fmt::format("{:<6} {:>6} {:>14} {:>14} {:>13} {:>13} {:>18}\n", "code", "knots", "window_min_deg",
                                "window_max_deg", "bias_min_deg", "bias_max_deg", "bias_sigma_max_deg");
  for (const CodeCalibration& c : calibration.codes) {
    double lo = c.knots.front().bias_rad, hi = lo, se = 0.0;
    for (const CalibrationKnot& k : c.knots) {
      lo = std::min(lo, k.bias_rad);
      hi = std::max(hi, k.bias_rad);
      se = std::max(se, k.bias_sigma_rad);
    }
    out += fmt::format("{:<6} {:>6} {:>14} {:>14} {:>13} {:>13} {:>18}\n", c.code, c.knots.size(),
                       TableNum(RadToDeg(c.window_min_rad), kDegDecimals), TableNum(RadToDeg(c.window_max_rad), kDegDecimals),
                       TableNum(RadToDeg(lo), kDegDecimals), TableNum(RadToDeg(hi), kDegDecimals),
                       TableNum(RadToDeg(se), kDegDecimals));
  }
  WriteStdout(out);
  std::fprintf(stderr, "beams calibrate: wrote %s\n", opt.out_path.c_str());
  return kExitOk;
}

}  // namespace

void RegisterCalibrate(CLI::App& app) {
  AddCommand(app, "calibrate", "fit the bias of Phi_b against the measured window per code (simulated or from captures)",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<CalibrateCommand>();
               cmd->add_option("scene", opt->scene_path, "scene file: its receiver and beacon codes")->required();
               cmd->add_option("-o,--output", opt->out_path, "calibration file to write (JSON, written atomically)")->required();
               cmd->add_option("--turns", opt->turns, "turns per window step")->check(CLI::Range(2, 100000000))->default_val(1000);
               cmd->add_option("--seed", opt->seed, "random seed (default: the scene's)")->each([opt](const std::string&) {
                 opt->has_seed = true;
               });
               cmd->add_option("--threads", opt->threads, "worker threads (0: all hardware threads)")
                   ->check(CLI::Range(0, 1024))
                   ->default_val(0);
               cmd->add_option("--near-m", opt->near_m, "the closest step: the largest window is the beacon's at this distance")
                   ->check(CLI::Range(0.01, 100.0))
                   ->default_val(0.1);
               cmd->add_option("--window-step-deg", opt->window_step_deg, "window between steps (deg)")
                   ->check(CLI::Range(0.001, 10.0))
                   ->default_val(0.1);
               cmd->add_option("--capture", opt->captures, "a capture at a known pose instead of the simulation (repeatable)");
               cmd->add_option("--true-deg", opt->true_deg, "the true bearing (robot frame, deg) of each --capture's beacon");
               return [opt] { return Run(*opt); };
             });
}

}  // namespace beams::cli
