// `beams triangulate`: a pose from beacon positions and bearings given on the command line,
// by ToTal for three bearings (engine/onboard/total.h) and by least squares for more
// (engine/onboard/least_squares.h); or one pose a line for a file of bearing sets (--input,
// workbench/triangulate_batch.h). docs/positioning.md "ToTal" and "Batch triangulation".
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/number_format.h"
#include "engine/onboard/least_squares.h"
#include "engine/onboard/total.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"
#include "workbench/triangulate_batch.h"

namespace beams::cli {

namespace {

struct TriangulateOptions {
  std::vector<std::string> beacons;
  std::string scene_path;
  std::vector<double> bearings_deg;
  std::string input;  // a file of bearing sets, or "-"
  BatchFormat input_format = BatchFormat::kAuto;
  double sigma_deg = 0.06;
  bool sigma_given = false;
  double max_residual_deg = 1.0;
  Format format = Format::kTable;
};

Eigen::Vector2d ParseBeacon(const std::string& text, size_t index) {
  return ParsePoint_m(text, "--beacon #" + std::to_string(index + 1));
}

// the beacons of --beacon or --scene (none: every set must carry its own).
std::vector<Eigen::Vector2d> CommandLineBeacons(const TriangulateOptions& opt) {
  if (!opt.scene_path.empty() && !opt.beacons.empty())
    throw InputError("--scene and --beacon: expected one source of beacons, found both");
  std::vector<Eigen::Vector2d> out;
  if (!opt.scene_path.empty()) {
    for (const BeaconDef& b : LoadSceneOrThrow(opt.scene_path).beacons) out.push_back(b.pos_m);
    return out;
  }
  for (size_t i = 0; i < opt.beacons.size(); ++i) {
    out.push_back(ParseBeacon(opt.beacons[i], i));
    for (size_t j = 0; j < i; ++j)
      if ((out[j] - out[i]).norm() < 1e-9)
        throw InputError("--beacon #" + std::to_string(i + 1) + ": expected a spot of its own, found the same spot as --beacon #" +
                         std::to_string(j + 1) + " (" + opt.beacons[i] + ")");
  }
  return out;
}

// one pose from one set of bearings.
struct Fix {
  const char* method = "total";
  const char* status = "ok";
  std::string message;
  bool ok = false;
  Pose2 pose;
  double reliability = NAN;
  std::vector<double> residuals_rad;  // per bearing used, reprojected from the fix
  std::vector<int> rejected;          // bearings (from 1) the least squares left out
  bool has_covariance = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  ErrorEllipse ellipse;
};

class Solver {
 public:
  explicit Solver(const TriangulateOptions& opt) : sigma_rad_(DegToRad(opt.sigma_deg)) {
    total_.max_residual_rad = DegToRad(opt.max_residual_deg);
    pose_.total = total_;
  }

