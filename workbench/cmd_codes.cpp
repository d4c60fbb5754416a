// `beams codes design|check`: the code designer of engine/code_design.h. `design` prints the
// exhaustive Pareto front of families of N codes (worst bound p0 phi0^2 / 6 against the bits a
// window needs to identify a beacon) and whether the paper's C_i family is optimal; `check`
// validates a user's family against the receiver's limits, the paper's rules and loop
// distinctness (exit code 1 when it breaks one).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "engine/code_design.h"
#include "engine/number_format.h"
#include "engine/optics.h"
#include "engine/statistics.h"
#include "engine/onboard/units.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct RuleOptions {
  std::string scene_path;
  std::string receiver = "tsop7000";
  double min_burst_us = 22.0;
  double max_burst_us = 500.0;
  double min_gap_us = 26.0;
  int max_off_bits = 1;
  Format format = Format::kTable;
};

void AddRuleOptions(CLI::App* cmd, RuleOptions* opt) {
  cmd->add_option("--scene", opt->scene_path, "take the bit duration, turret speed and optics from this scene");
  cmd->add_option("--receiver", opt->receiver, "receiver limits preset (tsop7000: bursts 22-500 us, gaps >= 26 us)")
      ->check(CLI::IsMember({"tsop7000"}))
      ->default_val("tsop7000");
  cmd->add_option("--min-burst-us", opt->min_burst_us, "shortest burst the receiver sees (us)")->default_val(22.0);
  cmd->add_option("--max-burst-us", opt->max_burst_us, "longest burst the receiver accepts (us)")->default_val(500.0);
  cmd->add_option("--min-gap-us", opt->min_gap_us, "shortest gap the receiver sees (us)")->default_val(26.0);
  cmd->add_option("--max-off-bits", opt->max_off_bits, "longest OFF run; 1 is the paper's rule (no two consecutive zeros)")
      ->check(CLI::Range(1, 16))
      ->default_val(1);
  AddFormatOption(cmd, &opt->format, false);
}

SceneDef SceneOf(const RuleOptions& opt) {
  return opt.scene_path.empty() ? DefaultScene() : LoadSceneOrThrow(opt.scene_path);
}

CodeRules MakeRules(const RuleOptions& opt, const SensorDef& sensor, int max_length) {
  CodeRules r;
  r.bit_s = sensor.bit_s;
  r.min_burst_s = UsToS(opt.min_burst_us);
  r.max_burst_s = UsToS(opt.max_burst_us);
  r.min_gap_s = UsToS(opt.min_gap_us);
  r.max_off_bits = opt.max_off_bits;
  r.max_length_bits = max_length;
  std::string why;
  if (!r.Validate(&why)) throw InputError("receiver limits: " + why);
  return r;
}

// the smallest window of the scene's beacons: at the table's far corner from each beacon.
double SmallestWindowBits(const SceneDef& scene) {
  double bits = INFINITY;
  const std::vector<Eigen::Vector2d> corners = {{0.0, 0.0}, {scene.table.width_m, 0.0}, {0.0, scene.table.height_m},
                                                {scene.table.width_m, scene.table.height_m}};
  for (const BeaconDef& b : scene.beacons)
    for (const Eigen::Vector2d& c : corners) {
      const double half = HalfWindow_rad(scene.sensor, b.power_w, (b.pos_m - c).norm());
      bits = std::min(bits, BitsInWindow(scene.sensor, 2.0 * half));
    }
  return bits;
}

std::string FamilyJson(const FamilyDesign& f) {
  std::string codes;
  for (const CandidateCode& c : f.codes) {
    if (!codes.empty()) codes += ",";
    codes += fmt::format("{{\"bits\":\"{}\",\"p0\":{},\"bound_deg2\":{}}}", BitString(c.code), FormatJson(c.p0),
                         FormatJson(RadToDeg(RadToDeg(c.bound_rad2))));
  }
  return fmt::format("{{\"max_bound_deg2\":{},\"mean_bound_deg2\":{},\"bits_needed\":{},\"codes\":[{}]}}",
                     FormatJson(RadToDeg(RadToDeg(f.max_bound_rad2))), FormatJson(RadToDeg(RadToDeg(f.mean_bound_rad2))),
                     f.bits, codes);
}

std::string FamilyLine(const FamilyDesign& f, double bit_deg) {
  std::string codes;
  for (const CandidateCode& c : f.codes) codes += (codes.empty() ? "" : " ") + BitString(c.code);
  return fmt::format("{:>14} {:>14} {:>5} {:>9}  {}", TableNum(RadToDeg(RadToDeg(f.max_bound_rad2)), kDeg2Decimals),
                     TableNum(RadToDeg(RadToDeg(f.mean_bound_rad2)), kDeg2Decimals), f.bits, TableNum(f.bits * bit_deg, kDegDecimals),
                     codes);
}

