// The moving tank: sloshing at its first mode against half of it.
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

/// Peak surface rise at the tank's end walls over `seconds` with the tank shaken at `hz`.
double sloshHeight(float hz, double seconds) {
    const validation::Slosh r = validation::sloshRise(hz, seconds);
    EXPECT_FALSE(r.failed) << r.failure;
    return r.peakRiseM;
}

}  // namespace

// A tank shaken at its first sloshing mode, omega^2 = g k tanh(k H) with k = pi / L, sloshes at least
// three times higher than at half that frequency.
TEST(TankMotion, ShakenAtTheFirstModeSloshesThreeTimesHigherThanAtHalfIt) {
    const double f1 = validation::firstSloshModeHz(validation::kSloshTankLengthM, validation::kSloshTankDepthM);
    const double resonant = sloshHeight(static_cast<float>(f1), 4.0);
    const double half = sloshHeight(static_cast<float>(0.5 * f1), 4.0);
    std::printf("first mode %.3f Hz: rise %.1f mm; at %.3f Hz: %.1f mm\n", f1, 1e3 * resonant, 0.5 * f1, 1e3 * half);
    EXPECT_GT(resonant, 3.0 * half);
}

// The slosh scene's note states its tank's first mode and the factor the test above checks.
TEST(TankMotion, TheSloshScenesNoteStatesItsFirstMode) {
    const Scene scene = test::shippedScene("slosh");
    const glm::vec3 size = scene.domain.max - scene.domain.min;
    ASSERT_EQ(scene.blocks.size(), 1u);
    const double depth = scene.blocks[0].max.z - scene.blocks[0].min.z;
    EXPECT_NEAR(size.x, 0.8f, 1e-6f);
    EXPECT_NEAR(depth, 0.2, 1e-6);
    const double f1 = validation::firstSloshModeHz(size.x, depth);
    EXPECT_NEAR(f1, 0.80, 0.005);
    EXPECT_NEAR(scene.motion.frequency_hz, f1, 0.01 * f1) << "the scene shakes at its first mode";
    EXPECT_TRUE(test::notesSay(scene, "sqrt(g k tanh(k H)) / 2 pi = 0.80 Hz for L = 0.8 m and H = 0.2 m"));
    EXPECT_TRUE(test::notesSay(scene, "halve the frequency ([motion] frequency) and a tank sloshes at least 3 times lower"));
}

TEST(TankMotion, ShakeIsOnePeriodAndEndsAtRest) {
    Shake k;
    k.start_s = 1.0;
    k.frequency_hz = 2.0f;
    EXPECT_EQ(k.displacement(1.0), glm::vec3(0.0f));
    EXPECT_NEAR(k.displacement(1.25).x, k.amplitude_m, 1e-6f);
    EXPECT_TRUE(k.over(1.5));
    EXPECT_EQ(k.acceleration(1.6), glm::vec3(0.0f));
    // the velocity (the integral of the acceleration) is zero at both ends: the tank comes back to rest
    double v = 0.0;
    for (int i = 0; i < 5000; ++i) v += k.acceleration(1.0 + (i + 0.5) * 1e-4).x * 1e-4;
    EXPECT_NEAR(v, 0.0, 1e-4);
}

// Obstacles keep the fluid out, even a wall thinner than a spacing hit at 5 m/s.
