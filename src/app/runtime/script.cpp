#include "app/runtime/script.hpp"

#include "app/runtime/keys.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <glm/geometric.hpp>
#include <toml++/toml.h>

namespace sph::app {

namespace {

std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

/// The keys a script may press: the play keys first (what scripts mostly use), then the window's others.
std::string scriptKeyNames() {
    std::vector<Key> play, other;
    for (const KeyName& k : keyTable()) (k.play ? play : other).push_back(k.key);
    return keyNameList(play) + ", " + keyNameList(other);
}

}  // namespace

std::size_t runDueEvents(const std::vector<ScriptEvent>& events, std::size_t next, double time_s, ScriptTarget& target) {
    for (; next < events.size() && events[next].time_s <= time_s + 1e-9; ++next) {
        const ScriptEvent& e = events[next];
        switch (e.kind) {
            case ScriptEvent::Kind::Pointer:
            case ScriptEvent::Kind::Drag: {
                const Ray ray = e.screen ? target.screenRay(*e.screen) : e.ray.value_or(Ray{});
                target.runCommand(playCommand(e, ray, target.playSettings()));
                break;
            }
            case ScriptEvent::Kind::Key: target.key(e.key); break;
            case ScriptEvent::Kind::Set: target.set(paramsForSet(e, target.playSettings()), e.effects); break;
            case ScriptEvent::Kind::Inspect: target.inspect(e.particle); break;
        }
    }
    return next;
}

bool playKey(const std::string& key, PlaySettings& play, SolverParams& params, PlayKeyResult& result) {
    constexpr float kStep = 5.0f;
    const auto tilt = [&](float& angle, float by) {
        angle = std::clamp(angle + by, -kMaxTiltDeg, kMaxTiltDeg);
        result.tilted = applyTilt(play, params) || result.tilted;
    };
    if (key == "Left") tilt(play.tiltY_deg, -kStep);
    else if (key == "Right") tilt(play.tiltY_deg, kStep);
    else if (key == "Up") tilt(play.tiltX_deg, -kStep);
    else if (key == "Down") tilt(play.tiltX_deg, kStep);
    else if (key == "G") {
        play.tiltX_deg = play.tiltY_deg = 0.0f;
        result.tilted = applyTilt(play, params) || result.tilted;
    } else if (key == "X") {
        result.shake = true;
    } else {
        return false;
    }
    return true;
}

PointerForce pointerFor(const Ray& ray, bool pull, const PlaySettings& play) {
    PointerForce p;
    p.origin = ray.origin;
    p.direction = ray.direction;
    p.radius_m = play.pointerRadius_m;
    p.strength = pull ? -play.pointerStrength : play.pointerStrength;
    return p;
}

std::function<void(Solver&)> playCommand(const ScriptEvent& e, const Ray& ray, PlaySettings& play) {
    if (e.kind == ScriptEvent::Kind::Drag) {
        const std::size_t k = static_cast<std::size_t>(e.obstacle);
        if (e.to) {
            const glm::vec3 to = *e.to;
            return [k, to](Solver& s) { s.dragObstacle(k, to); };
        }
        return [k](Solver& s) { s.releaseObstacle(k); };
    }
    if (e.gesture == ScriptEvent::Gesture::Release) return [](Solver& s) { s.setPointer(std::nullopt); };
    if (e.radius_m) play.pointerRadius_m = *e.radius_m;
    if (e.strength) play.pointerStrength = *e.strength;
    const PointerForce p = pointerFor(ray, e.gesture == ScriptEvent::Gesture::Pull, play);
    return [p](Solver& s) { s.setPointer(p); };
}

SolverParams paramsForSet(const ScriptEvent& e, PlaySettings& play) {
    SolverParams p = e.params;  // the scene with every set so far
    play.gravity = glm::length(e.params.gravity);
    if (play.tiltX_deg != 0.0f || play.tiltY_deg != 0.0f) applyTilt(play, p);
    return p;
}

glm::vec3 dragPoint(const Ray& ray, glm::vec3 grab, glm::vec3 forward) {
    const float den = glm::dot(ray.direction, forward);
    if (std::abs(den) < 1e-6f) return grab;
    const float t = glm::dot(grab - ray.origin, forward) / den;
    return ray.origin + std::max(t, 0.0f) * ray.direction;
}

int pickObstacle(const Snapshot& s, const Ray& ray, const std::vector<bool>& draggable, glm::vec3& hit) {
    if (!s.solidMeshes) return -1;
    int best = -1;
    float bestT = std::numeric_limits<float>::max();
    for (std::size_t k = 0; k < s.solids.size() && k < s.solidMeshes->size(); ++k) {
        if (s.solids[k].body || k >= draggable.size() || !draggable[k]) continue;
        const TriangleMesh& m = (*s.solidMeshes)[k];
        for (const auto& tri : m.triangles) {
            // Moeller & Trumbore 1997
            const glm::vec3 a = s.solids[k].position + s.solids[k].orientation * m.vertices[tri[0]];
            const glm::vec3 b = s.solids[k].position + s.solids[k].orientation * m.vertices[tri[1]];
            const glm::vec3 c = s.solids[k].position + s.solids[k].orientation * m.vertices[tri[2]];
            const glm::vec3 e1 = b - a, e2 = c - a, p = glm::cross(ray.direction, e2);
            const float det = glm::dot(e1, p);
            if (std::abs(det) < 1e-12f) continue;
            const glm::vec3 tv = ray.origin - a;
            const float u = glm::dot(tv, p) / det;
            if (u < 0.0f || u > 1.0f) continue;
            const glm::vec3 q = glm::cross(tv, e1);
            const float v = glm::dot(ray.direction, q) / det;
            if (v < 0.0f || u + v > 1.0f) continue;
            const float t = glm::dot(e2, q) / det;
            if (t > 0.0f && t < bestT) {
                bestT = t;
                best = static_cast<int>(k);
            }
        }
    }
    if (best >= 0) hit = ray.origin + bestT * ray.direction;
    return best;
}

namespace {

/// Reads one [[event]] table into a ScriptEvent, each failure naming the file, the line and the key.
class EventReader {
public:
    EventReader(const std::string& label, const toml::table& t, std::size_t index, const Scene& scene, std::vector<std::string>& cumulative)
        : label_(label), t_(t), name_("event." + std::to_string(index)), scene_(scene), cumulative_(cumulative) {}

