// Runs the built `beams` program from a test: its exit code, stdout and stderr.
// BEAMS_EXE and BEAMS_SOURCE_DIR are set by tests/CMakeLists.txt.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace beams::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string SourcePath(const std::string& relative) { return std::string(BEAMS_SOURCE_DIR) + "/" + relative; }

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// a fresh empty folder under the build tree for one test's files.
inline std::string ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("beams-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// the shipped scenes name scenes/calibration/default_receiver.json relative to their folder:
// a copy of one in `dir` needs the folder next to it.
inline void CopyShippedCalibration(const std::string& dir) {
  std::filesystem::copy(SourcePath("scenes/calibration"), dir + "/calibration",
                        std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
}

// single-quote an argument for the shell.
inline std::string Quote(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// how RunBeamsWith runs the program.
struct RunSpec {
  std::string env;         // prepended with env(1), e.g. "LP_NUM_THREADS=1"
  std::string stdout_to;   // a file or device for stdout instead of capturing it ("/dev/full")
  double interrupt_after_s = 0.0;  // > 0: SIGINT after this long (Ctrl-C)
  std::string stdin_from;  // a file for stdin instead of /dev/null
};

// run `beams ARGS...` with stdin from /dev/null.
inline CliResult RunBeamsWith(const std::vector<std::string>& args, const RunSpec& spec) {
  static int counter = 0;
  const std::string base = std::filesystem::temp_directory_path() / ("beams-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::string cmd = spec.env.empty() ? "" : "env " + spec.env + " ";
  cmd += Quote(BEAMS_EXE);
  for (const std::string& a : args) cmd += " " + Quote(a);
  cmd += " < " + Quote(spec.stdin_from.empty() ? "/dev/null" : spec.stdin_from) + " > " + Quote(spec.stdout_to.empty() ? base + ".out" : spec.stdout_to) + " 2> " + Quote(base + ".err");
  if (spec.interrupt_after_s > 0.0)
    cmd = "sh -c " + Quote(cmd + " & pid=$!; sleep " + std::to_string(spec.interrupt_after_s) +
                           "; kill -INT $pid; wait $pid; echo $? > " + Quote(base + ".rc"));
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (spec.interrupt_after_s > 0.0) r.exit_code = std::atoi(ReadText(base + ".rc").c_str());
  r.out = ReadText(base + ".out");
  r.err = ReadText(base + ".err");
  // killed by a signal other than the test's own Ctrl-C (a sanitizer's abort, a crash): its
  // stderr goes to the test log whatever the test prints, so the cause can be read.
  if (r.exit_code > 128 && r.exit_code != 128 + SIGINT)
    std::fprintf(stderr, "beams killed by signal %d; its stderr:\n%s\n", r.exit_code - 128, r.err.c_str());
  for (const char* ext : {".out", ".err", ".rc"}) std::remove((base + ext).c_str());
  return r;
}

inline RunSpec StdoutTo(const std::string& path, const std::string& env = "") {
  RunSpec spec;
  spec.env = env;
  spec.stdout_to = path;
  return spec;
}
inline RunSpec InterruptAfter(double seconds) {
  RunSpec spec;
  spec.interrupt_after_s = seconds;
  return spec;
}

// run `beams ARGS...` with stdin from /dev/null; `env` is prepended (e.g. "LP_NUM_THREADS=1").
inline CliResult RunBeams(const std::vector<std::string>& args, const std::string& env = "") {
  RunSpec spec;
  spec.env = env;
  return RunBeamsWith(args, spec);
}

// the lines of a text.
inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace beams::testing
