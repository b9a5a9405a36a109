#include "sim/solver.hpp"

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <numeric>
#include <cstdlib>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>

namespace sph {

std::string_view eosName(Eos e) { return e == Eos::Tait ? "tait" : "ideal_gas"; }
std::string_view boundaryName(BoundaryMethod b) { return b == BoundaryMethod::Clamp ? "clamp" : "particles"; }

float soundSpeed(const SolverParams& p) {
    const float k = p.eos == Eos::Tait ? p.gamma : 1.0f;
    return std::sqrt(k * p.B / p.rho0);
}

float eosPressure(const SolverParams& p, float x) {
    return p.eos == Eos::Tait ? p.B * (std::pow(x, p.gamma) - 1.0f) : p.B * (x - 1.0f);
}

float eosDensityRatio(const SolverParams& p, float pressure) {
    return p.eos == Eos::Tait ? std::pow(pressure / p.B + 1.0f, 1.0f / p.gamma) : pressure / p.B + 1.0f;
}

float eosCapRatio(const SolverParams& p, float heightM) {
    const float hydro = 2.0f * p.rho0 * glm::length(p.gravity) * heightM;
    if (!(p.B > 0.0f) || eosPressure(p, kMaxEosCompression) >= hydro) return kMaxEosCompression;
    return eosDensityRatio(p, hydro);
}

double eosInternalEnergy(const SolverParams& p, double x, double cap) {
    const auto u = [&](double y) {  // int_1^y p(z) / z^2 dz / rho0 for the uncapped EOS, closed form
        if (p.eos == Eos::Tait) {
            const double g = p.gamma;
            const double powTerm = g == 1.0 ? std::log(y) : (std::pow(y, g - 1.0) - 1.0) / (g - 1.0);
            return p.B / p.rho0 * (powTerm + 1.0 / y - 1.0);
        }
        return p.B / p.rho0 * (std::log(y) + 1.0 / y - 1.0);
    };
    if (x < 1.0) return p.clampNegativePressure ? 0.0 : u(x);
    if (x <= cap) return u(x);
    return u(cap) + eosPressure(p, static_cast<float>(cap)) / p.rho0 * (1.0 / cap - 1.0 / x);
}

double eosCapEnergy(const SolverParams& p, float heightM) {
    const double cap = eosCapRatio(p, heightM);  // u(cap) plus the flat-pressure tail to x -> infinity
    return eosInternalEnergy(p, cap, cap) + eosPressure(p, static_cast<float>(cap)) / (p.rho0 * cap);
}

DtLimits dtLimits(const SolverParams& p, float lambda) {
    DtLimits l;
    const float c = soundSpeed(p);
    l.cfl = c > 0.0f ? lambda * p.h / c : std::numeric_limits<float>::infinity();
    l.viscous = p.mu > 0.0f ? 0.125f * p.h * p.h * p.rho0 / p.mu : std::numeric_limits<float>::infinity();
    return l;
}

namespace {

/// Calls f with the kernel set object of `kind`: the hot loops are compiled once per kernel family.
template <class F>
void withKernel(KernelKind kind, float h, F&& f) {
    switch (kind) {
        case KernelKind::CubicSpline: f(CubicSplineSet(h)); break;
        case KernelKind::Muller: f(MullerSet(h)); break;
        case KernelKind::Gaussian: f(GaussianSet(h)); break;
    }
}

class ScopedTimer {
public:
    explicit ScopedTimer(double& accumulator) : acc_(accumulator), t0_(std::chrono::steady_clock::now()) {}
    ~ScopedTimer() { acc_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(); }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;

private:
    double& acc_;
    std::chrono::steady_clock::time_point t0_;
};

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
    scratch.resize(v.size());
    const std::size_t n = v.size();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) scratch[k] = v[order[k]];
    v.swap(scratch);
}

/// Below this distance (a fraction of h) two particles count as coincident: the direction x_ij / r is
/// then meaningless, and the pressure pass uses a fixed axis with a sign set by the particles' ids, so
/// F_ij = -F_ji still holds and the pair is pushed apart with a finite force.
constexpr float kCoincident = 1e-5f;

/// The wall repulsion stops growing closer to a wall than this fraction of its range r0. Its potential
/// D ((r0/d)^4 / 4 - (r0/d)^2 / 2) is unbounded as d -> 0, so a particle the clamp puts on a wall plane
/// (or a fast one that got that deep in one step) would be shot back out with almost any speed
/// (about 1,300 m/s at d = r0 / 20, the former floor; the corner-crash hard case died of it). With
/// the floor at 0.7 r0 the potential at the wall plane is 2.4 D per unit mass (D ~ 5 g H): a bounce at
/// a few m/s, not an explosion. Deeper floors overshoot (0.5: the crash's corner jet at 27 m/s against
/// 17 m/s for a run converged in dt); at 0.7 the crash matches that run.
constexpr float kRepulsionFloor = 0.7f;

