#include "app/runtime/frame_snapshot.hpp"

#include "sim/effects/foam.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace sph::app {

std::string_view colorQuantityName(ColorQuantity q) {
    switch (q) {
        case ColorQuantity::Water: return "water";
        case ColorQuantity::Speed: return "speed";
        case ColorQuantity::Density: return "density";
        case ColorQuantity::Pressure: return "pressure";
    }
    return "?";
}

std::string_view colorQuantityUnit(ColorQuantity q) {
    switch (q) {
        case ColorQuantity::Water: return "";
        case ColorQuantity::Speed: return "m/s";
        case ColorQuantity::Density: return "kg/m^3";
        case ColorQuantity::Pressure: return "Pa";
    }
    return "";
}

std::optional<ColorQuantity> colorQuantityFromName(std::string_view name) {
    for (ColorQuantity q : kAllColorQuantities) {
        if (colorQuantityName(q) == name) return q;
    }
    return std::nullopt;
}

std::string_view renderModeName(RenderMode m) {
    switch (m) {
        case RenderMode::Points: return "points";
        case RenderMode::Surface: return "surface";
        case RenderMode::PointsAndSurface: return "points+surface";
        case RenderMode::Water: return "water";
    }
    return "?";
}

std::optional<RenderMode> renderModeFromName(std::string_view name) {
    for (RenderMode m : {RenderMode::Points, RenderMode::Surface, RenderMode::PointsAndSurface, RenderMode::Water}) {
        if (renderModeName(m) == name) return m;
    }
    return std::nullopt;
}

int waterDivisor(std::string_view quality, bool softwareRenderer) {
    if (quality == "full") return 1;
    if (quality == "half") return 2;
    if (quality == "quarter") return 4;
    return softwareRenderer ? 2 : 1;
}

surface::SurfaceParams SurfaceSettings::resolve(const SolverParams& p) const {
    surface::SurfaceParams sp;
    sp.step_m = step_m > 0.0f ? step_m : 0.5f * p.h;
    sp.iso = iso;
    sp.smoothing_m = smoothing_m > 0.0f ? smoothing_m : p.spacing;
    sp.particleVolume_m3 = p.spacing * p.spacing * p.spacing;  // m / rho0 of the lattice the scene started from
    return sp;
}

void computeSurface(const Solver& solver, const SurfaceSettings& settings, surface::ScalarGrid& grid, Snapshot& s) {
    s.hasSurface = settings.enabled;
    if (!settings.enabled) {
        s.mesh.clear();
        s.surfaceTimings = {};
        return;
    }
    const surface::SurfaceParams sp = settings.resolve(solver.params());
    s.surfaceStep_m = sp.step_m;
    surface::reconstructSurface(solver.state().position, sp, grid, s.mesh, &s.surfaceTimings);
}

render::Colormap colormapFor(ColorQuantity q) {
    return q == ColorQuantity::Density ? render::Colormap::CoolWarm : render::Colormap::Viridis;
}

namespace {

/// A snapshot array that held a larger scene's particles gives that memory back once the frame needs
/// less than half of it: the three snapshot buffers rotate, and assign() alone kept every one at the
/// walk's largest particle set (the soak's home visits, 0.3-1.5 MB a buffer after a refined scene).
template <class T>
void fitTo(std::vector<T>& v, std::size_t n) {
    if (v.capacity() > 2 * n + 1024) std::vector<T>().swap(v);
}

/// The foam's diffuse particles, grouped by kind (spray, foam, bubbles), while the effect runs.
void fillDiffuse(const Solver& solver, Snapshot& out) {
    out.diffuseCounts = {0, 0, 0};
    const auto* foam = dynamic_cast<const FoamEffect*>(solver.observer(Effect::Foam));
    // sized to this frame's count, not kept at the largest a run reached: a budget raised to 100,000
    // and back held 1.2 MB in each snapshot buffer (the soak's seed 12 saw it at home)
    std::vector<glm::vec3> diffuse;
    if (foam) {
        const FoamSystem& d = foam->system();
        diffuse.reserve(d.size());
        for (int kind = 0; kind < 3; ++kind)
            for (std::size_t k = 0; k < d.size(); ++k)
                if (static_cast<int>(d.kinds()[k]) == kind) {
                    diffuse.push_back(d.positions()[k]);
                    ++out.diffuseCounts[static_cast<std::size_t>(kind)];
                }
    }
    out.diffuse.swap(diffuse);
}

}  // namespace

