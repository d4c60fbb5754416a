// Ctrl-C during a long command: no partial output file, a message saying what was done,
// the partial summary on stdout, exit code 130 (README.md "Exit codes").
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "tests/cli_runner.h"

namespace beams {
namespace {

using testing::CliResult;
using testing::Lines;
using testing::Quote;
using testing::ReadText;
using testing::InterruptAfter;
using testing::RunBeamsWith;
using testing::ScratchDir;
using testing::SourcePath;

// the count in "beams: interrupted; ...; 1234 of 5000 turns done".
long long Done(const std::string& err, const std::string& unit) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex("interrupted; no partial output file was left; (\\d+) of \\d+ " + unit + " done")))
    return -1;
  return std::stoll(m[1]);
}

TEST(Interrupt, StudyCurvesStoppedBeforeItsCsvWritesNothing) {
  const std::string dir = ScratchDir("interrupt");
  const std::string out = dir + "/curves";
  std::filesystem::create_directories(out);
  // a study of several minutes, interrupted after 1.5 s.
  const std::string cmd = "sh -c " + Quote(std::string(BEAMS_EXE) + " study curves --code C5c --from 1 --to 8 --step 0.0005 --turns 5000 -o " +
                                           Quote(out) + " > /dev/null 2> " + Quote(dir + "/err") +
                                           " & pid=$!; sleep 1.5; kill -INT $pid; wait $pid; echo $? > " +
                                           Quote(dir + "/rc"));
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(ReadText(dir + "/rc"), "130\n");
  const std::string err = ReadText(dir + "/err");
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_NE(err.find("windows done"), std::string::npos) << err;
  EXPECT_TRUE(std::filesystem::is_empty(out)) << "files left in " << out;
  std::filesystem::remove_all(dir);
}

TEST(Interrupt, SimulateWithItsCaptureOpenLeavesNoFileNorTemp) {
  // `simulate --edges` opens its capture (a temporary file) before the first turn; the
  // interrupt comes only once that temporary file is seen in the folder.
  const std::string dir = ScratchDir("interrupt-edges");
  const std::string edges = dir + "/edges.csv";
  const std::string cmd = "sh -c " +
      Quote(std::string(BEAMS_EXE) + " simulate " + Quote(SourcePath("scenes/eurobot.json")) +
            " --turns 100000000 --format csv --edges " + Quote(edges) + " > " + Quote(dir + "/out") + " 2> " +
            Quote(dir + "/err") + " & pid=$!; i=0; while [ $i -lt 400 ]; do if ls " + Quote(dir) +
            " | grep -q 'edges.csv.tmp-'; then echo seen > " + Quote(dir + "/seen") +
            "; break; fi; sleep 0.05; i=$((i+1)); done; sleep 0.5; kill -INT $pid; wait $pid; echo $? > " + Quote(dir + "/rc"));
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_EQ(ReadText(dir + "/seen"), "seen\n") << "the temporary capture never appeared";
  EXPECT_EQ(ReadText(dir + "/rc"), "130\n");
  const std::string err = ReadText(dir + "/err");
  const long long turns = Done(err, "turns");
  ASSERT_GT(turns, 0) << err;
  // the partial result: a header and one line per robot-beacon pair per turn done.
  EXPECT_EQ(static_cast<long long>(Lines(ReadText(dir + "/out")).size()), 1 + 3 * turns);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "out" || name == "err" || name == "rc" || name == "seen") << "left behind: " << name;
  }
  std::filesystem::remove_all(dir);
}

TEST(Interrupt, SimulateSummaryCoversTheTurnsDone) {
  const CliResult r = RunBeamsWith({"simulate", SourcePath("scenes/eurobot.json"), "--turns", "100000000", "--summary"},
                                   InterruptAfter(1.5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const long long turns = Done(r.err, "turns");
  ASSERT_GT(turns, 0) << r.err;
  // one line per beacon; each beacon is looked at once per turn: its counts add up to the turns.
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  for (size_t k = 1; k < lines.size(); ++k) {
    std::istringstream row(lines[k]);
    std::string robot, beacon;
    long long detections, rejections, misses, wrong;
    row >> robot >> beacon >> detections >> rejections >> misses >> wrong;
    EXPECT_EQ(detections + rejections + misses + wrong, turns) << lines[k];
  }
}

TEST(Interrupt, LocatePrintsTheTurnsDone) {
  const CliResult r =
      RunBeamsWith({"locate", SourcePath("scenes/eurobot.json"), "--turns", "100000000", "--format", "csv"}, InterruptAfter(1.5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const long long turns = Done(r.err, "turns");
  ASSERT_GT(turns, 0) << r.err;
  EXPECT_EQ(static_cast<long long>(Lines(r.out).size()), turns + 1) << "a header and one line per turn";
}

TEST(Interrupt, OptimizeReportsTheBestSoFarAndWritesNoFile) {
  const std::string dir = ScratchDir("interrupt-optimize");
  const CliResult r = RunBeamsWith({"optimize", SourcePath("scenes/five_beacons.json"), "-o", dir + "/best.json"},
                                   InterruptAfter(1.5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.out.find("optimum"), std::string::npos) << r.out;
  // a slow build may be interrupted before any placement met the constraints: said so.
  const bool best = r.err.find("best placement found so far, " + dir + "/best.json was not written") != std::string::npos;
  const bool none = r.err.find("no placement met the constraints yet (the optimum above breaks them), " + dir +
                               "/best.json was not written") != std::string::npos;
  EXPECT_TRUE(best != none) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "files left in " << dir;
  std::filesystem::remove_all(dir);
}

TEST(Interrupt, CodesDesignPrintsThePartialFront) {
  const CliResult r = RunBeamsWith({"codes", "design", "--beacons", "5", "--max-length", "24"}, InterruptAfter(1.5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.out.find("Pareto front for 5 beacons"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the front above is partial"), std::string::npos) << r.out;
  EXPECT_GT(Done(r.err, "code pairs"), 0) << r.err;
}

TEST(Interrupt, StudyAccuracyPrintsTheCodesFinished) {
  const CliResult r = RunBeamsWith({"study", "accuracy", "--windows", "100", "--turns", "200000", "--threads", "1"},
                                   InterruptAfter(1.5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.out.find("accuracy over the working range"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("codes finished"), std::string::npos) << r.err;
}

TEST(Interrupt, TrackSummaryCoversTheTurnsRun) {
  const CliResult r = RunBeamsWith({"track", SourcePath("scenes/match.json"), "--summary", "--duration", "3000"},
                                   InterruptAfter(1.5));
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_GT(Done(r.err, "robot-turns"), 0) << r.err;
  EXPECT_NE(r.out.find("rms_mm"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace beams
