// `beams tune` keeps its state (docs/workbench.md "Layout, limits and saving"): widgets
// follow every layout change (heatmap on/off, a new window size), the smallest window is
// usable and smaller is refused, a clamped value says so and every display agrees, one
// colour scale for the session, the HUD counts the cells with no fix, a failed save keeps
// the edits, a shipped scene is saved to a copy, an unreachable display is exit 2, Ctrl-C
// is exit 130. Run as the built `beams` with DISPLAY unset.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/cli_runner.h"
#include "tests/tune_fixture.h"
#include "workbench/render/image.h"
#include "workbench/tune/analysis.h"

namespace beams::testing {
namespace {

class TuneState : public TuneFixture {
 protected:
  // B2 saved where the drag took it: (1.50, 2.08) within a pixel.
  void ExpectB2Dragged(const std::string& saved, double px) {
    const nlohmann::json j = Json(saved);
    EXPECT_NEAR(j["beacons"][1]["x_m"].get<double>(), 1.50, px);
    EXPECT_NEAR(j["beacons"][1]["y_m"].get<double>(), 2.08, px);
  }
};

TEST_F(TuneState, HeatmapOffMovesEveryWidgetAtOnce) {
  // the frame drawn after m has the new layout; the drag presses where B2 is drawn now.
  const CliResult r = Run("key m\nhud\nsnapshot off.png\ndrag beacon 2 to 1.50 2.08\nkey m\nhud\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto huds = Huds(r.out);
  ASSERT_EQ(huds.size(), 2u) << r.out;
  for (const auto& h : huds) EXPECT_EQ(h.at("widget_offset_px"), "0.00");
  ExpectB2Dragged(out_ + "/tune.json", PixelM(r));
}

TEST_F(TuneState, ResizeLaysEverythingOutAgain) {
  const CliResult r = Run("resize 1300 800\nhud\ndrag beacon 2 to 1.50 2.08\nsnapshot big.png\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto huds = Huds(r.out);
  ASSERT_EQ(huds.size(), 1u);
  EXPECT_EQ(huds[0].at("window"), "1300x800");
  EXPECT_EQ(huds[0].at("widget_offset_px"), "0.00");
  render::RgbaImage big;
  std::string why;
  ASSERT_TRUE(render::ReadPng(out_ + "/big.png", &big, &why)) << why;
  EXPECT_EQ(big.width, 1300);
  EXPECT_EQ(big.height, 800);
  // the table is drawn larger: a pixel of the 1024 x 683 view is coarser.
  ExpectB2Dragged(out_ + "/tune.json", PixelM(r));
}

TEST_F(TuneState, TheSmallestWindowIsUsableAndSmallerIsRefused) {
  const CliResult r = Run("drag beacon 2 to 1.50 2.08\nslider power to 200\nslider lens to 150\nkey 1\nslider power to 50\nkey s\n",
                          {"--width", "800", "--height", "560"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = Json(out_ + "/tune.json");
  ExpectB2Dragged(out_ + "/tune.json", PixelM(r));
  // the sliders of the side panel still take a drag to the value (5 mW / 5 mm2 steps).
  EXPECT_EQ(j["beacons"][1]["power_mw"].get<double>(), 200.0);
  EXPECT_EQ(j["beacons"][0]["power_mw"].get<double>(), 50.0);
  EXPECT_EQ(j["sensor"]["lens_area_mm2"].get<double>(), 150.0);
  for (const auto& size : {std::pair{"799", "560"}, {"800", "559"}}) {
    const CliResult small = Run("hud\n", {"--width", size.first, "--height", size.second});
    EXPECT_EQ(small.exit_code, 2) << size.first << "x" << size.second;
  }
  const CliResult resize = Run("resize 640 480\n");
  EXPECT_EQ(resize.exit_code, 2);
  EXPECT_NE(resize.err.find("run.tune:1: expected a window width in pixels in [800, 4096], found 640"), std::string::npos)
      << resize.err;
}

TEST_F(TuneState, AClampedTypedValueSaysSoAndEveryDisplayAgrees) {
  const CliResult r = Run("set beacon 1 power_mw 5000\nset sensor lens_area_mm2 9000\nhud\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("B1 LED power 1000 mW (5000 mW is outside 1..1000 mW: clamped)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lens area 5000 mm2 (9000 mm2 is outside 1..5000 mm2: clamped)"), std::string::npos) << r.out;
  const auto huds = Huds(r.out);
  ASSERT_EQ(huds.size(), 1u);
  EXPECT_EQ(huds[0].at("power_mw"), "1000");
  EXPECT_EQ(huds[0].at("slider_power_mw"), "1000");
  EXPECT_EQ(huds[0].at("lens_mm2"), "5000");
  EXPECT_EQ(huds[0].at("slider_lens_mm2"), "5000");
  const nlohmann::json j = Json(out_ + "/tune.json");
  EXPECT_EQ(j["beacons"][0]["power_mw"].get<double>(), 1000.0);
  EXPECT_EQ(j["sensor"]["lens_area_mm2"].get<double>(), 5000.0);
}

TEST_F(TuneState, OneColourScaleForTheWholeSession) {
  // B3 dragged next to B1: the map gets much worse, the scale stays.
  const CliResult r = Run("snapshot a.png\nhud\ndrag beacon 3 to 0.3 -0.06\nsnapshot b.png\nhud\nkey s\n");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto huds = Huds(r.out);
  ASSERT_EQ(huds.size(), 2u);
  for (const char* key : {"heat_min_mm", "heat_max_mm", "bar_min_mm", "bar_max_mm"}) EXPECT_EQ(huds[0].at(key), huds[1].at(key)) << key;
  EXPECT_EQ(huds[0].at("bar_max_mm"), huds[0].at("heat_max_mm")) << "the colour bar shows the session's scale";
  // a session started on the new placement picks another scale: the one kept is not a coincidence.
  const std::string moved = dir_ + "/moved.json";
  std::filesystem::copy_file(out_ + "/tune.json", moved);
  const CliResult fresh = RunBeams({"tune", moved, "--headless", "--script", Script("snapshot c.png\nhud\n"), "-o", dir_ + "/o2"},
                                   kNoDisplay);
  ASSERT_EQ(fresh.exit_code, 0) << fresh.err;
  EXPECT_NE(Huds(fresh.out).at(0).at("heat_max_mm"), huds[0].at("heat_max_mm")) << fresh.out;
}

TEST_F(TuneState, TheHudCountsTheCellsWithNoFixWhereCodesCollide) {
  std::filesystem::copy_file(SourcePath("scenes/collision.json"), dir_ + "/collision.json");
  const CliResult r = RunBeams({"tune", dir_ + "/collision.json", "--headless", "--script", Script("hud\n"), "-o", out_}, kNoDisplay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto hud = Huds(r.out).at(0);
  const CliResult map = RunBeams({"map", dir_ + "/collision.json", "--format", "json"}, kNoDisplay);
  ASSERT_EQ(map.exit_code, 0) << map.err;
  const nlohmann::json s = nlohmann::json::parse(map.out)["summary"];
  // four beacons, B2 and B4 merging: where they do, two usable beacons are left, no fix.
  ASSERT_GT(s["collision_cells"].get<int>(), 0);
  EXPECT_EQ(std::stoi(hud.at("no_fix_collision_cells")), s["collision_cells"].get<int>());
  EXPECT_EQ(std::stoi(hud.at("no_fix_cells")), s["too_few_cells"].get<int>() + s["singular_cells"].get<int>());
}

TEST(TuneHudLine, WorstSaysHowManyCellsHaveNoFix) {
  tune::Hud hud;
  hud.has_map = true;
  hud.summary.max_mm = 12.345;
  hud.summary.p95_mm = 5.0;
  hud.summary.mean_mm = 2.0;
  EXPECT_EQ(hud.ErrorLine().rfind("worst 12.35 mm   95 % 5.00 mm", 0), 0u) << hud.ErrorLine();
  hud.no_fix_cells = 412;
  hud.no_fix_collision_cells = 300;
  EXPECT_EQ(hud.ErrorLine().rfind("worst 12.35 mm + no fix in 412 cells (300 where codes collide)   95 %", 0), 0u)
      << hud.ErrorLine();
}

TEST_F(TuneState, AFailedSaveKeepsTheEditsAndQAsksAgain) {
  // the save path runs through a file: the save fails whoever runs the test.
  std::ofstream(dir_ + "/blocker") << "a file, not a folder";
  const CliResult r = Run("drag beacon 2 to 1.50 2.08\nkey s\nkey q\nhud\nkey q\nhud\n", {"--save-as", dir_ + "/blocker/tune.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("NOT saved: "), std::string::npos) << r.out;
  // the recovery copy goes next to the scene when the save folder cannot take it.
  const std::string recovery = dir_ + "/tune.recovery.json";
  EXPECT_NE(r.out.find("unsaved changes kept in " + recovery), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unsaved changes: q again closes (they are kept in " + recovery + ")"), std::string::npos) << r.out;
  // the first q asked, the hud after it ran; the second q closed before the last hud.
  EXPECT_EQ(Huds(r.out).size(), 1u) << r.out;
  ExpectB2Dragged(recovery, PixelM(r));
  EXPECT_EQ(ReadText(scene_), ReadText(SourcePath("scenes/eurobot.json")));
}

TEST_F(TuneState, AShippedSceneIsSavedToACopy) {
  // a project tree: scenes/ next to docs/scene-format.md.
  const std::string repo = dir_ + "/repo", work = dir_ + "/work";
  std::filesystem::create_directories(repo + "/docs");
  std::filesystem::create_directories(repo + "/scenes");
  std::filesystem::create_directories(work);
  std::ofstream(repo + "/docs/scene-format.md") << "# scenes\n";
  std::filesystem::copy_file(SourcePath("scenes/eurobot.json"), repo + "/scenes/eurobot.json");
  CopyShippedCalibration(repo + "/scenes");
  const std::string script = Script("drag beacon 2 to 1.50 2.08\nkey s\n");
  const std::filesystem::path was = std::filesystem::current_path();
  std::filesystem::current_path(work);
  const CliResult r = RunBeams({"tune", repo + "/scenes/eurobot.json", "--headless", "--script", script}, kNoDisplay);
  std::filesystem::current_path(was);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_EQ(ReadText(repo + "/scenes/eurobot.json"), ReadText(SourcePath("scenes/eurobot.json"))) << "the shipped scene stays";
  EXPECT_NE(r.out.find("saves go to ./eurobot-tuned.json (a copy: " + repo + "/scenes/eurobot.json is a shipped scene"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("saved eurobot-tuned.json (a copy"), std::string::npos) << r.out;
  ExpectB2Dragged(work + "/eurobot-tuned.json", PixelM(r));
}

TEST_F(TuneState, AnUnreachableDisplayIsNoDisplayAndExitTwoAtOnce) {
  int n = 150;
  while (n < 250 && std::filesystem::exists("/tmp/.X11-unix/X" + std::to_string(n))) ++n;
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = RunBeams({"tune", scene_}, "DISPLAY=:" + std::to_string(n) + " WAYLAND_DISPLAY=");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no display: DISPLAY=:" + std::to_string(n) + " cannot be reached"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 5.0);
}

TEST_F(TuneState, CtrlCInAHeadlessReplayIsExit130) {
  std::string script = "drag beacon 2 to 1.50 2.08\n";
  for (int k = 0; k < 400; ++k) script += "snapshot f" + std::to_string(k) + ".png\n";
  const std::string path = Script(script);
  RunSpec spec = InterruptAfter(4.0);
  spec.env = kNoDisplay;
  const CliResult r = RunBeamsWith({"tune", scene_, "--headless", "--script", path, "-o", out_}, spec);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out_ + "/f399.png")) << "stopped before the end";
}

}  // namespace
}  // namespace beams::testing
