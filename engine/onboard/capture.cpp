#include "capture.h"

#include <charconv>

namespace beams {

CaptureReader::CaptureReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

bool CaptureReader::Next(Edge* edge) {
  while (std::getline(in_, text_)) {
    ++line_;
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();
    if (text_.empty() || text_[0] == '#') continue;
    if (!seen_data_ && text_ == "tick,level") {
      seen_data_ = true;
      continue;
    }
    seen_data_ = true;
    const std::string where = source_ + ":" + std::to_string(line_) + ": ";
    if (text_.size() > 64) {
      error_ = where + "expected \"tick,level\", found a line of " + std::to_string(text_.size()) + " characters";
      return false;
    }
    const size_t comma = text_.find(',');
    int64_t tick = 0;
    int level = 0;
    const char* b = text_.data();
    const char* e = b + text_.size();
    auto [tp, tec] = std::from_chars(b, b + (comma == std::string::npos ? text_.size() : comma), tick);
    if (comma == std::string::npos || tec != std::errc() || tp != b + comma || tick < 0) {
      error_ = where + "expected \"tick,level\" with a tick >= 0, found \"" + text_ + "\"";
      return false;
    }
    auto [lp, lec] = std::from_chars(b + comma + 1, e, level);
    if (lec != std::errc() || lp != e || (level != 0 && level != 1)) {
      error_ = where + "expected a level 0 or 1, found \"" + text_.substr(comma + 1) + "\"";
      return false;
    }
    if (tick < last_tick_) {
      error_ = where + "expected ticks in non-decreasing order, found " + std::to_string(tick) + " after " +
               std::to_string(last_tick_);
      return false;
    }
    if (level == last_level_) {
      error_ = where + "expected levels to alternate, found two " + std::string(level ? "rising" : "falling") +
               " edges in a row";
      return false;
    }
    last_tick_ = tick;
    last_level_ = level;
    edge->tick = tick;
    edge->level = static_cast<uint8_t>(level);
    return true;
  }
  return false;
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
