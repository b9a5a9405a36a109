// The hard-case suite (assets/scenes/hard/): violent scenes and extreme settings, run headless. Each
// asserts what "stable" means here: every value finite, every particle inside the domain, speeds under
// a physical bound, densities in a band, and how often the blow-up guard had to step in.
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

Scene hardScene(const std::string& name, const std::vector<std::string>& overrides = {}) {
    return loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/hard/" + name + ".toml", overrides);
}

struct Outcome {
    int frames = 0;
    double maxSpeed = 0.0, maxDensityRatio = 0.0;
    bool finite = true, inside = true;
};

/// Runs `frames` frames of 1/60 s (stopping early if the guard gives up) and checks every frame.
Outcome run(Solver& s, int frames) {
    Outcome o;
    for (int f = 1; f <= frames && !s.failed(); ++f) {
        s.advance(1.0 / 60.0);
        o.frames = f;
        const ParticleState& st = s.state();
        for (std::size_t i = 0; i < st.size(); ++i) {
            const glm::vec3 x = st.position[i], v = st.velocity[i];
            if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z)) o.finite = false;
            if (!s.domain().contains(x)) o.inside = false;
            o.maxSpeed = std::max(o.maxSpeed, static_cast<double>(glm::length(v)));
            if (!st.density.empty()) o.maxDensityRatio = std::max(o.maxDensityRatio, st.density[i] / static_cast<double>(s.params().rho0));
        }
    }
    return o;
}

/// sqrt(2 g H) with H the domain's height: the fastest anything can fall in the box.
double fallSpeed(const Solver& s) { return std::sqrt(2.0 * 9.81 * (s.domain().max.z - s.domain().min.z)); }

}  // namespace

// The lecture's fluid with B = 1e5 Pa and a requested dt of 0.01 s (4.8x the acoustic limit): the
// adaptive step takes the CFL limit, nothing is retried. Bound: the fall speed with a 50 % margin.
TEST(HardCases, StiffLectureWithHugeRequestedDtRunsAtTheCflLimit) {
    Solver s(hardScene("lecture_stiff").setup());
    const Outcome o = run(s, 30);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite);
    EXPECT_TRUE(o.inside);
    EXPECT_LT(o.maxSpeed, 1.5 * fallSpeed(s));
    EXPECT_EQ(s.report().limit, "cfl");
    EXPECT_LT(s.report().cflNumber, 0.3f);
    std::printf("lecture_stiff: max speed %.3g m/s, densest %.3g rho0\n", o.maxSpeed, o.maxDensityRatio);
    EXPECT_LT(o.maxDensityRatio, 1.1) << "B = 1e5 Pa: weakly compressible";
    EXPECT_EQ(s.retryCount(), 0u);
}

// The same with the adaptive step switched off (8.3 ms steps, 12 times the acoustic limit). The scene
// says so before the run. Here the lecture's viscosity (its own limit, 108 ms, is far off) damps what
// the step does to the pressure waves: no step trips the guard, nothing explodes, and the block
// collapses and spreads over the floor as the adaptive run's does (mean density error after 1 s,
// mostly the thin layer's free surface: 68.6 % against 67.9 %). A tank at rest is less lucky (the
// study's dt sweep: 1.6 ms blows up).
TEST(HardCases, StiffLectureWithFixedHugeDtStaysBoundedAndSaysSo) {
    const Scene scene = hardScene("lecture_stiff", {"solver.adaptive_dt=false"});
    EXPECT_NE(scene.setupWarning().find("solver.dt = 10 ms with solver.adaptive_dt = false is 12 times the acoustic limit 0.4 h / c"
                                        " = 0.832 ms"), std::string::npos) << scene.setupWarning();
    EXPECT_EQ(hardScene("lecture_stiff").setupWarning(), "") << "adaptive: the limit is taken care of";
    EXPECT_EQ(hardScene("lecture_stiff", {"solver.adaptive_dt=false", "dt=0.0008"}).setupWarning(), "");
    Solver s(scene.setup());
    const Outcome o = run(s, 60);
    Solver adaptive(hardScene("lecture_stiff").setup());
    run(adaptive, 60);
    const double err = *measure(s).densityErrAvgPct, errAdaptive = *measure(adaptive).densityErrAvgPct;
    std::printf("lecture_stiff, fixed 8.3 ms: max speed %.3g m/s, max density %.3g rho0, density error %.3g %% (adaptive %.3g %%), "
                "%llu retries\n", o.maxSpeed, o.maxDensityRatio, err, errAdaptive, static_cast<unsigned long long>(s.retryCount()));
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite);
    EXPECT_TRUE(o.inside);
    EXPECT_LT(o.maxSpeed, 1.5 * fallSpeed(s));
    EXPECT_LE(o.maxDensityRatio, eosCapRatio(s.params(), 1.0f));
    EXPECT_EQ(s.retryCount(), 0u);
    EXPECT_LT(std::abs(err - errAdaptive), 10.0) << "the same collapse";
}

