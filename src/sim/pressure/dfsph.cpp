// DFSPH: divergence-free SPH (Bender & Koschier 2015, "Divergence-free smoothed particle
// hydrodynamics", SCA; 2017, IEEE TVCG "Divergence-free SPH for incompressible and viscous fluids"),
// in the notation of ../shared/reference/solvers.md, with Akinci wall samples (Psi_b, static: v_b = 0).
//
// Per particle, from the positions of the step: the factor
//   beta_i = 1 / (|sum_j m grad W_ij + G_b,i|^2 + sum_j |m grad W_ij|^2),  G_b,i = sum_b Psi_b grad W_ib
// (the paper's alpha_i / rho_i; 0 where the denominator vanishes).
// Both solves are Jacobi iterations of the same two passes:
//   A  the density change rate d_i = sum_j m (v_i - v_j) . grad W_ij + v_i . G_b,i,
//   B  v_i -= s [sum_j m (c_i + c_j) grad W_ij + c_i G_b,i]  with a coefficient c_i per particle.
// Divergence-free solve (before the non-pressure forces): c_i = d_i beta_i where d_i > 0 and the
// particle has enough neighbours, s = 1 (the paper's kappa^v / rho = d alpha / (rho dt), times dt),
// until the average dt d_i / rho0 is below the divergence tolerance, at least once.
// Constant-density solve (on the predicted velocities v*): rho*_i = rho_i + dt d_i,
// c_i = max(rho*_i - rho0, 0) beta_i, s = 1/dt (kappa / rho = c / dt^2, times dt), until the average
// max(rho* - rho0, 0) / rho0 is below the tolerance, at least twice.
// Both keep the sum of their coefficients per particle: it is the step's pressure (p_i = rho_i^2
// (C_i / dt^2 + C^v_i / dt), the pressure that gives the same acceleration in the WCSPH force) and,
// halved, the next step's warm start (SPlisHSPlasH's choice).
#include <algorithm>
#include <cmath>

#include "sim/pressure/pair_gradients.hpp"
#include "sim/pressure/pressure_solver.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

