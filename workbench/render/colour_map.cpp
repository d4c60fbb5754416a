#include "workbench/render/colour_map.h"

#include <algorithm>
#include <cmath>

namespace beams::render {

namespace {

// viridis, 9 samples (matplotlib's table at 0, 1/8, ..., 1).
constexpr Rgb kViridis[9] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                             {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                             {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318}};
constexpr Rgb kViridisEnd{0.993, 0.906, 0.144};

// RdBu, 11 classes, from blue (#053061) to red (#67001f).
constexpr Rgb kBlueRed[11] = {{0.020, 0.188, 0.380}, {0.129, 0.400, 0.675}, {0.263, 0.576, 0.765}, {0.573, 0.773, 0.871},
                              {0.820, 0.898, 0.941}, {0.969, 0.969, 0.969}, {0.992, 0.859, 0.780}, {0.957, 0.647, 0.510},
                              {0.839, 0.376, 0.302}, {0.698, 0.094, 0.169}, {0.404, 0.000, 0.122}};

}  // namespace

double NiceNumber(double v, bool up) {
  if (!(v > 0)) return v;
  const double e = std::pow(10.0, std::floor(std::log10(v)));
  const double steps[] = {1.0, 2.0, 5.0, 10.0};
  if (up) {
    for (double s : steps)
      if (s * e >= v * (1 - 1e-9)) return s * e;
    return 10.0 * e;
  }
  for (int i = 3; i >= 0; --i)
    if (steps[i] * e <= v * (1 + 1e-9)) return steps[i] * e;
  return e;
}

Rgb MapColourAt(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // 9 samples then the yellow end: 10 points, 9 intervals.
  const Rgb pts[10] = {kViridis[0], kViridis[1], kViridis[2], kViridis[3], kViridis[4],
                       kViridis[5], kViridis[6], kViridis[7], kViridis[8], kViridisEnd};
  const double x = t * 9.0;
  const int i = std::min(8, static_cast<int>(std::floor(x)));
  const double f = x - i;
  return {pts[i].r + f * (pts[i + 1].r - pts[i].r), pts[i].g + f * (pts[i + 1].g - pts[i].g),
          pts[i].b + f * (pts[i + 1].b - pts[i].b)};
}

Rgb DivergingColourAt(double t) {
  const double x = std::clamp(t, 0.0, 1.0) * 10.0;
  const int i = std::min(9, static_cast<int>(std::floor(x)));
  const double f = x - i;
  const Rgb& a = kBlueRed[i];
  const Rgb& b = kBlueRed[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

double MapFraction(double v, double lo, double hi, bool log) {
  if (log) {
    if (!(v > 0)) return 0.0;
    return std::clamp((std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)), 0.0, 1.0);
  }
  return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
}

Rgb MapColour(double v, double lo, double hi, bool log) { return MapColourAt(MapFraction(v, lo, hi, log)); }

void ChooseMapRange(double data_min, double data_max, double* lo, double* hi, bool* log) {
  data_max = std::max(data_max, 1e-6);
  data_min = std::clamp(data_min, 1e-6, data_max);
  *log = data_max / data_min > 20.0;
  if (*log) {
    *lo = NiceNumber(data_min, false);
    *hi = NiceNumber(data_max, true);
  } else {
    *lo = 0.0;
    *hi = NiceNumber(data_max, true);
  }
  if (!(*hi > *lo)) *hi = *lo * 2 + 1e-6;
}

std::vector<double> MapTicks(double lo, double hi, bool log) {
  std::vector<double> out;
  if (log) {
    for (double e = std::pow(10.0, std::floor(std::log10(lo))); e <= hi * 1.0001; e *= 10.0)
      for (double s : {1.0, 2.0, 5.0})
        if (s * e >= lo * 0.9999 && s * e <= hi * 1.0001) out.push_back(s * e);
    return out;
  }
  const double step = NiceNumber((hi - lo) / 5.0, true);
  for (double v = lo; v <= hi * 1.0001 + 1e-12; v += step) out.push_back(std::abs(v) < 1e-12 ? 0.0 : v);
  return out;
}

}  // namespace beams::render
