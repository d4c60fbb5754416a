// Unit conversions and angle helpers. SI inside the engine (m, s, rad); degrees,
// millimetres, microseconds and milliwatts only at the edges, converted here.
#pragma once

#include <cmath>
#include <numbers>

namespace beams {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }
constexpr double UsToS(double us) { return us * 1e-6; }
constexpr double SToUs(double s) { return s * 1e6; }
constexpr double MwToW(double mw) { return mw * 1e-3; }
constexpr double Mm2ToM2(double mm2) { return mm2 * 1e-6; }

// wrap an angle to [0, 2pi). fmod(a, 2 pi) is |a| - n 2 pi with a's sign; below three
// turns (n = 0, 1 or 2) that difference is exact in doubles (Sterbenz: |a| within a factor 2
// of n 2 pi), so it is fmod's value without the library call, which only the others take.
inline double WrapTwoPi(double a) {
  const double m = std::abs(a);
  double w = a;
  if (m >= kTwoPi) {
    const double r = m < 2.0 * kTwoPi ? m - kTwoPi : m - 2.0 * kTwoPi;
    w = r < kTwoPi && m <= 4.0 * kTwoPi ? std::copysign(r, a) : std::fmod(a, kTwoPi);
  }
  if (w < 0) w += kTwoPi;
  if (w >= kTwoPi) w = 0.0;
  return w;
}

// wrap an angle to [-pi, pi).
inline double WrapPi(double a) {
  double w = WrapTwoPi(a + kPi) - kPi;
  return w;
}

}  // namespace beams
