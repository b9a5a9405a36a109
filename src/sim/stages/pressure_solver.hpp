#pragma once
// The pressure-solver seam. A pressure solver turns the densities of a step into the pressure
// acceleration; the step controller (step_control.cpp) and the other stages do not know which one
// runs. WCSPH (pressure_wcsph.cpp) is the state equation; an iterative solver (DFSPH, PBF) plugs in
// here as one more file, reading the same neighbourhoods in each of its iterations.
//
// Order within a step (Solver::computeForces): density -> afterDensity -> the pressure stage calls
// addForces, the other force stages add theirs; then the controller picks dt and integrates.

#include <memory>
#include <string_view>

#include "sim/stages/context.hpp"

namespace sph::stages {

class PressureSolver {
public:
    virtual ~PressureSolver() = default;
    [[nodiscard]] virtual std::string_view name() const = 0;
    /// Derives the per-particle pressure state from fresh densities (WCSPH: the equation of state).
    virtual void afterDensity(Context& c) = 0;
    /// Adds the pressure acceleration of the current state to state.acceleration. With `withViscosity`
    /// it also adds the viscous one in the same loop over the pairs (one read of each neighbour's data).
    virtual void addForces(Context& c, bool withViscosity) = 0;
    /// Whether addForces can take the viscous term into its loop.
    [[nodiscard]] virtual bool fusesViscosity() const = 0;
};

/// Weakly compressible SPH with the Tait/Cole equation of state.
[[nodiscard]] std::unique_ptr<PressureSolver> makeWcsphPressure();

}  // namespace sph::stages