  // `detail`: residuals, covariance and messages (one set on the command line); the batch
  // path asks for the status and the pose only.
  void Solve(const std::vector<BearingObservation>& obs, bool detail, Fix* f) const {
    f->ok = false;
    f->has_covariance = false;
    f->reliability = NAN;
    if (obs.size() < 3) {
      f->method = "none";
      f->status = "too_few_bearings";
      if (detail) f->message = "expected at least 3 bearings, found " + std::to_string(obs.size());
      return;
    }
    if (obs.size() == 3) {
      const std::array<Eigen::Vector2d, 3> b = {obs[0].beacon_m, obs[1].beacon_m, obs[2].beacon_m};
      const std::array<double, 3> a = {obs[0].bearing_rad, obs[1].bearing_rad, obs[2].bearing_rad};
      const TotalResult t = Total(b, a, total_);
      f->method = "total";
      f->status = ToString(t.status);
      f->ok = t.ok();
      f->pose.pos_m = t.pos_m;
      f->pose.heading_rad = t.heading_rad;
      if (f->ok) f->reliability = t.reliability;
      if (!detail) return;
      f->message = t.message;
      f->residuals_rad.clear();
      if (t.ok() || t.status == TotalStatus::kInconsistent) {
        const std::array<double, 3> res = TotalResiduals(b, a, t);
        f->residuals_rad.assign(res.begin(), res.end());
      }
      if (t.status == TotalStatus::kInconsistent) {
        size_t worst = 0;
        for (size_t i = 1; i < 3; ++i)
          if (std::abs(f->residuals_rad[i]) > std::abs(f->residuals_rad[worst])) worst = i;
        f->message = "bearing " + std::to_string(worst + 1) + " is " + FormatSignificant(RadToDeg(f->residuals_rad[worst]), 4) +
                     " deg off its reprojection from the fix (tolerance " + FormatSignificant(RadToDeg(total_.max_residual_rad)) +
                     " deg): the bearings are not of one pose";
      }
      if (f->ok && PredictCovariance(f->pose, obs, &f->covariance)) {
        f->has_covariance = true;
        f->ellipse = EllipseFromCovariance(f->covariance.topLeftCorner<2, 2>(), f->pose.pos_m, 1.0);
      }
      return;
    }
    const PoseEstimate e = EstimatePose(obs, pose_);
    f->method = "least_squares";
    f->status = ToString(e.status);
    f->ok = e.ok();
    f->pose = e.pose;
    if (!detail) return;
    f->message = e.message;
    f->rejected.clear();
    f->residuals_rad.clear();
    if (!f->ok) return;
    for (size_t i = 0; i < obs.size(); ++i) {
      if (!e.inlier[i]) f->rejected.push_back(static_cast<int>(i + 1));
      const Eigen::Vector2d d = obs[i].beacon_m - e.pose.pos_m;
      f->residuals_rad.push_back(WrapPi(obs[i].bearing_rad - (std::atan2(d.y(), d.x()) - e.pose.heading_rad)));
    }
    f->has_covariance = true;
    f->covariance = e.covariance;
    f->ellipse = e.ellipse;
  }

  // observations from beacons and bearings in degrees (NaN: not measured, left out).
  void Observations(const std::vector<Eigen::Vector2d>& beacons, const std::vector<double>& bearings_deg,
                    std::vector<BearingObservation>* obs) const {
    obs->clear();
    for (size_t i = 0; i < bearings_deg.size(); ++i) {
      if (std::isnan(bearings_deg[i])) continue;
      BearingObservation o;
      o.beacon_m = beacons[i];
      o.bearing_rad = DegToRad(bearings_deg[i]);
      o.variance_rad2 = sigma_rad_ * sigma_rad_;
      o.beacon = static_cast<int>(i);
      obs->push_back(o);
    }
  }

