#pragma once
// Solids in the fluid: obstacles (static, moved on a path, or dragged by the player) and floating
// bodies (two-way coupled rigid bodies), after Akinci, Ihmsen, Akinci, Solenthaler & Teschner 2012,
// "Versatile rigid-fluid coupling for incompressible SPH".
//
// Design. A solid is a shape (box, sphere or a closed triangle mesh from an OBJ file) with a pose.
// The fluid sees it in two ways:
//   - as wall particles: the shape's interior is sampled on a cubic lattice at the fluid's spacing,
//     `layers` deep (enough to cover the kernel support), each sample with Psi_b = the fluid
//     particle's mass (the sampling continues the fluid's lattice, as the domain walls do, so fluid at
//     rest beside a solid has the rest density and the fluid "surface" lies on the shape's surface:
//     the samples fill the shape, half a spacing in, and the fluid rests half a spacing out);
//     they enter every pass the domain's wall samples do (density, pressure, the solvers' wall
//     terms), with their velocity where a pass uses one (DFSPH's density change rate);
//   - as a signed distance: after each position update a fluid particle closer than half a spacing
//     to a solid's surface (or inside it) is put back on that margin and loses its velocity into the
//     solid, relative to the solid's own surface velocity. The path of a fast particle is swept in
//     steps shorter than the margin, so nothing tunnels through a thin wall.
// A body's force and torque are the reaction of the forces its samples exert on the fluid
// (F_b = m_i Psi_b (p_i / rho_i^2) grad W_ib summed over its samples b and their fluid neighbours i);
// the body integrates its own motion (symplectic Euler, a unit quaternion) with gravity and collides
// with the domain's walls (impulses at its vertices). Bodies do not collide with one another or with
// obstacles (the fluid between them still pushes them apart).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "sim/solver_params.hpp"

