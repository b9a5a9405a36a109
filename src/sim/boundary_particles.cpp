#include "sim/boundary_particles.hpp"

#include <algorithm>
#include <cmath>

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

template <class K>
void computePsi(BoundaryParticles& b, const K& kernel, float rho0) {
    const std::size_t n = b.position.size();
    b.psi.resize(n);
    const float support = kernel.support();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        float sum = 0.0f;
        b.grid.forEachNeighbor(b.position, b.position[i], support,
                               [&](std::uint32_t, float r2) { sum += kernel.density(r2); });
        b.psi[i] = rho0 / sum;  // sum includes the particle itself, so it is > 0
    }
}

}  // namespace

BoundaryParticles makeBoxBoundary(const Box& domain, float spacing, int layers, KernelKind kernel, float h, float rho0) {
    BoundaryParticles b;
    int bx0, bx1, by0, by1, bz0, bz1;
    const auto xs = axisSamples(domain.min.x, domain.max.x, spacing, layers, bx0, bx1);
    const auto ys = axisSamples(domain.min.y, domain.max.y, spacing, layers, by0, by1);
    const auto zs = axisSamples(domain.min.z, domain.max.z, spacing, layers, bz0, bz1);
    std::vector<glm::vec3> pts;
    for (int k = 0; k < static_cast<int>(zs.size()); ++k)
        for (int j = 0; j < static_cast<int>(ys.size()); ++j)
            for (int i = 0; i < static_cast<int>(xs.size()); ++i) {
                const bool inside = i >= bx0 && i < bx1 && j >= by0 && j < by1 && k >= bz0 && k < bz1;
                if (!inside) pts.emplace_back(xs[static_cast<std::size_t>(i)], ys[static_cast<std::size_t>(j)], zs[static_cast<std::size_t>(k)]);
            }
    const glm::vec3 grow(static_cast<float>(layers) * spacing);
    b.bounds = Box{domain.min - grow, domain.max + grow};
    const float support = kernelSupport(kernel, h);
    b.grid = SpatialHash(b.bounds.min, b.bounds.max, support);
    b.grid.build(pts);
    b.position.resize(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) b.position[k] = pts[b.grid.order()[k]];
    switch (kernel) {
        case KernelKind::CubicSpline: computePsi(b, CubicSplineSet(h), rho0); break;
        case KernelKind::Muller: computePsi(b, MullerSet(h), rho0); break;
        case KernelKind::Gaussian: computePsi(b, GaussianSet(h), rho0); break;
    }
    return b;
}

}  // namespace sph
