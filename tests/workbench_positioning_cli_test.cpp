// The positioning commands of the built `beams` (workbench/cmd_triangulate.cpp,
// cmd_locate.cpp, cmd_map.cpp, cmd_optimize.cpp): good paths with hand-checked numbers,
// and bad input -> exit 2, one clear message, no output file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/cli_runner.h"

namespace beams::testing {
namespace {

constexpr double kTolerance_m = 1e-9;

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

TEST(PositioningCli, MapSummaryAndGrid) {
  const std::string dir = ScratchDir("pos-map");
  const std::string csv = dir + "/map.csv";
  const CliResult r = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "50", "-o", csv, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["mean_mm"].get<double>(), 0.0);
  EXPECT_GE(j["p95_mm"].get<double>(), j["mean_mm"].get<double>() * 0.5);
  EXPECT_GE(j["max_mm"].get<double>(), j["p95_mm"].get<double>());
  EXPECT_EQ(j["summary"]["cells"], 60 * 40);
  const std::vector<std::string> lines = Lines(ReadText(csv));
  ASSERT_EQ(lines.size(), 1u + 60u * 40u);
  EXPECT_EQ(lines[0], "i,j,x_m,y_m,semi_major_mm,heading_sigma_deg,flags");
  EXPECT_EQ(lines[1].rfind("0,0,0.025,0.025,", 0), 0u) << lines[1];
  std::filesystem::remove_all(dir);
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

TEST(PositioningCli, LocateJsonLines) {
  const CliResult r = RunBeams({"locate", SourcePath("scenes/eurobot.json"), "--turns", "3", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_GE(lines.size(), 3u);
  const nlohmann::json j = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(j["status"], "ok");
  for (const char* key : {"estimate", "truth", "covariance", "ellipse"}) EXPECT_TRUE(j.contains(key)) << key;
  // the estimate is within a few millimetres of the truth on the default table.
  EXPECT_LT(j["error_mm"].get<double>(), 20.0);
  EXPECT_NEAR(j["truth"]["x_m"].get<double>(), j["estimate"]["x_m"].get<double>(), 0.02);
  EXPECT_GT(j["ellipse"]["semi_major_mm"].get<double>(), 0.0);
}

TEST(PositioningCli, OptimizeWritesALoadableScene) {
  const std::string dir = ScratchDir("pos-opt");
  const std::string scene = dir + "/cands.json";
  {
    std::ofstream(scene) << R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062},)"
                            R"( {"x_m": 3.062, "y_m": 1.0}], "positioning": {"grid_mm": 50},)"
                            R"( "placement": {"region": "candidates", "search_grid_mm": 100, "candidates": [)"
                            R"({"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1.0},)"
                            R"( {"x_m": 3.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": -0.062}, {"x_m": 1.5, "y_m": 2.062}]}})";
  }
  const std::string out = dir + "/best.json";
  const CliResult r = RunBeams({"optimize", scene, "--objective", "max", "-o", out, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["best"]["feasible"].get<bool>());
  EXPECT_LE(j["best"]["objective_mm"].get<double>(), j["scene_placement"]["objective_mm"].get<double>());
  const CliResult map = RunBeams({"map", out, "--format", "json"});
  ASSERT_EQ(map.exit_code, 0) << map.err;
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
