// workbench/cli_common.h in the test process (and in forked children where a signal or a
// lost stdout ends the process): exit codes and messages of RunReportingErrors, atomic
// output files (the temporary file never outlives a failure: no folder, a failed write, a
// failed rename, an interrupt), the table and CSV cells, --format and the subcommand table.
#include "workbench/cli_common.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "engine/onboard/units.h"
#include "tests/cli_runner.h"

namespace beams::cli {
namespace {

namespace fs = std::filesystem;
using beams::testing::ReadText;
using beams::testing::ScratchDir;

// the names in a folder.
std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// `body` in a forked child whose stderr goes to `err_path`; the child's exit code (-1: a
// signal ended it).
int InChild(const std::function<int()>& body, const std::string& err_path) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(err_path.c_str(), "w", stderr)) ::_exit(99);
    std::setvbuf(stderr, nullptr, _IONBF, 0);
    const int code = body();
    std::fflush(nullptr);
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// RunReportingErrors(fn) with what it printed on stderr.
std::pair<int, std::string> Reported(const std::function<int()>& fn) {
  ::testing::internal::CaptureStderr();
  const int code = RunReportingErrors(fn);
  return {code, ::testing::internal::GetCapturedStderr()};
}

TEST(RunReportingErrors, EachFailureHasItsExitCodeAndOneLine) {
  EXPECT_EQ(Reported([] { return 7; }), std::make_pair(7, std::string()));
  EXPECT_EQ(Reported([]() -> int { throw InputError("scene.json: beacons[0].x_m: expected a number"); }),
            std::make_pair(kExitBadInput, std::string("beams: scene.json: beacons[0].x_m: expected a number\n")));
  EXPECT_EQ(Reported([]() -> int { throw RuntimeFailure("out.csv: write failed"); }),
            std::make_pair(kExitFailure, std::string("beams: out.csv: write failed\n")));
  EXPECT_EQ(Reported([]() -> int { throw std::logic_error("a bug"); }),
            std::make_pair(kExitFailure, std::string("beams: internal error: a bug\n")));
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitInterrupted, 130);
}

TEST(AtomicFile, TheTargetAppearsOnlyOnCommit) {
  const std::string dir = ScratchDir("atomic-commit");
  const std::string path = dir + "/out.csv";
  {
    AtomicFile f(path);
    f.stream() << "a,b\n1,2\n";
    EXPECT_EQ(Names(dir), std::vector<std::string>{"out.csv.tmp-" + std::to_string(::getpid())});
    f.Commit();
  }
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out.csv"});
  EXPECT_EQ(ReadText(path), "a,b\n1,2\n");
  // replaced whole: the old text stays until the new one is complete.
  {
    AtomicFile f(path);
    f.stream() << "new";
    EXPECT_EQ(ReadText(path), "a,b\n1,2\n");
    f.Commit();
  }
  EXPECT_EQ(ReadText(path), "new");
  WriteFileAtomically(path, "third");
  EXPECT_EQ(ReadText(path), "third");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out.csv"});
  fs::remove_all(dir);
}

TEST(AtomicFile, NeverCommittedLeavesNothing) {
  const std::string dir = ScratchDir("atomic-abandon");
  {
    AtomicFile f(dir + "/out.csv");
    f.stream() << "half";
  }
  EXPECT_TRUE(Names(dir).empty());
  fs::remove_all(dir);
}

// the message of the InputError or RuntimeFailure that `fn` throws ("" if none).
template <typename Error>
std::string Thrown(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, BadPathsAreInputErrors) {
  const std::string dir = ScratchDir("atomic-bad");
  EXPECT_EQ(Thrown<InputError>([] { AtomicFile f(""); }), "output path: expected a file name, found an empty string");
  EXPECT_EQ(Thrown<InputError>([&] { AtomicFile f(dir); }), dir + ": expected a file name, found a folder");
  EXPECT_EQ(Thrown<InputError>([&] { AtomicFile f(dir + "/no/out.csv"); }),
            dir + "/no/out.csv: the folder " + dir + "/no does not exist");
  EXPECT_TRUE(Names(dir).empty());
  fs::remove_all(dir);
}

