// `beams map`: the predicted positioning error over the table (engine/precision_map.h):
// a summary on stdout, the prediction at given points (--at), and the grid as CSV or JSON
// with -o (or in the JSON output).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "engine/grid.h"
#include "engine/number_format.h"
#include "engine/precision_map.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"

namespace beams::cli {

namespace {

struct MapOptions {
  std::string scene_path;
  double grid_mm = 0.0;       // 0: the scene's positioning.grid_mm
  double threshold_mm = 0.0;  // 0: the scene's
  double sigma_deg = -1.0;    // < 0: the scene's
  std::vector<std::string> at;  // points X,Y (m) predicted on their own
  std::string out_path;
  Format format = Format::kTable;
  int threads = 0;  // 0: every hardware thread
};

// the prediction at one point of --at.
struct PointPrediction {
  Eigen::Vector2d pos_m{0.0, 0.0};
  double semi_major_m = NAN;
  double rms_m = NAN;
  double heading_sigma_rad = NAN;
  uint8_t flags = kCellOk;
};

// JSON: full precision, null when the value does not exist.
std::string Value(double v) { return FormatJson(v); }

std::string SummaryJson(const PrecisionSummary& s) {
  return fmt::format(
      "{{\"cells\":{},\"valid_cells\":{},\"too_few_cells\":{},\"singular_cells\":{},\"collision_cells\":{},"
      "\"mean_mm\":{},\"p95_mm\":{},\"max_mm\":{},\"rms_mean_mm\":{},\"threshold_mm\":{},\"share_under_threshold\":{},"
      "\"heading_mean_deg\":{},\"heading_p95_deg\":{},\"heading_max_deg\":{}}}",
      s.cells, s.valid_cells, s.too_few_cells, s.singular_cells, s.collision_cells, Value(s.mean_mm),
      Value(s.p95_mm), Value(s.max_mm), Value(s.rms_mean_mm), Value(s.threshold_mm), Value(s.share_under_threshold),
      Value(s.heading_mean_deg), Value(s.heading_p95_deg), Value(s.heading_max_deg));
}

std::string GridJson(const PrecisionMap& m) {
  std::string out = fmt::format("{{\"origin_m\":[{},{}],\"cell_mm\":{},\"nx\":{},\"ny\":{},\"values_mm\":[",
                                Value(m.origin_m.x()), Value(m.origin_m.y()), Value(1e3 * m.cell_m), m.nx, m.ny);
  for (size_t k = 0; k < m.values_mm.size(); ++k) out += (k ? "," : "") + Value(m.values_mm[k]);
  out += "],\"rms_mm\":[";
  for (size_t k = 0; k < m.rms_mm.size(); ++k) out += (k ? "," : "") + Value(m.rms_mm[k]);
  out += "],\"heading_deg\":[";
  for (size_t k = 0; k < m.heading_deg.size(); ++k) out += (k ? "," : "") + Value(m.heading_deg[k]);
  out += "],\"flags\":[";
  for (size_t k = 0; k < m.flags.size(); ++k) out += (k ? "," : "") + std::to_string(m.flags[k]);
  return out + "]}";
}

std::string GridCsv(const PrecisionMap& m) {
  std::string out = "i,j,x_m,y_m,semi_major_mm,rms_mm,heading_sigma_deg,flags\n";
  for (int j = 0; j < m.ny; ++j) {
    for (int i = 0; i < m.nx; ++i) {
      const size_t k = static_cast<size_t>(j) * m.nx + i;
      const Eigen::Vector2d c = m.CellCentre(i, j);
      fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{}\n", i, j, CsvNum(c.x()), CsvNum(c.y()),
                     CsvNum(m.values_mm[k]), CsvNum(m.rms_mm[k]), CsvNum(m.heading_deg[k]), m.flags[k]);
    }
  }
  return out;
}

int RunMap(const MapOptions& opt) {
  const SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  PrecisionMapOptions o = PrecisionMapOptionsFrom(scene);
  if (opt.grid_mm > 0.0) o.cell_m = 1e-3 * opt.grid_mm;
  if (opt.threshold_mm > 0.0) o.threshold_m = 1e-3 * opt.threshold_mm;
  if (opt.sigma_deg >= 0.0) o.bearing_sigma_rad = DegToRad(opt.sigma_deg);
  std::string why;
  if (!o.Validate(&why)) throw InputError("map options: " + why);
  if (!GridFits(scene.table.width_m, scene.table.height_m, o.cell_m, &why)) throw InputError("--grid-mm: " + why);
  std::vector<Eigen::Vector2d> at;
  for (size_t k = 0; k < opt.at.size(); ++k) at.push_back(ParsePoint_m(opt.at[k], "--at #" + std::to_string(k + 1)));
  const PrecisionMap map = ComputePrecisionMap(scene, o, opt.threads);
  // the points of --at, predicted exactly there (not at a cell centre).
  std::vector<PointPrediction> points;
  if (!at.empty()) {
    const PrecisionEvaluator eval(scene, o);
    std::vector<Eigen::Vector2d> beacons;
    for (const BeaconDef& b : scene.beacons) beacons.push_back(b.pos_m);
    for (const Eigen::Vector2d& p : at) {
      PointPrediction q;
      q.pos_m = p;
      q.flags = eval.Cell(p, beacons.data(), &q.semi_major_m, &q.heading_sigma_rad, &q.rms_m);
      points.push_back(q);
    }
  }
  if (!opt.out_path.empty()) {
    const bool json = opt.out_path.size() > 5 && opt.out_path.ends_with(".json");
    WriteFileAtomically(opt.out_path, json ? GridJson(map) + "\n" : GridCsv(map));
  }
  const PrecisionSummary& s = map.summary;
  std::string out;
  if (opt.format == Format::kJson) {
    out = "{\"scene\":\"" + scene.name + "\",\"scalar\":\"1-sigma semi-major axis of the position error ellipse (mm)\",";
    out += "\"summary\":" + SummaryJson(s);
    if (!points.empty()) {
      out += ",\"at\":[";
      for (size_t k = 0; k < points.size(); ++k) {
        const PointPrediction& q = points[k];
        out += fmt::format("{}{{\"x_m\":{},\"y_m\":{},\"semi_major_mm\":{},\"rms_mm\":{},\"heading_sigma_deg\":{},\"flags\":{}}}",
                           k ? "," : "", Value(q.pos_m.x()), Value(q.pos_m.y()), Value(1e3 * q.semi_major_m),
                           Value(1e3 * q.rms_m), Value(RadToDeg(q.heading_sigma_rad)), q.flags);
      }
      out += "]";
    }
    if (opt.out_path.empty()) out += ",\"grid\":" + GridJson(map);
    out += ",\"mean_mm\":" + Value(s.mean_mm) + ",\"p95_mm\":" + Value(s.p95_mm) +
           ",\"max_mm\":" + Value(s.max_mm) + "}\n";
  } else if (opt.format == Format::kCsv) {
    out = GridCsv(map);
  } else {
    out = fmt::format(
        "scene                 {}\nscalar                1-sigma semi-major axis of the position error ellipse (mm)\n"
        "grid                  {} x {} cells of {} mm\nmean_mm               {}\np95_mm                {}\n"
        "max_mm                {}\nrms_mean_mm           {}\nunder {} mm          {} % of the table\n"
        "heading mean/p95/max  {} / {} / {} deg\n"
        "flagged               {} too few beacons, {} singular, {} with a code collision (of {})\n",
        scene.name, map.nx, map.ny, FormatSignificant(1e3 * map.cell_m), TableNum(s.mean_mm, kMmDecimals),
        TableNum(s.p95_mm, kMmDecimals), TableNum(s.max_mm, kMmDecimals), TableNum(s.rms_mean_mm, kMmDecimals),
        FormatSignificant(s.threshold_mm),
        TableNum(100.0 * s.share_under_threshold, kPercentDecimals), TableNum(s.heading_mean_deg, kDegDecimals),
        TableNum(s.heading_p95_deg, kDegDecimals), TableNum(s.heading_max_deg, kDegDecimals), s.too_few_cells,
        s.singular_cells, s.collision_cells, s.cells);
    if (!points.empty())
      out += fmt::format("{:>9} {:>9} {:>14} {:>9} {:>18}  {}\n", "at_x_m", "at_y_m", "semi_major_mm", "rms_mm",
                         "heading_sigma_deg", "flags");
    for (const PointPrediction& q : points)
      out += fmt::format("{:>9} {:>9} {:>14} {:>9} {:>18}  {}\n", TableNum(q.pos_m.x(), kMDecimals),
                         TableNum(q.pos_m.y(), kMDecimals), TableNum(1e3 * q.semi_major_m, kMmDecimals),
                         TableNum(1e3 * q.rms_m, kMmDecimals), TableNum(RadToDeg(q.heading_sigma_rad), kDegDecimals),
                         q.flags);
  }
  WriteStdout(out);
  if (!opt.out_path.empty()) std::fprintf(stderr, "beams map: wrote %s\n", opt.out_path.c_str());
  return kExitOk;
}

}  // namespace

