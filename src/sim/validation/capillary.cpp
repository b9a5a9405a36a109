#include "sim/validation/capillary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "sim/effects/akinci_splines.hpp"
#include "sim/effects/effect.hpp"
#include "sim/neighbors/spatial_hash.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "sim/stages/context.hpp"

namespace sph {

namespace {

// The shear wave's block: 0.3 x 0.1 x 0.2 m at zero gravity, mu set per run.
constexpr const char* kShearBlock = R"(
effects = ["pressure", "viscosity"]
[domain]
min = [-0.5, -0.5, 0.0]
max = [0.5, 0.5, 1.0]
[particles]
spacing = 0.01
[[fluid]]
min = [-0.15, -0.05, 0.4]
max = [0.15, 0.05, 0.6]
[solver]
method = "wcsph"
B = 2000.0
h = 0.012
mu = 10.0
kernel = "cubic_spline"
gravity = [0.0, 0.0, 0.0]
[boundary]
method = "clamp"
)";

/// The deformation's zero crossings give omega, its peaks between them the decay rate.
void fitOscillation(const std::vector<double>& t, const std::vector<double>& y, RayleighRun& o) {
    double mean = 0.0;
    for (double v : y) mean += v;
    mean /= static_cast<double>(y.size());
    std::vector<double> zc, peaks, peakTimes;
    double peak = 0.0, peakTime = 0.0;
    for (std::size_t k = 1; k < y.size(); ++k) {
        const double u = y[k - 1] - mean, v = y[k] - mean;
        if (std::abs(v) > std::abs(peak)) {
            peak = v;
            peakTime = t[k];
        }
        if (u * v < 0.0) {
            zc.push_back(t[k - 1] + (t[k] - t[k - 1]) * u / (u - v));
            if (peak != 0.0) {
                peaks.push_back(std::abs(peak));
                peakTimes.push_back(peakTime);
            }
            peak = 0.0;
        }
    }
    o.crossings = static_cast<int>(zc.size());
    if (zc.size() >= 3) o.omega = std::numbers::pi * static_cast<double>(zc.size() - 1) / (zc.back() - zc.front());
    if (peaks.size() >= 3) o.decayRate = std::log(peaks.front() / peaks.back()) / (peakTimes.back() - peakTimes.front());
}

/// Runs `s` to `seconds`, sampling the deformation (<x^2> - <y^2 + z^2>/2) / (<x^2> + <y^2 + z^2>/2)
/// about the centre of mass at 240 Hz from `from`, and fits its oscillation into `o` (or its failure).
void runDeformation(Solver& s, double from, double seconds, RayleighRun& o) {
    std::vector<double> t, y;
    const double fps = 240.0;
    for (int k = 0; k < static_cast<int>(seconds * fps); ++k) {
        s.advance(1.0 / fps);
        if (s.failed()) {
            o.failure = s.failure();
            return;
        }
        if (s.time() < from) continue;
        glm::dvec3 cm(0.0);
        for (const glm::vec3& x : s.state().position) cm += glm::dvec3(x);
        cm /= static_cast<double>(s.state().size());
        double xx = 0.0, yy = 0.0;
        for (const glm::vec3& x : s.state().position) {
            const glm::dvec3 d = glm::dvec3(x) - cm;
            xx += d.x * d.x;
            yy += 0.5 * (d.y * d.y + d.z * d.z);
        }
        t.push_back(s.time());
        y.push_back((xx - yy) / (xx + yy));
    }
    o.steps = static_cast<long long>(s.stepCount());
    fitOscillation(t, y, o);
}

/// The lattice points of `su` within R of `centre`, at rest.
void keepSphere(SolverSetup& su, glm::vec3 centre, float R) {
    std::vector<glm::vec3> drop;
    for (const glm::vec3& x : su.positions)
        if (glm::length(x - centre) < R) drop.push_back(x);
    su.positions = drop;
    su.velocities.assign(drop.size(), glm::vec3(0.0f));
}

struct Virials {
    double pressure = 0.0, cohesion = 0.0;  ///< Pa
};

/// The mean over `inside` of two pair forces' virials 1/(6 V_i) sum_j x_ij . F_ij (F_ij: j's force on
/// i): the pressure force's, in the solvers' symmetric form F_ij = -m_i m_j (p_i/rho_i^2 + p_j/rho_j^2)
/// grad W_ij, so x_ij . F_ij = -m_i m_j (p_i/rho_i^2 + p_j/rho_j^2) r W'(r); and Akinci's cohesion,
/// F_ij = -gamma m_i m_j K_ij C(r) x_ij / r (surface_tension.cpp), so x_ij . F_ij = -gamma m_i m_j K_ij C(r) r.
template <class K>
Virials interiorVirials(const ParticleState& st, const Box& domain, const std::vector<std::size_t>& inside, const K& kernel,
                        float support, double gamma, double rho0) {
    const effects::AkinciSplines spline(support);
    SpatialHash grid(domain.min, domain.max, support);
    grid.build(st.position);
    const std::vector<std::uint32_t>& order = grid.order();
    std::vector<glm::vec3> sorted(st.size());
    for (std::size_t k = 0; k < sorted.size(); ++k) sorted[k] = st.position[order[k]];
    const auto q = [&st](std::size_t i) { return static_cast<double>(st.pressure[i]) / (static_cast<double>(st.density[i]) * st.density[i]); };
    Virials sum;
    for (std::size_t i : inside) {
        Virials v;
        grid.forEachNeighbor(sorted, st.position[i], support, [&](std::uint32_t k, float r2) {
            const std::size_t j = order[k];
            if (j == i) return;
            const float r = std::sqrt(r2);
            const double mm = static_cast<double>(st.mass[i]) * st.mass[j];
            const double kij = 2.0 * rho0 / (static_cast<double>(st.density[i]) + st.density[j]);
            v.pressure -= mm * (q(i) + q(j)) * r * kernel.gradient(r);
            v.cohesion -= gamma * mm * kij * spline.cohesion(r) * r;
        });
        const double perVolume = st.density[i] / (6.0 * st.mass[i]);
        sum.pressure += v.pressure * perVolume;
        sum.cohesion += v.cohesion * perVolume;
    }
    const double n = std::max<double>(1.0, static_cast<double>(inside.size()));
    return {sum.pressure / n, sum.cohesion / n};
}

}  // namespace

