// workbench/tune/headless.cpp and `beams tune --headless`: scripts replayed through the
// interactor and widgets, run as the built `beams` with DISPLAY unset.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/cli_runner.h"
#include "tests/tune_fixture.h"
#include "tests/render_test_util.h"
#include "workbench/render/image.h"

namespace beams::testing {
namespace {

class TuneHeadless : public TuneFixture {
 protected:
  // "key=value" pairs of the hud lines, a later line's value over an earlier one's.
  static std::map<std::string, std::string> Hud(const std::string& out) {
    std::map<std::string, std::string> kv;
    for (const std::map<std::string, std::string>& line : Huds(out))
      for (const auto& [key, value] : line) kv[key] = value;
    return kv;
  }
};

TEST_F(TuneHeadless, DragMovesTheBeaconByTheExpectedAmount) {
  const CliResult r = Run("drag beacon 2 to 1.50 2.08\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const double px = PixelM(r);
  ASSERT_GT(px, 0.0);
  ASSERT_LT(px, 0.01) << "a 1024 x 683 view shows the table at better than 1 cm per pixel";
  const nlohmann::json saved = Json(out_ + "/tune.json");
  // B2 started at (-0.062, 2.062): it moved by (1.562, 0.018) within one pixel.
  EXPECT_NEAR(saved["beacons"][1]["x_m"].get<double>() - (-0.062), 1.562, px);
  EXPECT_NEAR(saved["beacons"][1]["y_m"].get<double>() - 2.062, 0.018, px);
  // the others did not move at all.
  EXPECT_EQ(saved["beacons"][0]["x_m"].get<double>(), -0.062);
  EXPECT_EQ(saved["beacons"][2]["x_m"].get<double>(), 3.062);
  EXPECT_EQ(saved["beacons"][2]["y_m"].get<double>(), 1.0);
  EXPECT_NE(r.out.find("saved tune.json"), std::string::npos) << r.out;
}

TEST_F(TuneHeadless, DragOntoTheTableStopsAtTheAllowedBand) {
  const CliResult r = Run("drag beacon 1 to 1.5 0.5\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json saved = Json(out_ + "/tune.json");
  // the nearest allowed spot to (1.5, 0.5) is on the band's inner edge, 22 mm below the table.
  EXPECT_NEAR(saved["beacons"][0]["x_m"].get<double>(), 1.5, PixelM(r));
  EXPECT_DOUBLE_EQ(saved["beacons"][0]["y_m"].get<double>(), -0.022);
}

TEST_F(TuneHeadless, HudEqualsBeamsMapForTheNewPlacement) {
  const CliResult r = Run("drag beacon 2 to 1.50 2.08\nhud\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::map<std::string, std::string> hud = Hud(r.out);
  ASSERT_FALSE(hud.empty()) << r.out;
  EXPECT_EQ(hud.at("coarse"), "0");
  EXPECT_EQ(hud.at("grid_mm"), "10");
  // R1 at (1.0, 0.7) is within the 6 m range of every beacon.
  EXPECT_EQ(hud.at("R1.visible"), "3/3");
  const CliResult map = RunBeams({"map", out_ + "/tune.json", "--format", "json"}, kNoDisplay);
  ASSERT_EQ(map.exit_code, 0) << map.err;
  const nlohmann::json m = nlohmann::json::parse(map.out);
  constexpr double kRelative = 1e-5;  // both print 6 significant digits
  for (const auto& [hud_key, map_key] : {std::pair{"worst_mm", "max_mm"}, {"p95_mm", "p95_mm"}, {"mean_mm", "mean_mm"}}) {
    const double a = std::stod(hud.at(hud_key)), b = m["summary"][map_key].get<double>();
    EXPECT_NEAR(a, b, kRelative * b) << hud_key;
  }
  EXPECT_EQ(std::stoi(hud.at("collision_cells")), m["summary"]["collision_cells"].get<int>());
}

TEST_F(TuneHeadless, SaveKeepsTheLayoutAndUndoRestoresTheScene) {
  const std::string original = ReadText(scene_);
  const CliResult moved = Run("drag beacon 3 to 3.05 1.4\nkey s\n");
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  const std::vector<std::string> a = Lines(original), b = Lines(ReadText(out_ + "/tune.json"));
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (size_t i = 0; i < a.size(); ++i) differing += a[i] != b[i];
  EXPECT_EQ(differing, 1) << "only B3's line changes";
  // the saved scene loads.
  EXPECT_EQ(RunBeams({"map", out_ + "/tune.json"}, kNoDisplay).exit_code, 0);

  const CliResult undone = Run("drag beacon 3 to 3.05 1.4\nkey z\nkey s\n");
  ASSERT_EQ(undone.exit_code, 0) << undone.err;
  EXPECT_EQ(ReadText(out_ + "/tune.json"), original) << "undo gives back the scene byte for byte";
  EXPECT_NE(undone.out.find("undo: move B3"), std::string::npos) << undone.out;
  const CliResult redone = Run("drag beacon 3 to 3.05 1.4\nkey z\nkey y\nkey s\n");
  ASSERT_EQ(redone.exit_code, 0) << redone.err;
  EXPECT_NE(Json(out_ + "/tune.json")["beacons"][2]["y_m"].get<double>(), 1.0);
}

TEST_F(TuneHeadless, KeysAndSlidersSetPowerCodeAndLens) {
  const CliResult r = Run(
      "set beacon 1 power_mw 80\n"
      "set beacon 2 code 5\n"
      "key 3\n"
      "slider power to 150\n"
      "slider lens to 150\n"
      "rotate robot R1 to 45\n"
      "key s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json saved = Json(out_ + "/tune.json");
  EXPECT_EQ(saved["beacons"][0]["power_mw"].get<double>(), 80.0);
  EXPECT_EQ(saved["beacons"][1]["code"].get<int>(), 5);
  // sliders snap to 5 mW / 5 mm2 steps; the knob is dragged to the value's pixel.
  EXPECT_EQ(saved["beacons"][2]["power_mw"].get<double>(), 150.0);
  // eurobot.json has no sensor section: it is added.
  EXPECT_EQ(saved["sensor"]["lens_area_mm2"].get<double>(), 150.0);
  EXPECT_NEAR(saved["robots"][0]["heading_deg"].get<double>(), 45.0, 0.5);
}

TEST_F(TuneHeadless, OptimizeAnimatesToTheOptimizersAnswer) {
  const CliResult opt = RunBeams({"optimize", scene_, "--format", "json"}, kNoDisplay);
  ASSERT_EQ(opt.exit_code, 0) << opt.err;
  const nlohmann::json best = nlohmann::json::parse(opt.out)["best"];
  const CliResult r = Run("optimize\nhud\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json saved = Json(out_ + "/tune.json");
  constexpr double kPrinted = 1e-8;  // beams optimize prints 9 significant digits
  for (int b = 0; b < 3; ++b) {
    EXPECT_NEAR(saved["beacons"][b]["x_m"].get<double>(), best["beacons"][b]["x_m"].get<double>(), kPrinted) << b;
    EXPECT_NEAR(saved["beacons"][b]["y_m"].get<double>(), best["beacons"][b]["y_m"].get<double>(), kPrinted) << b;
  }
  EXPECT_NEAR(std::stod(Hud(r.out).at("p95_mm")), best["p95_mm"].get<double>(), 1e-5 * best["p95_mm"].get<double>());
  // the animation is one undo step.
  const CliResult undone = Run("optimize\nkey z\nkey s\n");
  ASSERT_EQ(undone.exit_code, 0) << undone.err;
  EXPECT_EQ(ReadText(out_ + "/tune.json"), ReadText(scene_));
}

TEST_F(TuneHeadless, TwoBeaconsCannotShareACode) {
  const CliResult r = Run("set beacon 2 code 3\nkey 1\nkey c\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("C3 is B3's code: two beacons cannot share one"), std::string::npos) << r.out;
  const nlohmann::json saved = Json(out_ + "/tune.json");
  EXPECT_EQ(saved["beacons"][1]["code"].get<int>(), 2);
  // c on B1 (C1) skips C2 and C3, which B2 and B3 emit.
  EXPECT_EQ(saved["beacons"][0]["code"].get<int>(), 4);
}

// the pixels where two frames of one size differ.
int DifferingPixels(const render::RgbaImage& a, const render::RgbaImage& b) {
  int n = 0;
  for (size_t k = 0; k + 3 < a.rgba.size() && k + 3 < b.rgba.size(); k += 4)
    n += a.rgba[k] != b.rgba[k] || a.rgba[k + 1] != b.rgba[k + 1] || a.rgba[k + 2] != b.rgba[k + 2];
  return n;
}

TEST_F(TuneHeadless, SnapshotsShowWhatTheScriptDid) {
  const CliResult r = Run(
      "snapshot base.png\nkey h\nsnapshot help.png\nkey h\nsnapshot back.png\n"
      "drag robot R1 to 2.0 1.2\nsnapshot moved.png\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, render::RgbaImage> img;
  for (const char* name : {"base", "help", "back", "moved"}) {
    std::string why;
    ASSERT_TRUE(render::ReadPng(out_ + "/" + name + ".png", &img[name], &why)) << why;
    EXPECT_EQ(img[name].width, 1024) << name;
    EXPECT_EQ(img[name].height, 683) << name;
  }
  const int pixels = 1024 * 683;
  // h shows the help over the view and h again hides it: the same frame, pixel for pixel.
  EXPECT_GT(DifferingPixels(img["base"], img["help"]), pixels / 20);
  EXPECT_EQ(DifferingPixels(img["base"], img["back"]), 0);
  // the robot moved (its footprint, rays and windows are drawn elsewhere).
  EXPECT_GT(DifferingPixels(img["back"], img["moved"]), 500);
}

TEST_F(TuneHeadless, KeysNudgeSelectRecodeAndStepPowerAndLens) {
  // eurobot.json: B1 (-0.062, -0.062) C1, B2 (-0.062, 2.062) C2, B3 (3.062, 1) C3; 100 mW;
  // lens 113.1 mm2. Tab selects B2; arrows nudge it 1 mm (shift: 10 mm); C steps back to
  // the previous free code (C1 is B1's, so C5); + and = add 10 mW, - takes 10 off; ] and [
  // step the lens by 10 mm2; shift+Tab goes back to B1, which Down nudges 1 mm.
  const CliResult r = Run(
      "key Tab\nkey Right\nkey Right\nkey shift+Up\nkey C\nkey +\nkey +\nkey -\nkey =\n"
      "key ]\nkey ]\nkey [\nkey shift+Tab\nkey Down\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json saved = Json(out_ + "/tune.json");
  constexpr double kMm = 1e-9;
  EXPECT_NEAR(saved["beacons"][1]["x_m"].get<double>(), -0.060, kMm);
  EXPECT_NEAR(saved["beacons"][1]["y_m"].get<double>(), 2.072, kMm);
  EXPECT_EQ(saved["beacons"][1]["code"].get<int>(), 5);
  EXPECT_NEAR(saved["beacons"][1]["power_mw"].get<double>(), 120.0, 1e-9);
  EXPECT_NEAR(saved["sensor"]["lens_area_mm2"].get<double>(), 123.1, 1e-9);
  EXPECT_NEAR(saved["beacons"][0]["x_m"].get<double>(), -0.062, kMm);
  EXPECT_NEAR(saved["beacons"][0]["y_m"].get<double>(), -0.063, kMm);
  EXPECT_NEAR(saved["beacons"][0]["power_mw"].get<double>(), 100.0, 1e-9);
  EXPECT_EQ(saved["beacons"][0]["code"].get<int>(), 1);
  EXPECT_NEAR(saved["beacons"][2]["x_m"].get<double>(), 3.062, kMm);
}

TEST_F(TuneHeadless, ResetGivesBackTheSceneAsLoaded) {
  const CliResult r = Run("key Tab\nkey Right\nkey c\nkey +\nkey ]\nkey r\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reset to the scene as loaded"), std::string::npos) << r.out;
  EXPECT_EQ(ReadText(out_ + "/tune.json"), ReadText(scene_));
}

TEST_F(TuneHeadless, MTogglesTheHeatmapAndPWritesTheFrameShown) {
  // m twice first, so that both frames without the heatmap carry the same last message.
  const CliResult r = Run("key m\nkey m\nsnapshot plain.png\nkey m\nsnapshot heat.png\nkey p\nkey m\nsnapshot again.png\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("heatmap on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("heatmap off"), std::string::npos) << r.out;
  std::map<std::string, render::RgbaImage> img;
  for (const char* name : {"plain.png", "heat.png", "again.png", "eurobot-tune-001.png"}) {
    std::string why;
    ASSERT_TRUE(render::ReadPng(out_ + "/" + name, &img[name], &why)) << why << "\n" << r.out;
  }
  // the heatmap fills the table (a quarter of the window changes colour); m again hides it.
  EXPECT_GT(DifferingPixels(img["plain.png"], img["heat.png"]), 1024 * 683 / 5);
  EXPECT_EQ(DifferingPixels(img["plain.png"], img["again.png"]), 0);
  // p saves the frame on screen (the heatmap on), numbered from 001.
  EXPECT_EQ(DifferingPixels(img["heat.png"], img["eurobot-tune-001.png"]), 0);
}

TEST_F(TuneHeadless, UnsavedChangesAreKeptInARecoveryCopy) {
  const CliResult r = Run("drag beacon 2 to 1.0 2.05\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string recovery = out_ + "/tune.recovery.json";
  EXPECT_NE(r.out.find("unsaved changes kept in " + recovery), std::string::npos) << r.out;
  EXPECT_NEAR(Json(recovery)["beacons"][1]["x_m"].get<double>(), 1.0, PixelM(r));
  EXPECT_EQ(ReadText(scene_), ReadText(SourcePath("scenes/eurobot.json")));
  EXPECT_FALSE(std::filesystem::exists(out_ + "/tune.json"));
}

TEST_F(TuneHeadless, BadScriptLineGivesItsNumberAndExitCode2) {
  const CliResult r = Run("key s\nsnapshot ok.png\ndrag beacon 2 to 1.5\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("run.tune:3: \"drag\" takes 5 words here, found 4"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_ + "/ok.png")) << "nothing runs before the whole script is read";
  const CliResult beacon = Run("hud\ndrag beacon 7 to 0 0\n");
  EXPECT_EQ(beacon.exit_code, 2);
  EXPECT_NE(beacon.err.find("run.tune:2: drag beacon 7 to 0 0: no beacon \"7\""), std::string::npos) << beacon.err;
}

TEST_F(TuneHeadless, WithoutADisplayItSaysHowToRunHeadless) {
  const CliResult r = RunBeams({"tune", scene_}, kNoDisplay);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no display found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("beams tune SCENE --headless --script FILE"), std::string::npos) << r.err;
  const CliResult no_script = RunBeams({"tune", scene_, "--headless"}, kNoDisplay);
  EXPECT_EQ(no_script.exit_code, 2);
  EXPECT_NE(no_script.err.find("--headless needs --script FILE"), std::string::npos) << no_script.err;
}

}  // namespace
}  // namespace beams::testing
