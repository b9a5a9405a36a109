#include "app/ui/compare_labels.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include <imgui.h>

namespace sph::app {

std::string settingsText(const std::vector<std::string>& sets) {
    if (sets.empty()) return "the scene as it is";
    std::string t;
    for (const std::string& s : sets) t += (t.empty() ? "" : ", ") + s;
    return t;
}

void StepCost::push(const Snapshot& s) {
    if (s.steps <= 0) return;
    ms_.push_back(s.msPerStep * s.steps);
    steps_.push_back(s.steps);
    totalMs_ += s.msPerStep * s.steps;
    totalSteps_ += s.steps;
    if (ms_.size() > 30) {
        ms_.pop_front();
        steps_.pop_front();
    }
}

double StepCost::msPerStep() const {
    const int n = std::accumulate(steps_.begin(), steps_.end(), 0);
    return n > 0 ? std::accumulate(ms_.begin(), ms_.end(), 0.0) / n : 0.0;
}

std::vector<std::string> compareLabel(const std::string& settings, const Snapshot& s, double msPerStep) {
    std::vector<std::string> l{settings};
    char b[160];
    std::snprintf(b, sizeof b, "%.3g ms/step  \u00b7  %d steps/frame  \u00b7  %s", msPerStep, s.steps,
                  std::string(methodName(s.params.method)).c_str());
    l.emplace_back(b);
    if (s.quantity != ColorQuantity::Water) {
        std::snprintf(b, sizeof b, "%s %.4g .. %.4g %s", std::string(colorQuantityName(s.quantity)).c_str(), s.rangeMin, s.rangeMax,
                      std::string(colorQuantityUnit(s.quantity)).c_str());
        l.emplace_back(b);
    }
    if (s.stats.compressionAvgPct)
        std::snprintf(b, sizeof b, "compression %.3g %% avg, %.3g %% max", *s.stats.compressionAvgPct, *s.stats.compressionMaxPct);
    else
        std::snprintf(b, sizeof b, "compression: no density stage");
    l.emplace_back(b);
    return l;
}

void shareColorRange(Snapshot& a, Snapshot& b) {
    const float lo = std::min(a.rangeMin, b.rangeMin), hi = std::max(a.rangeMax, b.rangeMax);
    a.rangeMin = b.rangeMin = lo;
    a.rangeMax = b.rangeMax = hi;
}

void drawCompareLabel(const std::vector<std::string>& lines, float x, float y, const char* id) {
    ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.72f);
    ImGui::Begin(id, nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                                  ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        if (k == 0) ImGui::TextColored(ImVec4(1.0f, 0.86f, 0.45f, 1.0f), "%s", lines[k].c_str());
        else ImGui::TextUnformatted(lines[k].c_str());
    }
    ImGui::End();
}

}  // namespace sph::app
