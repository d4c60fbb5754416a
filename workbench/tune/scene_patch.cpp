#include "workbench/tune/scene_patch.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "engine/number_format.h"
#include "engine/onboard/units.h"

namespace beams::tune {

namespace {

constexpr size_t kNone = std::string::npos;
constexpr int kMaxDepth = 200;

std::string PathKey(const std::vector<std::string>& path, size_t n) {
  std::string k;
  for (size_t i = 0; i < n; ++i) k += path[i] + '\x1f';
  return k;
}

// where each value of a JSON text is, by path.
struct Node {
  size_t begin = 0, end = 0;  // the value's span
  char kind = 's';            // '{' object, '[' array, 's' anything else
  int members = 0;            // object / array
  size_t last_end = kNone;    // object: end of the last member's value
  size_t last_key = kNone;    // object: start of the last member's key
  size_t close = 0;           // object / array: the closing bracket
};

class Scanner {
 public:
  explicit Scanner(std::string_view text) : t_(text) {}

  bool Run(std::string* why) {
    Skip();
    if (!Value("", 0)) return *why = error_, false;
    Skip();
    if (i_ != t_.size()) return *why = At("text after the root value"), false;
    return true;
  }
  const std::map<std::string, Node>& nodes() const { return nodes_; }

 private:
  std::string At(const std::string& what) {
    size_t line = 1;
    for (size_t k = 0; k < std::min(i_, t_.size()); ++k) line += t_[k] == '\n';
    return what + " at line " + std::to_string(line);
  }
  bool Fail(const std::string& what) {
    if (error_.empty()) error_ = At(what);
    return false;
  }
  void Skip() {
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        ++i_;
      } else if (t_.substr(i_, 2) == "//") {
        while (i_ < t_.size() && t_[i_] != '\n') ++i_;
      } else if (t_.substr(i_, 2) == "/*") {
        const size_t e = t_.find("*/", i_ + 2);
        i_ = e == std::string_view::npos ? t_.size() : e + 2;
      } else {
        return;
      }
    }
  }
  // a string at i_; *plain is false when it holds an escape.
  bool String(std::string* out, bool* plain) {
    *plain = true;
    ++i_;
    const size_t start = i_;
    while (i_ < t_.size() && t_[i_] != '"') {
      if (t_[i_] == '\\') *plain = false, ++i_;
      ++i_;
    }
    if (i_ >= t_.size()) return Fail("an unterminated string");
    *out = std::string(t_.substr(start, i_ - start));
    ++i_;
    return true;
  }
  bool Value(const std::string& path, int depth) {
    if (depth > kMaxDepth) return Fail("nesting deeper than " + std::to_string(kMaxDepth));
    if (i_ >= t_.size()) return Fail("a value expected");
    Node n;
    n.begin = i_;
    const char c = t_[i_];
    if (c == '{' || c == '[') {
      n.kind = c;
      ++i_;
      Skip();
      const char close = c == '{' ? '}' : ']';
      while (i_ < t_.size() && t_[i_] != close) {
        if (n.members > 0) {
          if (t_[i_] != ',') return Fail("',' expected");
          ++i_;
          Skip();
        }
        std::string child = std::to_string(n.members);
        if (c == '{') {
          if (i_ >= t_.size() || t_[i_] != '"') return Fail("a key expected");
          n.last_key = i_;
          bool plain = true;
          if (!String(&child, &plain)) return false;
          if (!plain) return Fail("a key with an escape");
          Skip();
          if (i_ >= t_.size() || t_[i_] != ':') return Fail("':' expected");
          ++i_;
          Skip();
        }
        if (!Value(path + child + '\x1f', depth + 1)) return false;
        n.last_end = i_;
        ++n.members;
        Skip();
      }
      if (i_ >= t_.size()) return Fail(std::string("'") + close + "' expected");
      n.close = i_;
      ++i_;
    } else if (c == '"') {
      std::string s;
      bool plain = true;
      if (!String(&s, &plain)) return false;
    } else {
      while (i_ < t_.size() && std::string_view(",}] \t\r\n/").find(t_[i_]) == std::string_view::npos) ++i_;
      if (i_ == n.begin) return Fail("a value expected");
    }
    n.end = i_;
    if (!nodes_.emplace(path, n).second) return Fail("a duplicate key");
    return true;
  }

