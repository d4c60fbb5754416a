// The positioning commands of the built `beams` (workbench/cmd_triangulate.cpp,
// cmd_locate.cpp, cmd_map.cpp, cmd_optimize.cpp): good paths with hand-checked numbers,
// and bad input -> exit 2, one clear message, no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "tests/cli_runner.h"

namespace beams::testing {
namespace {

constexpr double kTolerance_m = 1e-9;
// `beams locate` on scenes/eurobot.json, 40 turns: rms error 1.5 mm, worst 2.9 mm (the
// issue's earlier runs: 1.3-1.9 mm rms). The worst of 40 Rayleigh-like errors of that rms
// stays under 5 mm (3.3 sigma per axis); the rms under 2.5 mm.
constexpr double kLocateRmsMm = 2.5;
constexpr double kLocateWorstMm = 5.0;

TEST(PositioningCli, TriangulateThreeFourFive) {
  // robot at the origin heading along y: beacons (3, 0), (0, 4), (-3, 0) at -90, 0, 90 deg.
  const CliResult r = RunBeams({"triangulate", "--beacon", "3,0", "--beacon", "0,4", "--beacon", "-3,0", "--bearing",
                                "270", "--bearing", "0", "--bearing", "90", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["x"].get<double>(), 0.0, kTolerance_m);
  EXPECT_NEAR(j["y"].get<double>(), 0.0, kTolerance_m);
  EXPECT_NEAR(j["heading_deg"].get<double>(), 90.0, 1e-7);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j.contains("reliability"));
}

TEST(PositioningCli, TriangulateFourBearingsByLeastSquares) {
  // robot at (1, 1), heading 0: beacons at the corners of a 2 m square around it.
  const CliResult r = RunBeams({"triangulate", "--beacon", "2,2", "--beacon", "0,2", "--beacon", "0,0", "--beacon", "2,0",
                                "--bearing", "45", "--bearing", "135", "--bearing", "225", "--bearing", "315", "--format",
                                "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["x"].get<double>(), 1.0, kTolerance_m);
  EXPECT_NEAR(j["y"].get<double>(), 1.0, kTolerance_m);
  EXPECT_EQ(j["method"], "least_squares");
}

TEST(PositioningCli, TriangulateBadInput) {
  const CliResult two = RunBeams({"triangulate", "--beacon", "3,0", "--beacon", "0,4", "--bearing", "1", "--bearing", "2"});
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("at least 3 beacons"), std::string::npos) << two.err;
  const CliResult nan = RunBeams({"triangulate", "--beacon", "3,nan", "--beacon", "0,4", "--beacon", "-3,0", "--bearing",
                                  "1", "--bearing", "2", "--bearing", "3"});
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("--beacon #1 y: expected a finite number"), std::string::npos) << nan.err;
  const CliResult same = RunBeams({"triangulate", "--beacon", "3,0", "--beacon", "3,0", "--beacon", "-3,0", "--bearing",
                                   "1", "--bearing", "2", "--bearing", "3"});
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("same spot"), std::string::npos);
  const CliResult count = RunBeams({"triangulate", "--beacon", "3,0", "--beacon", "0,4", "--beacon", "-3,0", "--bearing",
                                    "1", "--bearing", "2"});
  EXPECT_EQ(count.exit_code, 2);
  EXPECT_NE(count.err.find("one bearing per beacon"), std::string::npos);
  const CliResult nan_bearing = RunBeams({"triangulate", "--beacon", "3,0", "--beacon", "0,4", "--beacon", "-3,0",
                                          "--bearing", "1", "--bearing", "nan", "--bearing", "3"});
  EXPECT_EQ(nan_bearing.exit_code, 2);
}

TEST(PositioningCli, TriangulateOnTheCircleHasNoFix) {
  // beacons on the unit circle at 0, 120, 240 degrees; robot on it at 60 degrees,
  // heading 0: bearings -30, 90 (pi/2 + ...) computed by hand: to (1,0): -60, to
  // (-0.5, 0.866): 180, to (-0.5, -0.866): 240.
  const CliResult r = RunBeams({"triangulate", "--beacon", "1,0", "--beacon", "-0.5,0.8660254037844386", "--beacon",
                                "-0.5,-0.8660254037844386", "--bearing", "-60", "--bearing", "180", "--bearing", "240",
                                "--format", "json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "on_circle");
}

const std::vector<std::string> kEurobotBeacons = {"--beacon=-0.062,-0.062", "--beacon=-0.062,2.062", "--beacon=3.062,1.0"};

std::vector<std::string> Triangulate(std::vector<std::string> args) {
  std::vector<std::string> all = {"triangulate"};
  all.insert(all.end(), kEurobotBeacons.begin(), kEurobotBeacons.end());
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

TEST(PositioningCli, TriangulateInconsistentBearings) {
  // the pose (1.2, 0.7) m, 28.6479 deg: bearings -177.524164037, 104.169638226 and
  // 340.504782543 (by hand, atan2 of the beacons); the third turned by 180 deg.
  const CliResult flipped = RunBeams(Triangulate({"--bearing=-177.524164037", "--bearing=104.169638226",
                                                  "--bearing=160.504782543", "--format", "json"}));
  EXPECT_EQ(flipped.exit_code, 1);
  const nlohmann::json j = nlohmann::json::parse(flipped.out);
  EXPECT_EQ(j["status"], "inconsistent");
  EXPECT_NEAR(std::abs(j["residuals_deg"][2].get<double>()), 180.0, 1e-6);
  EXPECT_NE(flipped.err.find("bearing 3 is"), std::string::npos) << flipped.err;
  const CliResult right = RunBeams(Triangulate({"--bearing=-177.524164037", "--bearing=104.169638226",
                                                "--bearing=340.504782543", "--format", "json"}));
  ASSERT_EQ(right.exit_code, 0) << right.err;
  EXPECT_NEAR(nlohmann::json::parse(right.out)["x"].get<double>(), 1.2, 1e-9);
  // 10, 10, 200: B1 and B2 ahead together, B3 behind.
  const CliResult same = RunBeams(Triangulate({"--bearing=10", "--bearing=10", "--bearing=200"}));
  EXPECT_EQ(same.exit_code, 1);
  EXPECT_NE(same.out.find("inconsistent"), std::string::npos);
  // a tolerance of 180 deg takes any set.
  EXPECT_EQ(RunBeams(Triangulate({"--bearing=10", "--bearing=10", "--bearing=200", "--max-residual-deg", "180"})).exit_code, 0);
  EXPECT_EQ(RunBeams(Triangulate({"--bearing=10", "--bearing=10", "--bearing=200", "--max-residual-deg", "0"})).exit_code, 2);
}

TEST(PositioningCli, TriangulateLeastSquaresRejectsAndReportsTheCovariance) {
  // robot at (1, 1), heading 0, beacons at the corners of a 2 m square, the fourth bearing
  // turned by 180 deg: rejected, named.
  const std::vector<std::string> square = {"triangulate", "--beacon", "2,2", "--beacon", "0,2", "--beacon", "0,0",
                                           "--beacon", "2,0", "--bearing", "45", "--bearing", "135", "--bearing", "225"};
  std::vector<std::string> args = square;
  for (const char* a : {"--bearing", "135", "--format", "json"}) args.push_back(a);
  const CliResult r = RunBeams(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rejected"], nlohmann::json::array({4}));
  EXPECT_NE(j["message"].get<std::string>().find("bearing 4"), std::string::npos);
  EXPECT_FALSE(j.contains("covariance"));
  // all four, sigma 0.1 deg: each bearing's gradient is (dy, -dx, -2) / 2 at distance
  // sqrt 2, so J^T J = diag(1, 1, 4) / sigma^2 and the covariance diag(s^2, s^2, s^2 / 4).
  args = square;
  for (const char* a : {"--bearing", "315", "--sigma-deg", "0.1", "--format", "json"}) args.push_back(a);
  const CliResult c = RunBeams(args);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json k = nlohmann::json::parse(c.out);
  const double s = 0.1 * M_PI / 180.0;
  EXPECT_NEAR(k["covariance"][0][0].get<double>(), s * s, 1e-15);
  EXPECT_NEAR(k["covariance"][1][1].get<double>(), s * s, 1e-15);
  EXPECT_NEAR(k["covariance"][2][2].get<double>(), s * s / 4.0, 1e-15);
  EXPECT_NEAR(k["covariance"][0][1].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(k["heading_sigma_deg"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(k["semi_major_m"].get<double>(), s, 1e-12);
  EXPECT_EQ(k["sigma_deg"].get<double>(), 0.1);
}

// a scratch file with `text`.
std::string WriteScratch(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(PositioningCli, TriangulateBatchCsvAndJsonLines) {
  const std::string dir = ScratchDir("pos-batch");
  // line 2: the pose (1.2, 0.7); 3: a half-turn error; 4: blank; 5: a comment; 6: two
  // bearings only (an empty cell).
  const std::string csv = WriteScratch(dir, "sets.csv",
                                       "bearing1_deg,bearing2_deg,bearing3_deg\n"
                                       "-177.524164037,104.169638226,340.504782543\n"
                                       "10,10,200\n\n# a comment\n270,0,\r\n");
  const CliResult r = RunBeams(Triangulate({"--input", csv, "--format", "csv"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0], "line,x_m,y_m,heading_deg,reliability,status,method");
  EXPECT_EQ(lines[1].substr(0, 2), "2,");
  EXPECT_NEAR(std::stod(lines[1].substr(2)), 1.2, 1e-9);
  EXPECT_NE(lines[1].find(",ok,total"), std::string::npos);
  EXPECT_EQ(lines[2], "3,,,,,inconsistent,total");
  EXPECT_EQ(lines[3], "6,,,,,too_few_bearings,none");
  // the same from standard input.
  RunSpec spec;
  spec.stdin_from = csv;
  const CliResult in = RunBeamsWith(Triangulate({"--input", "-", "--format", "csv"}), spec);
  ASSERT_EQ(in.exit_code, 0) << in.err;
  EXPECT_EQ(in.out, r.out);
  // JSON Lines, per-line beacons on the first (the 3-4-5 hand case), the scene's on the second.
  const std::string jsonl = WriteScratch(dir, "sets.jsonl",
                                         "{\"bearings_deg\": [270, 0, 90], \"beacons_m\": [[3, 0], [0, 4], [-3, 0]]}\n"
                                         "{\"bearings_deg\":[-177.524164037,104.169638226,340.504782543]}\n"
                                         "{\"bearings_deg\":[1,null,3]}");
  const CliResult j = RunBeams({"triangulate", "--scene", SourcePath("scenes/eurobot.json"), "--input", jsonl, "--format", "json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const std::vector<std::string> out = Lines(j.out);
  ASSERT_EQ(out.size(), 3u) << j.out;
  const nlohmann::json first = nlohmann::json::parse(out[0]), second = nlohmann::json::parse(out[1]);
  EXPECT_EQ(first["line"], 1);
  EXPECT_NEAR(first["x"].get<double>(), 0.0, kTolerance_m);
  EXPECT_NEAR(first["heading_deg"].get<double>(), 90.0, 1e-7);
  EXPECT_NEAR(second["x"].get<double>(), 1.2, 1e-9);
  EXPECT_NEAR(second["y"].get<double>(), 0.7, 1e-9);
  EXPECT_EQ(nlohmann::json::parse(out[2])["status"], "too_few_bearings");
  // CSV with per-line beacons: more bearings go to the least squares.
  const std::string four = WriteScratch(dir, "four.csv",
                                        "bearing1_deg,bearing2_deg,bearing3_deg,bearing4_deg,x1_m,y1_m,x2_m,y2_m,x3_m,y3_m,x4_m,y4_m\n"
                                        "45,135,225,315,2,2,0,2,0,0,2,0\n");
  const CliResult f = RunBeams({"triangulate", "--input", four, "--format", "json"});
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const nlohmann::json ls = nlohmann::json::parse(f.out);
  EXPECT_EQ(ls["method"], "least_squares");
  EXPECT_NEAR(ls["x"].get<double>(), 1.0, kTolerance_m);
}

TEST(PositioningCli, TriangulateBatchBadLines) {
  const std::string dir = ScratchDir("pos-batch-bad");
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"bearing1_deg,bearing2_deg,bearing3_deg\n1,2,3\n1,x,3\n", "line 3: bearing2_deg: expected a finite angle"},
      {"bearing1_deg,bearing2_deg,bearing3_deg\n1,2,3,4\n", "line 2: column 4"},
      {"bearing1_deg,bearing2_deg,bearing3_deg\n1,2\n", "line 2: columns: expected 3"},
      {"bearing1_deg,bearing2_deg,speed\n", "line 1: CSV header, column 3"},
      {"bearing1_deg,bearing3_deg\n", "line 1: CSV header"},
      {"{\"bearings_deg\":[1,2,3]}\n{\"bearings_deg\":[1,2,\"a\"]}\n", "line 2: bearings_deg[2]: expected a finite number"},
      {"{\"bearings_deg\":[1,2,3],\"speed\":1}\n", "line 1: speed: expected bearings_deg or beacons_m"},
      {"{\"bearings_deg\":[1,2,3],\"beacons_m\":[[0,0],[1,0]]}\n", "line 1: beacons_m: expected 3 beacons"},
      {"{\"bearings_deg\":[1,2,3]} x\n", "line 1: line: expected nothing after the object"},
      {"{\"bearings_deg\":[1,2]}\n", "line 1: bearings: expected 3 (one per beacon), found 2"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = WriteScratch(dir, "bad" + std::to_string(i), cases[i].text);
    const CliResult r = RunBeams(Triangulate({"--input", path, "--format", "csv"}));
    EXPECT_EQ(r.exit_code, 2) << cases[i].text;
    EXPECT_NE(r.err.find(path + " " + cases[i].expected), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << "no partial output for a file";
  }
  // no beacons at all.
  const std::string lone = WriteScratch(dir, "lone.csv", "bearing1_deg,bearing2_deg,bearing3_deg\n1,2,3\n");
  const CliResult none = RunBeams({"triangulate", "--input", lone});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("line 2: bearings: expected the line's beacons"), std::string::npos) << none.err;
  // standard input streams: the lines before the bad one are answered.
  RunSpec spec;
  spec.stdin_from = WriteScratch(dir, "stream.csv", "bearing1_deg,bearing2_deg,bearing3_deg\n1,2,3\n1,x,3\n");
  const CliResult s = RunBeamsWith(Triangulate({"--input", "-", "--format", "csv"}), spec);
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("standard input line 3: bearing2_deg"), std::string::npos) << s.err;
  EXPECT_EQ(Lines(s.out).size(), 2u) << s.out;
  EXPECT_EQ(RunBeams(Triangulate({"--input", dir + "/missing.csv"})).exit_code, 2);
  EXPECT_EQ(RunBeams(Triangulate({"--input", lone, "--bearing", "1"})).exit_code, 2);
}

// the position block of sigma^2 (H^T H)^-1 at p for bearings of sigma_rad to the beacons b,
// heading unknown, H the bearings' Jacobian in (x, y, heading), by cofactors (m^2).
std::array<double, 3> PositionCovariance(const std::vector<std::array<double, 2>>& b, double x, double y, double sigma_rad) {
  double a[3][3] = {};
  for (const auto& q : b) {
    const double dx = q[0] - x, dy = q[1] - y, d2 = dx * dx + dy * dy;
    const double h[3] = {dy / d2, -dx / d2, -1.0};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a[r][c] += h[r] * h[c];
  }
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  const double s2 = sigma_rad * sigma_rad;
  return {s2 * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det, s2 * (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det,
          -s2 * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) / det};
}

// the 1-sigma semi-major axis (mm): the larger eigenvalue of the position block.
double SemiMajorMm(const std::vector<std::array<double, 2>>& b, double x, double y, double sigma_rad) {
  const auto [cxx, cyy, cxy] = PositionCovariance(b, x, y, sigma_rad);
  const double mid = 0.5 * (cxx + cyy), half = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  return 1e3 * std::sqrt(mid + half);
}

// the RMS position error (mm): the square root of the block's trace.
double RmsMm(const std::vector<std::array<double, 2>>& b, double x, double y, double sigma_rad) {
  const auto [cxx, cyy, cxy] = PositionCovariance(b, x, y, sigma_rad);
  return 1e3 * std::sqrt(cxx + cyy);
}

TEST(PositioningCli, MapCellsMatchTheClosedFormAndTheSummaryTheGrid) {
  const std::string dir = ScratchDir("pos-map");
  const std::string csv = dir + "/map.csv";
  const CliResult r = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "50", "--sigma-deg", "0.1", "-o",
                                csv, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["summary"]["cells"], 60 * 40);
  const std::vector<std::string> lines = Lines(ReadText(csv));
  ASSERT_EQ(lines.size(), 1u + 60u * 40u);
  EXPECT_EQ(lines[0], "i,j,x_m,y_m,semi_major_mm,rms_mm,heading_sigma_deg,flags");
  EXPECT_EQ(lines[1].rfind("0,0,0.025,0.025,", 0), 0u) << lines[1];
  // every unflagged cell against the closed form; the summary recomputed from the grid.
  const std::vector<std::array<double, 2>> beacons = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0}};
  const double sigma_rad = 0.1 * M_PI / 180.0;
  std::vector<double> values;
  double sum = 0.0;
  int checked = 0;
  for (size_t k = 1; k < lines.size(); ++k) {
    std::istringstream row(lines[k]);
    std::string f[8];
    for (std::string& cell : f) std::getline(row, cell, ',');
    if (std::stoi(f[7]) & 3) continue;  // too few beacons or singular: NaN
    const double v = std::stod(f[4]), rms = std::stod(f[5]);
    EXPECT_NEAR(v, SemiMajorMm(beacons, std::stod(f[2]), std::stod(f[3]), sigma_rad), 1e-9 * v) << lines[k];
    EXPECT_NEAR(rms, RmsMm(beacons, std::stod(f[2]), std::stod(f[3]), sigma_rad), 1e-9 * rms) << lines[k];
    values.push_back(v);
    sum += v;
    ++checked;
  }
  ASSERT_GT(checked, 2000);
  std::sort(values.begin(), values.end());
  EXPECT_NEAR(j["mean_mm"].get<double>(), sum / checked, 1e-9 * sum / checked);
  EXPECT_EQ(j["max_mm"].get<double>(), values.back());
  // nearest rank.
  EXPECT_EQ(j["p95_mm"].get<double>(), values[static_cast<size_t>(std::ceil(0.95 * checked)) - 1]);
  std::filesystem::remove_all(dir);
}

// --at predicts at the point itself (not a cell centre): the closed form there.
TEST(PositioningCli, MapAtAPointIsTheClosedFormThere) {
  const CliResult r = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "50", "--sigma-deg", "0.1", "--at",
                                "1.0,0.7", "--at", "2.345,1.5", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["at"].size(), 2u);
  const std::vector<std::array<double, 2>> beacons = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0}};
  const double sigma_rad = 0.1 * M_PI / 180.0;
  for (const nlohmann::json& p : j["at"]) {
    const double x = p["x_m"].get<double>(), y = p["y_m"].get<double>();
    EXPECT_EQ(p["flags"], 0);
    EXPECT_NEAR(p["semi_major_mm"].get<double>(), SemiMajorMm(beacons, x, y, sigma_rad), 1e-9);
    EXPECT_NEAR(p["rms_mm"].get<double>(), RmsMm(beacons, x, y, sigma_rad), 1e-9);
  }
  EXPECT_DOUBLE_EQ(j["at"][1]["x_m"].get<double>(), 2.345);
  const CliResult table = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "50", "--at", "1.0,0.7"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("rms_mm"), std::string::npos) << table.out;
  const CliResult bad = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--at", "1.0;0.7"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--at #1: expected X,Y in metres, found \"1.0;0.7\""), std::string::npos) << bad.err;
}

TEST(PositioningCli, MapBadInputLeavesNoFile) {
  const std::string dir = ScratchDir("pos-map-bad");
  const std::string scene = dir + "/bad.json";
  {
    std::ofstream(scene) << R"({"beacons": [{"x_m": 0, "y_m": 0}], "positioning": {"grid_mm": 0}})";
  }
  const CliResult r = RunBeams({"map", scene, "-o", dir + "/map.csv"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("positioning.grid_mm"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/map.csv"));
  const CliResult grid = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "0", "-o", dir + "/m.csv"});
  EXPECT_EQ(grid.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.csv"));
  // a 0.1 mm map of the table (6e8 cells, 15 GB) is refused before any work, not run out of memory.
  const CliResult huge = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "0.1", "-o", dir + "/h.csv"});
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_NE(huge.err.find("--grid-mm: a 0.1 mm grid over the 3 m x 2 m table has 30000 x 20000"), std::string::npos)
      << huge.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/h.csv"));
  std::filesystem::remove_all(dir);
}

TEST(PositioningCli, LocateJsonLinesErrorsWithinTheMeasuredSpread) {
  const CliResult r = RunBeams({"locate", SourcePath("scenes/eurobot.json"), "--turns", "40", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 40u);
  double sum2 = 0.0, worst = 0.0;
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ASSERT_EQ(j["status"], "ok") << line;
    for (const char* key : {"estimate", "truth", "covariance", "ellipse"}) EXPECT_TRUE(j.contains(key)) << key;
    // error_mm is the distance from the estimate to the truth.
    const double dx = j["truth"]["x_m"].get<double>() - j["estimate"]["x_m"].get<double>();
    const double dy = j["truth"]["y_m"].get<double>() - j["estimate"]["y_m"].get<double>();
    const double e = j["error_mm"].get<double>();
    EXPECT_NEAR(e, 1e3 * std::hypot(dx, dy), 1e-6) << line;
    EXPECT_GT(j["ellipse"]["semi_major_mm"].get<double>(), 0.0);
    sum2 += e * e;
    worst = std::max(worst, e);
  }
  EXPECT_LT(std::sqrt(sum2 / 40), kLocateRmsMm);
  EXPECT_LT(worst, kLocateWorstMm);
}

// the circle through three points crosses the 3 m x 2 m table (the ToTal fix is singular on it).
bool CircleCrossesTable(const std::array<std::array<double, 2>, 3>& p) {
  const double ax = p[0][0], ay = p[0][1], bx = p[1][0], by = p[1][1], cx = p[2][0], cy = p[2][1];
  const double d = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
  const double ux = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay) + (cx * cx + cy * cy) * (ay - by)) / d;
  const double uy = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx) + (cx * cx + cy * cy) * (bx - ax)) / d;
  const double radius = std::hypot(ax - ux, ay - uy);
  const double nearest = std::hypot(std::max({0.0 - ux, 0.0, ux - 3.0}), std::max({0.0 - uy, 0.0, uy - 2.0}));
  double farthest = 0.0;
  for (double x : {0.0, 3.0})
    for (double y : {0.0, 2.0}) farthest = std::max(farthest, std::hypot(x - ux, y - uy));
  return nearest <= radius && radius <= farthest;
}

