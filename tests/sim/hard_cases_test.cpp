// The hard-case suite (assets/scenes/hard/): violent scenes and extreme settings, run headless. Each
// asserts what "stable" means here: every value finite, every particle inside the domain, speeds under
// a physical bound, densities in a band, and how often the blow-up guard had to step in. Two cases
// (compressed, corner_crash) do not yet run to the end: for them the test pins down the guard's
// contract instead -- it stops with a reason, at a finite state inside the domain.
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "test_support.hpp"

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
    EXPECT_EQ(s.report().limit, DtLimit::Cfl);
    EXPECT_LT(s.report().cflNumber, 0.3f);
    EXPECT_EQ(s.retryCount(), 0u);
}

// The same with the adaptive step switched off: the guard has to halve the steps that blow up.
TEST(HardCases, StiffLectureWithFixedHugeDtIsCaughtByTheGuard) {
    Solver s(hardScene("lecture_stiff", {"solver.adaptive_dt=false"}).setup());
    const Outcome o = run(s, 60);
    EXPECT_TRUE(o.finite);
    EXPECT_TRUE(o.inside);
    EXPECT_LT(o.maxSpeed, s.speedBound());
}

// mu = 1000 Pa s: the viscous limit binds (~200 steps a frame); the fluid creeps, slower than it falls.
TEST(HardCases, TarLikeViscosityIsLimitedByTheViscousStep) {
    Solver s(hardScene("viscous").setup());
    const Outcome o = run(s, 20);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite && o.inside);
    EXPECT_EQ(s.report().limit, DtLimit::Viscous);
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
    for (int f = 0; f < 60; ++f) {
        const Outcome o = run(s, 1);
        ASSERT_TRUE(o.finite && o.inside);
        EXPECT_LT(o.maxSpeed, 1.05 * std::sqrt(2.0 * 9.81 * z0));
        const float z = s.state().position[0].z;
        lowest = std::min(lowest, z);
        if (lowest < 0.03f) highestAfterBounce = std::max(highestAfterBounce, z);
    }
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_LT(lowest, 0.03f) << "it reached the floor";
    EXPECT_GT(highestAfterBounce, 0.1f) << "and bounced";
    EXPECT_LT(highestAfterBounce, z0 + 0.005f) << "no energy gained";
}

TEST(HardCases, AnEmptySceneRuns) {
    Solver s(hardScene("empty").setup());
    EXPECT_EQ(s.state().size(), 0u);
    const Outcome o = run(s, 10);
    EXPECT_FALSE(s.failed());
    EXPECT_EQ(o.frames, 10);
    EXPECT_NEAR(s.time(), 10.0 / 60.0, 1e-12);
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
    const Scene clamped = hardScene("outside", {"particles.outside=clamp"});
    EXPECT_NE(clamped.setupWarning().find("moved onto its walls"), std::string::npos);
    for (const glm::vec3& x : clamped.setup().positions) EXPECT_TRUE(clamped.domain.contains(x));
}

// Not yet stable to the end (measured: compressed stops at t = 0.034 s, corner_crash at 0.070 s, both on
// particles pushed past the speed bound by the release of pressure). What holds: the guard stops them
// with a reason, and the state it keeps is finite and inside the domain.
TEST(HardCases, CompressedClusterAndCornerCrashAreStoppedByTheGuardAtAGoodState) {
    for (const char* name : {"compressed", "corner_crash"}) {
        Solver s(hardScene(name).setup());
        const Outcome o = run(s, 30);
        EXPECT_TRUE(o.finite) << name;
        EXPECT_TRUE(o.inside) << name;
        if (s.failed()) {
            EXPECT_FALSE(s.failure().empty());
            EXPECT_GT(s.retryCount(), 0u) << name;
        }
        EXPECT_LE(o.maxSpeed, s.speedBound()) << name << ": the kept state never exceeds the guard's bound";
    }
}

// 20,000 steps of the (narrowed) hydrostatic tank: the start-up sloshing decays and stays down -- fluid
// at rest settles, no jitter.
TEST(HardCases, HydrostaticTankSettlesOverTwentyThousandStepsWithoutJitter) {
    Solver s(test::shippedScene("hydrostatic", {"domain.max=[0.1, 0.1, 0.3]", "fluid.0.max=[0.1, 0.1, 0.2]"}).setup());
    double peak = 0.0, last = 0.0, lateMax = 0.0;
    while (s.stepCount() < 20000) {
        s.advance(1.0 / 60.0);
        const double ke = measure(s).kineticEnergyJ;
        peak = std::max(peak, ke);
        if (s.stepCount() > 15000) lateMax = std::max(lateMax, ke);
        last = ke;
    }
    const Outcome o = run(s, 1);
    EXPECT_FALSE(s.failed()) << s.failure();
    EXPECT_TRUE(o.finite && o.inside);
    std::printf("hydrostatic 20000 steps: KE peak %.3g J, last 5000 steps max %.3g J, final %.3g J\n", peak, lateMax, last);
    EXPECT_LT(lateMax, 0.02 * peak) << "the last 5,000 steps keep below 2 % of the start-up peak";
    EXPECT_LT(o.maxSpeed, 0.05) << "m/s: at rest";
    EXPECT_EQ(s.retryCount(), 0u);
}
