// Dam break against Martin & Moyce (1952): the surge front of a collapsing column of width a and
// height 2a, Z = x / a against T = t sqrt(2 g / a); the measured data are in tests/reference/.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace sph;

namespace {

struct Point {
    double T, Z;
};

std::vector<Point> readSurgeFront() {
    std::ifstream in(std::string(SPHDEMO_REFERENCE_DIR) + "/martin_moyce_1952_surge_front.csv");
    std::vector<Point> pts;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
        std::istringstream ss(line);
        Point p{};
        char comma;
        if (ss >> p.T >> comma >> p.Z) pts.push_back(p);
    }
    return pts;
}

}  // namespace

TEST(DamBreak, SurgeFrontFollowsMartinAndMoyce1952WithinTenPercent) {
    const std::vector<Point> measured = readSurgeFront();
    ASSERT_GE(measured.size(), 10u) << "reference data missing: " << SPHDEMO_REFERENCE_DIR;

    const Scene scene = test::shippedScene("dam_break");
    const double a = 0.2, g = 9.81, spacing = scene.params.spacing;
    const double tScale = std::sqrt(2.0 * g / a);  // T = t * tScale
    // The release shift: Martin & Moyce's gate took time to clear, so their clock runs ahead of an
    // instantaneous release. The customary +0.175 shift of T is applied: the simulation at T is
    // compared with the measurement at T + 0.175.
    const double shift = 0.175;

    Solver s(scene.setup());
    std::vector<Point> sim{{0.0, 1.0}};
    const double frame = 1.0 / 600.0;
    for (int f = 1; f * frame * tScale <= 3.0 - shift + 0.05; ++f) {
        s.advance(frame);
        float front = 0.0f;
        for (const glm::vec3& x : s.state().position) front = std::max(front, x.x);
        // The fluid's edge is half a spacing beyond the leading particle's centre (Z = 1 at t = 0).
        sim.push_back({f * frame * tScale, (front + 0.5 * spacing) / a});
    }
    const auto simZ = [&](double T) {
        for (std::size_t k = 1; k < sim.size(); ++k)
            if (sim[k].T >= T) {
                const double w = (T - sim[k - 1].T) / (sim[k].T - sim[k - 1].T);
                return sim[k - 1].Z + w * (sim[k].Z - sim[k - 1].Z);
            }
        return sim.back().Z;
    };
    int compared = 0;
    for (const Point& m : measured) {
        if (m.T > 3.0) continue;
        const double Tsim = m.T - shift;
        const double z = simZ(Tsim);
        std::printf("T = %.2f  measured Z = %.2f  simulated Z = %.2f  (%+.1f %%)\n", m.T, m.Z, z, 100.0 * (z - m.Z) / m.Z);
        EXPECT_NEAR(z, m.Z, 0.10 * m.Z) << "at measured T = " << m.T;
        ++compared;
    }
    EXPECT_GE(compared, 12);
    for (const glm::vec3& x : s.state().position) ASSERT_TRUE(scene.domain.contains(x));
}
