#include "surface/mesh.hpp"

#include "sim/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <bit>
#include <cstring>
#include <system_error>

#include <glm/geometric.hpp>

namespace sph::surface {

double enclosedVolume(const Mesh& m) {
    double v = 0.0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::dvec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
        v += glm::dot(a, glm::cross(b, c));
    }
    return v / 6.0;
}

double surfaceArea(const Mesh& m) {
    double s = 0.0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const glm::dvec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
        s += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return s;
}

std::string writeMeshPly(const std::filesystem::path& file, const Mesh& m, double time_s) {
    // x86-64 and the other targets are little-endian; the static_assert keeps it honest elsewhere.
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    std::vector<float> rows(6 * m.positions.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            rows[6 * i + a] = m.positions[i][a];
            rows[6 * i + 3 + a] = m.normals[i][a];
        }
    }
    std::vector<unsigned char> faces(13 * m.triangleCount());
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        faces[13 * t] = 3;
        std::memcpy(&faces[13 * t + 1], &m.indices[3 * t], 12);
    }
    return writeFileAtomically(file, [&](std::FILE* f) {
        std::fprintf(f,
                     "ply\nformat binary_little_endian 1.0\ncomment sphdemo fluid surface (marching cubes)\n"
                     "comment time_s %.9g\nelement vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                     "property float nx\nproperty float ny\nproperty float nz\nelement face %zu\n"
                     "property list uchar uint vertex_indices\nend_header\n",
                     time_s, m.positions.size(), m.triangleCount());
        return writeBytes(f, rows.data(), rows.size() * sizeof(float)) && writeBytes(f, faces.data(), faces.size());
    });
}

}  // namespace sph::surface
