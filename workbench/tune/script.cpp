#include "workbench/tune/script.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

namespace beams::tune {

namespace {

// X11 key names of the punctuation VTK reports.
constexpr std::pair<char, const char*> kPunctuation[] = {
    {'+', "plus"},       {'-', "minus"},       {'=', "equal"},     {'[', "bracketleft"}, {']', "bracketright"},
    {',', "comma"},      {'.', "period"},      {'/', "slash"},     {'?', "question"},    {';', "semicolon"},
    {'\'', "apostrophe"}, {'`', "grave"},       {'\\', "backslash"}, {'!', "exclam"},      {'@', "at"},
    {'#', "numbersign"}, {'$', "dollar"},      {'%', "percent"},   {'^', "asciicircum"}, {'&', "ampersand"},
    {'*', "asterisk"},   {'(', "parenleft"},   {')', "parenright"}, {'_', "underscore"},  {'{', "braceleft"},
    {'}', "braceright"}, {'|', "bar"},         {':', "colon"},     {'"', "quotedbl"},    {'<', "less"},
    {'>', "greater"},    {'~', "asciitilde"},  {' ', "space"},
};

// keys without a printable character: script name, VTK name, the character they carry.
struct NamedKey {
  const char* name;
  const char* sym;
  char code;
};
constexpr NamedKey kNamed[] = {
    {"Tab", "Tab", '\t'},     {"Return", "Return", '\r'}, {"Enter", "Return", '\r'},   {"Escape", "Escape", 27},
    {"Esc", "Escape", 27},     {"BackSpace", "BackSpace", 8}, {"Delete", "Delete", 127}, {"space", "space", ' '},
    {"Up", "Up", 0},           {"Down", "Down", 0},        {"Left", "Left", 0},         {"Right", "Right", 0},
    {"Home", "Home", 0},       {"End", "End", 0},          {"F1", "F1", 0},
};

bool IEquals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y)); });
}

bool StartsWithI(std::string_view s, std::string_view prefix) {
  return s.size() > prefix.size() && IEquals(s.substr(0, prefix.size()), prefix);
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string Quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) out += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
  return out + "\"";
}

// a finite number in [lo, hi], or *why.
bool Number(std::string_view tok, double lo, double hi, const char* what, double* out, std::string* why) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || end != tok.data() + tok.size() || !std::isfinite(v)) {
    *why = std::string("expected ") + what + " (a number), found " + Quoted(tok);
    return false;
  }
  if (v < lo || v > hi) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "expected %s in [%g, %g], found %s", what, lo, hi, std::string(tok).c_str());
    *why = buf;
    return false;
  }
  *out = v;
  return true;
}

