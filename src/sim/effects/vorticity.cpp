// Vorticity confinement (Fedkiw, Stam & Jensen 2001; in SPH as Macklin & Mueller 2013): the swirl that
// a coarse particle resolution damps is pushed back into its vortices.
//   omega_i = sum_j V_j grad_i W_ij x (v_j - v_i)             (the SPH curl of v)
//   eta_i   = sum_j V_j (|omega_j| - |omega_i|) grad_i W_ij    (the gradient of |omega|)
//   a_i    += s epsilon (N_i x omega_i),  N_i = eta_i / |eta_i|
// Confinement adds energy (that is its point), so it is bounded: s <= 1 scales it so that its power
// sum_i m a_i . v_i never exceeds the power the fluid's viscosity takes out in the same step,
// sum_i m (mu / rho_i) sum_j V_j L(r_ij) (v_i - v_j) . v_i (Morris' term, the viscosity effect's). It
// can give back what the viscosity took, never more: a tank at rest stays at rest and the kinetic energy
// of a free flow never grows (tests/sim/effects/vorticity_test.cpp). The micropolar model (Bender et al.
// 2018) is energy-consistent by construction and needs an angular velocity per particle and its own
// integration; confinement is one pass and one knob, which is what a demo's slider wants.
#include "sim/effects/effect.hpp"

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "sim/effects/pair_visit.hpp"
#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::effects {

namespace {

using stages::Context;

class Vorticity final : public ForceEffect {
public:
    void addForces(Context& c) override {
        compute(c);
        glm::vec3* acc = c.state.acceleration.data();
        const std::size_t n = c.size();
        for (std::size_t i = 0; i < n; ++i) acc[i] += accel_[i];
    }

    [[nodiscard]] glm::vec3 termOf(const Context& c, std::size_t i) const override {
        return accel_.size() == c.size() ? accel_[i] : glm::vec3(0.0f);
    }

private:
    void compute(const Context& c) {
        const std::size_t n = c.size();
        omega_.resize(n);
        omegaLen_.resize(n);
        accel_.assign(n, glm::vec3(0.0f));
        power_.resize(n);
        dissipation_.resize(n);
        const float eps = effectParamValue(c.params, Effect::Vorticity, "epsilon");
        if (!(eps > 0.0f)) return;
        const glm::vec3* v = c.state.velocity.data();
        const float* vol = c.work.vol.data();
        const float* rho = c.state.density.data();
        const float m = c.particleMass;
        const float mu = c.has(Effect::Viscosity) ? c.params.mu : 0.0f;  // no viscosity listed: nothing taken, nothing given back
        stages::withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            par::forEach(n, par::Split::Chunks, 256, [=, this](std::size_t i) {
                glm::vec3 w(0.0f), lap(0.0f);
                stages::forFluidPairs(c, i, [&](std::size_t j, float dx, float dy, float dz, float r) {
                    const glm::vec3 grad = (k.gradient(r) / r) * glm::vec3(dx, dy, dz);
                    w += vol[j] * glm::cross(grad, v[j] - v[i]);
                    lap += (vol[j] * k.viscLap(r)) * (v[j] - v[i]);
                });
                omega_[i] = w;
                omegaLen_[i] = glm::length(w);
                dissipation_[i] = -m * (mu / rho[i]) * glm::dot(lap, v[i]);
            });
            par::forEach(n, par::Split::Chunks, 256, [=, this](std::size_t i) {
                const float wi = omegaLen_[i];
                glm::vec3 eta(0.0f);
                stages::forFluidPairs(c, i, [&](std::size_t j, float dx, float dy, float dz, float r) {
                    eta += (vol[j] * (omegaLen_[j] - wi) * k.gradient(r) / r) * glm::vec3(dx, dy, dz);
                });
                const float len = glm::length(eta);
                accel_[i] = len > 1e-12f ? eps * glm::cross(eta / len, omega_[i]) : glm::vec3(0.0f);
                power_[i] = m * glm::dot(accel_[i], v[i]);
            });
        });
        // the bound: serial sums in double (one order for any thread count)
        double power = 0.0, dissipation = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            power += power_[i];
            dissipation += dissipation_[i];
        }
        if (power > 0.0 && power > dissipation) {
            const float s = dissipation > 0.0 ? static_cast<float>(dissipation / power) : 0.0f;
            for (glm::vec3& a : accel_) a *= s;
        }
    }

    std::vector<glm::vec3> omega_, accel_;
    std::vector<float> omegaLen_, power_, dissipation_;
};

}  // namespace

EffectInfo vorticityEffect() {
    EffectInfo e;
    e.name = "vorticity";
    e.summary = "vorticity confinement, a = epsilon N x omega, bounded by the viscosity's dissipation (Fedkiw et al. 2001; Macklin & Mueller 2013)";
    e.needs = {.neighbors = true, .density = true, .velocities = false, .volumes = true};
    e.params = {tableParam("vorticity", "epsilon", "m/s", "confinement strength: how hard the swirl is pushed back into its vortices (0: off)",
                           0.0, 100.0, 0.05, {.shown = true, .min = 0.0f, .max = 2.0f, .logarithmic = false, .format = "%.3f m/s"})};
    e.describe = [](const SolverParams& p) {
        char b[128];
        std::snprintf(b, sizeof b, "epsilon = %g m/s, at most the viscosity's dissipation",
                      static_cast<double>(effectParamValue(p, Effect::Vorticity, "epsilon")));
        return std::string(b);
    };
    e.colour = {0.40f, 0.80f, 1.00f};
    e.create = [] { return std::make_unique<Vorticity>(); };
    return e;
}

}  // namespace sph::effects
