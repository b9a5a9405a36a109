// Surface tension and adhesion (Akinci, Akinci & Teschner 2013): a drop oscillates at Rayleigh's
// frequency for the sigma the scene states (the calibration), its oscillation dies at the order of
// Lamb's viscous rate, an elongated block becomes a sphere without compressing, with every pressure
// solver, and adhesion spreads a drop on the floor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "sim/validation/capillary.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

/// Smallest over largest eigenvalue of the cloud's inertia tensor (1 for a sphere and for a cube).
double inertiaRatio(const ParticleState& st) {
    glm::dvec3 c(0.0);
    for (const glm::vec3& x : st.position) c += glm::dvec3(x);
    c /= static_cast<double>(st.size());
    double I[3][3] = {};
    for (const glm::vec3& x : st.position) {
        const glm::dvec3 d = glm::dvec3(x) - c;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) I[a][b] += (a == b ? glm::dot(d, d) : 0.0) - d[a] * d[b];
    }
    // the eigenvalues of a symmetric 3x3 matrix in closed form (Smith 1961)
    const double q = (I[0][0] + I[1][1] + I[2][2]) / 3.0;
    const double p1 = I[0][1] * I[0][1] + I[0][2] * I[0][2] + I[1][2] * I[1][2];
    const double p2 = (I[0][0] - q) * (I[0][0] - q) + (I[1][1] - q) * (I[1][1] - q) + (I[2][2] - q) * (I[2][2] - q) + 2.0 * p1;
    const double p = std::sqrt(p2 / 6.0);
    if (p < 1e-15) return 1.0;
    double B[3][3];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) B[a][b] = (I[a][b] - (a == b ? q : 0.0)) / p;
    const double det = B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) - B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
                       B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]);
    const double phi = std::acos(std::clamp(det / 2.0, -1.0, 1.0)) / 3.0;
    return (q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0)) / (q + 2.0 * p * std::cos(phi));
}

/// The mean density of the particles within half the equivalent radius of the centre.
double interiorDensity(const ParticleState& st) {
    glm::dvec3 c(0.0);
    for (const glm::vec3& x : st.position) c += glm::dvec3(x);
    c /= static_cast<double>(st.size());
    double r2 = 0.0;
    for (const glm::vec3& x : st.position) r2 += glm::dot(glm::dvec3(x) - c, glm::dvec3(x) - c);
    const double radius = std::sqrt(r2 / static_cast<double>(st.size()) * 5.0 / 3.0);  // a uniform ball's
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < st.size(); ++i)
        if (glm::length(glm::dvec3(st.position[i]) - c) < 0.5 * radius) {
            sum += st.density[i];
            ++n;
        }
    return n > 0 ? sum / n : 0.0;
}

}  // namespace

