#pragma once
// The panel's plots (drawn between ImGui::NewFrame and ImGui::Render).

#include <vector>

#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/panel_rules.hpp"

namespace sph::app {

/// The colour legend: a gradient bar with the data's range under it.
void legend(const Snapshot& s);
/// Log-log scatter of average compression against cost for the settings tried; the current one highlighted.
void drawTradeoffPlot(const PanelHistory& h, float fontScale);
/// A history line (the last value and the maximum in its overlay).
void plotLine(const char* label, const std::vector<float>& v, const char* unit);

}  // namespace sph::app
