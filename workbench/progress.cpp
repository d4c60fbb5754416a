#include "workbench/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "workbench/cli_common.h"

namespace beams::cli {

namespace {

std::atomic<bool> g_quiet{false};

constexpr int kBarWidth = 24;

// the time left at the rate so far; negative when it cannot be told yet.
double SecondsLeft(int64_t done, int64_t total, double elapsed_s) {
  if (total <= 0 || done <= 0 || elapsed_s <= 0.0) return -1.0;
  return elapsed_s * static_cast<double>(total - std::min(done, total)) / static_cast<double>(done);
}

// "0:07", "12:30", "1:02:03".
std::string Clock(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

// "4 s", "3 min", "2.5 h".
std::string Roughly(double s) {
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", std::max(1.0, s));
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

// the silence before the first progress: BEAMS_PROGRESS_DELAY_S, else kProgressQuietS.
double QuietSeconds() {
  static const double s = [] {
    const char* env = std::getenv("BEAMS_PROGRESS_DELAY_S");
    char* end = nullptr;
    const double v = env && *env ? std::strtod(env, &end) : -1.0;
    return end && *end == '\0' && v >= 0.0 && v < 1e6 ? v : kProgressQuietS;
  }();
  return s;
}

int Percent(int64_t done, int64_t total) {
  return total > 0 ? static_cast<int>(100 * std::min(done, total) / total) : 0;
}

}  // namespace

void SetQuiet(bool quiet) { g_quiet.store(quiet); }
bool Quiet() { return g_quiet.load(); }

std::string ProgressBar(const std::string& label, int64_t done, int64_t total, const std::string& unit,
                        double elapsed_s, int width) {
  if (total <= 0) return label + "  " + std::to_string(done) + " " + unit + "  " + Clock(elapsed_s) + " so far";
  const int filled = static_cast<int>(static_cast<int64_t>(width) * std::min(done, total) / total);
  std::string line = label + " [" + std::string(static_cast<size_t>(filled), '#') +
                     std::string(static_cast<size_t>(width - filled), '.') + "] ";
  char pct[8];
  std::snprintf(pct, sizeof pct, "%3d %%", Percent(done, total));
  line += pct;
  line += "  " + std::to_string(done) + "/" + std::to_string(total) + " " + unit;
  const double left = SecondsLeft(done, total, elapsed_s);
  if (left >= 0.0) line += "  " + Clock(left) + " left";
  return line;
}

std::string ProgressLine(const std::string& label, int64_t done, int64_t total, const std::string& unit,
                         double elapsed_s) {
  if (total <= 0) return label + ": " + std::to_string(done) + " " + unit + " so far";
  std::string line = label + ": " + std::to_string(done) + " of " + std::to_string(total) + " " + unit + " (" +
                     std::to_string(Percent(done, total)) + " %)";
  const double left = SecondsLeft(done, total, elapsed_s);
  if (left >= 0.0) line += ", about " + Roughly(left) + " left";
  return line;
}

Progress::Progress(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), next_s_(QuietSeconds()) {
  SetProgress(DoneText());
}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(show_);
  if (shown_ && tty_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
}

std::string Progress::DoneText() const {
  const int64_t d = done(), t = total();
  return t > 0 ? std::to_string(d) + " of " + std::to_string(t) + " " + unit_ + " done"
               : std::to_string(d) + " " + unit_ + " done";
}

void Progress::Tick(int64_t done) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < next_s_.load(std::memory_order_relaxed)) return;
  std::unique_lock<std::mutex> lock(show_, std::try_to_lock);
  if (!lock.owns_lock() || elapsed < next_s_.load(std::memory_order_relaxed)) return;
  next_s_.store(elapsed + (tty_ ? kProgressBarS : kProgressLineS), std::memory_order_relaxed);
  SetProgress(DoneText());
  Show(done, elapsed);
}

void Progress::Show(int64_t done, double elapsed_s) {
  if (Quiet()) return;
  shown_ = true;
  if (tty_) {
    std::fprintf(stderr, "\r%s\033[K", ProgressBar(label_, done, total(), unit_, elapsed_s, kBarWidth).c_str());
  } else {
    std::fprintf(stderr, "%s\n", ProgressLine(label_, done, total(), unit_, elapsed_s).c_str());
  }
  std::fflush(stderr);
}

}  // namespace beams::cli
