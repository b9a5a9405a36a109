#include "sim/step_limits.hpp"

namespace sph {

float DtLimits::tightest() const {
    float t = cfl;
    for (const Bound& b : effects) t = b.dt < t ? b.dt : t;
    return t;
}

const DtLimits::Bound* DtLimits::bindingEffect() const {
    const Bound* best = nullptr;
    for (const Bound& b : effects)
        if (!best || b.dt < best->dt) best = &b;
    return best && best->dt < cfl ? best : nullptr;
}

DtLimits dtLimits(const SolverParams& p, const std::vector<Effect>& effects, float lambda) {
    DtLimits l;
    const float c = soundSpeed(p);
    if (contains(effects, Effect::Pressure) && c > 0.0f) l.cfl = lambda * p.h / c;
    for (Effect e : effects) {
        const EffectInfo& info = effectInfo(e);
        if (info.stepLimit) l.effects.push_back({e, &*info.stepLimit, info.stepLimit->dt(p)});
    }
    return l;
}

}  // namespace sph
