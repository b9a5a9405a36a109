#pragma once
// The interactive demo: a GLFW window (OpenGL 3.3 core), the solver on its own thread, the panel,
// mouse camera, keys, screenshots and recording.

#include "app/cli.hpp"
#include "sim/scene.hpp"

namespace sph::app {

/// Runs the window until it is closed, Esc, or --quit-after. Returns the exit code: 0, or 1 when no
/// display or no OpenGL 3.3 is available (after saying so in one line).
[[nodiscard]] int runWindow(const Options& options, const Scene& scene);

}  // namespace sph::app
