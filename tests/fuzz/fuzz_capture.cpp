// libFuzzer target: the capture reader (both formats, told apart as the CLI does) and the
// decoder behind it on arbitrary bytes.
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
  int level = -1;
  while (reader.Next(&edge)) {
    // the reader only hands out non-negative, non-decreasing ticks and alternating levels,
    // in either format (beams' own or a logic analyzer's export).
    if (edge.tick < 0 || edge.tick < last || edge.level > 1 || edge.level == level) __builtin_trap();
    last = edge.tick;
    level = edge.level;
    decoder.Push(edge, &out);
  }
  decoder.Flush(&out);
  return 0;
}
