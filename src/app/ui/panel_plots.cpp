// The panel's plots: the colour legend, and compression against cost for the settings tried.
#include "app/ui/panel_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

namespace sph::app {

/// The colour legend: a gradient bar with the data's range under it.
void legend(const Snapshot& s) {
    if (s.quantity == ColorQuantity::Water) {
        ImGui::TextDisabled("plain water colour (no quantity)");
        return;
    }
    const render::Colormap map = colormapFor(s.quantity);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x, hgt = ImGui::GetFrameHeight() * 0.8f;
    constexpr int kSegments = 32;
    for (int i = 0; i < kSegments; ++i) {
        const glm::vec3 a = render::sampleColormap(map, static_cast<float>(i) / kSegments);
        const glm::vec3 b = render::sampleColormap(map, static_cast<float>(i + 1) / kSegments);
        const ImU32 ca = ImGui::GetColorU32(ImVec4(a.r, a.g, a.b, 1.0f));
        const ImU32 cb = ImGui::GetColorU32(ImVec4(b.r, b.g, b.b, 1.0f));
        const float x0 = p.x + w * i / kSegments, x1 = p.x + w * (i + 1) / kSegments;
        dl->AddRectFilledMultiColor(ImVec2(x0, p.y), ImVec2(x1, p.y + hgt), ca, cb, cb, ca);
    }
    ImGui::Dummy(ImVec2(w, hgt));
    const std::string unit(colorQuantityUnit(s.quantity));
    char lo[48], mid[48], hi[48];
    std::snprintf(lo, sizeof lo, "%.4g", s.rangeMin);
    std::snprintf(mid, sizeof mid, "%.4g %s", 0.5 * (s.rangeMin + s.rangeMax), unit.c_str());
    std::snprintf(hi, sizeof hi, "%.4g", s.rangeMax);
    ImGui::TextUnformatted(lo);
    ImGui::SameLine(0.5f * (w - ImGui::CalcTextSize(mid).x));
    ImGui::TextUnformatted(mid);
    ImGui::SameLine(w - ImGui::CalcTextSize(hi).x);
    ImGui::TextUnformatted(hi);
}

/// Log-log scatter of average compression against cost for the settings tried; the current one highlighted.
void drawTradeoffPlot(const PanelHistory& h, float fontScale) {
    const std::vector<TriedSetting>& t = h.tried();
    if (t.empty()) return;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const TriedSetting& s : t) {
        if (s.frames == 0 || !(s.cost() > 0.0) || !(s.error() > 0.0)) continue;
        x0 = std::min(x0, std::log10(s.cost()));
        x1 = std::max(x1, std::log10(s.cost()));
        y0 = std::min(y0, std::log10(s.error()));
        y1 = std::max(y1, std::log10(s.error()));
    }
    if (x0 > x1 || y0 > y1) return;
    const auto widen = [](double& a, double& b) {
        const double pad = std::max(0.25, 0.12 * (b - a));
        a = std::floor((a - pad) * 2.0) / 2.0;
        b = std::ceil((b + pad) * 2.0) / 2.0;
    };
    widen(x0, x1);
    widen(y0, y1);
    ImGui::TextDisabled("compression vs cost, %zu setting(s) tried", t.size());
    const float w = ImGui::GetContentRegionAvail().x, hgt = 84.0f * fontScale;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("tradeoff", ImVec2(w, hgt));
    const bool hovered = ImGui::IsItemHovered();
    if (hovered) ImGui::SetTooltip("x: ms of solver per simulated second, y: average compression (log-log)");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float left = p0.x + 44.0f * fontScale, right = p0.x + w - 6.0f, top = p0.y + 4.0f, bottom = p0.y + hgt - 16.0f * fontScale;
    const auto X = [&](double v) { return left + static_cast<float>((std::log10(v) - x0) / (x1 - x0)) * (right - left); };
    const auto Y = [&](double v) { return bottom - static_cast<float>((std::log10(v) - y0) / (y1 - y0)) * (bottom - top); };
    dl->AddRectFilled(ImVec2(left, top), ImVec2(right, bottom), IM_COL32(20, 24, 32, 255));
    const ImU32 grid = IM_COL32(70, 78, 92, 255), text = IM_COL32(150, 160, 175, 255);
    char b[32];
    for (double d = std::ceil(x0); d <= x1; d += 1.0) {
        const float x = X(std::pow(10.0, d));
        dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), grid);
        std::snprintf(b, sizeof b, d >= 3 ? "%.0f s" : "%.0f ms", d >= 3 ? std::pow(10.0, d - 3) : std::pow(10.0, d));
        const float tw = ImGui::CalcTextSize(b).x;
        dl->AddText(ImVec2(std::min(x - 0.5f * tw, right - tw), bottom + 1.0f), text, b);
    }
    for (double d = std::ceil(y0); d <= y1; d += 1.0) {
        const float y = Y(std::pow(10.0, d));
        dl->AddLine(ImVec2(left, y), ImVec2(right, y), grid);
        std::snprintf(b, sizeof b, "%g %%", std::pow(10.0, d));
        dl->AddText(ImVec2(p0.x, y - 7.0f * fontScale), text, b);
    }
    dl->AddRect(ImVec2(left, top), ImVec2(right, bottom), grid);
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    int nearest = -1;
    float best = 1e30f;
    for (std::size_t i = 0; i < t.size(); ++i) {
        const TriedSetting& s = t[i];
        if (s.frames == 0 || !(s.cost() > 0.0) || !(s.error() > 0.0)) continue;
        const ImVec2 c(X(s.cost()), Y(s.error()));
        const bool cur = static_cast<int>(i) == h.current();
        dl->AddCircleFilled(c, (cur ? 5.0f : 3.5f) * fontScale, cur ? IM_COL32(255, 200, 60, 255) : IM_COL32(90, 160, 230, 220));
        if (cur) dl->AddCircle(c, 7.5f * fontScale, IM_COL32(255, 200, 60, 160));
        const float d2 = (c.x - mouse.x) * (c.x - mouse.x) + (c.y - mouse.y) * (c.y - mouse.y);
        if (d2 < best) {
            best = d2;
            nearest = static_cast<int>(i);
        }
    }
    if (hovered && nearest >= 0 && best < 400.0f * fontScale * fontScale) {
        const TriedSetting& s = t[static_cast<std::size_t>(nearest)];
        ImGui::SetTooltip("%s\ncompression %.3g %% avg, %.4g ms of solver per simulated s (%d frames)", s.label().c_str(), s.error(), s.cost(), s.frames);
    }
}

void plotLine(const char* label, const std::vector<float>& v, const char* unit) {
    if (v.empty()) return;
    const float hi = *std::max_element(v.begin(), v.end());
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "%.3g %s (max %.3g)", v.back(), unit, hi);
    ImGui::PlotLines(label, v.data(), static_cast<int>(v.size()), 0, overlay, 0.0f, std::max(hi * 1.1f, 1e-6f),
                     ImVec2(ImGui::GetContentRegionAvail().x * 0.72f, 42.0f * ImGui::GetFontSize() / 15.0f));
}

}  // namespace sph::app
