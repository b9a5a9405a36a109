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

#include "sim/stages/context.hpp"
#include "sim/stages/pressure_solver.hpp"

namespace sph {

using stages::ScopedTimer;
using stages::withKernel;

namespace {

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
    scratch.resize(v.size());
    const std::size_t n = v.size();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) scratch[k] = v[order[k]];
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
    const std::size_t n = setup.positions.size();
    state_.position = std::move(setup.positions);
    state_.velocity = std::move(setup.velocities);
    state_.velocity.resize(n, glm::vec3(0.0f));
    state_.acceleration.assign(n, glm::vec3(0.0f));
    state_.id.resize(n);
    std::iota(state_.id.begin(), state_.id.end(), 0u);
    setEffects(std::move(setup.effects));
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

void Solver::setEffects(std::vector<Effect> effects) {
    effects_ = std::move(effects);
    stages_ = stagesFor(effects_);
    runs_.fill(false);
    for (Stage s : stages_) runs_[static_cast<std::size_t>(s)] = true;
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
    keep(state_.density, runs(Stage::Density), params_.rho0);
    keep(state_.neighbors, runs(Stage::Density), std::uint16_t{0});
    keep(state_.pressure, runs(Stage::Pressure), 0.0f);
    keep(work_->q, runs(Stage::Pressure), 0.0f);
    keep(work_->vol, runs(Stage::Viscosity), 0.0f);
    if (!runs(Stage::Viscosity) && !runs(Stage::Pressure)) {
        keep(work_->vx, false, 0.0f);
        keep(work_->vy, false, 0.0f);
        keep(work_->vz, false, 0.0f);
    }
    if (!runs(Stage::Pressure)) {
        keep(work_->wallP, false, 0.0f);
        keep(work_->wallQ, false, 0.0f);
        wallFluidNb_.clear();
    }
    if (!runs(Stage::Neighbors)) {
        fluidNb_.clear();
        wallNb_.clear();
    }
    if (runs(Stage::Pressure)) {
        if (!pressure_ || pressure_->name() != methodName(params_.method)) pressure_ = stages::makePressureSolver(params_.method);
    } else {
        pressure_.reset();
    }
    configureGeometry();
}

bool Solver::has(Effect e) const { return std::find(effects_.begin(), effects_.end(), e) != effects_.end(); }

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
            boundary_ = std::make_unique<BoundaryParticles>(
                makeBoxBoundary(domain_, params_.spacing, layers, params_.kernel, params_.h, params_.rho0));
        } else {
            boundary_.reset();
        }
    } else {
        boundary_.reset();  // wall particles act only through the neighbour-based stages
    }
}

void Solver::setParams(const SolverParams& p) {
    const bool geometry = p.h != params_.h || p.kernel != params_.kernel || p.boundary != params_.boundary ||
                          p.boundaryLayers != params_.boundaryLayers || p.rho0 != params_.rho0 ||
                          p.neighborForm != params_.neighborForm || p.method != params_.method;
    const float spacing = params_.spacing;
    SolverParams next = p;
    next.spacing = spacing;
    if (!(next == params_)) derivedFresh_ = false;  // the EOS (B, gamma, rho0) or the cap may have changed
    const bool method = next.method != params_.method;
    params_ = next;
    if (method && runs(Stage::Pressure)) {
        // switched live: the new solver starts from the current state (no reset; its first step has
        // no warm start and, for DFSPH, the divergence solve's tolerance uses the last step)
        pressure_ = stages::makePressureSolver(params_.method);
        derivedFresh_ = false;
    }
    guardScale_ = 1.0f;  // new settings: the guard's earlier cut no longer applies
    goodInARow_ = 0;
    if (geometry) configureGeometry();
}

double Solver::stepMs() const { return std::accumulate(stageMs_.begin(), stageMs_.end(), 0.0); }

void Solver::resetTimers() {
    stageMs_.fill(0.0);
    timedSteps_ = 0;
    solve_ = {};
}