std::string shearBlockScene() { return kShearBlock; }

std::string zeroGravityBlockScene(const std::string& method, float spacing, glm::vec3 half, float sigma, float mu) {
    char b[1024];
    std::snprintf(b, sizeof b, R"(
effects = ["pressure", "viscosity", "surface_tension"]
[domain]
min = [-0.5, -0.5, 0.0]
max = [0.5, 0.5, 1.0]
[particles]
spacing = %g
[[fluid]]
min = [%g, %g, %g]
max = [%g, %g, %g]
[solver]
method = "%s"
h = %g
B = 5000.0
mu = %g
kernel = "cubic_spline"
gravity = [0.0, 0.0, 0.0]
[surface_tension]
sigma = %g
[boundary]
method = "clamp"
)",
                  static_cast<double>(spacing), static_cast<double>(-half.x), static_cast<double>(-half.y), 0.5 - half.z,
                  static_cast<double>(half.x), static_cast<double>(half.y), 0.5 + half.z, method.c_str(), 1.2 * spacing,
                  static_cast<double>(mu), static_cast<double>(sigma));
    return b;
}

RayleighRun rayleighDrop(const RayleighCase& c) {
    const float R = c.radius;
    Scene scene = parseScene(zeroGravityBlockScene(c.method, c.spacing, glm::vec3(R + c.spacing), c.sigma, c.mu), "rayleigh drop");
    SolverSetup su = scene.setup();
    const glm::vec3 centre(0.0f, 0.0f, 0.5f);
    keepSphere(su, centre, R);
    const float a = 0.08f;  // stretched along x, its volume kept
    for (glm::vec3& x : su.positions) {
        const glm::vec3 d = x - centre;
        x = centre + glm::vec3(d.x * (1.0f + a), d.y / std::sqrt(1.0f + a), d.z / std::sqrt(1.0f + a));
    }
    Solver s(su);
    s.prime();
    RayleighRun o;
    const double rho = s.params().rho0;
    o.theoryOmega = std::sqrt(8.0 * c.sigma / (rho * R * R * R));
    o.lambRate = 5.0 * c.mu / rho / (R * R);
    o.particles = su.positions.size();
    runDeformation(s, 0.0, c.seconds, o);
    return o;
}

