// The command-line contract of README.md "Exit codes", as one table: every command of the
// built `beams` with a case for exit 0 (success), 1 (a failed write: stdout or the output
// file on a full disk, a rename that fails after the temporary file exists), 2 (bad input:
// one message naming the file or option, the field, what was expected and what was found;
// no output file) and 130 (Ctrl-C while the command works, with its output file open where
// the command opens one early: no file and no temporary file left; what it has done so far
// printed where it prints a partial result). A streaming command is fed without end by a
// generator on its standard input, so the Ctrl-C always finds it at work.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli_runner.h"

namespace beams::testing {
namespace {

namespace fs = std::filesystem;

enum class How {
  kPlain,        // run to the end
  kStdoutFull,   // stdout is /dev/full
  kInterrupt,    // SIGINT after 1.5 s
  kRenameFails,  // a folder appears at the output path once the temporary file exists
};

struct Case {
  std::string command;             // names the case
  How how = How::kPlain;
  std::vector<std::string> args;   // "@" is replaced by the case's scratch folder
  int exit_code = 0;
  std::vector<std::string> err;    // every one must be in stderr ("@" replaced too)
  std::string out = "";            // must be in stdout
  std::string output = "";         // the output file: exists after exit 0, else must not
  std::string feed = "";           // a shell command whose output is the command's stdin ("@" replaced)
};

const std::string kScene = SourcePath("scenes/eurobot.json");
// a capture without end: C1 (1 0 111111111 0, 19.25-tick bits) for three code periods once
// a turn, for ever.
const std::string kEndlessCapture =
    "awk 'BEGIN { print \"tick,level\"; for (k = 0; ; k++) for (i = 0; i < 3; i++) { o = k * 62400 + i * 231; "
    "printf \"%d,1\\n%d,0\\n%d,1\\n%d,0\\n\", o, o + 19, o + 39, o + 212 } }'";
// bearing sets without end, the hand case of the plain triangulate rows.
const std::string kEndlessBearings = "echo bearing1_deg,bearing2_deg,bearing3_deg; yes 200,330,100";
const std::string kMatch = SourcePath("scenes/match.json");

std::string Expand(std::string s, const std::string& dir) {
  for (size_t at = s.find('@'); at != std::string::npos; at = s.find('@', at + dir.size())) s.replace(at, 1, dir);
  return s;
}

// files the command left in `dir` besides the inputs the table prepared.
std::vector<std::string> LeftBehind(const std::string& dir) {
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("in.", 0) != 0) left.push_back(name);
  }
  return left;
}

// `beams ARGS` whose output file `target` is replaced by a non-empty folder as soon as its
// temporary file ("<target>.tmp-<pid>") appears, so that the final rename fails.
CliResult RunWithRenameFailure(const std::vector<std::string>& args, const std::string& target) {
  const std::string dir = fs::path(target).parent_path().string();
  std::string cmd = Quote(BEAMS_EXE);
  for (const std::string& a : args) cmd += " " + Quote(a);
  cmd += " < /dev/null > " + Quote(dir + "/in.out") + " 2> " + Quote(dir + "/in.err") + " & pid=$!; i=0; ";
  cmd += "while [ $i -lt 400 ]; do if ls " + Quote(dir) + " | grep -q " + Quote(fs::path(target).filename().string() + ".tmp-") +
         "; then mkdir " + Quote(target) + " && touch " + Quote(target + "/in.keep") + "; break; fi; sleep 0.02; i=$((i+1)); done; ";
  cmd += "wait $pid; echo $? > " + Quote(dir + "/in.rc");
  std::system(("sh -c " + Quote(cmd)).c_str());
  CliResult r;
  r.exit_code = std::atoi(ReadText(dir + "/in.rc").c_str());
  r.out = ReadText(dir + "/in.out");
  r.err = ReadText(dir + "/in.err");
  for (const char* f : {"/in.out", "/in.err", "/in.rc"}) fs::remove(dir + f);
  return r;
}