TEST(AtomicFile, AFailedWriteIsARuntimeFailure) {
  // a special file is written in place: /dev/full refuses the bytes at the flush.
  EXPECT_EQ(Thrown<RuntimeFailure>([] {
              AtomicFile f("/dev/full");
              f.stream() << std::string(1 << 16, 'x');
              f.Commit();
            }),
            "/dev/full: write failed (disk full or device error); nothing was written");
}

TEST(AtomicFile, AFailedRenameRemovesTheTemporaryFile) {
  // the target becomes a non-empty folder while the file is written: rename(2) fails.
  const std::string dir = ScratchDir("atomic-rename");
  const std::string path = dir + "/out.csv";
  const std::string message = Thrown<RuntimeFailure>([&] {
    AtomicFile f(path);
    f.stream() << "text";
    fs::create_directory(path);
    std::ofstream(path + "/keep") << "x";
    f.Commit();
  });
  EXPECT_EQ(message.rfind(path + ": cannot rename the finished file into place (", 0), 0u) << message;
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out.csv"});
  EXPECT_TRUE(fs::is_directory(path));
  // and the exit code a command reports for it.
  const auto [code, err] = Reported([&] {
    AtomicFile f(dir + "/second.csv");
    fs::create_directory(dir + "/second.csv");
    std::ofstream(dir + "/second.csv/keep") << "x";
    f.Commit();
    return 0;
  });
  EXPECT_EQ(code, kExitFailure);
  EXPECT_NE(err.find("second.csv: cannot rename the finished file into place"), std::string::npos) << err;
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"out.csv", "second.csv"}));
  fs::remove_all(dir);
}

TEST(InterruptHandler, CtrlCRemovesEveryOpenTemporaryFileAndExits130) {
  const std::string dir = ScratchDir("interrupt"), log = ScratchDir("interrupt-log");
  const std::string err = log + "/err";
  const int code = InChild(
      [&] {
        InstallInterruptHandler();
        AtomicFile a(dir + "/a.csv"), b(dir + "/b.png");
        a.stream() << "half";
        a.stream().flush();
        if (Names(dir).size() != 2) return 3;
        SetProgress("37 of 400 windows done");
        ::raise(SIGINT);
        return 4;  // not reached: the handler exits
      },
      err);
  EXPECT_EQ(code, kExitInterrupted);
  EXPECT_TRUE(Names(dir).empty()) << Names(dir).front();
  EXPECT_EQ(ReadText(err), "\nbeams: interrupted; no partial output file was left; 37 of 400 windows done\n");
  fs::remove_all(log);
  fs::remove_all(dir);
}

TEST(InterruptHandler, ACatchingCommandStopsOnTheFirstCtrlCAndExitsOnTheSecond) {
  const std::string dir = ScratchDir("catch"), log = ScratchDir("catch-log");
  const std::string err = log + "/err";
  const int code = InChild(
      [&] {
        InstallInterruptHandler();
        SetProgress("");
        CatchInterrupt catching;
        AtomicFile a(dir + "/a.csv");
        if (Interrupted()) return 3;
        ::raise(SIGINT);
        // the first one only asks the command to stop: the file is still there.
        if (!Interrupted() || Names(dir).size() != 1) return 4;
        ::raise(SIGINT);
        return 5;
      },
      err);
  EXPECT_EQ(code, kExitInterrupted);
  EXPECT_TRUE(Names(dir).empty());
  EXPECT_EQ(ReadText(err),
            "\nbeams: interrupted; stopping with what is done so far (Ctrl-C again stops at once)\n"
            "\nbeams: interrupted; no partial output file was left\n");
  // a command that stops by itself reports what it did with exit code 130.
  const int reported = InChild([] { return ReportInterrupted("12 of 40 turns done"); }, err);
  EXPECT_EQ(reported, kExitInterrupted);
  EXPECT_EQ(ReadText(err), "beams: interrupted; no partial output file was left; 12 of 40 turns done\n");
  fs::remove_all(log);
  fs::remove_all(dir);
}

