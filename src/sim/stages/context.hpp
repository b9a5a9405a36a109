#pragma once
// What a solver stage sees: the solver's state in sorted order, its neighbourhoods, the play inputs of
// the step and the work arrays the passes share. Internal to src/sim: the app and the tests use Solver.
//
// The stages that every step runs (density, integration, the clamp, the solids' coupling) are free
// functions over a Context, declared here, one file each; the effects' passes are ForceEffects
// (effects/effect.hpp, one file each, listed in effects/registry.cpp) and pressure is a PressureSolver
// (pressure/pressure_solver.hpp). Stages write accelerations into state.acceleration (sorted order,
// like every array here).

#include <chrono>
#include <functional>
#include <vector>

#include "sim/boundary/wall_samples.hpp"
#include "sim/effects/effect.hpp"
#include "sim/kernels.hpp"
#include "sim/neighbors/neighborhood.hpp"
#include "sim/neighbors/spatial_hash.hpp"
#include "sim/particle_state.hpp"
#include "sim/play/interaction.hpp"
#include "sim/play/solids.hpp"
#include "sim/solver_params.hpp"

namespace sph::stages {

/// Arrays derived from the state each step, in sorted order, as float SoA for the vector loops. Each
/// is sized only while a stage that reads it runs.
struct Work {
    std::vector<float> vx, vy, vz;    ///< velocities (viscosity), m/s
    std::vector<float> q;             ///< p_i / rho_i^2 (pressure), Pa m^6 / kg^2
    std::vector<float> vol;           ///< m_i / rho_i (viscosity), m^3
    std::vector<float> wallP, wallQ;  ///< wall samples' pressure (Adami) and p_b / rho_b^2
};

struct Context {
    const SolverParams& params;
    const Box& domain;
    ParticleState& state;
    const SpatialHash& grid;         ///< sorted SoA positions of the fluid (grid.sortedX() ...)
    const Neighborhood& fluid;       ///< each fluid particle's fluid neighbours
    const Neighborhood* walls;       ///< each fluid particle's wall samples (wall particles only)
    const Neighborhood* wallFluid;   ///< each wall sample's fluid neighbours (wall particles + pressure)
    const WallSamples* boundary;
    float support;                   ///< kernel support, m
    /// Every fluid particle's mass, kg: all are equal (Solver::particleMass), so the pair loops take it
    /// out of their sums instead of reading state.mass[j] for each neighbour.
    float particleMass;
    Work& work;
    const std::vector<bool>& running;  ///< per stage (stageIndex)
    bool volumes = false;              ///< the density stage also writes work.vol (an effect needs V_i)
    // the play inputs of the step (the external effect)
    const PointerForce* pointer = nullptr;  ///< the mouse force, while the player drags
    glm::vec3 frameAcceleration{0.0f};      ///< the tank frame's inertial acceleration, -d''(t), m/s^2
    [[nodiscard]] bool runs(Stage s) const { return running[stageIndex(s)]; }
    /// Whether effect e runs in this step.
    [[nodiscard]] bool has(Effect e) const { return runs(stageOf(e)); }
    [[nodiscard]] std::size_t size() const { return state.size(); }

