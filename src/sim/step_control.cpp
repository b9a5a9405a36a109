// The step controller: Solver::advance and its blow-up guard.
//
// Design. A frame of `seconds` is cut into steps. Each step: forces of the current state (whose
// neighbours and density are already known: computed right after the previous step's clamp), the
// step length (fixed, or the tightest of the adaptive limits), integration, a health check before the
// clamp (a NaN position would be hidden on a wall by it), the clamp, the neighbour sort and density of
// the new state, and the density check. A step that fails a check is rolled back and retried with half
// the dt; a cut dt grows back after kRecoverAfter good steps; after params().maxRetries halvings in a
// row the solver stops at the last good state and says why. The controller knows nothing of how the
// forces are made (stages/, the pressure-solver seam): only what a step needs to be checked.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "sim/solver.hpp"
#include "sim/stages/context.hpp"
#include "sim/pressure/pressure_solver.hpp"
#include "sim/parallel/parallel_for.hpp"

namespace sph {

float Solver::speedBound() const {
    const float H = domain_.max.z - domain_.min.z;
    // Falling the domain's height, twice over, plus the start, a pressure wave's push (~ c) and the
    // speed the largest pressure the EOS allows can give, sqrt(2 p(cap) / rho0).
    const SolverParams& p = params_;
    const float pmax = eosPressure(p, eosCapRatio(p, H));
    // What the scene's elements and the player can add: a jet, a dragged or moving obstacle, a moving
    // tank, the mouse force's well (each at most twice: a particle may meet two of them head on).
    float play = 0.0f;
    for (const EmitterSpec& e : emitters_) play = std::max(play, e.speed);
    for (const Solid& s : solids_) {
        if (s.draggable && !s.body) play = std::max(play, kDragSpeed);
        for (std::size_t k = 1; k < s.path.size(); ++k) {
            const float span = s.path[k].time_s - s.path[k - 1].time_s;
            if (span > 0.0f) play = std::max(play, glm::length(s.path[k].position - s.path[k - 1].position) / span);
        }
    }
    play += motion_.peakSpeed() + (shake_ ? shake_->peakSpeed() : 0.0f) + (pointer_ ? pointerSpeed(*pointer_) : 0.0f);
    for (Effect e : effects_)  // the listed effects' own speeds (surface tension's capillary waves)
        if (const auto& speed = effectInfo(e).speedScale) play += speed(p);
    return 2.0f * (std::sqrt(2.0f * glm::length(p.gravity) * H) + initialMaxSpeed_ + std::sqrt(2.0f * pmax / p.rho0) + play) +
           soundSpeed(p) + 1.0f;
}

float Solver::adaptiveDt(std::string_view& limit, float* ownDt) const {
    struct Largest {
        float v2 = 0.0f, a2 = 0.0f;
    };
    const glm::vec3* vs = state_.velocity.data();
    const glm::vec3* as = state_.acceleration.data();
    const Largest top = par::reduce(
        state_.size(), par::Split::Even, 0, Largest{},
        [=](std::size_t i, Largest& m) {
            m.v2 = std::max(m.v2, glm::dot(vs[i], vs[i]));
            m.a2 = std::max(m.a2, glm::dot(as[i], as[i]));
        },
        [](Largest x, Largest y) { return Largest{std::max(x.v2, y.v2), std::max(x.a2, y.a2)}; });
    const float vmax2 = top.v2, amax2 = top.a2;
    const float h = params_.h, c = soundSpeed(params_);
    const bool incompressible = params_.incompressible() && has(Effect::Pressure);
    float dt = !incompressible ? params_.dt : params_.method == PressureMethod::Dfsph ? params_.dfsph.maxDt : params_.pbf.maxDt;
    limit = "user";
    const auto tighten = [&](float candidate, std::string_view l) {
        if (candidate < dt) {
            dt = candidate;
            limit = l;
        }
    };
    if (!std::isfinite(vmax2) || !std::isfinite(amax2)) return 0.0f;  // the caller treats it as a failed step
    // each running effect's own limit (the explicit viscosity's), registry order
    const auto effectLimits = [&] {
        for (std::size_t k = 0; k < effectCount(); ++k) {
            const EffectInfo& info = effectInfo(effectAt(k));
            if (info.stepLimit && has(effectAt(k))) tighten(info.stepLimit->dt(params_), info.stepLimit->name);
        }
    };
    if (incompressible) {
        // DFSPH and PBF: no sound speed; no particle may move more than lambda spacings in a step
        // (the non-pressure acceleration included, so the step is bounded from rest too).
        const float lambda = params_.method == PressureMethod::Dfsph ? params_.dfsph.cfl : params_.pbf.cfl;
        tighten(stages::displacementStep(lambda, params_.spacing, std::sqrt(vmax2), std::sqrt(amax2)), "cfl");
        if (ownDt) *ownDt = dt;
        effectLimits();
        return dt;
    }
    if (has(Effect::Pressure)) tighten(params_.cfl * h / (c + std::sqrt(vmax2)), "cfl");
    if (ownDt) *ownDt = dt;
    effectLimits();
    if (amax2 > 0.0f) tighten(0.25f * std::sqrt(h / std::sqrt(amax2)), "force");
    return dt;
}

std::string Solver::checkHealth(float& vmax2) const {
    const float bound = speedBound(), bound2 = bound * bound;
    const std::size_t n = state_.size();
    struct Health {
        int bad = 0;
        float v2 = 0.0f;
    };
    const glm::vec3* xs = state_.position.data();
    const glm::vec3* vs = state_.velocity.data();
    const Health health = par::reduce(
        n, par::Split::Even, 0, Health{},
        [=](std::size_t i, Health& h) {
            const glm::vec3 x = xs[i], v = vs[i];
            const float v2 = glm::dot(v, v);
            if (!(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) && std::isfinite(v2))) ++h.bad;
            else h.v2 = std::max(h.v2, v2);
        },
        [](Health x, Health y) { return Health{x.bad + y.bad, std::max(x.v2, y.v2)}; });
    const int bad = health.bad;
    vmax2 = health.v2;
    char b[160];
    if (bad) {
        std::snprintf(b, sizeof b, "%d particle(s) got a non-finite position or velocity", bad);
        return b;
    }
    if (vmax2 > bound2) {
        std::snprintf(b, sizeof b, "a particle reached %.3g m/s, above the bound of %.3g m/s", std::sqrt(vmax2), bound);
        return b;
    }
    return "";
}

