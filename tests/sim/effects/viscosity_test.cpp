// The viscosity's two methods: the explicit one (Morris 1997, the lecture's) and the implicit solve
// (viscosity.method = "implicit"): a shear wave decays at the analytic rate nu k^2 with both, and honey
// runs with the steps its CFL limit sets, not the viscous limit h^2 / (8 nu), and stays whole.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

using namespace sph;

namespace {

// A 0.3 x 0.1 x 0.2 m block at zero gravity (6,000 particles at 1 cm), mu = 10 Pa s (nu = 0.01 m^2/s).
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

/// u_x = U cos(k (z - z0)) over the block's height L (stress-free at its free top and bottom).
double shearAmplitude(const Solver& s, double k, double z0) {
    double a = 0.0;
    for (std::size_t i = 0; i < s.state().size(); ++i) a += s.state().velocity[i].x * std::cos(k * (s.state().position[i].z - z0));
    return 2.0 * a / static_cast<double>(s.state().size());
}

}  // namespace

// The shear wave u_x = U cos(2 pi z / L), L = 0.2 m, decays as exp(-nu k^2 t): 9.87 /s. Over 0.1 s
// (a decay to 37 %) the measured rate is within 5 % of it with both methods (measured +3.6 % explicit,
// +3.2 % implicit: the free surfaces' missing neighbours and the lattice). The implicit steps are
// backward Euler: at nu k^2 dt = 0.015 (the acoustic CFL step) its time error is under 1 %.
TEST(Viscosity, AShearWaveDecaysAtTheAnalyticRateWithBothMethods) {
    const double L = 0.2, k = 2.0 * std::numbers::pi / L, z0 = 0.4, nu = 0.01;
    for (const std::string method : {"explicit", "implicit"}) {
        SolverSetup su = parseScene(kShearBlock, "shear wave", {"viscosity.method=\"" + method + "\""}).setup();
        for (std::size_t i = 0; i < su.positions.size(); ++i)
            su.velocities[i] = glm::vec3(0.05f * static_cast<float>(std::cos(k * (su.positions[i].z - z0))), 0.0f, 0.0f);
        Solver s(su);
        s.prime();
        const double a0 = shearAmplitude(s, k, z0);
        for (int frame = 0; frame < 12; ++frame) {
            s.advance(1.0 / 120.0);
            ASSERT_FALSE(s.failed()) << method << ": " << s.failure();
        }
        const double rate = -std::log(shearAmplitude(s, k, z0) / a0) / s.time();
        std::printf("%s: decay rate %.3f /s, analytic %.3f /s (%+.1f %%)\n", method.c_str(), rate, nu * k * k, 100.0 * (rate / (nu * k * k) - 1.0));
        EXPECT_NEAR(rate / (nu * k * k), 1.0, 0.05) << method;
    }
}

// Honey (mu = 100 Pa s at a 2 cm spacing: the explicit limit h^2 / (8 nu) is
// 0.72 ms) poured as a column onto the floor with PBF: implicit, the steps are PBF's CFL steps (dt_limit
// is never "viscous"), a tenth of the explicit method's count or fewer, and the honey stays whole and in
// the tank for 1.5 s, its iterations and residual reported.
TEST(Viscosity, HoneyTakesTheCflStepImplicitlyAndStaysStable) {
    const char* honey = R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.5]
[particles]
spacing = 0.02
[[fluid]]
min = [0.14, 0.14, 0.1]
max = [0.26, 0.26, 0.46]
[solver]
method = "pbf"
h = 0.024
mu = 100.0
kernel = "cubic_spline"
[boundary]
method = "particles"
)";
    int steps[2] = {};
    double seconds[2] = {};
    for (int implicit = 0; implicit < 2; ++implicit) {
        Solver s(parseScene(honey, "honey", {implicit ? "viscosity.method=\"implicit\"" : "viscosity.method=\"explicit\""}).setup());
        s.prime();
        const auto t0 = std::chrono::steady_clock::now();
        int maxIterations = 0;
        for (int frame = 0; frame < (implicit ? 90 : 15); ++frame) {
            s.advance(1.0 / 60.0);
            ASSERT_FALSE(s.failed()) << s.failure();
            steps[implicit] += s.report().steps;
            if (implicit) {
                EXPECT_NE(s.report().limit, "viscous") << "frame " << frame;
                maxIterations = std::max(maxIterations, s.forceEffect(Effect::Viscosity)->lastSolve().iterations);
            }
        }
        seconds[implicit] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / s.time();
        if (implicit) {
            for (const glm::vec3& x : s.state().position) {
                ASSERT_TRUE(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z));
                EXPECT_TRUE(x.x >= 0.0f && x.x <= 0.4f && x.y >= 0.0f && x.y <= 0.4f && x.z >= 0.0f && x.z <= 0.5f);
            }
            EXPECT_GT(maxIterations, 0) << "the solve ran";
            EXPECT_LE(s.forceEffect(Effect::Viscosity)->lastSolve().residual, 1e-4f);
        }
        std::printf("honey, %s: %.1f steps a frame, %.2f s of computing per simulated second\n", implicit ? "implicit" : "explicit",
                    steps[implicit] / (implicit ? 90.0 : 15.0), seconds[implicit]);
    }
    EXPECT_LT(steps[1] / 90.0, 0.1 * steps[0] / 15.0) << "implicit steps per frame against explicit";
}

// Walls with friction (viscosity.wall_friction, Akinci et al. 2012's boundary viscosity): a 6 cm layer
// sliding at 0.5 m/s along the floor keeps its speed next to the free-slip floor (0.50 m/s after 0.2 s
// in the bottom spacing) and is braked there with friction 1 (0.34-0.36 m/s measured), with every pressure
// solver and both viscosity methods.
TEST(Viscosity, WallFrictionBrakesTheFlowAlongAPlate) {
    const char* layer = R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.2, 0.3]
[particles]
spacing = 0.02
[[fluid]]
min = [0.1, 0.0, 0.0]
max = [0.5, 0.2, 0.06]
velocity = [0.5, 0.0, 0.0]
[solver]
B = 20000.0
h = 0.024
mu = 1.0
kernel = "cubic_spline"
[boundary]
method = "particles"
)";
    for (const std::string solver : {"wcsph", "dfsph", "pbf"})
        for (const std::string method : {"explicit", "implicit"})
            for (const float friction : {0.0f, 1.0f}) {
                Solver s(parseScene(layer, "plate", {"solver.method=\"" + solver + "\"", "viscosity.method=\"" + method + "\"",
                                                     "viscosity.wall_friction=" + std::to_string(friction)})
                             .setup());
                s.prime();
                for (int frame = 0; frame < 12; ++frame) s.advance(1.0 / 60.0);
                ASSERT_FALSE(s.failed()) << s.failure();
                double u = 0.0;
                int n = 0;
                for (std::size_t i = 0; i < s.state().size(); ++i)
                    if (s.state().position[i].z < 0.02f) {
                        u += s.state().velocity[i].x;
                        ++n;
                    }
                u /= std::max(n, 1);
                std::printf("%s, %s, friction %g: %.3f m/s next to the floor\n", solver.c_str(), method.c_str(), static_cast<double>(friction), u);
                if (friction > 0.0f) EXPECT_LT(u, 0.42) << solver << " " << method;
                else EXPECT_GT(u, 0.47) << solver << " " << method;
            }
}
