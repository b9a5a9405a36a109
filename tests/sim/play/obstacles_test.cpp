// Obstacles keep the fluid out, move on their paths, follow the player's drag.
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
#include "sim/validation/checks.hpp"
#include "support/sim_support.hpp"
#include "support/play_support.hpp"

using namespace sph;
using sph::test::restingTank;
using ::testing::HasSubstr;

TEST(Obstacles, NoParticleGetsThroughAThinWallAtFiveMetresPerSecond) {
    for (const std::string method : {"pbf", "dfsph", "wcsph"}) {
        const validation::ThinWall r = validation::thinWallAtFiveMetresPerSecond(method);
        ASSERT_FALSE(r.failed) << method << ": " << r.failure;
        EXPECT_EQ(r.inside, 0u) << method;
        EXPECT_EQ(r.through, 0u) << method;
        EXPECT_GT(r.contacts, 0u) << method << ": the fluid did reach the wall";
    }
}

TEST(Obstacles, KinematicSphereOnAPathPushesThroughTheFluidAndStaysEmpty) {
    const Scene sc = restingTank(R"(
[[obstacle]]
shape = "sphere"
radius = 0.06
path = [[0.0, 0.1, 0.2, 0.1], [1.0, 0.3, 0.2, 0.1]]
loop = true
)");
    Solver s(sc.setup());
    std::size_t inside = 0;
    glm::vec3 first = s.solids()[0].position;
    for (int f = 0; f < 60; ++f) {
        s.advance(1.0 / 60.0);
        for (const glm::vec3& x : s.state().position) inside += s.solids()[0].distance(x) < 0.0f ? 1 : 0;
    }
    ASSERT_FALSE(s.failed()) << s.failure();
    EXPECT_EQ(inside, 0u);
    EXPECT_NEAR(s.solids()[0].position.x, 0.3f, 1e-3f) << "at t = 1 s the sphere is at the path's second point";
    EXPECT_NEAR(first.x, 0.1f, 1e-6f);
    EXPECT_GT(s.solidContacts() + 1, 1u);
}

TEST(Obstacles, PlayerDragMovesAnObstacleAtBoundedSpeed) {
    const Scene sc = restingTank(R"(
[[obstacle]]
shape = "box"
size = [0.06, 0.06, 0.06]
center = [0.1, 0.1, 0.3]
)");
    Solver s(sc.setup());
    ASSERT_TRUE(s.dragObstacle(0, {0.3f, 0.3f, 0.3f}));
    s.advance(1.0 / 60.0);
    const float moved = glm::length(s.solids()[0].position - glm::vec3(0.1f, 0.1f, 0.3f));
    EXPECT_NEAR(moved, kDragSpeed / 60.0f, 1e-3f);
    for (int f = 0; f < 30; ++f) s.advance(1.0 / 60.0);
    EXPECT_NEAR(glm::length(s.solids()[0].position - glm::vec3(0.3f, 0.3f, 0.3f)), 0.0f, 1e-4f);
    s.releaseObstacle(0);
    s.advance(1.0 / 60.0);
    EXPECT_EQ(s.solids()[0].velocity, glm::vec3(0.0f));
}

// Meshes: the OBJ reader, the distance field and the mass properties.
