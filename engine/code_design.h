// The code designer (paper section IV-D, constraints 1-5, eq. 6, and the bound of eq. 22):
// every loop (code up to rotation and repetition) whose bursts and gaps meet the receiver's
// limits and the paper's rules (no two consecutive zeros, one OFF duration), the bits a
// window needs to identify a beacon of a family with the firmware's decoder, and the
// exhaustive Pareto front of families of N codes over (worst bound p0 phi0^2 / 6, bits
// needed): whether the paper's C_i family is optimal among codes up to a length.
//
// A code is a cyclic sequence of ON runs a_1..a_m, each followed by an OFF run of g bits.
// Identification (decoder.h): a window is decoded from its second burst on (the first is
// truncated); a pattern starts at a complete gap and grows run by run until one code of the
// family is left, at least gap-burst-gap. The worst window for the pattern starting at OFF run
// j begins just inside the OFF run before burst a_{j-1}; it needs g + a_{j-1} + (the
// pattern's bits, up to the end of a gap: a burst is complete only once the gap after it
// ends) and a little more to see the next rise. The bits needed by a code are the
// worst over j, those of a family the worst over its codes. Because a pattern unique against
// each other code is unique against all of them, the family's need is the largest pairwise
// need: the search is a clique search on a graph of codes, fast and exhaustive.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/onboard/code.h"
#include "engine/progress.h"

namespace beams {

struct CodeRules {
  double bit_s = 30.8e-6;       // bit duration (IV-D)
  double min_burst_s = 22e-6;   // TSOP7000 burst limits (IV-D, 1)
  double max_burst_s = 500e-6;
  double min_gap_s = 26e-6;     // TSOP7000 minimum gap
  int max_off_bits = 1;         // the paper's rule: no two consecutive zeros (IV-D, 3)
  int max_length_bits = 12;     // longest primitive code considered
  // families needing more bits than the smallest window holds identify nobody at the range
  // limit: the front stops there (V-A: about 20 bits at the maximum range); 0: no limit.
  int max_window_bits = 0;

  bool Validate(std::string* why) const;
  int min_on_bits() const;      // shortest burst allowed, in bits
  int max_on_bits() const;
  int min_off_bits() const;     // shortest gap allowed (>= 1)
};

// one loop that meets the rules: its primitive code (lexicographically smallest ON-run
// rotation, starting with a burst) and its statistics.
struct CandidateCode {
  Code code;                  // bits, primitive, starting with its burst a_1
  std::vector<int> on_runs;   // a_1..a_m
  int off_bits = 1;           // g, the same for every gap
  double p0 = 0.0;            // share of zeros
  double bound_rad2 = 0.0;    // p0 phi0^2 / 6 (eq. 22)
  int bits_alone = 0;         // bits needed when it is the only code
};

// every loop meeting the rules, sorted by bound then length then bits.
std::vector<CandidateCode> EnumerateCodes(const CodeRules& rules, double omega_rad_per_s);

// the candidate form of any code; false and *why when it breaks a rule (each problem on its
// own line, e.g. a burst too long for the receiver).
bool DescribeCode(const Code& code, const CodeRules& rules, double omega_rad_per_s, CandidateCode* out,
                  std::string* why);

// bits a window needs to identify `code` among `others` (besides itself); -1 when never
// (the same loop as one of them).
int IdentifyBits(const CandidateCode& code, const std::vector<const CandidateCode*>& others);

// the family's need: its worst code; -1 when two codes are the same loop.
int FamilyIdentifyBits(const std::vector<CandidateCode>& family);

// one family of the front.
struct FamilyDesign {
  std::vector<CandidateCode> codes;
  double max_bound_rad2 = 0.0;   // the worst code's bound
  double mean_bound_rad2 = 0.0;
  int bits = 0;                  // bits needed to identify any of its beacons
};

struct DesignResult {
  bool ok = false;
  std::string message;
  int beacons = 0;
  int64_t candidates = 0;            // loops meeting the rules
  int64_t pairs_evaluated = 0;
  std::vector<FamilyDesign> front;   // Pareto front: bound up, bits down (one witness each)
  // the paper's family C_i = [1^i 0 1^(2N-i) 0] of `beacons` codes, when it meets the rules
  // and fits the length (its C_N is the loop 1^N 0, of N + 1 bits).
  bool paper_considered = false;
  FamilyDesign paper;
  bool paper_optimal = false;        // no family is better in one criterion and no worse in the other
  std::vector<FamilyDesign> better;  // front families that dominate the paper's
  int64_t paper_rivals = 0;          // other families with the paper's bound and bits (0: unique)
  bool stopped = false;              // the progress callback asked to stop: the front is partial
};

// the exhaustive front for families of `beacons` codes whose primitive length is at most
// rules.max_length_bits. `progress` (engine/progress.h) counts the pairs among the candidate
// codes of the bound levels searched (the pair tests are most of the work); when it returns false the search ends with the front so far
// (the levels of larger bounds and the paper's comparison are skipped).
DesignResult DesignFamilies(int beacons, const CodeRules& rules, double omega_rad_per_s, const ProgressFn& progress = {});

}  // namespace beams
