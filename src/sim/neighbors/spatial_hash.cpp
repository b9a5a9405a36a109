#include "sim/neighbors/spatial_hash.hpp"

#include <algorithm>
#include <cmath>

#include "sim/parallel/parallel_for.hpp"

namespace sph {

namespace {
int cellsAlong(float extent, float cellSize) {
    return std::max(1, static_cast<int>(std::ceil(extent / cellSize)));
}
}  // namespace

std::size_t gridCellCount(glm::vec3 domainMin, glm::vec3 domainMax, float cellSize) {
    const glm::vec3 ext = domainMax - domainMin;
    return static_cast<std::size_t>(cellsAlong(ext.x, cellSize / SpatialHash::kSlices)) * static_cast<std::size_t>(cellsAlong(ext.y, cellSize)) *
           static_cast<std::size_t>(cellsAlong(ext.z, cellSize));
}

SpatialHash::SpatialHash(glm::vec3 domainMin, glm::vec3 domainMax, float cellSize)
    : min_(domainMin), cellSize_(cellSize), invCell_(1.0f / cellSize), invSlice_(kSlices / cellSize) {
    const glm::vec3 ext = domainMax - domainMin;
    nx_ = cellsAlong(ext.x, cellSize / kSlices);
    ny_ = cellsAlong(ext.y, cellSize);
    nz_ = cellsAlong(ext.z, cellSize);
    cellStart_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * static_cast<std::size_t>(nz_) + 1, 0);
}

std::uint32_t SpatialHash::cellOf(glm::vec3 p) const {
    // NaN compares false everywhere and ends up in cell 0: a broken particle cannot index out of range.
    const int ix = slice(p.x);
    const int iy = clampAxis((p.y - min_.y) * invCell_, ny_);
    const int iz = clampAxis((p.z - min_.z) * invCell_, nz_);
    return static_cast<std::uint32_t>(ix + nx_ * (iy + ny_ * iz));
}

void SpatialHash::build(std::span<const glm::vec3> positions) {
    const std::size_t n = positions.size();
    const std::size_t cells = cellCount();
    unsortedCell_.resize(n);
    sortedCell_.resize(n);
    order_.resize(n);

    par::forEach(n, par::Split::Even, 0, [=, this](std::size_t i) {
        unsortedCell_[i] = cellOf(positions[i]);
    });

    // Counting sort: histogram, exclusive prefix sum, stable scatter. Serial and therefore
    // deterministic; it is a small share of a step (measured in sphbench).
    std::fill(cellStart_.begin(), cellStart_.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) ++cellStart_[unsortedCell_[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
    // Scatter using a running cursor per cell (cellStart_ shifted by one), then restore.
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t c = unsortedCell_[i];
        const std::uint32_t k = cellStart_[c]++;
        order_[k] = static_cast<std::uint32_t>(i);
        sortedCell_[k] = c;
    }
    for (std::size_t c = cells; c > 0; --c) cellStart_[c] = cellStart_[c - 1];
    cellStart_[0] = 0;

    sx_.resize(n);
    sy_.resize(n);
    sz_.resize(n);
    par::forEach(n, par::Split::Even, 0, [=, this](std::size_t k) {
        const glm::vec3 p = positions[order_[k]];
        sx_[k] = p.x;
        sy_[k] = p.y;
        sz_[k] = p.z;
    });
}

void SpatialHash::resync(std::span<const glm::vec3> sortedPositions) {
    const std::size_t n = sortedPositions.size();
    par::forEach(n, par::Split::Even, 0, [=, this](std::size_t k) {
        sx_[k] = sortedPositions[k].x;
        sy_[k] = sortedPositions[k].y;
        sz_[k] = sortedPositions[k].z;
    });
}

void NeighborRanges::buildSelf(const SpatialHash& grid, float radius) {
    // The sorted particles are query points like any other: cellOf(their position) is their own cell.
    buildCross(grid, grid.sortedX().data(), grid.sortedY().data(), grid.sortedZ().data(), grid.sortedX().size(), radius);
}

void NeighborRanges::buildCross(const SpatialHash& grid, const float* x, const float* y, const float* z, std::size_t n,
                                float radius) {
    begin_.resize(n * 9);
    end_.resize(n * 9);
    count_.resize(n);
    par::forEach(n, par::Split::Even, 0, [=, this, &grid](std::size_t i) {
        std::uint32_t b[9], e[9];
        const glm::vec3 p(x[i], y[i], z[i]);
        const int c = grid.candidateRanges(p, radius, b, e);
        for (int k = 0; k < c; ++k) {
            begin_[i * 9 + static_cast<std::size_t>(k)] = b[k];
            end_[i * 9 + static_cast<std::size_t>(k)] = e[k];
        }
        count_[i] = static_cast<std::uint8_t>(c);
    });
}

}  // namespace sph
