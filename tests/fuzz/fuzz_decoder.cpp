// libFuzzer target: the decoder fed arbitrary edge streams (any ticks, any levels, any
// order) and a code table drawn from the input: detections must stay well formed.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "engine/onboard/decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  beams::DecoderDef def;
  // the first byte picks the family size and the tolerance, the second the bit length.
  const int nc = 1 + data[0] % 9;
  def.codes = beams::CodeFamily(nc);
  def.bit_tolerance = 0.05 + 0.44 * (data[0] / 255.0);
  def.bit_ticks = 2.0 + data[1] % 64;
  def.timeout_ticks = 4.0 * def.bit_ticks;
  def.steps_per_turn = 62400;
  beams::Decoder decoder(def);
  std::vector<beams::Detection> out;
  // then 5-byte edges: 4 bytes of tick step (signed), 1 byte of level.
  int64_t tick = 0;
  for (size_t i = 2; i + 5 <= size; i += 5) {
    int32_t step;
    std::memcpy(&step, data + i, 4);
    tick += step % 100000;
    decoder.Push(beams::Edge{tick, static_cast<uint8_t>(data[i + 4] % 3)}, &out);
    if (data[i + 4] == 0xff) decoder.AdvanceTo(tick + 1000, &out);
  }
  decoder.Flush(&out);
  for (const beams::Detection& d : out) {
    if (d.tick_f < d.tick_r) __builtin_trap();
    if (d.status == beams::DetectionStatus::kAccepted && (d.id < 0 || d.id >= nc)) __builtin_trap();
    if (!(d.phi_b_rad >= 0.0 && d.phi_b_rad < 6.2832)) __builtin_trap();
  }
  return 0;
}
