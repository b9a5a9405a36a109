// Neighbour lists as the solver uses them: the fluid-fluid and fluid-wall lists and the wall-fluid
// transpose hold exactly the brute-force pairs, also after the particles have moved across cells for
// many steps, and a run is bit-identical for 1 and 2 threads in either neighbour form.
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sim/neighbors/neighbor_lists.hpp"
#include "sim/scene/scene.hpp"

using namespace sph;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

float dist2(glm::vec3 a, glm::vec3 b) {
    const glm::vec3 d = a - b;
    return distance2(d.x, d.y, d.z);  // the solver's float test, written once
}

std::vector<glm::vec3> randomPoints(std::size_t n, glm::vec3 lo, glm::vec3 hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<glm::vec3> pts(n);
    for (auto& p : pts) p = lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng));
    return pts;
}

/// The grid's particles in sorted order.
std::vector<glm::vec3> sortedPoints(const SpatialHash& grid, const std::vector<glm::vec3>& pts) {
    std::vector<glm::vec3> s(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) s[k] = pts[grid.order()[k]];
    return s;
}

/// Runs `scene` for `frames` frames of 1/60 s with `threads` OpenMP threads.
Solver run(const std::string& scene, const std::vector<std::string>& overrides, int frames, int threads) {
    omp_set_num_threads(threads);
    Solver solver(loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/" + scene + ".toml", overrides).setup());
    for (int f = 0; f < frames; ++f) solver.advance(1.0 / 60.0);
    omp_set_num_threads(omp_get_num_procs());
    return solver;
}

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST(NeighborLists, CrossListsAndTheirTransposeHoldExactlyTheBruteForcePairs) {
    // "fluid" points queried against a separate "wall" set, as the solver's fluid-wall lists are.
    const std::vector<glm::vec3> fluid = randomPoints(2500, {0, 0, 0}, {1, 0.6f, 0.8f}, 21);
    const std::vector<glm::vec3> wallPts = randomPoints(1800, {-0.1f, -0.1f, -0.1f}, {1.1f, 0.7f, 0.9f}, 22);
    const float R = 0.07f;
    SpatialHash wallGrid({-0.1f, -0.1f, -0.1f}, {1.1f, 0.7f, 0.9f}, R);
    wallGrid.build(wallPts);
    const std::vector<glm::vec3> wall = sortedPoints(wallGrid, wallPts);
    std::vector<float> x, y, z;
    for (const glm::vec3& p : fluid) {
        x.push_back(p.x);
        y.push_back(p.y);
        z.push_back(p.z);
    }
    NeighborLists lists;
    lists.build(wallGrid, x.data(), y.data(), z.data(), fluid.size(), R, false);
    PairSet got, brute;
    for (std::uint32_t i = 0; i < fluid.size(); ++i) {
        for (std::uint32_t b : lists.of(i)) got.emplace(i, b);
        for (std::uint32_t b = 0; b < wall.size(); ++b)
            if (dist2(fluid[i], wall[b]) < R * R) brute.emplace(i, b);
    }
    EXPECT_EQ(got, brute);
    EXPECT_GT(brute.size(), fluid.size());  // not vacuous

    NeighborLists transposed;
    transposed.buildTranspose(lists, wall.size());
    PairSet back;
    for (std::uint32_t b = 0; b < wall.size(); ++b) {
        const auto nb = transposed.of(b);
        EXPECT_TRUE(std::is_sorted(nb.begin(), nb.end()));
        for (std::uint32_t i : nb) back.emplace(i, b);
    }
    EXPECT_EQ(back, brute);

    // Points deep inside a box that holds no wall point skip the query and must lose nothing.
    const glm::vec3 lo(0.0f), hi(1.0f, 0.6f, 0.8f);
    std::vector<glm::vec3> outside;
    for (const glm::vec3& p : wallPts)
        if (!(p.x > lo.x && p.y > lo.y && p.z > lo.z && p.x < hi.x && p.y < hi.y && p.z < hi.z)) outside.push_back(p);
    SpatialHash outerGrid({-0.1f, -0.1f, -0.1f}, {1.1f, 0.7f, 0.9f}, R);
    outerGrid.build(outside);
    const std::vector<glm::vec3> outerSorted = sortedPoints(outerGrid, outside);
    NeighborLists skipping;
    skipping.build(outerGrid, x.data(), y.data(), z.data(), fluid.size(), R, false, &lo, &hi);
    PairSet gotSkip, bruteSkip;
    for (std::uint32_t i = 0; i < fluid.size(); ++i) {
        for (std::uint32_t b : skipping.of(i)) gotSkip.emplace(i, b);
        for (std::uint32_t b = 0; b < outerSorted.size(); ++b)
            if (dist2(fluid[i], outerSorted[b]) < R * R) bruteSkip.emplace(i, b);
    }
    EXPECT_EQ(gotSkip, bruteSkip);
    EXPECT_GT(bruteSkip.size(), 100u);
}

TEST(NeighborLists, SolverNeighbourCountsMatchBruteForceAfterTheFluidHasMovedAcrossCells) {
    // The splash throws both columns across the tank for 40 frames (~1,000 steps of sorts and list
    // rebuilds); the neighbour count of each particle (fluid and wall samples within the support, self
    // excluded) must then be what a brute-force search over the final positions finds, in both forms.
    for (const char* form : {"lists", "ranges"}) {
        // WCSPH at the former default's 2.6 spacings: many short steps, many sorts
        const Solver s = run("splash", {"particles.spacing=0.04", "solver.h=0.052", "method=wcsph", std::string("solver.neighbor_form=") + form}, 40, 2);
        ASSERT_GT(s.stepCount(), 500u);
        ASSERT_FALSE(s.failed()) << s.failure();
        const ParticleState& st = s.state();
        const float R2 = s.support() * s.support();
        ASSERT_NE(s.boundary(), nullptr);
        const std::vector<glm::vec3>& wall = s.boundary()->position;
        double moved = 0.0;
        for (std::size_t i = 0; i < st.size(); ++i) {
            int n = 0;
            for (std::size_t j = 0; j < st.size(); ++j) n += (j != i && dist2(st.position[i], st.position[j]) < R2) ? 1 : 0;
            for (const glm::vec3& b : wall) n += dist2(st.position[i], b) < R2 ? 1 : 0;
            ASSERT_EQ(st.neighbors[i], n) << form << ": particle " << st.id[i];
            moved += glm::length(st.velocity[i]);
        }
        EXPECT_GT(moved / static_cast<double>(st.size()), 0.3) << "the fluid must be moving (m/s)";
        EXPECT_EQ(s.neighborForm(), std::string(form) == "lists" ? NeighborForm::Lists : NeighborForm::Ranges);
    }
}

TEST(NeighborLists, RunsAreBitIdenticalForOneAndTwoThreadsInBothForms) {
    for (const char* form : {"lists", "ranges"}) {
        const std::vector<std::string> o{"particles.spacing=0.04", "solver.h=0.052", "method=wcsph", std::string("solver.neighbor_form=") + form};
        const Solver a = run("splash", o, 12, 1), b = run("splash", o, 12, 2);
        ASSERT_GT(a.stepCount(), 100u);
        EXPECT_EQ(a.stepCount(), b.stepCount()) << form;
        EXPECT_TRUE(sameBytes(a.state().position, b.state().position)) << form;
        EXPECT_TRUE(sameBytes(a.state().velocity, b.state().velocity)) << form;
        EXPECT_TRUE(sameBytes(a.state().density, b.state().density)) << form;
    }
}

TEST(NeighborLists, TheAutomaticFormIsListsForSmallNeighbourhoodsAndRangesForTheLecture) {
    EXPECT_EQ(latticeNeighborCount(2.0f, 1.0f), 26);  // the 3x3x3 block less the corners at sqrt(3) < 2: 26
    EXPECT_EQ(chooseNeighborForm(0.065f, 0.025f), NeighborForm::Lists);   // splash: 2.6 spacings
    EXPECT_EQ(chooseNeighborForm(0.11f, 0.018f), NeighborForm::Ranges);   // lecture, cubic spline at 2h
    EXPECT_EQ(chooseNeighborForm(0.055f, 0.018f), NeighborForm::Lists);   // lecture with Mueller's kernels
    EXPECT_EQ(chooseNeighborForm(0.072f, 0.018f), NeighborForm::Lists);   // 4 spacings: 257 < 350
    EXPECT_EQ(chooseNeighborForm(0.09f, 0.018f), NeighborForm::Ranges);   // 5 spacings: 515
    // the iterative solvers read the neighbours 8-20 times a step: lists up to 1,000
    EXPECT_EQ(chooseNeighborForm(0.11f, 0.018f, true), NeighborForm::Lists);    // the lecture with DFSPH: 955
    EXPECT_EQ(chooseNeighborForm(0.126f, 0.018f, true), NeighborForm::Ranges);  // 7 spacings: 1,419
}
