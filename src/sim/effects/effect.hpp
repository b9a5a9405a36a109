#pragma once
// The effect seam: what a scene can ask the solver to simulate (`effects = [...]`), and the one place
// where the family is listed (registry.cpp, as SPlisHSPlasH's NonPressureForceRegistration lists its
// methods and Box2D's joint.c dispatches its joints).
//
// Design. An effect is an entry of the registry: its name, what it needs the solver to compute for it
// (neighbours, density, the velocities as SoA, the particles' volumes), its parameters (each declared
// once, with table, key, unit, range, default, help text and the panel's slider), its time-step limit
// if it has one, and a factory for its pass. A step runs the scene's effects in registry order, each as
// its own stage (timed as `ms_<name>` in stats.csv). Everything that names effects reads the
// registry: the stage list, `--check`, stats.csv, the inspector's rows and arrows, inspect.csv, the
// scene keys and their checks, `--set`, the panel's sliders and their prices, the soak's actions. A new
// force effect is one file (its ForceEffect and its EffectInfo) and one line in registry.cpp; a test
// or a later module may also register one at run time, before it builds a Solver.
//
// Pressure is an entry too (a scene lists it), but it is bought behind its own seam,
// pressure/pressure_solver.hpp: WCSPH, DFSPH and PBF differ in where they act in a step, not only in
// the force they add. The external force (the mouse force and the moving tank's inertia) is an entry
// that no scene lists: it runs while the player or the scene's motion gives it work.
// Stages write accelerations into state.acceleration in the sorted order of the step; the order in
// which the effects add them is the registry's, so results do not depend on who registered what when.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/solver_params.hpp"

