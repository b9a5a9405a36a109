// Shapes of the solids: OBJ meshes, their signed distance fields (generalized winding numbers), the
// box, sphere and mesh shapes' distances, normals, volumes and inertia, and their wall-particle samples.
#include "sim/play/solids.hpp"
#include "sim/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace sph {

namespace {

constexpr double kMaxFieldNodes = 4e6;
constexpr double kMaxFieldWork = 4e9;  // about 20 s on one core

/// Closest point on triangle abc to p (Ericson, "Real-Time Collision Detection", 5.1.5).
glm::vec3 closestOnTriangle(glm::vec3 p, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0f && d2 <= 0.0f) return a;
    const glm::vec3 bp = p - b;
    const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0f && d4 <= d3) return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + ab * (d1 / (d1 - d3));
    const glm::vec3 cp = p - c;
    const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0f && d5 <= d6) return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + ac * (d2 / (d2 - d6));
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const float denom = 1.0f / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Solid angle of triangle abc seen from p (Van Oosterom & Strackee 1983), signed by orientation.
double solidAngle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    return 2.0 * std::atan2(num, den);
}

struct MassProperties {
    double volume = 0.0;
    glm::dvec3 centroid{0.0};
    glm::dmat3 second{0.0};  // int x x^T dV about the origin
};

/// Volume, centroid and second moment of a closed mesh from signed tetrahedra (divergence theorem).
MassProperties massProperties(const TriangleMesh& m) {
    MassProperties r;
    const glm::dmat3 canonical(2.0 / 120, 1.0 / 120, 1.0 / 120, 1.0 / 120, 2.0 / 120, 1.0 / 120, 1.0 / 120, 1.0 / 120, 2.0 / 120);
    glm::dvec3 moment(0.0);
    for (const auto& t : m.triangles) {
        const glm::dvec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
        const glm::dmat3 A(a, b, c);  // columns
        const double det = glm::determinant(A);
        r.volume += det / 6.0;
        moment += det / 24.0 * (a + b + c);
        r.second += det * (A * canonical * glm::transpose(A));
    }
    if (r.volume != 0.0) r.centroid = moment / r.volume;
    return r;
}

glm::vec3 boxNormal(glm::vec3 p, glm::vec3 h) {
    const glm::vec3 q = glm::abs(p) - h;
    const glm::vec3 s(p.x < 0.0f ? -1.0f : 1.0f, p.y < 0.0f ? -1.0f : 1.0f, p.z < 0.0f ? -1.0f : 1.0f);
    if (q.x > 0.0f || q.y > 0.0f || q.z > 0.0f) {
        const glm::vec3 o = glm::max(q, glm::vec3(0.0f)) * s;
        const float l = glm::length(o);
        if (l > 0.0f) return o / l;
    }
    int a = 0;
    if (q.y > q[a]) a = 1;
    if (q.z > q[a]) a = 2;
    glm::vec3 n(0.0f);
    n[a] = s[a];
    return n;
}

}  // namespace

TriangleMesh loadObj(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file.string() + ": cannot read the mesh file");
    TriangleMesh m;
    std::string line;
    int lineNo = 0;
    const auto fail = [&](const std::string& why) { throw std::runtime_error(file.string() + ":" + std::to_string(lineNo) + ": " + why); };
    while (std::getline(in, line)) {
        ++lineNo;
        std::istringstream ls(line);
        std::string tag;
        if (!(ls >> tag) || tag[0] == '#') continue;
        if (tag == "v") {
            double x, y, z;
            if (!(ls >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
                fail("a vertex needs three finite numbers (v x y z)");
            m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
        } else if (tag == "f") {
            std::vector<std::uint32_t> idx;
            std::string item;
            while (ls >> item) {
                long v = 0;
                try {
                    v = std::stol(item.substr(0, item.find('/')));
                } catch (const std::exception&) {
                    fail("a face index must be a number (got '" + item + "')");
                }
                const long n = static_cast<long>(m.vertices.size());
                const long k = v < 0 ? n + v : v - 1;
                if (k < 0 || k >= n) fail("face index " + std::to_string(v) + " names no vertex (" + std::to_string(n) + " so far)");
                idx.push_back(static_cast<std::uint32_t>(k));
            }
            if (idx.size() < 3) fail("a face needs at least three vertices");
            for (std::size_t k = 1; k + 1 < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k], idx[k + 1]});
        }
    }
    if (m.triangles.empty()) throw std::runtime_error(file.string() + ": the mesh has no faces (f lines)");
    return m;
}