// The inner loops over one contiguous candidate range, as free functions taking everything by value:
// inside an OpenMP-outlined body GCC reloads shared pointers from memory in every iteration and gives
// up vectorising; here all inputs are locals, so the `omp simd` reductions become vector code.
struct DensitySum {
    float rho;
    int count;
};

template <class K>
DensitySum densityRange(const K k, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                        const float* __restrict m, std::size_t jb, std::size_t je, float xi, float yi, float zi, float s2) {
    float rho = 0.0f;
    int count = 0;
#pragma omp simd reduction(+ : rho, count)
    for (std::size_t j = jb; j < je; ++j) {
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const bool in = r2 < s2;
        rho += in ? m[j] * k.density(r2) : 0.0f;
        count += in ? 1 : 0;
    }
    return {rho, count};
}

struct Vec3Sum {
    float x, y, z;
    int flagged;
};

/// sum_j -m_j (q_i + q_j) dW/dr x_ij / r over j with eps2 < r^2 < s2; `flagged` counts j within eps
/// (the particle itself included).
template <class K>
Vec3Sum pressureRange(const K k, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                      const float* __restrict m, const float* __restrict q, std::size_t jb, std::size_t je,
                      float xi, float yi, float zi, float qi, float s2, float eps2) {
    float ax = 0.0f, ay = 0.0f, az = 0.0f;
    int coincident = 0;
#pragma omp simd reduction(+ : ax, ay, az, coincident)
    for (std::size_t j = jb; j < je; ++j) {
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const bool in = r2 < s2 && r2 > eps2;
        const float r = std::sqrt(r2);
        const float f = in ? -m[j] * (qi + q[j]) * k.gradient(r) / r : 0.0f;
        ax += f * dx;
        ay += f * dy;
        az += f * dz;
        coincident += r2 <= eps2 ? 1 : 0;  // counts i itself too
    }
    return {ax, ay, az, coincident};
}

/// Wall push: sum_b -Psi_b (q_i + q_b) dW/dr x_ib / r over wall samples b with eps2 < r^2 < s2.
template <class K>
Vec3Sum wallPressureRange(const K k, const float* __restrict wx, const float* __restrict wy, const float* __restrict wz,
                          const float* __restrict psi, const float* __restrict qb, std::size_t jb, std::size_t je,
                          float xi, float yi, float zi, float qi, float s2, float eps2) {
    const float rPeak = k.gradientPeak();
    float ax = 0.0f, ay = 0.0f, az = 0.0f;
#pragma omp simd reduction(+ : ax, ay, az)
    for (std::size_t j = jb; j < je; ++j) {
        const float dx = xi - wx[j], dy = yi - wy[j], dz = zi - wz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const bool in = r2 < s2 && r2 > eps2;
        const float r = std::sqrt(r2);
        // Closer than the gradient's peak a wall pushes as hard as at the peak, not less: the push
        // grows monotonically as fluid approaches (at rest no fluid particle is that close).
        const float f = in ? -psi[j] * (qi + qb[j]) * k.gradient(std::max(r, rPeak)) / r : 0.0f;
        ax += f * dx;
        ay += f * dy;
        az += f * dz;
    }
    return {ax, ay, az, 0};
}

/// For one wall sample at (xb, yb, zb): sum_f W, sum_f p_f W and sum_f rho_f (g . x_bf) W over fluid f.
template <class K>
Vec3Sum wallPressureSums(const K k, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                         const float* __restrict pf, const float* __restrict rf, std::size_t jb, std::size_t je,
                         float xb, float yb, float zb, glm::vec3 g, float s2) {
    float sw = 0.0f, sp = 0.0f, sh = 0.0f;
#pragma omp simd reduction(+ : sw, sp, sh)
    for (std::size_t j = jb; j < je; ++j) {
        const float dx = xb - px[j], dy = yb - py[j], dz = zb - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float w = r2 < s2 ? k.density(r2) : 0.0f;
        sw += w;
        sp += pf[j] * w;
        sh += rf[j] * (g.x * dx + g.y * dy + g.z * dz) * w;
    }
    return {sw, sp, sh, 0};
}

/// sum_j V_j L(r_ij) (v_j - v_i) over j with r^2 < s2 (the self term is zero).
template <class K>
Vec3Sum viscosityRange(const K k, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                       const float* __restrict vx, const float* __restrict vy, const float* __restrict vz,
                       const float* __restrict vol, std::size_t jb, std::size_t je, float xi, float yi, float zi,
                       float ui, float vi, float wi, float s2) {
    float lx = 0.0f, ly = 0.0f, lz = 0.0f;
#pragma omp simd reduction(+ : lx, ly, lz)
    for (std::size_t j = jb; j < je; ++j) {
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float w = r2 < s2 ? vol[j] * k.viscLap(std::sqrt(r2)) : 0.0f;
        lx += w * (vx[j] - ui);
        ly += w * (vy[j] - vi);
        lz += w * (vz[j] - wi);
    }
    return {lx, ly, lz, 0};
}

}  // namespace

