// The particle colour field: its iso-surface encloses the fluid's volume.
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

#include <glm/geometric.hpp>
#include <omp.h>
#include <gtest/gtest.h>

#include "surface/color_field.hpp"
#include "surface/marching_cubes.hpp"

using namespace sph::surface;

namespace {

constexpr double kPi = std::numbers::pi;

struct Topology {
    bool closedManifold = true;  // every edge in exactly two triangles, once each way (consistent orientation)
    int euler = 0;               // V - E + F
    std::size_t unreferenced = 0;
    double minArea = 1e300;
};

Topology topology(const Mesh& m) {
    Topology t;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    std::vector<char> used(m.positions.size(), 0);
    for (std::size_t f = 0; f < m.triangleCount(); ++f) {
        const std::uint32_t v[3] = {m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]};
        for (int e = 0; e < 3; ++e) {
            ++directed[{v[e], v[(e + 1) % 3]}];
            used[v[e]] = 1;
        }
        const glm::dvec3 a = m.positions[v[0]], b = m.positions[v[1]], c = m.positions[v[2]];
        t.minArea = std::min(t.minArea, 0.5 * glm::length(glm::cross(b - a, c - a)));
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> undirected;
    for (const auto& [e, n] : directed) {
        const auto back = directed.find({e.second, e.first});
        if (n != 1 || back == directed.end() || back->second != 1) t.closedManifold = false;
        undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
    }
    for (char u : used) t.unreferenced += u ? 0 : 1;
    t.euler = static_cast<int>(m.positions.size()) - static_cast<int>(undirected.size()) + static_cast<int>(m.triangleCount());
    return t;
}

const glm::vec3 kCentre(0.0123f, -0.0371f, 0.0219f);  // off the grid's symmetry planes

}  // namespace

// A ball of fluid particles on the lattice, at rest: the colour-field surface at the default iso-level
// is closed and encloses the fluid's volume N spacing^3 to within 10 %, at the lecture's two steps.
TEST(ColorField, ParticleBallGivesAClosedMeshEnclosingTheFluidVolume) {
    const float s = 0.01f, radius = 0.1f;
    std::vector<glm::vec3> p;
    for (int i = -12; i <= 12; ++i)
        for (int j = -12; j <= 12; ++j)
            for (int k = -12; k <= 12; ++k) {
                const glm::vec3 x = s * glm::vec3(i, j, k);
                if (glm::length(x) <= radius) p.push_back(x + kCentre);
            }
    const double fluid = static_cast<double>(p.size()) * s * s * s;
    SurfaceParams sp;
    sp.smoothing_m = s;
    sp.particleVolume_m3 = s * s * s;
    for (float step : {1.5f * s, 0.75f * s}) {  // the lecture's h and h/2 for h = 1.5 spacings
        sp.step_m = step;
        const Mesh m = reconstructSurface(p, sp);
        const Topology t = topology(m);
        EXPECT_TRUE(t.closedManifold) << "step " << step;
        EXPECT_EQ(t.euler, 2) << "step " << step;
        const double v = enclosedVolume(m);
        std::printf("ball of %zu particles, step %.4f m: volume %.4g m^3 vs N s^3 = %.4g (%+.2f %%), %zu triangles\n",
                    p.size(), step, v, fluid, 100 * (v - fluid) / fluid, m.triangleCount());
        EXPECT_NEAR(v, fluid, 0.10 * fluid) << "step " << step;
    }
}

TEST(ColorField, OnlyBricksNearParticlesAreActive) {
    // Two particles 1 m apart: the grid spans the gap, but only the bricks around each are active.
    const std::vector<glm::vec3> p{{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}};
    SurfaceParams sp;
    sp.step_m = 0.005f;
    sp.smoothing_m = 0.01f;
    sp.particleVolume_m3 = 1e-6f;
    ScalarGrid g;
    sampleColorField(p, sp, g);
    EXPECT_GT(g.active.size(), 20u);
    EXPECT_LE(g.activeBrickCount(), 16u) << "of " << g.active.size();
    EXPECT_GT(g.activeBrickCount(), 0u);
}