  std::string_view t_;
  size_t i_ = 0;
  std::string error_;
  std::map<std::string, Node> nodes_;
};

// members to add under one object: leaves and nested objects, in edit order.
struct Tree {
  std::vector<std::pair<std::string, std::string>> leaves;  // key, value text
  std::vector<std::pair<std::string, Tree>> children;
  std::vector<std::string> order;                           // keys in insertion order

  void Add(const std::vector<std::string>& path, size_t from, const std::string& value) {
    const std::string& key = path[from];
    if (from + 1 == path.size()) {
      leaves.emplace_back(key, value);
      order.push_back(key);
      return;
    }
    for (auto& [k, t] : children)
      if (k == key) return t.Add(path, from + 1, value);
    children.emplace_back(key, Tree{});
    order.push_back(key);
    children.back().second.Add(path, from + 1, value);
  }
  std::vector<std::string> Members() const {
    std::vector<std::string> out;
    for (const std::string& key : order) {
      for (const auto& [k, v] : leaves)
        if (k == key) out.push_back("\"" + k + "\": " + v);
      for (const auto& [k, t] : children)
        if (k == key) {
          std::string inner;
          for (const std::string& m : t.Members()) inner += (inner.empty() ? "" : ", ") + m;
          out.push_back("\"" + k + "\": {" + inner + "}");
        }
    }
    return out;
  }
};

struct Op {
  size_t pos = 0;
  size_t erase = 0;  // bytes replaced at pos (0: an insertion)
  std::string text;
};

// the indentation of the line holding position p.
std::string IndentAt(std::string_view text, size_t p) {
  const size_t bol = text.rfind('\n', p);
  size_t k = bol == std::string_view::npos ? 0 : bol + 1;
  const size_t start = k;
  while (k < text.size() && (text[k] == ' ' || text[k] == '\t')) ++k;
  return std::string(text.substr(start, k - start));
}

void AddField(std::vector<FieldEdit>* out, std::vector<std::string> path, std::string value) {
  out->push_back({std::move(path), std::move(value)});
}

std::string CodeJson(const BeaconDef& b) {
  if (b.code_index > 0) return std::to_string(b.code_index);
  return "\"" + BitString(b.code) + "\"";
}

bool Near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

// the tuned fields of `loaded` equal those of `want`.
bool SameTuned(const SceneDef& loaded, const SceneDef& want, std::string* why) {
  if (loaded.beacons.size() != want.beacons.size() || loaded.robots.size() != want.robots.size())
    return *why = "the beacons or robots changed in number", false;
  for (size_t b = 0; b < want.beacons.size(); ++b) {
    const BeaconDef &l = loaded.beacons[b], &w = want.beacons[b];
    if (!Near(l.pos_m.x(), w.pos_m.x()) || !Near(l.pos_m.y(), w.pos_m.y()) || !Near(l.power_w, w.power_w) ||
        l.code_index != w.code_index || l.code.bits != w.code.bits)
      return *why = "beacon " + w.name + " does not read back as tuned", false;
  }
  for (size_t r = 0; r < want.robots.size(); ++r) {
    const Pose2 &l = loaded.robots[r].pose, &w = want.robots[r].pose;
    if (!Near(l.pos_m.x(), w.pos_m.x()) || !Near(l.pos_m.y(), w.pos_m.y()) ||
        std::abs(WrapPi(l.heading_rad - w.heading_rad)) > 1e-9)
      return *why = "robot " + want.robots[r].name + " does not read back as tuned", false;
  }
  if (!Near(loaded.sensor.lens_area_m2, want.sensor.lens_area_m2)) return *why = "the lens area does not read back", false;
  return true;
}

