#include "surface/marching_cubes.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "sim/parallel/parallel_for.hpp"

namespace sph::surface {

namespace {

// Bourke's numbering: corners of the unit cell and the corner pairs of the 12 edges.
constexpr std::array<glm::ivec3, 8> kCorner{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
constexpr std::array<std::array<int, 2>, 12> kEdge{{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
// The six faces: four corners in cyclic order and the outward normal.
struct Face {
    std::array<int, 4> c;
    glm::vec3 n;
};
const std::array<Face, 6> kFaces{{{{0, 1, 2, 3}, {0, 0, -1}}, {{4, 5, 6, 7}, {0, 0, 1}}, {{0, 1, 5, 4}, {0, -1, 0}},
                                  {{3, 2, 6, 7}, {0, 1, 0}}, {{0, 3, 7, 4}, {-1, 0, 0}}, {{1, 2, 6, 5}, {1, 0, 0}}}};

int edgeBetween(int a, int b) {
    for (int e = 0; e < 12; ++e)
        if ((kEdge[e][0] == a && kEdge[e][1] == b) || (kEdge[e][0] == b && kEdge[e][1] == a)) return e;
    throw std::logic_error("marching cubes: corners are not adjacent");
}

glm::vec3 edgeMid(int e) { return 0.5f * glm::vec3(kCorner[kEdge[e][0]] + kCorner[kEdge[e][1]]); }

struct Tables {
    std::array<std::uint16_t, 256> edges{};
    std::array<std::array<std::int8_t, 25>, 256> triangles{};
    // Per cube edge: offset of its lower corner and its axis, to find the grid edge that owns it.
    std::array<glm::ivec3, 12> lower{};
    std::array<int, 12> axis{};

    Tables() {
        for (int e = 0; e < 12; ++e) {
            const glm::ivec3 a = kCorner[kEdge[e][0]], b = kCorner[kEdge[e][1]];
            lower[e] = glm::min(a, b);
            axis[e] = a.x != b.x ? 0 : (a.y != b.y ? 1 : 2);
        }
        for (int e = 0; e < 12; ++e)
            for (int f = 0; f < 6; ++f)
                for (int i = 0; i < 4; ++i) {
                    const int a = kFaces[f].c[i], b = kFaces[f].c[(i + 1) % 4];
                    if ((kEdge[e][0] == a && kEdge[e][1] == b) || (kEdge[e][0] == b && kEdge[e][1] == a)) {
                        faceMask[e] = static_cast<std::uint8_t>(faceMask[e] | (1u << f));
                    }
                }
        for (int c = 0; c < 256; ++c) build(c);
    }

    // Faces (bit mask) each cube edge lies on.
    std::array<std::uint8_t, 12> faceMask{};

    /// A diagonal of a loop may not join two vertices on one cube face: the face's segments are the
    /// only mesh edges allowed there, or the neighbouring cell could use the same vertex pair again
    /// (an edge of four triangles). Triangulates loop[a..b] (a polygon closed by b -> a) with such
    /// diagonals only; false if there is none.
    bool triangulate(const int* loop, int a, int b, std::vector<std::array<int, 3>>& tris) const {
        if (b - a < 2) return true;
        const auto good = [&](int u, int v) { return v - u == 1 || (faceMask[loop[u]] & faceMask[loop[v]]) == 0; };
        for (int k = a + 1; k < b; ++k) {
            if ((k != a + 1 && !good(a, k)) || (k != b - 1 && !good(k, b))) continue;
            const std::size_t mark = tris.size();
            tris.push_back({loop[a], loop[k], loop[b]});
            if (triangulate(loop, a, k, tris) && triangulate(loop, k, b, tris)) return true;
            tris.resize(mark);
        }
        return false;
    }

    void build(int c) {
        const auto inside = [c](int corner) { return ((c >> corner) & 1) != 0; };
        std::array<int, 12> next;
        next.fill(-1);
        std::uint16_t mask = 0;
        for (int e = 0; e < 12; ++e)
            if (inside(kEdge[e][0]) != inside(kEdge[e][1])) mask = static_cast<std::uint16_t>(mask | (1u << e));
        edges[c] = mask;
        // Directed segments on each face: inside on the side given by (d x w) . n < 0.
        const auto addSegment = [&](int e, int f, glm::vec3 insideRef, glm::vec3 n) {
            const glm::vec3 mid = 0.5f * (edgeMid(e) + edgeMid(f));
            if (glm::dot(glm::cross(edgeMid(f) - edgeMid(e), insideRef - mid), n) > 0.0f) std::swap(e, f);
            if (next[e] != -1) throw std::logic_error("marching cubes: an edge with two outgoing segments");
            next[e] = f;
        };
        for (const Face& face : kFaces) {
            std::array<int, 4> crossing{};
            int nc = 0;
            glm::vec3 insideSum(0.0f);
            int ni = 0;
            for (int i = 0; i < 4; ++i) {
                const int a = face.c[i], b = face.c[(i + 1) % 4];
                if (inside(a) != inside(b)) crossing[nc++] = edgeBetween(a, b);
                if (inside(a)) {
                    insideSum += glm::vec3(kCorner[a]);
                    ++ni;
                }
            }
            if (nc == 2) {
                addSegment(crossing[0], crossing[1], insideSum / static_cast<float>(ni), face.n);
            } else if (nc == 4) {
                // Ambiguous face: cut each inside corner off on its own (the same choice from both cells).
                for (int i = 0; i < 4; ++i) {
                    const int a = face.c[i];
                    if (!inside(a)) continue;
                    const int before = face.c[(i + 3) % 4], after = face.c[(i + 1) % 4];
                    addSegment(edgeBetween(before, a), edgeBetween(a, after), glm::vec3(kCorner[a]), face.n);
                }
            }
        }
        // Chain the segments into loops and fan each loop into triangles.
        auto& out = triangles[c];
        out.fill(-1);
        int written = 0;
        std::uint16_t done = 0;
        for (int start = 0; start < 12; ++start) {
            if (!((mask >> start) & 1) || ((done >> start) & 1)) continue;
            std::array<int, 12> loop{};
            int n = 0;
            for (int e = start; !((done >> e) & 1); e = next[e]) {
                if (e < 0) throw std::logic_error("marching cubes: an open loop");
                done = static_cast<std::uint16_t>(done | (1u << e));
                loop[n++] = e;
            }
            std::vector<std::array<int, 3>> tris;
            if (!triangulate(loop.data(), 0, n - 1, tris)) throw std::logic_error("marching cubes: no manifold triangulation");
            for (const auto& tri : tris) {
                if (written + 3 > 24) throw std::logic_error("marching cubes: too many triangles in a case");
                for (int v : tri) out[written++] = static_cast<std::int8_t>(v);
            }
        }
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

constexpr float kMinT = 1e-4f;

int cubeCase(const ScalarGrid& g, int i, int j, int k, float iso) {
    int c = 0;
    for (int v = 0; v < 8; ++v) {
        const glm::ivec3 o = kCorner[v];
        if (g.at(i + o.x, j + o.y, k + o.z) > iso) c |= 1 << v;
    }
    return c;
}

glm::vec3 gradient(const ScalarGrid& g, int i, int j, int k) {
    const auto d = [&](int a) {
        glm::ivec3 lo(i, j, k), hi(i, j, k);
        lo[a] = std::max(lo[a] - 1, 0);
        hi[a] = std::min(hi[a] + 1, g.dims[a] - 1);
        return (g.at(hi.x, hi.y, hi.z) - g.at(lo.x, lo.y, lo.z)) / (static_cast<float>(hi[a] - lo[a]) * g.step);
    };
    return {d(0), d(1), d(2)};
}

}  // namespace

std::uint16_t edgeTable(int c) { return tables().edges[static_cast<std::size_t>(c & 255)]; }
const std::array<std::int8_t, 25>& triangleTable(int c) { return tables().triangles[static_cast<std::size_t>(c & 255)]; }

void marchingCubes(const ScalarGrid& g, float iso, Mesh& out) {
    const Tables& tab = tables();
    out.clear();
    const int nx = g.dims.x, ny = g.dims.y, nz = g.dims.z;
    const std::size_t points = g.values.size();
    if (points == 0) return;
    constexpr int B = ScalarGrid::kBrick;
    // Rows (j, k) of samples that no active cell touches are skipped whole.
    const auto rowNearActive = [&](int j, int k) {
        for (int bk = std::max(0, (k - 1) / B); bk <= std::min(g.bricks.z - 1, k / B); ++bk)
            for (int bj = std::max(0, (j - 1) / B); bj <= std::min(g.bricks.y - 1, j / B); ++bj)
                for (int bi = 0; bi < g.bricks.x; ++bi)
                    if (g.active[g.brickIndex(bi, bj, bk)]) return true;
        return false;
    };

    // 1. Which grid edges carry a vertex: crossing, and used by an active cell. Bits per lower sample.
    std::vector<std::uint8_t> bits(points, 0);
    std::vector<std::uint32_t> planeCount(static_cast<std::size_t>(nz), 0);
    par::forEach(static_cast<std::size_t>(std::max(nz, 0)), par::Split::Chunks, 1, [&](std::size_t kIndex) {
        const int k = static_cast<int>(kIndex);
        std::uint32_t count = 0;
        for (int j = 0; j < ny; ++j) {
            if (!rowNearActive(j, k)) continue;
            for (int i = 0; i < nx; ++i) {
                const float v = g.at(i, j, k);
                std::uint8_t b = 0;
                // x edge: cells (i, j-1..j, k-1..k); y edge: (i-1..i, j, k-1..k); z edge: (i-1..i, j-1..j, k)
                if (i + 1 < nx && (v > iso) != (g.at(i + 1, j, k) > iso) &&
                    (g.cellActive(i, j, k) || g.cellActive(i, j - 1, k) || g.cellActive(i, j, k - 1) || g.cellActive(i, j - 1, k - 1)))
                    b |= 1;
                if (j + 1 < ny && (v > iso) != (g.at(i, j + 1, k) > iso) &&
                    (g.cellActive(i, j, k) || g.cellActive(i - 1, j, k) || g.cellActive(i, j, k - 1) || g.cellActive(i - 1, j, k - 1)))
                    b |= 2;
                if (k + 1 < nz && (v > iso) != (g.at(i, j, k + 1) > iso) &&
                    (g.cellActive(i, j, k) || g.cellActive(i - 1, j, k) || g.cellActive(i, j - 1, k) || g.cellActive(i - 1, j - 1, k)))
                    b |= 4;
                bits[g.index(i, j, k)] = b;
                count += static_cast<std::uint32_t>(std::popcount(b));
            }
        }
        planeCount[static_cast<std::size_t>(k)] = count;
    });
    // 2. Vertex numbers in grid order (so the mesh does not depend on the thread count).
    std::vector<std::uint32_t> planeStart(static_cast<std::size_t>(nz) + 1, 0);
    for (int k = 0; k < nz; ++k) planeStart[k + 1] = planeStart[k] + planeCount[k];
    const std::uint32_t nv = planeStart[nz];
    out.positions.resize(nv);
    out.normals.resize(nv);
    std::vector<std::uint32_t> base(points, 0);
    par::forEach(static_cast<std::size_t>(std::max(nz, 0)), par::Split::Chunks, 1, [&](std::size_t kIndex) {
        const int k = static_cast<int>(kIndex);
        std::uint32_t v = planeStart[k];
        if (planeCount[k] == 0) return;
        for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) {
                const std::size_t p = g.index(i, j, k);
                if (!bits[p]) continue;
                base[p] = v;
                const float f0 = g.values[p];
                const glm::vec3 g0 = gradient(g, i, j, k);
                for (int a = 0; a < 3; ++a) {
                    if (!((bits[p] >> a) & 1)) continue;
                    glm::ivec3 q(i, j, k);
                    q[a] += 1;
                    const float f1 = g.at(q.x, q.y, q.z);
                    // Linear, as in the lecture. Kept a hair off the samples: a sample exactly at the iso-level
                    // would otherwise put the vertices of several edges on one point (zero-area triangles).
                    const float t = std::clamp((iso - f0) / (f1 - f0), kMinT, 1.0f - kMinT);
                    out.positions[v] = g.point(i, j, k) + t * (g.point(q.x, q.y, q.z) - g.point(i, j, k));
                    const glm::vec3 grad = g0 + t * (gradient(g, q.x, q.y, q.z) - g0);
                    const float len = glm::length(grad);
                    glm::vec3 n = len > 0.0f ? -grad / len : glm::vec3(0.0f);
                    if (len == 0.0f) n[a] = f1 > f0 ? -1.0f : 1.0f;
                    out.normals[v] = n;
                    ++v;
                }
            }
        }
    });
    // 3. Triangles, cell by cell in grid order: count, then write.
    const int cz = nz - 1;
    std::vector<std::uint32_t> triCount(static_cast<std::size_t>(cz), 0);
    const auto triangles = [&](int c) {
        int n = 0;
        while (n < 24 && tab.triangles[c][n] >= 0) n += 3;
        return n / 3;
    };
    par::forEach(static_cast<std::size_t>(std::max(cz, 0)), par::Split::Chunks, 1, [&](std::size_t kIndex) {
        const int k = static_cast<int>(kIndex);
        std::uint32_t n = 0;
        for (int j = 0; j + 1 < ny; ++j)
            for (int i = 0; i + 1 < nx; ++i)
                if (g.cellActive(i, j, k)) n += static_cast<std::uint32_t>(triangles(cubeCase(g, i, j, k, iso)));
        triCount[k] = n;
    });
    std::vector<std::uint32_t> triStart(static_cast<std::size_t>(cz) + 1, 0);
    for (int k = 0; k < cz; ++k) triStart[k + 1] = triStart[k] + triCount[k];
    out.indices.resize(3 * static_cast<std::size_t>(triStart[cz]));
    par::forEach(static_cast<std::size_t>(std::max(cz, 0)), par::Split::Chunks, 1, [&](std::size_t kIndex) {
        const int k = static_cast<int>(kIndex);
        std::size_t w = 3 * static_cast<std::size_t>(triStart[k]);
        if (triCount[k] == 0) return;
        for (int j = 0; j + 1 < ny; ++j) {
            for (int i = 0; i + 1 < nx; ++i) {
                if (!g.cellActive(i, j, k)) continue;
                const auto& tri = tab.triangles[cubeCase(g, i, j, k, iso)];
                for (int n = 0; n < 24 && tri[n] >= 0; ++n) {
                    const int e = tri[n];
                    const glm::ivec3 q = glm::ivec3(i, j, k) + tab.lower[e];
                    const std::size_t p = g.index(q.x, q.y, q.z);
                    const int a = tab.axis[e];
                    out.indices[w++] = base[p] + static_cast<std::uint32_t>(std::popcount(static_cast<unsigned>(bits[p] & ((1u << a) - 1u))));
                }
            }
        }
    });
}

}  // namespace sph::surface
