// External forces: the player's mouse force (interaction.hpp: a smooth push or pull about the
// cursor's ray, damped along its direction) and the inertial force of a moving tank (the fluid is
// simulated in the tank's frame: a_i -= d''(t), exact for a translating tank).
#include "sim/stages/context.hpp"

namespace sph::stages {

void addExternal(Context& c, const PointerForce* pointer, glm::vec3 frame) {
    glm::vec3* a = c.state.acceleration.data();
    const glm::vec3* x = c.state.position.data();
    const glm::vec3* v = c.state.velocity.data();
    const std::size_t n = c.size();
#pragma omp parallel for schedule(static) if (n > kParallelBelow)
    for (std::size_t i = 0; i < n; ++i) {
        glm::vec3 f = frame;
        if (pointer) f += pointerAcceleration(*pointer, x[i], v[i]);
        a[i] += f;
    }
}

}  // namespace sph::stages
