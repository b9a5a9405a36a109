// A scene's elements: [[obstacle]] and [[body]] (a shape with a pose; play/solids.hpp), [[emitter]],
// [[drain]] (play/sources.hpp) and [motion] (play/interaction.hpp). Each is checked where it is read:
// inside the domain, sampled within the lattice budget, its keys in range.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vector_relational.hpp>

#include "sim/boundary/wall_samples.hpp"
#include "sim/scene/reading.hpp"

namespace sph::scenefile {

namespace {

/// The most lattice points a solid's sampling may walk, and the widest nozzle, in spacings.
constexpr double kMaxSolidLattice = 8e6;
constexpr float kMaxNozzleSpacings = 100.0f;

/// The shape keys of an [[obstacle]] or [[body]]: shape, size (box, full extents), radius (sphere), file
/// and scale (mesh, an OBJ file relative to the scene file's folder).
Shape readShape(const Reader& r, const toml::table& t, const std::string& prefix, const std::filesystem::path& dir, float spacing) {
    const std::string kind = r.choice(t, prefix, "shape", "box", {"box", "sphere", "mesh"});
    const auto reject = [&](std::initializer_list<const char*> keys) {
        for (const char* k : keys)
            if (t.get(k))
                r.fail(t.get(k), prefix + "." + k,
                       "does not apply to shape = \"" + kind + "\" (box: size; sphere: radius; mesh: file, scale)");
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

/// Reads the elements of one scene: what every element's reading shares.
class ElementReader {
public:
    ElementReader(const Reader& r, const toml::table& root, Scene& s)
        : r(r),
          root(root),
          s(s),
          p(s.params),
          dir(std::filesystem::path(r.label()).parent_path()),
          tol(1e-5f * (s.domain.max - s.domain.min)),
          layers(p.boundaryLayers > 0 ? p.boundaryLayers : defaultWallLayers(p.kernel, p.h, p.spacing)) {}

    /// Calls f(table, prefix) for each [[key]] entry, its keys checked.
    template <class F>
    void each(const char* key, F&& f) const {
        const toml::node* n = root.get(key);
        if (!n) return;
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) r.fail(n, key, std::string("must be a list of [[") + key + "]] tables");
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::table& t = *(*a)[i].as_table();
            const std::string prefix = std::string(key) + "." + std::to_string(i);
            r.checkKeys(t, key, prefix);
            f(t, prefix);
        }
    }
    [[nodiscard]] bool inside(glm::vec3 x) const {
        return glm::all(glm::greaterThanEqual(x, s.domain.min - tol)) && glm::all(glm::lessThanEqual(x, s.domain.max + tol));
    }
    [[nodiscard]] std::string outsideText(glm::vec3 x) const {
        return fmt(x) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max);
    }
    /// Checks that the shape's sampling stays within the lattice budget and leaves samples.
    void sampled(const toml::table& t, const std::string& prefix, const Shape& sh) const;
    void obstacle(const toml::table& t, const std::string& prefix) const;
    std::vector<PathPoint> path(const toml::table& t, const std::string& prefix) const;
    void body(const toml::table& t, const std::string& prefix) const;
    void emitter(const toml::table& t, const std::string& prefix) const;
    void drain(const toml::table& t, const std::string& prefix) const;
    void motion() const;

private:
    const Reader& r;
    const toml::table& root;
    Scene& s;
    const SolverParams& p;
    std::filesystem::path dir;
    glm::vec3 tol;
    int layers;
};

void ElementReader::sampled(const toml::table& t, const std::string& prefix, const Shape& sh) const {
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
        std::snprintf(b, sizeof b,
                      "the %s spans about %.3g lattice points at spacing %g m; allowed: at most %.0f (a smaller shape or a larger spacing)",
                      std::string(sh.kindName()).c_str(), points, static_cast<double>(p.spacing), kMaxSolidLattice);
        r.fail(&t, prefix, b);
    }
    try {
        (void)sampleShape(sh, p.spacing, layers);
    } catch (const std::exception& e) {
        r.fail(&t, prefix, std::string(e.what()) + "; allowed: a shape at least one spacing thick, or a smaller particles.spacing");
    }
}

void ElementReader::obstacle(const toml::table& t, const std::string& prefix) const {
    ObstacleSpec o;
    o.name = r.string(t, prefix, "name", prefix);
    o.shape = readShape(r, t, prefix, dir, p.spacing);
    o.position = r.vec3(t, prefix, "center", 0.5f * (s.domain.min + s.domain.max), 1e3f);
    o.orientation = readRotation(r, t, prefix);
    o.loop = r.boolean(t, prefix, "loop", true);
    o.draggable = r.boolean(t, prefix, "draggable", true);
    o.path = path(t, prefix);
    if (!inside(o.position))
        r.fail(t.get("center") ? t.get("center") : &t, prefix + ".center",
               fmt(o.position) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max));
    sampled(t, prefix, o.shape);
    s.obstacles.push_back(std::move(o));
}