// mu = 1000 Pa s: the viscous limit binds (~200 steps a frame); the fluid creeps, slower than it falls.
TEST(HardCases, TarLikeViscosityIsLimitedByTheViscousStep) {
    Solver s(hardScene("viscous").setup());
    const Outcome o = run(s, 20);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite && o.inside);
    EXPECT_EQ(s.report().limit, "viscous");
    EXPECT_LT(o.maxSpeed, 0.5);
    EXPECT_LT(o.maxDensityRatio, 1.2);
    EXPECT_EQ(s.retryCount(), 0u);
}

// h at the panel's minimum (1 spacing) and maximum (2.5 spacings): a water column collapses in both.
TEST(HardCases, SmoothingLengthAtThePanelsEndsStaysStable) {
    for (const char* name : {"h_min", "h_max"}) {
        Solver s(hardScene(name).setup());
        const Outcome o = run(s, 30);
        EXPECT_FALSE(s.failed()) << name << ": " << s.failure();
        EXPECT_TRUE(o.finite && o.inside) << name;
        EXPECT_LT(o.maxSpeed, 1.5 * fallSpeed(s)) << name;
        EXPECT_LT(o.maxDensityRatio, 1.3) << name;
        EXPECT_EQ(s.retryCount(), 0u) << name;
    }
}

// A lone particle has no neighbours to dissipate with: it falls, bounces off the floor's wall
// particles and, energy being conserved, never rises above where it started.
TEST(HardCases, ASingleParticleFallsBouncesAndNeverRisesAboveItsStart) {
    Solver s(hardScene("single").setup());
    ASSERT_EQ(s.state().size(), 1u);
    const float z0 = s.state().position[0].z;
    float lowest = z0, highestAfterBounce = 0.0f;
    // Alone, its density is its own m W(0) (plus the wall samples' near the floor): far below rho0.
    double densest = 0.0;
    for (int f = 0; f < 60; ++f) {
        const Outcome o = run(s, 1);
        ASSERT_TRUE(o.finite && o.inside);
        EXPECT_LT(o.maxSpeed, 1.05 * std::sqrt(2.0 * 9.81 * z0));
        densest = std::max(densest, o.maxDensityRatio);
        const float z = s.state().position[0].z;
        lowest = std::min(lowest, z);
        if (lowest < 0.03f) highestAfterBounce = std::max(highestAfterBounce, z);
    }
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_LT(lowest, 0.03f) << "it reached the floor";
    EXPECT_GT(highestAfterBounce, 0.1f) << "and bounced";
    EXPECT_LT(highestAfterBounce, z0 + 0.005f) << "no energy gained";
    std::printf("single: densest %.3g rho0\n", densest);
    EXPECT_LT(densest, 1.0);
    EXPECT_EQ(s.retryCount(), 0u);
}

TEST(HardCases, AnEmptySceneRuns) {
    Solver s(hardScene("empty").setup());
    EXPECT_EQ(s.state().size(), 0u);
    const Outcome o = run(s, 10);
    EXPECT_FALSE(s.failed());
    EXPECT_EQ(o.frames, 10);
    EXPECT_NEAR(s.time(), 10.0 / 60.0, 1e-12);
    EXPECT_EQ(s.retryCount(), 0u);
}

