// `beams tune SCENE --headless --script FILE` (docs/workbench.md
// "Script"): each script line becomes the mouse and key events a person would make —
// press on the beacon's handle, move, release; select, type, Return — fed to the view's
// interactor (workbench/tune/tune_view.h), so the same widgets and callbacks run as in
// the window. Frames are drawn only where the script asks for a snapshot.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include "workbench/tune/script.h"
#include "workbench/tune/tune_view.h"

namespace beams::tune {

// the HUD as one line of key=value pairs (what `hud` prints; tests read it):
// "hud: worst_mm=12.3456 p95_mm=5.12 mean_mm=2.3 grid_mm=10 coarse=0 ... R1.visible=3/3 R1.collisions=0":
// besides the map's numbers, the cells without a fix, the session's colour scale and the
// colour bar drawn, the selected beacon's power and lens area as the HUD and the sliders
// show them, the window size and how far the widgets are from the layout.
std::string HudLine(TuneView& view);

struct ReplayResult {
  bool ok = true;
  bool closed = false;       // the script closed the view (close, q, Esc)
  bool interrupted = false;  // `stop` said so before the script's end
  int lines_done = 0;        // commands carried out
  std::string error;    // "SCRIPT:LINE: ..." when a line could not be carried out
};

// replay a parsed and resolved script (ResolveScript) through the view; a line per command
// goes to `log`; snapshots are written into `out_dir`. `stop` (if set) is asked before each
// command: true ends the replay there (an interrupt).
ReplayResult ReplayScript(TuneView& view, const Script& script, const std::string& source, const std::string& out_dir,
                          std::FILE* log, const std::function<bool()>& stop = {});

}  // namespace beams::tune
