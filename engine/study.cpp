#include "engine/study.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "engine/onboard/decoder.h"
#include "engine/onboard_defs.h"
#include "engine/number_format.h"
#include "engine/optics.h"
#include "engine/rng.h"
#include "engine/sweep.h"
#include "engine/onboard/units.h"

namespace beams {

namespace {

constexpr uint64_t kStreamStudy = 0x57d1;

// FNV-1a of the bit string: the code's part of a window seed.
uint64_t CodeHash(const Code& code) {
  uint64_t h = 1469598103934665603ull;
  for (uint8_t bit : code.bits) h = (h ^ (bit + 1u)) * 1099511628211ull;
  return h ^ code.bits.size();
}

// the truth a detection overlaps, or nullptr.
const WindowTruth* MatchTruth(const std::vector<WindowTruth>& truths, const Detection& d) {
  for (const WindowTruth& t : truths)
    if (d.tick_f >= t.tick_r - t.slack_ticks && d.tick_r <= t.tick_f + t.slack_ticks) return &t;
  return nullptr;
}

// the errors of one accepted detection.
void AddSample(const WindowTruth& t, const Detection& d, const CodeCalibration* correction, WindowStudy* out) {
  const double half = 0.5 * t.window_rad;
  if (correction) {
    const BiasCorrectionResult c = Evaluate(*correction, d.phi_w_rad);
    if (c.ok()) out->c.Add(WrapPi(d.phi_b_rad - c.bias_rad - t.bearing_rad));
    else ++out->refused;
  }
  out->r.Add(WrapPi(d.phi_r_rad - (t.bearing_rad - half)));
  out->f.Add(WrapPi(d.phi_f_rad - (t.bearing_rad + half)));
  out->b.Add(WrapPi(d.phi_b_rad - t.bearing_rad));
  out->w.Add(d.phi_w_rad - t.window_rad);
}

}  // namespace

bool StudyOptions::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (turns < 2) return fail("turns: expected at least 2 turns per window, found " + std::to_string(turns));
  if (threads < 1) return fail("threads: expected at least 1, found " + std::to_string(threads));
  if (!(distance_m > 0.0) || !std::isfinite(distance_m)) return fail("distance_m: expected a positive distance");
  return true;
}

SensorDef IdealSensor(const SensorDef& sensor) {
  SensorDef s = sensor;
  s.receiver = ReceiverDef::Ideal();
  return s;
}

double StationaryDrift_ppm(const SensorDef& sensor, const Code& code) {
  const double period_bits = static_cast<double>(PrimitiveCode(code).bits.size());
  if (CyclicRuns(code).size() < 2) return 0.0;
  // periods per turn with a drifted bit: turn / (bit (1 + ppm 1e-6) period) = n + g.
  const double periods = sensor.turn_s() / (sensor.bit_s * period_bits);
  double best = 0.0;
  bool found = false;
  for (double n : {std::floor(periods) - 1.0, std::floor(periods), std::floor(periods) + 1.0}) {
    for (double g : {kPhaseStep, 1.0 - kPhaseStep}) {
      if (n + g <= 0.0) continue;
      const double ppm = (periods / (n + g) - 1.0) * 1e6;
      if (!found || std::abs(ppm) < std::abs(best)) best = ppm;
      found = true;
    }
  }
  return best;
}

SceneDef StudyScene(const SensorDef& sensor, const Code& code, double window_rad, double distance_m, uint64_t seed,
                    double drift_ppm) {
  SceneDef scene;
  scene.name = "study";
  scene.seed = seed;
  scene.sensor = sensor;
  BeaconDef beacon;
  beacon.name = "B1";
  beacon.pos_m = Eigen::Vector2d(-distance_m, 0.0);
  beacon.code = code;
  beacon.power_w = PowerForWindow_w(sensor, distance_m, window_rad);
  beacon.drift_ppm = drift_ppm;
  scene.beacons.push_back(beacon);
  RobotDef robot;
  robot.name = "R1";
  scene.robots.push_back(robot);
  return scene;
}

uint64_t StudyWindowSeed(uint64_t seed, const Code& code, int index) {
  return StreamSeed(seed, kStreamStudy, CodeHash(code), static_cast<uint64_t>(index));
}

