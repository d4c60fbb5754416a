// The drawing module (workbench/drawing/drawing.h, loader.cpp): commands that draw nothing
// load no graphics library (the dynamic loader's own log says which objects it opened), the
// commands that draw find libbeams_draw.so next to the executable, through
// BEAMS_DRAWING_MODULE, and in its installed place after `cmake --install`; a missing module
// is one clear message and exit 1 with no output file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/cli_runner.h"

namespace beams::cli {
namespace {

namespace fs = std::filesystem;
using beams::testing::CliResult;
using beams::testing::Quote;
using beams::testing::ReadText;
using beams::testing::RunBeams;
using beams::testing::ScratchDir;
using beams::testing::SourcePath;

const char* const kGraphics[] = {"libvtk", "libSDL2", "libGL", "libOSMesa", "libGLEW", "libX11", "libbeams_draw"};

// the shared objects the dynamic loader opened for a run (LD_DEBUG=files logs each one).
std::string LoadedObjects(const std::vector<std::string>& args) {
  const CliResult r = RunBeams(args, "LD_DEBUG=files");
  std::string files;
  for (const std::string& line : beams::testing::Lines(r.err))
    if (line.find("file=") != std::string::npos) files += line + "\n";
  return files;
}

TEST(DrawingModule, CommandsThatDrawNothingLoadNoGraphicsLibrary) {
  const std::string scene = SourcePath("scenes/eurobot.json");
  const std::vector<std::vector<std::string>> commands = {
      {"triangulate", "--beacon", "-0.062,-0.062", "--beacon", "-0.062,2.062", "--beacon", "3.062,1.0", "--bearing",
       "225", "--bearing", "110", "--bearing", "0"},
      {"simulate", scene, "--turns", "3"},
      {"map", scene, "--grid-mm", "100"},
      {"render", "--help"},
  };
  for (const auto& args : commands) {
    const std::string files = LoadedObjects(args);
    ASSERT_NE(files.find("libstdc++"), std::string::npos) << "LD_DEBUG logged nothing for " << args[0];
    for (const char* lib : kGraphics) EXPECT_EQ(files.find(lib), std::string::npos) << args[0] << " loaded " << lib;
  }
}

TEST(DrawingModule, RenderOpensTheModuleNextToTheExecutable) {
  const std::string dir = ScratchDir("drawing-build-tree");
  const std::string out = dir + "/e.png";
  const CliResult r = RunBeams({"render", SourcePath("scenes/eurobot.json"), "-o", out, "--size", "640x440"}, "LD_DEBUG=files");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
  const std::string module = (fs::path(BEAMS_EXE).parent_path() / "libbeams_draw.so").string();
  EXPECT_NE(r.err.find("file=" + module), std::string::npos) << "the module was not opened from " << module;
  EXPECT_NE(r.err.find("libvtkRenderingCore"), std::string::npos);
}

TEST(DrawingModule, AMissingModuleIsExitOneNamingWhereItLookedWithNoOutput) {
  const std::string dir = ScratchDir("drawing-missing");
  const std::string out = dir + "/e.png";
  const CliResult r =
      RunBeams({"render", SourcePath("scenes/eurobot.json"), "-o", out}, "BEAMS_DRAWING_MODULE=" + dir + "/nowhere.so");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir + "/nowhere.so"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drawing module"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // a command that draws nothing does not care.
  EXPECT_EQ(RunBeams({"simulate", SourcePath("scenes/eurobot.json"), "--turns", "1"}, "BEAMS_DRAWING_MODULE=" + dir + "/nowhere.so").exit_code, 0);
}

TEST(DrawingModule, AnExecutableCopiedAwayFromItsModuleSaysSo) {
  const std::string dir = ScratchDir("drawing-copied");
  const std::string exe = dir + "/beams";
  fs::copy_file(BEAMS_EXE, exe);
  const std::string out = dir + "/e.png";
  const std::string cmd = Quote(exe) + " render " + Quote(SourcePath("scenes/eurobot.json")) + " -o " + Quote(out) +
                          " > " + Quote(dir + "/out.txt") + " 2> " + Quote(dir + "/err.txt");
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = ReadText(dir + "/err.txt");
  EXPECT_NE(err.find(dir + "/libbeams_draw.so"), std::string::npos) << err;
  EXPECT_NE(err.find("BEAMS_DRAWING_MODULE"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DrawingModule, WorksAfterCmakeInstall) {
  const std::string prefix = ScratchDir("drawing-install");
  const std::string log = prefix + "/install.log";
  const std::string install = Quote(BEAMS_CMAKE) + " --install " + Quote(BEAMS_BINARY_DIR) + " --prefix " + Quote(prefix) +
                              " > " + Quote(log) + " 2>&1";
  ASSERT_EQ(std::system(install.c_str()), 0) << ReadText(log);
  const fs::path exe = fs::path(prefix) / BEAMS_INSTALL_BINDIR / "beams";
  ASSERT_TRUE(fs::exists(exe)) << ReadText(log);
  const std::string out = prefix + "/e.png";
  const std::string cmd = "env -u DISPLAY " + Quote(exe.string()) + " render " + Quote(SourcePath("scenes/eurobot.json")) +
                          " -o " + Quote(out) + " --size 640x440 > " + Quote(prefix + "/out.txt") + " 2> " +
                          Quote(prefix + "/err.txt");
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << ReadText(prefix + "/err.txt");
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace beams::cli
