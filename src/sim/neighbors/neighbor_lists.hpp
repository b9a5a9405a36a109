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
// they come free; each chunk's lists live in the chunk's own buffer (no copy into one array: that copy
// cost as much as a tenth of the build), so the lists are the same for any thread count and any
// schedule, and a pass that sums over a list in its order is bit-identical for any thread count.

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

    /// Point i's neighbours are data(i)[begin(i) .. end(i)), ascending.
    [[nodiscard]] const std::uint32_t* data(std::size_t i) const { return chunk_[i / kChunk].data(); }
    [[nodiscard]] std::uint32_t begin(std::size_t i) const { return i % kChunk ? end_[i - 1] : 0u; }
    [[nodiscard]] std::uint32_t end(std::size_t i) const { return end_[i]; }
    [[nodiscard]] std::span<const std::uint32_t> of(std::size_t i) const { return {data(i) + begin(i), data(i) + end(i)}; }
    [[nodiscard]] std::uint32_t count(std::size_t i) const { return end(i) - begin(i); }
    [[nodiscard]] std::size_t size() const { return end_.size(); }
    [[nodiscard]] std::size_t pairCount() const { return pairs_; }
    /// Bytes the lists hold (list ends + indices, not the spare capacity).
    [[nodiscard]] std::size_t bytes() const { return (end_.size() + pairs_) * sizeof(std::uint32_t); }
    /// Frees the memory (a stage that no longer runs costs nothing).
    void clear();
    /// Points per chunk: a list lives in its chunk's buffer, at chunk-local positions.
    static constexpr std::size_t kChunk = 256;

private:
    std::vector<std::uint32_t> end_;                 // chunk-local end of each point's list
    std::vector<std::vector<std::uint32_t>> chunk_;  // one buffer per chunk, reused from step to step
    std::size_t pairs_ = 0;
    std::vector<std::uint32_t> cursor_;              // the transpose's
};

}  // namespace sph