namespace sph {

namespace stages {
struct Context;
}

/// An effect by its place in the registry. The built-in ones are registered first, in the order a step
/// runs them; effects registered later (registerEffect) take the next values.
enum class Effect : std::uint16_t { Pressure = 0, Viscosity = 1, Gravity = 2, External = 3, Foam = 4, SurfaceTension = 5, Vorticity = 6 };

/// A solver stage: the fixed ones, then one per registered effect (stageOf).
/// `Boundary` is the domain clamp (the lecture's "keep the particles in the domain"; its stats.csv column
/// keeps the name ms_boundary). The scene elements' stages run only while they have work: `solids` with
/// [[obstacle]] or [[body]], `sources` with [[emitter]] or [[drain]].
enum class Stage : std::uint16_t { Neighbors, Density, Integrate, Boundary, Solids, Sources, FirstEffect };
[[nodiscard]] constexpr Stage stageOf(Effect e) {
    return static_cast<Stage>(static_cast<std::uint16_t>(Stage::FirstEffect) + static_cast<std::uint16_t>(e));
}
/// The effect whose stage `s` is, if it is one.
[[nodiscard]] std::optional<Effect> effectOfStage(Stage s);
/// Stages in all: the fixed ones and one per registered effect (the size of a per-stage array).
[[nodiscard]] std::size_t stageCount();
[[nodiscard]] constexpr std::size_t stageIndex(Stage s) { return static_cast<std::size_t>(s); }
/// Stage name as it appears in stats.csv (`ms_<name>`) and in `--check`.
[[nodiscard]] std::string_view stageName(Stage s);

/// What kind of value a parameter holds (all are stored as float).
enum class ParamKind { Number, Integer, Boolean, Choice };

/// The panel's slider for a parameter (it may be narrower than what a scene file allows).
struct PanelSlider {
    bool shown = true;
    float min = 0.0f, max = 1.0f;
    bool logarithmic = false;
    std::string_view format = "%.4g";  ///< ImGui format, with the unit
};

/// A parameter of an effect, declared once: the scene key, its checks, `--set`, `--check`, the panel's
/// slider and the soak's actions all read this.
struct ParamSpec {
    std::string_view table;   ///< the scene table it is read from ("solver", "surface_tension", ...)
    std::string_view key;     ///< its key there
    std::string_view alias;   ///< a short name for --set (the lecture's "mu"), or ""
    std::string_view unit;    ///< SI unit, "" if dimensionless
    std::string_view help;    ///< one line: what it does (tooltips, docs)
    ParamKind kind = ParamKind::Number;
    double min = 0.0, max = 1.0, def = 0.0;  ///< the scene file's range and the default
    std::vector<std::string_view> choices;   ///< ParamKind::Choice: the names (the value is the index)
    PanelSlider panel;
    /// Where the value lives: a named field of SolverParams (the lecture's mu), or, for nullptr, a slot
    /// of SolverParams::effectValues that registerEffect assigns.
    float SolverParams::*field = nullptr;
    int slot = -1;
    [[nodiscard]] std::string dottedKey() const { return std::string(table) + "." + std::string(key); }
    [[nodiscard]] std::string_view label() const { return alias.empty() ? key : alias; }
};
[[nodiscard]] float paramValue(const SolverParams& p, const ParamSpec& s);
void setParamValue(SolverParams& p, const ParamSpec& s, float v);
/// A parameter of an effect's own table ([foam], [surface_tension], ...), stored in a slot.
[[nodiscard]] ParamSpec tableParam(std::string_view table, std::string_view key, std::string_view unit, std::string_view help, double lo,
                                   double hi, double def, PanelSlider panel, ParamKind kind = ParamKind::Number);

/// An effect's limit on the time step (an explicit scheme's stability bound).
struct StepLimitSpec {
    std::string_view name;     ///< stats.csv's dt_limit when it binds ("viscous")
    std::string_view formula;  ///< for --check and warnings ("0.125 h^2 rho0 / mu")
    std::string_view why;      ///< the panel's notice when it lowers a fixed dt ("the viscosity needs dt <= h^2 / (8 nu)")
    int pricedBy = 0;          ///< the parameter (index into EffectInfo::params) the panel names as its price
    /// The longest stable step, s (infinity when the parameters set no limit).
    std::function<float(const SolverParams&)> dt;
};

/// What an effect reads that the solver computes only when some running effect needs it.
struct EffectNeeds {
    bool neighbors = false;   ///< the neighbour grid and lists (and with them the density stage)
    bool density = false;     ///< rho_i
    bool velocities = false;  ///< the velocities as float SoA (Work::vx, vy, vz)
    bool volumes = false;     ///< V_i = m_i / rho_i (Work::vol, from the density stage)
};

/// A pair term a pressure solver may take into its own loop over the pairs (one read of each neighbour
/// per step instead of two): a capability of the pressure solver, asked by the controller.
enum class PairTerm { None, MorrisViscosity };

/// A force effect's pass: added to the acceleration before the integration.
class ForceEffect {
public:
    virtual ~ForceEffect() = default;
    /// Sizes its own per-particle arrays for n particles (the solver calls it when the count changes).
    virtual void resize(std::size_t /*n*/) {}
    /// Permutes its kept per-particle state with the particles (new index k holds old order[k]).
    virtual void reorder(const std::vector<std::uint32_t>& /*order*/) {}
    /// Adds its acceleration to c.state.acceleration.
    virtual void addForces(stages::Context& c) = 0;
    /// Particle i's acceleration as addForces gives it, m/s^2 (the inspector; the same sums in the same order).
    [[nodiscard]] virtual glm::vec3 termOf(const stages::Context& c, std::size_t i) const = 0;
    /// The pair term a pressure solver may fuse into its pass instead of this one running (under these
    /// parameters: an implicit method fuses nothing).
    [[nodiscard]] virtual PairTerm pairTerm(const SolverParams& /*p*/) const { return PairTerm::None; }
    /// An implicit effect acts on the predicted velocities v* = v + a dt once the step's dt is known,
    /// before the pressure solver corrects them (DFSPH) and the positions move: it returns true and
    /// solveVelocities does its work (addForces then adds nothing).
    [[nodiscard]] virtual bool implicit(const SolverParams& /*p*/) const { return false; }
    virtual void solveVelocities(stages::Context& /*c*/, float /*dt*/) {}
    /// The iterations and the relative residual of its last implicit solve (stats.csv, the panel).
    struct SolveReport {
        int iterations = 0;
        float residual = 0.0f;
    };
    [[nodiscard]] virtual SolveReport lastSolve() const { return {}; }
    /// Adds, per wall sample, the reaction of what this effect's wall term did to the fluid (N): the
    /// bodies' share of it moves them (the wall friction's drag). force is indexed like the wall
    /// samples and already holds the pressure's reaction.
    virtual void addWallReactions(const stages::Context& /*c*/, std::vector<glm::vec3>& /*force*/) const {}
};

/// A one-way effect's pass: it reads the fluid after each good step (its state final: clamped, sorted,
/// its neighbours and density those of the new positions) and keeps its own state; it never writes the
/// fluid's (the foam's diffuse particles).
class StepObserver {
public:
    virtual ~StepObserver() = default;
    virtual void afterStep(const stages::Context& c, float dt) = 0;
    /// Forgets its state (a reset).
    virtual void clear() {}
};

/// How an effect is computed.
enum class EffectKind {
    Pressure,  ///< behind the PressureSolver seam (pressure/pressure_solver.hpp)
    Force,     ///< a ForceEffect
    Observer,  ///< a StepObserver: its stage runs after the step's last one
};

/// When an effect runs.
enum class EffectTrigger {
    Listed,     ///< when the scene lists it (or the panel turns it on)
    PlayInput,  ///< while a [motion], a shake or the mouse force gives it work (no scene lists it)
};

struct EffectInfo {
    std::string_view name;     ///< as scenes, stats.csv, --check and the panel name it
    std::string_view summary;  ///< one line: what it simulates, with its paper
    EffectKind kind = EffectKind::Force;
    EffectTrigger trigger = EffectTrigger::Listed;
    EffectNeeds needs;
    std::vector<ParamSpec> params;
    std::optional<StepLimitSpec> stepLimit;
    /// The speed its forces can give a particle, m/s (the blow-up guard's speed bound adds it twice, as
    /// it does the play inputs'); null for an effect that only damps or pushes as gravity does.
    std::function<float(const SolverParams&)> speedScale;
    /// WCSPH: the least stiffness B, Pa, whose EOS holds this effect's bulk stress at a compression of
    /// at most kStiffnessFloorCompression (surface tension's cohesion pulls the fluid together with
    /// about sigma / h); null for an effect without one. Below it the fluid collapses on itself and the
    /// step shrinks without bound (see wcsphStiffnessFloor).
    std::function<float(const SolverParams&)> stiffnessFloor;
    /// --check's line for it (after its name), "" for none.
    std::function<std::string(const SolverParams&)> describe;
    glm::vec3 colour{1.0f};    ///< the inspector's row and arrow (RGB, 0..1)
    std::function<std::unique_ptr<ForceEffect>()> create;  ///< EffectKind::Force
    std::function<std::unique_ptr<StepObserver>()> observe;  ///< EffectKind::Observer
};

/// The registered effects, in the order a step runs them (Effect is the index).
[[nodiscard]] const std::vector<EffectInfo>& effectRegistry();
[[nodiscard]] const EffectInfo& effectInfo(Effect e);
[[nodiscard]] inline std::size_t effectCount() { return effectRegistry().size(); }
[[nodiscard]] inline Effect effectAt(std::size_t index) { return static_cast<Effect>(index); }
/// Adds an effect after the registered ones (its stage runs after theirs) and assigns its parameters'
/// slots. Register before building any Solver or loading a scene that lists it. Throws
/// std::invalid_argument for a name already taken or a parameter key already used.
Effect registerEffect(EffectInfo info);

[[nodiscard]] std::string_view effectName(Effect e);
/// The compression at which an effect's bulk stress must be held (EffectInfo::stiffnessFloor).
inline constexpr float kStiffnessFloorCompression = 0.1f;
/// The largest of the listed effects' stiffness floors, Pa (0 if none has one). For WCSPH only: the
/// incompressible solvers hold any stress at their tolerance.
[[nodiscard]] float wcsphStiffnessFloor(const SolverParams& p, const std::vector<Effect>& effects);
/// The value of effect e's parameter `key` (0 if it has none of that name).
[[nodiscard]] float effectParamValue(const SolverParams& p, Effect e, std::string_view key);
/// A listed effect by its name (nullopt for an unknown one or one that no scene lists).
[[nodiscard]] std::optional<Effect> effectFromName(std::string_view name);
/// The effects a scene may list, sorted by name ("gravity, pressure, viscosity"): for messages.
[[nodiscard]] std::string knownEffectNames();
/// The listable effects, sorted by name (the panel's checkboxes, the soak's toggles).
[[nodiscard]] std::vector<Effect> listableEffects();
[[nodiscard]] bool contains(const std::vector<Effect>& effects, Effect e);

/// Every registered parameter with the effect it belongs to (the scene reader, --set, the soak).
struct EffectParam {
    Effect effect;
    const ParamSpec* spec;
};
[[nodiscard]] std::vector<EffectParam> effectParams();

/// The scene elements' and the player's stages that have work now.
struct PlayStages {
    bool external = false;  ///< a [motion], a shake or the mouse force
    bool solids = false;    ///< obstacles or bodies
    bool sources = false;   ///< emitters or drains
};
/// What the running effects need, together.
[[nodiscard]] EffectNeeds needsOf(const std::vector<Effect>& running);
/// The effects that run: the listed ones, in registry order, and those the play inputs trigger.
[[nodiscard]] std::vector<Effect> runningEffects(const std::vector<Effect>& listed, PlayStages play);
/// The stages a step runs, in order: neighbours and density when an effect needs them, the force
/// effects' stages (registry order), integrate, solids, boundary, sources, then the observers' stages.
/// The solver and --check both use it.
[[nodiscard]] std::vector<Stage> stagesFor(const std::vector<Effect>& listed, PlayStages play = {});

}  // namespace sph
