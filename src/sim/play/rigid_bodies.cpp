// The solids' motion: kinematic obstacles on paths or dragged by the player, floating and sinking bodies
// (rigid, two-way coupled: Akinci et al. 2012) with their contacts against the domain's walls, and the
// fluid kept out of every solid.
#include "sim/play/solids.hpp"
#include "sim/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace sph {

glm::vec3 pathPosition(const std::vector<PathPoint>& path, bool loop, double t, glm::vec3* velocity) {
    if (velocity) *velocity = glm::vec3(0.0f);
    if (path.empty()) return glm::vec3(0.0f);
    if (path.size() == 1) return path[0].position;
    const double t0 = path.front().time_s, t1 = path.back().time_s;
    if (loop && t1 > t0) {
        // the path closes: after its last point it goes back to the first over the first segment's time
        const double period = t1 - t0 + (path[1].time_s - path[0].time_s);
        double u = std::fmod(t - t0, period);
        if (u < 0.0) u += period;
        if (u > t1 - t0) {
            const double f = (u - (t1 - t0)) / (period - (t1 - t0));
            if (velocity) *velocity = (path.front().position - path.back().position) / static_cast<float>(period - (t1 - t0));
            return glm::mix(path.back().position, path.front().position, static_cast<float>(f));
        }
        t = t0 + u;
    }
    if (t <= t0) return path.front().position;
    if (t >= t1) return path.back().position;
    std::size_t k = 1;
    while (k + 1 < path.size() && path[k].time_s < t) ++k;
    const PathPoint& a = path[k - 1];
    const PathPoint& b = path[k];
    const double span = b.time_s - a.time_s;
    if (span <= 0.0) return b.position;
    if (velocity) *velocity = (b.position - a.position) / static_cast<float>(span);
    return glm::mix(a.position, b.position, static_cast<float>((t - a.time_s) / span));
}

std::vector<Solid> makeSolids(const std::vector<ObstacleSpec>& obstacles, const std::vector<BodySpec>& bodies, float spacing, int layers) {
    std::vector<Solid> out;
    for (const ObstacleSpec& o : obstacles) {
        Solid s;
        s.name = o.name;
        s.shape = o.shape;
        s.position = o.path.empty() ? o.position : pathPosition(o.path, o.loop, 0.0);
        s.orientation = o.orientation;
        s.path = o.path;
        s.loop = o.loop;
        s.draggable = o.draggable;
        s.samples = sampleShape(o.shape, spacing, layers);
        out.push_back(std::move(s));
    }
    for (const BodySpec& b : bodies) {
        Solid s;
        s.name = b.name;
        s.shape = b.shape;
        s.body = true;
        s.position = b.position;
        s.orientation = b.orientation;
        s.velocity = b.velocity;
        s.angularVelocity = b.angularVelocity;
        s.mass = static_cast<float>(b.density * b.shape.volume());
        s.inertia = s.mass * b.shape.unitInertia();
        s.restitution = b.restitution;
        s.friction = b.friction;
        s.draggable = false;
        s.samples = sampleShape(b.shape, spacing, layers);
        out.push_back(std::move(s));
    }
    return out;
}

bool moveObstacles(std::vector<Solid>& solids, double t, float dt) {
    bool moved = false;
    for (Solid& s : solids) {
        if (s.body) continue;
        if (!s.path.empty()) {
            const glm::vec3 next = pathPosition(s.path, s.loop, t + dt);
            s.velocity = (next - s.position) / dt;
            s.position = next;
            moved = true;
        } else if (s.dragTarget) {
            const glm::vec3 d = *s.dragTarget - s.position;
            const float l = glm::length(d), reach = kDragSpeed * dt;
            const glm::vec3 step = l > reach ? d * (reach / l) : d;
            s.velocity = step / dt;
            s.position += step;
            moved = true;
        } else if (s.velocity != glm::vec3(0.0f)) {
            s.velocity = glm::vec3(0.0f);
            moved = true;  // released: its samples stop
        }
    }
    return moved;
}

