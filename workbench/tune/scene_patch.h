// Saving a tuned scene in the same format (docs/workbench.md "Saving, and no lost work"): the scene file as it
// was loaded is patched in place, so only the numbers `beams tune` changed are rewritten
// and everything else — key order, layout, comments (scene files may hold // and /* */
// comments) — stays byte for byte. If the text cannot be patched (it is not plain enough
// to scan), the fallback is nlohmann::ordered_json: key order kept, layout re-indented,
// comments lost (nlohmann cannot keep them), and the note says so.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/scene.h"

namespace beams::tune {

// one field to write: its path of object keys / array indices from the root ("beacons",
// "1", "x_m") and the value as JSON text ("1.5003", "3", "\"C5b\"").
struct FieldEdit {
  std::vector<std::string> path;
  std::string value_json;
};

// the fields `beams tune` edits that differ between two scenes: per beacon x_m, y_m,
// code, power_mw; per robot x_m, y_m, heading_deg; sensor.lens_area_mm2. The scenes must
// have the same beacons and robots (tuning never adds or removes any).
std::vector<FieldEdit> TuneEdits(const SceneDef& before, const SceneDef& after);

// a number as JSON text: 12 significant digits, as short as they allow ("45.2", "100").
std::string JsonNumber(double v);

// apply edits to JSON text (comments allowed), changing nothing else: an existing value
// is replaced, a missing member is added to its object (missing objects on the way are
// created). False and *why when the text cannot be scanned or a path runs through a value
// that is not an object (or through an array index that does not exist).
bool PatchJsonText(std::string_view text, const std::vector<FieldEdit>& edits, std::string* out, std::string* why);

struct SaveText {
  std::string text;         // the file to write
  bool kept_layout = true;  // false: the ordered_json fallback was used
  std::string note;         // what the fallback lost, for the user
};

// the text that saves `after`, given the file `original_text` that holds `before`; it is
// checked by loading it back (the tuned fields must read back exactly). False and *why
// when neither way gives a scene that loads back to `after`.
// `text_path` is where `original_text` was read: a relative sensor.calibration that reaches no
// file from `source`'s folder is rewritten to name the same file from there (empty: the text
// is already there).
bool SceneSaveText(std::string_view original_text, const SceneDef& before, const SceneDef& after,
                   const std::string& source, SaveText* out, std::string* why, const std::string& text_path = "");

}  // namespace beams::tune
