#include "decoder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "units.h"

namespace beams {

namespace {

// std::nearbyint(x) in the default rounding mode (ties to even), without the library call
// (baseline x86-64 has no rounding instruction): below 2^51 adding 1.5 * 2^52 rounds x.
inline double NearestWhole(double x) {
  constexpr double kShift = 0x1.8p52;
  return std::abs(x) < 0x1p51 ? (x + kShift) - kShift : std::nearbyint(x);
}

// a run length in bits, or 0 when the duration fits no whole number of bits.
int ClassifyBits(double duration_ticks, double bit_ticks, double tolerance) {
  const double n = std::nearbyint(duration_ticks / bit_ticks);
  if (n < 1.0 || std::abs(duration_ticks - n * bit_ticks) > tolerance * bit_ticks) return 0;
  return static_cast<int>(std::min(n, 1e6));
}

// true if the whole window is one stretch of the code: the complete runs follow the code's
// runs from one phase, and the truncated first and last bursts are no longer than the runs
// they cut.
bool FitsOnePhase(const std::vector<Run>& code, const std::vector<Run>& runs, double first_ticks, double last_ticks,
                  double bit_ticks, double tolerance) {
  const size_t m = code.size();
  for (size_t j = 0; j < m; ++j) {
    if (code[j].on) continue;
    bool fits = true;
    size_t k = j;  // (j + t) mod m
    for (size_t t = 0; t < runs.size() && fits; ++t) {
      fits = code[k] == runs[t];
      if (++k == m) k = 0;
    }
    if (!fits) continue;
    const Run& before = code[j == 0 ? m - 1 : j - 1];
    const Run& after = code[k];
    if (first_ticks <= (before.bits + tolerance) * bit_ticks && last_ticks <= (after.bits + tolerance) * bit_ticks)
      return true;
  }
  return false;
}

// fmod(x, steps) for 0 <= x < 2^52 and a whole number of steps, exactly (fmod is exact; so
// are the integer remainder and the split of x into its whole and fractional parts).
double TurnRemainder(double x, int steps) {
  const int64_t whole = static_cast<int64_t>(x);
  return static_cast<double>(whole % steps) + (x - static_cast<double>(whole));
}

}  // namespace

bool DecoderDef::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(bit_ticks >= 2.0) || !std::isfinite(bit_ticks)) return fail("bit_ticks must be >= 2");
  if (!(timeout_ticks > bit_ticks) || !std::isfinite(timeout_ticks)) return fail("timeout_ticks must exceed bit_ticks");
  if (!(bit_tolerance > 0.0 && bit_tolerance < 0.5)) return fail("bit_tolerance must be in (0, 0.5)");
  if (min_code_hits < 1) return fail("min_code_hits must be >= 1");
  if (!(min_window_bits >= 0.0) || !std::isfinite(min_window_bits)) return fail("min_window_bits must be >= 0");
  if (!(grid_sigmas >= 0.0 && grid_sigmas <= 1000.0)) return fail("grid_sigmas must be in [0, 1000] (0: off)");
  if (!(rise_jitter_ticks >= 0.0 && fall_jitter_ticks >= 0.0) || !std::isfinite(rise_jitter_ticks + fall_jitter_ticks))
    return fail("rise_jitter_ticks and fall_jitter_ticks must be finite and >= 0");
  if (!(clock_drift_ppm >= 0.0 && clock_drift_ppm <= 1e5)) return fail("clock_drift_ppm must be in [0, 1e5]");
  if (steps_per_turn < 1) return fail("steps_per_turn must be >= 1");
  if (codes.empty()) return fail("the code table is empty");
  return CheckFamilyDistinct(codes, why);
}

const char* ToString(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::kAccepted: return "accepted";
    case DetectionStatus::kCompound: return "compound";
    case DetectionStatus::kBadDuration: return "bad_duration";
    case DetectionStatus::kUnknown: return "unknown";
    case DetectionStatus::kInconsistent: return "inconsistent";
    case DetectionStatus::kNarrow: return "narrow";
    case DetectionStatus::kOffGrid: return "off_grid";
  }
  return "unknown";
}

