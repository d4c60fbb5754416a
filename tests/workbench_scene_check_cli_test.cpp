// `beams scene check` (workbench/cmd_scene.cpp) and the same warnings printed once by
// every command that loads a scene; `beams triangulate`'s warning for bearings in radians.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "tests/cli_runner.h"

namespace beams::testing {
namespace {

class SceneCheckCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Scene(const std::string& name, const std::string& json) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << json;
    return path;
  }
  static int Count(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  }
  std::string dir_;
};

// B3 written in millimetres.
constexpr const char* kMillimetres = R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062},
    {"x_m": 3062, "y_m": 1.0}], "robots": [{"x_m": 1.0, "y_m": 0.7}]})";

TEST_F(SceneCheckCli, CleanSceneIsExitZero) {
  const CliResult r = RunBeams({"scene", "check", SourcePath("scenes/eurobot.json")});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("no warnings"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(SceneCheckCli, EachWarningIsOneLineWithItsFieldAndExitOne) {
  const std::string scene = Scene("mm.json", kMillimetres);
  const CliResult r = RunBeams({"scene", "check", scene});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  EXPECT_EQ(lines[0].rfind(scene + ": beacons[2].x_m: 3062 m is plausible only in millimetres", 0), 0u) << lines[0];
}

TEST_F(SceneCheckCli, RobotOffTheTableAndWindowsThatMerge) {
  const std::string scene = Scene("bad.json", R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062},
      {"x_m": 3.062, "y_m": 1.0}, {"x_m": 3.062, "y_m": 1.001}], "robots": [{"x_m": 3.5, "y_m": 1.0}]})");
  const CliResult r = RunBeams({"scene", "check", scene});
  EXPECT_EQ(r.exit_code, 1);
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[0].rfind(scene + ": robots[0].x_m: R1 at (3.500, 1.000) m is off the", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind(scene + ": beacons[2]: B3 and B4 (beacons[3]): their windows merge on 100.0 % of the table", 0), 0u)
      << lines[1];
}

TEST_F(SceneCheckCli, BadSceneIsExitTwo) {
  const CliResult r = RunBeams({"scene", "check", Scene("broken.json", R"({"beacons": [{"x_m": "far"}]})")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("beacons[0].x_m"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(SceneCheckCli, OtherCommandsWarnOnceOnStderrAndQuietSilences) {
  const std::string scene = Scene("mm.json", kMillimetres);
  const std::string warning = "beams: warning: " + scene + ": beacons[2].x_m: 3062 m is plausible only in millimetres";
  for (const std::vector<std::string>& args : {std::vector<std::string>{"map", scene, "--grid-mm", "100"},
                                               std::vector<std::string>{"simulate", scene, "--turns", "2"}}) {
    const CliResult r = RunBeams(args);
    EXPECT_EQ(Count(r.err, warning), 1) << args[0] << ": " << r.err;
    EXPECT_EQ(Count(r.err, "warning"), 1) << args[0] << ": " << r.err;
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << args[0] << ": stdout stays the data";
    std::vector<std::string> quiet = args;
    quiet.push_back("--quiet");
    EXPECT_EQ(RunBeams(quiet).err.find("warning"), std::string::npos) << args[0];
  }
  // a clean scene: nothing.
  EXPECT_EQ(RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "100"}).err, "");
}

// R1 at (1.0, 0.7) heading 0 and the three EUROBOT beacons: bearings by hand (atan2).
std::vector<std::string> Triangulate(bool radians) {
  const double beacons[3][2] = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0}};
  std::vector<std::string> args = {"triangulate"};
  for (const auto& b : beacons) args.insert(args.end(), {"--beacon", std::to_string(b[0]) + "," + std::to_string(b[1])});
  for (const auto& b : beacons) {
    double a = std::atan2(b[1] - 0.7, b[0] - 1.0);
    if (a < 0) a += 2 * std::numbers::pi;
    args.insert(args.end(), {"--bearing", std::to_string(radians ? a : a * 180.0 / std::numbers::pi)});
  }
  return args;
}

TEST_F(SceneCheckCli, TriangulateWarnsWhenTheBearingsLookLikeRadians) {
  const CliResult deg = RunBeams(Triangulate(false));
  EXPECT_EQ(deg.exit_code, 0) << deg.err;
  EXPECT_EQ(deg.err, "");
  EXPECT_NE(deg.out.find("1.0000"), std::string::npos) << deg.out;
  const CliResult rad = RunBeams(Triangulate(true));
  EXPECT_EQ(Count(rad.err, "beams: warning: --bearing: every bearing is within [-2 pi, 2 pi]"), 1) << rad.err;
  EXPECT_NE(rad.err.find("look like radians"), std::string::npos) << rad.err;
}

}  // namespace
}  // namespace beams::testing
