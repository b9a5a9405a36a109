// Viscosity: a_i = mu / rho_i sum_j V_j L(r_ij) (v_j - v_i) (Morris et al. 1997, "Modeling low
// Reynolds number incompressible flows using SPH"). m_i a_i = mu V_i V_j (v_j - v_i) L is
// antisymmetric in i, j, so momentum is conserved. The walls are free-slip unless
// viscosity.wall_friction f > 0: then the wall samples (walls, obstacles, bodies) take their share,
// mu f / rho_i sum_b V_b L(r_ib) (v_b - v_i), V_b = Psi_b / rho0 (Akinci et al. 2012's boundary
// viscosity; its reaction moves the bodies: addWallReactions). Its explicit step limit is dt <= 0.125 h^2 / nu (Morris et al. 1997); WCSPH's
// pressure pass takes the term into its own loop over the pairs (PairTerm::MorrisViscosity).
//
// viscosity.method = "implicit" (the solver of Weiler, Koschier, Brand & Bender 2018) solves instead, once
// the step's dt is known, (I - dt mu / rho_i Lap) v = v* for all particles at once, by matrix-free
// conjugate gradients, preconditioned, warm-started from the last step's viscous acceleration. It has no
// step limit: honey at a centimetre spacing takes the CFL step. Lap is the explicit method's (Morris),
// not Weiler's 2 (d + 2) sum_j V_j ((v_ij . x_ij) / (r^2 + 0.01 h^2)) grad W_ij: on a perfect lattice at
// h = 1.2 spacings Weiler's gives -15 % of the analytic Laplacian of a shear wave and Morris' -3 % (the
// shear-wave test: -24 % against +0.9 %; docs/method.md), and both methods then solve the same equation.
#include "sim/effects/effect.hpp"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "sim/effects/pair_visit.hpp"
#include "sim/effects/viscosity_terms.hpp"
#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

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
    par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
        vx[i] = v[i].x;
        vy[i] = v[i].y;
        vz[i] = v[i].z;
    });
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

float wallFriction(const SolverParams& p) { return effectParamValue(p, Effect::Viscosity, "wall_friction"); }

/// The walls' share (Akinci et al. 2012's boundary viscosity): sum_b V_b L(r_ib) (v_b - x_i), V_b = Psi_b / rho0,
/// v_b the sample's velocity (a moving solid's; 0 at rest); x is the velocity field the sum is taken of.
template <class K>
glm::vec3 wallSum(const Context& c, const K& k, std::size_t i, glm::vec3 xi, bool withSampleVelocity) {
    const auto wv = c.wallVelocities();
    const float invRho0 = 1.0f / c.params.rho0;
    glm::vec3 s(0.0f);
    stages::forWallPairs(c, i, [&](std::size_t b, float, float, float, float r, float psi) {
        const glm::vec3 vb = withSampleVelocity && wv.x ? glm::vec3(wv.x[b], wv.y[b], wv.z[b]) : glm::vec3(0.0f);
        s += (psi * invRho0 * k.viscLap(r)) * (vb - xi);
    });
    return s;
}

/// Particle i's explicit viscous acceleration, the walls' friction with it.
template <class K>
glm::vec3 explicitTerm(const Context& c, const K& k, std::size_t i) {
    glm::vec3 lap = viscousSum(c, k, i);
    if (const float f = wallFriction(c.params); f > 0.0f) lap += f * wallSum(c, k, i, c.state.velocity[i], true);
    return (c.params.mu / c.state.density[i]) * lap;
}

template <class K>
void viscosityPass(Context& c, const K& k) {
    stages::gatherVelocities(c);
    const std::size_t n = c.size();
    glm::vec3* acc = c.state.acceleration.data();
    // pair work varies; each sum still has one order
    par::forEach(n, par::Split::Chunks, 256, [=](std::size_t i) {
        acc[i] += explicitTerm(c, k, i);
    });
}

bool implicitMethod(const SolverParams& p) { return effectParamValue(p, Effect::Viscosity, "method") > 0.5f; }

