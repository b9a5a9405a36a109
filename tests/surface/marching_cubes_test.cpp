// Marching cubes against analytic surfaces (sphere, torus): topology, orientation, convergence of
// volume and area.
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

Mesh sphere(float radius, float step) {
    ScalarGrid g;
    sampleFunction([&](glm::vec3 x) { return radius - glm::length(x - kCentre); }, kCentre - glm::vec3(radius + 2 * step),
                   kCentre + glm::vec3(radius + 2 * step), step, g);
    Mesh m;
    marchingCubes(g, 0.0f, m);
    return m;
}

}  // namespace

TEST(MarchingCubes, EdgeTableIsBourkes) {
    // The first sixteen entries of Paul Bourke's edgeTable (bit e: edge e crosses).
    const std::uint16_t bourke[16] = {0x0, 0x109, 0x203, 0x30a, 0x406, 0x50f, 0x605, 0x70c,
                                      0x80c, 0x905, 0xa0f, 0xb06, 0xc0a, 0xd03, 0xe09, 0xf00};
    for (int c = 0; c < 16; ++c) EXPECT_EQ(edgeTable(c), bourke[c]) << "case " << c;
    EXPECT_EQ(edgeTable(255), 0);
    // Complementary cases cross the same edges.
    for (int c = 0; c < 256; ++c) EXPECT_EQ(edgeTable(c), edgeTable(255 - c)) << c;
}

TEST(MarchingCubes, EveryCaseClosesAroundItsCornersWithTheRightTriangleCount) {
    // One corner inside: one triangle; two adjacent: a quad (two); the 15 classic classes need at most 5,
    // and the face rule at most 8. Each case's triangles use exactly its crossing edges.
    EXPECT_EQ(triangleTable(1)[3], -1);
    EXPECT_NE(triangleTable(3)[3], -1);
    EXPECT_EQ(triangleTable(3)[6], -1);
    for (int c = 1; c < 255; ++c) {
        std::uint16_t used = 0;
        int n = 0;
        for (; n < 24 && triangleTable(c)[n] >= 0; ++n) used = static_cast<std::uint16_t>(used | (1u << triangleTable(c)[n]));
        EXPECT_EQ(n % 3, 0);
        EXPECT_EQ(used, edgeTable(c)) << "case " << c;
    }
}

// A sphere: a closed, consistently oriented 2-manifold of genus 0, normals pointing out.
TEST(MarchingCubes, SphereIsAClosedOutwardManifoldWithEulerCharacteristicTwo) {
    const float R = 0.3f;
    for (float step : {R / 7.3f, R / 20.0f}) {
        const Mesh m = sphere(R, step);
        const Topology t = topology(m);
        EXPECT_TRUE(t.closedManifold) << "step " << step;
        EXPECT_EQ(t.euler, 2) << "step " << step;
        EXPECT_EQ(t.unreferenced, 0u);
        EXPECT_GT(t.minArea, 0.0) << "a zero-area triangle";
        for (std::size_t f = 0; f < m.triangleCount(); ++f) {
            const glm::vec3 a = m.positions[m.indices[3 * f]], b = m.positions[m.indices[3 * f + 1]], c = m.positions[m.indices[3 * f + 2]];
            const glm::vec3 faceNormal = glm::cross(b - a, c - a);
            ASSERT_GT(glm::dot(faceNormal, (a + b + c) / 3.0f - kCentre), 0.0f) << "triangle " << f << " faces inwards";
        }
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            ASSERT_GT(glm::dot(m.normals[v], glm::normalize(m.positions[v] - kCentre)), 0.99f) << "vertex normal " << v;
        }
    }
}

TEST(MarchingCubes, TorusHasEulerCharacteristicZero) {
    const float Rmaj = 0.3f, rmin = 0.1f, step = rmin / 8.0f;
    ScalarGrid g;
    sampleFunction(
        [&](glm::vec3 x) {
            const glm::vec3 p = x - kCentre;
            const float q = std::sqrt(p.x * p.x + p.y * p.y) - Rmaj;
            return rmin - std::sqrt(q * q + p.z * p.z);
        },
        kCentre - glm::vec3(Rmaj + rmin + 2 * step, Rmaj + rmin + 2 * step, rmin + 2 * step),
        kCentre + glm::vec3(Rmaj + rmin + 2 * step, Rmaj + rmin + 2 * step, rmin + 2 * step), step, g);
    Mesh m;
    marchingCubes(g, 0.0f, m);
    const Topology t = topology(m);
    EXPECT_TRUE(t.closedManifold);
    EXPECT_EQ(t.euler, 0);
    EXPECT_NEAR(enclosedVolume(m), 2 * kPi * kPi * Rmaj * rmin * rmin, 0.02 * 2 * kPi * kPi * Rmaj * rmin * rmin);
}

