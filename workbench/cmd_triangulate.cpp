// `beams triangulate`: a pose from beacon positions and bearings given on the command line,
// by ToTal for three bearings (engine/total.h) and by least squares for more (engine/pose.h).
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/number_format.h"
#include "engine/pose.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct TriangulateOptions {
  std::vector<std::string> beacons;
  std::vector<double> bearings_deg;
  double sigma_deg = 0.06;
  Format format = Format::kTable;
};

// a finite number, the whole text.
double ParseNumber(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(what + ": expected a finite number, found \"" + text + "\"");
  return v;
}

Eigen::Vector2d ParseBeacon(const std::string& text, size_t index) {
  const std::string what = "--beacon #" + std::to_string(index + 1);
  const size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw InputError(what + ": expected X,Y in metres, found \"" + text + "\"");
  return {ParseNumber(text.substr(0, comma), what + " x"), ParseNumber(text.substr(comma + 1), what + " y")};
}

int RunTriangulate(const TriangulateOptions& opt) {
  if (opt.beacons.size() < 3)
    throw InputError("--beacon: expected at least 3 beacons, found " + std::to_string(opt.beacons.size()));
  if (opt.bearings_deg.size() != opt.beacons.size())
    throw InputError("--bearing: expected one bearing per beacon (" + std::to_string(opt.beacons.size()) + "), found " +
                     std::to_string(opt.bearings_deg.size()));
  std::vector<BearingObservation> obs;
  for (size_t i = 0; i < opt.beacons.size(); ++i) {
    if (!std::isfinite(opt.bearings_deg[i]))
      throw InputError("--bearing #" + std::to_string(i + 1) + ": expected a finite angle in degrees, found " +
                       FormatSignificant(opt.bearings_deg[i]));
    BearingObservation o;
    o.beacon_m = ParseBeacon(opt.beacons[i], i);
    o.bearing_rad = DegToRad(opt.bearings_deg[i]);
    o.variance_rad2 = DegToRad(opt.sigma_deg) * DegToRad(opt.sigma_deg);
    o.beacon = static_cast<int>(i);
    for (size_t j = 0; j < i; ++j)
      if ((obs[j].beacon_m - o.beacon_m).norm() < 1e-9)
        throw InputError("--beacon #" + std::to_string(i + 1) + ": expected a spot of its own, found the same spot as --beacon #" +
                         std::to_string(j + 1) + " (" + opt.beacons[i] + ")");
    obs.push_back(o);
  }
  // bearings given in radians: every one within 2 pi in absolute value.
  const bool radians = std::all_of(opt.bearings_deg.begin(), opt.bearings_deg.end(), [](double b) { return std::abs(b) <= kTwoPi; });
  if (radians && !Quiet())
    std::fprintf(stderr, "beams: warning: --bearing: every bearing is within [-2 pi, 2 pi] (largest %s): these look like "
                 "radians, and --bearing takes degrees\n",
                 FormatSignificant(std::abs(*std::max_element(opt.bearings_deg.begin(), opt.bearings_deg.end(),
                                                               [](double a, double b) { return std::abs(a) < std::abs(b); })))
                     .c_str());

  const BearingFix fix = FixFromBearings(obs);
  const bool ok = fix.ok;
  const double x = ok ? fix.pose.pos_m.x() : NAN, y = ok ? fix.pose.pos_m.y() : NAN;
  const double heading_deg = ok ? RadToDeg(fix.pose.heading_rad) : NAN;
  const double reliability = fix.reliability;
  const std::string status = fix.status, method = fix.method, message = fix.message;
  std::string out;
  if (opt.format == Format::kJson) {
    out = fmt::format("{{\"x\":{},\"y\":{},\"heading_deg\":{},\"reliability\":{},\"status\":\"{}\",\"method\":\"{}\","
                      "\"message\":\"{}\"}}\n",
                      FormatJson(x), FormatJson(y), FormatJson(heading_deg), FormatJson(reliability), status, method, message);
  } else {
    out = fmt::format("x_m          {}\ny_m          {}\nheading_deg  {}\nreliability  {}\nstatus       {}\nmethod       {}\n"
                      "message      {}\n",
                      TableNum(x, kMDecimals), TableNum(y, kMDecimals),
                      std::isfinite(heading_deg) ? TableHeadingDeg(DegToRad(heading_deg)) : "-",
                      TableNum(reliability, kRatioDecimals), status, method, message);
  }
  WriteStdout(out);
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterTriangulate(CLI::App& app) {
  AddCommand(app, "triangulate",
             "robot pose from beacon positions and bearings: ToTal for 3, least squares for more (exit 1: no fix)",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<TriangulateOptions>();
               cmd->add_option("--beacon", opt->beacons, "a beacon X,Y in metres (table frame); repeat, at least 3")
                   ->required();
               cmd->add_option("--bearing", opt->bearings_deg,
                               "the bearing of each beacon in degrees, relative to the heading, CCW; repeat")
                   ->required();
               cmd->add_option("--sigma-deg", opt->sigma_deg, "bearing sigma for least squares (4+ bearings)")
                   ->check(CLI::PositiveNumber)
                   ->default_val(0.06);
               AddFormatOption(cmd, &opt->format, false);
               return [opt] { return RunTriangulate(*opt); };
             });
}

}  // namespace beams::cli