/// The implicit solve's matrix over the step's neighbourhoods, the explicit method's own Laplacian (so
/// both methods discretise the same equation), its pair weights computed once a step:
///   (A x)_i = x_i + sum_j w_ij (x_i - x_j) + d_i x_i,  w_ij = dt mu / rho_i V_j L(r_ij),
///   d_i = dt mu / rho_i f sum_b V_b L(r_ib) (the walls' friction; their velocities go to the right-hand side).
/// A is symmetric (w_ij = dt mu m L / (rho_i rho_j)) and positive definite; its 3x3 diagonal blocks are
/// multiples of I, so the block-Jacobi preconditioner is Jacobi's.
class ImplicitSystem {
public:
    template <class K>
    void build(const Context& c, const K& k, float dt, float friction) {
        const std::size_t n = c.size();
        const float* vol = c.work.vol.data();
        start_.assign(n + 1, 0);
        par::forEach(n, par::Split::Chunks, 256, [=, this](std::size_t i) {
            std::uint32_t count = 0;
            stages::forFluidPairs(c, i, [&](std::size_t, float, float, float, float) { ++count; });
            start_[i + 1] = count;
        });
        for (std::size_t i = 0; i < n; ++i) start_[i + 1] += start_[i];
        nbr_.resize(start_[n]);
        w_.resize(start_[n]);
        wall_.assign(n, 0.0f);
        diag_.resize(n);
        par::forEach(n, par::Split::Chunks, 256, [=, this](std::size_t i) {
            const float f = dt * c.params.mu / c.state.density[i];
            std::uint32_t e = start_[i];
            float sum = 0.0f;
            stages::forFluidPairs(c, i, [&](std::size_t j, float, float, float, float r) {
                nbr_[e] = static_cast<std::uint32_t>(j);
                w_[e] = f * vol[j] * k.viscLap(r);
                sum += w_[e++];
            });
            if (friction > 0.0f)
                stages::forWallPairs(c, i, [&](std::size_t, float, float, float, float r, float psi) {
                    wall_[i] += f * friction * psi / c.params.rho0 * k.viscLap(r);
                });
            diag_[i] = 1.0f / (1.0f + sum + wall_[i]);
        });
    }
    [[nodiscard]] glm::vec3 apply(const std::vector<glm::vec3>& x, std::size_t i) const {
        glm::vec3 s = (1.0f + wall_[i]) * x[i];
        for (std::uint32_t e = start_[i]; e < start_[i + 1]; ++e) s += w_[e] * (x[i] - x[nbr_[e]]);
        return s;
    }
    [[nodiscard]] float diagonalInverse(std::size_t i) const { return diag_[i]; }

private:
    std::vector<std::uint32_t> start_, nbr_;
    std::vector<float> w_, wall_, diag_;
};

double dotAll(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    double s = 0.0;  // serial, in double: one order for any thread count
    for (std::size_t i = 0; i < a.size(); ++i) s += static_cast<double>(glm::dot(a[i], b[i]));
    return s;
}

