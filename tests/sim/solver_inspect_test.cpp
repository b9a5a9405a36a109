// The inspector (Solver::inspect, sim/inspection.hpp): its numbers for a chosen particle are the
// solver's own (density, pressure, neighbours; the force terms add up to the acceleration the step
// applied), each term is checked against a brute-force sum written here from the formulas, and
// following a particle changes nothing in the run.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sim/kernels.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

// The dam break (wall particles, gravity, pressure, viscosity; 8,000 particles).
Scene coarseDam(const std::vector<std::string>& extra = {}) { return test::shippedScene("dam_break", extra); }

std::size_t indexOf(const Solver& s, std::uint32_t id) {
    const auto& ids = s.state().id;
    return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
}

/// The fluid particle whose position is nearest to p.
std::uint32_t nearestTo(const Solver& s, glm::vec3 p) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < s.state().size(); ++i)
        if (glm::distance(s.state().position[i], p) < glm::distance(s.state().position[best], p)) best = i;
    return s.state().id[best];
}

float scale(const ForceTerms& t) {
    float sum = glm::length(t.pressure) + glm::length(t.walls);
    for (const glm::vec3& e : t.effects) sum += glm::length(e);
    return sum;
}

}  // namespace

TEST(SolverInspect, ReportsTheSolversOwnDensityPressureAndNeighbours) {
    Solver solver(coarseDam().setup());
    solver.prime();
    const glm::vec3 centre = 0.5f * (solver.state().position.front() + solver.state().position.back());
    const std::uint32_t id = nearestTo(solver, centre);
    solver.inspect(id);
    ASSERT_TRUE(solver.inspection());
    const Inspection& in = *solver.inspection();
    const std::size_t i = indexOf(solver, id);
    EXPECT_EQ(in.id, id);
    EXPECT_EQ(in.density, solver.state().density[i]);
    EXPECT_EQ(in.pressure, solver.state().pressure[i]);
    EXPECT_EQ(in.position, solver.state().position[i]);
    // the neighbours: every other fluid particle within the support, by brute force, nearest first
    std::set<std::uint32_t> expected;
    for (std::size_t j = 0; j < solver.state().size(); ++j)
        if (j != i && glm::distance(solver.state().position[j], in.position) < solver.support()) expected.insert(solver.state().id[j]);
    EXPECT_EQ(std::set<std::uint32_t>(in.neighbors.begin(), in.neighbors.end()), expected);
    ASSERT_EQ(in.distances.size(), in.neighbors.size());
    EXPECT_TRUE(std::is_sorted(in.distances.begin(), in.distances.end()));
    for (std::size_t k = 0; k < in.neighbors.size(); ++k)
        EXPECT_NEAR(in.distances[k], glm::distance(solver.state().position[indexOf(solver, in.neighbors[k])], in.position), 1e-6f);
    EXPECT_GT(in.neighbors.size(), 20u);
}

