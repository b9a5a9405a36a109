// Gravity: a constant body force, a_i += g.
#include "sim/stages/context.hpp"

namespace sph::stages {

void addGravity(Context& c) {
    const glm::vec3 g = c.params.gravity;
    glm::vec3* a = c.state.acceleration.data();
    const std::size_t n = c.size();
#pragma omp parallel for schedule(static) if (n > kParallelBelow)
    for (std::size_t i = 0; i < n; ++i) a[i] += g;
}

}  // namespace sph::stages
