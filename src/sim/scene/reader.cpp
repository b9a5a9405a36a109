// The scene file's keys and aliases, and the typed reading of its values with the messages that name
// the file, the line, the key and the allowed values.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/effects/effect.hpp"
#include "sim/scene/reading.hpp"

namespace sph::scenefile {

std::map<std::string, std::vector<std::string>, std::less<>> allowedKeys() {
    // mu is one of the lecture's four (h, B, mu, dt): it keeps its place in [solver]'s list; its range,
    // unit and reading are the viscosity effect's (effects/viscosity.cpp)
    std::map<std::string, std::vector<std::string>, std::less<>> keys = {
        {"", {"name", "description", "notes", "effects", "domain", "particles", "fluid", "solver", "dfsph", "pbf", "boundary", "camera",
              "obstacle", "body", "emitter", "drain", "motion"}},
        {"obstacle", {"name", "shape", "center", "size", "radius", "file", "scale", "rotation_deg", "path", "loop", "draggable"}},
        {"body", {"name", "shape", "center", "size", "radius", "file", "scale", "rotation_deg", "density", "velocity",
                  "angular_velocity", "restitution", "friction"}},
        {"emitter", {"position", "direction", "speed", "radius", "rate", "start", "stop"}},
        {"drain", {"min", "max"}},
        {"motion", {"amplitude", "frequency", "axis"}},
        {"domain", {"min", "max"}},
        {"particles", {"spacing", "max_count", "outside"}},
        {"fluid", {"min", "max", "velocity", "lattice_scale"}},
        {"solver", {"h", "B", "gamma", "rho0", "mu", "dt", "kernel", "eos", "clamp_negative_pressure", "gravity", "adaptive_dt", "cfl",
                    "max_retries", "neighbor_form", "method"}},
        {"dfsph", {"tolerance_pct", "divergence_tolerance_pct", "max_iterations", "warm_start", "cfl", "max_dt"}},
        {"pbf", {"iterations", "tolerance_pct", "warm_start", "epsilon", "scorr_k", "scorr_n", "scorr_dq", "xsph", "cfl", "max_dt"}},
        {"boundary", {"method", "restitution", "layers"}},
        {"camera", {"eye", "target", "up", "fov_deg"}},
    };
    const auto add = [](std::vector<std::string>& v, std::string_view k) {
        if (std::find(v.begin(), v.end(), k) == v.end()) v.emplace_back(k);
    };
    for (const EffectParam& p : effectParams()) {
        if (!keys.contains(p.spec->table)) add(keys[""], p.spec->table);
        add(keys[std::string(p.spec->table)], p.spec->key);
    }
    return keys;
}

std::vector<std::pair<std::string, std::string>> aliases() {
    // the lecture's symbols first (mu among them: see allowedKeys), then the effects' short names
    std::vector<std::pair<std::string, std::string>> a = {
        {"h", "solver.h"},         {"B", "solver.B"},           {"mu", "solver.mu"},
        {"dt", "solver.dt"},       {"gamma", "solver.gamma"},   {"rho0", "solver.rho0"},
        {"spacing", "particles.spacing"}, {"kernel", "solver.kernel"}, {"boundary", "boundary.method"},
        {"method", "solver.method"},
    };
    for (const EffectParam& p : effectParams()) {
        if (p.spec->alias.empty()) continue;
        const bool known = std::any_of(a.begin(), a.end(), [&](const auto& x) { return x.first == p.spec->alias; });
        if (!known) a.emplace_back(std::string(p.spec->alias), p.spec->dottedKey());
    }
    return a;
}

bool isListTable(std::string_view key) {
    return key == "fluid" || key == "obstacle" || key == "body" || key == "emitter" || key == "drain";
}

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

std::string fmt(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string fmt(glm::vec3 v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "[%g, %g, %g]", static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z));
    return buf;
}

std::string_view typeName(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table: return "table";
        case toml::node_type::array: return "array";
        case toml::node_type::string: return "string";
        case toml::node_type::integer: return "integer";
        case toml::node_type::floating_point: return "float";
        case toml::node_type::boolean: return "boolean";
        default: return "date/time";
    }
}

