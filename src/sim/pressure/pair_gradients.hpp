#pragma once
// Pair loops over kernel gradients, shared by the iterative pressure solvers (DFSPH, PBF): each is
// one span of one particle's neighbours (see Neighborhood::visit) written as an `omp simd` reduction
// over unconditional loads, like the WCSPH pass (pressure_wcsph.cpp, wcsphSpan, says why).
// grad W_ij = dW/dr (r_ij) x_ij / r_ij with x_ij = x_i - x_j; pairs closer than kCoincident h (and i
// itself among candidate ranges) have no direction and contribute no gradient.
// Closer than the gradient's peak (2h/3 for the cubic spline) |dW/dr| is held at its peak value
// (Thomas & Couchman 1992, "Simulating the formation of a cluster of galaxies"): the spline's push
// otherwise weakens as two particles close in, and with a hundred neighbours (a support of 3
// spacings) the incompressible solvers paired particles up until they coincided (143 pairs in the
// small tank within 2 s). Mueller's spiky gradient has no such dip (peak 0: unchanged).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/stages/context.hpp"
#include "sim/effects/viscosity_terms.hpp"

namespace sph::stages {

/// sum_j grad W_ij, sum_j |grad W_ij|^2 and sum_j W_ij (unit masses) over one span.
struct GradientSums {
    float gx, gy, gz, g2, w;
};

template <class Exact, class K>
GradientSums gradientSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                          const float* __restrict px, const float* __restrict py, const float* __restrict pz, float xi,
                          float yi, float zi, float s2, float eps2) {
    const float rp = k.gradientPeak();
    float gx = 0.0f, gy = 0.0f, gz = 0.0f, g2 = 0.0f, w = 0.0f;
#pragma omp simd reduction(+ : gx, gy, gz, g2, w)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const bool near = Exact::value || r2 < s2;
        const bool in = near & (r2 > eps2);
        const float r = std::sqrt(r2);
        const float wk = k.density(r2);
        const float f = in ? k.gradient(std::max(r, rp)) / r : 0.0f;
        gx += f * dx;
        gy += f * dy;
        gz += f * dz;
        g2 += f * f * r2;
        w += near ? wk : 0.0f;
    }
    return {gx, gy, gz, g2, w};
}

/// gradientSpan over an exact list that also writes each pair's grad W_ij (unit mass) to gx[n], gy[n],
/// gz[n] for the list's entries n (the caller offsets the arrays so that entry b lands at its slot).
template <class K>
GradientSums gradientStoreSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                               const float* __restrict px, const float* __restrict py, const float* __restrict pz, float xi,
                               float yi, float zi, float eps2, float* __restrict ox, float* __restrict oy, float* __restrict oz) {
    const float rp = k.gradientPeak();
    float gx = 0.0f, gy = 0.0f, gz = 0.0f, g2 = 0.0f;
#pragma omp simd reduction(+ : gx, gy, gz, g2)
    for (std::size_t n = b; n < e; ++n) {
        const std::uint32_t j = idx[n];
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float r = std::sqrt(r2);
        const float f = r2 > eps2 ? k.gradient(std::max(r, rp)) / r : 0.0f;
        const float ux = f * dx, uy = f * dy, uz = f * dz;
        ox[n] = ux;
        oy[n] = uy;
        oz[n] = uz;
        gx += ux;
        gy += uy;
        gz += uz;
        g2 += f * f * r2;
    }
    return {gx, gy, gz, g2, 0.0f};
}

/// divergenceSpan from stored gradients (gradientStoreSpan): sum_j (v_i - v_j) . g_n.
inline float divergenceCachedSpan(const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                                  const float* __restrict vx, const float* __restrict vy, const float* __restrict vz,
                                  const float* __restrict gx, const float* __restrict gy, const float* __restrict gz, float ui,
                                  float vi, float wi) {
    float d = 0.0f;
#pragma omp simd reduction(+ : d)
    for (std::size_t n = b; n < e; ++n) {
        const std::uint32_t j = idx[n];
        d += gx[n] * (ui - vx[j]) + gy[n] * (vi - vy[j]) + gz[n] * (wi - vz[j]);
    }
    return d;
}

/// symmetricGradientSpan from stored gradients: sum_j (c_i + c_j) g_n.
inline Vec3Sum symmetricCachedSpan(const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                                   const float* __restrict coef, const float* __restrict gx, const float* __restrict gy,
                                   const float* __restrict gz, float ci) {
    float sx = 0.0f, sy = 0.0f, sz = 0.0f;
#pragma omp simd reduction(+ : sx, sy, sz)
    for (std::size_t n = b; n < e; ++n) {
        const float c = ci + coef[idx[n]];
        sx += c * gx[n];
        sy += c * gy[n];
        sz += c * gz[n];
    }
    return {sx, sy, sz};
}

