// Live parameter changes: h rebuilds the grid and B takes effect at the next step, without a reset.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "support/sim_support.hpp"

using namespace sph;

TEST(LiveParameters, ChangingHRebuildsTheGridAndBTakesEffectAtTheNextStep) {
    // The panel changes h, B, mu and dt between steps without a reset (the demo issue relies on it).
    Solver s(parseScene(sph::test::kCollision, "collision.toml").setup());
    s.step(0.001f);
    const double before = measure(s).neighborsAvg.value_or(0.0);
    SolverParams p = s.params();
    p.h = 0.035f;  // support 0.052 -> 0.07 m: 2.4x the neighbours inside a blob, fewer at its surface
    p.B = 4000.0f;
    s.setParams(p);
    EXPECT_FLOAT_EQ(s.support(), 0.07f);
    EXPECT_NEAR(s.particleMass(), 1000.0 / latticeKernelSum(KernelKind::CubicSpline, 0.035f, 0.02f), 1e-9);
    s.step(0.001f);
    const double after = measure(s).neighborsAvg.value_or(0.0);
    EXPECT_GT(after, 1.5 * before);
    // Tait pressure of the densest particle is now computed with B = 4000.
    const ParticleState& st = s.state();
    std::size_t i = 0;
    for (std::size_t k = 1; k < st.size(); ++k)
        if (st.density[k] > st.density[i]) i = k;
    EXPECT_NEAR(st.pressure[i], 4000.0 * (std::pow(st.density[i] / 1000.0, 7.0) - 1.0), 1e-3 * std::abs(st.pressure[i]) + 1e-3);
}

TEST(LiveParameters, AJumpOfTheSupportRelaxesTheFluidPackedForTheOldOneInsteadOfFlingingIt) {
    // A splash in motion at a support of 1.99 spacings, then h of 1.17 spacings at once (a typed value,
    // the soak's jump). Unrelaxed, the fluid packed for the wide support (a sheet in the clamp walls'
    // planes: 2.5 rho0 in the new kernel) was shot along the floor within the next frame: PBF 35 m/s,
    // DFSPH 21, WCSPH 20 with the clamp, WCSPH 15 with wall particles. Run at 1.17 spacings from the
    // start the splash peaks at 2.6-2.9 m/s with every solver.
    for (const char* method : {"wcsph", "dfsph", "pbf"}) {
        for (const char* walls : {"clamp", "particles"}) {
            SCOPED_TRACE(std::string(method) + ", " + walls);
            Solver s(sph::test::shippedScene("splash", {"spacing=0.02", "h=0.0398", std::string("boundary=") + walls,
                                                        std::string("method=") + method})
                         .setup());
            s.prime();
            for (int f = 0; f < 7; ++f) s.advance(1.0 / 60.0);
            const ParticleState& st = s.state();
            std::vector<glm::vec3> before(st.size());
            for (std::size_t i = 0; i < st.size(); ++i) before[st.id[i]] = st.velocity[i];
            SolverParams p = s.params();
            p.h = 1.17f * 0.02f;
            s.setParams(p);
            s.prime();
            // the relaxation moves the particles, not their velocities
            for (std::size_t i = 0; i < st.size(); ++i) ASSERT_EQ(st.velocity[i], before[st.id[i]]) << "particle " << st.id[i];
            EXPECT_LT(s.maxDensity(), 1.25f * 1000.0f);
            for (int f = 0; f < 2; ++f) {
                s.advance(1.0 / 60.0);
                ASSERT_FALSE(s.failed()) << s.failure();
                EXPECT_LT(measure(s).maxSpeedMps, 4.0) << "frame " << f + 1 << " after the change";
            }
        }
    }
}

// The pressure effect off for a quarter of a second and on again (the panel's checkbox; the soak's
// seed 1 found it): the fluid piles up without pressure to 8-9 rho0, and the first steps with it flung
// that pile at 18-49 m/s or ran out of halvings with every method. Turning pressure on now relaxes the
// pile toward rest before the next step: 1.3-1.8 m/s afterwards, the splash's own speed.
TEST(LiveParameters, TurningPressureBackOnRelaxesThePileItLeft) {
    for (const char* method : {"wcsph", "dfsph", "pbf"}) {
        SCOPED_TRACE(method);
        Solver s(sph::test::shippedScene("splash", {std::string("method=") + method}).setup());
        s.prime();
        const std::vector<Effect> all = s.effects();
        std::vector<Effect> off;
        for (Effect e : all)
            if (e != Effect::Pressure) off.push_back(e);
        double fastest = 0.0;
        for (int f = 0; f < 30; ++f) {
            if (f == 5) s.setEffects(off);
            if (f == 20) {
                EXPECT_GT(s.maxDensity(), 3.0f * 1000.0f) << "the pile must be there to relax";
                s.setEffects(all);
            }
            s.advance(1.0 / 60.0);
            ASSERT_FALSE(s.failed()) << "frame " << f << ": " << s.failure();
            if (f >= 20) fastest = std::max(fastest, measure(s).maxSpeedMps);
        }
        std::printf("%s: pressure back on after 15 frames off: fastest %.2f m/s\n", method, fastest);
        EXPECT_LT(fastest, 4.0);
    }
}
