// Determinism (docs/design.md): the same scene and seed give byte-identical outputs, run twice
// and with 1 or 2 threads, for simulate, study table2, map and render.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::ReadText;
using testing::RunBeams;
using testing::ScratchDir;
using testing::SourcePath;

const std::string kScene = SourcePath("scenes/eurobot.json");

TEST(Determinism, SimulateTwice) {
  const auto a = RunBeams({"simulate", kScene, "--turns", "300", "--format", "json"});
  const auto b = RunBeams({"simulate", kScene, "--turns", "300", "--format", "json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_FALSE(a.out.empty());
  EXPECT_EQ(a.out, b.out);
}

TEST(Determinism, StudyTable2OneAndTwoThreads) {
  const std::vector<std::string> args = {"study", "table2", "--windows", "6", "--turns", "200", "--format", "json"};
  auto with = [&](const char* threads) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--threads", threads});
    return RunBeams(a);
  };
  const auto one = with("1"), two = with("2"), again = with("2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_FALSE(one.out.empty());
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(two.out, again.out);
}

TEST(Determinism, MapTwice) {
  const auto a = RunBeams({"map", kScene, "--grid-mm", "50", "--format", "json"});
  const auto b = RunBeams({"map", kScene, "--grid-mm", "50", "--format", "json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_FALSE(a.out.empty());
  EXPECT_EQ(a.out, b.out);
}

TEST(Determinism, RenderTwiceAndOnOneLlvmpipeThread) {
  const std::string dir = ScratchDir("determinism");
  const std::vector<std::string> args = {"render", kScene, "--size", "640x427", "-o"};
  auto render = [&](const std::string& name, const std::string& env) {
    std::vector<std::string> a = args;
    a.push_back(dir + "/" + name);
    const auto r = RunBeams(a, "-u DISPLAY " + env);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ReadText(dir + "/" + name);
  };
  const std::string first = render("a.png", "");
  EXPECT_GT(first.size(), 1000u);
  EXPECT_EQ(first, render("b.png", ""));
  EXPECT_EQ(first, render("c.png", "LP_NUM_THREADS=1"));
  EXPECT_EQ(first, render("d.png", "LP_NUM_THREADS=2"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace beams
