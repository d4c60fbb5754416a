#include "engine/calibrate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/number_format.h"
#include "engine/onboard/units.h"
#include "engine/optics.h"
#include "engine/rng.h"
#include "engine/statistics.h"
#include "engine/study.h"

namespace beams {

namespace {

constexpr uint64_t kStreamCalibrate = 0xca1b;

CalibrationPoint PointOf(double window_rad, const WindowStudy& w) {
  CalibrationPoint p;
  p.window_rad = window_rad + w.w.mean;
  p.window_sd_rad = std::sqrt(w.w.variance());
  p.bias_rad = w.b.mean;
  p.sigma_rad = std::sqrt(w.b.variance());
  p.samples = w.b.count;
  return p;
}

double Clean(double v) { return RoundSignificant(v, 12); }

}  // namespace

bool CalibrateOptions::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (turns < 2) return fail("turns: expected at least 2 turns per step, found " + std::to_string(turns));
  if (threads < 1) return fail("threads: expected at least 1, found " + std::to_string(threads));
  if (!(near_m > 0.0) || !std::isfinite(near_m)) return fail("near_m: expected a positive distance");
  if (!(window_step_rad > 0.0) || !std::isfinite(window_step_rad)) return fail("window_step: expected a positive step");
  if (!(lost_share > 0.0 && lost_share <= 1.0)) return fail("lost_share: expected a share in (0, 1]");
  return true;
}

std::vector<double> CalibrationWindows_rad(const SensorDef& sensor, double power_w, const CalibrateOptions& options) {
  std::vector<double> windows;
  const double top = 2.0 * HalfWindow_rad(sensor, power_w, options.near_m);
  for (double w = std::min(top, kPi - options.window_step_rad); w > 0.5 * options.window_step_rad; w -= options.window_step_rad)
    windows.push_back(w);
  return windows;
}

CodeCalibration CalibrateCode(const SensorDef& sensor, const Code& code, const std::string& label, double power_w,
                              const CalibrateOptions& options, const ProgressFn& progress, bool* stopped) {
  const std::vector<double> windows = CalibrationWindows_rad(sensor, power_w, options);
  StudyOptions so;
  so.turns = options.turns;
  so.seed = StreamSeed(options.seed, kStreamCalibrate);
  so.threads = options.threads;
  so.stationary = true;
  const StudyResult r = RunStudy(sensor, code, windows, so, progress);
  if (stopped) *stopped = r.stopped;
  if (!r.ok || r.stopped) return CodeCalibration{label, code.bits, 0.0, 0.0, {}};
  std::vector<CalibrationPoint> points;
  // stepping away: the walk ends at the first step where the beacon is lost.
  for (size_t i = 0; i < r.windows.size(); ++i) {
    const WindowStudy& w = r.windows[i];
    if (static_cast<double>(w.accepted) < options.lost_share * static_cast<double>(w.turns)) break;
    points.push_back(PointOf(windows[i], w));
  }
  return FitCodeCalibration(label, code.bits, std::move(points));
}

std::string ReceiverSummary(const SensorDef& s) {
  const ReceiverDef& r = s.receiver;
  std::ostringstream o;
  o << "and_hypothesis=" << r.and_hypothesis << " merge_gaps=" << r.merge_gaps << " natural_noise=" << r.natural_noise
    << " edge_jitter=" << r.edge_jitter << " agc=" << r.agc << " agc_delay_us=" << FormatSignificant(SToUs(s.agc.rise_delay_s))
    << "/" << FormatSignificant(SToUs(s.agc.fall_delay_s)) << " rise_sigma_deg=" << FormatSignificant(RadToDeg(s.noise.rise_sigma_rad))
    << " bit_us=" << FormatSignificant(SToUs(s.bit_s)) << " fov_sigma_deg=" << FormatSignificant(RadToDeg(s.fov_sigma_rad));
  return o.str();
}

