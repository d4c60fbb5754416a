#include "code.h"

#include <algorithm>

namespace beams {

Code FamilyCode(int i, int nc) {
  Code code;
  code.name = std::string("C").append(std::to_string(i));
  code.bits.insert(code.bits.end(), static_cast<size_t>(i), 1);
  code.bits.push_back(0);
  code.bits.insert(code.bits.end(), static_cast<size_t>(2 * nc - i), 1);
  code.bits.push_back(0);
  return code;
}

std::vector<Code> CodeFamily(int nc) {
  std::vector<Code> codes;
  for (int i = 1; i <= nc; ++i) codes.push_back(FamilyCode(i, nc));
  return codes;
}

std::optional<Code> NamedCode(std::string_view name) {
  std::string why;
  std::optional<Code> code;
  if (name == "Ck") code = ParseCode("1", &why);
  if (name == "C5") code = ParseCode("111110111110", &why);
  if (name == "C5b") code = ParseCode("11111001111100", &why);
  if (name == "C5c") code = ParseCode("1111100011111000", &why);
  if (code) code->name = std::string(name);
  return code;
}

std::optional<Code> ParseCode(std::string_view text, std::string* why) {
  Code code;
  code.name = std::string(text);
  for (char c : text) {
    if (c != '0' && c != '1') {
      if (why) *why = "a code is a string of 0 and 1, found '" + std::string(text) + "'";
      return std::nullopt;
    }
    code.bits.push_back(c == '1' ? 1 : 0);
  }
  if (std::find(code.bits.begin(), code.bits.end(), 1) == code.bits.end()) {
    if (why) *why = "a code needs at least one 1 bit, found '" + std::string(text) + "'";
    return std::nullopt;
  }
  return code;
}

std::optional<Code> CodeFromText(std::string_view text, std::string* why) {
  if (auto named = NamedCode(text)) return named;
  return ParseCode(text, why);
}

std::string BitString(const Code& code) {
  std::string s;
  for (uint8_t b : code.bits) s.push_back(b ? '1' : '0');
  return s;
}

std::vector<Run> CyclicRuns(const Code& code) {
  const size_t n = code.bits.size();
  // start at an ON bit preceded by an OFF bit; a constant code has one run.
  size_t start = n;
  for (size_t k = 0; k < n; ++k) {
    if (code.bits[k] == 1 && code.bits[(k + n - 1) % n] == 0) {
      start = k;
      break;
    }
  }
  if (start == n) return {Run{true, static_cast<int>(n)}};
  std::vector<Run> runs;
  for (size_t m = 0; m < n; ++m) {
    const bool on = code.bits[(start + m) % n] == 1;
    if (runs.empty() || runs.back().on != on) runs.push_back(Run{on, 0});
    ++runs.back().bits;
  }
  return runs;
}

namespace {

// true if the first n bits at b are a rotation of the first n at a.
bool IsRotation(const uint8_t* a, const uint8_t* b, size_t n) {
  // codes of 0 and 1 up to 64 bits as words (bit m of a word is bit m of the code): a
  // rotation is two shifts. Others byte by byte.
  uint64_t wa = 0, wb = 0;
  bool binary = n <= 64;
  for (size_t m = 0; m < n && binary; ++m) {
    binary = a[m] <= 1 && b[m] <= 1;
    wa |= static_cast<uint64_t>(a[m] & 1u) << m;
    wb |= static_cast<uint64_t>(b[m] & 1u) << m;
  }
  if (binary) {
    if (n > 0 && wa == wb) return true;
    const uint64_t mask = n == 64 ? ~uint64_t{0} : (uint64_t{1} << n) - 1;
    for (size_t k = 1; k < n; ++k)
      if ((((wa >> k) | (wa << (n - k))) & mask) == wb) return true;
    return false;
  }
  for (size_t k = 0; k < n; ++k) {
    bool same = true;
    for (size_t m = 0, i = k; m < n && same; ++m, i = i + 1 == n ? 0 : i + 1) same = a[i] == b[m];
    if (same) return true;
  }
  return false;
}

// the length of the shortest prefix whose repetition is the bits.
size_t Period(const std::vector<uint8_t>& bits) {
  const size_t n = bits.size();
  for (size_t p = 1; p < n; ++p) {
    if (n % p != 0) continue;
    bool periodic = true;
    for (size_t m = p; m < n && periodic; ++m) periodic = bits[m] == bits[m - p];
    if (periodic) return p;
  }
  return n;
}

}  // namespace

bool IsRotation(const Code& a, const Code& b) {
  return b.bits.size() == a.bits.size() && IsRotation(a.bits.data(), b.bits.data(), a.bits.size());
}

bool HasSelfRotation(const Code& code) {
  const size_t n = code.bits.size();
  for (size_t k = 1; k < n; ++k) {
    bool same = true;
    for (size_t m = 0; m < n && same; ++m) same = code.bits[(m + k) % n] == code.bits[m];
    if (same) return true;
  }
  return false;
}

Code PrimitiveCode(const Code& code) {
  Code root;
  root.name = code.name;
  root.bits.assign(code.bits.begin(), code.bits.begin() + static_cast<std::ptrdiff_t>(Period(code.bits)));
  return root;
}

bool SameInLoop(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  // of one length, a rotation of the whole is one of the primitive codes (and has its period).
  if (a.size() == b.size()) return IsRotation(a.data(), b.data(), a.size());
  const size_t p = Period(a);
  return Period(b) == p && IsRotation(a.data(), b.data(), p);
}

bool SameInLoop(const Code& a, const Code& b) { return SameInLoop(a.bits, b.bits); }

bool CheckFamilyDistinct(const std::vector<Code>& codes, std::string* why, std::string* note) {
  for (size_t i = 0; i < codes.size(); ++i) {
    if (note && codes[i].bits.size() > 1 && HasSelfRotation(codes[i])) {
      *note += "code " + codes[i].name + " (" + BitString(codes[i]) + ") equals one of its own rotations: it is " +
               BitString(PrimitiveCode(codes[i])) + " repeated. ";
    }
    for (size_t j = i + 1; j < codes.size(); ++j) {
      if (SameInLoop(codes[i], codes[j])) {
        if (why) *why = "code " + codes[j].name + " (" + BitString(codes[j]) + ") emits the same loop as code " +
                        codes[i].name + " (" + BitString(codes[i]) + ")";
        return false;
      }
    }
  }
  return true;
}

CodeStats ComputeCodeStats(const Code& code) {
  CodeStats s;
  for (uint8_t b : code.bits) (b ? s.n1 : s.n0)++;
  s.p0 = static_cast<double>(s.n0) / static_cast<double>(s.n0 + s.n1);
  const std::vector<Run> runs = CyclicRuns(code);
  s.shortest_on_bits = s.n0 + s.n1;
  for (const Run& r : runs) {
    if (r.on) {
      s.longest_on_bits = std::max(s.longest_on_bits, r.bits);
      s.shortest_on_bits = std::min(s.shortest_on_bits, r.bits);
    } else if (s.off_run_bits == 0) {
      s.off_run_bits = r.bits;
    } else if (r.bits != s.off_run_bits) {
      s.equal_off_runs = false;
    }
  }
  return s;
}

double OffDuration_s(const CodeStats& stats, double bit_s) { return stats.off_run_bits * bit_s; }

double OffAngle_rad(const CodeStats& stats, double bit_s, double omega_rad_per_s) {
  return omega_rad_per_s * OffDuration_s(stats, bit_s);
}

}  // namespace beams
