// Emitters and drains: particles poured in and drained away, counted, within the budget.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "support/sim_support.hpp"
#include "support/play_support.hpp"

using namespace sph;
using sph::test::restingTank;
using ::testing::HasSubstr;

TEST(Sources, EmittedAndDrainedCountsAddUp) {
    const Scene sc = restingTank(R"(
[[emitter]]
position = [0.1, 0.1, 0.35]
direction = [0.0, 0.0, -1.0]
speed = 1.5
radius = 0.04
[[drain]]
min = [0.3, 0.3, 0.0]
max = [0.4, 0.4, 0.1]
)");
    Solver s(sc.setup());
    const std::size_t start = s.state().size();
    for (int f = 0; f < 120; ++f) {
        s.advance(1.0 / 60.0);
        ASSERT_EQ(s.state().size(), start + s.emittedCount() - s.drainedCount()) << "frame " << f;
    }
    EXPECT_GT(s.emittedCount(), 500u);
    EXPECT_GT(s.drainedCount(), 100u);
    EXPECT_FALSE(s.failed()) << s.failure();
    // the emitted particles have ids of their own
    std::vector<std::uint32_t> ids = s.state().id;
    std::sort(ids.begin(), ids.end());
    EXPECT_TRUE(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
}

TEST(Sources, EmitterStopsAtTheParticleBudget) {
    Scene sc = restingTank(R"(
[[emitter]]
position = [0.2, 0.2, 0.35]
direction = [0.0, 0.0, -1.0]
speed = 2.0
radius = 0.05
)");
    sc.maxParticles = sc.particleCount() + 300;
    Solver s(sc.setup());
    for (int f = 0; f < 60; ++f) s.advance(1.0 / 60.0);
    EXPECT_LE(s.state().size(), sc.maxParticles);
    EXPECT_GT(s.state().size(), sc.maxParticles - nozzleDisc(sc.emitters[0], 0.02f).size());
    EXPECT_GT(s.budgetStops(), 0u);
}

