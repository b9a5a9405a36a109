#include "sim/neighbors/neighbor_lists.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/parallel/parallel_for.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sph {

namespace {

/// A group of queries sharing candidate ranges: at most kGroupMax points spread at most kGroupSpan
/// cells along x (wider groups widen the union of chords: more candidates for each).
constexpr std::size_t kGroupMax = 16;
constexpr float kGroupSpan = 0.25f;

/// Appends to `out` the j in [jb, je) with |p - x_j|^2 < s2 (and j != self); returns the new end.
/// `out` must have room for je - jb + kSlack entries. r^2 is distance2()'s, lane by lane.
#if defined(__AVX512F__)
// A compacting append is a loop the compiler cannot vectorise (measured: the scalar version below
// took 60 % of a Block64k step). AVX-512 compresses the hits of 16 candidates into one store (16 lanes beat 8: candidate rows are
// 20-30 long; splash 9.0 -> 8.2 s, median of 5).
constexpr std::size_t kSlack = 16;
inline std::uint32_t* appendRange(std::uint32_t* out, const float* __restrict x, const float* __restrict y,
                                  const float* __restrict z, std::uint32_t jb, std::uint32_t je, float px, float py,
                                  float pz, float s2, std::uint32_t self) {
    const __m512 vx = _mm512_set1_ps(px), vy = _mm512_set1_ps(py), vz = _mm512_set1_ps(pz), vs2 = _mm512_set1_ps(s2);
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m512i vself = _mm512_set1_epi32(static_cast<int>(self));
    for (std::uint32_t j = jb; j < je; j += 16) {
        const std::uint32_t left = je - j;
        const __mmask16 valid = left >= 16 ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << left) - 1u);
        const __m512 dx = _mm512_sub_ps(vx, _mm512_maskz_loadu_ps(valid, x + j));
        const __m512 dy = _mm512_sub_ps(vy, _mm512_maskz_loadu_ps(valid, y + j));
        const __m512 dz = _mm512_sub_ps(vz, _mm512_maskz_loadu_ps(valid, z + j));
        const __m512 r2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
        const __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(j)), lane);
        const __mmask16 hit = _mm512_mask_cmp_ps_mask(valid, r2, vs2, _CMP_LT_OQ) & ~_mm512_cmpeq_epi32_mask(idx, vself);
        _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(hit, idx));
        out += __builtin_popcount(hit);
    }
    return out;
}
#else
// Branch-free: every candidate is written, the cursor advances only on a hit.
constexpr std::size_t kSlack = 1;
inline std::uint32_t* appendRange(std::uint32_t* out, const float* __restrict x, const float* __restrict y,
                                  const float* __restrict z, std::uint32_t jb, std::uint32_t je, float px, float py,
                                  float pz, float s2, std::uint32_t self) {
    for (std::uint32_t j = jb; j < je; ++j) {
        const float dx = px - x[j], dy = py - y[j], dz = pz - z[j];
        const float r2 = distance2(dx, dy, dz);
        *out = j;
        out += (r2 < s2) & (j != self);
    }
    return out;
}
#endif

}  // namespace

void NeighborLists::clear() {
    end_ = {};
    chunk_ = {};
    pairs_ = 0;
    cursor_ = {};
}

