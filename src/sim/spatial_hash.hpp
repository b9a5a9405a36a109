#pragma once
// Neighbour search: a uniform cell grid over the domain box, rebuilt every step with a counting sort.
//
// Design. The domain is a bounded box, so cells are indexed densely, c = ix + nx (iy + ny iz): a
// perfect hash with no collisions and no hash table to probe. The cell edge equals the kernel support,
// so every neighbour of a particle lies in the 3 x 3 x 3 block of cells around it. build() counting-
// sorts the particles by cell (stable, so deterministic) and returns the permutation; the owner
// reorders its particle arrays with it, after which each cell's particles are contiguous and, because
// x is the fastest index, the three cells of one x-row are contiguous too: a neighbour query is nine
// contiguous index ranges, which keeps the inner loops streaming through memory.
// Within a cell the particles are ordered by x, so a whole x-row of three cells is sorted by x, and a
// query clips each row to the chord of its support sphere (two binary searches): with the row's
// distance in y and z, only x within sqrt(R^2 - dy^2 - dz^2) of the query can be a neighbour. That
// cuts the candidates from 27 cells (6.4x the sphere's volume) to about 3x, without smaller cells.
// Positions outside the box are clamped into the border cells; clamping is monotone and moves cell
// coordinates by at most what the positions moved, so no pair within the support is ever missed.

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

namespace sph {

class SpatialHash {
public:
    SpatialHash() = default;
    /// Sets the grid over [domainMin, domainMax] with cells of edge cellSize (metres, = kernel support).
    SpatialHash(glm::vec3 domainMin, glm::vec3 domainMax, float cellSize);

    /// Counting-sorts `positions` by cell. Afterwards order()[k] is the old index of the particle that
    /// belongs at sorted position k; the caller must reorder its arrays with it before querying.
    void build(std::span<const glm::vec3> positions);

    [[nodiscard]] const std::vector<std::uint32_t>& order() const { return order_; }
    [[nodiscard]] float cellSize() const { return cellSize_; }
    [[nodiscard]] glm::ivec3 dims() const { return {nx_, ny_, nz_}; }
    [[nodiscard]] std::size_t cellCount() const { return cellStart_.empty() ? 0 : cellStart_.size() - 1; }
    /// Cell of sorted particle k.
    [[nodiscard]] std::uint32_t cellOfSorted(std::size_t k) const { return sortedCell_[k]; }
    [[nodiscard]] std::uint32_t cellOf(glm::vec3 p) const;