double latticeKernelSum(KernelKind kernel, float h, float spacing) {
    double sum = 0.0;
    withKernel(kernel, h, [&](const auto& k) {
        const float support = k.support();
        const int n = static_cast<int>(std::ceil(support / spacing)) + 1;
        for (int z = -n; z <= n; ++z)
            for (int y = -n; y <= n; ++y)
                for (int x = -n; x <= n; ++x) {
                    const double r = spacing * std::sqrt(static_cast<double>(x * x + y * y + z * z));
                    if (r < support) sum += k.density(static_cast<float>(r * r));
                }
    });
    return sum;
}

Solver::Solver(SolverSetup setup)
    : params_(setup.params), domain_(setup.domain) {
    const std::size_t n = setup.positions.size();
    state_.position = std::move(setup.positions);
    state_.velocity = std::move(setup.velocities);
    state_.velocity.resize(n, glm::vec3(0.0f));
    state_.acceleration.assign(n, glm::vec3(0.0f));
    state_.id.resize(n);
    std::iota(state_.id.begin(), state_.id.end(), 0u);
    setEffects(std::move(setup.effects));
}

void Solver::setEffects(std::vector<Effect> effects) {
    effects_ = std::move(effects);
    stages_ = stagesFor(effects_);
    runs_.fill(false);
    for (Stage s : stages_) runs_[static_cast<std::size_t>(s)] = true;
    // Allocate only what the stages that run need, and give back what a stage no longer uses.
    const std::size_t n = state_.size();
    const auto keep = [n](auto& v, bool used, auto value) {
        if (!used) {
            v.clear();
            v.shrink_to_fit();
        } else if (v.size() != n) {
            v.assign(n, value);
        }
    };
    keep(state_.density, runs(Stage::Density), params_.rho0);
    keep(state_.neighbors, runs(Stage::Density), std::uint16_t{0});
    keep(state_.pressure, runs(Stage::Pressure), 0.0f);
    keep(pOverRho2_, runs(Stage::Pressure), 0.0f);
    keep(volume_, runs(Stage::Viscosity), 0.0f);
    configureGeometry();
}

bool Solver::has(Effect e) const { return std::find(effects_.begin(), effects_.end(), e) != effects_.end(); }

void Solver::configureGeometry() {
    derivedFresh_ = false;
    support_ = kernelSupport(params_.kernel, params_.h);
    particleMass_ = static_cast<float>(params_.rho0 / latticeKernelSum(params_.kernel, params_.h, params_.spacing));
    state_.mass.assign(state_.size(), particleMass_);
    if (runs(Stage::Neighbors)) {
        grid_ = SpatialHash(domain_.min, domain_.max, support_);
        if (params_.boundary == BoundaryMethod::Particles) {
            const int layers = params_.boundaryLayers > 0 ? params_.boundaryLayers
                                                          : defaultWallLayers(params_.kernel, params_.h, params_.spacing);
            boundary_ = std::make_unique<BoundaryParticles>(
                makeBoxBoundary(domain_, params_.spacing, layers, params_.kernel, params_.h, params_.rho0));
        } else {
            boundary_.reset();
        }
    } else {
        boundary_.reset();  // wall particles act only through the neighbour-based stages
    }
}

void Solver::setParams(const SolverParams& p) {
    const bool geometry = p.h != params_.h || p.kernel != params_.kernel || p.boundary != params_.boundary ||
                          p.boundaryLayers != params_.boundaryLayers || p.rho0 != params_.rho0;
    const float spacing = params_.spacing;
    SolverParams next = p;
    next.spacing = spacing;
    if (!(next == params_)) derivedFresh_ = false;  // the EOS (B, gamma, rho0) or the cap may have changed
    params_ = next;
    guardScale_ = 1.0f;  // new settings: the guard's earlier cut no longer applies
    goodInARow_ = 0;
    if (geometry) configureGeometry();
}

double Solver::stepMs() const { return std::accumulate(stageMs_.begin(), stageMs_.end(), 0.0); }

void Solver::resetTimers() {
    stageMs_.fill(0.0);
    timedSteps_ = 0;
}

std::string_view dtLimitName(DtLimit l) {
    switch (l) {
        case DtLimit::User: return "user";
        case DtLimit::Cfl: return "cfl";
        case DtLimit::Viscous: return "viscous";
        case DtLimit::Force: return "force";
    }
    return "?";
}

