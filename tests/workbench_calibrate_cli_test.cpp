// `beams calibrate`, run as a user runs it: from a capture written by `beams simulate
// --edges` with its true bearing (docs/capture-format.md), and simulated into a scene.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::Lines;
using testing::RunBeams;
using testing::ScratchDir;
using testing::SourcePath;

const std::string kScene = SourcePath("scenes/eurobot.json");

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(CalibrateCli, ACaptureWithItsTrueBearingGivesTheMeanBiasAtItsMeanWindow) {
  const std::string dir = ScratchDir("calibrate-capture");
  const std::string cap = dir + "/edges.csv", out = dir + "/cal.json";
  const auto sim = RunBeams({"simulate", kScene, "--turns", "300", "--format", "json", "--edges", cap});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // the robot stands still: B1's true bearing is one number; the calibration's knot is the
  // mean of Phi_b - true and of Phi_w over B1's accepted windows of the same run.
  double true_deg = NAN, bias_sum = 0.0, window_sum = 0.0;
  int n = 0;
  for (const std::string& line : Lines(sim.out)) {
    const auto j = nlohmann::json::parse(line);
    if (j["beacon"] != "B1" || j["status"] != "ok") continue;
    true_deg = j["true_deg"].get<double>();
    bias_sum += j["phi_b_deg"].get<double>() - true_deg;
    window_sum += j["phi_w_deg"].get<double>();
    ++n;
  }
  ASSERT_GT(n, 290);
  const auto cal = RunBeams({"calibrate", kScene, "--capture", cap, "--true-deg", std::to_string(true_deg), "-o", out});
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  EXPECT_NE(cal.out.find("C1"), std::string::npos) << cal.out;
  const nlohmann::json j = ReadJson(out);
  ASSERT_EQ(j["codes"].size(), 1u);
  EXPECT_EQ(j["codes"][0]["code"], "C1");
  ASSERT_EQ(j["codes"][0]["knots"].size(), 1u);
  const nlohmann::json& knot = j["codes"][0]["knots"][0];
  EXPECT_EQ(knot["samples"].get<int>(), n);
  // std::to_string keeps 6 decimals of the true bearing.
  EXPECT_NEAR(knot["bias_deg"].get<double>(), bias_sum / n, 1e-6);
  EXPECT_NEAR(knot["window_deg"].get<double>(), window_sum / n, 1e-9);
  // no accepted window near a wrong bearing: exit 2, no file.
  std::filesystem::remove(out);
  const auto wrong = RunBeams({"calibrate", kScene, "--capture", cap, "--true-deg", std::to_string(true_deg + 20.0), "-o", out});
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find(cap + ": expected at least 2 accepted windows within 1 deg of --true-deg"), std::string::npos)
      << wrong.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

TEST(CalibrateCli, ASimulatedCalibrationIsNamedByAScene) {
  const std::string dir = ScratchDir("calibrate-scene");
  const auto cal = RunBeams({"calibrate", kScene, "--turns", "100", "--seed", "5", "-o", dir + "/rx.json"});
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  EXPECT_NE(cal.err.find("wrote " + dir + "/rx.json"), std::string::npos);
  const nlohmann::json j = ReadJson(dir + "/rx.json");
  ASSERT_EQ(j["codes"].size(), 3u);
  nlohmann::json scene = ReadJson(kScene);
  scene["sensor"]["calibration"] = "rx.json";
  std::ofstream(dir + "/scene.json") << scene.dump();
  const auto loc = RunBeams({"locate", dir + "/scene.json", "--turns", "5", "--format", "json"});
  EXPECT_EQ(loc.exit_code, 0) << loc.err;
  EXPECT_EQ(Lines(loc.out).size(), 5u);
  // a knot that breaks the monotony is refused with the file and the field.
  nlohmann::json bad = j;
  bad["codes"][0]["knots"][1]["bias_deg"] = 5.0;
  std::ofstream(dir + "/rx.json") << bad.dump();
  const auto refused = RunBeams({"locate", dir + "/scene.json", "--turns", "5"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("sensor.calibration: expected a readable calibration file, found " + dir +
                             "/rx.json: codes[0]: expected a valid calibration table, found C1: knots[2].bias: expected "
                             "a monotone bias over the windows"),
            std::string::npos)
      << refused.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace beams
