// workbench/tune/sdl_window.cpp end to end, in a real window: the test starts Xvfb (Debian
// xvfb), opens `beams tune` on it, drags a beacon and presses save with xdotool, checks the
// saved scene, and compares a screenshot of the window (Xlib XGetImage) with the frame the
// headless replay of the same mouse path draws (workbench/render/snapshot.h). ctest label
// `xvfb`; skipped with a reason when Xvfb cannot start.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "tests/cli_runner.h"
#include "workbench/render/image.h"
#include "workbench/render/snapshot.h"

// Xlib last: its macros (Bool, None, ...) would break the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#undef Bool
#undef None

namespace beams::testing {
namespace {

using namespace std::chrono_literals;

// a child process started with /bin/sh -c, killed (SIGTERM) when the test ends.
class Child {
 public:
  explicit Child(const std::string& command) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Child() { Stop(); }
  bool Running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return false;
    }
    return true;
  }
  // wait up to `limit` for the process to end; its exit code, or -1.
  int Wait(std::chrono::milliseconds limit) {
    for (auto t = std::chrono::steady_clock::now(); Running() && std::chrono::steady_clock::now() - t < limit;)
      std::this_thread::sleep_for(50ms);
    return Running() ? -1 : exit_code_;
  }
  void Signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  void Stop() {
    if (pid_ > 0) {
      ::kill(-pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

std::string Shell(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[256];
    while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

template <class F>
bool WaitFor(F done, std::chrono::milliseconds limit) {
  for (auto t = std::chrono::steady_clock::now(); std::chrono::steady_clock::now() - t < limit;) {
    if (done()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return done();
}

// Xlib's default error handler ends the process; a window that is gone or not viewable yet
// (SDL may make its window again while it sets up GL) only fails that screenshot.
int IgnoreXError(Display*, XErrorEvent*) { return 0; }

// the window's pixels as RGBA (24-bit TrueColor visual of Xvfb); false when the window
// cannot be read.
bool Screenshot(const std::string& display, unsigned long window, render::RgbaImage* img) {
  XSetErrorHandler(IgnoreXError);
  Display* dpy = XOpenDisplay(display.c_str());
  if (!dpy) return false;
  XWindowAttributes attr;
  if (!XGetWindowAttributes(dpy, window, &attr) || attr.map_state != IsViewable) {
    XCloseDisplay(dpy);
    return false;
  }
  XImage* x = XGetImage(dpy, window, 0, 0, attr.width, attr.height, AllPlanes, ZPixmap);
  if (!x) {
    XCloseDisplay(dpy);
    return false;
  }
  img->width = attr.width;
  img->height = attr.height;
  img->rgba.assign(static_cast<size_t>(attr.width) * attr.height * 4, 255);
  auto shift = [](unsigned long mask) {
    int s = 0;
    while (mask && !(mask & 1)) mask >>= 1, ++s;
    return s;
  };
  const int rs = shift(x->red_mask), gs = shift(x->green_mask), bs = shift(x->blue_mask);
  for (int y = 0; y < attr.height; ++y)
    for (int i = 0; i < attr.width; ++i) {
      const unsigned long p = XGetPixel(x, i, y);
      uint8_t* o = img->at(i, y);
      o[0] = static_cast<uint8_t>((p & x->red_mask) >> rs);
      o[1] = static_cast<uint8_t>((p & x->green_mask) >> gs);
      o[2] = static_cast<uint8_t>((p & x->blue_mask) >> bs);
    }
  XDestroyImage(x);
  XCloseDisplay(dpy);
  return true;
}

// the newest visible window named "beams tune" on `display`; 0 when there is none.
unsigned long FindTuneWindow(const std::string& display, bool wait) {
  const std::string ids = Shell("DISPLAY=" + display + (wait ? " timeout 20 xdotool search --sync" : " xdotool search") +
                                " --onlyvisible --name 'beams tune' 2>/dev/null");
  unsigned long newest = 0;
  std::istringstream in(ids);
  for (unsigned long id; in >> id;) newest = std::max(newest, id);
  return newest;
}

// wait until the window shows the frame in `png` (a headless snapshot of the same state):
// the window has drawn it, however long a loaded machine takes. *cmp says how it differs.
// When the window cannot be read it is looked up again (*window follows it).
bool WaitForFrame(const std::string& display, unsigned long* window, const std::string& png, render::CompareResult* cmp,
                  render::RgbaImage* shot, std::chrono::milliseconds limit) {
  render::RgbaImage expected;
  std::string why;
  if (!render::ReadPng(png, &expected, &why)) return false;
  const render::CompareOptions options;
  return WaitFor(
      [&] {
        if (!Screenshot(display, *window, shot)) {
          *window = FindTuneWindow(display, false);
          return false;
        }
        return (*cmp = render::CompareImages(expected, *shot, options)).same;
      },
      limit);
}

// Xvfb on a free display number; empty when it cannot start.
std::string StartXvfb(std::unique_ptr<Child>* xvfb) {
  int n = 91;
  while (n < 120 && std::filesystem::exists("/tmp/.X11-unix/X" + std::to_string(n))) ++n;
  const std::string display = ":" + std::to_string(n);
  *xvfb = std::make_unique<Child>("Xvfb " + display + " -screen 0 1400x900x24 -nolisten tcp > /dev/null 2>&1");
  if (!WaitFor([&] { return std::filesystem::exists("/tmp/.X11-unix/X" + std::to_string(n)); }, 8000ms) || !(*xvfb)->Running())
    return "";
  return display;
}

// a scratch folder with two copies of scenes/eurobot.json, window/ for the real window and
// headless/ for the replay of `script`, which has run.
struct Replay {
  std::string dir, window_dir, headless_dir;
  CliResult headless;
};

Replay ReplayHeadless(const std::string& name, const std::string& script) {
  Replay r;
  r.dir = ScratchDir(name);
  r.window_dir = r.dir + "/window";
  r.headless_dir = r.dir + "/headless";
  for (const std::string& d : {r.window_dir, r.headless_dir}) {
    std::filesystem::create_directories(d);
    std::filesystem::copy_file(SourcePath("scenes/eurobot.json"), d + "/tune.json");
    CopyShippedCalibration(d);
  }
  std::ofstream(r.dir + "/run.tune") << script;
  r.headless = RunBeams({"tune", r.headless_dir + "/tune.json", "--headless", "--script", r.dir + "/run.tune", "-o", r.headless_dir},
                        "DISPLAY= WAYLAND_DISPLAY=");
  return r;
}

TEST(TuneWindow, DragSaveAndScreenshotUnderXvfb) {
  std::unique_ptr<Child> xvfb;
  const std::string display = StartXvfb(&xvfb);
  if (display.empty()) GTEST_SKIP() << "Xvfb could not start (is Debian's xvfb installed?)";

  // the headless replay gives the mouse path and the frame to expect.
  const Replay replay = ReplayHeadless("tune-window", "snapshot start.png\ndrag beacon 2 to 1.50 2.08\nkey s\nsnapshot frame.png\n");
  const std::string &dir = replay.dir, &window_dir = replay.window_dir, &headless_dir = replay.headless_dir;
  const CliResult& h = replay.headless;
  ASSERT_EQ(h.exit_code, 0) << h.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(h.out, m, std::regex(R"(\[press (\d+),(\d+) release (\d+),(\d+)\])"))) << h.out;
  const int x0 = std::stoi(m[1]), y0 = std::stoi(m[2]), x1 = std::stoi(m[3]), y1 = std::stoi(m[4]);

  const std::string env = "DISPLAY=" + display + " ";
  Child tune("env " + env + Quote(BEAMS_EXE) + " tune " + Quote(window_dir + "/tune.json") + " -o " + Quote(window_dir) + " > " +
             Quote(dir + "/window.log") + " 2>&1");
  unsigned long wid = FindTuneWindow(display, true);
  ASSERT_NE(wid, 0u) << "no window appeared; log:\n" << ReadText(dir + "/window.log");
  // the first frame is on the screen before the mouse moves.
  render::CompareResult first;
  render::RgbaImage first_shot;
  ASSERT_TRUE(WaitForFrame(display, &wid, headless_dir + "/start.png", &first, &first_shot, 20000ms))
      << first.Describe(render::CompareOptions{}) << ReadText(dir + "/window.log");

  // the same press, moves and release as the headless replay, then the save key.
  std::string drag = env + "xdotool mousemove --window " + std::to_string(wid) + " " + std::to_string(x0) + " " +
                     std::to_string(y0) + " mousedown 1";
  for (int k = 1; k <= 8; ++k)
    drag += " mousemove --window " + std::to_string(wid) + " " + std::to_string(x0 + (x1 - x0) * k / 8) + " " +
            std::to_string(y0 + (y1 - y0) * k / 8) + " sleep 0.05";
  drag += " mouseup 1 sleep 0.5 key s";
  ASSERT_EQ(std::system(drag.c_str()), 0);
  const std::string saved_path = window_dir + "/tune.json";
  const std::string original = ReadText(SourcePath("scenes/eurobot.json"));
  ASSERT_TRUE(WaitFor([&] { return ReadText(saved_path) != original; }, 15000ms)) << ReadText(dir + "/window.log");

  // the saved scene: B2 moved where the headless run put it.
  const nlohmann::json saved = nlohmann::json::parse(ReadText(saved_path));
  EXPECT_NEAR(saved["beacons"][1]["x_m"].get<double>(), 1.50, 0.01);
  EXPECT_NEAR(saved["beacons"][1]["y_m"].get<double>(), 2.08, 0.01);
  EXPECT_EQ(ReadText(saved_path), ReadText(headless_dir + "/tune.json"));

  // the window shows the headless frame (give the last frame time to reach the screen).
  render::RgbaImage expected, shot;
  std::string why;
  ASSERT_TRUE(render::ReadPng(headless_dir + "/frame.png", &expected, &why)) << why;
  const render::CompareOptions options;
  render::CompareResult cmp;
  WaitFor([&] { return Screenshot(display, wid, &shot) && (cmp = render::CompareImages(expected, shot, options)).same; }, 10000ms);
  EXPECT_TRUE(cmp.same) << cmp.Describe(options);
  if (!cmp.same) {
    render::WritePng(dir + "/screenshot.png", shot, &why);
    render::WritePng(dir + "/diff.png", render::DiffImage(expected, shot, options), &why);
  }

  // q closes the window; nothing unsaved, so no recovery copy.
  int closed = -1;
  for (int attempt = 0; attempt < 3 && closed < 0; ++attempt) {
    std::system((env + "xdotool key q").c_str());
    closed = tune.Wait(10000ms);
  }
  EXPECT_EQ(closed, 0) << ReadText(dir + "/window.log");
  EXPECT_FALSE(std::filesystem::exists(window_dir + "/tune.recovery.json"));
  // on any failure the folder stays, with the window's log, for a look.
  if (!HasFailure()) std::filesystem::remove_all(dir);
  else ADD_FAILURE() << "logs, screenshot and scenes left in " << dir;
}

TEST(TuneWindow, ResizeLaysOutAgainAndCtrlCIsExit130) {
  std::unique_ptr<Child> xvfb;
  const std::string display = StartXvfb(&xvfb);
  if (display.empty()) GTEST_SKIP() << "Xvfb could not start (is Debian's xvfb installed?)";
  const Replay replay =
      ReplayHeadless("tune-window-resize", "snapshot start.png\nresize 1100 700\nsnapshot resized.png\nkey +\nsnapshot edited.png\n");
  const std::string &dir = replay.dir, &window_dir = replay.window_dir, &headless_dir = replay.headless_dir;
  const CliResult& h = replay.headless;
  ASSERT_EQ(h.exit_code, 0) << h.err;

  const std::string env = "DISPLAY=" + display + " ";
  Child tune("env " + env + Quote(BEAMS_EXE) + " tune " + Quote(window_dir + "/tune.json") + " -o " + Quote(window_dir) + " > " +
             Quote(dir + "/window.log") + " 2>&1");
  unsigned long window = FindTuneWindow(display, true);
  ASSERT_NE(window, 0u) << "no window appeared; log:\n" << ReadText(dir + "/window.log");
  render::CompareResult cmp;
  render::RgbaImage shot;
  std::string why;
  ASSERT_TRUE(WaitForFrame(display, &window, headless_dir + "/start.png", &cmp, &shot, 20000ms))
      << cmp.Describe(render::CompareOptions{});
  const std::string wid = std::to_string(window);

  // a new size: the window shows the frame the headless `resize` lays out.
  ASSERT_EQ(std::system((env + "xdotool windowsize " + wid + " 1100 700").c_str()), 0);
  const bool resized = WaitForFrame(display, &window, headless_dir + "/resized.png", &cmp, &shot, 20000ms);
  EXPECT_TRUE(resized) << cmp.Describe(render::CompareOptions{}) << " (window " << shot.width << "x" << shot.height << ")";
  if (!resized) render::WritePng(dir + "/resized-screenshot.png", shot, &why);

  // an edit, on the screen once it is made; then Ctrl-C: exit 130, the edit kept.
  ASSERT_EQ(std::system((env + "xdotool key --window " + wid + " plus").c_str()), 0);
  EXPECT_TRUE(WaitForFrame(display, &window, headless_dir + "/edited.png", &cmp, &shot, 20000ms))
      << cmp.Describe(render::CompareOptions{});
  tune.Signal(SIGINT);
  EXPECT_EQ(tune.Wait(20000ms), 130) << ReadText(dir + "/window.log");
  const std::string recovery = window_dir + "/tune.recovery.json";
  ASSERT_TRUE(std::filesystem::exists(recovery)) << ReadText(dir + "/window.log");
  EXPECT_EQ(nlohmann::json::parse(ReadText(recovery))["beacons"][0]["power_mw"].get<double>(), 110.0);
  if (!HasFailure()) std::filesystem::remove_all(dir);
  else ADD_FAILURE() << "logs, screenshots and scenes left in " << dir;
}

}  // namespace
}  // namespace beams::testing
