// `beams study table2|curves|accuracy`: the code statistics of sections VI and VII. Table II
// side by side (the paper's theory / simulation / experiment against beams' closed forms,
// ideal-receiver Monte Carlo and experiment-like Monte Carlo), the curves of Figures 14, 16,
// 17 and 18 as CSV and PNG, and the accuracy measure of VII-F.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "engine/calibrate.h"
#include "engine/number_format.h"
#include "engine/statistics.h"
#include "engine/study.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/drawing/drawing.h"
#include "workbench/progress.h"
#include "workbench/render/chart.h"

namespace beams::cli {

namespace {

// Table II of the paper: bias of Phi_w (deg) and max variance of Phi_b (deg^2).
struct PaperCell {
  double bias_w_deg;
  double var_b_max_deg2;
};
struct PaperRow {
  const char* code;
  PaperCell theory, simulation, experiment;
};
constexpr PaperRow kPaperTable2[] = {
    {"Ck", {0.0, 0.0}, {0.0, 0.0}, {0.0, 3.93e-3}},
    {"C5", {-1.85e-2, 3.43e-4}, {-1.78e-2, 3.36e-4}, {-4.85e-2, 5.49e-3}},
    {"C5b", {-6.35e-2, 2.35e-3}, {-6.33e-2, 2.35e-3}, {-9.53e-2, 1.00e-2}},
    {"C5c", {-1.25e-1, 6.94e-3}, {-1.22e-1, 6.80e-3}, {-1.56e-1, 1.82e-2}},
};
constexpr const char* kPaperCodes[] = {"Ck", "C5", "C5b", "C5c"};
// section VII-F: range of the bias of Phi_b and sqrt(var + bias^2), deg.
constexpr double kPaperBiasRange_deg = 0.23;
constexpr double kPaperError_deg = 0.24;

const PaperRow* FindPaperRow(const std::string& name) {
  for (const PaperRow& r : kPaperTable2)
    if (name == r.code) return &r;
  return nullptr;
}

// options shared by the three study commands.
struct CommonOptions {
  std::string scene_path;  // the sensor comes from this scene (default: DefaultScene)
  int turns = 1000;
  uint64_t seed = 1;
  int threads = 0;  // 0: every hardware thread
  Format format = Format::kTable;
};

void AddCommonOptions(CLI::App* cmd, CommonOptions* opt, int default_turns) {
  cmd->add_option("--scene", opt->scene_path, "take the sensor (timing, optics, receiver, noise, AGC) from this scene");
  cmd->add_option("--turns", opt->turns, "turns (measurements) per window")
      ->check(CLI::Range(2, 100000000))
      ->default_val(default_turns);
  cmd->add_option("--seed", opt->seed, "random seed")->default_val(1);
  cmd->add_option("--threads", opt->threads, "worker threads (0: all hardware threads)")
      ->check(CLI::Range(0, 1024))
      ->default_val(0);
}

SensorDef SensorOf(const CommonOptions& opt) {
  return opt.scene_path.empty() ? DefaultScene().sensor : LoadSceneOrThrow(opt.scene_path).sensor;
}

StudyOptions MakeStudyOptions(const CommonOptions& opt) {
  StudyOptions s;
  s.turns = opt.turns;
  s.seed = opt.seed;
  s.threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return s;
}

// the named codes and any given on the command line (named or bit strings), in order.
std::vector<Code> ParseCodes(const std::vector<std::string>& texts, const char* option) {
  std::vector<Code> codes;
  for (const std::string& t : texts) {
    std::string why;
    std::optional<Code> c = CodeFromText(t, &why);
    if (!c) throw InputError(std::string(option) + ": " + why + " (or one of Ck, C5, C5b, C5c)");
    codes.push_back(*c);
  }
  return codes;
}

std::vector<Code> PaperCodes() {
  std::vector<Code> codes;
  for (const char* name : kPaperCodes) codes.push_back(*NamedCode(name));
  return codes;
}

// a study's windows, counted by `progress`; stops early (result.stopped) on Ctrl-C.
StudyResult RunOrThrow(const SensorDef& sensor, const Code& code, const std::vector<double>& windows,
                       const StudyOptions& options, Progress* progress) {
  StudyResult r = RunStudy(sensor, code, windows, options, [&](int64_t, int64_t) {
    progress->Add();
    return !Interrupted();
  });
  if (!r.ok) throw InputError(r.message);
  return r;
}

std::vector<double> PaperWindowsOrThrow(const SensorDef& sensor, int count) {
  std::vector<double> w = PaperWindows_rad(sensor, count);
  if (w.empty())
    throw InputError("--scene: the sensor gives no window for 4 mW at 1 m (the paper's protocol); check its optics");
  return w;
}

// a number for JSON and tables; -0 prints as 0.
// a number for JSON (full precision; -0 prints as 0), null when there is none.
std::string JsonNum(std::optional<double> v) { return v ? FormatJson(*v) : "null"; }

// relative difference (beams - paper) / |paper|; none when the paper's value is 0.
std::optional<double> RelDiff(double beams, double paper) {
  if (paper == 0.0) return std::nullopt;
  return (beams - paper) / std::abs(paper);
}

// ---- table2 ----

struct Table2Options {
  CommonOptions common;
  int windows = 100;
  std::vector<std::string> codes;
};

struct Table2Row {
  Code code;
  CodeTheory theory;
  StudySummary simulation;
  StudySummary experiment_like;
};

std::string CellJson(std::optional<double> bias_w_deg, std::optional<double> var_b_deg2) {
  return fmt::format("{{\"bias_w_deg\":{},\"var_b_max_deg2\":{}}}", JsonNum(bias_w_deg), JsonNum(var_b_deg2));
}

void PrintTable2(const std::vector<Table2Row>& rows, Format format, const Table2Options& opt, double omega) {
  std::string out;
  auto deg = [](double rad) { return RadToDeg(rad); };
  auto deg2 = [](double rad2) { return RadToDeg(RadToDeg(rad2)); };
  if (format == Format::kTable) {
    out += fmt::format("Table II: {} windows x {} turns per code, seed {} (paper: theory / simulation / experiment)\n",
                       opt.windows, opt.common.turns, opt.common.seed);
  }
  // a signed percentage with one decimal ("+0.0%", never "-0.0%").
  auto pct = [](std::optional<double> d) {
    if (!d) return std::string("-");
    const std::string t = TableNum(100.0 * *d, kPercentDecimals);
    return (t[0] == '-' ? t : "+" + t) + "%";
  };
  for (int quantity = 0; quantity < 2; ++quantity) {
    for (const Table2Row& r : rows) {
      const PaperRow* p = FindPaperRow(r.code.name);
      const bool valid = r.theory.valid;
      const double th = quantity == 0 ? deg(r.theory.bias_w_rad) : deg2(r.theory.var_b_max_rad2);
      const double sim = quantity == 0 ? deg(r.simulation.bias_w_rad) : deg2(r.simulation.var_b_max_rad2);
      const double exp = quantity == 0 ? deg(r.experiment_like.bias_w_rad) : deg2(r.experiment_like.var_b_max_rad2);
      if (format != Format::kTable) continue;
      auto paper = [&](const PaperCell& c) { return quantity == 0 ? c.bias_w_deg : c.var_b_max_deg2; };
      // one table per quantity, each column in its unit: deg (bias) or deg^2 (variance).
      const int decimals = quantity == 0 ? kDegDecimals : kDeg2Decimals;
      if (&r == &rows.front())
        out += fmt::format("\n{}\n{:<6} {:>12} {:>12} {:>12} | {:>12} {:>12} {:>12} | {:>8} {:>8} {:>8}\n",
                           quantity == 0 ? "bias of Phi_w (deg)" : "max variance of Phi_b (deg^2)", "code", "paper_theory",
                           "paper_sim", "paper_exp", "theory", "sim", "exp_like", "d_theory", "d_sim", "d_exp");
      auto cell = [&](double v) { return TableNum(v, decimals); };
      out += fmt::format("{:<6} {:>12} {:>12} {:>12} | {:>12} {:>12} {:>12} | {:>8} {:>8} {:>8}\n",
                         r.code.name, p ? cell(paper(p->theory)) : "-", p ? cell(paper(p->simulation)) : "-",
                         p ? cell(paper(p->experiment)) : "-", valid ? cell(th) : "n/a", cell(sim), cell(exp),
                         p && valid ? pct(RelDiff(th, paper(p->theory))) : "-",
                         p ? pct(RelDiff(sim, paper(p->simulation))) : "-",
                         p ? pct(RelDiff(exp, paper(p->experiment))) : "-");
    }
  }
  for (const Table2Row& r : rows) {
    const PaperRow* p = FindPaperRow(r.code.name);
    if (format == Format::kTable) {
      if (!r.theory.valid) out += fmt::format("note: {}: {}\n", r.code.name, r.theory.note);
      continue;
    }
    const bool valid = r.theory.valid;
    std::optional<double> th_w, th_v;
    if (valid) {
      th_w = deg(r.theory.bias_w_rad);
      th_v = deg2(r.theory.var_b_max_rad2);
    }
    const double sim_w = deg(r.simulation.bias_w_rad), sim_v = deg2(r.simulation.var_b_max_rad2);
    const double exp_w = deg(r.experiment_like.bias_w_rad), exp_v = deg2(r.experiment_like.var_b_max_rad2);
    out += fmt::format("{{\"code\":\"{}\",\"bits\":\"{}\",\"p0\":{},\"phi0_deg\":{},", r.code.name, BitString(r.code),
                       FormatJson(r.theory.p0), valid ? FormatJson(deg(r.theory.phi0_rad)) : "null");
    out += fmt::format("\"theory\":{},\"simulation\":{},\"experiment_like\":{},", CellJson(th_w, th_v),
                       CellJson(sim_w, sim_v), CellJson(exp_w, exp_v));
    out += fmt::format("\"var_b_max_window_deg\":{{\"simulation\":{},\"experiment_like\":{}}},",
                       FormatJson(deg(r.simulation.var_b_max_window_rad)),
                       FormatJson(deg(r.experiment_like.var_b_max_window_rad)));
    if (p) {
      out += fmt::format("\"paper\":{{\"theory\":{},\"simulation\":{},\"experiment\":{}}},",
                         CellJson(p->theory.bias_w_deg, p->theory.var_b_max_deg2),
                         CellJson(p->simulation.bias_w_deg, p->simulation.var_b_max_deg2),
                         CellJson(p->experiment.bias_w_deg, p->experiment.var_b_max_deg2));
      auto rel = [&](std::optional<double> b, double pv) { return b ? RelDiff(*b, pv) : std::nullopt; };
      out += fmt::format("\"relative_difference\":{{\"theory\":{},\"simulation\":{},\"experiment_like\":{}}},",
                         CellJson(rel(th_w, p->theory.bias_w_deg), rel(th_v, p->theory.var_b_max_deg2)),
                         CellJson(RelDiff(sim_w, p->simulation.bias_w_deg), RelDiff(sim_v, p->simulation.var_b_max_deg2)),
                         CellJson(RelDiff(exp_w, p->experiment.bias_w_deg), RelDiff(exp_v, p->experiment.var_b_max_deg2)));
    } else {
      out += "\"paper\":null,\"relative_difference\":null,";
    }
    out += fmt::format("\"note\":\"{}\",\"turns\":{},\"windows\":{},\"seed\":{},\"omega_deg_per_s\":{}}}\n",
                       valid ? "" : r.theory.note, opt.common.turns, opt.windows, opt.common.seed, FormatJson(RadToDeg(omega)));
  }
  WriteStdout(out);
}

int RunTable2(const Table2Options& opt) {
  const SensorDef sensor = SensorOf(opt.common);
  std::vector<Code> codes = PaperCodes();
  for (const Code& c : ParseCodes(opt.codes, "--code")) codes.push_back(c);
  const std::vector<double> windows = PaperWindowsOrThrow(sensor, opt.windows);
  const StudyOptions so = MakeStudyOptions(opt.common);
  const SensorDef ideal = IdealSensor(sensor);
  CatchInterrupt catching;
  Progress progress("beams study table2", static_cast<int64_t>(2 * codes.size() * windows.size()), "windows");
  std::vector<Table2Row> rows;
  for (const Code& c : codes) {
    Table2Row row;
    row.code = c;
    row.theory = ComputeCodeTheory(c, sensor.bit_s, sensor.omega_rad_per_s());
    const StudyResult simulation = RunOrThrow(ideal, c, windows, so, &progress);
    if (simulation.stopped) break;
    const StudyResult experiment_like = RunOrThrow(sensor, c, windows, so, &progress);
    if (experiment_like.stopped) break;
    row.simulation = Summarise(simulation);
    row.experiment_like = Summarise(experiment_like);
    rows.push_back(row);
  }
  PrintTable2(rows, opt.common.format, opt, sensor.omega_rad_per_s());
  if (rows.size() < codes.size())
    return ReportInterrupted(progress.DoneText() + "; the rows above are the " + std::to_string(rows.size()) + " of " +
                             std::to_string(codes.size()) + " codes finished");
  return kExitOk;
}

// ---- curves ----

struct CurvesOptions {
  CommonOptions common;
  std::string code = "C5";
  std::string receiver = "ideal";
  double from_deg = 1.0;
  double to_deg = 8.0;
  double step_deg = 0.02;
  std::string out_dir = ".";
  int width_px = 900;
  int height_px = 560;
};

// one chart of the curves, rendered to DIR/<stem>.png.
void WriteChart(render::ChartDef chart, const std::string& path, const CurvesOptions& opt) {
  std::string why;
  if (!Drawing().chart_png(chart, path, opt.width_px, opt.height_px, &why))
    throw RuntimeFailure(path + ": cannot render the chart (" + why + ")");
  std::fprintf(stderr, "beams study curves: wrote %s\n", path.c_str());
}

render::ChartSeries Series(const std::string& name, const std::vector<double>& xs, const std::vector<double>& ys,
                           int colour, bool dashed = false) {
  render::ChartSeries s;
  s.name = name;
  s.xs = xs;
  s.ys = ys;
  s.colour = render::PaletteColour(colour);
  s.dashed = dashed;
  s.width_px = dashed ? 1.5 : 2.0;
  return s;
}

int RunCurves(const CurvesOptions& opt) {
  namespace fs = std::filesystem;
  const SensorDef scene_sensor = SensorOf(opt.common);
  if (opt.receiver != "ideal" && opt.receiver != "real")
    throw InputError("--receiver: expected ideal or real, found \"" + opt.receiver + "\"");
  const bool ideal = opt.receiver == "ideal";
  const SensorDef sensor = ideal ? IdealSensor(scene_sensor) : scene_sensor;
  const Code code = ParseCodes({opt.code}, "--code").front();
  if (!(opt.from_deg > 0.0) || !(opt.to_deg >= opt.from_deg) || !(opt.to_deg < 180.0))
    throw InputError(fmt::format("--from/--to: expected 0 < from <= to < 180 deg, found {} and {}", opt.from_deg, opt.to_deg));
  if (!(opt.step_deg > 0.0)) throw InputError(fmt::format("--step: expected a positive step in deg, found {}", opt.step_deg));
  const std::vector<double> windows = WindowRange_rad(DegToRad(opt.from_deg), DegToRad(opt.to_deg), DegToRad(opt.step_deg));
  if (windows.size() > 100000) throw InputError(fmt::format("--step: expected at most 100000 windows, found {}", windows.size()));
  std::error_code ec;
  if (!fs::is_directory(opt.out_dir, ec)) throw InputError("-o: the folder " + opt.out_dir + " does not exist");

  CatchInterrupt catching;
  Progress progress("beams study curves", static_cast<int64_t>(windows.size()), "windows");
  const StudyResult r = RunOrThrow(sensor, code, windows, MakeStudyOptions(opt.common), &progress);
  if (r.stopped) return ReportInterrupted(progress.DoneText() + "; nothing written (the curves need every window)");
  const CodeTheory th = ComputeCodeTheory(code, sensor.bit_s, sensor.omega_rad_per_s());
  const double min_burst_s = !ideal && sensor.receiver.and_hypothesis ? sensor.receiver.min_burst_fraction * sensor.bit_s : 0.0;

  // the CSV: one row per window, degrees. The exact columns are the phase averages in closed
  // form (ExactPhaseAveragedMoments) under the receiver's AND hypothesis without the natural
  // noise and the AGC; the model columns are the positioning's var(Phi_b) and bias
  // (BearingVariance_rad2 and BearingBias_rad for this beacon: the exact code part over the
  // noisy window plus the natural noise; the AGC's delay).
  const std::string stem = (fs::path(opt.out_dir) / fmt::format("study_{}_{}", code.name, opt.receiver)).string();
  std::string csv =
      "window_deg,power_mw,turns,accepted,rejected,mean_w_deg,bias_w_deg,var_w_deg2,mean_r_deg,var_r_deg2,mean_f_deg,"
      "var_f_deg2,mean_b_deg,var_b_deg2,exact_var_b_deg2,exact_bias_w_deg,model_var_b_deg2,model_bias_b_deg,"
      "bound_var_b_deg2,uncorrelated_var_b_deg2\n";
  std::vector<double> x, bias_w, var_b, exact_var_b, exact_bias_w, model_var_b, model_bias_b, var_r, var_f, mean_b;
  auto deg = [](double rad) { return RadToDeg(rad); };
  auto deg2 = [](double rad2) { return RadToDeg(RadToDeg(rad2)); };
  for (const WindowStudy& w : r.windows) {
    const WindowMoments m = ExactPhaseAveragedMoments(code, sensor.bit_s, sensor.omega_rad_per_s(), w.window_rad, min_burst_s);
    const double model_rad2 = CodeVarianceB_rad2(sensor, code, w.window_rad) + NaturalVarianceB_rad2(sensor, w.window_rad);
    const double model_bias_rad = BiasB_rad(sensor, w.window_rad);
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", CsvNum(deg(w.window_rad)),
                       CsvNum(w.power_w * 1e3), w.turns, w.accepted, w.rejected, CsvNum(deg(w.window_rad + w.w.mean)),
                       CsvNum(deg(w.w.mean)), CsvNum(deg2(w.w.variance())), CsvNum(deg(w.r.mean)),
                       CsvNum(deg2(w.r.variance())), CsvNum(deg(w.f.mean)), CsvNum(deg2(w.f.variance())),
                       CsvNum(deg(w.b.mean)), CsvNum(deg2(w.b.variance())), CsvNum(deg2(m.var_b_rad2)),
                       CsvNum(deg(m.mean_w_rad)), CsvNum(deg2(model_rad2)), CsvNum(deg(model_bias_rad)), th.valid ? CsvNum(deg2(th.var_b_max_rad2)) : "",
                       th.valid ? CsvNum(deg2(th.var_b_uncorrelated_rad2)) : "");
    if (w.accepted < 2) continue;
    x.push_back(deg(w.window_rad));
    bias_w.push_back(deg(w.w.mean));
    var_b.push_back(deg2(w.b.variance()));
    exact_var_b.push_back(deg2(m.var_b_rad2));
    exact_bias_w.push_back(deg(m.mean_w_rad));
    model_var_b.push_back(deg2(model_rad2));
    model_bias_b.push_back(deg(model_bias_rad));
    var_r.push_back(deg2(w.r.variance()));
    var_f.push_back(deg2(w.f.variance()));
    mean_b.push_back(deg(w.b.mean));
  }
  WriteFileAtomically(stem + ".csv", csv);
  std::fprintf(stderr, "beams study curves: wrote %s.csv\n", stem.c_str());
  if (x.empty()) throw RuntimeFailure("no window was accepted by the decoder: no curve to draw");

