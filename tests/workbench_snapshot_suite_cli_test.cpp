// `beams snapshot test`, `beams render --compare` and `beams optimize --render` run as a user
// would (workbench/cmd_snapshot.cpp, workbench/drawing/render_command.cpp): a scenes
// folder of small scenes against a baseline folder — all same, one changed, a missing and
// an obsolete baseline, --update, the HTML report, bad input — and the comparison figure
// written by both commands from the one drawing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "tests/cli_runner.h"
#include "tests/render_test_util.h"
#include "workbench/render/image.h"

namespace beams::testing {
namespace {

namespace fs = std::filesystem;

void Write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// a small snapshot scene: a beacon at x_m and the table and beacons only (quick to draw).
std::string Scene(const std::string& name, double b1_x_m, bool snapshot = true) {
  return R"({"name": ")" + name + R"(", "seed": 3, "table": {"width_m": 3.0, "height_m": 2.0},
  "beacons": [{"name": "B1", "x_m": )" + std::to_string(b1_x_m) + R"(, "y_m": -0.062, "code": 1},
              {"name": "B2", "x_m": -0.062, "y_m": 2.062, "code": 2},
              {"name": "B3", "x_m": 3.062, "y_m": 1.0, "code": 3}],
  "render": {"snapshot": )" + (snapshot ? "true" : "false") + R"(, "layers": ["table", "beacons", "legend", "caption"],
             "width_px": 640, "height_px": 440, "turns": 1}})";
}

struct Suite {
  std::string root, scenes, baseline;
  explicit Suite(const std::string& name) : root(ScratchDir(name)), scenes(root + "/scenes"), baseline(root + "/baseline") {
    fs::create_directories(scenes);
    Write(scenes + "/alpha.json", Scene("alpha", -0.062));
    Write(scenes + "/beta.json", Scene("beta", 0.5));
    Write(scenes + "/not_marked.json", Scene("not_marked", 1.0, false));
  }
  CliResult Test(std::vector<std::string> extra = {}) const {
    std::vector<std::string> args = {"snapshot", "test", scenes, "--baseline", baseline};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunBeams(args);
  }
};

// the line of a scene ("different beta: ...").
std::string LineOf(const std::string& out, const std::string& name) {
  for (const std::string& line : Lines(out)) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex(R"((\w+)\s+(\S+): .*)")) && m[2] == name) return line;
  }
  return "";
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