std::vector<PathPoint> ElementReader::path(const toml::table& t, const std::string& prefix) const {
    std::vector<PathPoint> path;
    const toml::node* pn = t.get("path");
    if (!pn) return path;
    const toml::array* pa = pn->as_array();
    const std::string msg =
        "must be a list of [t, x, y, z] waypoints (seconds, metres) with increasing t, e.g. [[0, 0, 0, 0.2], [2, 0.3, 0, 0.2]]";
    if (!pa || pa->size() < 2) r.fail(pn, prefix + ".path", msg);
    for (const toml::node& e : *pa) {
        const toml::array* w = e.as_array();
        if (!w || w->size() != 4 || !std::all_of(w->begin(), w->end(), [](const toml::node& x) { return x.is_number(); }))
            r.fail(pn, prefix + ".path", msg);
        PathPoint pt;
        pt.time_s = static_cast<float>((*w)[0].value<double>().value_or(0.0));
        for (int c = 0; c < 3; ++c)
            pt.position[c] = static_cast<float>((*w)[static_cast<std::size_t>(c) + 1].value<double>().value_or(0.0));
        if (!path.empty() && !(pt.time_s > path.back().time_s))
            r.fail(pn, prefix + ".path", msg + " (t " + fmt(pt.time_s) + " after " + fmt(path.back().time_s) + ")");
        if (!(pt.time_s >= 0.0f && pt.time_s <= 1e6f)) r.fail(pn, prefix + ".path", msg + " (t in 0 .. 1e6 s)");
        if (!inside(pt.position))
            r.fail(pn, prefix + ".path",
                   "waypoint " + fmt(pt.position) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max));
        path.push_back(pt);
    }
    return path;
}

void ElementReader::body(const toml::table& t, const std::string& prefix) const {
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
                   "the body reaches " + fmt(x) + ", outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max) +
                       "; allowed: a body wholly inside");
    }
    sampled(t, prefix, b.shape);
    s.bodies.push_back(std::move(b));
}

void ElementReader::emitter(const toml::table& t, const std::string& prefix) const {
    EmitterSpec e;
    e.position = r.vec3(t, prefix, "position", {}, 1e3f, true);
    e.direction = r.vec3(t, prefix, "direction", e.direction, 1e3f);
    if (!(glm::length(e.direction) > 1e-6f)) r.fail(t.get("direction"), prefix + ".direction", "must not be zero");
    e.direction = glm::normalize(e.direction);
    e.speed = static_cast<float>(r.number(t, prefix, "speed", e.speed, 0.01, 20.0, "m/s"));
    e.radius = static_cast<float>(r.number(t, prefix, "radius", e.radius, 1e-3, 1.0, "m"));
    if (e.radius > kMaxNozzleSpacings * p.spacing)
        r.fail(t.get("radius"), prefix + ".radius",
               fmt(e.radius) + " m is " + fmt(e.radius / p.spacing) + " spacings; allowed: at most " + fmt(kMaxNozzleSpacings) +
                   " spacings (" + fmt(kMaxNozzleSpacings * p.spacing) + " m)");
    e.rate = static_cast<float>(r.number(t, prefix, "rate", 0.0, 0.0, 1e7, "particles/s (0: the nozzle's full flow)"));
    e.start_s = static_cast<float>(r.number(t, prefix, "start", 0.0, 0.0, 1e6, "s"));
    e.stop_s = static_cast<float>(r.number(t, prefix, "stop", 1e6, 0.0, 1e6, "s"));
    if (!(e.stop_s > e.start_s)) r.fail(t.get("stop"), prefix + ".stop", "must be after " + prefix + ".start (" + fmt(e.start_s) + " s)");
    if (!inside(e.position))
        r.fail(t.get("position"), prefix + ".position",
               fmt(e.position) + " lies outside the domain " + fmt(s.domain.min) + " .. " + fmt(s.domain.max));
    s.emitters.push_back(e);
}

void ElementReader::drain(const toml::table& t, const std::string& prefix) const {
    DrainSpec d;
    d.box.min = r.vec3(t, prefix, "min", {}, 1e3f, true);
    d.box.max = r.vec3(t, prefix, "max", {}, 1e3f, true);
    for (int k = 0; k < 3; ++k)
        if (!(d.box.max[k] > d.box.min[k])) r.fail(t.get("max"), prefix + ".max", "must exceed " + prefix + ".min on every axis");
    s.drains.push_back(d);
}

void ElementReader::motion() const {
    const toml::table* t = r.table(root, "motion");
    if (!t) return;
    r.checkKeys(*t, "motion", "motion");
    s.motion.amplitude_m = static_cast<float>(r.number(*t, "motion", "amplitude", 0.0, 0.0, 1.0, "m"));
    s.motion.frequency_hz = static_cast<float>(r.number(*t, "motion", "frequency", 0.0, 0.0, 50.0, "Hz"));
    s.motion.axis = r.vec3(*t, "motion", "axis", s.motion.axis, 1e3f);
    if (!(glm::length(s.motion.axis) > 1e-6f)) r.fail(t->get("axis"), "motion.axis", "must not be zero");
    s.motion.axis = glm::normalize(s.motion.axis);
}

}  // namespace

void readElements(const Reader& r, const toml::table& root, Scene& s) {
    const ElementReader er(r, root, s);
    er.each("obstacle", [&](const toml::table& t, const std::string& prefix) { er.obstacle(t, prefix); });
    er.each("body", [&](const toml::table& t, const std::string& prefix) { er.body(t, prefix); });
    er.each("emitter", [&](const toml::table& t, const std::string& prefix) { er.emitter(t, prefix); });
    er.each("drain", [&](const toml::table& t, const std::string& prefix) { er.drain(t, prefix); });
    er.motion();
    if (!s.obstacles.empty() || !s.bodies.empty()) {
        const char* what = !s.obstacles.empty() ? "obstacle" : "body";
        if (s.params.boundary != BoundaryMethod::Particles || !contains(s.effects, Effect::Pressure))
            throw SceneError(r.label() + ": " + what +
                             ": obstacles and bodies are sampled as wall particles; allowed only with "
                             "boundary.method = \"particles\" and the pressure effect");
    }
}

}  // namespace sph::scenefile
