#include "engine/code_design.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "engine/number_format.h"
#include "engine/statistics.h"

namespace beams {

namespace {

// the runs of a code from gap j on: g, a_j, g, a_{j+1}, ... (r-th run).
int RunAt(const CandidateCode& c, size_t j, size_t r) {
  if (r % 2 == 0) return c.off_bits;
  return c.on_runs[(j + r / 2) % c.on_runs.size()];
}

// true if the k runs of `c` from gap j occur in `d` from some gap. Every gap of a code has
// its one length, so the gaps match when the codes' gaps do; the bursts are the odd runs.
bool OccursIn(const CandidateCode& c, size_t j, size_t k, const CandidateCode& d) {
  if (c.off_bits != d.off_bits) return false;
  const size_t mc = c.on_runs.size(), md = d.on_runs.size();
  for (size_t s = 0; s < md; ++s) {
    bool same = true;
    size_t ic = j, id = s;
    for (size_t r = 1; r < k && same; r += 2) {
      same = c.on_runs[ic] == d.on_runs[id];
      if (++ic == mc) ic = 0;
      if (++id == md) id = 0;
    }
    if (same) return true;
  }
  return false;
}

// true if `runs` is strictly smaller than each of its proper rotations (a Lyndon word).
bool IsLyndon(const std::vector<int>& runs) {
  const size_t n = runs.size();
  for (size_t k = 1; k < n; ++k) {
    for (size_t m = 0; m < n; ++m) {
      const int a = runs[m], b = runs[(m + k) % n];
      if (a < b) break;
      if (a > b) return false;
      if (m + 1 == n) return false;  // equal: periodic
    }
  }
  return true;
}

CandidateCode MakeCandidate(const std::vector<int>& on_runs, int off_bits, const CodeRules& rules, double omega) {
  CandidateCode c;
  c.on_runs = on_runs;
  c.off_bits = off_bits;
  for (int a : on_runs) {
    c.code.bits.insert(c.code.bits.end(), static_cast<size_t>(a), 1);
    c.code.bits.insert(c.code.bits.end(), static_cast<size_t>(off_bits), 0);
  }
  c.code.name = BitString(c.code);
  const CodeTheory t = ComputeCodeTheory(c.code, rules.bit_s, omega);
  c.p0 = t.p0;
  c.bound_rad2 = t.var_b_max_rad2;
  c.bits_alone = IdentifyBits(c, {});
  return c;
}

bool SameBound(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

// clique search over candidates: families of n codes whose pairwise needs are at most
// `bits`. Candidates are visited in bound order, so the first family found has low bounds.
class FamilySearch {
 public:
  FamilySearch(const std::vector<CandidateCode>& codes, int64_t* pairs) : codes_(codes), pairs_(pairs) {
    // a dense triangle of needs (one byte each) while it stays small, else a hash map.
    if (codes.size() <= kDenseCodes) dense_.assign(codes.size() * (codes.size() + 1) / 2, kUnknown);
  }

  // the pairwise need of two codes (cached); kNever when never identifiable.
  int PairBits(size_t i, size_t j) {
    if (i > j) std::swap(i, j);
    uint8_t* slot = dense_.empty() ? nullptr : &dense_[j * (j + 1) / 2 + i];
    if (slot && *slot != kUnknown) return *slot;
    const uint64_t key = (static_cast<uint64_t>(i) << 32) | j;
    if (!slot) {
      auto it = cache_.find(key);
      if (it != cache_.end()) return it->second;
    }
    ++*pairs_;
    const int a = IdentifyBits(codes_[i], {&codes_[j]});
    const int b = IdentifyBits(codes_[j], {&codes_[i]});
    const int need = (a < 0 || b < 0) ? kNever : std::min(std::max(a, b), kNever - 1);  // beyond any window's bits
    if (slot) *slot = static_cast<uint8_t>(need);
    else cache_.emplace(key, need);
    return need;
  }

  // families of n among the codes with bound <= max_bound needing <= bits; stops after
  // `limit` families (found ones go to *families, at most `keep`). With `first` set, only
  // families holding at least one code of [first, last) (a new bound level): code i is the
  // family's first member from that range and the others come after it or before `first`.
  int64_t Find(int n, double max_bound, int bits, int64_t limit, size_t keep, std::vector<std::vector<size_t>>* families,
               size_t first = 0, size_t last = SIZE_MAX) {
    std::vector<size_t> pool;
    for (size_t i = 0; i < codes_.size(); ++i)
      if ((codes_[i].bound_rad2 <= max_bound || SameBound(codes_[i].bound_rad2, max_bound)) && codes_[i].bits_alone <= bits)
        pool.push_back(i);
    int64_t found = 0;
    if (first == 0 && last == SIZE_MAX) {
      Grow(n, bits, limit, keep, {}, pool, &found, families);
      return found;
    }
    for (size_t v : pool) {
      if (v < first || v >= last || found >= limit) continue;
      std::vector<size_t> open;
      for (size_t u : pool)
        if ((u < first || u > v) && PairBits(u, v) <= bits) open.push_back(u);
      Grow(n, bits, limit, keep, {v}, open, &found, families);
    }
    return found;
  }

  static constexpr uint8_t kNever = 254;  // more bits than any window (the rules cap lengths at 40)
  static constexpr uint8_t kUnknown = 255;
  static constexpr size_t kDenseCodes = 16384;

 private:
  // extend `chosen` by codes of `open` (all compatible with it) to families of n.
  void Grow(int n, int bits, int64_t limit, size_t keep, std::vector<size_t> chosen, const std::vector<size_t>& pool,
            int64_t* found_out, std::vector<std::vector<size_t>>* families) {
    int64_t& found = *found_out;
    std::function<void(const std::vector<size_t>&)> grow = [&](const std::vector<size_t>& open) {
      if (found >= limit) return;
      if (static_cast<int>(chosen.size()) == n) {
        ++found;
        if (families->size() < keep) families->push_back(chosen);
        return;
      }
      // not enough codes left to complete the family.
      if (chosen.size() + open.size() < static_cast<size_t>(n)) return;
      for (size_t k = 0; k < open.size() && found < limit; ++k) {
        if (chosen.size() + (open.size() - k) < static_cast<size_t>(n)) break;
        const size_t v = open[k];
        std::vector<size_t> next;
        for (size_t m = k + 1; m < open.size(); ++m)
          if (PairBits(v, open[m]) <= bits) next.push_back(open[m]);
        chosen.push_back(v);
        grow(next);
        chosen.pop_back();
      }
    };
    grow(pool);
  }

  const std::vector<CandidateCode>& codes_;
  int64_t* pairs_;
  std::vector<uint8_t> dense_;
  std::unordered_map<uint64_t, int> cache_;
};

FamilyDesign MakeFamily(const std::vector<CandidateCode>& codes) {
  FamilyDesign f;
  f.codes = codes;
  for (const CandidateCode& c : codes) {
    f.max_bound_rad2 = std::max(f.max_bound_rad2, c.bound_rad2);
    f.mean_bound_rad2 += c.bound_rad2 / static_cast<double>(codes.size());
  }
  f.bits = FamilyIdentifyBits(codes);
  return f;
}

}  // namespace

bool CodeRules::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(bit_s > 0.0) || !std::isfinite(bit_s)) return fail("bit duration: expected a positive duration");
  if (!(min_burst_s >= 0.0) || !(max_burst_s >= min_burst_s)) return fail("burst limits: expected 0 <= min <= max");
  if (!(min_gap_s >= 0.0) || !std::isfinite(min_gap_s)) return fail("minimum gap: expected a duration >= 0");
  if (max_off_bits < 1) return fail("max_off_bits: expected at least 1");
  if (max_length_bits < 2 || max_length_bits > 40)
    return fail("max length: expected 2 to 40 bits, found " + std::to_string(max_length_bits));
  if (min_on_bits() > max_on_bits()) return fail("no whole number of bits fits the burst limits");
  if (min_off_bits() > max_off_bits) return fail("the minimum gap needs more zeros than max_off_bits allows");
  if (max_window_bits < 0) return fail("max_window_bits: expected 0 (no limit) or a number of bits");
  return true;
}

