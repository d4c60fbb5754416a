// `beams optimize`: place the scene's beacons to minimise the precision map's worst case,
// 95th percentile or mean (engine/placement.h); a report next to the scene's own placement
// and, with -o, the optimised scene.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "engine/number_format.h"
#include "engine/placement.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/drawing/drawing.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct OptimizeOptions {
  std::string scene_path;
  int beacons = 0;
  std::string objective;
  double collision_margin_deg = -1.0;  // < 0: the scene's
  std::string out_path;
  std::string render_path;  // the comparison figure: the scene's placement against the optimum
  Format format = Format::kTable;
  int threads = 0;  // 0: every hardware thread
};

// JSON: full precision, null when the value does not exist.
std::string N(double v) { return FormatJson(v); }

std::string ScoreJson(const PlacementScore& s, const std::vector<Eigen::Vector2d>* at) {
  std::string out = fmt::format(
      "{{\"feasible\":{},\"violation\":\"{}\",\"objective_mm\":{},\"mean_mm\":{},\"p95_mm\":{},\"max_mm\":{},"
      "\"share_under_threshold\":{},\"singular_cells\":{},\"circle_crosses_table\":{},\"min_visible\":{},"
      "\"min_separation_margin_deg\":{}",
      s.feasible, s.violation, N(s.objective_mm), N(s.summary.mean_mm), N(s.summary.p95_mm), N(s.summary.max_mm),
      N(s.summary.share_under_threshold), s.summary.singular_cells, s.circle_crosses_table, s.min_visible,
      N(RadToDeg(s.min_separation_margin_rad)));
  if (at) {
    out += ",\"beacons\":[";
    for (size_t k = 0; k < at->size(); ++k)
      out += fmt::format("{}{{\"x_m\":{},\"y_m\":{}}}", k ? "," : "", N((*at)[k].x()), N((*at)[k].y()));
    out += "]";
  }
  return out + "}";
}

std::string ScoreRow(const char* name, const PlacementScore& s) {
  auto mm = [](double v) { return TableNum(v, kMmDecimals); };
  return fmt::format("{:<10} {:>12} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10}  {}\n", name, mm(s.objective_mm),
                     mm(s.summary.mean_mm), mm(s.summary.p95_mm), mm(s.summary.max_mm),
                     TableNum(100.0 * s.summary.share_under_threshold, kPercentDecimals),
                     s.circle_crosses_table ? "yes" : "no", TableNum(RadToDeg(s.min_separation_margin_rad), kDegDecimals),
                     s.feasible ? "feasible" : s.violation);
}