Decoder::Decoder(DecoderDef def) : def_(std::move(def)) {
  int longest_run = 1;
  for (const Code& c : def_.codes) {
    code_runs_.push_back(CyclicRuns(c));
    if (code_runs_.back().size() == 1) has_constant_code_ = true;
    for (const Run& r : code_runs_.back()) longest_run = std::max(longest_run, r.bits);
  }
  // every (gap, burst, gap) stretch of every code, for the first look-up of a burst,
  // grouped by burst length (table order kept within a group).
  std::vector<Pattern> all;
  for (size_t c = 0; c < code_runs_.size(); ++c) {
    const std::vector<Run>& cr = code_runs_[c];
    if (cr.size() < 2) continue;
    for (size_t j = 0; j < cr.size(); ++j)
      if (!cr[j].on)
        all.push_back(Pattern{cr[j].bits, cr[(j + 1) % cr.size()].bits, cr[(j + 2) % cr.size()].bits,
                              static_cast<int>(c), j});
  }
  burst_first_.assign(static_cast<size_t>(longest_run) + 2, 0);
  for (const Pattern& pat : all) ++burst_first_[static_cast<size_t>(pat.burst) + 1];
  for (size_t b = 1; b < burst_first_.size(); ++b) burst_first_[b] += burst_first_[b - 1];
  patterns_.resize(all.size());
  std::vector<uint32_t> next(burst_first_.begin(), burst_first_.end() - 1);
  for (const Pattern& pat : all) patterns_[next[static_cast<size_t>(pat.burst)]++] = pat;
  // durations up to a little beyond the longest run, classified once.
  const double covered_ticks = std::min((longest_run + 2.0) * def_.bit_ticks, 65536.0);
  bits_of_ticks_.resize(static_cast<size_t>(covered_ticks) + 1);
  for (size_t t = 0; t < bits_of_ticks_.size(); ++t) bits_of_ticks_[t] = ClassifyTicks(static_cast<int64_t>(t));
  // the difference of two edges: sqrt(2) sigma; two latched ticks: under one tick apart.
  for (bool rising : {false, true}) {
    const double sigma_ticks = rising ? def_.rise_jitter_ticks : def_.fall_jitter_ticks;
    grid_tolerance_bits_[rising] = (def_.grid_sigmas * std::sqrt(2.0) * sigma_ticks + 1.0) / def_.bit_ticks;
  }
  edges_.reserve(256);
}

int Decoder::ClassifyTicks(int64_t ticks) const {
  return ClassifyBits(static_cast<double>(ticks), def_.bit_ticks, def_.bit_tolerance);
}

double Decoder::OffGrid_bits(size_t bursts, double* at_bits, double* allowed_bits) const {
  // falling edges f1 .. f(n-1) and rising edges r2 .. rn (the first rise and the last fall
  // are the window's, moved by the AGC and the threshold noise): each polarity against its
  // first edge, so that a receiver that lengthens every burst moves no edge off its grid.
  double worst = -1.0;
  for (size_t first : {size_t{1}, size_t{2}}) {
    const double tolerance = grid_tolerance_bits_[first == 2];
    const size_t last = first == 1 ? 2 * bursts - 3 : 2 * bursts - 2;
    for (size_t k = first + 2; k <= last; k += 2) {
      const double bits = static_cast<double>(edges_[k] - edges_[first]) / def_.bit_ticks;
      const double allowed = tolerance + 1e-6 * def_.clock_drift_ppm * bits;
      const double off = std::abs(bits - NearestWhole(bits)) - allowed;
      if (off > worst) {
        worst = off;
        *at_bits = static_cast<double>(edges_[k] - edges_[0]) / def_.bit_ticks;
        *allowed_bits = allowed;
      }
    }
  }
  return worst;
}

double Decoder::TickAngle_rad(double tick) const {
  const double steps = def_.steps_per_turn;
  const double x = tick + 0.5;
  const double in_turn = x >= 0.0 && x < 0x1p52 ? TurnRemainder(x, def_.steps_per_turn) : std::fmod(x, steps);
  return WrapTwoPi(def_.zero_reference_rad + kTwoPi * in_turn / steps);
}

void Decoder::AdvanceTo(int64_t tick, std::vector<Detection>* out) {
  if (!edges_.empty() && last_level_ == 0 && static_cast<double>(tick - last_tick_) > def_.timeout_ticks) Close(out);
}

void Decoder::Flush(std::vector<Detection>* out) {
  if (!edges_.empty()) Close(out);
  last_level_ = 0;
}

void Decoder::Close(std::vector<Detection>* out) {
  // a window still open (rise without fall) at the end of the stream loses that rise.
  if (edges_.size() % 2 == 1) edges_.pop_back();
  if (!edges_.empty()) out->push_back(Analyse());
  edges_.clear();
}