void RegisterMap(CLI::App& app) {
  AddCommand(app, "map", "predicted position and heading error over the table (1-sigma semi-major axis, mm)",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<MapOptions>();
               cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
               cmd->add_option("--grid-mm", opt->grid_mm, "cell size in mm (default: the scene's, 10)")
                   ->check(CLI::Range(0.1, 1000.0));
               cmd->add_option("--threshold-mm", opt->threshold_mm, "summary: share of the table under this (default 5)")
                   ->check(CLI::Range(1e-6, 1e6));
               cmd->add_option("--sigma-deg", opt->sigma_deg, "one bearing sigma for every beacon instead of the model")
                   ->check(CLI::Range(0.0, 10.0));
               cmd->add_option("--at", opt->at,
                               "also predict at the point X,Y (m): semi-major axis, RMS position error sqrt(trace), "
                               "heading sigma, flags; repeat");
               cmd->add_option("-o,--output", opt->out_path, "write the grid: CSV, or JSON when the name ends in .json");
               cmd->add_option("--threads", opt->threads, "worker threads (0: all hardware threads; same output on any)")
                   ->check(CLI::Range(0, 1024))
                   ->default_val(0);
               AddFormatOption(cmd, &opt->format);
               return [opt] { return RunMap(*opt); };
             });
}

}  // namespace beams::cli
