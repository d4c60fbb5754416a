#include "capture.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace beams {

namespace {

// longest line read: beams' own lines are short; an export row holds a few dozen channels.
constexpr size_t kMaxBeamsLine = 64;
constexpr size_t kMaxLogicLine = 4096;
// times beyond this many ticks would overflow the tick counter.
constexpr double kMaxTicks = 9.0e18;

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (std::isspace(static_cast<unsigned char>(s[b])) || s[b] == '"')) ++b;
  while (e > b && (std::isspace(static_cast<unsigned char>(s[e - 1])) || s[e - 1] == '"')) --e;
  return s.substr(b, e - b);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

bool ParseDouble(const std::string& s, double* v) {
  const char* b = s.data();
  const char* e = b + s.size();
  const auto [p, ec] = std::from_chars(b, e, *v);
  return ec == std::errc() && p == e && std::isfinite(*v);
}

// the unit of a time column from its header ("Time [s]", "Time[us]", "seconds", ...):
// > 0 seconds per unit, 0 for a time column that names no unit, < 0 for no time column.
double TimeUnit_s(const std::string& header) {
  const std::string h = Lower(header);
  if (h == "seconds") return 1.0;
  if (h == "milliseconds") return 1e-3;
  if (h == "microseconds") return 1e-6;
  if (h == "nanoseconds") return 1e-9;
  if (h.rfind("time", 0) != 0) return -1.0;
  std::string unit;
  for (char c : h.substr(4))
    if (!std::isspace(static_cast<unsigned char>(c)) && c != '[' && c != ']' && c != '(' && c != ')' && c != '_')
      unit += c;
  if (unit.empty()) return 0.0;
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e-3;
  if (unit == "us" || unit == "\xc2\xb5s") return 1e-6;
  if (unit == "ns") return 1e-9;
  return -1.0;
}

// "; Samplerate: 200 kHz" (sigrok's CSV header comment) -> 200000; 0 when not one.
double SampleRateComment_hz(const std::string& line) {
  const size_t at = line.find("Samplerate:");
  if (at == std::string::npos) return 0.0;
  const std::vector<std::string> words = [&] {
    std::vector<std::string> w;
    std::string cur;
    for (char c : line.substr(at + 11)) {
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!cur.empty()) w.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!cur.empty()) w.push_back(cur);
    return w;
  }();
  double value = 0.0;
  if (words.size() != 2 || !ParseDouble(words[0], &value) || !(value > 0.0)) return 0.0;
  const std::string unit = Lower(words[1]);
  if (unit == "hz") return value;
  if (unit == "khz") return value * 1e3;
  if (unit == "mhz") return value * 1e6;
  if (unit == "ghz") return value * 1e9;
  return 0.0;
}

std::string Seconds(double s) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g s", s);
  return buf;
}

}  // namespace

const char* ToString(CaptureFormat format) {
  switch (format) {
    case CaptureFormat::kAuto: return "auto";
    case CaptureFormat::kBeams: return "beams";
    case CaptureFormat::kLogic: return "logic";
  }
  return "auto";
}

bool CaptureOptions::Validate(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(timer_hz > 0.0) || !std::isfinite(timer_hz)) return fail("timer_hz: expected a frequency > 0");
  if (!std::isfinite(time_offset_s)) return fail("time_offset_s: expected a finite time");
  if (!(time_unit_s >= 0.0) || !std::isfinite(time_unit_s)) return fail("time_unit_s: expected 0 or a unit > 0");
  if (!(sample_hz >= 0.0) || !std::isfinite(sample_hz)) return fail("sample_hz: expected 0 or a rate > 0");
  return true;
}

CaptureReader::CaptureReader(std::istream& in, std::string source, CaptureOptions options)
    : in_(in), source_(std::move(source)), options_(std::move(options)), format_(options_.format) {
  std::string why;
  if (!options_.Validate(&why)) error_ = source_ + ": capture options: " + why;
}

bool CaptureReader::Fail(const std::string& what) {
  error_ = source_ + ":" + std::to_string(line_) + ": " + what;
  return false;
}

bool CaptureReader::Comment() {
  if (text_.empty()) return true;
  if (text_[0] != '#' && text_[0] != ';') return false;
  if (const double hz = SampleRateComment_hz(text_); hz > 0.0) header_sample_hz_ = hz;
  return true;
}

