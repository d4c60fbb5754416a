#include "engine/optics.h"

#include <algorithm>
#include <cmath>

#include "engine/onboard/units.h"

namespace beams {

double PeakPower_w(const SensorDef& sensor, double power_w, double distance_m) {
  const double d = std::max(distance_m, kMinDistance_m);
  return power_w * sensor.lens_area_m2 / (4.0 * kPi * d * d);
}

double ReceivedPower_w(const SensorDef& sensor, double power_w, double distance_m, double offset_rad) {
  const double s = sensor.fov_sigma_rad;
  return PeakPower_w(sensor, power_w, distance_m) * std::exp(-offset_rad * offset_rad / (2.0 * s * s));
}

double HalfWindow_rad(const SensorDef& sensor, double power_w, double distance_m) {
  const double ratio = PeakPower_w(sensor, power_w, distance_m) / sensor.threshold_w;
  if (!(ratio > 1.0)) return 0.0;
  return std::min(kPi, sensor.fov_sigma_rad * std::sqrt(2.0 * std::log(ratio)));
}

double MaxRange_m(const SensorDef& sensor, double power_w) {
  return std::sqrt(power_w * sensor.lens_area_m2 / (4.0 * kPi * sensor.threshold_w));
}

double DistanceForWindow_m(const SensorDef& sensor, double power_w, double window_rad) {
  const double h = 0.5 * window_rad / sensor.fov_sigma_rad;
  const double d = MaxRange_m(sensor, power_w) * std::exp(-0.25 * h * h);
  return d < kMinDistance_m ? 0.0 : d;
}

double PowerForWindow_w(const SensorDef& sensor, double distance_m, double window_rad) {
  const double h = 0.5 * window_rad / sensor.fov_sigma_rad;
  const double d = std::max(distance_m, kMinDistance_m);
  return sensor.threshold_w * std::exp(0.5 * h * h) * 4.0 * kPi * d * d / sensor.lens_area_m2;
}

double BitsInWindow(const SensorDef& sensor, double window_rad) {
  return window_rad / sensor.omega_rad_per_s() / sensor.bit_s;
}

}  // namespace beams
