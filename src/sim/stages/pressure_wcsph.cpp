// WCSPH pressure: the Tait/Cole equation of state p = B ((rho/rho0)^gamma - 1) (Monaghan 1994,
// "Simulating free surface flows with SPH"; Becker & Teschner 2007, "Weakly compressible SPH for free
// surface flows") and the symmetric pressure force
//   a_i = -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij,
// which conserves momentum. With viscosity the viscous term is taken in the same loop over the pairs:
// each neighbour's position, velocity, p/rho^2 and volume are read once per step, not twice.
#include <algorithm>
#include <cmath>

#include "sim/stages/pressure_solver.hpp"
#include "sim/stages/viscosity.hpp"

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

template <bool Visc, class K>
void pressurePass(Context& c, const K& k) {
    if (c.boundary) computeWallPressure(c);
    if constexpr (Visc) gatherVelocities(c);
    const std::size_t n = c.size();
    const float s2 = c.support2();
    const float eps2 = c.coincident2();
    const auto pxSet_ = c.fluidXYZ();
    const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
    const float m = c.particleMass;
    const float* q = c.work.q.data();
    const float* vx = Visc ? c.work.vx.data() : nullptr;
    const float* vy = Visc ? c.work.vy.data() : nullptr;
    const float* vz = Visc ? c.work.vz.data() : nullptr;
    const float* vol = Visc ? c.work.vol.data() : nullptr;
    const float* rho = c.state.density.data();
    const std::uint32_t* id = c.state.id.data();
    glm::vec3* acc = c.state.acceleration.data();
    const BoundaryParticles* wall = c.boundary;
    const auto wxSet_ = c.wallArrays();
    const float *wx = wxSet_.x, *wy = wxSet_.y, *wz = wxSet_.z, *psi = wxSet_.psi;
    const float* wallQ = wall ? c.work.wallQ.data() : nullptr;
    const Neighborhood& fluid = c.fluid;
    const Neighborhood* walls = c.walls;
    const int selfCoincident = fluid.holdsSelf() ? 1 : 0;
    const float axis = 0.57735027f;  // (1, 1, 1) / sqrt(3)
    const float repulsionD = wall ? wallRepulsionStrength(c.params, c.domain) : 0.0f;
    const SolverParams& params = c.params;
    const Box& domain = c.domain;
    const float mu = c.params.mu;
#pragma omp parallel for schedule(dynamic, 256)  // pair work varies; each sum still has one order
    for (std::size_t i = 0; i < n; ++i) {
        const float xi = px[i], yi = py[i], zi = pz[i];
        const float qi = q[i];
        const float ui = Visc ? vx[i] : 0.0f, vi = Visc ? vy[i] : 0.0f, wi = Visc ? vz[i] : 0.0f;
        PairSums s{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0};
        fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
            const PairSums d = wcsphSpan<decltype(exact), Visc>(k, idx, b, e, px, py, pz, q, vx, vy, vz, vol, xi, yi, zi, qi,
                                                                 ui, vi, wi, s2, eps2);
            s.ax += m * d.ax;
            s.ay += m * d.ay;
            s.az += m * d.az;
            s.lx += d.lx;
            s.ly += d.ly;
            s.lz += d.lz;
            s.coincident += d.coincident;
        });
        if (s.coincident > selfCoincident) {
            // Rare: the direction x_ij / r is meaningless, so push along a fixed axis with a sign set by
            // the ids. F_ij = -F_ji still holds and the force is finite. Its size is the gradient's peak
            // (the cubic spline's gradient vanishes at r = 0: the pair would otherwise never separate).
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                for (std::uint32_t nn = b; nn < e; ++nn) {
                    const std::uint32_t j = spanIndex<decltype(exact)>(idx, nn);
                    const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
                    if (dx * dx + dy * dy + dz * dz > eps2 || j == i) continue;
                    const float f = -m * (qi + q[j]) * k.gradient(k.gradientPeak()) * (id[i] < id[j] ? axis : -axis);
                    s.ax += f;
                    s.ay += f;
                    s.az += f;
                }
            });
        }
        if (wall) {
            // Wall samples are neighbours with Akinci's mass Psi_b and Adami's pressure (walls.cpp);
            // only a push: the fluid's own share is clamped at 0 here, so it never pulls into a wall.
            const float qpos = std::max(qi, 0.0f);
            walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                const Vec3Sum d = wallPushSpan<decltype(exact)>(k, idx, b, e, wx, wy, wz, psi, wallQ, xi, yi, zi, qpos, s2, eps2);
                s.ax += d.x;
                s.ay += d.y;
                s.az += d.z;
            });
            const glm::vec3 rep = wallRepulsion({xi, yi, zi}, repulsionD, params, domain);
            s.ax += rep.x;
            s.ay += rep.y;
            s.az += rep.z;
        }
        glm::vec3 a(s.ax, s.ay, s.az);
        // a_i = mu / rho_i * lap v (viscosity.cpp)
        if constexpr (Visc) a += (mu / rho[i]) * glm::vec3(s.lx, s.ly, s.lz);
        acc[i] += a;
    }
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
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            float pi = eosPressure(p, std::min(rho[i] / p.rho0, cap));
            if (p.clampNegativePressure) pi = std::max(pi, 0.0f);
            pr[i] = pi;
            q[i] = pi / (rho[i] * rho[i]);
        }
    }

    void addForces(Context& c, bool withViscosity) override {
        withKernel(c.params.kernel, c.params.h, [&](const auto& k) {
            if (withViscosity) pressurePass<true>(c, k);
            else pressurePass<false>(c, k);
        });
    }

    [[nodiscard]] bool fusesViscosity() const override { return true; }

    void couplingCoefficients(const Context& c, float, std::vector<float>& coef, std::vector<float>& sampleQ) const override {
        // the wall push of pressurePass: -Psi_b (max(q_i, 0) + q_b) grad W_ib
        const std::size_t n = c.size();
        coef.resize(n);
        for (std::size_t i = 0; i < n; ++i) coef[i] = std::max(c.work.q[i], 0.0f);
        sampleQ.assign(c.work.wallQ.begin(), c.work.wallQ.end());
    }
};

}  // namespace

std::unique_ptr<PressureSolver> makeWcsphPressure() { return std::make_unique<WcsphPressure>(); }

}  // namespace sph::stages