// Rayleigh (1879): a free drop's mode 2 oscillates at omega^2 = 8 sigma / (rho R^3). At two values of
// sigma (so the dependence is right, not one point) the measured frequency is within 15 % (the
// tolerance: the drop is 10 spacings across, and PBF's and the calibration's own spread, 4 % between
// PBF and WCSPH and 6 % between spacings 0.01 and 0.0133 when kSigmaPerGamma was measured).
// The damping: PBF's own dissipation (0.1-0.8 /s here) outweighs Lamb's 5 nu / R^2 = 0.025 /s at
// mu = 0.05 Pa s, so the check is on the viscosity's share: raising mu to 0.5 Pa s adds a decay rate
// within a factor of two of Lamb's 0.225 /s ("of the right order"; measured 0.33 /s).
TEST(SurfaceTension, ADropOscillatesAtRayleighsFrequencyAndDampsAtLambsRate) {
    const float R = 0.1f, rho = 1000.0f;
    std::vector<RayleighRun> runs;
    for (const auto& [sigma, mu] : {std::pair{2.0f, 0.05f}, std::pair{6.0f, 0.05f}, std::pair{6.0f, 0.5f}}) {
        const RayleighRun o = rayleighDrop({.method = "pbf", .sigma = sigma, .mu = mu, .radius = R, .spacing = 0.01f, .seconds = 2.5});
        ASSERT_EQ(o.failure, "");
        const double theory = o.theoryOmega;
        EXPECT_NEAR(theory, std::sqrt(8.0 * sigma / (rho * R * R * R)), 1e-6 * theory) << "sigma and R are floats";
        std::printf("sigma %g N/m, mu %g Pa s: omega %.3f rad/s (Rayleigh %.3f: %+.1f %%), decay %.3f /s (Lamb %.3f), %d crossings\n",
                    static_cast<double>(sigma), static_cast<double>(mu), o.omega, theory, 100.0 * (o.omega / theory - 1.0), o.decayRate,
                    o.lambRate, o.crossings);
        ASSERT_GE(o.crossings, 3);
        if (mu < 0.1f) {
            EXPECT_NEAR(o.omega / theory, 1.0, 0.15) << "sigma " << sigma;
        }
        runs.push_back(o);
    }
    // the viscous share of the damping: mu from 0.05 to 0.5 Pa s adds Lamb's 5 (nu2 - nu1) / R^2
    const double lamb = 5.0 * (0.5 - 0.05) / rho / (R * R);
    const double added = runs[2].decayRate - runs[1].decayRate;
    std::printf("the viscosity added %.3f /s of damping; Lamb: %.3f /s\n", added, lamb);
    EXPECT_GT(added, 0.5 * lamb);
    EXPECT_LT(added, 2.0 * lamb);
}

// Young-Laplace's jump in a drop at rest is the validation page's check (src/app/batch/validation.cpp,
// asserted by Validation.TheCommittedPageMatchesAFreshQuickRun, which runs the same two drops): run
// here too it doubled the suite's longest computation.

// The droplet scene's note states its wobble: a period of 2.3 s within 10 %, where Rayleigh's mode 2 gives
// 1.94 s for a drop of its volume (measured 2.28 s: 8 spacings in radius and a large wobble, the scene
// file's head). Measured from the merged drop's deformation over 1.5-10 s.
TEST(SurfaceTension, TheDropletSceneWobblesWithThePeriodItsNoteStates) {
    const Scene scene = loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/droplet.toml");
    const RayleighRun o = sceneWobble(scene, 1.5, 10.0);
    ASSERT_EQ(o.failure, "");
    ASSERT_GE(o.crossings, 5);
    const double period = 2.0 * std::numbers::pi / o.omega, rayleigh = 2.0 * std::numbers::pi / o.theoryOmega;
    std::printf("droplet: a period of %.2f s over %d crossings (Rayleigh's for its volume: %.2f s, %+.1f %%)\n", period, o.crossings, rayleigh,
                100.0 * (period / rayleigh - 1.0));
    EXPECT_NEAR(rayleigh, 1.94, 0.01) << "the note's Rayleigh period";
    EXPECT_NEAR(period / 2.3, 1.0, 0.10) << "the note's period";
    EXPECT_TRUE(test::notesSay(scene, "a period of 2.3 s (within 10 %)")) << "the note states the period this test checks";
}

// A 2:1:1 block at zero gravity pulls itself into a sphere (inertia eigenvalue ratio from 0.40 to at
// least 0.95 after 3 s) and keeps its volume: its interior density stays within 2 % of rho0 (the
// surface force compresses the interior by the Laplace pressure over the stiffness only). With every
// pressure solver.
TEST(SurfaceTension, ABlockAtZeroGravityBecomesASphereKeepingItsVolumeWithEverySolver) {
    for (const std::string method : {"wcsph", "dfsph", "pbf"}) {
        Solver s(parseScene(zeroGravityBlockScene(method, 0.0125f, glm::vec3(0.1f, 0.05f, 0.05f), 2.0f, 3.0f), "block").setup());
        s.prime();
        const double before = inertiaRatio(s.state());
        s.advance(3.0);
        ASSERT_FALSE(s.failed()) << method << ": " << s.failure();
        const double after = inertiaRatio(s.state());
        const double rho = interiorDensity(s.state());
        std::printf("%s: inertia ratio %.3f -> %.3f, interior density %.1f kg/m^3\n", method.c_str(), before, after, rho);
        EXPECT_LT(before, 0.45) << method;
        EXPECT_GE(after, 0.95) << method;
        EXPECT_NEAR(rho, 1000.0, 20.0) << method;
    }
}