RayleighRun sceneWobble(const Scene& scene, double from, double seconds) {
    Solver s(scene.setup());
    s.prime();
    RayleighRun o;
    o.particles = s.state().size();
    // Rayleigh's omega for the scene's sigma and the radius of a ball of all its fluid at rho0
    const double rho = s.params().rho0;
    double mass = 0.0;
    for (float m : s.state().mass) mass += m;
    const double R = std::cbrt(3.0 * mass / (4.0 * std::numbers::pi * rho));
    o.theoryOmega = std::sqrt(8.0 * effectParamValue(s.params(), Effect::SurfaceTension, "sigma") / (rho * R * R * R));
    o.lambRate = 5.0 * s.params().mu / rho / (R * R);
    runDeformation(s, from, seconds, o);
    return o;
}

YoungLaplaceRun youngLaplaceDrop(const YoungLaplaceCase& c) {
    const float R = c.radius;
    const std::string text = zeroGravityBlockScene("dfsph", c.spacing, glm::vec3(R + c.spacing), c.sigma, c.mu) + "[dfsph]\ntolerance_pct = 0.01\n";
    SolverSetup su = parseScene(text, "young-laplace drop").setup();
    keepSphere(su, glm::vec3(0.0f, 0.0f, 0.5f), R);
    Solver s(su);
    s.prime();
    YoungLaplaceRun o;
    o.particles = s.state().size();
    o.laplace = 2.0 * c.sigma / R;
    const double rho0 = s.params().rho0;
    const float support = s.support();
    const double gamma = effects::akinciGamma(c.sigma, s.params().rho0, support);
    const double inner = R - 1.5 * support;
    const int fps = 60, every = 6;
    const int frames = static_cast<int>(std::lround(c.seconds * fps));
    double counted = 0.0;
    for (int k = 1; k <= frames; ++k) {
        s.advance(1.0 / fps);
        if (s.failed()) {
            o.failure = s.failure();
            return o;
        }
        if (k < c.averageFrom * fps || k % every != 0) continue;
        const ParticleState& st = s.state();
        glm::dvec3 cm(0.0);
        for (const glm::vec3& x : st.position) cm += glm::dvec3(x);
        cm /= static_cast<double>(st.size());
        std::vector<std::size_t> inside;
        double p = 0.0;
        for (std::size_t i = 0; i < st.size(); ++i)
            if (glm::length(glm::dvec3(st.position[i]) - cm) < inner) {
                inside.push_back(i);
                p += st.pressure[i];
            }
        if (inside.empty()) continue;
        o.solverPressure += p / static_cast<double>(inside.size());
        Virials v;
        stages::withKernel(s.params().kernel, s.params().h, [&](const auto& kernel) { v = interiorVirials(st, s.domain(), inside, kernel, support, gamma, rho0); });
        o.pressureStress += v.pressure;
        o.cohesionStress += v.cohesion;
        counted += static_cast<double>(inside.size());
        ++o.samples;
    }
    if (o.samples > 0) {
        o.solverPressure /= o.samples;
        o.pressureStress /= o.samples;
        o.cohesionStress /= o.samples;
        o.interior = static_cast<std::size_t>(counted / o.samples);
    }
    o.jump = o.pressureStress + o.cohesionStress;
    return o;
}

ShearWaveRun shearWave(const std::string& method, float mu, double seconds) {
    const double L = 0.2, k = 2.0 * std::numbers::pi / L, z0 = 0.4;
    char m[64];
    std::snprintf(m, sizeof m, "mu=%g", static_cast<double>(mu));
    SolverSetup su = parseScene(kShearBlock, "shear wave", {"viscosity.method=\"" + method + "\"", m}).setup();
    for (std::size_t i = 0; i < su.positions.size(); ++i)
        su.velocities[i] = glm::vec3(0.05f * static_cast<float>(std::cos(k * (su.positions[i].z - z0))), 0.0f, 0.0f);
    Solver s(su);
    s.prime();
    const auto amplitude = [&] {
        double a = 0.0;
        for (std::size_t i = 0; i < s.state().size(); ++i) a += s.state().velocity[i].x * std::cos(k * (s.state().position[i].z - z0));
        return 2.0 * a / static_cast<double>(s.state().size());
    };
    ShearWaveRun o;
    o.analytic = mu / s.params().rho0 * k * k;
    o.particles = s.state().size();
    const double a0 = amplitude();
    const int frames = std::max(1, static_cast<int>(std::lround(seconds * 120.0)));
    for (int f = 0; f < frames; ++f) {
        s.advance(1.0 / 120.0);
        if (s.failed()) {
            o.failure = s.failure();
            return o;
        }
    }
    o.seconds = s.time();
    o.steps = static_cast<long long>(s.stepCount());
    o.rate = -std::log(amplitude() / a0) / s.time();
    return o;
}

}  // namespace sph
