#include "calibration.h"

#include <algorithm>
#include <cmath>

namespace beams {

namespace {

bool Finite(double v) { return std::isfinite(v); }

// the slope of the monotone piecewise cubic at knot i (Fritsch-Carlson: the weighted
// harmonic mean of the neighbouring secants inside, a limited three-point formula at the
// ends, 0 at a local extremum); it needs the knots next to i only.
double PchipSlope(const std::vector<CalibrationKnot>& k, size_t i) {
  const size_t n = k.size();
  if (n < 2) return 0.0;
  auto h = [&](size_t j) { return k[j + 1].window_rad - k[j].window_rad; };
  auto d = [&](size_t j) { return (k[j + 1].bias_rad - k[j].bias_rad) / h(j); };
  if (n == 2) return d(0);
  auto end = [](double h0, double h1, double d0, double d1) {
    double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0.0) return 0.0;
    if (d0 * d1 <= 0.0 && std::abs(s) > std::abs(3.0 * d0)) s = 3.0 * d0;
    return s;
  };
  if (i == 0) return end(h(0), h(1), d(0), d(1));
  if (i == n - 1) return end(h(n - 2), h(n - 3), d(n - 2), d(n - 3));
  const double d0 = d(i - 1), d1 = d(i);
  if (d0 * d1 <= 0.0) return 0.0;
  const double w1 = 2.0 * h(i) + h(i - 1), w2 = h(i) + 2.0 * h(i - 1);
  return (w1 + w2) / (w1 / d0 + w2 / d1);
}

}  // namespace

const char* ToString(CorrectionStatus status) {
  switch (status) {
    case CorrectionStatus::kOk: return "ok";
    case CorrectionStatus::kOutOfRange: return "out_of_range";
    case CorrectionStatus::kUnknownCode: return "unknown_code";
  }
  return "unknown_code";
}

bool CodeCalibration::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = code + ": " + m;
    return false;
  };
  if (bits.empty() || std::find(bits.begin(), bits.end(), 1) == bits.end())
    return fail("bits: expected a code with at least one 1");
  for (uint8_t b : bits)
    if (b > 1) return fail("bits: expected 0 and 1 only");
  if (knots.empty()) return fail("knots: expected at least one knot");
  int direction = 0;
  for (size_t i = 0; i < knots.size(); ++i) {
    const CalibrationKnot& k = knots[i];
    const std::string at = "knots[" + std::to_string(i) + "]";
    if (!(Finite(k.window_rad) && k.window_rad > 0.0)) return fail(at + ".window: expected a positive window");
    if (!Finite(k.bias_rad)) return fail(at + ".bias: expected a finite bias");
    if (!(Finite(k.bias_sigma_rad) && k.bias_sigma_rad >= 0.0)) return fail(at + ".bias_sigma: expected >= 0");
    if (!(Finite(k.sigma_rad) && k.sigma_rad >= 0.0)) return fail(at + ".sigma: expected >= 0");
    if (k.samples < 1) return fail(at + ".samples: expected at least 1");
    if (i == 0) continue;
    if (!(k.window_rad > knots[i - 1].window_rad)) return fail(at + ".window: expected windows in increasing order");
    const double step = k.bias_rad - knots[i - 1].bias_rad;
    const int s = step > 0.0 ? 1 : (step < 0.0 ? -1 : 0);
    if (s != 0 && direction != 0 && s != direction) return fail(at + ".bias: expected a monotone bias over the windows");
    if (s != 0) direction = s;
  }
  if (!(Finite(window_min_rad) && window_min_rad > 0.0 && window_min_rad <= knots.front().window_rad))
    return fail("window_min: expected a positive window at or below the first knot's");
  if (!(Finite(window_max_rad) && window_max_rad >= knots.back().window_rad))
    return fail("window_max: expected a window at or above the last knot's");
  return true;
}

const CodeCalibration* Calibration::Find(const Code& code) const {
  // the same bits first (the usual case, and no copy); a valid calibration has one table
  // per loop, so this is the table the loop comparison would find.
  for (const CodeCalibration& c : codes)
    if (c.bits == code.bits) return &c;
  for (const CodeCalibration& c : codes)
    if (SameInLoop(c.bits, code.bits)) return &c;
  return nullptr;
}

bool Calibration::Validate(std::string* why) const {
  for (size_t i = 0; i < codes.size(); ++i) {
    if (!codes[i].Validate(why)) return false;
    for (size_t j = 0; j < i; ++j) {
      if (SameInLoop(codes[j].bits, codes[i].bits)) {
        if (why) *why = codes[i].code + ": expected one table per code, " + codes[j].code + " is the same code";
        return false;
      }
    }
  }
  return true;
}