MeshField::MeshField(const TriangleMesh& mesh, float step) : step_(step) {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& v : mesh.vertices) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    const float pad = 3.0f * step;
    lo_ = lo - pad;
    const glm::dvec3 nodes = glm::ceil(glm::dvec3(hi + pad - lo_) / static_cast<double>(step)) + 1.0;
    if (!(nodes.x * nodes.y * nodes.z <= kMaxFieldNodes)) {
        char b[200];
        std::snprintf(b, sizeof b, "the mesh's distance field would need %.3g nodes at a %g m step; allowed: at most %.0f (a smaller scale or a larger spacing)",
                      nodes.x * nodes.y * nodes.z, static_cast<double>(step), kMaxFieldNodes);
        throw std::runtime_error(b);
    }
    const double work = nodes.x * nodes.y * nodes.z * static_cast<double>(mesh.triangles.size());
    if (work > kMaxFieldWork) {
        char b[200];
        std::snprintf(b, sizeof b, "the mesh has %zu triangles: its distance field would take %.3g node-triangle tests; allowed: at most %.0f (a simpler mesh)",
                      mesh.triangles.size(), work, kMaxFieldWork);
        throw std::runtime_error(b);
    }
    n_ = glm::ivec3(nodes);
    d_.assign(static_cast<std::size_t>(n_.x) * n_.y * n_.z, 0.0f);
    const std::size_t count = d_.size();
    par::forEach(count, par::Split::Chunks, 64, [=, this, &mesh](std::size_t c) {
        const int i = static_cast<int>(c % n_.x), j = static_cast<int>((c / n_.x) % n_.y), k = static_cast<int>(c / (static_cast<std::size_t>(n_.x) * n_.y));
        const glm::vec3 p = lo_ + step_ * glm::vec3(i, j, k);
        float best = std::numeric_limits<float>::max();
        double winding = 0.0;
        for (const auto& t : mesh.triangles) {
            const glm::vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], cc = mesh.vertices[t[2]];
            const glm::vec3 q = closestOnTriangle(p, a, b, cc);
            best = std::min(best, glm::dot(q - p, q - p));
            winding += solidAngle(glm::dvec3(a - p), glm::dvec3(b - p), glm::dvec3(cc - p));
        }
        const bool inside = std::abs(winding) / (4.0 * std::numbers::pi) > 0.5;
        d_[c] = (inside ? -1.0f : 1.0f) * std::sqrt(best);
    });
}

float MeshField::at(int i, int j, int k) const {
    return d_[static_cast<std::size_t>(i) + static_cast<std::size_t>(n_.x) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_.y) * k)];
}

float MeshField::distance(glm::vec3 p) const {
    const glm::vec3 g = (p - lo_) / step_;
    const glm::vec3 maxg = glm::vec3(n_ - 1);
    const glm::vec3 c = glm::clamp(g, glm::vec3(0.0f), maxg - 1e-4f);
    const float outside = glm::length((g - c) * step_);  // beyond the grid: the distance to it, added
    const glm::ivec3 b = glm::ivec3(glm::floor(c));
    const glm::vec3 f = c - glm::vec3(b);
    float v = 0.0f;
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
                const float w = (dx ? f.x : 1.0f - f.x) * (dy ? f.y : 1.0f - f.y) * (dz ? f.z : 1.0f - f.z);
                v += w * at(b.x + dx, b.y + dy, b.z + dz);
            }
    return v + outside;
}

float Shape::distance(glm::vec3 p) const {
    switch (kind) {
        case ShapeKind::Box: {
            const glm::vec3 q = glm::abs(p) - halfExtents;
            return glm::length(glm::max(q, glm::vec3(0.0f))) + std::min(std::max({q.x, q.y, q.z}), 0.0f);
        }
        case ShapeKind::Sphere: return glm::length(p) - radius;
        case ShapeKind::Mesh: return field->distance(p);
    }
    return 1.0f;
}

