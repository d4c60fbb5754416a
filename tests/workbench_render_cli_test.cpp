// `beams render` and `beams snapshot compare` run as a user would (workbench/cmd_render.cpp,
// workbench/cmd_snapshot.cpp): the PNG is written atomically where asked and the path is
// printed; bad layers, sizes and paths give exit 2 and no file; the same scene gives
// byte-identical PNGs twice and with LP_NUM_THREADS=1; compare exits 0 / 1 / 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "tests/cli_runner.h"
#include "tests/render_test_util.h"
#include "workbench/render/image.h"

namespace beams::testing {
namespace {

namespace fs = std::filesystem;

const std::string kScene = SourcePath("scenes/eurobot.json");

TEST(RenderCli, WritesThePngAndSaysWhere) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const std::string dir = ScratchDir("render-cli");
  const std::string out = dir + "/e.png";
  const CliResult r = RunBeams({"render", kScene, "-o", out, "--size", "640x440", "--turns", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(out), std::string::npos) << r.out;
  render::RgbaImage img;
  std::string why;
  ASSERT_TRUE(render::ReadPng(out, &img, &why)) << why;
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 440);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);  // no temporary file left
}

TEST(RenderCli, EachMotionLayerDrawsItsOwnPixels) {
  // scenes/match.json at 640x440 with the table and robots only, then with one motion
  // layer more: trajectories (truth and the three estimates), shadows (the robots'
  // footprints hiding beacons) and ghost rays (the shiny border) each add pixels of their
  // own, and no two of them draw the same.
  const std::string dir = ScratchDir("render-motion");
  std::map<std::string, render::RgbaImage> img;
  for (const std::string layers : {"table,robots", "table,robots,trajectories", "table,robots,shadows", "table,robots,ghosts"}) {
    const std::string out = dir + "/" + layers + ".png";
    const CliResult r = RunBeams({"render", SourcePath("scenes/match.json"), "-o", out, "--size", "640x440", "--turns", "1",
                                  "--layers", layers});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string why;
    ASSERT_TRUE(render::ReadPng(out, &img[layers], &why)) << why;
  }
  const auto differing = [](const render::RgbaImage& a, const render::RgbaImage& b) {
    int n = 0;
    for (size_t k = 0; k + 3 < a.rgba.size(); k += 4)
      n += a.rgba[k] != b.rgba[k] || a.rgba[k + 1] != b.rgba[k + 1] || a.rgba[k + 2] != b.rgba[k + 2];
    return n;
  };
  const render::RgbaImage& base = img["table,robots"];
  for (const char* layer : {"trajectories", "shadows", "ghosts"})
    EXPECT_GT(differing(base, img[std::string("table,robots,") + layer]), 1000) << layer;
  EXPECT_GT(differing(img["table,robots,trajectories"], img["table,robots,shadows"]), 1000);
  EXPECT_GT(differing(img["table,robots,shadows"], img["table,robots,ghosts"]), 1000);
  EXPECT_GT(differing(img["table,robots,trajectories"], img["table,robots,ghosts"]), 1000);
  fs::remove_all(dir);
}

TEST(RenderCli, SameSceneGivesIdenticalBytesTwiceAndSingleThreaded) {
  const std::string dir = ScratchDir("render-det");
  const std::vector<std::string> args = {"render", kScene, "--size", "800x550", "--layers", "+heatmap", "--turns", "5", "-o"};
  auto run = [&](const std::string& name, const std::string& env) {
    std::vector<std::string> a = args;
    a.push_back(dir + "/" + name);
    const CliResult r = RunBeams(a, env);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadText(dir + "/" + name);
  };
  const std::string first = run("a.png", ""), second = run("b.png", ""), single = run("c.png", "LP_NUM_THREADS=1");
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, second);
  EXPECT_EQ(first, single);
}