void Solver::saveState() {
    savedPosition_.assign(state_.position.begin(), state_.position.end());
    savedVelocity_.assign(state_.velocity.begin(), state_.velocity.end());
    savedId_.assign(state_.id.begin(), state_.id.end());
    savedSolids_.resize(solids_.size());
    for (std::size_t k = 0; k < solids_.size(); ++k)
        savedSolids_[k] = {solids_[k].position,   solids_[k].velocity,   solids_[k].angularVelocity,
                           solids_[k].fluidForce, solids_[k].fluidTorque, solids_[k].orientation};
}

void Solver::restoreState() {
    // Ids, positions and velocities are the state; the rest is derived at the next step (masses are equal).
    state_.position.assign(savedPosition_.begin(), savedPosition_.end());
    state_.velocity.assign(savedVelocity_.begin(), savedVelocity_.end());
    state_.id.assign(savedId_.begin(), savedId_.end());
    derivedFresh_ = false;
    if (pressure_) pressure_->forget();  // a warm start from the failed step would be in its order
    if (!solids_.empty()) {
        for (std::size_t k = 0; k < solids_.size(); ++k) {
            const SolidMotion& m = savedSolids_[k];
            solids_[k].position = m.position;
            solids_[k].velocity = m.velocity;
            solids_[k].angularVelocity = m.angularVelocity;
            solids_[k].orientation = m.orientation;
            solids_[k].fluidForce = m.force;
            solids_[k].fluidTorque = m.torque;
        }
        assembleBoundary();
    }
}

float Solver::densityBound(float before) const {
    const float cap = eosCapRatio(params_, domain_.max.z - domain_.min.z) * params_.rho0;
    return (1.0f + kDensityJump) * std::max(cap, before);
}

std::string Solver::checkDensity(float before) const {
    if (!runs(Stage::Density) || state_.size() == 0) return "";
    if (!(minDensity_ > 0.0f) || !std::isfinite(maxDensity_)) return "a density became non-finite or non-positive";
    const float bound = densityBound(before);
    if (maxDensity_ > bound) {
        char b[200];
        std::snprintf(b, sizeof b, "a density reached %.4g kg/m^3 (%.3g rho0) in one step, above the bound of %.4g kg/m^3",
                      maxDensity_, maxDensity_ / params_.rho0, bound);
        return b;
    }
    return "";
}