int CodeRules::min_on_bits() const { return std::max(1, static_cast<int>(std::ceil(min_burst_s / bit_s - 1e-9))); }
int CodeRules::max_on_bits() const { return static_cast<int>(std::floor(max_burst_s / bit_s + 1e-9)); }
int CodeRules::min_off_bits() const { return std::max(1, static_cast<int>(std::ceil(min_gap_s / bit_s - 1e-9))); }

int IdentifyBits(const CandidateCode& code, const std::vector<const CandidateCode*>& others) {
  const size_t m = code.on_runs.size();
  size_t longest = m;
  for (const CandidateCode* d : others) longest = std::max(longest, d->on_runs.size());
  // a pattern longer than both loops together that still occurs means the same loop.
  const size_t limit = 2 * (m + longest) + 3;
  auto unique = [&](size_t j, size_t k) {
    for (const CandidateCode* d : others)
      if (OccursIn(code, j, k, *d)) return false;
    return true;
  };
  int worst = 0;
  for (size_t j = 0; j < m; ++j) {
    // uniqueness is monotone in the pattern length (a pattern's prefix occurs wherever it
    // does): the shortest unique length by bisection.
    if (!unique(j, limit)) return -1;
    size_t lo = 3, hi = limit;
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      if (unique(j, mid)) hi = mid;
      else lo = mid + 1;
    }
    size_t k = lo;
    // a burst counts once the gap after it ends: a pattern ending in a burst needs that gap.
    if (k % 2 == 0) ++k;
    int bits = code.off_bits + code.on_runs[(j + m - 1) % m];
    for (size_t r = 0; r < k; ++r) bits += RunAt(code, j, r);
    worst = std::max(worst, bits);
  }
  return worst;
}

