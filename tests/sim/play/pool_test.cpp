// The pool (issue 24): a game-scale scene of 30,000-35,000 particles whose paddle drives waves up a
// beach, with two floating boxes, that holds its volume (PBF iterated to its tolerance) and stays
// stable. Its speed is a benchmark figure (docs/performance.md), not asserted here.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/solver.hpp"
#include "support/sim_support.hpp"

using namespace sph;

TEST(Pool, PaddleWavesRunUpTheBeachWhileTheBasinHoldsItsVolumeAndTheBoxesFloat) {
    const Scene scene = test::shippedScene("pool");
    Solver s(scene.setup());
    const std::size_t n = s.state().size();
    EXPECT_GE(n, 30000u);
    EXPECT_LE(n, 35000u);
    // the still water's shore line on the ramp: its top rises from the floor at x = 0.45 m by tan 17 deg
    const float still = 0.27f, shore = 0.45f + still / std::tan(17.0f * 3.14159265f / 180.0f);
    double compression = 0.0;
    float runUp = 0.0f, lowestBox = 1.0f, highestBox = 0.0f;
    const int frames = 240;
    for (int f = 1; f <= frames; ++f) {
        s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed()) << s.failure();
        const FrameStats st = measure(s);
        compression += st.compressionAvgPct.value_or(100.0);
        for (std::size_t i = 0; i < s.state().size(); ++i) {
            const glm::vec3 x = s.state().position[i];
            ASSERT_TRUE(std::isfinite(x.x + x.y + x.z)) << "frame " << f;
            ASSERT_TRUE(s.domain().contains(x)) << "frame " << f;
            if (f > 60) runUp = std::max(runUp, x.x - shore);  // after the first wave has crossed
        }
        for (const Solid& b : s.solids())
            if (b.body && f > 60) {
                lowestBox = std::min(lowestBox, b.position.z);
                highestBox = std::max(highestBox, b.position.z);
            }
    }
    compression /= frames;
    std::printf("pool: %zu particles, %.3f %% average compression over 4 s, run-up %.3f m past the still shore line (x = %.2f m), "
                "the boxes' centres between z = %.3f and %.3f m\n",
                n, compression, runUp, shore, lowestBox, highestBox);
    EXPECT_LE(compression, 2.0) << "the issue's bound for the pool";
    EXPECT_GT(runUp, 0.1f) << "the waves climb the beach";
    EXPECT_GT(lowestBox, still - 0.12f) << "a box sank";
    EXPECT_LT(highestBox, still + 0.12f) << "a box was thrown";
}
