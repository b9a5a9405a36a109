// External forces: the player's mouse force (play/interaction.hpp: a smooth push or pull about the
// cursor's ray, damped along its direction) and the inertial force of a moving tank (the fluid is
// simulated in the tank's frame: a_i -= d''(t), exact for a translating tank). No scene lists it: it
// runs while a [motion], a shake or the mouse force gives it work.
#include "sim/effects/effect.hpp"

#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::effects {

namespace {

class External final : public ForceEffect {
public:
    void addForces(stages::Context& c) override {
        glm::vec3* a = c.state.acceleration.data();
        const glm::vec3* x = c.state.position.data();
        const glm::vec3* v = c.state.velocity.data();
        const std::size_t n = c.size();
        const PointerForce* pointer = c.pointer;
        const glm::vec3 frame = c.frameAcceleration;
        par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
            glm::vec3 f = frame;
            if (pointer) f += pointerAcceleration(*pointer, x[i], v[i]);
            a[i] += f;
        }, n > stages::kParallelBelow);
    }
    [[nodiscard]] glm::vec3 termOf(const stages::Context& c, std::size_t i) const override {
        glm::vec3 f = c.frameAcceleration;
        if (c.pointer) f += pointerAcceleration(*c.pointer, c.state.position[i], c.state.velocity[i]);
        return f;
    }
};

}  // namespace

EffectInfo externalEffect() {
    EffectInfo e;
    e.name = "external";
    e.summary = "the mouse force and the moving tank's inertial force (while the player or [motion] acts)";
    e.trigger = EffectTrigger::PlayInput;
    e.colour = {1.00f, 0.60f, 0.20f};
    e.create = [] { return std::make_unique<External>(); };
    return e;
}

}  // namespace sph::effects
