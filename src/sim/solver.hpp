#pragma once
// The SPH solver: a particle set, the scene's effects and elements, and the step that advances them.
//
// Design. A step runs the scene's resolved stage list and nothing else, in this order:
//   neighbors  rebuild the cell grid (counting sort) and reorder the particle arrays by cell,
//   density    rho_i = sum_j m_j W_ij (+ wall particles' Psi_b W_ib), then the pressure solver's state,
//   effects    each running effect's stage in registry order (effects/registry.cpp): pressure (the
//              PressureSolver seam: WCSPH's EOS force, DFSPH's and PBF's solves), viscosity, gravity,
//              the external force, and any effect registered after them,
//   integrate  symplectic Euler: v += a dt, then x += v dt (DFSPH corrects v in between),
//   solids     obstacles and bodies move, the fluid is kept out of them,
//   boundary   clamp into the domain box (the lecture's), the last line of defence with wall particles,
//   sources    emitters and drains, once a frame.
// Inside advance() the neighbour sort and density of a step's new state are computed right after its
// clamp, checked by the blow-up guard, and reused as the next step's first two stages (each is done
// once per state; setParams, setEffects and a roll-back make them stale).
// A stage's arrays are allocated only when the stage is in the list. Each particle's sums are taken by
// one thread over a fixed neighbour order, so results are bit-identical for any thread count.

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/boundary/wall_samples.hpp"
#include "sim/effects/effect.hpp"
#include "sim/particle_state.hpp"
#include "sim/inspection.hpp"
#include "sim/play/interaction.hpp"
#include "sim/play/solids.hpp"
#include "sim/solver_params.hpp"
#include "sim/play/sources.hpp"
#include "sim/neighbors/neighborhood.hpp"
#include "sim/neighbors/spatial_hash.hpp"

namespace sph {

/// What the solver is built from. `positions` and `velocities` are the fluid particles' initial state.
struct SolverSetup {
    SolverParams params;
    Box domain;
    std::vector<Effect> effects;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> velocities;
    // scene elements (solids.hpp, sources.hpp, interaction.hpp); each costs nothing when absent
    std::vector<Solid> solids;          ///< obstacles and bodies, sampled (needs boundary = particles)
    std::vector<EmitterSpec> emitters;
    std::vector<DrainSpec> drains;
    TankMotion motion;
    std::size_t maxParticles = static_cast<std::size_t>(std::min<std::uint64_t>(std::uint64_t{1} << 40, SIZE_MAX));  ///< the emitters stop here (2^40; a 32-bit build's largest size)
};


/// What the steps of the last advance() did.
struct StepReport {
    int steps = 0;
    float dtMin = 0.0f, dtMax = 0.0f;  ///< s
    /// Which limit set the last step (stats.csv's dt_limit): "user" (solver.dt or the method's max_dt),
    /// "cfl", "force", or a running effect's own (StepLimitSpec::name: "viscous").
    std::string_view limit = "user";
    float soundSpeed = 0.0f;           ///< c, m/s
    float cflNumber = 0.0f;            ///< dt (c + v_max) / h of the last step
    int retries = 0;                   ///< steps rolled back and retried with half the dt
};

namespace stages {
struct Context;
struct Work;
class PressureSolver;
}  // namespace stages

class Solver {
public:
    explicit Solver(SolverSetup setup);
    ~Solver();
    Solver(Solver&&) noexcept;
    Solver& operator=(Solver&&) noexcept;

