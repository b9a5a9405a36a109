// The effect registry: the one list of the effects a step can run, and what is derived from it (the
// stages, their names, the listable names, the parameters). See effect.hpp.
#include "sim/effects/effect.hpp"

#include <algorithm>
#include <stdexcept>

namespace sph {

namespace effects {
// One line per effect, in the order a step runs them; each names the function in the effect's own file
// that describes it (effects/NAME.cpp; pressure: pressure/pressure_solver.cpp).
#define SPHDEMO_EFFECTS(X) \
    X(pressureEffect)      \
    X(viscosityEffect)     \
    X(gravityEffect)       \
    X(externalEffect)      \
    X(foamEffect)          \
    X(surfaceTensionEffect) \
    X(vorticityEffect)

#define SPHDEMO_DECLARE(f) EffectInfo f();
SPHDEMO_EFFECTS(SPHDEMO_DECLARE)
#undef SPHDEMO_DECLARE
}  // namespace effects

namespace {

std::vector<EffectInfo> builtins() {
#define SPHDEMO_LIST(f) effects::f(),
    std::vector<EffectInfo> v{SPHDEMO_EFFECTS(SPHDEMO_LIST)};
#undef SPHDEMO_LIST
    return v;
}

std::vector<EffectInfo>& registry() {
    static std::vector<EffectInfo> r = [] {
        std::vector<EffectInfo> v;
        int slots = 0;
        for (EffectInfo& e : builtins()) {
            for (ParamSpec& p : e.params)
                if (!p.field) p.slot = slots++;
            v.push_back(std::move(e));
        }
        return v;
    }();
    return r;
}

constexpr std::string_view kFixedStageNames[] = {"neighbors", "density", "integrate", "boundary", "solids", "sources"};
static_assert(std::size(kFixedStageNames) == static_cast<std::size_t>(Stage::FirstEffect));

}  // namespace

const std::vector<EffectInfo>& effectRegistry() { return registry(); }
const EffectInfo& effectInfo(Effect e) { return registry().at(static_cast<std::size_t>(e)); }

Effect registerEffect(EffectInfo info) {
    std::vector<EffectInfo>& r = registry();
    int slots = 0;
    for (const EffectInfo& e : r) {
        if (e.name == info.name) throw std::invalid_argument("an effect named '" + std::string(info.name) + "' is registered already");
        for (const ParamSpec& p : e.params) {
            slots = std::max(slots, p.slot + 1);
            for (const ParamSpec& q : info.params)
                if (p.table == q.table && p.key == q.key)
                    throw std::invalid_argument("the scene key " + q.dottedKey() + " belongs to the effect " + std::string(e.name) + " already");
        }
    }
    for (std::string_view s : kFixedStageNames)
        if (s == info.name) throw std::invalid_argument("'" + std::string(info.name) + "' is the name of a solver stage");
    for (ParamSpec& p : info.params)
        if (!p.field) p.slot = slots++;
    r.push_back(std::move(info));
    return static_cast<Effect>(r.size() - 1);
}

std::optional<Effect> effectOfStage(Stage s) {
    const std::size_t k = stageIndex(s);
    const std::size_t first = stageIndex(Stage::FirstEffect);
    if (k < first || k - first >= registry().size()) return std::nullopt;
    return static_cast<Effect>(k - first);
}

std::size_t stageCount() { return stageIndex(Stage::FirstEffect) + registry().size(); }

std::string_view stageName(Stage s) {
    if (const auto e = effectOfStage(s)) return effectInfo(*e).name;
    const std::size_t k = stageIndex(s);
    return k < std::size(kFixedStageNames) ? kFixedStageNames[k] : "?";
}

std::string_view effectName(Effect e) {
    const std::size_t k = static_cast<std::size_t>(e);
    return k < registry().size() ? registry()[k].name : "?";
}

std::vector<Effect> listableEffects() {
    std::vector<Effect> v;
    for (std::size_t k = 0; k < registry().size(); ++k)
        if (registry()[k].trigger == EffectTrigger::Listed) v.push_back(static_cast<Effect>(k));
    std::sort(v.begin(), v.end(), [](Effect a, Effect b) { return effectName(a) < effectName(b); });
    return v;
}

std::optional<Effect> effectFromName(std::string_view name) {
    for (Effect e : listableEffects())
        if (effectName(e) == name) return e;
    return std::nullopt;
}

std::string knownEffectNames() {
    std::string s;
    for (Effect e : listableEffects()) {
        if (!s.empty()) s += ", ";
        s += effectName(e);
    }
    return s;
}

bool contains(const std::vector<Effect>& effects, Effect e) { return std::find(effects.begin(), effects.end(), e) != effects.end(); }

std::vector<EffectParam> effectParams() {
    std::vector<EffectParam> v;
    for (std::size_t k = 0; k < registry().size(); ++k)
        for (const ParamSpec& p : registry()[k].params) v.push_back({static_cast<Effect>(k), &p});
    return v;
}

float paramValue(const SolverParams& p, const ParamSpec& s) {
    return s.field ? p.*s.field : p.effectValues.get(s.slot, static_cast<float>(s.def));
}

float effectParamValue(const SolverParams& p, Effect e, std::string_view key) {
    for (const ParamSpec& s : effectInfo(e).params)
        if (s.key == key) return paramValue(p, s);
    return 0.0f;
}

float wcsphStiffnessFloor(const SolverParams& p, const std::vector<Effect>& effects) {
    float floor = 0.0f;
    for (Effect e : effects)
        if (const EffectInfo& info = effectInfo(e); info.stiffnessFloor) floor = std::max(floor, info.stiffnessFloor(p));
    return floor;
}

ParamSpec tableParam(std::string_view table, std::string_view key, std::string_view unit, std::string_view help, double lo, double hi,
                     double def, PanelSlider panel, ParamKind kind) {
    ParamSpec s;
    s.table = table;
    s.key = key;
    s.unit = unit;
    s.help = help;
    s.kind = kind;
    s.min = lo;
    s.max = hi;
    s.def = def;
    s.panel = panel;
    return s;
}

void setParamValue(SolverParams& p, const ParamSpec& s, float v) {
    if (s.field) p.*s.field = v;
    else p.effectValues.set(s.slot, v);
}

EffectNeeds needsOf(const std::vector<Effect>& running) {
    EffectNeeds n;
    for (Effect e : running) {
        const EffectNeeds& x = effectInfo(e).needs;
        n.neighbors = n.neighbors || x.neighbors;
        n.density = n.density || x.density;
        n.velocities = n.velocities || x.velocities;
        n.volumes = n.volumes || x.volumes;
    }
    return n;
}

std::vector<Effect> runningEffects(const std::vector<Effect>& listed, PlayStages play) {
    std::vector<Effect> v;
    for (std::size_t k = 0; k < registry().size(); ++k) {
        const Effect e = static_cast<Effect>(k);
        const bool on = registry()[k].trigger == EffectTrigger::Listed ? contains(listed, e) : play.external;
        if (on) v.push_back(e);
    }
    return v;
}

std::vector<Stage> stagesFor(const std::vector<Effect>& listed, PlayStages play) {
    const std::vector<Effect> running = runningEffects(listed, play);
    const EffectNeeds needs = needsOf(running);
    std::vector<Stage> stages;
    if (needs.neighbors || needs.density) {
        stages.push_back(Stage::Neighbors);
        stages.push_back(Stage::Density);
    }
    for (Effect e : running)
        if (effectInfo(e).kind != EffectKind::Observer) stages.push_back(stageOf(e));
    stages.push_back(Stage::Integrate);
    if (play.solids) stages.push_back(Stage::Solids);
    stages.push_back(Stage::Boundary);
    if (play.sources) stages.push_back(Stage::Sources);
    for (Effect e : running)
        if (effectInfo(e).kind == EffectKind::Observer) stages.push_back(stageOf(e));
    return stages;
}

}  // namespace sph