void NeighborLists::build(const SpatialHash& grid, const float* x, const float* y, const float* z, std::size_t n,
                          float radius, bool skipSelf, const glm::vec3* voidLo, const glm::vec3* voidHi) {
    end_.resize(n);
    const float s2 = radius * radius;
    const float* gx = grid.sortedX().data();
    const float* gy = grid.sortedY().data();
    const float* gz = grid.sortedZ().data();
    // Points deeper than the radius inside the empty box (NaN fails the test and is queried).
    const bool skipDeep = voidLo && voidHi;
    const glm::vec3 deepLo = skipDeep ? *voidLo + radius : glm::vec3(0.0f), deepHi = skipDeep ? *voidHi - radius : glm::vec3(0.0f);
    // Fixed-size chunks, whatever the thread count, taken dynamically: the work per point varies a
    // lot (wall samples far from the fluid have none).
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    if (chunk_.size() < chunks) chunk_.resize(chunks);
    const float groupSpan = kGroupSpan * grid.cellSize();
    std::uint32_t* ends = end_.data();
    std::vector<std::uint32_t>* bufs = chunk_.data();
    pairs_ = par::reduce(
        chunks, par::Split::Chunks, 1, std::size_t{0},
        [=, &grid](std::size_t c, std::size_t& pairs) {
            std::vector<std::uint32_t>& buf = bufs[c];
            std::size_t used = 0;
            const std::size_t ib = c * kChunk, ie = std::min(n, ib + kChunk);
            // Consecutive points in one cell row of the grid, within kGroupSpan of each other along x,
            // share one set of candidate ranges (the union of their chords): the range setup, most of a
            // query's cost for a few dozen neighbours, is done once per group.
            for (std::size_t i = ib; i < ie;) {
                const glm::vec3 p(x[i], y[i], z[i]);
                if (skipDeep && p.x > deepLo.x && p.y > deepLo.y && p.z > deepLo.z && p.x < deepHi.x && p.y < deepHi.y && p.z < deepHi.z) {
                    ends[i] = static_cast<std::uint32_t>(used);
                    ++i;
                    continue;
                }
                const glm::ivec2 row = grid.rowOf(p);
                std::size_t g = i + 1;
                while (g < ie && g - i < kGroupMax && x[g] - p.x <= groupSpan && grid.rowOf({x[g], y[g], z[g]}) == row &&
                       !(skipDeep && x[g] > deepLo.x && y[g] > deepLo.y && z[g] > deepLo.z && x[g] < deepHi.x && y[g] < deepHi.y &&
                         z[g] < deepHi.z))
                    ++g;
                std::uint32_t rb[9], re[9];
                const int nr = grid.groupRanges(x, y, z, i, g, radius, rb, re);
                std::size_t candidates = 0;
                for (int r = 0; r < nr; ++r) candidates += re[r] - rb[r];
                for (; i < g; ++i) {
                    if (buf.size() < used + candidates + kSlack) buf.resize(std::max(2 * buf.size(), used + candidates + kSlack + 256));
                    std::uint32_t* out = buf.data() + used;
                    const std::uint32_t self = skipSelf ? static_cast<std::uint32_t>(i) : ~0u;
                    for (int r = 0; r < nr; ++r) out = appendRange(out, gx, gy, gz, rb[r], re[r], x[i], y[i], z[i], s2, self);
                    used = static_cast<std::size_t>(out - buf.data());
                    if (used > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("neighbour lists: a chunk over 2^32 pairs");
                    ends[i] = static_cast<std::uint32_t>(used);
                }
            }
            pairs += used;
        },
        std::plus<>());
}

void NeighborLists::buildTranspose(const NeighborLists& lists, std::size_t targets) {
    end_.assign(targets, 0);
    const std::size_t chunks = (targets + kChunk - 1) / kChunk;
    if (chunk_.size() < chunks) chunk_.resize(chunks);
    // Serial, so deterministic; it is linear in the pairs, which are few here (wall contacts).
    std::vector<std::uint32_t>& cursor = cursor_;
    cursor.assign(targets, 0);
    for (std::size_t i = 0; i < lists.size(); ++i)
        for (std::uint32_t t : lists.of(i)) ++cursor[t];
    for (std::size_t c = 0; c < chunks; ++c) {  // chunk-local starts, and each chunk's size
        std::uint32_t run = 0;
        for (std::size_t t = c * kChunk; t < std::min(targets, (c + 1) * kChunk); ++t) {
            const std::uint32_t k = cursor[t];
            cursor[t] = run;
            run += k;
            end_[t] = run;
        }
        chunk_[c].resize(std::max<std::size_t>(chunk_[c].size(), run));
    }
    for (std::size_t i = 0; i < lists.size(); ++i)
        for (std::uint32_t t : lists.of(i)) chunk_[t / kChunk][cursor[t]++] = static_cast<std::uint32_t>(i);
    pairs_ = lists.pairCount();
}

}  // namespace sph
