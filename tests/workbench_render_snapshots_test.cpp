// The snapshot suite (docs/design.md "Snapshots"): every scene whose "render"
// section says "snapshot": true is rendered by the built `beams render` (DISPLAY unset) and
// compared with snapshots/<scene>.png by the metric of workbench/render/snapshot.h. On a
// failure the actual image, a diff image and an HTML report are written to
// <build>/snapshot-report/. An orphan snapshot or a snapshot scene without a snapshot
// fails. `make snapshots-update` re-blesses.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "engine/scene.h"
#include "tests/cli_runner.h"
#include "tests/render_test_util.h"
#include "workbench/render/image.h"
#include "workbench/render/snapshot.h"

namespace beams::render {
namespace {

namespace fs = std::filesystem;
using beams::testing::RunBeams;
using beams::testing::SourcePath;

std::vector<std::string> Sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// names of the scenes marked for snapshots.
std::vector<std::string> SnapshotScenes() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(SourcePath("scenes"))) {
    if (e.path().extension() != ".json") continue;
    const SceneLoadResult r = LoadScene(e.path().string());
    if (r.ok && r.scene.render.snapshot) out.push_back(e.path().stem().string());
  }
  return Sorted(out);
}

std::vector<std::string> SnapshotFiles() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(SourcePath("snapshots")))
    if (e.path().extension() == ".png") out.push_back(e.path().stem().string());
  return Sorted(out);
}

std::string ReportDir() {
  const std::string dir = std::string(BEAMS_BINARY_DIR) + "/snapshot-report";
  fs::create_directories(dir);
  return dir;
}

void WriteReport(const std::string& name, const std::string& expected, const std::string& actual,
                 const std::string& diff, const std::string& metric) {
  std::ofstream html(ReportDir() + "/" + name + ".html");
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>snapshot " << name << "</title></head><body>\n"
       << "<h1>snapshot " << name << ": different</h1>\n<p>" << metric << "</p>\n"
       << "<p>re-bless with <code>make snapshots-update</code> if the change is intended.</p>\n"
       << "<table><tr><th>expected (" << expected << ")</th><th>actual</th><th>diff</th></tr><tr>"
       << "<td><img src=\"file://" << expected << "\" width=\"500\"></td>"
       << "<td><img src=\"" << fs::path(actual).filename().string() << "\" width=\"500\"></td>"
       << "<td><img src=\"" << fs::path(diff).filename().string() << "\" width=\"500\"></td></tr></table>\n"
       << "</body></html>\n";
}

class Snapshot : public ::testing::TestWithParam<std::string> {};

TEST_P(Snapshot, MatchesTheBlessedImage) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const std::string name = GetParam();
  const std::string expected = SourcePath("snapshots/" + name + ".png");
  const std::string actual = ReportDir() + "/" + name + ".actual.png";
  const auto run = RunBeams({"render", SourcePath("scenes/" + name + ".json"), "-o", actual});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_TRUE(fs::exists(expected)) << "snapshot scene " << name << " has no snapshot " << expected
                                    << ": run make snapshots-update";
  RgbaImage a, b;
  std::string why;
  ASSERT_TRUE(ReadPng(expected, &a, &why)) << why;
  ASSERT_TRUE(ReadPng(actual, &b, &why)) << why;
  const CompareOptions options;
  const CompareResult r = CompareImages(a, b, options);
  const std::string metric = r.Describe(options);
  RecordProperty("metric", metric);
  if (!r.same) {
    const std::string diff = ReportDir() + "/" + name + ".diff.png";
    ASSERT_TRUE(WritePng(diff, DiffImage(a, b, options), &why)) << why;
    WriteReport(name, expected, actual, diff, metric);
    ADD_FAILURE() << name << ": " << metric << "\n  actual " << actual << "\n  diff " << diff << "\n  report "
                  << ReportDir() + "/" + name + ".html";
  } else {
    std::printf("snapshot %s: %s\n", name.c_str(), metric.c_str());
    fs::remove(actual);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Snapshot, ::testing::ValuesIn(SnapshotScenes()),
                         [](const ::testing::TestParamInfo<std::string>& param) { return param.param; });

TEST(SnapshotSuite, NoOrphanSnapshot) {
  const std::vector<std::string> scenes = SnapshotScenes();
  for (const std::string& png : SnapshotFiles())
    EXPECT_TRUE(std::binary_search(scenes.begin(), scenes.end(), png))
        << "snapshots/" << png << ".png has no scene with \"render\": {\"snapshot\": true}";
}

TEST(SnapshotSuite, EverySnapshotSceneHasASnapshot) {
  const std::vector<std::string> files = SnapshotFiles();
  const std::vector<std::string> scenes = SnapshotScenes();
  EXPECT_GE(scenes.size(), 6u);
  for (const std::string& s : scenes)
    EXPECT_TRUE(std::binary_search(files.begin(), files.end(), s)) << "scene " << s << " has no snapshots/" << s << ".png";
}

TEST(SnapshotSuite, VersionsAreRecorded) {
  const std::string text = beams::testing::ReadText(SourcePath("snapshots/VERSIONS.txt"));
  for (const char* what : {"mesa", "llvm", "freetype"}) EXPECT_NE(text.find(what), std::string::npos) << what;
}

}  // namespace
}  // namespace beams::render
