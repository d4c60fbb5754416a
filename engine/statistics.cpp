#include "engine/statistics.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "engine/optics.h"

namespace beams {

namespace {

// value * (reference / max(window, saturation))^exponent: bounded as the window vanishes.
double ScaleWithWindow(double value, double reference_rad, double exponent, double saturation_rad, double window_rad) {
  if (value == 0.0) return 0.0;
  return value * std::pow(reference_rad / std::max({window_rad, saturation_rad, 1e-9}), exponent);
}

// the visible bursts of a code seen through a window of `window_bits` (code bit i covers
// [i, i + 1), repeated): bursts clipped to under `min_bits` are not seen (AND hypothesis).
class VisibleBursts {
 public:
  VisibleBursts(const Code& code, double window_bits, double min_bits)
      : code_(code), window_bits_(window_bits), min_bits_(min_bits), same_(code.bits.size(), 1) {
    // how many bits from each bit on are equal to it (cyclic; a constant code: its length).
    const size_t n = code.bits.size();
    for (size_t at = 0; at < n; ++at)
      while (same_[at] < static_cast<int64_t>(n) && code.bits[(at + static_cast<size_t>(same_[at])) % n] == code.bits[at])
        ++same_[at];
  }

  int64_t length() const { return static_cast<int64_t>(code_.bits.size()); }
  double window_bits() const { return window_bits_; }

  // the start of the first and the end of the last visible burst in [x, x + W]; false
  // when none is seen.
  bool Edges(double x, double* first, double* last) const {
    const double end = x + window_bits_;
    bool found = false, open = false;
    double start = 0.0;
    const int64_t first_bit = static_cast<int64_t>(std::floor(x));
    // the bit of the code under bit i, stepped along with i.
    size_t at = static_cast<size_t>(((first_bit % length()) + length()) % length());
    for (int64_t i = first_bit;;) {
      const double bit_start = static_cast<double>(i);
      const bool in = bit_start < end;
      const bool bit_on = in && code_.bits[at] != 0;
      if (bit_on && !open) {
        start = std::max(x, bit_start);
        open = true;
      } else if (!bit_on && open) {
        const double stop = std::min(end, bit_start);
        open = false;
        if (stop - start >= min_bits_) {
          if (!found) *first = start;
          *last = stop;
          found = true;
        }
      }
      if (!in) return found;
      // open is bit_on now: the bits equal to this one that follow inside the window change
      // nothing, so the next step is the next change of bit or the first bit out.
      int64_t next = i + same_[at];
      if (static_cast<double>(next) >= end) next = static_cast<int64_t>(std::ceil(end));
      at += static_cast<size_t>(next - i);
      if (at >= code_.bits.size()) at -= code_.bits.size();
      i = next;
    }
  }