Detection Decoder::Analyse() {
  Detection d;
  const size_t n = edges_.size() / 2;  // bursts
  d.bursts = static_cast<int>(n);
  d.tick_r = edges_.front();
  d.tick_f = edges_.back();
  d.phi_r_rad = TickAngle_rad(static_cast<double>(d.tick_r));
  d.phi_f_rad = TickAngle_rad(static_cast<double>(d.tick_f));
  d.phi_b_rad = TickAngle_rad(0.5 * (static_cast<double>(d.tick_r) + static_cast<double>(d.tick_f)));
  d.phi_w_rad = kTwoPi * static_cast<double>(d.tick_f - d.tick_r) / def_.steps_per_turn;
  d.code_hits.assign(def_.codes.size(), 0);

  // the complete runs: every gap, and every burst but the first and last (truncated).
  std::vector<Run>& runs = runs_;
  runs.clear();
  for (size_t k = 0; k + 1 < n; ++k) {
    if (k > 0) runs.push_back(Run{true, Classify(edges_[2 * k + 1] - edges_[2 * k])});
    runs.push_back(Run{false, Classify(edges_[2 * k + 2] - edges_[2 * k + 1])});
  }
  for (const Run& r : runs) d.bad_durations += r.bits == 0 ? 1 : 0;

  // each complete burst with its two gaps, grown forward until one code is left.
  std::vector<std::pair<int, size_t>>& candidates = candidates_;
  auto distinct_codes = [&] {
    int first = -1, count = 0;
    for (const auto& cand : candidates)
      if (cand.first != first) {
        first = cand.first;
        ++count;
      }
    return count;
  };
  for (size_t p = 1; p + 1 < runs.size(); p += 2) {
    if (runs[p - 1].bits == 0 || runs[p].bits == 0 || runs[p + 1].bits == 0) continue;
    // the (gap, burst, gap) patterns of the table with this burst length, precomputed.
    candidates.clear();
    const size_t burst = static_cast<size_t>(runs[p].bits);
    if (burst + 1 < burst_first_.size()) {
      for (uint32_t k = burst_first_[burst]; k < burst_first_[burst + 1]; ++k) {
        const Pattern& pat = patterns_[k];
        if (pat.gap_before == runs[p - 1].bits && pat.gap_after == runs[p + 1].bits)
          candidates.emplace_back(pat.code, pat.offset);
      }
    }
    // more runs only while two codes are left.
    for (size_t length = 3; distinct_codes() > 1 && p - 1 + length < runs.size() && runs[p - 1 + length].bits != 0;
         ++length) {
      const Run& want = runs[p - 1 + length];
      std::erase_if(candidates, [&](const std::pair<int, size_t>& cand) {
        const std::vector<Run>& cr = code_runs_[static_cast<size_t>(cand.first)];
        return !(cr[(cand.second + length) % cr.size()] == want);
      });
    }
    const int codes_left = distinct_codes();
    if (codes_left == 0) ++d.bad_durations;
    else if (codes_left == 1) ++d.code_hits[static_cast<size_t>(candidates.front().first)];
  }
  // a lone burst is the constant code, if the table has one.
  if (n == 1 && has_constant_code_) {
    for (size_t c = 0; c < code_runs_.size(); ++c)
      if (code_runs_[c].size() == 1) d.code_hits[c] = 1;
  }

  int seen = 0, best = -1;
  for (size_t c = 0; c < d.code_hits.size(); ++c)
    if (d.code_hits[c] > 0) {
      ++seen;
      best = static_cast<int>(c);
    }
  const double window_bits = static_cast<double>(d.tick_f - d.tick_r) / def_.bit_ticks;
  if (window_bits < def_.min_window_bits) {
    d.status = DetectionStatus::kNarrow;
    char text[96];
    std::snprintf(text, sizeof text, "window of %.3g bits, under the %.3g bits trusted", window_bits,
                  def_.min_window_bits);
    d.reason = text;
  } else if (seen >= 2) {
    d.status = DetectionStatus::kCompound;
    d.reason = "patterns of " + std::to_string(seen) + " codes in one window";
  } else if (d.bad_durations > 0) {
    d.status = DetectionStatus::kBadDuration;
    d.reason = std::to_string(d.bad_durations) + " duration(s) fit no code";
  } else if (seen == 0 || d.code_hits[static_cast<size_t>(best)] < def_.min_code_hits) {
    d.status = DetectionStatus::kUnknown;
    d.reason = "too short: " + std::to_string(seen == 0 ? 0 : d.code_hits[static_cast<size_t>(best)]) +
               " complete pattern(s), " + std::to_string(def_.min_code_hits) + " needed";
  } else if (n >= 2 && !FitsOnePhase(code_runs_[static_cast<size_t>(best)], runs,
                                     static_cast<double>(edges_[1] - edges_[0]),
                                     static_cast<double>(edges_[2 * n - 1] - edges_[2 * n - 2]), def_.bit_ticks,
                                     def_.bit_tolerance)) {
    d.status = DetectionStatus::kInconsistent;
    d.reason = "fits " + def_.codes[static_cast<size_t>(best)].name + " at no single phase (overlapping beacons?)";
  } else if (double at_bits = 0.0, allowed_bits = 0.0;
             def_.grid_sigmas > 0.0 && n >= 3 && OffGrid_bits(n, &at_bits, &allowed_bits) > 0.0) {
    d.status = DetectionStatus::kOffGrid;
    char text[160];
    std::snprintf(text, sizeof text, "fits %s, but the edge %.3g bits into the window is off its bit grid by over %.3g bits",
                  def_.codes[static_cast<size_t>(best)].name.c_str(), at_bits, allowed_bits);
    d.reason = text;
  } else {
    d.status = DetectionStatus::kAccepted;
    d.id = best;
  }
  return d;
}

std::vector<Detection> DecodeAll(const DecoderDef& def, const std::vector<Edge>& edges) {
  Decoder decoder(def);
  std::vector<Detection> out;
  for (const Edge& e : edges) decoder.Push(e, &out);
  decoder.Flush(&out);
  return out;
}

}  // namespace beams
