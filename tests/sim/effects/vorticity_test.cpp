// Vorticity confinement: the swirl a coarse resolution damps comes back, bounded (it gives back at most
// what the viscosity takes): a rotating flow keeps more of its kinetic energy, never more than it
// started with, and a tank at rest stays at rest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

using namespace sph;

namespace {

double kineticEnergy(const Solver& s) {
    double e = 0.0;
    for (std::size_t i = 0; i < s.state().size(); ++i) e += 0.5 * s.state().mass[i] * glm::dot(s.state().velocity[i], s.state().velocity[i]);
    return e;
}

/// A column of fluid at zero gravity spinning about z at 4 rad/s, with or without confinement.
std::string spinningColumn(bool vorticity) {
    char b[1024];
    std::snprintf(b, sizeof b, R"(
effects = ["pressure", "viscosity"%s]
[domain]
min = [-0.5, -0.5, 0.0]
max = [0.5, 0.5, 1.0]
[particles]
spacing = 0.02
[[fluid]]
min = [-0.12, -0.12, 0.4]
max = [0.12, 0.12, 0.6]
[solver]
method = "pbf"
h = 0.024
mu = 2.0
kernel = "cubic_spline"
gravity = [0.0, 0.0, 0.0]
[vorticity]
epsilon = 0.5
[boundary]
method = "clamp"
)",
                  vorticity ? R"(, "vorticity")" : "");
    return b;
}

}  // namespace

// A spinning block (solid rotation, 4 rad/s, viscosity 2 Pa s: 1,728 particles) loses kinetic energy
// to the viscosity as its corners shear; with confinement (epsilon 0.5 m/s) it keeps more of it after
// 2 s, and its energy never rises above the start's at any frame (the bound).
TEST(Vorticity, ARotatingFlowKeepsMoreEnergyAndNeverGainsAny) {
    double kept[2] = {};
    for (int on = 0; on < 2; ++on) {
        Scene scene = parseScene(spinningColumn(on == 1), "spin");
        SolverSetup su = scene.setup();
        for (std::size_t i = 0; i < su.positions.size(); ++i) {
            const glm::vec3 r = su.positions[i] - glm::vec3(0.0f, 0.0f, 0.5f);
            su.velocities[i] = 4.0f * glm::vec3(-r.y, r.x, 0.0f);
        }
        Solver s(su);
        s.prime();
        const double e0 = kineticEnergy(s);
        double highest = 0.0;
        for (int frame = 0; frame < 120; ++frame) {
            s.advance(1.0 / 60.0);
            ASSERT_FALSE(s.failed()) << s.failure();
            highest = std::max(highest, kineticEnergy(s));
        }
        kept[on] = kineticEnergy(s) / e0;
        std::printf("confinement %s: %.1f %% of the kinetic energy kept after 2 s, at most %.2f %% of the start's\n", on ? "on" : "off",
                    100.0 * kept[on], 100.0 * highest / e0);
        EXPECT_LE(highest, e0 * 1.0001) << "the kinetic energy rose above the start's";
    }
    EXPECT_GT(kept[1], kept[0] * 1.02) << "confinement should keep more of the swirl";
}

// The hydrostatic tank with confinement on (at ten times the default epsilon) is no livelier than without
// it: after 2 s PBF's start-up settling leaves at most twice the small motion it leaves without (kinetic energy; the
// fastest particle; measured in Release 0.085 m/s and 7.8e-5 J without, 0.013 m/s and 4.6e-5 J with:
// confinement cannot add what the viscosity did not take).
TEST(Vorticity, ATankAtRestStaysAtRest) {
    double energy[2] = {};
    float fastest[2] = {};
    for (int on = 0; on < 2; ++on) {
        std::vector<std::string> sets = {"particles.spacing=0.02", "solver.h=0.03", "solver.method=\"pbf\""};
        if (on) sets.insert(sets.end(), {"effects=[\"gravity\",\"pressure\",\"viscosity\",\"vorticity\"]", "vorticity.epsilon=0.5"});
        Solver s(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/hydrostatic.toml", sets).setup());
        s.prime();
        for (int frame = 0; frame < 120; ++frame) s.advance(1.0 / 60.0);
        ASSERT_FALSE(s.failed()) << s.failure();
        for (const glm::vec3& v : s.state().velocity) fastest[on] = std::max(fastest[on], glm::length(v));
        energy[on] = kineticEnergy(s);
        std::printf("tank at rest, confinement %s: fastest particle %.4f m/s, kinetic energy %.3g J after 2 s\n", on ? "on" : "off",
                    static_cast<double>(fastest[on]), energy[on]);
    }
    // PBF's settling leaves a small chaotic motion that differs between builds (7.8e-5 J in Release,
    // 3.9e-5 J in the sanitizer build, without confinement): hence a factor of two, not a percentage
    EXPECT_LE(energy[1], 2.0 * energy[0]);
    EXPECT_LT(fastest[1], 0.1f);
}
