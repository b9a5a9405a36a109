#pragma once
// The pair loops of the effects that are not on a hot path of every scene (surface tension, vorticity,
// implicit viscosity): each fluid particle's fluid neighbours and wall samples within the support, one
// call per pair, in the neighbourhood's fixed order (so a sum has one order for any thread count).

#include <cmath>
#include <cstdint>

#include "sim/stages/context.hpp"

namespace sph::stages {

/// Calls f(j, dx, dy, dz, r) for each fluid neighbour j != i of fluid particle i with 0 < r < H
/// (d = x_i - x_j).
template <class F>
void forFluidPairs(const Context& c, std::size_t i, F&& f) {
    const auto xyz = c.fluidXYZ();
    const float s2 = c.support2();
    const float xi = xyz.x[i], yi = xyz.y[i], zi = xyz.z[i];
    c.fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
        for (std::size_t n = b; n < e; ++n) {
            const std::size_t j = spanIndex<decltype(exact)>(idx, n);
            const float dx = xi - xyz.x[j], dy = yi - xyz.y[j], dz = zi - xyz.z[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            if (j == i || r2 >= s2 || r2 <= 0.0f) continue;
            f(j, dx, dy, dz, std::sqrt(r2));
        }
    });
}

/// Calls f(b, dx, dy, dz, r, psi_b) for each wall sample b (the domain's wall particles, obstacles and
/// bodies) within H of fluid particle i; nothing when the scene has no wall samples.
template <class F>
void forWallPairs(const Context& c, std::size_t i, F&& f) {
    if (!c.walls || !c.boundary) return;
    const auto xyz = c.fluidXYZ();
    const auto w = c.wallArrays();
    const float s2 = c.support2();
    const float xi = xyz.x[i], yi = xyz.y[i], zi = xyz.z[i];
    c.walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
        for (std::size_t n = b; n < e; ++n) {
            const std::size_t k = spanIndex<decltype(exact)>(idx, n);
            const float dx = xi - w.x[k], dy = yi - w.y[k], dz = zi - w.z[k];
            const float r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= s2 || r2 <= 0.0f) continue;
            f(k, dx, dy, dz, std::sqrt(r2), w.psi[k]);
        }
    });
}

}  // namespace sph::stages
