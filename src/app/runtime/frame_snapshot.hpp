#pragma once
// One simulated frame as the drawing side sees it: a copy of the particle positions, the chosen colour
// scalar and its range, and the frame's measurements. The solver thread fills one while the render
// thread draws another (see SimRunner), so drawing never waits for a step.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "render/colormap.hpp"
#include "sim/effects/effect.hpp"
#include "sim/frame_stats.hpp"
#include "sim/solver.hpp"
#include "surface/color_field.hpp"

namespace sph::app {

/// What the particles' colour shows.
enum class ColorQuantity { Water, Speed, Density, Pressure };
inline constexpr std::array<ColorQuantity, 4> kAllColorQuantities{ColorQuantity::Water, ColorQuantity::Speed,
                                                                  ColorQuantity::Density, ColorQuantity::Pressure};
[[nodiscard]] std::string_view colorQuantityName(ColorQuantity q);   ///< "water", "speed", ...
[[nodiscard]] std::string_view colorQuantityUnit(ColorQuantity q);   ///< "m/s", "kg/m^3", "Pa", ""
[[nodiscard]] std::optional<ColorQuantity> colorQuantityFromName(std::string_view name);
/// Speed and pressure use viridis; density uses the diverging map centred on rho0.
[[nodiscard]] render::Colormap colormapFor(ColorQuantity q);

/// What is drawn: particles, the marching-cubes surface, both, or the particles as screen-space water.
enum class RenderMode { Points, Surface, PointsAndSurface, Water };
[[nodiscard]] std::string_view renderModeName(RenderMode m);  ///< "points", "surface", "points+surface", "water"
[[nodiscard]] std::optional<RenderMode> renderModeFromName(std::string_view name);
/// The water mode's pass divisor for a --water-quality name ("full" 1, "half" 2, "quarter" 4); "" or
/// another name: half on a software renderer (llvmpipe), full on a GPU.
[[nodiscard]] int waterDivisor(std::string_view quality, bool softwareRenderer);
[[nodiscard]] inline bool showsSurface(RenderMode m) { return m == RenderMode::Surface || m == RenderMode::PointsAndSurface; }

/// The surface's knobs, in the units the panel shows. A step or smoothing of 0 means "from the scene":
/// step h/2 (the finer of the lecture's two), smoothing one particle spacing.
struct SurfaceSettings {
    bool enabled = false;      ///< computed only when shown or exported
    float step_m = 0.0f;
    float iso = 0.5f;
    float smoothing_m = 0.0f;
    [[nodiscard]] surface::SurfaceParams resolve(const SolverParams& p) const;
};

/// Where a solid is in a frame (its mesh, in its own frame, is Snapshot::solidMeshes[k]).
struct SolidPose {
    glm::vec3 position{0.0f};
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    bool body = false;
    bool dragged = false;
};

struct Snapshot {
    std::uint64_t generation = 0;  ///< bumps at every reset or scene change
    int frame = 0;                 ///< simulated frames since the (re)start; frame 0 = initial state
    double time_s = 0.0;
    std::vector<glm::vec3> positions;  ///< m
    /// The foam effect's diffuse particles (empty without it), grouped by kind: spray, foam, bubbles.
    std::vector<glm::vec3> diffuse;
    std::array<std::size_t, 3> diffuseCounts{0, 0, 0};
    std::vector<std::uint32_t> ids;    ///< each particle's id (ParticleState::id), for picking
    Box domain;                        ///< of the solver that made the frame
    std::vector<float> scalar;         ///< the colour quantity per particle (empty for water)
    ColorQuantity quantity = ColorQuantity::Speed;
    float rangeMin = 0.0f, rangeMax = 1.0f;  ///< the legend's ends: the data's range (density: rho0 -+ max deviation)
    FrameStats stats;
    std::vector<Stage> stages;
    std::vector<double> stageMsPerStep;  ///< per stage (stageIndex)
    double msPerStep = 0.0;
    int steps = 0;                 ///< steps in this frame
    std::uint64_t clamps = 0;
    StepReport report;             ///< the frame's steps: the binding dt limit, CFL number, retries
    std::uint64_t retries = 0;     ///< guard retries since the start
    Solver::SolveTotals solve;     ///< the frame's pressure-solver iterations (DFSPH, PBF)
    SolverParams params;
    std::vector<Effect> effects;
    // play: solids, the tank's motion, the mouse force, sources
    std::vector<SolidPose> solids;
    std::shared_ptr<const std::vector<TriangleMesh>> solidMeshes;  ///< per solid, in its frame (shared: static per scene)
    std::vector<std::string> solidNames;
    glm::vec3 tankOffset{0.0f};           ///< the tank's displacement (drawn there), m
    std::optional<PointerForce> pointer;  ///< the mouse force while active
    glm::vec3 pointerCentre{0.0f};        ///< where its marker is drawn: on the ray, nearest the fluid
    std::uint64_t emitted = 0, drained = 0, budgetStops = 0, solidContacts = 0;
    std::size_t maxParticles = 0;
    // teach: the inspected particle (Solver::inspect) of the frame's last step, and where it and its
    // neighbours are now (for the highlight)
    std::optional<Inspection> inspection;
    glm::vec3 inspectedPosition{0.0f};
    std::vector<glm::vec3> neighborPositions;
    // The surface, when SurfaceSettings::enabled
    bool hasSurface = false;
    surface::Mesh mesh;
    surface::SurfaceTimings surfaceTimings;
    float surfaceStep_m = 0.0f;
};

/// Reconstructs the surface of the solver's particles into s.mesh (reusing `grid` and the mesh buffers).
void computeSurface(const Solver& solver, const SurfaceSettings& settings, surface::ScalarGrid& grid, Snapshot& s);

/// Copies what the drawing side needs from `solver` into `out` (reusing its buffers). `steps` is the
/// number of steps of the frame just simulated (timers cover exactly those).
void fillSnapshot(const Solver& solver, ColorQuantity q, int frame, int steps, std::uint64_t generation, Snapshot& out);

}  // namespace sph::app