BiasCorrectionResult Evaluate(const CodeCalibration& t, double window_rad) {
  BiasCorrectionResult r;
  if (!(window_rad >= t.window_min_rad && window_rad <= t.window_max_rad) || t.knots.empty()) {
    r.status = CorrectionStatus::kOutOfRange;
    return r;
  }
  r.status = CorrectionStatus::kOk;
  const std::vector<CalibrationKnot>& k = t.knots;
  // beyond the end knots: their value, the uncertainty grown by the end slope.
  auto flat = [&](const CalibrationKnot& end, double slope) {
    r.bias_rad = end.bias_rad;
    r.bias_sigma_rad = end.bias_sigma_rad + std::abs(slope * (window_rad - end.window_rad));
    r.sigma_rad = end.sigma_rad;
  };
  if (window_rad <= k.front().window_rad) {
    flat(k.front(), PchipSlope(k, 0));
    return r;
  }
  if (window_rad >= k.back().window_rad) {
    flat(k.back(), PchipSlope(k, k.size() - 1));
    return r;
  }
  const size_t i = static_cast<size_t>(
      std::upper_bound(k.begin(), k.end(), window_rad, [](double w, const CalibrationKnot& q) { return w < q.window_rad; }) -
      k.begin() - 1);
  const double h = k[i + 1].window_rad - k[i].window_rad;
  const double s = (window_rad - k[i].window_rad) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double m[2] = {PchipSlope(k, i), PchipSlope(k, i + 1)};
  r.bias_rad = (2.0 * s3 - 3.0 * s2 + 1.0) * k[i].bias_rad + (s3 - 2.0 * s2 + s) * h * m[0] +
               (-2.0 * s3 + 3.0 * s2) * k[i + 1].bias_rad + (s3 - s2) * h * m[1];
  r.slope = ((6.0 * s2 - 6.0 * s) * (k[i].bias_rad - k[i + 1].bias_rad)) / h + (3.0 * s2 - 4.0 * s + 1.0) * m[0] +
            (3.0 * s2 - 2.0 * s) * m[1];
  r.bias_sigma_rad = (1.0 - s) * k[i].bias_sigma_rad + s * k[i + 1].bias_sigma_rad;
  r.sigma_rad = (1.0 - s) * k[i].sigma_rad + s * k[i + 1].sigma_rad;
  return r;
}

BiasCorrectionResult Correct(const Calibration& calibration, const Code& code, double window_rad) {
  const CodeCalibration* t = calibration.Find(code);
  if (t == nullptr) return BiasCorrectionResult{};
  return Evaluate(*t, window_rad);
}

CodeCalibration FitCodeCalibration(const std::string& name, const std::vector<uint8_t>& bits,
                                   std::vector<CalibrationPoint> points) {
  CodeCalibration out;
  out.code = name;
  out.bits = bits;
  std::erase_if(points, [](const CalibrationPoint& p) {
    return p.samples < 2 || !Finite(p.window_rad) || !Finite(p.bias_rad) || !Finite(p.sigma_rad);
  });
  if (points.empty()) return out;
  std::sort(points.begin(), points.end(),
            [](const CalibrationPoint& a, const CalibrationPoint& b) { return a.window_rad < b.window_rad; });
  // weights 1 / se^2 (a floor keeps an exact sample finite).
  std::vector<double> w;
  for (const CalibrationPoint& p : points) {
    const double sd = std::max(p.sigma_rad, 1e-12);
    w.push_back(static_cast<double>(p.samples) / (sd * sd));
  }
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    sw += w[i];
    sx += w[i] * points[i].window_rad;
    sy += w[i] * points[i].bias_rad;
  }
  double cov = 0.0;
  for (size_t i = 0; i < points.size(); ++i) cov += w[i] * (points[i].window_rad - sx / sw) * (points[i].bias_rad - sy / sw);
  const double sign = cov < 0.0 ? -1.0 : 1.0;  // fit sign * bias non-decreasing
  // pool adjacent violators.
  struct Block {
    double w = 0.0, wy = 0.0, wy2 = 0.0, n_sigma2 = 0.0;
    int64_t samples = 0;
    int points = 0;
    double first_x = 0.0, last_x = 0.0;  // the windows of its first and last point
    double y() const { return wy / w; }
    // the spread of its points' means beyond their noise: the bias varies inside the block.
    double excess() const { return std::max(0.0, wy2 / w - y() * y() - (points - 1) / w); }
  };
  std::vector<Block> blocks;
  for (size_t i = 0; i < points.size(); ++i) {
    const CalibrationPoint& p = points[i];
    Block b{w[i], w[i] * sign * p.bias_rad, w[i] * p.bias_rad * p.bias_rad,
            static_cast<double>(p.samples) * p.sigma_rad * p.sigma_rad, p.samples, 1, p.window_rad, p.window_rad};
    while (!blocks.empty() && blocks.back().y() >= b.y()) {
      const Block& a = blocks.back();
      b = Block{a.w + b.w,          a.wy + b.wy,         a.wy2 + b.wy2, a.n_sigma2 + b.n_sigma2, a.samples + b.samples,
                a.points + b.points, a.first_x,          b.last_x};
      blocks.pop_back();
    }
    blocks.push_back(b);
  }
  // a block is flat from its first point's window to its last's: a knot at each end (one
  // when they coincide), both with the block's mean; their uncertainty is its standard
  // error and, when the bias varies inside the block, what that leaves at an end (three
  // times the excess variance: the end of a linear run over the block's mean).
  for (const Block& b : blocks) {
    CalibrationKnot k;
    k.bias_rad = sign * b.y();
    k.bias_sigma_rad = std::sqrt(1.0 / b.w + b.excess());
    k.sigma_rad = std::sqrt(b.n_sigma2 / static_cast<double>(b.samples));
    const bool two = b.last_x > b.first_x;
    k.samples = two ? b.samples / 2 : b.samples;
    // a window equal to the last knot's (equal means of Phi_w) adds no knot.
    auto add = [&](double window_rad) {
      k.window_rad = window_rad;
      if (out.knots.empty() || window_rad > out.knots.back().window_rad) out.knots.push_back(k);
    };
    add(b.first_x);
    if (two) {
      k.samples = b.samples - b.samples / 2;
      add(b.last_x);
    }
  }
  out.window_min_rad = std::max(1e-9, std::min(out.knots.front().window_rad, points.front().window_rad - 3.0 * points.front().window_sd_rad));
  out.window_max_rad = std::max(out.knots.back().window_rad, points.back().window_rad + 3.0 * points.back().window_sd_rad);
  return out;
}

}  // namespace beams
