// Honest exit codes in every command (workbench/cli_common.h WriteStdout, FlushStdout,
// AtomicFile): output that cannot be written — stdout on a full disk (/dev/full), an output
// file that fails — is exit code 1 with a message, never 0 with a truncated result.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::CliResult;
using testing::RunBeams;
using testing::RunBeamsWith;
using testing::StdoutTo;
using testing::ScratchDir;
using testing::SourcePath;

const std::string kScene = SourcePath("scenes/eurobot.json");

CliResult ToFullDisk(const std::vector<std::string>& args) {
  return RunBeamsWith(args, StdoutTo("/dev/full", "DISPLAY= WAYLAND_DISPLAY="));
}

void ExpectStdoutFailure(const CliResult& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 1) << what << ": " << r.err;
  EXPECT_NE(r.err.find("standard output: write failed (No space left on device)"), std::string::npos) << what << ": " << r.err;
}

TEST(ExitCodes, EveryCommandFailsWhenStdoutIsFull) {
  const std::string dir = ScratchDir("exit-codes");
  // a capture for decode, and a PNG pair for snapshot compare.
  ASSERT_EQ(RunBeams({"simulate", kScene, "--turns", "3", "--edges", dir + "/edges.csv"}).exit_code, 0);
  const std::vector<std::vector<std::string>> commands = {
      {"simulate", kScene, "--turns", "1000"},
      {"simulate", kScene, "--turns", "50", "--summary"},
      {"simulate", kScene, "--turns", "20", "--format", "json"},
      {"locate", kScene, "--turns", "5"},
      {"map", kScene, "--grid-mm", "50"},
      {"map", kScene, "--grid-mm", "50", "--format", "csv"},
      {"track", SourcePath("scenes/match.json"), "--duration", "1"},
      {"decode", dir + "/edges.csv", "--scene", kScene},
      {"study", "accuracy", "--windows", "2", "--turns", "10", "--code", "C5"},
      {"study", "table2", "--windows", "2", "--turns", "10"},
      {"codes", "check", "C5", "C4"},
      {"codes", "design", "--beacons", "3"},
      {"triangulate", "--beacon", "0,0", "--beacon", "3,0", "--beacon", "0,2", "--bearing", "200", "--bearing", "330",
       "--bearing", "100"},
      {"optimize", kScene, "--format", "json"},
      {"--help"},
      {"simulate", "--help"},
  };
  for (const std::vector<std::string>& args : commands) {
    std::string what;
    for (const std::string& a : args) what += a + " ";
    ExpectStdoutFailure(ToFullDisk(args), what);
  }
  std::filesystem::remove_all(dir);
}

TEST(ExitCodes, AFailedOutputFileIsExitOne) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"map", kScene, "--grid-mm", "50", "-o", "/dev/full"},
        std::vector<std::string>{"simulate", kScene, "--turns", "3", "--edges", "/dev/full"},
        std::vector<std::string>{"optimize", kScene, "-o", "/dev/full"}}) {
    const CliResult r = RunBeams(args);
    EXPECT_EQ(r.exit_code, 1) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("/dev/full: write failed"), std::string::npos) << args[0] << ": " << r.err;
  }
}

TEST(ExitCodes, StdoutThatWorksIsExitZero) {
  const CliResult r = RunBeamsWith({"simulate", kScene, "--turns", "10"}, StdoutTo("/dev/null"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace
}  // namespace beams