// A 10 cm cube of fluid on the floor of a 0.5 m box (1.25 cm spacing, PBF, sigma = 20 N/m, no adhesion).
const std::string kDropOnTheFloor = R"(
effects = ["pressure", "viscosity", "gravity", "surface_tension"]
[domain]
min = [-0.25, -0.25, 0.0]
max = [0.25, 0.25, 0.3]
[particles]
spacing = 0.0125
[[fluid]]
min = [-0.05, -0.05, 0.0]
max = [0.05, 0.05, 0.1]
[solver]
method = "pbf"
h = 0.015
mu = 3.0
kernel = "cubic_spline"
[surface_tension]
sigma = 20.0
adhesion = 0.0
[boundary]
method = "particles"
)";

// Adhesion (beta) to the wall samples: a drop (sigma = 20 N/m, capillary length 4.5 cm, so it stays a
// drop) on the floor wets more of it with beta = 40 than without: at least 1.5 times the particles within
// 2 cm of the floor after 3 s (measured: 241 without, 462 with), and it is flatter.
TEST(SurfaceTension, AdhesionSpreadsADropOnTheFloor) {
    const auto run = [](float beta) {
        Solver s(parseScene(kDropOnTheFloor, "drop on the floor", {"surface_tension.adhesion=" + std::to_string(beta)}).setup());
        s.prime();
        for (int frame = 0; frame < 180; ++frame) s.advance(1.0 / 60.0);
        EXPECT_FALSE(s.failed()) << s.failure();
            int touching = 0;
        float top = 0.0f;
        for (const glm::vec3& x : s.state().position) {
            touching += x.z < 0.02f ? 1 : 0;
            top = std::max(top, x.z);
        }
        return std::pair{touching, top};
    };
    const auto [dry, dryTop] = run(0.0f);
    const auto [wet, wetTop] = run(40.0f);
    std::printf("on the floor: %d particles (top %.4f m) without adhesion, %d (top %.4f m) with beta = 40\n", dry, dryTop, wet, wetTop);
    EXPECT_GT(wet, 1.5 * dry);
    EXPECT_LT(wetTop, dryTop) << "a wetting drop is flatter";
}

