// The foam effect's diffuse particles (Ihmsen et al. 2012): spray falls ballistically, bubbles rise,
// foam drifts with the surface and ages out, the budget holds, the same run gives the same particles
// for any thread count, a splash makes them and a tank at rest does not, and nothing leaves the domain.
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <omp.h>

#include "sim/effects/foam.hpp"
#include "sim/neighbors/spatial_hash.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

constexpr float kSpacing = 0.02f, kSupport = 0.04f;

/// A lattice block of fluid, sorted into a grid, all moving at `v`.
struct Block {
    SpatialHash grid;
    std::vector<glm::vec3> velocity;
    std::vector<std::uint32_t> id;
    FluidView view() const {
        FluidView f;
        f.grid = &grid;
        f.velocity = velocity.data();
        f.id = id.data();
        f.count = velocity.size();
        f.support = kSupport;
        f.spacing = kSpacing;
        f.domainMin = glm::vec3(0.0f);
        f.domainMax = glm::vec3(1.0f);
        return f;
    }
};

Block block(glm::ivec3 n, glm::vec3 v) {
    std::vector<glm::vec3> p;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) p.emplace_back(0.3f + kSpacing * i, 0.3f + kSpacing * j, 0.5f * kSpacing + kSpacing * k);
    Block b{SpatialHash(glm::vec3(0.0f), glm::vec3(1.0f), kSupport), std::vector<glm::vec3>(p.size(), v), {}};
    b.grid.build(p);
    for (std::size_t k = 0; k < p.size(); ++k) b.id.push_back(static_cast<std::uint32_t>(k));
    return b;
}

}  // namespace

// Far from any fluid a diffuse particle is spray: it falls as a stone, x = x0 + v0 t + g t^2 / 2 (the
// semi-implicit Euler steps add g t dt / 2: the bound), and spray does not age.
TEST(Foam, SprayFallsBallistically) {
    FoamSystem s;
    const glm::vec3 x0(0.5f, 0.5f, 0.8f), v0(0.3f, 0.0f, 1.0f);
    s.add(x0, v0, 1.0f);
    FluidView none;
    none.domainMin = glm::vec3(0.0f);
    none.domainMax = glm::vec3(1.0f);
    const float dt = 1e-3f;
    for (int k = 0; k < 200; ++k) s.step(none, FoamParams{}, dt);
    const float t = 0.2f;
    const glm::vec3 expected = x0 + v0 * t + 0.5f * t * t * none.gravity;
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s.kinds()[0], DiffuseKind::Spray);
    EXPECT_NEAR(s.positions()[0].x, expected.x, 1e-5);
    EXPECT_NEAR(s.positions()[0].z, expected.z, 0.5 * 9.81 * t * dt + 1e-5);
    EXPECT_FLOAT_EQ(s.lifetimes()[0], 1.0f);
}

// Inside a resting block a diffuse particle is a bubble: buoyancy (k_b g up) against the drag toward
// the fluid at rest, so it rises, at the speed where they balance, k_b g dt / k_d per step.
TEST(Foam, BubblesRiseInsideTheFluid) {
    const Block b = block({12, 12, 12}, glm::vec3(0.0f));
    FoamSystem s;
    const glm::vec3 x0(0.3f + 5.5f * kSpacing, 0.3f + 5.5f * kSpacing, 3.0f * kSpacing);
    s.add(x0, glm::vec3(0.0f), 1.0f);
    const float dt = 1e-3f;
    for (int k = 0; k < 50; ++k) s.step(b.view(), FoamParams{}, dt);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s.kinds()[0], DiffuseKind::Bubble);
    const FoamParams p;
    const double terminal = p.buoyancy * 9.81 * dt / p.drag;  // v = v + k_b g dt - k_d v at balance: v = k_b g dt / k_d
    EXPECT_NEAR(s.velocities()[0].z, terminal, 0.05 * terminal);
    EXPECT_GT(s.positions()[0].z, x0.z);
    EXPECT_NEAR(s.positions()[0].x, x0.x, 1e-6);
}

