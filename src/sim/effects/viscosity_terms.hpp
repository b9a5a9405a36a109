#pragma once
// The viscous pair term, shared by the viscosity stage and the pressure pass that takes it into its
// own loop over the pairs.

#include <cstdint>

#include "sim/neighbors/neighborhood.hpp"

namespace sph::stages {

/// Weight of pair ij in sum_j V_j L(r_ij) (v_j - v_i): Morris et al. 1997, "Modeling low Reynolds
/// number incompressible flows using SPH" (L from the kernel set, >= 0, so viscosity only damps).
template <class K>
inline float viscousWeight(const K& k, float volj, float r) {
    return volj * k.viscLap(r);
}

struct Vec3Sum {
    float x, y, z;
};

/// sum_j V_j L(r_ij) (v_j - v_i) over one span (candidates outside the support weigh 0; the self
/// term is zero).
template <class Exact, class K>
Vec3Sum viscositySpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                      const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                      const float* __restrict vx, const float* __restrict vy, const float* __restrict vz,
                      const float* __restrict vol, float xi, float yi, float zi, float ui, float vi, float wi, float s2) {
    float lx = 0.0f, ly = 0.0f, lz = 0.0f;
#pragma omp simd reduction(+ : lx, ly, lz)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float volj = vol[j], uj = vx[j], vj = vy[j], wj = vz[j];  // unconditional loads: see wcsphSpan
        const float wv = viscousWeight(k, volj, std::sqrt(r2));
        const float w = (Exact::value || r2 < s2) ? wv : 0.0f;
        lx += w * (uj - ui);
        ly += w * (vj - vi);
        lz += w * (wj - wi);
    }
    return {lx, ly, lz};
}

}  // namespace sph::stages
