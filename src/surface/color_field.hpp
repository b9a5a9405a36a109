#pragma once
// The fluid's surface as an iso-surface of an SPH estimate sampled from the particles, and the entry
// points that turn particles into a mesh.
//
// The field is the colour field c(x) = sum_j V_j W(|x - x_j|, h_s) (Monaghan 1992; Mueller et al. 2003,
// "Particle-based fluid simulation for interactive applications", section 6), with V_j = m_j / rho0 the
// particle's rest volume and W the cubic spline. Why this and not the density: c is 1 inside the fluid
// and falls to 0 across the surface whatever the mass, kernel or EOS of the solver, so one iso-level
// (0.5: halfway) fits every scene; and the rest volume, not m_j / rho_j, keeps the free-surface
// particles (whose SPH density is low) from bulging the surface outwards. h_s is the surface's own
// smoothing length (default one particle spacing): the solver's h can be three spacings (the lecture),
// which would round every corner away.

#include <span>

#include <glm/vec3.hpp>

#include "surface/mesh.hpp"
#include "surface/scalar_grid.hpp"

namespace sph::surface {

struct SurfaceParams {
    float step_m = 0.01f;          ///< grid step, m (the lecture's choices: h and h/2)
    float iso = 0.5f;              ///< iso-level of the colour field (dimensionless, 0..1)
    float smoothing_m = 0.01f;     ///< h_s of the colour field's cubic spline, m (support 2 h_s)
    float particleVolume_m3 = 1e-6f;  ///< V_j = m / rho0, m^3
};

/// What a reconstruction cost, ms of wall time.
struct SurfaceTimings {
    double fieldMs = 0.0;     ///< sampling the colour field
    double meshMs = 0.0;      ///< marching cubes
};

/// Samples the colour field of `positions` into `grid` (reused), over the particles' bounding box grown
/// by the kernel support. Only bricks within the support of a particle are active and written: cost
/// follows the fluid. Parallel (OpenMP) and bit-identical for any thread count.
void sampleColorField(std::span<const glm::vec3> positions, const SurfaceParams& params, ScalarGrid& grid);

/// Particles in, mesh out, reusing `grid` and `out` from frame to frame. `timings` may be null.
void reconstructSurface(std::span<const glm::vec3> positions, const SurfaceParams& params, ScalarGrid& grid, Mesh& out,
                        SurfaceTimings* timings = nullptr);
/// The same, allocating everything: for one-off use and tests.
[[nodiscard]] Mesh reconstructSurface(std::span<const glm::vec3> positions, const SurfaceParams& params);

/// Samples an analytic field f on [lo, hi] (every brick active): tests and checks.
template <class F>
void sampleFunction(F&& f, glm::vec3 lo, glm::vec3 hi, float step, ScalarGrid& grid) {
    grid.reset(lo, hi, step);
    for (int k = 0; k < grid.dims.z; ++k)
        for (int j = 0; j < grid.dims.y; ++j)
            for (int i = 0; i < grid.dims.x; ++i) grid.values[grid.index(i, j, k)] = f(grid.point(i, j, k));
    std::fill(grid.active.begin(), grid.active.end(), std::uint8_t{1});
}

}  // namespace sph::surface