// Blocks through the walls: the particles outside are dropped (with a warning), the rest run normally.
TEST(HardCases, ParticlesOutsideTheDomainAreDroppedWithAWarning) {
    const Scene scene = hardScene("outside");
    EXPECT_NE(scene.setupWarning().find("1375 of 2000 fluid particles lie outside the domain"), std::string::npos)
        << scene.setupWarning();
    Solver s(scene.setup());
    EXPECT_EQ(s.state().size(), 625u);
    const Outcome o = run(s, 30);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite && o.inside);
    EXPECT_LT(o.maxSpeed, 2.0 * fallSpeed(s)) << "collapsing columns throw jets faster than a free fall";
    std::printf("outside: max speed %.3g m/s, densest %.3g rho0\n", o.maxSpeed, o.maxDensityRatio);
    EXPECT_LT(o.maxDensityRatio, 1.3);
    EXPECT_EQ(s.retryCount(), 0u);
    const Scene clamped = hardScene("outside", {"particles.outside=clamp"});
    EXPECT_NE(clamped.setupWarning().find("moved onto its walls"), std::string::npos);
    for (const glm::vec3& x : clamped.setup().positions) EXPECT_TRUE(clamped.domain.contains(x));
}

// 1,000 particles packed at a tenth of their spacing (about 100 rho0 in the kernel sum) released at
// once. The EOS caps compression at 1.5 rho0, so what the cluster can release is bounded: per unit mass
// u_cap = int_rho0^inf p / rho^2 drho = B / rho0 (int_1^1.5 (x^g - 1) / x^2 dx + (1.5^g - 1) / 1.5),
// 241 J/kg here, i.e. a speed of sqrt(2 u_cap) = 22 m/s if all of it went into motion evenly. Bound:
// the fall speed plus that speed with a 50 % margin (energy gathers in the outermost particles). After
// the release (from 0.17 s) no particle is denser than the cap.
TEST(HardCases, CompressedClusterExpandsWithTheEnergyTheEosCanStore) {
    Solver s(hardScene("compressed").setup());
    const SolverParams& p = s.params();
    double u = 0.0;
    const int n = 10000;
    for (int k = 0; k < n; ++k) {  // midpoint rule on [1, 1.5]
        const double x = 1.0 + 0.5 * (k + 0.5) / n;
        u += (std::pow(x, p.gamma) - 1.0) / (x * x) * 0.5 / n;
    }
    u = p.B / p.rho0 * (u + (std::pow(1.5, p.gamma) - 1.0) / 1.5);
    EXPECT_NEAR(u, 241.0, 2.0) << "J/kg";
    EXPECT_NEAR(eosCapEnergy(p, 0.4f), u, 0.5) << "the solver's own figure";
    const Outcome release = run(s, 10);
    const Outcome after = run(s, 50);
    std::printf("compressed: max speed %.3g m/s (bound %.3g), after the release max density %.3g rho0\n",
                std::max(release.maxSpeed, after.maxSpeed), fallSpeed(s) + 1.5 * std::sqrt(2.0 * u), after.maxDensityRatio);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(release.finite && after.finite);
    EXPECT_TRUE(release.inside && after.inside);
    EXPECT_LT(std::max(release.maxSpeed, after.maxSpeed), fallSpeed(s) + 1.5 * std::sqrt(2.0 * u));
    EXPECT_GT(release.maxDensityRatio, 1.5) << "the test starts over-packed";
    EXPECT_LE(after.maxDensityRatio, eosCapRatio(p, 0.4f));
    EXPECT_EQ(s.retryCount(), 0u);
}

// A block thrown at 5 m/s along x and y (7.1 m/s) into a corner: water-hammer pressure rho c v
// (8e4 Pa, 1.26 rho0 on the Tait curve), a jet up the corner. Bound: 2.5 times the impact plus the fall
// speed (a corner jet runs faster than the impact; a run with a tenth of the CFL step peaks at 17.3 m/s);
// no particle denser than the EOS cap; nothing retried. This case exploded (kicks of ~1,000 m/s off the
// wall plane) until the wall repulsion was bounded (kRepulsionFloor in solver.cpp).
TEST(HardCases, CornerCrashAtFiveMetresPerSecondSplashesWithoutBlowingUp) {
    Solver s(hardScene("corner_crash").setup());
    const Outcome o = run(s, 60);
    const double v0 = std::sqrt(50.0);
    std::printf("corner_crash: max speed %.3g m/s, max density %.3g rho0\n", o.maxSpeed, o.maxDensityRatio);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite);
    EXPECT_TRUE(o.inside);
    EXPECT_LT(o.maxSpeed, 2.5 * (v0 + fallSpeed(s)));
    EXPECT_LE(o.maxDensityRatio, eosCapRatio(s.params(), 0.4f));
    EXPECT_EQ(s.retryCount(), 0u);
}

