// What a scene tells the onboard library (engine/onboard/): its plain definitions made from
// the scene's sensor, beacons and robots, so that the code a robot runs never sees a scene.
#pragma once

#include <string>

#include "engine/onboard/capture.h"
#include "engine/onboard/decoder.h"
#include "engine/scene.h"

namespace beams {

// the decoder of a scene: its sensor's timing and its beacons' codes, in beacon order.
DecoderDef MakeDecoderDef(const SceneDef& scene);

// the header of a capture of `robot`'s receiver under the scene's sensor.
CaptureHeader MakeCaptureHeader(const SensorDef& sensor, const std::string& robot);

}  // namespace beams
