// Long computations (studies, the placement optimizer, the code designer, precision maps,
// tracking runs) tell how far they are and can be asked to stop early: the callback gets
// the units done and the total (0 when unknown) and returns false to stop. It is called
// one call at a time, from whichever thread finished the unit. A computation that stopped
// says so in its result and keeps what it finished.
#pragma once

#include <cstdint>
#include <functional>

namespace beams {

using ProgressFn = std::function<bool(int64_t done, int64_t total)>;

}  // namespace beams
