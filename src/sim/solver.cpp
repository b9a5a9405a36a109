#include "sim/solver.hpp"

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <numeric>
#include <cstdlib>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>

#include "sim/pressure/pressure_solver.hpp"
#include "sim/stages/context.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph {

using stages::ScopedTimer;
using stages::withKernel;

namespace {

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
    scratch.resize(v.size());
    const std::size_t n = v.size();
    par::forEach(n, par::Split::Even, 0, [&](std::size_t k) {
        scratch[k] = v[order[k]];
    });
    v.swap(scratch);
}

}  // namespace

double latticeKernelSum(KernelKind kernel, float h, float spacing) {
    double sum = 0.0;
    withKernel(kernel, h, [&](const auto& k) {
        sum = k.density(0.0f);  // the particle itself
        forEachLatticeNeighbor(k.support(), spacing, [&](int, int, int, double r) { sum += k.density(static_cast<float>(r * r)); });
    });
    return sum;
}

Solver::Solver(SolverSetup setup)
    : params_(setup.params), domain_(setup.domain), work_(std::make_unique<stages::Work>()) {
    stageMs_.assign(stageCount(), 0.0);
    runs_.assign(stageCount(), false);
    forces_.resize(effectCount());
    observers_.resize(effectCount());
    const std::size_t n = setup.positions.size();
    state_.position = std::move(setup.positions);
    state_.velocity = std::move(setup.velocities);
    state_.velocity.resize(n, glm::vec3(0.0f));
    state_.acceleration.assign(n, glm::vec3(0.0f));
    state_.id.resize(n);
    std::iota(state_.id.begin(), state_.id.end(), 0u);
    nextId_ = static_cast<std::uint32_t>(n);
    solids_ = std::move(setup.solids);
    bodies_ = std::any_of(solids_.begin(), solids_.end(), [](const Solid& x) { return x.body; });
    emitters_ = std::move(setup.emitters);
    nextEmit_.resize(emitters_.size());
    for (std::size_t k = 0; k < emitters_.size(); ++k) nextEmit_[k] = emitters_[k].start_s;
    drains_ = std::move(setup.drains);
    motion_ = setup.motion;
    maxParticles_ = setup.maxParticles;
    setEffects(std::move(setup.effects));
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

void Solver::setEffects(std::vector<Effect> effects) {
    const bool pressureBefore = has(Effect::Pressure);
    effects_ = std::move(effects);
    resolveStages();
    // pressure turned back on: the fluid it left has piled up without it (8 rho0 after a quarter of a
    // second in the slosh tank), which the first step would fling; relax it toward rest first
    if (!pressureBefore && has(Effect::Pressure) && relaxFrom_ == 0.0f && steps_ > 0) relaxFrom_ = 1.0f;
    sizeArrays();
    if (has(Effect::Pressure)) {
        if (!pressure_ || pressure_->name() != methodName(params_.method)) pressure_ = stages::makePressureSolver(params_.method);
    } else {
        pressure_.reset();
    }
    configureGeometry();
}

void Solver::resolveStages() {
    // the scene elements' stages only while they have work
    stages_ = stagesFor(effects_, PlayStages{motion_.active() || shake_ || pointer_, !solids_.empty(), !emitters_.empty() || !drains_.empty()});
    runs_.assign(stageCount(), false);
    for (Stage s : stages_) runs_[stageIndex(s)] = true;
    // each running force effect has its pass; one that stops gives its arrays back
    for (std::size_t k = 0; k < forces_.size(); ++k) {
        const Effect e = effectAt(k);
        const EffectInfo& info = effectInfo(e);
        if (info.kind != EffectKind::Force || !has(e)) {
            forces_[k].reset();
        } else if (!forces_[k]) {
            forces_[k] = info.create();
            forces_[k]->resize(state_.size());
        }
        if (info.kind != EffectKind::Observer || !has(e)) observers_[k].reset();  // a stopped one costs nothing
        else if (!observers_[k]) observers_[k] = info.observe();
    }
}

void Solver::observeStep(float dt) {
    for (std::size_t k = 0; k < observers_.size(); ++k) {
        if (!observers_[k]) continue;
        ScopedTimer timer(timerOf(stageOf(effectAt(k))));
        observers_[k]->afterStep(context(), dt);
    }
}

const StepObserver* Solver::observer(Effect e) const {
    const auto k = static_cast<std::size_t>(e);
    return k < observers_.size() ? observers_[k].get() : nullptr;
}

void Solver::sizeArrays() {
    // Allocate only what the stages that run need, and give back what a stage no longer uses.
    const std::size_t n = state_.size();
    const auto keep = [n](auto& v, bool used, auto value) {
        if (!used) {
            v.clear();
            v.shrink_to_fit();
        } else if (v.size() != n) {
            v.assign(n, value);
        }
    };
    const EffectNeeds needs = runningNeeds();
    const bool pressure = has(Effect::Pressure);
    keep(state_.density, runs(Stage::Density), params_.rho0);
    keep(state_.neighbors, runs(Stage::Density), std::uint16_t{0});
    keep(state_.pressure, pressure, 0.0f);
    keep(work_->q, pressure, 0.0f);
    keep(work_->vol, needs.volumes, 0.0f);
    if (!needs.velocities) {
        keep(work_->vx, false, 0.0f);
        keep(work_->vy, false, 0.0f);
        keep(work_->vz, false, 0.0f);
    }
    for (const auto& f : forces_)
        if (f) f->resize(n);
    if (!pressure) {
        keep(work_->wallP, false, 0.0f);
        keep(work_->wallQ, false, 0.0f);
        wallFluidNb_.clear();
    }
    if (!runs(Stage::Neighbors)) {
        fluidNb_.clear();
        wallNb_.clear();
    }
    state_.mass.resize(n, particleMass_);
    state_.acceleration.resize(n, glm::vec3(0.0f));
}

EffectNeeds Solver::runningNeeds() const {
    std::vector<Effect> running;
    for (std::size_t k = 0; k < effectCount(); ++k)
        if (has(effectAt(k))) running.push_back(effectAt(k));
    return needsOf(running);
}

void Solver::configureGeometry() {
    derivedFresh_ = false;
    support_ = kernelSupport(params_.kernel, params_.h);
    particleMass_ = static_cast<float>(params_.rho0 / latticeKernelSum(params_.kernel, params_.h, params_.spacing));
    form_ = params_.neighborForm == NeighborChoice::Auto    ? chooseNeighborForm(support_, params_.spacing, params_.incompressible())
            : params_.neighborForm == NeighborChoice::Lists ? NeighborForm::Lists
                                                            : NeighborForm::Ranges;
    state_.mass.assign(state_.size(), particleMass_);
    if (runs(Stage::Neighbors)) {
        grid_ = SpatialHash(domain_.min, domain_.max, support_);
        if (params_.boundary == BoundaryMethod::Particles) {
            const int layers = params_.boundaryLayers > 0 ? params_.boundaryLayers
                                                          : defaultWallLayers(params_.kernel, params_.h, params_.spacing);
            boundary_ = std::make_unique<WallSamples>(
                makeBoxWallSamples(domain_, params_.spacing, layers, params_.kernel, params_.h, params_.rho0));
            if (!solids_.empty()) {
                // the solids' samples join the walls' in one set, assembled at every move
                wallsOnly_ = std::move(boundary_);
                boundary_ = std::make_unique<WallSamples>();
                boundary_->bounds = wallsOnly_->bounds;
                boundary_->grid = SpatialHash(wallsOnly_->bounds.min, wallsOnly_->bounds.max, support_);
                assembleBoundary();
            }
        } else {
            boundary_.reset();
        }
    } else {
        boundary_.reset();  // wall particles act only through the neighbour-based stages
    }
}

void Solver::setParams(const SolverParams& p) {
    const bool support = p.h != params_.h || p.kernel != params_.kernel || p.boundary != params_.boundary ||
                         p.boundaryLayers != params_.boundaryLayers;
    const bool geometry = support || p.rho0 != params_.rho0 || p.neighborForm != params_.neighborForm || p.method != params_.method;
    // the densest particle before the change, in its own kernel (the last step weighed it); a second
    // change before the next step keeps the first one's figure
    if (support && relaxFrom_ == 0.0f) relaxFrom_ = std::max(maxDensity_ / params_.rho0, 1.0f);
    const float spacing = params_.spacing;
    SolverParams next = p;
    next.spacing = spacing;
    if (!(next == params_)) derivedFresh_ = false;  // the EOS (B, gamma, rho0) or the cap may have changed
    const bool method = next.method != params_.method;
    params_ = next;
    if (method && has(Effect::Pressure)) {
        // switched live: the new solver starts from the current state (no reset; its first step has
        // no warm start and, for DFSPH, the divergence solve's tolerance uses the last step)
        pressure_ = stages::makePressureSolver(params_.method);
        derivedFresh_ = false;
    }
    guardScale_ = 1.0f;  // new settings: the guard's earlier cut no longer applies
    goodInARow_ = 0;
    if (geometry) configureGeometry();
}

Solver::Checkpoint Solver::checkpoint() const {
    return Checkpoint{params_,   effects_,  state_.id, state_.position, state_.velocity, solids_, time_,   steps_,
                      emitted_,  drained_,  nextId_,   nextEmit_,       shake_,          lastDt_};
}

void Solver::restore(const Checkpoint& c) {
    params_ = c.params;
    state_.id = c.id;
    state_.position = c.position;
    state_.velocity = c.velocity;
    state_.acceleration.assign(c.position.size(), glm::vec3(0.0f));
    solids_ = c.solids;
    time_ = c.time;
    steps_ = c.steps;
    emitted_ = c.emitted;
    drained_ = c.drained;
    nextId_ = c.nextId;
    nextEmit_ = c.nextEmit;
    shake_ = c.shake;
    lastDt_ = c.lastDt;
    pointer_.reset();
    failure_.clear();
    guardScale_ = 1.0f;
    goodInARow_ = 0;
    relaxFrom_ = 0.0f;
    pressure_.reset();  // no warm start from the run that failed
    setEffects(c.effects);  // the stages, the arrays, the pressure solver and the geometry of these settings
}

double Solver::stepMs() const { return std::accumulate(stageMs_.begin(), stageMs_.end(), 0.0); }

void Solver::resetTimers() {
    stageMs_.assign(stageCount(), 0.0);
    timedSteps_ = 0;
    solve_ = {};
}

void Solver::refreshDensity() {
    if (derivedFresh_ || !runs(Stage::Density)) return;
    {
        ScopedTimer timer(timerOf(Stage::Neighbors));
        sortByCell();
    }
    weigh();
}

void Solver::weigh() {
    {
        ScopedTimer timer(timerOf(Stage::Density));
        stages::Context c = context();
        const stages::DensityRange r = stages::computeDensity(c);
        maxDensity_ = r.max;
        minDensity_ = r.min;
        if (pressure_) pressure_->afterDensity(c);
    }
    derivedFresh_ = true;
}

void Solver::projectNewState(float dt, float settle) {
    if (!pressure_ || !pressure_->projects() || !runs(Stage::Density)) return;
    refreshDensity();
    {
        ScopedTimer timer(timerOf(stageOf(Effect::Pressure)));
        stages::Context c = context();
        const glm::vec3 v0 = probing_ ? state_.velocity[indexOfId(probe_.id)] : glm::vec3(0.0f);
        // Only a step cut far below the solver's own spreads the old compression's correction over a
        // longer time, the uncut step less 4 cut ones: a cut by up to 5x (the hydrostatic tank's
        // viscous limit, 2x) keeps the plain projection bit for bit, and the settle time grows from
        // there without a jump (a cut by 175x, 1,000 Pa s: 171 of its steps).
        constexpr float kPlainCut = 4.0f;
        pressure_->project(c, dt, std::max(dt, settle - kPlainCut * dt));
        if (probing_) probeSolveDv_ += state_.velocity[indexOfId(probe_.id)] - v0;
        noteSolve();
    }
    collectBodyForces(dt);  // for the bodies' next step
    if (!solids_.empty()) {
        ScopedTimer timer(timerOf(Stage::Solids));
        solidContacts_ += collideWithSolids(solids_, state_.position, state_.velocity, kSolidMargin * params_.spacing, dt, solidRoom());
    }
    clampToDomain();
    // The projected positions keep the sort and the neighbours of the drift (PBF finds its neighbours
    // once a step, at x*); their densities are weighed again for the guard, the stats and the next step.
    grid_.resync(state_.position);
    weigh();
}

void Solver::noteSolve() {
    const stages::SolveReport& r = pressure_->last();
    solve_.iterations += r.iterations;
    solve_.divergenceIterations += r.divergenceIterations;
    solve_.divergenceErrPct = r.divergenceErrPct;
    if (r.capped) ++solve_.cappedSteps;
}

stages::Context Solver::context() {
    const bool walls = boundary_ != nullptr;
    stages::Context c{params_, domain_, state_, grid_, fluidNb_, walls ? &wallNb_ : nullptr,
                      walls && has(Effect::Pressure) ? &wallFluidNb_ : nullptr, boundary_.get(), support_, particleMass_, *work_,
                      runs_};
    c.volumes = runningNeeds().volumes;
    c.pointer = pointer_ ? &*pointer_ : nullptr;
    c.frameAcceleration = -tankAcceleration(stepStart_);
    return c;
}

void Solver::step(float dt) {
    stepStart_ = time_;
    runStages(dt);
    time_ += dt;
    if (std::any_of(observers_.begin(), observers_.end(), [](const auto& o) { return o != nullptr; })) {
        refreshDensity();  // the observers read the new state's neighbours
        observeStep(dt);
    }
}

void Solver::computeForces() {
    refreshDensity();
    std::fill(state_.acceleration.begin(), state_.acceleration.end(), glm::vec3(0.0f));
    stages::Context c = context();
    probeStart();
    if (pressure_ && has(Effect::Pressure)) {
        // DFSPH's divergence-free solve: it corrects the velocities before the other forces act
        ScopedTimer timer(timerOf(stageOf(Effect::Pressure)));
        const glm::vec3 v0 = probing_ ? state_.velocity[indexOfId(probe_.id)] : glm::vec3(0.0f);
        pressure_->beforeForces(c, lastDt_);
        if (probing_) probeSolveDv_ += state_.velocity[indexOfId(probe_.id)] - v0;
    }
    // A pair term the pressure solver takes into its own loop over the pairs (WCSPH: the viscosity):
    // one read of each neighbour per step; that effect's own pass then does not run.
    PairTerm fused = PairTerm::None;
    if (pressure_ && has(Effect::Pressure))
        for (const auto& f : forces_)
            if (f && f->pairTerm(params_) != PairTerm::None && pressure_->fuses(f->pairTerm(params_))) fused = f->pairTerm(params_);
    for (Stage s : stages_) {
        const std::optional<Effect> e = effectOfStage(s);
        if (!e) continue;
        ScopedTimer timer(timerOf(s));
        if (*e == Effect::Pressure) {
            pressure_->addForces(c, fused);
        } else if (ForceEffect* f = forces_[static_cast<std::size_t>(*e)].get()) {
            if (fused == PairTerm::None || f->pairTerm(params_) != fused) f->addForces(c);
        }
    }
    probeForces();
    if (pressure_ && !pressure_->correctsVelocities() && !pressure_->projects()) collectBodyForces(lastDt_);  // WCSPH
}

void Solver::integrate(float dt) {
    const bool dfsph = pressure_ && pressure_->correctsVelocities();
    if (!dfsph && !anyImplicit()) {
        ScopedTimer timer(timerOf(Stage::Integrate));
        stages::integrate(state_, dt);
    } else {
        // v* = v + a dt; the implicit effects solve on v*; DFSPH's constant-density solve corrects it; x += v* dt
        {
            ScopedTimer timer(timerOf(Stage::Integrate));
            stages::predictVelocities(state_, dt);
        }
        solveImplicit(dt);
        if (dfsph) {
            {
                ScopedTimer timer(timerOf(stageOf(Effect::Pressure)));
                stages::Context c = context();
                const glm::vec3 v0 = probing_ ? state_.velocity[indexOfId(probe_.id)] : glm::vec3(0.0f);
                pressure_->correctVelocities(c, dt);
                if (probing_) probeSolveDv_ += state_.velocity[indexOfId(probe_.id)] - v0;
                noteSolve();
            }
            collectBodyForces(dt);
        }
        ScopedTimer timer(timerOf(Stage::Integrate));
        stages::advectPositions(state_, dt);
        if (dfsph && boundary_) stages::keepOffWalls(state_, domain_, 0.5f * params_.spacing);
    }
    moveSolids(dt);
}

void Solver::clampToDomain() {
    ScopedTimer timer(timerOf(Stage::Boundary));
    clamps_ += stages::clampToDomain(state_, params_, domain_);
}

void Solver::finishStep(float dt) {
    integrate(dt);
    clampToDomain();
    derivedFresh_ = false;
    projectNewState(dt);
    probeAfterStep(dt);
    lastDt_ = dt;
    ++steps_;
    ++timedSteps_;
}

void Solver::runStages(float dt) {
    computeForces();
    finishStep(dt);
}

void Solver::prime() {
    relaxPacking();
    refreshDensity();
}

void Solver::relaxPacking() {
    const float from = relaxFrom_;
    relaxFrom_ = 0.0f;
    if (from == 0.0f || !has(Effect::Pressure) || !runs(Stage::Density) || state_.size() == 0) return;
    refreshDensity();
    const float rho0 = params_.rho0;
    if (maxDensity_ <= kRelaxAbove * from * rho0) return;
    // With the clamp walls the relaxation borrows wall samples: the clamp let a sheet of fluid settle
    // in the wall planes, and without samples the fluid behind it pushes it back into them.
    const bool borrowed = !boundary_;
    if (borrowed) {
        boundary_ = std::make_unique<WallSamples>(makeBoxWallSamples(
            domain_, params_.spacing, defaultWallLayers(params_.kernel, params_.h, params_.spacing), params_.kernel, params_.h, rho0));
        derivedFresh_ = false;
        refreshDensity();
    }
    // A projection's shift is bounded by a fall's speed times dt (pbf.cpp): this dt leaves only its
    // bounds in spacings, so each round moves a particle at most half a spacing.
    const float fall = std::sqrt(2.0f * glm::length(params_.gravity) * (domain_.max.z - domain_.min.z)) + 1.0f;
    const float dt = params_.spacing / fall;
    const std::unique_ptr<stages::PressureSolver> pbf = stages::makePbfPressure();
    std::vector<glm::vec3> velocity;
    for (int round = 0; round < kRelaxRounds && maxDensity_ > kRelaxTo * from * rho0; ++round) {
        velocity = state_.velocity;
        stages::Context c = context();
        pbf->project(c, dt, dt);
        clampToDomain();
        state_.velocity.swap(velocity);  // positions only
        derivedFresh_ = false;
        refreshDensity();
    }
    if (borrowed) {
        boundary_.reset();
        wallNb_.clear();
        wallFluidNb_.clear();
        derivedFresh_ = false;
    }
}

void Solver::sortByCell() {
    grid_.build(state_.position);
    const auto& order = grid_.order();
    permute(state_.position, order, scratchV_);
    permute(state_.velocity, order, scratchV_);
    permute(state_.acceleration, order, scratchV_);
    permute(state_.mass, order, scratchF_);
    permute(state_.id, order, scratchU32_);
    if (pressure_) pressure_->reorder(order);
    const float* x = grid_.sortedX().data();
    const float* y = grid_.sortedY().data();
    const float* z = grid_.sortedZ().data();
    fluidNb_.build(form_, grid_, x, y, z, state_.size(), support_, true);
    if (boundary_) {
        // The wall samples lie outside the domain: fluid deeper inside than the support has none.
        // (not with solids: their samples are inside)
        const bool voidBox = solids_.empty();
        wallNb_.build(form_, boundary_->grid, x, y, z, state_.size(), support_, false, voidBox ? &domain_.min : nullptr,
                      voidBox ? &domain_.max : nullptr);
        if (has(Effect::Pressure)) {
            const std::size_t nb = boundary_->position.size();
            if (form_ == NeighborForm::Lists) wallFluidNb_.buildTranspose(wallNb_, nb);
            else
                wallFluidNb_.build(form_, grid_, boundary_->grid.sortedX().data(), boundary_->grid.sortedY().data(),
                                   boundary_->grid.sortedZ().data(), nb, support_, false);
        }
    }
}

std::size_t Solver::neighborBytes() const {
    return fluidNb_.bytes() + (boundary_ ? wallNb_.bytes() + wallFluidNb_.bytes() : 0);
}

}  // namespace sph