namespace sph {

struct TriangleMesh {
    std::vector<glm::vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Reads a Wavefront OBJ: `v x y z` and `f a b c ...` lines (polygons fanned into triangles; texture
/// and normal indices, negative indices and other statements accepted). Throws std::runtime_error
/// naming the file and line.
[[nodiscard]] TriangleMesh loadObj(const std::filesystem::path& file);

/// Signed distance to a closed triangle mesh (negative inside), sampled once on a grid and read
/// trilinearly. Inside/outside from the generalized winding number (robust to small holes).
class MeshField {
public:
    MeshField(const TriangleMesh& mesh, float step_m);
    [[nodiscard]] float distance(glm::vec3 p) const;
    [[nodiscard]] glm::vec3 lo() const { return lo_; }
    [[nodiscard]] glm::vec3 hi() const { return lo_ + step_ * glm::vec3(n_ - 1); }

private:
    [[nodiscard]] float at(int i, int j, int k) const;
    glm::vec3 lo_{0.0f};
    float step_ = 1.0f;
    glm::ivec3 n_{0};
    std::vector<float> d_;
};

enum class ShapeKind { Box, Sphere, Mesh };

/// A shape in its own frame: centred on its centroid (boxes and spheres: their centre; meshes: the
/// centroid of the enclosed volume).
struct Shape {
    ShapeKind kind = ShapeKind::Box;
    glm::vec3 halfExtents{0.1f};  ///< box, m
    float radius = 0.1f;          ///< sphere, m
    std::shared_ptr<const TriangleMesh> mesh;  ///< mesh, in this frame
    std::shared_ptr<const MeshField> field;
    double meshVolume = 0.0;      ///< m^3
    glm::mat3 meshInertia{0.0f};  ///< per unit mass about the centroid, m^2

    /// Signed distance from the surface, m (negative inside).
    [[nodiscard]] float distance(glm::vec3 local) const;
    /// Outward unit normal (the distance's gradient).
    [[nodiscard]] glm::vec3 normal(glm::vec3 local) const;
    [[nodiscard]] float boundingRadius() const;
    [[nodiscard]] double volume() const;
    /// Inertia tensor per unit mass about the centroid, in the shape's frame, m^2.
    [[nodiscard]] glm::mat3 unitInertia() const;
    /// Points a contact with a wall is tested at (box corners, the mesh's vertices; a sphere has none).
    [[nodiscard]] std::vector<glm::vec3> hullPoints() const;
    /// A triangle mesh of the surface for drawing (flat normals are derived by the renderer's caller).
    [[nodiscard]] TriangleMesh surface() const;
    [[nodiscard]] std::string_view kindName() const;
};

/// Builds a mesh shape from an OBJ file, scaled, re-centred on its volume's centroid; `step_m` is the
/// distance field's grid step. Throws std::runtime_error (file, line, or why the mesh is unusable).
[[nodiscard]] Shape meshShape(const std::filesystem::path& file, float scale, float step_m);

/// Wall-particle samples of a shape in its frame: the points of a cubic lattice at `spacing` inside it
/// that a fluid particle resting half a spacing off the surface can see. A box is sampled in `layers`
/// sheets with its own per-axis step that fits its extent exactly (at least one sheet even when thinner
/// than a spacing): sheet k lies (k + 1/2) spacings deep. Any other shape cuts the lattice, so its
/// points lie at every depth: those less than `layers` + 1/2 spacings deep are kept, the depth that a
/// fluid particle at half a spacing sees through its support when `layers` sheets cover a flat wall.
[[nodiscard]] std::vector<glm::vec3> sampleShape(const Shape& shape, float spacing, int layers);

/// A waypoint of a kinematic obstacle's path.
struct PathPoint {
    float time_s = 0.0f;
    glm::vec3 position{0.0f};
};

/// [[obstacle]] in a scene file.
struct ObstacleSpec {
    std::string name;
    Shape shape;
    glm::vec3 position{0.0f};
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    std::vector<PathPoint> path;  ///< empty: static (unless dragged); else piecewise linear in time
    bool loop = true;             ///< the path repeats from its first point after its last
    bool draggable = true;        ///< the player may drag it with the mouse
};

/// [[body]] in a scene file.
struct BodySpec {
    std::string name;
    Shape shape;
    glm::vec3 position{0.0f};
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 velocity{0.0f};
    glm::vec3 angularVelocity{0.0f};  ///< rad/s
    float density = 500.0f;           ///< kg/m^3
    float restitution = 0.2f;         ///< against the domain's walls
    float friction = 0.4f;            ///< Coulomb coefficient against the domain's walls
};

/// A solid as the solver moves it.
struct Solid {
    std::string name;
    Shape shape;
    bool body = false;       ///< two-way coupled (else an obstacle: static, on a path, or dragged)
    glm::vec3 position{0.0f};                      ///< of the centroid, m
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 velocity{0.0f};                      ///< m/s
    glm::vec3 angularVelocity{0.0f};               ///< rad/s, world frame
    float mass = 0.0f;                             ///< kg (bodies)
    glm::mat3 inertia{1.0f};                       ///< in the shape's frame, kg m^2 (bodies)
    float restitution = 0.2f, friction = 0.4f;
    std::vector<glm::vec3> samples;                ///< wall-particle samples in the shape's frame
    std::vector<PathPoint> path;
    bool loop = true;
    bool draggable = true;
    std::optional<glm::vec3> dragTarget;           ///< where the player drags it (obstacles)
    glm::vec3 fluidForce{0.0f}, fluidTorque{0.0f}; ///< the fluid's last force and torque on it (bodies)
    [[nodiscard]] glm::vec3 toWorld(glm::vec3 local) const { return position + orientation * local; }
    [[nodiscard]] glm::vec3 toLocal(glm::vec3 world) const { return glm::inverse(orientation) * (world - position); }
    /// Velocity of the material point at `world`.
    [[nodiscard]] glm::vec3 pointVelocity(glm::vec3 world) const { return velocity + glm::cross(angularVelocity, world - position); }
    [[nodiscard]] float distance(glm::vec3 world) const { return shape.distance(toLocal(world)); }
};

/// The path's position at time t (and its velocity).
[[nodiscard]] glm::vec3 pathPosition(const std::vector<PathPoint>& path, bool loop, double t, glm::vec3* velocity = nullptr);

/// How close (in spacings) the solids' collision lets a fluid particle come to a solid's surface. The
/// fluid rests half a spacing out (the wall samples push it there through its density); the collision
/// only catches what the pressure did not stop, so it stays clear of the fluid at rest: at half a
/// spacing it also caught the layer under a box a spacing above the floor and squeezed it out sideways.
inline constexpr float kSolidMargin = 0.25f;

/// Fastest a dragged obstacle follows the player's pointer, m/s (its samples' velocity stays bounded).
inline constexpr float kDragSpeed = 3.0f;

/// Builds the solids of a scene (samples at `spacing`, `layers` deep; masses from the densities).
[[nodiscard]] std::vector<Solid> makeSolids(const std::vector<ObstacleSpec>& obstacles, const std::vector<BodySpec>& bodies,
                                            float spacing, int layers);

/// Moves the obstacles to time t + dt (paths) or toward their drag targets; returns whether any moved.
bool moveObstacles(std::vector<Solid>& solids, double t, float dt);

/// Integrates the bodies over dt with gravity and their last fluid force and torque, then resolves
/// contacts with the domain's walls (each body's hull points, or its sphere, kept inside). The fluid
/// accelerates a body by at most kMaxFluidAcceleration (1 + rho0 / rho_b) |g| (its spin by that over
/// its bounding radius): twice the most that buoyancy and a splash-down give (a 500 kg/m^3 ball
/// entering water at 3 m/s: about 7 |g|), while the momentary pressure of fluid squeezed between a
/// landing body and the floor threw the body at 47 times its weight.
/// `room` is the box the bodies' surfaces stay in: the domain less the fluid's own margin at its walls
/// and the solids' collision margin, so that one layer of fluid always fits between a body and a
/// wall: a box landing flat on the floor otherwise trapped the film under it between two constraints
/// that no step could satisfy (PBF threw it out at 20 m/s). A sunk body so rests 0.76 spacings above
/// the floor, the height of that layer.
void integrateBodies(std::vector<Solid>& solids, glm::vec3 gravity, const Box& room, float dt, float rho0, float gMagnitude);
inline constexpr float kMaxFluidAcceleration = 4.0f;

/// Keeps fluid particles `margin` outside every solid: a particle closer (or inside) is put back on
/// the margin along the solid's normal and loses its velocity into the solid relative to the solid's
/// surface. `dt` is the step just taken: the path x - v dt .. x is swept in steps shorter than the
/// margin, so a fast particle cannot pass through a thin solid. A particle is never pushed out of
/// `room` (the domain less its walls' margin): where a solid is closer to a wall than the margins
/// allow, the particle is pushed out sideways, along the wall. Returns the particles moved.
std::size_t collideWithSolids(const std::vector<Solid>& solids, std::vector<glm::vec3>& position,
                              std::vector<glm::vec3>& velocity, float margin, float dt, const Box& room);

}  // namespace sph
