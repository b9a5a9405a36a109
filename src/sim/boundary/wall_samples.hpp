#pragma once
// Wall particles for the box domain (Akinci et al. 2012, "Versatile rigid-fluid coupling for
// incompressible SPH"). The walls are sampled as `layers` sheets of static particles just outside the
// box, continuing the fluid's lattice, and each wall particle b carries the "mass" Psi_b = rho0 V_b with
// Akinci's volume V_b = 1 / sum_k W(x_b - x_k): densely sampled regions (edges, corners, several
// layers) give each sample less weight, so a fluid particle sees the same wall contribution wherever
// it is. See computePsi for which samples k enter the sum, and why.
// The sheets should cover the kernel support (defaultWallLayers); fewer let the fluid sink a little.

#include <vector>

#include <glm/vec3.hpp>

#include "sim/solver_params.hpp"
#include "sim/neighbors/spatial_hash.hpp"

namespace sph {

struct WallSamples {
    std::vector<glm::vec3> position;  ///< sorted by cell of `grid`
    std::vector<float> psi;           ///< rho0 * V_b, kg
    /// Each sample's velocity, m/s (empty when nothing moves), and the solid it belongs to (-1: the
    /// domain's walls; empty without solids); both sorted like `position`.
    std::vector<float> vx, vy, vz;
    std::vector<std::int32_t> owner;
    SpatialHash grid;
    Box bounds;                       ///< the box the wall particles occupy (domain grown by the layers)
};

/// Samples the six walls of `domain` at `spacing`, `layers` deep, and computes Akinci's Psi_b with the
/// density kernel of `kernel` at smoothing length h.
/// Sheets needed so that a fluid particle half a spacing from a wall has its whole support filled.
[[nodiscard]] int defaultWallLayers(KernelKind kernel, float h, float spacing);

[[nodiscard]] WallSamples makeBoxWallSamples(const Box& domain, float spacing, int layers, KernelKind kernel, float h, float rho0);

}  // namespace sph