int FamilyIdentifyBits(const std::vector<CandidateCode>& family) {
  int worst = 0;
  for (size_t i = 0; i < family.size(); ++i) {
    std::vector<const CandidateCode*> others;
    for (size_t j = 0; j < family.size(); ++j)
      if (j != i) others.push_back(&family[j]);
    const int need = IdentifyBits(family[i], others);
    if (need < 0) return -1;
    worst = std::max(worst, need);
  }
  return worst;
}

bool DescribeCode(const Code& code, const CodeRules& rules, double omega, CandidateCode* out, std::string* why) {
  const Code root = PrimitiveCode(code);
  const std::vector<Run> runs = CyclicRuns(root);
  std::string problems;
  auto problem = [&](const std::string& p) { problems += (problems.empty() ? "" : "\n") + p; };
  if (runs.size() < 2) {
    if (why) *why = "no OFF period: a constant code identifies no beacon among others (only Ck)";
    return false;
  }
  std::vector<int> on;
  int off = 0;
  bool equal = true;
  for (const Run& r : runs) {
    if (r.on) {
      on.push_back(r.bits);
      const double burst = r.bits * rules.bit_s;
      if (burst < rules.min_burst_s - 1e-12 || burst > rules.max_burst_s + 1e-12)
        problem("a burst of " + std::to_string(r.bits) + " bits (" + FormatSignificant(burst * 1e6) +
                " us) is outside the receiver's " + FormatSignificant(rules.min_burst_s * 1e6) + "-" +
                FormatSignificant(rules.max_burst_s * 1e6) + " us");
    } else {
      if (off != 0 && r.bits != off) equal = false;
      off = std::max(off, r.bits);
    }
  }
  if (!equal) problem("its OFF runs differ in length: section VI assumes one OFF duration T0");
  if (off * rules.bit_s < rules.min_gap_s - 1e-12)
    problem("a gap of " + std::to_string(off) + " bits is shorter than the receiver's minimum gap");
  if (off > rules.max_off_bits)
    problem("it has " + std::to_string(off) + " consecutive zeros; the rule allows " + std::to_string(rules.max_off_bits));
  // the smallest rotation of the ON runs.
  std::vector<int> best = on;
  for (size_t k = 1; k < on.size(); ++k) {
    std::vector<int> rot(on.begin() + static_cast<std::ptrdiff_t>(k), on.end());
    rot.insert(rot.end(), on.begin(), on.begin() + static_cast<std::ptrdiff_t>(k));
    best = std::min(best, rot);
  }
  if (out) {
    *out = MakeCandidate(best, off, rules, omega);
    out->code.name = code.name;
  }
  if (!problems.empty()) {
    if (why) *why = problems;
    return false;
  }
  return true;
}

std::vector<CandidateCode> EnumerateCodes(const CodeRules& rules, double omega) {
  std::vector<CandidateCode> out;
  const int lo = rules.min_on_bits(), hi = rules.max_on_bits();
  for (int g = rules.min_off_bits(); g <= rules.max_off_bits; ++g) {
    std::vector<int> runs;
    // every ON-run sequence whose loop fits the length; keep the Lyndon ones.
    std::function<void(int)> extend = [&](int length) {
      if (!runs.empty() && IsLyndon(runs)) out.push_back(MakeCandidate(runs, g, rules, omega));
      for (int a = lo; a <= hi && length + a + g <= rules.max_length_bits; ++a) {
        // a Lyndon word starts with its smallest run.
        if (!runs.empty() && a < runs.front()) continue;
        runs.push_back(a);
        extend(length + a + g);
        runs.pop_back();
      }
    };
    extend(0);
  }
  std::sort(out.begin(), out.end(), [](const CandidateCode& a, const CandidateCode& b) {
    if (!SameBound(a.bound_rad2, b.bound_rad2)) return a.bound_rad2 < b.bound_rad2;
    if (a.code.bits.size() != b.code.bits.size()) return a.code.bits.size() < b.code.bits.size();
    if (a.bits_alone != b.bits_alone) return a.bits_alone < b.bits_alone;
    return a.on_runs < b.on_runs;
  });
  return out;
}

