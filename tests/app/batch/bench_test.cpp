// sphdemo bench's fit: the wall time per simulated second as a power of the particle count, and the
// count where it reaches real time.
#include <cmath>

#include <gtest/gtest.h>

#include "app/batch/bench.hpp"

using namespace sph::app;

TEST(Bench, TheFitRecoversAPowerLawAndItsRealTimeCount) {
    // cost = (N / 20000)^(4/3): real time at 20,000 particles
    std::vector<BenchPoint> points;
    for (const double n : {2880.0, 5760.0, 11520.0}) points.push_back({.particles = n, .wallPerSimS = std::pow(n / 20000.0, 4.0 / 3.0)});
    const auto fit = fitRealTime(points);
    ASSERT_TRUE(fit.has_value());
    EXPECT_NEAR(fit->exponent, 4.0 / 3.0, 1e-9);
    EXPECT_NEAR(fit->particles, 20000.0, 1e-6);
    // noise about the law moves the answer by its size, not more
    points[0].wallPerSimS *= 1.1;
    points[2].wallPerSimS *= 0.95;
    const auto noisy = fitRealTime(points);
    ASSERT_TRUE(noisy.has_value());
    EXPECT_NEAR(noisy->particles, 20000.0, 0.15 * 20000.0);
}

TEST(Bench, TheFitRefusesWhatSaysNothing) {
    EXPECT_FALSE(fitRealTime({}).has_value());
    EXPECT_FALSE(fitRealTime({{.particles = 5760.0, .wallPerSimS = 0.5}}).has_value()) << "one point";
    // a cost that does not grow with the count (a run too short to time)
    EXPECT_FALSE(fitRealTime({{.particles = 2880.0, .wallPerSimS = 0.5}, {.particles = 5760.0, .wallPerSimS = 0.5}}).has_value());
    EXPECT_FALSE(fitRealTime({{.particles = 5760.0, .wallPerSimS = 0.4}, {.particles = 5760.0, .wallPerSimS = 0.5}}).has_value())
        << "one count twice";
}
