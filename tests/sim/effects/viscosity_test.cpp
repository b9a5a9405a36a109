// The viscosity's two methods: the explicit one (Morris 1997, the lecture's) and the implicit solve
// (viscosity.method = "implicit"): a shear wave decays at the analytic rate nu k^2 with both, and honey
// runs with the steps its CFL limit sets, not the viscous limit h^2 / (8 nu), and stays whole.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "sim/validation/capillary.hpp"

using namespace sph;

// The shear wave u_x = U cos(2 pi z / L), L = 0.2 m, decays as exp(-nu k^2 t): 9.87 /s. Over 0.1 s
// (a decay to 37 %) the measured rate is within 5 % of it with both methods (measured +3.6 % explicit,
// +3.2 % implicit: the free surfaces' missing neighbours and the lattice). The implicit steps are
// backward Euler: at nu k^2 dt = 0.015 (the acoustic CFL step) its time error is under 1 %.
TEST(Viscosity, AShearWaveDecaysAtTheAnalyticRateWithBothMethods) {
    const double L = 0.2, k = 2.0 * std::numbers::pi / L, nu = 0.01;
    for (const std::string method : {"explicit", "implicit"}) {
        const ShearWaveRun w = shearWave(method, 10.0f, 0.1);
        ASSERT_EQ(w.failure, "") << method;
        EXPECT_NEAR(w.analytic, nu * k * k, 1e-6 * nu * k * k) << "mu and rho0 are floats";
        const double rate = w.rate;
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

// The friction's reaction moves bodies: a neutrally buoyant plate (16 x 2 x 10 cm, faces along the
// flow) inside a block of fluid moving at 0.5 m/s (zero g, mu = 1 Pa s). Without friction only the
// pressure on its 2 cm edges drags it (0.07-0.11 m/s after 0.25 s); with wall_friction = 1 it is carried
// at 0.31-0.33 m/s with every solver, and the momentum the friction takes from the fluid is found in the
// plate: the plate's extra momentum over the fluid's extra loss is 1.1-1.3 (above 1: the collision
// margin's own losses fall as the relative speed does; without the reaction it would be 0).
TEST(Viscosity, WallFrictionCarriesABodyWithTheFlowAndConservesMomentum) {
    const auto run = [](const char* method, float friction) {
        // the shear wave's block, wider, all of it moving; a plate of the fluid's density at its centre
        char b[256];
        std::snprintf(b, sizeof b, "[viscosity]\nwall_friction = %g\n[[body]]\nshape = \"box\"\nsize = [0.16, 0.02, 0.1]\n"
                      "center = [0.0, 0.0, 0.5]\ndensity = 1000.0\n", static_cast<double>(friction));
        const std::vector<std::string> sets{std::string("method=") + method, "mu=1", "boundary=particles", "fluid.0.min=[-0.15, -0.1, 0.4]",
                                            "fluid.0.max=[0.15, 0.1, 0.6]", "fluid.0.velocity=[0.5, 0.0, 0.0]"};
        Solver s(parseScene(shearBlockScene() + b, "plate in a stream", sets).setup());
        s.prime();
        const auto fluidMomentum = [&] {
            double p = 0.0;
            for (const glm::vec3& v : s.state().velocity) p += v.x;
            return p * s.particleMass();
        };
        const double p0 = fluidMomentum();
        for (int frame = 0; frame < 30; ++frame) s.advance(1.0 / 120.0);
        EXPECT_FALSE(s.failed()) << s.failure();
        const Solid& plate = s.solids()[0];
        return std::tuple{plate.velocity.x, p0 - fluidMomentum(), plate.mass * plate.velocity.x};
    };
    for (const char* method : {"wcsph", "dfsph", "pbf"}) {
        const auto [slip, slipLoss, slipGain] = run(method, 0.0f);
        const auto [carried, loss, gain] = run(method, 1.0f);
        const double ratio = (gain - slipGain) / (loss - slipLoss);
        std::printf("%s: plate at %.3f m/s without friction, %.3f with; its extra momentum / the fluid's extra loss %.2f\n", method, slip, carried,
                    ratio);
        EXPECT_GT(carried, 3.0 * slip) << method;
        EXPECT_GT(ratio, 0.7) << method;
        EXPECT_LT(ratio, 1.5) << method;
    }
}
