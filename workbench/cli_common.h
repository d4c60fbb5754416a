// Shared pieces of the `beams` command line: exit codes, the input error that ends a
// command with exit code 2, scene loading, and atomic output files (a temporary file in
// the same folder, renamed over the target only when complete; docs/design.md "Errors").
#pragma once

#include <Eigen/Core>
#include <CLI/CLI.hpp>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "engine/scene.h"
#include "engine/scene_check.h"

namespace beams::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// bad input or usage: the message is printed as is, the exit code is 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// a failure at run time (e.g. a full disk): exit code 1.
struct RuntimeFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// load a scene or throw InputError with the loader's message; its warnings (WarnAboutScene)
// go to stderr.
SceneDef LoadSceneOrThrow(const std::string& path);
// the checks of engine/scene_check.h on stderr, once per file in a process and not with
// --quiet: "beams: warning: FILE: beacons[2].x_m: ..." (docs/scene-format.md "Checks").
void WarnAboutScene(const SceneDef& scene, const std::string& path);
// "FILE: PATH: MESSAGE", the line of one warning.
std::string WarningLine(const std::string& file, const SceneWarning& warning);

// a file written to "<path>.tmp-<pid>" and renamed to path by Commit(); removed if never
// committed. Throws InputError when the folder is not writable, RuntimeFailure when a write
// fails (e.g. /dev/full).
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  void Commit();

 private:
  std::string path_;
  std::string tmp_;
  std::ofstream out_;
  bool committed_ = false;
  int slot_ = -1;  // registered for removal on an interrupt
};

// write a whole text atomically.
void WriteFileAtomically(const std::string& path, const std::string& text);

enum class Format { kTable, kCsv, kJson };
// add "--format" with the given choices to a subcommand.
void AddFormatOption(CLI::App* cmd, Format* format, bool with_csv = true);

// a subcommand: its registration adds options and sets the callback run on success.
using Command = std::function<int()>;
void AddCommand(CLI::App& app, const std::string& name, const std::string& help,
                const std::function<Command(CLI::App*)>& setup);
// run the command of the subcommand that was parsed; its exit code.
int RunSelected(const CLI::App& app);
// runs `fn` and turns an InputError (exit 2), a RuntimeFailure or any other exception
// (exit 1) into its one-line message on stderr.
int RunReportingErrors(const std::function<int()>& fn);

// Ctrl-C (SIGINT) and SIGTERM: the temporary files of every open AtomicFile are removed,
// the last progress line is printed ("beams: interrupted: 37 of 400 windows done"), and
// the process exits with code 130. Installed once by main().
inline constexpr int kExitInterrupted = 130;
void InstallInterruptHandler();
// what a long command has done so far, printed if it is interrupted (copied, truncated).
void SetProgress(const std::string& line);

// a command that can stop cleanly holds a CatchInterrupt while it works: the first Ctrl-C
// then only sets Interrupted(), the command prints what it has done so far (its partial
// summary) and ends with ReportInterrupted; a second Ctrl-C exits at once as above.
class CatchInterrupt {
 public:
  CatchInterrupt();
  ~CatchInterrupt();
  CatchInterrupt(const CatchInterrupt&) = delete;
  CatchInterrupt& operator=(const CatchInterrupt&) = delete;
};
bool Interrupted();
// "beams: interrupted; no partial output file was left; <done>" on stderr; returns 130.
int ReportInterrupted(const std::string& done);

// text to stdout, checked: a write that fails (a full disk: `> /dev/full`) throws
// RuntimeFailure, so a long command stops at the first lost byte.
void WriteStdout(std::string_view text);
// the end of every command (main): stdout flushed; false and *why if any of it was lost.
bool FlushStdout(std::string* why);

// Numbers in tables (README.md "Numbers"): every column has the fixed decimals of its
// unit, so that columns line up and can be recomputed from each other; JSON and CSV keep
// full precision (engine/number_format.h FormatJson).
inline constexpr int kDegDecimals = 4;      // angles, deg (0.0001 deg = 0.36 arcsec)
inline constexpr int kDeg2Decimals = 6;     // angle variances, deg^2
inline constexpr int kMDecimals = 4;        // positions, m (0.1 mm)
inline constexpr int kMmDecimals = 2;       // position errors, mm
inline constexpr int kSDecimals = 3;        // times, s
inline constexpr int kUsDecimals = 1;       // durations, us
inline constexpr int kDegPerSDecimals = 1;  // turn rates, deg/s
inline constexpr int kMpsDecimals = 3;      // speeds, m/s
inline constexpr int kPercentDecimals = 1;  // shares, %
inline constexpr int kRatioDecimals = 4;    // probabilities and other plain ratios
// a table cell: v with `decimals` decimals, "-" when it does not exist (not finite).
std::string TableNum(double v, int decimals);
// a CSV cell: full precision, empty when it does not exist.
std::string CsvNum(double v);
// a heading in [0, 360) deg with kDegDecimals (359.99999 shows as 0.0000, never 360.0000).
std::string TableHeadingDeg(double heading_rad);

// a finite number, the whole text; InputError "<what>: expected a finite number, found ..".
double ParseNumber(const std::string& text, const std::string& what);
// a point "X,Y" in metres; InputError naming `what` otherwise.
Eigen::Vector2d ParsePoint_m(const std::string& text, const std::string& what);

}  // namespace beams::cli