float Solver::speedBound() const {
    const float H = domain_.max.z - domain_.min.z;
    // Falling the domain's height, twice over, plus the start, a pressure wave's push (~ c) and the
    // speed the largest pressure the EOS allows can give, sqrt(2 p(cap) / rho0).
    const SolverParams& p = params_;
    const float pmax = eosPressure(p, eosCapRatio(p, H));
    return 2.0f * (std::sqrt(2.0f * glm::length(p.gravity) * H) + initialMaxSpeed_ + std::sqrt(2.0f * pmax / p.rho0)) + soundSpeed(p) + 1.0f;
}

float Solver::adaptiveDt(DtLimit& limit) const {
    float vmax2 = 0.0f, amax2 = 0.0f;
    const std::size_t n = state_.size();
#pragma omp parallel for schedule(static) reduction(max : vmax2, amax2)
    for (std::size_t i = 0; i < n; ++i) {
        vmax2 = std::max(vmax2, glm::dot(state_.velocity[i], state_.velocity[i]));
        amax2 = std::max(amax2, glm::dot(state_.acceleration[i], state_.acceleration[i]));
    }
    const float h = params_.h, c = soundSpeed(params_);
    float dt = params_.dt;
    limit = DtLimit::User;
    const auto tighten = [&](float candidate, DtLimit l) {
        if (candidate < dt) {
            dt = candidate;
            limit = l;
        }
    };
    if (!std::isfinite(vmax2) || !std::isfinite(amax2)) return 0.0f;  // the caller treats it as a failed step
    if (runs(Stage::Pressure)) tighten(params_.cfl * h / (c + std::sqrt(vmax2)), DtLimit::Cfl);
    if (runs(Stage::Viscosity) && params_.mu > 0.0f) tighten(0.125f * h * h * params_.rho0 / params_.mu, DtLimit::Viscous);
    if (amax2 > 0.0f) tighten(0.25f * std::sqrt(h / std::sqrt(amax2)), DtLimit::Force);
    return dt;
}

std::string Solver::checkHealth(float& vmax2) const {
    const float bound = speedBound(), bound2 = bound * bound;
    const std::size_t n = state_.size();
    int bad = 0;
    vmax2 = 0.0f;
#pragma omp parallel for schedule(static) reduction(+ : bad) reduction(max : vmax2)
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3 x = state_.position[i], v = state_.velocity[i];
        const float v2 = glm::dot(v, v);
        if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) && std::isfinite(v2))) ++bad;
        else vmax2 = std::max(vmax2, v2);
    }
    char b[160];
    if (bad) {
        std::snprintf(b, sizeof b, "%d particle(s) got a non-finite position or velocity", bad);
        return b;
    }
    if (vmax2 > bound2) {
        std::snprintf(b, sizeof b, "a particle reached %.3g m/s, above the bound of %.3g m/s", std::sqrt(vmax2), bound);
        return b;
    }
    return "";
}

void Solver::saveState() {
    savedPosition_.assign(state_.position.begin(), state_.position.end());
    savedVelocity_.assign(state_.velocity.begin(), state_.velocity.end());
    savedId_.assign(state_.id.begin(), state_.id.end());
}

void Solver::restoreState() {
    // Ids, positions and velocities are the state; the rest is derived at the next step (masses are equal).
    state_.position.assign(savedPosition_.begin(), savedPosition_.end());
    state_.velocity.assign(savedVelocity_.begin(), savedVelocity_.end());
    state_.id.assign(savedId_.begin(), savedId_.end());
    derivedFresh_ = false;
}

float Solver::densityBound(float before) const {
    const float cap = eosCapRatio(params_, domain_.max.z - domain_.min.z) * params_.rho0;
    return (1.0f + kDensityJump) * std::max(cap, before);
}

std::string Solver::checkDensity(float before) const {
    if (!runs(Stage::Density) || state_.size() == 0) return "";
    if (!(minDensity_ > 0.0f) || !std::isfinite(maxDensity_)) return "a density became non-finite or non-positive";
    const float bound = densityBound(before);
    if (maxDensity_ > bound) {
        char b[200];
        std::snprintf(b, sizeof b, "a density reached %.4g kg/m^3 (%.3g rho0) in one step, above the bound of %.4g kg/m^3",
                      maxDensity_, maxDensity_ / params_.rho0, bound);
        return b;
    }
    return "";
}

void Solver::refreshDensity() {
    if (derivedFresh_ || !runs(Stage::Density)) return;
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Neighbors)]);
        sortByCell();
    }
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Density)]);
        withKernel(params_.kernel, params_.h, [&](const auto& k) { densityPass(k); });
    }
    derivedFresh_ = true;
}