WindowStudy RunStudyWindow(const SensorDef& sensor, const Code& code, double window_rad, int index,
                           const StudyOptions& options) {
  const double drift_ppm = options.stationary ? StationaryDrift_ppm(sensor, code) : 0.0;
  const SceneDef scene = StudyScene(sensor, code, window_rad, options.distance_m,
                                    StudyWindowSeed(options.seed, code, index), drift_ppm);
  WindowStudy out;
  out.window_rad = window_rad;
  out.power_w = scene.beacons.front().power_w;
  out.turns = options.turns;

  Sweep sweep(scene, 0);
  Decoder decoder(MakeDecoderDef(scene));
  Pose2 pose = scene.robots.front().pose;
  const double tick_rad = kTwoPi / sensor.steps_per_turn;
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;  // this turn's and the previous one's
  std::vector<Detection> detections;
  edges.reserve(256);
  truths.reserve(4);
  detections.reserve(4);
  auto consume = [&] {
    for (const Edge& e : edges) decoder.Push(e, &detections);
    edges.clear();
  };
  auto tally = [&] {
    for (const Detection& d : detections) {
      const WindowTruth* t = MatchTruth(truths, d);
      if (t == nullptr) continue;
      if (d.status == DetectionStatus::kAccepted) {
        ++out.accepted;
        AddSample(*t, d, options.correction, &out);
      } else {
        ++out.rejected;
      }
    }
    detections.clear();
  };
  for (int turn = 0; turn < options.turns; ++turn) {
    // keep the previous turn's truth only: a window never spans more than one turn here.
    if (truths.size() > 1) truths.erase(truths.begin(), truths.end() - 1);
    if (options.stationary) pose.heading_rad = tick_rad * std::fmod(kHeadingStep * turn, 1.0);
    sweep.Turn(pose, &edges, &truths);
    consume();
    decoder.AdvanceTo(sweep.horizon_tick(), &detections);
    tally();
  }
  sweep.Flush(&edges);
  consume();
  decoder.Flush(&detections);
  tally();
  return out;
}

StudyResult RunStudy(const SensorDef& sensor, const Code& code, const std::vector<double>& windows_rad,
                     const StudyOptions& options, const ProgressFn& progress) {
  StudyResult result;
  result.code = code;
  std::string why;
  if (!options.Validate(&why)) {
    result.message = why;
    return result;
  }
  for (double w : windows_rad) {
    if (!(w > 0.0) || !(w < kPi) || !std::isfinite(w)) {
      result.message = "windows: expected windows in (0, 180) deg, found " + FormatSignificant(RadToDeg(w));
      return result;
    }
  }
  result.windows.resize(windows_rad.size());
  // workers take the next window index; each window writes only its own slot.
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  int64_t finished = 0;
  std::atomic<bool> stop{false};
  auto work = [&] {
    for (size_t i = next++; i < windows_rad.size() && !stop.load(); i = next++) {
      result.windows[i] = RunStudyWindow(sensor, code, windows_rad[i], static_cast<int>(i), options);
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!progress(++finished, static_cast<int64_t>(windows_rad.size()))) stop.store(true);
      }
    }
  };
  const size_t threads = std::min(static_cast<size_t>(options.threads), std::max<size_t>(windows_rad.size(), 1));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  result.stopped = stop.load();
  result.ok = true;
  return result;
}

std::vector<double> PaperWindows_rad(const SensorDef& sensor, int count, double distance_m, double min_power_w,
                                     double max_power_w) {
  const double lo = 2.0 * HalfWindow_rad(sensor, min_power_w, distance_m);
  const double hi = 2.0 * HalfWindow_rad(sensor, max_power_w, distance_m);
  if (count < 1 || !(lo > 0.0) || !(hi >= lo)) return {};
  std::vector<double> windows;
  for (int i = 0; i < count; ++i)
    windows.push_back(count == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(count - 1));
  return windows;
}

std::vector<double> WindowRange_rad(double from_rad, double to_rad, double step_rad) {
  std::vector<double> windows;
  if (!(step_rad > 0.0) || !(to_rad >= from_rad)) return windows;
  const int64_t n = static_cast<int64_t>(std::floor((to_rad - from_rad) / step_rad + 1e-3));
  for (int64_t i = 0; i <= n; ++i) windows.push_back(from_rad + step_rad * static_cast<double>(i));
  return windows;
}

StudySummary Summarise(const StudyResult& result) {
  StudySummary s;
  RunningStats bias_w;
  bool first = true, first_c = true;
  for (const WindowStudy& w : result.windows) {
    s.turns += w.turns;
    s.accepted += w.accepted;
    s.refused += w.refused;
    if (w.c.count >= 2) {
      s.var_c_max_rad2 = std::max(s.var_c_max_rad2, w.c.variance());
      s.corrected_min_rad = first_c ? w.c.mean : std::min(s.corrected_min_rad, w.c.mean);
      s.corrected_max_rad = first_c ? w.c.mean : std::max(s.corrected_max_rad, w.c.mean);
      first_c = false;
    }
    if (w.b.count < 2) continue;
    bias_w.Add(w.w.mean);
    if (first || w.b.variance() > s.var_b_max_rad2) {
      s.var_b_max_rad2 = w.b.variance();
      s.var_b_max_window_rad = w.window_rad;
    }
    s.bias_b_min_rad = first ? w.b.mean : std::min(s.bias_b_min_rad, w.b.mean);
    s.bias_b_max_rad = first ? w.b.mean : std::max(s.bias_b_max_rad, w.b.mean);
    first = false;
  }
  s.bias_w_rad = bias_w.mean;
  return s;
}

}  // namespace beams