TEST(WriteStdout, ALostByteIsARuntimeFailure) {
  const std::string log = ScratchDir("stdout-log");
  const std::string err = log + "/err";
  const int code = InChild(
      [] {
        if (!std::freopen("/dev/full", "w", stdout)) return 3;
        try {
          WriteStdout("a line\n");
        } catch (const RuntimeFailure& e) {
          std::fprintf(stderr, "%s", e.what());
          return 0;
        }
        return 4;
      },
      err);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(ReadText(err), "standard output: write failed (No space left on device); the output is incomplete");
  fs::remove_all(log);
}

TEST(TableCells, FixedDecimalsDashesAndHeadings) {
  EXPECT_EQ(TableNum(1.23456, kMmDecimals), "1.23");
  EXPECT_EQ(TableNum(NAN, kDegDecimals), "-");
  EXPECT_EQ(TableNum(INFINITY, kDegDecimals), "-");
  EXPECT_EQ(CsvNum(0.1), "0.1");
  EXPECT_EQ(CsvNum(NAN), "");
  // a heading in [0, 360): a hair under 360 is 0.0000, -90 deg is 270.
  EXPECT_EQ(TableHeadingDeg(DegToRad(-90.0)), "270.0000");
  EXPECT_EQ(TableHeadingDeg(DegToRad(359.99999)), "0.0000");
  EXPECT_EQ(TableHeadingDeg(DegToRad(359.9999)), "359.9999");
  EXPECT_EQ(TableHeadingDeg(DegToRad(720.5)), "0.5000");
}

TEST(Arguments, FormatChoicesAndTheSelectedSubcommand) {
  CLI::App app("beams");
  Format first = Format::kTable, second = Format::kTable;
  AddCommand(app, "first", "the first", [&](CLI::App* cmd) {
    AddFormatOption(cmd, &first);
    return [] { return 11; };
  });
  AddCommand(app, "second", "the second", [&](CLI::App* cmd) {
    AddFormatOption(cmd, &second, false);
    return [] { return 12; };
  });
  app.require_subcommand(1);
  EXPECT_NO_THROW(app.parse(std::vector<std::string>{"CSV", "--format", "first"}));
  EXPECT_EQ(first, Format::kCsv) << "choices ignore case";
  EXPECT_EQ(RunSelected(app), 11);
  EXPECT_NO_THROW(app.parse(std::vector<std::string>{"json", "--format", "second"}));
  EXPECT_EQ(second, Format::kJson);
  EXPECT_EQ(RunSelected(app), 12);
  // csv is not offered where with_csv is false.
  EXPECT_THROW(app.parse(std::vector<std::string>{"csv", "--format", "second"}), CLI::ParseError);
  // no subcommand parsed: bad usage.
  CLI::App empty("beams");
  EXPECT_EQ(RunSelected(empty), kExitBadInput);
}

TEST(SceneLoading, AScenesErrorIsAnInputErrorWithTheLoadersMessage) {
  const std::string dir = ScratchDir("scene-load");
  std::ofstream(dir + "/bad.json") << R"({"beacons": 3})";
  const std::string message = Thrown<InputError>([&] { LoadSceneOrThrow(dir + "/bad.json"); });
  EXPECT_EQ(message.rfind(dir + "/bad.json: beacons: expected ", 0), 0u) << message;
  SceneWarning w;
  w.path = "beacons[2].x_m";
  w.message = "outside the table";
  EXPECT_EQ(WarningLine("s.json", w), "s.json: beacons[2].x_m: outside the table");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace beams::cli
