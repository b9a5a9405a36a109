// Gravity: a constant body force, a_i += g (solver.gravity; the panel's tilt turns it).
#include "sim/effects/effect.hpp"

#include <cstdio>

#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::effects {

namespace {

class Gravity final : public ForceEffect {
public:
    void addForces(stages::Context& c) override {
        const glm::vec3 g = c.params.gravity;
        glm::vec3* a = c.state.acceleration.data();
        const std::size_t n = c.size();
        par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
            a[i] += g;
        }, n > stages::kParallelBelow);
    }
    [[nodiscard]] glm::vec3 termOf(const stages::Context& c, std::size_t) const override { return c.params.gravity; }
};

}  // namespace

EffectInfo gravityEffect() {
    EffectInfo e;
    e.name = "gravity";
    e.summary = "a constant body force, a = g (solver.gravity)";
    e.describe = [](const SolverParams& p) {
        char b[128];
        std::snprintf(b, sizeof b, "[%g, %g, %g] m/s^2", static_cast<double>(p.gravity.x), static_cast<double>(p.gravity.y),
                      static_cast<double>(p.gravity.z));
        return std::string(b);
    };
    e.colour = {0.85f, 0.45f, 1.00f};
    e.create = [] { return std::make_unique<Gravity>(); };
    return e;
}

}  // namespace sph::effects