int Solver::advance(double seconds, const std::atomic<bool>* interrupt) {
    interrupted_ = false;
    if (seconds <= 0.0 || failed()) return 0;
    relaxPacking();
    runSources(seconds);
    if (shake_ && shake_->over(time_)) {
        shake_.reset();
        resolveStages();
    }
    if (steps_ == 0) {
        float v2 = 0.0f;
        for (const glm::vec3& v : state_.velocity) v2 = std::max(v2, glm::dot(v, v));
        initialMaxSpeed_ = std::sqrt(v2);
    }
    report_ = {};
    report_.soundSpeed = soundSpeed(params_);
    report_.dtMin = std::numeric_limits<float>::infinity();
    // Fixed dt: the fewest equal steps no longer than dt (1e-9 keeps an exact multiple from taking an
    // extra step to rounding); the plan holds unless the guard halves a step.
    const int planned = std::max(1, static_cast<int>(std::ceil(seconds / params_.dt - 1e-9)));
    const float plannedDt = static_cast<float>(seconds / planned);
    double remaining = seconds;
    float& scale = guardScale_;  // the guard's cut of dt (kept across frames), recovering slowly
    int inARow = 0;
    int& goodInARow = goodInARow_;
    // DFSPH and PBF always take their own CFL step (solver_params.hpp): never a fixed plan
    const bool adaptive = params_.adaptiveDt || (params_.incompressible() && has(Effect::Pressure));
    bool onPlan = !adaptive && scale == 1.0f;
    // On the plan: exactly `planned` steps (float dt rounding must not add one). Off it: until the frame is done.
    while (onPlan ? report_.steps < planned : remaining > 1e-9 * seconds) {
        if (interrupt && report_.steps > 0 && interrupt->load(std::memory_order_relaxed)) {
            interrupted_ = true;
            break;
        }
        stepStart_ = time_ + (seconds - remaining);
        saveState();
        computeForces();
        std::string_view limit = "user";
        float own = 0.0f;  // the step without the effects' limits and the guard's cut (PBF's settle time)
        float dt = onPlan ? plannedDt : (adaptive ? adaptiveDt(limit, &own) : params_.dt) * scale;
        bool last = false;
        if (!(dt > kMinDt)) {
            failure_ = dt > 0.0f ? "the time step fell below 1e-9 s (forces too large for any step)"
                                 : "the forces became non-finite (an acceleration of inf or NaN)";
            restoreState();
            break;
        }
        if (!onPlan) {
            // Equal steps over what is left of the frame, so it ends exactly (the last one takes the
            // float rounding of the others: no extra sliver of a step).
            const int n = static_cast<int>(std::clamp(std::ceil(remaining / dt - 1e-9), 1.0, 1e9));
            dt = static_cast<float>(remaining / n);
            last = n == 1;
            // the same equal split for the uncut step (equal to dt when nothing cut it)
            if (own > 0.0f) own = static_cast<float>(remaining / std::clamp(std::ceil(remaining / own - 1e-9), 1.0, 1e9));
        }
        // The health check comes between integration and the wall clamp: the clamp would put a NaN
        // position on a wall and hide it.
        integrate(dt);
        float vmax2 = 0.0f;  // of the new state: for the report's CFL number
        const float densityBefore = maxDensity_;
        std::string bad = checkHealth(vmax2);
        if (bad.empty()) {
            clampToDomain();
            derivedFresh_ = false;
            // The new state's neighbours and density: checked here, used by the next step's forces.
            refreshDensity();
            projectNewState(dt, own);  // PBF's constraint projection (nothing for the other solvers)
            if (pressure_ && pressure_->projects()) bad = checkHealth(vmax2);
            if (bad.empty()) bad = checkDensity(densityBefore);
        }
        if (bad.empty()) {
            ++steps_;
            ++timedSteps_;
            probeAfterStep(dt);
            observeStep(dt);
        } else {
            restoreState();
            ++retries_;
            ++report_.retries;
            if (++inARow > params_.maxRetries) {
                char b[256];
                if (params_.maxRetries == 0)
                    std::snprintf(b, sizeof b, "%s at dt = %.3g s (solver.max_retries = 0: no retry)", bad.c_str(), dt);
                else
                    std::snprintf(b, sizeof b, "%s; %d retries with half the step each, down to dt = %.3g s, did not help",
                                  bad.c_str(), params_.maxRetries, dt);
                failure_ = b;
                break;
            }
            onPlan = false;  // the rest of the frame is sized from what is left
            goodInARow = 0;
            scale *= 0.5f;
            if (!adaptive) scale = std::min(scale, dt / params_.dt * 0.5f);
            continue;
        }
        inARow = 0;
        lastDt_ = dt;
        // A cut step grows back slowly: doubling after every good step made a too-long fixed dt fail
        // every other step (half the work thrown away, speeds riding just under the bound).
        if (scale < 1.0f && ++goodInARow >= kRecoverAfter) {
            scale = std::min(1.0f, scale * 2.0f);
            goodInARow = 0;
        }
        remaining = last ? 0.0 : remaining - dt;
        ++report_.steps;
        report_.dtMin = std::min(report_.dtMin, dt);
        report_.dtMax = std::max(report_.dtMax, dt);
        report_.limit = limit;
        // WCSPH: the acoustic CFL number; DFSPH, PBF: spacings the fastest particle moved in the step
        report_.cflNumber = params_.incompressible() ? dt * std::sqrt(vmax2) / params_.spacing
                                                     : dt * (report_.soundSpeed + std::sqrt(vmax2)) / params_.h;
    }
    if (report_.steps == 0) report_.dtMin = 0.0f;
    // exactly: frame k ends at k / fps, whatever rounding the float steps had (or where the guard stopped)
    time_ += failed() || interrupted_ ? seconds - remaining : seconds;
    return report_.steps;
}

bool Solver::anyImplicit() const {
    return std::any_of(forces_.begin(), forces_.end(), [&](const auto& f) { return f && f->implicit(params_); });
}

void Solver::solveImplicit(float dt) {
    for (std::size_t k = 0; k < forces_.size(); ++k) {
        ForceEffect* f = forces_[k].get();
        if (!f || !f->implicit(params_)) continue;
        stages::ScopedTimer timer(timerOf(stageOf(effectAt(k))));
        stages::Context c = context();
        f->solveVelocities(c, dt);
    }
}

}  // namespace sph
