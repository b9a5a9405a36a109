// The panel's teaching sections (docs/teach.md): the inspector's rows and the stage-by-stage walk, the
// kernel view, and the inspector's numbers alone in a corner (headless --inspect). Their content comes
// from inspector.hpp; here it is only drawn.
#include <algorithm>
#include <cstdio>

#include <imgui.h>

#include "app/ui/inspector.hpp"
#include "app/ui/panel.hpp"

namespace sph::app {

void drawInspectorSection(const Snapshot& s, ViewSettings& view, PanelActions& out, bool paused) {
    const Inspection& in = *s.inspection;
    const std::vector<Stage> walk = walkStages(s.stages);
    const std::vector<std::string> lines = inspectorLines(in, s.stages);
    const std::vector<TermView> terms = termViews(in, s.stages);
    // the state rows, then one row per term with its arrow's colour
    const std::size_t stateRows = lines.size() - terms.size() - 1;
    for (std::size_t k = 0; k < stateRows; ++k) ImGui::TextUnformatted(lines[k].c_str());
    for (std::size_t k = 0; k < terms.size(); ++k) {
        const bool shown = termRevealed(terms[k].name, walk, view.walkShown);
        const glm::vec3 c = terms[k].colour;
        ImGui::TextColored(shown ? ImVec4(c.x, c.y, c.z, 1.0f) : ImGui::GetStyle().Colors[ImGuiCol_TextDisabled], "%s",
                           lines[stateRows + k].c_str());
    }
    ImGui::TextDisabled("%s", lines.back().c_str());
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the acceleration the solver applied in the step (WCSPH: after the force stages; DFSPH, PBF: the\n"
                          "particle's change of velocity over the step / dt, whose pressure term is the solves' share of it)");
    ImGui::Checkbox("arrows", &view.inspectorArrows);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("4 spacings per 9.81 m/s^2, at most 15 spacings");
    ImGui::SameLine();
    if (ImGui::Button("Unpin")) out.unpin = true;
    ImGui::SameLine();
    ImGui::BeginDisabled(!paused);
    if (ImGui::Button("Next stage")) out.walkNext = true;
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("N, while paused: one step, one stage at a time (neighbours, density, pressure, viscosity, gravity, integrate)");
    if (view.walkShown >= 0) {
        for (std::size_t k = 0; k < walk.size(); ++k) {
            const std::string line = walkLine(walk[k], in);
            if (static_cast<int>(k) < view.walkShown) ImGui::TextWrapped("%zu. %s", k + 1, line.c_str());
            else ImGui::TextDisabled("%zu. %s", k + 1, std::string(stageName(walk[k])).c_str());
        }
    }
}

void drawKernelSection(const Snapshot& s) {
    const KernelPlot k = kernelPlot(s.params.kernel, s.params.h, 96, s.inspection ? &*s.inspection : nullptr, s.effects);
    ImGui::TextWrapped("%s, h = %.2f mm, support %.2f mm", k.family.c_str(), 1e3 * s.params.h, 1e3 * k.support);
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = 48.0f * ImGui::GetFontSize() / 15.0f;
    const auto plot = [&](const std::string& name, const std::vector<float>& v, const char* unit) {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        const float a = std::min(*lo, 0.0f), b = std::max(*hi, 0.0f);
        char overlay[96];
        std::snprintf(overlay, sizeof overlay, "%s  [%.3g, %.3g] %s", name.c_str(), a, b, unit);
        ImGui::PlotLines(("##" + name).c_str(), v.data(), static_cast<int>(v.size()), 0, overlay, a, b + 1e-12f * std::abs(b), ImVec2(width, height));
        // the pinned particle's neighbour distances as ticks on the r axis (0 at the left, the support at the right)
        const ImVec2 p0 = ImGui::GetItemRectMin(), p1 = ImGui::GetItemRectMax();
        ImDrawList* dl = ImGui::GetWindowDrawList();
        for (float r : k.marks) {
            const float x = p0.x + (p1.x - p0.x) * std::clamp(r / k.support, 0.0f, 1.0f);
            dl->AddLine(ImVec2(x, p1.y - 7.0f), ImVec2(x, p1.y), IM_COL32(255, 102, 158, 255), 1.5f);
        }
    };
    plot(k.wName, k.w, "1/m^3");
    plot(k.dwName, k.dw, "1/m^4");
    plot(k.lapName, k.lap, "1/m^5");
    for (const KernelCurve& c : k.effectCurves) plot(c.name, c.v, c.unit.c_str());
    if (!k.marks.empty()) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.62f, 1.0f), "ticks: the pinned particle's %zu neighbours", k.marks.size());
    for (const std::string& f : k.formulas) ImGui::TextWrapped("%s", f.c_str());
}

void drawInspectorWindow(const Snapshot& s, float x, float y) {
    if (!s.inspection) return;
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("inspector", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                                           ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing);
    const std::vector<std::string> lines = overlayLines(*s.inspection, s.stages);
    const std::vector<TermView> terms = termViews(*s.inspection, s.stages);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        if (k >= kOverlayStateRows && k - kOverlayStateRows < terms.size()) {
            const glm::vec3 c = terms[k - kOverlayStateRows].colour;
            ImGui::TextColored(ImVec4(c.x, c.y, c.z, 1.0f), "%s", lines[k].c_str());
        } else {
            ImGui::TextUnformatted(lines[k].c_str());
        }
    }
    ImGui::End();
}

}  // namespace sph::app
