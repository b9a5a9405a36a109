#include "app/ui/inspector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "sim/effects/akinci_splines.hpp"

namespace sph::app {

namespace {

bool has(const std::vector<Stage>& stages, Stage s) { return std::find(stages.begin(), stages.end(), s) != stages.end(); }

std::string vec(glm::vec3 v) {
    char b[96];
    std::snprintf(b, sizeof b, "(%+.3g, %+.3g, %+.3g)", v.x, v.y, v.z);
    return b;
}

/// The walk stage that computes term `name`.
std::optional<Stage> stageOfTerm(std::string_view name) {
    if (name == "pressure" || name == "walls") return stageOf(Effect::Pressure);
    if (name == "sum") return Stage::Integrate;
    for (std::size_t k = 0; k < effectCount(); ++k)
        if (effectName(effectAt(k)) == name) return stageOf(effectAt(k));
    return std::nullopt;
}

}  // namespace

std::vector<TermView> termViews(const Inspection& in, const std::vector<Stage>& stages) {
    std::vector<TermView> t;
    const ForceTerms& f = in.terms;
    if (has(stages, stageOf(Effect::Pressure))) {
        t.push_back({"pressure", f.pressure, effectInfo(Effect::Pressure).colour});
        if (!in.pressureFromSolve) t.push_back({"walls", f.walls, {0.78f, 0.78f, 0.78f}});
    }
    // one row per force effect whose stage ran, in the order the step runs them
    for (std::size_t k = 0; k < effectCount(); ++k) {
        const Effect e = effectAt(k);
        const EffectInfo& info = effectInfo(e);
        if (info.kind == EffectKind::Force && has(stages, stageOf(e))) t.push_back({info.name, f.effect(e), info.colour});
    }
    t.push_back({"sum", f.sum(), {1.0f, 1.0f, 1.0f}});
    return t;
}

float arrowLength(float acceleration, float spacing_m) {
    return std::min(4.0f * spacing_m * acceleration / 9.81f, 15.0f * spacing_m);
}

std::vector<glm::vec3> arrowSegments(glm::vec3 from, glm::vec3 a, float spacing_m) {
    const float mag = glm::length(a);
    const float len = arrowLength(mag, spacing_m);
    if (!(mag > 1e-6f) || !(len > 1e-3f * spacing_m)) return {};
    const glm::vec3 d = a / mag;
    const glm::vec3 tip = from + len * d;
    // the head: two strokes back from the tip, in a plane through the arrow
    const glm::vec3 side = glm::normalize(glm::cross(d, std::abs(d.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0)));
    const float head = std::min(0.3f * len, 1.2f * spacing_m);
    return {from, tip, tip, tip - head * d + 0.5f * head * side, tip, tip - head * d - 0.5f * head * side};
}

std::vector<Stage> walkStages(const std::vector<Stage>& stages) {
    // the stages that act on a particle before it moves, then its move (not the clamp, solids or
    // sources, nor the one-way effects that only read the finished step: the foam)
    std::vector<Stage> w;
    for (Stage s : stages) {
        const std::optional<Effect> e = effectOfStage(s);
        if (s == Stage::Neighbors || s == Stage::Density || s == Stage::Integrate || (e && effectInfo(*e).kind != EffectKind::Observer))
            w.push_back(s);
    }
    return w;
}

std::string walkLine(Stage s, const Inspection& in) {
    char b[256];
    const std::optional<Effect> effect = effectOfStage(s);
    if (s == Stage::Neighbors) {
        std::snprintf(b, sizeof b, "neighbours: %zu fluid and %zu wall samples within the support", in.neighbors.size(), in.wallNeighbors);
    } else if (s == Stage::Density) {
        if (in.pressureFromSolve) std::snprintf(b, sizeof b, "density: rho = %.2f kg/m^3", in.density);
        else std::snprintf(b, sizeof b, "density: rho = %.2f kg/m^3, p = %.4g Pa (the EOS)", in.density, in.pressure);
    } else if (effect == Effect::Pressure) {
        if (in.pressureFromSolve)
            std::snprintf(b, sizeof b, "pressure solve: dv/dt = %s m/s^2 (walls included)", vec(in.terms.pressure).c_str());
        else
            std::snprintf(b, sizeof b, "pressure: a = %s, walls %s m/s^2", vec(in.terms.pressure).c_str(), vec(in.terms.walls).c_str());
    } else if (effect) {
        std::snprintf(b, sizeof b, "%s: a = %s m/s^2", std::string(effectName(*effect)).c_str(), vec(in.terms.effect(*effect)).c_str());
    } else if (s == Stage::Integrate) {
        std::snprintf(b, sizeof b, "integrate (dt = %.3g ms): v %s -> %s m/s, moved %.3g mm", 1e3 * in.dt, vec(in.velocity).c_str(),
                      vec(in.velocityAfter).c_str(), 1e3 * glm::distance(in.position, in.positionAfter));
    } else {
        b[0] = 0;
    }
    return b;
}

bool termRevealed(std::string_view name, const std::vector<Stage>& walk, int shown) {
    if (shown < 0) return true;
    const auto s = stageOfTerm(name);
    if (!s) return false;
    const auto it = std::find(walk.begin(), walk.end(), *s);
    return it != walk.end() && static_cast<int>(it - walk.begin()) < shown;
}

KernelPlot kernelPlot(KernelKind kind, float h, int samples, const Inspection* in, const std::vector<Effect>& effects) {
    KernelPlot p;
    p.support = kernelSupport(kind, h);
    samples = std::max(samples, 2);
    const auto fill = [&](auto wK, auto dK, auto lK) {
        for (int k = 0; k < samples; ++k) {
            // the open end: r = support itself is outside (every function is 0 there)
            const float r = p.support * static_cast<float>(k) / static_cast<float>(samples);
            p.r.push_back(r);
            p.w.push_back(wK.W(r));
            p.dw.push_back(dK.dW(r));
            p.lap.push_back(lK.lap(r));
        }
    };
    switch (kind) {
        case KernelKind::CubicSpline:
            p.family = "cubic spline (Monaghan & Lattanzio 1985), support 2h";
            p.wName = "W(r)";
            p.dwName = "dW/dr (pressure)";
            p.lapName = "lap W (true Laplacian)";
            p.formulas = {"q = r/h, sigma = 3 / (2 pi h^3)",
                          "W = sigma (2/3 - q^2 + q^3/2) for q < 1,  sigma (2 - q)^3 / 6 for 1 <= q < 2",
                          "dW/dr = sigma/h (-2q + 3q^2/2),  -sigma/h (2 - q)^2 / 2",
                          "lap W = W'' + (2/r) W'; viscosity uses L = -2 W' r / (r^2 + 0.01 h^2) >= 0 (Morris 1997)"};
            fill(CubicSpline{h}, CubicSpline{h}, CubicSpline{h});
            break;
        case KernelKind::Muller:
            p.family = "Mueller et al. 2003: poly6, spiky, viscosity kernels, support h";
            p.wName = "poly6 W(r) (density)";
            p.dwName = "spiky dW/dr (pressure)";
            p.lapName = "visc. kernel lap W (viscosity)";
            p.formulas = {"W_poly6 = 315 / (64 pi h^9) (h^2 - r^2)^3",
                          "dW_spiky/dr = -45 / (pi h^6) (h - r)^2   (does not vanish at r = 0)",
                          "lap W_visc = 45 / (pi h^6) (h - r)   (positive: viscosity only damps)"};
            fill(Poly6{h}, Spiky{h}, ViscosityKernel{h});
            break;
        case KernelKind::Gaussian:
            p.family = "Gaussian, truncated at 3h";
            p.wName = "W(r)";
            p.dwName = "dW/dr (pressure)";
            p.lapName = "lap W (true Laplacian)";
            p.formulas = {"W = exp(-r^2/h^2) / (pi^(3/2) h^3)", "dW/dr = -2 r / h^2 W",
                          "lap W = (4 r^2 / h^4 - 6 / h^2) W; viscosity uses L = -2 W' r / (r^2 + 0.01 h^2)"};
            fill(Gaussian{h}, Gaussian{h}, Gaussian{h});
            break;
    }
    if (in) p.marks = in->distances;
    if (std::find(effects.begin(), effects.end(), Effect::SurfaceTension) != effects.end()) {
        const effects::AkinciSplines sp(p.support);
        KernelCurve cohesion{"cohesion C(r) (surface tension)", "1/m^3", {}}, adhesion{"adhesion A(r) (to the solids)", "1/m^3", {}};
        for (const float r : p.r) {
            cohesion.v.push_back(sp.cohesion(r));
            adhesion.v.push_back(sp.adhesion(r));
        }
        p.effectCurves = {cohesion, adhesion};
        p.formulas.push_back("Akinci 2013, support H: C = 32 / (pi H^9) (H - r)^3 r^3 above H/2, (2 (H - r)^3 r^3 - H^6 / 64) below: "
                             "repulsive below 0.27 H, attractive above");
        p.formulas.push_back("A = 0.007 / H^3.25 (-4 r^2 / H + 6 r - 2 H)^(1/4) for H/2 < r <= H: the pull toward a wall sample");
    }
    return p;
}

std::optional<std::size_t> pickParticle(const Ray& ray, std::span<const glm::vec3> positions, float radius_m) {
    std::optional<std::size_t> best;
    float bestT = 0.0f;
    const float r2 = radius_m * radius_m;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        // the nearer intersection of the ray with the sphere about positions[i]
        const glm::vec3 oc = positions[i] - ray.origin;
        const float along = glm::dot(oc, ray.direction);
        const float d2 = glm::dot(oc, oc) - along * along;
        if (d2 > r2) continue;
        const float t = along - std::sqrt(r2 - d2);
        if (t < 0.0f) continue;
        if (!best || t < bestT) {
            best = i;
            bestT = t;
        }
    }
    return best;
}

