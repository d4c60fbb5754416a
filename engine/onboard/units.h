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

// wrap an angle to [0, 2pi). fmod(a, 2 pi) is a itself for |a| < 2 pi: the library call
// only for the others.
inline double WrapTwoPi(double a) {
  double w = std::abs(a) < kTwoPi ? a : std::fmod(a, kTwoPi);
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
