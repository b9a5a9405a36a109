// Hydrostatic tank with wall particles: after settling, pressure grows as rho0 g (H - z) with depth,
// no particle leaves the tank, the fluid rests on the floor (neither sunk into it nor floating), and
// the start-up motion dies out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "test_support.hpp"

using namespace sph;

namespace {

// The shipped tank, narrowed to 0.1 x 0.1 m (10 x 10 x 20 particles) so the test runs in seconds;
// depth, spacing, kernel, stiffness and walls are the scene's.
Scene smallTank() {
    return test::shippedScene("hydrostatic", {"domain.max=[0.1, 0.1, 0.3]", "fluid.0.max=[0.1, 0.1, 0.2]"});
}

/// 1-D cubic spline weight (unnormalised; only ratios are used).
double spline1d(double d, double h) {
    const double q = std::abs(d) / h;
    if (q < 1.0) return 2.0 / 3.0 - q * q + 0.5 * q * q * q;
    if (q < 2.0) return (2.0 - q) * (2.0 - q) * (2.0 - q) / 6.0;
    return 0.0;
}

}  // namespace

TEST(Hydrostatic, SettledPressureMatchesRhoGDepthAndNothingLeaks) {
    const Scene scene = smallTank();
    Solver s(scene.setup());
    const double H = 0.2, g = 9.81, rho0 = scene.params.rho0, spacing = scene.params.spacing, h = scene.params.h;
    constexpr int kLayers = 20, kPerLayer = 100;  // 10 x 10 particles per layer
    double keEarly = 0.0, keLate = 0.0;
    const int frames = 180, averaged = 15;  // 3 s at 60 fps; the profile is averaged over the last 0.25 s
    std::vector<double> layerZ(kLayers, 0.0), layerP(kLayers, 0.0);
    for (int f = 1; f <= frames; ++f) {
        s.advance(1.0 / 60.0);
        const double ke = measure(s).kineticEnergyJ;
        if (f <= 30) keEarly = std::max(keEarly, ke);
        if (f <= frames - averaged) continue;
        keLate = std::max(keLate, ke);
        // Particle layers: the 100 lowest particles, the next 100, ... Each layer's pressure is the SPH
        // estimate at its mean height, p(z) = sum_j p_j w(z - z_j) / sum_j w(z - z_j), with the
        // scene's kernel along z: particle pressures carry noise at the particle scale (near the
        // surface the top rows interleave and neighbouring rows swing +-15 % in opposite directions),
        // the pressure field is their kernel average.
        const ParticleState& st = s.state();
        std::vector<std::size_t> byZ(st.size());
        for (std::size_t i = 0; i < byZ.size(); ++i) byZ[i] = i;
        std::sort(byZ.begin(), byZ.end(), [&](std::size_t a, std::size_t b) {
            return st.position[a].z < st.position[b].z || (st.position[a].z == st.position[b].z && st.id[a] < st.id[b]);
        });
        for (int k = 0; k < kLayers; ++k) {
            double z = 0.0;
            for (int m = 0; m < kPerLayer; ++m) z += st.position[byZ[static_cast<std::size_t>(k * kPerLayer + m)]].z;
            z /= kPerLayer;
            double num = 0.0, den = 0.0;
            for (std::size_t i = 0; i < st.size(); ++i) {
                const double w = spline1d(z - st.position[i].z, h);
                num += w * st.pressure[i];
                den += w;
            }
            layerZ[static_cast<std::size_t>(k)] += z / averaged;
            layerP[static_cast<std::size_t>(k)] += num / den / averaged;
        }
    }

    // No particle left the tank, and none even reached a wall plane: the wall particles alone held
    // the fluid, the clamp never had to act.
    for (const glm::vec3& x : s.state().position) ASSERT_TRUE(scene.domain.contains(x));
    EXPECT_EQ(s.clampCount(), 0u);

    // Motion dies out: the late kinetic energy is a small fraction of the start-up sloshing.
    EXPECT_LT(keLate, 0.1 * keEarly) << "early " << keEarly << " J, late " << keLate << " J";

    for (int k = 0; k < kLayers; ++k) {
        const double z = layerZ[static_cast<std::size_t>(k)], p = layerP[static_cast<std::size_t>(k)];
        const double expected = rho0 * g * (H - z);
        std::printf("layer %2d  z = %.4f m  p = %7.1f Pa  rho0 g (H - z) = %7.1f Pa  (%+.1f %%)\n", k, z, p, expected,
                    100.0 * (p - expected) / expected);
        // Within 5 % below the top two layers, whose kernels reach past the free surface.
        if (k < kLayers - 2) {
            EXPECT_NEAR(p, expected, 0.05 * expected) << "layer " << k << " at z = " << z;
        }
    }

    // The bottom layer rests half a spacing above the floor: not pulled into the wall (z << s/2) nor
    // floating on it (z >> s/2). The band allows for the column's compression, 0.3 %.
    EXPECT_GT(layerZ[0], 0.35 * spacing);
    EXPECT_LT(layerZ[0], 0.65 * spacing);
}
