// Free fall: with gravity as the only effect every particle follows z0 - g t^2 / 2, and no pairwise
// stage runs or allocates anything.
#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "support/sim_support.hpp"

using namespace sph;

TEST(FreeFall, MeanHeightFollowsZ0MinusHalfGTSquared) {
    Solver s(test::shippedScene("free_fall").setup());
    const double z0 = measure(s).meanHeightM;
    const double g = 9.81;
    for (int frame = 1; frame <= 30; ++frame) {  // 0.5 s at 60 fps, before the block reaches the floor
        s.advance(1.0 / 60.0);
        const double t = frame / 60.0;
        const double expected = z0 - 0.5 * g * t * t;
        // 0.5 % of the height: symplectic Euler lags the exact curve by g t dt / 2 = 1.2 mm at
        // t = 0.5 s with dt = 0.5 ms, 0.2 % of the 0.57 m height left; float rounding is far smaller.
        EXPECT_NEAR(measure(s).meanHeightM, expected, 0.005 * expected) << "t = " << t;
    }
    EXPECT_EQ(s.clampCount(), 0u);
}

TEST(FreeFall, GravityOnlySceneRunsNoNeighbourSearchDensityOrPressure) {
    Solver s(test::shippedScene("free_fall").setup());
    s.advance(0.1);
    EXPECT_EQ(s.stages(), (std::vector<Stage>{stageOf(Effect::Gravity), Stage::Integrate, Stage::Boundary}));
    EXPECT_FALSE(s.runs(Stage::Neighbors));
    EXPECT_FALSE(s.runs(Stage::Density));
    EXPECT_FALSE(s.runs(stageOf(Effect::Pressure)));
    // ...and the arrays those stages would fill were never allocated, nor was their time spent.
    EXPECT_TRUE(s.state().density.empty());
    EXPECT_TRUE(s.state().pressure.empty());
    EXPECT_TRUE(s.state().neighbors.empty());
    EXPECT_EQ(s.stageMs(Stage::Neighbors), 0.0);
    EXPECT_EQ(s.stageMs(Stage::Density), 0.0);
    EXPECT_FALSE(measure(s).densityErrAvgPct.has_value());
}

// Effects switched off live (the panel's toggles) free their stages' arrays and cost nothing; switched
// back on, the stages allocate again and run from the particles' current state.
TEST(FreeFall, EffectsToggledLiveFreeAndReallocateTheirStages) {
    Solver s(test::shippedScene("hydrostatic").setup());
    s.advance(0.01);
    ASSERT_FALSE(s.state().pressure.empty());
    const glm::vec3 p0 = s.state().position[0];
    s.setEffects({Effect::Gravity});
    EXPECT_TRUE(s.state().density.empty());
    EXPECT_TRUE(s.state().pressure.empty());
    EXPECT_TRUE(s.state().neighbors.empty());
    EXPECT_EQ(s.boundary(), nullptr) << "wall particles act only through neighbour stages";
    s.resetTimers();
    s.advance(0.01);
    EXPECT_EQ(s.stageMs(Stage::Neighbors), 0.0);
    EXPECT_EQ(s.stageMs(stageOf(Effect::Pressure)), 0.0);
    EXPECT_LT(s.state().position[0].z, p0.z + 1e-6f) << "the particles kept their state and fall";
    s.setEffects({Effect::Gravity, Effect::Pressure, Effect::Viscosity});
    EXPECT_EQ(s.state().pressure.size(), s.state().size());
    EXPECT_NE(s.boundary(), nullptr);
    s.advance(0.01);
    EXPECT_GT(s.stageMs(stageOf(Effect::Pressure)), 0.0);
    EXPECT_TRUE(measure(s).densityErrAvgPct.has_value());
}
