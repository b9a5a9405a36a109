#pragma once
// The soak test in the window (--soak FRAMES): SoakPlan's actions applied through the same paths the
// panel, the keys and the mouse use, with checks on every new frame and memory samples at home.

#include <memory>

#include "app/cli/options.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {

struct Demo;

class SoakRun {
public:
    SoakRun(const Options& o, const Scene& home);
    ~SoakRun();
    /// After drawn frame `drawn`: checks the newest frame, samples memory at home, applies the plan's
    /// actions, and closes the window after the last frame.
    void frame(Demo& d, int drawn);
    /// Prints the summary; returns the exit code (0, or 1 if an invariant broke).
    int finish(Demo& d);

private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace sph::app
