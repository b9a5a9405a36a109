#include "sim/scene/scene.hpp"

#include "sim/neighbors/neighborhood.hpp"

#include "sim/boundary/wall_samples.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include <glm/common.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vector_relational.hpp>
#include <toml++/toml.h>

namespace sph {

namespace {

// The keys each table may hold. An unknown key is an error that lists these.
const std::map<std::string, std::vector<std::string>, std::less<>>& allowedKeys() {
    static const std::map<std::string, std::vector<std::string>, std::less<>> keys = {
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
        {"solver", {"h", "B", "gamma", "rho0", "mu", "dt", "kernel", "eos", "clamp_negative_pressure", "gravity", "adaptive_dt", "cfl", "max_retries", "neighbor_form", "method"}},
        {"dfsph", {"tolerance_pct", "divergence_tolerance_pct", "max_iterations", "warm_start", "cfl", "max_dt"}},
        {"pbf", {"iterations", "epsilon", "scorr_k", "scorr_n", "scorr_dq", "xsph", "cfl", "max_dt"}},
        {"boundary", {"method", "restitution", "layers"}},
        {"camera", {"eye", "target", "up", "fov_deg"}},
    };
    return keys;
}

// The lecture's symbols, accepted by --set as short names.
const std::vector<std::pair<std::string, std::string>>& aliases() {
    static const std::vector<std::pair<std::string, std::string>> a = {
        {"h", "solver.h"},         {"B", "solver.B"},           {"mu", "solver.mu"},
        {"dt", "solver.dt"},       {"gamma", "solver.gamma"},   {"rho0", "solver.rho0"},
        {"spacing", "particles.spacing"}, {"kernel", "solver.kernel"}, {"boundary", "boundary.method"},
        {"method", "solver.method"},
    };
    return a;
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

/// Reads typed, range-checked values and reports problems as "<where>: <key>: <problem>; allowed: ...".
class Reader {
public:
    explicit Reader(std::string label) : label_(std::move(label)) {}

    [[nodiscard]] std::string where(const toml::node* n) const {
        if (n) {
            const auto& src = n->source();
            if (src.path && src.path->starts_with("--set")) return *src.path;
            if (src.begin.line > 0) return label_ + ":" + std::to_string(src.begin.line);
        }
        return label_;
    }

    [[noreturn]] void fail(const toml::node* n, std::string_view key, const std::string& msg) const {
        throw SceneError(where(n) + ": " + std::string(key) + ": " + msg);
    }

    double number(const toml::table& t, std::string_view prefix, std::string_view key, double def, double lo,
                  double hi, std::string_view unit) const {
        const toml::node* n = t.get(key);
        const std::string name = dotted(prefix, key);
        if (!n) return def;
        if (!n->is_number()) fail(n, name, "must be a number (got " + std::string(typeName(*n)) + ")");
        const double v = n->value<double>().value_or(def);
        if (!(v >= lo && v <= hi))
            fail(n, name, fmt(v) + " is out of range; allowed: " + fmt(lo) + " .. " + fmt(hi) + (unit.empty() ? "" : " ") + std::string(unit));
        return v;
    }

    std::int64_t integer(const toml::table& t, std::string_view prefix, std::string_view key, std::int64_t def,
                         std::int64_t lo, std::int64_t hi) const {
        const toml::node* n = t.get(key);
        const std::string name = dotted(prefix, key);
        if (!n) return def;
        if (!n->is_integer()) fail(n, name, "must be an integer (got " + std::string(typeName(*n)) + ")");
        const std::int64_t v = n->value<std::int64_t>().value_or(def);
        if (v < lo || v > hi)
            fail(n, name, std::to_string(v) + " is out of range; allowed: " + std::to_string(lo) + " .. " + std::to_string(hi));
        return v;
    }

    bool boolean(const toml::table& t, std::string_view prefix, std::string_view key, bool def) const {
        const toml::node* n = t.get(key);
        if (!n) return def;
        if (!n->is_boolean()) fail(n, dotted(prefix, key), "must be true or false (got " + std::string(typeName(*n)) + ")");
        return n->value<bool>().value_or(def);
    }

    std::string string(const toml::table& t, std::string_view prefix, std::string_view key, std::string def) const {
        const toml::node* n = t.get(key);
        if (!n) return def;
        if (!n->is_string()) fail(n, dotted(prefix, key), "must be a string (got " + std::string(typeName(*n)) + ")");
        return n->value<std::string>().value_or(def);
    }

    /// A string that must be one of `choices`.
    std::string choice(const toml::table& t, std::string_view prefix, std::string_view key, const std::string& def,
                       const std::vector<std::string>& choices) const {
        std::string v = string(t, prefix, key, def);
        if (std::find(choices.begin(), choices.end(), v) == choices.end())
            fail(t.get(key), dotted(prefix, key), "'" + v + "' is not known; allowed: " + join(choices));
        return v;
    }

    glm::vec3 vec3(const toml::table& t, std::string_view prefix, std::string_view key, glm::vec3 def, float bound,
                   bool required = false) const {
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
            if (!(std::abs(c) <= bound))
                fail(n, name, "component " + fmt(c) + " is out of range; allowed: -" + fmt(bound) + " .. " + fmt(bound));
            v[i] = static_cast<float>(c);
        }
        return v;
    }

    /// Rejects keys of `t` that the format does not know.
    void checkKeys(const toml::table& t, const std::string& tableKey, std::string_view prefix) const {
        const auto& allowed = allowedKeys().at(tableKey);
        for (auto&& [k, v] : t) {
            if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
                const toml::node* at = &v;
                throw SceneError(where(at) + ": " + dotted(prefix, k.str()) + ": unknown key; allowed" +
                                 (prefix.empty() ? "" : " in [" + std::string(prefix) + "]") + ": " + join(allowed));
            }
        }
    }

    const toml::table* table(const toml::table& root, std::string_view key) const {
        const toml::node* n = root.get(key);
        if (!n) return nullptr;
        if (!n->is_table()) fail(n, key, "must be a table ([" + std::string(key) + "])");
        return n->as_table();
    }