CalibrateResult CalibrateScene(const SceneDef& scene, const CalibrateOptions& options, const ProgressFn& progress) {
  CalibrateResult result;
  std::string why;
  if (!options.Validate(&why)) {
    result.message = why;
    return result;
  }
  // the distinct codes, each with the largest power of its beacons.
  std::vector<size_t> firsts;
  std::vector<double> powers;
  for (size_t i = 0; i < scene.beacons.size(); ++i) {
    size_t k = 0;
    while (k < firsts.size() && !SameInLoop(scene.beacons[firsts[k]].code, scene.beacons[i].code)) ++k;
    if (k == firsts.size()) {
      firsts.push_back(i);
      powers.push_back(scene.beacons[i].power_w);
    } else {
      powers[k] = std::max(powers[k], scene.beacons[i].power_w);
    }
  }
  int64_t total = 0;
  for (double p : powers) total += static_cast<int64_t>(CalibrationWindows_rad(scene.sensor, p, options).size());
  int64_t done = 0;
  const ProgressFn count = [&](int64_t, int64_t) { return progress ? progress(++done, total) : true; };
  result.calibration.receiver = ReceiverSummary(scene.sensor);
  for (size_t k = 0; k < firsts.size(); ++k) {
    const BeaconDef& b = scene.beacons[firsts[k]];
    bool stopped = false;
    CodeCalibration c = CalibrateCode(scene.sensor, b.code, CodeLabel(b), powers[k], options, count, &stopped);
    if (stopped) {
      result.stopped = true;
      break;
    }
    if (c.knots.empty()) {
      result.message = CodeLabel(b) + ": the decoder never accepted the beacon over the protocol's windows";
      return result;
    }
    result.calibration.codes.push_back(std::move(c));
  }
  result.ok = true;
  return result;
}

void AddCaptureDetection(const Detection& d, double true_bearing_rad, double tolerance_rad, int beacons,
                         std::vector<CaptureSample>* samples) {
  if (d.status != DetectionStatus::kAccepted || d.id < 0 || d.id >= beacons) return;
  const double error = WrapPi(d.phi_b_rad - true_bearing_rad);
  if (!(std::abs(error) <= tolerance_rad)) return;
  auto it = std::find_if(samples->begin(), samples->end(), [&](const CaptureSample& s) {
    return s.beacon == d.id && s.true_bearing_rad == true_bearing_rad;
  });
  if (it == samples->end()) {
    samples->push_back(CaptureSample{d.id, true_bearing_rad, {}, {}});
    it = samples->end() - 1;
  }
  it->window_rad.push_back(d.phi_w_rad);
  it->error_rad.push_back(error);
}

Calibration CalibrateFromCaptures(const SceneDef& scene, const std::vector<CaptureSample>& samples) {
  Calibration out;
  out.receiver = ReceiverSummary(scene.sensor);
  std::vector<size_t> firsts;
  std::vector<std::vector<CalibrationPoint>> points;
  for (const CaptureSample& s : samples) {
    RunningStats w, e;
    for (double v : s.window_rad) w.Add(v);
    for (double v : s.error_rad) e.Add(v);
    const CalibrationPoint p{w.mean, std::sqrt(w.variance()), e.mean, std::sqrt(e.variance()), e.count};
    const Code& code = scene.beacons[static_cast<size_t>(s.beacon)].code;
    size_t k = 0;
    while (k < firsts.size() && !SameInLoop(scene.beacons[firsts[k]].code, code)) ++k;
    if (k == firsts.size()) {
      firsts.push_back(static_cast<size_t>(s.beacon));
      points.emplace_back();
    }
    points[k].push_back(p);
  }
  for (size_t k = 0; k < firsts.size(); ++k) {
    const BeaconDef& b = scene.beacons[firsts[k]];
    CodeCalibration c = FitCodeCalibration(CodeLabel(b), b.code.bits, points[k]);
    if (!c.knots.empty()) out.codes.push_back(std::move(c));
  }
  return out;
}

