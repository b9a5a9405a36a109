// The registered effects' parameters (effects/effect.hpp, ParamSpec): each read from its table with the
// range, unit and kind its effect declares, so a new effect's keys are checked like every other key.
#include <set>

#include "sim/effects/effect.hpp"
#include "sim/scene/reading.hpp"

namespace sph::scenefile {

namespace {

/// The built-in tables check their own keys when they are read (build.cpp).
bool ownTable(std::string_view table) {
    static const std::set<std::string_view> builtIn = {"domain", "particles", "solver", "dfsph", "pbf", "boundary", "camera", "motion"};
    return !builtIn.contains(table);
}

float readParam(const Reader& r, const toml::table& t, const ParamSpec& spec, float current) {
    const std::string_view table = spec.table, key = spec.key;
    switch (spec.kind) {
        case ParamKind::Number: return static_cast<float>(r.number(t, table, key, current, spec.min, spec.max, spec.unit));
        case ParamKind::Integer:
            return static_cast<float>(r.integer(t, table, key, static_cast<std::int64_t>(current), static_cast<std::int64_t>(spec.min),
                                                static_cast<std::int64_t>(spec.max)));
        case ParamKind::Boolean: return r.boolean(t, table, key, current != 0.0f) ? 1.0f : 0.0f;
        case ParamKind::Choice: {
            std::vector<std::string> names(spec.choices.begin(), spec.choices.end());
            const auto k = static_cast<std::size_t>(current);
            const std::string v = r.choice(t, table, key, k < names.size() ? names[k] : names.front(), names);
            return static_cast<float>(std::find(names.begin(), names.end(), v) - names.begin());
        }
    }
    return current;
}

}  // namespace

void readEffectParams(const Reader& r, const toml::table& root, Scene& s) {
    std::set<std::string_view> checked;
    for (const EffectParam& p : effectParams()) {
        const ParamSpec& spec = *p.spec;
        const toml::table* t = r.table(root, spec.table);
        if (!t) continue;
        if (ownTable(spec.table) && checked.insert(spec.table).second) r.checkKeys(*t, std::string(spec.table), spec.table);
        if (!t->get(spec.key)) continue;
        setParamValue(s.params, spec, readParam(r, *t, spec, paramValue(s.params, spec)));
    }
}

}  // namespace sph::scenefile
