#include "surface/color_field.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/common.hpp>

#include "sim/kernels.hpp"
#include "surface/marching_cubes.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph::surface {

namespace {

constexpr int kPlanesPerChunk = ScalarGrid::kBrick;  // one brick layer: the unit of parallel work

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void sampleColorField(std::span<const glm::vec3> positions, const SurfaceParams& sp, ScalarGrid& grid) {
    const CubicSplineSet kernel(sp.smoothing_m);
    const float R = kernel.support();
    const float step = sp.step_m;
    if (positions.empty()) {
        grid.reset(glm::vec3(0.0f), glm::vec3(step), step);
        return;
    }
    glm::vec3 lo = positions[0], hi = positions[0];
    for (const glm::vec3& p : positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    // One step more than the support on each side: samples beyond it are exactly 0, so the surface closes.
    grid.reset(lo - glm::vec3(R + step), hi + glm::vec3(R + step), step);
    const float inv = 1.0f / step;
    const auto toGrid = [&](float x, int a) { return (x - grid.origin[a]) * inv; };

    // Active bricks: those a particle's support reaches, grown by one cell downwards so that every
    // cell with a non-zero corner lies in an active brick (cells belong to their lower corner's brick).
    constexpr int B = ScalarGrid::kBrick;
    for (const glm::vec3& p : positions) {
        glm::ivec3 b0, b1;
        for (int a = 0; a < 3; ++a) {
            b0[a] = std::clamp(static_cast<int>(std::floor(toGrid(p[a] - R, a))) - 1, 0, grid.dims[a] - 2) / B;
            b1[a] = std::clamp(static_cast<int>(std::ceil(toGrid(p[a] + R, a))), 0, grid.dims[a] - 2) / B;
        }
        for (int bk = b0.z; bk <= b1.z; ++bk)
            for (int bj = b0.y; bj <= b1.y; ++bj)
                for (int bi = b0.x; bi <= b1.x; ++bi) grid.active[grid.brickIndex(bi, bj, bk)] = 1;
    }

    // Scatter: each particle adds V W to the samples within its support. Work is split into slabs of
    // sample planes, each slab written by one thread from the particles that reach it, in particle
    // order: no two threads write one sample, and the sums are the same for any thread count.
    const int chunks = (grid.dims.z + kPlanesPerChunk - 1) / kPlanesPerChunk;
    std::vector<std::uint32_t> chunkStart(static_cast<std::size_t>(chunks) + 1, 0);
    const auto planeRange = [&](float z, int& k0, int& k1) {
        k0 = std::max(0, static_cast<int>(std::ceil(toGrid(z - R, 2))));
        k1 = std::min(grid.dims.z - 1, static_cast<int>(std::floor(toGrid(z + R, 2))));
    };
    for (const glm::vec3& p : positions) {
        int k0, k1;
        planeRange(p.z, k0, k1);
        for (int c = k0 / kPlanesPerChunk; c <= k1 / kPlanesPerChunk; ++c) ++chunkStart[c + 1];
    }
    for (int c = 0; c < chunks; ++c) chunkStart[c + 1] += chunkStart[c];
    std::vector<std::uint32_t> members(chunkStart[chunks]);
    {
        std::vector<std::uint32_t> fill(chunkStart.begin(), chunkStart.end() - 1);
        for (std::uint32_t n = 0; n < positions.size(); ++n) {
            int k0, k1;
            planeRange(positions[n].z, k0, k1);
            for (int c = k0 / kPlanesPerChunk; c <= k1 / kPlanesPerChunk; ++c) members[fill[c]++] = n;
        }
    }
    const float V = sp.particleVolume_m3, R2 = R * R;
    par::forEach(static_cast<std::size_t>(std::max(chunks, 0)), par::Split::Chunks, 1, [&](std::size_t cIndex) {
        const int c = static_cast<int>(cIndex);
        const int cz0 = c * kPlanesPerChunk, cz1 = std::min(grid.dims.z - 1, cz0 + kPlanesPerChunk - 1);
        for (std::uint32_t m = chunkStart[c]; m < chunkStart[c + 1]; ++m) {
            const glm::vec3 p = positions[members[m]];
            int k0, k1;
            planeRange(p.z, k0, k1);
            k0 = std::max(k0, cz0);
            k1 = std::min(k1, cz1);
            const int j0 = std::max(0, static_cast<int>(std::ceil(toGrid(p.y - R, 1))));
            const int j1 = std::min(grid.dims.y - 1, static_cast<int>(std::floor(toGrid(p.y + R, 1))));
            const int i0 = std::max(0, static_cast<int>(std::ceil(toGrid(p.x - R, 0))));
            const int i1 = std::min(grid.dims.x - 1, static_cast<int>(std::floor(toGrid(p.x + R, 0))));
            for (int k = k0; k <= k1; ++k) {
                const float dz = grid.origin.z + step * k - p.z;
                for (int j = j0; j <= j1; ++j) {
                    const float dy = grid.origin.y + step * j - p.y;
                    const float ryz = dy * dy + dz * dz;
                    if (ryz >= R2) continue;
                    float* row = grid.values.data() + grid.index(0, j, k);
#pragma omp simd
                    for (int i = i0; i <= i1; ++i) {
                        const float dx = grid.origin.x + step * static_cast<float>(i) - p.x;
                        const float r2 = dx * dx + ryz;
                        row[i] += r2 < R2 ? V * kernel.density(r2) : 0.0f;
                    }
                }
            }
        }
    });
}

void reconstructSurface(std::span<const glm::vec3> positions, const SurfaceParams& params, ScalarGrid& grid, Mesh& out,
                        SurfaceTimings* timings) {
    const auto t0 = std::chrono::steady_clock::now();
    sampleColorField(positions, params, grid);
    const auto t1 = std::chrono::steady_clock::now();
    marchingCubes(grid, params.iso, out);
    if (timings) {
        timings->fieldMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
        timings->meshMs = msSince(t1);
    }
}

Mesh reconstructSurface(std::span<const glm::vec3> positions, const SurfaceParams& params) {
    ScalarGrid grid;
    Mesh m;
    reconstructSurface(positions, params, grid, m);
    return m;
}

}  // namespace sph::surface
