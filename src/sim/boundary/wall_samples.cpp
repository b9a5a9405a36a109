#include "sim/boundary/wall_samples.hpp"

#include <algorithm>
#include <cmath>

#include "sim/parallel/parallel_for.hpp"

namespace sph {

namespace {

/// Coordinates along one axis: `layers` samples below lo, the interior at a step that fits the extent
/// exactly (so the far wall is where the domain says), and `layers` samples above hi.
std::vector<float> axisSamples(float lo, float hi, float spacing, int layers, int& interiorBegin, int& interiorEnd) {
    const int n = std::max(1, static_cast<int>(std::lround((hi - lo) / spacing)));
    const float step = (hi - lo) / static_cast<float>(n);
    std::vector<float> v;
    for (int l = layers - 1; l >= 0; --l) v.push_back(lo - (static_cast<float>(l) + 0.5f) * spacing);
    interiorBegin = static_cast<int>(v.size());
    for (int i = 0; i < n; ++i) v.push_back(lo + (static_cast<float>(i) + 0.5f) * step);
    interiorEnd = static_cast<int>(v.size());
    for (int l = 0; l < layers; ++l) v.push_back(hi + (static_cast<float>(l) + 0.5f) * spacing);
    return v;
}

/// Psi_b = rho0 / sum_k W(x_b - x_k), Akinci's inverse kernel sum, taken over the whole sampling
/// lattice: the wall sheets, the rest-state fluid lattice inside the box and virtual sheets outside.
/// A wall sample so gets the volume it would have inside fluid at rest, and a fluid particle at rest
/// next to a wall whose sheets cover its support sees exactly rho0: neither pushed off (floating) nor
/// pulled in. Summing over the wall samples alone, as for a lone sheet in the paper, leaves the sums
/// half empty at the wall's faces and gave +5 % (two sheets) to +15 % (one sheet) of density in the
/// fluid layer on the floor of the hydrostatic tank, enough to throw the fluid off the floor.
template <class K>
void computePsi(WallSamples& b, const std::vector<glm::vec3>& lattice, const Box& latticeBox, const K& kernel, float rho0) {
    SpatialHash grid(latticeBox.min, latticeBox.max, kernel.support());
    grid.build(lattice);
    std::vector<glm::vec3> sorted(lattice.size());
    for (std::size_t k = 0; k < lattice.size(); ++k) sorted[k] = lattice[grid.order()[k]];
    const std::size_t n = b.position.size();
    b.psi.resize(n);
    const float support = kernel.support();
    par::forEach(n, par::Split::Even, 0, [=, &grid, &sorted, &b](std::size_t i) {
        float sum = 0.0f;
        grid.forEachNeighbor(sorted, b.position[i], support, [&](std::uint32_t, float r2) { sum += kernel.density(r2); });
        b.psi[i] = rho0 / sum;  // the sum includes the sample itself, so it is > 0
    });
}

}  // namespace

int defaultWallLayers(KernelKind kernel, float h, float spacing) {
    // A fluid particle at s/2 from the wall sees sheet n (n = 1, 2, ...) at distance n s.
    const float support = kernelSupport(kernel, h);
    return std::clamp(static_cast<int>(std::ceil(support / spacing - 1.0f - 1e-4f)), 1, 8);
}

WallSamples makeBoxWallSamples(const Box& domain, float spacing, int layers, KernelKind kernel, float h, float rho0) {
    WallSamples b;
    const float support = kernelSupport(kernel, h);
    // The lattice for Psi reaches one support beyond the outermost sheet, so that sheet is not
    // over-weighted either (see computePsi).
    const int virtualLayers = layers + static_cast<int>(std::ceil(support / spacing));
    int bx0, bx1, by0, by1, bz0, bz1;
    const auto xs = axisSamples(domain.min.x, domain.max.x, spacing, virtualLayers, bx0, bx1);
    const auto ys = axisSamples(domain.min.y, domain.max.y, spacing, virtualLayers, by0, by1);
    const auto zs = axisSamples(domain.min.z, domain.max.z, spacing, virtualLayers, bz0, bz1);
    // Index distance outside the interior along one axis (0 inside).
    const auto outside = [](int i, int lo, int hi) { return i < lo ? lo - i : (i >= hi ? i - hi + 1 : 0); };
    std::vector<glm::vec3> pts, lattice;
    for (int k = 0; k < static_cast<int>(zs.size()); ++k)
        for (int j = 0; j < static_cast<int>(ys.size()); ++j)
            for (int i = 0; i < static_cast<int>(xs.size()); ++i) {
                const int depth = std::max({outside(i, bx0, bx1), outside(j, by0, by1), outside(k, bz0, bz1)});
                const glm::vec3 p(xs[static_cast<std::size_t>(i)], ys[static_cast<std::size_t>(j)], zs[static_cast<std::size_t>(k)]);
                lattice.push_back(p);
                if (depth >= 1 && depth <= layers) pts.push_back(p);
            }
    const glm::vec3 grow(static_cast<float>(layers) * spacing);
    b.bounds = Box{domain.min - grow, domain.max + grow};
    b.grid = SpatialHash(b.bounds.min, b.bounds.max, support);
    b.grid.build(pts);
    b.position.resize(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) b.position[k] = pts[b.grid.order()[k]];
    const glm::vec3 vgrow(static_cast<float>(virtualLayers) * spacing);
    const Box latticeBox{domain.min - vgrow, domain.max + vgrow};
    switch (kernel) {
        case KernelKind::CubicSpline: computePsi(b, lattice, latticeBox, CubicSplineSet(h), rho0); break;
        case KernelKind::Muller: computePsi(b, lattice, latticeBox, MullerSet(h), rho0); break;
        case KernelKind::Gaussian: computePsi(b, lattice, latticeBox, GaussianSet(h), rho0); break;
    }
    return b;
}

}  // namespace sph