  // the receiver, named as the hypotheses it makes (section VII-C ideal; VII-E AND).
  const bool and_receiver = !ideal && sensor.receiver.and_hypothesis;
  const std::string rx = ideal ? "ideal receiver" : and_receiver ? "AND receiver" : "experiment-like receiver";
  const std::string rx_long =
      ideal ? "ideal receiver (code OFF periods only)"
            : fmt::format("{} ({}natural noise, AGC)", rx, and_receiver ? "bursts under min_burst_fraction lost, " : "");
  const std::string caption = fmt::format("code {} = {}, {}, {} turns per window, seed {}", code.name,
                                          BitString(code), rx_long, opt.common.turns, opt.common.seed);
  const std::string window_label = "true angular window phi_W (deg)";
  render::ChartDef base;
  base.x_label = window_label;
  base.caption = caption;

  // Figure 14 top plots mean Phi_w itself; its bias (tenths of a bit) is only visible as a difference.
  render::ChartDef fig14 = base;
  fig14.title = "Bias of the measured window, mean Phi_w - phi_W, " + rx + " (Figure 14 top)";
  fig14.y_label = "mean Phi_w - phi_W (deg)";
  fig14.series.push_back(Series("Monte Carlo, " + rx, x, bias_w, 0));
  fig14.series.push_back(Series(ideal ? "exact phase average, ideal receiver" : "exact phase average, " + rx + ", no noise or AGC",
                                x, exact_bias_w, 2, true));
  if (th.valid) {
    render::ChartLine line;
    line.name = "theory, ideal receiver: -p0 phi0 (eq. 24)";
    line.value = deg(th.bias_w_rad);
    fig14.hlines.push_back(line);
  }
  WriteChart(fig14, stem + "_mean_w.png", opt);