TEST(RenderCli, BadInputExitsTwoWithoutAFile) {
  const std::string dir = ScratchDir("render-bad");
  const std::string out = dir + "/x.png";
  struct Case {
    std::vector<std::string> extra;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"--layers", "table,heatmpa"}, "heatmpa"},
      {{"--size", "big"}, "--size"},
      {{"--size", "10x10"}, "10x10"},
      {{"--size", "99999x100"}, "WIDTHxHEIGHT"},
      {{"--heatmap-range", "20,5"}, "--heatmap-range: expected MIN_MM,MAX_MM"},
      {{"--heatmap-range", "-1,5"}, "--heatmap-range"},
      {{"--heatmap-range", "5"}, "--heatmap-range"},
      {{"--heatmap-range", "a,b"}, "--heatmap-range"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> a = {"render", kScene, "-o", out};
    a.insert(a.end(), c.extra.begin(), c.extra.end());
    const CliResult r = RunBeams(a);
    EXPECT_EQ(r.exit_code, 2) << c.expect << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.expect;
  }
  const CliResult missing = RunBeams({"render", kScene, "-o", dir + "/no/such/dir/x.png"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  const CliResult folder = RunBeams({"render", kScene, "-o", dir});
  EXPECT_EQ(folder.exit_code, 2) << folder.err;
  const CliResult no_scene = RunBeams({"render", dir + "/none.json", "-o", out});
  EXPECT_EQ(no_scene.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, EverySizeFromTheMinimumRendersOrIsRefused) {
  // these sizes never finished before the dashes were clipped to the view.
  const std::string dir = ScratchDir("render-sizes");
  for (const char* size : {"320x240", "400x300", "500x340", "641x241", "320x2000"}) {
    const std::string out = dir + "/" + size + ".png";
    const CliResult r = RunBeams({"render", SourcePath("scenes/match.json"), "-o", out, "--size", size});
    ASSERT_EQ(r.exit_code, 0) << size << ": " << r.err;
    render::RgbaImage img;
    std::string why;
    ASSERT_TRUE(render::ReadPng(out, &img, &why)) << why;
    EXPECT_EQ(std::to_string(img.width) + "x" + std::to_string(img.height), size);
  }
  const CliResult small = RunBeams({"render", kScene, "-o", dir + "/s.png", "--size", "319x240"});
  EXPECT_EQ(small.exit_code, 2);
  EXPECT_NE(small.err.find("320..8192 x 240..8192"), std::string::npos) << small.err;
  // a thumbnail says what it leaves out.
  const CliResult thumb = RunBeams({"render", kScene, "-o", dir + "/t.png", "--size", "320x240"});
  EXPECT_NE(thumb.err.find("legend, colour bar and insets are left out at 320x240"), std::string::npos) << thumb.err;
}

TEST(RenderCli, OpaqueUnlessTransparentIsAsked) {
  const std::string dir = ScratchDir("render-alpha");
  ASSERT_EQ(RunBeams({"render", kScene, "-o", dir + "/o.png", "--size", "640x440", "--turns", "2"}).exit_code, 0);
  ASSERT_EQ(RunBeams({"render", kScene, "-o", dir + "/t.png", "--size", "640x440", "--turns", "2", "--transparent"}).exit_code, 0);
  render::RgbaImage o, t;
  std::string why;
  ASSERT_TRUE(render::ReadPng(dir + "/o.png", &o, &why)) << why;
  ASSERT_TRUE(render::ReadPng(dir + "/t.png", &t, &why)) << why;
  long opaque = 0, clear = 0;
  for (size_t k = 3; k < o.rgba.size(); k += 4) opaque += o.rgba[k] == 255, clear += t.rgba[k] == 0;
  EXPECT_EQ(opaque, 640L * 440);
  EXPECT_GT(clear, 640L * 440 / 5);  // the page and the hall around the table
  EXPECT_EQ(o.at(5, 5)[3], 255);
  EXPECT_EQ(t.at(5, 5)[3], 0);
}

TEST(RenderCli, HeatmapRangeFromTheCommandLineOrTheScene) {
  const std::string dir = ScratchDir("render-range");
  // the same fixed scale from --heatmap-range and from render.heatmap_range_mm: same pixels.
  std::string text = ReadText(SourcePath("scenes/heatmap.json"));
  const std::string key = "\"render\": {";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), key + "\"heatmap_range_mm\": [0, 40], ");
  std::ofstream(dir + "/fixed.json") << text;
  CopyShippedCalibration(dir);
  const std::vector<std::string> common = {"--size", "800x550", "--turns", "2"};
  auto render = [&](std::vector<std::string> args) {
    args.insert(args.end(), common.begin(), common.end());
    const CliResult r = RunBeams(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadText(args[3]);
  };
  const std::string cli = render({"render", SourcePath("scenes/heatmap.json"), "-o", dir + "/cli.png", "--heatmap-range", "0,40"});
  const std::string scene = render({"render", dir + "/fixed.json", "-o", dir + "/scene.png"});
  const std::string own = render({"render", SourcePath("scenes/heatmap.json"), "-o", dir + "/own.png"});
  EXPECT_EQ(cli, scene);
  EXPECT_NE(cli, own);
  // a bad range in the scene names the file and the field.
  text.replace(text.find("[0, 40]"), 7, "[40, 0]");
  std::ofstream(dir + "/bad.json") << text;
  const CliResult bad = RunBeams({"render", dir + "/bad.json", "-o", dir + "/bad.png"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("render.heatmap_range_mm"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/bad.png"));
}

TEST(RenderCli, AFrameSequenceOverTheLimitIsRefusedBeforeAnyFrame) {
  // a robot turning for 1001 s at 100 frames per second: 100101 frames, over the 100000 that
  // frame_00000 .. frame_99999 can number.
  const std::string dir = ScratchDir("render-frames");
  const std::string scene = dir + "/long.json";
  std::ofstream(scene) << R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062},
      {"x_m": 3.062, "y_m": 1.0}], "robots": [{"x_m": 1.0, "y_m": 0.7, "trajectory":
      {"segments": [{"duration_s": 1001, "yaw_rate_deg_s": 10}]}}]})";
  const CliResult r = RunBeams({"render", scene, "--frames", dir + "/frames", "--fps", "100"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--fps: expected at most 100000 frames, found 100101"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/frames"));
}

