#include "sim/particle_ply.hpp"

#include "sim/atomic_file.hpp"

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace sph {

std::string writeParticlesPly(const std::filesystem::path& file, const Solver& solver) {
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    const ParticleState& s = solver.state();
    const std::size_t n = s.size();
    const float rho0 = solver.params().rho0;

    // Rows in initial (id) order: 8 floats each.
    std::vector<float> rows(n * 8);
    for (std::size_t k = 0; k < n; ++k) {
        float* r = &rows[static_cast<std::size_t>(s.id[k]) * 8];
        r[0] = s.position[k].x;
        r[1] = s.position[k].y;
        r[2] = s.position[k].z;
        r[3] = s.velocity[k].x;
        r[4] = s.velocity[k].y;
        r[5] = s.velocity[k].z;
        r[6] = s.density.empty() ? rho0 : s.density[k];
        r[7] = s.pressure.empty() ? 0.0f : s.pressure[k];
    }
    char header[512];
    const int len = std::snprintf(header, sizeof header,
                                  "ply\nformat binary_little_endian 1.0\ncomment sphdemo particles\ncomment time_s %.9g\n"
                                  "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                                  "property float vx\nproperty float vy\nproperty float vz\n"
                                  "property float density\nproperty float pressure\nend_header\n",
                                  solver.time(), n);

    return writeFileAtomically(file, [&](std::FILE* f) {
        return std::fwrite(header, 1, static_cast<std::size_t>(len), f) == static_cast<std::size_t>(len) &&
               std::fwrite(rows.data(), sizeof(float), rows.size(), f) == rows.size();
    });
}

}  // namespace sph