  render::ChartDef fig17 = base;
  fig17.title = "Variance of Phi_b, " + rx + (ideal ? " (Figure 14 bottom)" : " (Figure 17)");
  fig17.y_label = "var Phi_b (deg^2)";
  fig17.series.push_back(Series("Monte Carlo, " + rx, x, var_b, 0));
  fig17.series.push_back(Series(ideal ? "exact phase average, ideal receiver" : "exact phase average, " + rx + ", no noise or AGC",
                                x, exact_var_b, 2, true));
  if (!ideal) fig17.series.push_back(Series("positioning model (exact code part + natural noise)", x, model_var_b, 3, true));
  if (th.valid && th.var_b_max_rad2 > 0.0) {
    render::ChartLine bound;
    bound.name = "bound, ideal receiver: p0 phi0^2 / 6 (eq. 22)";
    bound.value = deg2(th.var_b_max_rad2);
    fig17.hlines.push_back(bound);
    render::ChartLine unc;
    unc.name = "uncorrelated, ideal receiver (eq. 18)";
    unc.value = deg2(th.var_b_uncorrelated_rad2);
    unc.colour = render::PaletteColour(4);
    fig17.hlines.push_back(unc);
  }
  WriteChart(fig17, stem + "_var_b.png", opt);

  render::ChartDef fig16 = base;
  fig16.title = "Variance of Phi_r and Phi_f, " + rx + " (Figure 16)";
  fig16.y_label = "variance (deg^2)";
  fig16.series.push_back(Series("Monte Carlo var Phi_r, " + rx, x, var_r, 0));
  fig16.series.push_back(Series("Monte Carlo var Phi_f, " + rx, x, var_f, 1));
  if (th.valid && th.var_r_rad2 > 0.0) {
    render::ChartLine line;
    line.name = "theory, ideal receiver: var Phi_r = var Phi_f (eqs. 12, 15)";
    line.value = deg2(th.var_r_rad2);
    fig16.hlines.push_back(line);
  }
  WriteChart(fig16, stem + "_var_rf.png", opt);

