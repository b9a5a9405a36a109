#include "sim/effects.hpp"

#include <algorithm>

namespace sph {

std::string_view effectName(Effect e) {
    switch (e) {
        case Effect::Gravity: return "gravity";
        case Effect::Pressure: return "pressure";
        case Effect::Viscosity: return "viscosity";
    }
    return "?";
}

std::optional<Effect> effectFromName(std::string_view name) {
    for (Effect e : kAllEffects)
        if (effectName(e) == name) return e;
    return std::nullopt;
}

std::string knownEffectNames() {
    std::string s;
    for (Effect e : kAllEffects) {
        if (!s.empty()) s += ", ";
        s += effectName(e);
    }
    return s;
}

std::string_view stageName(Stage s) {
    switch (s) {
        case Stage::Neighbors: return "neighbors";
        case Stage::Density: return "density";
        case Stage::Pressure: return "pressure";
        case Stage::Viscosity: return "viscosity";
        case Stage::Gravity: return "gravity";
        case Stage::Integrate: return "integrate";
        case Stage::Boundary: return "boundary";
        case Stage::External: return "external";
        case Stage::Solids: return "solids";
        case Stage::Sources: return "sources";
    }
    return "?";
}

std::vector<Stage> stagesFor(const std::vector<Effect>& effects) {
    const auto has = [&](Effect e) { return std::find(effects.begin(), effects.end(), e) != effects.end(); };
    const bool pairwise = has(Effect::Pressure) || has(Effect::Viscosity);
    std::vector<Stage> stages;
    if (pairwise) {
        stages.push_back(Stage::Neighbors);
        stages.push_back(Stage::Density);  // pressure needs rho for the EOS, viscosity for V_j = m_j / rho_j
    }
    if (has(Effect::Pressure)) stages.push_back(Stage::Pressure);
    if (has(Effect::Viscosity)) stages.push_back(Stage::Viscosity);
    if (has(Effect::Gravity)) stages.push_back(Stage::Gravity);
    stages.push_back(Stage::Integrate);
    stages.push_back(Stage::Boundary);
    return stages;
}

std::vector<Stage> stagesFor(const std::vector<Effect>& effects, PlayStages play) {
    std::vector<Stage> stages = stagesFor(effects);
    const auto integrate = [&] { return std::find(stages.begin(), stages.end(), Stage::Integrate); };
    if (play.external) stages.insert(integrate(), Stage::External);
    if (play.solids) stages.insert(integrate() + 1, Stage::Solids);
    if (play.sources) stages.push_back(Stage::Sources);
    return stages;
}

}  // namespace sph