Calibration ReadCalibration(JsonReader r) {
  Calibration c;
  c.receiver = r.String("receiver", "");
  const std::vector<nlohmann::json> codes = r.Array("codes");
  if (codes.empty()) throw JsonError{r.Child("codes"), "an array of at least one code table", "nothing"};
  for (size_t i = 0; i < codes.size(); ++i) {
    JsonReader t(codes[i], r.Child("codes") + "[" + std::to_string(i) + "]");
    CodeCalibration cc;
    const std::string bits = t.String("bits", "");
    std::string why;
    const std::optional<Code> parsed = CodeFromText(bits, &why);
    if (!parsed) throw JsonError{t.Child("bits"), "the code's bit string (0 and 1, at least one 1)", "\"" + bits + "\""};
    cc.bits = parsed->bits;
    cc.code = t.String("code", bits);
    cc.window_min_rad = DegToRad(t.RequiredNumber("window_min_deg", 0.0, 180.0));
    cc.window_max_rad = DegToRad(t.RequiredNumber("window_max_deg", 0.0, 180.0));
    const std::vector<nlohmann::json> knots = t.Array("knots");
    for (size_t k = 0; k < knots.size(); ++k) {
      JsonReader q(knots[k], t.Child("knots") + "[" + std::to_string(k) + "]");
      CalibrationKnot kn;
      kn.window_rad = DegToRad(q.RequiredNumber("window_deg", 0.0, 180.0));
      kn.bias_rad = DegToRad(q.RequiredNumber("bias_deg", -90.0, 90.0));
      kn.bias_sigma_rad = DegToRad(q.RequiredNumber("bias_sigma_deg", 0.0, 90.0));
      kn.sigma_rad = DegToRad(q.RequiredNumber("sigma_deg", 0.0, 90.0));
      kn.samples = static_cast<int64_t>(q.RequiredNumber("samples", 1.0, 9007199254740992.0));
      q.Finish();
      cc.knots.push_back(kn);
    }
    t.Finish();
    // the table's own checks, named at the table.
    if (!cc.Validate(&why)) throw JsonError{t.path(), "a valid calibration table", why};
    c.codes.push_back(std::move(cc));
  }
  r.Finish();
  std::string why;
  if (!c.Validate(&why)) throw JsonError{r.Child("codes"), "one table per code", why};
  return c;
}

std::string CalibrationToJson(const Calibration& c) {
  auto num = [](double v) { return FormatJson(Clean(v)); };
  std::string out = "{\n  \"receiver\": " + nlohmann::json(c.receiver).dump() + ",\n  \"codes\": [";
  for (size_t i = 0; i < c.codes.size(); ++i) {
    const CodeCalibration& t = c.codes[i];
    out += i ? ",\n" : "\n";
    out += "    {\"code\": " + nlohmann::json(t.code).dump() + ", \"bits\": \"" + BitString(Code{t.code, t.bits}) +
           "\", \"window_min_deg\": " + num(RadToDeg(t.window_min_rad)) + ", \"window_max_deg\": " +
           num(RadToDeg(t.window_max_rad)) + ",\n     \"knots\": [";
    for (size_t k = 0; k < t.knots.size(); ++k) {
      const CalibrationKnot& q = t.knots[k];
      out += k ? ",\n       " : "\n       ";
      out += "{\"window_deg\": " + num(RadToDeg(q.window_rad)) + ", \"bias_deg\": " + num(RadToDeg(q.bias_rad)) +
             ", \"bias_sigma_deg\": " + num(RadToDeg(q.bias_sigma_rad)) + ", \"sigma_deg\": " + num(RadToDeg(q.sigma_rad)) +
             ", \"samples\": " + std::to_string(q.samples) + "}";
    }
    out += "]}";
  }
  out += "\n  ]\n}\n";
  return out;
}

CalibrationLoadResult ParseCalibration(std::string_view json_text, std::string_view source) {
  CalibrationLoadResult result;
  result.ok = ReadJsonDocument(json_text, std::string(source),
                               [&](const nlohmann::json& doc) { result.calibration = ReadCalibration(JsonReader(doc, "")); },
                               &result.message);
  return result;
}

CalibrationLoadResult LoadCalibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    CalibrationLoadResult r;
    r.message = path + ": cannot read the calibration file";
    return r;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCalibration(text.str(), path);
}

}  // namespace beams