// The corner crash with every effect of issue 23 listed at the top of its panel range where it is
// violent (sigma 20 N/m and adhesion 5, vorticity epsilon 0.2 m/s, implicit viscosity with wall friction
// 5), with each pressure solver: the same promise as without (finite, inside, under the same speed
// bound, no denser than the EOS cap allows). Surface tension and confinement add force: the bound is the
// one above, not a looser one.
TEST(HardCases, CornerCrashWithEveryEffectOnStaysStableWithEverySolver) {
    for (const char* method : {"wcsph", "dfsph", "pbf"}) {
        Solver s(hardScene("corner_crash", {std::string("method=") + method,
                                            "effects=[\"gravity\",\"pressure\",\"viscosity\",\"surface_tension\",\"vorticity\"]",
                                            "surface_tension.sigma=20", "surface_tension.adhesion=5", "vorticity.epsilon=0.2",
                                            "viscosity.method=implicit", "viscosity.wall_friction=5"})
                     .setup());
        const Outcome o = run(s, 60);
        const double v0 = std::sqrt(50.0);
        std::printf("corner_crash, every effect, %s: max speed %.3g m/s, max density %.3g rho0, %llu retries\n", method, o.maxSpeed,
                    o.maxDensityRatio, static_cast<unsigned long long>(s.retryCount()));
        EXPECT_FALSE(s.failed()) << method << ": " << s.failure();
        EXPECT_EQ(o.frames, 60) << method;
        EXPECT_TRUE(o.finite) << method;
        EXPECT_TRUE(o.inside) << method;
        EXPECT_LT(o.maxSpeed, 2.5 * (v0 + fallSpeed(s))) << method;
        EXPECT_LE(o.maxDensityRatio, (1.0 + Solver::kDensityJump) * eosCapRatio(s.params(), 0.4f)) << method;
    }
}

// The guard's density criterion. Tar (mu = 1e4 Pa s) thrown into the corner with a fixed 50 ms step
// (2,000 times the viscous limit): in frame 2 a step would squeeze the block against the walls to
// 5.1 rho0 at once, faster than the speed check sees anything wrong. Such a step is rolled back and
// retried shorter, so no frame ever shows fluid denser than the bound (1 + 0.25) x 1.5 rho0; the
// solver's maxDensity() is the densest particle of the state it hands out.
TEST(HardCases, AStepThatSqueezesTheFluidAtOnceIsRetried) {
    Solver s(hardScene("corner_crash", {"mu=10000", "solver.adaptive_dt=false", "dt=0.05"}).setup());
    const float rho0 = s.params().rho0;
    const float cap = eosCapRatio(s.params(), 0.4f);
    EXPECT_FLOAT_EQ(s.densityBound(0.0f), (1.0f + Solver::kDensityJump) * cap * rho0);
    EXPECT_FLOAT_EQ(s.densityBound(4.0f * rho0), (1.0f + Solver::kDensityJump) * 4.0f * rho0) << "past the cap: relative";
    double worst = 0.0;
    for (int f = 1; f <= 3; ++f) {
        const Outcome o = run(s, 1);
        ASSERT_FALSE(s.failed()) << s.failure();
        EXPECT_TRUE(o.finite && o.inside) << "frame " << f;
        float densest = 0.0f;
        for (float r : s.state().density) densest = std::max(densest, r);
        EXPECT_EQ(s.maxDensity(), densest) << "frame " << f;
        worst = std::max(worst, o.maxDensityRatio);
    }
    std::printf("squeeze: densest %.3g rho0 over 3 frames (bound %.3g), %llu retries\n", worst,
                (1.0 + Solver::kDensityJump) * cap, static_cast<unsigned long long>(s.retryCount()));
    EXPECT_LE(worst, (1.0 + Solver::kDensityJump) * cap);
    EXPECT_GT(s.retryCount(), 0u);
}