int RunOptimize(const OptimizeOptions& opt) {
  SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  PlacementOptions po = PlacementOptionsFrom(scene);
  if (!opt.objective.empty()) {
    std::string expected;
    const std::optional<PlacementObjective> objective = ValueOf(opt.objective, kPlacementObjectiveNames, &expected);
    if (!objective) throw InputError("--objective: expected " + expected + ", found \"" + opt.objective + "\"");
    po.objective = *objective;
  }
  if (opt.beacons != 0) po.beacons = opt.beacons;
  if (opt.collision_margin_deg >= 0.0) po.collision_margin_rad = DegToRad(opt.collision_margin_deg);
  po.threads = opt.threads;
  std::string why;
  if (!po.Validate(&why)) throw InputError("--beacons/--objective/--collision-margin-deg: " + why);
  // the figure compares the two scene files: the optimum must be written.
  if (!opt.render_path.empty() && opt.out_path.empty())
    throw InputError("--render: expected -o FILE.json too (the figure compares " + opt.scene_path + " with it), found none");
  if (!opt.render_path.empty()) AtomicFile probe(opt.render_path);  // its folder, checked before the search
  CatchInterrupt catching;
  Progress progress("beams optimize", 0, "starting placements");
  const PlacementResult r = OptimizePlacement(scene, po, [&](int64_t done, int64_t total) {
    progress.SetTotal(total);
    progress.Set(done);
    return !Interrupted();
  });
  if (r.status == PlacementStatus::kInvalidRegion || r.status == PlacementStatus::kInvalidOptions)
    throw InputError(opt.scene_path + ": placement: " + r.message);
  // an interrupt before any placement met the constraints still prints what was found.
  if (r.status != PlacementStatus::kOk && !(r.stopped && r.status == PlacementStatus::kNoFeasible))
    throw RuntimeFailure(opt.scene_path + ": " + r.message);

  const double improvement =
      r.original.feasible && r.original.objective_mm > 0.0 ? 100.0 * (1.0 - r.best.objective_mm / r.original.objective_mm) : NAN;
  if (!opt.out_path.empty() && !r.stopped) {
    SceneDef best = WithBeacons(scene, r.best_m);
    best.placement.objective = po.objective;
    best.placement.beacons = static_cast<int>(r.best_m.size());
    best.placement.collision_margin_rad = po.collision_margin_rad;
    best.description = fmt::format("{} beacons placed by beams optimize ({} objective {} mm; {} had {} mm)",
                                   r.best_m.size(), ToString(po.objective), TableNum(r.best.objective_mm, kMmDecimals), scene.name,
                                   TableNum(r.original.objective_mm, kMmDecimals));
    WriteFileAtomically(opt.out_path, SceneToJson(best));
  }
  std::vector<Eigen::Vector2d> original;
  for (const BeaconDef& b : scene.beacons) original.push_back(b.pos_m);
  std::string out;
  if (opt.format == Format::kJson) {
    out = fmt::format(
        "{{\"scene\":\"{}\",\"objective\":\"{}\",\"beacons\":{},\"region\":\"{}\",\"collision_margin_deg\":{},"
        "\"scene_placement\":{},\"start\":{},\"best\":{},\"improvement_percent\":{},\"evaluations\":{},\"seconds\":{}}}\n",
        scene.name, ToString(po.objective), r.best_m.size(), ToString(scene.placement.region),
        N(RadToDeg(po.collision_margin_rad)),
        ScoreJson(r.original, &original), ScoreJson(r.start, &r.start_m), ScoreJson(r.best, &r.best_m), N(improvement),
        r.evaluations, N(r.seconds));
  } else {
    out = fmt::format("objective {} of the 1-sigma semi-major axis (mm), {} beacons, region {}, {} maps in {} s\n",
                      ToString(po.objective), r.best_m.size(), ToString(scene.placement.region), r.evaluations,
                      TableNum(r.seconds, kSDecimals - 1));
    out += fmt::format("{:<10} {:>12} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10}  {}\n", "placement", "objective_mm", "mean_mm",
                       "p95_mm", "max_mm", "under_%", "circle", "margin_deg", "constraints");
    out += ScoreRow("scene", r.original);
    if (r.start_m.size() != original.size()) out += ScoreRow("start", r.start);
    out += ScoreRow("optimum", r.best);
    out += fmt::format("improvement over the scene's placement: {} %\n", TableNum(improvement, kPercentDecimals));
    out += fmt::format("collision margin: {} deg asked, {} deg kept by the optimum (the smallest gap beyond the "
                       "collision limit, cell centres every {} mm and the border every mm)\n",
                       TableNum(RadToDeg(po.collision_margin_rad), kDegDecimals),
                       TableNum(RadToDeg(r.best.min_separation_margin_rad), kDegDecimals), FormatSignificant(1e3 * po.final_grid_m));
    out += r.original.feasible ? std::string("the scene's placement is feasible\n")
                               : "the scene's placement is not feasible: " + r.original.violation + "\n";
    for (size_t k = 0; k < r.best_m.size(); ++k)
      out += fmt::format("  B{}  x_m {:>9}  y_m {:>9}\n", k + 1, TableNum(r.best_m[k].x(), kMDecimals),
                         TableNum(r.best_m[k].y(), kMDecimals));
  }
  WriteStdout(out);
  if (r.stopped)
    return ReportInterrupted(progress.DoneText() +
                             (r.best.feasible ? "; the optimum above is the best placement found so far"
                                              : "; no placement met the constraints yet (the optimum above breaks them)") +
                             (opt.out_path.empty() ? "" : ", " + opt.out_path + " was not written"));
  if (!opt.out_path.empty()) std::fprintf(stderr, "beams optimize: wrote %s\n", opt.out_path.c_str());
  if (!opt.render_path.empty()) {
    RenderCommand figure;
    figure.scene_path = opt.scene_path;
    figure.compare_path = opt.out_path;
    figure.out_path = opt.render_path;
    figure.quiet = true;
    const int code = Drawing().render(figure);
    if (code != kExitOk) return code;
    std::fprintf(stderr, "beams optimize: wrote %s (%s against %s, docs/rendering.md \"Comparing placements\")\n",
                 opt.render_path.c_str(), opt.scene_path.c_str(), opt.out_path.c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterOptimize(CLI::App& app) {
  AddCommand(app, "optimize", "place the beacons to minimise the predicted error over the table (placement section)",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<OptimizeOptions>();
               cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
               cmd->add_option("--beacons", opt->beacons, "number of beacons to place (default: the scene's)")
                   ->check(CLI::Range(3, 16));
               cmd->add_option("--objective", opt->objective, "max, p95 or mean of the precision map (default: p95)");
               cmd->add_option("--collision-margin-deg", opt->collision_margin_deg,
                               "keep every beacon pair's bearing gap this far above the collision limit, anywhere on "
                               "the table; 0 allowed (default: the scene's placement.collision_margin_deg, 1)")
                   ->check(CLI::Range(0.0, 10.0));
               cmd->add_option("-o,--output", opt->out_path, "write the optimised scene (JSON)");
               cmd->add_option("--render", opt->render_path,
                               "with -o: a PNG of the scene's placement and the optimum side by side on one colour "
                               "scale, and their difference (as render --compare)");
               cmd->add_option("--threads", opt->threads, "worker threads (0: all hardware threads; same output on any)")
                   ->check(CLI::Range(0, 1024))
                   ->default_val(0);
               AddFormatOption(cmd, &opt->format, false);
               return [opt] { return RunOptimize(*opt); };
             });
}

}  // namespace beams::cli