    /// Writes the (at most nine) contiguous sorted-index ranges [begin[k], end[k]) that can hold
    /// particles within `radius` (<= cellSize) of `p`, whose cell is `cell`, and returns how many there
    /// are. Candidates still need the test r < radius. (Plain arrays rather than a callback: the
    /// solver's loops over these ranges must vectorise.)
    int candidateRanges(std::uint32_t cell, glm::vec3 p, float radius, std::uint32_t (&begin)[9], std::uint32_t (&end)[9]) const {
        const int ix = static_cast<int>(cell % static_cast<std::uint32_t>(nx_));
        const int iy = static_cast<int>((cell / static_cast<std::uint32_t>(nx_)) % static_cast<std::uint32_t>(ny_));
        const int iz = static_cast<int>(cell / static_cast<std::uint32_t>(nx_ * ny_));
        const int x0 = ix > 0 ? ix - 1 : 0;
        const int x1 = ix + 1 < nx_ ? ix + 1 : nx_ - 1;
        const float r2 = radius * radius;
        int count = 0;
        for (int z = iz - 1; z <= iz + 1; ++z) {
            if (z < 0 || z >= nz_) continue;
            const float dz = axisGap(p.z, min_.z, z, nz_);
            for (int y = iy - 1; y <= iy + 1; ++y) {
                if (y < 0 || y >= ny_) continue;
                const float dy = axisGap(p.y, min_.y, y, ny_);
                const float rem = r2 - dy * dy - dz * dz;
                if (rem < 0.0f) continue;
                const std::size_t row = static_cast<std::size_t>(nx_) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny_) * static_cast<std::size_t>(z));
                std::uint32_t b = cellStart_[row + static_cast<std::size_t>(x0)];
                std::uint32_t e = cellStart_[row + static_cast<std::size_t>(x1) + 1];
                if (b >= e) continue;
                if (e - b > kClipMin) {  // short rows: two binary searches cost more than they save
                    const float half = std::sqrt(rem);
                    b = lowerBound(b, e, p.x - half);
                    e = upperBound(b, e, p.x + half);
                }
                if (b < e) {
                    begin[count] = b;
                    end[count] = e;
                    ++count;
                }
            }
        }
        return count;
    }

    /// Calls f(begin, end) for each candidate range (see candidateRanges).
    template <class F>
    void forEachCandidateRange(std::uint32_t cell, glm::vec3 p, float radius, F&& f) const {
        std::uint32_t b[9], e[9];
        const int n = candidateRanges(cell, p, radius, b, e);
        for (int k = 0; k < n; ++k) f(b[k], e[k]);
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
        const int nr = candidateRanges(cellOf(p), p, support, rb, re);
        for (int k = 0; k < nr; ++k)
            for (std::uint32_t j = rb[k]; j < re[k]; ++j) {
                const glm::vec3 d = p - sorted[j];
                const float r2 = d.x * d.x + d.y * d.y + d.z * d.z;
                if (r2 < s2) f(j, r2);
            }
    }

private:
    static constexpr std::uint32_t kClipMin = 24;
    /// Distance from coordinate v to the slab of cell index c along an axis (0 inside). Border cells
    /// reach to infinity, as clamped positions live there.
    [[nodiscard]] float axisGap(float v, float lo, int c, int n) const {
        const float a = lo + static_cast<float>(c) * cellSize_;
        const float b = a + cellSize_;
        if (c > 0 && v < a) return a - v;
        if (c < n - 1 && v > b) return v - b;
        return 0.0f;
    }
    [[nodiscard]] std::uint32_t lowerBound(std::uint32_t b, std::uint32_t e, float x) const {
        while (b < e) {
            const std::uint32_t mid = b + (e - b) / 2;
            if (sx_[mid] < x) b = mid + 1; else e = mid;
        }
        return b;
    }
    [[nodiscard]] std::uint32_t upperBound(std::uint32_t b, std::uint32_t e, float x) const {
        while (b < e) {
            const std::uint32_t mid = b + (e - b) / 2;
            if (!(x < sx_[mid])) b = mid + 1; else e = mid;
        }
        return b;
    }

    glm::vec3 min_{0.0f};
    float cellSize_ = 1.0f;
    float invCell_ = 1.0f;
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::uint32_t> cellStart_;   // size cells + 1: sorted range of cell c is [cellStart_[c], cellStart_[c+1])
    std::vector<std::uint32_t> sortedCell_;  // cell of each sorted particle
    std::vector<std::uint32_t> order_;       // sorted position -> old index
    std::vector<std::uint32_t> unsortedCell_;
    std::vector<float> sx_, sy_, sz_;
};

/// The candidate ranges of many query points, computed once per step by the neighbour stage and
/// read by every later pass (density, pressure, viscosity): nine (begin, end) slots per point.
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

private:
    std::vector<std::uint32_t> begin_, end_;
    std::vector<std::uint8_t> count_;
};

/// Upper bound on the grid's cell count, checked when a scene loads (so memory stays bounded).
inline constexpr std::size_t kMaxGridCells = 64u * 1024u * 1024u;
/// Cells the grid would need for a box and a cell size.
[[nodiscard]] std::size_t gridCellCount(glm::vec3 domainMin, glm::vec3 domainMax, float cellSize);

}  // namespace sph
