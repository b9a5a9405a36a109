// The pressure solvers beside WCSPH (src/sim/stages/pressure_dfsph.cpp, pressure_pbf.cpp): the same
// invariants for every method, thread-count independence, DFSPH's warm start and iteration cap, the
// live switch, and the shared pieces (the CFL step, the Jacobi relaxation).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <omp.h>

#include "sim/frame_stats.hpp"
#include "sim/pressure/pressure_solver.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

/// What a run's frames showed: every value finite, every particle inside, the fastest particle and the
/// densest one (each over the frames it was asked to count).
struct FrameWatch {
    bool finite = true, inside = true;
    double maxSpeed = 0.0, maxDensity = 0.0;
    void look(const Solver& s, bool speed, bool density) {
        const ParticleState& st = s.state();
        for (std::size_t i = 0; i < st.size(); ++i) {
            const glm::vec3 x = st.position[i], v = st.velocity[i];
            finite = finite && std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
            inside = inside && s.domain().contains(x);
            if (speed) maxSpeed = std::max(maxSpeed, static_cast<double>(glm::length(v)));
            if (density) maxDensity = std::max(maxDensity, static_cast<double>(st.density[i]));
        }
    }
};

Solver runScene(const std::string& path, const std::vector<std::string>& overrides, int frames, int threads) {
    omp_set_num_threads(threads);
    Solver solver(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/" + path + ".toml", overrides).setup());
    for (int f = 0; f < frames && !solver.failed(); ++f) solver.advance(1.0 / 60.0);
    omp_set_num_threads(omp_get_num_procs());
    return solver;
}

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST(PressureSolvers, RunsAreBitIdenticalForOneAndTwoThreadsWithEachMethod) {
    for (const char* method : {"dfsph", "pbf"}) {
        const std::vector<std::string> o{"particles.spacing=0.04", std::string("method=") + method};
        const Solver a = runScene("splash", o, 20, 1), b = runScene("splash", o, 20, 2);
        ASSERT_FALSE(a.failed()) << a.failure();
        ASSERT_GT(a.stepCount(), 20u) << method;
        EXPECT_EQ(a.stepCount(), b.stepCount()) << method;
        EXPECT_EQ(a.solveTotals().iterations, b.solveTotals().iterations) << method;
        EXPECT_TRUE(sameBytes(a.state().position, b.state().position)) << method;
        EXPECT_TRUE(sameBytes(a.state().velocity, b.state().velocity)) << method;
        EXPECT_TRUE(sameBytes(a.state().density, b.state().density)) << method;
        EXPECT_TRUE(sameBytes(a.state().pressure, b.state().pressure)) << method;
    }
}

// Every hard case (assets/scenes/hard) with DFSPH and with PBF: finite, inside the domain, under the
// guard's speed bound, densities in the guard's band, and the guard never gave up.
TEST(PressureSolvers, EveryHardCaseKeepsItsInvariantsWithEachMethod) {
    for (const char* name : {"compressed", "corner_crash", "empty", "h_max", "h_min", "lecture_stiff", "outside", "single", "viscous"}) {
        for (const char* method : {"dfsph", "pbf"}) {
            const std::string label = std::string(name) + " with " + method;
            // the viscous case's step is the viscous limit (0.1 ms): a few frames say enough
            const int frames = std::string(name) == "viscous" ? 6 : 45;
            Solver s(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/hard/" + name + ".toml", {std::string("method=") + method}).setup());
            FrameWatch w;
            for (int f = 1; f <= frames && !s.failed(); ++f) {
                s.advance(1.0 / 60.0);
                // the compressed case starts at 1,000 rho0: DFSPH takes one frame to come apart, PBF
                // (whose steps are longer and relaxed where crowded) three
                w.look(s, true, f > 3);
            }
            const bool finite = w.finite, inside = w.inside;
            const double maxSpeed = w.maxSpeed, maxDensity = w.maxDensity;
            EXPECT_FALSE(s.failed()) << label << ": " << s.failure();
            EXPECT_TRUE(finite) << label;
            EXPECT_TRUE(inside) << label;
            EXPECT_LT(maxSpeed, s.speedBound()) << label;
            if (s.state().size() > 0) {
                EXPECT_LT(maxDensity, s.densityBound(0.0f)) << label;
            }
        }
    }
}

// PBF at the smallest support the scene files allow (1.2 spacings: six lattice neighbours) with the
// clamp walls, for each kernel family: the splash collapses, and once it has (after the first second)
// nothing in the tank moves faster than a fall through its height, sqrt(2 g H) = 3.7 m/s. Before the
// projection's shift was bounded by the support's gap (pressure_pbf.cpp), particles passed through
// neighbours the step's list did not hold: Mueller's set blew up in frame 5 (the soak found it), the
// spline and the Gaussian became a gas of overlapping pairs at 8-14 m/s.
TEST(PressureSolvers, PbfAtTheSmallestSupportWithClampWallsSettlesAsAFluid) {
    for (const char* kernel : {"kernel=muller", "kernel=cubic_spline", "kernel=gaussian"}) {
        const std::string k = kernel;
        // h for a support of 1.204 spacings (spacing 0.025 m): Mueller's support is h, the spline's 2h, the Gaussian's 3h
        const std::string h = k == "kernel=muller" ? "h=0.0301" : k == "kernel=cubic_spline" ? "h=0.01505" : "h=0.010033";
        Solver s(loadScene(test::scenePath("splash"), {kernel, h, "boundary=clamp"}).setup());
        ASSERT_EQ(s.params().method, PressureMethod::Pbf);
        const double fall = std::sqrt(2.0 * 9.81 * (s.domain().max.z - s.domain().min.z));
        FrameWatch w;
        for (int f = 1; f <= 120 && !s.failed(); ++f) {
            s.advance(1.0 / 60.0);
            w.look(s, f > 60, false);
        }
        const bool finite = w.finite, inside = w.inside;
        const double lateSpeed = w.maxSpeed;
        std::printf("PBF %s %s clamp: max speed after 1 s %.3g m/s (bound %.3g)\n", kernel, h.c_str(), lateSpeed, fall);
        EXPECT_FALSE(s.failed()) << kernel << ": " << s.failure();
        EXPECT_TRUE(finite) << kernel;
        EXPECT_TRUE(inside) << kernel;
        EXPECT_LT(lateSpeed, fall) << kernel;
    }
}

// The projection turns at most a fall's speed, sqrt(2 g H) + 1 m/s, of its correction into velocity in
// one step; the rest of the correction removes an error the step started with. From the packed start
// of hard/compressed (1,000 rho0 by volume) one step of 1 ms: at most g dt + that cap (XSPH only
// averages). Converted whole, 8 iterations of the shift's bound (a fall's speed each) gave ~8 times it.
TEST(PressureSolvers, PbfProjectionAddsAtMostAFallsSpeedInOneStep) {
    Solver s(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/hard/compressed.toml", {"method=pbf"}).setup());
    s.advance(1e-3);
    ASSERT_FALSE(s.failed()) << s.failure();
    ASSERT_EQ(s.stepCount(), 1u);
    const double H = s.domain().max.z - s.domain().min.z;
    const double cap = std::sqrt(2.0 * 9.81 * H) + 1.0 + 9.81 * 1e-3;
    double vmax = 0.0;
    for (const glm::vec3& v : s.state().velocity) vmax = std::max(vmax, static_cast<double>(glm::length(v)));
    std::printf("PBF compressed, one 1 ms step: max speed %.4g m/s (cap %.4g)\n", vmax, cap);
    EXPECT_GT(vmax, 0.5 * cap) << "the packed start is pushed apart";
    EXPECT_LE(vmax, cap * (1.0 + 1e-5));
}

// The warm start (half the previous step's pressure) saves DFSPH iterations on the dam break, and

// A step cut far below PBF's own (a viscosity of 1,000 Pa s in the slosh tank at spacing x0.8: the
// viscous limit 0.032 ms against PBF's 5.6 ms) must not turn the water's resting compression into
// speed. Each projection leaves a residual correction; converted into velocity over the short step,
// it became 5.8 m/s at the free surface of a tank at rest (the soak's seed 12 stopped the solver on
// it). The pre-existing part is now spread over PBF's own step (pbf.cpp, the settle share); a tank at
// rest then moves at its sloshing's speed, 0.26 m/s at the frame before the change.
TEST(PressureSolvers, PbfAtAStepFarBelowItsOwnKeepsTheTankAtRest) {
    Solver s(loadScene(test::scenePath("slosh"), {"spacing=0.016", "h=0.016"}).setup());
    ASSERT_EQ(s.params().method, PressureMethod::Pbf);
    s.prime();
    s.advance(1.0 / 60.0);
    SolverParams p = s.params();
    p.mu = 1000.0f;
    s.setParams(p);
    for (int f = 1; f <= 4; ++f) {
        s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed()) << s.failure();
        ASSERT_LT(s.report().dtMax, 1e-4) << "the viscous limit cuts the step";
        const double vmax = measure(s).maxSpeedMps;
        std::printf("PBF slosh, mu 1000 Pa s, frame %d after: max speed %.3g m/s, dt %.3g s\n", f, vmax, s.report().dtMax);
        EXPECT_LT(vmax, 1.0) << "frame " << f << " after the change";
    }
}
// both solves still meet their tolerances.
TEST(PressureSolvers, DfsphWarmStartLowersTheIterationCountOnTheDamBreak) {
    const Solver warm = runScene("dam_break", {"method=dfsph"}, 20, omp_get_num_procs());
    const Solver cold = runScene("dam_break", {"method=dfsph", "dfsph.warm_start=false"}, 20, omp_get_num_procs());
    ASSERT_FALSE(warm.failed());
    ASSERT_FALSE(cold.failed());
    const double itWarm = static_cast<double>(warm.solveTotals().iterations + warm.solveTotals().divergenceIterations) / warm.timedSteps();
    const double itCold = static_cast<double>(cold.solveTotals().iterations + cold.solveTotals().divergenceIterations) / cold.timedSteps();
    std::printf("DFSPH dam break: %.2f iterations per step with warm start, %.2f without\n", itWarm, itCold);
    EXPECT_LT(itWarm, 0.8 * itCold);
    EXPECT_EQ(warm.solveTotals().cappedSteps, 0);
}

// A tolerance the cap does not allow: every step stops at max_iterations, says so, and goes no further.
TEST(PressureSolvers, DfsphHonoursAndReportsItsIterationCap) {
    const Solver s = runScene("dam_break", {"method=dfsph", "dfsph.tolerance_pct=0.0001", "dfsph.max_iterations=3"}, 6, omp_get_num_procs());
    ASSERT_FALSE(s.failed()) << s.failure();
    const int steps = s.timedSteps();
    ASSERT_GT(steps, 0);
    EXPECT_EQ(s.solveTotals().iterations, 3L * steps) << "three density iterations in every step";
    EXPECT_EQ(s.solveTotals().cappedSteps, steps);
    // and with its default cap the same scene meets its tolerance in every step
    const Solver d = runScene("dam_break", {"method=dfsph"}, 6, omp_get_num_procs());
    EXPECT_EQ(d.solveTotals().cappedSteps, 0);
    EXPECT_LT(d.solveTotals().iterations, 100L * d.timedSteps());
}

// Switching the method between frames keeps the particles and goes on (the panel's live switch).
TEST(PressureSolvers, TheMethodSwitchesLiveWithoutAReset) {
    Scene scene = test::shippedScene("splash", {"particles.spacing=0.04"});
    Solver s(scene.setup());
    for (int f = 0; f < 10; ++f) s.advance(1.0 / 60.0);
    const std::size_t n = s.state().size();
    for (PressureMethod m : {PressureMethod::Dfsph, PressureMethod::Pbf, PressureMethod::Wcsph}) {
        SolverParams p = s.params();
        p.method = m;
        const double t = s.time();
        s.setParams(p);
        for (int f = 0; f < 10; ++f) s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed()) << methodName(m) << ": " << s.failure();
        EXPECT_EQ(s.state().size(), n);
        EXPECT_NEAR(s.time(), t + 10.0 / 60.0, 1e-9);
        const FrameStats st = measure(s);
        EXPECT_LT(*st.compressionAvgPct, 3.0) << methodName(m);
        for (const glm::vec3& x : s.state().position) ASSERT_TRUE(s.domain().contains(x));
    }
}

// The incompressible solvers' CFL step: v dt + a dt^2 = lambda d exactly at the bound.
TEST(PressureSolvers, TheDisplacementStepMovesTheFastestParticleLambdaSpacings) {
    const float lambda = 0.4f, d = 0.025f;
    for (const auto& [v, a] : std::vector<std::pair<float, float>>{{0.0f, 9.81f}, {3.0f, 0.0f}, {3.0f, 9.81f}, {40.0f, 1e4f}}) {
        const float dt = stages::displacementStep(lambda, d, v, a);
        EXPECT_NEAR(v * dt + a * dt * dt, lambda * d, 1e-5f * lambda * d) << "v " << v << " a " << a;
    }
    EXPECT_TRUE(std::isinf(stages::displacementStep(lambda, d, 0.0f, 0.0f)));
}

// The Jacobi spectral radius grows with the neighbourhood (README: 2.8 at 2 spacings, 7.5 at 3): the
// relaxation keeps the relaxed radius at kJacobiTarget, unrelaxed where it is small already.
TEST(PressureSolvers, TheRelaxationScalesTheStiffestModeToTheTarget) {
    const double r2 = stages::jacobiSpectralRadius(KernelKind::CubicSpline, 1.0f, 1.0f);
    const double r3 = stages::jacobiSpectralRadius(KernelKind::CubicSpline, 1.5f, 1.0f);
    EXPECT_GT(r2, 2.0);  // an unrelaxed Jacobi step would diverge already at 2 spacings
    EXPECT_GT(r3, 2.0 * r2);
    EXPECT_NEAR(stages::jacobiRelaxation(KernelKind::CubicSpline, 1.5f, 1.0f) * r3, stages::kJacobiTarget, 1e-4);
    // the six axis neighbours of a support of 1.2 spacings: the mode of period four spacings along the
    // diagonal, k = (pi/2, pi/2, pi/2), answers twice what the diagonal D predicts
    EXPECT_NEAR(stages::jacobiSpectralRadius(KernelKind::Muller, 1.2f, 1.0f), 2.0, 1e-6);
}
