// Capture files: the receiver edges as the capture module latches them (paper section
// IV-A). Two kinds are read, as a stream, line by line, so a capture of any size (or one
// that is still being written: a serial port, `tail -f`) uses bounded memory:
// - beams' own: one "tick,level" line per edge (level 1 rising, 0 falling), ticks of the
//   sensor's timer, non-decreasing; '#' comments; an optional "tick,level" header;
// - a logic analyzer's CSV export (sigrok-cli and PulseView, Saleae Logic): a header row
//   naming a time column and one or more logic columns, one row per sample or per change;
//   times are turned into timer ticks (round(time * timer_hz)) and the rounding is measured.
// The formats are documented in docs/capture-format.md.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "decoder.h"

namespace beams {

enum class CaptureFormat {
  kAuto,   // told apart by the first line that is not a comment
  kBeams,  // "tick,level"
  kLogic,  // a logic analyzer's CSV export
};
const char* ToString(CaptureFormat format);

struct CaptureOptions {
  CaptureFormat format = CaptureFormat::kAuto;
  // the rest applies to logic-analyzer exports only.
  double timer_hz = 625000.0;  // ticks per second of the sensor's timer
  std::string channel;         // the logic column: its header name or its index among the
                               // logic columns (0 = first); empty: the first
  bool active_low = false;     // the recorded pin is low while the carrier is seen (a
                               // TSOP7000's raw output)
  double time_offset_s = 0.0;  // subtracted from every time: the instant of the turret's
                               // zero-switch pass, so that ticks count from it
  double time_unit_s = 0.0;    // > 0: the unit of a time column whose header names none
  double sample_hz = 0.0;      // > 0: the sample rate of an export without a time column
                               // (sigrok's header comment gives it otherwise)

  bool Validate(std::string* why) const;
};

// how a logic export's times became ticks.
struct CaptureConversion {
  int64_t rows = 0;                  // data rows read
  int64_t edges = 0;                 // level changes found
  double max_rounding_ticks = 0.0;   // largest |time * timer_hz - tick| over the edges
  double resolution_ticks = 0.0;     // the export's time quantum: its sample period when
                                     // known, else the last decimal its times carry
  bool times_from_sample_index = false;  // sigrok wrote whole units for a fractional sample
                                         // period: times were rebuilt as index / rate
};

class CaptureReader {
 public:
  // `source` names the file in messages.
  CaptureReader(std::istream& in, std::string source, CaptureOptions options = {});

  // the next edge; false at the end or on an error (then error() is set: "FILE:LINE:
  // expected ..., found ...").
  bool Next(Edge* edge);
  const std::string& error() const { return error_; }
  int64_t line() const { return line_; }

  // known once the first edge (or the end) has been read.
  CaptureFormat format() const { return format_; }
  const std::string& channel() const { return channel_name_; }  // logic exports
  const CaptureConversion& conversion() const { return conversion_; }

 private:
  bool Fail(const std::string& what);
  bool StartLogic(const std::vector<std::string>& header);
  bool NextBeams(Edge* edge);
  bool NextLogic(Edge* edge);
  bool Comment();

  std::istream& in_;
  std::string source_;
  CaptureOptions options_;
  std::string text_;
  std::string error_;
  int64_t line_ = 0;
  int64_t last_tick_ = INT64_MIN;
  int last_level_ = -1;
  bool seen_data_ = false;
  CaptureFormat format_ = CaptureFormat::kAuto;
  // logic exports
  int time_column_ = -1;  // -1: no time column (sample index / sample rate)
  int logic_column_ = 1;
  size_t columns_ = 0;
  double unit_s_ = 0.0;  // seconds per count of the time column (or per row without one)
  double header_sample_hz_ = 0.0;
  double truncated_period_ = 0.0;  // > 0: sigrok's whole-unit period (times are index * it)
  double last_time_s_ = 0.0;
  std::string channel_name_;
  CaptureConversion conversion_;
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