/// sum_b Psi_b grad W_ib and sum_b Psi_b W_ib over one span of wall samples (g2 unused: walls do not move).
template <class Exact, class K>
GradientSums wallGradientSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                              const float* __restrict wx, const float* __restrict wy, const float* __restrict wz,
                              const float* __restrict psi, float xi, float yi, float zi, float s2, float eps2) {
    const float rp = k.gradientPeak();
    float gx = 0.0f, gy = 0.0f, gz = 0.0f, w = 0.0f;
#pragma omp simd reduction(+ : gx, gy, gz, w)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - wx[j], dy = yi - wy[j], dz = zi - wz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float psij = psi[j];
        const bool near = Exact::value || r2 < s2;
        const bool in = near & (r2 > eps2);
        const float r = std::sqrt(r2);
        const float wk = k.density(r2);
        const float f = in ? psij * k.gradient(std::max(r, rp)) / r : 0.0f;
        gx += f * dx;
        gy += f * dy;
        gz += f * dz;
        w += near ? psij * wk : 0.0f;
    }
    return {gx, gy, gz, 0.0f, w};
}

/// sum_b Psi_b v_b . grad W_ib over one span of (moving) wall samples.
template <class Exact, class K>
float wallVelocitySpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                       const float* __restrict wx, const float* __restrict wy, const float* __restrict wz,
                       const float* __restrict psi, const float* __restrict vx, const float* __restrict vy,
                       const float* __restrict vz, float xi, float yi, float zi, float s2, float eps2) {
    const float rp = k.gradientPeak();
    float sum = 0.0f;
#pragma omp simd reduction(+ : sum)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - wx[j], dy = yi - wy[j], dz = zi - wz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const bool in = (Exact::value || r2 < s2) & (r2 > eps2);
        const float r = std::sqrt(r2);
        const float f = in ? psi[j] * k.gradient(std::max(r, rp)) / r : 0.0f;
        sum += f * (vx[j] * dx + vy[j] * dy + vz[j] * dz);
    }
    return sum;
}

/// sum_j w_j W_ij over one span, w_j = weight[j] or, for weight = nullptr, 1.
template <class Exact, class K>
float kernelSumSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                    const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                    const float* __restrict weight, float xi, float yi, float zi, float s2) {
    float w = 0.0f;
    if (weight) {
#pragma omp simd reduction(+ : w)
        for (std::size_t n = b; n < e; ++n) {
            const auto j = spanIndex<Exact>(idx, n);
            const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            const float wj = weight[j], wk = k.density(r2);
            w += (Exact::value || r2 < s2) ? wj * wk : 0.0f;
        }
    } else {
#pragma omp simd reduction(+ : w)
        for (std::size_t n = b; n < e; ++n) {
            const auto j = spanIndex<Exact>(idx, n);
            const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            const float wk = k.density(r2);
            w += (Exact::value || r2 < s2) ? wk : 0.0f;
        }
    }
    return w;
}

/// sum_j (v_i - v_j) . grad W_ij over one span (unit masses): the density change rate's fluid part.
template <class Exact, class K>
float divergenceSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                     const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                     const float* __restrict vx, const float* __restrict vy, const float* __restrict vz, float xi,
                     float yi, float zi, float ui, float vi, float wi, float s2, float eps2) {
    const float rp = k.gradientPeak();
    float d = 0.0f;
#pragma omp simd reduction(+ : d)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float uj = vx[j], vj = vy[j], wj = vz[j];
        const bool in = (Exact::value || r2 < s2) & (r2 > eps2);
        const float r = std::sqrt(r2);
        const float f = in ? k.gradient(std::max(r, rp)) / r : 0.0f;
        d += f * ((ui - uj) * dx + (vi - vj) * dy + (wi - wj) * dz);
    }
    return d;
}

/// sum_j (c_i + c_j) grad W_ij over one span (unit masses).
template <class Exact, class K>
Vec3Sum symmetricGradientSpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                              const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                              const float* __restrict coef, float xi, float yi, float zi, float ci, float s2, float eps2) {
    const float rp = k.gradientPeak();
    float gx = 0.0f, gy = 0.0f, gz = 0.0f;
#pragma omp simd reduction(+ : gx, gy, gz)
    for (std::size_t n = b; n < e; ++n) {
        const auto j = spanIndex<Exact>(idx, n);
        const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const float r2 = dx * dx + dy * dy + dz * dz;
        const float cj = coef[j];
        const bool in = (Exact::value || r2 < s2) & (r2 > eps2);
        const float r = std::sqrt(r2);
        const float f = in ? (ci + cj) * k.gradient(std::max(r, rp)) / r : 0.0f;
        gx += f * dx;
        gy += f * dy;
        gz += f * dz;
    }
    return {gx, gy, gz};
}

/// Sum of n floats in an order that does not depend on the thread count (fixed blocks in double, then
/// the blocks in order): a solver's convergence test must not flip with the number of threads.
[[nodiscard]] double orderedSum(const std::vector<float>& a, std::size_t n);

}  // namespace sph::stages