// a scene whose first beacon's x_m is a string.
constexpr const char* kBadScene = R"({"beacons": [{"x_m": "zero", "y_m": 0}, {"x_m": 1, "y_m": 0}, {"x_m": 0, "y_m": 1}],
  "robots": [{"x_m": 1, "y_m": 1}]})";
const std::vector<std::string> kBadSceneMessage = {"@/in.bad.json: beacons[0].x_m: expected a number in [-1e+06, 1e+06], ",
                                                   "found the string \"zero\""};

const std::vector<Case>& Table() {
  static const std::vector<Case> table = {
      // simulate
      {"simulate", How::kPlain, {"simulate", kScene, "--turns", "3", "--edges", "@/edges.csv"}, 0, {"wrote @/edges.csv"}, "turn", "@/edges.csv"},
      {"simulate", How::kStdoutFull, {"simulate", kScene, "--turns", "1000"}, 1, {"standard output: write failed (No space left on device)"}},
      {"simulate", How::kPlain, {"simulate", kScene, "--turns", "3", "--edges", "/dev/full"}, 1, {"/dev/full: write failed"}},
      {"simulate", How::kRenameFails, {"simulate", kScene, "--turns", "60000", "--summary", "--edges", "@/edges.csv"}, 1,
       {"@/edges.csv: cannot rename the finished file into place"}},
      {"simulate", How::kPlain, {"simulate", "@/in.bad.json"}, 2, kBadSceneMessage},
      {"simulate", How::kPlain, {"simulate", kScene, "--edges", "@/no/such/edges.csv"}, 2, {"@/no/such/edges.csv: the folder @/no/such does not exist"}},
      {"simulate", How::kInterrupt, {"simulate", kScene, "--turns", "100000000", "--summary", "--edges", "@/edges.csv"}, 130,
       {"interrupted; no partial output file was left", "turns done"}, "beacon", "@/edges.csv"},
      // decode
      {"decode", How::kPlain, {"decode", "@/in.edges.csv", "--scene", kScene}, 0, {}},
      {"decode", How::kStdoutFull, {"decode", "@/in.edges.csv", "--scene", kScene}, 1, {"standard output: write failed"}},
      {"decode", How::kPlain, {"decode", "@/in.bad.csv", "--scene", kScene}, 2,
       {"@/in.bad.csv:3: expected a level 0 or 1, found \"7\""}},
      {"decode", How::kInterrupt, {"decode", "-", "--scene", kScene, "--format", "csv"}, 130,
       {"interrupted; no partial output file was left", "windows decoded and printed above"}, ",B1,", "", kEndlessCapture},
      // locate
      {"locate", How::kPlain, {"locate", kScene, "--turns", "2", "--format", "csv"}, 0, {}, "x_m"},
      {"locate", How::kStdoutFull, {"locate", kScene, "--turns", "5"}, 1, {"standard output: write failed"}},
      {"locate", How::kPlain, {"locate", SourcePath("scenes/collision.json"), "--turns", "3", "--format", "csv"}, 1,
       {"scenes/collision.json: no fix in 3 turns of any robot"}, "too_few_bearings"},
      {"locate", How::kPlain, {"locate", "@/in.bad.json"}, 2, kBadSceneMessage},
      {"locate", How::kPlain, {"locate", kScene, "--turns", "0"}, 2, {"--turns: Value 0 not in range 1 to 100000000"}},
      {"locate", How::kInterrupt, {"locate", kScene, "--turns", "100000000", "--format", "csv"}, 130,
       {"interrupted; no partial output file was left", "turns done"}},
      // map
      {"map", How::kPlain, {"map", kScene, "--grid-mm", "50", "-o", "@/map.csv"}, 0, {}, "mean_mm", "@/map.csv"},
      {"map", How::kStdoutFull, {"map", kScene, "--grid-mm", "50"}, 1, {"standard output: write failed"}},
      {"map", How::kPlain, {"map", kScene, "--grid-mm", "50", "-o", "/dev/full"}, 1, {"/dev/full: write failed"}},
      {"map", How::kPlain, {"map", "@/in.bad.json", "-o", "@/map.csv"}, 2, kBadSceneMessage, "", "@/map.csv"},
      {"map", How::kPlain, {"map", kScene, "-o", "@"}, 2, {"@: expected a file name, found a folder"}},
      {"map", How::kInterrupt, {"map", kScene, "--grid-mm", "1", "-o", "@/map.csv"}, 130, {"interrupted"}, "", "@/map.csv"},
      // optimize
      {"optimize", How::kPlain, {"optimize", "@/in.cands.json", "-o", "@/best.json"}, 0, {}, "optimum", "@/best.json"},
      {"optimize", How::kStdoutFull, {"optimize", "@/in.cands.json", "--format", "json"}, 1, {"standard output: write failed"}},
      {"optimize", How::kPlain, {"optimize", "@/in.cands.json", "-o", "/dev/full"}, 1, {"/dev/full: write failed"}},
      {"optimize", How::kPlain, {"optimize", "@/in.bad.json", "-o", "@/best.json"}, 2, kBadSceneMessage, "", "@/best.json"},
      {"optimize", How::kInterrupt, {"optimize", SourcePath("scenes/five_beacons.json"), "-o", "@/best.json"}, 130,
       {"@/best.json was not written"}, "optimum", "@/best.json"},
      // triangulate
      {"triangulate", How::kPlain, {"triangulate", "--beacon", "0,0", "--beacon", "3,0", "--beacon", "0,2", "--bearing", "200",
                                    "--bearing", "330", "--bearing", "100"}, 0, {}},
      {"triangulate", How::kStdoutFull, {"triangulate", "--beacon", "0,0", "--beacon", "3,0", "--beacon", "0,2", "--bearing",
                                         "200", "--bearing", "330", "--bearing", "100"}, 1, {"standard output: write failed"}},
      {"triangulate", How::kPlain, {"triangulate", "--beacon", "0,0", "--beacon", "3,0", "--beacon", "0,x", "--bearing", "200",
                                    "--bearing", "330", "--bearing", "100"}, 2, {"--beacon #3 y: expected a finite number, found \"x\""}},
      {"triangulate", How::kInterrupt, {"triangulate", "--beacon", "0,0", "--beacon", "3,0", "--beacon", "0,2", "--input", "-",
                                        "--format", "csv"}, 130, {"interrupted; no partial output file was left"}, "\n2,0.72974228", "",
       kEndlessBearings},
      // track
      {"track", How::kPlain, {"track", kMatch, "--duration", "1", "--summary"}, 0, {}, "rms_mm"},
      {"track", How::kStdoutFull, {"track", kMatch, "--duration", "1"}, 1, {"standard output: write failed"}},
      {"track", How::kPlain, {"track", "@/in.bad.json"}, 2, kBadSceneMessage},
      {"track", How::kPlain, {"track", kMatch, "--robot", "nobody"}, 2, {"--robot: expected a robot of " + kMatch, "found \"nobody\""}},
      {"track", How::kInterrupt, {"track", kMatch, "--summary", "--duration", "3000"}, 130, {"interrupted", "robot-turns done"}, "rms_mm"},
      // codes
      {"codes", How::kPlain, {"codes", "check", "C5", "C4"}, 0, {}},
      {"codes", How::kStdoutFull, {"codes", "check", "C5", "C4"}, 1, {"standard output: write failed"}},
      {"codes", How::kPlain, {"codes", "check", "12"}, 2, {"CODE: "}},
      {"codes", How::kInterrupt, {"codes", "design", "--beacons", "5", "--max-length", "24"}, 130,
       {"interrupted", "code pairs done"}, "the front above is partial"},
      // study
      {"study", How::kPlain, {"study", "table2", "--windows", "2", "--turns", "10"}, 0, {}},
      {"study", How::kStdoutFull, {"study", "table2", "--windows", "2", "--turns", "10"}, 1, {"standard output: write failed"}},
      {"study", How::kPlain, {"study", "curves", "--from", "0", "-o", "@"}, 2, {"--from/--to: expected 0 < from <= to < 180 deg, found 0"}},
      {"study", How::kInterrupt, {"study", "accuracy", "--windows", "100", "--turns", "200000", "--threads", "1"}, 130,
       {"interrupted", "codes finished"}, "accuracy over the working range"},
      // calibrate
      {"calibrate", How::kPlain, {"calibrate", kScene, "--turns", "20", "-o", "@/cal.json"}, 0, {"wrote @/cal.json"}, "knots",
       "@/cal.json"},
      {"calibrate", How::kPlain, {"calibrate", kScene, "--turns", "20", "-o", "/dev/full"}, 1, {"/dev/full: write failed"}},
      {"calibrate", How::kPlain, {"calibrate", "@/in.bad.json", "-o", "@/cal.json"}, 2, kBadSceneMessage, "", "@/cal.json"},
      {"calibrate", How::kPlain, {"calibrate", kScene, "--capture", "@/in.edges.csv", "-o", "@/cal.json"}, 2,
       {"--true-deg: expected one per --capture (1 captures), found 0"}, "", "@/cal.json"},
      {"calibrate", How::kInterrupt, {"calibrate", kScene, "--turns", "3000000", "--threads", "1", "-o", "@/cal.json"}, 130,
       {"interrupted", "window steps done", "@/cal.json was not written"}, "", "@/cal.json"},
      // render
      {"render", How::kPlain, {"render", kScene, "-o", "@/scene.png", "--size", "320x240", "--turns", "1"}, 0, {}, "", "@/scene.png"},
      {"render", How::kPlain, {"render", kScene, "-o", "/dev/full", "--size", "320x240", "--turns", "1"}, 1, {"/dev/full"}},
      {"render", How::kPlain, {"render", "@/in.bad.json", "-o", "@/scene.png"}, 2, kBadSceneMessage, "", "@/scene.png"},
      {"render", How::kPlain, {"render", kScene, "-o", "@/scene.png", "--size", "319x240"}, 2, {"--size", "319x240"}, "", "@/scene.png"},
      // 100000 turns, the heatmap of a 1 mm grid (6 million cells), 44 million pixels.
      {"render", How::kInterrupt, {"render", "@/in.fine.json", "-o", "@/scene.png", "--size", "8000x5500", "--turns", "100000",
                                   "--layers", "+heatmap"}, 130,
       {"interrupted; no partial output file was left"}, "", "@/scene.png"},
      // snapshot
      {"snapshot", How::kPlain, {"snapshot", "compare", "@/in.a.png", "@/in.a.png"}, 0, {}},
      {"snapshot", How::kPlain, {"snapshot", "compare", "@/in.a.png", "@/in.b.png", "--diff", "/dev/full"}, 1, {"/dev/full"}},
      {"snapshot", How::kPlain, {"snapshot", "compare", "@/in.a.png", "@/in.bad.csv"}, 2, {"@/in.bad.csv"}},
      {"snapshot", How::kPlain, {"snapshot", "test", "@/no-scenes", "--baseline", "@"}, 2,
       {"SCENES: expected a folder, found no folder \"@/no-scenes\""}},
      {"snapshot", How::kInterrupt, {"snapshot", "test", SourcePath("scenes"), "--baseline", SourcePath("snapshots"), "--report",
                                     "@/in.report"}, 130, {"interrupted; no partial output file was left"}},
      // scene check (its exit 1 for warnings: tests/workbench_scene_check_cli_test.cpp)
      {"scene", How::kPlain, {"scene", "check", kScene}, 0, {}, "no warnings"},
      {"scene", How::kStdoutFull, {"scene", "check", kScene}, 1, {"standard output: write failed"}},
      {"scene", How::kPlain, {"scene", "check", "@/in.bad.json"}, 2, kBadSceneMessage},
      // tune
      {"tune", How::kPlain, {"tune", kScene, "--headless", "--script", "@/in.ok.tune", "-o", "@"}, 0, {}, "", "@/ok.png"},
      {"tune", How::kPlain, {"tune", kScene, "--headless", "--script", "@/in.bad.tune", "-o", "@"}, 2,
       {"@/in.bad.tune:2: \"drag\" takes 5 words here, found 4"}, "", "@/ok.png"},
      // a snapshot whose name is taken by a folder: the rename of its finished temporary file fails.
      {"tune", How::kPlain, {"tune", kScene, "--headless", "--script", "@/in.taken.tune", "-o", "@"}, 1,
       {"@/in.taken.tune:1: snapshot in.taken.png: @/in.taken.png: cannot rename the temporary file into place (Is a directory)"}},
      {"tune", How::kInterrupt, {"tune", kScene, "--headless", "--script", "@/in.many.tune", "-o", "@/in.snaps"}, 130,
       {"interrupted"}, "", "@/in.snaps/f399.png"},
  };
  return table;
}