 private:
  double sigma_rad_;
  TotalOptions total_;
  PoseOptions pose_;
};

std::string JsonList(const std::vector<double>& v, double scale) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + FormatJson(scale * v[i]);
  return out + "]";
}

int RunSingle(const TriangulateOptions& opt, const std::vector<Eigen::Vector2d>& beacons) {
  if (beacons.size() < 3)
    throw InputError("--beacon: expected at least 3 beacons, found " + std::to_string(beacons.size()));
  if (opt.bearings_deg.size() != beacons.size())
    throw InputError("--bearing: expected one bearing per beacon (" + std::to_string(beacons.size()) + "), found " +
                     std::to_string(opt.bearings_deg.size()));
  for (size_t i = 0; i < opt.bearings_deg.size(); ++i)
    if (!std::isfinite(opt.bearings_deg[i]))
      throw InputError("--bearing #" + std::to_string(i + 1) + ": expected a finite angle in degrees, found " +
                       FormatSignificant(opt.bearings_deg[i]));
  // bearings given in radians: every one within 2 pi in absolute value.
  const bool radians = std::all_of(opt.bearings_deg.begin(), opt.bearings_deg.end(), [](double b) { return std::abs(b) <= kTwoPi; });
  if (radians && !Quiet())
    std::fprintf(stderr, "beams: warning: --bearing: every bearing is within [-2 pi, 2 pi] (largest %s): these look like "
                 "radians, and --bearing takes degrees\n",
                 FormatSignificant(std::abs(*std::max_element(opt.bearings_deg.begin(), opt.bearings_deg.end(),
                                                               [](double a, double b) { return std::abs(a) < std::abs(b); })))
                     .c_str());
  const Solver solver(opt);
  std::vector<BearingObservation> obs;
  solver.Observations(beacons, opt.bearings_deg, &obs);
  Fix f;
  solver.Solve(obs, true, &f);

  const bool has = f.ok;
  const double x = has ? f.pose.pos_m.x() : NAN, y = has ? f.pose.pos_m.y() : NAN;
  const double heading_deg = has ? RadToDeg(f.pose.heading_rad) : NAN;
  const bool covariance = opt.sigma_given && f.has_covariance;
  std::vector<double> rejected(f.rejected.begin(), f.rejected.end());
  std::string out;
  if (opt.format == Format::kJson) {
    out = fmt::format("{{\"x\":{},\"y\":{},\"heading_deg\":{},\"reliability\":{},\"status\":\"{}\",\"method\":\"{}\","
                      "\"message\":\"{}\",\"residuals_deg\":{},\"rejected\":{}",
                      FormatJson(x), FormatJson(y), FormatJson(heading_deg), FormatJson(f.reliability), f.status, f.method,
                      f.message, JsonList(f.residuals_rad, RadToDeg(1.0)), JsonList(rejected, 1.0));
    if (covariance) {
      const Eigen::Matrix3d& c = f.covariance;
      out += fmt::format(",\"sigma_deg\":{},\"covariance\":[[{},{},{}],[{},{},{}],[{},{},{}]],\"semi_major_m\":{},"
                         "\"semi_minor_m\":{},\"ellipse_angle_deg\":{},\"heading_sigma_deg\":{}",
                         FormatJson(opt.sigma_deg), FormatJson(c(0, 0)), FormatJson(c(0, 1)), FormatJson(c(0, 2)),
                         FormatJson(c(1, 0)), FormatJson(c(1, 1)), FormatJson(c(1, 2)), FormatJson(c(2, 0)),
                         FormatJson(c(2, 1)), FormatJson(c(2, 2)), FormatJson(f.ellipse.semi_major_m),
                         FormatJson(f.ellipse.semi_minor_m), FormatJson(RadToDeg(f.ellipse.angle_rad)),
                         FormatJson(RadToDeg(std::sqrt(std::max(0.0, c(2, 2))))));
    }
    out += "}\n";
  } else {
    std::string residuals;
    for (size_t i = 0; i < f.residuals_rad.size(); ++i)
      residuals += (i ? " " : "") + TableNum(RadToDeg(f.residuals_rad[i]), kDegDecimals);
    out = fmt::format("x_m           {}\ny_m           {}\nheading_deg   {}\nreliability   {}\nstatus        {}\n"
                      "method        {}\nmessage       {}\nresiduals_deg {}\n",
                      TableNum(x, kMDecimals), TableNum(y, kMDecimals),
                      std::isfinite(heading_deg) ? TableHeadingDeg(DegToRad(heading_deg)) : "-",
                      TableNum(f.reliability, kRatioDecimals), f.status, f.method, f.message,
                      residuals.empty() ? "-" : residuals);
    if (covariance) {
      const Eigen::Matrix3d& c = f.covariance;
      out += fmt::format("sigma_deg     {}\ncovariance    x, y (m2), heading (rad2):\n", FormatSignificant(opt.sigma_deg));
      for (int i = 0; i < 3; ++i)
        out += fmt::format("  {:>13} {:>13} {:>13}\n", FormatSignificant(c(i, 0), 4), FormatSignificant(c(i, 1), 4),
                           FormatSignificant(c(i, 2), 4));
      out += fmt::format("ellipse_mm    {} x {} at {} deg (1 sigma)\nheading_sigma {} deg\n",
                         TableNum(1e3 * f.ellipse.semi_major_m, kMmDecimals), TableNum(1e3 * f.ellipse.semi_minor_m, kMmDecimals),
                         TableNum(RadToDeg(f.ellipse.angle_rad), kDegDecimals),
                         TableNum(RadToDeg(std::sqrt(std::max(0.0, c(2, 2)))), kDegDecimals));
    }
  }
  WriteStdout(out);
  if (!f.ok) std::fprintf(stderr, "beams triangulate: %s: %s\n", f.status, f.message.c_str());
  return f.ok ? kExitOk : kExitFailure;
}

// a number for CSV (nothing when it does not exist) or JSON (null), shortest round trip.
void AppendNumber(double v, bool json, std::string* out) {
  if (!std::isfinite(v)) {
    if (json) out->append("null");
    return;
  }
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);
  out->append(buf, static_cast<size_t>(end - buf));
}

