// `beams decode`: the firmware's decoder alone, on a capture file (docs/capture-format.md).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "engine/onboard/capture.h"
#include "engine/onboard/decoder.h"
#include "engine/enum_names.h"
#include "engine/number_format.h"
#include "engine/onboard/units.h"
#include "engine/onboard_defs.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct DecodeOptions {
  std::string capture_path;  // "-": standard input, decoded live
  std::string scene_path;
  Format format = Format::kTable;
  CaptureOptions capture;
  double timer_hz = 0.0;     // 0: the scene's
  std::string time_unit;     // "s", "ms", "us", "ns" or empty
};

// the reader's options with the scene's timer unless one was given.
CaptureOptions ReaderOptions(const DecodeOptions& opt, const SceneDef& scene) {
  CaptureOptions o = opt.capture;
  o.timer_hz = opt.timer_hz > 0.0 ? opt.timer_hz : scene.sensor.timer_hz;
  static const NamedValue<double> kUnits[] = {{1.0, "s"}, {1e-3, "ms"}, {1e-6, "us"}, {1e-9, "ns"}};
  if (!opt.time_unit.empty()) {
    std::string expected;
    const std::optional<double> unit = ValueOf(opt.time_unit, kUnits, &expected);
    if (!unit) throw InputError("--time-unit: expected " + expected + ", found \"" + opt.time_unit + "\"");
    o.time_unit_s = *unit;
  }
  std::string why;
  if (!o.Validate(&why)) throw InputError("--timer-hz/--time-offset-s/--sample-hz: " + why);
  return o;
}

// what the conversion of a logic export did, on stderr: people check it before trusting
// the bearings (docs/capture-format.md "Logic-analyzer exports").
void ReportConversion(const std::string& path, const CaptureReader& reader, double timer_hz) {
  if (reader.format() != CaptureFormat::kLogic) return;
  const CaptureConversion& c = reader.conversion();
  const double tick_us = 1e6 / timer_hz;
  std::string line = fmt::format(
      "beams decode: {}: logic-analyzer export, column \"{}\": {} rows, {} edges; times rounded to {:.0f} Hz ticks, "
      "at most {:.3f} tick ({:.3f} us) off",
      path, reader.channel(), c.rows, c.edges, timer_hz, c.max_rounding_ticks, c.max_rounding_ticks * tick_us);
  if (c.resolution_ticks > 0.0)
    line += fmt::format("; time resolution {:.4f} tick ({:.4f} us)", c.resolution_ticks, c.resolution_ticks * tick_us);
  if (c.times_from_sample_index) line += "; times rebuilt from sample indices (the export wrote whole time units)";
  std::fprintf(stderr, "%s\n", line.c_str());
  if (c.resolution_ticks > 1.0)
    std::fprintf(stderr,
                 "beams decode: warning: %s: the export's time resolution is coarser than the timer's tick: bearings "
                 "lose precision (record at %.0f Hz or faster)\n",
                 path.c_str(), timer_hz);
}

// progress is told in MB of the capture, every so many edges.
constexpr int64_t kEdgesPerProgress = 1 << 14;
int64_t Megabytes(std::streamoff bytes) { return bytes > 0 ? (static_cast<int64_t>(bytes) + (1 << 20) - 1) >> 20 : 0; }

// check every line of the capture before anything is printed; false for a stream that
// cannot be read twice (then the caller buffers its output instead).
bool ValidateCapture(const std::string& path, const CaptureOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  CaptureReader reader(in, path, options);
  Progress progress("beams decode: checking " + path, Megabytes(std::filesystem::file_size(path, ec)), "MB");
  Edge edge;
  for (int64_t n = 1; reader.Next(&edge); ++n)
    if (n % kEdgesPerProgress == 0) progress.Set(Megabytes(in.tellg()));
  if (!reader.error().empty()) throw InputError(reader.error());
  return true;
}

void FormatDetection(const SceneDef& scene, const Detection& d, Format format, std::string* out) {
  const int64_t turn = (d.tick_r + d.tick_f) / 2 / scene.sensor.steps_per_turn;
  const bool ok = d.status == DetectionStatus::kAccepted;
  const std::string beacon = ok ? scene.beacons[static_cast<size_t>(d.id)].name : "";
  const char* status = ok ? "ok" : "rejected";
  // degrees: full precision in JSON and CSV, kDegDecimals in the table.
  auto deg = [&](double rad) { return format == Format::kTable ? TableNum(RadToDeg(rad), kDegDecimals) : FormatJson(RadToDeg(rad)); };
  if (format == Format::kJson) {
    fmt::format_to(std::back_inserter(*out),
                   "{{\"turn\":{},\"beacon\":{},\"status\":\"{}\",\"decoder\":\"{}\",\"tick_r\":{},\"tick_f\":{},"
                   "\"phi_r_deg\":{},\"phi_f_deg\":{},\"phi_b_deg\":{},\"phi_w_deg\":{},\"bad_durations\":{},"
                   "\"code_hits\":[{}],\"reason\":\"{}\"}}\n",
                   turn, ok ? "\"" + beacon + "\"" : "null", status, ToString(d.status), d.tick_r, d.tick_f,
                   deg(d.phi_r_rad), deg(d.phi_f_rad), deg(d.phi_b_rad), deg(d.phi_w_rad),
                   d.bad_durations, fmt::join(d.code_hits, ","), d.reason);
  } else if (format == Format::kCsv) {
    fmt::format_to(std::back_inserter(*out), "{},{},{},{},{},{},{},{},{},{},{},{}\n", turn, beacon, status,
                   ToString(d.status), d.tick_r, d.tick_f, deg(d.phi_r_rad), deg(d.phi_f_rad),
                   deg(d.phi_b_rad), deg(d.phi_w_rad), d.bad_durations, d.reason);
  } else {
    fmt::format_to(std::back_inserter(*out), "{:>6} {:<8} {:<13} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9}  {}\n", turn,
                   ok ? beacon : "-", ToString(d.status), d.tick_r, d.tick_f, deg(d.phi_r_rad),
                   deg(d.phi_f_rad), deg(d.phi_b_rad), deg(d.phi_w_rad), d.reason);
  }
}

