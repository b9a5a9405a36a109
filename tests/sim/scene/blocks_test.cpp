// Fluid blocks filled with a lattice to their volume.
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

TEST(Blocks, FilledToTheirVolumeWithTheNearestLayerCount) {
    const Scene s = parseScene(R"(
effects = ["gravity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.35, 1.0]
[particles]
spacing = 0.035
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.35, 0.35, 0.55]
)",
                               "fill.toml");
    // 0.55 / 0.035 = 15.7: 16 layers (0.56 m, +1.8 %) rather than 15 (0.525 m, -4.5 %); y spans the
    // domain wall to wall: the 10 that fit
    EXPECT_EQ(s.blocks[0].counts(0.035f, s.domain), glm::ivec3(10, 10, 16));
    const SolverSetup su = s.setup();
    float top = 0.0f, low = 1.0f;
    for (const glm::vec3& x : su.positions) {
        top = std::max(top, x.z);
        low = std::min(low, x.z);
    }
    EXPECT_NEAR(low, 0.0175f, 1e-5f) << "against the floor: half a spacing off it";
    EXPECT_NEAR(top + 0.0175f, 0.56f, 1e-4f);
    EXPECT_THAT(s.describe(), HasSubstr("block 0     10 x 10 x 16 layers"));
    EXPECT_THAT(s.describe(), HasSubstr("(+1.8 %)"));
}

TEST(Blocks, AFloatingBlockIsCentredInItsBox) {
    const Scene s = parseScene(R"(
effects = ["gravity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
[particles]
spacing = 0.1
[solver]
h = 0.1
[[fluid]]
min = [0.2, 0.2, 0.2]
max = [0.47, 0.47, 0.47]
)",
                               "centre.toml");
    // 0.27 / 0.1 = 2.7: 3 layers (was 2), centred on 0.335: 0.235, 0.335, 0.435
    const SolverSetup su = s.setup();
    ASSERT_EQ(su.positions.size(), 27u);
    EXPECT_NEAR(su.positions.front().x, 0.235f, 1e-5f);
    EXPECT_NEAR(su.positions.back().x, 0.435f, 1e-5f);
}

// Bad play keys get the usual messages.
