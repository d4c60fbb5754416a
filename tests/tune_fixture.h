// A headless `beams tune` run on a scratch copy of scenes/eurobot.json (DISPLAY unset), and
// readers of what it prints: the view's pixel size and the HUD lines. Shared by the tune
// suites (workbench_tune_headless_test.cpp, workbench_tune_state_test.cpp).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "tests/cli_runner.h"

namespace beams::testing {

inline constexpr const char* kNoDisplay = "DISPLAY= WAYLAND_DISPLAY=";

class TuneFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    scene_ = dir_ + "/tune.json";
    std::filesystem::copy_file(SourcePath("scenes/eurobot.json"), scene_);
    CopyShippedCalibration(dir_);
    out_ = dir_ + "/out";
    // a scene saved to out_ names its calibration as the scene does.
    std::filesystem::create_directories(out_);
    CopyShippedCalibration(out_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Script(const std::string& text) {
    const std::string path = dir_ + "/run.tune";
    std::ofstream(path) << text;
    return path;
  }
  CliResult Run(const std::string& script, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"tune", scene_, "--headless", "--script", Script(script), "-o", out_};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunBeams(args, kNoDisplay);
  }
  // the size of one pixel of the table view, from the tool's first line ("1 px = 6.29 mm").
  static double PixelM(const CliResult& r) {
    std::smatch m;
    static const std::regex kPx(R"(1 px = ([0-9.]+) mm)");
    return std::regex_search(r.out, m, kPx) ? std::stod(m[1]) * 1e-3 : NAN;
  }
  static nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(ReadText(path)); }
  // the key=value pairs of each hud line, in order.
  static std::vector<std::map<std::string, std::string>> Huds(const std::string& out) {
    std::vector<std::map<std::string, std::string>> all;
    for (const std::string& line : Lines(out)) {
      if (line.rfind("hud: ", 0) != 0) continue;
      std::map<std::string, std::string> kv;
      static const std::regex kPair(R"(([A-Za-z0-9_.]+)=([^ ]+))");
      for (std::sregex_iterator it(line.begin(), line.end(), kPair), end; it != end; ++it) kv[(*it)[1]] = (*it)[2];
      all.push_back(kv);
    }
    return all;
  }

  std::string dir_, scene_, out_;
};

}  // namespace beams::testing
