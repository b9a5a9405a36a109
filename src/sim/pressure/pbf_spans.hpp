#pragma once
// PBF's pair loops over one neighbour span (pbf.cpp): the displacement from the multipliers (with the
// optional tensile correction) and XSPH's velocity average. Vectorised: branch-free over the span.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "sim/pressure/pair_gradients.hpp"

namespace sph::stages {

/// sum_j (l_i + l_j + s_corr(W_ij)) grad W_ij (unit masses) over one span.
template <class Exact, bool Scorr, class K>
Vec3Sum displacementSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                         const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                         const float* __restrict lambda, float xi, float yi, float zi, float li, float s2, float eps2,
                         float scorrK, float invWq, int scorrN) {
    const float rp = k.gradientPeak();  // see pair_gradients.hpp
    float gx = 0.0f, gy = 0.0f, gz = 0.0f;
    const int n1 = scorrN & 1, n2 = scorrN & 2, n4 = scorrN & 4, n8 = scorrN & 8;
#pragma omp simd reduction(+ : gx, gy, gz)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float lj = lambda[j];
        const bool in = (Exact::value || r2 < s2) & (r2 > eps2);
        const float r = std::sqrt(r2);
        float sc = 0.0f;
        if constexpr (Scorr) {
            // (W / W(dq))^n by squaring, branch-free: n is 1 .. 15
            const float t = k.density(r2) * invWq, t2 = t * t, t4 = t2 * t2, t8 = t4 * t4;
            sc = scorrK * (n1 ? t : 1.0f) * (n2 ? t2 : 1.0f) * (n4 ? t4 : 1.0f) * (n8 ? t8 : 1.0f);
        }
        const float f = in ? (li + lj - sc) * k.gradient(std::max(r, rp)) / r : 0.0f;
        gx += f * dx;
        gy += f * dy;
        gz += f * dz;
    }
    return {gx, gy, gz};
}

/// sum_j V_j W_ij (v_j - v_i) over one span (XSPH).
template <class Exact, class K>
Vec3Sum xsphSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                 const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                 const float* __restrict vx, const float* __restrict vy, const float* __restrict vz,
                 const float* __restrict vol, float xi, float yi, float zi, float ui, float vi, float wi, float s2) {
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
#pragma omp simd reduction(+ : sx, sy, sz)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float volj = vol[j], uj = vx[j], vj = vy[j], wj = vz[j], wk = k.density(r2);
        const float w = (Exact::value || r2 < s2) ? volj * wk : 0.0f;
        sx += w * (uj - ui);
        sy += w * (vj - vi);
        sz += w * (wj - wi);
    }
    return {sx, sy, sz};
}

}  // namespace sph::stages
