// `beams locate`: the real chain per turn and robot (engine/simulate.h RobotRun: sweep and
// decoder), the accepted detections into the least-squares pose (engine/pose.h), next to
// the truth, with the covariance and the error ellipse.
#include <fmt/format.h>

#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <optional>

#include "engine/number_format.h"
#include "engine/pose.h"
#include "engine/simulate.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/json_documents.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct LocateOptions {
  std::string scene_path;
  int64_t turns = 10;
  std::optional<uint64_t> seed;
  Format format = Format::kTable;
  bool summary = false;
};

class LocatePrinter {
 public:
  LocatePrinter(const SceneDef& scene, Format format) : scene_(scene), format_(format) {}

  void Header() {
    if (format_ == Format::kTable)
      Append(fmt::format("{:>6} {:<8} {:<16} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>7} {:>4}\n", "turn",
                         "robot", "status", "x_m", "y_m", "head_deg", "true_x_m", "true_y_m", "true_deg", "err_mm", "a_mm",
                         "b_mm", "ang_deg", "used"));
    if (format_ == Format::kCsv)
      Append("turn,robot,status,x_m,y_m,heading_deg,true_x_m,true_y_m,true_heading_deg,error_mm,cov_xx_m2,cov_xy_m2,"
             "cov_yy_m2,cov_xh_m_rad,cov_yh_m_rad,cov_hh_rad2,semi_major_mm,semi_minor_mm,angle_deg,k_sigma,"
             "heading_sigma_deg,bearings,used\n");
  }

  void Record(const TurnRecord& rec, const PoseEstimate& e, int bearings) {
    const RobotDef& robot = scene_.robots[static_cast<size_t>(rec.robot)];
    const bool has = e.ok();
    const Pose2& t = robot.pose;
    const double err_mm = has ? 1e3 * (e.pose.pos_m - t.pos_m).norm() : NAN;
    const Eigen::Matrix3d& c = e.covariance;
    const ErrorEllipse& el = e.ellipse;
    if (format_ == Format::kJson) {
      Append(LocateJson(scene_, rec, e, bearings) + "\n");
    } else if (format_ == Format::kCsv) {
      Append(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", rec.turn, robot.name,
                         ToString(e.status), Cell(has, e.pose.pos_m.x()), Cell(has, e.pose.pos_m.y()),
                         Cell(has, RadToDeg(e.pose.heading_rad)), Cell(true, t.pos_m.x()), Cell(true, t.pos_m.y()),
                         Cell(true, RadToDeg(WrapTwoPi(t.heading_rad))), Cell(has, err_mm), Cell(has, c(0, 0)),
                         Cell(has, c(0, 1)), Cell(has, c(1, 1)), Cell(has, c(0, 2)), Cell(has, c(1, 2)), Cell(has, c(2, 2)),
                         Cell(has, 1e3 * el.semi_major_m), Cell(has, 1e3 * el.semi_minor_m),
                         Cell(has, RadToDeg(el.angle_rad)), Cell(has, el.k_sigma), Cell(has, RadToDeg(e.heading_sigma_rad)),
                         bearings, e.used));
    } else {
      Append(fmt::format("{:>6} {:<8} {:<16} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>7} {:>4}\n", rec.turn,
                         robot.name, ToString(e.status), Cell(has, e.pose.pos_m.x(), kMDecimals),
                         Cell(has, e.pose.pos_m.y(), kMDecimals), Heading(has, e.pose.heading_rad),
                         Cell(true, t.pos_m.x(), kMDecimals), Cell(true, t.pos_m.y(), kMDecimals), Heading(true, t.heading_rad),
                         Cell(has, err_mm, kMmDecimals), Cell(has, 1e3 * el.semi_major_m, kMmDecimals),
                         Cell(has, 1e3 * el.semi_minor_m, kMmDecimals), Cell(has, RadToDeg(el.angle_rad), kDegDecimals),
                         e.used));
    }
    if (buf_.size() > (1 << 16)) Flush();
  }

  void Summary(const std::vector<LocateCoverage>& stats) {
    const double* nominal_ellipse = LocateCoverage::kNominalEllipse;
    const double* nominal_heading = LocateCoverage::kNominalHeading;
    if (format_ == Format::kTable)
      Append(fmt::format("{:<8} {:>7} {:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9}\n", "robot",
                         "turns", "fixes", "ell1_meas", "ell1_nom", "ell2_meas", "ell2_nom", "head1_meas", "head1_nom",
                         "head2_meas", "head2_nom", "mean_mm", "rms_mm"));
    if (format_ == Format::kCsv)
      Append("robot,turns,fixes,ellipse1_measured,ellipse1_nominal,ellipse2_measured,ellipse2_nominal,"
             "heading1_measured,heading1_nominal,heading2_measured,heading2_nominal,mean_error_mm,rms_error_mm\n");
    for (size_t r = 0; r < stats.size(); ++r) {
      const LocateCoverage& c = stats[r];
      const bool has = c.fixes > 0;
      auto share = [&](int64_t n) { return has ? static_cast<double>(n) / static_cast<double>(c.fixes) : 0.0; };
      const std::string& robot = scene_.robots[r].name;
      const double mean_mm = has ? c.error_mm_sum / static_cast<double>(c.fixes) : 0.0;
      const double rms_mm = has ? std::sqrt(c.error_mm2_sum / static_cast<double>(c.fixes)) : 0.0;
      if (format_ == Format::kJson) {
        Append(LocateSummaryJson(scene_, r, c) + "\n");
      } else if (format_ == Format::kCsv) {
        Append(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", robot, c.turns, c.fixes, Cell(has, share(c.ellipse[0])),
                           Cell(true, nominal_ellipse[0]), Cell(has, share(c.ellipse[1])), Cell(true, nominal_ellipse[1]),
                           Cell(has, share(c.heading[0])), Cell(true, nominal_heading[0]), Cell(has, share(c.heading[1])),
                           Cell(true, nominal_heading[1]), Cell(has, mean_mm), Cell(has, rms_mm)));
      } else {
        Append(fmt::format("{:<8} {:>7} {:>7} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9}\n", robot,
                           c.turns, c.fixes, Cell(has, share(c.ellipse[0]), 3), Cell(true, nominal_ellipse[0], 3),
                           Cell(has, share(c.ellipse[1]), 3), Cell(true, nominal_ellipse[1], 3),
                           Cell(has, share(c.heading[0]), 3), Cell(true, nominal_heading[0], 3),
                           Cell(has, share(c.heading[1]), 3), Cell(true, nominal_heading[1], 3),
                           Cell(has, mean_mm, kMmDecimals), Cell(has, rms_mm, kMmDecimals)));
      }
    }
  }

  void Flush() {
    WriteStdout(buf_);
    buf_.clear();
  }

 private:
  void Append(const std::string& s) { buf_ += s; }
  // a number in the output's format: full precision in JSON and CSV, `decimals` in a table.
  std::string Cell(bool valid, double v, int decimals = 0) const {
    if (format_ == Format::kJson) return valid ? FormatJson(v) : "null";
    if (format_ == Format::kCsv) return valid ? CsvNum(v) : "";
    return valid ? TableNum(v, decimals) : "-";
  }
  std::string Heading(bool valid, double heading_rad) const { return valid ? TableHeadingDeg(heading_rad) : "-"; }

  const SceneDef& scene_;
  Format format_;
  std::string buf_;
};