TEST(SnapshotTest, UpdateBlessesThenSameChangedMissingAndObsoleteFail) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const Suite s("snapshot-suite");
  // a new baseline folder: --update writes every baseline and the renderer versions.
  const CliResult bless = s.Test({"--update"});
  ASSERT_EQ(bless.exit_code, 0) << bless.out << bless.err;
  EXPECT_TRUE(StartsWith(LineOf(bless.out, "alpha"), "missing   alpha")) << bless.out;
  EXPECT_NE(LineOf(bless.out, "alpha").find("baseline written"), std::string::npos) << bless.out;
  EXPECT_TRUE(fs::exists(s.baseline + "/alpha.png"));
  EXPECT_TRUE(fs::exists(s.baseline + "/beta.png"));
  EXPECT_FALSE(fs::exists(s.baseline + "/not_marked.png"));  // not a snapshot scene
  const std::string versions = ReadText(s.baseline + "/VERSIONS.txt");
  for (const char* what : {"mesa ", "llvm ", "freetype ", "vtk ", "libpng "}) EXPECT_NE(versions.find(what), std::string::npos) << versions;
  // the written baseline is the PNG `beams render` writes, byte for byte.
  ASSERT_EQ(RunBeams({"render", s.scenes + "/alpha.json", "-o", s.root + "/alpha.png"}).exit_code, 0);
  EXPECT_EQ(ReadText(s.root + "/alpha.png"), ReadText(s.baseline + "/alpha.png"));

  // all same: exit 0, one line per scene, and --update changes no file.
  const CliResult same = s.Test();
  ASSERT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_TRUE(StartsWith(LineOf(same.out, "alpha"), "same      alpha: 0 pixels differ")) << same.out;
  EXPECT_TRUE(StartsWith(LineOf(same.out, "beta"), "same      beta:")) << same.out;
  EXPECT_EQ(LineOf(same.out, "not_marked"), "");
  const CliResult full = RunBeamsWith({"snapshot", "test", s.scenes, "--baseline", s.baseline}, StdoutTo("/dev/full"));
  EXPECT_EQ(full.exit_code, 1) << full.err;  // lines that cannot be written: not a pass
  const auto stamp = fs::last_write_time(s.baseline + "/alpha.png");
  ASSERT_EQ(s.Test({"--update"}).exit_code, 0);
  EXPECT_EQ(fs::last_write_time(s.baseline + "/alpha.png"), stamp);

  // one changed scene (B1 moved 10 cm): exit 1, its line says different with the metric.
  Write(s.scenes + "/beta.json", Scene("beta", 0.6));
  const CliResult changed = s.Test();
  EXPECT_EQ(changed.exit_code, 1) << changed.out;
  const std::string line = LineOf(changed.out, "beta");
  EXPECT_TRUE(StartsWith(line, "different beta: ")) << changed.out;
  EXPECT_NE(line.find("pixels differ by more than 4/255 in a channel (allowed 0)"), std::string::npos) << line;
  EXPECT_TRUE(StartsWith(LineOf(changed.out, "alpha"), "same")) << changed.out;
  // a looser metric lets it pass: the threshold is the one given.
  EXPECT_EQ(s.Test({"--threshold", "254", "--max-pixels", "100000000"}).exit_code, 0);

  // --update re-blesses it; then all same again.
  ASSERT_EQ(s.Test({"--update"}).exit_code, 0);
  EXPECT_EQ(s.Test().exit_code, 0);

  // a missing baseline: exit 1, named.
  fs::remove(s.baseline + "/alpha.png");
  const CliResult missing = s.Test();
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(StartsWith(LineOf(missing.out, "alpha"), "missing   alpha: no baseline")) << missing.out;
  ASSERT_EQ(s.Test({"--update"}).exit_code, 0);

  // an obsolete baseline (no scene): exit 1, named; --update keeps it (still 1),
  // --update --remove-obsolete deletes it.
  fs::copy_file(s.baseline + "/alpha.png", s.baseline + "/gone.png");
  const CliResult obsolete = s.Test();
  EXPECT_EQ(obsolete.exit_code, 1);
  EXPECT_TRUE(StartsWith(LineOf(obsolete.out, "gone"), "obsolete  gone: baseline")) << obsolete.out;
  EXPECT_NE(LineOf(obsolete.out, "gone").find("--remove-obsolete"), std::string::npos);
  EXPECT_EQ(s.Test({"--update"}).exit_code, 1);
  EXPECT_TRUE(fs::exists(s.baseline + "/gone.png"));
  const CliResult removed = s.Test({"--update", "--remove-obsolete"});
  EXPECT_EQ(removed.exit_code, 0) << removed.out;
  EXPECT_FALSE(fs::exists(s.baseline + "/gone.png"));
  EXPECT_EQ(s.Test().exit_code, 0);
}

TEST(SnapshotTest, ReportHoldsEachSceneImagesStatusAndMetric) {
  const Suite s("snapshot-report");
  ASSERT_EQ(s.Test({"--update"}).exit_code, 0);
  Write(s.scenes + "/beta.json", Scene("beta", 0.6));
  const std::string report = s.root + "/report";
  const CliResult r = s.Test({"--report", report});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find(report + "/index.html"), std::string::npos) << r.out;
  const std::string html = ReadText(report + "/index.html");
  ASSERT_FALSE(html.empty());
  for (const std::string name : {"alpha", "beta"})
    for (const std::string kind : {".expected.png", ".actual.png", ".diff.png"}) {
      const std::string file = name + kind;
      EXPECT_NE(html.find("src=\"" + file + "\""), std::string::npos) << file;
      render::RgbaImage img;
      std::string why;
      EXPECT_TRUE(render::ReadPng(report + "/" + file, &img, &why)) << why;  // next to the page
    }
  EXPECT_NE(html.find("beta: <span class=\"different\">different</span>"), std::string::npos);
  EXPECT_NE(html.find("alpha: <span class=\"same\">same</span>"), std::string::npos);
  EXPECT_NE(html.find("pixels differ by more than 4/255"), std::string::npos);
  // the report copies its images: the page refers to nothing outside its folder.
  const std::regex ref(R"re((src|href)="([^"]*)")re");
  int refs = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it, ++refs)
    EXPECT_EQ((*it)[2].str().find('/'), std::string::npos) << (*it)[2];
  EXPECT_EQ(refs, 12);  // 2 scenes x 3 images, each shown and linked
  // the different scene comes first.
  EXPECT_LT(html.find("id=\"beta\""), html.find("id=\"alpha\""));
}

