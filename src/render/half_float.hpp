#pragma once
// Float to IEEE half conversion for GL_HALF_FLOAT vertex positions (what the lecture's half.hpp is for).

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace sph::render {

/// Writes (p - offset) of each position as four halves (x, y, z, 0): 8 bytes per particle, aligned.
/// Uses the CPU's F16C instructions when the build targets them, GLM's packHalf otherwise.
/// F16C rounds to nearest even (GLM's fallback can be one unit lower); the offset (the domain's centre) keeps values small so precision stays high.
void packHalfPositions(std::span<const glm::vec3> positions, glm::vec3 offset, std::vector<std::uint16_t>& out);

/// The float a half stands for (tests and checks).
[[nodiscard]] float halfToFloat(std::uint16_t h);

}  // namespace sph::render