    ScriptEvent read() {
        static const std::vector<std::string> allowed = {"time", "pointer", "screen", "ray",  "radius",  "strength",
                                                         "key",  "set",     "drag",   "to",   "release", "inspect"};
        for (auto&& [k, v] : t_)
            if (std::find(allowed.begin(), allowed.end(), std::string(k.str())) == allowed.end())
                fail(&v, std::string(k.str()), "unknown key; allowed: " + join(allowed));
        ScriptEvent e;
        e.line = lineOf(&t_);
        const auto when = number("time", 0.0, 1e6);
        if (!when) fail(&t_, "time", "is required (simulated seconds)");
        e.time_s = *when;
        const int kinds = (t_.get("pointer") ? 1 : 0) + (t_.get("key") ? 1 : 0) + (t_.get("set") ? 1 : 0) + (t_.get("drag") ? 1 : 0) +
                          (t_.get("inspect") ? 1 : 0);
        if (kinds != 1) fail(&t_, "", "needs exactly one of pointer, key, set, drag, inspect");
        if (const toml::node* n = t_.get("pointer")) pointer(n, e);
        else if (const toml::node* k = t_.get("key")) key(k, e);
        else if (const toml::node* st = t_.get("set")) set(st, e);
        else if (const toml::node* in = t_.get("inspect")) inspect(in, e);
        else if (const toml::node* d = t_.get("drag")) drag(d, e);
        return e;
    }

    static int lineOf(const toml::node* n) { return n ? static_cast<int>(n->source().begin.line) : 0; }

private:
    [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& why) const {
        throw SceneError(label_ + ":" + std::to_string(lineOf(n ? n : &t_)) + ": " + name_ + (key.empty() ? "" : "." + key) + ": " + why);
    }

    std::optional<double> number(const char* key, double lo, double hi) const {
        const toml::node* n = t_.get(key);
        if (!n) return std::nullopt;
        const auto v = n->value<double>();
        if (!v || !(*v >= lo && *v <= hi)) {
            std::ostringstream o;
            o << "must be a number in " << lo << " .. " << hi;
            fail(n, key, o.str());
        }
        return v;
    }

    std::optional<std::vector<float>> vector(const char* key, std::size_t size, double bound) const {
        const toml::node* n = t_.get(key);
        if (!n) return std::nullopt;
        const toml::array* a = n->as_array();
        std::vector<float> out;
        if (a && a->size() == size)
            for (const toml::node& x : *a)
                if (auto v = x.value<double>(); v && std::abs(*v) <= bound) out.push_back(static_cast<float>(*v));
        if (out.size() != size) fail(n, key, "must be an array of " + std::to_string(size) + " numbers");
        return out;
    }

    void pointer(const toml::node* n, ScriptEvent& e) const {
        e.kind = ScriptEvent::Kind::Pointer;
        const std::string g = n->value<std::string>().value_or("");
        if (g == "push") e.gesture = ScriptEvent::Gesture::Push;
        else if (g == "pull") e.gesture = ScriptEvent::Gesture::Pull;
        else if (g == "release") e.gesture = ScriptEvent::Gesture::Release;
        else fail(n, "pointer", "'" + g + "' is not known; allowed: push, pull, release");
        if (auto r = vector("ray", 6, 1e4)) {
            const glm::vec3 d((*r)[3], (*r)[4], (*r)[5]);
            if (!(glm::length(d) > 1e-6f)) fail(t_.get("ray"), "ray", "its direction must not be zero");
            e.ray = Ray{{(*r)[0], (*r)[1], (*r)[2]}, glm::normalize(d)};
        }
        if (auto sc = vector("screen", 2, 1.0)) {
            if ((*sc)[0] < 0.0f || (*sc)[1] < 0.0f) fail(t_.get("screen"), "screen", "fractions of the view: 0 .. 1");
            e.screen = glm::vec2((*sc)[0], (*sc)[1]);
        }
        if (e.gesture != ScriptEvent::Gesture::Release && !e.ray && !e.screen)
            fail(&t_, "screen", "a push or pull needs screen = [u, v] or ray = [ox, oy, oz, dx, dy, dz]");
        if (auto r = number("radius", 0.01, 2.0)) e.radius_m = static_cast<float>(*r);
        if (auto st = number("strength", 0.0, 1000.0)) e.strength = static_cast<float>(*st);
    }

