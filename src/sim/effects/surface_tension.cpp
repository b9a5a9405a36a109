// Surface tension and adhesion: Akinci, Akinci & Teschner 2013, "Versatile surface tension and adhesion
// for SPH fluids" (ACM TOG 32(6)).
//   cohesion   a_i -= gamma sum_j K_ij m_j C(r) x_ij / r    (C: repulsive below 0.27 H, attractive above)
//   curvature  a_i -= gamma sum_j K_ij (n_i - n_j),  n_i = H sum_j V_j grad W_ij  (zero inside, ~1 at the surface)
//   K_ij = 2 rho0 / (rho_i + rho_j)                          (corrects the surface's particle deficiency)
//   adhesion   a_i -= beta sum_k Psi_k A(r) x_ik / r        (the wall samples: walls, obstacles, bodies)
// with H the kernel support. The paper's gamma is a model coefficient, not sigma: a scene states sigma in
// N/m and gamma = sigma / (kSigmaPerGamma rho0^2 H^2). The pair forces' surface stress scales as
// gamma rho0^2 H^2 (Kirkwood-Buff: sigma = pi/8 n^2 int f(r) r^4 dr for a pair force f, here
// gamma m^2 C); kSigmaPerGamma (akinci_splines.hpp) was measured from Rayleigh's mode-2 frequency of a
// free drop, and the Young-Laplace jump of a resting drop checks it from the statics
// (tests/sim/effects/surface_tension_test.cpp, docs/method.md). The cohesion and curvature terms are antisymmetric in
// i, j (K_ij and C are symmetric), so they conserve momentum; adhesion pulls the fluid toward the
// solids (its reaction on bodies is left out: one-way, as the solids' other forces on the fluid).
#include "sim/effects/effect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim/effects/akinci_splines.hpp"
#include "sim/effects/pair_visit.hpp"
#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::effects {

namespace {

using stages::Context;

struct Coefficients {
    float gamma = 0.0f, beta = 0.0f;
};

class SurfaceTension final : public ForceEffect {
public:
    void resize(std::size_t n) override { normal_.resize(n); }

    void addForces(Context& c) override {
        const std::size_t n = c.size();
        normal_.resize(n);
        withKernelNormals(c);
        glm::vec3* acc = c.state.acceleration.data();
        const Coefficients k = coefficients(c);
        par::forEach(n, par::Split::Chunks, 256, [=, this](std::size_t i) {
            acc[i] += sum(c, k, i);
        });
    }

    [[nodiscard]] glm::vec3 termOf(const Context& c, std::size_t i) const override {
        if (normal_.size() != c.size()) return glm::vec3(0.0f);
        return sum(c, coefficients(c), i);
    }

private:
    [[nodiscard]] Coefficients coefficients(const Context& c) const {
        const float H = c.support;
        const float sigma = effectParamValue(c.params, Effect::SurfaceTension, "sigma");
        return {akinciGamma(sigma, c.params.rho0, H), effectParamValue(c.params, Effect::SurfaceTension, "adhesion")};
    }

    /// n_i = H sum_j V_j grad W_ij for every particle.
    void withKernelNormals(const Context& c) {
        stages::withKernel(c.params.kernel, c.params.h, [&](const auto& kernel) {
            const std::size_t n = c.size();
            const float* vol = c.work.vol.data();
            const float H = c.support;
            par::forEach(n, par::Split::Chunks, 256, [=, this](std::size_t i) {
                glm::vec3 s(0.0f);
                stages::forFluidPairs(c, i, [&](std::size_t j, float dx, float dy, float dz, float r) {
                    s += (vol[j] * kernel.gradient(r) / r) * glm::vec3(dx, dy, dz);
                });
                normal_[i] = H * s;
            });
        });
    }