namespace {

glm::mat3 worldInverseInertia(const Solid& s) {
    const glm::mat3 R = glm::mat3_cast(s.orientation);
    return R * glm::inverse(s.inertia) * glm::transpose(R);
}

/// One contact impulse at world point p with the wall's inward normal n (Coulomb friction).
void contactImpulse(Solid& s, glm::vec3 p, glm::vec3 n, float restitution, const glm::mat3& invI) {
    const glm::vec3 r = p - s.position;
    const glm::vec3 vrel = s.pointVelocity(p);
    const float vn = glm::dot(vrel, n);
    if (vn >= 0.0f) return;
    const float invM = 1.0f / s.mass;
    const float kn = invM + glm::dot(n, glm::cross(invI * glm::cross(r, n), r));
    const float jn = -(1.0f + restitution) * vn / kn;
    s.velocity += jn * invM * n;
    s.angularVelocity += invI * glm::cross(r, jn * n);
    const glm::vec3 v2 = s.pointVelocity(p);
    const glm::vec3 vt = v2 - glm::dot(v2, n) * n;
    const float lt = glm::length(vt);
    if (lt > 1e-7f) {
        const glm::vec3 t = vt / lt;
        const float kt = invM + glm::dot(t, glm::cross(invI * glm::cross(r, t), r));
        const float jt = std::min(lt / kt, s.friction * jn);
        s.velocity -= jt * invM * t;
        s.angularVelocity -= invI * glm::cross(r, jt * t);
    }
}

}  // namespace

void integrateBodies(std::vector<Solid>& solids, glm::vec3 gravity, const Box& domain, float dt, float rho0, float gMagnitude) {
    // (`domain` is the room of the declaration)
    const auto bounded = [](glm::vec3 v, float most) {
        const float l = glm::length(v);
        return l > most ? v * (most / l) : v;
    };
    for (Solid& s : solids) {
        if (!s.body) continue;
        const float density = static_cast<float>(s.mass / s.shape.volume());
        const float maxKick = kMaxFluidAcceleration * (1.0f + rho0 / density) * gMagnitude * dt;
        const glm::mat3 R = glm::mat3_cast(s.orientation);
        const glm::mat3 Iw = R * s.inertia * glm::transpose(R);
        const glm::mat3 invI = glm::inverse(Iw);
        s.velocity += gravity * dt + bounded(s.fluidForce / s.mass * dt, maxKick);
        const glm::vec3 w = s.angularVelocity;
        s.angularVelocity += bounded(invI * s.fluidTorque * dt, maxKick / std::max(s.shape.boundingRadius(), 1e-3f)) - invI * glm::cross(w, Iw * w) * dt;
        s.position += s.velocity * dt;
        const glm::quat spin(0.0f, s.angularVelocity.x, s.angularVelocity.y, s.angularVelocity.z);
        s.orientation = glm::normalize(s.orientation + (0.5f * dt) * (spin * s.orientation));
        // Contacts with the domain's walls: impulses at the points that went out, a few passes, then
        // the position pushed back in. A slow approach (under two steps of gravity) does not bounce.
        const float slow = 2.0f * glm::length(gravity) * dt;
        const glm::mat3 invIw = worldInverseInertia(s);
        const std::vector<glm::vec3> hull = s.shape.hullPoints();
        for (int pass = 0; pass < 4; ++pass) {
            for (int a = 0; a < 3; ++a) {
                for (int side = 0; side < 2; ++side) {
                    glm::vec3 n(0.0f);
                    n[a] = side == 0 ? 1.0f : -1.0f;
                    const auto touch = [&](glm::vec3 p) {
                        const float pen = side == 0 ? domain.min[a] - p[a] : p[a] - domain.max[a];
                        if (pen <= 0.0f) return;
                        const float e = -glm::dot(s.pointVelocity(p), n) > slow ? s.restitution : 0.0f;
                        contactImpulse(s, p, n, e, invIw);
                    };
                    if (s.shape.kind == ShapeKind::Sphere) touch(s.position - s.shape.radius * n);
                    for (const glm::vec3& h : hull) touch(s.toWorld(h));
                }
            }
        }
        for (int a = 0; a < 3; ++a) {
            float lo = s.position[a], hi = s.position[a];
            if (s.shape.kind == ShapeKind::Sphere) {
                lo -= s.shape.radius;
                hi += s.shape.radius;
            }
            for (const glm::vec3& h : hull) {
                const float x = s.toWorld(h)[a];
                lo = std::min(lo, x);
                hi = std::max(hi, x);
            }
            if (lo < domain.min[a]) s.position[a] += domain.min[a] - lo;
            else if (hi > domain.max[a]) s.position[a] -= hi - domain.max[a];
        }
    }
}

