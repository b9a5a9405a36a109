// WCSPH pressure: the Tait/Cole equation of state p = B ((rho/rho0)^gamma - 1) (Monaghan 1994,
// "Simulating free surface flows with SPH"; Becker & Teschner 2007, "Weakly compressible SPH for free
// surface flows") and the symmetric pressure force
//   a_i = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij,
// which conserves momentum. With viscosity the viscous term is taken in the same loop over the pairs:
// each neighbour's position, velocity, p/rho^2 and volume are read once per step, not twice.
#include <algorithm>
#include <cmath>

#include "sim/pressure/pressure_solver.hpp"
#include "sim/effects/viscosity_terms.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

namespace {

struct PairSums {
    float ax, ay, az;  // pressure acceleration
    float lx, ly, lz;  // sum_j V_j L (v_j - v_i), when fused
    int coincident;    // j within eps (i itself too, in candidate ranges)
};

/// One span: sum_j -(q_i + q_j) dW/dr x_ij / r over j with eps2 < r^2 < s2 (the caller multiplies by
/// the common mass) and, with Visc, the viscous sum. dW/dr and r are shared by both terms.
template <class Exact, bool Visc, class K>
PairSums wcsphSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                   const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                   const float* __restrict q, const float* __restrict vx,
                   const float* __restrict vy, const float* __restrict vz, const float* __restrict vol, float xi,
                   float yi, float zi, float qi, float ui, float vi, float wi, float s2, float eps2) {
    float ax = 0.0f, ay = 0.0f, az = 0.0f, lx = 0.0f, ly = 0.0f, lz = 0.0f;
    int coincident = 0;
#pragma omp simd reduction(+ : ax, ay, az, lx, ly, lz, coincident)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        // Every load unconditional (j is valid in both forms): a load under ?: is control flow that
        // GCC will not turn into vector code.
        const float qj = q[j];
        const bool near = Exact::value || r2 < s2;
        const bool in = near & (r2 > eps2);  // & not &&: no branch in the vector loop
        const float r = std::sqrt(r2);
        const float g = k.gradient(r);
        const float f = in ? -(qi + qj) * g / r : 0.0f;
        ax += f * dx;
        ay += f * dy;
        az += f * dz;
        coincident += (near & (r2 <= eps2)) ? 1 : 0;
        if constexpr (Visc) {
            const float volj = vol[j], uj = vx[j], vj = vy[j], wj = vz[j];
            const float w = near ? viscousWeight(k, volj, r) : 0.0f;
            lx += w * (uj - ui);
            ly += w * (vj - vi);
            lz += w * (wj - wi);
        }
    }
    return {ax, ay, az, lx, ly, lz, coincident};
}

/// Wall push: sum_b -Psi_b (q_i + q_b) dW/dr x_ib / r over wall samples b with eps2 < r^2 < s2.
template <class Exact, class K>
Vec3Sum wallPushSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                     const float* __restrict wx, const float* __restrict wy, const float* __restrict wz,
                     const float* __restrict psi, const float* __restrict qb, float xi, float yi, float zi, float qi,
                     float s2, float eps2) {
    const float rPeak = k.gradientPeak();
    float ax = 0.0f, ay = 0.0f, az = 0.0f;
#pragma omp simd reduction(+ : ax, ay, az)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - wx[j], dy = yi - wy[j], dz = zi - wz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float psij = psi[j], qj = qb[j];
        const bool in = (Exact::value || r2 < s2) & (r2 > eps2);
        const float r = std::sqrt(r2);
        // Closer than the gradient's peak a wall pushes as hard as at the peak, not less: the push
        // grows monotonically as fluid approaches (at rest no fluid particle is that close).
        const float g = k.gradient(std::max(r, rPeak));
        const float f = in ? -psij * (qi + qj) * g / r : 0.0f;
        ax += f * dx;
        ay += f * dy;
        az += f * dz;
    }
    return {ax, ay, az};
}