    // What every pair loop starts from.
    struct Coordinates {
        const float *x, *y, *z;
    };
    struct WallArrays {
        const float *x = nullptr, *y = nullptr, *z = nullptr, *psi = nullptr;
    };
    /// The wall samples' velocities (moving solids), all null when every sample is at rest.
    struct WallVelocities {
        const float *x = nullptr, *y = nullptr, *z = nullptr;
    };
    [[nodiscard]] WallVelocities wallVelocities() const {
        if (!boundary || boundary->vx.empty()) return {};
        return {boundary->vx.data(), boundary->vy.data(), boundary->vz.data()};
    }
    /// The fluid's sorted coordinates (grid.sortedX() ...). The passes name the fields
    /// (const auto pxSet_ = c.fluidXYZ(); const float *px = pxSet_.x, ...) rather than bind them: clang 14,
    /// the fuzzer's compiler (scripts/fuzz), cannot capture structured bindings in the lambdas.
    [[nodiscard]] Coordinates fluidXYZ() const { return {grid.sortedX().data(), grid.sortedY().data(), grid.sortedZ().data()}; }
    /// The wall samples' sorted coordinates and Psi_b, all null without wall particles.
    [[nodiscard]] WallArrays wallArrays() const {
        if (!boundary) return {};
        return {boundary->grid.sortedX().data(), boundary->grid.sortedY().data(), boundary->grid.sortedZ().data(), boundary->psi.data()};
    }
    [[nodiscard]] float support2() const { return support * support; }
    /// Squared distance below which two particles count as coincident (kCoincident h)^2.
    [[nodiscard]] float coincident2() const;
};

/// Calls f with the kernel set of `kind`: the hot loops are compiled once per kernel family.
template <class F>
void withKernel(KernelKind kind, float h, F&& f) {
    switch (kind) {
        case KernelKind::CubicSpline: f(CubicSplineSet(h)); break;
        case KernelKind::Muller: f(MullerSet(h)); break;
        case KernelKind::Gaussian: f(GaussianSet(h)); break;
    }
}

/// Adds the wall-clock time of its scope to a stage timer, ms.
class ScopedTimer {
public:
    explicit ScopedTimer(double& accumulator) : acc_(accumulator), t0_(std::chrono::steady_clock::now()) {}
    ~ScopedTimer() { acc_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(); }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;

private:
    double& acc_;
    std::chrono::steady_clock::time_point t0_;
};

/// Loops that do a few operations per particle (gravity, integration, the clamp) run on one thread
/// below this many particles: at 5,760 a parallel region's fork and join cost more than the loop, and
/// when the drawing shares the cores (the window, llvmpipe) a woken thread can take a scheduler
/// quantum: the panel showed 2.7 ms a step for the gravity stage's 5,760 additions.
inline constexpr std::size_t kParallelBelow = 32768;

/// Below this distance (a fraction of h) two particles count as coincident: the direction x_ij / r is
/// then meaningless, and the pressure pass uses a fixed axis with a sign set by the particles' ids, so
/// F_ij = -F_ji still holds and the pair is pushed apart with a finite force.
inline constexpr float kCoincident = 1e-5f;
inline float Context::coincident2() const { return (kCoincident * params.h) * (kCoincident * params.h); }

// ---- the stages (one file each) ----

/// density.cpp. rho_i = sum_j m_j W_ij + sum_b Psi_b W_ib, the neighbour counts, and V_i = m_i / rho_i
/// when viscosity runs. Returns the densest and the thinnest particle (min <= 0 if one is not finite).
struct DensityRange {
    float max = 0.0f, min = 0.0f;
};
DensityRange computeDensity(Context& c);

/// effects/viscosity.cpp. Copies the sorted velocities into work.vx, vy, vz (the viscous term's SoA
/// input; WCSPH's fused pass gathers them too).
void gatherVelocities(Context& c);

/// boundary/wall_forces.cpp. Adami's wall pressure, Monaghan's wall repulsion and the domain clamp.
void computeWallPressure(Context& c);
/// D = 5 |g| H (Monaghan's choice, H the domain's height) plus c^2 / 100 for scenes without gravity.
[[nodiscard]] float wallRepulsionStrength(const SolverParams& p, const Box& domain);
[[nodiscard]] glm::vec3 wallRepulsion(glm::vec3 x, float D, const SolverParams& p, const Box& domain);
/// Clamps positions into the domain, reflecting the normal speed with the restitution; returns the
/// clamped coordinates.
std::uint64_t clampToDomain(ParticleState& s, const SolverParams& p, const Box& domain);

/// Akinci's wall samples act on the fluid only through its density, and that barrier has gaps: on
/// the wall plane, between four samples of the first sheet, a fluid particle is no closer to any
/// sample than at its rest place half a spacing inside, so the density does not rise and nothing
/// pushes it back. Under a column's weight the fluid's outer layers move into those gaps (the small
/// tank's DFSPH column sank 4.6 % that way, its sides' layers on the wall planes). WCSPH has
/// Monaghan's repulsion there; the incompressible solvers, whose long steps would make that stiff
/// force unstable, keep particles `margin` (half a spacing: where the rest lattice sits) off each
/// wall plane as a position constraint, removing the velocity into the wall. Not counted as clamps.
/// Each particle's margin is a little longer, by up to kMarginSpread of it, by a fraction set by its
/// id: particles pressed into a corner would otherwise all land on one point, and coincident
/// particles have no pressure gradient between them to part them (376 pairs had merged in the small
/// tank after 2 s with one common margin).
void keepOffWalls(ParticleState& s, const Box& domain, float margin);
inline constexpr float kMarginSpread = 0.02f;
/// The margin of the particle with this id (see keepOffWalls): margin (1 + kMarginSpread frac(id phi)).
[[nodiscard]] inline float particleMargin(float margin, std::uint32_t id) {
    const float f = static_cast<float>(static_cast<double>(id) * 0.6180339887498949 - static_cast<double>(static_cast<std::uint64_t>(static_cast<double>(id) * 0.6180339887498949)));
    return margin * (1.0f + kMarginSpread * f);
}

/// solid_coupling.cpp. The force of the fluid on each wall sample that belongs to a body,
///   F_b = sum_i m (coef_i + q_b) Psi_b grad W_ib   (q_b = sampleQ[b], or 0 when sampleQ is null),
/// summed per solid into fluidForce and fluidTorque (about its centroid). coef is per fluid particle:
/// the pressure solver's p_i / rho_i^2 of the step (see PressureSolver::couplingCoefficients).
/// addReactions, if set, adds the force effects' share to the per-sample forces before they are summed.
void collectBodyForces(Context& c, const std::vector<float>& coef, const float* sampleQ, std::vector<Solid>& solids,
                       std::vector<glm::vec3>& scratch, const std::function<void(std::vector<glm::vec3>&)>& addReactions = {});

/// integrate.cpp. Symplectic Euler: v += a dt, then x += v dt.
void integrate(ParticleState& s, float dt);
/// Its two halves, for a solver that corrects the velocities between them (DFSPH).
void predictVelocities(ParticleState& s, float dt);
void advectPositions(ParticleState& s, float dt);

}  // namespace sph::stages
