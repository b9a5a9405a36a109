// What `sphdemo --check SCENE` prints: the resolved parameters, what each part of the scene costs at
// rest, the effects and the stages that run.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "sim/boundary/wall_samples.hpp"
#include "sim/neighbors/neighborhood.hpp"
#include "sim/scene/reading.hpp"
#include "sim/step_limits.hpp"

namespace sph {

using scenefile::fmt;

namespace {

void describeNeighbours(std::ostream& o, const SolverParams& p) {
    const float support = kernelSupport(p.kernel, p.h);
    const int lattice = latticeNeighborCount(support, p.spacing);
    const NeighborForm form = p.neighborForm == NeighborChoice::Auto    ? chooseNeighborForm(support, p.spacing, p.incompressible())
                              : p.neighborForm == NeighborChoice::Lists ? NeighborForm::Lists
                                                                        : NeighborForm::Ranges;
    // lists: offsets + one 32-bit index per pair; ranges: nine (begin, end) pairs and a count
    const double bytes = form == NeighborForm::Lists ? 4.0 * (lattice + 1) : 9.0 * 8.0 + 1.0;
    o << "neighbours  " << (form == NeighborForm::Lists ? "exact lists" : "candidate ranges") << " (" << neighborChoiceName(p.neighborForm);
    if (p.neighborForm == NeighborChoice::Auto)
        o << ": " << lattice << " lattice neighbours, lists below " << (p.incompressible() ? kListNeighborLimitIterative : kListNeighborLimit)
          << (p.incompressible() ? " for an iterative solver" : "");
    o << "), about " << std::lround(bytes) << " bytes per fluid particle at rest\n";
}

void describeMethod(std::ostream& o, const SolverParams& p) {
    o << "method      " << methodName(p.method);
    if (p.method == PressureMethod::Wcsph) o << " (weakly compressible: the EOS below, an acoustic step)\n";
    else if (p.method == PressureMethod::Dfsph)
        o << " (divergence-free SPH: density tolerance " << fmt(p.dfsph.tolerancePct) << " %, divergence tolerance "
          << fmt(p.dfsph.divergenceTolerancePct) << " %, at most " << p.dfsph.maxIterations << " iterations, warm start "
          << (p.dfsph.warmStart ? "on" : "off") << ")\n";
    else
        o << " (position-based fluids: "
          << (p.pbf.tolerancePct > 0.0f ? "iterations until the average compression is below " + fmt(p.pbf.tolerancePct) + " %, at most " : "")
          << p.pbf.iterations << " iterations" << (p.pbf.warmStart ? ", warm start" : "") << ", epsilon " << fmt(p.pbf.epsilon) << ", s_corr k " << fmt(p.pbf.scorrK)
          << " n " << fmt(p.pbf.scorrN) << " dq " << fmt(p.pbf.scorrDq) << ", XSPH c " << fmt(p.pbf.xsph) << ")\n";
    o << "eos         " << eosName(p.eos) << ", B = " << fmt(p.B) << " Pa, gamma = " << fmt(p.gamma) << ", rho0 = " << fmt(p.rho0)
      << " kg/m^3, sound speed " << fmt(soundSpeed(p)) << " m/s, negative pressure " << (p.clampNegativePressure ? "clamped to 0" : "kept")
      << "\n";
}

/// One line per listed effect that says something of itself (viscosity, gravity, ...): an effect the
/// scene does not list does not run, and its settings would only mislead.
void describeEffects(std::ostream& o, const SolverParams& p, const std::vector<Effect>& listed) {
    for (std::size_t k = 0; k < effectRegistry().size(); ++k) {
        const EffectInfo& e = effectRegistry()[k];
        if (!e.describe || !contains(listed, effectAt(k))) continue;
        std::string label(e.name);
        label.resize(std::max<std::size_t>(label.size() + 1, 12), ' ');
        o << label << e.describe(p) << "\n";
    }
}

void describeTimeStep(std::ostream& o, const SolverParams& p, const std::vector<Effect>& effects) {
    const DtLimits l = dtLimits(p, effects, p.cfl);
    std::string limits;
    for (const DtLimits::Bound& b : l.effects)  // a limit the parameters lift (implicit viscosity) is no limit
        if (std::isfinite(b.dt)) limits += ", " + std::string(b.spec->formula) + " = " + fmt(b.dt) + " s";
    if (p.incompressible()) {
        const bool d = p.method == PressureMethod::Dfsph;
        o << "time step   " << methodName(p.method) << "'s own: dt = min(" << fmt(d ? p.dfsph.maxDt : p.pbf.maxDt)
          << " s, the step in which no particle moves more than " << fmt(d ? p.dfsph.cfl : p.pbf.cfl) << " spacings" << limits
          << "); solver.dt and adaptive_dt apply to wcsph\n";
    } else if (p.adaptiveDt) {
        o << "time step   adaptive: dt = min(" << fmt(p.dt) << " s, " << fmt(p.cfl) << " h / (c + v_max) <= " << fmt(l.cfl) << " s" << limits
          << ", 0.25 sqrt(h / |a|_max))\n";
    } else {
        o << "time step   fixed dt <= " << fmt(p.dt) << " s; CFL hint 0.25 h / c = " << fmt(0.25 * p.h / soundSpeed(p)) << " s\n";
    }
    o << "guard       a step that goes non-finite or faster than the speed bound is retried with half the dt, up to " << p.maxRetries
      << " times in a row\n";
}

void describeBoundary(std::ostream& o, const SolverParams& p, const Camera& camera) {
    o << "boundary    " << boundaryName(p.boundary);
    if (p.boundary == BoundaryMethod::Particles)
        o << ", " << (p.boundaryLayers > 0 ? p.boundaryLayers : defaultWallLayers(p.kernel, p.h, p.spacing)) << " sheet(s) of wall particles"
          << (p.boundaryLayers > 0 ? "" : " (auto: covers the support)");
    o << ", restitution " << fmt(p.restitution) << "\n";
    o << "camera      eye " << fmt(camera.eye) << ", target " << fmt(camera.target) << ", up " << fmt(camera.up) << ", fov "
      << fmt(camera.fovDeg) << " deg\n";
}

void describeBlocks(std::ostream& o, const Scene& s) {
    const SolverParams& p = s.params;
    for (std::size_t k = 0; k < s.blocks.size(); ++k) {
        const FluidBlock& b = s.blocks[k];
        const float bs = p.spacing * b.latticeScale;
        const glm::ivec3 n = b.counts(bs, s.domain);
        const double box = static_cast<double>(b.max.x - b.min.x) * (b.max.y - b.min.y) * (b.max.z - b.min.z);
        const double water = static_cast<double>(n.x) * n.y * n.z * bs * bs * bs;
        char line[200];
        std::snprintf(line, sizeof line, "block %zu     %d x %d x %d layers, %.4g m^3 of water for a %.4g m^3 box (%+.1f %%)%s\n", k, n.x, n.y, n.z,
                      water, box, std::abs(water / box - 1.0) < 5e-4 ? 0.0 : 100.0 * (water / box - 1.0),
                      b.latticeScale != 1.0f ? ", packed (lattice_scale)" : "");
        o << line;
    }
}

void describeElements(std::ostream& o, const Scene& s) {
    const SolverParams& p = s.params;
    const int layers = p.boundaryLayers > 0 ? p.boundaryLayers : defaultWallLayers(p.kernel, p.h, p.spacing);
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
        const ObstacleSpec& x = s.obstacles[k];
        o << "obstacle " << k << "  " << x.name << ": " << x.shape.kindName() << " at " << fmt(x.position) << ", "
          << sampleShape(x.shape, p.spacing, layers).size() << " wall particles, "
          << (x.path.empty() ? (x.draggable ? "static (the player may drag it)" : "static")
                             : "on a path of " + std::to_string(x.path.size()) + " waypoints" + (x.loop ? ", looped" : ""))
          << "\n";
    }
    for (std::size_t k = 0; k < s.bodies.size(); ++k) {
        const BodySpec& x = s.bodies[k];
        o << "body " << k << "      " << x.name << ": " << x.shape.kindName() << " at " << fmt(x.position) << ", " << fmt(x.density) << " kg/m^3, "
          << fmt(x.density * x.shape.volume()) << " kg, " << sampleShape(x.shape, p.spacing, layers).size() << " wall particles, two-way coupled ("
          << (x.density < p.rho0 ? "floats with " + fmt(100.0 * x.density / p.rho0) + " % of its volume under"
                                 : std::string("sinks: denser than the fluid"))
          << ")\n";
    }
    for (std::size_t k = 0; k < s.emitters.size(); ++k) {
        const EmitterSpec& e = s.emitters[k];
        const std::size_t disc = nozzleDisc(e, p.spacing).size();
        o << "emitter " << k << "   at " << fmt(e.position) << " toward " << fmt(e.direction) << ", " << fmt(e.speed) << " m/s, radius "
          << fmt(e.radius) << " m: " << disc << " particles a disc, " << fmt(disc / emitInterval(e, disc, p.spacing))
          << " particles/s, up to particles.max_count " << s.maxParticles << "\n";
    }
    for (std::size_t k = 0; k < s.drains.size(); ++k)
        o << "drain " << k << "     " << fmt(s.drains[k].box.min) << " .. " << fmt(s.drains[k].box.max)
          << " m: particles inside are removed each frame\n";
    if (s.motion.active())
        o << "motion      the tank moves " << fmt(s.motion.amplitude_m) << " m sin(2 pi " << fmt(s.motion.frequency_hz) << " Hz t) along "
          << fmt(s.motion.axis) << " (simulated in the tank's frame)\n";
}

void describeStages(std::ostream& o, const Scene& s) {
    o << "play        mouse force, tilt and shake: only while the player uses them (the external stage)\n";
    std::string eff;
    for (Effect e : s.effects) eff += (eff.empty() ? "" : ", ") + std::string(effectName(e));
    o << "effects     " << (eff.empty() ? "(none)" : eff) << "\n";
    std::string st;
    const PlayStages play{s.motion.active(), !s.obstacles.empty() || !s.bodies.empty(), !s.emitters.empty() || !s.drains.empty()};
    for (Stage x : stagesFor(s.effects, play)) st += (st.empty() ? "" : " -> ") + std::string(stageName(x));
    o << "stages      " << st << "\n";
}

}  // namespace

