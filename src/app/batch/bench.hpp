#pragma once
// `sphdemo bench SCENE`: how many particles of a scene this machine plays at real time. The scene's
// opening is timed (solver only, no drawing) at its own spacing and at 2^(1/3) coarser and finer
// (h, and WCSPH's dt, scaled with it: the same physics at half and twice the particles); the wall
// time per simulated second is fitted as a power of the particle count, and the count where it
// reaches one second is printed.

#include <cstddef>
#include <optional>
#include <vector>

#include "app/cli/options.hpp"

namespace sph::app {

/// One timed resolution.
struct BenchPoint {
    double spacing = 0.0;     ///< m
    double particles = 0.0;   ///< fluid particles, averaged over the frames (emitters add, drains take)
    double wallPerSimS = 0.0; ///< wall seconds per simulated second
    double stepsPerFrame = 0.0;
    double msPerStep = 0.0;
};

/// The least-squares fit log(wallPerSimS) = a + b log(particles) over the points, and the particle
/// count where the fit reaches 1 (real time). Empty with fewer than two points, or an exponent not
/// above 0.3 (the cost does not grow with the count: the measurement says nothing).
struct RealTimeFit {
    double exponent = 0.0;
    double particles = 0.0;
};
[[nodiscard]] std::optional<RealTimeFit> fitRealTime(const std::vector<BenchPoint>& points);

/// Runs the bench and prints its table and verdict. 0, or 2 for a bad scene, 1 if no resolution ran.
int runBench(const BenchOptions& o);

}  // namespace sph::app
