#pragma once
// Particle export as binary little-endian PLY (Turk 1994), readable by MeshLab, ParaView and Blender.

#include <filesystem>
#include <string>

#include "sim/solver.hpp"

namespace sph {

/// Writes `element vertex N` with float x y z vx vy vz density pressure, in the particles' initial
/// order (stable across frames), and `comment time_s <t>`. The file appears complete or not at all
/// (written to a temporary name, then renamed). Returns an empty string or the error message.
[[nodiscard]] std::string writeParticlesPly(const std::filesystem::path& file, const Solver& solver);

/// The foam effect's diffuse particles: `element vertex N` with float x y z vx vy vz lifetime and uchar
/// kind (0 spray, 1 foam, 2 bubble), in their own order (the oldest first). The same atomic write.
[[nodiscard]] std::string writeDiffusePly(const std::filesystem::path& file, const Solver& solver);

}  // namespace sph