// 20,000 steps of the (narrowed) hydrostatic tank: the start-up sloshing decays and stays down -- fluid
// at rest settles, no jitter.
TEST(HardCases, HydrostaticTankSettlesOverTwentyThousandStepsWithoutJitter) {
    Solver s(test::shippedScene("hydrostatic", {"domain.max=[0.1, 0.1, 0.3]", "fluid.0.max=[0.1, 0.1, 0.2]"}).setup());
    // Kinetic-energy peaks of five windows of 4,000 steps. The tank starts at rest density everywhere,
    // drops into hydrostatic compression and rings; after that no force does work on it and viscosity
    // only takes energy out, so the envelope of the kinetic energy must fall from each window to the
    // next. Jitter (the numerics feeding energy in) shows as a floor where it stops falling. (This
    // replaces a bound of 2 % of the start-up peak that sat on the measured value itself, 2.0-2.4 %
    // depending on compiler flags and summation order; the windows measured 6.5e-4, 4.0e-4, 8.7e-5,
    // 3.0e-5, 1.4e-5 J, falling x0.2-0.6 each.)
    constexpr int kWindow = 4000, kWindows = 5;
    double window[kWindows] = {};
    while (s.stepCount() < kWindow * kWindows) {
        s.advance(1.0 / 60.0);
        const auto w = std::min<std::uint64_t>(kWindows - 1, s.stepCount() / kWindow);
        window[w] = std::max(window[w], measure(s).kineticEnergyJ);
    }
    const Outcome o = run(s, 1);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite && o.inside);
    std::printf("hydrostatic 20000 steps: KE window peaks %.3g %.3g %.3g %.3g %.3g J\n", window[0], window[1], window[2], window[3], window[4]);
    for (int w = 1; w < kWindows; ++w) EXPECT_LT(window[w], window[w - 1]) << "window " << w << ": the kinetic energy stopped falling";
    EXPECT_LT(o.maxSpeed, 0.05) << "m/s: at rest";
    // The bottom is compressed by rho0 g H / (gamma B) = 0.28 % (H = 0.2 m, B = 1e5 Pa); the band allows
    // the kernel sums' scatter at the walls.
    std::printf("hydrostatic 20000 steps: densest %.4g rho0\n", o.maxDensityRatio);
    EXPECT_LT(o.maxDensityRatio, 1.01);
    EXPECT_EQ(s.retryCount(), 0u);
}

// The compression cap: 1.5 rho0 for any fluid stiff enough to hold its own weight; for the lecture's
// soft B = 3 Pa (its own weight compresses it about 3x) the density whose pressure is twice the
// deepest hydrostatic pressure of the box, so the cap never crushes a soft fluid flat.
TEST(HardCases, EosCapIsOneAndAHalfOrWhatASoftFluidsWeightNeeds) {
    SolverParams stiff;
    stiff.B = 20000.0f;
    EXPECT_FLOAT_EQ(eosCapRatio(stiff, 0.4f), 1.5f);
    SolverParams lecture;  // the defaults are the lecture's
    const double expected = std::pow(2.0 * 1000.0 * 9.81 * 1.0 / 3.0 + 1.0, 1.0 / 7.0);
    EXPECT_NEAR(eosCapRatio(lecture, 1.0f), expected, 1e-4);
    EXPECT_GT(expected, 3.4);
    EXPECT_NEAR(eosPressure(lecture, eosCapRatio(lecture, 1.0f)), 2.0 * 1000.0 * 9.81, 1.0);
    lecture.eos = Eos::IdealGas;
    EXPECT_NEAR(eosCapRatio(lecture, 1.0f), 1.0 + 19620.0 / 3.0, 0.01);
}

// The EOS energy the panel's energy drift counts: du/dx = p(x) / (rho0 x^2) below the cap, flat-pressure
// above it, zero for stretched fluid when negative pressure is clamped.
TEST(HardCases, EosInternalEnergyIsTheIntegralOfPOverRhoSquared) {
    SolverParams p;
    p.B = 20000.0f;
    const double cap = eosCapRatio(p, 0.4f);
    for (double x : {1.01, 1.2, 1.45, 2.0, 10.0}) {
        const double dx = 1e-5;
        const double dudx = (eosInternalEnergy(p, x + dx, cap) - eosInternalEnergy(p, x - dx, cap)) / (2 * dx);
        const double pr = eosPressure(p, static_cast<float>(std::min(x, cap)));
        EXPECT_NEAR(dudx, pr / (p.rho0 * x * x), 1e-3 * pr / (p.rho0 * x * x)) << "x = " << x;
    }
    EXPECT_DOUBLE_EQ(eosInternalEnergy(p, 0.8, cap), 0.0);
    EXPECT_NEAR(eosInternalEnergy(p, 1e9, cap), eosCapEnergy(p, 0.4f), 1e-2 * eosCapEnergy(p, 0.4f));
}