    /// Advances exactly `seconds` of simulated time. With a fixed dt: the fewest equal steps no longer
    /// than params().dt. With params().adaptiveDt: each step takes dt = min(dt, lambda h / (c + v_max),
    /// 0.125 h^2 / nu, 0.25 sqrt(h / |a|_max)) (Monaghan 1992; Morris et al. 1997), the steps sized so
    /// the frame ends exactly. Either way a step that leaves a non-finite value, a particle faster than
    /// speedBound() or a density outside densityBound() is rolled back and retried with half the dt; after
    /// params().maxRetries halvings in a row the solver stops (failed() and failure() say why) at the last good
    /// state. Returns the number of steps taken.
    /// `interrupt`, when given and set (by another thread), ends the frame early between two steps:
    /// the simulated time advances by the steps taken (a front end that is about to restart the run
    /// does not wait for a frame of thousands of steps).
    int advance(double seconds, const std::atomic<bool>* interrupt = nullptr);
    /// Whether the last advance() was ended early by its interrupt.
    [[nodiscard]] bool interrupted() const { return interrupted_; }
    /// Good steps in a row after which a step cut by the guard doubles again (up to the limits' dt).
    static constexpr int kRecoverAfter = 8;
    /// A step shorter than this, s, counts as a failure (the guard's halvings or the force limit).
    static constexpr float kMinDt = 1e-9f;
    [[nodiscard]] const StepReport& report() const { return report_; }
    [[nodiscard]] bool failed() const { return !failure_.empty(); }
    [[nodiscard]] const std::string& failure() const { return failure_; }
    /// Total steps rolled back since the start.
    [[nodiscard]] std::uint64_t retryCount() const { return retries_; }
    /// Speed above which a step counts as blown up, m/s: 2 (sqrt(2 |g| H) + the fastest start +
    /// sqrt(2 p_max / rho0)) + c + 1, p_max the EOS pressure at its compression cap (eosCapRatio).
    [[nodiscard]] float speedBound() const;
    /// Largest density, kg/m^3, a step may leave when the densest particle before it had `before`:
    /// (1 + kDensityJump) max(eosCapRatio rho0, before). Fluid may go past the EOS cap (where the pressure
    /// stops growing) only gradually; a step that squeezes it further at once (fluid run into fluid or
    /// into a wall by a too-long step) is retried. The lower side needs no bound: every density includes
    /// the particle's own m W(0) > 0, so only a non-finite or non-positive one fails.
    [[nodiscard]] float densityBound(float before) const;
    static constexpr float kDensityJump = 0.25f;
    /// The densest fluid particle of the current state, kg/m^3 (0 without the density stage).
    [[nodiscard]] float maxDensity() const { return maxDensity_; }
    /// One step of length dt (seconds).
    void step(float dt);
    /// Computes density and pressure of the current positions without moving anything (for the
    /// stats and exports of frame 0); the next step reuses them. Its time lands in the stage timers
    /// (the app resets them before each frame).
    void prime();

    [[nodiscard]] const ParticleState& state() const { return state_; }
    [[nodiscard]] const SolverParams& params() const { return params_; }
    [[nodiscard]] const Box& domain() const { return domain_; }
    [[nodiscard]] const std::vector<Stage>& stages() const { return stages_; }
    [[nodiscard]] const std::vector<Effect>& effects() const { return effects_; }
    [[nodiscard]] bool runs(Stage s) const { return runs_[stageIndex(s)]; }
    /// Whether effect e runs now (listed by the scene, or, for the external force, given work).
    [[nodiscard]] bool has(Effect e) const { return runs(stageOf(e)); }
    /// An observer effect's pass while it runs (the foam's diffuse particles: effects/foam.hpp), else null.
    [[nodiscard]] const StepObserver* observer(Effect e) const;
    /// The running force effect e's pass (nullptr when it does not run).
    [[nodiscard]] const ForceEffect* forceEffect(Effect e) const {
        const auto k = static_cast<std::size_t>(e);
        return k < forces_.size() ? forces_[k].get() : nullptr;
    }
    /// Wall particles, or nullptr with the clamp boundary.
    [[nodiscard]] const WallSamples* boundary() const { return boundary_.get(); }
    [[nodiscard]] float support() const { return support_; }
    /// How the neighbours are held this step (chooseNeighborForm: exact lists, or candidate ranges
    /// for very large neighbourhoods) and the bytes they take.
    [[nodiscard]] NeighborForm neighborForm() const { return form_; }
    [[nodiscard]] std::size_t neighborBytes() const;
    /// Mass given to each fluid particle: rho0 over the kernel sum of an infinite lattice at the
    /// spacing, so that the initial lattice is exactly at rest density (no start-up pressure jolt).
    [[nodiscard]] float particleMass() const { return particleMass_; }

    /// Simulated time, s.
    [[nodiscard]] double time() const { return time_; }
    [[nodiscard]] std::uint64_t stepCount() const { return steps_; }
    /// Particle-wall clamp events since the start (each clamped coordinate counts once).
    [[nodiscard]] std::uint64_t clampCount() const { return clamps_; }

