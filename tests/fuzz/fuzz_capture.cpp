// libFuzzer target: the capture reader and the decoder behind it on arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "engine/onboard/capture.h"
#include "engine/onboard_defs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  beams::CaptureReader reader(in, "fuzz.csv");
  beams::Decoder decoder(beams::MakeDecoderDef(beams::DefaultScene()));
  std::vector<beams::Detection> out;
  beams::Edge edge;
  int64_t last = -1;
  while (reader.Next(&edge)) {
    // the reader only hands out non-decreasing ticks and alternating levels.
    if (edge.tick < last || edge.level > 1) __builtin_trap();
    last = edge.tick;
    decoder.Push(edge, &out);
  }
  decoder.Flush(&out);
  return 0;
}