const char* HowName(How how) {
  switch (how) {
    case How::kPlain: return "plain";
    case How::kStdoutFull: return "stdout /dev/full";
    case How::kInterrupt: return "interrupted";
    case How::kRenameFails: return "rename fails";
  }
  return "";
}

TEST(CliContract, EveryCommandHasEachExitCodeWithItsMessageAndNoPartialFile) {
  // every command of `beams --help` appears in the table with exit codes 0, 1 and 2.
  const CliResult help = RunBeams({"--help"});
  std::vector<std::string> commands;
  for (const Case& c : Table())
    if (std::find(commands.begin(), commands.end(), c.command) == commands.end()) commands.push_back(c.command);
  for (const std::string& command : commands) {
    EXPECT_NE(help.out.find("  " + command + " "), std::string::npos) << command << " is not a command of beams";
    for (int code : {0, 1, 2}) {
      bool found = false;
      for (const Case& c : Table()) found = found || (c.command == command && c.exit_code == code);
      EXPECT_TRUE(found) << command << " has no case for exit code " << code;
    }
  }
  for (const std::string& line : Lines(help.out)) {
    if (line.size() < 3 || line.rfind("  ", 0) != 0 || line[2] == ' ' || line[2] == '-') continue;
    const std::string name = line.substr(2, line.find(' ', 2) - 2);
    EXPECT_NE(std::find(commands.begin(), commands.end(), name), commands.end()) << name << " is missing from the table";
  }

  for (const Case& c : Table()) {
    const std::string dir = ScratchDir("contract");
    std::ofstream(dir + "/in.bad.json") << kBadScene;
    std::ofstream(dir + "/in.bad.csv") << "tick,level\n10,1\n30,7\n";
    std::ofstream(dir + "/in.ok.tune") << "key h\nsnapshot ok.png\n";
    std::ofstream(dir + "/in.bad.tune") << "snapshot ok.png\ndrag beacon 2 to 1.5\n";
    std::ofstream(dir + "/in.taken.tune") << "snapshot in.taken.png\n";
    fs::create_directory(dir + "/in.taken.png");
    {
      nlohmann::json fine = nlohmann::json::parse(ReadText(kScene));
      fine["positioning"]["grid_mm"] = 1;
      fine["sensor"]["calibration"] = SourcePath("scenes/calibration/default_receiver.json");  // the copy is elsewhere
      std::ofstream(dir + "/in.fine.json") << fine.dump();
      std::ofstream many(dir + "/in.many.tune");
      many << "drag beacon 2 to 1.50 2.08\n";
      for (int k = 0; k < 400; ++k) many << "snapshot f" << k << ".png\n";
    }
    std::ofstream(dir + "/in.cands.json")
        << R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1.0}],)"
           R"( "positioning": {"grid_mm": 100}, "placement": {"region": "candidates", "search_grid_mm": 200, "candidates": [)"
           R"({"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1.0},)"
           R"( {"x_m": 3.062, "y_m": 2.062}]}})";
    if (c.command == "decode") {
      ASSERT_EQ(RunBeams({"simulate", kScene, "--turns", "3", "--edges", dir + "/in.edges.csv"}).exit_code, 0);
    }
    if (c.command == "snapshot") {
      ASSERT_EQ(RunBeams({"render", kScene, "-o", dir + "/in.a.png", "--size", "320x240", "--turns", "1"}).exit_code, 0);
      ASSERT_EQ(RunBeams({"render", kScene, "-o", dir + "/in.b.png", "--size", "320x240", "--turns", "1", "--layers", "none"})
                    .exit_code, 0);
    }
    std::vector<std::string> args;
    for (const std::string& a : c.args) args.push_back(Expand(a, dir));
    std::string what = std::string(HowName(c.how)) + ":";
    for (const std::string& a : c.args) what += " " + a;
    SCOPED_TRACE(what);
    CliResult r;
    RunSpec interrupt = InterruptAfter(1.5);
    interrupt.env = "DISPLAY= WAYLAND_DISPLAY=";
    const std::string fifo = dir + "/in.fifo";
    if (!c.feed.empty()) {
      // the generator writes into a FIFO that the command reads as its stdin; it ends with a
      // broken pipe when the command does (at the latest after 60 s).
      ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
      std::system(("timeout 60 sh -c " + Quote(Expand(c.feed, dir)) + " > " + Quote(fifo) + " 2> /dev/null &").c_str());
      interrupt.stdin_from = fifo;
    }
    switch (c.how) {
      case How::kPlain: r = RunBeams(args, "DISPLAY= WAYLAND_DISPLAY="); break;
      case How::kStdoutFull: r = RunBeamsWith(args, StdoutTo("/dev/full", "DISPLAY= WAYLAND_DISPLAY=")); break;
      case How::kInterrupt: r = RunBeamsWith(args, interrupt); break;
      case How::kRenameFails: r = RunWithRenameFailure(args, Expand(c.output.empty() ? c.args.back() : c.output, dir)); break;
    }
    if (!c.feed.empty()) {
      // a generator still waiting for its reader is let go (opened and closed: a broken pipe).
      const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
    }
    EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
    for (const std::string& e : c.err) EXPECT_NE(r.err.find(Expand(e, dir)), std::string::npos) << Expand(e, dir) << "\n" << r.err;
    if (!c.out.empty()) {
      EXPECT_NE(r.out.find(c.out), std::string::npos) << r.out;
    }
    if (c.exit_code == 2 || c.exit_code == 1) {
      EXPECT_FALSE(c.err.empty()) << "the table names the message of every failure";
    }
    if (c.exit_code == 0) {
      if (!c.output.empty()) {
        EXPECT_TRUE(fs::is_regular_file(Expand(c.output, dir))) << Expand(c.output, dir);
      }
    } else {
      // nothing but what the table prepared is left: no output file, no temporary file
      // (a rename failure leaves the folder it was made to fail on).
      std::vector<std::string> left = LeftBehind(dir);
      if (c.how == How::kRenameFails) std::erase(left, fs::path(Expand(c.args.back(), dir)).filename().string());
      EXPECT_TRUE(left.empty()) << "left behind: " << (left.empty() ? "" : left.front());
      if (!c.output.empty()) {
        EXPECT_FALSE(fs::exists(Expand(c.output, dir))) << Expand(c.output, dir);
      }
    }
    // no temporary file anywhere, in the folders a command made either.
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace beams::testing
