// The firmware's decoder (paper section IV-C/D): edges latched by the capture module are
// grouped into windows by a timeout (4 bit durations, 0.44 deg), each window's burst and
// gap durations are classified into bits, complete code patterns are counted per code,
// bad durations are counted, and the window is accepted as one beacon or rejected
// (compound signal of several beacons, bad durations, or too short to identify).
// Phi_r and Phi_f are the first rising and last falling edge, Phi_b = (Phi_r + Phi_f)/2
// (eq. 7) and Phi_w = Phi_f - Phi_r (eq. 23). Works on simulated or recorded edges.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "code.h"

namespace beams {

// one edge of the receiver output, as latched by the capture module.
struct Edge {
  int64_t tick = 0;   // timer value, counted from the first zero-switch pass
  uint8_t level = 0;  // 1: rising (carrier appears), 0: falling
  bool operator==(const Edge&) const = default;
};

struct DecoderDef {
  double bit_ticks = 19.25;         // bit duration in timer ticks
  double timeout_ticks = 77.0;      // a gap longer than this ends a window
  double bit_tolerance = 0.4;       // in bits
  int min_code_hits = 1;            // complete patterns needed to accept
  double min_window_bits = 3.0;     // a window (Phi_w) narrower than this many bits is refused:
                                    // the shortest complete pattern of C1 (gap, burst, gap);
                                    // near the range limit the edges are noise. 0: off
  // the bit grid (docs/model.md "Bit grid"): every interior edge within grid_sigmas sigma of
  // the difference of two edges of its polarity plus one tick (the latch) of a whole number
  // of bits from the first interior edge of that polarity, widened by clock_drift_ppm of
  // the distance: a beacon's clock, not a burst train that happens to fit a code. 0: off.
  double grid_sigmas = 5.0;
  double rise_jitter_ticks = 0.375;   // sigma of an interior rising edge (0.6 us at 625 kHz)
  double fall_jitter_ticks = 0.1875;  // sigma of an interior falling edge (0.3 us)
  double clock_drift_ppm = 100.0;     // the largest error of a beacon's clock
  int steps_per_turn = 62400;       // ticks per turn
  double zero_reference_rad = 0.0;  // turret angle at tick 0 (robot frame)
  std::vector<Code> codes;          // the code table; a detection's id indexes it

  bool Validate(std::string* why) const;
};

enum class DetectionStatus {
  kAccepted,      // one code, no bad duration
  kCompound,      // patterns of two or more codes (beacons overlapping, Figure 11)
  kBadDuration,   // a burst or gap that fits no code
  kUnknown,       // too short to hold a complete pattern, or fewer than min_code_hits
  kInconsistent,  // one code's patterns, but the window fits that code at no single phase
                  // (e.g. a second beacon hidden in a long merged burst)
  kNarrow,        // Phi_w below DecoderDef::min_window_bits: too weak a signal to trust
  kOffGrid,       // one code at one phase, but an interior edge is off the bit grid: no
                  // beacon's clock (an IR source whose bursts happen to fit a code)
};
const char* ToString(DetectionStatus status);

struct Detection {
  int64_t tick_r = 0;          // first rising edge
  int64_t tick_f = 0;          // last falling edge
  double phi_r_rad = 0.0;      // in [0, 2 pi), robot frame
  double phi_f_rad = 0.0;
  double phi_b_rad = 0.0;      // (Phi_r + Phi_f) / 2, computed on ticks (wrap-safe)
  double phi_w_rad = 0.0;      // Phi_f - Phi_r
  int id = -1;                 // index into DecoderDef::codes when accepted
  DetectionStatus status = DetectionStatus::kUnknown;
  int bursts = 0;
  int bad_durations = 0;
  std::vector<int> code_hits;  // per code of the table
  std::string reason;          // one line for humans when rejected
};

// streaming decoder: Push edges in time order, completed windows come out.
class Decoder {
 public:
  explicit Decoder(DecoderDef def);

  // one edge; a repeated level or a tick earlier than the last is ignored and counted.
  void Push(const Edge& edge, std::vector<Detection>* out) {
    if (edge.tick < last_tick_ || edge.level > 1 || edge.level == last_level_) {
      ++ignored_;
      return;
    }
    if (edge.level == 1 && !edges_.empty() && static_cast<double>(edge.tick - last_tick_) > def_.timeout_ticks) {
      Close(out);
    }
    edges_.push_back(edge.tick);
    last_tick_ = edge.tick;
    last_level_ = edge.level;
  }
  // no edge will come before `tick`: close the open window if its timeout has passed.
  void AdvanceTo(int64_t tick, std::vector<Detection>* out);
  // close the open window (end of stream).
  void Flush(std::vector<Detection>* out);

  int64_t ignored_edges() const { return ignored_; }
  const DecoderDef& def() const { return def_; }

  // angle of a tick, robot frame, [0, 2 pi); the tick's centre is used.
  double TickAngle_rad(double tick) const;

 private:
  void Close(std::vector<Detection>* out);
  Detection Analyse();
  // a duration in ticks as a whole number of bits, 0 when it fits none (a table look-up).
  int Classify(int64_t ticks) const {
    if (ticks >= 0 && ticks < static_cast<int64_t>(bits_of_ticks_.size())) return bits_of_ticks_[static_cast<size_t>(ticks)];
    return ClassifyTicks(ticks);
  }
  int ClassifyTicks(int64_t ticks) const;
  // the largest distance of an interior edge from its polarity's bit grid beyond what
  // DecoderDef allows, in bits (<= 0: every edge on the grid); *at_bits: where it is, from
  // the window's first edge, *allowed_bits: the tolerance it exceeds.
  double OffGrid_bits(size_t bursts, double* at_bits, double* allowed_bits) const;

  // a gap, the burst after it and the next gap, at `offset` in the runs of `code`.
  struct Pattern {
    int gap_before = 0, burst = 0, gap_after = 0;
    int code = 0;
    size_t offset = 0;
  };

  DecoderDef def_;
  std::vector<std::vector<Run>> code_runs_;
  std::vector<Pattern> patterns_;        // grouped by burst length, table order within
  std::vector<uint32_t> burst_first_;    // patterns_ of burst length b: [first[b], first[b + 1])
  std::vector<int32_t> bits_of_ticks_;   // Classify of every duration below its size
  // the bit-grid tolerance of falling [0] and rising [1] edges, in bits, before drift.
  double grid_tolerance_bits_[2] = {0.0, 0.0};
  std::vector<int64_t> edges_;  // r1 f1 r2 f2 ... of the open window
  int last_level_ = 0;
  int64_t last_tick_ = INT64_MIN;
  int64_t ignored_ = 0;
  bool has_constant_code_ = false;
  // scratch buffers of Analyse, kept to avoid allocations.
  std::vector<Run> runs_;
  std::vector<std::pair<int, size_t>> candidates_;
};

// decode a whole edge sequence.
std::vector<Detection> DecodeAll(const DecoderDef& def, const std::vector<Edge>& edges);

}  // namespace beams