    /// Wall-clock time per stage, ms, summed since the last resetTimers(), and the steps in that window.
    [[nodiscard]] double stageMs(Stage s) const { return stageMs_[stageIndex(s)]; }
    [[nodiscard]] double stepMs() const;
    [[nodiscard]] int timedSteps() const { return timedSteps_; }
    /// What the iterative pressure solvers did in the same window (zero for WCSPH).
    struct SolveTotals {
        long iterations = 0;            ///< density solve (DFSPH) or constraint projection (PBF) iterations
        long divergenceIterations = 0;  ///< DFSPH's divergence-free solve
        float divergenceErrPct = 0.0f;  ///< DFSPH: average dt Drho/Dt / rho0 after the last step's solve, %
        int cappedSteps = 0;            ///< steps where a solve stopped at its iteration cap
    };
    [[nodiscard]] const SolveTotals& solveTotals() const { return solve_; }
    void resetTimers();

    /// Changes parameters between steps. h, kernel or the boundary settings rebuild the grid, the wall
    /// particles and the particle mass; B, gamma, rho0, mu, dt, gravity and restitution take effect at the
    /// next step. Spacing is fixed by the particle set (a new spacing needs a new Solver).
    /// A new support (h, kernel) or new walls can leave the fluid packed for the old ones far denser
    /// than rho0 in the new kernel; the next prime() or advance() then relaxes it first (relaxPacking).
    void setParams(const SolverParams& p);
    /// Changes the effects between steps, keeping the particles: stages are re-resolved, arrays of
    /// stages that no longer run are freed (a disabled effect costs nothing), new ones allocated.
    void setEffects(std::vector<Effect> effects);

    // ---- checkpoints: a state to come back to (the window's safety net, docs/stability-and-accuracy.md) ----
    /// What the run is now and the settings it runs with: particles, solids, time, the sources' schedule.
    struct Checkpoint {
        SolverParams params;
        std::vector<Effect> effects;
        std::vector<std::uint32_t> id;
        std::vector<glm::vec3> position, velocity;
        std::vector<Solid> solids;
        double time = 0.0;
        std::uint64_t steps = 0, emitted = 0, drained = 0;
        std::uint32_t nextId = 0;
        std::vector<double> nextEmit;
        std::optional<Shake> shake;
        float lastDt = 0.0f;
    };
    [[nodiscard]] Checkpoint checkpoint() const;
    /// Back to a checkpoint this solver took: its state and its settings (a pressure solver without
    /// warm starts, the guard's cut of dt undone); a failure is cleared, the mouse force released.
    void restore(const Checkpoint& c);

    // ---- play: the player's inputs and the scene's elements (docs/play.md) ----
    /// The mouse force while the player drags (nullopt: released; the external stage then stops).
    void setPointer(std::optional<PointerForce> p);
    [[nodiscard]] const std::optional<PointerForce>& pointer() const { return pointer_; }
    /// Starts a shake of the tank now (one period; see Shake).
    void shake(Shake s);
    /// The tank's displacement from its rest place now ([motion] plus a shake), for drawing, m.
    [[nodiscard]] glm::vec3 tankOffset() const;
    /// The tank's acceleration at time t (the fluid feels its opposite), m/s^2.
    [[nodiscard]] glm::vec3 tankAcceleration(double t) const;
    /// Obstacles and bodies as they are now.
    [[nodiscard]] const std::vector<Solid>& solids() const { return solids_; }
    /// Drags obstacle `index` toward `target` (at most kDragSpeed); false if it is a body, not
    /// draggable or out of range. releaseObstacle stops it where it is.
    bool dragObstacle(std::size_t index, glm::vec3 target);
    void releaseObstacle(std::size_t index);
    [[nodiscard]] const std::vector<EmitterSpec>& emitters() const { return emitters_; }
    [[nodiscard]] const std::vector<DrainSpec>& drains() const { return drains_; }
    [[nodiscard]] const TankMotion& motion() const { return motion_; }
    /// Particles emitted and drained since the start, and emitter discs held back by the budget.
    [[nodiscard]] std::uint64_t emittedCount() const { return emitted_; }
    [[nodiscard]] std::uint64_t drainedCount() const { return drained_; }
    [[nodiscard]] std::uint64_t budgetStops() const { return budgetStops_; }
    [[nodiscard]] std::size_t maxParticles() const { return maxParticles_; }
    /// Fluid particles the solids' collision put back outside a solid since the start.
    [[nodiscard]] std::uint64_t solidContacts() const { return solidContacts_; }

