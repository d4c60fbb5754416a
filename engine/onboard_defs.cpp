#include "engine/onboard_defs.h"

#include <algorithm>
#include <cmath>

namespace beams {

DecoderDef MakeDecoderDef(const SceneDef& scene) {
  const SensorDef& s = scene.sensor;
  DecoderDef d;
  d.bit_ticks = s.bit_s * s.timer_hz;
  d.timeout_ticks = s.separation_bits * d.bit_ticks;
  d.bit_tolerance = s.bit_tolerance;
  d.min_code_hits = s.min_code_hits;
  d.min_window_bits = s.min_window_bits;
  d.grid_sigmas = s.grid_sigmas;
  // the receiver's interior edge jitter (engine/sweep.h), in ticks.
  d.rise_jitter_ticks = s.receiver.edge_jitter ? s.noise.edge_rise_jitter_s * s.timer_hz : 0.0;
  d.fall_jitter_ticks = s.receiver.edge_jitter ? s.noise.edge_fall_jitter_s * s.timer_hz : 0.0;
  // the simulated beacons' clocks are known: the grid widens by the largest of their errors.
  d.clock_drift_ppm = 0.0;
  d.steps_per_turn = s.steps_per_turn;
  d.zero_reference_rad = s.zero_reference_rad;
  for (const BeaconDef& b : scene.beacons) {
    d.codes.push_back(b.code);
    d.clock_drift_ppm = std::max(d.clock_drift_ppm, std::abs(b.drift_ppm));
  }
  return d;
}

CaptureHeader MakeCaptureHeader(const SensorDef& sensor, const std::string& robot) {
  CaptureHeader h;
  h.timer_hz = sensor.timer_hz;
  h.steps_per_turn = sensor.steps_per_turn;
  h.robot = robot;
  return h;
}

}  // namespace beams