class BatchWriter {
 public:
  BatchWriter(const TriangulateOptions& opt, std::vector<Eigen::Vector2d> beacons, const std::string& source)
      : opt_(opt), solver_(opt), beacons_(std::move(beacons)), parser_(source, opt.input_format), source_(source) {}

  void Header(std::string* out) const {
    if (opt_.format == Format::kCsv) out->append("line,x_m,y_m,heading_deg,reliability,status,method\n");
    if (opt_.format == Format::kTable)
      fmt::format_to(std::back_inserter(*out), "{:>8} {:>9} {:>9} {:>9} {:>12} {:<18} {}\n", "line", "x_m", "y_m",
                     "head_deg", "reliability", "status", "method");
  }

  // the complete lines of `text` (the rest is left for the next call); returns what was used.
  size_t Lines(std::string_view text, std::string* out) {
    size_t start = 0;
    for (size_t nl; (nl = text.find('\n', start)) != std::string_view::npos; start = nl + 1) Line(text.substr(start, nl - start), out);
    return start;
  }
  void Last(std::string_view text, std::string* out) {
    if (!text.empty()) Line(text, out);
  }

 private:
  void Line(std::string_view line, std::string* out) {
    ++number_;
    if (!parser_.Parse(line, number_, &set_)) return;
    const std::vector<Eigen::Vector2d>& beacons = set_.beacons_m.empty() ? beacons_ : set_.beacons_m;
    if (beacons.size() != set_.bearings_deg.size())
      throw InputError(source_ + " line " + std::to_string(number_) + ": bearings: expected " +
                       (beacons.empty() ? std::string("the line's beacons (no --beacon or --scene given)")
                                        : std::to_string(beacons.size()) + " (one per beacon)") +
                       ", found " + std::to_string(set_.bearings_deg.size()));
    solver_.Observations(beacons, set_.bearings_deg, &obs_);
    solver_.Solve(obs_, false, &fix_);
    const bool has = fix_.ok;
    const double x = has ? fix_.pose.pos_m.x() : NAN, y = has ? fix_.pose.pos_m.y() : NAN;
    const double heading_deg = has ? RadToDeg(fix_.pose.heading_rad) : NAN;
    if (opt_.format == Format::kTable) {
      fmt::format_to(std::back_inserter(*out), "{:>8} {:>9} {:>9} {:>9} {:>12} {:<18} {}\n", number_,
                     TableNum(x, kMDecimals), TableNum(y, kMDecimals), has ? TableHeadingDeg(fix_.pose.heading_rad) : "-",
                     TableNum(fix_.reliability, kRatioDecimals), fix_.status, fix_.method);
      return;
    }
    const bool json = opt_.format == Format::kJson;
    char head[32];
    const auto [end, ec] = std::to_chars(head, head + sizeof head, number_);
    if (json) out->append("{\"line\":");
    out->append(head, static_cast<size_t>(end - head));
    out->append(json ? ",\"x\":" : ",");
    AppendNumber(x, json, out);
    out->append(json ? ",\"y\":" : ",");
    AppendNumber(y, json, out);
    out->append(json ? ",\"heading_deg\":" : ",");
    AppendNumber(heading_deg, json, out);
    out->append(json ? ",\"reliability\":" : ",");
    AppendNumber(fix_.reliability, json, out);
    out->append(json ? ",\"status\":\"" : ",");
    out->append(fix_.status);
    out->append(json ? "\",\"method\":\"" : ",");
    out->append(fix_.method);
    out->append(json ? "\"}\n" : "\n");
  }

  const TriangulateOptions& opt_;
  Solver solver_;
  std::vector<Eigen::Vector2d> beacons_;
  BatchParser parser_;
  std::string source_;
  int64_t number_ = 0;
  BearingSet set_;
  std::vector<BearingObservation> obs_;
  Fix fix_;
};

