// Time integration: symplectic (semi-implicit) Euler, v += a dt then x += v dt. First order, but it
// keeps the energy of an oscillation bounded where forward Euler lets it grow.
#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

void integrate(ParticleState& s, float dt) {
    const std::size_t n = s.size();
    glm::vec3* x = s.position.data();
    glm::vec3* v = s.velocity.data();
    const glm::vec3* a = s.acceleration.data();
    par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
        v[i] += a[i] * dt;
        x[i] += v[i] * dt;
    }, n > kParallelBelow);
}

void predictVelocities(ParticleState& s, float dt) {
    const std::size_t n = s.size();
    glm::vec3* v = s.velocity.data();
    const glm::vec3* a = s.acceleration.data();
    par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
        v[i] += a[i] * dt;
    }, n > kParallelBelow);
}

void advectPositions(ParticleState& s, float dt) {
    const std::size_t n = s.size();
    glm::vec3* x = s.position.data();
    const glm::vec3* v = s.velocity.data();
    par::forEach(n, par::Split::Even, 0, [=](std::size_t i) {
        x[i] += v[i] * dt;
    }, n > kParallelBelow);
}

}  // namespace sph::stages
