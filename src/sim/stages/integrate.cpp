// Time integration: symplectic (semi-implicit) Euler, v += a dt then x += v dt. First order, but it
// keeps the energy of an oscillation bounded where forward Euler lets it grow.
#include "sim/stages/context.hpp"

namespace sph::stages {

void integrate(ParticleState& s, float dt) {
    const std::size_t n = s.size();
    glm::vec3* x = s.position.data();
    glm::vec3* v = s.velocity.data();
    const glm::vec3* a = s.acceleration.data();
#pragma omp parallel for schedule(static) if (n > kParallelBelow)
    for (std::size_t i = 0; i < n; ++i) {
        v[i] += a[i] * dt;
        x[i] += v[i] * dt;
    }
}

void predictVelocities(ParticleState& s, float dt) {
    const std::size_t n = s.size();
    glm::vec3* v = s.velocity.data();
    const glm::vec3* a = s.acceleration.data();
#pragma omp parallel for schedule(static) if (n > kParallelBelow)
    for (std::size_t i = 0; i < n; ++i) v[i] += a[i] * dt;
}

void advectPositions(ParticleState& s, float dt) {
    const std::size_t n = s.size();
    glm::vec3* x = s.position.data();
    const glm::vec3* v = s.velocity.data();
#pragma omp parallel for schedule(static) if (n > kParallelBelow)
    for (std::size_t i = 0; i < n; ++i) x[i] += v[i] * dt;
}

}  // namespace sph::stages
