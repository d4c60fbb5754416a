#include "workbench/triangulate_batch.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "workbench/cli_common.h"

namespace beams::cli {

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// the whole text as a finite number (a leading '+' allowed); false otherwise.
bool ToNumber(std::string_view text, double* v) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *v);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(*v);
}

// "bearing3_deg" -> 3 with prefix "bearing" and suffix "_deg"; 0 when it does not match.
int Numbered(std::string_view name, std::string_view prefix, std::string_view suffix) {
  if (name.size() <= prefix.size() + suffix.size() || name.substr(0, prefix.size()) != prefix ||
      name.substr(name.size() - suffix.size()) != suffix)
    return 0;
  const std::string_view digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  int k = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
  return ec == std::errc() && end == digits.data() + digits.size() && digits.front() != '0' && k > 0 ? k : 0;
}

std::string Shown(std::string_view found) {
  constexpr size_t kMax = 40;
  return found.size() <= kMax ? std::string(found) : std::string(found.substr(0, kMax)) + "...";
}

// a cursor over one JSON line: just what the bearing sets need (objects, arrays, numbers,
// null, plain strings as keys).
struct Json {
  std::string_view s;
  size_t i = 0;
  void Space() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
  }
  bool Eat(char c) {
    Space();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  // the text of the next token (up to a delimiter), for messages and numbers.
  std::string_view Token() {
    Space();
    size_t j = i;
    while (j < s.size() && s[j] != ',' && s[j] != ']' && s[j] != '}' && s[j] != ' ' && s[j] != '\t') ++j;
    return s.substr(i, j - i);
  }
};

}  // namespace

void BatchParser::Fail(int64_t number, const std::string& field, const std::string& expected,
                       std::string_view found) const {
  throw InputError(source_ + " line " + std::to_string(number) + ": " + field + ": expected " + expected + ", found \"" +
                   Shown(found) + "\"");
}

bool BatchParser::Parse(std::string_view line, int64_t number, BearingSet* set) {
  line = Trim(line);
  if (line.empty() || line.front() == '#') return false;
  if (format_ == BatchFormat::kAuto) format_ = line.front() == '{' ? BatchFormat::kJsonl : BatchFormat::kCsv;
  if (format_ == BatchFormat::kJsonl) {
    Jsonl(line, number, set);
    return true;
  }
  if (!header_) {
    Header(line, number);
    return false;
  }
  Csv(line, number, set);
  return true;
}

void BatchParser::Header(std::string_view line, int64_t number) {
  int bearings = 0, xs = 0, ys = 0;
  size_t start = 0;
  while (start <= line.size()) {
    size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) comma = line.size();
    const std::string_view name = Trim(line.substr(start, comma - start));
    Column c{Column::kBearing, 0};
    const int kb = Numbered(name, "bearing", "_deg"), kx = Numbered(name, "x", "_m"), ky = Numbered(name, "y", "_m");
    if (kb > 0) {
      c = {Column::kBearing, kb - 1};
      bearings = std::max(bearings, kb);
    } else if (kx > 0) {
      c = {Column::kX, kx - 1};
      xs = std::max(xs, kx);
    } else if (ky > 0) {
      c = {Column::kY, ky - 1};
      ys = std::max(ys, ky);
    } else {
      Fail(number, "CSV header, column " + std::to_string(columns_.size() + 1),
           "bearing1_deg, bearing2_deg, ... and optionally x1_m, y1_m, ... (the line's beacons)", name);
    }
    for (size_t j = 0; j < columns_.size(); ++j)
      if (columns_[j].kind == c.kind && columns_[j].index == c.index)
        Fail(number, "CSV header, column " + std::to_string(columns_.size() + 1), "each column once", name);
    columns_.push_back(c);
    names_.emplace_back(name);
    start = comma + 1;
  }
  // every bearing 1..n once; beacons: none, or x and y of each of the n.
  const int count = static_cast<int>(columns_.size());
  if (bearings == 0 || count != bearings + xs + ys || (xs + ys != 0 && (xs != bearings || ys != bearings)))
    Fail(number, "CSV header", "bearing1_deg ... bearingN_deg, each once, and either no beacons or x1_m, y1_m ... xN_m, yN_m",
         line);
  bearings_ = bearings;
  beacons_ = xs > 0;
  header_ = true;
}

