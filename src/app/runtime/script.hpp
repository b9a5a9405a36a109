#pragma once
// Scripted input (--script FILE): timed events that drive the interactive path without a person, in the
// window and in headless runs, so a teacher can replay a demo and the tests can push the fluid.
//
// The file is TOML, a list of [[event]] tables, each at a simulated time:
//   [[event]]
//   time = 0.5                     # s of simulated time; events run in time order
//   pointer = "push"               # "push" | "pull" | "release": the mouse force (Ctrl + drag)
//   screen = [0.5, 0.45]           # where the cursor is, as fractions of the 3D view (x right, y down)
//   # or ray = [ox, oy, oz, dx, dy, dz]: the cursor's ray in scene coordinates
//   radius = 0.12                  # optional: the force's reach, m, and strength, m/s^2
//   strength = 40
//   [[event]]
//   time = 1.0
//   key = "X"                      # a key as the window has it: Left Right Up Down G X R P space S V Tab Esc N
//   [[event]]
//   time = 1.5
//   set = "solver.mu=2.0"          # a live change, as --set (solver, dfsph, pbf, boundary, effects)
//   [[event]]
//   time = 2.0
//   drag = 0                       # obstacle index (Shift + drag)
//   to = [0.6, 0.2, 0.1]           # where to move it (at most kDragSpeed); or release = true
//   [[event]]
//   time = 2.5
//   inspect = 300                  # follow fluid particle 300 (as --inspect, a click); -1 stops
// A bad file is refused before the run with its line and the allowed values (exit 2).

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "app/ui/panel.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

namespace sph::app {

struct ScriptEvent {
    enum class Kind { Pointer, Key, Set, Drag, Inspect };
    enum class Gesture { Push, Pull, Release };
    double time_s = 0.0;
    int line = 0;
    Kind kind = Kind::Key;
    // pointer
    Gesture gesture = Gesture::Release;
    std::optional<Ray> ray;
    std::optional<glm::vec2> screen;
    std::optional<float> radius_m, strength;
    // key
    std::string key;
    // set: the scene's parameters and effects with every set so far
    std::string set;
    SolverParams params;
    std::vector<Effect> effects;
    // drag
    int obstacle = -1;
    std::optional<glm::vec3> to;
    // inspect: the particle to follow, nullopt to stop
    std::optional<std::uint32_t> particle;
};

/// Reads and checks a script for `scene` (which was loaded with `sets`). Throws SceneError naming the
/// file, the line and the key.
[[nodiscard]] std::vector<ScriptEvent> loadScript(const std::filesystem::path& file, const Scene& scene,
                                                  const std::vector<std::string>& sets);


/// What a script event acts on: the window and a headless run each implement it, so that every event
/// means the same in both (runDueEvents dispatches them).
class ScriptTarget {
public:
    virtual ~ScriptTarget() = default;
    /// The ray through the event's screen position in this front end's view (events with `screen`).
    [[nodiscard]] virtual Ray screenRay(glm::vec2 screen) = 0;
    /// A play command (the mouse force, an obstacle drag) for the solver.
    virtual void runCommand(std::function<void(Solver&)> command) = 0;
    /// A key, as the window has it (runtime/keys.hpp).
    virtual void key(const std::string& name) = 0;
    /// A live change: the parameters and effects with every set so far (the player's tilt kept).
    virtual void set(const SolverParams& params, const std::vector<Effect>& effects) = 0;
    /// Follows a particle (nullopt: stops).
    virtual void inspect(std::optional<std::uint32_t> particle) = 0;
    /// The player's settings the events update (the mouse force's reach and strength, the tilt).
    virtual PlaySettings& playSettings() = 0;
};
/// Runs the events from index `next` on whose time has come by `time_s` (to 1e-9 s); returns the index
/// of the first event not run yet.
std::size_t runDueEvents(const std::vector<ScriptEvent>& events, std::size_t next, double time_s, ScriptTarget& target);

/// What a play key does to the player's settings: arrows tilt by 5 degrees (up to kMaxTiltDeg), G
/// levels the tank, X asks for a shake. Returns true if the key is a play key.
struct PlayKeyResult {
    bool tilted = false, shake = false;
};
bool playKey(const std::string& key, PlaySettings& play, SolverParams& params, PlayKeyResult& result);

/// What a pointer or drag event does to the solver (`ray`: the event's, resolved from its screen
/// position by the caller's camera); the window queues it on the solver thread, headless runs call it.
/// Updates the player's reach and strength from the event.
[[nodiscard]] std::function<void(Solver&)> playCommand(const ScriptEvent& e, const Ray& ray, PlaySettings& play);
/// The parameters a set event asks for, with the player's tilt kept.
[[nodiscard]] SolverParams paramsForSet(const ScriptEvent& e, PlaySettings& play);

/// The mouse force an event (or a drag gesture) asks for along `ray`.
[[nodiscard]] PointerForce pointerFor(const Ray& ray, bool pull, const PlaySettings& play);

/// The point a drag moves an obstacle to: where `ray` meets the plane through `grab` facing `forward`.
[[nodiscard]] glm::vec3 dragPoint(const Ray& ray, glm::vec3 grab, glm::vec3 forward);

/// The first obstacle (index) the ray hits among draggable ones in the snapshot, and where; -1 if none.
[[nodiscard]] int pickObstacle(const Snapshot& s, const Ray& ray, const std::vector<bool>& draggable, glm::vec3& hit);

}  // namespace sph::app