struct DesignOptions {
  RuleOptions rules;
  int beacons = 5;
  int max_length = 0;   // 0: the paper's 2N + 2
  int max_window = 0;   // 0: no limit on the bits a family may need
};

int RunDesign(const DesignOptions& opt) {
  const SceneDef scene = SceneOf(opt.rules);
  const int length = opt.max_length > 0 ? opt.max_length : 2 * opt.beacons + 2;
  CodeRules rules = MakeRules(opt.rules, scene.sensor, length);
  rules.max_window_bits = opt.max_window;
  const double omega = scene.sensor.omega_rad_per_s();
  CatchInterrupt catching;
  Progress progress("beams codes design", 0, "code pairs");
  const DesignResult r = DesignFamilies(opt.beacons, rules, omega, [&](int64_t done, int64_t total) {
    progress.SetTotal(total);
    progress.Set(done);
    return !Interrupted();
  });
  if (!r.ok) throw InputError(r.message);
  const double bit_deg = RadToDeg(omega * scene.sensor.bit_s);
  const double smallest = SmallestWindowBits(scene);
  std::string out;
  if (opt.rules.format == Format::kJson) {
    std::string front;
    for (const FamilyDesign& f : r.front) front += (front.empty() ? "" : ",") + FamilyJson(f);
    std::string better;
    for (const FamilyDesign& f : r.better) better += (better.empty() ? "" : ",") + FamilyJson(f);
    out = fmt::format(
        "{{\"beacons\":{},\"max_length_bits\":{},\"candidates\":{},\"pairs_evaluated\":{},\"front\":[{}],"
        "\"paper\":{},\"paper_optimal\":{},\"paper_rivals\":{},\"better_than_paper\":[{}],"
        "\"smallest_window_bits\":{}}}\n",
        r.beacons, length, r.candidates, r.pairs_evaluated, front, r.paper_considered ? FamilyJson(r.paper) : "null",
        r.paper_considered ? (r.paper_optimal ? "true" : "false") : "null", r.paper_considered ? r.paper_rivals : 0,
        better, FormatJson(smallest));
  } else {
    out += fmt::format("{} loops meet the rules (bursts {}-{} us, gaps >= {} us, at most {} zero(s) in a row, "
                       "primitive length <= {} bits); {} pairs evaluated\n",
                       r.candidates, opt.rules.min_burst_us, opt.rules.max_burst_us, opt.rules.min_gap_us,
                       opt.rules.max_off_bits, length, r.pairs_evaluated);
    out += fmt::format("Pareto front for {} beacons (worst bound p0 phi0^2/6 vs bits to identify):\n", opt.beacons);
    out += fmt::format("{:>14} {:>14} {:>5} {:>9}  {}\n", "max_bound_deg2", "mean_bound_deg2", "bits", "bits_deg",
                       "codes (one witness)");
    for (const FamilyDesign& f : r.front) out += FamilyLine(f, bit_deg) + "\n";
    if (r.front.empty()) out += "(no family of this size meets the rules at this length)\n";
    if (r.stopped) {
      out += "(interrupted: the front above is partial, the paper's family was not compared)\n";
    } else if (r.paper_considered) {
      out += "paper's C_i family:\n" + FamilyLine(r.paper, bit_deg) + "\n";
      if (r.paper_optimal)
        out += fmt::format("the paper's family is Pareto-optimal among codes up to {} bits ({}).\n", length,
                           r.paper_rivals == 0 ? "the only family with its bound and bits"
                                               : fmt::format("{} other families tie", r.paper_rivals));
      else
        out += fmt::format("the paper's family is NOT optimal: {} front families are better.\n", r.better.size());
    } else {
      out += fmt::format("the paper's family of {} codes does not fit these rules or {} bits.\n", opt.beacons, length);
    }
    if (std::isfinite(smallest))
      out += fmt::format("the scene's smallest window (far table corner) holds {} bits.\n", TableNum(smallest, 1));
  }
  WriteStdout(out);
  if (r.stopped) return ReportInterrupted(progress.DoneText() + "; the front above covers the bound levels searched");
  return kExitOk;
}

struct CheckOptions {
  RuleOptions rules;
  std::vector<std::string> codes;
};

