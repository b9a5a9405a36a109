// Density: the SPH summation rho_i = sum_j m_j W(r_ij) (Monaghan 1992, "Smoothed particle
// hydrodynamics"), with wall samples adding their rest mass Psi_b (Akinci et al. 2012, "Versatile
// rigid-fluid coupling for incompressible SPH").
#include <algorithm>
#include <limits>

#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::stages {

namespace {

struct DensitySum {
    float rho;
    int count;
};

// One span of neighbours as a free function taking everything by value: inside an OpenMP-outlined
// body GCC reloads shared pointers in every iteration and gives up vectorising; here all inputs are
// locals, so the `omp simd` reduction becomes vector code (gathers for exact lists).
/// sum_j m_j W_ij over one span, with m_j = m[j] (wall samples' Psi_b) or, for m = nullptr, 1 (the
/// fluid: the caller multiplies by the common mass).
template <class Exact, class K>
DensitySum densitySpan(const K k, const std::uint32_t* __restrict idx, std::uint32_t b, std::uint32_t e,
                       const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                       const float* __restrict m, float xi, float yi, float zi, float s2) {
    float rho = 0.0f;
    int count = 0;
    if (m) {
#pragma omp simd reduction(+ : rho, count)
        for (std::size_t n = b; n < e; ++n) {
            const auto j = spanIndex<Exact>(idx, n);
            const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            const float mj = m[j], w = k.density(r2);  // unconditional: see wcsphSpan
            const bool in = Exact::value || r2 < s2;
            rho += in ? mj * w : 0.0f;
            count += in ? 1 : 0;
        }
    } else {
#pragma omp simd reduction(+ : rho, count)
        for (std::size_t n = b; n < e; ++n) {
            const auto j = spanIndex<Exact>(idx, n);
            const float dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            const float w = k.density(r2);
            const bool in = Exact::value || r2 < s2;
            rho += in ? w : 0.0f;
            count += in ? 1 : 0;
        }
    }
    return {rho, count};
}

template <class K>
DensityRange densityPass(Context& c, const K& k) {
    const std::size_t n = c.size();
    const float s2 = c.support2();
    const auto pxSet_ = c.fluidXYZ();
    const float *px = pxSet_.x, *py = pxSet_.y, *pz = pxSet_.z;
    const float m = c.particleMass;
    const auto wxSet_ = c.wallArrays();
    const float *wx = wxSet_.x, *wy = wxSet_.y, *wz = wxSet_.z, *psi = wxSet_.psi;
    const Neighborhood& fluid = c.fluid;
    const Neighborhood* walls = c.walls;
    const bool self = fluid.holdsSelf();
    const float w0 = k.density(0.0f);
    float* rhoOut = c.state.density.data();
    std::uint16_t* nbOut = c.state.neighbors.data();
    float* vol = c.volumes ? c.work.vol.data() : nullptr;
    struct Range {
        float max = 0.0f, min = std::numeric_limits<float>::infinity();
    };
    const Range r = par::reduce(
        n, par::Split::Chunks, 256, Range{},
        [=, &fluid, &k](std::size_t i, Range& r) {
            const float xi = px[i], yi = py[i], zi = pz[i];
            // Exact lists leave the particle itself out: its own W(0) is added here.
            float sumW = self ? 0.0f : w0;
            int count = self ? -1 : 0;
            fluid.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                const DensitySum d = densitySpan<decltype(exact)>(k, idx, b, e, px, py, pz, nullptr, xi, yi, zi, s2);
                sumW += d.rho;
                count += d.count;
            });
            float rho = m * sumW;
            if (walls) {
                walls->visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
                    const DensitySum d = densitySpan<decltype(exact)>(k, idx, b, e, wx, wy, wz, psi, xi, yi, zi, s2);
                    rho += d.rho;
                    count += d.count;
                });
            }
            rhoOut[i] = rho;
            // NaN fails both comparisons: make it show as a non-positive minimum
            r.max = std::max(r.max, rho);
            r.min = rho > 0.0f ? std::min(r.min, rho) : -1.0f;
            nbOut[i] = static_cast<std::uint16_t>(std::clamp(count, 0, 65535));
            if (vol) vol[i] = m / rho;
        },
        [](Range a, Range b) { return Range{std::max(a.max, b.max), std::min(a.min, b.min)}; });
    return {r.max, n ? r.min : 0.0f};
}

}  // namespace

DensityRange computeDensity(Context& c) {
    DensityRange r;
    withKernel(c.params.kernel, c.params.h, [&](const auto& k) { r = densityPass(c, k); });
    return r;
}

}  // namespace sph::stages
