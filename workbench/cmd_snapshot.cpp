// `beams snapshot compare A.png B.png [--diff D.png]`: the snapshot suite's comparison
// (workbench/render/snapshot.h) for users. Exit 0 same, 1 different, 2 bad input.
#include <cstdio>
#include <optional>

#include "workbench/cli_common.h"
#include "workbench/commands.h"
#include "workbench/render/image.h"
#include "workbench/render/snapshot.h"

namespace beams::cli {

namespace {

struct SnapshotCompareOptions {
  std::string action;  // "compare", the only one
  std::string expected_path;
  std::string actual_path;
  std::string diff_path;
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

}  // namespace

void RegisterSnapshot(CLI::App& app) {
  AddCommand(app, "snapshot", "snapshot images: `snapshot compare A.png B.png` (exit 0 same, 1 different, 2 bad input)",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<SnapshotCompareOptions>();
               cmd->add_option("action", opt->action, "compare")->required()->check(CLI::IsMember({"compare"}));
               cmd->add_option("expected", opt->expected_path, "reference PNG (e.g. snapshots/eurobot.png)")->required();
               cmd->add_option("actual", opt->actual_path, "PNG to check")->required();
               cmd->add_option("--diff", opt->diff_path, "write a diff image (differing pixels in red, region framed)");
               cmd->add_option("--threshold", opt->compare.channel_threshold,
                               "largest channel difference (0..255) still counted as equal")
                   ->default_val(opt->compare.channel_threshold);
               cmd->add_option("--max-pixels", opt->compare.max_differing_pixels,
                               "differing pixels allowed before the images count as different")
                   ->default_val(opt->compare.max_differing_pixels);
               return [opt] { return RunCompare(*opt); };
             });
}

}  // namespace beams::cli