int RunDecode(const DecodeOptions& opt) {
  const SceneDef scene = LoadSceneOrThrow(opt.scene_path);
  const CaptureOptions options = ReaderOptions(opt, scene);
  // a live stream ("-") prints each window as it closes; a bad line then stops it (exit 2)
  // after what was printed. A file is checked in a first pass, so a bad line ends the
  // command before any output; another stream (a pipe named by its path) is decoded into
  // memory first.
  const bool live = opt.capture_path == "-";
  std::ifstream file;
  if (!live) {
    file.open(opt.capture_path, std::ios::binary);
    if (!file) throw InputError(opt.capture_path + ": cannot read the capture file");
  }
  std::istream& in = live ? std::cin : file;
  const std::string source = live ? "standard input" : opt.capture_path;
  const bool streaming = live || ValidateCapture(opt.capture_path, options);
  CaptureReader reader(in, source, options);
  Decoder decoder(MakeDecoderDef(scene));

  std::string out;
  if (opt.format == Format::kTable)
    fmt::format_to(std::back_inserter(out), "{:>6} {:<8} {:<13} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9}  {}\n", "turn",
                   "beacon", "decoder", "tick_r", "tick_f", "phi_r_deg", "phi_f_deg", "phi_b_deg", "phi_w_deg", "note");
  if (opt.format == Format::kCsv)
    out += "turn,beacon,status,decoder,tick_r,tick_f,phi_r_deg,phi_f_deg,phi_b_deg,phi_w_deg,bad_durations,reason\n";
  std::vector<Detection> detections;
  auto emit = [&] {
    for (const Detection& d : detections) FormatDetection(scene, d, opt.format, &out);
    detections.clear();
    if (live || (streaming && out.size() > (1 << 16))) {
      WriteStdout(out);
      out.clear();
      if (live) {
        std::string why;
        if (!FlushStdout(&why)) throw RuntimeFailure(why);
      }
    }
  };
  std::error_code ec;
  Progress progress("beams decode", streaming && !live ? Megabytes(std::filesystem::file_size(opt.capture_path, ec)) : 0, "MB");
  CatchInterrupt catching;
  Edge edge;
  int64_t edges = 0, windows = 0;
  if (live) emit();  // the header, before the first window
  while (!Interrupted() && reader.Next(&edge)) {
    decoder.Push(edge, &detections);
    windows += static_cast<int64_t>(detections.size());
    if (!detections.empty()) emit();
    if (!live && ++edges % kEdgesPerProgress == 0) progress.Set(Megabytes(in.tellg()));
  }
  if (!reader.error().empty()) throw InputError(reader.error());
  if (Interrupted()) {
    WriteStdout(out);
    return ReportInterrupted(std::to_string(edges) + " edges read, " + std::to_string(windows) + " windows decoded and printed above");
  }
  decoder.Flush(&detections);
  emit();
  WriteStdout(out);
  ReportConversion(source, reader, options.timer_hz);
  return kExitOk;
}

}  // namespace

void RegisterDecode(CLI::App& app) {
  AddCommand(app, "decode", "decode a capture (beams' tick,level or a logic analyzer's CSV export) with the firmware's logic",
             [](CLI::App* cmd) {
    auto opt = std::make_shared<DecodeOptions>();
    cmd->add_option("capture", opt->capture_path,
                    "capture file: beams' \"tick,level\" lines or a sigrok/PulseView/Saleae CSV export; - reads standard "
                    "input live, printing each window as it closes")
        ->required();
    cmd->add_option("--scene", opt->scene_path, "scene giving the timer, bit duration and the beacons' codes")
        ->required();
    static const std::map<std::string, CaptureFormat> kFormats{
        {"auto", CaptureFormat::kAuto}, {"beams", CaptureFormat::kBeams}, {"logic", CaptureFormat::kLogic}};
    cmd->add_option("--input-format", opt->capture.format, "auto (default), beams or logic")
        ->transform(CLI::CheckedTransformer(kFormats, CLI::ignore_case))
        ->default_str("auto");
    cmd->add_option("--timer-hz", opt->timer_hz,
                    "logic exports: the timer whose ticks the times become (Hz; default: the scene's)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--channel", opt->capture.channel,
                    "logic exports: the column to read, by header name or index from 0 (default: the first)");
    cmd->add_flag("--active-low", opt->capture.active_low,
                  "logic exports: the pin is low while the carrier is seen (a TSOP7000's raw output)");
    cmd->add_option("--time-offset-s", opt->capture.time_offset_s,
                    "logic exports: the time of the turret's zero-switch pass (s), subtracted from every time");
    cmd->add_option("--time-unit", opt->time_unit, "logic exports: the time column's unit when its header names none (s, ms, us, ns)");
    cmd->add_option("--sample-hz", opt->capture.sample_hz,
                    "logic exports without a time column: the sample rate (Hz; sigrok's header comment gives it)")
        ->check(CLI::PositiveNumber);
    AddFormatOption(cmd, &opt->format);
    return [opt] { return RunDecode(*opt); };
  });
}

}  // namespace beams::cli