// a file: read whole, answered whole (nothing is printed when a line is bad). Standard
// input: answered as it comes, each block of complete lines as soon as it is read; a bad
// line stops the command (exit 2) after the fixes of the lines before it.
int RunBatch(const TriangulateOptions& opt, const std::vector<Eigen::Vector2d>& beacons) {
  if (!opt.bearings_deg.empty()) throw InputError("--bearing: expected none with --input (the bearings are in the file)");
  const bool live = opt.input == "-";
  const std::string source = live ? "standard input" : opt.input;
  BatchWriter writer(opt, beacons, source);
  std::string out;
  writer.Header(&out);
  if (!live) {
    std::ifstream file(opt.input, std::ios::binary);
    if (!file) throw InputError(opt.input + ": cannot read the file of bearing sets");
    std::ostringstream text;
    text << file.rdbuf();
    const std::string all = std::move(text).str();
    out.reserve(all.size() + all.size() / 2);
    const size_t used = writer.Lines(all, &out);
    writer.Last(std::string_view(all).substr(used), &out);
    WriteStdout(out);
    return kExitOk;
  }
  std::string pending;
  std::vector<char> block(size_t{1} << 16);
  for (;;) {
    const ssize_t got = ::read(STDIN_FILENO, block.data(), block.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw RuntimeFailure("standard input: cannot read (" + std::string(std::strerror(errno)) + ")");
    if (got == 0) break;
    pending.append(block.data(), static_cast<size_t>(got));
    try {
      pending.erase(0, writer.Lines(pending, &out));
    } catch (const InputError&) {
      WriteStdout(out);
      throw;
    }
    WriteStdout(out);
    out.clear();
    std::string why;
    if (!FlushStdout(&why)) throw RuntimeFailure(why);
  }
  try {
    writer.Last(pending, &out);
  } catch (const InputError&) {
    WriteStdout(out);
    throw;
  }
  WriteStdout(out);
  return kExitOk;
}

int RunTriangulate(const TriangulateOptions& opt) {
  const std::vector<Eigen::Vector2d> beacons = CommandLineBeacons(opt);
  if (!opt.input.empty()) return RunBatch(opt, beacons);
  if (opt.bearings_deg.empty()) throw InputError("--bearing: expected one bearing per beacon, or --input FILE");
  return RunSingle(opt, beacons);
}

}  // namespace

void RegisterTriangulate(CLI::App& app) {
  AddCommand(app, "triangulate",
             "robot pose from beacon positions and bearings: ToTal for 3, least squares for more (exit 1: no fix); "
             "--input: one pose a line for a file of bearing sets",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<TriangulateOptions>();
               cmd->add_option("--beacon", opt->beacons, "a beacon X,Y in metres (table frame); repeat, at least 3");
               cmd->add_option("--scene", opt->scene_path, "take the beacons from this scene, in its order");
               cmd->add_option("--bearing", opt->bearings_deg,
                               "the bearing of each beacon in degrees, relative to the heading, CCW; repeat");
               cmd->add_option("--input", opt->input,
                               "a file of bearing sets, one a line (CSV with a header, or JSON Lines; "
                               "docs/positioning.md); - reads standard input, answering as lines arrive");
               static const std::map<std::string, BatchFormat> kFormats{
                   {"auto", BatchFormat::kAuto}, {"csv", BatchFormat::kCsv}, {"jsonl", BatchFormat::kJsonl}};
               cmd->add_option("--input-format", opt->input_format, "auto (default: JSON Lines when a line starts with '{'), csv or jsonl")
                   ->transform(CLI::CheckedTransformer(kFormats, CLI::ignore_case))
                   ->default_str("auto");
               CLI::Option* sigma =
                   cmd->add_option("--sigma-deg", opt->sigma_deg,
                                   "bearing sigma: weights the least squares (4+ bearings); given, the covariance is printed")
                       ->check(CLI::PositiveNumber)
                       ->default_val(0.06);
               cmd->add_option("--max-residual-deg", opt->max_residual_deg,
                               "a bearing reprojected from the 3-bearing fix farther than this: status inconsistent")
                   ->check(CLI::Range(1e-9, 180.0))
                   ->default_val(1.0);
               AddFormatOption(cmd, &opt->format, true);
               return [opt, sigma] {
                 opt->sigma_given = sigma->count() > 0;
                 return RunTriangulate(*opt);
               };
             });
}

}  // namespace beams::cli
