#include "workbench/tune/sdl_window.h"

#include <SDL2/SDL.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <utility>

namespace beams::tune {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnStopSignal(int) { g_stop.store(true); }

// Ctrl-C and SIGTERM close the window like its close button (the recovery copy is kept);
// the previous handlers come back afterwards.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction a {};
    a.sa_handler = OnStopSignal;
    sigemptyset(&a.sa_mask);
    sigaction(SIGINT, &a, &old_int_);
    sigaction(SIGTERM, &a, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// keys without a character, as the script names them.
const char* KeyName(SDL_Keycode k) {
  switch (k) {
    case SDLK_TAB: return "Tab";
    case SDLK_RETURN:
    case SDLK_KP_ENTER: return "Return";
    case SDLK_ESCAPE: return "Escape";
    case SDLK_BACKSPACE: return "BackSpace";
    case SDLK_DELETE: return "Delete";
    case SDLK_UP: return "Up";
    case SDLK_DOWN: return "Down";
    case SDLK_LEFT: return "Left";
    case SDLK_RIGHT: return "Right";
    case SDLK_HOME: return "Home";
    case SDLK_END: return "End";
    case SDLK_F1: return "F1";
    default: return nullptr;
  }
}

void Forward(TuneView& view, const SDL_Event& e) {
  const SDL_Keymod mod = SDL_GetModState();
  const bool ctrl = mod & KMOD_CTRL, shift = mod & KMOD_SHIFT;
  switch (e.type) {
    case SDL_MOUSEMOTION: view.MouseMove(e.motion.x, e.motion.y, ctrl, shift); break;
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP:
      if (e.button.button == SDL_BUTTON_LEFT) view.MouseButton(e.type == SDL_MOUSEBUTTONDOWN, e.button.x, e.button.y, ctrl, shift);
      break;
    case SDL_KEYDOWN: {
      KeySpec k;
      std::string why;
      const SDL_Keycode sym = e.key.keysym.sym;
      if (const char* name = KeyName(sym)) {
        if (!ParseKey(name, &k, &why)) break;
      } else if (ctrl && sym >= 'a' && sym <= 'z') {
        // ctrl+letter gives no text input: the key itself.
        if (!KeyFromChar(static_cast<char>(shift ? sym - 'a' + 'A' : sym), &k)) break;
      } else {
        break;  // printable keys come as SDL_TEXTINPUT
      }
      k.ctrl = ctrl;
      k.shift = k.shift || shift;
      view.Key(k);
      break;
    }
    case SDL_TEXTINPUT:
      for (const char* c = e.text.text; *c; ++c) {
        KeySpec k;
        if (KeyFromChar(*c, &k)) view.Key(k);
      }
      break;
    default: break;
  }
}

}  // namespace

bool HaveDisplay(std::string* why) {
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  if ((x && *x) || (wl && *wl)) return true;
  *why = "no display found: DISPLAY (and WAYLAND_DISPLAY) is not set";
  return false;
}

bool OpenDisplay(std::string* why) {
  // no GL anywhere in SDL (frames come from OSMesa), and the signals are ours.
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  const bool wayland = wl && *wl;
  // only the drivers that show a window on a screen; the first that connects wins.
  if (!std::getenv("SDL_VIDEODRIVER")) SDL_SetHint(SDL_HINT_VIDEODRIVER, wayland ? "wayland,x11" : "x11");
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    *why = std::string("no display: ") + (x && *x ? "DISPLAY=" + std::string(x) : "WAYLAND_DISPLAY=" + std::string(wl ? wl : "")) +
           " cannot be reached (" + SDL_GetError() + ")";
    return false;
  }
  const std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
  if (driver != "x11" && driver != "wayland") {
    *why = "no display: SDL found only its \"" + driver + "\" video driver, which shows no window";
    SDL_Quit();
    return false;
  }
  return true;
}

WindowEnd RunWindow(TuneView& view, const std::string& title, std::string* why) {
  render::RgbaImage frame;
  bool changed = false;
  if (!view.Frame(&frame, &changed, why)) {
    SDL_Quit();
    return WindowEnd::kFailed;
  }
  SDL_Window* window = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, frame.width,
                                        frame.height, SDL_WINDOW_SHOWN | SDL_WINDOW_RESIZABLE);
  if (!window) {
    *why = std::string("no window could be opened: ") + SDL_GetError();
    SDL_Quit();
    return WindowEnd::kFailed;
  }
  SDL_SetWindowMinimumSize(window, kMinWindowWidthPx, kMinWindowHeightPx);
  StopSignals signals;
  g_stop.store(false);
  SDL_StartTextInput();
  auto show = [&] {
    SDL_Surface* screen = SDL_GetWindowSurface(window);
    SDL_Surface* src = SDL_CreateRGBSurfaceWithFormatFrom(frame.rgba.data(), frame.width, frame.height, 32, frame.width * 4,
                                                          SDL_PIXELFORMAT_RGBA32);
    if (screen && src) {
      SDL_SetSurfaceBlendMode(src, SDL_BLENDMODE_NONE);
      SDL_BlitSurface(src, nullptr, screen, nullptr);
      SDL_UpdateWindowSurface(window);
    }
    if (src) SDL_FreeSurface(src);
  };
  show();
  bool quit = false, ok = true;
  while (!quit && !g_stop.load()) {
    SDL_Event e;
    bool expose = false;
    // poll for input, and sleep a little when none came (1 ms while the optimizer works or
    // its answer is animated). Not SDL_WaitEventTimeout: SDL 2.26 wakes its own wait with
    // events it sends to the window over a second X connection, and one sent after the
    // window is gone is an X error that ends the process with exit 1.
    int got = SDL_PollEvent(&e);
    if (!got) {
      SDL_Delay(view.busy() ? 1 : 10);
      got = SDL_PollEvent(&e);
    }
    while (got) {
      if (e.type == SDL_QUIT) {
        quit = true;
      } else if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_EXPOSED) {
        expose = true;
      } else if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_SIZE_CHANGED) {
        // a window manager may still offer less than the minimum: the view keeps its size.
        std::string refused;
        const int w = std::max(e.window.data1, kMinWindowWidthPx), h = std::max(e.window.data2, kMinWindowHeightPx);
        if (view.Resize(w, h, &refused)) expose = true;
      } else {
        Forward(view, e);
      }
      got = SDL_PollEvent(&e);
    }
    view.Tick();
    if (view.close_requested()) quit = true;
    if (view.frame_stale()) {
      if (!view.Frame(&frame, &changed, why)) {
        ok = false;
        break;
      }
      expose = true;
    }
    if (expose) show();
  }
  SDL_StopTextInput();
  SDL_DestroyWindow(window);
  SDL_Quit();
  if (!ok) return WindowEnd::kFailed;
  return g_stop.load() ? WindowEnd::kInterrupted : WindowEnd::kClosed;
}

}  // namespace beams::tune