    static std::string dotted(std::string_view prefix, std::string_view key) {
        return prefix.empty() ? std::string(key) : std::string(prefix) + "." + std::string(key);
    }

private:
    std::string label_;
};

/// VALUE as a TOML basic string: quotes and backslashes escaped, and control characters as \uXXXX
/// (TOML allows none in a string; a carriage return from a CRLF file made the quoted form invalid too).
std::string quoteTomlString(const std::string& s) {
    std::string q = "\"";
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            q += '\\';
            q += ch;
        } else if (c < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            q += b;
        } else {
            q += ch;
        }
    }
    return q + "\"";
}

/// Applies one --set KEY=VALUE to the parsed tree. VALUE is read as TOML (numbers, booleans, arrays,
/// quoted strings); anything that is not valid TOML is taken as a bare string, so kernel=muller works.
void applyOverride(toml::table& root, const std::string& arg) {
    const std::string label = "--set " + arg;
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
        throw SceneError(label + ": expected KEY=VALUE, e.g. --set solver.dt=0.0005 or --set B=1000");
    std::string key = arg.substr(0, eq);
    const std::string value = arg.substr(eq + 1);
    for (const auto& [alias, full] : aliases())
        if (key == alias) key = full;

    toml::table snippet;
    try {
        snippet = toml::parse("v = " + value, label);
    } catch (const toml::parse_error&) {
        try {
            snippet = toml::parse("v = " + quoteTomlString(value), label);
        } catch (const toml::parse_error& e) {  // not even text: bytes that are not UTF-8
            throw SceneError(label + ": the value is neither TOML nor text (" + std::string(e.description()) + ")");
        }
    }

    std::vector<std::string> parts;
    for (std::size_t b = 0;;) {
        const auto d = key.find('.', b);
        parts.push_back(key.substr(b, d == std::string::npos ? std::string::npos : d - b));
        if (d == std::string::npos) break;
        b = d + 1;
    }
    std::string aliasList;
    for (const auto& [a, f] : aliases()) aliasList += (aliasList.empty() ? "" : ", ") + a;
    const auto unknown = [&](const std::string& tableKey, const std::string& part) {
        const auto& allowed = allowedKeys().at(tableKey);
        throw SceneError(label + ": " + key + ": unknown key '" + part + "'; allowed" +
                         (tableKey.empty() ? "" : " in [" + tableKey + "]") + ": " + join(allowed) +
                         (tableKey.empty() ? " (or an alias: " + aliasList + ")" : ""));
    };

    toml::table* cur = &root;
    std::string tableKey;  // "" for the root, else the allowedKeys() entry of *cur
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        const auto& allowed = allowedKeys().at(tableKey);
        if (std::find(allowed.begin(), allowed.end(), part) == allowed.end()) unknown(tableKey, part);
        const bool last = i + 1 == parts.size();
        if (last) {
            cur->insert_or_assign(part, std::move(*snippet.get("v")));
            return;
        }
        if (part == "fluid" || part == "obstacle" || part == "body" || part == "emitter" || part == "drain") {
            // a list of tables: fluid.0.min, obstacle.1.center, ...
            toml::array* blocks = cur->get_as<toml::array>(part);
            const std::size_t count = blocks ? blocks->size() : 0;
            if (i + 2 >= parts.size())
                throw SceneError(label + ": " + key + ": name an entry and a key, e.g. " + part + ".0." + allowedKeys().at(part).front() + "=...");
            char* end = nullptr;
            const long idx = std::strtol(parts[i + 1].c_str(), &end, 10);
            if (parts[i + 1].empty() || *end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= count)
                throw SceneError(label + ": " + key + ": there is no " + (part == "fluid" ? std::string("fluid block") : part) + " '" + parts[i + 1] + "'; the scene has " +
                                 std::to_string(count) + (count ? " (" + part + ".0 .. " + part + "." + std::to_string(count - 1) + ")" : ""));
            cur = (*blocks)[static_cast<std::size_t>(idx)].as_table();
            if (!cur) throw SceneError(label + ": " + key + ": " + part + "." + parts[i + 1] + " is not a table");
            tableKey = part;
            ++i;
            continue;
        }
        if (!allowedKeys().contains(part)) unknown(tableKey, part);
        toml::node* child = cur->get(part);
        if (!child) child = cur->insert_or_assign(part, toml::table{}).first->second.as_table();
        if (!child->is_table()) throw SceneError(label + ": " + key + ": '" + part + "' is not a table");
        cur = child->as_table();
        tableKey = part;
    }
}

/// The most lattice points a solid's sampling may walk, and the widest nozzle, in spacings.
constexpr double kMaxSolidLattice = 8e6;
constexpr float kMaxNozzleSpacings = 100.0f;

/// The shape keys of an [[obstacle]] or [[body]]: shape, size (box, full extents), radius (sphere), file
/// and scale (mesh, an OBJ file relative to the scene file's folder).
Shape readShape(const Reader& r, const toml::table& t, const std::string& prefix, const std::filesystem::path& dir, float spacing) {
    const std::string kind = r.choice(t, prefix, "shape", "box", {"box", "sphere", "mesh"});
    const auto reject = [&](std::initializer_list<const char*> keys) {
        for (const char* k : keys)
            if (t.get(k)) r.fail(t.get(k), prefix + "." + k, "does not apply to shape = \"" + kind + "\" (box: size; sphere: radius; mesh: file, scale)");
    };
    Shape sh;
    if (kind == "box") {
        reject({"radius", "file", "scale"});
        const glm::vec3 size = r.vec3(t, prefix, "size", glm::vec3(0.1f), 100.0f);
        for (int a = 0; a < 3; ++a)
            if (!(size[a] >= 1e-3f)) r.fail(t.get("size"), prefix + ".size", "every side must be at least 0.001 m (got " + fmt(size) + ")");
        sh.kind = ShapeKind::Box;
        sh.halfExtents = 0.5f * size;
    } else if (kind == "sphere") {
        reject({"size", "file", "scale"});
        sh.kind = ShapeKind::Sphere;
        sh.radius = static_cast<float>(r.number(t, prefix, "radius", 0.1, 1e-3, 100.0, "m"));
    } else {
        reject({"size", "radius"});
        const std::string file = r.string(t, prefix, "file", "");
        if (file.empty()) r.fail(&t, prefix + ".file", "is required for shape = \"mesh\" (an OBJ file, relative to the scene file)");
        const float scale = static_cast<float>(r.number(t, prefix, "scale", 1.0, 1e-4, 1e4, ""));
        try {
            sh = meshShape(dir / file, scale, 0.5f * spacing);
        } catch (const std::exception& e) {
            r.fail(t.get("file"), prefix + ".file", e.what());
        }
    }
    return sh;
}

