#pragma once
// A comparison's labels (`sphdemo compare`, and the window's --compare): each side's settings, what
// they cost and what they buy, drawn over its half; and the two halves' shared colour scale.

#include <deque>
#include <string>
#include <vector>

#include "app/runtime/frame_snapshot.hpp"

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

}  // namespace sph::app
