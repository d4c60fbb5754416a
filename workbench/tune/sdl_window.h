// The desktop window of `beams tune` (docs/design.md "Rendering"): an SDL2
// window (Debian libsdl2) that only shows the RGBA frames drawn off-screen by the view
// and hands mouse and keys to it. It never creates a GL context: the off-screen OSMesa
// path and its process-wide GLX shim (docs/rendering.md "The off-screen path") must not
// meet VTK's X render window, so frames reach the screen through SDL's plain window
// surface (X11 shared memory), not OpenGL.
#pragma once

#include <string>

#include "workbench/tune/tune_view.h"

namespace beams::tune {

// a display to open a window on: DISPLAY or WAYLAND_DISPLAY is set. False and *why
// ("no display found: DISPLAY is not set") otherwise.
bool HaveDisplay(std::string* why);

// connect to the display (SDL's X11 or Wayland driver only, so that an unreachable
// DISPLAY fails at once instead of falling back to a driver without a screen); false and
// *why ("no display: ...") otherwise. RunWindow needs it first.
bool OpenDisplay(std::string* why);

enum class WindowEnd {
  kClosed,       // the window button, q or Esc
  kInterrupted,  // Ctrl-C or SIGTERM
  kFailed,       // no window could be opened, or a frame failed (*why)
};

// open a resizable window (no smaller than kMinWindowWidthPx x kMinWindowHeightPx: the view
// is laid out again at every size) and run until it is closed.
WindowEnd RunWindow(TuneView& view, const std::string& title, std::string* why);

}  // namespace beams::tune