/// What the pressure pass reads, from the Context (after the wall pressure and, with Visc, the
/// velocities' SoA are in place).
struct PassInputs {
    std::size_t n;
    float s2, eps2, m;
    const float *px, *py, *pz, *q, *vx, *vy, *vz, *vol, *rho;
    const std::uint32_t* id;
    const WallSamples* wall;
    const float *wx, *wy, *wz, *psi, *wallQ;
    const Neighborhood& fluid;
    const Neighborhood* walls;
    int selfCoincident;
    float repulsionD;
    const SolverParams& params;
    const Box& domain;

    template <bool Visc>
    static PassInputs from(const Context& c) {
        const auto f = c.fluidXYZ();
        const auto w = c.wallArrays();
        return PassInputs{c.size(), c.support2(), c.coincident2(), c.particleMass, f.x, f.y, f.z, c.work.q.data(),
                          Visc ? c.work.vx.data() : nullptr, Visc ? c.work.vy.data() : nullptr, Visc ? c.work.vz.data() : nullptr,
                          Visc ? c.work.vol.data() : nullptr, c.state.density.data(), c.state.id.data(), c.boundary, w.x, w.y, w.z,
                          w.psi, c.boundary ? c.work.wallQ.data() : nullptr, c.fluid, c.walls, c.fluid.holdsSelf() ? 1 : 0,
                          c.boundary ? wallRepulsionStrength(c.params, c.domain) : 0.0f, c.params, c.domain};
    }
};

/// One particle's sums: the fluid's pressure push, the same accumulator carried on over the walls'
/// push and repulsion (`total`: what the pass adds, in its order), and sum_j V_j L (v_j - v_i).
struct ParticleTerms {
    glm::vec3 fluid, total, lap;
};

template <bool Visc, class K>
// always inlined into the pass: as a call, the lecture (795 neighbours, candidate ranges) ran 2-4 % slower
[[gnu::always_inline]] inline ParticleTerms particleTerms(const PassInputs& in, const K& k, std::size_t i) {
    const float axis = 0.57735027f;  // (1, 1, 1) / sqrt(3)
    const float *px = in.px, *py = in.py, *pz = in.pz, *q = in.q;
    const float xi = px[i], yi = py[i], zi = pz[i];
    const float qi = q[i];
    const float ui = Visc ? in.vx[i] : 0.0f, vi = Visc ? in.vy[i] : 0.0f, wi = Visc ? in.vz[i] : 0.0f;
    const float m = in.m;
    PairSums s{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0};
    in.fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
        const PairSums d = wcsphSpan<decltype(exact), Visc>(k, idx, b, e, px, py, pz, q, in.vx, in.vy, in.vz, in.vol, xi, yi,
                                                             zi, qi, ui, vi, wi, in.s2, in.eps2);
        s.ax += m * d.ax;
        s.ay += m * d.ay;
        s.az += m * d.az;
        s.lx += d.lx;
        s.ly += d.ly;
        s.lz += d.lz;
        s.coincident += d.coincident;
    });
    if (s.coincident > in.selfCoincident) {
        // Rare: the direction x_ij / r is meaningless, so push along a fixed axis with a sign set by
        // the ids. F_ij = -F_ji still holds and the force is finite. Its size is the gradient's peak
        // (the cubic spline's gradient vanishes at r = 0: the pair would otherwise never separate).
        in.fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
            for (std::uint32_t nn = b; nn < e; ++nn) {
                const std::uint32_t j = spanIndex<decltype(exact)>(idx, nn);
                const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
                if (dx * dx + dy * dy + dz * dz > in.eps2 || j == i) continue;
                const float f = -m * (qi + q[j]) * k.gradient(k.gradientPeak()) * (in.id[i] < in.id[j] ? axis : -axis);
                s.ax += f;
                s.ay += f;
                s.az += f;
            }
        });
    }
    const glm::vec3 fluid(s.ax, s.ay, s.az);
    if (in.wall) {
        // Wall samples are neighbours with Akinci's mass Psi_b and Adami's pressure (walls.cpp);
        // only a push: the fluid's own share is clamped at 0 here, so it never pulls into a wall.
        const float qpos = std::max(qi, 0.0f);
        in.walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
            const Vec3Sum d = wallPushSpan<decltype(exact)>(k, idx, b, e, in.wx, in.wy, in.wz, in.psi, in.wallQ, xi, yi, zi, qpos,
                                                            in.s2, in.eps2);
            s.ax += d.x;
            s.ay += d.y;
            s.az += d.z;
        });
        const glm::vec3 rep = wallRepulsion({xi, yi, zi}, in.repulsionD, in.params, in.domain);
        s.ax += rep.x;
        s.ay += rep.y;
        s.az += rep.z;
    }
    return {fluid, glm::vec3(s.ax, s.ay, s.az), glm::vec3(s.lx, s.ly, s.lz)};
}