    void key(const toml::node* n, ScriptEvent& e) const {
        e.kind = ScriptEvent::Kind::Key;
        e.key = n->value<std::string>().value_or("");
        if (!keyFromName(e.key)) fail(n, "key", "'" + e.key + "' is not known; allowed: " + scriptKeyNames());
    }

    /// A live change: the scene with every set so far, which must keep its particle set.
    void set(const toml::node* n, ScriptEvent& e) const {
        e.kind = ScriptEvent::Kind::Set;
        e.set = n->value<std::string>().value_or("");
        cumulative_.push_back(e.set);
        Scene next;
        try {
            next = loadScene(scene_.file, cumulative_);
        } catch (const SceneError& err) {
            fail(n, "set", err.what());
        }
        const Scene& s = scene_;
        const bool same = next.params.spacing == s.params.spacing && next.blocks.size() == s.blocks.size() && next.domain.min == s.domain.min &&
                          next.domain.max == s.domain.max && next.obstacles.size() == s.obstacles.size() &&
                          next.bodies.size() == s.bodies.size() && next.emitters.size() == s.emitters.size() &&
                          next.drains.size() == s.drains.size() && next.particleCount() == s.particleCount();
        if (!same) fail(n, "set", "'" + e.set + "' changes the particle set; allowed live: solver, dfsph, pbf, boundary and effects keys");
        e.params = next.params;
        e.effects = next.effects;
    }

    void inspect(const toml::node* n, ScriptEvent& e) const {
        e.kind = ScriptEvent::Kind::Inspect;
        const auto id = n->value<std::int64_t>();
        const auto count = static_cast<std::int64_t>(scene_.particleCount());
        if (!id || *id < -1 || *id >= count) fail(n, "inspect", "allowed: a particle id from 0 to " + std::to_string(count - 1) + ", or -1 to stop");
        if (*id >= 0) e.particle = static_cast<std::uint32_t>(*id);
    }

    void drag(const toml::node* n, ScriptEvent& e) const {
        e.kind = ScriptEvent::Kind::Drag;
        const auto idx = n->value<std::int64_t>();
        if (!idx || *idx < 0 || static_cast<std::size_t>(*idx) >= scene_.obstacles.size())
            fail(n, "drag", "names no obstacle; the scene has " + std::to_string(scene_.obstacles.size()));
        e.obstacle = static_cast<int>(*idx);
        const ObstacleSpec& o = scene_.obstacles[static_cast<std::size_t>(e.obstacle)];
        if (!o.draggable || !o.path.empty()) fail(n, "drag", "obstacle " + std::to_string(e.obstacle) + " (" + o.name + ") is not draggable");
        if (auto to = vector("to", 3, 1e3)) e.to = glm::vec3((*to)[0], (*to)[1], (*to)[2]);
        const bool release = t_.get("release") && t_.get("release")->value<bool>().value_or(false);
        if (!e.to && !release) fail(&t_, "to", "a drag needs to = [x, y, z] or release = true");
    }

    const std::string& label_;
    const toml::table& t_;
    const std::string name_;
    const Scene& scene_;
    std::vector<std::string>& cumulative_;
};

}  // namespace

std::vector<ScriptEvent> loadScript(const std::filesystem::path& file, const Scene& scene, const std::vector<std::string>& sets) {
    const std::string label = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) throw SceneError(label + ": script file not found");
    toml::table root;
    try {
        root = toml::parse_file(label);
    } catch (const toml::parse_error& e) {
        throw SceneError(label + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " + std::string(e.description()));
    }
    for (auto&& [k, v] : root)
        if (k.str() != "event")
            throw SceneError(label + ":" + std::to_string(EventReader::lineOf(&v)) + ": " + std::string(k.str()) + ": unknown key; allowed: event");
    std::vector<ScriptEvent> events;
    const toml::array* list = root.get_as<toml::array>("event");
    if (!list) return events;
    if (!list->is_array_of_tables()) throw SceneError(label + ": event: must be a list of [[event]] tables");
    std::vector<std::string> cumulative = sets;
    for (std::size_t i = 0; i < list->size(); ++i) events.push_back(EventReader(label, *(*list)[i].as_table(), i, scene, cumulative).read());
    std::stable_sort(events.begin(), events.end(), [](const ScriptEvent& a, const ScriptEvent& b) { return a.time_s < b.time_s; });
    return events;
}

}  // namespace sph::app
