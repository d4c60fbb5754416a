#include "workbench/cli_common.h"

#include "engine/number_format.h"
#include "engine/onboard/units.h"
#include "workbench/progress.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>

namespace beams::cli {

namespace {

// the command of each subcommand, by the subcommand's address.
std::map<const CLI::App*, Command>& Commands() {
  static std::map<const CLI::App*, Command> commands;
  return commands;
}

// temporary files to remove on an interrupt: fixed slots, written before use, so that the
// signal handler only reads plain memory and calls unlink(2) and write(2).
constexpr size_t kTempSlots = 32;
constexpr size_t kPathMax = 4096;
std::array<std::array<char, kPathMax>, kTempSlots> g_temp_paths{};
std::array<std::atomic<bool>, kTempSlots> g_temp_used{};
std::array<char, 512> g_progress{};
std::atomic<size_t> g_progress_length{0};
std::atomic<int> g_catching{0};
std::atomic<bool> g_interrupted{false};

int RegisterTemp(const std::string& path) {
  if (path.size() + 1 > kPathMax) return -1;
  for (size_t i = 0; i < kTempSlots; ++i) {
    bool expected = false;
    if (g_temp_used[i].load() || !g_temp_used[i].compare_exchange_strong(expected, true)) continue;
    std::copy(path.begin(), path.end(), g_temp_paths[i].begin());
    g_temp_paths[i][path.size()] = '\0';
    return static_cast<int>(i);
  }
  return -1;
}

void UnregisterTemp(int slot) {
  if (slot >= 0) g_temp_used[static_cast<size_t>(slot)].store(false);
}

void WriteAll(const char* text, size_t length) {
  while (length > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, length);
    if (n <= 0) return;
    text += n;
    length -= static_cast<size_t>(n);
  }
}

extern "C" void OnInterrupt(int) {
  if (g_catching.load() > 0 && !g_interrupted.exchange(true)) {
    static const char kStopping[] = "\nbeams: interrupted; stopping with what is done so far (Ctrl-C again stops at once)\n";
    WriteAll(kStopping, sizeof kStopping - 1);
    return;
  }
  for (size_t i = 0; i < kTempSlots; ++i)
    if (g_temp_used[i].load()) ::unlink(g_temp_paths[i].data());
  static const char kHead[] = "\nbeams: interrupted; no partial output file was left";
  WriteAll(kHead, sizeof kHead - 1);
  const size_t n = g_progress_length.load();
  if (n > 0) {
    WriteAll("; ", 2);
    WriteAll(g_progress.data(), n);
  }
  WriteAll("\n", 1);
  ::_exit(kExitInterrupted);
}

}  // namespace

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

CatchInterrupt::CatchInterrupt() { g_catching.fetch_add(1); }
CatchInterrupt::~CatchInterrupt() { g_catching.fetch_sub(1); }
bool Interrupted() { return g_interrupted.load(std::memory_order_relaxed); }

int ReportInterrupted(const std::string& done) {
  std::fprintf(stderr, "beams: interrupted; no partial output file was left; %s\n", done.c_str());
  return kExitInterrupted;
}

namespace {

std::atomic<bool> g_stdout_reported{false};

std::string StdoutFailure(int err) {
  g_stdout_reported.store(true);
  return std::string("standard output: write failed (") + std::strerror(err) + "); the output is incomplete";
}

}  // namespace

void WriteStdout(std::string_view text) {
  if (text.empty()) return;
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0 || std::ferror(stdout))
    throw RuntimeFailure(StdoutFailure(errno ? errno : EIO));
}

bool FlushStdout(std::string* why) {
  errno = 0;
  if ((std::fflush(stdout) == 0 && !std::ferror(stdout)) || g_stdout_reported.load()) return true;
  *why = StdoutFailure(errno ? errno : EIO);
  return false;
}

void SetProgress(const std::string& line) {
  const size_t n = std::min(line.size(), g_progress.size());
  g_progress_length.store(0);
  std::copy(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(n), g_progress.begin());
  g_progress_length.store(n);
}