void BatchParser::Csv(std::string_view line, int64_t number, BearingSet* set) const {
  set->bearings_deg.assign(static_cast<size_t>(bearings_), NAN);
  set->beacons_m.assign(beacons_ ? static_cast<size_t>(bearings_) : 0, Eigen::Vector2d::Zero());
  size_t start = 0, column = 0;
  while (start <= line.size()) {
    size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) comma = line.size();
    if (column >= columns_.size())
      Fail(number, "column " + std::to_string(column + 1), std::to_string(columns_.size()) + " columns (the header's)", line);
    const std::string_view cell = Trim(line.substr(start, comma - start));
    const Column& c = columns_[column];
    double v = NAN;
    if (c.kind == Column::kBearing && cell.empty()) {
      // a bearing not measured.
    } else if (!ToNumber(cell, &v)) {
      Fail(number, names_[column], c.kind == Column::kBearing ? "a finite angle in degrees or nothing" : "a finite number (m)",
           cell);
    }
    const size_t k = static_cast<size_t>(c.index);
    if (c.kind == Column::kBearing) set->bearings_deg[k] = v;
    else set->beacons_m[k][c.kind == Column::kX ? 0 : 1] = v;
    ++column;
    start = comma + 1;
  }
  if (column != columns_.size())
    Fail(number, "columns", std::to_string(columns_.size()) + " (the header's)", std::to_string(column));
}

void BatchParser::Jsonl(std::string_view line, int64_t number, BearingSet* set) const {
  set->bearings_deg.clear();
  set->beacons_m.clear();
  Json j{line};
  if (!j.Eat('{')) Fail(number, "line", "a JSON object {\"bearings_deg\": [...]}", line);
  bool bearings = false, beacons = false;
  // field() names the value only when it is bad.
  auto number_at = [&](const auto& field, double* v) {
    const std::string_view t = j.Token();
    if (!ToNumber(t, v)) Fail(number, field(), "a finite number", t);
    j.i += t.size();
  };
  if (!j.Eat('}')) {
    do {
      j.Space();
      const size_t key_start = j.i;
      if (!j.Eat('"')) Fail(number, "key", "a quoted field name", j.Token());
      const size_t close = line.find('"', j.i);
      if (close == std::string_view::npos) Fail(number, "key", "a quoted field name", line.substr(key_start));
      const std::string_view key = line.substr(j.i, close - j.i);
      j.i = close + 1;
      if (!j.Eat(':')) Fail(number, std::string(key), "':' after the field name", j.Token());
      if (key == "bearings_deg" && !bearings) {
        bearings = true;
        if (!j.Eat('[')) Fail(number, "bearings_deg", "an array of angles in degrees", j.Token());
        if (!j.Eat(']')) {
          do {
            double v = NAN;
            if (j.Token() == "null") j.i += 4;
            else number_at([&] { return "bearings_deg[" + std::to_string(set->bearings_deg.size()) + "]"; }, &v);
            set->bearings_deg.push_back(v);
          } while (j.Eat(','));
          if (!j.Eat(']')) Fail(number, "bearings_deg", "',' or ']'", j.Token());
        }
      } else if (key == "beacons_m" && !beacons) {
        beacons = true;
        if (!j.Eat('[')) Fail(number, "beacons_m", "an array of [x, y] in metres", j.Token());
        if (!j.Eat(']')) {
          do {
            auto field = [&] { return "beacons_m[" + std::to_string(set->beacons_m.size()) + "]"; };
            Eigen::Vector2d b;
            if (!j.Eat('[')) Fail(number, field(), "[x, y] in metres", j.Token());
            number_at([&] { return field() + "[0]"; }, &b.x());
            if (!j.Eat(',')) Fail(number, field(), "[x, y] in metres", j.Token());
            number_at([&] { return field() + "[1]"; }, &b.y());
            if (!j.Eat(']')) Fail(number, field(), "']' after x and y", j.Token());
            set->beacons_m.push_back(b);
          } while (j.Eat(','));
          if (!j.Eat(']')) Fail(number, "beacons_m", "',' or ']'", j.Token());
        }
      } else {
        Fail(number, std::string(key), "bearings_deg or beacons_m, each once", key);
      }
    } while (j.Eat(','));
    if (!j.Eat('}')) Fail(number, "line", "',' or '}'", j.Token());
  }
  j.Space();
  if (j.i != line.size()) Fail(number, "line", "nothing after the object", line.substr(j.i));
  if (!bearings) Fail(number, "bearings_deg", "the field (an array of angles in degrees)", line);
  if (beacons && set->beacons_m.size() != set->bearings_deg.size())
    Fail(number, "beacons_m", std::to_string(set->bearings_deg.size()) + " beacons, one per bearing",
         std::to_string(set->beacons_m.size()));
}

}  // namespace beams::cli