TEST(SnapshotCli, CompareExitsZeroOneTwo) {
  const std::string dir = ScratchDir("snapshot-cli");
  ASSERT_EQ(RunBeams({"render", kScene, "-o", dir + "/a.png", "--size", "640x440", "--turns", "2"}).exit_code, 0);
  ASSERT_EQ(RunBeams({"render", kScene, "-o", dir + "/b.png", "--size", "640x440", "--turns", "2", "--seed", "9"}).exit_code, 0);
  const CliResult same = RunBeams({"snapshot", "compare", dir + "/a.png", dir + "/a.png"});
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("same: 0 pixels differ"), std::string::npos) << same.out;
  const CliResult diff = RunBeams({"snapshot", "compare", dir + "/a.png", dir + "/b.png", "--diff", dir + "/d.png"});
  EXPECT_EQ(diff.exit_code, 1) << diff.err;
  EXPECT_NE(diff.out.find("different"), std::string::npos) << diff.out;
  EXPECT_TRUE(fs::exists(dir + "/d.png"));
  std::ofstream(dir + "/bad.png") << "not a png";
  const CliResult bad = RunBeams({"snapshot", "compare", dir + "/a.png", dir + "/bad.png"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.png"), std::string::npos) << bad.err;
  EXPECT_EQ(RunBeams({"snapshot", "compare", dir + "/a.png", dir + "/missing.png"}).exit_code, 2);
  EXPECT_EQ(RunBeams({"snapshot", "diff", dir + "/a.png", dir + "/a.png"}).exit_code, 2);
}

}  // namespace
}  // namespace beams::testing
