// Viscosity: a_i = mu / rho_i sum_j V_j L(r_ij) (v_j - v_i) (Morris et al. 1997, "Modeling low
// Reynolds number incompressible flows using SPH"). m_i a_i = mu V_i V_j (v_j - v_i) L is
// antisymmetric in i, j, so momentum is conserved. The walls are free-slip: no viscous stress from
// wall particles.
#include "sim/effects/viscosity_terms.hpp"

#include <cmath>

#include "sim/stages/context.hpp"

namespace sph::stages {

void gatherVelocities(Context& c) {
    const std::size_t n = c.size();
    Work& w = c.work;
    w.vx.resize(n);
    w.vy.resize(n);
    w.vz.resize(n);
    const glm::vec3* v = c.state.velocity.data();
    float* vx = w.vx.data();
    float* vy = w.vy.data();
    float* vz = w.vz.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        vx[i] = v[i].x;
        vy[i] = v[i].y;
        vz[i] = v[i].z;
    }
}

namespace {

/// sum_j V_j L(r_ij) (v_j - v_i) of particle i (the velocities' SoA gathered).
template <class K>
glm::vec3 viscousSum(const Context& c, const K& k, std::size_t i) {
    const float s2 = c.support2();
    const auto pxSet_ = c.fluidXYZ();
    const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
    const float* vx = c.work.vx.data();
    const float* vy = c.work.vy.data();
    const float* vz = c.work.vz.data();
    const float* vol = c.work.vol.data();
    const float xi = px[i], yi = py[i], zi = pz[i];
    const float ui = vx[i], vi = vy[i], wi = vz[i];
    float lx = 0.0f, ly = 0.0f, lz = 0.0f;
    c.fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
        const Vec3Sum d = viscositySpan<decltype(exact)>(k, idx, b, e, px, py, pz, vx, vy, vz, vol, xi, yi, zi, ui, vi, wi, s2);
        lx += d.x;
        ly += d.y;
        lz += d.z;
    });
    return {lx, ly, lz};
}

template <class K>
void viscosityPass(Context& c, const K& k) {
    gatherVelocities(c);
    const std::size_t n = c.size();
    const float* rho = c.state.density.data();
    glm::vec3* acc = c.state.acceleration.data();
    const float mu = c.params.mu;
#pragma omp parallel for schedule(dynamic, 256)  // pair work varies; each sum still has one order
    for (std::size_t i = 0; i < n; ++i) acc[i] += (mu / rho[i]) * viscousSum(c, k, i);
}

}  // namespace

glm::vec3 viscosityOf(const Context& c, std::size_t i) {
    glm::vec3 a(0.0f);
    withKernel(c.params.kernel, c.params.h, [&](const auto& k) { a = (c.params.mu / c.state.density[i]) * viscousSum(c, k, i); });
    return a;
}

void addViscosity(Context& c) {
    withKernel(c.params.kernel, c.params.h, [&](const auto& k) { viscosityPass(c, k); });
}

}  // namespace sph::stages
