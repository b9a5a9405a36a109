// Neighbour search: the cell grid, its candidate ranges and the exact neighbour lists must all return
// exactly the pairs a brute-force search finds, with the same float test |x_i - x_j|^2 < R^2, on
// random, lattice and at-the-radius configurations.
#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sim/neighbors/neighbor_lists.hpp"
#include "sim/neighbors/spatial_hash.hpp"

using namespace sph;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

float dist2(glm::vec3 a, glm::vec3 b) {
    const glm::vec3 d = a - b;
    return distance2(d.x, d.y, d.z);  // the solver's float test, written once
}

/// Ordered pairs (i, j), i != j, in the *original* indices, found by the grid.
PairSet gridPairs(const std::vector<glm::vec3>& pts, glm::vec3 lo, glm::vec3 hi, float radius) {
    SpatialHash grid(lo, hi, radius);
    grid.build(pts);
    std::vector<glm::vec3> sorted(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) sorted[k] = pts[grid.order()[k]];
    PairSet out;
    for (std::size_t k = 0; k < sorted.size(); ++k)
        grid.forEachNeighbor(sorted, sorted[k], radius, [&](std::uint32_t j, float) {
            if (j != k) out.emplace(grid.order()[k], grid.order()[j]);
        });
    // The cached per-particle ranges the solver uses must cover the same candidates.
    NeighborRanges ranges;
    ranges.buildSelf(grid, radius);
    PairSet viaRanges;
    const float r2 = radius * radius;
    for (std::size_t k = 0; k < sorted.size(); ++k)
        for (int r = 0; r < ranges.count(k); ++r)
            for (std::uint32_t j = ranges.begin(k)[r]; j < ranges.end(k)[r]; ++j)
                if (j != k && dist2(sorted[k], sorted[j]) < r2) viaRanges.emplace(grid.order()[k], grid.order()[j]);
    EXPECT_EQ(out, viaRanges);
    // The solver's exact neighbour lists (built once a step) must hold the same pairs, each list
    // ascending and without the particle itself.
    NeighborLists lists;
    lists.build(grid, grid.sortedX().data(), grid.sortedY().data(), grid.sortedZ().data(), sorted.size(), radius, true);
    PairSet viaLists;
    for (std::size_t k = 0; k < sorted.size(); ++k) {
        const auto nb = lists.of(k);
        EXPECT_TRUE(std::is_sorted(nb.begin(), nb.end()));
        for (std::uint32_t j : nb) {
            EXPECT_NE(j, k);
            viaLists.emplace(grid.order()[k], grid.order()[j]);
        }
    }
    EXPECT_EQ(out, viaLists);
    EXPECT_EQ(lists.pairCount(), out.size());
    return out;
}

PairSet brutePairs(const std::vector<glm::vec3>& pts, float radius) {
    PairSet out;
    const float r2 = radius * radius;
    for (std::uint32_t i = 0; i < pts.size(); ++i)
        for (std::uint32_t j = 0; j < pts.size(); ++j)
            if (i != j && dist2(pts[i], pts[j]) < r2) out.emplace(i, j);
    return out;
}

}  // namespace

TEST(SpatialHash, RandomPointsGiveTheBruteForcePairs) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec3> pts(3000);
    for (auto& p : pts) p = {u(rng), u(rng) * 0.5f, u(rng) * 0.8f};
    for (float radius : {0.04f, 0.11f, 0.3f}) {
        const PairSet g = gridPairs(pts, {0, 0, 0}, {1, 0.5f, 0.8f}, radius);
        EXPECT_EQ(g, brutePairs(pts, radius)) << "radius " << radius;
        EXPECT_GT(g.size(), pts.size());  // the case is not vacuous
    }
}

TEST(SpatialHash, LatticeWithPairsExactlyAtTheRadiusExcludesThem) {
    // Lattice spacing = radius / 2: many pairs sit at exactly r = radius (2 spacings), which "< R" excludes.
    std::vector<glm::vec3> pts;
    const float s = 0.02f;
    for (int z = 0; z < 12; ++z)
        for (int y = 0; y < 12; ++y)
            for (int x = 0; x < 12; ++x) pts.push_back({x * s, y * s, z * s});
    const float radius = 2.0f * s;
    const PairSet g = gridPairs(pts, {0, 0, 0}, {12 * s, 12 * s, 12 * s}, radius);
    EXPECT_EQ(g, brutePairs(pts, radius));
}

TEST(SpatialHash, PairsJustInsideAndJustOutsideTheRadius) {
    const float R = 0.1f;
    std::vector<glm::vec3> pts;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.15f, 0.85f), a(-1.0f, 1.0f);
    for (int k = 0; k < 400; ++k) {
        const glm::vec3 p(u(rng), u(rng), u(rng));
        glm::vec3 d(a(rng), a(rng), a(rng));
        d /= std::sqrt(dist2(d, glm::vec3(0.0f)));
        for (float f : {1.0f - 1e-6f, 1.0f, 1.0f + 1e-6f}) {
            pts.push_back(p);
            pts.push_back(p + f * R * d);
        }
    }
    EXPECT_EQ(gridPairs(pts, {0, 0, 0}, {1, 1, 1}, R), brutePairs(pts, R));
}

TEST(SpatialHash, PointsOutsideTheBoxLandInBorderCellsAndAreStillFound) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-0.3f, 1.3f);
    std::vector<glm::vec3> pts(1500);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
    EXPECT_EQ(gridPairs(pts, {0, 0, 0}, {1, 1, 1}, 0.12f), brutePairs(pts, 0.12f));
}

TEST(SpatialHash, BuildSortsByCellSliceSoEveryRowIsContiguousAndOrderedInX) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec3> pts(2000);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
    SpatialHash grid({0, 0, 0}, {1, 1, 1}, 0.1f);
    grid.build(pts);
    std::vector<std::uint32_t> order = grid.order();
    std::sort(order.begin(), order.end());
    for (std::uint32_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);  // a permutation
    const float slice = 0.1f / SpatialHash::kSlices;
    for (std::size_t k = 0; k < pts.size(); ++k) {
        if (k > 0) {
            ASSERT_LE(grid.cellOfSorted(k - 1), grid.cellOfSorted(k));
        }
        // the slice index is the x position in slice units: rows are ordered in x slice by slice
        const auto ix = static_cast<int>(grid.cellOfSorted(k) % static_cast<std::uint32_t>(grid.dims().x));
        ASSERT_EQ(ix, static_cast<int>(grid.sortedX()[k] / slice));
        ASSERT_EQ(grid.sortedX()[k], pts[grid.order()[k]].x);
    }
}
