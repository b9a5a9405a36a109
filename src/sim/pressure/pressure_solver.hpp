#pragma once
// The pressure-solver seam. A pressure solver is how a step buys incompressibility; the step
// controller (step_control.cpp) and the other stages do not know which one runs. Three plug in here,
// one file each:
//   WCSPH (pressure_wcsph.cpp)  the state equation: a pressure force from the density, a short step;
//   DFSPH (pressure_dfsph.cpp)  two velocity solves (divergence-free, constant density), a long step;
//   PBF   (pressure_pbf.cpp)    density constraints projected on the positions after the drift.
// Each reads the step's neighbourhoods in every one of its iterations (never the cell grid).
//
// Order within a step, and which hook each solver uses:
//   (new state) sort + neighbours -> density -> afterDensity          WCSPH: EOS; DFSPH: its factors
//   beforeForces                                                     DFSPH: divergence-free solve
//   force stages: pressure (addForces), viscosity, gravity           WCSPH: pressure (+ viscosity)
//   dt (the controller's limits; stepLimit for the CFL one)
//   v += a dt; correctVelocities; x += v dt                           DFSPH: constant-density solve
//   clamp; sort + neighbours + density of the new state; project     PBF: constraint projection
//   (the projected state weighed again: afterDensity once more)
// Per-particle state a solver keeps across steps (warm starts) follows the particles through
// reorder() and is dropped by forget() when the guard rolls a step back.

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "sim/stages/context.hpp"

