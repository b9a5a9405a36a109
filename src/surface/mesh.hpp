#pragma once
// A triangle mesh: shared vertices with normals, three indices per triangle (counter-clockwise seen
// from outside).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace sph::surface {

struct Mesh {
    std::vector<glm::vec3> positions;  ///< m
    std::vector<glm::vec3> normals;    ///< unit, outward
    std::vector<std::uint32_t> indices;
    [[nodiscard]] std::size_t triangleCount() const { return indices.size() / 3; }
    void clear() {
        positions.clear();
        normals.clear();
        indices.clear();
    }
};

/// Signed volume enclosed by a closed, outward-oriented mesh (divergence theorem), m^3.
[[nodiscard]] double enclosedVolume(const Mesh& m);
/// Total triangle area, m^2.
[[nodiscard]] double surfaceArea(const Mesh& m);

/// Binary little-endian PLY (vertex x y z nx ny nz as float, face as uchar count + uint vertex
/// indices), which MeshLab and Blender open. Written under a temporary name and renamed. Returns "" or
/// the reason it failed.
[[nodiscard]] std::string writeMeshPly(const std::filesystem::path& file, const Mesh& m, double time_s);

}  // namespace sph::surface