TEST(SolverInspect, WcsphTermsMatchBruteForceSumsAndAddUpToTheAcceleration) {
    Solver solver(coarseDam().setup());
    for (int f = 0; f < 3; ++f) solver.advance(1.0 / 60.0);  // moving water: viscosity is not zero
    solver.prime();
    const ParticleState before = solver.state();  // the state the next step's forces come from
    const float m = solver.particleMass(), h = solver.params().h, mu = solver.params().mu;
    const CubicSpline k{h};
    for (const glm::vec3 where : {glm::vec3(0.1f, 0.04f, 0.1f), glm::vec3(0.0f)}) {
        Solver s = Solver(coarseDam().setup());
        for (int f = 0; f < 3; ++f) s.advance(1.0 / 60.0);
        s.prime();
        const std::uint32_t id = nearestTo(s, where + glm::vec3(0.005f));
        s.inspect(id);
        s.step(s.params().dt);
        ASSERT_TRUE(s.inspection());
        const Inspection& in = *s.inspection();
        const std::size_t i = static_cast<std::size_t>(std::find(before.id.begin(), before.id.end(), id) - before.id.begin());
        ASSERT_LT(i, before.size());
        EXPECT_EQ(in.position, before.position[i]);
        EXPECT_EQ(in.density, before.density[i]);
        EXPECT_EQ(in.pressure, before.pressure[i]);
        // pressure: a_i = -sum_j m (p_i / rho_i^2 + p_j / rho_j^2) dW/dr x_ij / r
        // viscosity: a_i = mu / rho_i sum_j (m / rho_j) L(r) (v_j - v_i), L = -2 W'(r) r / (r^2 + 0.01 h^2)
        glm::dvec3 ap(0.0), av(0.0);
        const double qi = before.pressure[i] / (double(before.density[i]) * before.density[i]);
        for (std::size_t j = 0; j < before.size(); ++j) {
            const glm::vec3 d = before.position[i] - before.position[j];
            const float r = glm::length(d);
            if (j == i || r >= k.support() || r < 1e-9f) continue;
            const double qj = before.pressure[j] / (double(before.density[j]) * before.density[j]);
            ap -= m * (qi + qj) * double(k.dW(r)) / r * glm::dvec3(d);
            const double L = -2.0 * k.dW(r) * r / (double(r) * r + 0.01 * h * h);
            av += (m / double(before.density[j])) * L * glm::dvec3(before.velocity[j] - before.velocity[i]);
        }
        av *= mu / double(before.density[i]);
        const float tol = 2e-4f * scale(in.terms) + 1e-5f;
        EXPECT_NEAR(in.terms.pressure.x, ap.x, tol);
        EXPECT_NEAR(in.terms.pressure.y, ap.y, tol);
        EXPECT_NEAR(in.terms.pressure.z, ap.z, tol);
        EXPECT_NEAR(glm::distance(glm::dvec3(in.terms.effect(Effect::Viscosity)), av), 0.0, tol);
        EXPECT_GT(glm::length(in.terms.effect(Effect::Viscosity)), 0.0f);
        EXPECT_EQ(in.terms.effect(Effect::Gravity), s.params().gravity);
        EXPECT_EQ(in.terms.effect(Effect::External), glm::vec3(0.0f));
        // the terms add up to what the solver applied
        EXPECT_NEAR(glm::distance(in.terms.sum(), in.acceleration), 0.0f, 1e-5f * scale(in.terms) + 1e-6f);
        EXPECT_NEAR(glm::distance(in.velocityAfter, in.velocity + in.acceleration * in.dt), 0.0f, 1e-5f);
        if (where == glm::vec3(0.0f)) EXPECT_GT(glm::length(in.terms.walls), 1.0f);  // in the corner: the walls push
        else EXPECT_EQ(in.terms.walls, glm::vec3(0.0f));
    }
}

TEST(SolverInspect, IterativeSolversTermsAddUpToTheChangeOfVelocity) {
    for (const char* method : {"dfsph", "pbf"}) {
        SCOPED_TRACE(method);
        Solver s(coarseDam({std::string("method=") + method}).setup());
        for (int f = 0; f < 4; ++f) s.advance(1.0 / 60.0);
        s.prime();
        s.inspect(nearestTo(s, glm::vec3(0.1f, 0.05f, 0.1f)));
        s.advance(1.0 / 60.0);
        ASSERT_TRUE(s.inspection());
        const Inspection& in = *s.inspection();
        EXPECT_TRUE(in.pressureFromSolve);
        EXPECT_NEAR(glm::distance(in.acceleration, (in.velocityAfter - in.velocity) / in.dt), 0.0f, 1e-3f);
        EXPECT_NEAR(glm::distance(in.terms.sum(), in.acceleration), 0.0f, 1e-3f * scale(in.terms) + 1e-3f);
        EXPECT_GT(glm::length(in.terms.pressure), 1.0f);  // at rest in the column the pressure carries the weight
    }
}

TEST(SolverInspect, FollowingAParticleChangesNothingInTheRun) {
    Solver a(coarseDam().setup()), b(coarseDam().setup());
    b.inspect(100);
    for (int f = 0; f < 4; ++f) {
        a.advance(1.0 / 60.0);
        b.advance(1.0 / 60.0);
        ASSERT_TRUE(b.inspection());
        EXPECT_EQ(b.inspection()->id, 100u);
    }
    ASSERT_EQ(a.state().size(), b.state().size());
    EXPECT_EQ(std::memcmp(a.state().position.data(), b.state().position.data(), a.state().size() * sizeof(glm::vec3)), 0);
    // the inspected particle is where the solver has it
    EXPECT_EQ(b.inspection()->positionAfter, b.state().position[indexOf(b, 100)]);
    b.inspect(std::nullopt);
    b.advance(1.0 / 60.0);
    EXPECT_FALSE(b.inspection());
}

TEST(SolverInspect, AnUnknownIdInspectsNothing) {
    Solver s(coarseDam().setup());
    s.inspect(static_cast<std::uint32_t>(s.state().size()));
    s.advance(1.0 / 60.0);
    EXPECT_FALSE(s.inspection());
}
