// workbench/progress.h as a user meets it: nothing for a short run, a plain line every few
// seconds when stderr is a file, a bar with the time left on a terminal, nothing with --quiet.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::CliResult;
using testing::Quote;
using testing::ReadText;
using testing::RunBeams;
using testing::ScratchDir;
using testing::SourcePath;

const std::string kScene = SourcePath("scenes/eurobot.json");
// a run of about a second, with the first progress at once instead of after 2 s.
const std::vector<std::string> kLongRun = {"simulate", kScene, "--turns", "200000", "--summary"};
constexpr const char* kNoDelay = "BEAMS_PROGRESS_DELAY_S=0";

TEST(Progress, AShortRunIsSilent) {
  const CliResult r = RunBeams({"simulate", kScene, "--turns", "1000", "--summary"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "");
}

TEST(Progress, PlainLinesWhenStderrIsAFile) {
  const CliResult r = RunBeams(kLongRun, kNoDelay);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(beams simulate: (\d+) of 200000 turns \((\d+) %\), about \d+ (s|min) left)")))
      << r.err;
  // the percentage is the count's.
  EXPECT_EQ(std::stoll(m[2]), 100 * std::stoll(m[1]) / 200000);
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no carriage returns in a log";
}

TEST(Progress, QuietSilencesIt) {
  for (const std::string where : {"before", "after"}) {
    std::vector<std::string> args = kLongRun;
    if (where == "after") args.push_back("--quiet");
    else args.insert(args.begin(), "--quiet");
    const CliResult r = RunBeams(args, kNoDelay);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "") << "--quiet " << where << " the command";
  }
}

TEST(Progress, ABarWithTheTimeLeftOnATerminal) {
  // script(1) gives the command a terminal; its output is the terminal's.
  const std::string dir = ScratchDir("progress-tty");
  std::string cmd = std::string(kNoDelay) + " " + Quote(BEAMS_EXE);
  for (const std::string& a : kLongRun) cmd += " " + Quote(a);
  cmd += " > /dev/null";
  const int status = std::system(("script -qec " + Quote(cmd) + " " + Quote(dir + "/tty") + " > /dev/null").c_str());
  if (status != 0 && !std::filesystem::exists(dir + "/tty")) GTEST_SKIP() << "script(1) is not available";
  const std::string tty = ReadText(dir + "/tty");
  EXPECT_TRUE(std::regex_search(tty, std::regex(R"(\rbeams simulate \[#*\.*\] +\d+ %  \d+/200000 turns  \d+:\d\d left)")))
      << tty;
  // the bar is cleared at the end: the last thing on the terminal is an erased line.
  EXPECT_NE(tty.rfind("\r\033[K"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace beams
