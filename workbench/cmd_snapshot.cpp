// `beams snapshot`: the snapshot metric (workbench/render/snapshot.h) for users.
//   compare A.png B.png [--diff D.png]: two images; exit 0 same, 1 different, 2 bad input.
//   test SCENES --baseline DIR [--update [--remove-obsolete]] [--report DIR]: the suite
//     (docs/rendering.md "Snapshots"): every scene of SCENES marked "snapshot": true is
//     rendered as `beams render` draws it and compared with DIR/<scene>.png; exit 0 when
//     all are the same, 1 when any is different or has no baseline or a baseline has no
//     scene, 2 on bad input. The project's own snapshot tests run this command.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/drawing/drawing.h"
#include "workbench/render/image.h"
#include "workbench/render/snapshot.h"

namespace beams::cli {

namespace {

namespace fs = std::filesystem;

struct SnapshotCompareOptions {
  std::string expected_path;
  std::string actual_path;
  std::string diff_path;
  render::CompareOptions compare;
};

struct SnapshotTestOptions {
  std::string scenes_dir;
  std::string baseline_dir;
  std::string report_dir;
  bool update = false;
  bool remove_obsolete = false;
  render::CompareOptions compare;
};

render::RgbaImage ReadOrThrow(const std::string& path) {
  render::RgbaImage img;
  std::string why;
  if (!render::ReadPng(path, &img, &why)) throw InputError(why);
  return img;
}

int RunCompare(const SnapshotCompareOptions& opt) {
  std::string why;
  if (!opt.compare.Validate(&why)) throw InputError(why);
  const render::RgbaImage a = ReadOrThrow(opt.expected_path), b = ReadOrThrow(opt.actual_path);
  std::optional<AtomicFile> diff;
  if (!opt.diff_path.empty()) diff.emplace(opt.diff_path);
  const render::CompareResult r = render::CompareImages(a, b, opt.compare);
  std::printf("%s\n", r.Describe(opt.compare).c_str());
  if (!r.same_size)
    std::printf("sizes: %s is %dx%d, %s is %dx%d\n", opt.expected_path.c_str(), a.width, a.height,
                opt.actual_path.c_str(), b.width, b.height);
  if (diff) {
    const std::string png = render::EncodePng(render::DiffImage(a, b, opt.compare));
    diff->stream().write(png.data(), static_cast<std::streamsize>(png.size()));
    diff->Commit();
    std::printf("diff image: %s\n", opt.diff_path.c_str());
  }
  return r.same ? kExitOk : kExitFailure;
}

// ---- snapshot test ----

enum class Status { kSame, kDifferent, kMissing, kObsolete };

const char* StatusName(Status s) {
  switch (s) {
    case Status::kSame: return "same";
    case Status::kDifferent: return "different";
    case Status::kMissing: return "missing";
    case Status::kObsolete: return "obsolete";
  }
  return "?";
}

// one row of the suite: a snapshot scene, or a baseline without one.
struct Row {
  std::string name;
  Status status = Status::kSame;
  std::string detail;  // the metric, or what is missing
  std::string action;  // what --update did ("baseline written", ...), empty otherwise
  // the report's images (file names in the report folder, empty when there is none).
  std::string expected_png, actual_png, diff_png;
};

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// the report's page: one section per row (the failing ones first), its images side by side
// (each a file next to the page), status and metric; self-contained in its folder.
std::string ReportHtml(const SnapshotTestOptions& opt, const std::vector<Row>& rows, const std::string& summary) {
  std::string h =
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>beams snapshot report</title>\n"
      "<style>body{font-family:sans-serif;margin:1.5em;background:#fff;color:#111}"
      "section{margin:1.5em 0;padding-top:.5em;border-top:1px solid #ccc}"
      ".same{color:#1a7f37}.different,.missing,.obsolete{color:#b42318}"
      "figure{display:inline-block;margin:0 1em 0 0;vertical-align:top;width:31%}"
      "figure img{width:100%;border:1px solid #999}figcaption{font-size:90%}"
      "code{background:#f3f3f3;padding:0 .2em}</style></head><body>\n";
  h += "<h1>beams snapshot report</h1>\n<p>scenes <code>" + Html(opt.scenes_dir) + "</code>, baselines <code>" +
       Html(opt.baseline_dir) + "</code>: " + Html(summary) + "</p>\n";
  h += "<p>A pixel differs when a channel differs by more than " + std::to_string(opt.compare.channel_threshold) +
       "/255; a scene is different when more than " + std::to_string(opt.compare.max_differing_pixels) +
       " pixels differ. When a change is intended, bless it with <code>beams snapshot test " + Html(opt.scenes_dir) +
       " --baseline " + Html(opt.baseline_dir) + " --update</code>.</p>\n";
  // what needs a look first, then the same ones, each in its order.
  std::vector<const Row*> order;
  for (const Row& r : rows) order.push_back(&r);
  std::stable_partition(order.begin(), order.end(), [](const Row* r) { return r->status != Status::kSame; });
  for (const Row* row : order) {
    const Row& r = *row;
    h += "<section id=\"" + Html(r.name) + "\"><h2>" + Html(r.name) + ": <span class=\"" + StatusName(r.status) + "\">" +
         StatusName(r.status) + "</span></h2>\n<p>" + Html(r.detail) + (r.action.empty() ? "" : "; " + Html(r.action)) +
         "</p>\n";
    auto figure = [&h](const std::string& file, const std::string& caption) {
      if (file.empty()) return;
      h += "<figure><a href=\"" + Html(file) + "\"><img src=\"" + Html(file) + "\" alt=\"" + Html(caption) +
           "\"></a><figcaption>" + Html(caption) + "</figcaption></figure>";
    };
    figure(r.expected_png, "baseline (expected)");
    figure(r.actual_png, "actual");
    figure(r.diff_png, "difference (differing pixels red, region framed)");
    h += "\n</section>\n";
  }
  return h + "</body></html>\n";
}

// the scene files of a folder, sorted by name.
std::vector<fs::path> SceneFiles(const std::string& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json" && e.is_regular_file()) out.push_back(e.path());
  if (ec) throw InputError(dir + ": cannot list the folder (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

void NeedFolder(const std::string& what, const std::string& dir, bool create) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  if (fs::exists(dir, ec)) throw InputError(what + ": expected a folder, found a file \"" + dir + "\"");
  if (!create)
    throw InputError(what + ": expected a folder, found no folder \"" + dir + "\"" +
                     (what == "--baseline" ? " (--update creates it)" : ""));
  fs::create_directories(dir, ec);
  if (ec) throw InputError(what + ": cannot create the folder \"" + dir + "\" (" + ec.message() + ")");
}

constexpr const char* kVersionsFile = "VERSIONS.txt";
constexpr const char* kVersionsHeader =
    "# what rendered these baselines (beams snapshot test --update); llvmpipe's pixels can change with it\n";

int RunTest(const SnapshotTestOptions& opt) {
  std::string why;
  if (!opt.compare.Validate(&why)) throw InputError("--threshold/--max-pixels: " + why);
  if (opt.remove_obsolete && !opt.update) throw InputError("--remove-obsolete: only with --update");
  NeedFolder("SCENES", opt.scenes_dir, false);
  // the snapshot scenes, by file name; every scene file must load.
  std::vector<std::pair<std::string, std::string>> scenes;  // name, path
  const std::vector<fs::path> files = SceneFiles(opt.scenes_dir);
  for (const fs::path& p : files)
    if (LoadSceneOrThrow(p.string()).render.snapshot) scenes.emplace_back(p.stem().string(), p.string());
  if (scenes.empty())
    throw InputError(opt.scenes_dir + ": expected scenes with \"render\": {\"snapshot\": true}, found none among " +
                     std::to_string(files.size()) + " scene files");
  NeedFolder("--baseline", opt.baseline_dir, opt.update);
  std::error_code ec;
  if (!opt.report_dir.empty()) {
    NeedFolder("--report", opt.report_dir, true);
    // the report's copies would read as baselines.
    if (fs::equivalent(opt.report_dir, opt.baseline_dir, ec))
      throw InputError("--report: expected a folder other than the baselines', found \"" + opt.report_dir + "\"");
  }
  std::vector<std::string> obsolete;
  for (const auto& e : fs::directory_iterator(opt.baseline_dir, ec)) {
    if (e.path().extension() != ".png" || !e.is_regular_file()) continue;
    const std::string stem = e.path().stem().string();
    if (std::none_of(scenes.begin(), scenes.end(), [&](const auto& s) { return s.first == stem; })) obsolete.push_back(stem);
  }
  std::sort(obsolete.begin(), obsolete.end());

  const DrawingModule& drawing = Drawing();
  const std::string report = opt.report_dir.empty() ? "" : opt.report_dir + "/";
  std::vector<Row> rows;
  int counts[4] = {0, 0, 0, 0};
  int written = 0, failing = 0;
  for (size_t k = 0; k < scenes.size(); ++k) {
    const auto& [name, path] = scenes[k];
    Row row;
    row.name = name;
    RenderCommand command;
    command.scene_path = path;
    command.quiet = true;
    render::RgbaImage actual;
    drawing.render_image(command, &actual);
    const std::string actual_bytes = render::EncodePng(actual);
    const std::string baseline = opt.baseline_dir + "/" + name + ".png";
    render::RgbaImage expected;
    if (!fs::exists(baseline, ec)) {
      row.status = Status::kMissing;
      row.detail = "no baseline " + baseline;
    } else if (!render::ReadPng(baseline, &expected, &why)) {
      row.status = Status::kDifferent;
      row.detail = "the baseline cannot be read (" + why + ")";
    } else {
      const render::CompareResult r = render::CompareImages(expected, actual, opt.compare);
      row.status = r.same ? Status::kSame : Status::kDifferent;
      row.detail = r.Metric(opt.compare);
      if (!r.same_size)
        row.detail += fmt::format(": baseline {}x{}, actual {}x{}", expected.width, expected.height, actual.width, actual.height);
      if (!report.empty()) {
        row.expected_png = name + ".expected.png";
        row.diff_png = name + ".diff.png";
        WriteFileAtomically(report + row.expected_png, ReadBytes(baseline));
        WriteFileAtomically(report + row.diff_png, render::EncodePng(render::DiffImage(expected, actual, opt.compare)));
      }
    }
    if (!report.empty()) {
      row.actual_png = name + ".actual.png";
      WriteFileAtomically(report + row.actual_png, actual_bytes);
    }
    ++counts[static_cast<int>(row.status)];
    if (row.status != Status::kSame && opt.update) {
      WriteFileAtomically(baseline, actual_bytes);
      row.action = "baseline written";
      ++written;
    } else if (row.status != Status::kSame) {
      ++failing;
      if (row.status == Status::kMissing) row.detail += " (--update writes it)";
    }
    WriteStdout(fmt::format("{:<9} {}: {}{}\n", StatusName(row.status), name, row.detail,
                            row.action.empty() ? "" : "; " + row.action));
    SetProgress(fmt::format("beams snapshot test: {} of {} scenes checked", k + 1, scenes.size()));
    rows.push_back(std::move(row));
  }
  for (const std::string& name : obsolete) {
    Row row;
    row.name = name;
    row.status = Status::kObsolete;
    const std::string baseline = opt.baseline_dir + "/" + name + ".png";
    row.detail = "baseline " + baseline + " has no scene with \"render\": {\"snapshot\": true} in " + opt.scenes_dir;
    if (!report.empty()) {
      row.expected_png = name + ".expected.png";
      WriteFileAtomically(report + row.expected_png, ReadBytes(baseline));
    }
    if (opt.remove_obsolete) {
      fs::remove(baseline, ec);
      if (ec) throw RuntimeFailure(baseline + ": cannot remove the obsolete baseline (" + ec.message() + ")");
      row.action = "removed";
      ++written;
    } else {
      row.detail += opt.update ? "; kept (--remove-obsolete deletes it)" : " (--update --remove-obsolete deletes it)";
      ++failing;
    }
    ++counts[static_cast<int>(Status::kObsolete)];
    WriteStdout(fmt::format("{:<9} {}: {}{}\n", StatusName(row.status), name, row.detail,
                            row.action.empty() ? "" : "; " + row.action));
    rows.push_back(std::move(row));
  }
  // the renderer that blessed the baselines, next to them.
  const std::string versions_path = opt.baseline_dir + "/" + kVersionsFile;
  std::string versions_note;
  if (opt.update && (written > 0 || !fs::exists(versions_path, ec))) {
    WriteFileAtomically(versions_path, kVersionsHeader + drawing.renderer_versions());
    versions_note = "; renderer versions in " + versions_path;
  } else if (counts[static_cast<int>(Status::kDifferent)] > 0 && fs::exists(versions_path, ec)) {
    const std::string now = kVersionsHeader + drawing.renderer_versions();
    if (ReadBytes(versions_path) != now)
      versions_note = "; " + versions_path + " records other renderer versions than this one's (pixels may change with them)";
  }
  const std::string summary = fmt::format(
      "{} scenes: {} same, {} different, {} missing; {} obsolete baselines (a pixel differs above {}/255, {} allowed){}",
      scenes.size(), counts[0], counts[1], counts[2], counts[3], opt.compare.channel_threshold,
      opt.compare.max_differing_pixels, opt.update ? fmt::format("; --update: {} baselines written or removed", written) : "");
  if (!report.empty()) WriteFileAtomically(report + "index.html", ReportHtml(opt, rows, summary));
  WriteStdout("beams snapshot test: " + summary + versions_note + (report.empty() ? "" : "; report " + report + "index.html") +
              "\n");
  return failing == 0 ? kExitOk : kExitFailure;
}

void AddMetricOptions(CLI::App* cmd, render::CompareOptions* compare) {
  cmd->add_option("--threshold", compare->channel_threshold, "largest channel difference (0..255) still counted as equal")
      ->default_val(compare->channel_threshold);
  cmd->add_option("--max-pixels", compare->max_differing_pixels,
                  "differing pixels allowed before the images count as different")
      ->default_val(compare->max_differing_pixels);
}

}  // namespace

void RegisterSnapshot(CLI::App& app) {
  AddCommand(app, "snapshot",
             "snapshot images: `snapshot compare A.png B.png`, `snapshot test SCENES --baseline DIR` (exit 0 same, 1 "
             "different, 2 bad input)",
             [](CLI::App* cmd) {
               cmd->require_subcommand(1);
               auto c = std::make_shared<SnapshotCompareOptions>();
               CLI::App* compare = cmd->add_subcommand("compare", "compare two PNGs with the snapshot metric");
               compare->add_option("expected", c->expected_path, "reference PNG (e.g. snapshots/eurobot.png)")->required();
               compare->add_option("actual", c->actual_path, "PNG to check")->required();
               compare->add_option("--diff", c->diff_path, "write a diff image (differing pixels in red, region framed)");
               AddMetricOptions(compare, &c->compare);
               auto t = std::make_shared<SnapshotTestOptions>();
               CLI::App* test = cmd->add_subcommand(
                   "test",
                   "render every scene of a folder marked \"snapshot\": true and compare it with its baseline PNG (exit 0 all "
                   "same, 1 any different, missing or obsolete, 2 bad input)");
               test->add_option("scenes", t->scenes_dir, "folder of scene files (*.json); those with render.snapshot true")
                   ->required();
               test->add_option("--baseline", t->baseline_dir, "folder of the baseline PNGs, <scene>.png")->required();
               test->add_flag("--update", t->update,
                              "write the baselines that differ or are missing (atomically) and record the renderer "
                              "versions in VERSIONS.txt; obsolete baselines are kept unless --remove-obsolete");
               test->add_flag("--remove-obsolete", t->remove_obsolete, "with --update: delete baselines that have no scene");
               test->add_option("--report", t->report_dir,
                                "write an HTML report to this folder: index.html with each scene's baseline, actual and "
                                "difference images (copied next to it), status and metric");
               AddMetricOptions(test, &t->compare);
               return [=]() -> int { return compare->parsed() ? RunCompare(*c) : RunTest(*t); };
             });
}

}  // namespace beams::cli
