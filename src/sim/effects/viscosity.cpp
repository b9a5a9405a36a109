// Viscosity: a_i = mu / rho_i sum_j V_j L(r_ij) (v_j - v_i) (Morris et al. 1997, "Modeling low
// Reynolds number incompressible flows using SPH"). m_i a_i = mu V_i V_j (v_j - v_i) L is
// antisymmetric in i, j, so momentum is conserved. The walls are free-slip: no viscous stress from
// wall particles. Its explicit step limit is dt <= 0.125 h^2 / nu (Morris et al. 1997); WCSPH's
// pressure pass takes the term into its own loop over the pairs (PairTerm::MorrisViscosity).
#include "sim/effects/effect.hpp"

#include <cmath>
#include <limits>

#include "sim/effects/viscosity_terms.hpp"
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

}  // namespace sph::stages

namespace sph::effects {

namespace {

using stages::Context;
using stages::Vec3Sum;
using stages::withKernel;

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
        const Vec3Sum d = stages::viscositySpan<decltype(exact)>(k, idx, b, e, px, py, pz, vx, vy, vz, vol, xi, yi, zi, ui, vi, wi, s2);
        lx += d.x;
        ly += d.y;
        lz += d.z;
    });
    return {lx, ly, lz};
}

template <class K>
void viscosityPass(Context& c, const K& k) {
    stages::gatherVelocities(c);
    const std::size_t n = c.size();
    const float* rho = c.state.density.data();
    glm::vec3* acc = c.state.acceleration.data();
    const float mu = c.params.mu;
#pragma omp parallel for schedule(dynamic, 256)  // pair work varies; each sum still has one order
    for (std::size_t i = 0; i < n; ++i) acc[i] += (mu / rho[i]) * viscousSum(c, k, i);
}

class Viscosity final : public ForceEffect {
public:
    void addForces(Context& c) override {
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { viscosityPass(c, k); });
    }
    [[nodiscard]] glm::vec3 termOf(const Context& c, std::size_t i) const override {
        glm::vec3 a(0.0f);
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { a = (c.params.mu / c.state.density[i]) * viscousSum(c, k, i); });
        return a;
    }
    [[nodiscard]] PairTerm pairTerm() const override { return PairTerm::MorrisViscosity; }
};

}  // namespace

EffectInfo viscosityEffect() {
    EffectInfo e;
    e.name = "viscosity";
    e.summary = "explicit viscosity, mu / rho_i sum_j V_j L(r_ij) (v_j - v_i) (Morris et al. 1997)";
    e.needs = {.neighbors = true, .density = true, .velocities = true, .volumes = true};
    ParamSpec mu;
    mu.table = "solver";
    mu.key = "mu";
    mu.alias = "mu";
    mu.unit = "Pa s";
    mu.help = "dynamic viscosity: how strongly neighbours' velocities pull together (water 0.001, honey 10)";
    mu.min = 0.0;
    mu.max = 1e4;
    mu.def = 3.5;
    mu.panel = {.shown = true, .min = 0.0f, .max = 1000.0f, .logarithmic = true, .format = "%.4g Pa s"};
    mu.field = &SolverParams::mu;
    e.params.push_back(mu);
    e.stepLimit = StepLimitSpec{"viscous", "0.125 h^2 rho0 / mu", "the viscosity needs dt <= h^2 / (8 nu)", 0, [](const SolverParams& p) {
                                    return p.mu > 0.0f ? 0.125f * p.h * p.h * p.rho0 / p.mu : std::numeric_limits<float>::infinity();
                                }};
    e.describe = [](const SolverParams& p) {
        char b[128];
        std::snprintf(b, sizeof b, "mu = %g Pa s (nu = %g m^2/s)", static_cast<double>(p.mu), static_cast<double>(p.mu / p.rho0));
        return std::string(b);
    };
    e.colour = {0.35f, 0.95f, 0.45f};
    e.create = [] { return std::make_unique<Viscosity>(); };
    return e;
}

}  // namespace sph::effects
