#pragma once
// The interactive demo: a GLFW window (OpenGL 3.3 core), the solver on its own thread, the panel,
// mouse camera, keys, screenshots and recording.

#include <string>

#include "app/cli/options.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {

/// A second view beside the first (`sphdemo --compare`): its scene and both sides' labels.
struct CompareView {
    Scene right;
    std::string leftSettings, rightSettings;
};

/// Runs the window until it is closed, Esc, or --quit-after. Returns the exit code: 0, or 1 when no
/// display or no OpenGL 3.3 is available (after saying so in one line). With `compare`, the window
/// shows `scene` on the left and compare->right on the right, in step, with one camera.
[[nodiscard]] int runWindow(const Options& options, const Scene& scene, const CompareView* compare = nullptr);

}  // namespace sph::app
