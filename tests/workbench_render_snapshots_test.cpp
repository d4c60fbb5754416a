// The project's snapshot suite (docs/rendering.md "Snapshots"): the very command users run,
// `beams snapshot test scenes --baseline snapshots --report <build>/snapshot-report`
// (DISPLAY unset): every scene whose "render" section says "snapshot": true is rendered and
// compared with snapshots/<scene>.png by the metric of workbench/render/snapshot.h; a
// difference, a missing or an obsolete baseline fails, and the report (index.html with the
// baseline, actual and difference images) says where. `make snapshots-update` re-blesses
// with the same command and --update.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/scene.h"
#include "tests/cli_runner.h"
#include "tests/render_test_util.h"

namespace beams::render {
namespace {

namespace fs = std::filesystem;
using beams::testing::RunBeams;
using beams::testing::SourcePath;

// names of the scenes marked for snapshots, read here from the scene files themselves.
std::vector<std::string> SnapshotScenes() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(SourcePath("scenes"))) {
    if (e.path().extension() != ".json") continue;
    const SceneLoadResult r = LoadScene(e.path().string());
    if (r.ok && r.scene.render.snapshot) out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SnapshotSuite, EverySnapshotSceneMatchesItsBaseline) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const std::string report = std::string(BEAMS_BINARY_DIR) + "/snapshot-report";
  const auto run = RunBeams({"snapshot", "test", SourcePath("scenes"), "--baseline", SourcePath("snapshots"), "--report", report});
  std::printf("%s", run.out.c_str());
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err << "report: " << report
                              << "/index.html; if the change is intended: make snapshots-update";
  const std::vector<std::string> scenes = SnapshotScenes();
  EXPECT_GE(scenes.size(), 6u);
  for (const std::string& name : scenes)
    EXPECT_NE(run.out.find("same      " + name + ": "), std::string::npos) << name << "\n" << run.out;
}

TEST(SnapshotSuite, VersionsAreRecorded) {
  const std::string text = beams::testing::ReadText(SourcePath("snapshots/VERSIONS.txt"));
  for (const char* what : {"mesa", "llvm", "freetype"}) EXPECT_NE(text.find(what), std::string::npos) << what;
}

}  // namespace
}  // namespace beams::render
