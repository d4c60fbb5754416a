// Capture files: the receiver edges as the capture module latches them (paper section
// IV-A), one "tick,level" line each (level 1 rising, 0 falling), ticks non-decreasing.
// Lines starting with '#' are comments; an optional header line "tick,level" may come
// before the first edge.
// Read as a stream, line by line, so a capture of any size uses bounded memory.
// The format is documented in docs/capture-format.md.
#pragma once

#include <istream>
#include <ostream>
#include <string>

#include "decoder.h"

namespace beams {

class CaptureReader {
 public:
  // `source` names the file in messages.
  CaptureReader(std::istream& in, std::string source);

  // the next edge; false at the end or on an error (then error() is set).
  bool Next(Edge* edge);
  const std::string& error() const { return error_; }
  int64_t line() const { return line_; }

 private:
  std::istream& in_;
  std::string source_;
  std::string text_;
  std::string error_;
  int64_t line_ = 0;
  int64_t last_tick_ = INT64_MIN;
  int last_level_ = -1;
  bool seen_data_ = false;
};

// what a capture file's header records: the timer the ticks count and the robot.
struct CaptureHeader {
  double timer_hz = 625000.0;
  int steps_per_turn = 62400;
  std::string robot;
};

// the first lines of a capture file written by beams.
void WriteCaptureHeader(std::ostream& out, const CaptureHeader& header);
void WriteCaptureEdge(std::ostream& out, const Edge& edge);

}  // namespace beams