// Volume and area converge to 4/3 pi R^3 and 4 pi R^2 as the step shrinks: within 1 % and 2 % at R/20,
// and at second order (linear interpolation of a smooth field: errors ~ step^2), checked between R/10 and R/20.
TEST(MarchingCubes, SphereVolumeAndAreaConvergeAtSecondOrder) {
    const double R = 0.3, V0 = 4.0 / 3.0 * kPi * R * R * R, A0 = 4.0 * kPi * R * R;
    const Mesh coarse = sphere(static_cast<float>(R), static_cast<float>(R / 10));
    const Mesh fine = sphere(static_cast<float>(R), static_cast<float>(R / 20));
    const double ev10 = std::abs(enclosedVolume(coarse) - V0) / V0, ev20 = std::abs(enclosedVolume(fine) - V0) / V0;
    const double ea10 = std::abs(surfaceArea(coarse) - A0) / A0, ea20 = std::abs(surfaceArea(fine) - A0) / A0;
    std::printf("sphere R/10: volume error %.4f %%, area error %.4f %%\n", 100 * ev10, 100 * ea10);
    std::printf("sphere R/20: volume error %.4f %%, area error %.4f %%\n", 100 * ev20, 100 * ea20);
    EXPECT_LT(ev20, 0.01);
    EXPECT_LT(ea20, 0.02);
    EXPECT_GT(std::log2(ev10 / ev20), 1.5) << "volume order";
    EXPECT_GT(std::log2(ea10 / ea20), 1.5) << "area order";
}

// Whatever the number of threads, the same mesh (vertex numbering comes from a prefix sum in grid order).
TEST(MarchingCubes, MeshIsTheSameForAnyThreadCount) {
    std::vector<glm::vec3> p;
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j)
            for (int k = 0; k < 20; ++k) p.emplace_back(0.01f * i + 0.001f * std::sin(7.0f * k), 0.01f * j, 0.01f * k);
    SurfaceParams sp;
    sp.step_m = 0.005f;
    sp.smoothing_m = 0.01f;
    sp.particleVolume_m3 = 1e-6f;
    omp_set_num_threads(1);
    const Mesh a = reconstructSurface(p, sp);
    omp_set_num_threads(2);
    const Mesh b = reconstructSurface(p, sp);
    EXPECT_EQ(a.indices, b.indices);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (std::size_t i = 0; i < a.positions.size(); ++i) ASSERT_EQ(a.positions[i], b.positions[i]) << i;
}

// Random values put every kind of ambiguous face in the grid. With the border outside, the mesh must
// still close: every edge in exactly two triangles, once each way (the 1987 table leaves holes here).
TEST(MarchingCubes, NoiseFieldFullOfAmbiguousCasesStillGivesAClosedMesh) {
    ScalarGrid g;
    std::uint32_t state = 12345u;
    const auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return static_cast<float>(state >> 8) / 16777216.0f;
    };
    sampleFunction([&](glm::vec3) { return next() - 0.5f; }, glm::vec3(0.0f), glm::vec3(1.0f), 1.0f / 24.0f, g);
    for (int k = 0; k < g.dims.z; ++k)
        for (int j = 0; j < g.dims.y; ++j)
            for (int i = 0; i < g.dims.x; ++i)
                if (i == 0 || j == 0 || k == 0 || i == g.dims.x - 1 || j == g.dims.y - 1 || k == g.dims.z - 1)
                    g.values[g.index(i, j, k)] = -1.0f;
    Mesh m;
    marchingCubes(g, 0.0f, m);
    ASSERT_GT(m.triangleCount(), 10000u);
    const Topology t = topology(m);
    EXPECT_TRUE(t.closedManifold);
    EXPECT_EQ(t.unreferenced, 0u);
    EXPECT_GT(t.minArea, 0.0);
}