namespace sph::stages {

/// What the solves of one step did (iterative solvers only).
struct SolveReport {
    int iterations = 0;            ///< density (DFSPH) or constraint (PBF) iterations
    int divergenceIterations = 0;  ///< DFSPH's divergence-free solve
    float divergenceErrPct = 0.0f; ///< DFSPH: average dt Drho/Dt / rho0 after its solve, %
    bool capped = false;           ///< a solve stopped at its iteration cap, not at its tolerance
};

class PressureSolver {
public:
    virtual ~PressureSolver() = default;
    [[nodiscard]] virtual std::string_view name() const = 0;
    /// Derives the per-particle pressure state from fresh densities (WCSPH: the equation of state).
    virtual void afterDensity(Context& c) = 0;
    /// Before the non-pressure forces; dtLast is the previous step's length.
    virtual void beforeForces(Context& /*c*/, float /*dtLast*/) {}
    /// Adds the pressure acceleration of the current state to state.acceleration. With a `fused` term
    /// (one that fuses() accepts) it also adds that effect's acceleration in the same loop over the
    /// pairs (one read of each neighbour's data); the effect's own pass then does not run.
    virtual void addForces(Context& c, PairTerm fused) = 0;
    /// Whether addForces can take this pair term into its loop (WCSPH: the explicit viscosity).
    [[nodiscard]] virtual bool fuses(PairTerm /*t*/) const { return false; }
    /// Whether correctVelocities does anything (else the controller integrates in one pass).
    [[nodiscard]] virtual bool correctsVelocities() const { return false; }
    /// Between v += a dt and x += v dt.
    virtual void correctVelocities(Context& /*c*/, float /*dt*/) {}
    /// Whether project does anything.
    [[nodiscard]] virtual bool projects() const { return false; }
    /// After the new state's sort, neighbours and density: may move particles (positions and
    /// velocities of state; the caller clamps, resyncs the grid and recomputes the density).
    /// `settle` (>= dt) is the step the solver would take were it not cut short (by an effect's step
    /// limit, the guard's halving): what corrects an error the step started with becomes velocity
    /// over that time, not over dt (PBF; see pbf.cpp).
    virtual void project(Context& /*c*/, float /*dt*/, float /*settle*/) {}
    /// For the inspector (Solver::inspect), after addForces: particle i's pressure acceleration from
    /// the fluid and from the walls' samples (and repulsion), as addForces added them. False for the
    /// solvers whose pressure acts through their solves (the solver then measures their change of v).
    virtual bool pressureTerms(const Context& /*c*/, std::size_t /*i*/, glm::vec3& /*fluid*/, glm::vec3& /*walls*/) const {
        return false;
    }
    /// For a body's force (solid_coupling.cpp): per fluid particle the coefficient c_i with which the
    /// walls' samples pushed it over the step just solved (the fluid got -m c_i Psi_b grad W_ib from
    /// sample b, the sample gets the opposite), and, for WCSPH, each sample's own p_b / rho_b^2
    /// (sampleQ; left empty by the others). dt is that step's length.
    virtual void couplingCoefficients(const Context& c, float dt, std::vector<float>& coef, std::vector<float>& sampleQ) const = 0;
    /// Permutes kept per-particle state with the particles (new index k holds old order[k]).
    virtual void reorder(const std::vector<std::uint32_t>& /*order*/) {}
    /// Drops kept state (a rolled-back step, new parameters).
    virtual void forget() {}
    /// The solves of the last step.
    [[nodiscard]] const SolveReport& last() const { return last_; }

protected:
    SolveReport last_;
};

/// Weakly compressible SPH with the Tait/Cole equation of state.
[[nodiscard]] std::unique_ptr<PressureSolver> makeWcsphPressure();
/// Divergence-free SPH.
[[nodiscard]] std::unique_ptr<PressureSolver> makeDfsphPressure();
/// Position-based fluids.
[[nodiscard]] std::unique_ptr<PressureSolver> makePbfPressure();
[[nodiscard]] std::unique_ptr<PressureSolver> makePressureSolver(PressureMethod m);

/// The incompressible solvers' CFL step: the longest dt in which no particle moves further than
/// lambda spacings, v dt + |a| dt^2 <= lambda d, for the fastest v and the largest |a| (non-pressure).
[[nodiscard]] float displacementStep(float lambda, float spacing, float vmax, float amax);

/// Sum over an infinite cubic lattice at `spacing` of |grad W|^2 (1/m^8): the rest value of the
/// constraint-gradient norms DFSPH's factor and PBF's lambda divide by (times m^2, or (m/rho0)^2).
[[nodiscard]] double latticeGradientSquareSum(KernelKind kernel, float h, float spacing);

/// Largest eigenvalue of the Jacobi iteration both iterative solvers run, D^-1 A, for a particle of the
/// rest lattice: max over wave vectors k of |sum_r sin(k . r) grad W(r)|^2 / sum_r |grad W(r)|^2
/// (r over the lattice neighbours). A pressure mode of wavelength about the support answers that many
/// times more strongly than the diagonal D predicts: 2.8 at a support of 2 spacings, 4.9 at 2.6, 7.5
/// at 3, 63 at the lecture's 6 (cubic spline). Above 2 an unrelaxed Jacobi step overshoots that mode
/// and the fluid blows up (a tank at rest did within 3 ms, at 3 spacings); the solvers relax by
/// kJacobiTarget / this.
[[nodiscard]] double jacobiSpectralRadius(KernelKind kernel, float h, float spacing);
/// The relaxed iteration's largest eigenvalue at rest. Below 2 it converges; 1.5 leaves room for the
/// denser neighbourhoods of compressed fluid (10 % compression: about 30 % more response) and, in
/// the small tank, PBF needed 1.9x fewer iterations than at 1.0 for the same compression (DFSPH 1.5x).
inline constexpr double kJacobiTarget = 1.5;
/// min(1, kJacobiTarget / jacobiSpectralRadius).
[[nodiscard]] float jacobiRelaxation(KernelKind kernel, float h, float spacing);

/// What the iterative solvers need of the rest lattice, computed once per kernel, h and spacing.
class RestLattice {
public:
    /// The constants for these parameters (recomputed only when kernel, h or spacing change).
    const RestLattice& of(const SolverParams& p, float support);
    float relaxation = 1.0f;       ///< jacobiRelaxation
    double gradientSquareSum = 0;  ///< latticeGradientSquareSum, 1/m^8
    int neighbors = 0;             ///< latticeNeighborCount

private:
    KernelKind kernel_ = KernelKind::CubicSpline;
    float h_ = -1.0f, spacing_ = -1.0f;
};

}  // namespace sph::stages
