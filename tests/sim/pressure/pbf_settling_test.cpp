// PBF that settles (issue 24, part 3): with pbf.tolerance_pct the projection iterates until the
// average compression is below it (pbf.iterations the cap), so the compression a tank at rest shows
// is a setting, not a function of its depth; pbf.warm_start begins each projection from half the last
// step's multipliers, which saves iterations and keeps the tank at rest. The same bytes for one and
// two threads.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

/// A tank 0.2 x 0.2 m filled `layers` particles deep at 2 cm (h = 1 spacing, PBF, wall particles).
std::string tankScene(int layers) {
    char b[1024];
    std::snprintf(b, sizeof b, R"(
effects = ["gravity", "pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.8]
[particles]
spacing = 0.02
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, %g]
[solver]
method = "pbf"
h = 0.02
mu = 1.0
[boundary]
method = "particles"
)",
                  0.02 * layers);
    return b;
}

struct Settled {
    double compressionPct = 0.0;  ///< average compression, mean over the last half second's frames
    double iterationsPerStep = 0.0;
    double maxSpeed = 0.0;        ///< at the end
    int cappedSteps = 0;
    bool failed = false;
};

Settled settle(const std::string& scene, const std::vector<std::string>& overrides, double seconds) {
    Solver s(parseScene(scene, "tank", overrides).setup());
    Settled o;
    const int frames = static_cast<int>(seconds * 60.0), last = frames - 30;
    double sum = 0.0;
    for (int f = 0; f < frames; ++f) {
        s.advance(1.0 / 60.0);
        if (s.failed()) {
            o.failed = true;
            return o;
        }
        if (f >= last) sum += measure(s).compressionAvgPct.value_or(-1.0);
    }
    o.compressionPct = sum / 30.0;
    o.iterationsPerStep = static_cast<double>(s.solveTotals().iterations) / s.timedSteps();
    o.maxSpeed = measure(s).maxSpeedMps;
    o.cappedSteps = s.solveTotals().cappedSteps;
    return o;
}

}  // namespace

// At 15 and 30 layers the tolerance holds the tank at 1 % whatever its depth, without reaching the
// cap; the fixed count (4, PBF's default) leaves the same tank many times more compressed (measured:
// 26-29 % at 15 layers, where a frame is one step of 1/60 s).
TEST(PbfSettling, ATankAtRestStaysWithinTheToleranceAtFifteenAndThirtyLayers) {
    for (const int layers : {15, 30}) {
        const Settled tol = settle(tankScene(layers), {"pbf.tolerance_pct=1", "pbf.iterations=400"}, 2.0);
        ASSERT_FALSE(tol.failed);
        std::printf("%d layers, tolerance 1 %%: %.3f %% average compression, %.1f iterations a step, %.3g m/s at the end\n", layers,
                    tol.compressionPct, tol.iterationsPerStep, tol.maxSpeed);
        EXPECT_LE(tol.compressionPct, 1.0) << layers << " layers";
        EXPECT_EQ(tol.cappedSteps, 0) << layers << " layers: the cap was reached";
        EXPECT_LT(tol.maxSpeed, 0.1) << layers << " layers: at rest";
    }
    const Settled fixed = settle(tankScene(15), {"pbf.iterations=4"}, 2.0);
    ASSERT_FALSE(fixed.failed);
    std::printf("15 layers, 4 iterations: %.3f %% average compression\n", fixed.compressionPct);
    EXPECT_GT(fixed.compressionPct, 5.0) << "without the tolerance the count, not a setting, decides";
}

// Half the last step's multipliers as the start saves iterations (measured 162 -> 92 a step at 30
// layers) and the tank stays at rest; the tolerance still holds.
TEST(PbfSettling, TheWarmStartSavesIterationsAndKeepsTheTankAtRest) {
    const Settled cold = settle(tankScene(30), {"pbf.tolerance_pct=1", "pbf.iterations=400"}, 1.5);
    const Settled warm = settle(tankScene(30), {"pbf.tolerance_pct=1", "pbf.iterations=400", "pbf.warm_start=true"}, 1.5);
    ASSERT_FALSE(cold.failed);
    ASSERT_FALSE(warm.failed);
    std::printf("30 layers at 1 %%: %.1f iterations a step cold, %.1f warm; %.3f / %.3f %%; %.3g / %.3g m/s\n", cold.iterationsPerStep,
                warm.iterationsPerStep, cold.compressionPct, warm.compressionPct, cold.maxSpeed, warm.maxSpeed);
    EXPECT_LT(warm.iterationsPerStep, 0.75 * cold.iterationsPerStep);
    EXPECT_LE(warm.compressionPct, 1.0);
    EXPECT_LT(warm.maxSpeed, 0.1);
}

// splash as shipped after its collision has settled (its last second of eight): at its 1 % with the warm
// start the water holds its volume (measured 0.97 %), where the 8 fixed iterations it once had left
// 4.25 %; its note says so.
TEST(PbfSettling, SplashAtRestHoldsTheTolerance) {
    const Scene scene = test::shippedScene("splash");
    EXPECT_EQ(scene.params.pbf.tolerancePct, 1.0f);
    EXPECT_TRUE(scene.params.pbf.warmStart);
    EXPECT_TRUE(test::notesSay(scene, "Settled, the water holds its volume within 1 % (its PBF tolerance)"));
    Solver s(scene.setup());
    double sum = 0.0;
    for (int f = 0; f < 480; ++f) {
        s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed()) << s.failure();
        if (f >= 420) sum += measure(s).compressionAvgPct.value_or(-1.0);
    }
    std::printf("splash, last second: %.3f %% average compression, %.1f iterations a step\n", sum / 60.0,
                static_cast<double>(s.solveTotals().iterations) / s.timedSteps());
    EXPECT_LE(sum / 60.0, 1.0);
    EXPECT_EQ(s.solveTotals().cappedSteps, 0);
}

// The stopping test sums serially: one and two threads take the same iterations and give the same bytes.
TEST(PbfSettling, RunsAreBitIdenticalForOneAndTwoThreads) {
    std::vector<glm::vec3> x[2];
    for (int t = 0; t < 2; ++t) {
        omp_set_num_threads(t + 1);
        Solver s(test::shippedScene("splash", {"pbf.tolerance_pct=0.5", "pbf.warm_start=true"}).setup());
        for (int f = 0; f < 30; ++f) s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed());
        x[t] = s.state().position;
    }
    omp_set_num_threads(omp_get_num_procs());
    ASSERT_EQ(x[0].size(), x[1].size());
    EXPECT_EQ(std::memcmp(x[0].data(), x[1].data(), x[0].size() * sizeof(glm::vec3)), 0);
}