    // ---- teach: the inspector (docs/teach.md) ----
    /// Follows fluid particle `id` (its index in the initial order, ParticleState::id): every step
    /// records its state, neighbours and force terms (inspection()). nullopt stops it; costs nothing then.
    void inspect(std::optional<std::uint32_t> id);
    [[nodiscard]] std::optional<std::uint32_t> inspected() const { return inspectId_; }
    /// The inspected particle in the last step (or, before any step, its state and neighbours after
    /// prime()); nullopt when none is inspected or it has left (drained).
    [[nodiscard]] const std::optional<Inspection>& inspection() const { return inspection_; }

private:
    /// The inspector's records during a step (see inspect()); each is a no-op unless a particle is followed.
    void probeStart();
    void probeForces();
    void probeAfterStep(float dt);
    /// The observer effects' passes after a good step (their own stages, timed).
    void observeStep(float dt);
    [[nodiscard]] std::size_t indexOfId(std::uint32_t id) const;
    /// stages_ from the effects and from what the scene elements and the player need now.
    void resolveStages();
    /// Sizes every per-particle array for the current count and the stages that run.
    void sizeArrays();
    /// The domain's wall samples plus every solid's, at their current poses, sorted into the grid.
    void assembleBoundary();
    /// After a step's integration: obstacles and bodies move (the bodies with the fluid's force of
    /// the step), the boundary follows and the fluid is kept out of the solids.
    void moveSolids(float dt);
    [[nodiscard]] Box solidRoom() const;
    /// The fluid's force and torque on each body, from the pressure solver's coupling coefficients.
    void collectBodyForces(float dt);
    /// Drains, then emitters, for the frame [time_, time_ + seconds).
    void runSources(double seconds);
    void runStages(float dt);
    /// PBF: projects the drifted state (whose neighbours and density refreshDensity finds), clamps it
    /// and weighs it again. Nothing for the other solvers.
    /// `settle`: see PressureSolver::project (dt when not given).
    void projectNewState(float dt, float settle = 0.0f);
    void noteSolve();
    void computeForces();
    void finishStep(float dt);
    void integrate(float dt);
    [[nodiscard]] bool anyImplicit() const;
    void solveImplicit(float dt);  ///< the implicit effects on the predicted velocities (step_control.cpp)
    void clampToDomain();
    /// dt of the next step from the limits, with the binding one; the forces of the step are known.
    /// `ownDt`, when given, gets the step without the effects' limits (the pressure solver's own).
    [[nodiscard]] float adaptiveDt(std::string_view& limit, float* ownDt = nullptr) const;
    /// Checks the state after a step; "" if healthy, else why not. Sets vmax2 to the largest |v|^2.
    [[nodiscard]] std::string checkHealth(float& vmax2) const;
    /// Sorts by cell, finds the neighbours and computes density (and the pressure solver's state) of
    /// the current positions, unless already done for them (derivedFresh_): a step's new state is
    /// sorted and weighed once, checked by the guard and reused by the next step's forces.
    void refreshDensity();
    /// Density and the pressure solver's state of the sorted positions and their neighbours.
    void weigh();
    /// "" if the densities of the new state are within densityBound(before), else why not.
    [[nodiscard]] std::string checkDensity(float before) const;
    void saveState();
    void restoreState();
    void configureGeometry();
    /// After a live change of the support or the walls (setParams): if the densest particle is more
    /// than kRelaxAbove times what it was before the change (at least rho0), PBF's projection moves the
    /// positions only (velocities kept) toward rho0, at most kRelaxRounds projections, until it is
    /// within kRelaxTo times that; with the clamp walls, with wall samples borrowed for it. The clamp
    /// lets a sheet of fluid settle in the wall planes under a wide support: at 1.17 spacings after
    /// 1.99 it read 2.5 rho0, and every solver shot it along the floor within a frame (splash: PBF 35
    /// m/s, DFSPH 21, WCSPH 20; with wall particles WCSPH 15); relaxed in 7 projections, 1.7-2.1 m/s.
    /// Run at 1.17 spacings from the start the splash peaks at 2.6 m/s.
    void relaxPacking();
    static constexpr float kRelaxAbove = 1.1f, kRelaxTo = 1.05f;
    static constexpr int kRelaxRounds = 40;
    void sortByCell();
    [[nodiscard]] stages::Context context();
    /// What the running effects need, together.
    [[nodiscard]] EffectNeeds runningNeeds() const;
    double& timerOf(Stage s) { return stageMs_[stageIndex(s)]; }

