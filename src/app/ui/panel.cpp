#include "app/ui/panel.hpp"

#include "app/ui/inspector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <imgui.h>

#include "sim/step_limits.hpp"

namespace sph::app {

namespace {

constexpr float kMinDt_s = 1e-5f;
constexpr float kPanelWidth = 370.0f;  // at a 15 px font
constexpr float kMaxDt_s = 0.01f;

const char* const kKernelLabels[] = {"cubic spline", "Mueller (poly6/spiky/visc.)", "Gaussian"};
const char* const kEosLabels[] = {"Tait  p = B((rho/rho0)^g - 1)", "ideal gas  p = B/rho0 (rho - rho0)"};
const char* const kBoundaryLabels[] = {"clamp (lecture)", "wall particles (Akinci 2012)"};
const char* const kMethodLabels[] = {"WCSPH (the lecture's EOS)", "DFSPH (divergence-free)", "PBF (position-based)"};

void sectionHeader(const char* text) {
    ImGui::Spacing();
    ImGui::TextColored(ImVec4(0.55f, 0.78f, 1.0f, 1.0f), "%s", text);
    ImGui::Separator();
}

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

bool has(const std::vector<Effect>& effects, Effect e) {
    return std::find(effects.begin(), effects.end(), e) != effects.end();
}

}  // namespace

void PanelHistory::push(const Snapshot& s, const std::string& scene, double frameSeconds) {
    const auto add = [](std::vector<float>& v, float x) {
        if (v.size() == kLength) v.erase(v.begin());
        v.push_back(x);
    };
    if (s.steps == 0) return;  // a republished frame (paused, edited) adds no point in time
    add(compression_, static_cast<float>(s.stats.compressionAvgPct.value_or(0.0)));
    add(msPerStep_, static_cast<float>(s.msPerStep));
    msPerSimS_ = frameSeconds > 0.0 ? s.msPerStep * s.steps / frameSeconds : 0.0;
    // The setting this frame ran with: a known one gets the frame, a new one is appended (the oldest
    // dropped beyond kMaxTried).
    int k = -1;
    for (std::size_t i = 0; i < tried_.size(); ++i)
        if (tried_[i].scene == scene && tried_[i].params == s.params) k = static_cast<int>(i);
    if (k < 0) {
        if (tried_.size() == kMaxTried) tried_.erase(tried_.begin());
        tried_.push_back({scene, s.params});
        k = static_cast<int>(tried_.size()) - 1;
    }
    if (k != current_) haveEnergy0_ = false;
    current_ = k;
    TriedSetting& t = tried_[static_cast<std::size_t>(k)];
    t.errorSum += s.stats.compressionAvgPct.value_or(0.0);
    t.costSum += msPerSimS_;
    ++t.frames;
    energy_ = s.stats.totalEnergyJ();
    time_ = s.time_s;
    if (!haveEnergy0_) {
        energy0_ = energy_;
        time0_ = time_;
        haveEnergy0_ = true;
    }
}

void PanelHistory::clear() {
    compression_.clear();
    msPerStep_.clear();
    haveEnergy0_ = false;
}

std::optional<double> PanelHistory::energyDriftPctPerS() const {
    if (!haveEnergy0_ || time_ - time0_ < 1e-6 || !(energy0_ > 0.0)) return std::nullopt;
    return 100.0 * (energy_ - energy0_) / energy0_ / (time_ - time0_);
}

std::string TriedSetting::label() const {
    char b[320], m[96] = "";
    if (params.method == PressureMethod::Dfsph)
        std::snprintf(m, sizeof m, "dfsph (tolerance %.3g %%), ", params.dfsph.tolerancePct);
    else if (params.method == PressureMethod::Pbf)
        std::snprintf(m, sizeof m, "pbf (%d iterations), ", params.pbf.iterations);
    std::snprintf(b, sizeof b, "%s: %sh %.3g mm, B %.3g Pa, mu %.3g Pa s, dt %s %.3g ms, %s, %s walls, spacing %.3g mm", scene.c_str(), m,
                  1e3 * params.h, params.B, params.mu, params.adaptiveDt ? "<=" : "=", 1e3 * params.dt,
                  std::string(kernelName(params.kernel)).c_str(), std::string(boundaryName(params.boundary)).c_str(), 1e3 * params.spacing);
    return b;
}

std::string liveDemoAdvice(const PanelHistory& h, const std::string& scene) {
    // the cheapest-measured setting of each method on this scene
    const TriedSetting* best[3] = {nullptr, nullptr, nullptr};
    for (const TriedSetting& t : h.tried()) {
        if (t.scene != scene || t.frames < 3 || !(t.cost() > 0.0)) continue;
        const TriedSetting*& b = best[static_cast<int>(t.params.method)];
        if (!b || t.cost() < b->cost()) b = &t;
    }
    const TriedSetting* w = best[static_cast<int>(PressureMethod::Wcsph)];
    const TriedSetting* d = best[static_cast<int>(PressureMethod::Dfsph)];
    if (!w || !d) return "";
    const bool dfsph = d->cost() < w->cost();
    const TriedSetting* a = dfsph ? d : w;
    const TriedSetting* o = dfsph ? w : d;
    char b[256];
    std::snprintf(b, sizeof b, "for a live demo pick %s: %.3g\u00d7 less time per simulated second than %s here, compression %.2g %% vs %.2g %%",
                  dfsph ? "DFSPH" : "WCSPH", o->cost() / a->cost(), dfsph ? "WCSPH" : "DFSPH", a->error(), o->error());
    return b;
}

SettingCost costOfSetting(const SolverParams& p, const std::vector<Effect>& effects, double frameSeconds) {
    const DtLimits l = dtLimits(p, effects, p.adaptiveDt ? p.cfl : kCflNumber);
    SettingCost c;
    c.dt = p.adaptiveDt ? std::min(p.dt, l.tightest()) : p.dt;
    c.stepsPerFrame = static_cast<int>(std::ceil(frameSeconds / c.dt - 1e-9));
    char b[160];
    const DtLimits::Bound* binding = l.bindingEffect();
    if (p.adaptiveDt && !binding && l.cfl < p.dt)
        std::snprintf(b, sizeof b, "B = %.3g Pa needs dt <= %.3g ms: %d steps per frame", p.B, 1e3 * c.dt, c.stepsPerFrame);
    else if (p.adaptiveDt && binding && binding->dt < p.dt) {
        // the effect's price is named by its parameter: "mu = 100 Pa s needs dt <= ..."
        const ParamSpec& s = effectInfo(binding->effect).params.at(static_cast<std::size_t>(binding->spec->pricedBy));
        std::snprintf(b, sizeof b, "%s = %.3g %s needs dt <= %.3g ms: %d steps per frame", std::string(s.label()).c_str(), paramValue(p, s),
                      std::string(s.unit).c_str(), 1e3 * c.dt, c.stepsPerFrame);
    } else
        std::snprintf(b, sizeof b, "dt = %.3g ms: %d steps per frame", 1e3 * c.dt, c.stepsPerFrame);
    c.text = b;
    return c;
}

namespace {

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

}  // namespace

float panelRightEstimate(float fontScale) { return 8.0f + kPanelWidth * fontScale; }

std::string keepDtStable(SolverParams& p, const std::vector<Effect>& effects) {
    const DtLimits l = dtLimits(p, effects);
    const float limit = std::max(kMinDt_s, std::min({l.tightest(), kMaxDt_s}));
    if (p.dt <= limit * 1.0001f) return "";
    p.dt = limit;
    const DtLimits::Bound* binding = l.bindingEffect();
    char b[160];
    std::snprintf(b, sizeof b, "dt lowered to %.3g ms: %s", 1e3 * limit,
                  binding ? std::string(binding->spec->why).c_str() : "the sound speed needs c dt / h <= 0.4");
    return b;
}

std::string keepSupportValid(SolverParams& p, float spacing) {
    const float perH = kernelSupport(p.kernel, 1.0f);  // support / h of the kernel family
    const float lo = kMinSupportSpacings * spacing / perH, hi = kMaxSupportSpacings * spacing / perH;
    if (p.h >= lo * 0.9999f && p.h <= hi * 1.0001f) return "";
    const float h = std::clamp(p.h, lo, hi);
    char b[200];
    std::snprintf(b, sizeof b, "h %s to %.3g mm: the %s kernel's support must be %.1f .. %.0f spacings", h > p.h ? "raised" : "lowered",
                  1e3 * h, std::string(kernelName(p.kernel)).c_str(), kMinSupportSpacings, kMaxSupportSpacings);
    p.h = h;
    return b;
}

void setupImGuiStyle(float scale) {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is the program's, not a file in the working folder
    const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    if (std::filesystem::exists(font)) io.Fonts->AddFontFromFileTTF(font, 15.0f * scale);
    ImGui::StyleColorsDark();
    ImGuiStyle& st = ImGui::GetStyle();
    st.WindowRounding = 6.0f;
    st.FrameRounding = 3.0f;
    st.GrabRounding = 3.0f;
    st.WindowBorderSize = 0.0f;
    st.Colors[ImGuiCol_WindowBg].w = 0.88f;
    st.ScaleAllSizes(scale);
}

void drawPanel(const PanelInput& in, SolverParams& params, std::vector<Effect>& effects, ViewSettings& view,
               PanelActions& out) {
    const Snapshot& s = *in.snapshot;
    const ImGuiIO& io = ImGui::GetIO();
    const float scale = ImGui::GetFontSize() / 15.0f;
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth * scale, std::min(io.DisplaySize.y - 16, 640.0f * scale)), ImGuiCond_FirstUseEver);
    ImGui::Begin("sphdemo");

    // Scene and transport.
    const auto it = std::find(in.scenes.begin(), in.scenes.end(), in.sceneName);
    int sceneIndex = it == in.scenes.end() ? -1 : static_cast<int>(it - in.scenes.begin());
    ImGui::SetNextItemWidth(-90);
    if (ImGui::BeginCombo("scene", in.sceneName.c_str())) {
        for (int i = 0; i < static_cast<int>(in.scenes.size()); ++i) {
            if (ImGui::Selectable(in.scenes[i].c_str(), i == sceneIndex)) out.scene = in.scenes[i];
        }
        ImGui::EndCombo();
    }
    const auto button = [](const char* label, const char* tip) {
        const bool pressed = ImGui::Button(label);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tip);
        ImGui::SameLine();
        return pressed;
    };
    if (button(in.paused ? "Run" : "Pause", "space")) out.togglePause = true;
    if (button("Step", "S: one frame, then paused")) out.step = true;
    if (button("Reset", "R: the scene's particles again, keeping the parameters")) out.reset = true;
    if (button("Shot", "P: screenshot into out/<scene>/")) out.screenshot = true;
    if (button(in.recording.empty() ? "Record" : "Stop", "V: one PNG per simulated frame into out/<scene>/<time>/")) {
        out.toggleRecording = true;
    }
    ImGui::NewLine();
    ImGui::Text("t = %.3f s   frame %d   %d steps/frame", s.time_s, s.frame, s.steps);
    ImGui::Text("%.0f fps   %.2f\u00d7 real time%s", in.fps, in.realTimeRatio, in.paused ? "  (paused)" : "");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("simulated seconds per wall second: 1\u00d7 plays at the true speed");
    if (!in.recording.empty()) ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "REC %s", in.recording.c_str());
    if (!in.message.empty()) ImGui::TextWrapped("%s", in.message.c_str());
    if (!in.description.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
        ImGui::TextWrapped("%s", in.description.c_str());
        ImGui::PopStyleColor();
    }
    if (!in.notes.empty() && ImGui::CollapsingHeader("Try this", ImGuiTreeNodeFlags_DefaultOpen)) {
        for (const std::string& n : in.notes) {
            ImGui::Bullet();
            ImGui::TextWrapped("%s", n.c_str());
        }
    }
    if (s.inspection && ImGui::CollapsingHeader("Inspector", ImGuiTreeNodeFlags_DefaultOpen)) drawInspectorSection(s, view, out, in.paused);
    if (s.inspection) ImGui::SetNextItemOpen(true, ImGuiCond_Once);  // opens with the first pinned particle
    if (ImGui::CollapsingHeader("Kernel")) drawKernelSection(s);

    // The design's four, with units and the ranges stability allows.
    sectionHeader("Solver (live)");
    const float spacing = in.sceneSpacing_m;
    SolverParams p = params;
    int method = static_cast<int>(p.method);
    if (ImGui::Combo("method", &method, kMethodLabels, 3)) p.method = static_cast<PressureMethod>(method);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The pressure solver: how incompressibility is bought. Switches live, keeping the particles.");
    float hMm = p.h * 1e3f;
    char fmt[64];
    std::snprintf(fmt, sizeof fmt, "%%.2f mm (%.2f spacings)", p.h / spacing);
    // from one spacing, or from the least the kernel's support allows (Mueller's: 1.2 spacings)
    const float hLo = std::max(spacing, kMinSupportSpacings * spacing / kernelSupport(p.kernel, 1.0f));
    if (ImGui::SliderFloat("h", &hMm, 1e3f * hLo, 2.5e3f * spacing, fmt)) p.h = hMm * 1e-3f;
    float mu = p.mu;
    if (ImGui::SliderFloat("mu", &mu, 0.0f, 1000.0f, "%.4g Pa s", ImGuiSliderFlags_Logarithmic)) p.mu = mu;
    float rho0 = p.rho0;
    if (ImGui::SliderFloat("rho0", &rho0, 500.0f, 2000.0f, "%.0f kg/m^3")) p.rho0 = rho0;
    int kernel = static_cast<int>(p.kernel);
    if (ImGui::Combo("kernel", &kernel, kKernelLabels, 3)) p.kernel = static_cast<KernelKind>(kernel);
    int boundary = static_cast<int>(p.boundary);
    if (ImGui::Combo("walls", &boundary, kBoundaryLabels, 2)) p.boundary = static_cast<BoundaryMethod>(boundary);
    if (p.method == PressureMethod::Wcsph) {
        float B = p.B;
        if (ImGui::SliderFloat("B", &B, 1.0f, 1e7f, "%.4g Pa", ImGuiSliderFlags_Logarithmic)) p.B = B;
        const DtLimits lim = dtLimits(p, effects);
        // With the adaptive step, dt is only the largest step allowed; a fixed dt must respect the limits itself.
        const float dtMax = p.adaptiveDt ? kMaxDt_s : std::max(kMinDt_s, std::min({lim.tightest(), kMaxDt_s}));
        float dtMs = p.dt * 1e3f;
        if (ImGui::SliderFloat("dt", &dtMs, 1e3f * kMinDt_s, 1e3f * dtMax, "%.4g ms", ImGuiSliderFlags_Logarithmic)) {
            p.dt = std::clamp(dtMs * 1e-3f, kMinDt_s, dtMax);
        }
        float gamma = p.gamma;
        if (ImGui::SliderFloat("gamma", &gamma, 1.0f, 7.0f, "%.2f")) p.gamma = gamma;
        int eos = static_cast<int>(p.eos);
        if (ImGui::Combo("EOS", &eos, kEosLabels, 2)) p.eos = static_cast<Eos>(eos);
        bool adaptive = p.adaptiveDt;
        if (ImGui::Checkbox("adaptive dt", &adaptive)) p.adaptiveDt = adaptive;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("dt = min(dt, %.2f h/(c+v), h^2/(8 nu), 0.25 sqrt(h/|a|)) each step", p.cfl);
        if (!p.adaptiveDt) {
            const std::string notice = keepDtStable(p, effects);  // a fixed dt must respect the limits itself
            if (!notice.empty()) out.notice = notice;
        }
    } else if (p.method == PressureMethod::Dfsph) {
        DfsphParams& d = p.dfsph;
        ImGui::SliderFloat("tolerance", &d.tolerancePct, 1e-3f, 5.0f, "%.3g %% avg compression", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The density solve iterates until the predicted average compression is below this");
        ImGui::SliderFloat("div. tolerance", &d.divergenceTolerancePct, 1e-3f, 5.0f, "%.3g %% per step", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The divergence-free solve iterates until dt Drho/Dt / rho0 averages below this");
        ImGui::SliderInt("max iterations", &d.maxIterations, 2, 1000, "%d", ImGuiSliderFlags_Logarithmic);
        ImGui::Checkbox("warm start", &d.warmStart);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Start each solve from half the last step's pressure: fewer iterations");
        ImGui::SliderFloat("CFL", &d.cfl, 0.05f, 1.0f, "%.2f spacings per step");
        float maxDtMs = d.maxDt * 1e3f;
        if (ImGui::SliderFloat("max dt", &maxDtMs, 0.1f, 20.0f, "%.3g ms", ImGuiSliderFlags_Logarithmic)) d.maxDt = maxDtMs * 1e-3f;
    } else {
        PbfParams& b = p.pbf;
        ImGui::SliderInt("iterations", &b.iterations, 1, 100, "%d", ImGuiSliderFlags_Logarithmic);
        ImGui::SliderFloat("relaxation eps", &b.epsilon, 1e-4f, 1.0f, "%.3g", ImGuiSliderFlags_Logarithmic);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("epsilon: a fraction of the constraint gradient's norm at rest; larger is softer");
        ImGui::SliderFloat("s_corr k", &b.scorrK, 0.0f, 0.5f, "%.3f");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Tensile correction -k (W/W(dq))^n: 0.1 pushes a pair at dq apart like a 10 %% compression");
        int n = static_cast<int>(b.scorrN);
        if (ImGui::SliderInt("s_corr n", &n, 1, 8)) b.scorrN = static_cast<float>(n);
        ImGui::SliderFloat("s_corr dq", &b.scorrDq, 0.05f, 0.5f, "%.2f of the support");
        ImGui::SliderFloat("XSPH c", &b.xsph, 0.0f, 0.5f, "%.3f");
        ImGui::SliderFloat("CFL", &b.cfl, 0.05f, 4.0f, "%.2f spacings per step");
        float maxDtMs = b.maxDt * 1e3f;
        if (ImGui::SliderFloat("max dt", &maxDtMs, 0.1f, 50.0f, "%.3g ms", ImGuiSliderFlags_Logarithmic)) b.maxDt = maxDtMs * 1e-3f;
    }
    if (const std::string notice = keepSupportValid(p, spacing); !notice.empty()) out.notice = notice;
    if (!(p == params)) {
        params = p;
        out.paramsChanged = true;
    }
    const float c = soundSpeed(params);
    if (params.incompressible()) {
        // The CFL step and the iterations are the price: both are measured, not predicted.
        if (s.steps > 0) {
            const double n = std::max(1, s.steps);
            ImGui::TextDisabled("last frame: %d steps, dt >= %.3g ms (%s)", s.steps, 1e3 * s.report.dtMin,
                                std::string(s.report.limit).c_str());
            ImGui::TextDisabled("%.1f %s iterations per step", s.solve.iterations / n,
                                params.method == PressureMethod::Dfsph ? "density-solve" : "constraint");
            if (params.method == PressureMethod::Dfsph)
                ImGui::TextDisabled("divergence solve %.1f iterations/step, error %.3g %%", s.solve.divergenceIterations / n, s.solve.divergenceErrPct);
            if (s.solve.cappedSteps > 0)
                ImGui::TextColored(ImVec4(1.0f, 0.7f, 0.3f, 1.0f), "%d step(s) stopped at the iteration cap", s.solve.cappedSteps);
        }
        ImGui::TextDisabled("= %.1f ms of solver per frame (%.2f ms/step)", std::max(1, s.steps) * s.msPerStep, s.msPerStep);
    } else if (params.adaptiveDt) {
        // What the setting costs: the step the limits allow and the steps a frame needs for it.
        const SettingCost cost = costOfSetting(params, effects, in.frameSeconds);
        const int perFrame = cost.stepsPerFrame;
        // More than a frame's worth of solver time on any machine: say it loudly.
        ImGui::PushStyleColor(ImGuiCol_Text, perFrame > 100 ? ImVec4(1.0f, 0.7f, 0.3f, 1.0f) : ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
        ImGui::TextWrapped("%s", cost.text.c_str());
        ImGui::PopStyleColor();
        ImGui::TextDisabled("c = %.3g m/s", c);
        if (s.steps > 0) {
            ImGui::TextDisabled("last frame: %d steps, limit %s, CFL %.2f, %llu retries", s.steps,
                                std::string(s.report.limit).c_str(), s.report.cflNumber,
                                static_cast<unsigned long long>(s.retries));
        }
        ImGui::TextDisabled("= %.1f ms of solver per frame (%.2f ms/step)", std::max(perFrame, s.steps) * s.msPerStep, s.msPerStep);
    } else {
        const int stepsPerFrame = static_cast<int>(std::ceil(in.frameSeconds / params.dt - 1e-9));
        ImGui::TextDisabled("c = %.3g m/s, c dt/h = %.2f: %d steps/frame", c, c * params.dt / params.h, stepsPerFrame);
        ImGui::TextDisabled("= %.1f ms of solver per frame (%.2f ms/step)", stepsPerFrame * s.msPerStep, s.msPerStep);
    }
    // What the setting costs and what it buys, live.
    if (in.history && s.steps > 0) {
        const double ms = in.history->msPerSimSecond();
        ImGui::Text("costs %.3g %s per simulated s, %d steps/frame", ms >= 1000.0 ? ms / 1000.0 : ms, ms >= 1000.0 ? "s" : "ms", s.steps);
        if (s.stats.compressionAvgPct) {
            ImGui::Text("buys compression %.3g %% avg, %.3g %% max", *s.stats.compressionAvgPct, *s.stats.compressionMaxPct);
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("100 max(rho/rho0 - 1, 0) over the fluid: how far it is squeezed (the free surface, whose\n"
                                  "kernel reads low, does not count as it does in the density error, %.2f %% avg)",
                                  s.stats.densityErrAvgPct.value_or(0.0));
            if (const std::optional<double> drift = in.history->energyDriftPctPerS())
                ImGui::Text("     energy drift %+.2f %% per simulated s", *drift);
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("energy: KE + gravity PE + EOS energy, change since this setting started, per simulated second.\n"
                                  "Viscosity lowers it; a rise means the time step adds energy.");
        }
        const std::string advice = liveDemoAdvice(*in.history, in.sceneName);
        if (!advice.empty()) ImGui::TextColored(ImVec4(0.55f, 0.9f, 0.55f, 1.0f), "%s", advice.c_str());
        else if (in.sceneName == "lecture")
            ImGui::TextWrapped("For a live demo: run WCSPH, then switch the method to DFSPH; the panel then says which to pick.");
    }

    if (in.play && ImGui::CollapsingHeader("Play", ImGuiTreeNodeFlags_DefaultOpen)) {
        PlaySettings& play = *in.play;
        ImGui::TextDisabled("Ctrl+left drag pushes, Ctrl+right drag pulls;");
        ImGui::TextDisabled("Shift+left drag moves an obstacle; arrows tilt, G levels, X shakes");
        ImGui::SetNextItemWidth(-170);
        ImGui::SliderFloat("mouse reach (m)", &play.pointerRadius_m, 0.03f, 0.5f, "%.2f");
        ImGui::SetNextItemWidth(-170);
        ImGui::SliderFloat("mouse strength (m/s^2)", &play.pointerStrength, 5.0f, 300.0f, "%.0f", ImGuiSliderFlags_Logarithmic);
        bool tilted = false;
        ImGui::SetNextItemWidth(-170);
        tilted |= ImGui::SliderFloat("tilt about x (deg)", &play.tiltX_deg, -kMaxTiltDeg, kMaxTiltDeg, "%.0f");
        ImGui::SetNextItemWidth(-170);
        tilted |= ImGui::SliderFloat("tilt about y (deg)", &play.tiltY_deg, -kMaxTiltDeg, kMaxTiltDeg, "%.0f");
        if (tilted && applyTilt(play, params)) out.paramsChanged = true;
        if (ImGui::Button("Shake")) out.shake = true;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("X: one 4 cm, 2 Hz shake of the tank along x");
        ImGui::SameLine();
        if (ImGui::Button("Level")) {
            play.tiltX_deg = play.tiltY_deg = 0.0f;
            if (applyTilt(play, params)) out.paramsChanged = true;
        }
        if (s.maxParticles > 0 && (s.emitted > 0 || s.drained > 0 || s.budgetStops > 0))
            ImGui::Text("%zu / %zu particles: %llu poured in, %llu drained%s", s.positions.size(), s.maxParticles,
                        static_cast<unsigned long long>(s.emitted), static_cast<unsigned long long>(s.drained),
                        s.budgetStops > 0 ? "  (at the budget)" : "");
        for (std::size_t k = 0; k < s.solids.size() && k < s.solidNames.size(); ++k) {
            if (!s.solids[k].body) continue;
            ImGui::Text("%s at z = %.3f m", s.solidNames[k].c_str(), s.solids[k].position.z);
        }
    }

    ImGui::Text("effects");
    for (Effect e : listableEffects()) {
        ImGui::SameLine();
        bool on = has(effects, e);
        if (ImGui::Checkbox(std::string(effectName(e)).c_str(), &on)) {
            std::vector<Effect> next;
            for (Effect k : listableEffects()) {
                if (k == e ? on : has(effects, k)) next.push_back(k);
            }
            effects = next;
            out.effectsChanged = true;
        }
    }
    float spacingMm = spacing * 1e3f;
    std::snprintf(fmt, sizeof fmt, "%%.1f mm (%zu particles)", s.positions.size());
    ImGui::SliderFloat("spacing", &spacingMm, 0.5e3f * spacing, 2e3f * spacing, fmt);
    if (ImGui::IsItemDeactivatedAfterEdit() && std::abs(spacingMm * 1e-3f - spacing) > 1e-6f) out.spacing_m = spacingMm * 1e-3f;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("A new particle set: resets the scene (h keeps its ratio to the spacing)");

    sectionHeader("View");
    int mode = static_cast<int>(view.mode);
    const char* const modes[] = {"points", "surface (marching cubes)", "points + surface"};
    if (ImGui::Combo("draw", &mode, modes, 3)) view.mode = static_cast<RenderMode>(mode);
    view.surface.enabled = showsSurface(view.mode);
    if (view.surface.enabled) {
        // The lecture's two grid steps, h and h/2, and anything between h/8 and 2h.
        const float h = params.h;
        float stepMm = 1e3f * (view.surface.step_m > 0.0f ? view.surface.step_m : 0.5f * h);
        if (ImGui::Button("h")) stepMm = 1e3f * h;
        ImGui::SameLine();
        if (ImGui::Button("h/2")) stepMm = 0.5e3f * h;
        ImGui::SameLine();
        ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("grid step").x - 8);
        ImGui::SliderFloat("grid step", &stepMm, 0.125e3f * h, 2e3f * h, "%.2f mm", ImGuiSliderFlags_Logarithmic);
        view.surface.step_m = 1e-3f * stepMm;
        ImGui::SliderFloat("iso", &view.surface.iso, 0.1f, 0.9f, "%.2f of the colour field");
        float smoothing = (view.surface.smoothing_m > 0.0f ? view.surface.smoothing_m : spacing) / spacing;
        ImGui::SliderFloat("smoothing", &smoothing, 0.6f, 2.0f, "%.2f spacings");
        view.surface.smoothing_m = smoothing * spacing;
    }
    int q = static_cast<int>(view.quantity);
    const char* const quantities[] = {"water", "speed", "density", "pressure"};
    if (ImGui::Combo("colour", &q, quantities, 4)) view.quantity = static_cast<ColorQuantity>(q);
    legend(s);
    ImGui::SliderFloat("size", &view.radiusSpacings, 0.2f, 1.0f, "%.2f spacings (radius)");
    int half = view.positions == render::PositionFormat::Half16 ? 1 : 0;
    ImGui::Text("positions");
    ImGui::SameLine();
    ImGui::RadioButton("float32", &half, 0);
    ImGui::SameLine();
    ImGui::RadioButton("half16", &half, 1);
    view.positions = half ? render::PositionFormat::Half16 : render::PositionFormat::Float32;

    ImGui::TextDisabled("drag: orbit  right/middle: pan  wheel: zoom");
    ImGui::TextDisabled("Tab: panel  Esc: quit");
    out.panelRight_px = ImGui::GetWindowPos().x + ImGui::GetWindowWidth();
    ImGui::End();

    // Measurements of the frame on screen, bottom right (over the floor, not the splash).
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8, io.DisplaySize.y - 8), ImGuiCond_Always, ImVec2(1.0f, 1.0f));
    ImGui::Begin("frame", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    if (s.stats.neighborsAvg) {
        ImGui::Text("%zu particles, %.1f neighbours avg", s.stats.particles, *s.stats.neighborsAvg);
    } else {
        ImGui::Text("%zu particles", s.stats.particles);
    }
    if (s.stats.compressionAvgPct) {
        ImGui::Text("compression %.3f %% avg, %.3f %% max", *s.stats.compressionAvgPct, *s.stats.compressionMaxPct);
        ImGui::TextDisabled("density error %.3f %% avg, %.3f %% max", *s.stats.densityErrAvgPct, *s.stats.densityErrMaxPct);
    }
    ImGui::Text("max speed %.3f m/s   KE %.4g J", s.stats.maxSpeedMps, s.stats.kineticEnergyJ);
    if (s.hasSurface) {
        ImGui::Text("surface %zu triangles (step %.1f mm)", s.mesh.triangleCount(), 1e3 * s.surfaceStep_m);
        ImGui::TextDisabled("field %.2f ms  mesh %.2f ms  upload %.2f ms", s.surfaceTimings.fieldMs, s.surfaceTimings.meshMs,
                            in.surfaceUploadMs);
    }
    // ms per step of each stage that runs (two per row), then the whole step.
    if (ImGui::BeginTable("stages", 4, ImGuiTableFlags_SizingStretchProp)) {
        for (Stage st : s.stages) {
            ImGui::TableNextColumn();
            ImGui::TextDisabled("%s", std::string(stageName(st)).c_str());
            ImGui::TableNextColumn();
            ImGui::Text("%.3f ms", stageIndex(st) < s.stageMsPerStep.size() ? s.stageMsPerStep[stageIndex(st)] : 0.0);
        }
        ImGui::TableNextColumn();
        ImGui::TextUnformatted("step");
        ImGui::TableNextColumn();
        ImGui::Text("%.3f ms", s.msPerStep);
        ImGui::EndTable();
    }
    const auto plot = [](const char* label, const std::vector<float>& v, const char* unit) {
        if (v.empty()) return;
        const float hi = *std::max_element(v.begin(), v.end());
        char overlay[64];
        std::snprintf(overlay, sizeof overlay, "%.3g %s (max %.3g)", v.back(), unit, hi);
        ImGui::PlotLines(label, v.data(), static_cast<int>(v.size()), 0, overlay, 0.0f, std::max(hi * 1.1f, 1e-6f),
                         ImVec2(ImGui::GetContentRegionAvail().x * 0.72f, 42.0f * ImGui::GetFontSize() / 15.0f));
    };
    plot("compression", in.history->compressionPct(), "%");
    plot("ms/step", in.history->msPerStep(), "ms");
    drawTradeoffPlot(*in.history, ImGui::GetFontSize() / 15.0f);
    ImGui::End();
}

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
    const KernelPlot k = kernelPlot(s.params.kernel, s.params.h, 96, s.inspection ? &*s.inspection : nullptr);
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

bool applyTilt(const PlaySettings& play, SolverParams& p) {
    const glm::vec3 g = tiltedGravity(play.gravity, play.tiltX_deg, play.tiltY_deg);
    if (g == p.gravity) return false;
    p.gravity = g;
    return true;
}

}  // namespace sph::app