  render::ChartDef fig18 = base;
  fig18.title = "Mean of Phi_b - phi_B, " + rx + " (Figure 18)";
  fig18.y_label = "bias of Phi_b (deg)";
  fig18.series.push_back(Series("Monte Carlo, " + rx, x, mean_b, 0));
  if (!ideal) fig18.series.push_back(Series("positioning model: AGC delay omega (d_r + d_f) / 2", x, model_bias_b, 3, true));
  render::ChartLine zero;
  zero.name = "theory, ideal receiver: unbiased (eq. 16)";
  zero.value = 0.0;
  fig18.hlines.push_back(zero);
  WriteChart(fig18, stem + "_mean_b.png", opt);
  return kExitOk;
}

// ---- accuracy ----

struct AccuracyOptions {
  CommonOptions common;
  int windows = 100;
  std::vector<std::string> codes;
};

// the calibration of the corrected accuracy: the protocol of `beams calibrate` for a
// beacon of the default power, on the seed after the evaluation's.
CodeCalibration AccuracyCalibration(const SensorDef& sensor, const Code& code, const StudyOptions& so, Progress* progress) {
  CalibrateOptions co;
  co.turns = so.turns;
  co.seed = so.seed + 1;
  co.threads = so.threads;
  bool stopped = false;
  CodeCalibration t = CalibrateCode(sensor, code, code.name, BeaconDef{}.power_w, co,
                                    [&](int64_t, int64_t) {
                                      progress->Add();
                                      return !Interrupted();
                                    },
                                    &stopped);
  if (!stopped && t.knots.empty()) throw InputError(code.name + ": the calibration never decoded the beacon");
  return t;
}

int RunAccuracy(const AccuracyOptions& opt) {
  const SensorDef sensor = SensorOf(opt.common);
  std::vector<Code> codes = opt.codes.empty() ? PaperCodes() : ParseCodes(opt.codes, "--code");
  const std::vector<double> windows = PaperWindowsOrThrow(sensor, opt.windows);
  const StudyOptions so = MakeStudyOptions(opt.common);
  const int64_t steps = static_cast<int64_t>(CalibrationWindows_rad(sensor, BeaconDef{}.power_w, CalibrateOptions{}).size());
  CatchInterrupt catching;
  Progress progress("beams study accuracy", static_cast<int64_t>(codes.size()) * (static_cast<int64_t>(windows.size()) + steps),
                    "windows");
  size_t finished = 0;
  std::string out;
  if (opt.common.format == Format::kTable) {
    out += fmt::format("accuracy over the working range {}-{} deg ({} windows x {} turns, experiment-like receiver; corrected: "
                       "calibrated on seed {})\n",
                       TableNum(RadToDeg(windows.front()), kDegDecimals), TableNum(RadToDeg(windows.back()), kDegDecimals), opt.windows,
                       opt.common.turns, so.seed + 1);
    out += fmt::format("{:<6} {:>12} {:>12} {:>14} {:>14} {:>12} {:>15} {:>15}   paper: range {} deg, error {} deg\n", "code",
                       "bias_min_deg", "bias_max_deg", "bias_range_deg", "var_b_max_deg2", "error_deg", "corr_range_deg",
                       "corr_error_deg", kPaperBiasRange_deg, kPaperError_deg);
  }
  for (const Code& c : codes) {
    const CodeCalibration table = AccuracyCalibration(sensor, c, so, &progress);
    if (Interrupted()) break;
    StudyOptions corrected = so;
    corrected.correction = &table;
    const StudyResult result = RunOrThrow(sensor, c, windows, corrected, &progress);
    if (result.stopped) break;
    ++finished;
    const StudySummary s = Summarise(result);
    const double range = RadToDeg(s.bias_b_range_rad());
    const double var = RadToDeg(RadToDeg(s.var_b_max_rad2));
    const double error = std::sqrt(var + range * range);
    const double c_range = RadToDeg(s.corrected_range_rad());
    const double c_var = RadToDeg(RadToDeg(s.var_c_max_rad2));
    const double c_error = std::sqrt(c_var + c_range * c_range);
    if (opt.common.format == Format::kJson)
      out += fmt::format(
          "{{\"code\":\"{}\",\"bias_b_min_deg\":{},\"bias_b_max_deg\":{},\"bias_b_range_deg\":{},\"var_b_max_deg2\":{},"
          "\"error_deg\":{},\"corrected\":{{\"bias_b_min_deg\":{},\"bias_b_max_deg\":{},\"bias_b_range_deg\":{},"
          "\"var_b_max_deg2\":{},\"error_deg\":{},\"refused\":{},\"calibration_seed\":{}}},"
          "\"paper\":{{\"bias_b_range_deg\":{},\"error_deg\":{}}},\"window_min_deg\":{},"
          "\"window_max_deg\":{}}}\n",
          c.name, FormatJson(RadToDeg(s.bias_b_min_rad)), FormatJson(RadToDeg(s.bias_b_max_rad)), FormatJson(range),
          FormatJson(var), FormatJson(error), FormatJson(RadToDeg(s.corrected_min_rad)),
          FormatJson(RadToDeg(s.corrected_max_rad)), FormatJson(c_range), FormatJson(c_var), FormatJson(c_error), s.refused,
          so.seed + 1, kPaperBiasRange_deg, kPaperError_deg, FormatJson(RadToDeg(windows.front())),
          FormatJson(RadToDeg(windows.back())));
    else
      out += fmt::format("{:<6} {:>12} {:>12} {:>14} {:>14} {:>12} {:>15} {:>15}\n", c.name,
                         TableNum(RadToDeg(s.bias_b_min_rad), kDegDecimals), TableNum(RadToDeg(s.bias_b_max_rad), kDegDecimals),
                         TableNum(range, kDegDecimals), TableNum(var, kDeg2Decimals), TableNum(error, kDegDecimals),
                         TableNum(c_range, kDegDecimals), TableNum(c_error, kDegDecimals));
  }
  WriteStdout(out);
  if (finished < codes.size())
    return ReportInterrupted(progress.DoneText() + "; the rows above are the " + std::to_string(finished) + " of " +
                             std::to_string(codes.size()) + " codes finished");
  return kExitOk;
}

}  // namespace

