// Dam break against Martin & Moyce (1952): the surge front of a collapsing column of width a and
// height 2a, Z = x / a against T = t sqrt(2 g / a); the measured data are in assets/reference/.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/validation/dam_break_reference.hpp"
#include "support/sim_support.hpp"

using namespace sph;

TEST(DamBreak, SurgeFrontFollowsMartinAndMoyce1952WithinTenPercent) {
    const std::vector<SurgePoint> measured = readSurgeFront(std::string(SPHDEMO_REFERENCE_DIR) + "/martin_moyce_1952_surge_front.csv");
    ASSERT_GE(measured.size(), 10u);

    const Scene scene = test::shippedScene("dam_break");
    Solver s(scene.setup());
    const SurgeComparison c = compareSurgeFront(s, measured, 0.2);
    for (std::size_t k = 0; k < c.measured.size(); ++k) {
        const SurgePoint& m = c.measured[k];
        const double z = c.simulatedZ[k];
        std::printf("T = %.2f  measured Z = %.2f  simulated Z = %.2f  (%+.1f %%)\n", m.T, m.Z, z, 100.0 * (z - m.Z) / m.Z);
        EXPECT_NEAR(z, m.Z, 0.10 * m.Z) << "at measured T = " << m.T;
    }
    EXPECT_GE(c.measured.size(), 12u);
    EXPECT_FALSE(s.failed()) << s.failure();
    for (const glm::vec3& x : s.state().position) ASSERT_TRUE(scene.domain.contains(x));
    EXPECT_TRUE(test::notesSay(scene, "within 10 % at each of their points up to T = 3 (within 15 % with PBF"))
        << "the note states the tolerances these tests check";
}

namespace {

/// Runs the shipped dam break with `overrides` and checks the surge front within `tolerance`.
void expectSurgeFront(const std::vector<std::string>& overrides, double tolerance) {
    const std::vector<SurgePoint> measured = readSurgeFront(std::string(SPHDEMO_REFERENCE_DIR) + "/martin_moyce_1952_surge_front.csv");
    const Scene scene = test::shippedScene("dam_break", overrides);
    Solver s(scene.setup());
    // sampled at 1/120 s: the iterative solvers take their own, longer steps (1/600 s would cut them)
    const SurgeComparison c = compareSurgeFront(s, measured, 0.2, 3.0, 0.175, 1.0 / 120.0);
    for (std::size_t k = 0; k < c.measured.size(); ++k) {
        const SurgePoint& m = c.measured[k];
        const double z = c.simulatedZ[k];
        std::printf("T = %.2f  measured Z = %.2f  simulated Z = %.2f  (%+.1f %%)\n", m.T, m.Z, z, 100.0 * (z - m.Z) / m.Z);
        EXPECT_NEAR(z, m.Z, tolerance * m.Z) << "at measured T = " << m.T;
    }
    EXPECT_GE(c.measured.size(), 12u);
    EXPECT_FALSE(s.failed()) << s.failure();
    for (const glm::vec3& x : s.state().position) ASSERT_TRUE(scene.domain.contains(x));
}

}  // namespace

// The same column with DFSPH at its own CFL step (about 20x WCSPH's): within 10 %.
TEST(DamBreak, DfsphSurgeFrontFollowsMartinAndMoyceWithinTenPercent) { expectSurgeFront({"method=dfsph"}, 0.10); }

// PBF: within 15 %.
TEST(DamBreak, PbfSurgeFrontFollowsMartinAndMoyceWithinFifteenPercent) { expectSurgeFront({"method=pbf"}, 0.15); }