std::string Reader::where(const toml::node* n) const {
    if (n) {
        const auto& src = n->source();
        if (src.path && src.path->starts_with("--set")) return *src.path;
        if (src.begin.line > 0) return label_ + ":" + std::to_string(src.begin.line);
    }
    return label_;
}

void Reader::fail(const toml::node* n, std::string_view key, const std::string& msg) const {
    throw SceneError(where(n) + ": " + std::string(key) + ": " + msg);
}

double Reader::number(const toml::table& t, std::string_view prefix, std::string_view key, double def, double lo, double hi,
                      std::string_view unit) const {
    const toml::node* n = t.get(key);
    const std::string name = dotted(prefix, key);
    if (!n) return def;
    if (!n->is_number()) fail(n, name, "must be a number (got " + std::string(typeName(*n)) + ")");
    const double v = n->value<double>().value_or(def);
    if (!(v >= lo && v <= hi))
        fail(n, name, fmt(v) + " is out of range; allowed: " + fmt(lo) + " .. " + fmt(hi) + (unit.empty() ? "" : " ") + std::string(unit));
    return v;
}

std::int64_t Reader::integer(const toml::table& t, std::string_view prefix, std::string_view key, std::int64_t def, std::int64_t lo,
                             std::int64_t hi) const {
    const toml::node* n = t.get(key);
    const std::string name = dotted(prefix, key);
    if (!n) return def;
    if (!n->is_integer()) fail(n, name, "must be an integer (got " + std::string(typeName(*n)) + ")");
    const std::int64_t v = n->value<std::int64_t>().value_or(def);
    if (v < lo || v > hi) fail(n, name, std::to_string(v) + " is out of range; allowed: " + std::to_string(lo) + " .. " + std::to_string(hi));
    return v;
}

bool Reader::boolean(const toml::table& t, std::string_view prefix, std::string_view key, bool def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(n, dotted(prefix, key), "must be true or false (got " + std::string(typeName(*n)) + ")");
    return n->value<bool>().value_or(def);
}

std::string Reader::string(const toml::table& t, std::string_view prefix, std::string_view key, std::string def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (!n->is_string()) fail(n, dotted(prefix, key), "must be a string (got " + std::string(typeName(*n)) + ")");
    return n->value<std::string>().value_or(def);
}

std::string Reader::choice(const toml::table& t, std::string_view prefix, std::string_view key, const std::string& def,
                           const std::vector<std::string>& choices) const {
    std::string v = string(t, prefix, key, def);
    if (std::find(choices.begin(), choices.end(), v) == choices.end())
        fail(t.get(key), dotted(prefix, key), "'" + v + "' is not known; allowed: " + join(choices));
    return v;
}

glm::vec3 Reader::vec3(const toml::table& t, std::string_view prefix, std::string_view key, glm::vec3 def, float bound,
                       bool required) const {
    const toml::node* n = t.get(key);
    const std::string name = dotted(prefix, key);
    if (!n) {
        if (required) fail(&t, name, "is required (three numbers, e.g. [0.0, 0.0, 0.0])");
        return def;
    }
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3 || !std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_number(); }))
        fail(n, name, "must be an array of three numbers, e.g. [0.0, 0.0, 0.0]");
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
        const double c = (*a)[static_cast<std::size_t>(i)].value<double>().value_or(0.0);
        if (!(std::abs(c) <= bound)) fail(n, name, "component " + fmt(c) + " is out of range; allowed: -" + fmt(bound) + " .. " + fmt(bound));
        v[i] = static_cast<float>(c);
    }
    return v;
}

void Reader::checkKeys(const toml::table& t, const std::string& tableKey, std::string_view prefix) const {
    const auto keys = allowedKeys();
    const auto& allowed = keys.at(tableKey);
    for (auto&& [k, v] : t) {
        if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
            const toml::node* at = &v;
            throw SceneError(where(at) + ": " + dotted(prefix, k.str()) + ": unknown key; allowed" +
                             (prefix.empty() ? "" : " in [" + std::string(prefix) + "]") + ": " + join(allowed));
        }
    }
}

const toml::table* Reader::table(const toml::table& root, std::string_view key) const {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(n, key, "must be a table ([" + std::string(key) + "])");
    return n->as_table();
}

}  // namespace sph::scenefile
