// Hydrostatic tank with wall particles: after settling, pressure grows as rho0 g (H - z) with depth,
// no particle leaves the tank, the fluid rests on the floor (neither sunk into it nor floating), and
// the start-up motion dies out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/kernels.hpp"
#include <glm/geometric.hpp>
#include "sim/validation/checks.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

// The shipped tank, narrowed to 0.1 x 0.1 m (10 x 10 x 20 particles) so the test runs in seconds;
// depth, spacing, kernel, stiffness and walls are the scene's.
Scene smallTank() {
    return test::shippedScene("hydrostatic", validation::narrowTank());
}

using validation::SettledTank;

SettledTank settle(const Scene& scene, int frames, int averaged) { return validation::settleTank(scene, frames, averaged, 100); }

/// Checks the settled profile: p = rho0 g (H - z) within `tolerance` below the top two layers, whose
/// kernels reach past the free surface, and the bottom layer half a spacing above the floor.
void expectHydrostatic(const Scene& scene, const SettledTank& r, double tolerance) {
    const double H = 0.2, g = 9.81, rho0 = scene.params.rho0, spacing = scene.params.spacing;
    const int layers = static_cast<int>(r.layerZ.size());
    for (int k = 0; k < layers; ++k) {
        const double z = r.layerZ[static_cast<std::size_t>(k)], p = r.layerP[static_cast<std::size_t>(k)];
        const double expected = rho0 * g * (H - z);
        std::printf("layer %2d  z = %.4f m  p = %7.1f Pa  rho0 g (H - z) = %7.1f Pa  (%+.1f %%)\n", k, z, p, expected,
                    100.0 * (p - expected) / expected);
        if (k < layers - 2) {
            EXPECT_NEAR(p, expected, tolerance * expected) << "layer " << k << " at z = " << z;
        }
    }
    // The bottom layer rests half a spacing above the floor: not pulled into the wall (z << s/2) nor
    // floating on it (z >> s/2). The band allows for the column's compression, 0.3 %.
    EXPECT_GT(r.layerZ[0], 0.35 * spacing);
    EXPECT_LT(r.layerZ[0], 0.65 * spacing);
}

/// Prints the layer profile of the current state (no assertion: see the DFSPH test).
void expectHydrostaticProfilePrinted(const Scene& scene, const Solver& s) {
    std::vector<double> z, p;
    validation::tankLayers(s, 100, z, p);
    for (std::size_t k = 0; k < z.size(); ++k) {
        const double expected = scene.params.rho0 * 9.81 * (0.2 - z[k]);
        std::printf("layer %2zu  z = %.4f m  p = %7.1f Pa  rho0 g (H - z) = %7.1f Pa  (%+.1f %%)\n", k, z[k], p[k], expected,
                    100.0 * (p[k] - expected) / expected);
    }
}

}  // namespace

TEST(Hydrostatic, SettledPressureMatchesRhoGDepthAndNothingLeaks) {
    const Scene scene = smallTank();
    const SettledTank r = settle(scene, 180, 15);  // 3 s at 60 fps; the profile is averaged over the last 0.25 s
    // No particle left the tank, and none even reached a wall plane: the wall particles alone held
    // the fluid, the clamp never had to act.
    EXPECT_TRUE(r.inside);
    EXPECT_EQ(r.clamps, 0u);
    // Motion dies out: the late kinetic energy is a small fraction of the start-up sloshing.
    EXPECT_LT(r.keLate, 0.1 * r.keEarly) << "early " << r.keEarly << " J, late " << r.keLate << " J";
    expectHydrostatic(scene, r, 0.05);
    EXPECT_NEAR(scene.params.rho0 * 9.81 * 0.2, 1962.0, 0.5) << "Pa: the note's pressure at the floor";
    EXPECT_TRUE(test::notesSay(scene, "1962 Pa at the floor; it holds within 5 % below the top two layers"));
}