    SolverParams params_;
    Box domain_;
    std::vector<Effect> effects_;
    std::vector<Stage> stages_;
    std::vector<bool> runs_;  // per stage (stageIndex)
    /// Per registered effect, its pass while it runs (force effects; null otherwise: a disabled effect
    /// keeps no arrays).
    std::vector<std::unique_ptr<ForceEffect>> forces_;
    std::vector<std::unique_ptr<StepObserver>> observers_;  ///< the running observer effects' passes (foam)
    ParticleState state_;
    SpatialHash grid_;
    NeighborForm form_ = NeighborForm::Lists;
    Neighborhood fluidNb_;      // each fluid particle's fluid neighbours
    Neighborhood wallNb_;       // ... and its wall samples
    Neighborhood wallFluidNb_;  // each wall sample's fluid neighbours (Adami's wall pressure)
    std::unique_ptr<stages::Work> work_;
    std::unique_ptr<stages::PressureSolver> pressure_;  // with the pressure stage
    std::unique_ptr<WallSamples> boundary_;    // what the passes see: the walls and the solids
    std::unique_ptr<WallSamples> wallsOnly_;   // the domain's walls, with solids (boundary_ is then assembled)
    std::vector<Solid> solids_;
    bool bodies_ = false;
    std::vector<EmitterSpec> emitters_;
    std::vector<double> nextEmit_;                  // per emitter: when its next disc is due, s
    std::vector<DrainSpec> drains_;
    TankMotion motion_;
    std::optional<Shake> shake_;
    std::optional<PointerForce> pointer_;
    std::size_t maxParticles_ = 0;
    std::uint64_t emitted_ = 0, drained_ = 0, budgetStops_ = 0, solidContacts_ = 0;
    std::uint32_t nextId_ = 0;
    double stepStart_ = 0.0;  // simulated time at the start of the step being taken
    std::vector<float> couplingCoef_, couplingQ_;
    std::vector<glm::vec3> sampleForce_;
    struct SolidMotion {
        glm::vec3 position, velocity, angularVelocity, force, torque;
        glm::quat orientation;
    };
    std::vector<SolidMotion> savedSolids_;
    std::optional<std::uint32_t> inspectId_;
    std::optional<Inspection> inspection_;
    Inspection probe_;                // being recorded in the current step
    bool probing_ = false;            // the followed particle is in this step
    glm::vec3 probeSolveDv_{0.0f};    // DFSPH, PBF: the solves' change of the particle's velocity in the step
    float support_ = 0.0f;
    float particleMass_ = 0.0f;
    double time_ = 0.0;
    std::uint64_t steps_ = 0;
    std::uint64_t clamps_ = 0;
    StepReport report_;
    std::string failure_;
    std::uint64_t retries_ = 0;
    float initialMaxSpeed_ = 0.0f;
    bool derivedFresh_ = false;  // neighbours, density and the pressure solver's state are those of the current positions
    float maxDensity_ = 0.0f, minDensity_ = 0.0f;  // of the current state, with the density stage
    float guardScale_ = 1.0f;  // dt factor after the guard's halvings; doubles after kRecoverAfter good steps
    int goodInARow_ = 0;
    // the state before the current step, for the blow-up guard's roll-back
    std::vector<glm::vec3> savedPosition_, savedVelocity_;
    std::vector<std::uint32_t> savedId_;
    std::vector<double> stageMs_;  // per stage (stageIndex)
    int timedSteps_ = 0;
    SolveTotals solve_;
    float lastDt_ = 0.0f;  // the last good step's length (DFSPH's divergence tolerance)
    bool interrupted_ = false;
    float relaxFrom_ = 0.0f;  // > 0: relaxPacking is due, against this density (kg/m^3, before the change)
    // scratch for reordering by cell
    std::vector<std::uint32_t> scratchU32_;
    std::vector<float> scratchF_;
    std::vector<glm::vec3> scratchV_;
};

/// Kernel sum sum_j W(|x_j|) over an infinite cubic lattice of the given spacing (1/m^3).
[[nodiscard]] double latticeKernelSum(KernelKind kernel, float h, float spacing);

}  // namespace sph
