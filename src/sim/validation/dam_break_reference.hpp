#pragma once
// Martin & Moyce (1952), "An experimental study of the collapse of liquid columns on a rigid horizontal
// plane": the surge front of a column of width a and height 2a, Z = x / a against T = t sqrt(2 g / a).
// The measured points are in assets/reference/martin_moyce_1952_surge_front.csv.

#include <filesystem>
#include <functional>
#include <vector>

#include "sim/solver.hpp"

namespace sph {

struct SurgePoint {
    double T = 0.0, Z = 0.0;
};

/// Reads the reference CSV (lines "T,Z"; '#' comments and a header allowed). Throws std::runtime_error
/// naming the file when it is missing or holds no points.
[[nodiscard]] std::vector<SurgePoint> readSurgeFront(const std::filesystem::path& csv);

/// One simulated point next to each measured one (T <= tMax).
struct SurgeComparison {
    std::vector<SurgePoint> measured;
    std::vector<double> simulatedZ;
    double rmsRelError = 0.0;  ///< sqrt(mean ((Z_sim - Z) / Z)^2)
    double maxRelError = 0.0;  ///< max |Z_sim - Z| / Z
};

/// Runs a dam-break solver (column of width a against x = domain min, fluid moving towards +x) to
/// T = tMax - shift in frames of 1/600 s and compares its front with the measurement. The front is the
/// leading particle's x plus half a spacing (Z = 1 at t = 0). shift: Martin & Moyce's gate took time
/// to clear, so their clock runs ahead of an instantaneous release; the customary +0.175 in T is used
/// (the simulation at T is compared with the measurement at T + shift).
/// frameS: the sampling interval (each a call of advance, so also the longest step: 1/600 s keeps the
/// front's curve fine; the iterative solvers' own steps are longer, so their runs sample at 1/120 s).
/// afterFrame, if set, is called after each.
[[nodiscard]] SurgeComparison compareSurgeFront(Solver& solver, const std::vector<SurgePoint>& measured, double a,
                                                double tMax = 3.0, double shift = 0.175, double frameS = 1.0 / 600.0,
                                                const std::function<void()>& afterFrame = {});

}  // namespace sph
