// onboard_defs.h: what a scene hands the onboard library, field by field.
#include "engine/onboard_defs.h"

#include <gtest/gtest.h>

#include <sstream>

namespace beams {
namespace {

TEST(OnboardDefs, DecoderOfAScene) {
  SceneDef s = DefaultScene();
  s.sensor.timer_hz = 500000.0;
  s.sensor.bit_s = 40e-6;
  s.sensor.separation_bits = 5.0;
  s.sensor.bit_tolerance = 0.3;
  s.sensor.min_code_hits = 2;
  s.sensor.steps_per_turn = 50000;
  s.sensor.zero_reference_rad = 0.25;
  const DecoderDef d = MakeDecoderDef(s);
  EXPECT_DOUBLE_EQ(d.bit_ticks, 20.0);  // 40 us at 500 kHz
  EXPECT_DOUBLE_EQ(d.timeout_ticks, 100.0);
  EXPECT_EQ(d.bit_tolerance, 0.3);
  EXPECT_EQ(d.min_code_hits, 2);
  EXPECT_EQ(d.steps_per_turn, 50000);
  EXPECT_EQ(d.zero_reference_rad, 0.25);
  ASSERT_EQ(d.codes.size(), s.beacons.size());
  for (size_t i = 0; i < d.codes.size(); ++i) EXPECT_EQ(d.codes[i].bits, s.beacons[i].code.bits);
  std::string why;
  EXPECT_TRUE(d.Validate(&why)) << why;
}

TEST(OnboardDefs, TheBitGridOfAScene) {
  SceneDef s = DefaultScene();
  s.sensor.grid_sigmas = 4.0;
  s.sensor.noise.edge_rise_jitter_s = 0.8e-6;
  s.sensor.noise.edge_fall_jitter_s = 0.4e-6;
  s.beacons[1].drift_ppm = -45.0;
  s.beacons[2].drift_ppm = 20.0;
  DecoderDef d = MakeDecoderDef(s);
  EXPECT_EQ(d.grid_sigmas, 4.0);
  EXPECT_DOUBLE_EQ(d.rise_jitter_ticks, 0.5);  // 0.8 us at 625 kHz
  EXPECT_DOUBLE_EQ(d.fall_jitter_ticks, 0.25);
  EXPECT_EQ(d.clock_drift_ppm, 45.0) << "the largest clock error of the beacons";
  // a receiver without edge jitter: the latch alone.
  s.sensor.receiver.edge_jitter = false;
  d = MakeDecoderDef(s);
  EXPECT_EQ(d.rise_jitter_ticks, 0.0);
  EXPECT_EQ(d.fall_jitter_ticks, 0.0);
}

TEST(OnboardDefs, CaptureHeaderOfASensor) {
  SensorDef sensor;
  sensor.timer_hz = 1e6;
  sensor.steps_per_turn = 100000;
  std::ostringstream out;
  WriteCaptureHeader(out, MakeCaptureHeader(sensor, "R2"));
  EXPECT_EQ(out.str(),
            "# beams capture v1: receiver edges latched by the capture module\n"
            "# robot=R2 timer_hz=1e+06 steps_per_turn=100000\n"
            "tick,level\n");
}

}  // namespace
}  // namespace beams
