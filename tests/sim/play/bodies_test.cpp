// Floating and sinking bodies: Archimedes in a tank at rest, a heavy box on the floor.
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

namespace {

// A 0.6 x 0.6 m tank with 0.3 m of water at 2 cm spacing (13,500 particles), PBF as in the default
// scene, wall particles (validation::floatingTank).
std::string tank(const std::string& method, const std::string& extra) { return validation::floatingTank(method, extra); }
using validation::Floating;

/// Drops a flat 0.24 x 0.24 x 0.12 m box of `density` onto the water and averages its submerged
/// fraction over the last second of four.
Floating dropBox(const std::string& method, float density) {
    char body[256];
    std::snprintf(body, sizeof body, "[[body]]\nshape = \"box\"\nsize = [0.24, 0.24, 0.12]\ncenter = [0.3, 0.3, 0.38]\ndensity = %g\n",
                  static_cast<double>(density));
    return validation::floatFirstBody(parseScene(tank(method, body), "float.toml"), 4.0, 0.06);
}

}  // namespace

// Archimedes: a body of density rho_b floats with rho_b / rho0 of its volume under water.
TEST(Bodies, LightBoxFloatsWithHalfItsVolumeUnder) {
    for (const std::string method : {"pbf", "dfsph"}) {
        const Floating f = dropBox(method, 500.0f);
        ASSERT_FALSE(f.failed) << method << ": " << f.failure;
        EXPECT_NEAR(f.fraction, 0.5, 0.05) << method;  // within 10 %
        std::printf("%s: %.3f of the volume under water, tilt at most %.1f deg\n", method.c_str(), f.fraction, f.tilt);
        EXPECT_LT(f.tilt, 15.0) << method << ": a flat box floats upright";
    }
}

// ball_drop's note: its light ball floats with 42 % of its volume under water, within a point
// (measured 0.421, PBF at the scene's 8 iterations; Archimedes says 0.40, the rest of issue 26's error:
// 0.461 before its curved samples reached half a spacing deeper).
TEST(Bodies, BallDropsLightBallFloatsAsItsNoteSays) {
    const Scene s = test::shippedScene("ball_drop");
    EXPECT_TRUE(test::notesSay(s, "floats with 42 % of its volume under water, within a point"));
    const Floating f = validation::floatFirstBody(s, 4.0, 0.08);
    ASSERT_FALSE(f.failed) << f.failure;
    std::printf("ball_drop's light ball: %.3f of its volume under water\n", f.fraction);
    EXPECT_NEAR(f.fraction, 0.42, 0.01);
}

TEST(Bodies, HeavyBoxSinksToTheFloor) {
    const Floating f = dropBox("pbf", 2000.0f);
    ASSERT_FALSE(f.failed) << f.failure;
    // it rests on the floor, one fluid layer's height above it (0.76 spacings: integrateBodies)
    EXPECT_LT(f.bottom, 0.02) << "the box's bottom rests within a spacing of the floor";
    EXPECT_GT(f.bottom, 0.0);
}

