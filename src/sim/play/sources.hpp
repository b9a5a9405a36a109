#pragma once
// Emitters and drains: fluid poured in and taken out while the scene runs.
//
// An emitter is a round nozzle: every time the disc of particles it last emitted has moved one
// spacing downstream, it emits the next disc (the points of a square lattice at the spacing within
// its radius, in the plane normal to its direction), all at the nozzle's speed; its flow is so
// pi r^2 u at the rest density, or less when `rate` caps it (particles per second). It stops at the
// scene's particle budget (particles.max_count). A drain is a box: every particle inside it at a frame's
// start is removed. Both run once per frame, before its steps, and only when the scene lists them.

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/vec3.hpp>

#include "sim/solver_params.hpp"

namespace sph {

/// [[emitter]] in a scene file.
struct EmitterSpec {
    glm::vec3 position{0.0f};            ///< nozzle centre, m
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  ///< unit
    float speed = 1.0f;                  ///< m/s
    float radius = 0.05f;                ///< m
    float rate = 0.0f;                   ///< most particles per second (0: the nozzle's full flow)
    float start_s = 0.0f;                ///< first emission, s
    float stop_s = std::numeric_limits<float>::infinity();  ///< no emission after, s
};

/// [[drain]] in a scene file.
struct DrainSpec {
    Box box;
};

/// The disc an emitter emits: points relative to the nozzle centre, in its normal plane.
[[nodiscard]] std::vector<glm::vec3> nozzleDisc(const EmitterSpec& e, float spacing);

/// Seconds between two discs: a spacing at the nozzle speed, or longer when the rate caps the flow.
[[nodiscard]] double emitInterval(const EmitterSpec& e, std::size_t discSize, float spacing);

}  // namespace sph