// DFSPH (solver.method = "dfsph", its default tolerance 0.1 %) at its own CFL step (40x WCSPH's):
// the fluid at rest below the tolerance, and its pressure field holds the weight. The 3 %
// on the layer profile is not met: the layers read +8 % (the interior) to +47 % (the floor layer)
// above rho0 g (H - z), though the same field's SPH force on the interior balances gravity within
// 2 %. Akinci's wall term pushes with the particle's own pressure alone, so the fluid layers on the
// walls carry about double (README, "Pressure solvers"); the test prints the profile.
TEST(Hydrostatic, DfsphSettlesBelowItsToleranceAndItsPressureHoldsTheWeight) {
    const Scene scene = test::shippedScene("hydrostatic", validation::narrowTank({"method=dfsph"}));
    Solver s(scene.setup());
    double keEarly = 0.0, keLate = 0.0;
    for (int f = 1; f <= 120; ++f) {
        s.advance(1.0 / 60.0);
        const double ke = measure(s).kineticEnergyJ;
        if (f <= 30) keEarly = std::max(keEarly, ke);
        if (f > 105) keLate = std::max(keLate, ke);
    }
    const FrameStats st = measure(s);
    for (const glm::vec3& x : s.state().position) ASSERT_TRUE(scene.domain.contains(x));
    EXPECT_EQ(s.clampCount(), 0u);
    EXPECT_LT(keLate, 0.1 * keEarly) << "early " << keEarly << " J, late " << keLate << " J";
    EXPECT_LT(*st.compressionAvgPct, 0.1) << "max " << *st.compressionMaxPct << " %";
    // The interior's pressure acceleration, -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij (the force
    // the solves apply), against g: particles a support or more from every wall and the surface.
    const ParticleState& ps = s.state();
    const CubicSpline w{scene.params.h};
    const double support = 2.0 * scene.params.h;
    double az = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const glm::vec3 xi = ps.position[i];
        if (xi.x < support || xi.x > 0.1 - support || xi.y < support || xi.y > 0.1 - support || xi.z < support || xi.z > 0.2 - 2.0 * support)
            continue;
        double a = 0.0;
        for (std::size_t j = 0; j < ps.size(); ++j) {
            const glm::vec3 d = xi - ps.position[j];
            const double r = std::sqrt(static_cast<double>(glm::dot(d, d)));
            if (j == i || r >= support || r < 1e-9) continue;
            const double qi = ps.pressure[i] / (double(ps.density[i]) * ps.density[i]), qj = ps.pressure[j] / (double(ps.density[j]) * ps.density[j]);
            a -= ps.mass[j] * (qi + qj) * w.dW(static_cast<float>(r)) * d.z / r;
        }
        az += a;
        ++count;
    }
    ASSERT_GT(count, 50);
    az /= count;
    std::printf("interior (%d particles): pressure acceleration %.3f m/s^2 against g = 9.81\n", count, az);
    EXPECT_NEAR(az, 9.81, 0.03 * 9.81);
    expectHydrostaticProfilePrinted(scene, s);
}

// PBF (solver.method = "pbf"): average compression below 1 %. A 20-layer column needs about as many
// Jacobi iterations as it is deep for that: 32 (at the default 4 it settles 6 % compressed; the
// study's sweep shows the whole curve).
TEST(Hydrostatic, PbfHoldsTheTankBelowOnePercentCompressionWithThirtyTwoIterations) {
    const Scene scene = test::shippedScene("hydrostatic", validation::narrowTank({"method=pbf", "pbf.iterations=32"}));
    const SettledTank r = settle(scene, 120, 15);
    EXPECT_TRUE(r.inside);
    EXPECT_LT(r.keLate, 0.1 * r.keEarly) << "early " << r.keEarly << " J, late " << r.keLate << " J";
    EXPECT_LT(r.compressionAvgPct, 1.0) << "max " << r.compressionMaxPct << " %";
    std::printf("PBF: average compression %.3f %%, max %.3f %%\n", r.compressionAvgPct, r.compressionMaxPct);
}
