#pragma once
// Neighbour lists: each query point's neighbours written once per step as a compact list (CSR:
// offsets + 32-bit indices), so every later pass reads exactly its pairs instead of walking the cell
// grid again.
//
// Design. The cell grid (spatial_hash.hpp) hands each point at most nine contiguous candidate ranges,
// about three candidates per true neighbour. Testing those candidates once, here, and keeping the
// hits means the density, pressure and viscosity passes (and every iteration of an iterative pressure
// solver) touch only the ~1/3 that matter, with no distance test wasted. A list is in ascending index
// order (the grid's rows come in increasing order), which keeps the passes' reads close to sequential.
// The points are cut into chunks of kChunk (a fixed size, not one per thread), taken by the threads as
// they come free; each chunk fills its own buffer and the buffers are then laid end to end in chunk
// order, so offsets and indices are the same bytes for any thread count and any schedule, and a pass
// that sums over a list in its order is bit-identical for any thread count.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/neighbors/spatial_hash.hpp"

namespace sph {

class NeighborLists {
public:
    /// Lists, for each query point i < n at (x[i], y[i], z[i]), the sorted particles j of `grid` with
    /// |x_i - x_j|^2 < radius^2 (radius <= the grid's cell size). With `skipSelf` the query points are
    /// the grid's own sorted particles and j = i is left out.
    /// `voidLo`, `voidHi` (optional) bound a box that holds none of the grid's particles: a point more
    /// than `radius` inside it has an empty list without a query (fluid far from the wall samples).
    void build(const SpatialHash& grid, const float* x, const float* y, const float* z, std::size_t n, float radius,
               bool skipSelf, const glm::vec3* voidLo = nullptr, const glm::vec3* voidHi = nullptr);
    /// The transpose of `lists` (whose indices run below `targets`): for each target t, the points i
    /// whose list holds t, ascending. The same pairs a query from the targets' side finds (|d|^2 does
    /// not depend on d's sign), without the grid: a counting sort of the pairs.
    void buildTranspose(const NeighborLists& lists, std::size_t targets);
    /// Neighbours of point i, ascending.
    [[nodiscard]] std::span<const std::uint32_t> of(std::size_t i) const {
        return {index_.data() + offset_[i], index_.data() + offset_[i + 1]};
    }
    [[nodiscard]] std::uint32_t count(std::size_t i) const { return offset_[i + 1] - offset_[i]; }
    [[nodiscard]] const std::uint32_t* offsets() const { return offset_.data(); }
    [[nodiscard]] const std::uint32_t* indices() const { return index_.data(); }
    [[nodiscard]] std::size_t size() const { return offset_.empty() ? 0 : offset_.size() - 1; }
    [[nodiscard]] std::size_t pairCount() const { return offset_.empty() ? 0 : offset_.back(); }
    /// Bytes the lists hold (offsets + indices, not the spare capacity).
    [[nodiscard]] std::size_t bytes() const { return (offset_.size() + pairCount()) * sizeof(std::uint32_t); }
    /// Frees the memory (a stage that no longer runs costs nothing).
    void clear();

    /// Points per chunk of the build.
    static constexpr std::size_t kChunk = 256;

private:
    std::vector<std::uint32_t> offset_, index_;
    std::vector<std::vector<std::uint32_t>> chunk_;  // one buffer per chunk, reused from step to step
    std::vector<std::size_t> chunkEnd_;
    std::vector<std::uint32_t> chunkEnd32_;  // the transpose's cursors
};

}  // namespace sph
