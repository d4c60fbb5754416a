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

// open the window and run until it is closed (window button, q, Esc, Ctrl-C); false and
// *why when no window could be opened (e.g. the display cannot be reached).
bool RunWindow(TuneView& view, const std::string& title, std::string* why);

}  // namespace beams::tune