int RunLocate(const LocateOptions& opt) {
  SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  if (opt.seed) scene.seed = *opt.seed;
  if (scene.robots.empty()) throw InputError(opt.scene_path + ": robots: expected at least one robot, found none");
  const PoseOptions pose_options = PoseOptionsFrom(scene);
  LocatePrinter printer(scene, opt.format);
  std::vector<LocateCoverage> coverage(scene.robots.size());
  if (!opt.summary) printer.Header();
  CatchInterrupt catching;
  Progress progress("beams locate", opt.turns, "turns");
  SceneRunHooks hooks;
  hooks.progress = [&](int64_t done, int64_t) {
    progress.Set(done);
    return !Interrupted();
  };
  const int64_t turns = RunScene(
      scene, opt.turns,
      [&](const TurnRecord& rec) {
        const PoseEstimate e = LocateTurn(scene, rec, pose_options);
        coverage[static_cast<size_t>(rec.robot)].Add(e, scene.robots[static_cast<size_t>(rec.robot)].pose);
        if (!opt.summary) printer.Record(rec, e, static_cast<int>(TurnObservations(scene, rec, 1.0).size()));
      },
      hooks);
  if (opt.summary) printer.Summary(coverage);
  printer.Flush();
  if (turns < opt.turns)
    return ReportInterrupted(std::to_string(turns) + " of " + std::to_string(opt.turns) + " turns done" +
                             (opt.summary ? ", the summary above covers them" : ", each printed above"));
  // a run that never located a robot is a failure, as `triangulate` without a fix is.
  int64_t fixes = 0;
  for (const LocateCoverage& c : coverage) fixes += c.fixes;
  if (fixes == 0) {
    std::fprintf(stderr, "beams locate: %s: no fix in %lld turns of any robot (each turn's status is above)\n",
                 opt.scene_path.c_str(), static_cast<long long>(turns));
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

std::string LocateSummaryJson(const SceneDef& scene, size_t robot, const LocateCoverage& c) {
  const bool has = c.fixes > 0;
  auto share = [&](int64_t n) { return has ? FormatJson(static_cast<double>(n) / static_cast<double>(c.fixes)) : "null"; };
  std::string out = fmt::format("{{\"robot\":\"{}\",\"turns\":{},\"fixes\":{},\"coverage\":{{", scene.robots[robot].name,
                                c.turns, c.fixes);
  for (int k = 0; k < 2; ++k)
    out += fmt::format("{}\"ellipse_{}sigma\":{{\"measured\":{},\"nominal\":{}}},\"heading_{}sigma\":{{\"measured\":{},"
                       "\"nominal\":{}}}",
                       k ? "," : "", k + 1, share(c.ellipse[k]), FormatJson(LocateCoverage::kNominalEllipse[k]), k + 1,
                       share(c.heading[k]), FormatJson(LocateCoverage::kNominalHeading[k]));
  out += fmt::format("}},\"mean_error_mm\":{},\"rms_error_mm\":{}}}",
                     has ? FormatJson(c.error_mm_sum / static_cast<double>(c.fixes)) : "null",
                     has ? FormatJson(std::sqrt(c.error_mm2_sum / static_cast<double>(c.fixes))) : "null");
  return out;
}

std::string LocateJson(const SceneDef& scene, const TurnRecord& rec, const PoseEstimate& e, int bearings) {
  const RobotDef& robot = scene.robots[static_cast<size_t>(rec.robot)];
  const bool has = e.ok();
  const Pose2& t = robot.pose;
  const double err_mm = has ? 1e3 * (e.pose.pos_m - t.pos_m).norm() : NAN;
  const Eigen::Matrix3d& c = e.covariance;
  const ErrorEllipse& el = e.ellipse;
  auto num = [](bool valid, double v) { return valid ? FormatJson(v) : std::string("null"); };
  return fmt::format("{{\"turn\":{},\"robot\":\"{}\",\"status\":\"{}\",\"message\":\"{}\",", rec.turn, robot.name,
                     ToString(e.status), e.message) +
         fmt::format("\"estimate\":{{\"x_m\":{},\"y_m\":{},\"heading_deg\":{}}},", num(has, e.pose.pos_m.x()),
                     num(has, e.pose.pos_m.y()), num(has, RadToDeg(e.pose.heading_rad))) +
         fmt::format("\"truth\":{{\"x_m\":{},\"y_m\":{},\"heading_deg\":{}}},\"error_mm\":{},", num(true, t.pos_m.x()),
                     num(true, t.pos_m.y()), num(true, RadToDeg(WrapTwoPi(t.heading_rad))), num(has, err_mm)) +
         fmt::format("\"covariance\":[[{},{},{}],[{},{},{}],[{},{},{}]],", num(has, c(0, 0)), num(has, c(0, 1)),
                     num(has, c(0, 2)), num(has, c(1, 0)), num(has, c(1, 1)), num(has, c(1, 2)), num(has, c(2, 0)),
                     num(has, c(2, 1)), num(has, c(2, 2))) +
         fmt::format("\"ellipse\":{{\"x_m\":{},\"y_m\":{},\"semi_major_mm\":{},\"semi_minor_mm\":{},\"angle_deg\":{},"
                     "\"k_sigma\":{}}},\"heading_sigma_deg\":{},\"bearings\":{},\"used\":{}}}",
                     num(has, el.centre_m.x()), num(has, el.centre_m.y()), num(has, 1e3 * el.semi_major_m),
                     num(has, 1e3 * el.semi_minor_m), num(has, RadToDeg(el.angle_rad)), num(has, el.k_sigma),
                     num(has, RadToDeg(e.heading_sigma_rad)), bearings, e.used);
}

void RegisterLocate(CLI::App& app) {
  AddCommand(app, "locate", "simulate and decode each turn, then estimate each robot's pose with its covariance and ellipse",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<LocateOptions>();
               cmd->add_option("scene", opt->scene_path, "scene file (JSON, see docs/scene-format.md)")->required();
               cmd->add_option("--turns", opt->turns, "number of turns of the turret")
                   ->check(CLI::Range(int64_t{1}, int64_t{100000000}))
                   ->default_val(10);
               cmd->add_option("--seed", opt->seed, "random seed (overrides the scene's seed)");
               AddFormatOption(cmd, &opt->format);
               cmd->add_flag("--summary", opt->summary,
                             "one line per robot: how often the 1- and 2-sigma ellipses and heading intervals held "
                             "the truth, measured next to nominal");
               return [opt] { return RunLocate(*opt); };
             });
}

}  // namespace beams::cli