glm::vec3 Shape::normal(glm::vec3 p) const {
    switch (kind) {
        case ShapeKind::Box: return boxNormal(p, halfExtents);
        case ShapeKind::Sphere: {
            const float l = glm::length(p);
            return l > 0.0f ? p / l : glm::vec3(0.0f, 0.0f, 1.0f);
        }
        case ShapeKind::Mesh: {
            const float e = 0.25f * (field->hi().x - field->lo().x) / 64.0f + 1e-5f;
            const glm::vec3 g(distance(p + glm::vec3(e, 0, 0)) - distance(p - glm::vec3(e, 0, 0)),
                              distance(p + glm::vec3(0, e, 0)) - distance(p - glm::vec3(0, e, 0)),
                              distance(p + glm::vec3(0, 0, e)) - distance(p - glm::vec3(0, 0, e)));
            const float l = glm::length(g);
            return l > 0.0f ? g / l : glm::vec3(0.0f, 0.0f, 1.0f);
        }
    }
    return {0.0f, 0.0f, 1.0f};
}

float Shape::boundingRadius() const {
    switch (kind) {
        case ShapeKind::Box: return glm::length(halfExtents);
        case ShapeKind::Sphere: return radius;
        case ShapeKind::Mesh: {
            float r = 0.0f;
            for (const glm::vec3& v : mesh->vertices) r = std::max(r, glm::length(v));
            return r;
        }
    }
    return 0.0f;
}

double Shape::volume() const {
    switch (kind) {
        case ShapeKind::Box: return 8.0 * halfExtents.x * halfExtents.y * halfExtents.z;
        case ShapeKind::Sphere: return 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3.0);
        case ShapeKind::Mesh: return meshVolume;
    }
    return 0.0;
}

glm::mat3 Shape::unitInertia() const {
    switch (kind) {
        case ShapeKind::Box: {
            const glm::vec3 h2 = halfExtents * halfExtents;
            return glm::mat3(glm::vec3((h2.y + h2.z) / 3.0f, 0, 0), glm::vec3(0, (h2.x + h2.z) / 3.0f, 0), glm::vec3(0, 0, (h2.x + h2.y) / 3.0f));
        }
        case ShapeKind::Sphere: return glm::mat3(0.4f * radius * radius);
        case ShapeKind::Mesh: return meshInertia;
    }
    return glm::mat3(1.0f);
}

std::vector<glm::vec3> Shape::hullPoints() const {
    std::vector<glm::vec3> p;
    if (kind == ShapeKind::Box) {
        for (int k = 0; k < 8; ++k)
            p.push_back(halfExtents * glm::vec3(k & 1 ? 1.0f : -1.0f, k & 2 ? 1.0f : -1.0f, k & 4 ? 1.0f : -1.0f));
    } else if (kind == ShapeKind::Mesh) {
        p = mesh->vertices;
    }
    return p;
}

