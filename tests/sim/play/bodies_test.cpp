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
#include "support/sim_support.hpp"
#include "support/play_support.hpp"

using namespace sph;
using sph::test::restingTank;
using ::testing::HasSubstr;

namespace {

// A 0.6 x 0.6 m tank with 0.3 m of water at 2 cm spacing (13,500 particles), PBF as in the default
// scene, wall particles.
std::string tank(const std::string& method, const std::string& extra) {
    return R"(
name = "tank"
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.6, 0.6]
[particles]
spacing = 0.02
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.6, 0.3]
[solver]
method = ")" + method + R"("
h = 0.02
mu = 0.5
[pbf]
iterations = 8
max_dt = 0.008333   # two steps a frame at least: one 1/60 s step lets a 15-layer column bounce
[boundary]
method = "particles"
)" + extra;
}

/// The free surface away from the body: the mean over the lattice columns near the tank's corners
/// of each column's top particle, plus half a spacing (each particle stands for a cube).
double waterLevel(const Solver& s) {
    const float sp = s.params().spacing;
    constexpr int kCols = 30;  // 0.6 m / 2 cm
    std::vector<float> top(kCols * kCols, -1.0f);
    for (const glm::vec3& x : s.state().position) {
        const int i = std::clamp(static_cast<int>(x.x / sp), 0, kCols - 1), j = std::clamp(static_cast<int>(x.y / sp), 0, kCols - 1);
        const bool corner = (i < 6 || i >= kCols - 6) && (j < 6 || j >= kCols - 6);
        if (corner) top[static_cast<std::size_t>(i + kCols * j)] = std::max(top[static_cast<std::size_t>(i + kCols * j)], x.z);
    }
    double m = 0.0;
    int n = 0;
    for (float t : top)
        if (t >= 0.0f) {
            m += t;
            ++n;
        }
    return m / n + 0.5 * sp;
}

/// Fraction of a body's volume below the water level (a fine lattice over its box).
double submergedFraction(const Solid& b, double level) {
    const glm::vec3 h = b.shape.halfExtents;
    int under = 0, all = 0;
    for (int k = 0; k < 24; ++k)
        for (int j = 0; j < 24; ++j)
            for (int i = 0; i < 24; ++i) {
                const glm::vec3 local = h * (2.0f * (glm::vec3(i, j, k) + 0.5f) / 24.0f - 1.0f);
                ++all;
                under += b.toWorld(local).z < level ? 1 : 0;
            }
    return static_cast<double>(under) / all;
}

struct Floating {
    double fraction = 0.0, bottom = 0.0, tilt = 0.0;
    bool failed = false;
    std::string failure;
};

/// Drops a flat 0.24 x 0.24 x 0.12 m box of `density` onto the water and averages its submerged
/// fraction over the last second of four.
Floating dropBox(const std::string& method, float density) {
    char body[256];
    std::snprintf(body, sizeof body, "[[body]]\nshape = \"box\"\nsize = [0.24, 0.24, 0.12]\ncenter = [0.3, 0.3, 0.38]\ndensity = %g\n",
                  static_cast<double>(density));
    const Scene sc = parseScene(tank(method, body), "float.toml");
    Solver s(sc.setup());
    Floating out;
    int n = 0;
    for (int f = 0; f < 240; ++f) {
        s.advance(1.0 / 60.0);
        if (f < 180) continue;
        const Solid& b = s.solids().at(0);
        out.fraction += submergedFraction(b, waterLevel(s));
        out.bottom += b.position.z - 0.06;
        out.tilt = std::max(out.tilt, static_cast<double>(glm::degrees(glm::angle(b.orientation))));
        ++n;
    }
    out.fraction /= n;
    out.bottom /= n;
    out.failed = s.failed();
    out.failure = s.failure();
    return out;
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

TEST(Bodies, HeavyBoxSinksToTheFloor) {
    const Floating f = dropBox("pbf", 2000.0f);
    ASSERT_FALSE(f.failed) << f.failure;
    // it rests on the floor, one fluid layer's height above it (0.76 spacings: integrateBodies)
    EXPECT_LT(f.bottom, 0.02) << "the box's bottom rests within a spacing of the floor";
    EXPECT_GT(f.bottom, 0.0);
}

