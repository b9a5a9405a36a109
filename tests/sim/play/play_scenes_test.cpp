// The play scenes: every element of the shipped scenes runs and keeps its invariants.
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

