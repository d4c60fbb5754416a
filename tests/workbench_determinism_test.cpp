// Determinism (docs/design.md): the same scene and seed give byte-identical outputs, run twice
// and with 1 or 2 threads, for simulate, study table2, map, track and render.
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

// FNV-1a, 64 bits.
uint64_t Fnv1a(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

// the numbers of a seeded run are pinned, whatever the optimisation: the hash of the JSON
// output (full precision) of 300 turns. A change that means to change the results (a new
// random draw, another noise model) updates the constant on purpose: print the new hash with
// `beams simulate scenes/eurobot.json --turns 300 --seed 1 --format json | python3 -c
// "import sys; h=0xcbf29ce484222325
// for c in sys.stdin.buffer.read(): h=((h^c)*0x100000001b3)%2**64
// print(hex(h))"` and say why in the commit. History: 0x984d9cd4fce809c0 until the physical
// range limit, the default clock drifts of scenes/eurobot.json and the sweep's horizon fix
// (docs/model.md "A physical range limit"); 0x52ed19db9a1c96a1 until the scene named its
// calibration (docs/positioning.md "Calibration"): the output gained phi_c_deg and error_deg
// became the error of the corrected bearing, every other field unchanged.
TEST(Determinism, SimulatePinnedHash) {
  const auto r = RunBeams({"simulate", kScene, "--turns", "300", "--seed", "1", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Fnv1a(r.out), 0x3fd5360a836a3604ull) << "the output of a seeded run changed (see the comment above)";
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

// the map's rows and the placement search's candidates are spread over threads: 1, 2 and 3
// threads give the same bytes (3 is more threads than this machine's cores, uneven shares).
TEST(Determinism, MapOneTwoThreeThreads) {
  auto with = [&](const char* threads) {
    return RunBeams({"map", kScene, "--grid-mm", "20", "--format", "json", "--threads", threads});
  };
  const auto one = with("1"), two = with("2"), three = with("3");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_GT(one.out.size(), 1000u);
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.out, three.out);
}

// the robots of a match are tracked on threads, one robot each: the same bytes on 1, 2 and 3.
TEST(Determinism, TrackOneTwoThreeThreads) {
  auto with = [&](const char* threads) {
    return RunBeams({"-q", "track", SourcePath("scenes/match.json"), "--duration", "10", "--format", "json",
                     "--threads", threads});
  };
  const auto one = with("1"), two = with("2"), three = with("3");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_GT(one.out.size(), 1000u);
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.out, three.out);
}

TEST(Determinism, OptimizeOneTwoThreeThreads) {
  auto with = [&](const char* threads) {
    return RunBeams({"-q", "optimize", kScene, "--format", "json", "--threads", threads});
  };
  const auto one = with("1"), two = with("2"), three = with("3");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  // the run time is the only field that may differ.
  auto without_time = [](std::string text) {
    const size_t at = text.find("\"seconds\":");
    if (at != std::string::npos) text.erase(at, text.find_first_of(",}", at) - at);
    return text;
  };
  EXPECT_NE(one.out.find("\"evaluations\""), std::string::npos) << one.out;
  EXPECT_EQ(without_time(one.out), without_time(two.out));
  EXPECT_EQ(without_time(one.out), without_time(three.out));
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