// the fallback: the document through nlohmann::ordered_json (order kept, comments lost).
bool OrderedJsonText(std::string_view original, const std::vector<FieldEdit>& edits, std::string* out, std::string* why) {
  nlohmann::ordered_json doc;
  try {
    doc = nlohmann::ordered_json::parse(original.begin(), original.end(), nullptr, true, /*ignore_comments=*/true);
    for (const FieldEdit& e : edits) {
      nlohmann::ordered_json* at = &doc;
      for (const std::string& key : e.path) at = at->is_array() ? &(*at)[std::stoul(key)] : &(*at)[key];
      *at = nlohmann::ordered_json::parse(e.value_json);
    }
  } catch (const std::exception& ex) {
    *why = std::string("the scene could not be rewritten: ") + ex.what();
    return false;
  }
  *out = doc.dump(2) + "\n";
  return true;
}

}  // namespace

std::string JsonNumber(double v) {
  // 12 significant digits (the scene writer's precision), then the shortest text.
  return FormatJson(RoundSignificant(v, 12));
}

std::vector<FieldEdit> TuneEdits(const SceneDef& before, const SceneDef& after) {
  std::vector<FieldEdit> out;
  const size_t nb = std::min(before.beacons.size(), after.beacons.size());
  for (size_t b = 0; b < nb; ++b) {
    const BeaconDef &o = before.beacons[b], &n = after.beacons[b];
    const std::string i = std::to_string(b);
    if (o.pos_m.x() != n.pos_m.x()) AddField(&out, {"beacons", i, "x_m"}, JsonNumber(n.pos_m.x()));
    if (o.pos_m.y() != n.pos_m.y()) AddField(&out, {"beacons", i, "y_m"}, JsonNumber(n.pos_m.y()));
    if (o.code_index != n.code_index || o.code.bits != n.code.bits) AddField(&out, {"beacons", i, "code"}, CodeJson(n));
    if (o.power_w != n.power_w) AddField(&out, {"beacons", i, "power_mw"}, JsonNumber(n.power_w * 1e3));
  }
  const size_t nr = std::min(before.robots.size(), after.robots.size());
  for (size_t r = 0; r < nr; ++r) {
    const Pose2 &o = before.robots[r].pose, &n = after.robots[r].pose;
    const std::string i = std::to_string(r);
    if (o.pos_m.x() != n.pos_m.x()) AddField(&out, {"robots", i, "x_m"}, JsonNumber(n.pos_m.x()));
    if (o.pos_m.y() != n.pos_m.y()) AddField(&out, {"robots", i, "y_m"}, JsonNumber(n.pos_m.y()));
    if (o.heading_rad != n.heading_rad) AddField(&out, {"robots", i, "heading_deg"}, JsonNumber(RadToDeg(n.heading_rad)));
  }
  if (before.sensor.lens_area_m2 != after.sensor.lens_area_m2)
    AddField(&out, {"sensor", "lens_area_mm2"}, JsonNumber(after.sensor.lens_area_m2 * 1e6));
  return out;
}

