#pragma once
// `sphdemo compare SCENE --left KEY=VALUE... --right KEY=VALUE...`: the same scene run twice with
// different settings and drawn side by side, each half labelled with its settings and what they cost
// (ms per step, steps per frame) and buy (compression). Headless it writes DIR/frame_NNNNN.png (and an
// MP4 with --video) and DIR/compare.csv; `--window` (or `sphdemo --compare ...`) shows the two views
// live. Both halves use the left scene's camera.

#include <optional>
#include <string>
#include <vector>

#include "app/cli/options.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/compare_labels.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {

/// The two scenes of a compare (SCENE with --set, then each side's settings); throws SceneError naming
/// the side ("--left: ...").
struct CompareScenes {
    Scene left, right;
};
[[nodiscard]] CompareScenes loadCompareScenes(const CompareOptions& o);

/// Runs `sphdemo compare`. Returns the exit code: 0, 1 (a run or I/O failure), 2 (bad scene keys,
/// before anything is written), 3 (a side blew up).
int runCompare(const CompareOptions& o);

}  // namespace sph::app
