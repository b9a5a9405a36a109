#include "sim/validation/checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

#include "sim/frame_stats.hpp"

namespace sph::validation {

namespace {

/// 1-D cubic spline weight (unnormalised; only ratios are used).
double spline1d(double d, double h) {
    const double q = std::abs(d) / h;
    if (q < 1.0) return 2.0 / 3.0 - q * q + 0.5 * q * q * q;
    if (q < 2.0) return (2.0 - q) * (2.0 - q) * (2.0 - q) / 6.0;
    return 0.0;
}

}  // namespace

std::vector<std::string> narrowTank(const std::vector<std::string>& more) {
    std::vector<std::string> o = {"domain.max=[0.1, 0.1, 0.3]", "fluid.0.max=[0.1, 0.1, 0.2]"};
    o.insert(o.end(), more.begin(), more.end());
    return o;
}

void tankLayers(const Solver& s, int perLayer, std::vector<double>& z, std::vector<double>& p) {
    const ParticleState& ps = s.state();
    std::vector<std::size_t> byZ(ps.size());
    for (std::size_t i = 0; i < byZ.size(); ++i) byZ[i] = i;
    std::sort(byZ.begin(), byZ.end(), [&](std::size_t a, std::size_t b) {
        return ps.position[a].z < ps.position[b].z || (ps.position[a].z == ps.position[b].z && ps.id[a] < ps.id[b]);
    });
    const std::size_t layers = ps.size() / static_cast<std::size_t>(perLayer);
    z.assign(layers, 0.0);
    p.assign(layers, 0.0);
    const double h = s.params().h;
    for (std::size_t k = 0; k < layers; ++k) {
        double zk = 0.0;
        for (int m = 0; m < perLayer; ++m) zk += ps.position[byZ[k * static_cast<std::size_t>(perLayer) + static_cast<std::size_t>(m)]].z;
        zk /= perLayer;
        double num = 0.0, den = 0.0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            const double w = spline1d(zk - ps.position[i].z, h);
            num += w * ps.pressure[i];
            den += w;
        }
        z[k] = zk;
        p[k] = num / den;
    }
}

SettledTank settleTank(const Scene& scene, int frames, int averaged, int perLayer) {
    Solver s(scene.setup());
    SettledTank out;
    std::vector<double> z, p;
    for (int f = 1; f <= frames; ++f) {
        s.advance(1.0 / 60.0);
        const FrameStats st = measure(s);
        if (f <= 30) out.keEarly = std::max(out.keEarly, st.kineticEnergyJ);
        if (f <= frames - averaged) continue;
        out.keLate = std::max(out.keLate, st.kineticEnergyJ);
        out.compressionAvgPct = st.compressionAvgPct.value_or(0.0);
        out.compressionMaxPct = st.compressionMaxPct.value_or(0.0);
        tankLayers(s, perLayer, z, p);
        out.layerZ.resize(z.size(), 0.0);
        out.layerP.resize(p.size(), 0.0);
        for (std::size_t k = 0; k < z.size(); ++k) {
            out.layerZ[k] += z[k] / averaged;
            out.layerP[k] += p[k] / averaged;
        }
    }
    for (const glm::vec3& x : s.state().position) out.inside = out.inside && scene.domain.contains(x);
    out.clamps = s.clampCount();
    return out;
}

std::string floatingTank(const std::string& method, const std::string& extra, float spacing) {
    char numbers[160];
    std::snprintf(numbers, sizeof numbers, "[particles]\nspacing = %g\n", static_cast<double>(spacing));
    char solver[160];
    std::snprintf(solver, sizeof solver, "h = %g\n", static_cast<double>(spacing));
    return std::string(R"(
name = "tank"
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.6, 0.6]
)") + numbers + R"(
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.6, 0.3]
[solver]
method = ")" + method + "\"\n" + solver + R"(mu = 0.5
[pbf]
iterations = 8
max_dt = 0.008333   # two steps a frame at least: one 1/60 s step lets a 15-layer column bounce
[boundary]
method = "particles"
)" + extra;
}

