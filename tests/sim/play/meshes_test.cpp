// Mesh shapes: OBJ loading, their distance fields, volumes and samples.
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