    /// Particle i's acceleration from cohesion, curvature and adhesion.
    [[nodiscard]] glm::vec3 sum(const Context& c, const Coefficients& k, std::size_t i) const {
        const AkinciSplines sp(c.support);
        const float m = c.particleMass;
        const float rho0 = c.params.rho0;
        const float* rho = c.state.density.data();
        const glm::vec3 ni = normal_[i];
        glm::vec3 st(0.0f);
        stages::forFluidPairs(c, i, [&](std::size_t j, float dx, float dy, float dz, float r) {
            const float kij = 2.0f * rho0 / (rho[i] + rho[j]);
            st += kij * ((m * sp.cohesion(r) / r) * glm::vec3(dx, dy, dz) + (ni - normal_[j]));
        });
        glm::vec3 adh(0.0f);
        if (k.beta > 0.0f) {
            stages::forWallPairs(c, i, [&](std::size_t, float dx, float dy, float dz, float r, float psi) {
                adh += (psi * sp.adhesion(r) / r) * glm::vec3(dx, dy, dz);
            });
        }
        return -k.gamma * st - k.beta * adh;
    }

    std::vector<glm::vec3> normal_;  ///< n_i of the step (sorted order)
};

}  // namespace

EffectInfo surfaceTensionEffect() {
    EffectInfo e;
    e.name = "surface_tension";
    e.summary = "cohesion, curvature and adhesion to the solids (Akinci, Akinci & Teschner 2013)";
    e.needs = {.neighbors = true, .density = true, .velocities = false, .volumes = true};
    e.params = {tableParam("surface_tension", "sigma", "N/m", "the surface tension coefficient (water 0.0728; a centimetre-spaced demo needs 1-100: exaggerated)",
                        0.0, 1e4, 1.0, {.shown = true, .min = 0.0f, .max = 200.0f, .logarithmic = true, .format = "%.3g N/m"}),
                tableParam("surface_tension", "adhesion", "", "Akinci's beta: how strongly the fluid clings to walls, obstacles and bodies (0: not at all)", 0.0,
                        1e4, 0.0, {.shown = true, .min = 0.0f, .max = 200.0f, .logarithmic = true, .format = "%.3g"})};
    // capillary waves at the shortest wavelength the particles resolve (two spacings): sqrt(2 pi sigma / (rho0 lambda))
    e.speedScale = [](const SolverParams& p) {
        const float sigma = effectParamValue(p, Effect::SurfaceTension, "sigma");
        return std::sqrt(2.0f * std::numbers::pi_v<float> * sigma / (p.rho0 * 2.0f * p.spacing));
    };
    // The cohesion pulls the fluid together with a stress of about sigma / h (its pair force over the
    // support); WCSPH's EOS gives B gamma x at a small compression x (B x for the ideal-gas form), so
    // holding it at 10 % needs B >= sigma / (gamma 0.1 h). Measured on a 10 cm drop (1,000 particles at 1 cm, h = 1.2 cm,
    // sigma = 20 N/m, adhesion 40, falling from a plate): the floor is 2,381 Pa, and B = 3,000 Pa holds it
    // at 8.9 % at most, 1,000 Pa at 21 %, 100 Pa at 73 %; at 30 Pa and below (the lecture's B = 3 Pa)
    // it collapses to 40-85 rho0 and a frame never finishes.
    e.stiffnessFloor = [](const SolverParams& p) {
        const float sigma = effectParamValue(p, Effect::SurfaceTension, "sigma");
        const float slope = p.eos == Eos::Tait ? p.gamma : 1.0f;  // dp/dx at rest, in units of B
        return sigma / (slope * kStiffnessFloorCompression * p.h);
    };
    e.describe = [](const SolverParams& p) {
        char b[160];
        std::snprintf(b, sizeof b, "sigma = %g N/m, adhesion beta = %g", static_cast<double>(effectParamValue(p, Effect::SurfaceTension, "sigma")),
                      static_cast<double>(effectParamValue(p, Effect::SurfaceTension, "adhesion")));
        return std::string(b);
    };
    e.colour = {1.00f, 0.55f, 0.75f};
    e.create = [] { return std::make_unique<SurfaceTension>(); };
    return e;
}

}  // namespace sph::effects