// On the surface of a sheet moving at 0.2 m/s a diffuse particle is foam: it moves with the sheet and
// dies when its lifetime is out.
TEST(Foam, FoamDriftsWithTheSurfaceAndAgesOut) {
    const glm::vec3 flow(0.2f, 0.0f, 0.0f);
    const Block b = block({20, 20, 2}, flow);
    FoamSystem s;
    const glm::vec3 x0(0.3f + 5.5f * kSpacing, 0.3f + 10.0f * kSpacing, 2.0f * kSpacing);  // on the top layer
    s.add(x0, glm::vec3(0.0f), 0.1f);
    const float dt = 1e-3f;
    for (int k = 0; k < 50; ++k) s.step(b.view(), FoamParams{}, dt);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s.kinds()[0], DiffuseKind::Foam);
    EXPECT_NEAR(s.positions()[0].x - x0.x, 0.2f * 0.05f, 1e-5);
    EXPECT_NEAR(s.positions()[0].z, x0.z, 1e-6);
    EXPECT_NEAR(s.lifetimes()[0], 0.05f, 1e-4);
    for (int k = 0; k < 60; ++k) s.step(b.view(), FoamParams{}, dt);
    EXPECT_EQ(s.size(), 0u) << "the foam outlived its lifetime";
}

// A violent block (every particle fast, neighbours approaching) emits; the budget caps it, and the
// same steps give the same particles, bit for bit, on one thread and on two.
TEST(Foam, TheBudgetHoldsAndEmissionIsTheSameForAnyThreadCount) {
    Block b = block({16, 16, 8}, glm::vec3(0.0f));
    for (std::size_t k = 0; k < b.velocity.size(); ++k) {
        const float s = static_cast<float>(k % 7) - 3.0f;
        b.velocity[k] = glm::vec3(1.5f * s, -0.7f * s, 2.0f);  // 2-5 m/s, neighbours at odds
    }
    FoamParams p;
    p.maxCount = 500;
    const auto run = [&](int threads) {
        omp_set_num_threads(threads);
        FoamSystem s;
        for (int k = 0; k < 20; ++k) s.step(b.view(), p, 2e-3f);
        return s;
    };
    const FoamSystem one = run(1), two = run(2);
    omp_set_num_threads(2);
    std::printf("violent block: %zu diffuse particles after 20 steps (budget %zu), %llu emitted\n", one.size(), p.maxCount,
                static_cast<unsigned long long>(one.emitted()));
    EXPECT_EQ(one.size(), p.maxCount) << "the block must fill the budget";
    ASSERT_EQ(one.size(), two.size());
    for (std::size_t k = 0; k < one.size(); ++k) {
        ASSERT_EQ(one.positions()[k], two.positions()[k]) << "diffuse particle " << k;
        ASSERT_EQ(one.velocities()[k], two.velocities()[k]) << "diffuse particle " << k;
    }
}

// Through the solver: the splash's impact makes diffuse particles (all inside the domain), a tank at
// rest makes none, and a scene that does not list foam has no foam stage and no pass.
TEST(Foam, ASplashMakesDiffuseParticlesAndATankAtRestNone) {
    const std::string withFoam = "effects=[\"gravity\", \"pressure\", \"viscosity\", \"foam\"]";
    Solver splash(test::shippedScene("splash", {withFoam}).setup());
    splash.prime();
    for (int f = 0; f < 30; ++f) splash.advance(1.0 / 60.0);
    const auto* foam = dynamic_cast<const FoamEffect*>(splash.observer(Effect::Foam));
    ASSERT_NE(foam, nullptr);
    const Box& d = splash.domain();
    for (const glm::vec3& x : foam->system().positions())
        ASSERT_TRUE(x.x >= d.min.x && x.y >= d.min.y && x.z >= d.min.z && x.x <= d.max.x && x.y <= d.max.y && x.z <= d.max.z);
    std::printf("splash at 0.5 s: %zu spray, %zu foam, %zu bubbles\n", foam->system().count(DiffuseKind::Spray),
                foam->system().count(DiffuseKind::Foam), foam->system().count(DiffuseKind::Bubble));
    EXPECT_GT(foam->system().size(), 100u);

    Solver tank(test::shippedScene("hydrostatic", {withFoam, "method=pbf"}).setup());
    tank.prime();
    for (int f = 0; f < 30; ++f) tank.advance(1.0 / 60.0);
    const auto* still = dynamic_cast<const FoamEffect*>(tank.observer(Effect::Foam));
    ASSERT_NE(still, nullptr);
    EXPECT_EQ(still->system().emitted(), 0u) << "a tank at rest makes no foam";

    Solver plain(test::shippedScene("hydrostatic").setup());
    EXPECT_EQ(plain.observer(Effect::Foam), nullptr);
    for (Stage s : plain.stages()) EXPECT_NE(stageName(s), "foam");
}