namespace {

template <class T>
void permuteInto(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
    if (v.size() != order.size()) {
        v.assign(order.size(), T{});
        return;
    }
    scratch.resize(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
    v.swap(scratch);
}

class DfsphPressure final : public PressureSolver {
public:
    [[nodiscard]] std::string_view name() const override { return "dfsph"; }

    void afterDensity(Context& c) override {
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { factors(c, k); });
        // The pressure this state was pushed with (kept coefficients, moved with the particles).
        const std::size_t n = c.size();
        const float* rho = c.state.density.data();
        float* pr = c.state.pressure.data();
        const float a = dtDensity_ > 0.0f ? 1.0f / (dtDensity_ * dtDensity_) : 0.0f;
        const float b = dtDivergence_ > 0.0f ? 1.0f / dtDivergence_ : 0.0f;
        for (std::size_t i = 0; i < n; ++i) pr[i] = rho[i] * rho[i] * (a * density_[i] + b * divergence_[i]);
    }

    void beforeForces(Context& c, float dtLast) override {
        last_ = {};
        const DfsphParams& p = c.params.dfsph;
        const float dt = dtLast > 0.0f ? dtLast : p.maxDt;
        gather(c);
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            if (p.warmStart) {
                // the kept sums are displacements: a pressure held over a step of another length
                // moves the particles in proportion to it (dt^2 for the density solve's, dt here)
                const float scale = 0.5f * (dtDivergence_ > 0.0f ? dt / dtDivergence_ : 1.0f);
                for (float& x : divergence_) x *= scale;
                update(c, k, divergence_, 1.0f, dt);
            } else {
                std::fill(divergence_.begin(), divergence_.end(), 0.0f);
            }
            double err = rates(c, k, dt, Solve::Divergence);
            int it = 0;
            while ((err > 0.01 * p.divergenceTolerancePct || it < 1) && it < p.maxIterations) {
                update(c, k, coef_, 1.0f, dt);
                accumulate(divergence_);
                err = rates(c, k, dt, Solve::Divergence);
                ++it;
            }
            last_.divergenceIterations = it;
            last_.divergenceErrPct = static_cast<float>(100.0 * err);
            last_.capped = last_.capped || (it >= p.maxIterations && err > 0.01 * p.divergenceTolerancePct);
        });
        scatter(c);
        dtDivergence_ = dt;
    }

    void addForces(Context&, PairTerm) override {}  // pressure acts through the two velocity solves
    [[nodiscard]] bool correctsVelocities() const override { return true; }

    void correctVelocities(Context& c, float dt) override {
        const DfsphParams& p = c.params.dfsph;
        gather(c);
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            if (p.warmStart) {
                const float r = dtDensity_ > 0.0f ? dt / dtDensity_ : 1.0f;
                const float scale = 0.5f * r * r;
                for (float& x : density_) x *= scale;
                update(c, k, density_, 1.0f / dt, dt);
            } else {
                std::fill(density_.begin(), density_.end(), 0.0f);
            }
            double err = rates(c, k, dt, Solve::Density);
            int it = 0;
            while ((err > 0.01 * p.tolerancePct || it < 2) && it < p.maxIterations) {
                update(c, k, coef_, 1.0f / dt, dt);
                accumulate(density_);
                err = rates(c, k, dt, Solve::Density);
                ++it;
            }
            last_.iterations = it;
            last_.capped = last_.capped || (it >= p.maxIterations && err > 0.01 * p.tolerancePct);
        });
        scatter(c);
        dtDensity_ = dt;
    }

    void couplingCoefficients(const Context& c, float, std::vector<float>& coef, std::vector<float>& sampleQ) const override {
        // the walls' share of pass B over the step: v_i -= (C_i / dt + C^v_i) G_b,i, a force
        // -m (C_i / dt^2 + C^v_i / dt) G_b,i
        const std::size_t n = c.size();
        coef.resize(n);
        const float a = dtDensity_ > 0.0f ? 1.0f / (dtDensity_ * dtDensity_) : 0.0f;
        const float b = dtDivergence_ > 0.0f ? 1.0f / dtDivergence_ : 0.0f;
        for (std::size_t i = 0; i < n; ++i) coef[i] = (i < density_.size() ? a * density_[i] : 0.0f) + (i < divergence_.size() ? b * divergence_[i] : 0.0f);
        sampleQ.clear();
    }

    void reorder(const std::vector<std::uint32_t>& order) override {
        permuteInto(density_, order, scratch_);
        permuteInto(divergence_, order, scratch_);
    }

    void forget() override {
        std::fill(density_.begin(), density_.end(), 0.0f);
        std::fill(divergence_.begin(), divergence_.end(), 0.0f);
    }

