// The control panel: one function per section, in the order the panel shows them (as imgui_demo.cpp).
// The rules it keeps (dt's stability limit, h's support, the price of a setting, the tilt) are
// panel_rules.cpp's; the effects' sliders come from the registry (effects/effect.hpp, ParamSpec).
#include "app/ui/panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "app/ui/panel_plots.hpp"
#include "app/ui/style.hpp"
#include "sim/step_limits.hpp"

namespace sph::app {

namespace {

constexpr float kPanelWidth = 370.0f;  // at a 15 px font
constexpr float kMinDt_s = 1e-5f;
constexpr float kMaxDt_s = 0.01f;

const char* const kKernelLabels[] = {"cubic spline", "Mueller (poly6/spiky/visc.)", "Gaussian"};
const char* const kEosLabels[] = {"Tait  p = B((rho/rho0)^g - 1)", "ideal gas  p = B/rho0 (rho - rho0)"};
const char* const kBoundaryLabels[] = {"clamp (lecture)", "wall particles (Akinci 2012)"};
const char* const kMethodLabels[] = {"WCSPH (the lecture's EOS)", "DFSPH (divergence-free)", "PBF (position-based)"};

bool has(const std::vector<Effect>& effects, Effect e) { return contains(effects, e); }

/// The scene picker, the transport buttons, time and speed, messages, the scene's text and notes.
void drawSceneSection(const PanelInput& in, PanelActions& out) {
    const Snapshot& s = *in.snapshot;
    const auto it = std::find(in.scenes.begin(), in.scenes.end(), in.sceneName);
    const int sceneIndex = it == in.scenes.end() ? -1 : static_cast<int>(it - in.scenes.begin());
    ImGui::SetNextItemWidth(-90);
    if (ImGui::BeginCombo("scene", in.sceneName.c_str())) {
        for (int i = 0; i < static_cast<int>(in.scenes.size()); ++i)
            if (ImGui::Selectable(in.scenes[i].c_str(), i == sceneIndex)) out.scene = in.scenes[i];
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
    if (button(in.recording.empty() ? "Record" : "Stop", "V: one PNG per simulated frame into out/<scene>/<time>/")) out.toggleRecording = true;
    ImGui::NewLine();
    ImGui::Text("t = %.3f s   frame %d   %d steps/frame", s.time_s, s.frame, s.steps);
    ImGui::Text("%.0f fps   %.2f\u00d7 real time%s", in.fps, in.realTimeRatio, in.paused ? "  (paused)" : "");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("simulated seconds per wall second: 1\u00d7 plays at the true speed");
    if (in.history && in.history->solverMsPerFrame() > 0.0) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
        ImGui::TextWrapped("%s", frameBudget(in.history->solverMsPerFrame(), in.frameSeconds, in.drawMs).c_str());
        ImGui::PopStyleColor();
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("The solver's wall time per simulated frame against the frame's real-time budget, and the drawing's per drawn\n"
                              "frame against 30 fps: the one over its budget is the one to make cheaper (sphdemo bench SCENE: how many\n"
                              "particles of this scene the machine plays at real time)");
    }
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
}

/// The inspector (while a particle is pinned) and the kernel view.
void drawTeachSections(const PanelInput& in, ViewSettings& view, PanelActions& out) {
    const Snapshot& s = *in.snapshot;
    if (s.inspection && ImGui::CollapsingHeader("Inspector", ImGuiTreeNodeFlags_DefaultOpen)) drawInspectorSection(s, view, out, in.paused);
    if (s.inspection) ImGui::SetNextItemOpen(true, ImGuiCond_Once);  // opens with the first pinned particle
    if (ImGui::CollapsingHeader("Kernel")) drawKernelSection(s);
}

/// One registered effect parameter's slider (or checkbox, or choice), from its ParamSpec.
bool drawParamSlider(const ParamSpec& spec, SolverParams& p) {
    if (!spec.panel.shown) return false;
    const std::string label(spec.label());
    float v = paramValue(p, spec);
    bool changed = false;
    switch (spec.kind) {
        case ParamKind::Number:
            changed = ImGui::SliderFloat(label.c_str(), &v, spec.panel.min, spec.panel.max, std::string(spec.panel.format).c_str(),
                                         spec.panel.logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
            break;
        case ParamKind::Integer: {
            int k = static_cast<int>(v);
            changed = ImGui::SliderInt(label.c_str(), &k, static_cast<int>(spec.panel.min), static_cast<int>(spec.panel.max), "%d",
                                       spec.panel.logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
            v = static_cast<float>(k);
            break;
        }
        case ParamKind::Boolean: {
            bool b = v != 0.0f;
            changed = ImGui::Checkbox(label.c_str(), &b);
            v = b ? 1.0f : 0.0f;
            break;
        }
        case ParamKind::Choice: {
            int k = static_cast<int>(v);
            std::vector<std::string> names(spec.choices.begin(), spec.choices.end());
            std::vector<const char*> items;
            for (const std::string& n : names) items.push_back(n.c_str());
            changed = ImGui::Combo(label.c_str(), &k, items.data(), static_cast<int>(items.size()));
            v = static_cast<float>(k);
            break;
        }
    }
    if (ImGui::IsItemHovered() && !spec.help.empty()) ImGui::SetTooltip("%s", std::string(spec.help).c_str());
    if (changed) setParamValue(p, spec, v);
    return changed;
}

/// The listed effects' parameters, as their registry entries declare them, in registry order.
void drawEffectParams(SolverParams& p, const std::vector<Effect>& effects) {
    for (std::size_t k = 0; k < effectCount(); ++k)
        if (has(effects, effectAt(k)))
            for (const ParamSpec& spec : effectInfo(effectAt(k)).params) drawParamSlider(spec, p);
}

void drawWcsphKnobs(SolverParams& p, const std::vector<Effect>& effects, PanelActions& out) {
    float B = p.B;
    if (ImGui::SliderFloat("B", &B, 1.0f, 1e7f, "%.4g Pa", ImGuiSliderFlags_Logarithmic)) p.B = B;
    const DtLimits lim = dtLimits(p, effects);
    // With the adaptive step, dt is only the largest step allowed; a fixed dt must respect the limits itself.
    const float dtMax = p.adaptiveDt ? kMaxDt_s : std::max(kMinDt_s, std::min({lim.tightest(), kMaxDt_s}));
    float dtMs = p.dt * 1e3f;
    if (ImGui::SliderFloat("dt", &dtMs, 1e3f * kMinDt_s, 1e3f * dtMax, "%.4g ms", ImGuiSliderFlags_Logarithmic))
        p.dt = std::clamp(dtMs * 1e-3f, kMinDt_s, dtMax);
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
}

void drawDfsphKnobs(DfsphParams& d) {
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
}

void drawPbfKnobs(PbfParams& b) {
    ImGui::SliderFloat("tolerance", &b.tolerancePct, 0.0f, 5.0f, b.tolerancePct > 0.0f ? "%.3g %% avg compression" : "off (fixed iterations)",
                       ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Iterate until the average compression is below this (iterations below is then the cap); 0: always the iterations");
    ImGui::SliderInt(b.tolerancePct > 0.0f ? "max iterations##pbf" : "iterations", &b.iterations, 1, 1000, "%d", ImGuiSliderFlags_Logarithmic);
    ImGui::Checkbox("warm start##pbf", &b.warmStart);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Start each projection from half the last step's multipliers: fewer iterations at rest");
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

/// The live solver knobs: the method, h, the effects' parameters, rho0, kernel, walls, then the method's own.
void drawSolverSection(const PanelInput& in, SolverParams& params, const std::vector<Effect>& effects, PanelActions& out) {
    sectionHeader("Solver (live)");
    const float spacing = in.sceneSpacing_m;
    SolverParams p = params;
    int method = static_cast<int>(p.method);
    if (ImGui::Combo("method", &method, kMethodLabels, 3)) p.method = static_cast<PressureMethod>(method);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The pressure solver: how incompressibility is bought. Switches live, keeping the particles.");
    float hMm = p.h * 1e3f;
    char fmt[64];
    std::snprintf(fmt, sizeof fmt, "%%.2f mm (%.2f spacings)", p.h / spacing);
    // from one spacing, or from the least the kernel's support allows (Mueller's: 1.2 spacings)
    const float hLo = std::max(spacing, kMinSupportSpacings * spacing / kernelSupport(p.kernel, 1.0f));
    if (ImGui::SliderFloat("h", &hMm, 1e3f * hLo, 2.5e3f * spacing, fmt)) p.h = hMm * 1e-3f;
    drawEffectParams(p, effects);
    float rho0 = p.rho0;
    if (ImGui::SliderFloat("rho0", &rho0, 500.0f, 2000.0f, "%.0f kg/m^3")) p.rho0 = rho0;
    int kernel = static_cast<int>(p.kernel);
    if (ImGui::Combo("kernel", &kernel, kKernelLabels, 3)) p.kernel = static_cast<KernelKind>(kernel);
    int boundary = static_cast<int>(p.boundary);
    if (ImGui::Combo("walls", &boundary, kBoundaryLabels, 2)) p.boundary = static_cast<BoundaryMethod>(boundary);
    if (p.method == PressureMethod::Wcsph) drawWcsphKnobs(p, effects, out);
    else if (p.method == PressureMethod::Dfsph) drawDfsphKnobs(p.dfsph);
    else drawPbfKnobs(p.pbf);
    // after the knobs, so that a B dragged below the floor never reaches the solver (a stiffer B may
    // then need a shorter fixed dt)
    if (const std::string notice = keepStiffnessAboveEffects(p, effects); !notice.empty()) {
        out.notice = notice;
        if (!p.adaptiveDt)
            if (const std::string dt = keepDtStable(p, effects); !dt.empty()) out.notice += "; " + dt;
    }
    if (const std::string notice = keepSupportValid(p, spacing); !notice.empty()) out.notice = notice;
    if (!(p == params)) {
        params = p;
        out.paramsChanged = true;
    }
}

/// What the setting costs per frame: measured for the iterative solvers, predicted from the limits for WCSPH.
void drawStepCost(const PanelInput& in, const SolverParams& params, const std::vector<Effect>& effects) {
    const Snapshot& s = *in.snapshot;
    const float c = soundSpeed(params);
    if (params.incompressible()) {
        // The CFL step and the iterations are the price: both are measured, not predicted.
        if (s.steps > 0) {
            const double n = std::max(1, s.steps);
            ImGui::TextDisabled("last frame: %d steps, dt >= %.3g ms (%s)", s.steps, 1e3 * s.report.dtMin, std::string(s.report.limit).c_str());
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
        if (s.steps > 0)
            ImGui::TextDisabled("last frame: %d steps, limit %s, CFL %.2f, %llu retries", s.steps, std::string(s.report.limit).c_str(),
                                s.report.cflNumber, static_cast<unsigned long long>(s.retries));
        ImGui::TextDisabled("= %.1f ms of solver per frame (%.2f ms/step)", std::max(perFrame, s.steps) * s.msPerStep, s.msPerStep);
    } else {
        const int stepsPerFrame = static_cast<int>(std::ceil(in.frameSeconds / params.dt - 1e-9));
        ImGui::TextDisabled("c = %.3g m/s, c dt/h = %.2f: %d steps/frame", c, c * params.dt / params.h, stepsPerFrame);
        ImGui::TextDisabled("= %.1f ms of solver per frame (%.2f ms/step)", stepsPerFrame * s.msPerStep, s.msPerStep);
    }
}

/// What the setting costs and what it buys, live, and which solver to pick for a demo.
void drawCostAndBuy(const PanelInput& in) {
    const Snapshot& s = *in.snapshot;
    if (!in.history || s.steps <= 0) return;
    const double ms = in.history->msPerSimSecond();
    ImGui::Text("costs %.3g %s per simulated s, %d steps/frame", ms >= 1000.0 ? ms / 1000.0 : ms, ms >= 1000.0 ? "s" : "ms", s.steps);
    if (s.stats.compressionAvgPct) {
        ImGui::Text("buys compression %.3g %% avg, %.3g %% max", *s.stats.compressionAvgPct, *s.stats.compressionMaxPct);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip(
                "100 max(rho/rho0 - 1, 0) over the fluid: how far it is squeezed (the free surface, whose\n"
                "kernel reads low, does not count as it does in the density error, %.2f %% avg)",
                s.stats.densityErrAvgPct.value_or(0.0));
        if (const std::optional<double> drift = in.history->energyDriftPctPerS()) ImGui::Text("     energy drift %+.2f %% per simulated s", *drift);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip(
                "energy: KE + gravity PE + EOS energy, change since this setting started, per simulated second.\n"
                "Viscosity lowers it; a rise means the time step adds energy.");
    }
    const std::string advice = liveDemoAdvice(*in.history, in.sceneName);
    if (!advice.empty()) ImGui::TextColored(ImVec4(0.55f, 0.9f, 0.55f, 1.0f), "%s", advice.c_str());
    else if (in.sceneName == "lecture")
        ImGui::TextWrapped("For a live demo: run WCSPH, then switch the method to DFSPH; the panel then says which to pick.");
}

/// The player's knobs: the mouse force, tilt, shake; what the sources and bodies are doing.
void drawPlaySection(const PanelInput& in, SolverParams& params, PanelActions& out) {
    const Snapshot& s = *in.snapshot;
    if (!in.play || !ImGui::CollapsingHeader("Play", ImGuiTreeNodeFlags_DefaultOpen)) return;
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
    for (std::size_t k = 0; k < s.solids.size() && k < s.solidNames.size(); ++k)
        if (s.solids[k].body) ImGui::Text("%s at z = %.3f m", s.solidNames[k].c_str(), s.solids[k].position.z);
}

/// The effects a scene can list (from the registry), and the particle set's spacing.
void drawEffectsSection(const PanelInput& in, std::vector<Effect>& effects, PanelActions& out) {
    ImGui::Text("effects");
    const std::vector<Effect> listable = listableEffects();
    for (Effect e : listable) {
        ImGui::SameLine();
        bool on = has(effects, e);
        if (ImGui::Checkbox(std::string(effectName(e)).c_str(), &on)) {
            std::vector<Effect> next;
            for (Effect k : listable)
                if (k == e ? on : has(effects, k)) next.push_back(k);
            effects = next;
            out.effectsChanged = true;
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", std::string(effectInfo(e).summary).c_str());
    }
    const float spacing = in.sceneSpacing_m;
    float spacingMm = spacing * 1e3f;
    char fmt[64];
    std::snprintf(fmt, sizeof fmt, "%%.1f mm (%zu particles)", in.snapshot->positions.size());
    ImGui::SliderFloat("spacing", &spacingMm, 0.5e3f * spacing, 2e3f * spacing, fmt);
    if (ImGui::IsItemDeactivatedAfterEdit() && std::abs(spacingMm * 1e-3f - spacing) > 1e-6f) out.spacing_m = spacingMm * 1e-3f;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("A new particle set: resets the scene (h keeps its ratio to the spacing)");
}

/// The marching-cubes surface's knobs (the lecture's two grid steps, h and h/2, and anything between h/8 and 2h).
void drawSurfaceKnobs(float h, float spacing, SurfaceSettings& surface) {
    float stepMm = 1e3f * (surface.step_m > 0.0f ? surface.step_m : 0.5f * h);
    if (ImGui::Button("h")) stepMm = 1e3f * h;
    ImGui::SameLine();
    if (ImGui::Button("h/2")) stepMm = 0.5e3f * h;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - ImGui::CalcTextSize("grid step").x - 8);
    ImGui::SliderFloat("grid step", &stepMm, 0.125e3f * h, 2e3f * h, "%.2f mm", ImGuiSliderFlags_Logarithmic);
    surface.step_m = 1e-3f * stepMm;
    ImGui::SliderFloat("iso", &surface.iso, 0.1f, 0.9f, "%.2f of the colour field");
    float smoothing = (surface.smoothing_m > 0.0f ? surface.smoothing_m : spacing) / spacing;
    ImGui::SliderFloat("smoothing", &smoothing, 0.6f, 2.0f, "%.2f spacings");
    surface.smoothing_m = smoothing * spacing;
}

/// The water mode's look and what it costs: quality (its passes' resolution), filter, colour, clarity.
void drawWaterKnobs(const PanelInput& in, render::WaterLook& water) {
    int quality = water.divisor >= 4 ? 2 : water.divisor >= 2 ? 1 : 0;
    const char* const qualities[] = {"full", "half", "quarter"};
    if (ImGui::Combo("water quality", &quality, qualities, 3)) water.divisor = 1 << quality;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Resolution of the depth, thickness and filter passes: their cost is per pixel");
    int filter = water.filter == render::WaterFilter::Bilateral ? 1 : 0;
    const char* const filters[] = {"narrow-range", "bilateral"};
    if (ImGui::Combo("depth filter", &filter, filters, 2))
        water.filter = filter == 1 ? render::WaterFilter::Bilateral : render::WaterFilter::NarrowRange;
    ImGui::SliderInt("filter passes", &water.filterPasses, 0, 4);
    ImGui::ColorEdit3("water colour", &water.colour.x, ImGuiColorEditFlags_NoInputs);
    ImGui::SliderFloat("clarity", &water.clarity_m, 0.02f, 2.0f, "%.2f m", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The depth of water after which only its colour is left (Beer-Lambert)");
    if (in.drawMs > 0.0) ImGui::TextDisabled("drawing: %.1f ms a frame", in.drawMs);
}

/// How the fluid is drawn: mode, surface, colour and its legend, size, position format.
void drawViewSection(const PanelInput& in, const SolverParams& params, ViewSettings& view) {
    sectionHeader("View");
    int mode = static_cast<int>(view.mode);
    const char* const modes[] = {"points", "surface (marching cubes)", "points + surface", "water (screen space)"};
    if (ImGui::Combo("draw", &mode, modes, 4)) view.mode = static_cast<RenderMode>(mode);
    view.surface.enabled = showsSurface(view.mode);
    if (view.surface.enabled) drawSurfaceKnobs(params.h, in.sceneSpacing_m, view.surface);
    if (view.mode == RenderMode::Water) drawWaterKnobs(in, view.water);
    int q = static_cast<int>(view.quantity);
    const char* const quantities[] = {"water", "speed", "density", "pressure"};
    if (ImGui::Combo("colour", &q, quantities, 4)) view.quantity = static_cast<ColorQuantity>(q);
    legend(*in.snapshot);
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
}

/// Measurements of the frame on screen, bottom right (over the floor, not the splash): counts, the
/// compression, ms per step of each stage that runs, and the plots.
void drawFrameWindow(const PanelInput& in) {
    const Snapshot& s = *in.snapshot;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8, io.DisplaySize.y - 8), ImGuiCond_Always, ImVec2(1.0f, 1.0f));
    ImGui::Begin("frame", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    if (s.stats.neighborsAvg) ImGui::Text("%zu particles, %.1f neighbours avg", s.stats.particles, *s.stats.neighborsAvg);
    else ImGui::Text("%zu particles", s.stats.particles);
    if (s.stats.compressionAvgPct) {
        ImGui::Text("compression %.3f %% avg, %.3f %% max", *s.stats.compressionAvgPct, *s.stats.compressionMaxPct);
        ImGui::TextDisabled("density error %.3f %% avg, %.3f %% max", *s.stats.densityErrAvgPct, *s.stats.densityErrMaxPct);
    }
    ImGui::Text("max speed %.3f m/s   KE %.4g J", s.stats.maxSpeedMps, s.stats.kineticEnergyJ);
    if (has(s.effects, Effect::Foam))
        ImGui::Text("diffuse: %zu spray, %zu foam, %zu bubbles", s.diffuseCounts[0], s.diffuseCounts[1], s.diffuseCounts[2]);
    if (s.hasSurface) {
        ImGui::Text("surface %zu triangles (step %.1f mm)", s.mesh.triangleCount(), 1e3 * s.surfaceStep_m);
        ImGui::TextDisabled("field %.2f ms  mesh %.2f ms  upload %.2f ms", s.surfaceTimings.fieldMs, s.surfaceTimings.meshMs, in.surfaceUploadMs);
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
    plotLine("compression", in.history->compressionPct(), "%");
    plotLine("ms/step", in.history->msPerStep(), "ms");
    drawTradeoffPlot(*in.history, ImGui::GetFontSize() / 15.0f);
    ImGui::End();
}

}  // namespace

float panelRightEstimate(float fontScale) { return 8.0f + kPanelWidth * fontScale; }

void drawPanel(const PanelInput& in, SolverParams& params, std::vector<Effect>& effects, ViewSettings& view, PanelActions& out) {
    const ImGuiIO& io = ImGui::GetIO();
    const float scale = ImGui::GetFontSize() / 15.0f;
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth * scale, std::min(io.DisplaySize.y - 16, 640.0f * scale)), ImGuiCond_FirstUseEver);
    ImGui::Begin("sphdemo");
    drawSceneSection(in, out);
    drawTeachSections(in, view, out);
    drawSolverSection(in, params, effects, out);
    drawStepCost(in, params, effects);
    drawCostAndBuy(in);
    drawPlaySection(in, params, out);
    drawEffectsSection(in, effects, out);
    drawViewSection(in, params, view);
    out.panelRight_px = ImGui::GetWindowPos().x + ImGui::GetWindowWidth();
    ImGui::End();
    drawFrameWindow(in);
}

}  // namespace sph::app
