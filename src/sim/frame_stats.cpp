#include "sim/frame_stats.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace sph {

FrameStats measure(const Solver& solver) {
    const ParticleState& s = solver.state();
    FrameStats f;
    f.particles = s.size();
    if (s.size() == 0) return f;
    double ke = 0.0, vmax2 = 0.0, z = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const glm::vec3 v = s.velocity[i];
        const double v2 = static_cast<double>(v.x) * v.x + static_cast<double>(v.y) * v.y + static_cast<double>(v.z) * v.z;
        ke += 0.5 * s.mass[i] * v2;
        vmax2 = std::max(vmax2, v2);
        z += s.position[i].z;
    }
    f.kineticEnergyJ = ke;
    f.maxSpeedMps = std::sqrt(vmax2);
    f.meanHeightM = z / static_cast<double>(s.size());
    if (solver.has(Effect::Gravity)) {
        const double g = glm::length(solver.params().gravity), floor = solver.domain().min.z;
        double pe = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) pe += s.mass[i] * g * (s.position[i].z - floor);
        f.potentialEnergyJ = pe;
    }
    if (!s.pressure.empty()) {
        const SolverParams& p = solver.params();
        const double cap = eosCapRatio(p, solver.domain().max.z - solver.domain().min.z);
        double ie = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) ie += s.mass[i] * eosInternalEnergy(p, s.density[i] / p.rho0, cap);
        f.internalEnergyJ = ie;
    }
    if (!s.density.empty()) {
        const double rho0 = solver.params().rho0;
        double sum = 0.0, mx = 0.0, nb = 0.0, csum = 0.0, cmax = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) {
            const double e = std::abs(s.density[i] - rho0) / rho0;
            sum += e;
            mx = std::max(mx, e);
            nb += s.neighbors[i];
            const double c = std::max(s.density[i] / rho0 - 1.0, 0.0);
            csum += c;
            cmax = std::max(cmax, c);
        }
        f.compressionAvgPct = 100.0 * csum / static_cast<double>(s.size());
        f.compressionMaxPct = 100.0 * cmax;
        f.densityErrAvgPct = 100.0 * sum / static_cast<double>(s.size());
        f.densityErrMaxPct = 100.0 * mx;
        f.neighborsAvg = nb / static_cast<double>(s.size());
    }
    return f;
}

}  // namespace sph
