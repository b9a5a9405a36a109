// Live parameter changes: h rebuilds the grid and B takes effect at the next step, without a reset.
#include <cmath>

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