std::string Scene::describe() const {
    const SolverParams& p = params;
    const float support = kernelSupport(p.kernel, p.h);
    const double mass = p.rho0 / latticeKernelSum(p.kernel, p.h, p.spacing);
    const double neighbours = 4.0 / 3.0 * std::numbers::pi * std::pow(support / p.spacing, 3.0) - 1.0;
    std::ostringstream o;
    o << "scene       " << name << "  (" << file.string() << ")\n";
    if (!description.empty()) o << "            " << description << "\n";
    for (const std::string& n : notes) o << "  try this: " << n << "\n";
    o << "domain      " << fmt(domain.min) << " .. " << fmt(domain.max) << " m\n";
    o << "particles   " << particleCount() << " fluid in " << blocks.size() << " block(s), spacing " << fmt(p.spacing) << " m, mass " << fmt(mass)
      << " kg each (limit " << maxParticles << ")\n";
    o << "kernel      " << kernelName(p.kernel) << ", h = " << fmt(p.h) << " m, support " << fmt(support) << " m, about " << std::lround(neighbours)
      << " neighbours in the lattice\n";
    describeNeighbours(o, p);
    describeMethod(o, p);
    describeEffects(o, p, effects);
    describeTimeStep(o, p, effects);
    describeBoundary(o, p, camera);
    describeBlocks(o, *this);
    describeElements(o, *this);
    describeStages(o, *this);
    return o.str();
}

}  // namespace sph