bool CaptureReader::Next(Edge* edge) {
  if (!error_.empty()) return false;
  while (std::getline(in_, text_)) {
    ++line_;
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();
    if (Comment()) continue;
    if (format_ == CaptureFormat::kAuto) {
      // beams' header, or a line of two integers, is beams' format; anything else is an
      // export's header row.
      const size_t comma = text_.find(',');
      bool numbers = comma != std::string::npos && comma > 0 && comma + 1 < text_.size();
      for (size_t i = 0; numbers && i < text_.size(); ++i)
        numbers = i == comma || std::isdigit(static_cast<unsigned char>(text_[i]));
      format_ = text_ == "tick,level" || numbers ? CaptureFormat::kBeams : CaptureFormat::kLogic;
    }
    if (format_ == CaptureFormat::kLogic && !seen_data_) {
      seen_data_ = true;
      if (text_.size() > kMaxLogicLine) return Fail("expected a header row, found a line of " + std::to_string(text_.size()) + " characters");
      if (!StartLogic(SplitFields(text_))) return false;
      continue;
    }
    if (format_ == CaptureFormat::kLogic) {
      if (NextLogic(edge)) return true;
      if (!error_.empty()) return false;
      continue;
    }
    if (NextBeams(edge)) return true;
    if (!error_.empty()) return false;
  }
  return false;
}

bool CaptureReader::NextBeams(Edge* edge) {
  if (!seen_data_ && text_ == "tick,level") {
    seen_data_ = true;
    return false;
  }
  seen_data_ = true;
  if (text_.size() > kMaxBeamsLine)
    return Fail("expected \"tick,level\", found a line of " + std::to_string(text_.size()) + " characters");
  const size_t comma = text_.find(',');
  int64_t tick = 0;
  int level = 0;
  const char* b = text_.data();
  const char* e = b + text_.size();
  auto [tp, tec] = std::from_chars(b, b + (comma == std::string::npos ? text_.size() : comma), tick);
  if (comma == std::string::npos || tec != std::errc() || tp != b + comma || tick < 0)
    return Fail("expected \"tick,level\" with a tick >= 0, found \"" + text_ + "\"");
  auto [lp, lec] = std::from_chars(b + comma + 1, e, level);
  if (lec != std::errc() || lp != e || (level != 0 && level != 1))
    return Fail("expected a level 0 or 1, found \"" + text_.substr(comma + 1) + "\"");
  if (tick < last_tick_)
    return Fail("expected ticks in non-decreasing order, found " + std::to_string(tick) + " after " +
                std::to_string(last_tick_));
  if (level == last_level_)
    return Fail("expected levels to alternate, found two " + std::string(level ? "rising" : "falling") +
                " edges in a row");
  last_tick_ = tick;
  last_level_ = level;
  edge->tick = tick;
  edge->level = static_cast<uint8_t>(level);
  return true;
}

bool CaptureReader::StartLogic(const std::vector<std::string>& header) {
  columns_ = header.size();
  std::vector<int> logic;
  for (size_t i = 0; i < header.size(); ++i) {
    const double unit = TimeUnit_s(header[i]);
    if (unit >= 0.0 && time_column_ < 0 && i == 0) {
      time_column_ = static_cast<int>(i);
      unit_s_ = options_.time_unit_s > 0.0 ? options_.time_unit_s : unit;
      if (!(unit_s_ > 0.0))
        return Fail("expected a time column that names its unit (\"Time [s]\", \"Time [us]\", \"seconds\", ...) or a "
                    "given time unit, found \"" + header[i] + "\"");
      // libsigrok 0.5 writes sample k at k * floor(period) in whole units: with a sample
      // rate whose period is no whole number of units, the times are read as indices.
      if (header_sample_hz_ > 0.0) {
        const double period = 1.0 / (header_sample_hz_ * unit_s_);
        const double whole = std::floor(period + 1e-9);
        if (whole >= 1.0 && period - whole > 1e-6 * period) {
          truncated_period_ = whole;
          conversion_.times_from_sample_index = true;
          unit_s_ = 1.0 / header_sample_hz_;  // t becomes the sample index
        }
      }
      continue;
    }
    logic.push_back(static_cast<int>(i));
  }
  std::string names;
  for (int c : logic) names += (names.empty() ? "" : ", ") + ("\"" + header[static_cast<size_t>(c)] + "\"");
  if (logic.empty()) return Fail("expected a header row with a logic column, found \"" + text_ + "\"");
  if (time_column_ < 0) {
    const double hz = options_.sample_hz > 0.0 ? options_.sample_hz : header_sample_hz_;
    if (!(hz > 0.0))
      return Fail(std::string(options_.format == CaptureFormat::kAuto ? "expected \"tick,level\" lines (beams' capture) or " : "expected ") +
                  "a logic analyzer's CSV header with a time column (\"Time [s]\", ...) or a sample rate (a "
                  "\"; Samplerate:\" comment or a given rate), found \"" + text_ + "\"");
    unit_s_ = 1.0 / hz;
    conversion_.resolution_ticks = options_.timer_hz * unit_s_;
  }
  if (header_sample_hz_ > 0.0) conversion_.resolution_ticks = options_.timer_hz / header_sample_hz_;
  // the channel: a header name, else an index among the logic columns.
  int chosen = -1;
  if (options_.channel.empty()) chosen = logic[0];
  for (int c : logic)
    if (chosen < 0 && Lower(header[static_cast<size_t>(c)]) == Lower(options_.channel)) chosen = c;
  if (chosen < 0) {
    int index = -1;
    const auto [p, ec] = std::from_chars(options_.channel.data(), options_.channel.data() + options_.channel.size(), index);
    if (ec == std::errc() && p == options_.channel.data() + options_.channel.size() && index >= 0 &&
        index < static_cast<int>(logic.size()))
      chosen = logic[static_cast<size_t>(index)];
  }
  if (chosen < 0)
    return Fail("expected the channel \"" + options_.channel + "\" to be one of the logic columns " + names +
                " (or their index from 0)");
  logic_column_ = chosen;
  channel_name_ = header[static_cast<size_t>(chosen)];
  return true;
}