std::vector<std::string> inspectorLines(const Inspection& in, const std::vector<Stage>& stages) {
    std::vector<std::string> l;
    char b[160];
    std::snprintf(b, sizeof b, "particle %u at t = %.4f s", in.id, in.time_s);
    l.emplace_back(b);
    std::snprintf(b, sizeof b, "x = %s m", vec(in.position).c_str());
    l.emplace_back(b);
    std::snprintf(b, sizeof b, "v = %s m/s", vec(in.velocity).c_str());
    l.emplace_back(b);
    if (has(stages, Stage::Density)) {
        char pr[48];
        std::snprintf(pr, sizeof pr, "%.4g Pa", in.pressure);
        std::snprintf(b, sizeof b, "rho = %.2f kg/m^3   p = %s", in.density, in.pressureFromSolve ? "in the solve" : pr);
        l.emplace_back(b);
    }
    std::snprintf(b, sizeof b, "%zu neighbours, %zu wall samples", in.neighbors.size(), in.wallNeighbors);
    l.emplace_back(b);
    for (const TermView& t : termViews(in, stages)) {
        std::snprintf(b, sizeof b, "%-9s %s  %.3g m/s^2", std::string(t.name).c_str(), vec(t.value).c_str(), glm::length(t.value));
        l.emplace_back(b);
    }
    std::snprintf(b, sizeof b, "solver    %s", vec(in.acceleration).c_str());
    l.emplace_back(b);
    return l;
}

std::vector<std::string> overlayLines(const Inspection& in, const std::vector<Stage>& stages) {
    std::vector<std::string> l;
    char b[160];
    std::snprintf(b, sizeof b, "particle %u   t = %.4f s", in.id, in.time_s);
    l.emplace_back(b);
    if (in.pressureFromSolve) std::snprintf(b, sizeof b, "rho %.2f kg/m^3", in.density);
    else std::snprintf(b, sizeof b, "rho %.2f kg/m^3   p %.4g Pa", in.density, in.pressure);
    l.emplace_back(b);
    std::snprintf(b, sizeof b, "%zu neighbours, %zu wall samples", in.neighbors.size(), in.wallNeighbors);
    l.emplace_back(b);
    for (const TermView& t : termViews(in, stages)) {
        if (t.name == "sum")
            std::snprintf(b, sizeof b, "%-10s %.3g m/s^2 (solver %.3g)", "sum", glm::length(t.value), glm::length(in.acceleration));
        else
            std::snprintf(b, sizeof b, "%-10s %.3g m/s^2", std::string(t.name).c_str(), glm::length(t.value));
        l.emplace_back(b);
    }
    return l;
}

}  // namespace sph::app
