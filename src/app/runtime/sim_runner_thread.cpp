// The solver on its own thread (sim_runner.hpp): the desktop and the threaded page.
#include "app/runtime/sim_runner.hpp"

const bool sph::app::SimRunner::kInline = false;
