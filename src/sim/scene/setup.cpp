// The scene's initial state: each block's lattice, the particles a solid displaces, the solver's set-up,
// and what the user should know before the run (particles dropped or moved, a fixed dt past a limit).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/common.hpp>

#include "sim/boundary/wall_samples.hpp"
#include "sim/scene/reading.hpp"
#include "sim/step_limits.hpp"

namespace sph {

using scenefile::fmt;

namespace {

/// A fixed step beyond the explicit scheme's limits is the user's choice, but not a silent one: the
/// guard then only keeps the run finite and bounded (it halves the steps that fail), not accurate.
std::string fixedDtWarning(const SolverParams& params, const std::vector<Effect>& effects) {
    if (params.adaptiveDt || params.incompressible()) return "";
    const DtLimits l = dtLimits(params, effects, kCflNumber);  // only the stages that run limit dt
    const float limit = l.tightest();
    if (!(params.dt > limit)) return "";
    const DtLimits::Bound* b = l.bindingEffect();
    const std::string which = b ? std::string(b->spec->name) + " limit " + std::string(b->spec->formula) : "acoustic limit 0.4 h / c";
    char text[320], times[32];
    const double ratio = params.dt / limit;
    std::snprintf(times, sizeof times, ratio < 100.0 ? "%.3g" : "%.0f", ratio);  // "12", "5920": no e-notation
    std::snprintf(text, sizeof text,
                  "solver.dt = %g ms with solver.adaptive_dt = false is %s times the %s = %.3g ms: the explicit "
                  "scheme may be unstable there (the blow-up guard then cuts steps and the flow is wrong); set "
                  "solver.adaptive_dt = true or solver.dt <= %.3g (s)",
                  1e3 * params.dt, times, which.c_str(), 1e3 * limit, limit);
    return text;
}

}  // namespace

FluidBlock::Lattice FluidBlock::lattice(float spacing, const Box& domain) const {
    Lattice l;
    for (int a = 0; a < 3; ++a) {
        const float L = max[a] - min[a];
        // The small allowance keeps 0.72 / 0.018 at 40 despite float rounding.
        // counts beyond 2^24 a side are clamped (such a block is refused by particles.max_count anyway)
        constexpr double kMaxLayers = 16777216.0;
        const int whole = static_cast<int>(std::clamp(std::floor(static_cast<double>(L) / spacing + 1e-3), 0.0, kMaxLayers));
        if (latticeScale != 1.0f) {  // a packed block: whole layers from min
            l.counts[a] = whole;
            l.origin[a] = min[a];
            continue;
        }
        const float touch = 0.5f * spacing;
        const bool lo = std::abs(min[a] - domain.min[a]) < touch, hi = std::abs(max[a] - domain.max[a]) < touch;
        const int n = lo && hi ? std::max(1, whole) : static_cast<int>(std::clamp(std::round(static_cast<double>(L) / spacing), 1.0, kMaxLayers));
        l.counts[a] = n;
        const float extent = static_cast<float>(n) * spacing;
        // a box of whole layers starts at its min, wherever it stands (the bits of the lattice before this rule)
        const bool exact = std::abs(L - extent) <= 1e-3f * spacing;
        l.origin[a] = lo || exact ? min[a] : hi ? max[a] - extent : 0.5f * (min[a] + max[a]) - 0.5f * extent;
    }
    return l;
}

std::string Scene::folderName() const {
    std::string out;
    bool gap = false;
    for (const char ch : name) {
        const unsigned char c = static_cast<unsigned char>(ch);
        const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
        if (keep) {
            if (gap && !out.empty()) out += '_';
            out += static_cast<char>(c);
            gap = false;
        } else {
            gap = true;
        }
        if (out.size() >= 64) break;
    }
    if (out.size() > 64) out.resize(64);
    return out.empty() ? "scene" : out;
}

std::size_t Scene::particleCount() const {
    double total = 0.0;  // in double: three clamped counts can overflow 64 bits
    for (const FluidBlock& b : blocks) {
        const glm::ivec3 n = b.counts(params.spacing * b.latticeScale, domain);
        total += static_cast<double>(n.x) * n.y * n.z;
    }
    return static_cast<std::size_t>(std::min(total, 1e18));
}

std::string Scene::setupWarning() const {
    const std::size_t kept = setup().positions.size(), all = particleCount();
    std::size_t outsideCount = 0;
    if (outside == OutsidePolicy::Drop) {
        outsideCount = all - kept;
    } else if (outside == OutsidePolicy::Clamp) {
        for (const FluidBlock& b : blocks) {
            const float s = params.spacing * b.latticeScale;
            const FluidBlock::Lattice l = b.lattice(s, domain);
            for (int k = 0; k < l.counts.z; ++k)
                for (int j = 0; j < l.counts.y; ++j)
                    for (int i = 0; i < l.counts.x; ++i)
                        if (!domain.contains(l.origin + s * (glm::vec3(i, j, k) + 0.5f))) ++outsideCount;
        }
    }
    std::string warning;
    if (outsideCount > 0)
        warning = std::to_string(outsideCount) + " of " + std::to_string(all) + " fluid particles lie outside the domain " + fmt(domain.min) +
                  " .. " + fmt(domain.max) + (outside == OutsidePolicy::Drop ? ": dropped" : ": moved onto its walls") +
                  " (particles.outside)";
    const std::string dt = fixedDtWarning(params, effects);
    if (!dt.empty()) warning += (warning.empty() ? "" : "; ") + dt;
    if (const float floor = wcsphStiffnessFloor(params, effects); params.method == PressureMethod::Wcsph && params.B < floor) {
        char b[240];
        std::snprintf(b, sizeof b, "solver.B = %g Pa is below %.4g Pa, the least that holds surface tension's pull at 10 %% compression: the fluid "
                      "may collapse on itself and the step shrink without end (the window raises B)",
                      static_cast<double>(params.B), static_cast<double>(floor));
        warning += (warning.empty() ? "" : "; ") + std::string(b);
    }
    return warning;
}

SolverSetup Scene::setup() const {
    SolverSetup su;
    su.params = params;
    su.domain = domain;
    su.effects = effects;
    const float s = params.spacing;
    su.positions.reserve(particleCount());
    for (const FluidBlock& b : blocks) {
        const float bs = s * b.latticeScale;
        const FluidBlock::Lattice l = b.lattice(bs, domain);
        const glm::ivec3 n = l.counts;
        for (int k = 0; k < n.z; ++k)
            for (int j = 0; j < n.y; ++j)
                for (int i = 0; i < n.x; ++i) {
                    // as before the fill rule (origin = min for a block of whole layers): the same bits
                    glm::vec3 x = l.origin + bs * (glm::vec3(static_cast<float>(i), static_cast<float>(j), static_cast<float>(k)) + 0.5f);
                    if (!domain.contains(x)) {
                        if (outside == OutsidePolicy::Drop) continue;
                        if (outside == OutsidePolicy::Clamp) x = glm::clamp(x, domain.min, domain.max);
                    }
                    su.positions.push_back(x);
                    su.velocities.push_back(b.velocity);
                }
    }
    const int layers = params.boundaryLayers > 0 ? params.boundaryLayers : defaultWallLayers(params.kernel, params.h, params.spacing);
    su.solids = makeSolids(obstacles, bodies, params.spacing, layers);
    if (!su.solids.empty()) {
        // a solid displaces the fluid: no particle starts closer than half a spacing to one
        std::size_t keep = 0;
        for (std::size_t i = 0; i < su.positions.size(); ++i) {
            const glm::vec3 x = su.positions[i];
            if (std::any_of(su.solids.begin(), su.solids.end(), [&](const Solid& sd) { return sd.distance(x) < 0.5f * s; })) continue;
            su.positions[keep] = x;
            su.velocities[keep] = su.velocities[i];
            ++keep;
        }
        su.positions.resize(keep);
        su.velocities.resize(keep);
    }
    su.emitters = emitters;
    su.drains = drains;
    su.motion = motion;
    su.maxParticles = maxParticles;
    return su;
}


}  // namespace sph