 private:
  const Code& code_;
  double window_bits_;
  double min_bits_;
  std::vector<int64_t> same_;  // per bit of the code
};

}  // namespace

CodeTheory ComputeCodeTheory(const Code& code, double bit_s, double omega_rad_per_s) {
  const CodeStats s = ComputeCodeStats(code);
  CodeTheory t;
  t.p0 = s.p0;
  if (!s.equal_off_runs) {
    t.valid = false;
    t.note = "the OFF runs of " + BitString(code) +
             " differ in length: section VI assumes a single OFF duration T0";
    return t;
  }
  t.t0_s = OffDuration_s(s, bit_s);
  t.phi0_rad = omega_rad_per_s * t.t0_s;
  const double p0 = t.p0, phi0 = t.phi0_rad;
  t.mean_r_offset_rad = p0 * phi0 / 2.0;
  t.var_r_rad2 = p0 * phi0 * phi0 / 3.0 - p0 * p0 * phi0 * phi0 / 4.0;
  t.mean_f_offset_rad = -p0 * phi0 / 2.0;
  t.var_f_rad2 = t.var_r_rad2;
  t.mean_b_offset_rad = 0.0;
  t.var_b_uncorrelated_rad2 = t.var_r_rad2 / 2.0;
  t.cov_rf_max_rad2 = p0 * p0 * phi0 * phi0 / 4.0;
  t.var_b_max_rad2 = p0 * phi0 * phi0 / 6.0;
  t.bias_w_rad = -p0 * phi0;
  return t;
}

WindowMoments PhaseAveragedMoments(const Code& code, double bit_s, double omega_rad_per_s, double window_rad,
                                   double min_burst_s, int samples_per_bit) {
  const VisibleBursts bursts(code, window_rad / (omega_rad_per_s * bit_s), min_burst_s / bit_s);
  std::array<RunningStats, 4> acc;  // r, f, b, w in bits
  const int64_t samples = bursts.length() * samples_per_bit;
  int64_t seen = 0;
  for (int64_t k = 0; k < samples; ++k) {
    const double x = (static_cast<double>(k) + 0.5) / samples_per_bit;
    double first = 0.0, last = 0.0;
    if (!bursts.Edges(x, &first, &last)) continue;
    ++seen;
    const double er = first - x, ef = last - (x + bursts.window_bits());
    acc[0].Add(er);
    acc[1].Add(ef);
    acc[2].Add(0.5 * (er + ef));
    acc[3].Add(ef - er);
  }
  const double bit_rad = omega_rad_per_s * bit_s;
  WindowMoments m;
  m.seen_fraction = static_cast<double>(seen) / static_cast<double>(samples);
  m.mean_r_rad = acc[0].mean * bit_rad;
  m.var_r_rad2 = acc[0].population_variance() * bit_rad * bit_rad;
  m.mean_f_rad = acc[1].mean * bit_rad;
  m.var_f_rad2 = acc[1].population_variance() * bit_rad * bit_rad;
  m.mean_b_rad = acc[2].mean * bit_rad;
  m.var_b_rad2 = acc[2].population_variance() * bit_rad * bit_rad;
  m.mean_w_rad = acc[3].mean * bit_rad;
  m.var_w_rad2 = acc[3].population_variance() * bit_rad * bit_rad;
  return m;
}

WindowMoments ExactPhaseAveragedMoments(const Code& code, double bit_s, double omega_rad_per_s, double window_rad,
                                        double min_burst_s) {
  const VisibleBursts bursts(code, window_rad / (omega_rad_per_s * bit_s), min_burst_s / bit_s);
  const double length = static_cast<double>(bursts.length());
  const double w = bursts.window_bits(), m = min_burst_s / bit_s;
  // the phases where the structure changes: a window edge on a bit boundary, or a burst
  // clipped by an edge to exactly the visible minimum.
  std::vector<double> cuts = {0.0, length};
  for (int64_t k = 0; k <= bursts.length(); ++k) {
    for (double c : {0.0, -w, -m, m - w}) {
      const double at = static_cast<double>(k) + c;
      const double x = std::abs(at) < length ? at : std::fmod(at, length);  // fmod's value
      cuts.push_back(x < 0.0 ? x + length : x);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  // between cuts each error is c + slope * (x - mid): the first edge is either x (clipped
  // burst, error 0) or a fixed bit start, likewise the last; integrate in closed form.
  std::array<double, 4> sum{}, sum2{};  // r, f, b, w in bits
  double seen = 0.0;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double h = 0.5 * (cuts[i + 1] - cuts[i]);
    if (!(h > 1e-12)) continue;
    const double x = cuts[i] + h;
    double first = 0.0, last = 0.0;
    if (!bursts.Edges(x, &first, &last)) continue;
    const double er = first - x, ef = last - (x + w);
    const double sr = first == x ? 0.0 : -1.0, sf = last == x + w ? 0.0 : -1.0;
    const std::array<double, 4> c = {er, ef, 0.5 * (er + ef), ef - er};
    const std::array<double, 4> slope = {sr, sf, 0.5 * (sr + sf), sf - sr};
    seen += 2.0 * h;
    for (size_t q = 0; q < 4; ++q) {
      sum[q] += 2.0 * h * c[q];
      sum2[q] += 2.0 * h * c[q] * c[q] + 2.0 / 3.0 * slope[q] * slope[q] * h * h * h;
    }
  }
  const double bit_rad = omega_rad_per_s * bit_s;
  std::array<double, 4> mean{}, var{};
  for (size_t q = 0; q < 4 && seen > 0.0; ++q) {
    mean[q] = sum[q] / seen * bit_rad;
    var[q] = std::max(0.0, sum2[q] / seen - (sum[q] / seen) * (sum[q] / seen)) * bit_rad * bit_rad;
  }
  WindowMoments out;
  out.seen_fraction = seen / length;
  out.mean_r_rad = mean[0];
  out.var_r_rad2 = var[0];
  out.mean_f_rad = mean[1];
  out.var_f_rad2 = var[1];
  out.mean_b_rad = mean[2];
  out.var_b_rad2 = var[2];
  out.mean_w_rad = mean[3];
  out.var_w_rad2 = var[3];
  return out;
}

double RiseSigma_rad(const SensorDef& sensor, double window_rad) {
  if (!sensor.receiver.natural_noise) return 0.0;
  const NoiseDef& n = sensor.noise;
  return ScaleWithWindow(n.rise_sigma_rad, n.reference_window_rad, n.window_exponent, n.saturation_window_rad, window_rad);
}

double FallSigma_rad(const SensorDef& sensor, double window_rad) {
  if (!sensor.receiver.natural_noise) return 0.0;
  const NoiseDef& n = sensor.noise;
  return ScaleWithWindow(n.fall_sigma_rad, n.reference_window_rad, n.window_exponent, n.saturation_window_rad, window_rad);
}

double RiseDelay_s(const SensorDef& sensor, double window_rad) {
  if (!sensor.receiver.agc) return 0.0;
  const AgcDef& a = sensor.agc;
  return ScaleWithWindow(a.rise_delay_s, a.reference_window_rad, a.window_exponent, a.saturation_window_rad, window_rad);
}

double FallDelay_s(const SensorDef& sensor, double window_rad) {
  if (!sensor.receiver.agc) return 0.0;
  const AgcDef& a = sensor.agc;
  return ScaleWithWindow(a.fall_delay_s, a.reference_window_rad, a.window_exponent, a.saturation_window_rad, window_rad);
}

double NaturalVarianceB_rad2(const SensorDef& sensor, double window_rad) {
  const double r = RiseSigma_rad(sensor, window_rad), f = FallSigma_rad(sensor, window_rad);
  return (r * r + f * f) / 4.0;
}

CodeVarianceTable::CodeVarianceTable(const Code& code, double min_burst_bits, const CodeVarianceTableOptions& options)
    : code_(code),
      min_burst_bits_(min_burst_bits),
      step_bits_(options.step_bits),
      length_bits_(static_cast<double>(code.bits.size())) {
  points_ = static_cast<size_t>(std::ceil(3.0 * length_bits_ / step_bits_)) + 1;
  // a step of a power of two: multiplying by its inverse is exact, the same as dividing.
  int exponent = 0;
  if (std::frexp(step_bits_, &exponent) == 0.5) inverse_step_ = 1.0 / step_bits_;
  var_bits2_ = std::make_unique<std::atomic<double>[]>(points_);
  for (size_t k = 0; k < points_; ++k) var_bits2_[k].store(std::numeric_limits<double>::quiet_NaN(), std::memory_order_relaxed);
}

double CodeVarianceTable::At(size_t k) const {
  double v = var_bits2_[k].load(std::memory_order_relaxed);
  if (std::isnan(v)) {
    // in bit units: a bit of 1 s at 1 rad/s.
    v = ExactPhaseAveragedMoments(code_, 1.0, 1.0, static_cast<int>(k) * step_bits_, min_burst_bits_).var_b_rad2;
    var_bits2_[k].store(v, std::memory_order_relaxed);
  }
  return v;
}

double CodeVarianceTable::Variance_bits2(double window_bits) const {
  double w = std::max(0.0, window_bits);
  // periodic beyond two code lengths.
  if (w > 3.0 * length_bits_) w -= length_bits_ * std::floor((w - 2.0 * length_bits_) / length_bits_);
  const double x = inverse_step_ > 0.0 ? w * inverse_step_ : w / step_bits_;
  const size_t k = std::min(static_cast<size_t>(x), points_ - 2);
  const double f = x - static_cast<double>(k);
  const double v0 = At(k);
  return v0 + f * (At(k + 1) - v0);
}

const CodeVarianceTable& SharedCodeVarianceTable(const Code& code, const SensorDef& sensor) {
  const double min_burst_bits = sensor.receiver.and_hypothesis ? sensor.receiver.min_burst_fraction : 0.0;
  using Key = std::pair<std::string, double>;  // the bits as bytes, the minimum burst
  static std::mutex mutex;
  static std::map<Key, std::unique_ptr<CodeVarianceTable>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<CodeVarianceTable>& t = tables[Key(std::string(code.bits.begin(), code.bits.end()), min_burst_bits)];
  if (!t) t = std::make_unique<CodeVarianceTable>(code, min_burst_bits);
  return *t;
}

double CodeVarianceB_rad2(const SensorDef& sensor, const Code& code, double window_rad) {
  // normal quadrature: nodes every sigma / 8 over +-4 sigma, weights normalised.
  constexpr int kNodes = 65;
  constexpr double kNodeStep = 1.0 / 8.0;
  static const std::array<double, kNodes> weights = [] {
    std::array<double, kNodes> w{};
    double sum = 0.0;
    for (int j = 0; j < kNodes; ++j) sum += w[static_cast<size_t>(j)] = std::exp(-0.5 * std::pow((j - kNodes / 2) * kNodeStep, 2));
    for (double& v : w) v /= sum;
    return w;
  }();
  const CodeVarianceTable& table = SharedCodeVarianceTable(code, sensor);
  const double bit_rad = sensor.omega_rad_per_s() * sensor.bit_s;
  const double agc_rad = sensor.omega_rad_per_s() * (FallDelay_s(sensor, window_rad) - RiseDelay_s(sensor, window_rad));
  const double centre_bits = (window_rad + agc_rad) / bit_rad;
  const double spread_bits = std::hypot(RiseSigma_rad(sensor, window_rad), FallSigma_rad(sensor, window_rad)) / bit_rad;
  double var_bits2 = 0.0;
  for (int j = 0; j < kNodes; ++j)
    var_bits2 += weights[static_cast<size_t>(j)] * table.Variance_bits2(centre_bits + (j - kNodes / 2) * kNodeStep * spread_bits);
  return var_bits2 * bit_rad * bit_rad;
}

double BearingVariance_rad2(const SceneDef& scene, int beacon, double distance_m) {
  const BeaconDef& b = scene.beacons[static_cast<size_t>(beacon)];
  const double half = HalfWindow_rad(scene.sensor, b.power_w, distance_m);
  if (half <= 0.0) return std::numeric_limits<double>::infinity();
  const double window = 2.0 * half;
  double code_var = 0.0;
  const BearingVarianceModel model = scene.positioning.bearing_variance;
  if (model == BearingVarianceModel::kExact ||
      (model == BearingVarianceModel::kAuto && !scene.sensor.receiver.ideal())) {
    code_var = CodeVarianceB_rad2(scene.sensor, b.code, window);
  } else {
    const CodeTheory t = ComputeCodeTheory(b.code, scene.sensor.bit_s, scene.sensor.omega_rad_per_s());
    code_var = t.valid ? t.var_b_max_rad2 : 0.0;
  }
  return code_var + NaturalVarianceB_rad2(scene.sensor, window);
}

double BiasB_rad(const SensorDef& sensor, double window_rad) {
  return sensor.omega_rad_per_s() * 0.5 * (RiseDelay_s(sensor, window_rad) + FallDelay_s(sensor, window_rad));
}

double BearingBias_rad(const SceneDef& scene, int beacon, double distance_m) {
  const double half = HalfWindow_rad(scene.sensor, scene.beacons[static_cast<size_t>(beacon)].power_w, distance_m);
  return half > 0.0 ? BiasB_rad(scene.sensor, 2.0 * half) : 0.0;
}

}  // namespace beams
