// Two-way coupling of rigid bodies with the fluid (Akinci et al. 2012, "Versatile rigid-fluid
// coupling for incompressible SPH"): the force of the fluid on a body is the reaction of what its
// wall samples did to the fluid. Each pressure solver says, per fluid particle, with which coefficient
// the samples pushed it over its step (PressureSolver::couplingCoefficients); here each body sample b
// sums, over its fluid neighbours i (the transposed wall neighbourhood),
//   F_b = sum_i m (c_i + q_b) Psi_b grad W_ib,   grad W with the gradient's peak below it (as every
// wall term: pair_gradients.hpp), and the body's force and torque are sums over its samples, taken
// in sample order (the same for any thread count).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <glm/geometric.hpp>

#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

namespace {

template <class K>
void sampleForces(Context& c, const K& k, const std::vector<float>& coef, const float* sampleQ, const std::vector<Solid>& solids,
                  std::vector<glm::vec3>& force) {
    const WallSamples& wall = *c.boundary;
    const std::size_t nb = wall.position.size();
    force.assign(nb, glm::vec3(0.0f));
    const float s2 = c.support2(), eps2 = c.coincident2(), rp = k.gradientPeak(), m = c.particleMass;
    const auto pxSet_ = c.fluidXYZ();
    const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
    const auto wxSet_ = c.wallArrays();
    const float *wx = wxSet_.x, *wy = wxSet_.y, *wz = wxSet_.z, *psi = wxSet_.psi;
    const float* cf = coef.data();
    const Neighborhood& fluid = *c.wallFluid;
    const std::int32_t* owner = wall.owner.data();
    par::forEach(nb, par::Split::Chunks, 256, [=, &fluid, &solids, &force](std::size_t b) {
        const std::int32_t o = owner[b];
        if (o < 0 || !solids[static_cast<std::size_t>(o)].body) return;
        const float xb = wx[b], yb = wy[b], zb = wz[b], qb = sampleQ ? sampleQ[b] : 0.0f;
        glm::vec3 f(0.0f);
        fluid.visit(b, [&](auto exact, const std::uint32_t* idx, std::uint32_t jb, std::uint32_t je) {
            for (std::uint32_t n = jb; n < je; ++n) {
                const std::uint32_t i = spanIndex<decltype(exact)>(idx, n);
                const float dx = px[i] - xb, dy = py[i] - yb, dz = pz[i] - zb;
                const float r2 = dx * dx + dy * dy + dz * dz;
                if (!(decltype(exact)::value || r2 < s2) || r2 <= eps2) continue;
                const float r = std::sqrt(r2);
                const float g = (cf[i] + qb) * k.gradient(std::max(r, rp)) / r;
                f += g * glm::vec3(dx, dy, dz);
            }
        });
        force[b] = m * psi[b] * f;
    });
}

}  // namespace

void collectBodyForces(Context& c, const std::vector<float>& coef, const float* sampleQ, std::vector<Solid>& solids,
                       std::vector<glm::vec3>& scratch, const std::function<void(std::vector<glm::vec3>&)>& addReactions) {
    for (Solid& s : solids) {
        s.fluidForce = glm::vec3(0.0f);
        s.fluidTorque = glm::vec3(0.0f);
    }
    if (!c.boundary || !c.wallFluid || c.boundary->owner.empty()) return;
    withKernel(c.params.kernel, c.params.h, [&](const auto& k) { sampleForces(c, k, coef, sampleQ, solids, scratch); });
    if (addReactions) addReactions(scratch);
    const WallSamples& wall = *c.boundary;
    for (std::size_t b = 0; b < scratch.size(); ++b) {
        const std::int32_t o = wall.owner[b];
        if (o < 0) continue;
        Solid& s = solids[static_cast<std::size_t>(o)];
        if (!s.body) continue;
        const glm::vec3 xb(wall.grid.sortedX()[b], wall.grid.sortedY()[b], wall.grid.sortedZ()[b]);
        s.fluidForce += scratch[b];
        s.fluidTorque += glm::cross(xb - s.position, scratch[b]);
    }
}

}  // namespace sph::stages