// Adhesion holds a drop on the underside of an obstacle (a 30 cm plate 5 cm thick, its underside at
// z = 0.25 m) if the drop is small: with sigma = 20 N/m the capillary length sqrt(sigma / (rho g)) is
// 4.5 cm, and a 5 cm cube of fluid hangs with beta = 40 (no particle below z = 0.15 m after 3 s: it sags
// and flattens against the plate, its centre at 0.236-0.237 m, its lowest
// particle at 0.215-0.217 m, with every solver) while without adhesion
// it falls to the floor; a 10 cm cube is too heavy for the same adhesion and falls (its centre below
// 0.05 m; a few particles stay on the plate). Spacing 1 cm, with every pressure solver.
TEST(SurfaceTension, AdhesionHoldsASmallDropUnderAnObstacleButNotALargeOne) {
    const auto run = [](const char* method, float beta, float size) {
        // the floor's drop at 1 cm, under a 30 cm plate 5 cm thick
        const std::string plate = "[[obstacle]]\nshape = \"box\"\nsize = [0.3, 0.3, 0.05]\ncenter = [0.0, 0.0, 0.275]\n";
        char lo[96], hi[96];
        std::snprintf(lo, sizeof lo, "fluid.0.min=[%g, %g, %g]", -0.5 * size, -0.5 * size, 0.245 - size);
        std::snprintf(hi, sizeof hi, "fluid.0.max=[%g, %g, 0.245]", 0.5 * size, 0.5 * size);
        const std::vector<std::string> sets{"domain.min=[-0.2, -0.2, 0.0]", "domain.max=[0.2, 0.2, 0.3]", "spacing=0.01", lo, hi,
                                            std::string("method=") + method, "h=0.012", "B=2000", "surface_tension.adhesion=" + std::to_string(beta)};
        Solver s(parseScene(kDropOnTheFloor + plate, "drop under a plate", sets).setup());
        s.prime();
        for (int frame = 0; frame < 180; ++frame) s.advance(1.0 / 60.0);
        EXPECT_FALSE(s.failed()) << s.failure();
        double centre = 0.0;
        float lowest = 1.0f;
        for (const glm::vec3& x : s.state().position) {
            centre += x.z;
            lowest = std::min(lowest, x.z);
        }
        return std::pair{centre / static_cast<double>(s.state().size()), lowest};
    };
    for (const char* method : {"wcsph", "dfsph", "pbf"}) {
        const auto [hangs, hangsLowest] = run(method, 40.0f, 0.05f);
        const auto [dry, dryLowest] = run(method, 0.0f, 0.05f);
        const auto [heavy, heavyLowest] = run(method, 40.0f, 0.1f);
        std::printf("%s, under the plate after 3 s: 5 cm drop with beta = 40 centre %.4f m (lowest %.4f), without %.4f m; 10 cm drop %.4f m\n",
                    method, hangs, hangsLowest, dry, heavy);
        EXPECT_GT(hangsLowest, 0.15f) << method << ": the small drop hangs";
        EXPECT_LT(dry, 0.05) << method << ": without adhesion it falls";
        EXPECT_LT(heavy, 0.05) << method << ": the large drop falls";
    }
}

// WCSPH with a soft EOS under strong surface tension: the cohesion pulls with about sigma / h, and a
// fluid softer than B = sigma / (gamma 0.1 h) collapses on itself (the 10 cm drop below at the lecture's
// B = 3 Pa, or 30 Pa: 40-85 rho0, and 120 frames did not finish in 100 s). The scene says so, and at
// the floor (2,381 Pa; the window raises B to it) the drop falls from the plate and lands in bounded
// steps: at most 60 a frame (measured 45), and after 2 s no particle more than 20 % compressed
// (measured 15.5 %; at 1,000 Pa 21.5 %, at 3,000 Pa 8.9 %).
TEST(SurfaceTension, WcsphAtTheStiffnessFloorHoldsAFallingDropInBoundedSteps) {
    const std::string plate = "[[obstacle]]\nshape = \"box\"\nsize = [0.3, 0.3, 0.05]\ncenter = [0.0, 0.0, 0.275]\n";
    const std::vector<std::string> sets{"domain.min=[-0.2, -0.2, 0.0]", "domain.max=[0.2, 0.2, 0.3]", "spacing=0.01", "fluid.0.min=[-0.05, -0.05, 0.145]",
                                        "fluid.0.max=[0.05, 0.05, 0.245]", "method=wcsph", "h=0.012", "B=3", "surface_tension.adhesion=40"};
    Scene sc = parseScene(kDropOnTheFloor + plate, "soft drop", sets);
    EXPECT_NE(sc.setupWarning().find("solver.B = 3 Pa is below 2381 Pa"), std::string::npos) << sc.setupWarning();
    sc.params.B = wcsphStiffnessFloor(sc.params, sc.effects);
    EXPECT_NEAR(sc.params.B, 2381.0f, 1.0f);
    EXPECT_EQ(sc.setupWarning().find("below"), std::string::npos) << sc.setupWarning();
    Solver s(sc.setup());
    s.prime();
    int steps = 0;
    for (int frame = 0; frame < 120; ++frame) steps = std::max(steps, s.advance(1.0 / 60.0));
    ASSERT_FALSE(s.failed()) << s.failure();
    const FrameStats st = measure(s);
    std::printf("WCSPH at B = %.0f Pa: at most %d steps a frame, after 2 s compression at most %.1f %% (average %.1f %%)\n", sc.params.B, steps,
                *st.compressionMaxPct, *st.compressionAvgPct);
    EXPECT_LE(steps, 60);
    EXPECT_LE(*st.compressionMaxPct, 20.0);
}

