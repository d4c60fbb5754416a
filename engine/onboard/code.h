// Beacon codes (paper section IV-D, eq. 6 and section VI-B): the family
// C_i = [1^i 0 1^(2Nc-i) 0], user codes, loop distinctness, and the code statistics
// p0 (share of zeros), T0 (OFF duration) and phi0 = omega * T0 (eq. 8).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace beams {

// one period of a code, emitted in a loop; bits are 0 (no carrier) or 1 (carrier).
struct Code {
  std::string name;           // e.g. "C3", "C5b", or the bit string of a user code
  std::vector<uint8_t> bits;  // one period, at least one 1
};

// a run of equal bits in the cyclic code: `on` carrier or not, `bits` long.
struct Run {
  bool on = true;
  int bits = 0;
  bool operator==(const Run&) const = default;
};

// C_i of a family of nc codes (1 <= i <= nc).
Code FamilyCode(int i, int nc);
std::vector<Code> CodeFamily(int nc);

// the paper's test codes: "Ck" (no OFF period), "C5", "C5b", "C5c"; nullopt if unknown.
std::optional<Code> NamedCode(std::string_view name);

// a bit string such as "111110111110"; nullopt (and *why) if not only 0/1 or no 1 at all.
std::optional<Code> ParseCode(std::string_view text, std::string* why);

// a named code or a bit string.
std::optional<Code> CodeFromText(std::string_view text, std::string* why);

std::string BitString(const Code& code);

// the cyclic runs of a code, starting at the first ON run that follows an OFF run
// (a constant code gives one ON run). Adjacent runs alternate on/off.
std::vector<Run> CyclicRuns(const Code& code);

// true if b is a rotation of a (same length, cyclic shift).
bool IsRotation(const Code& a, const Code& b);

// true if a rotation by 0 < k < n gives the code back ("0101" is such a code).
bool HasSelfRotation(const Code& code);

// the shortest prefix whose repetition is the code: C5 = "111110111110" is "111110" twice.
Code PrimitiveCode(const Code& code);

// true if the two codes emit the same signal in a loop: their primitive codes are
// rotations of each other ("0101" and "1010", but also "111110" and "111110111110").
bool SameInLoop(const Code& a, const Code& b);
bool SameInLoop(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b);  // the same, on bits

// the loop-emission check of section IV-D, 2 for a family: no two codes are the same in a
// loop. Returns false and sets *why naming the codes. A code that equals one of its own
// rotations (the paper's C_Nc does) is allowed: *note names it when not null.
bool CheckFamilyDistinct(const std::vector<Code>& codes, std::string* why, std::string* note = nullptr);

// statistics of section VI-B for one code.
struct CodeStats {
  int n0 = 0;                  // number of 0 bits in a period
  int n1 = 0;                  // number of 1 bits
  double p0 = 0.0;             // n0 / (n0 + n1)
  int off_run_bits = 0;        // length of the OFF runs in bits (0 if no OFF run)
  bool equal_off_runs = true;  // the theory assumes all OFF runs have one duration
  int longest_on_bits = 0;     // longest ON run (cyclic)
  int shortest_on_bits = 0;    // shortest ON run (cyclic)
};
CodeStats ComputeCodeStats(const Code& code);

// T0 = off_run_bits * bit duration; phi0 = omega * T0 (eq. 8).
double OffDuration_s(const CodeStats& stats, double bit_s);
double OffAngle_rad(const CodeStats& stats, double bit_s, double omega_rad_per_s);

}  // namespace beams
