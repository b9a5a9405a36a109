#pragma once
// Per-frame measurements of the fluid: the columns of stats.csv and the panel's read-outs.

#include <optional>

#include "sim/solver.hpp"

namespace sph {

struct FrameStats {
    std::size_t particles = 0;
    std::optional<double> neighborsAvg;        ///< fluid + wall neighbours within the support, self excluded
    std::optional<double> densityErrAvgPct;    ///< mean |rho - rho0| / rho0 over fluid particles, %
    std::optional<double> densityErrMaxPct;    ///< max  |rho - rho0| / rho0, %
    /// Mean and max over the fluid of 100 max(rho / rho0 - 1, 0): compression only, the measure of the
    /// DFSPH and PBF papers. Unlike the density error it does not count the free surface, whose
    /// truncated kernel reads low (a block at rest has about 9 % density error and no compression).
    std::optional<double> compressionAvgPct;
    std::optional<double> compressionMaxPct;
    double kineticEnergyJ = 0.0;               ///< sum 1/2 m |v|^2
    double maxSpeedMps = 0.0;
    double meanHeightM = 0.0;                  ///< mean z of the fluid
    double potentialEnergyJ = 0.0;             ///< sum m |g| (z - floor), with the gravity effect
    double internalEnergyJ = 0.0;              ///< sum m u(rho_i), u = int_rho0^rho p / rho^2 (the EOS's stored energy)
    /// KE + gravity PE + EOS energy: conserved by inviscid SPH, lowered by viscosity and the wall clamp;
    /// a rise means the time integration adds energy.
    [[nodiscard]] double totalEnergyJ() const { return kineticEnergyJ + potentialEnergyJ + internalEnergyJ; }
};


/// Measures the solver's current state. Serial, in double, in a fixed order: reproducible.
/// Density figures are absent when no stage computes density (e.g. a gravity-only scene).
[[nodiscard]] FrameStats measure(const Solver& solver);

}  // namespace sph