void Solver::refreshDensity() {
    if (derivedFresh_ || !runs(Stage::Density)) return;
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Neighbors)]);
        sortByCell();
    }
    weigh();
}

void Solver::weigh() {
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Density)]);
        stages::Context c = context();
        const stages::DensityRange r = stages::computeDensity(c);
        maxDensity_ = r.max;
        minDensity_ = r.min;
        if (pressure_) pressure_->afterDensity(c);
    }
    derivedFresh_ = true;
}

void Solver::projectNewState(float dt) {
    if (!pressure_ || !pressure_->projects() || !runs(Stage::Density)) return;
    refreshDensity();
    {
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Pressure)]);
        stages::Context c = context();
        pressure_->project(c, dt);
        noteSolve();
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
    return stages::Context{params_, domain_, state_, grid_, fluidNb_, walls ? &wallNb_ : nullptr,
                           walls && runs(Stage::Pressure) ? &wallFluidNb_ : nullptr, boundary_.get(), support_, particleMass_, *work_,
                           runs_};
}

bool stages::Context::has(Effect e) const {
    // each effect runs as exactly one stage of its own
    switch (e) {
        case Effect::Gravity: return runs(Stage::Gravity);
        case Effect::Pressure: return runs(Stage::Pressure);
        case Effect::Viscosity: return runs(Stage::Viscosity);
    }
    return false;
}

void Solver::step(float dt) {
    runStages(dt);
    time_ += dt;
}

void Solver::computeForces() {
    refreshDensity();
    std::fill(state_.acceleration.begin(), state_.acceleration.end(), glm::vec3(0.0f));
    stages::Context c = context();
    if (pressure_ && runs(Stage::Pressure)) {
        // DFSPH's divergence-free solve: it corrects the velocities before the other forces act
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Pressure)]);
        pressure_->beforeForces(c, lastDt_);
    }
    // WCSPH takes the viscous term into its loop over the pairs: one read of each neighbour per step.
    const bool fused = pressure_ && runs(Stage::Viscosity) && pressure_->fusesViscosity();
    for (Stage s : stages_) {
        if (s == Stage::Integrate || s == Stage::Boundary || s == Stage::Neighbors || s == Stage::Density) continue;
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(s)]);
        switch (s) {
            case Stage::Pressure: pressure_->addForces(c, fused); break;
            case Stage::Viscosity:
                if (!fused) stages::addViscosity(c);
                break;
            case Stage::Gravity: stages::addGravity(c); break;
            default: break;
        }
    }
}

void Solver::integrate(float dt) {
    if (pressure_ && pressure_->correctsVelocities()) {
        // DFSPH: v* = v + a dt, the constant-density solve corrects v*, then x += v* dt
        {
            ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Integrate)]);
            stages::predictVelocities(state_, dt);
        }
        {
            ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Pressure)]);
            stages::Context c = context();
            pressure_->correctVelocities(c, dt);
            noteSolve();
        }
        ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Integrate)]);
        stages::advectPositions(state_, dt);
        if (boundary_) stages::keepOffWalls(state_, domain_, 0.5f * params_.spacing);
        return;
    }
    ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Integrate)]);
    stages::integrate(state_, dt);
}

void Solver::clampToDomain() {
    ScopedTimer timer(stageMs_[static_cast<std::size_t>(Stage::Boundary)]);
    clamps_ += stages::clampToDomain(state_, params_, domain_);
}

void Solver::finishStep(float dt) {
    integrate(dt);
    clampToDomain();
    derivedFresh_ = false;
    projectNewState(dt);
    lastDt_ = dt;
    ++steps_;
    ++timedSteps_;
}

void Solver::runStages(float dt) {
    computeForces();
    finishStep(dt);
}

void Solver::prime() { refreshDensity(); }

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
        wallNb_.build(form_, boundary_->grid, x, y, z, state_.size(), support_, false, &domain_.min, &domain_.max);
        if (runs(Stage::Pressure)) {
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
