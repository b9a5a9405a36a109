#pragma once
// The fluid particles' state, as the solver's stages see it (stages/context.hpp) and the app reads it
// (Solver::state()). Structure of arrays, in the sorted order of the last neighbour search.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace sph {

/// Fluid particle state, structure of arrays. The arrays are reordered by cell every step; `id` is
/// each particle's index in the initial order (exports use it to keep a stable order).
struct ParticleState {
    std::vector<std::uint32_t> id;
    std::vector<float> mass;              ///< kg
    std::vector<glm::vec3> position;      ///< m
    std::vector<glm::vec3> velocity;      ///< m/s
    std::vector<glm::vec3> acceleration;  ///< m/s^2, of the last step
    std::vector<float> density;           ///< kg/m^3; empty unless the density stage runs
    std::vector<float> pressure;          ///< Pa; empty unless the pressure stage runs
    std::vector<std::uint16_t> neighbors; ///< neighbours within the support, self excluded; with density
    [[nodiscard]] std::size_t size() const { return position.size(); }
};

}  // namespace sph
