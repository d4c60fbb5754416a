// libFuzzer target: the scene loader on arbitrary bytes must return a result, never crash.
// A scene that loads must write back and load again, and writing is idempotent: the scene
// read back from its JSON writes the same JSON, so every field the writer emits survives a
// write and a read (a field the reader dropped would come back at its default and differ).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "engine/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const beams::SceneLoadResult r = beams::ParseScene(text, "fuzz.json");
  if (r.ok) {
    const std::string written = beams::SceneToJson(r.scene);
    const beams::SceneLoadResult again = beams::ParseScene(written, "again.json");
    if (!again.ok) __builtin_trap();
    if (beams::SceneToJson(again.scene) != written) __builtin_trap();
  }
  return 0;
}
