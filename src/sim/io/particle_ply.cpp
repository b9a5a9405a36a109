#include "sim/io/particle_ply.hpp"

#include "sim/io/atomic_file.hpp"
#include "sim/effects/foam.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace sph {

std::string writeParticlesPly(const std::filesystem::path& file, const Solver& solver) {
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    const ParticleState& s = solver.state();
    const std::size_t n = s.size();
    const float rho0 = solver.params().rho0;

    // Rows in id order (the initial order; emitted particles after, by age), 8 floats each. Ids are
    // not 0 .. n-1 once a source has emitted or drained particles: sorted, not used as row numbers
    // (as row numbers they wrote past the rows: heap corruption in the fountain's exports).
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return s.id[a] < s.id[b]; });
    std::vector<float> rows(n * 8);
    for (std::size_t row = 0; row < n; ++row) {
        const std::size_t k = order[row];
        float* r = &rows[row * 8];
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
               writeBytes(f, rows.data(), rows.size() * sizeof(float));
    });
}

std::string writeDiffusePly(const std::filesystem::path& file, const Solver& solver) {
    const auto* foam = dynamic_cast<const FoamEffect*>(solver.observer(Effect::Foam));
    const std::size_t n = foam ? foam->system().size() : 0;
    constexpr std::size_t kRow = 7 * sizeof(float) + 1;
    std::vector<unsigned char> rows(n * kRow);
    for (std::size_t k = 0; k < n; ++k) {
        const FoamSystem& d = foam->system();
        const float r[7] = {d.positions()[k].x,  d.positions()[k].y,  d.positions()[k].z, d.velocities()[k].x,
                            d.velocities()[k].y, d.velocities()[k].z, d.lifetimes()[k]};
        std::memcpy(&rows[k * kRow], r, sizeof r);
        rows[k * kRow + sizeof r] = static_cast<unsigned char>(d.kinds()[k]);
    }
    char header[512];
    const int len = std::snprintf(header, sizeof header,
                                  "ply\nformat binary_little_endian 1.0\ncomment sphdemo diffuse particles (foam effect)\n"
                                  "comment time_s %.9g\nelement vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                                  "property float vx\nproperty float vy\nproperty float vz\nproperty float lifetime\n"
                                  "property uchar kind\nend_header\n",
                                  solver.time(), n);
    return writeFileAtomically(file, [&](std::FILE* f) {
        return std::fwrite(header, 1, static_cast<std::size_t>(len), f) == static_cast<std::size_t>(len) &&
               writeBytes(f, rows.data(), rows.size());  // no foam yet: the header alone
    });
}

}  // namespace sph
