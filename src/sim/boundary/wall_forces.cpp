// Walls: the domain box as wall particles (their pressure from Adami, Hu & Adams 2012; their mass from
// Akinci et al. 2012, see boundary_particles.hpp), Monaghan's repulsive wall force behind them, and
// the lecture's clamp into the box as the last line of defence.
#include <algorithm>
#include <cmath>

#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

namespace {

/// The wall repulsion stops growing closer to a wall than this fraction of its range r0. Its potential
/// D ((r0/d)^4 / 4 - (r0/d)^2 / 2) is unbounded as d -> 0, so a particle the clamp puts on a wall plane
/// (or a fast one that got that deep in one step) would be shot back out with almost any speed
/// (about 1,300 m/s at d = r0 / 20, the former floor; the corner-crash hard case died of it). With
/// the floor at 0.7 r0 the potential at the wall plane is 2.4 D per unit mass (D ~ 5 g H): a bounce at
/// a few m/s, not an explosion. Deeper floors overshoot (0.5: the crash's corner jet at 27 m/s against
/// 17 m/s for a run converged in dt); at 0.7 the crash matches that run.
constexpr float kRepulsionFloor = 0.7f;

struct WallSums {
    float w, pw, hw;
};

/// For one wall sample at (xb, yb, zb): sum_f W, sum_f p_f W and sum_f rho_f (g . x_bf) W over fluid f.
template <class Exact, class K>
WallSums wallPressureSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                          const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                          const float* __restrict pf, const float* __restrict rf, float xb, float yb, float zb,
                          glm::vec3 g, float s2) {
    float sw = 0.0f, sp = 0.0f, sh = 0.0f;
#pragma omp simd reduction(+ : sw, sp, sh)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xb - px[j], dy = yb - py[j], dz = zb - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float pj = pf[j], rj = rf[j], wk = k.density(r2);  // unconditional loads: see wcsphSpan
        const float w = (Exact::value || r2 < s2) ? wk : 0.0f;
        sw += w;
        sp += pj * w;
        sh += rj * (g.x * dx + g.y * dy + g.z * dz) * w;
    }
    return {sw, sp, sh};
}

template <class K>
void wallPressurePass(Context& c, const K& k) {
    // Adami, Hu & Adams 2012, "A generalized wall boundary condition for smoothed particle
    // hydrodynamics": each wall sample takes the kernel average of the fluid pressure around it plus
    // the hydrostatic head between them, p_b = (sum_f p_f W_bf + g . sum_f rho_f (x_b - x_f) W_bf) /
    // sum_f W_bf, and the density the EOS gives for it. A wall so pushes exactly as hard as the fluid
    // column above it needs, which keeps a tank at rest from sloshing against its own walls.
    const WallSamples& wall = *c.boundary;
    const std::size_t nb = wall.position.size();
    const float s2 = c.support2();
    const auto pxSet_ = c.fluidXYZ();
    const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
    const float* wx = wall.grid.sortedX().data();
    const float* wy = wall.grid.sortedY().data();
    const float* wz = wall.grid.sortedZ().data();
    const float* pf = c.state.pressure.data();
    const float* rf = c.state.density.data();
    const glm::vec3 g = c.has(Effect::Gravity) ? c.params.gravity : glm::vec3(0.0f);
    const SolverParams p = c.params;
    c.work.wallP.resize(nb);
    c.work.wallQ.resize(nb);
    float* wallP = c.work.wallP.data();
    float* wallQ = c.work.wallQ.data();
    const Neighborhood& fluid = *c.wallFluid;
    // samples far from the fluid have no work
    par::forEach(nb, par::Split::Chunks, 256, [=, &fluid, &p](std::size_t b) {
        float sw = 0.0f, sp = 0.0f, sh = 0.0f;
        const float xb = wx[b], yb = wy[b], zb = wz[b];
        fluid.visit(b, [&](auto exact, const std::uint32_t* idx, std::uint32_t jb, std::uint32_t je) {
            const WallSums d = wallPressureSpan<decltype(exact)>(k, idx, jb, je, px, py, pz, pf, rf, xb, yb, zb, g, s2);
            sw += d.w;
            sp += d.pw;
            sh += d.hw;
        });
        const float pb = sw > 0.0f ? std::max((sp + sh) / sw, 0.0f) : 0.0f;
        const float rhob = p.rho0 * eosDensityRatio(p, pb);
        wallP[b] = pb;
        wallQ[b] = pb / (rhob * rhob);
    });
}

}  // namespace