// The tap scene drips, and the drops leave at the size Tate's law sets: m g = 2 pi r sigma with r the
// nozzle's radius (1.5 cm), 0.19 kg (191 particles) at sigma = 20 N/m, 0.096 kg at 10. A drop is what
// passes through the band 8-36 cm above the floor between two empty frames (its peak count; a stray
// particle, fewer than 10, is not a drop). Real drops leave lighter than Tate's ideal (Harkins & Brown
// 1919: 0.6-0.9 of it, what stays on the nozzle): the mean mass must be 0.6-1.0 of Tate's (measured
// 0.81 and 0.93), and doubling sigma must double it within 20 % (measured 1.74; 0.83, 0.85 and 1.96
// when the test was written, at 1d8b449: the solvers' later changes moved them). 16 s each.
TEST(SurfaceTension, TheTapDripsDropsOfTheSizeTatesLawSets) {
    EXPECT_TRUE(test::notesSay(test::shippedScene("tap"), "0.19 kg for this nozzle at sigma = 20 N/m: the drops leave at 0.6-1.0 of it, "
                                                          "as real ones do, and halve (within 20 %) at 10 N/m"))
        << "the scene's note says what this test measures";
    const auto drops = [](float sigma) {
        Solver s(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/tap.toml", {"surface_tension.sigma=" + std::to_string(sigma)}).setup());
        s.prime();
        std::vector<int> masses;
        int peak = 0;
        for (int frame = 0; frame < 16 * 60; ++frame) {
            s.advance(1.0 / 60.0);
            int band = 0;
            for (const glm::vec3& x : s.state().position) band += (x.z > 0.08f && x.z < 0.36f) ? 1 : 0;
            peak = std::max(peak, band);
            if (band == 0 && peak > 0) {
                if (peak >= 10) masses.push_back(peak);
                peak = 0;
            }
        }
        EXPECT_FALSE(s.failed()) << s.failure();
        return masses;
    };
    const auto mean = [](const std::vector<int>& m) {
        double sum = 0.0;
        for (int k : m) sum += k;
        return m.empty() ? 0.0 : sum / static_cast<double>(m.size());
    };
    const double particle = 1000.0 * 0.01 * 0.01 * 0.01;  // kg
    const double tate20 = 2.0 * std::numbers::pi * 0.015 * 20.0 / 9.81 / particle;
    EXPECT_NEAR(tate20 * particle, 0.19, 0.005) << "kg: the note's Tate mass";
    const std::vector<int> d20 = drops(20.0f), d10 = drops(10.0f);
    const double m20 = mean(d20), m10 = mean(d10);
    std::printf("tap: %zu drops of %.0f particles on average at sigma = 20 N/m (Tate: %.0f, %.2f of it), %zu of %.0f at 10 (%.2f), ratio %.2f\n",
                d20.size(), m20, tate20, m20 / tate20, d10.size(), m10, m10 / (0.5 * tate20), m20 / m10);
    EXPECT_GE(d20.size(), 3u) << "it drips";
    EXPECT_GE(d10.size(), 5u) << "smaller drops, more often";
    EXPECT_GT(m20 / tate20, 0.6);
    EXPECT_LT(m20 / tate20, 1.0);
    EXPECT_GT(m10 / (0.5 * tate20), 0.6);
    EXPECT_LT(m10 / (0.5 * tate20), 1.0);
    EXPECT_NEAR(m20 / m10, 2.0, 0.4) << "the drop's mass goes as sigma";
}

// The beads scene, as its notes say: five 64-particle drops on a plate tilted by 20 degrees cling (none
// falls below z = 0.1 m in 8 s) and creep down the slope to the plate's lower edge (their centre moves
// 0.23 m along x, within 10 %: measured 0.232 m, 0.044 m of it in the first 2 s); without adhesion
// every particle has slid off the plate within 2 s; at a wall friction of 0.2 they reach the edge
// within a second (0.228 m), at 1 they stick (0.019 m in 4 s, none of it after the landing).
TEST(SurfaceTension, BeadsClingToATiltedPlateAndCreepDownIt) {
    const auto run = [](const std::vector<std::string>& overrides, double seconds) {
        Solver s(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/beads.toml", overrides).setup());
        s.prime();
        const auto centre = [&] {
            double x = 0.0;
            for (const glm::vec3& p : s.state().position) x += p.x;
            return x / static_cast<double>(s.state().size());
        };
        const double x0 = centre();
        for (int frame = 0; frame < static_cast<int>(seconds * 60.0); ++frame) s.advance(1.0 / 60.0);
        EXPECT_FALSE(s.failed()) << s.failure();
        int fallen = 0;
        for (const glm::vec3& p : s.state().position) fallen += p.z < 0.1f ? 1 : 0;
        return std::pair{fallen, centre() - x0};
    };
    const auto [fallen, moved] = run({}, 8.0);
    const auto [slid, slidMoved] = run({"surface_tension.adhesion=0"}, 2.0);
    const auto [slipFallen, slipMoved] = run({"viscosity.wall_friction=0.2"}, 1.0);
    const auto [gripFallen, gripMoved] = run({"viscosity.wall_friction=1"}, 4.0);
    std::printf("beads: %d of 320 fell in 8 s, the centre moved %.3f m down the slope; without adhesion %d fell in 2 s; "
                "at a wall friction of 0.2 it moved %.3f m in 1 s, at 1 %.3f m in 4 s\n",
                fallen, moved, slid, slipMoved, gripMoved);
    EXPECT_EQ(fallen, 0);
    EXPECT_NEAR(moved, 0.23, 0.023) << "m: the creep to the lower edge";
    EXPECT_EQ(slid, 320);
    EXPECT_EQ(slipFallen, 0);
    EXPECT_NEAR(slipMoved, 0.23, 0.023) << "m: at the edge within a second";
    EXPECT_EQ(gripFallen, 0);
    EXPECT_LT(gripMoved, 0.03) << "m: they stick where they land";
    const Scene scene = test::shippedScene("beads");
    EXPECT_TRUE(test::notesSay(scene, "their centre moves 0.23 m (within 10 %) in 8 s, and none falls"));
    EXPECT_TRUE(test::notesSay(scene, "every particle slides off the plate within 2 s"));
    EXPECT_TRUE(test::notesSay(scene, "reach the edge within a second; at 1 they stick where they land (their centre moves under 3 cm in 4 s)"));
}

// Not listed, not run: a scene without surface_tension has no such stage.
TEST(SurfaceTension, ASceneThatDoesNotListItHasNoStage) {
    Solver s(parseScene(zeroGravityBlockScene("pbf", 0.02f, glm::vec3(0.05f), 1.0f, 1.0f), "block").setup());
    const auto stages = s.stages();
    EXPECT_TRUE(std::any_of(stages.begin(), stages.end(), [](Stage st) { return stageName(st) == "surface_tension"; }));
    Scene plain = parseScene(R"(
effects = ["pressure", "viscosity"]
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 1.0, 1.0]
[particles]
spacing = 0.05
[[fluid]]
min = [0.2, 0.2, 0.0]
max = [0.4, 0.4, 0.2]
)",
                             "plain");
    Solver p(plain.setup());
    for (Stage st : p.stages()) EXPECT_NE(stageName(st), "surface_tension");
}