int Solver::advance(double seconds) {
    if (seconds <= 0.0 || failed()) return 0;
    if (steps_ == 0) {
        float v2 = 0.0f;
        for (const glm::vec3& v : state_.velocity) v2 = std::max(v2, glm::dot(v, v));
        initialMaxSpeed_ = std::sqrt(v2);
    }
    report_ = {};
    report_.soundSpeed = soundSpeed(params_);
    report_.dtMin = std::numeric_limits<float>::infinity();
    // Fixed dt: the fewest equal steps no longer than dt (1e-9 keeps an exact multiple from taking an
    // extra step to rounding); the plan holds unless the guard halves a step.
    const int planned = std::max(1, static_cast<int>(std::ceil(seconds / params_.dt - 1e-9)));
    const float plannedDt = static_cast<float>(seconds / planned);
    double remaining = seconds;
    float& scale = guardScale_;  // the guard's cut of dt (kept across frames), recovering slowly
    int inARow = 0;
    int& goodInARow = goodInARow_;
    bool onPlan = !params_.adaptiveDt && scale == 1.0f;
    // On the plan: exactly `planned` steps (float dt rounding must not add one). Off it: until the frame is done.
    while (onPlan ? report_.steps < planned : remaining > 1e-9 * seconds) {
        saveState();
        computeForces();
        DtLimit limit = DtLimit::User;
        float dt = onPlan ? plannedDt : (params_.adaptiveDt ? adaptiveDt(limit) : params_.dt) * scale;
        bool last = false;
        if (!(dt > kMinDt)) {
            failure_ = dt > 0.0f ? "the time step fell below 1e-9 s (forces too large for any step)"
                                 : "the forces became non-finite (an acceleration of inf or NaN)";
            restoreState();
            break;
        }
        if (!onPlan) {
            // Equal steps over what is left of the frame, so it ends exactly (the last one takes the
            // float rounding of the others: no extra sliver of a step).
            const int n = static_cast<int>(std::clamp(std::ceil(remaining / dt - 1e-9), 1.0, 1e9));
            dt = static_cast<float>(remaining / n);
            last = n == 1;
        }
        // The health check comes between integration and the wall clamp: the clamp would put a NaN
        // position on a wall and hide it.
        {
            ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Integrate)]);
            integrate(dt);
        }
        float vmax2 = 0.0f;  // of the new state: for the report's CFL number
        const float densityBefore = maxDensity_;
        std::string bad = checkHealth(vmax2);
        if (bad.empty()) {
            {
                ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Boundary)]);
                clampToDomain();
            }
            derivedFresh_ = false;
            // The new state's neighbours and density: checked here, used by the next step's forces.
            refreshDensity();
            bad = checkDensity(densityBefore);
        }
        if (bad.empty()) {
            ++steps_;
            ++timedSteps_;
        } else {
            restoreState();
            ++retries_;
            ++report_.retries;
            if (++inARow > params_.maxRetries) {
                char b[256];
                if (params_.maxRetries == 0)
                    std::snprintf(b, sizeof b, "%s at dt = %.3g s (solver.max_retries = 0: no retry)", bad.c_str(), dt);
                else
                    std::snprintf(b, sizeof b, "%s; %d retries with half the step each, down to dt = %.3g s, did not help",
                                  bad.c_str(), params_.maxRetries, dt);
                failure_ = b;
                break;
            }
            onPlan = false;  // the rest of the frame is sized from what is left
            goodInARow = 0;
            scale *= 0.5f;
            if (!params_.adaptiveDt) scale = std::min(scale, dt / params_.dt * 0.5f);
            continue;
        }
        inARow = 0;
        // A cut step grows back slowly: doubling after every good step made a too-long fixed dt fail
        // every other step (half the work thrown away, speeds riding just under the bound).
        if (scale < 1.0f && ++goodInARow >= kRecoverAfter) {
            scale = std::min(1.0f, scale * 2.0f);
            goodInARow = 0;
        }
        remaining = last ? 0.0 : remaining - dt;
        ++report_.steps;
        report_.dtMin = std::min(report_.dtMin, dt);
        report_.dtMax = std::max(report_.dtMax, dt);
        report_.limit = limit;
        report_.cflNumber = dt * (report_.soundSpeed + std::sqrt(vmax2)) / params_.h;
    }
    if (report_.steps == 0) report_.dtMin = 0.0f;
    // exactly: frame k ends at k / fps, whatever rounding the float steps had (or where the guard stopped)
    time_ += failed() ? seconds - remaining : seconds;
    return report_.steps;
}

void Solver::step(float dt) {
    runStages(dt);
    time_ += dt;
}

