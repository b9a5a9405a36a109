// PBF: position-based fluids (Macklin & Mueller 2013, "Position based fluids", SIGGRAPH), with Akinci
// wall samples in the density (Psi_b; the walls do not move), in the notation of
// ../shared/reference/solvers.md.
//
// The controller has already drifted the particles, x* = x + dt (v + dt a_ext), and found the
// neighbours and densities of x*. Then, `iterations` times (Jacobi, on the neighbours of x*; with
// tolerance_pct, until the average compression is below it, `iterations` the cap):
//   C_i = max(rho_i / rho0 - 1, 0)   (only compression: the constraint is one-sided, as in FleX and
//                                     SPlisHSPlasH, so the free surface is not pulled together)
//   lambda_i = -C_i / (|sum_j (m/rho0) grad W_ij + sum_b (Psi_b/rho0) grad W_ib|^2
//                      + sum_j |(m/rho0) grad W_ij|^2 + eps S0)
//   dx_i = sum_j (m/rho0) (lambda_i + lambda_j + s_corr,ij) grad W_ij + sum_b (Psi_b/rho0) lambda_i grad W_ib
//   x*_i += dx_i, clamped into the domain.
// S0 is the denominator's value for a particle of the rest lattice, so `epsilon` is a dimensionless
// relaxation (Macklin's epsilon depends on their units). The tensile correction
//   s_corr,ij = -k (W_ij / W(dq))^n / S0
// is in the same units as lambda (k = 0.1 pushes a pair at |x_ij| = dq apart like a 10 % compression);
// with the one-sided constraint the fluid does not clump, so it is off by default and offered as the
// paper's knob. Then v = v* + (x*_final - x*) / dt (the added speed at most a fall's, see solve()),
// and XSPH smoothing
//   v_i += c sum_j (m / rho_j) (v_j - v_i) W_ij.
// Vorticity confinement (the paper's other addition) is left out: it injects energy, and the demo's
// scenes are viscous enough to need it nowhere.
#include <algorithm>
#include <cmath>
#include <utility>

#include "sim/pressure/pbf_spans.hpp"
#include "sim/pressure/pressure_solver.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

namespace {

/// The share of the last step's multipliers the warm start applies (see warmPass).
constexpr float kWarmShare = 0.5f;

/// The longest shift of one projection iteration, spacings (see solve(); also bounded by a speed).
constexpr float kMaxShift = 0.5f;

/// Shortens (x, y, z) to length sqrt(max2) if it is longer; the direction stays.
inline void limitLength(float& x, float& y, float& z, float max2) {
    const float l2 = x * x + y * y + z * z;
    if (l2 > max2) {
        const float f = std::sqrt(max2 / l2);
        x *= f;
        y *= f;
        z *= f;
    }
}

/// The fastest a fall through the domain's height can be, plus 1 m/s: the most speed one step's
/// projection may add to a particle (see solve()).
float projectionSpeedCap(const Context& c) {
    return std::sqrt(2.0f * glm::length(c.params.gravity) * (c.domain.max.z - c.domain.min.z)) + 1.0f;
}

class PbfPressure final : public PressureSolver {
public:
    [[nodiscard]] std::string_view name() const override { return "pbf"; }
    void afterDensity(Context& c) override {
        // The constraint's "pressure": what a WCSPH fluid this compressed would feel, for the colour
        // map and the stats (PBF itself has none); the Tait EOS with the scene's B, clamped at 0.
        const std::size_t n = c.size();
        const SolverParams& p = c.params;
        const float* rho = c.state.density.data();
        float* pr = c.state.pressure.data();
        for (std::size_t i = 0; i < n; ++i) pr[i] = std::max(eosPressure(p, rho[i] / p.rho0), 0.0f);
        // the projected state's densities: the error the next step starts with
        if (std::exchange(projected_, false)) startDensity_.assign(rho, rho + n);
    }
    void reorder(const std::vector<std::uint32_t>& order) override {
        permuteKept(startDensity_, order);
        permuteKept(warmLambda_, order);
    }
    void forget() override {
        startDensity_.clear();
        warmLambda_.clear();
        projected_ = false;
    }
    void addForces(Context&, PairTerm) override {}
    [[nodiscard]] bool projects() const override { return true; }

