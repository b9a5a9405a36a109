// The mouse force: a push empties the ray's neighbourhood, a pull gathers it, and it stops on release.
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

namespace {

/// Mean distance from the vertical line through (0.2, 0.2) of the particles that start within `r` of it.
double meanRadius(const Solver& s, const std::vector<std::uint32_t>& ids) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < s.state().size(); ++i)
        if (std::binary_search(ids.begin(), ids.end(), s.state().id[i])) {
            const glm::vec3 x = s.state().position[i];
            sum += std::hypot(x.x - 0.2, x.y - 0.2);
            ++n;
        }
    return sum / n;
}

std::vector<std::uint32_t> nearRay(const Solver& s, double r) {
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < s.state().size(); ++i) {
        const glm::vec3 x = s.state().position[i];
        if (std::hypot(x.x - 0.2, x.y - 0.2) < r) ids.push_back(s.state().id[i]);
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

}  // namespace

// The mouse force pushes the particles near the cursor's ray away from it and pulls them toward it.
TEST(MouseForce, PushMovesParticlesAwayFromTheRayAndPullTowardIt) {
    for (const float strength : {60.0f, -60.0f}) {
        Solver s(restingTank().setup());
        s.advance(0.1);  // settle
        const std::vector<std::uint32_t> ids = nearRay(s, 0.12);
        ASSERT_GT(ids.size(), 20u);
        const double before = meanRadius(s, ids);
        PointerForce p;
        p.origin = {0.2f, 0.2f, 1.0f};
        p.direction = {0.0f, 0.0f, -1.0f};
        p.radius_m = 0.12f;
        p.strength = strength;
        s.setPointer(p);
        EXPECT_TRUE(std::find(s.stages().begin(), s.stages().end(), stageOf(Effect::External)) != s.stages().end());
        for (int f = 0; f < 12; ++f) s.advance(1.0 / 60.0);
        const double after = meanRadius(s, ids);
        ASSERT_FALSE(s.failed()) << s.failure();
        std::printf("strength %g: mean distance from the ray %.1f -> %.1f mm\n", static_cast<double>(strength), 1e3 * before, 1e3 * after);
        if (strength > 0.0f) EXPECT_GT(after, before + 0.01) << "pushed away";
        else EXPECT_LT(after, before - 0.01) << "pulled in";
    }
}

TEST(MouseForce, ReleasedGestureLeavesNoForce) {
    // With the gesture released the external stage stops and the run is bit for bit the one that
    // never had a pointer.
    Solver a(restingTank().setup()), b(restingTank().setup());
    PointerForce p;
    p.origin = {0.2f, 0.2f, 1.0f};
    p.strength = 100.0f;
    a.setPointer(p);
    a.setPointer(std::nullopt);
    EXPECT_TRUE(std::find(a.stages().begin(), a.stages().end(), stageOf(Effect::External)) == a.stages().end());
    for (int f = 0; f < 10; ++f) {
        a.advance(1.0 / 60.0);
        b.advance(1.0 / 60.0);
    }
    ASSERT_EQ(a.state().size(), b.state().size());
    for (std::size_t i = 0; i < a.state().size(); ++i) ASSERT_EQ(a.state().position[i], b.state().position[i]) << i;
}

TEST(MouseForce, AccelerationFallsOffSmoothlyAndActsOnlyInFront) {
    PointerForce p;
    p.origin = {0.0f, 0.0f, 1.0f};
    p.direction = {0.0f, 0.0f, -1.0f};
    p.radius_m = 0.1f;
    p.strength = 10.0f;
    const glm::vec3 v(0.0f);
    EXPECT_NEAR(pointerAcceleration(p, {0.05f, 0.0f, 0.5f}, v).x, 10.0f * 0.75f * 0.75f, 1e-4f);  // (1 - 0.25)^2
    EXPECT_EQ(pointerAcceleration(p, {0.1f, 0.0f, 0.5f}, v), glm::vec3(0.0f));                     // at R: nothing
    EXPECT_EQ(pointerAcceleration(p, {0.05f, 0.0f, 1.5f}, v), glm::vec3(0.0f));                    // behind the eye
    p.strength = -10.0f;
    EXPECT_LT(pointerAcceleration(p, {0.05f, 0.0f, 0.5f}, v).x, 0.0f);  // pull: toward the ray
}

// Emitters add particles, drains remove them, and the counts add up; an emitter stops at the budget.