class Viscosity final : public ForceEffect {
public:
    void resize(std::size_t n) override { accel_.resize(n, glm::vec3(0.0f)); }
    void reorder(const std::vector<std::uint32_t>& order) override {
        if (accel_.size() != order.size()) return;
        std::vector<glm::vec3> moved(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) moved[k] = accel_[order[k]];
        accel_.swap(moved);
    }
    void addForces(Context& c) override {
        if (implicitMethod(c.params)) return;  // solveVelocities, once dt is known
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { viscosityPass(c, k); });
    }
    [[nodiscard]] glm::vec3 termOf(const Context& c, std::size_t i) const override {
        if (implicitMethod(c.params)) return i < accel_.size() ? accel_[i] : glm::vec3(0.0f);
        glm::vec3 a(0.0f);
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { a = explicitTerm(c, k, i); });
        return a;
    }
    [[nodiscard]] PairTerm pairTerm(const SolverParams& p) const override {
        // the fused pass has no wall term: with friction the effect runs its own
        return implicitMethod(p) || wallFriction(p) > 0.0f ? PairTerm::None : PairTerm::MorrisViscosity;
    }
    [[nodiscard]] bool implicit(const SolverParams& p) const override { return implicitMethod(p); }
    void solveVelocities(Context& c, float dt) override {
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { solve(c, k, dt); });
    }
    [[nodiscard]] SolveReport lastSolve() const override { return report_; }
    /// The wall friction's reaction on each sample: F_b = -sum_i m mu f / rho_i V_b L(r_ib) (v_b - v_i),
    /// with the fluid's velocities at the time the bodies' forces are collected (after the pressure
    /// solve: the implicit solve's friction acted on those).
    void addWallReactions(const Context& c, std::vector<glm::vec3>& force) const override {
        const float friction = wallFriction(c.params);
        if (!(friction > 0.0f) || !c.boundary || !c.wallFluid) return;
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            const auto pxSet_ = c.fluidXYZ();
            const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
            const auto wSet_ = c.wallArrays();
            const float *wx = wSet_.x, *wy = wSet_.y, *wz = wSet_.z, *psi = wSet_.psi;
            const auto wv = c.wallVelocities();
            const glm::vec3* v = c.state.velocity.data();
            const float* rho = c.state.density.data();
            const std::int32_t* owner = c.boundary->owner.data();
            const float s2 = c.support2();
            const float coef = c.particleMass * c.params.mu * friction / c.params.rho0;
            const std::size_t nb = std::min(force.size(), c.boundary->owner.size());
            par::forEach(nb, par::Split::Chunks, 256, [=, &c, &force](std::size_t b) {
                if (owner[b] < 0) return;  // the domain's walls: nothing to move
                const glm::vec3 vb = wv.x ? glm::vec3(wv.x[b], wv.y[b], wv.z[b]) : glm::vec3(0.0f);
                glm::vec3 sum(0.0f);
                c.wallFluid->visit(b, [&](auto exact, const std::uint32_t* idx, std::uint32_t jb, std::uint32_t je) {
                    for (std::uint32_t n = jb; n < je; ++n) {
                        const std::uint32_t i = spanIndex<decltype(exact)>(idx, n);
                        const float dx = px[i] - wx[b], dy = py[i] - wy[b], dz = pz[i] - wz[b];
                        const float r2 = dx * dx + dy * dy + dz * dz;
                        if (r2 >= s2 || r2 <= 0.0f) continue;
                        sum += (k.viscLap(std::sqrt(r2)) / rho[i]) * (vb - v[i]);
                    }
                });
                force[b] -= (coef * psi[b]) * sum;
            });
        });
    }