void Solver::computeForces() {
    refreshDensity();
    std::fill(state_.acceleration.begin(), state_.acceleration.end(), glm::vec3(0.0f));
    for (Stage s : stages_) {
        if (s == Stage::Integrate || s == Stage::Boundary || s == Stage::Neighbors || s == Stage::Density) continue;
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(s)]);
        switch (s) {
            case Stage::Pressure: withKernel(params_.kernel, params_.h, [&](const auto& k) { pressurePass(k); }); break;
            case Stage::Viscosity: withKernel(params_.kernel, params_.h, [&](const auto& k) { viscosityPass(k); }); break;
            case Stage::Gravity: {
                const glm::vec3 g = params_.gravity;
                for (glm::vec3& a : state_.acceleration) a += g;
                break;
            }
            default: break;
        }
    }
}

void Solver::finishStep(float dt) {
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Integrate)]);
        integrate(dt);
    }
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Boundary)]);
        clampToDomain();
    }
    derivedFresh_ = false;
    ++steps_;
    ++timedSteps_;
}

void Solver::runStages(float dt) {
    computeForces();
    finishStep(dt);
}

void Solver::prime() { refreshDensity(); }

void Solver::sortByCell() {
    grid_.build(state_.position);
    const auto& order = grid_.order();
    permute(state_.position, order, scratchV_);
    permute(state_.velocity, order, scratchV_);
    permute(state_.acceleration, order, scratchV_);
    permute(state_.mass, order, scratchF_);
    permute(state_.id, order, scratchU32_);
    fluidRanges_.buildSelf(grid_, support_);
    if (boundary_) {
        wallRanges_.buildCross(boundary_->grid, grid_.sortedX().data(), grid_.sortedY().data(), grid_.sortedZ().data(),
                               state_.size(), support_);
        if (runs(Stage::Pressure))
            wallFluidRanges_.buildCross(grid_, boundary_->grid.sortedX().data(), boundary_->grid.sortedY().data(),
                                        boundary_->grid.sortedZ().data(), boundary_->position.size(), support_);
    }
}

// The neighbour loops below run over the nine contiguous candidate ranges of a particle's 3x3x3 cell
// block, on SoA copies of the sorted positions (and velocities), as `omp simd` reductions: masked and
// branch-free, so they vectorise without -ffast-math. A particle's sums still have one fixed order for
// a given build, whatever the thread count.

template <class K>
void Solver::densityPass(const K& k) {
    const std::size_t n = state_.size();
    const float s2 = support_ * support_;
    const float* px = grid_.sortedX().data();
    const float* py = grid_.sortedY().data();
    const float* pz = grid_.sortedZ().data();
    const float* m = state_.mass.data();
    const BoundaryParticles* wall = boundary_.get();
    const float* wx = wall ? wall->grid.sortedX().data() : nullptr;
    const float* wy = wall ? wall->grid.sortedY().data() : nullptr;
    const float* wz = wall ? wall->grid.sortedZ().data() : nullptr;
    const float* psi = wall ? wall->psi.data() : nullptr;
    const bool eos = runs(Stage::Pressure);
    const bool visc = runs(Stage::Viscosity);
    const SolverParams p = params_;
    const float cap = eosCapRatio(p, domain_.max.z - domain_.min.z);
    float rmax = 0.0f, rmin = std::numeric_limits<float>::infinity();
#pragma omp parallel for schedule(static) reduction(max : rmax) reduction(min : rmin)
    for (std::size_t i = 0; i < n; ++i) {
        const float xi = px[i], yi = py[i], zi = pz[i];
        float rho = 0.0f;
        int count = 0;
        for (int r = 0; r < fluidRanges_.count(i); ++r) {
            const DensitySum d = densityRange(k, px, py, pz, m, fluidRanges_.begin(i)[r], fluidRanges_.end(i)[r], xi, yi, zi, s2);
            rho += d.rho;
            count += d.count;
        }
        if (wall) {
            // Akinci et al. 2012: the wall samples add their rest mass Psi_b to the density sum.
            for (int r = 0; r < wallRanges_.count(i); ++r) {
                const DensitySum d = densityRange(k, wx, wy, wz, psi, wallRanges_.begin(i)[r], wallRanges_.end(i)[r], xi, yi, zi, s2);
                rho += d.rho;
                count += d.count;
            }
        }
        state_.density[i] = rho;
        // NaN fails both comparisons: make it show as a non-positive minimum
        rmax = std::max(rmax, rho);
        rmin = rho > 0.0f ? std::min(rmin, rho) : -1.0f;
        state_.neighbors[i] = static_cast<std::uint16_t>(std::clamp(count - 1, 0, 65535));
        if (eos) {
            float pr = eosPressure(p, std::min(rho / p.rho0, cap));
            if (p.clampNegativePressure) pr = std::max(pr, 0.0f);
            state_.pressure[i] = pr;
            pOverRho2_[i] = pr / (rho * rho);
        }
        if (visc) volume_[i] = m[i] / rho;
    }
    maxDensity_ = rmax;
    minDensity_ = n ? rmin : 0.0f;
}