bool PlainPngName(std::string_view name) {
  if (name.size() < 5 || name.size() > 200 || !name.ends_with(".png") || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
}

constexpr const char* kUsage =
    "expected one of: drag beacon B to X Y | drag robot R to X Y | rotate robot R to DEG | "
    "drag from PX PY to PX PY | click PX PY | slider power|code|lens to V | set beacon B power_mw V | "
    "set beacon B code K | set sensor lens_area_mm2 V | key NAME | optimize | snapshot FILE.png | resize W H | hud | close";

// one non-empty line into *cmd, or *why.
bool ParseLine(const std::vector<std::string_view>& t, ScriptCommand* cmd, std::string* why) {
  const std::string_view verb = t[0];
  auto want = [&](size_t n) {
    if (t.size() == n) return true;
    *why = std::string("\"") + std::string(verb) + "\" takes " + std::to_string(n - 1) + " words here, found " +
           std::to_string(t.size() - 1) + "; " + kUsage;
    return false;
  };
  auto word = [&](size_t i, std::string_view expected) {
    if (t[i] == expected) return true;
    *why = "expected \"" + std::string(expected) + "\" as word " + std::to_string(i + 1) + ", found " + Quoted(t[i]);
    return false;
  };
  constexpr double kMaxM = 1e3, kMaxDeg = 1e6;
  const double kMaxPx = kMaxWindowPx - 1;
  if (verb == "drag" && t.size() >= 2 && t[1] == "from") {
    cmd->op = ScriptOp::kDragPixels;
    return want(7) && Number(t[2], 0, kMaxPx, "PX", &cmd->x, why) && Number(t[3], 0, kMaxPx, "PY", &cmd->y, why) &&
           word(4, "to") && Number(t[5], 0, kMaxPx, "PX", &cmd->to_x, why) && Number(t[6], 0, kMaxPx, "PY", &cmd->to_y, why);
  }
  if (verb == "drag") {
    if (!want(6)) return false;
    if (t[1] == "beacon") cmd->op = ScriptOp::kDragBeacon;
    else if (t[1] == "robot") cmd->op = ScriptOp::kDragRobot;
    else return *why = "drag what? expected \"beacon\", \"robot\" or \"from\", found " + Quoted(t[1]), false;
    cmd->target = std::string(t[2]);
    return word(3, "to") && Number(t[4], -kMaxM, kMaxM, "X in metres", &cmd->x, why) &&
           Number(t[5], -kMaxM, kMaxM, "Y in metres", &cmd->y, why);
  }
  if (verb == "rotate") {
    cmd->op = ScriptOp::kRotateRobot;
    if (!want(5) || !word(1, "robot") || !word(3, "to")) return false;
    cmd->target = std::string(t[2]);
    return Number(t[4], -kMaxDeg, kMaxDeg, "a heading in degrees", &cmd->x, why);
  }
  if (verb == "click") {
    cmd->op = ScriptOp::kClick;
    return want(3) && Number(t[1], 0, kMaxPx, "PX", &cmd->x, why) && Number(t[2], 0, kMaxPx, "PY", &cmd->y, why);
  }
  if (verb == "resize") {
    cmd->op = ScriptOp::kResize;
    return want(3) && Number(t[1], kMinWindowWidthPx, kMaxTuneWindowPx, "a window width in pixels", &cmd->x, why) &&
           Number(t[2], kMinWindowHeightPx, kMaxTuneWindowPx, "a window height in pixels", &cmd->y, why);
  }
  if (verb == "slider") {
    cmd->op = ScriptOp::kSlider;
    if (!want(4)) return false;
    if (t[1] == "power") cmd->slider = SliderKind::kPower;
    else if (t[1] == "code") cmd->slider = SliderKind::kCode;
    else if (t[1] == "lens") cmd->slider = SliderKind::kLens;
    else return *why = "expected a slider: power, code or lens, found " + Quoted(t[1]), false;
    return word(2, "to") && Number(t[3], 0, 1e6, "a slider value", &cmd->value, why);
  }
  if (verb == "set") {
    if (t.size() >= 2 && t[1] == "sensor") {
      cmd->op = ScriptOp::kSetLens;
      return want(4) && word(2, "lens_area_mm2") && Number(t[3], 1.0, 1e5, "a lens area in mm2", &cmd->value, why);
    }
    if (!want(5)) return false;
    if (t[1] != "beacon") return *why = "set what? expected \"beacon\" or \"sensor\", found " + Quoted(t[1]), false;
    cmd->target = std::string(t[2]);
    if (t[3] == "power_mw") {
      cmd->op = ScriptOp::kSetPower;
      return Number(t[4], 0.1, 1e5, "an LED power in mW", &cmd->value, why);
    }
    if (t[3] == "code") {
      cmd->op = ScriptOp::kSetCode;
      if (!Number(t[4], 1, 9, "a code index", &cmd->value, why)) return false;
      if (cmd->value != std::floor(cmd->value)) return *why = "expected a whole code index, found " + Quoted(t[4]), false;
      return true;
    }
    return *why = "expected a beacon field power_mw or code, found " + Quoted(t[3]), false;
  }
  if (verb == "key") {
    cmd->op = ScriptOp::kKey;
    return want(2) && ParseKey(t[1], &cmd->key, why);
  }
  if (verb == "snapshot") {
    cmd->op = ScriptOp::kSnapshot;
    if (!want(2)) return false;
    if (!PlainPngName(t[1]))
      return *why = "expected a plain file name ending in .png (letters, digits, . _ -), found " + Quoted(t[1]), false;
    cmd->file = std::string(t[1]);
    return true;
  }
  if (verb == "optimize" || verb == "hud" || verb == "close") {
    cmd->op = verb == "optimize" ? ScriptOp::kOptimize : verb == "hud" ? ScriptOp::kHud : ScriptOp::kClose;
    return want(1);
  }
  *why = "unknown command " + Quoted(verb) + "; " + kUsage;
  return false;
}

// a 1-based index or a name among `names`; -1 and *why otherwise.
int Resolve(const std::string& target, const std::vector<std::string>& names, const char* what, std::string* why) {
  int index = -1;
  const auto [end, ec] = std::from_chars(target.data(), target.data() + target.size(), index);
  if (ec == std::errc() && end == target.data() + target.size()) {
    if (index >= 1 && index <= static_cast<int>(names.size())) return index - 1;
  } else {
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == target) return static_cast<int>(k);
  }
  std::string list;
  for (size_t k = 0; k < names.size(); ++k) list += (k ? ", " : "") + std::to_string(k + 1) + " = " + names[k];
  *why = std::string("no ") + what + " " + Quoted(target) + "; the scene has " + std::to_string(names.size()) + " " +
         what + (names.size() == 1 ? "" : "s") + (names.empty() ? "" : " (" + list + ")");
  return -1;
}

}  // namespace

