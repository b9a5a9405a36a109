// Play: floating and sinking bodies (Archimedes), the mouse force, emitters and drains, the sloshing
// tank, obstacles that keep the fluid out, and blocks filled to their volume.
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
#include "test_support.hpp"

using namespace sph;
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

namespace {

// A tank at rest for the mouse force: 0.4 x 0.4 x 0.16 m of water at 2 cm spacing.
Scene restingTank(const std::string& extra = "") {
    return parseScene(R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
[particles]
spacing = 0.02
max_count = 20000
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.16]
[solver]
method = "pbf"
h = 0.02
mu = 0.5
[boundary]
method = "particles"
)" + extra,
                      "tank.toml");
}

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

namespace {

/// Peak surface rise at the tank's end walls over `seconds` with the tank shaken at `hz`.
double sloshHeight(float hz, double seconds) {
    char motion[160];
    std::snprintf(motion, sizeof motion, "[motion]\namplitude = 0.004\nfrequency = %g\naxis = [1.0, 0.0, 0.0]\n", static_cast<double>(hz));
    const Scene sc = parseScene(std::string(R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.06, 0.4]
[particles]
spacing = 0.01
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.06, 0.15]
[solver]
method = "pbf"
h = 0.01
mu = 0.1
[pbf]
iterations = 8
max_dt = 0.008333
[boundary]
method = "particles"
)") + motion,
                                "slosh.toml");
    Solver s(sc.setup());
    double peak = 0.0;
    for (int f = 0; f < static_cast<int>(seconds * 60); ++f) {
        s.advance(1.0 / 60.0);
        for (const glm::vec3& x : s.state().position)
            if (x.x < 0.03f || x.x > 0.37f) peak = std::max(peak, static_cast<double>(x.z) + 0.005 - 0.15);
    }
    EXPECT_FALSE(s.failed()) << s.failure();
    return peak;
}

}  // namespace

