#pragma once
// Headless runs: simulate a scene frame by frame and write stats.csv (and PLY exports) to a folder.

#include "app/cli/options.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {

/// Runs `scene` as `options` say. Returns the process exit code: 0, 1 for a runtime failure (an
/// unwritable folder, a failed write), or 3 when the simulation blew up beyond the guard's retries,
/// after printing the reason.
[[nodiscard]] int runHeadless(const Options& options, const Scene& scene);

}  // namespace sph::app