TriangleMesh Shape::surface() const {
    TriangleMesh m;
    if (kind == ShapeKind::Box) {
        m.vertices = hullPoints();
        // corners indexed by bits (x, y, z); each face two triangles, wound outward
        const std::uint32_t f[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
        for (const auto& q : f) {
            m.triangles.push_back({q[0], q[1], q[2]});
            m.triangles.push_back({q[0], q[2], q[3]});
        }
    } else if (kind == ShapeKind::Sphere) {
        const int rings = 16, segs = 32;
        for (int r = 0; r <= rings; ++r) {
            const double th = std::numbers::pi * r / rings;
            for (int s = 0; s < segs; ++s) {
                const double ph = 2.0 * std::numbers::pi * s / segs;
                m.vertices.emplace_back(radius * glm::vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
            }
        }
        for (int r = 0; r < rings; ++r)
            for (int s = 0; s < segs; ++s) {
                const auto a = static_cast<std::uint32_t>(r * segs + s), b = static_cast<std::uint32_t>(r * segs + (s + 1) % segs);
                const auto c = a + static_cast<std::uint32_t>(segs), d = b + static_cast<std::uint32_t>(segs);
                if (r > 0) m.triangles.push_back({a, c, b});
                if (r + 1 < rings) m.triangles.push_back({b, c, d});
            }
    } else {
        m = *mesh;
    }
    return m;
}

std::string_view Shape::kindName() const {
    switch (kind) {
        case ShapeKind::Box: return "box";
        case ShapeKind::Sphere: return "sphere";
        case ShapeKind::Mesh: return "mesh";
    }
    return "?";
}

Shape meshShape(const std::filesystem::path& file, float scale, float step) {
    TriangleMesh m = loadObj(file);
    for (glm::vec3& v : m.vertices) v *= scale;
    MassProperties mp = massProperties(m);
    if (mp.volume < 0.0) {  // wound inward: turn it outward
        for (auto& t : m.triangles) std::swap(t[1], t[2]);
        mp = massProperties(m);
    }
    if (!(mp.volume > 1e-12)) throw std::runtime_error(file.string() + ": the mesh encloses no volume (it must be closed)");
    const glm::vec3 c(mp.centroid);
    for (glm::vec3& v : m.vertices) v -= c;
    // second moment about the centroid, then the inertia tensor per unit mass
    const glm::dmat3 C = mp.second - mp.volume * glm::outerProduct(mp.centroid, mp.centroid);
    const double tr = C[0][0] + C[1][1] + C[2][2];
    const glm::dmat3 I = (glm::dmat3(tr) - C) / mp.volume;
    Shape s;
    s.kind = ShapeKind::Mesh;
    s.meshVolume = mp.volume;
    s.meshInertia = glm::mat3(I);
    s.mesh = std::make_shared<TriangleMesh>(m);
    s.field = std::make_shared<MeshField>(m, step);
    return s;
}

std::vector<glm::vec3> sampleShape(const Shape& shape, float spacing, int layers) {
    std::vector<glm::vec3> pts;
    const float depth = static_cast<float>(layers) * spacing;
    if (shape.kind == ShapeKind::Box) {
        const glm::vec3 h = shape.halfExtents;
        glm::ivec3 n;
        glm::vec3 step;
        for (int a = 0; a < 3; ++a) {
            n[a] = std::max(1, static_cast<int>(std::lround(2.0f * h[a] / spacing)));
            step[a] = 2.0f * h[a] / static_cast<float>(n[a]);
        }
        for (int k = 0; k < n.z; ++k)
            for (int j = 0; j < n.y; ++j)
                for (int i = 0; i < n.x; ++i) {
                    const glm::vec3 p = -h + step * (glm::vec3(i, j, k) + 0.5f);
                    const glm::vec3 in = h - glm::abs(p);
                    if (std::min({in.x, in.y, in.z}) < depth) pts.push_back(p);
                }
    } else {
        // Half a spacing deeper than a box's sheets: kept to `layers` spacings, a sphere lost the points
        // between one and 1.5 spacings deep that a fluid particle at rest still sees on a slanted face
        // (held under water, 4 spacings in radius, DFSPH: 0.89 of rho0 g V; 0.975 with them). A hair
        // less than half: on a face along the lattice the next sheet lies exactly there, at the support's
        // edge where it weighs nothing, so a cube mesh still samples like a box.
        const float cut = depth + 0.49f * spacing;
        const int N = static_cast<int>(std::ceil(shape.boundingRadius() / spacing)) + 1;
        for (int k = -N; k <= N; ++k)
            for (int j = -N; j <= N; ++j)
                for (int i = -N; i <= N; ++i) {
                    const glm::vec3 p = spacing * (glm::vec3(i, j, k) + 0.5f);  // as the box's: a cube mesh samples like a box
                    const float d = shape.distance(p);
                    if (d < 0.0f && d > -cut) pts.push_back(p);
                }
    }
    if (pts.empty()) {
        char b[160];
        std::snprintf(b, sizeof b, "the %s is too thin to hold a wall particle at spacing %g m", std::string(shape.kindName()).c_str(),
                      static_cast<double>(spacing));
        throw std::runtime_error(b);
    }
    return pts;
}

}  // namespace sph
