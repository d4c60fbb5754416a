// `beams decode`: the firmware's decoder alone, on a capture file (docs/capture-format.md).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/onboard/capture.h"
#include "engine/onboard/decoder.h"
#include "engine/number_format.h"
#include "engine/onboard/units.h"
#include "engine/onboard_defs.h"
#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/progress.h"

namespace beams::cli {

namespace {

struct DecodeOptions {
  std::string capture_path;
  std::string scene_path;
  Format format = Format::kTable;
};

// progress is told in MB of the capture, every so many edges.
constexpr int64_t kEdgesPerProgress = 1 << 14;
int64_t Megabytes(std::streamoff bytes) { return bytes > 0 ? (static_cast<int64_t>(bytes) + (1 << 20) - 1) >> 20 : 0; }

// check every line of the capture before anything is printed; false for a stream that
// cannot be read twice (then the caller buffers its output instead).
bool ValidateCapture(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  CaptureReader reader(in, path);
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
  std::ifstream in(opt.capture_path, std::ios::binary);
  if (!in) throw InputError(opt.capture_path + ": cannot read the capture file");
  // a bad line ends the command before any output: a file is checked in a first pass and
  // then decoded streaming; a pipe is decoded into memory first.
  const bool streaming = ValidateCapture(opt.capture_path);
  CaptureReader reader(in, opt.capture_path);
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
    if (streaming && out.size() > (1 << 16)) {
      WriteStdout(out);
      out.clear();
    }
  };
  std::error_code ec;
  Progress progress("beams decode", streaming ? Megabytes(std::filesystem::file_size(opt.capture_path, ec)) : 0, "MB");
  CatchInterrupt catching;
  Edge edge;
  int64_t edges = 0, windows = 0;
  while (!Interrupted() && reader.Next(&edge)) {
    decoder.Push(edge, &detections);
    windows += static_cast<int64_t>(detections.size());
    if (!detections.empty()) emit();
    if (++edges % kEdgesPerProgress == 0) progress.Set(Megabytes(in.tellg()));
  }
  if (!reader.error().empty()) throw InputError(reader.error());
  if (Interrupted()) {
    WriteStdout(out);
    return ReportInterrupted(std::to_string(edges) + " edges read, " + std::to_string(windows) + " windows decoded and printed above");
  }
  decoder.Flush(&detections);
  emit();
  WriteStdout(out);
  return kExitOk;
}

}  // namespace

void RegisterDecode(CLI::App& app) {
  AddCommand(app, "decode", "decode a capture file (CSV tick,level) with the firmware's logic", [](CLI::App* cmd) {
    auto opt = std::make_shared<DecodeOptions>();
    cmd->add_option("capture", opt->capture_path, "capture file: one \"tick,level\" line per edge")->required();
    cmd->add_option("--scene", opt->scene_path, "scene giving the timer, bit duration and the beacons' codes")
        ->required();
    AddFormatOption(cmd, &opt->format);
    return [opt] { return RunDecode(*opt); };
  });
}

}  // namespace beams::cli
