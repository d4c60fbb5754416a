// workbench/watch.cpp through `beams render SCENE -o out.png --watch`: a change of the scene
// renders again, a bad edit prints its error and the watch goes on, SIGINT stops it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/cli_runner.h"

namespace beams::testing {
namespace {

using namespace std::chrono_literals;

long long MtimeNs(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

template <class F>
bool WaitFor(F done, std::chrono::milliseconds limit) {
  for (auto t = std::chrono::steady_clock::now(); std::chrono::steady_clock::now() - t < limit;) {
    if (done()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return done();
}

TEST(Watch, RendersAgainOnEveryChangeAndSurvivesABadEdit) {
  const std::string dir = ScratchDir("watch");
  const std::string scene = dir + "/scene.json", png = dir + "/out.png", err = dir + "/err.txt", pid = dir + "/pid";
  const std::string text = ReadText(SourcePath("scenes/eurobot.json"));
  std::ofstream(scene) << text;
  CopyShippedCalibration(dir);
  const std::string cmd = "DISPLAY= " + Quote(BEAMS_EXE) + " render " + Quote(scene) + " -o " + Quote(png) +
                          " --size 640x480 --turns 2 --watch > /dev/null 2> " + Quote(err) + " & echo $! > " + Quote(pid);
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const pid_t child = static_cast<pid_t>(std::stol(ReadText(pid)));
  ASSERT_TRUE(WaitFor([&] { return MtimeNs(png) != 0; }, 60000ms)) << ReadText(err);
  const long long first = MtimeNs(png);

  // a good edit: rendered again.
  std::string moved = text;
  moved.replace(moved.find("3.062"), 5, "3.050");
  std::ofstream(scene) << moved;
  EXPECT_TRUE(WaitFor([&] { return MtimeNs(png) != first; }, 60000ms)) << ReadText(err);
  const long long second = MtimeNs(png);

  // a bad edit: its message, the old image kept, still watching.
  std::ofstream(scene) << "{\"beacons\": 3}";
  EXPECT_TRUE(WaitFor([&] { return ReadText(err).find("beacons") != std::string::npos; }, 30000ms)) << ReadText(err);
  EXPECT_EQ(MtimeNs(png), second);
  EXPECT_EQ(::kill(child, 0), 0) << "the watch ended on a bad edit";
  std::ofstream(scene) << text;
  EXPECT_TRUE(WaitFor([&] { return MtimeNs(png) != second; }, 60000ms)) << ReadText(err);

  // Ctrl-C stops it.
  ::kill(child, SIGINT);
  EXPECT_TRUE(WaitFor([&] { return ::kill(child, 0) != 0; }, 10000ms));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace beams::testing
