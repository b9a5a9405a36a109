// The pool (issue 24): a game-scale scene of 30,000-35,000 particles whose paddle drives waves up a
// beach, with two floating boxes, that holds its volume (PBF iterated to its tolerance) and stays
// stable, and whose waves travel at the speed linear theory gives their period. Its speed is a benchmark
// figure (docs/performance.md), not asserted here.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/solver.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

/// Linear waves' phase speed sqrt(g tanh(k H) / k) for a period in water `depth` deep: the k of
/// omega^2 = g k tanh(k H), by bisection (the left side grows with k).
double linearWaveSpeed(double periodS, double depthM) {
    const double omega = 2.0 * std::numbers::pi / periodS, g = 9.81;
    double lo = 1e-3, hi = 100.0;
    for (int i = 0; i < 100; ++i) {
        const double k = 0.5 * (lo + hi);
        (g * k * std::tanh(k * depthM) < omega * omega ? lo : hi) = k;
    }
    return omega / lo;
}

}  // namespace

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
    // The first crest's passage at two stations 1.2 m apart on the flat floor, in a strip (0.4 < y <
    // 0.7 m) that the boxes do not reach: the frame where the top particle there is highest, between
    // 0.2 s and 2 s (the second crest comes 1.6 s after the first).
    const std::array<float, 2> station{-1.0f, 0.2f};
    std::array<float, 2> crest{0.0f, 0.0f};
    std::array<int, 2> crestFrame{0, 0};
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
            if (f < 12 || f > 120 || x.y < 0.4f || x.y > 0.7f) continue;
            for (std::size_t k = 0; k < station.size(); ++k)
                if (std::abs(x.x - station[k]) < 0.03f && x.z > crest[k]) {
                    crest[k] = x.z;
                    crestFrame[k] = f;
                }
        }
        for (const Solid& b : s.solids())
            if (b.body && f > 60) {
                lowestBox = std::min(lowestBox, b.position.z);
                highestBox = std::max(highestBox, b.position.z);
            }
    }
    compression /= frames;
    const double speed = (station[1] - station[0]) * 60.0 / (crestFrame[1] - crestFrame[0]);
    const double linear = linearWaveSpeed(1.6, still);
    std::printf("pool: %zu particles, %.3f %% average compression over 4 s, run-up %.3f m past the still shore line (x = %.2f m), "
                "the boxes' centres between z = %.3f and %.3f m; the first crest crossed x = %.1f to %.1f m at %.2f m/s "
                "(frames %d to %d, %.3f and %.3f m high), linear theory %.2f m/s\n",
                n, compression, runUp, shore, lowestBox, highestBox, station[0], station[1], speed, crestFrame[0], crestFrame[1],
                crest[0], crest[1], linear);
    EXPECT_LE(compression, 2.0) << "the issue's bound for the pool";
    EXPECT_GT(runUp, 0.1f) << "the waves climb the beach";
    EXPECT_GT(lowestBox, still - 0.12f) << "a box sank";
    EXPECT_LT(highestBox, still + 0.12f) << "a box was thrown";
    // The note's figure: the paddle's waves (its 1.6 s period) cross the pool at linear theory's speed.
    EXPECT_NEAR(linear, 1.51, 0.005) << "m/s: the note's linear speed";
    EXPECT_NEAR(speed, linear, 0.10 * linear) << "m/s: the first crest's speed";
    EXPECT_TRUE(test::notesSay(scene, "cross the pool at 1.5 m/s (within 10 %)")) << "the note states the speed this test checks";
}