bool KeyFromChar(char c, KeySpec* key) {
  if (c < 32 || c > 126) return false;
  *key = KeySpec{};
  key->code = c;
  if (std::isalnum(static_cast<unsigned char>(c))) {
    key->sym = std::string(1, c);
    return true;
  }
  for (const auto& [ch, sym] : kPunctuation)
    if (ch == c) {
      key->sym = sym;
      return true;
    }
  return false;
}

std::vector<std::string> NamedKeys() {
  std::vector<std::string> out;
  for (const NamedKey& k : kNamed) out.emplace_back(k.name);
  return out;
}

bool ParseKey(std::string_view name, KeySpec* key, std::string* why) {
  bool ctrl = false, shift = false;
  for (;;) {
    if (StartsWithI(name, "ctrl+")) ctrl = true, name.remove_prefix(5);
    else if (StartsWithI(name, "shift+")) shift = true, name.remove_prefix(6);
    else break;
  }
  KeySpec k;
  bool found = name.size() == 1 && KeyFromChar(name[0], &k);
  for (const NamedKey& n : kNamed)
    if (!found && IEquals(name, n.name)) {
      k = KeySpec{};
      k.code = n.code;
      k.sym = n.sym;
      found = true;
    }
  if (!found) {
    std::string names;
    for (const NamedKey& n : kNamed) names += std::string(names.empty() ? "" : ", ") + n.name;
    *why = "unknown key " + Quoted(name) + "; expected a printable character or one of " + names +
           ", optionally after ctrl+ or shift+";
    return false;
  }
  k.ctrl = ctrl;
  k.shift = shift || std::isupper(static_cast<unsigned char>(k.code));
  *key = k;
  return true;
}

const char* ToString(SliderKind kind) {
  switch (kind) {
    case SliderKind::kPower: return "power";
    case SliderKind::kCode: return "code";
    case SliderKind::kLens: return "lens";
  }
  return "?";
}

Script ParseScript(std::string_view text, std::string_view source) {
  Script s;
  const std::string src(source);
  if (text.size() > kMaxScriptBytes) {
    s.message = src + ": a script of at most " + std::to_string(kMaxScriptBytes) + " bytes, found " + std::to_string(text.size());
    return s;
  }
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    auto fail = [&](const std::string& why) {
      s.ok = false;
      s.error_line = line_no;
      s.message = src + ":" + std::to_string(line_no) + ": " + why;
      s.commands.clear();
      return s;
    };
    if (line.size() > kMaxScriptLineBytes)
      return fail("a line of at most " + std::to_string(kMaxScriptLineBytes) + " bytes, found " + std::to_string(line.size()));
    if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    for (char c : line)
      if (c != '\t' && (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126))
        return fail("unexpected byte " + std::to_string(static_cast<unsigned char>(c)) + " (scripts are plain ASCII)");
    const std::vector<std::string_view> tokens = Split(line);
    if (tokens.empty()) continue;
    ScriptCommand cmd;
    cmd.line = line_no;
    for (size_t k = 0; k < tokens.size(); ++k) cmd.text += (k ? " " : "") + std::string(tokens[k]);
    std::string why;
    if (!ParseLine(tokens, &cmd, &why)) return fail(why);
    s.commands.push_back(std::move(cmd));
  }
  s.ok = true;
  return s;
}

bool ResolveScript(const ScriptScene& scene, std::string_view source, Script* script) {
  for (ScriptCommand& c : script->commands) {
    std::string why;
    switch (c.op) {
      case ScriptOp::kDragBeacon:
      case ScriptOp::kSetPower:
      case ScriptOp::kSetCode: c.index = Resolve(c.target, scene.beacons, "beacon", &why); break;
      case ScriptOp::kDragRobot:
      case ScriptOp::kRotateRobot: c.index = Resolve(c.target, scene.robots, "robot", &why); break;
      default: break;
    }
    if (why.empty() && c.op == ScriptOp::kSetCode && c.value > scene.code_family_size)
      why = "expected a code index in [1, " + std::to_string(scene.code_family_size) +
            "] (sensor.code_family_size), found " + std::to_string(static_cast<int>(c.value));
    if (why.empty() && c.op == ScriptOp::kSlider && c.slider == SliderKind::kCode &&
        (c.value < 1 || c.value > scene.code_family_size))
      why = "expected a code index in [1, " + std::to_string(scene.code_family_size) + "], found " + std::to_string(c.value);
    if (!why.empty()) {
      script->ok = false;
      script->error_line = c.line;
      script->message = std::string(source) + ":" + std::to_string(c.line) + ": " + c.text + ": " + why;
      return false;
    }
  }
  return true;
}

}  // namespace beams::tune