glm::quat readRotation(const Reader& r, const toml::table& t, const std::string& prefix) {
    const glm::vec3 deg = r.vec3(t, prefix, "rotation_deg", glm::vec3(0.0f), 3600.0f);
    return glm::quat(glm::radians(deg));  // about x, then y, then z
}

/// [[obstacle]], [[body]], [[emitter]], [[drain]] and [motion].
void readPlay(const Reader& r, const toml::table& root, Scene& s, const std::string& label) {
    const std::filesystem::path dir = std::filesystem::path(label).parent_path();
    const SolverParams& p = s.params;
    const auto list = [&](const char* key) -> const toml::array* {
        const toml::node* n = root.get(key);
        if (!n) return nullptr;
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) r.fail(n, key, std::string("must be a list of [[") + key + "]] tables");
        return a;
    };
    const glm::vec3 tol = 1e-5f * (s.domain.max - s.domain.min);
    const auto inside = [&](glm::vec3 x) { return glm::all(glm::greaterThanEqual(x, s.domain.min - tol)) && glm::all(glm::lessThanEqual(x, s.domain.max + tol)); };
    const int layers = p.boundaryLayers > 0 ? p.boundaryLayers : defaultWallLayers(p.kernel, p.h, p.spacing);
    const auto sampled = [&](const toml::table& t, const std::string& prefix, const Shape& sh) {
        // the lattice the sampling walks, before it walks it (a 100 m sphere at 0.1 mm would never end)
        double points = 0.0;
        if (sh.kind == ShapeKind::Box) {
            points = 1.0;
            for (int a = 0; a < 3; ++a) points *= std::max(1.0, std::round(2.0 * sh.halfExtents[a] / p.spacing));
        } else {
            points = std::pow(2.0 * std::ceil(sh.boundingRadius() / p.spacing) + 3.0, 3.0);
        }
        if (points > kMaxSolidLattice) {
            char b[200];
            std::snprintf(b, sizeof b, "the %s spans about %.3g lattice points at spacing %g m; allowed: at most %.0f (a smaller shape or a larger spacing)",
                          std::string(sh.kindName()).c_str(), points, static_cast<double>(p.spacing), kMaxSolidLattice);
            r.fail(&t, prefix, b);
        }
        try {
            (void)sampleShape(sh, p.spacing, layers);
        } catch (const std::exception& e) {
            r.fail(&t, prefix, std::string(e.what()) + "; allowed: a shape at least one spacing thick, or a smaller particles.spacing");
        }
    };
    if (const toml::array* a = list("obstacle")) {
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::table& t = *(*a)[i].as_table();
            const std::string prefix = "obstacle." + std::to_string(i);
            r.checkKeys(t, "obstacle", prefix);
            ObstacleSpec o;
            o.name = r.string(t, prefix, "name", prefix);
            o.shape = readShape(r, t, prefix, dir, p.spacing);
            o.position = r.vec3(t, prefix, "center", 0.5f * (s.domain.min + s.domain.max), 1e3f);
            o.orientation = readRotation(r, t, prefix);
            o.loop = r.boolean(t, prefix, "loop", true);
            o.draggable = r.boolean(t, prefix, "draggable", true);
            if (const toml::node* pn = t.get("path")) {
                const toml::array* pa = pn->as_array();
                const std::string msg = "must be a list of [t, x, y, z] waypoints (seconds, metres) with increasing t, e.g. [[0, 0, 0, 0.2], [2, 0.3, 0, 0.2]]";
                if (!pa || pa->size() < 2) r.fail(pn, prefix + ".path", msg);
                for (const toml::node& e : *pa) {
                    const toml::array* w = e.as_array();
                    if (!w || w->size() != 4 || !std::all_of(w->begin(), w->end(), [](const toml::node& x) { return x.is_number(); }))
                        r.fail(pn, prefix + ".path", msg);
                    PathPoint pt;
                    pt.time_s = static_cast<float>((*w)[0].value<double>().value_or(0.0));
                    for (int c = 0; c < 3; ++c) pt.position[c] = static_cast<float>((*w)[static_cast<std::size_t>(c) + 1].value<double>().value_or(0.0));
                    if (!o.path.empty() && !(pt.time_s > o.path.back().time_s)) r.fail(pn, prefix + ".path", msg + " (t " + fmt(pt.time_s) + " after " + fmt(o.path.back().time_s) + ")");
                    if (!(pt.time_s >= 0.0f && pt.time_s <= 1e6f)) r.fail(pn, prefix + ".path", msg + " (t in 0 .. 1e6 s)");
                    if (!inside(pt.position)) r.fail(pn, prefix + ".path", "waypoint " + fmt(pt.position) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max));
                    o.path.push_back(pt);
                }
            }
            if (!inside(o.position)) r.fail(t.get("center") ? t.get("center") : &t, prefix + ".center", fmt(o.position) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max));
            sampled(t, prefix, o.shape);
            s.obstacles.push_back(std::move(o));
        }
    }
    if (const toml::array* a = list("body")) {
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::table& t = *(*a)[i].as_table();
            const std::string prefix = "body." + std::to_string(i);
            r.checkKeys(t, "body", prefix);
            BodySpec b;
            b.name = r.string(t, prefix, "name", prefix);
            b.shape = readShape(r, t, prefix, dir, p.spacing);
            b.position = r.vec3(t, prefix, "center", 0.5f * (s.domain.min + s.domain.max), 1e3f);
            b.orientation = readRotation(r, t, prefix);
            b.density = static_cast<float>(r.number(t, prefix, "density", b.density, 1.0, 1e5, "kg/m^3"));
            b.velocity = r.vec3(t, prefix, "velocity", glm::vec3(0.0f), 100.0f);
            b.angularVelocity = r.vec3(t, prefix, "angular_velocity", glm::vec3(0.0f), 100.0f);
            b.restitution = static_cast<float>(r.number(t, prefix, "restitution", b.restitution, 0.0, 1.0, ""));
            b.friction = static_cast<float>(r.number(t, prefix, "friction", b.friction, 0.0, 10.0, ""));
            // the whole body starts inside the domain
            std::vector<glm::vec3> hull = b.shape.hullPoints();
            if (b.shape.kind == ShapeKind::Sphere)
                for (int k = 0; k < 6; ++k) {
                    glm::vec3 d(0.0f);
                    d[k / 2] = k % 2 ? b.shape.radius : -b.shape.radius;
                    hull.push_back(d);
                }
            for (const glm::vec3& h : hull) {
                const glm::vec3 x = b.position + b.orientation * h;
                if (!inside(x))
                    r.fail(t.get("center") ? t.get("center") : &t, prefix + ".center",
                           "the body reaches " + fmt(x) + ", outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max) + "; allowed: a body wholly inside");
            }
            sampled(t, prefix, b.shape);
            s.bodies.push_back(std::move(b));
        }
    }
    if (const toml::array* a = list("emitter")) {
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::table& t = *(*a)[i].as_table();
            const std::string prefix = "emitter." + std::to_string(i);
            r.checkKeys(t, "emitter", prefix);
            EmitterSpec e;
            e.position = r.vec3(t, prefix, "position", {}, 1e3f, true);
            e.direction = r.vec3(t, prefix, "direction", e.direction, 1e3f);
            if (!(glm::length(e.direction) > 1e-6f)) r.fail(t.get("direction"), prefix + ".direction", "must not be zero");
            e.direction = glm::normalize(e.direction);
            e.speed = static_cast<float>(r.number(t, prefix, "speed", e.speed, 0.01, 20.0, "m/s"));
            e.radius = static_cast<float>(r.number(t, prefix, "radius", e.radius, 1e-3, 1.0, "m"));
            if (e.radius > kMaxNozzleSpacings * p.spacing)
                r.fail(t.get("radius"), prefix + ".radius", fmt(e.radius) + " m is " + fmt(e.radius / p.spacing) + " spacings; allowed: at most " +
                                                                  fmt(kMaxNozzleSpacings) + " spacings (" + fmt(kMaxNozzleSpacings * p.spacing) + " m)");
            e.rate = static_cast<float>(r.number(t, prefix, "rate", 0.0, 0.0, 1e7, "particles/s (0: the nozzle's full flow)"));
            e.start_s = static_cast<float>(r.number(t, prefix, "start", 0.0, 0.0, 1e6, "s"));
            e.stop_s = static_cast<float>(r.number(t, prefix, "stop", 1e6, 0.0, 1e6, "s"));
            if (!(e.stop_s > e.start_s)) r.fail(t.get("stop"), prefix + ".stop", "must be after " + prefix + ".start (" + fmt(e.start_s) + " s)");
            if (!inside(e.position)) r.fail(t.get("position"), prefix + ".position", fmt(e.position) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max));
            s.emitters.push_back(e);
        }
    }
    if (const toml::array* a = list("drain")) {
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::table& t = *(*a)[i].as_table();
            const std::string prefix = "drain." + std::to_string(i);
            r.checkKeys(t, "drain", prefix);
            DrainSpec d;
            d.box.min = r.vec3(t, prefix, "min", {}, 1e3f, true);
            d.box.max = r.vec3(t, prefix, "max", {}, 1e3f, true);
            for (int k = 0; k < 3; ++k)
                if (!(d.box.max[k] > d.box.min[k])) r.fail(t.get("max"), prefix + ".max", "must exceed " + prefix + ".min on every axis");
            s.drains.push_back(d);
        }
    }
    if (const toml::table* t = r.table(root, "motion")) {
        r.checkKeys(*t, "motion", "motion");
        s.motion.amplitude_m = static_cast<float>(r.number(*t, "motion", "amplitude", 0.0, 0.0, 1.0, "m"));
        s.motion.frequency_hz = static_cast<float>(r.number(*t, "motion", "frequency", 0.0, 0.0, 50.0, "Hz"));
        s.motion.axis = r.vec3(*t, "motion", "axis", s.motion.axis, 1e3f);
        if (!(glm::length(s.motion.axis) > 1e-6f)) r.fail(t->get("axis"), "motion.axis", "must not be zero");
        s.motion.axis = glm::normalize(s.motion.axis);
    }
    if ((!s.obstacles.empty() || !s.bodies.empty())) {
        const bool pressure = std::find(s.effects.begin(), s.effects.end(), Effect::Pressure) != s.effects.end();
        const char* what = !s.obstacles.empty() ? "obstacle" : "body";
        if (p.boundary != BoundaryMethod::Particles || !pressure)
            throw SceneError(label + ": " + what + ": obstacles and bodies are sampled as wall particles; allowed only with "
                             "boundary.method = \"particles\" and the pressure effect");
    }
}