void AddCommand(CLI::App& app, const std::string& name, const std::string& help,
                const std::function<Command(CLI::App*)>& setup) {
  CLI::App* sub = app.add_subcommand(name, help);
  Commands()[sub] = setup(sub);
}

int RunSelected(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    auto it = Commands().find(sub);
    if (it != Commands().end()) return it->second();
  }
  return kExitBadInput;
}

int RunReportingErrors(const std::function<int()>& fn) {
  try {
    return fn();
  } catch (const InputError& e) {
    std::fprintf(stderr, "beams: %s\n", e.what());
    return kExitBadInput;
  } catch (const RuntimeFailure& e) {
    std::fprintf(stderr, "beams: %s\n", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "beams: internal error: %s\n", e.what());
    return kExitFailure;
  }
}

SceneDef LoadSceneOrThrow(const std::string& path) {
  SceneLoadResult r = LoadScene(path);
  if (!r.ok) throw InputError(r.message);
  WarnAboutScene(r.scene, path);
  return std::move(r.scene);
}

std::string WarningLine(const std::string& file, const SceneWarning& warning) {
  return file + ": " + warning.path + ": " + warning.message;
}

void WarnAboutScene(const SceneDef& scene, const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> warned;
  if (Quiet()) return;
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!warned.insert(ec ? path : canonical.string()).second) return;
  }
  for (const SceneWarning& w : CheckScene(scene)) std::fprintf(stderr, "beams: warning: %s\n", WarningLine(path, w).c_str());
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  const fs::path target(path_);
  if (path_.empty()) throw InputError("output path: expected a file name, found an empty string");
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw InputError(path_ + ": expected a file name, found a folder");
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw InputError(path_ + ": the folder " + dir.string() + " does not exist");
  // special files such as /dev/full or /dev/stdout are written in place.
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec)) {
    tmp_ = path_;
  } else {
    tmp_ = path_ + ".tmp-" + std::to_string(::getpid());
  }
  if (tmp_ != path_) slot_ = RegisterTemp(tmp_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    UnregisterTemp(slot_);
    throw InputError(path_ + ": cannot write here (" + std::strerror(errno) + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_ && tmp_ != path_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
  UnregisterTemp(slot_);
}

void AtomicFile::Commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good || out_.fail()) {
    if (tmp_ != path_) std::remove(tmp_.c_str());
    committed_ = true;
    throw RuntimeFailure(path_ + ": write failed (disk full or device error); nothing was written");
  }
  if (tmp_ != path_ && std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp_.c_str());
    committed_ = true;
    throw RuntimeFailure(path_ + ": cannot rename the finished file into place (" + err + ")");
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.Commit();
}

void AddFormatOption(CLI::App* cmd, Format* format, bool with_csv) {
  std::map<std::string, Format> map{{"table", Format::kTable}, {"json", Format::kJson}};
  if (with_csv) map["csv"] = Format::kCsv;
  cmd->add_option("--format", *format, with_csv ? "output format: table, csv or json (JSON Lines)"
                                                : "output format: table or json")
      ->transform(CLI::CheckedTransformer(map, CLI::ignore_case))
      ->default_str("table");
}

std::string TableNum(double v, int decimals) { return std::isfinite(v) ? FormatFixed(v, decimals) : "-"; }

std::string CsvNum(double v) { return std::isfinite(v) ? FormatJson(v) : ""; }

std::string TableHeadingDeg(double heading_rad) {
  double deg = RadToDeg(WrapTwoPi(heading_rad));
  if (deg >= 360.0 - 0.5 * std::pow(10.0, -kDegDecimals)) deg -= 360.0;
  return TableNum(deg, kDegDecimals);
}

double ParseNumber(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw InputError(what + ": expected a finite number, found \"" + text + "\"");
  return v;
}

Eigen::Vector2d ParsePoint_m(const std::string& text, const std::string& what) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw InputError(what + ": expected X,Y in metres, found \"" + text + "\"");
  return {ParseNumber(text.substr(0, comma), what + " x"), ParseNumber(text.substr(comma + 1), what + " y")};
}

}  // namespace beams::cli