TEST(SnapshotTest, BadInputExitsTwoWithAMessage) {
  const Suite s("snapshot-bad");
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"snapshot", "test", s.root + "/no-such-dir", "--baseline", s.baseline}, "no-such-dir"},
      {{"snapshot", "test", s.scenes, "--baseline", s.root + "/none"}, "--baseline: expected a folder"},
      {{"snapshot", "test", s.scenes, "--baseline", s.scenes + "/alpha.json"}, "found a file"},
      {{"snapshot", "test", s.scenes, "--baseline", s.baseline, "--remove-obsolete"}, "only with --update"},
      {{"snapshot", "test", s.scenes, "--baseline", s.baseline, "--threshold", "300"}, "channel threshold"},
      {{"snapshot", "test", s.scenes}, "--baseline"},
      {{"snapshot", "test", s.scenes, "--baseline", s.scenes, "--report", s.scenes}, "other than the baselines'"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunBeams(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.expect << ": " << r.out << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  }
  // a folder without snapshot scenes, and a broken scene file (named with its problem).
  const std::string empty = s.root + "/empty";
  fs::create_directories(empty);
  const CliResult none = RunBeams({"snapshot", "test", empty, "--baseline", s.baseline, "--update"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("expected scenes with \"render\": {\"snapshot\": true}, found none"), std::string::npos) << none.err;
  Write(s.scenes + "/broken.json", "{\"beacons\": 3}");
  const CliResult broken = s.Test({"--update"});
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_NE(broken.err.find("broken.json"), std::string::npos) << broken.err;
  EXPECT_FALSE(fs::exists(s.baseline));  // nothing written
}

TEST(CompareCli, WritesTheFigureAndRefusesWhatItCannotCompare) {
  const std::string dir = ScratchDir("compare-cli");
  const std::string out = dir + "/cmp.png";
  const CliResult r = RunBeams({"render", SourcePath("scenes/eurobot.json"), "--compare", SourcePath("scenes/optimized.json"),
                                "-o", out, "--size", "800x550", "--heatmap-range", "0,20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(out), std::string::npos);
  EXPECT_NE(r.out.find("one scale 0-20 mm"), std::string::npos) << r.out;
  render::RgbaImage img;
  std::string why;
  ASSERT_TRUE(render::ReadPng(out, &img, &why)) << why;
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 550);
  const std::string bad = dir + "/bad.png";
  // an 8 m x 5 m hall against the 3 m x 2 m table: no cell-by-cell difference.
  const CliResult grid = RunBeams({"render", SourcePath("scenes/eurobot.json"), "--compare",
                                   SourcePath("scenes/range_limit.json"), "-o", bad});
  EXPECT_EQ(grid.exit_code, 2);
  EXPECT_NE(grid.err.find("--compare: "), std::string::npos) << grid.err;
  EXPECT_NE(grid.err.find("expected the same map grid"), std::string::npos) << grid.err;
  const CliResult frames = RunBeams({"render", SourcePath("scenes/eurobot.json"), "--compare",
                                     SourcePath("scenes/optimized.json"), "--frames", dir + "/f"});
  EXPECT_EQ(frames.exit_code, 2);
  EXPECT_NE(frames.err.find("--frames"), std::string::npos) << frames.err;
  const CliResult missing = RunBeams({"render", SourcePath("scenes/eurobot.json"), "--compare", dir + "/nope.json", "-o", bad});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(bad));
}

TEST(CompareCli, OptimizeRendersTheSameFigureAsRenderCompare) {
  const std::string dir = ScratchDir("optimize-render");
  const std::string best = dir + "/best.json", figure = dir + "/cmp.png";
  const CliResult no_o = RunBeams({"optimize", SourcePath("scenes/eurobot.json"), "--render", figure});
  EXPECT_EQ(no_o.exit_code, 2);
  EXPECT_NE(no_o.err.find("--render: expected -o"), std::string::npos) << no_o.err;
  const CliResult r = RunBeams({"optimize", SourcePath("scenes/eurobot.json"), "-o", best, "--render", figure, "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.front(), '{');  // stdout stays the JSON report
  EXPECT_NE(r.err.find("wrote " + figure), std::string::npos) << r.err;
  const std::string again = dir + "/again.png";
  ASSERT_EQ(RunBeams({"render", SourcePath("scenes/eurobot.json"), "--compare", best, "-o", again}).exit_code, 0);
  EXPECT_EQ(ReadText(figure), ReadText(again));
}

}  // namespace
}  // namespace beams::testing