template <class K>
void Solver::wallPressure(const K& k) {
    // Adami, Hu & Adams 2012, "A generalized wall boundary condition for smoothed particle
    // hydrodynamics": each wall sample takes the kernel average of the fluid pressure around it plus
    // the hydrostatic head between them, p_b = (sum_f p_f W_bf + g . sum_f rho_f (x_b - x_f) W_bf) /
    // sum_f W_bf, and the density the EOS gives for it. A wall so pushes exactly as hard as the fluid
    // column above it needs, which keeps a tank at rest from sloshing against its own walls.
    const BoundaryParticles& wall = *boundary_;
    const std::size_t nb = wall.position.size();
    const float s2 = support_ * support_;
    const float* px = grid_.sortedX().data();
    const float* py = grid_.sortedY().data();
    const float* pz = grid_.sortedZ().data();
    const float* wx = wall.grid.sortedX().data();
    const float* wy = wall.grid.sortedY().data();
    const float* wz = wall.grid.sortedZ().data();
    const float* pf = state_.pressure.data();
    const float* rf = state_.density.data();
    const glm::vec3 g = has(Effect::Gravity) ? params_.gravity : glm::vec3(0.0f);
    const SolverParams p = params_;
    wallP_.resize(nb);
    wallQ_.resize(nb);
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < nb; ++b) {
        float sw = 0.0f, sp = 0.0f, sh = 0.0f;
        const float xb = wx[b], yb = wy[b], zb = wz[b];
        for (int r = 0; r < wallFluidRanges_.count(b); ++r) {
            const Vec3Sum d = wallPressureSums(k, px, py, pz, pf, rf, wallFluidRanges_.begin(b)[r], wallFluidRanges_.end(b)[r],
                                               xb, yb, zb, g, s2);
            sw += d.x;
            sp += d.y;
            sh += d.z;
        }
        const float pb = sw > 0.0f ? std::max((sp + sh) / sw, 0.0f) : 0.0f;
        const float rhob = p.rho0 * eosDensityRatio(p, pb);
        wallP_[b] = pb;
        wallQ_[b] = pb / (rhob * rhob);
    }
}

template <class K>
void Solver::pressurePass(const K& k) {
    if (boundary_) wallPressure(k);
    const std::size_t n = state_.size();
    const float s2 = support_ * support_;
    const float eps2 = (kCoincident * params_.h) * (kCoincident * params_.h);
    const float* px = grid_.sortedX().data();
    const float* py = grid_.sortedY().data();
    const float* pz = grid_.sortedZ().data();
    const float* m = state_.mass.data();
    const float* q = pOverRho2_.data();
    const std::uint32_t* id = state_.id.data();
    const BoundaryParticles* wall = boundary_.get();
    const float* wx = wall ? wall->grid.sortedX().data() : nullptr;
    const float* wy = wall ? wall->grid.sortedY().data() : nullptr;
    const float* wz = wall ? wall->grid.sortedZ().data() : nullptr;
    const float* psi = wall ? wall->psi.data() : nullptr;
    const float axis = 0.57735027f;  // (1, 1, 1) / sqrt(3)
    const float repulsionD = wall ? wallRepulsionStrength() : 0.0f;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const float xi = px[i], yi = py[i], zi = pz[i];
        const float qi = q[i];
        float ax = 0.0f, ay = 0.0f, az = 0.0f;
        int coincident = 0;
        for (int r = 0; r < fluidRanges_.count(i); ++r) {
            const Vec3Sum d = pressureRange(k, px, py, pz, m, q, fluidRanges_.begin(i)[r], fluidRanges_.end(i)[r], xi, yi, zi, qi, s2, eps2);
            ax += d.x;
            ay += d.y;
            az += d.z;
            coincident += d.flagged;
        }
        if (coincident > 1) {
            // Rare: the direction x_ij / r is meaningless, so push along a fixed axis with a sign set by
            // the ids. F_ij = -F_ji still holds and the force is finite. Its size is the gradient's peak
            // (the cubic spline's gradient vanishes at r = 0: the pair would otherwise never separate).
            for (int r = 0; r < fluidRanges_.count(i); ++r)
                for (std::size_t j = fluidRanges_.begin(i)[r]; j < fluidRanges_.end(i)[r]; ++j) {
                    const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
                    if (dx * dx + dy * dy + dz * dz > eps2 || j == i) continue;
                    const float f = -m[j] * (qi + q[j]) * k.gradient(k.gradientPeak()) * (id[i] < id[j] ? axis : -axis);
                    ax += f;
                    ay += f;
                    az += f;
                }
        }
        if (wall) {
            // Wall samples are neighbours with Akinci's mass Psi_b and Adami's pressure (wallPressure);
            // only a push: the fluid's own share is clamped at 0 here, so it never pulls into a wall.
            const float qpos = std::max(qi, 0.0f);
            for (int r = 0; r < wallRanges_.count(i); ++r) {
                const Vec3Sum d = wallPressureRange(k, wx, wy, wz, psi, wallQ_.data(), wallRanges_.begin(i)[r], wallRanges_.end(i)[r], xi, yi, zi, qpos, s2, eps2);
                ax += d.x;
                ay += d.y;
                az += d.z;
            }
        }
        if (wall) {
            const glm::vec3 rep = wallRepulsion({xi, yi, zi}, repulsionD);
            ax += rep.x;
            ay += rep.y;
            az += rep.z;
        }
        state_.acceleration[i] += glm::vec3(ax, ay, az);
    }
}

