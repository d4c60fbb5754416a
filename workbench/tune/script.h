// The headless script of `beams tune` (docs/workbench.md "Script"): one
// interaction per line — drags of beacons and robots, slider moves, typed values, keys,
// snapshots — replayed through the same interactor and widgets as the window. This file
// only reads the text (no VTK, no SDL: the fuzz build links it with the engine alone);
// naming a beacon or robot is checked against the scene by ResolveScript.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace beams::tune {

// one key as the interactor sees it: the character (0 for keys without one) and the
// X11-style key name VTK uses ("s", "plus", "Tab", "Return", "Up", "F1").
struct KeySpec {
  char code = 0;
  std::string sym;
  bool ctrl = false;
  bool shift = false;
};

// "s", "+", "Tab", "ctrl+z", "shift+Up", ...: false and *why on an unknown name.
bool ParseKey(std::string_view name, KeySpec* key, std::string* why);
// the key of a printable ASCII character (33..126, and ' '); false for others.
bool KeyFromChar(char c, KeySpec* key);
// the names accepted by ParseKey besides printable characters.
std::vector<std::string> NamedKeys();

enum class ScriptOp {
  kDragBeacon,   // drag beacon B to X Y
  kDragRobot,    // drag robot R to X Y
  kRotateRobot,  // rotate robot R to DEG
  kDragPixels,   // drag from PX PY to PX PY
  kClick,        // click PX PY
  kSlider,       // slider power|code|lens to V
  kSetPower,     // set beacon B power_mw V
  kSetCode,      // set beacon B code K
  kSetLens,      // set sensor lens_area_mm2 V
  kKey,          // key NAME
  kOptimize,     // optimize
  kSnapshot,     // snapshot FILE.png
  kHud,          // hud
  kResize,       // resize W H (window pixels)
  kClose,        // close
};

enum class SliderKind { kPower, kCode, kLens };
const char* ToString(SliderKind kind);

struct ScriptCommand {
  ScriptOp op = ScriptOp::kHud;
  int line = 0;           // 1-based line in the script
  std::string text;       // the line as written (trimmed)
  std::string target;     // beacon or robot as written: "2" (1-based) or a name ("B2")
  int index = -1;         // resolved 0-based beacon or robot (ResolveScript)
  double x = 0.0;         // metres (drag), degrees (rotate), window pixels (drag from, click, resize)
  double y = 0.0;
  double to_x = 0.0;      // drag from: the end, window pixels
  double to_y = 0.0;
  double value = 0.0;     // slider / set: in the unit of the line (mW, mm2, code index)
  SliderKind slider = SliderKind::kPower;
  KeySpec key;
  std::string file;       // snapshot: a plain file name ending in .png
};

struct Script {
  bool ok = false;
  std::vector<ScriptCommand> commands;
  int error_line = 0;   // the first bad line (ok == false)
  std::string message;  // "SOURCE:LINE: ..." when !ok
};

// limits that keep a script bounded (refused with a message).
inline constexpr size_t kMaxScriptBytes = size_t{1} << 20;
inline constexpr size_t kMaxScriptLineBytes = 4096;
inline constexpr int kMaxWindowPx = 8192;
// the smallest window `beams tune` accepts: the table, the HUD and the side panel with its
// three sliders all fit (docs/workbench.md "Window size"); smaller is refused.
inline constexpr int kMinWindowWidthPx = 800;
inline constexpr int kMinWindowHeightPx = 560;
inline constexpr int kMaxTuneWindowPx = 4096;

// read a script; `source` names the file in messages ("run.tune:3: ...").
Script ParseScript(std::string_view text, std::string_view source);

// the beacons and robots of the scene, by name, for ResolveScript.
struct ScriptScene {
  std::vector<std::string> beacons;
  std::vector<std::string> robots;
  int code_family_size = 5;
};

// resolve every beacon / robot a script names (1-based index or name) and check the
// code indices against the family; false with the line's message (script.message).
bool ResolveScript(const ScriptScene& scene, std::string_view source, Script* script);

}  // namespace beams::tune
