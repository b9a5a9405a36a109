#pragma once
// What the inspector shows of one fluid particle (Solver::inspect): its state, its neighbours and the
// acceleration each force term gave it in the last step, with the solver's own total beside them.
// The terms are taken from the step's own passes (the same sums in the same order), so they are what
// the solver did, not a second model of it.

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/effects/effect.hpp"

namespace sph {

/// Accelerations, m/s^2, of one particle in one step.
struct ForceTerms {
    glm::vec3 pressure{0.0f};   ///< from the fluid neighbours (with DFSPH and PBF: the solves' change of v / dt, walls included)
    glm::vec3 walls{0.0f};      ///< from the wall and solid samples and the wall repulsion (WCSPH; 0 with the clamp)
    /// Each force effect's term, by registry index (effects/effect.hpp; 0 for an effect that did not run;
    /// the pressure effect's slot stays 0: its terms are the two above).
    std::vector<glm::vec3> effects;
    [[nodiscard]] glm::vec3 effect(Effect e) const {
        const auto k = static_cast<std::size_t>(e);
        return k < effects.size() ? effects[k] : glm::vec3(0.0f);
    }
    /// pressure + walls + each effect's term, in registry order.
    [[nodiscard]] glm::vec3 sum() const {
        glm::vec3 s = pressure + walls;
        for (std::size_t k = 0; k < effects.size(); ++k)
            if (static_cast<Effect>(k) != Effect::Pressure) s += effects[k];
        return s;
    }
};

struct Inspection {
    std::uint32_t id = 0;
    double time_s = 0.0;          ///< when the step started
    float dt = 0.0f;              ///< its length, s
    // at the start of the step (the state its forces were computed from)
    glm::vec3 position{0.0f};     ///< m
    glm::vec3 velocity{0.0f};     ///< m/s
    float density = 0.0f;         ///< kg/m^3 (0 without the density stage)
    float pressure = 0.0f;        ///< Pa (WCSPH: the equation of state; DFSPH and PBF have no EOS pressure: 0)
    std::vector<std::uint32_t> neighbors;  ///< ids of the fluid neighbours within the support, nearest first
    std::vector<float> distances;          ///< m, the same order
    std::size_t wallNeighbors = 0;         ///< wall and solid samples within the support
    ForceTerms terms;
    /// The solver's own acceleration of the particle: state.acceleration after the force stages (WCSPH),
    /// or the change of velocity over the step / dt (DFSPH, PBF, whose pressure acts on v).
    glm::vec3 acceleration{0.0f};
    bool pressureFromSolve = false;  ///< DFSPH or PBF: terms.pressure is measured from the solves
    // after the step (integrate, the clamp and, for PBF, the projection)
    glm::vec3 positionAfter{0.0f};
    glm::vec3 velocityAfter{0.0f};
};

}  // namespace sph