private:
    enum class Solve { Divergence, Density };

    RestLattice rest_;  // the relaxation and the lattice constants, per kernel, h and spacing
    /// Each pair's grad W_ij of the step (lists form), read by every iteration: offset_[i] is where
    /// particle i's list starts in cgx_, cgy_, cgz_.
    /// Cached up to 256 MB, or up to 512 bytes a particle (about 42 neighbours) whatever the total: the
    /// bound is against large neighbourhoods (the lecture's 795 would take 610 MB), not large scenes
    /// (a fixed total left the million-particle block uncached: 1.5x the cost per particle at 32k).
    static constexpr std::size_t kCacheBytes = std::size_t{256} << 20;
    static constexpr std::size_t kCacheBytesPerParticle = 512;
    bool cached_ = false;
    std::vector<std::size_t> offset_;
    std::vector<float> cgx_, cgy_, cgz_;

    template <class K>
    void factors(Context& c, const K& k) {
        const std::size_t n = c.size();
        beta_.resize(n);
        gbx_.resize(n);
        gby_.resize(n);
        gbz_.resize(n);
        enough_.resize(n);
        coef_.resize(n);
        err_.resize(n);
        density_.resize(n, 0.0f);
        divergence_.resize(n, 0.0f);
        const float s2 = c.support2();
        const float eps2 = c.coincident2();
        const auto pxSet_ = c.fluidXYZ();
        const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
        const auto wxSet_ = c.wallArrays();
        const float *wx = wxSet_.x, *wy = wxSet_.y, *wz = wxSet_.z, *psi = wxSet_.psi;
        const auto wvxSet_ = c.wallVelocities();
        const float *wvx = wvxSet_.x, *wvy = wvxSet_.y, *wvz = wvxSet_.z;
        const bool movingWalls = wvx != nullptr;
        vb_.assign(movingWalls ? n : 0, 0.0f);
        const Neighborhood& fluid = c.fluid;
        const Neighborhood* walls = c.walls;
        const float m = c.particleMass;
        // Below this the denominator is no more than rounding of an isolated particle's: no correction.
        const RestLattice& rest = rest_.of(c.params, c.support);
        const float tiny = 1e-6f * static_cast<float>(m * m * rest.gradientSquareSum);
        // "Enough neighbours" for the divergence solve: half the lattice's (the free surface's spray
        // and thin sheets are left to the density solve, as in the papers).
        const int lattice = rest.neighbors;
        const int enough = lattice / 2;
        const std::uint16_t* nb = c.state.neighbors.data();
        // The positions do not move during the two solves: with exact lists each pair's gradient is
        // computed here once and read by every iteration (12 bytes a pair; see kCacheBytes).
        cached_ = false;
        if (fluid.form() == NeighborForm::Lists) {
            const NeighborLists& l = fluid.lists();
            offset_.resize(n + 1);
            offset_[0] = 0;
            for (std::size_t i = 0; i < n; ++i) offset_[i + 1] = offset_[i] + (l.end(i) - l.begin(i));
            const std::size_t pairs = offset_[n];
            cached_ = pairs * 3 * sizeof(float) <= std::max(kCacheBytes, kCacheBytesPerParticle * n);
            if (cached_) {
                cgx_.resize(pairs);
                cgy_.resize(pairs);
                cgz_.resize(pairs);
            }
        }
        const bool cached = cached_;
        par::forEach(n, par::Split::Chunks, 256, [=, this, &fluid, &rest](std::size_t i) {
            const float xi = px[i], yi = py[i], zi = pz[i];
            GradientSums g{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                GradientSums d;
                if constexpr (decltype(exact)::value) {
                    if (cached) {
                        const std::size_t o = offset_[i] - b;  // entry n of the list lands at offset_[i] + n - b
                        d = gradientStoreSpan(k, idx, b, e, px, py, pz, xi, yi, zi, eps2, cgx_.data() + o, cgy_.data() + o, cgz_.data() + o);
                    } else {
                        d = gradientSpan<decltype(exact)>(k, idx, b, e, px, py, pz, xi, yi, zi, s2, eps2);
                    }
                } else {
                    d = gradientSpan<decltype(exact)>(k, idx, b, e, px, py, pz, xi, yi, zi, s2, eps2);
                }
                g.gx += d.gx;
                g.gy += d.gy;
                g.gz += d.gz;
                g.g2 += d.g2;
            });
            GradientSums gb{0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
            if (walls) {
                walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                    const GradientSums d = wallGradientSpan<decltype(exact)>(k, idx, b, e, wx, wy, wz, psi, xi, yi, zi, s2, eps2);
                    gb.gx += d.gx;
                    gb.gy += d.gy;
                    gb.gz += d.gz;
                    // moving samples (solids): their part of the density change rate, sum_b Psi_b v_b . grad W_ib
                    if (movingWalls) vb_[i] += wallVelocitySpan<decltype(exact)>(k, idx, b, e, wx, wy, wz, psi, wvx, wvy, wvz, xi, yi, zi, s2, eps2);
                });
            }
            const float fx = m * g.gx + gb.gx, fy = m * g.gy + gb.gy, fz = m * g.gz + gb.gz;
            const float denom = fx * fx + fy * fy + fz * fz + m * m * g.g2;
            // The Jacobi relaxation is set for the rest lattice's neighbourhood; the stiffest mode's
            // response grows with the neighbour count, so a particle with more neighbours (an
            // over-packed start: 1,000x) is relaxed in proportion, or it would be shot out at
            // 1e5 m/s in one step (the compressed hard case).
            const float crowd = std::min(1.0f, static_cast<float>(lattice) / static_cast<float>(std::max<int>(nb[i], 1)));
            beta_[i] = denom > tiny ? crowd / denom : 0.0f;
            gbx_[i] = gb.gx;
            gby_[i] = gb.gy;
            gbz_[i] = gb.gz;
            enough_[i] = nb[i] >= enough ? 1 : 0;
        });
    }

    /// Pass A: the density change rates of the current velocities, each particle's coefficient of the
    /// next update, and the solve's error (average over the fluid, a fraction of rho0).
    template <class K>
    double rates(Context& c, const K& k, float dt, Solve solve) {
        const float* total = solve == Solve::Divergence ? divergence_.data() : density_.data();
        const std::size_t n = c.size();
        const float s2 = c.support2();
        const float eps2 = c.coincident2();
        const auto pxSet_ = c.fluidXYZ();
        const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
        const float* vx = vx_.data();
        const float* vy = vy_.data();
        const float* vz = vz_.data();
        const float* rho = c.state.density.data();
        const float m = c.particleMass, rho0 = c.params.rho0;
        const float omega = rest_.of(c.params, c.support).relaxation;
        const float capPressure = eosPressure(c.params, eosCapRatio(c.params, c.domain.max.z - c.domain.min.z));
        const bool cached = cached_;
        const bool moving = !vb_.empty();
        const Neighborhood& fluid = c.fluid;
        float* coef = coef_.data();
        float* err = err_.data();
        par::forEach(n, par::Split::Chunks, 256, [=, this, &fluid](std::size_t i) {
            const float xi = px[i], yi = py[i], zi = pz[i], ui = vx[i], vi = vy[i], wi = vz[i];
            float d = 0.0f;
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                if constexpr (decltype(exact)::value) {
                    if (cached) {
                        const std::size_t o = offset_[i] - b;
                        d += divergenceCachedSpan(idx, b, e, vx, vy, vz, cgx_.data() + o, cgy_.data() + o, cgz_.data() + o, ui, vi, wi);
                        return;
                    }
                }
                d += divergenceSpan<decltype(exact)>(k, idx, b, e, px, py, pz, vx, vy, vz, xi, yi, zi, ui, vi, wi, s2, eps2);
            });
            d = m * d + ui * gbx_[i] + vi * gby_[i] + wi * gbz_[i] - (moving ? vb_[i] : 0.0f);
            // Projected Jacobi: an increment may be negative (pressure that overshot is taken back)
            // and the total it adds to (`total`, the solve's sum so far) stays in [0, cap]: pressure
            // pushes, and no more than the pressure cap WCSPH's equation of state has (eosCapRatio:
            // at least twice the deepest hydrostatic pressure of the box), the same cap the guard's
            // speed bound assumes. An over-packed start (the compressed hard case, 1,000x) so comes
            // apart at bounded speed: a cap on the displacement instead grew the speed as 1 / dt.
            const float cap = solve == Solve::Divergence ? capPressure * dt / (rho[i] * rho[i]) : capPressure * dt * dt / (rho[i] * rho[i]);
            if (solve == Solve::Divergence) {
                const float rate = enough_[i] ? d : 0.0f;
                coef[i] = std::clamp(omega * rate * beta_[i], -total[i], std::max(cap - total[i], 0.0f));
                err[i] = dt * std::max(rate, 0.0f) / rho0;
            } else {
                const float excess = rho[i] + dt * d - rho0;
                coef[i] = std::clamp(omega * excess * beta_[i], -total[i], std::max(cap - total[i], 0.0f));
                err[i] = std::max(excess, 0.0f) / rho0;
            }
        });
        return n ? orderedSum(err_, n) / static_cast<double>(n) : 0.0;
    }

    /// Pass B: v_i -= s [sum_j m (c_i + c_j) grad W_ij + c_i G_b,i]; with wall samples the velocity
    /// into a wall is then bounded so that a step dt ends no closer than half a spacing to its plane
    /// (keepOffWalls in context.hpp says why): the bound is part of the solve, whose densities then
    /// see where the particles will really be.
    template <class K>
    void update(Context& c, const K& k, const std::vector<float>& coefficients, float s, float dt) {
        const std::size_t n = c.size();
        const float s2 = c.support2();
        const float eps2 = c.coincident2();
        const auto pxSet_ = c.fluidXYZ();
        const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
        const float* cf = coefficients.data();
        const float m = c.particleMass;
        const Neighborhood& fluid = c.fluid;
        const bool bounded = c.boundary != nullptr;
        const bool cached = cached_;
        const float margin = 0.5f * c.params.spacing;
        const std::uint32_t* ids = c.state.id.data();
        const float invDt = 1.0f / dt;
        float* vx = vx_.data();
        float* vy = vy_.data();
        float* vz = vz_.data();
        par::forEach(n, par::Split::Chunks, 256, [=, this, &c, &fluid](std::size_t i) {
            const float ci = cf[i];
            const float xi = px[i], yi = py[i], zi = pz[i];
            Vec3Sum g{0.0f, 0.0f, 0.0f};
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                Vec3Sum d;
                if constexpr (decltype(exact)::value) {
                    if (cached) {
                        const std::size_t o = offset_[i] - b;
                        d = symmetricCachedSpan(idx, b, e, cf, cgx_.data() + o, cgy_.data() + o, cgz_.data() + o, ci);
                    } else {
                        d = symmetricGradientSpan<decltype(exact)>(k, idx, b, e, px, py, pz, cf, xi, yi, zi, ci, s2, eps2);
                    }
                } else {
                    d = symmetricGradientSpan<decltype(exact)>(k, idx, b, e, px, py, pz, cf, xi, yi, zi, ci, s2, eps2);
                }
                g.x += d.x;
                g.y += d.y;
                g.z += d.z;
            });
            // Akinci's wall term: the samples push with the particle's own coefficient alone.
            vx[i] -= s * (m * g.x + ci * gbx_[i]);
            vy[i] -= s * (m * g.y + ci * gby_[i]);
            vz[i] -= s * (m * g.z + ci * gbz_[i]);
            if (bounded) {
                const glm::vec3 mi(particleMargin(margin, ids[i]));
                const glm::vec3 lo = c.domain.min + mi, hi = c.domain.max - mi;
                vx[i] = std::clamp(vx[i], (lo.x - xi) * invDt, (hi.x - xi) * invDt);
                vy[i] = std::clamp(vy[i], (lo.y - yi) * invDt, (hi.y - yi) * invDt);
                vz[i] = std::clamp(vz[i], (lo.z - zi) * invDt, (hi.z - zi) * invDt);
            }
        });
    }

    void accumulate(std::vector<float>& total) const {
        const std::size_t n = total.size();
        const float* cf = coef_.data();
        float* t = total.data();
        par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
            t[i] += cf[i];
        }, n > kParallelBelow);
    }

    void gather(const Context& c) {
        const std::size_t n = c.size();
        vx_.resize(n);
        vy_.resize(n);
        vz_.resize(n);
        const glm::vec3* v = c.state.velocity.data();
        par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
            vx_[i] = v[i].x;
            vy_[i] = v[i].y;
            vz_[i] = v[i].z;
        }, n > kParallelBelow);
    }

    void scatter(Context& c) const {
        const std::size_t n = c.size();
        glm::vec3* v = c.state.velocity.data();
        par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
            v[i] = {vx_[i], vy_[i], vz_[i]};
        }, n > kParallelBelow);
    }

    std::vector<float> vb_;  // sum_b Psi_b v_b . grad W_ib per particle (moving wall samples only)
    std::vector<float> beta_, gbx_, gby_, gbz_, coef_, err_, vx_, vy_, vz_;
    std::vector<std::uint8_t> enough_;
    std::vector<float> density_, divergence_;  // the coefficients' sums of the last step, per particle
    std::vector<float> scratch_;
    float dtDensity_ = 0.0f, dtDivergence_ = 0.0f;
};

}  // namespace

std::unique_ptr<PressureSolver> makeDfsphPressure() { return std::make_unique<DfsphPressure>(); }

}  // namespace sph::stages