void fillSnapshot(const Solver& solver, ColorQuantity q, int frame, int steps, std::uint64_t generation, Snapshot& out) {
    const ParticleState& s = solver.state();
    const std::size_t n = s.size();
    // a new run (a scene, a reset, a restore) may have as many solids as the one before and other shapes
    const bool newRun = out.generation != generation;
    out.generation = generation;
    out.frame = frame;
    out.time_s = solver.time();
    fitTo(out.positions, n);
    out.positions.assign(s.position.begin(), s.position.end());
    fillDiffuse(solver, out);
    // A scene without density (gravity only) has nothing to show for density or pressure: speed instead.
    if ((q == ColorQuantity::Density && s.density.empty()) || (q == ColorQuantity::Pressure && s.pressure.empty())) {
        q = ColorQuantity::Speed;
    }
    out.quantity = q;
    fitTo(out.scalar, q == ColorQuantity::Water ? 0 : n);
    out.scalar.resize(q == ColorQuantity::Water ? 0 : n);
    switch (q) {
        case ColorQuantity::Water: break;
        case ColorQuantity::Speed:
            for (std::size_t i = 0; i < n; ++i) out.scalar[i] = glm::length(s.velocity[i]);
            break;
        case ColorQuantity::Density: std::copy(s.density.begin(), s.density.end(), out.scalar.begin()); break;
        case ColorQuantity::Pressure: std::copy(s.pressure.begin(), s.pressure.end(), out.scalar.begin()); break;
    }
    if (out.scalar.empty()) {
        out.rangeMin = 0.0f;
        out.rangeMax = 1.0f;
    } else if (q == ColorQuantity::Density) {
        // Diverging about rho0, so white always means "at rest density" and the two ends are symmetric.
        const float rho0 = solver.params().rho0;
        float dev = 1e-3f * rho0;
        for (float r : out.scalar) dev = std::max(dev, std::abs(r - rho0));
        out.rangeMin = rho0 - dev;
        out.rangeMax = rho0 + dev;
    } else {
        const auto [lo, hi] = std::minmax_element(out.scalar.begin(), out.scalar.end());
        out.rangeMin = q == ColorQuantity::Speed ? 0.0f : *lo;
        out.rangeMax = std::max(*hi, out.rangeMin + 1e-6f);
    }
    out.stats = measure(solver);
    out.stages = solver.stages();
    const int timed = std::max(1, solver.timedSteps());
    out.stageMsPerStep.resize(stageCount());
    for (std::size_t k = 0; k < stageCount(); ++k) out.stageMsPerStep[k] = solver.stageMs(static_cast<Stage>(k)) / timed;
    out.msPerStep = steps > 0 ? solver.stepMs() / timed : 0.0;
    out.steps = steps;
    out.clamps = solver.clampCount();
    out.report = solver.report();
    out.retries = solver.retryCount();
    out.solve = solver.solveTotals();
    out.params = solver.params();
    out.effects = solver.effects();
    const std::vector<Solid>& solids = solver.solids();
    if (newRun || !out.solidMeshes || out.solidMeshes->size() != solids.size()) {
        auto meshes = std::make_shared<std::vector<TriangleMesh>>();
        out.solidNames.clear();
        for (const Solid& x : solids) {
            meshes->push_back(x.shape.surface());
            out.solidNames.push_back(x.name);
        }
        out.solidMeshes = std::move(meshes);
    }
    out.solids.resize(solids.size());
    for (std::size_t k = 0; k < solids.size(); ++k)
        out.solids[k] = {solids[k].position, solids[k].orientation, solids[k].body, solids[k].dragTarget.has_value()};
    out.tankOffset = solver.tankOffset();
    out.pointer = solver.pointer();
    if (out.pointer && n > 0) {
        // the marker sits on the ray where it passes the fluid's centre
        glm::dvec3 c(0.0);
        for (const glm::vec3& x : s.position) c += glm::dvec3(x);
        const glm::vec3 centre(c / static_cast<double>(n));
        const float along = std::max(0.0f, glm::dot(centre - out.pointer->origin, out.pointer->direction));
        out.pointerCentre = out.pointer->origin + along * out.pointer->direction;
    }
    fitTo(out.ids, n);
    out.ids.assign(s.id.begin(), s.id.end());
    out.domain = solver.domain();
    out.inspection = solver.inspection();
    out.neighborPositions.clear();
    if (out.inspection) {
        // ids to where they are now: one pass over the particles, only while inspecting
        const Inspection& in = *out.inspection;
        std::uint32_t maxId = in.id;
        for (std::uint32_t id : in.neighbors) maxId = std::max(maxId, id);
        std::vector<std::int64_t> where(static_cast<std::size_t>(maxId) + 1, -1);
        for (std::size_t i = 0; i < n; ++i)
            if (s.id[i] <= maxId) where[s.id[i]] = static_cast<std::int64_t>(i);
        out.inspectedPosition = where[in.id] >= 0 ? s.position[static_cast<std::size_t>(where[in.id])] : in.positionAfter;
        for (std::uint32_t id : in.neighbors)
            if (where[id] >= 0) out.neighborPositions.push_back(s.position[static_cast<std::size_t>(where[id])]);
    }
    out.emitted = solver.emittedCount();
    out.drained = solver.drainedCount();
    out.budgetStops = solver.budgetStops();
    out.solidContacts = solver.solidContacts();
    out.maxParticles = solver.maxParticles();
}

}  // namespace sph::app
