#pragma once
// `sphdemo compare SCENE --left KEY=VALUE... --right KEY=VALUE...`: the same scene run twice with
// different settings and drawn side by side, each half labelled with its settings and what they cost
// (ms per step, steps per frame) and buy (compression). Headless it writes DIR/frame_NNNNN.png (and an
// MP4 with --video) and DIR/compare.csv; `--window` (or `sphdemo --compare ...`) shows the two views
// live. Both halves use the left scene's camera.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/options.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {


/// Both snapshots' colour ranges widened to the union of the two (--same-scale).
void shareColorRange(Snapshot& a, Snapshot& b);

/// "kernel=muller, solver.B=3000", or "the scene as it is" for no settings.
[[nodiscard]] std::string settingsText(const std::vector<std::string>& sets);

/// One side's label: its settings, then the cost and what it buys. `msPerStep` is the recent average.
[[nodiscard]] std::vector<std::string> compareLabel(const std::string& settings, const Snapshot& s, double msPerStep);

/// Recent ms per step of one side (the label's steadier figure): the mean over the last 30 simulated frames.
class StepCost {
public:
    void push(const Snapshot& s);
    [[nodiscard]] double msPerStep() const;
    [[nodiscard]] double totalMs() const { return totalMs_; }  ///< solver time since the start
    [[nodiscard]] long totalSteps() const { return totalSteps_; }

private:
    std::deque<double> ms_;
    std::deque<int> steps_;
    double totalMs_ = 0.0;
    long totalSteps_ = 0;
};

/// Draws a label (between ImGui::NewFrame and ImGui::Render) at (x, y) in a window named `id`.
void drawCompareLabel(const std::vector<std::string>& lines, float x, float y, const char* id);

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