DesignResult DesignFamilies(int beacons, const CodeRules& rules, double omega, const ProgressFn& progress) {
  DesignResult result;
  result.beacons = beacons;
  std::string why;
  if (!rules.Validate(&why)) {
    result.message = why;
    return result;
  }
  if (beacons < 1 || beacons > 64) {
    result.message = "beacons: expected 1 to 64, found " + std::to_string(beacons);
    return result;
  }
  const std::vector<CandidateCode> codes = EnumerateCodes(rules, omega);
  result.candidates = static_cast<int64_t>(codes.size());
  FamilySearch search(codes, &result.pairs_evaluated);

  // bound levels in increasing order (codes [begin, end) of `codes`); at each, the fewest
  // bits a family can need. A family that improves on the previous levels holds a code of
  // the new level (else it was found before), with fewer bits alone than the best so far.
  int max_bits = 0;
  for (const CandidateCode& c : codes) max_bits = std::max(max_bits, 4 * static_cast<int>(c.code.bits.size()) + 8);
  if (rules.max_window_bits > 0) max_bits = std::min(max_bits, rules.max_window_bits);
  int best_bits = max_bits + 1;
  // progress: the pairs among the codes of the levels searched (the pair tests dominate).
  auto pairs = [](size_t n) { return static_cast<int64_t>(n) * static_cast<int64_t>(n - (n > 0)) / 2; };
  for (size_t begin = 0, end = 0; begin < codes.size(); begin = end) {
    if (progress && !progress(pairs(begin), pairs(codes.size()))) {
      result.stopped = true;
      result.ok = true;
      return result;
    }
    const double level = codes[begin].bound_rad2;
    bool useful = false;
    for (end = begin; end < codes.size() && SameBound(codes[end].bound_rad2, level); ++end)
      useful = useful || codes[end].bits_alone < best_bits;
    if (!useful) continue;
    std::vector<std::vector<size_t>> witness;
    // lower the bits while a family still exists.
    int feasible_bits = -1;
    std::vector<size_t> feasible;
    for (int bits = best_bits - 1; bits >= 1; --bits) {
      witness.clear();
      if (search.Find(beacons, level, bits, 1, 1, &witness, begin, end) == 0) break;
      feasible_bits = bits;
      feasible = witness.front();
    }
    if (feasible_bits < 0) continue;
    best_bits = feasible_bits;
    std::vector<CandidateCode> members;
    for (size_t i : feasible) members.push_back(codes[i]);
    result.front.push_back(MakeFamily(members));
  }

  // the paper's family.
  std::vector<CandidateCode> paper;
  bool usable = true;
  for (const Code& c : CodeFamily(beacons)) {
    CandidateCode cc;
    usable = usable && DescribeCode(c, rules, omega, &cc, nullptr) &&
             static_cast<int>(cc.code.bits.size()) <= rules.max_length_bits;
    paper.push_back(cc);
  }
  const int paper_bits = usable ? FamilyIdentifyBits(paper) : -1;
  result.paper_considered = paper_bits > 0 && (rules.max_window_bits == 0 || paper_bits <= rules.max_window_bits);
  if (result.paper_considered) {
    result.paper = MakeFamily(paper);
    const FamilyDesign& p = result.paper;
    for (const FamilyDesign& f : result.front) {
      const bool no_worse = (f.max_bound_rad2 <= p.max_bound_rad2 || SameBound(f.max_bound_rad2, p.max_bound_rad2)) &&
                            f.bits <= p.bits;
      const bool better = (f.max_bound_rad2 < p.max_bound_rad2 && !SameBound(f.max_bound_rad2, p.max_bound_rad2)) ||
                          f.bits < p.bits;
      if (no_worse && better) result.better.push_back(f);
    }
    result.paper_optimal = result.better.empty();
    std::vector<std::vector<size_t>> none;
    result.paper_rivals = search.Find(beacons, p.max_bound_rad2, p.bits, 1000, 0, &none) - 1;
  }
  result.ok = true;
  return result;
}

}  // namespace beams