// A tank shaken at its first sloshing mode, omega^2 = g k tanh(k H) with k = pi / L, sloshes at least
// three times higher than at half that frequency.
TEST(TankMotion, ShakenAtTheFirstModeSloshesThreeTimesHigherThanAtHalfIt) {
    const double L = 0.4, H = 0.15, k = std::acos(-1.0) / L;
    const double f1 = std::sqrt(9.81 * k * std::tanh(k * H)) / (2.0 * std::acos(-1.0));
    const double resonant = sloshHeight(static_cast<float>(f1), 4.0);
    const double half = sloshHeight(static_cast<float>(0.5 * f1), 4.0);
    std::printf("first mode %.3f Hz: rise %.1f mm; at %.3f Hz: %.1f mm\n", f1, 1e3 * resonant, 0.5 * f1, 1e3 * half);
    EXPECT_GT(resonant, 3.0 * half);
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
TEST(Obstacles, NoParticleGetsThroughAThinWallAtFiveMetresPerSecond) {
    for (const std::string method : {"pbf", "dfsph", "wcsph"}) {
        const Scene sc = parseScene(R"(
effects = ["pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.2, 0.2]
[particles]
spacing = 0.02
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.2]
velocity = [5.0, 0.0, 0.0]
[solver]
method = ")" + method + R"("
h = 0.02
B = 50000
mu = 0.1
[boundary]
method = "particles"
[[obstacle]]
shape = "box"
center = [0.4, 0.1, 0.1]
size = [0.006, 0.2, 0.2]
)",
                                    "thin.toml");
        Solver s(sc.setup());
        std::size_t inside = 0, through = 0;
        for (int f = 0; f < 30; ++f) {
            s.advance(1.0 / 60.0);
            for (const glm::vec3& x : s.state().position) {
                inside += s.solids()[0].distance(x) < 0.0f ? 1 : 0;
                through += x.x > 0.4f ? 1 : 0;
            }
        }
        ASSERT_FALSE(s.failed()) << method << ": " << s.failure();
        EXPECT_EQ(inside, 0u) << method;
        EXPECT_EQ(through, 0u) << method;
        EXPECT_GT(s.solidContacts(), 0u) << method << ": the fluid did reach the wall";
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
TEST(Meshes, CubeFromObjHasTheBoxVolumeInertiaAndDistance) {
    const std::string file = testing::TempDir() + "cube.obj";
    {
        std::FILE* f = std::fopen(file.c_str(), "w");
        std::fputs("# unit cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                   "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n",
                   f);
        std::fclose(f);
    }
    const Shape m = meshShape(file, 0.2f, 0.01f);
    EXPECT_NEAR(m.volume(), 0.008, 1e-6);
    Shape box;
    box.halfExtents = glm::vec3(0.1f);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.unitInertia()[a][a], box.unitInertia()[a][a], 1e-5f);
    EXPECT_NEAR(m.distance({0.0f, 0.0f, 0.0f}), -0.1f, 0.01f);
    EXPECT_NEAR(m.distance({0.15f, 0.0f, 0.0f}), 0.05f, 0.01f);
    EXPECT_GT(glm::dot(m.normal({0.09f, 0.0f, 0.0f}), glm::vec3(1, 0, 0)), 0.9f);
    // its wall samples are the box's: 10^3 lattice points minus the interior beyond the layers
    EXPECT_EQ(sampleShape(m, 0.02f, 1).size(), sampleShape(box, 0.02f, 1).size());
}

TEST(Meshes, ShippedModelsLoadAndEncloseVolume) {
    for (const char* name : {"ramp", "pillar", "rock", "boat"}) {
        const std::string file = std::string(SPHDEMO_ASSET_DIR) + "/models/" + name + ".obj";
        const Shape m = meshShape(file, 1.0f, 0.01f);
        EXPECT_GT(m.volume(), 1e-5) << name;
        EXPECT_LT(m.distance({0.0f, 0.0f, 0.0f}), 0.0f) << name << ": the centroid lies inside";
    }
}

TEST(Meshes, BrokenObjFilesAreRefusedWithTheirLine) {
    const std::string file = testing::TempDir() + "broken.obj";
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fputs("v 0 0 0\nv 1 0 0\nf 1 2 7\n", f);
    std::fclose(f);
    try {
        (void)loadObj(file);
        FAIL() << "accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_THAT(e.what(), HasSubstr("broken.obj:3: face index 7 names no vertex"));
    }
}

// Blocks hold the water they are asked to hold.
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
TEST(PlayScene, BadKeysAreRefusedWithTheirAllowedValues) {
    const std::string base = R"(
effects = ["gravity", "pressure"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
[particles]
spacing = 0.02
[solver]
h = 0.02
[boundary]
method = "particles"
)";
    const auto error = [&](const std::string& extra) {
        try {
            (void)parseScene(base + extra, "bad.toml");
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_THAT(error("[[obstacle]]\nshape = \"cone\"\n"), HasSubstr("obstacle.0.shape: 'cone' is not known; allowed: box, sphere, mesh"));
    EXPECT_THAT(error("[[obstacle]]\nshape = \"box\"\nradius = 0.1\n"), HasSubstr("obstacle.0.radius: does not apply to shape = \"box\""));
    EXPECT_THAT(error("[[obstacle]]\nshape = \"mesh\"\nfile = \"nope.obj\"\n"), HasSubstr("obstacle.0.file: nope.obj: cannot read the mesh file"));
    EXPECT_THAT(error("[[obstacle]]\ncolour = 1\n"), HasSubstr("obstacle.0.colour: unknown key; allowed in [obstacle.0]: name, shape"));
    EXPECT_THAT(error("[[body]]\nshape = \"sphere\"\nradius = 0.1\ncenter = [0.05, 0.2, 0.2]\n"),
                HasSubstr("body.0.center: the body reaches"));
    EXPECT_THAT(error("[[body]]\ndensity = 0\n"), HasSubstr("body.0.density: 0 is out of range; allowed: 1 .. 100000 kg/m^3"));
    EXPECT_THAT(error("[[emitter]]\nposition = [2.0, 0.2, 0.2]\n"), HasSubstr("emitter.0.position: [2, 0.2, 0.2] lies outside the domain"));
    EXPECT_THAT(error("[[emitter]]\nposition = [0.2, 0.2, 0.2]\ndirection = [0, 0, 0]\n"), HasSubstr("emitter.0.direction: must not be zero"));
    EXPECT_THAT(error("[[drain]]\nmin = [0.2, 0.2, 0.2]\nmax = [0.1, 0.3, 0.3]\n"), HasSubstr("drain.0.max: must exceed drain.0.min"));
    EXPECT_THAT(error("[motion]\nfrequency = 100\n"), HasSubstr("motion.frequency: 100 is out of range; allowed: 0 .. 50 Hz"));
    EXPECT_THAT(error("[[obstacle]]\npath = [[0, 0.1, 0.1, 0.1], [0, 0.2, 0.2, 0.2]]\n"), HasSubstr("obstacle.0.path: must be a list of [t, x, y, z] waypoints"));
    const std::string clamp = R"(
effects = ["gravity", "pressure"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, 0.4, 0.4]
[solver]
h = 0.02
[particles]
spacing = 0.02
[[obstacle]]
)";
    try {
        (void)parseScene(clamp, "clamp.toml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), HasSubstr("allowed only with boundary.method = \"particles\""));
    }
    // inputs that would never finish are refused before any work (found by the fuzzer's kind of input)
    EXPECT_THAT(error("[[obstacle]]\nshape = \"sphere\"\nradius = 60\n"), HasSubstr("lattice points at spacing 0.02 m; allowed: at most 8000000"));
    try {
        std::string fine = base;
        fine.replace(fine.find("spacing = 0.02"), 14, "spacing = 0.005");
        (void)parseScene(fine + "[[emitter]]\nposition = [0.2, 0.2, 0.2]\nradius = 1.0\n", "wide.toml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), HasSubstr("emitter.0.radius: 1 m is 200 spacings; allowed: at most 100 spacings"));
    }
    // --set reaches the lists of tables too
    const Scene s = parseScene(base + "[[obstacle]]\nshape = \"sphere\"\nradius = 0.05\n", "ok.toml", {"obstacle.0.radius=0.08"});
    EXPECT_FLOAT_EQ(s.obstacles[0].shape.radius, 0.08f);
    try {
        (void)parseScene(base, "ok.toml", {"body.0.density=3"});
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), HasSubstr("there is no body '0'; the scene has 0"));
    }
}