KernelKind kernelFromName(const std::string& s) {
    if (s == "muller") return KernelKind::Muller;
    if (s == "gaussian") return KernelKind::Gaussian;
    return KernelKind::CubicSpline;
}

Scene buildScene(toml::table& root, const std::string& label, const std::string& defaultName,
                 const std::vector<std::string>& overrides) {
    for (const auto& o : overrides) applyOverride(root, o);

    Reader r(label);
    r.checkKeys(root, "", "");
    Scene s;
    s.name = r.string(root, "", "name", defaultName);
    s.description = r.string(root, "", "description", "");
    // notes: the panel's "try this" lines
    if (const toml::node* n = root.get("notes")) {
        const toml::array* a = n->as_array();
        if (!a) r.fail(n, "notes", "must be an array of strings, e.g. notes = [\"raise B and watch the compression fall\"]");
        if (a->size() > kMaxNotes) r.fail(n, "notes", "has " + std::to_string(a->size()) + " lines; allowed: at most " + std::to_string(kMaxNotes));
        for (const toml::node& e : *a) {
            const auto line = e.value<std::string>();
            if (!line) r.fail(&e, "notes", "every entry must be a string");
            if (line->empty() || line->size() > kMaxNoteLength)
                r.fail(&e, "notes", "a line has " + std::to_string(line->size()) + " characters; allowed: 1 to " + std::to_string(kMaxNoteLength));
            if (std::any_of(line->begin(), line->end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
                r.fail(&e, "notes", "a line holds a control character (a newline?); write one line per entry");
            s.notes.push_back(*line);
        }
    }

    // effects
    if (const toml::node* n = root.get("effects")) {
        const toml::array* a = n->as_array();
        if (!a) r.fail(n, "effects", "must be an array of names, e.g. [\"gravity\", \"pressure\", \"viscosity\"]; known: " + knownEffectNames());
        for (const toml::node& e : *a) {
            const auto name = e.value<std::string>();
            if (!name) r.fail(n, "effects", "every entry must be a string; known: " + knownEffectNames());
            const auto eff = effectFromName(*name);
            if (!eff) r.fail(n, "effects", "unknown effect '" + *name + "'; known: " + knownEffectNames());
            if (std::find(s.effects.begin(), s.effects.end(), *eff) != s.effects.end())
                r.fail(n, "effects", "'" + *name + "' is listed twice");
            s.effects.push_back(*eff);
        }
    } else {
        throw SceneError(label + ": effects: is required, e.g. effects = [\"gravity\", \"pressure\", \"viscosity\"]; known: " + knownEffectNames());
    }

    // domain
    const toml::table* domain = r.table(root, "domain");
    if (!domain) throw SceneError(label + ": domain: is required ([domain] with min and max, metres)");
    r.checkKeys(*domain, "domain", "domain");
    s.domain.min = r.vec3(*domain, "domain", "min", {}, 1e3f, true);
    s.domain.max = r.vec3(*domain, "domain", "max", {}, 1e3f, true);
    for (int a = 0; a < 3; ++a)
        if (!(s.domain.max[a] > s.domain.min[a]))
            r.fail(domain->get("max"), "domain.max", "must exceed domain.min on every axis (min " + fmt(s.domain.min) + ", max " + fmt(s.domain.max) + ")");

    // particles
    SolverParams& p = s.params;
    if (const toml::table* t = r.table(root, "particles")) {
        r.checkKeys(*t, "particles", "particles");
        p.spacing = static_cast<float>(r.number(*t, "particles", "spacing", p.spacing, 1e-4, 1.0, "m"));
        s.maxParticles = static_cast<std::size_t>(r.integer(*t, "particles", "max_count", static_cast<std::int64_t>(s.maxParticles), 1, kParticleLimit));
        const std::string outside = r.choice(*t, "particles", "outside", "error", {"error", "drop", "clamp"});
        s.outside = outside == "error" ? OutsidePolicy::Error : (outside == "drop" ? OutsidePolicy::Drop : OutsidePolicy::Clamp);
    }

    // solver
    if (const toml::table* t = r.table(root, "solver")) {
        r.checkKeys(*t, "solver", "solver");
        p.h = static_cast<float>(r.number(*t, "solver", "h", p.h, 1e-4, 1.0, "m"));
        p.B = static_cast<float>(r.number(*t, "solver", "B", p.B, 1e-3, 1e9, "Pa"));
        p.gamma = static_cast<float>(r.number(*t, "solver", "gamma", p.gamma, 1.0, 10.0, ""));
        p.rho0 = static_cast<float>(r.number(*t, "solver", "rho0", p.rho0, 1.0, 1e5, "kg/m^3"));
        p.mu = static_cast<float>(r.number(*t, "solver", "mu", p.mu, 0.0, 1e4, "Pa s"));
        p.dt = static_cast<float>(r.number(*t, "solver", "dt", p.dt, 1e-7, 0.05, "s"));
        p.kernel = kernelFromName(r.choice(*t, "solver", "kernel", "cubic_spline", {"cubic_spline", "muller", "gaussian"}));
        p.eos = r.choice(*t, "solver", "eos", "tait", {"tait", "ideal_gas"}) == "tait" ? Eos::Tait : Eos::IdealGas;
        {
            const std::string f = r.choice(*t, "solver", "neighbor_form", "auto", {"auto", "lists", "ranges"});
            p.neighborForm = f == "lists" ? NeighborChoice::Lists : f == "ranges" ? NeighborChoice::Ranges : NeighborChoice::Auto;
        }
        p.clampNegativePressure = r.boolean(*t, "solver", "clamp_negative_pressure", p.clampNegativePressure);
        p.gravity = r.vec3(*t, "solver", "gravity", p.gravity, 1e3f);
        p.adaptiveDt = r.boolean(*t, "solver", "adaptive_dt", p.adaptiveDt);
        p.cfl = static_cast<float>(r.number(*t, "solver", "cfl", p.cfl, 0.01, 1.0, ""));
        p.maxRetries = static_cast<int>(r.integer(*t, "solver", "max_retries", p.maxRetries, 0, 30));
        const std::string m = r.choice(*t, "solver", "method", "wcsph", {"wcsph", "dfsph", "pbf"});
        p.method = m == "dfsph" ? PressureMethod::Dfsph : m == "pbf" ? PressureMethod::Pbf : PressureMethod::Wcsph;
    }
    if (const toml::table* t = r.table(root, "dfsph")) {
        r.checkKeys(*t, "dfsph", "dfsph");
        DfsphParams& d = p.dfsph;
        d.tolerancePct = static_cast<float>(r.number(*t, "dfsph", "tolerance_pct", d.tolerancePct, 1e-4, 10.0, "%"));
        d.divergenceTolerancePct =
            static_cast<float>(r.number(*t, "dfsph", "divergence_tolerance_pct", d.divergenceTolerancePct, 1e-4, 10.0, "%"));
        d.maxIterations = static_cast<int>(r.integer(*t, "dfsph", "max_iterations", d.maxIterations, 2, 1000));
        d.warmStart = r.boolean(*t, "dfsph", "warm_start", d.warmStart);
        d.cfl = static_cast<float>(r.number(*t, "dfsph", "cfl", d.cfl, 0.01, 1.0, ""));
        d.maxDt = static_cast<float>(r.number(*t, "dfsph", "max_dt", d.maxDt, 1e-6, 0.05, "s"));
    }
    if (const toml::table* t = r.table(root, "pbf")) {
        r.checkKeys(*t, "pbf", "pbf");
        PbfParams& b = p.pbf;
        b.iterations = static_cast<int>(r.integer(*t, "pbf", "iterations", b.iterations, 1, 100));
        b.epsilon = static_cast<float>(r.number(*t, "pbf", "epsilon", b.epsilon, 1e-6, 10.0, "(of the rest gradient norm)"));
        b.scorrK = static_cast<float>(r.number(*t, "pbf", "scorr_k", b.scorrK, 0.0, 1.0, ""));
        b.scorrN = static_cast<float>(r.integer(*t, "pbf", "scorr_n", static_cast<std::int64_t>(b.scorrN), 1, 15));
        b.scorrDq = static_cast<float>(r.number(*t, "pbf", "scorr_dq", b.scorrDq, 0.01, 0.9, "(of the kernel support)"));
        b.xsph = static_cast<float>(r.number(*t, "pbf", "xsph", b.xsph, 0.0, 1.0, ""));
        b.cfl = static_cast<float>(r.number(*t, "pbf", "cfl", b.cfl, 0.01, 4.0, ""));
        b.maxDt = static_cast<float>(r.number(*t, "pbf", "max_dt", b.maxDt, 1e-6, 0.05, "s"));
    }
    {
        const toml::table* t = root.get_as<toml::table>("solver");
        const toml::node* at = t && t->get("h") ? t->get("h") : static_cast<const toml::node*>(t);
        const float ratio = kernelSupport(p.kernel, p.h) / p.spacing;
        if (!(ratio >= kMinSupportSpacings && ratio <= kMaxSupportSpacings))
            r.fail(at, "solver.h",
                   "kernel support " + fmt(kernelSupport(p.kernel, p.h)) + " m (" + std::string(kernelName(p.kernel)) +
                       ", h = " + fmt(p.h) + ") is " + fmt(ratio) +
                       " particle spacings; allowed: 1.2 .. 12 spacings (spacing = " + fmt(p.spacing) + " m)");
    }

    // boundary
    if (const toml::table* t = r.table(root, "boundary")) {
        r.checkKeys(*t, "boundary", "boundary");
        p.boundary = r.choice(*t, "boundary", "method", "clamp", {"clamp", "particles"}) == "clamp" ? BoundaryMethod::Clamp : BoundaryMethod::Particles;
        p.restitution = static_cast<float>(r.number(*t, "boundary", "restitution", p.restitution, 0.0, 1.0, ""));
        p.boundaryLayers = static_cast<int>(r.integer(*t, "boundary", "layers", p.boundaryLayers, 0, 8));
    }

    // camera
    if (const toml::table* t = r.table(root, "camera")) {
        r.checkKeys(*t, "camera", "camera");
        s.camera.eye = r.vec3(*t, "camera", "eye", s.camera.eye, 1e4f);
        s.camera.target = r.vec3(*t, "camera", "target", s.camera.target, 1e4f);
        s.camera.up = r.vec3(*t, "camera", "up", s.camera.up, 1e4f);
        s.camera.fovDeg = static_cast<float>(r.number(*t, "camera", "fov_deg", s.camera.fovDeg, 10.0, 120.0, "degrees"));
    }

    // fluid blocks
    if (const toml::node* n = root.get("fluid")) {
        const toml::array* blocks = n->as_array();
        if (!blocks || !blocks->is_array_of_tables()) r.fail(n, "fluid", "must be a list of [[fluid]] tables");
        for (std::size_t i = 0; i < blocks->size(); ++i) {
            const toml::table& bt = *(*blocks)[i].as_table();
            const std::string prefix = "fluid." + std::to_string(i);
            r.checkKeys(bt, "fluid", prefix);
            FluidBlock b;
            b.min = r.vec3(bt, prefix, "min", {}, 1e3f, true);
            b.max = r.vec3(bt, prefix, "max", {}, 1e3f, true);
            b.velocity = r.vec3(bt, prefix, "velocity", {}, 1e3f);
            b.latticeScale = static_cast<float>(r.number(bt, prefix, "lattice_scale", 1.0, 0.01, 10.0, ""));
            const glm::vec3 tol = 1e-5f * (s.domain.max - s.domain.min);
            for (int a = 0; a < 3; ++a) {
                if (!(b.max[a] > b.min[a]))
                    r.fail(bt.get("max"), prefix + ".max", "must exceed " + prefix + ".min on every axis (min " + fmt(b.min) + ", max " + fmt(b.max) + ")");
                if (s.outside == OutsidePolicy::Error && (b.min[a] < s.domain.min[a] - tol[a] || b.max[a] > s.domain.max[a] + tol[a]))
                    r.fail(&bt, prefix, "block " + fmt(b.min) + " .. " + fmt(b.max) + " lies outside the domain; allowed: inside " +
                                            fmt(s.domain.min) + " .. " + fmt(s.domain.max) +
                                            " (or particles.outside = \"drop\" or \"clamp\")");
            }
            for (std::size_t k = 0; k < s.blocks.size(); ++k) {
                const FluidBlock& o = s.blocks[k];
                bool overlap = true;
                for (int a = 0; a < 3; ++a) overlap = overlap && b.min[a] < o.max[a] - tol[a] && o.min[a] < b.max[a] - tol[a];
                if (overlap) r.fail(&bt, prefix, "overlaps fluid." + std::to_string(k) + " (blocks would put particles on top of each other)");
            }
            s.blocks.push_back(b);
        }
    }

    readPlay(r, root, s, label);

    // limits that follow from several keys
    const std::size_t count = s.particleCount();
    if (count > s.maxParticles)
        throw SceneError(label + ": particles.max_count: the fluid blocks make " + std::to_string(count) +
                         " particles at spacing " + fmt(p.spacing) + " m, more than the limit of " + std::to_string(s.maxParticles) +
                         "; allowed: raise particles.max_count (at most " + std::to_string(kParticleLimit) + ") or the spacing");
    const std::size_t cells = gridCellCount(s.domain.min, s.domain.max, kernelSupport(p.kernel, p.h));
    if (cells > kMaxGridCells)
        throw SceneError(label + ": solver.h: the neighbour grid would need " + std::to_string(cells) + " cells (domain " +
                         fmt(s.domain.min) + " .. " + fmt(s.domain.max) + ", cell " + fmt(kernelSupport(p.kernel, p.h)) +
                         " m); allowed: at most " + std::to_string(kMaxGridCells) + ": use a larger h or a smaller domain");
    return s;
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
    // A fixed step beyond the explicit scheme's limits is the user's choice, but not a silent one: the
    // guard then only keeps the run finite and bounded (it halves the steps that fail), not accurate.
    if (!params.adaptiveDt && !params.incompressible()) {
        const auto has = [&](Effect e) { return std::find(effects.begin(), effects.end(), e) != effects.end(); };
        DtLimits l = dtLimits(params, kCflNumber);
        if (!has(Effect::Pressure)) l.cfl = std::numeric_limits<float>::infinity();  // only the stages that run limit dt
        if (!has(Effect::Viscosity)) l.viscous = std::numeric_limits<float>::infinity();
        const float limit = l.tightest();
        const char* which = l.cfl <= l.viscous ? "acoustic limit 0.4 h / c" : "viscous limit 0.125 h^2 rho0 / mu";
        if (params.dt > limit) {
            char b[320], times[32];
            const double ratio = params.dt / limit;
            std::snprintf(times, sizeof times, ratio < 100.0 ? "%.3g" : "%.0f", ratio);  // "12", "5920": no e-notation
            std::snprintf(b, sizeof b,
                          "solver.dt = %g ms with solver.adaptive_dt = false is %s times the %s = %.3g ms: the explicit "
                          "scheme may be unstable there (the blow-up guard then cuts steps and the flow is wrong); set "
                          "solver.adaptive_dt = true or solver.dt <= %.3g (s)",
                          1e3 * params.dt, times, which, 1e3 * limit, limit);
            warning += (warning.empty() ? "" : "; ") + std::string(b);
        }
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

std::string Scene::describe() const {
    const SolverParams& p = params;
    const float support = kernelSupport(p.kernel, p.h);
    const double mass = p.rho0 / latticeKernelSum(p.kernel, p.h, p.spacing);
    const double neighbours = 4.0 / 3.0 * std::numbers::pi * std::pow(support / p.spacing, 3.0) - 1.0;
    const float c = soundSpeed(p);
    std::ostringstream o;
    o << "scene       " << name << "  (" << file.string() << ")\n";
    if (!description.empty()) o << "            " << description << "\n";
    for (const std::string& n : notes) o << "  try this: " << n << "\n";
    o << "domain      " << fmt(domain.min) << " .. " << fmt(domain.max) << " m\n";
    o << "particles   " << particleCount() << " fluid in " << blocks.size() << " block(s), spacing " << fmt(p.spacing)
      << " m, mass " << fmt(mass) << " kg each (limit " << maxParticles << ")\n";
    o << "kernel      " << kernelName(p.kernel) << ", h = " << fmt(p.h) << " m, support " << fmt(support)
      << " m, about " << std::lround(neighbours) << " neighbours in the lattice\n";
    {
        const int lattice = latticeNeighborCount(support, p.spacing);
        const NeighborForm form = p.neighborForm == NeighborChoice::Auto ? chooseNeighborForm(support, p.spacing, p.incompressible())
                                  : p.neighborForm == NeighborChoice::Lists ? NeighborForm::Lists
                                                                            : NeighborForm::Ranges;
        // lists: offsets + one 32-bit index per pair; ranges: nine (begin, end) pairs and a count
        const double bytes = form == NeighborForm::Lists ? 4.0 * (lattice + 1) : 9.0 * 8.0 + 1.0;
        o << "neighbours  " << (form == NeighborForm::Lists ? "exact lists" : "candidate ranges") << " ("
          << neighborChoiceName(p.neighborForm);
        if (p.neighborForm == NeighborChoice::Auto)
            o << ": " << lattice << " lattice neighbours, lists below "
              << (p.incompressible() ? kListNeighborLimitIterative : kListNeighborLimit)
              << (p.incompressible() ? " for an iterative solver" : "");
        o << "), about " << std::lround(bytes) << " bytes per fluid particle at rest\n";
    }
    o << "method      " << methodName(p.method);
    if (p.method == PressureMethod::Wcsph) o << " (weakly compressible: the EOS below, an acoustic step)\n";
    else if (p.method == PressureMethod::Dfsph)
        o << " (divergence-free SPH: density tolerance " << fmt(p.dfsph.tolerancePct) << " %, divergence tolerance "
          << fmt(p.dfsph.divergenceTolerancePct) << " %, at most " << p.dfsph.maxIterations << " iterations, warm start "
          << (p.dfsph.warmStart ? "on" : "off") << ")\n";
    else
        o << " (position-based fluids: " << p.pbf.iterations << " iterations, epsilon " << fmt(p.pbf.epsilon) << ", s_corr k "
          << fmt(p.pbf.scorrK) << " n " << fmt(p.pbf.scorrN) << " dq " << fmt(p.pbf.scorrDq) << ", XSPH c " << fmt(p.pbf.xsph) << ")\n";
    o << "eos         " << eosName(p.eos) << ", B = " << fmt(p.B) << " Pa, gamma = " << fmt(p.gamma) << ", rho0 = " << fmt(p.rho0)
      << " kg/m^3, sound speed " << fmt(c) << " m/s, negative pressure " << (p.clampNegativePressure ? "clamped to 0" : "kept") << "\n";
    o << "viscosity   mu = " << fmt(p.mu) << " Pa s (nu = " << fmt(p.mu / p.rho0) << " m^2/s)\n";
    o << "gravity     " << fmt(p.gravity) << " m/s^2\n";
    if (p.incompressible()) {
        const bool d = p.method == PressureMethod::Dfsph;
        o << "time step   " << methodName(p.method) << "'s own: dt = min(" << fmt(d ? p.dfsph.maxDt : p.pbf.maxDt)
          << " s, the step in which no particle moves more than " << fmt(d ? p.dfsph.cfl : p.pbf.cfl)
          << " spacings, 0.125 h^2 / nu); solver.dt and adaptive_dt apply to wcsph\n";
    } else if (p.adaptiveDt) {
        const DtLimits l = dtLimits(p, p.cfl);
        o << "time step   adaptive: dt = min(" << fmt(p.dt) << " s, " << fmt(p.cfl) << " h / (c + v_max) <= " << fmt(l.cfl)
          << " s, 0.125 h^2 / nu = " << fmt(l.viscous) << " s, 0.25 sqrt(h / |a|_max))\n";
    } else {
        o << "time step   fixed dt <= " << fmt(p.dt) << " s; CFL hint 0.25 h / c = " << fmt(0.25 * p.h / c) << " s\n";
    }
    o << "guard       a step that goes non-finite or faster than the speed bound is retried with half the dt, up to "
      << p.maxRetries << " times in a row\n";
    o << "boundary    " << boundaryName(p.boundary);
    if (p.boundary == BoundaryMethod::Particles)
        o << ", " << (p.boundaryLayers > 0 ? p.boundaryLayers : defaultWallLayers(p.kernel, p.h, p.spacing)) << " sheet(s) of wall particles"
          << (p.boundaryLayers > 0 ? "" : " (auto: covers the support)");
    o << ", restitution " << fmt(p.restitution) << "\n";
    o << "camera      eye " << fmt(camera.eye) << ", target " << fmt(camera.target) << ", up " << fmt(camera.up)
      << ", fov " << fmt(camera.fovDeg) << " deg\n";
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        const FluidBlock& b = blocks[k];
        const float bs = p.spacing * b.latticeScale;
        const glm::ivec3 n = b.counts(bs, domain);
        const double box = static_cast<double>(b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z);
        const double water = static_cast<double>(n.x) * n.y * n.z * bs * bs * bs;
        char line[200];
        std::snprintf(line, sizeof line, "block %zu     %d x %d x %d layers, %.4g m^3 of water for a %.4g m^3 box (%+.1f %%)%s\n", k, n.x, n.y,
                      n.z, water, box, std::abs(water / box - 1.0) < 5e-4 ? 0.0 : 100.0 * (water / box - 1.0), b.latticeScale != 1.0f ? ", packed (lattice_scale)" : "");
        o << line;
    }
    const int layers = p.boundaryLayers > 0 ? p.boundaryLayers : defaultWallLayers(p.kernel, p.h, p.spacing);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const ObstacleSpec& x = obstacles[k];
        o << "obstacle " << k << "  " << x.name << ": " << x.shape.kindName() << " at " << fmt(x.position) << ", "
          << sampleShape(x.shape, p.spacing, layers).size() << " wall particles, "
          << (x.path.empty() ? (x.draggable ? "static (the player may drag it)" : "static") : "on a path of " + std::to_string(x.path.size()) + " waypoints" + (x.loop ? ", looped" : ""))
          << "\n";
    }
    for (std::size_t k = 0; k < bodies.size(); ++k) {
        const BodySpec& x = bodies[k];
        o << "body " << k << "      " << x.name << ": " << x.shape.kindName() << " at " << fmt(x.position) << ", " << fmt(x.density)
          << " kg/m^3, " << fmt(x.density * x.shape.volume()) << " kg, " << sampleShape(x.shape, p.spacing, layers).size()
          << " wall particles, two-way coupled ("
          << (x.density < p.rho0 ? "floats with " + fmt(100.0 * x.density / p.rho0) + " % of its volume under" : std::string("sinks: denser than the fluid"))
          << ")\n";
    }
    for (std::size_t k = 0; k < emitters.size(); ++k) {
        const EmitterSpec& e = emitters[k];
        const std::size_t disc = nozzleDisc(e, p.spacing).size();
        o << "emitter " << k << "   at " << fmt(e.position) << " toward " << fmt(e.direction) << ", " << fmt(e.speed) << " m/s, radius "
          << fmt(e.radius) << " m: " << disc << " particles a disc, " << fmt(disc / emitInterval(e, disc, p.spacing))
          << " particles/s, up to particles.max_count " << maxParticles << "\n";
    }
    for (std::size_t k = 0; k < drains.size(); ++k)
        o << "drain " << k << "     " << fmt(drains[k].box.min) << " .. " << fmt(drains[k].box.max) << " m: particles inside are removed each frame\n";
    if (motion.active())
        o << "motion      the tank moves " << fmt(motion.amplitude_m) << " m sin(2 pi " << fmt(motion.frequency_hz) << " Hz t) along "
          << fmt(motion.axis) << " (simulated in the tank's frame)\n";
    o << "play        mouse force, tilt and shake: only while the player uses them (the external stage)\n";
    std::string eff;
    for (Effect e : effects) eff += (eff.empty() ? "" : ", ") + std::string(effectName(e));
    o << "effects     " << (eff.empty() ? "(none)" : eff) << "\n";
    std::string st;
    for (Stage x : stagesFor(effects, PlayStages{motion.active(), !obstacles.empty() || !bodies.empty(), !emitters.empty() || !drains.empty()})) st += (st.empty() ? "" : " -> ") + std::string(stageName(x));
    o << "stages      " << st << "\n";
    return o.str();
}

Scene parseScene(std::string_view text, const std::string& label, const std::vector<std::string>& overrides) {
    toml::table root;
    try {
        root = toml::parse(text, label);
    } catch (const toml::parse_error& e) {
        throw SceneError(label + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                         ": TOML syntax error: " + std::string(e.description()));
    }
    std::string stem = std::filesystem::path(label).stem().string();
    Scene s = buildScene(root, label, stem, overrides);
    s.file = label;
    return s;
}

Scene loadScene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
    const std::string label = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
        throw SceneError(label + ": scene file not found");
    std::FILE* f = std::fopen(label.c_str(), "rb");
    if (!f) throw SceneError(label + ": cannot read the scene file");
    std::string text;
    char buf[4096];
    for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, got);
    std::fclose(f);
    return parseScene(text, label, overrides);
}

SceneError::SceneError(const std::string& message) : std::runtime_error(oneLine(message)) {}

std::string oneLine(std::string_view text) {
    std::string out;
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", c);
            out += b;
        } else out += ch;
    }
    return out;
}

std::string aliasHelp() {
    std::string s;
    for (const auto& [a, f] : aliases()) s += (s.empty() ? "" : ", ") + a + " = " + f;
    return s;
}

}  // namespace sph
