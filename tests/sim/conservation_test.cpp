// Momentum: the symmetric pressure force and the symmetric viscosity conserve total momentum, so with
// no gravity and no wall contact it may change only by float rounding.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "support/sim_support.hpp"

using namespace sph;

namespace {

glm::dvec3 momentum(const Solver& s, double* scale = nullptr) {
    glm::dvec3 p(0.0);
    double sc = 0.0;
    const ParticleState& st = s.state();
    for (std::size_t i = 0; i < st.size(); ++i) {
        p += static_cast<double>(st.mass[i]) * glm::dvec3(st.velocity[i]);
        sc += static_cast<double>(st.mass[i]) * std::sqrt(glm::dot(glm::dvec3(st.velocity[i]), glm::dvec3(st.velocity[i])));
    }
    if (scale) *scale = sc;
    return p;
}

void expectMomentumConserved(const std::vector<std::string>& overrides) {
    Solver s(parseScene(sph::test::kCollision, "collision.toml", overrides).setup());
    double scale = 0.0;
    const glm::dvec3 p0 = momentum(s, &scale);
    for (int k = 0; k < 1000; ++k) s.step(0.001f);
    const glm::dvec3 p1 = momentum(s);
    // Tolerance 1e-6 of the momentum scale sum m|v|: each pair force is exactly antisymmetric, and
    // what remains is float rounding in the sums and in v += a dt (about 1e-8 here).
    EXPECT_LT(glm::length(p1 - p0), 1e-6 * scale) << "drift " << glm::length(p1 - p0) << " of scale " << scale;
    EXPECT_EQ(s.clampCount(), 0u) << "the blobs must not touch the walls, or the walls exchange momentum";
    EXPECT_GT(measure(s).neighborsAvg.value_or(0.0), 20.0);  // they did interact
}

}  // namespace

TEST(Conservation, PressureAndViscosityConserveMomentumOver1000StepsCubicSpline) { expectMomentumConserved({}); }
TEST(Conservation, PressureAndViscosityConserveMomentumOver1000StepsMuller) { expectMomentumConserved({"kernel=muller", "h=0.05"}); }

namespace {
void expectCoincidentPairSeparates(KernelKind kernel) {
    // A compressed 3x3x3 cluster (positive pressure) with a second particle exactly on its centre:
    // that pair's direction is undefined; all forces must still be finite and sum to zero.
    SolverSetup su;
    su.params.gravity = glm::vec3(0.0f);
    su.params.kernel = kernel;
    su.params.h = kernel == KernelKind::Muller ? 0.05f : 0.025f;
    su.params.spacing = 0.02f;
    su.params.B = 1000.0f;
    su.domain = Box{{-1, -1, -1}, {1, 1, 1}};
    su.effects = {Effect::Pressure};
    for (int z = -1; z <= 1; ++z)
        for (int y = -1; y <= 1; ++y)
            for (int x = -1; x <= 1; ++x) su.positions.push_back({0.01f * x, 0.01f * y, 0.01f * z});
    su.positions.push_back({0, 0, 0});
    Solver s(su);
    s.step(1e-4f);
    const std::size_t n = s.state().size();
    glm::dvec3 total(0.0);
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(std::isfinite(s.state().acceleration[i].x) && std::isfinite(s.state().acceleration[i].y) &&
                    std::isfinite(s.state().acceleration[i].z));
        total += static_cast<double>(s.state().mass[i]) * glm::dvec3(s.state().acceleration[i]);
        scale += static_cast<double>(s.state().mass[i]) * glm::length(glm::dvec3(s.state().acceleration[i]));
    }
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(glm::length(total), 1e-5 * scale);  // float sums of ~30 terms: ~1e-7 each
    // the coincident pair (ids 13 and 27) is pushed apart
    glm::vec3 a(0.0f), b(0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        if (s.state().id[i] == 13) a = s.state().position[i];
        if (s.state().id[i] == 27) b = s.state().position[i];
    }
    EXPECT_GT(glm::length(a - b), 1e-7f) << "the coincident pair is pushed apart";
}
}  // namespace

TEST(Conservation, CoincidentParticlesGetFiniteOppositeForcesMuller) { expectCoincidentPairSeparates(KernelKind::Muller); }
// The cubic spline's gradient is 0 at r = 0: the pair is pushed with the gradient's peak instead.
TEST(Conservation, CoincidentParticlesGetFiniteOppositeForcesCubicSpline) { expectCoincidentPairSeparates(KernelKind::CubicSpline); }