std::size_t collideWithSolids(const std::vector<Solid>& solids, std::vector<glm::vec3>& position, std::vector<glm::vec3>& velocity,
                              float margin, float dt, const Box& room) {
    const std::size_t n = position.size();
    glm::vec3* xs = position.data();
    glm::vec3* vs = velocity.data();
    // what every particle asks of each solid, once: its inverse orientation (toLocal's), bounding
    // radius (a mesh's walks its vertices) and how fast its distance can change along a path
    struct Frame {
        glm::quat inverse;
        float bound, lipschitz;
    };
    std::vector<Frame> frames;
    frames.reserve(solids.size());
    for (const Solid& s : solids)
        frames.push_back(Frame{glm::inverse(s.orientation), s.shape.boundingRadius(), s.shape.kind == ShapeKind::Mesh ? 1.7320508f : 1.0f});
    return par::reduce(
        n, par::Split::Even, 0, std::size_t{0},
        [=, &solids, &frames](std::size_t i, std::size_t& moved) {
            glm::vec3 x = xs[i], v = vs[i];
            bool hit = false;
            for (std::size_t k = 0; k < solids.size(); ++k) {
                const Solid& s = solids[k];
                const Frame& f = frames[k];
                const auto distance = [&](glm::vec3 p) { return s.shape.distance(f.inverse * (p - s.position)); };
                const float travel = glm::length(v) * dt;
                const float reach = f.bound + margin + travel;
                const glm::vec3 off = x - s.position;
                if (glm::dot(off, off) > reach * reach) continue;
                // Nearer than the bounding sphere: the distance at the end of the step bounds every point
                // of its path (a distance changes no faster than the point moves; a mesh's sampled field
                // by up to sqrt 3 as fast), so a particle that ends further than margin + travel from the
                // solid touched nothing. Most of the fluid in reach of a large solid (a beach slab's 1.1 m
                // sphere) is skipped here instead of swept in quarter-margin pieces.
                if (distance(x) - f.lipschitz * travel >= margin) continue;
                // Sweep the step's path (x - v dt .. x) in pieces shorter than the margin: a particle that
                // crossed into (or through) the solid stops at the last point outside it.
                if (travel > 0.5f * margin) {
                    const glm::vec3 x0 = x - v * dt;
                    const int pieces = std::min(256, static_cast<int>(std::ceil(travel / (0.5f * margin))));
                    glm::vec3 prev = x0;
                    for (int q = 1; q <= pieces; ++q) {
                        const glm::vec3 p = x0 + (static_cast<float>(q) / static_cast<float>(pieces)) * (x - x0);
                        if (distance(p) < 0.0f) {
                            x = prev;
                            break;
                        }
                        prev = p;
                    }
                }
                glm::bvec3 blocked(false);  // axes along which a wall stops the push
                bool squeezed = false;
                for (int it = 0; it < 4; ++it) {
                    const glm::vec3 local = f.inverse * (x - s.position);
                    const float d = s.shape.distance(local);
                    if (d >= margin) break;
                    glm::vec3 nrm = s.orientation * s.shape.normal(local);
                    for (int a = 0; a < 3; ++a)
                        if (blocked[a]) nrm[a] = 0.0f;
                    float push = margin - d;
                    if (glm::dot(nrm, nrm) < 1e-6f) {
                        // squeezed between the solid and a wall (a box landing on the floor): out sideways,
                        // away from the solid's centre, as far as it takes to be clear of it
                        nrm = x - s.position;
                        for (int a = 0; a < 3; ++a)
                            if (blocked[a]) nrm[a] = 0.0f;
                        if (glm::dot(nrm, nrm) < 1e-12f) nrm = blocked.x ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
                        nrm = glm::normalize(nrm);
                        float lo = 0.0f, hi = 2.0f * f.bound + margin;
                        for (int b = 0; b < 20; ++b) {
                            const float mid = 0.5f * (lo + hi);
                            (distance(x + mid * nrm) >= margin ? hi : lo) = mid;
                        }
                        push = hi;
                        squeezed = true;
                    }
                    nrm = glm::normalize(nrm);
                    const glm::vec3 to = x + push * nrm;
                    x = glm::clamp(to, room.min, room.max);
                    for (int a = 0; a < 3; ++a)
                        if (x[a] != to[a]) blocked[a] = true;
                    const glm::vec3 rel = v - s.pointVelocity(x);
                    const float vn = glm::dot(rel, nrm);
                    if (vn < 0.0f) v -= vn * nrm;
                    if (squeezed) v = s.pointVelocity(x);  // put beside the solid, at rest against it
                    hit = true;
                }
            }
            if (hit) {
                xs[i] = x;
                vs[i] = v;
                ++moved;
            }
        },
        std::plus<>());
}

}  // namespace sph
