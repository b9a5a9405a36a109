// The panel's rules (panel_rules.hpp): costs, stability rules, tilt and the session's history.
#include "app/ui/panel_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/play/interaction.hpp"
#include "sim/step_limits.hpp"

namespace sph::app {

namespace {

constexpr float kMinDt_s = 1e-5f;
constexpr float kMaxDt_s = 0.01f;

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
    const double frameMs = s.msPerStep * s.steps;
    solverMsPerFrame_ = solverMsPerFrame_ > 0.0 ? 0.9 * solverMsPerFrame_ + 0.1 * frameMs : frameMs;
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
    solverMsPerFrame_ = 0.0;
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
    else if (params.method == PressureMethod::Pbf && params.pbf.tolerancePct > 0.0f)
        std::snprintf(m, sizeof m, "pbf (to %.3g %%, at most %d iterations), ", static_cast<double>(params.pbf.tolerancePct), params.pbf.iterations);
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

std::string keepStiffnessAboveEffects(SolverParams& p, const std::vector<Effect>& effects) {
    if (p.method != PressureMethod::Wcsph) return "";
    const float floor = wcsphStiffnessFloor(p, effects);
    if (p.B >= floor * 0.9999f) return "";
    char b[200];
    std::snprintf(b, sizeof b, "B raised to %.3g Pa: surface tension sigma = %.3g N/m pulls with about sigma / h = %.3g Pa, which a softer fluid "
                  "cannot hold (%.0f %% compression at most)",
                  floor, effectParamValue(p, Effect::SurfaceTension, "sigma"), effectParamValue(p, Effect::SurfaceTension, "sigma") / p.h,
                  100.0 * kStiffnessFloorCompression);
    p.B = floor;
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

bool applyTilt(const PlaySettings& play, SolverParams& p) {
    const glm::vec3 g = tiltedGravity(play.gravity, play.tiltX_deg, play.tiltY_deg);
    if (g == p.gravity) return false;
    p.gravity = g;
    return true;
}

std::string frameBudget(double solverMsPerFrame, double frameSeconds, double drawMs) {
    const double budget = 1e3 * frameSeconds, drawBudget = 1e3 / 30.0;
    char b[256];
    int n = std::snprintf(b, sizeof b, "solver %.1f of %.1f ms a frame", solverMsPerFrame, budget);
    if (drawMs > 0.0) n += std::snprintf(b + n, sizeof b - n, ", drawing %.1f ms", drawMs);
    const bool slowSolver = solverMsPerFrame > budget, slowDrawing = drawMs > drawBudget;
    const char* verdict = slowSolver && slowDrawing ? ": both hold the demo back (fewer particles, a cheaper setting or view)"
                          : slowSolver              ? ": the solver holds the speed below real time"
                          : slowDrawing             ? ": the drawing holds the frame rate"
                          : drawMs > 0.0            ? ": both within budget"
                                                    : "";
    std::snprintf(b + n, sizeof b - n, "%s", verdict);
    return b;
}

}  // namespace sph::app
