#pragma once
// Neighbour search: a uniform cell grid over the domain box, rebuilt every step with a counting sort.
//
// Design. The domain is a bounded box, so cells are indexed densely, c = ix + nx (iy + ny iz): a
// perfect hash with no collisions and no hash table to probe. The cell edge equals the kernel support,
// so every neighbour of a particle lies in the 3 x 3 x 3 block of cells around it. Each cell is further
// cut into kSlices slices along x (the fastest index), which costs nothing in the sort but lets a query
// read only part of a row: build() counting-sorts the particles by slice (stable, so deterministic) and
// returns the permutation; the owner reorders its particle arrays with it, after which each x-row of
// three cells is one contiguous index range. A query visits the nine rows around the particle and, in
// each, only the slices that the chord of its support sphere reaches: with the row's distance dy, dz,
// only x within sqrt(R^2 - dy^2 - dz^2) can hold a neighbour. That cuts the candidates from 27 cells
// (6.4x the sphere's volume) to about 3x (measured on the lecture set: 2.96 candidates per neighbour
// at 2h, 3.1 at h), with a square root and two multiplications per row instead of a search.
// Positions outside the box are clamped into the border cells; clamping is monotone and moves cell
// coordinates by at most what the positions moved, so no pair within the support is ever missed.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace sph {

/// |d|^2 exactly as every neighbour test forms it: fma(dz, dz, fma(dy, dy, dx * dx)) where the CPU has
/// FMA, else (dx dx + dy dy) + dz dz. Written out because the compiler may contract a plain
/// dx*dx + dy*dy + dz*dz differently in each place, and a pair at the support's edge would then be
/// found by one search and not by another.
inline float distance2(float dx, float dy, float dz) {
#ifdef __FMA__
    return std::fma(dz, dz, std::fma(dy, dy, dx * dx));
#else
    return (dx * dx + dy * dy) + dz * dz;
#endif
}

class SpatialHash {
public:
    /// Slices per cell along x.
    static constexpr int kSlices = 8;
    SpatialHash() = default;
    /// Sets the grid over [domainMin, domainMax] with cells of edge cellSize (metres, = kernel support).
    SpatialHash(glm::vec3 domainMin, glm::vec3 domainMax, float cellSize);

    /// Counting-sorts `positions` by cell. Afterwards order()[k] is the old index of the particle that
    /// belongs at sorted position k; the caller must reorder its arrays with it before querying.
    void build(std::span<const glm::vec3> positions);

    /// Rewrites the sorted coordinates from positions already in sorted order that moved a little
    /// since build() (PBF's projection), keeping the cells: queries stay valid for a displacement
    /// small against a cell, and exact neighbour lists of build() time stay the lists in use.
    void resync(std::span<const glm::vec3> sortedPositions);

    [[nodiscard]] const std::vector<std::uint32_t>& order() const { return order_; }
    [[nodiscard]] float cellSize() const { return cellSize_; }
    /// Grid size: slices along x, cells along y and z.
    [[nodiscard]] glm::ivec3 dims() const { return {nx_, ny_, nz_}; }
    [[nodiscard]] std::size_t cellCount() const { return cellStart_.empty() ? 0 : cellStart_.size() - 1; }
    /// Cell (slice) of sorted particle k.
    [[nodiscard]] std::uint32_t cellOfSorted(std::size_t k) const { return sortedCell_[k]; }
    [[nodiscard]] std::uint32_t cellOf(glm::vec3 p) const;

    /// Writes the (at most nine) contiguous sorted-index ranges [begin[k], end[k]) that can hold
    /// particles within `radius` (<= cellSize) of `p` and returns how many there are. Candidates still
    /// need the test r < radius. (Plain arrays rather than a callback: the solver's loops over these
    /// ranges must vectorise.)
    int candidateRanges(glm::vec3 p, float radius, std::uint32_t (&begin)[9], std::uint32_t (&end)[9]) const {
        return groupRanges(&p.x, &p.y, &p.z, 0, 1, radius, begin, end);  // a group of one
    }

    /// The cell row (y and z cell index) a position falls in, as cellOf() and candidateRanges() find it.
    [[nodiscard]] glm::ivec2 rowOf(glm::vec3 p) const {
        return {clampAxis((p.y - min_.y) * invCell_, ny_), clampAxis((p.z - min_.z) * invCell_, nz_)};
    }
    /// candidateRanges() for a group of points that share one cell row (rowOf): ranges that hold every
    /// candidate of each of them (the union of their chords, row by row). Points (x[k], y[k], z[k]),
    /// k in [k0, k1). The row comes from the position (three integer divisions of a cell index were a
    /// sixth of the neighbour-list build); a point with a NaN coordinate gets no candidates.
    int groupRanges(const float* x, const float* y, const float* z, std::size_t k0, std::size_t k1, float radius,
                    std::uint32_t (&begin)[9], std::uint32_t (&end)[9]) const {
        const glm::ivec2 row = rowOf({x[k0], y[k0], z[k0]});
        const float r2 = radius * radius;
        const int y0 = row.x > 0 ? row.x - 1 : 0, y1 = row.x + 1 < ny_ ? row.x + 1 : ny_ - 1;
        const int z0 = row.y > 0 ? row.y - 1 : 0, z1 = row.y + 1 < nz_ ? row.y + 1 : nz_ - 1;
        const float xmax = static_cast<float>(nx_ - 1);
        int count = 0;
        for (int zc = z0; zc <= z1; ++zc)
            for (int yc = y0; yc <= y1; ++yc) {
                float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
                for (std::size_t k = k0; k < k1; ++k) {
                    const float gy = axisGap(y[k], min_.y, yc, ny_), gz = axisGap(z[k], min_.z, zc, nz_);
                    const float rem = r2 - gz * gz - gy * gy;
                    if (rem < 0.0f) continue;
                    const float xs = (x[k] - min_.x) * invSlice_, half = std::sqrt(rem) * invSlice_;
                    lo = std::min(lo, xs - half);
                    hi = std::max(hi, xs + half);
                }
                if (!(lo <= hi)) continue;
                const float a = std::clamp(lo, 0.0f, xmax), b = std::clamp(hi, 0.0f, xmax);
                const std::size_t r = static_cast<std::size_t>(nx_) * (static_cast<std::size_t>(yc) + static_cast<std::size_t>(ny_) * static_cast<std::size_t>(zc));
                const std::uint32_t rb = cellStart_[r + static_cast<std::size_t>(a)];
                const std::uint32_t re = cellStart_[r + static_cast<std::size_t>(b) + 1];
                begin[count] = rb;
                end[count] = re;
                count += rb < re ? 1 : 0;
            }
        return count;
    }