float Solver::wallRepulsionStrength() const {
    const glm::vec3 g = params_.gravity;
    const float c = soundSpeed(params_);
    return 5.0f * std::sqrt(g.x * g.x + g.y * g.y + g.z * g.z) * (domain_.max.z - domain_.min.z) + 0.01f * c * c;
}

glm::vec3 Solver::wallRepulsion(glm::vec3 x, float D) const {
    // Monaghan 1994, "Simulating free surface flows with SPH": a repulsive wall force
    // a = D ((r0/d)^4 - (r0/d)^2) / d along the wall normal, active only closer than r0 = half a
    // spacing to a wall plane, where no particle sits at rest. It backs up the wall particles where
    // their push fades: a sheet of samples pushes a particle at distance d as d W(d), which for the
    // cubic spline weakens again below about one spacing, so without it a particle pressed past that
    // point met less resistance the deeper it went. D (m^2/s^2): see wallRepulsionStrength.
    const float r0 = 0.5f * params_.spacing;
    const auto push = [&](float d) {
        d = std::max(d, kRepulsionFloor * r0);  // bounded below the floor: see kRepulsionFloor
        const float q2 = (r0 / d) * (r0 / d);
        return D * (q2 * q2 - q2) / d;
    };
    glm::vec3 a(0.0f);
    for (int axis = 0; axis < 3; ++axis) {
        const float lo = x[axis] - domain_.min[axis], hi = domain_.max[axis] - x[axis];
        if (lo < r0) a[axis] += push(lo);
        if (hi < r0) a[axis] -= push(hi);
    }
    return a;
}

template <class K>
void Solver::viscosityPass(const K& k) {
    const std::size_t n = state_.size();
    const float s2 = support_ * support_;
    const float* px = grid_.sortedX().data();
    const float* py = grid_.sortedY().data();
    const float* pz = grid_.sortedZ().data();
    svx_.resize(n);
    svy_.resize(n);
    svz_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        svx_[i] = state_.velocity[i].x;
        svy_[i] = state_.velocity[i].y;
        svz_[i] = state_.velocity[i].z;
    }
    const float* vx = svx_.data();
    const float* vy = svy_.data();
    const float* vz = svz_.data();
    const float* vol = volume_.data();
    const float mu = params_.mu;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const float xi = px[i], yi = py[i], zi = pz[i];
        const float ui = vx[i], vi = vy[i], wi = vz[i];
        float lx = 0.0f, ly = 0.0f, lz = 0.0f;
        for (int r = 0; r < fluidRanges_.count(i); ++r) {
            const Vec3Sum d = viscosityRange(k, px, py, pz, vx, vy, vz, vol, fluidRanges_.begin(i)[r], fluidRanges_.end(i)[r], xi, yi, zi, ui, vi, wi, s2);
            lx += d.x;
            ly += d.y;
            lz += d.z;
        }
        // a_i = mu / rho_i * lap v: m_i a_i = mu V_i V_j (v_j - v_i) L is antisymmetric in i, j.
        // The walls are free-slip: no viscous stress from wall particles.
        state_.acceleration[i] += (mu / state_.density[i]) * glm::vec3(lx, ly, lz);
    }
}

void Solver::integrate(float dt) {
    const std::size_t n = state_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        state_.velocity[i] += state_.acceleration[i] * dt;
        state_.position[i] += state_.velocity[i] * dt;
    }
}

void Solver::clampToDomain() {
    const std::size_t n = state_.size();
    const float e = params_.restitution;
    const glm::vec3 lo = domain_.min;
    const glm::vec3 hi = domain_.max;
    std::uint64_t clamps = 0;
#pragma omp parallel for schedule(static) reduction(+ : clamps)
    for (std::size_t i = 0; i < n; ++i) {
        glm::vec3& x = state_.position[i];
        glm::vec3& v = state_.velocity[i];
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
    }
    clamps_ += clamps;
}

}  // namespace sph