template <bool Visc, class K>
void pressurePass(Context& c, const K& k) {
    if (c.boundary) computeWallPressure(c);
    if constexpr (Visc) gatherVelocities(c);
    const PassInputs in = PassInputs::from<Visc>(c);
    glm::vec3* acc = c.state.acceleration.data();
    const float mu = c.params.mu;
    // pair work varies; each sum still has one order
    par::forEach(in.n, par::Split::Chunks, 256, [=](std::size_t i) {
        const ParticleTerms t = particleTerms<Visc>(in, k, i);
        glm::vec3 a = t.total;
        // a_i = mu / rho_i * lap v (viscosity.cpp)
        if constexpr (Visc) a += (mu / in.rho[i]) * t.lap;
        acc[i] += a;
    });
}

class WcsphPressure final : public PressureSolver {
public:
    [[nodiscard]] std::string_view name() const override { return "wcsph"; }

    void afterDensity(Context& c) override {
        const std::size_t n = c.size();
        c.work.q.resize(n);
        const SolverParams p = c.params;
        // Above the cap the pressure stops growing (solver_params.hpp, kMaxEosCompression).
        const float cap = eosCapRatio(p, c.domain.max.z - c.domain.min.z);
        const float* rho = c.state.density.data();
        float* pr = c.state.pressure.data();
        float* q = c.work.q.data();
        par::forEach(n, par::Split::Even, 0, [=, &p](std::size_t i) {
            float pi = eosPressure(p, std::min(rho[i] / p.rho0, cap));
            if (p.clampNegativePressure) pi = std::max(pi, 0.0f);
            pr[i] = pi;
            q[i] = pi / (rho[i] * rho[i]);
        });
    }

    void addForces(Context& c, PairTerm fused) override {
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            if (fused == PairTerm::MorrisViscosity) pressurePass<true>(c, k);
            else pressurePass<false>(c, k);
        });
    }

    [[nodiscard]] bool fuses(PairTerm t) const override { return t == PairTerm::MorrisViscosity; }

    void couplingCoefficients(const Context& c, float, std::vector<float>& coef, std::vector<float>& sampleQ) const override {
        // the wall push of pressurePass: -Psi_b (max(q_i, 0) + q_b) grad W_ib
        const std::size_t n = c.size();
        coef.resize(n);
        for (std::size_t i = 0; i < n; ++i) coef[i] = std::max(c.work.q[i], 0.0f);
        sampleQ.assign(c.work.wallQ.begin(), c.work.wallQ.end());
    }

    bool pressureTerms(const Context& c, std::size_t i, glm::vec3& fluid, glm::vec3& walls) const override {
        // after addForces: the wall pressure is in place; the same sums in the same order as the pass
        const PassInputs in = PassInputs::from<false>(c);
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            const ParticleTerms t = particleTerms<false>(in, k, i);
            fluid = t.fluid;
            walls = t.total - t.fluid;
        });
        return true;
    }
};

}  // namespace

std::unique_ptr<PressureSolver> makeWcsphPressure() { return std::make_unique<WcsphPressure>(); }

}  // namespace sph::stages
