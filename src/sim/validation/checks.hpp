#pragma once
// The physical checks that the tests assert and `sphdemo study validation` reports in
// docs/validation.md: each runs a small scene and measures the figure a reference value exists for.
// One code path for both, so the page states what the suite checks.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

namespace sph::validation {

// ---- the tank at rest: hydrostatic pressure ----

/// Overrides that narrow the shipped hydrostatic scene to 0.1 x 0.1 m (10 x 10 x 20 particles, seconds
/// to run; depth, spacing, kernel, stiffness and walls stay the scene's), followed by `more`.
[[nodiscard]] std::vector<std::string> narrowTank(const std::vector<std::string>& more = {});

/// What a tank settles to: each particle layer's mean height and pressure averaged over the last
/// frames, the kinetic energy early (the first 30 frames) and late, the compression at the end.
struct SettledTank {
    std::vector<double> layerZ, layerP;
    double keEarly = 0.0, keLate = 0.0, compressionAvgPct = 0.0, compressionMaxPct = 0.0;
    std::uint64_t clamps = 0;
    bool inside = true;
};
/// Runs `frames` frames of 1/60 s and averages the last `averaged`. The particles are cut into layers
/// of `perLayer` by height (the lowest perLayer, the next, ...); a layer's pressure is the SPH estimate
/// at its mean height, p(z) = sum_j p_j w(z - z_j) / sum_j w(z - z_j) with the cubic spline along z at
/// the scene's h: particle pressures carry noise at the particle scale (near the surface neighbouring
/// rows swing +-15 % in opposite directions), the pressure field is their kernel average.
[[nodiscard]] SettledTank settleTank(const Scene& scene, int frames, int averaged, int perLayer);
/// The layers' heights and pressures of one state (the same estimate).
void tankLayers(const Solver& s, int perLayer, std::vector<double>& z, std::vector<double>& p);

// ---- floating bodies: Archimedes ----

/// A 0.6 x 0.6 m tank with 0.3 m of water at `spacing` (13,500 particles at 2 cm), `method`, wall
/// particles, h = spacing, mu = 0.5; `extra` is appended (a [[body]] table).
[[nodiscard]] std::string floatingTank(const std::string& method, const std::string& extra, float spacing = 0.02f);
/// The free surface away from the bodies: the mean over the lattice columns within `cornerColumns`
/// of the tank's corners of each column's top particle, plus half a spacing (each particle stands for
/// a cube).
[[nodiscard]] double waterLevelAtCorners(const Solver& s, int cornerColumns = 6);
/// Fraction of a body's volume below `level`: a 24^3 lattice over its bounding box, the points inside
/// the shape (its signed distance) counted.
[[nodiscard]] double submergedFraction(const Solid& b, double level);
struct Floating {
    double fraction = 0.0;  ///< under water, averaged
    double bottom = 0.0;    ///< centre height less `halfHeight`, averaged, m
    double tilt = 0.0;      ///< largest tilt, degrees
    bool failed = false;
    std::string failure;
};
/// Runs `seconds` (frames of 1/60 s) and averages the first body over the last second.
[[nodiscard]] Floating floatFirstBody(const Scene& scene, double seconds = 4.0, double halfHeight = 0.0);

// ---- sloshing ----

/// The first sloshing mode of a tank of length L with water of depth H: f = sqrt(g k tanh(k H)) / 2 pi,
/// k = pi / L (linear waves; Lamb's Hydrodynamics, art. 257), Hz.
[[nodiscard]] double firstSloshModeHz(double lengthM, double depthM, double g = 9.81);
struct Slosh {
    double peakRiseM = 0.0;  ///< the highest the surface rose at the end walls over the run, m
    bool failed = false;
    std::string failure;
};
/// The slosh tank of the tests (0.4 x 0.06 m, 0.15 m of water at 1 cm, PBF) shaken along x at `hz`
/// with an amplitude of 4 mm for `seconds`.
[[nodiscard]] Slosh sloshRise(double hz, double seconds);
inline constexpr double kSloshTankLengthM = 0.4, kSloshTankDepthM = 0.15;

// ---- the thin wall ----

struct ThinWall {
    std::size_t inside = 0, through = 0;  ///< particle-frames inside the wall, past it
    std::uint64_t contacts = 0;           ///< the fluid's contacts with it (it did reach the wall)
    bool failed = false;
    std::string failure;
};
/// A 20 cm block thrown at 5 m/s against a 6 mm wall (0.3 spacings), half a second.
[[nodiscard]] ThinWall thinWallAtFiveMetresPerSecond(const std::string& method);

}  // namespace sph::validation
