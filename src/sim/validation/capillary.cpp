#include "sim/validation/capillary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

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
    const float a = 0.08f;
    std::vector<glm::vec3> drop;
    for (const glm::vec3& x : su.positions) {
        const glm::vec3 d = x - centre;
        if (glm::length(d) < R) drop.push_back(centre + glm::vec3(d.x * (1.0f + a), d.y / std::sqrt(1.0f + a), d.z / std::sqrt(1.0f + a)));
    }
    su.positions = drop;
    su.velocities.assign(drop.size(), glm::vec3(0.0f));
    Solver s(su);
    s.prime();
    RayleighRun o;
    const double rho = s.params().rho0;
    o.theoryOmega = std::sqrt(8.0 * c.sigma / (rho * R * R * R));
    o.lambRate = 5.0 * c.mu / rho / (R * R);
    o.particles = drop.size();
    std::vector<double> t, y;
    const double fps = 240.0;
    for (int k = 0; k < static_cast<int>(c.seconds * fps); ++k) {
        s.advance(1.0 / fps);
        if (s.failed()) {
            o.failure = s.failure();
            return o;
        }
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