TEST(PositioningCli, OptimizeFindsTheBruteForceOptimumOfSixCandidates) {
  const std::string dir = ScratchDir("pos-opt");
  const std::vector<std::array<double, 2>> candidates = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0},
                                                         {3.062, 2.062},   {3.062, -0.062}, {1.5, 2.062}};
  const auto point = [](const std::array<double, 2>& c) {
    return "{\"x_m\": " + std::to_string(c[0]) + ", \"y_m\": " + std::to_string(c[1]) + "}";
  };
  std::string list;
  for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + point(c);
  const std::string scene = dir + "/cands.json";
  std::ofstream(scene) << R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062},)"
                          R"( {"x_m": 3.062, "y_m": 1.0}], "positioning": {"grid_mm": 50},)"
                          R"( "placement": {"region": "candidates", "search_grid_mm": 100, "candidates": [)" +
                              list + "]}}";
  const std::string out = dir + "/best.json";
  const CliResult r = RunBeams({"optimize", scene, "--objective", "max", "-o", out, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["best"]["feasible"].get<bool>());
  // brute force: the worst case of `beams map` for each of the 20 triples on the same grid,
  // the singular cap (1000 mm) when their circle crosses the table.
  double best_mm = INFINITY;
  std::vector<std::pair<double, std::array<std::array<double, 2>, 3>>> scored;
  for (size_t a = 0; a < candidates.size(); ++a)
    for (size_t b = a + 1; b < candidates.size(); ++b)
      for (size_t c = b + 1; c < candidates.size(); ++c) {
        const std::array<std::array<double, 2>, 3> t = {candidates[a], candidates[b], candidates[c]};
        const std::string triple = dir + "/triple.json";
        std::ofstream(triple) << "{\"beacons\": [" + point(t[0]) + ", " + point(t[1]) + ", " + point(t[2]) + "]}";
        const CliResult m = RunBeams({"map", triple, "--grid-mm", "50", "--format", "json"});
        ASSERT_EQ(m.exit_code, 0) << m.err;
        const nlohmann::json mj = nlohmann::json::parse(m.out);
        if (mj["summary"]["too_few_cells"] != 0 || mj["summary"]["collision_cells"] != 0) continue;
        const double worst =
            CircleCrossesTable(t) || mj["summary"]["singular_cells"] != 0 ? 1000.0 : mj["max_mm"].get<double>();
        best_mm = std::min(best_mm, worst);
        scored.emplace_back(worst, t);
      }
  EXPECT_NEAR(j["best"]["objective_mm"].get<double>(), best_mm, 1e-9 * best_mm);
  EXPECT_DOUBLE_EQ(j["scene_placement"]["objective_mm"].get<double>(), 1000.0);
  // the written scene holds one of the triples that reach it (mirror images tie).
  const nlohmann::json written = nlohmann::json::parse(ReadText(out));
  ASSERT_EQ(written["beacons"].size(), 3u);
  bool optimal = false;
  for (const auto& [mm, t] : scored) {
    if (mm > best_mm * (1 + 1e-9)) continue;
    bool all = true;
    for (const auto& p : t) {
      bool found = false;
      for (const auto& w : written["beacons"])
        found = found || (std::abs(w["x_m"].get<double>() - p[0]) < 1e-9 && std::abs(w["y_m"].get<double>() - p[1]) < 1e-9);
      all = all && found;
    }
    optimal = optimal || all;
  }
  EXPECT_TRUE(optimal) << written.dump();
  const CliResult map = RunBeams({"map", out, "--format", "json"});
  ASSERT_EQ(map.exit_code, 0) << map.err;
  EXPECT_NEAR(nlohmann::json::parse(map.out)["max_mm"].get<double>(), best_mm, 1e-9 * best_mm);
  std::filesystem::remove_all(dir);
}