void computeWallPressure(Context& c) {
    withKernel(c.params.kernel, c.params.h, [&](const auto& k) { wallPressurePass(c, k); });
}

float wallRepulsionStrength(const SolverParams& p, const Box& domain) {
    const glm::vec3 g = p.gravity;
    const float cs = soundSpeed(p);
    return 5.0f * std::sqrt(g.x * g.x + g.y * g.y + g.z * g.z) * (domain.max.z - domain.min.z) + 0.01f * cs * cs;
}

glm::vec3 wallRepulsion(glm::vec3 x, float D, const SolverParams& p, const Box& domain) {
    // Monaghan 1994, "Simulating free surface flows with SPH": a repulsive wall force
    // a = D ((r0/d)^4 - (r0/d)^2) / d along the wall normal, active only closer than r0 = half a
    // spacing to a wall plane, where no particle sits at rest. It backs up the wall particles where
    // their push fades: a sheet of samples pushes a particle at distance d as d W(d), which for the
    // cubic spline weakens again below about one spacing, so without it a particle pressed past that
    // point met less resistance the deeper it went. D (m^2/s^2): see wallRepulsionStrength.
    const float r0 = 0.5f * p.spacing;
    const auto push = [&](float d) {
        d = std::max(d, kRepulsionFloor * r0);  // bounded below the floor: see kRepulsionFloor
        const float q2 = (r0 / d) * (r0 / d);
        return D * (q2 * q2 - q2) / d;
    };
    glm::vec3 a(0.0f);
    for (int axis = 0; axis < 3; ++axis) {
        const float lo = x[axis] - domain.min[axis], hi = domain.max[axis] - x[axis];
        if (lo < r0) a[axis] += push(lo);
        if (hi < r0) a[axis] -= push(hi);
    }
    return a;
}

void keepOffWalls(ParticleState& s, const Box& domain, float margin) {
    const std::size_t n = s.size();
    glm::vec3* xs = s.position.data();
    glm::vec3* vs = s.velocity.data();
    const std::uint32_t* ids = s.id.data();
    par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
        const glm::vec3 mi(particleMargin(margin, ids[i]));
        const glm::vec3 lo = domain.min + mi, hi = domain.max - mi;
        glm::vec3& x = xs[i];
        glm::vec3& v = vs[i];
        for (int a = 0; a < 3; ++a) {
            if (x[a] < lo[a]) {
                x[a] = lo[a];
                v[a] = std::max(v[a], 0.0f);
            } else if (x[a] > hi[a]) {
                x[a] = hi[a];
                v[a] = std::min(v[a], 0.0f);
            }
        }
    }, n > kParallelBelow);
}

std::uint64_t clampToDomain(ParticleState& s, const SolverParams& p, const Box& domain) {
    const std::size_t n = s.size();
    const float e = p.restitution;
    const glm::vec3 lo = domain.min;
    const glm::vec3 hi = domain.max;
    glm::vec3* xs = s.position.data();
    glm::vec3* vs = s.velocity.data();
    return par::reduce(
        n, par::Split::Even, 0, std::uint64_t{0},
        [=](std::size_t i, std::uint64_t& clamps) {
            glm::vec3& x = xs[i];
            glm::vec3& v = vs[i];
            for (int a = 0; a < 3; ++a) {
                if (!(x[a] >= lo[a])) {  // also catches NaN, which is put on the wall at rest
                    x[a] = lo[a];
                    v[a] = v[a] < 0.0f ? -e * v[a] : (std::isfinite(v[a]) ? v[a] : 0.0f);
                    ++clamps;
                } else if (x[a] > hi[a]) {
                    x[a] = hi[a];
                    if (v[a] > 0.0f) v[a] = -e * v[a];
                    ++clamps;
                }
            }
        },
        std::plus<>(), n > kParallelBelow);
}

}  // namespace sph::stages