bool PatchJsonText(std::string_view text, const std::vector<FieldEdit>& edits, std::string* out, std::string* why) {
  Scanner scan(text);
  if (!scan.Run(why)) return false;
  const std::map<std::string, Node>& nodes = scan.nodes();
  std::vector<Op> ops;
  std::map<std::string, Tree> inserts;  // by the deepest existing object
  for (const FieldEdit& e : edits) {
    if (e.path.empty()) return *why = "an empty path", false;
    if (auto it = nodes.find(PathKey(e.path, e.path.size())); it != nodes.end()) {
      ops.push_back({it->second.begin, it->second.end - it->second.begin, e.value_json});
      continue;
    }
    size_t k = e.path.size() - 1;
    while (k > 0 && !nodes.count(PathKey(e.path, k))) --k;
    const Node& parent = nodes.at(PathKey(e.path, k));
    if (parent.kind != '{') return *why = "\"" + e.path[k] + "\" is not an object (or the index does not exist)", false;
    inserts[PathKey(e.path, k)].Add(e.path, k, e.value_json);
  }
  for (const auto& [key, tree] : inserts) {
    const Node& n = nodes.at(key);
    const std::vector<std::string> members = tree.Members();
    const bool multiline = n.members > 0 && text.substr(n.begin, n.close - n.begin).find('\n') != std::string_view::npos;
    const std::string sep = multiline ? ",\n" + IndentAt(text, n.last_key) : std::string(", ");
    std::string add;
    for (size_t m = 0; m < members.size(); ++m) add += (m || n.members > 0 ? sep : "") + members[m];
    ops.push_back({n.members > 0 ? n.last_end : n.begin + 1, 0, add});
  }
  // from the end backwards so earlier positions stay valid; an insertion at the end of a
  // replaced value goes first.
  std::stable_sort(ops.begin(), ops.end(), [](const Op& a, const Op& b) { return a.pos > b.pos; });
  std::string s(text);
  for (const Op& op : ops) s.replace(op.pos, op.erase, op.text);
  *out = std::move(s);
  return true;
}

namespace {

// the edit that keeps a relative sensor.calibration naming its file when the scene moves
// from `from_path`'s folder to `to_path`'s; none when the name reaches a file from there too.
std::vector<FieldEdit> CalibrationMove(std::string_view text, const std::string& from_path, const std::string& to_path) {
  namespace fs = std::filesystem;
  if (from_path.empty()) return {};
  const nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false, /*ignore_comments=*/true);
  if (!doc.is_object() || !doc.contains("sensor") || !doc["sensor"].is_object()) return {};
  const nlohmann::json& node = doc["sensor"].value("calibration", nlohmann::json());
  if (!node.is_string() || fs::path(node.get<std::string>()).is_relative() == false) return {};
  std::error_code ec;
  const fs::path from = fs::absolute(fs::path(from_path), ec).parent_path();
  const fs::path to = fs::absolute(fs::path(to_path), ec).parent_path();
  if (ec || from.lexically_normal() == to.lexically_normal() || fs::exists(to / node.get<std::string>(), ec)) return {};
  const fs::path moved = (from / node.get<std::string>()).lexically_normal().lexically_relative(to.lexically_normal());
  if (moved.empty()) return {};
  return {FieldEdit{{"sensor", "calibration"}, nlohmann::json(moved.generic_string()).dump()}};
}

}  // namespace

bool SceneSaveText(std::string_view original_text, const SceneDef& before, const SceneDef& after,
                   const std::string& source, SaveText* out, std::string* why, const std::string& text_path) {
  std::vector<FieldEdit> edits = TuneEdits(before, after);
  for (FieldEdit& e : CalibrationMove(original_text, text_path, source)) edits.push_back(std::move(e));
  std::string text, patch_why;
  if (PatchJsonText(original_text, edits, &text, &patch_why)) {
    const SceneLoadResult r = ParseScene(text, source);
    if (r.ok && SameTuned(r.scene, after, &patch_why)) {
      *out = {std::move(text), true, ""};
      return true;
    }
    if (!r.ok) patch_why = r.message;
  }
  if (!OrderedJsonText(original_text, edits, &text, why)) return false;
  const SceneLoadResult r = ParseScene(text, source);
  if (!r.ok) return *why = r.message, false;
  if (!SameTuned(r.scene, after, why)) return false;
  *out = {std::move(text), false,
          "the file was re-indented and its comments were dropped (nlohmann::json cannot keep them; the in-place patch "
          "failed: " + patch_why + ")"};
  return true;
}

}  // namespace beams::tune
