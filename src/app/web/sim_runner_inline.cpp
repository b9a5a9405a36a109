// The single-thread page (sim_runner.hpp): no threads, so the solver runs on the page's own, a few
// frames at a time between drawn frames (SimRunner::pump).
#include "app/runtime/sim_runner.hpp"

const bool sph::app::SimRunner::kInline = true;
