#pragma once
// The neighbours of every query point, found once per step after the sort, in one of two forms that
// the passes read through the same visit():
//   Lists   exact neighbour lists (NeighborLists: CSR, 32-bit indices), the default;
//   Ranges  the grid's (at most nine) contiguous candidate ranges per point, whose members each pass
//           must still test against the support.
// Lists cost a write of every pair once a step and then save each pass about two of every three
// distance tests; ranges read their candidates contiguously and store nine pairs of numbers per point.
// Which wins depends on how many neighbours a particle has: with a few dozen the candidate rows are a
// handful of particles long and lists win by far; with hundreds (the lecture's cubic spline at 3
// spacings, ~800) the lists outgrow the caches (200 MB at 64,000 particles, 4x that once the soft
// fluid has compressed) and the contiguous rows win. chooseNeighborForm() applies the measured rule.

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "sim/neighbors/neighbor_lists.hpp"
#include "sim/neighbors/spatial_hash.hpp"

namespace sph {

enum class NeighborForm { Lists, Ranges };

/// Calls f(i, j, k, r) for every point (i, j, k) spacing of the infinite cubic lattice with
/// 0 < r < support (r in metres, double): a particle's neighbours at rest, itself left out.
template <class F>
void forEachLatticeNeighbor(float support, float spacing, F&& f) {
    const int n = static_cast<int>(std::ceil(support / spacing)) + 1;
    for (int z = -n; z <= n; ++z)
        for (int y = -n; y <= n; ++y)
            for (int x = -n; x <= n; ++x) {
                const double r = spacing * std::sqrt(static_cast<double>(x * x + y * y + z * z));
                if (r > 0.0 && r < support) f(x, y, z, r);
            }
}

/// Lattice neighbours (self excluded) of a particle at rest: lattice points within `support` of one.
[[nodiscard]] int latticeNeighborCount(float support, float spacing);
/// Lists below kListNeighborLimit lattice neighbours, ranges from there. Measured (sphbench
/// Step/Form/*, the lecture block at 2 threads, both forms forced, median of 3): lists win by 1.8x at
/// 27 neighbours, 1.7x at 74, 1.4x at 133 and 1.1x at 225 (257 in the lattice); ranges win by 6 % at
/// 435 (515 in the lattice) and 18 % at 795 (docs/performance.md).
inline constexpr int kListNeighborLimit = 350;
/// The same for the iterative pressure solvers (DFSPH, PBF), which read the neighbours 8 to 20 times a
/// step, not twice: the list is written once and read that often. Measured on the lecture with DFSPH
/// (955 lattice, 795 actual neighbours, 2 threads): lists 505 ms a step, ranges 850 to 1,100 ms; the
/// lists take 3.8 kB per particle there (243 MB at 64,000 particles).
inline constexpr int kListNeighborLimitIterative = 1000;
/// Lists below the limit for the method's number of passes, ranges from there.
[[nodiscard]] NeighborForm chooseNeighborForm(float support, float spacing, bool iterative = false);

class Neighborhood {
public:
    /// Finds the neighbours within `radius` of the n points (x, y, z) among the sorted particles of
    /// `grid`. With `self` the points are the grid's own particles: lists leave j = i out, ranges
    /// cannot (a pass sees i among its own candidates, at r = 0).
    /// `voidLo`, `voidHi`: see NeighborLists::build.
    void build(NeighborForm form, const SpatialHash& grid, const float* x, const float* y, const float* z, std::size_t n,
               float radius, bool self, const glm::vec3* voidLo = nullptr, const glm::vec3* voidHi = nullptr) {
        form_ = form;
        if (form == NeighborForm::Lists) {
            ranges_.clear();
            lists_.build(grid, x, y, z, n, radius, self, voidLo, voidHi);
        } else {
            lists_.clear();
            ranges_.buildCross(grid, x, y, z, n, radius);
        }
    }
    /// The transpose of `other` (lists form only; see NeighborLists::buildTranspose).
    void buildTranspose(const Neighborhood& other, std::size_t targets) {
        form_ = NeighborForm::Lists;
        ranges_.clear();
        lists_.buildTranspose(other.lists_, targets);
    }
    [[nodiscard]] NeighborForm form() const { return form_; }
    /// True if point i's own index is among its candidates (self ranges), false if left out (lists).
    [[nodiscard]] bool holdsSelf() const { return form_ == NeighborForm::Ranges; }

    /// Calls f(exact, idx, b, e) for each span of point i's neighbours: with exact = std::true_type the
    /// neighbours are idx[b .. e), all within the radius; with std::false_type they are the candidates
    /// b .. e - 1 (idx is null), to be tested. A pass writes its inner loop once, as a template on
    /// `exact`, and gets both forms.
    template <class F>
    void visit(std::size_t i, F&& f) const {
        if (form_ == NeighborForm::Lists) {
            f(std::true_type{}, lists_.data(i), lists_.begin(i), lists_.end(i));
        } else {
            const int c = ranges_.count(i);
            for (int r = 0; r < c; ++r) f(std::false_type{}, static_cast<const std::uint32_t*>(nullptr), ranges_.begin(i)[r], ranges_.end(i)[r]);
        }
    }
    [[nodiscard]] const NeighborLists& lists() const { return lists_; }
    /// Bytes held for the current step.
    [[nodiscard]] std::size_t bytes() const { return form_ == NeighborForm::Lists ? lists_.bytes() : ranges_.bytes(); }
    void clear() {
        lists_.clear();
        ranges_.clear();
    }

private:
    NeighborForm form_ = NeighborForm::Lists;
    NeighborLists lists_;
    NeighborRanges ranges_;
};

/// The j of one span: idx[k] for an exact list, k itself for a candidate range (as std::size_t, so the
/// compiler sees contiguous loads there rather than gathers).
template <class Exact>
inline auto spanIndex(const std::uint32_t* idx, std::size_t k) {
    if constexpr (Exact::value) return idx[k];
    else return k;
}

}  // namespace sph
