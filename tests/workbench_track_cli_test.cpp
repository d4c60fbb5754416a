// `beams track` from the built binary: per-turn lines and the RMS summary of each method,
// the JSON document, the issue's acceptance figures on scenes/match.json, and bad input
// (unknown robot, a bad trajectory field) ending with exit code 2 and one clear message.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli_runner.h"

namespace beams::testing {
namespace {

constexpr const char* kSpin = R"({
  "beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1.0},
              {"x_m": 1.5, "y_m": 2.062}],
  "robots": [{"name": "spinner", "x_m": 1.0, "y_m": 0.7,
              "trajectory": {"segments": [{"duration_s": 2, "speed_mps": 0, "yaw_rate_deg_s": 90}]}}],
  "tracking": {"duration_s": 2}
})";

std::string WriteScene(const std::string& name, const std::string& text) {
  const std::string path = ScratchDir(name) + "/" + name + ".json";
  std::ofstream(path) << text;
  return path;
}

TEST(TrackCli, TablePrintsEveryTurnThenTheSummary) {
  const CliResult r = RunBeams({"track", WriteScene("spin", kSpin)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  // header, 20 turns (2 s / 0.09984 s), blank, header, three methods, blank, the counts.
  ASSERT_GE(lines.size(), 20u + 7u);
  EXPECT_NE(lines[0].find("raw_mm"), std::string::npos);
  int turns = 0;
  for (const std::string& l : lines) turns += l.find("spinner") != std::string::npos && l.find("raw ") == std::string::npos &&
                                              l.find("compensated") == std::string::npos && l.find("ekf") == std::string::npos;
  EXPECT_EQ(turns, 20);
  EXPECT_NE(r.out.find("ghost windows 0"), std::string::npos);
}

TEST(TrackCli, JsonHasTurnsAndSummariesAndCompensationWins) {
  const CliResult r = RunBeams({"track", WriteScene("spin-json", kSpin), "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["turns_per_robot"], 20);
  ASSERT_EQ(j["turns"].size(), 20u);
  const nlohmann::json& t = j["turns"][5];
  EXPECT_EQ(t["robot"], "spinner");
  EXPECT_NEAR(t["yaw_rate_deg_s"].get<double>(), 90.0, 1e-9);
  EXPECT_TRUE(t["methods"]["ekf"]["ok"].get<bool>());
  EXPECT_GE(t["bearings"].size(), 4u);
  const nlohmann::json& m = j["summary"]["methods"];
  EXPECT_LT(m["compensated"]["rms_position_rotating_mm"].get<double>(), m["raw"]["rms_position_rotating_mm"].get<double>());
  EXPECT_LT(m["ekf"]["rms_position_mm"].get<double>(), m["raw"]["rms_position_mm"].get<double>());
}

TEST(TrackCli, MatchSceneMeetsTheAcceptance) {
  const CliResult r = RunBeams({"track", SourcePath("scenes/match.json"), "--format", "json", "--summary"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["turns"].empty());
  EXPECT_EQ(j["robots"].size(), 4u);
  const nlohmann::json& s = j["summary"];
  const nlohmann::json& m = s["methods"];
  EXPECT_LT(m["ekf"]["rms_position_mm"].get<double>(), m["raw"]["rms_position_mm"].get<double>());
  EXPECT_LT(m["compensated"]["rms_position_rotating_mm"].get<double>(), m["raw"]["rms_position_rotating_mm"].get<double>());
  EXPECT_EQ(m["compensated"]["ghosts_used_four_visible"], 0);
  EXPECT_EQ(m["ekf"]["ghosts_used_four_visible"], 0);
  // raw: one ghost bearing while rotating (docs/motion.md), none otherwise.
  EXPECT_LE(m["raw"]["ghosts_used_four_visible"].get<int>(), 1);
  EXPECT_GT(s["ghosts_accepted"].get<int>(), 0);
}

TEST(TrackCli, OneRobotOnly) {
  const CliResult r = RunBeams({"track", SourcePath("scenes/match.json"), "--robot", "yellow2", "--duration", "3",
                                "--summary"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("yellow2"), std::string::npos);
  EXPECT_EQ(r.out.find("blue1"), std::string::npos);
}

TEST(TrackCli, BadInputExitsWithTwoAndOneMessage) {
  const CliResult robot = RunBeams({"track", SourcePath("scenes/match.json"), "--robot", "nobody"});
  EXPECT_EQ(robot.exit_code, 2);
  EXPECT_NE(robot.err.find("--robot"), std::string::npos);
  EXPECT_NE(robot.err.find("blue1"), std::string::npos);
  EXPECT_TRUE(robot.out.empty());
  const std::string bad = WriteScene("bad-track", R"({"beacons": [{"x_m": 0, "y_m": 0}],
      "robots": [{"x_m": 1, "y_m": 1, "trajectory": {"segments": [{"duration_s": -1}]}}]})");
  const CliResult field = RunBeams({"track", bad});
  EXPECT_EQ(field.exit_code, 2);
  EXPECT_NE(field.err.find("robots[0].trajectory.segments[0].duration_s"), std::string::npos) << field.err;
  const CliResult none = RunBeams({"track", WriteScene("no-robot", R"({"beacons": [{"x_m": 0, "y_m": 0}]})")});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("robots"), std::string::npos);
}

TEST(TrackCli, RenderWritesTheMatchAsNumberedDistinctFrames) {
  // `beams render --frames` (the motion layers of workbench/render/motion_layers.h): one
  // frame every 1/fps s of the 90 s match, 0..90 s at 0.05 fps = 5 frames.
  const std::string dir = ScratchDir("frames") + "/match";
  const CliResult r = RunBeams({"render", SourcePath("scenes/match.json"), "--frames", dir, "--fps", "0.05", "--size",
                                "640x440", "--turns", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> frames;
  for (int k = 0; k < 5; ++k) {
    frames.push_back(ReadText(dir + "/frame_0000" + std::to_string(k) + ".png"));
    ASSERT_GT(frames.back().size(), 8u) << k;
    EXPECT_EQ(frames.back().substr(1, 3), "PNG") << k;
  }
  // the robots move between frames: no two frames are the same image (one encoder, so
  // equal pixels would give equal bytes).
  for (size_t a = 0; a < frames.size(); ++a)
    for (size_t b = a + 1; b < frames.size(); ++b) EXPECT_NE(frames[a], frames[b]) << "frames " << a << " and " << b;
  EXPECT_TRUE(ReadText(dir + "/frame_00005.png").empty());
  // a scene whose robots stand still has no run to show.
  const CliResult still = RunBeams({"render", SourcePath("scenes/eurobot.json"), "--frames", dir});
  EXPECT_EQ(still.exit_code, 2);
  EXPECT_NE(still.err.find("--frames"), std::string::npos);
}

}  // namespace
}  // namespace beams::testing