private:
    /// Preconditioned conjugate gradients on A v = v*, from v* + dt a_last.
    template <class K>
    void solve(Context& c, const K& k, float dt) {
        const std::size_t n = c.size();
        const float friction = wallFriction(c.params);
        sys_.build(c, k, dt, friction);
        const ImplicitSystem& sys = sys_;
        std::vector<glm::vec3>& v = c.state.velocity;
        const std::vector<glm::vec3> vStar = v;
        std::vector<glm::vec3> b = v;  // A v = v* + dt mu / rho_i f sum_b V_b L v_b (moving samples' velocities)
        if (friction > 0.0f && c.wallVelocities().x) {
            for (std::size_t i = 0; i < n; ++i) {
                const glm::vec3 moving = wallSum(c, k, i, glm::vec3(0.0f), true);
                b[i] += (dt * c.params.mu / c.state.density[i] * friction) * moving;
            }
        }
        accel_.resize(n, glm::vec3(0.0f));
        x_.resize(n);
        r_.resize(n);
        z_.resize(n);
        p_.resize(n);
        ap_.resize(n);
        inv_.resize(n);
        par::forEach(n, par::Split::Even, 0, [=, this, &vStar](std::size_t i) {
            x_[i] = vStar[i] + dt * accel_[i];
        });
        par::forEach(n, par::Split::Chunks, 256, [=, this, &sys, &b](std::size_t i) {
            inv_[i] = sys.diagonalInverse(i);
            r_[i] = b[i] - sys.apply(x_, i);
            z_[i] = inv_[i] * r_[i];
        });
        p_ = z_;
        const double bb = std::max(dotAll(b, b), 1e-30);
        const float tol = effectParamValue(c.params, Effect::Viscosity, "tolerance");
        const int maxIt = static_cast<int>(effectParamValue(c.params, Effect::Viscosity, "max_iterations"));
        double rz = dotAll(r_, z_);
        double rr = dotAll(r_, r_);
        int it = 0;
        while (it < maxIt && std::sqrt(rr / bb) > tol) {
            par::forEach(n, par::Split::Chunks, 256, [=, this, &sys](std::size_t i) {
                ap_[i] = sys.apply(p_, i);
            });
            const double pap = dotAll(p_, ap_);
            if (!(pap > 0.0)) break;
            const float alpha = static_cast<float>(rz / pap);
            par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
                x_[i] += alpha * p_[i];
                r_[i] -= alpha * ap_[i];
                z_[i] = inv_[i] * r_[i];
            });
            const double rzNew = dotAll(r_, z_);
            rr = dotAll(r_, r_);
            const float beta = static_cast<float>(rzNew / rz);
            rz = rzNew;
            par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
                p_[i] = z_[i] + beta * p_[i];
            });
            ++it;
        }
        report_ = {it, static_cast<float>(std::sqrt(rr / bb))};
        for (std::size_t i = 0; i < n; ++i) {
            accel_[i] = (x_[i] - vStar[i]) / dt;
            v[i] = x_[i];
        }
    }

    std::vector<glm::vec3> accel_;  ///< the last solve's viscous acceleration (the warm start, the inspector)
    std::vector<glm::vec3> x_, r_, z_, p_, ap_;
    std::vector<float> inv_;
    ImplicitSystem sys_;
    SolveReport report_;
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
    ParamSpec method = tableParam("viscosity", "method", "", "explicit (Morris 1997, the lecture's; dt <= h^2 / (8 nu)) or implicit (Weiler et al. 2018: no step limit)",
                                  0, 1, 0, {.shown = true}, ParamKind::Choice);
    method.choices = {"explicit", "implicit"};
    e.params.push_back(method);
    e.params.push_back(tableParam("viscosity", "wall_friction", "",
                                  "the walls', obstacles' and bodies' share of the viscosity (Akinci et al. 2012): 0 free-slip, 1 as the fluid's own",
                                  0.0, 10.0, 0.0, {.shown = true, .min = 0.0f, .max = 2.0f, .logarithmic = false, .format = "%.2f"}));
    e.params.push_back(tableParam("viscosity", "tolerance", "", "the implicit solve stops at this residual, relative to |v*|", 1e-7, 0.1, 1e-4,
                                  {.shown = false}));
    e.params.push_back(tableParam("viscosity", "max_iterations", "", "the implicit solve's iterations at most, per step", 1, 1000, 100,
                                  {.shown = false}, ParamKind::Integer));
    e.stepLimit = StepLimitSpec{"viscous", "0.125 h^2 rho0 / mu", "the viscosity needs dt <= h^2 / (8 nu)", 0, [](const SolverParams& p) {
                                    return p.mu > 0.0f && !implicitMethod(p) ? 0.125f * p.h * p.h * p.rho0 / p.mu
                                                                               : std::numeric_limits<float>::infinity();
                                }};
    e.describe = [](const SolverParams& p) {
        char b[128];
        std::snprintf(b, sizeof b, "mu = %g Pa s (nu = %g m^2/s), %s", static_cast<double>(p.mu), static_cast<double>(p.mu / p.rho0),
                      implicitMethod(p) ? "implicit (conjugate gradients, Jacobi-preconditioned, warm-started)" : "explicit");
        return std::string(b);
    };
    e.colour = {0.35f, 0.95f, 0.45f};
    e.create = [] { return std::make_unique<Viscosity>(); };
    return e;
}

}  // namespace sph::effects