TEST(PlayScene, MessagesStayOnOneLineAndHugeBlocksAreCountedNotWrapped) {
    try {
        (void)parseScene("effects = [\"gravity\"]\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nflag = tru\ne\n", "nl.toml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        EXPECT_THAT(e.what(), HasSubstr("nl.toml:5"));
    }
    try {  // 1e7^3 lattice points: counted in double, refused by max_count (it used to wrap around 64 bits)
        (void)parseScene("effects = [\"gravity\"]\n[domain]\nmin = [0, 0, 0]\nmax = [1000, 1000, 1000]\n[particles]\nspacing = 0.0001\n"
                         "[solver]\nh = 0.0001\n[[fluid]]\nmin = [0, 0, 0]\nmax = [1000, 1000, 1000]\n",
                         "huge.toml");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_THAT(e.what(), ::testing::AnyOf(HasSubstr("particles.max_count"), HasSubstr("cells")));
    }
}

TEST(PlayScene, FluidIsNotFilledWhereASolidStands) {
    const Scene s = restingTank(R"(
[[obstacle]]
shape = "box"
size = [0.1, 0.1, 0.1]
center = [0.2, 0.2, 0.05]
)");
    const SolverSetup su = s.setup();
    EXPECT_LT(su.positions.size(), s.particleCount());
    for (const glm::vec3& x : su.positions) EXPECT_GE(su.solids[0].distance(x), 0.01f - 1e-5f);
}

// Each play scene runs 2 s within the hard-case invariants: finite, inside the domain, no fluid
// particle inside an obstacle or a body, the particle budget respected.
class PlayScenes : public ::testing::TestWithParam<std::string> {};

TEST_P(PlayScenes, TwoSecondsKeepTheInvariants) {
    const Scene sc = test::shippedScene(GetParam());
    Solver s(sc.setup());
    const Box& d = s.domain();
    for (int f = 0; f < 120; ++f) {
        s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed()) << "frame " << f << ": " << s.failure();
        ASSERT_LE(s.state().size(), sc.maxParticles);
        for (const glm::vec3& x : s.state().position) {
            ASSERT_TRUE(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)) << "frame " << f;
            ASSERT_TRUE(d.contains(x)) << "frame " << f << ": " << x.x << " " << x.y << " " << x.z;
            for (const Solid& k : s.solids()) ASSERT_GE(k.distance(x), 0.0f) << "frame " << f << ": a particle inside " << k.name;
        }
        for (const Solid& k : s.solids()) {
            ASSERT_TRUE(std::isfinite(k.position.x) && std::isfinite(k.position.z)) << k.name;
            ASSERT_TRUE(d.contains(k.position)) << k.name;
        }
    }
    EXPECT_LT(measure(s).maxSpeedMps, 10.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, PlayScenes, ::testing::Values("fountain", "ball_drop", "obstacle_dam", "slosh"));