    /// Sorted SoA coordinates (derived from the positions given to build()).
    [[nodiscard]] const std::vector<float>& sortedX() const { return sx_; }
    [[nodiscard]] const std::vector<float>& sortedY() const { return sy_; }
    [[nodiscard]] const std::vector<float>& sortedZ() const { return sz_; }

    /// Calls f(j, r2) for every sorted particle j with |p - x_j|^2 < support^2 (the point p may be any
    /// position; `sorted` are the positions in sorted order).
    template <class F>
    void forEachNeighbor(std::span<const glm::vec3> sorted, glm::vec3 p, float support, F&& f) const {
        const float s2 = support * support;
        std::uint32_t rb[9], re[9];
        const int nr = candidateRanges(p, support, rb, re);
        for (int k = 0; k < nr; ++k)
            for (std::uint32_t j = rb[k]; j < re[k]; ++j) {
                const glm::vec3 d = p - sorted[j];
                const float r2 = distance2(d.x, d.y, d.z);
                if (r2 < s2) f(j, r2);
            }
    }

private:
    /// Distance from coordinate v to the slab of cell index c along an axis (0 inside). Border cells
    /// reach to infinity, as clamped positions live there.
    [[nodiscard]] float axisGap(float v, float lo, int c, int n) const {
        const float a = lo + static_cast<float>(c) * cellSize_;
        const float b = a + cellSize_;
        if (c > 0 && v < a) return a - v;
        if (c < n - 1 && v > b) return v - b;
        return 0.0f;
    }
    /// Cell index along an axis from the position in cell units, clamped into [0, n) (NaN lands in 0).
    static int clampAxis(float v, int n) {
        const int i = v > 0.0f ? static_cast<int>(std::min(v, static_cast<float>(n - 1))) : 0;
        return std::min(i, n - 1);
    }
    /// Slice index along x, clamped into the grid (NaN lands in 0).
    [[nodiscard]] int slice(float x) const {
        const float v = (x - min_.x) * invSlice_;
        const int i = v > 0.0f ? static_cast<int>(std::min(v, static_cast<float>(nx_ - 1))) : 0;
        return std::min(i, nx_ - 1);
    }

    glm::vec3 min_{0.0f};
    float cellSize_ = 1.0f;
    float invCell_ = 1.0f;
    float invSlice_ = 1.0f;
    int nx_ = 1, ny_ = 1, nz_ = 1;  // nx_ counts slices, ny_ and nz_ cells
    std::vector<std::uint32_t> cellStart_;   // size cells + 1: sorted range of cell c is [cellStart_[c], cellStart_[c+1])
    std::vector<std::uint32_t> sortedCell_;  // cell of each sorted particle
    std::vector<std::uint32_t> order_;       // sorted position -> old index
    std::vector<std::uint32_t> unsortedCell_;
    std::vector<float> sx_, sy_, sz_;
};

/// The candidate ranges of many query points, computed once per step by the neighbour stage: nine
/// (begin, end) slots per point (the Ranges form of a Neighborhood, and what NeighborLists filters).
class NeighborRanges {
public:
    /// Query points are the grid's own sorted particles.
    void buildSelf(const SpatialHash& grid, float radius);
    /// Query points are `x, y, z` (any positions) against `grid`.
    void buildCross(const SpatialHash& grid, const float* x, const float* y, const float* z, std::size_t n, float radius);
    [[nodiscard]] int count(std::size_t i) const { return count_[i]; }
    [[nodiscard]] const std::uint32_t* begin(std::size_t i) const { return &begin_[i * 9]; }
    [[nodiscard]] const std::uint32_t* end(std::size_t i) const { return &end_[i * 9]; }
    [[nodiscard]] std::size_t size() const { return count_.size(); }
    [[nodiscard]] std::size_t bytes() const { return (begin_.size() + end_.size()) * sizeof(std::uint32_t) + count_.size(); }
    void clear() {
        begin_ = {};
        end_ = {};
        count_ = {};
    }

private:
    std::vector<std::uint32_t> begin_, end_;
    std::vector<std::uint8_t> count_;
};

/// Upper bound on the grid's cell count, checked when a scene loads (so memory stays bounded).
inline constexpr std::size_t kMaxGridCells = 64u * 1024u * 1024u;
/// Cells the grid would need for a box and a cell size.
[[nodiscard]] std::size_t gridCellCount(glm::vec3 domainMin, glm::vec3 domainMax, float cellSize);

}  // namespace sph