    void couplingCoefficients(const Context& c, float dt, std::vector<float>& coef, std::vector<float>& sampleQ) const override {
        // the walls' share of the projection: dx_i = Lambda_i sum_b (Psi_b / rho0) grad W_ib over the
        // iterations, a force m dx_i / dt^2 on the fluid
        const std::size_t n = c.size();
        coef.resize(n);
        const float s = -1.0f / (c.params.rho0 * dt * dt);
        for (std::size_t i = 0; i < n; ++i) coef[i] = i < lambdaSum_.size() ? s * lambdaSum_[i] : 0.0f;
        sampleQ.clear();
    }

    void project(Context& c, float dt, float settle) override {
        last_ = {};
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) { solve(c, k, dt, settle); });
        projected_ = true;
    }

private:
    /// What every pass of one projection reads: the step's constants and the arrays it moves.
    struct Solve {
        std::size_t n;
        float s2, eps2, m, rho0, mr, fall, w0, S0, eps, omega, invWq, scorrK, margin, dt, settle;
        int lattice, scorrN, iterations;
        const float *wx, *wy, *wz, *psi;
        const Neighborhood* fluid;
        const Neighborhood* walls;
        bool self;
        const std::uint16_t* nb;
        const std::uint32_t* ids;
        float *px, *py, *pz, *lambda, *rho;
    };

    template <class K>
    Solve prepare(Context& c, const K& k, float dt, float settle) {
        const PbfParams& p = c.params.pbf;
        Solve v{};
        v.n = c.size();
        v.s2 = c.support2();
        v.eps2 = c.coincident2();
        v.m = c.particleMass;
        v.rho0 = c.params.rho0;
        v.mr = v.m / v.rho0;
        const auto wxSet_ = c.wallArrays();
        v.wx = wxSet_.x;
        v.wy = wxSet_.y;
        v.wz = wxSet_.z;
        v.psi = wxSet_.psi;
        v.fluid = &c.fluid;
        v.walls = c.walls;
        v.self = c.fluid.holdsSelf();
        v.fall = projectionSpeedCap(c);
        v.w0 = k.density(0.0f);
        const RestLattice& rest = rest_.of(c.params, c.support);
        v.S0 = static_cast<float>(v.mr * v.mr * rest.gradientSquareSum);
        v.eps = p.epsilon * v.S0;
        // Jacobi relaxation: without it the stiffest pressure mode overshoots (pressure_solver.hpp)
        v.omega = rest.relaxation;
        // relaxed more where a particle has more neighbours than the lattice (see dfsph.cpp)
        v.lattice = rest.neighbors;
        v.nb = c.state.neighbors.data();
        const float dq = p.scorrDq * c.support;
        v.invWq = 1.0f / std::max(k.density(dq * dq), 1e-30f);
        v.scorrK = p.scorrK / v.S0;
        v.scorrN = std::clamp(static_cast<int>(std::lround(p.scorrN)), 1, 15);
        // with wall samples, half a spacing off the wall planes (keepOffWalls, context.hpp says why)
        v.margin = c.boundary ? 0.5f * c.params.spacing : 0.0f;
        v.ids = c.state.id.data();
        v.dt = dt;
        v.settle = std::max(dt, settle);
        v.iterations = p.iterations;
        // x* as SoA (the grid's sorted copy), moved in place by the iterations
        x_.assign(c.grid.sortedX().begin(), c.grid.sortedX().end());
        y_.assign(c.grid.sortedY().begin(), c.grid.sortedY().end());
        z_.assign(c.grid.sortedZ().begin(), c.grid.sortedZ().end());
        x0_ = x_;
        y0_ = y_;
        z0_ = z_;
        lambda_.resize(v.n);
        lambdaSum_.assign(v.n, 0.0f);
        scale_.resize(v.n);
        rho_.resize(v.n);
        nx_.resize(v.n);
        ny_.resize(v.n);
        nz_.resize(v.n);
        dx_.resize(v.n);
        dy_.resize(v.n);
        dz_.resize(v.n);
        v.px = x_.data();
        v.py = y_.data();
        v.pz = z_.data();
        v.lambda = lambda_.data();
        v.rho = rho_.data();
        return v;
    }

    template <class K>
    void solve(Context& c, const K& k, float dt, float settle) {
        const Solve v = prepare(c, k, dt, settle);
        const float tolerance = 0.01f * c.params.pbf.tolerancePct;
        const bool warm = c.params.pbf.warmStart && warmLambda_.size() == v.n && warmDt_ > 0.0f;
        if (warm) warmPass(c, v, k);
        int done = 0;
        for (; done < v.iterations; ++done) {
            lambdaPass(v, k, done == 0 && !warm);
            // iterate-to-tolerance: stop once the positions' average compression is below it (at least
            // one projection; the multipliers of the pass that found it are not applied)
            if (tolerance > 0.0f && (done > 0 || warm) && averageCompression(v) <= tolerance) break;
            displacementPass(v, k);
            shiftPass(c, v);
        }
        last_.iterations = done + (warm ? 1 : 0);  // the warm pass costs an iteration
        last_.capped = tolerance > 0.0f && done == v.iterations;
        if (c.params.pbf.warmStart) {
            warmLambda_ = lambdaSum_;
            warmDt_ = v.dt;
        } else {
            warmLambda_.clear();
        }
        const bool split = v.settle > v.dt && startDensity_.size() == v.n;
        if (split) startSharePass(c, v, k);
        updateVelocities(c, v, split);
        xsph(c, v, k);
    }

    /// For a step shorter than the solver's own (see updateVelocities): the share of each particle's
    /// correction that removes the compression the step started with. A pair's push,
    /// (Lambda_i + Lambda_j) grad W_ij (Lambda summed over the iterations), is each end's in proportion
    /// to its |Lambda|, and each end's old share is o = min(C0 / C*, 1); the wall term is i's own. A
    /// particle at the free surface is not compressed itself (o undefined) but is pushed by the layer
    /// below: it takes that layer's share. Written to share_.
    template <class K>
    void startSharePass(const Context& c, const Solve& v, const K& k) {
        const std::size_t n = v.n;
        const float rho0 = v.rho0, s2 = v.s2, eps2 = v.eps2, rp = k.gradientPeak();
        const float* start = startDensity_.data();
        const float* now = c.state.density.data();  // of x*
        old_.resize(n);
        share_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const float c0 = std::max(start[i] - rho0, 0.0f), cs = std::max(now[i] - rho0, 0.0f);
            old_[i] = cs > 0.0f ? std::min(c0 / cs, 1.0f) : 0.0f;
        }
        const float *px = x0_.data(), *py = y0_.data(), *pz = z0_.data(), *L = lambdaSum_.data(), *o = old_.data();
        const Neighborhood& fluid = *v.fluid;
        par::forEach(n, par::Split::Chunks, 256, [=, this, &fluid](std::size_t i) {
            const float xi = px[i], yi = py[i], zi = pz[i], li = std::abs(L[i]);
            const float wall = li * std::sqrt(nx_[i] * nx_[i] + ny_[i] * ny_[i] + nz_[i] * nz_[i]);
            float num = wall * o[i], den = wall;
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                for (std::size_t m = b; m < e; ++m) {
                    const auto j = spanIndex<decltype(exact)>(idx, m);
                    const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
                    const float r2 = dx * dx + dy * dy + dz * dz;
                    if (j == i || r2 >= s2 || r2 <= eps2) continue;
                    const float g = std::abs(k.gradient(std::max(std::sqrt(r2), rp))) / v.mr;
                    const float lj = std::abs(L[j]);
                    num += g * (li * o[i] + lj * o[j]);
                    den += g * (li + lj);
                }
            });
            share_[i] = den > 0.0f ? num / den : o[i];
        });
    }

    /// Pass 1: densities and lambda. The constraint gradients (the denominator and the wall sum) are
    /// those of x* in every iteration: the positions move by a fraction of a spacing during the
    /// projection, and from the second iteration on the pass is a kernel sum only.
    template <class K>
    void lambdaPass(const Solve& v, const K& k, bool first) {
        const float *px = v.px, *py = v.py, *pz = v.pz;
        const float s2 = v.s2, eps2 = v.eps2, m = v.m, rho0 = v.rho0, mr = v.mr;
        const Neighborhood& fluid = *v.fluid;
        const Neighborhood* walls = v.walls;
        float* lambda = v.lambda;
        float* rhoOut = v.rho;
        par::forEach(v.n, par::Split::Chunks, 256, [=, this, &fluid](std::size_t i) {
            const float xi = px[i], yi = py[i], zi = pz[i];
            float rho;
            if (first) {
                GradientSums g{0.0f, 0.0f, 0.0f, 0.0f, v.self ? 0.0f : v.w0};
                fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                    const GradientSums d = gradientSpan<decltype(exact)>(k, idx, b, e, px, py, pz, xi, yi, zi, s2, eps2);
                    g.gx += d.gx;
                    g.gy += d.gy;
                    g.gz += d.gz;
                    g.g2 += d.g2;
                    g.w += d.w;
                });
                rho = m * g.w;
                float bx = 0.0f, by = 0.0f, bz = 0.0f;
                if (walls) {
                    walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                        const GradientSums d = wallGradientSpan<decltype(exact)>(k, idx, b, e, v.wx, v.wy, v.wz, v.psi, xi, yi, zi, s2, eps2);
                        bx += d.gx / rho0;
                        by += d.gy / rho0;
                        bz += d.gz / rho0;
                        rho += d.w;
                    });
                }
                const float sx = mr * g.gx + bx, sy = mr * g.gy + by, sz = mr * g.gz + bz;
                const float crowd = std::min(1.0f, static_cast<float>(v.lattice) / static_cast<float>(std::max<int>(v.nb[i], 1)));
                scale_[i] = v.omega * crowd / (sx * sx + sy * sy + sz * sz + mr * mr * g.g2 + v.eps);
                // the wall part of dx_i is lambda_i times the wall gradient sum: kept for pass 2
                nx_[i] = bx;
                ny_[i] = by;
                nz_[i] = bz;
            } else {
                float w = v.self ? 0.0f : v.w0;
                fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                    w += kernelSumSpan<decltype(exact)>(k, idx, b, e, px, py, pz, nullptr, xi, yi, zi, s2);
                });
                rho = m * w;
                if (walls) {
                    walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                        rho += kernelSumSpan<decltype(exact)>(k, idx, b, e, v.wx, v.wy, v.wz, v.psi, xi, yi, zi, s2);
                    });
                }
            }
            lambda[i] = -std::max(rho / rho0 - 1.0f, 0.0f) * scale_[i];
            rhoOut[i] = rho;
        });
    }

    /// Permutes a kept per-particle array with the particles (new index k holds old order[k]); one of
    /// another length (particles added or removed since) is dropped.
    void permuteKept(std::vector<float>& kept, const std::vector<std::uint32_t>& order) {
        if (kept.size() != order.size()) {
            kept.clear();
            return;
        }
        scratch_.resize(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) scratch_[k] = kept[order[k]];
        kept.swap(scratch_);
    }

    /// The warm start (DFSPH's rule): one projection with half the last step's summed multipliers,
    /// scaled by the squared ratio of the steps (a displacement's dependence on dt under a steady load),
    /// where a particle is compressed at x* (elsewhere a kept push would only spread the fluid: the
    /// constraint is one-sided, nothing pulls it back). At rest the last step's correction is this
    /// step's, which Jacobi iterations otherwise carry up from the floor a neighbourhood at a time.
    /// Measured on tanks 15 and 30 layers deep at 1 % (docs/performance.md): 67 -> 42 and 162 -> 92
    /// iterations a step; with 0.75 and more of the multipliers the tank at rest starts to move.
    template <class K>
    void warmPass(Context& c, const Solve& v, const K& k) {
        lambdaPass(v, k, true);
        const float r = v.dt / warmDt_;
        const float w = kWarmShare * r * r;
        for (std::size_t i = 0; i < v.n; ++i) v.lambda[i] = v.lambda[i] < 0.0f ? w * warmLambda_[i] : 0.0f;
        displacementPass(v, k);
        shiftPass(c, v);
    }

    /// The average of max(rho_i / rho0 - 1, 0) over the particles at the last lambda pass's positions
    /// (summed serially in double: the same for any thread count).
    static double averageCompression(const Solve& v) {
        double sum = 0.0;
        for (std::size_t i = 0; i < v.n; ++i) sum += std::max(static_cast<double>(v.rho[i]) / v.rho0 - 1.0, 0.0);
        return v.n > 0 ? sum / static_cast<double>(v.n) : 0.0;
    }

    /// Pass 2: each particle's shift from the multipliers (and the tensile correction, when on).
    template <class K>
    void displacementPass(const Solve& v, const K& k) {
        const float *px = v.px, *py = v.py, *pz = v.pz, *lambda = v.lambda;
        const float s2 = v.s2, eps2 = v.eps2, mr = v.mr, scorrK = v.scorrK, invWq = v.invWq;
        const int scorrN = v.scorrN;
        const Neighborhood& fluid = *v.fluid;
        par::forEach(v.n, par::Split::Chunks, 256, [=, this, &fluid](std::size_t i) {
            const float xi = px[i], yi = py[i], zi = pz[i], li = lambda[i];
            Vec3Sum g{0.0f, 0.0f, 0.0f};
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                const Vec3Sum d = scorrK > 0.0f ? displacementSpan<decltype(exact), true>(k, idx, b, e, px, py, pz, lambda, xi, yi, zi, li, s2,
                                                                                         eps2, scorrK, invWq, scorrN)
                                                : displacementSpan<decltype(exact), false>(k, idx, b, e, px, py, pz, lambda, xi, yi, zi, li, s2,
                                                                                          eps2, scorrK, invWq, scorrN);
                g.x += d.x;
                g.y += d.y;
                g.z += d.z;
            });
            lambdaSum_[i] += li;
            dx_[i] = mr * g.x + li * nx_[i];
            dy_[i] = mr * g.y + li * ny_[i];
            dz_[i] = mr * g.z + li * nz_[i];
        });
    }

    /// The shifts applied, each bounded, and the positions kept inside the domain's margin.
    /// No iteration moves a particle more than kMaxShift spacings: a particle squeezed between a solid and
    /// a wall (a sinking box landing on the floor) has a density many times rho0 and, unbounded, was
    /// thrown a metre in one iteration. At rest and in a splash the shifts are a few hundredths of a
    /// spacing, so the bound does not act there. Nor more than half the gap between a lattice neighbour
    /// (one spacing) and the support's edge: the neighbours are those of x*, so a particle that moves
    /// further can enter the support of one it does not see and pass through it. With a support of 2
    /// spacings or more (every shipped scene) this is kMaxShift again; at the smallest support (1.2
    /// spacings, 6 lattice neighbours) it is 0.1 spacing, and without it a splash there became a gas of
    /// overlapping pairs (speeds of 10 m/s at rest) or blew up. Nor faster than a fall through the
    /// domain's height (plus 1 m/s): a shift becomes a velocity shift / dt, and the guard's shorter
    /// retries would otherwise make it faster.
    void shiftPass(const Context& c, const Solve& v) {
        const float maxShift = std::min({kMaxShift * c.params.spacing, 0.5f * (c.support - c.params.spacing), v.fall * v.dt});
        const float maxShift2 = maxShift * maxShift;
        float *px = v.px, *py = v.py, *pz = v.pz;
        const std::size_t n = v.n;
        par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
            const glm::vec3 mi(particleMargin(v.margin, v.ids[i]));
            const glm::vec3 lo = c.domain.min + mi, hi = c.domain.max - mi;
            float ddx = dx_[i], ddy = dy_[i], ddz = dz_[i];
            limitLength(ddx, ddy, ddz, maxShift2);
            px[i] = std::clamp(px[i] + ddx, lo.x, hi.x);
            py[i] = std::clamp(py[i] + ddy, lo.y, hi.y);
            pz[i] = std::clamp(pz[i] + ddz, lo.z, hi.z);
        }, n > kParallelBelow);
    }

    /// v = v* + (x_final - x*) / dt, the positions written back. The correction becomes velocity, but
    /// no more than the fall speed of it in one step: what is left over removes an error the step
    /// started with (an overlap from a clamp or a packed start), and turning it all into speed made the
    /// guard's shorter retries faster still (a shift over a dt ever smaller). The positions keep the
    /// whole correction: Macklin et al. 2014 ("Unified particle physics", sec. 4.4) treat a
    /// pre-existing error the same way.
    /// When the step is shorter than the solver's own (settle > dt: a very viscous fluid's step limit,
    /// the guard's halvings), the share of a particle's correction that removes the compression the
    /// step started with (startSharePass: from C0 / C*, C0 after the last projection, C* at x*)
    /// becomes velocity over `settle`, the rest over dt. Over dt it all did, and the residual compression of every
    /// projection, a fraction of a percent, became a velocity as large as dt is short: a tank at rest
    /// at PBF's steps of 5.6 ms got 3.3 m/s at 0.032 ms (a viscosity of 1000 Pa s in the window's
    /// soak, issue 27). At the solver's own step (settle = dt) nothing changes.
    void updateVelocities(Context& c, const Solve& v, bool split) {
        const std::size_t n = v.n;
        const float invDt = 1.0f / v.dt, invSettle = 1.0f / v.settle;
        const float* share = split ? share_.data() : nullptr;
        const glm::vec3* vel = c.state.velocity.data();
        glm::vec3* x = c.state.position.data();
        vx_.resize(n);
        vy_.resize(n);
        vz_.resize(n);
        vol_.resize(n);
        const float cap2 = v.fall * v.fall;
        const float *px = v.px, *py = v.py, *pz = v.pz, *rhoOut = v.rho;
        const float m = v.m, rho0 = v.rho0;
        const int iterations = v.iterations;
        par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
            float s = invDt;
            if (split) s = (1.0f - share[i]) * invDt + share[i] * invSettle;
            float ux = (px[i] - x0_[i]) * s, uy = (py[i] - y0_[i]) * s, uz = (pz[i] - z0_[i]) * s;
            limitLength(ux, uy, uz, cap2);
            vx_[i] = vel[i].x + ux;
            vy_[i] = vel[i].y + uy;
            vz_[i] = vel[i].z + uz;
            vol_[i] = iterations > 0 ? m / rhoOut[i] : m / rho0;
            x[i] = {px[i], py[i], pz[i]};
        }, n > kParallelBelow);
    }

    /// XSPH on the new velocities (Jacobi: read old, write new).
    template <class K>
    void xsph(Context& c, const Solve& v, const K& k) {
        const float cx = c.params.pbf.xsph;
        const float* vx = vx_.data();
        const float* vy = vy_.data();
        const float* vz = vz_.data();
        const float* vol = vol_.data();
        const float *px = v.px, *py = v.py, *pz = v.pz;
        const float s2 = v.s2;
        const Neighborhood& fluid = *v.fluid;
        glm::vec3* vel = c.state.velocity.data();
        par::forEach(v.n, par::Split::Chunks, 256, [=, &fluid](std::size_t i) {
            const float xi = px[i], yi = py[i], zi = pz[i], ui = vx[i], vi = vy[i], wi = vz[i];
            Vec3Sum s{0.0f, 0.0f, 0.0f};
            if (cx > 0.0f) {
                fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                    const Vec3Sum d = xsphSpan<decltype(exact)>(k, idx, b, e, px, py, pz, vx, vy, vz, vol, xi, yi, zi, ui, vi, wi, s2);
                    s.x += d.x;
                    s.y += d.y;
                    s.z += d.z;
                });
            }
            vel[i] = {ui + cx * s.x, vi + cx * s.y, wi + cx * s.z};
        });
    }

    RestLattice rest_;  // the relaxation and the lattice constants, per kernel, h and spacing
    bool projected_ = false;           // the next afterDensity weighs a projected state
    std::vector<float> startDensity_;  // the densities after the last projection, in the particles' order
    std::vector<float> scratch_, old_, share_;
    std::vector<float> lambdaSum_;  // sum of lambda_i over the iterations (a body's force)
    std::vector<float> warmLambda_;  // the last step's lambdaSum_, in the particles' order (warm start)
    float warmDt_ = 0.0f;            // that step's length
    std::vector<float> x_, y_, z_, x0_, y0_, z0_, lambda_, scale_, rho_, nx_, ny_, nz_, dx_, dy_, dz_, vx_, vy_, vz_, vol_;
};

}  // namespace

std::unique_ptr<PressureSolver> makePbfPressure() { return std::make_unique<PbfPressure>(); }

}  // namespace sph::stages