// the default collision margin (1 deg) is kept and printed, with the original placement's
// feasibility; 0 is allowed, a negative margin refused.
TEST(PositioningCli, OptimizeKeepsAndPrintsTheCollisionMargin) {
  const std::string eurobot = SourcePath("scenes/eurobot.json");
  const CliResult r = RunBeams({"optimize", eurobot, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["collision_margin_deg"].get<double>(), 1.0);
  EXPECT_TRUE(j["best"]["feasible"].get<bool>());
  EXPECT_GE(j["best"]["min_separation_margin_deg"].get<double>(), 1.0);
  EXPECT_TRUE(j["scene_placement"]["feasible"].get<bool>());
  const CliResult table = RunBeams({"optimize", eurobot, "--collision-margin-deg", "0"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("collision margin: 0.0000 deg asked, "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("the scene's placement is feasible"), std::string::npos) << table.out;
  // two beacons side by side on the bottom band: their windows merge on the table.
  const std::string dir = ScratchDir("pos-opt-margin");
  const std::string clash = dir + "/clash.json";
  std::ofstream(clash) << R"({"beacons": [{"x_m": 2.6, "y_m": -0.062}, {"x_m": 2.8, "y_m": -0.062}, {"x_m": 1.5, "y_m": 2.062}]})";
  const CliResult bad_start = RunBeams({"optimize", clash});
  ASSERT_EQ(bad_start.exit_code, 0) << bad_start.err;
  EXPECT_NE(bad_start.out.find("the scene's placement is not feasible: two beacons' windows merge"), std::string::npos)
      << bad_start.out;
  EXPECT_EQ(RunBeams({"optimize", eurobot, "--collision-margin-deg", "-1"}).exit_code, 2);
  std::filesystem::remove_all(dir);
}

TEST(PositioningCli, OptimizeBadRegionLeavesNoFile) {
  const std::string dir = ScratchDir("pos-opt-bad");
  const std::string scene = dir + "/bowtie.json";
  {
    std::ofstream(scene) << R"({"beacons": [{"x_m": 0, "y_m": 0}], "placement": {"region": "polygon", "polygon": [)"
                            R"({"x_m": 0, "y_m": 0}, {"x_m": 2, "y_m": 2}, {"x_m": 2, "y_m": 0}, {"x_m": 0, "y_m": 2}]}})";
  }
  const CliResult r = RunBeams({"optimize", scene, "-o", dir + "/best.json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("placement.polygon: expected a simple polygon"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/best.json"));
  const CliResult objective = RunBeams({"optimize", SourcePath("scenes/eurobot.json"), "--objective", "worst", "-o",
                                        dir + "/b.json"});
  EXPECT_EQ(objective.exit_code, 2);
  EXPECT_NE(objective.err.find("--objective"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/b.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace beams::testing
