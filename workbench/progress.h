// Progress of a long command on stderr (README.md "Progress"). Nothing is shown for the
// first kProgressQuietS seconds (BEAMS_PROGRESS_DELAY_S overrides it), so quick runs stay
// silent. After that, on a terminal, one
// bar is redrawn in place:
//
//   beams simulate [##########..........]  50 %  5000/10000 turns  0:04 left
//
// and, when stderr is a file or a pipe (a log, CI), a plain line every kProgressLineS:
//
//   beams simulate: 5000 of 10000 turns (50 %), about 4 s left
//
// `--quiet` (any command) silences both. What a Progress last counted is also the line an
// interrupt prints ("interrupted; ... 5000 of 10000 turns done"). Thread-safe: workers may
// call Add concurrently.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace beams::cli {

inline constexpr double kProgressQuietS = 2.0;  // nothing before this
inline constexpr double kProgressLineS = 5.0;   // plain lines this far apart
inline constexpr double kProgressBarS = 0.1;    // the bar is redrawn at most this often

// --quiet: no progress at all (set once by main).
void SetQuiet(bool quiet);
bool Quiet();

class Progress {
 public:
  // `label` starts each line ("beams simulate"), `unit` names what is counted ("turns");
  // total <= 0: unknown (a count without bar or ETA).
  Progress(std::string label, int64_t total, std::string unit);
  ~Progress();  // the bar is cleared
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Add(int64_t n = 1) { Tick(done_.fetch_add(n, std::memory_order_relaxed) + n); }
  void Set(int64_t done) {
    done_.store(done, std::memory_order_relaxed);
    Tick(done);
  }
  // a total known only once the work has begun (0: unknown).
  void SetTotal(int64_t total) { total_.store(total, std::memory_order_relaxed); }
  int64_t done() const { return done_.load(std::memory_order_relaxed); }
  int64_t total() const { return total_.load(std::memory_order_relaxed); }
  // "5000 of 10000 turns done" (the interrupt line and partial summaries).
  std::string DoneText() const;

 private:
  void Tick(int64_t done);
  void Show(int64_t done, double elapsed_s);

  std::string label_, unit_;
  std::atomic<int64_t> total_{0};
  std::atomic<int64_t> done_{0};
  bool tty_ = false;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
  std::atomic<double> next_s_{0.0};  // the next time anything is shown
  std::mutex show_;
};

// the text of a progress line, for tests: elapsed and done give the rate, hence the ETA.
std::string ProgressBar(const std::string& label, int64_t done, int64_t total, const std::string& unit,
                        double elapsed_s, int width);
std::string ProgressLine(const std::string& label, int64_t done, int64_t total, const std::string& unit,
                         double elapsed_s);

}  // namespace beams::cli