int RunCheck(const CheckOptions& opt) {
  const SceneDef scene = SceneOf(opt.rules);
  const double omega = scene.sensor.omega_rad_per_s();
  std::vector<Code> codes;
  const int nc = scene.sensor.code_family_size;
  for (const std::string& t : opt.codes) {
    std::string why;
    std::optional<Code> c = CodeFromText(t, &why);
    // C1..C_Nc of the scene's family (eq. 6).
    for (int i = 1; i <= nc && !c; ++i)
      if (t == "C" + std::to_string(i)) c = FamilyCode(i, nc);
    if (!c) throw InputError("CODE: " + why + " (or C1..C" + std::to_string(nc) + ", Ck, C5b, C5c)");
    codes.push_back(*c);
  }
  int longest = 2;
  for (const Code& c : codes) longest = std::max(longest, static_cast<int>(c.bits.size()));
  const CodeRules rules = MakeRules(opt.rules, scene.sensor, std::min(40, longest));
  bool ok = true;
  std::string out;
  std::vector<CandidateCode> family;
  std::string lines_json;
  for (const Code& c : codes) {
    CandidateCode cc;
    std::string why;
    const bool valid = DescribeCode(c, rules, omega, &cc, &why);
    ok = ok && valid;
    family.push_back(cc);
    const CodeTheory t = ComputeCodeTheory(c, scene.sensor.bit_s, omega);
    if (opt.rules.format == Format::kJson) {
      std::string problems = why;
      for (char& ch : problems)
        if (ch == '\n') ch = ';';
      lines_json += fmt::format("{}{{\"code\":\"{}\",\"bits\":\"{}\",\"valid\":{},\"p0\":{},\"bound_deg2\":{},\"problems\":\"{}\"}}",
                                lines_json.empty() ? "" : ",", c.name, BitString(c), valid ? "true" : "false",
                                FormatJson(t.p0), t.valid ? FormatJson(RadToDeg(RadToDeg(t.var_b_max_rad2))) : "null",
                                valid ? "" : problems);
    } else {
      out += fmt::format("{:<18} p0 {:<6} bound {:<13} {}\n", c.name, TableNum(t.p0, kRatioDecimals),
                         t.valid ? TableNum(RadToDeg(RadToDeg(t.var_b_max_rad2)), kDeg2Decimals) + " deg2" : "n/a",
                         valid ? "ok" : "FAILS: " + why);
    }
  }
  std::string why, note;
  const bool distinct = CheckFamilyDistinct(codes, &why, &note);
  ok = ok && distinct;
  const int bits = distinct ? FamilyIdentifyBits(family) : -1;
  if (opt.rules.format == Format::kJson) {
    out = fmt::format("{{\"valid\":{},\"distinct\":{},\"distinct_problem\":\"{}\",\"note\":\"{}\",\"bits_needed\":{},"
                      "\"codes\":[{}]}}\n",
                      ok ? "true" : "false", distinct ? "true" : "false", distinct ? "" : why, note,
                      bits > 0 ? std::to_string(bits) : "null", lines_json);
  } else {
    if (!distinct) out += "FAILS: " + why + "\n";
    if (!note.empty()) out += "note: " + note + "(still distinguishable in a loop)\n";
    if (bits > 0) out += fmt::format("a window needs {} bits to identify any of these beacons\n", bits);
    out += ok ? "the family is valid\n" : "the family is NOT valid\n";
  }
  WriteStdout(out);
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterCodes(CLI::App& app) {
  AddCommand(app, "codes", "design or check beacon code families (section IV-D, eq. 22)", [](CLI::App* cmd) {
    cmd->require_subcommand(1);
    auto d = std::make_shared<DesignOptions>();
    CLI::App* design = cmd->add_subcommand("design", "exhaustive Pareto front of code families; is the paper's optimal?");
    design->add_option("--beacons", d->beacons, "number of codes in the family")->required()->check(CLI::Range(1, 64));
    design->add_option("--max-length", d->max_length, "longest primitive code in bits (default 2N + 2, the paper's)")
        ->check(CLI::Range(2, 40));
    design->add_option("--max-window-bits", d->max_window,
                       "ignore families needing more bits than the smallest window holds (0: no limit; V-A: ~20)")
        ->check(CLI::Range(0, 1000));
    AddRuleOptions(design, &d->rules);
    auto c = std::make_shared<CheckOptions>();
    CLI::App* check = cmd->add_subcommand("check", "validate a family: limits, rules, loop distinctness, bits needed");
    check->add_option("codes", c->codes, "codes (bit strings or Ck, C5, C5b, C5c)")->required();
    AddRuleOptions(check, &c->rules);
    return [=]() -> int { return design->parsed() ? RunDesign(*d) : RunCheck(*c); };
  });
}

}  // namespace beams::cli