void RegisterStudy(CLI::App& app) {
  AddCommand(app, "study", "the code statistics of sections VI-VII: Table II, Figures 14-18, accuracy",
             [](CLI::App* cmd) {
               cmd->require_subcommand(1);
               auto t2 = std::make_shared<Table2Options>();
               CLI::App* table2 = cmd->add_subcommand("table2", "Table II side by side: paper vs beams theory, simulation, experiment-like");
               AddCommonOptions(table2, &t2->common, 1000);
               table2->add_option("--windows", t2->windows, "windows per code, evenly spaced over the paper's 4-150 mW at 1 m")
                   ->check(CLI::Range(1, 100000))
                   ->default_val(100);
               table2->add_option("--code", t2->codes, "an extra code (bit string or name), repeatable");
               AddFormatOption(table2, &t2->common.format, false);

               auto cu = std::make_shared<CurvesOptions>();
               CLI::App* curves = cmd->add_subcommand("curves", "Figures 14, 16, 17, 18: statistics against the window, CSV + PNG");
               AddCommonOptions(curves, &cu->common, 1000);
               curves->add_option("--code", cu->code, "the code (bit string or Ck, C5, C5b, C5c)")->default_val("C5");
               curves->add_option("--receiver", cu->receiver, "ideal (section VII-C) or real (natural noise + AND + AGC)")
                   ->default_val("ideal");
               curves->add_option("--from", cu->from_deg, "smallest window (deg)")->default_val(1.0);
               curves->add_option("--to", cu->to_deg, "largest window (deg)")->default_val(8.0);
               curves->add_option("--step", cu->step_deg, "window step (deg)")->default_val(0.02);
               curves->add_option("-o,--out", cu->out_dir, "output folder for the CSV and PNGs")->default_val(".");

               auto ac = std::make_shared<AccuracyOptions>();
               CLI::App* accuracy = cmd->add_subcommand("accuracy", "bias range of Phi_b over the working range and sqrt(var + bias^2)");
               AddCommonOptions(accuracy, &ac->common, 1000);
               accuracy->add_option("--windows", ac->windows, "windows over the paper's 4-150 mW at 1 m")
                   ->check(CLI::Range(1, 100000))
                   ->default_val(100);
               accuracy->add_option("--code", ac->codes, "codes (default Ck, C5, C5b, C5c), repeatable");
               AddFormatOption(accuracy, &ac->common.format, false);

               return [=]() -> int {
                 if (table2->parsed()) return RunTable2(*t2);
                 if (curves->parsed()) return RunCurves(*cu);
                 return RunAccuracy(*ac);
               };
             });
}

}  // namespace beams::cli
