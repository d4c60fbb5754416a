// The batch input of `beams triangulate --input`: one bearing set a line, as CSV (a header
// naming bearing1_deg, bearing2_deg, ... and optionally x1_m, y1_m, x2_m, ... per-line
// beacons) or JSON Lines ({"bearings_deg": [...], "beacons_m": [[x, y], ...]}); an empty
// cell or a null is a bearing not measured. docs/positioning.md "Batch triangulation".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace beams::cli {

enum class BatchFormat { kAuto, kCsv, kJsonl };

// one line's set: bearings in degrees (NaN: not measured) and, when the line has them, its
// own beacons (empty otherwise).
struct BearingSet {
  std::vector<double> bearings_deg;
  std::vector<Eigen::Vector2d> beacons_m;
};

// reads the lines of one input in order; Parse throws InputError naming the source, the
// line number and the field.
class BatchParser {
 public:
  BatchParser(std::string source, BatchFormat format) : source_(std::move(source)), format_(format) {}

  // false for a line that holds no set (blank, a comment "# ...", the CSV header).
  bool Parse(std::string_view line, int64_t number, BearingSet* set);

 private:
  [[noreturn]] void Fail(int64_t number, const std::string& field, const std::string& expected,
                         std::string_view found) const;
  void Header(std::string_view line, int64_t number);
  void Csv(std::string_view line, int64_t number, BearingSet* set) const;
  void Jsonl(std::string_view line, int64_t number, BearingSet* set) const;

  std::string source_;
  BatchFormat format_;
  bool header_ = false;
  // CSV: what each column holds, of which bearing or beacon (from 0).
  struct Column {
    enum Kind { kBearing, kX, kY } kind;
    int index;
  };
  std::vector<Column> columns_;
  std::vector<std::string> names_;
  int bearings_ = 0;
  bool beacons_ = false;
};

}  // namespace beams::cli