bool CaptureReader::NextLogic(Edge* edge) {
  if (text_.size() > kMaxLogicLine) return Fail("expected a row of " + std::to_string(columns_) + " values, found a line of " + std::to_string(text_.size()) + " characters");
  const std::vector<std::string> fields = SplitFields(text_);
  if (fields.size() != columns_)
    return Fail("expected " + std::to_string(columns_) + " values as in the header, found " +
                std::to_string(fields.size()) + " in \"" + text_ + "\"");
  double t = 0.0;
  if (time_column_ >= 0) {
    const std::string& text = fields[static_cast<size_t>(time_column_)];
    if (!ParseDouble(text, &t)) return Fail("expected a time, found \"" + text + "\"");
    if (header_sample_hz_ == 0.0) {
      // the quantum of the written times: one unit of their last decimal.
      const size_t point = text.find_first_of(".");
      const size_t exponent = text.find_first_of("eE");
      if (exponent == std::string::npos) {
        const size_t decimals = point == std::string::npos ? 0 : text.size() - point - 1;
        conversion_.resolution_ticks =
            std::max(conversion_.resolution_ticks, std::pow(10.0, -static_cast<double>(decimals)) * unit_s_ * options_.timer_hz);
      }
    }
    if (truncated_period_ > 0.0) {
      const double index = t / truncated_period_;
      if (std::abs(index - std::nearbyint(index)) > 1e-9 * std::max(1.0, index))
        return Fail("expected a time that is a multiple of " + std::to_string(static_cast<int64_t>(truncated_period_)) +
                    " (sigrok's whole-unit sample period at the header's sample rate), found \"" + text + "\"");
      t = std::nearbyint(index);
    }
  } else {
    t = static_cast<double>(conversion_.rows);
  }
  const double time_s = t * unit_s_ - options_.time_offset_s;
  const std::string& value = fields[static_cast<size_t>(logic_column_)];
  if (value != "0" && value != "1")
    return Fail("expected a logic level 0 or 1 in the column \"" + channel_name_ + "\", found \"" + value + "\"");
  const int level = (value == "1") != options_.active_low ? 1 : 0;
  if (conversion_.rows > 0) {
    if (time_s < last_time_s_)
      return Fail("expected times in non-decreasing order, found " + Seconds(time_s + options_.time_offset_s) +
                  " after " + Seconds(last_time_s_ + options_.time_offset_s));
  }
  ++conversion_.rows;
  last_time_s_ = time_s;
  if (last_level_ < 0) {
    last_level_ = level;  // the level the recording starts with: no edge
    return false;
  }
  if (level == last_level_) return false;
  const double exact = time_s * options_.timer_hz;
  if (!(exact >= -0.5))
    return Fail("expected times at or after the zero-switch pass (time offset " + Seconds(options_.time_offset_s) +
                "), found a change at " + Seconds(time_s + options_.time_offset_s));
  if (!(exact < kMaxTicks)) return Fail("expected a time under " + Seconds(kMaxTicks / options_.timer_hz) + ", found " + Seconds(time_s));
  const int64_t tick = std::llround(exact);
  conversion_.max_rounding_ticks = std::max(conversion_.max_rounding_ticks, std::abs(exact - static_cast<double>(tick)));
  ++conversion_.edges;
  last_level_ = level;
  last_tick_ = tick;
  edge->tick = tick;
  edge->level = static_cast<uint8_t>(level);
  return true;
}

void WriteCaptureHeader(std::ostream& out, const CaptureHeader& header) {
  out << "# beams capture v1: receiver edges latched by the capture module\n"
      << "# robot=" << header.robot << " timer_hz=" << header.timer_hz << " steps_per_turn=" << header.steps_per_turn
      << "\n"
      << "tick,level\n";
}

void WriteCaptureEdge(std::ostream& out, const Edge& edge) {
  out << edge.tick << ',' << static_cast<int>(edge.level) << '\n';
}

}  // namespace beams