double waterLevelAtCorners(const Solver& s, int cornerColumns) {
    const float sp = s.params().spacing;
    const Box d = s.domain();
    const int nx = std::max(1, static_cast<int>(std::lround((d.max.x - d.min.x) / sp)));
    const int ny = std::max(1, static_cast<int>(std::lround((d.max.y - d.min.y) / sp)));
    std::vector<float> top(static_cast<std::size_t>(nx * ny), -1e30f);
    for (const glm::vec3& x : s.state().position) {
        const int i = std::clamp(static_cast<int>((x.x - d.min.x) / sp), 0, nx - 1), j = std::clamp(static_cast<int>((x.y - d.min.y) / sp), 0, ny - 1);
        const bool corner = (i < cornerColumns || i >= nx - cornerColumns) && (j < cornerColumns || j >= ny - cornerColumns);
        float& t = top[static_cast<std::size_t>(i + nx * j)];
        if (corner) t = std::max(t, x.z);
    }
    double m = 0.0;
    int n = 0;
    for (float t : top)
        if (t > -1e29f) {
            m += t;
            ++n;
        }
    return m / std::max(1, n) + 0.5 * sp;
}

double submergedFraction(const Solid& b, double level) {
    const float r = b.shape.kind == ShapeKind::Box ? 0.0f : b.shape.boundingRadius();
    const glm::vec3 h = b.shape.kind == ShapeKind::Box ? b.shape.halfExtents : glm::vec3(r);
    constexpr int kN = 24;
    int under = 0, all = 0;
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) {
                const glm::vec3 local = h * (2.0f * (glm::vec3(i, j, k) + 0.5f) / static_cast<float>(kN) - 1.0f);
                if (b.shape.kind != ShapeKind::Box && b.shape.distance(local) >= 0.0f) continue;
                ++all;
                under += b.toWorld(local).z < level ? 1 : 0;
            }
    return static_cast<double>(under) / std::max(1, all);
}

Floating floatFirstBody(const Scene& scene, double seconds, double halfHeight) {
    Solver s(scene.setup());
    Floating out;
    const int frames = static_cast<int>(std::lround(seconds * 60.0));
    int n = 0;
    for (int f = 0; f < frames; ++f) {
        s.advance(1.0 / 60.0);
        if (f < frames - 60) continue;
        const Solid& b = s.solids().at(0);
        out.fraction += submergedFraction(b, waterLevelAtCorners(s));
        out.bottom += b.position.z - halfHeight;
        out.tilt = std::max(out.tilt, static_cast<double>(glm::degrees(glm::angle(b.orientation))));
        ++n;
    }
    out.fraction /= std::max(1, n);
    out.bottom /= std::max(1, n);
    out.failed = s.failed();
    out.failure = s.failure();
    return out;
}

double firstSloshModeHz(double lengthM, double depthM, double g) {
    const double k = std::numbers::pi / lengthM;
    return std::sqrt(g * k * std::tanh(k * depthM)) / (2.0 * std::numbers::pi);
}

Slosh sloshRise(double hz, double seconds) {
    char motion[160];
    std::snprintf(motion, sizeof motion, "[motion]\namplitude = 0.004\nfrequency = %g\naxis = [1.0, 0.0, 0.0]\n", hz);
    const Scene sc = parseScene(std::string(R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.06, 0.4]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.06, 0.15]
[solver]
method = "pbf"
h = 0.01
mu = 0.1
[pbf]
iterations = 8
max_dt = 0.008333
[boundary]
method = "particles"
)") + motion,
                                "slosh.toml");
    Solver s(sc.setup());
    Slosh out;
    const float end = 0.03f, L = static_cast<float>(kSloshTankLengthM);
    for (int f = 0; f < static_cast<int>(seconds * 60); ++f) {
        s.advance(1.0 / 60.0);
        for (const glm::vec3& x : s.state().position)
            if (x.x < end || x.x > L - end) out.peakRiseM = std::max(out.peakRiseM, static_cast<double>(x.z) + 0.005 - kSloshTankDepthM);
    }
    out.failed = s.failed();
    out.failure = s.failure();
    return out;
}

ThinWall thinWallAtFiveMetresPerSecond(const std::string& method) {
    const Scene sc = parseScene(R"(
effects = ["pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.2, 0.2]
[particles]
spacing = 0.02
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.2]
velocity = [5.0, 0.0, 0.0]
[solver]
method = ")" + method + R"("
h = 0.02
B = 50000
mu = 0.1
[boundary]
method = "particles"
[[obstacle]]
shape = "box"
center = [0.4, 0.1, 0.1]
size = [0.006, 0.2, 0.2]
)",
                                "thin.toml");
    Solver s(sc.setup());
    ThinWall out;
    for (int f = 0; f < 30; ++f) {
        s.advance(1.0 / 60.0);
        for (const glm::vec3& x : s.state().position) {
            out.inside += s.solids()[0].distance(x) < 0.0f ? 1 : 0;
            out.through += x.x > 0.4f ? 1 : 0;
        }
    }
    out.contacts = s.solidContacts();
    out.failed = s.failed();
    out.failure = s.failure();
    return out;
}

}  // namespace sph::validation
