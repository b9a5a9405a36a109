// The solver's play side: the scene's solids (their wall samples, their motion and the fluid's force on
// the bodies), the player's mouse force, shake and drags, the moving tank, and the sources.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sim/pressure/pressure_solver.hpp"
#include "sim/solver.hpp"
#include "sim/stages/context.hpp"

namespace sph {

using stages::ScopedTimer;

void Solver::assembleBoundary() {
    if (!wallsOnly_ || !boundary_) return;
    const WallSamples& w = *wallsOnly_;
    WallSamples& b = *boundary_;
    std::vector<glm::vec3> pts(w.position.begin(), w.position.end());
    std::vector<float> psi(w.psi.begin(), w.psi.end());
    std::vector<glm::vec3> vel(pts.size(), glm::vec3(0.0f));
    std::vector<std::int32_t> owner(pts.size(), -1);
    bool moving = false;
    for (std::size_t k = 0; k < solids_.size(); ++k) {
        const Solid& s = solids_[k];
        const glm::mat3 R = glm::mat3_cast(s.orientation);
        for (const glm::vec3& local : s.samples) {
            const glm::vec3 x = s.position + R * local;
            if (!b.bounds.contains(x)) continue;  // a solid partly outside the walls' box
            pts.push_back(x);
            psi.push_back(particleMass_);  // the sampling continues the fluid's lattice (solids.hpp)
            const glm::vec3 v = s.pointVelocity(x);
            moving = moving || v != glm::vec3(0.0f);
            vel.push_back(v);
            owner.push_back(static_cast<std::int32_t>(k));
        }
    }
    b.grid.build(pts);
    const auto& order = b.grid.order();
    const std::size_t n = pts.size();
    b.position.resize(n);
    b.psi.resize(n);
    b.owner.resize(n);
    b.vx.resize(moving ? n : 0);
    b.vy.resize(moving ? n : 0);
    b.vz.resize(moving ? n : 0);
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t o = order[k];
        b.position[k] = pts[o];
        b.psi[k] = psi[o];
        b.owner[k] = owner[o];
        if (moving) {
            b.vx[k] = vel[o].x;
            b.vy[k] = vel[o].y;
            b.vz[k] = vel[o].z;
        }
    }
    derivedFresh_ = false;
}

void Solver::moveSolids(float dt) {
    if (solids_.empty()) return;
    ScopedTimer timer(timerOf(Stage::Solids));
    bool moved = moveObstacles(solids_, stepStart_, dt);
    if (bodies_) {
        const glm::vec3 g = (has(Effect::Gravity) ? params_.gravity : glm::vec3(0.0f)) - tankAcceleration(stepStart_);
        const Box room = solidRoom();
        const glm::vec3 m(kSolidMargin * params_.spacing * 1.02f);
        integrateBodies(solids_, g, Box{room.min + m, room.max - m}, dt, params_.rho0, std::max(glm::length(params_.gravity), 1.0f));
        moved = true;
    }
    if (moved) assembleBoundary();
    solidContacts_ += collideWithSolids(solids_, state_.position, state_.velocity, kSolidMargin * params_.spacing, dt, solidRoom());
}

Box Solver::solidRoom() const {
    // where the walls let fluid be: half a spacing off them with wall particles (keepOffWalls), the box
    const glm::vec3 m(boundary_ ? 0.51f * params_.spacing : 0.0f);
    return Box{domain_.min + m, domain_.max - m};
}

void Solver::collectBodyForces(float dt) {
    if (!bodies_ || !pressure_ || !boundary_) return;
    ScopedTimer timer(timerOf(Stage::Solids));
    stages::Context c = context();
    pressure_->couplingCoefficients(c, dt, couplingCoef_, couplingQ_);
    stages::collectBodyForces(c, couplingCoef_, couplingQ_.empty() ? nullptr : couplingQ_.data(), solids_, sampleForce_,
                              [&](std::vector<glm::vec3>& force) {
                                  for (const auto& f : forces_)
                                      if (f) f->addWallReactions(c, force);
                              });
}

void Solver::setPointer(std::optional<PointerForce> p) {
    const bool was = pointer_.has_value();
    if (p) {
        const float l = glm::length(p->direction);
        if (!(l > 0.0f) || !std::isfinite(l) || !(p->radius_m > 0.0f) || !std::isfinite(p->strength)) p.reset();
        else p->direction /= l;
    }
    pointer_ = p;
    if (was != pointer_.has_value()) resolveStages();
}

void Solver::shake(Shake s) {
    s.start_s = time_;
    shake_ = s;
    resolveStages();
}

glm::vec3 Solver::tankAcceleration(double t) const {
    glm::vec3 a = motion_.acceleration(t);
    if (shake_) a += shake_->acceleration(t);
    return a;
}

glm::vec3 Solver::tankOffset() const {
    glm::vec3 d = motion_.displacement(time_);
    if (shake_) d += shake_->displacement(time_);
    return d;
}

bool Solver::dragObstacle(std::size_t index, glm::vec3 target) {
    if (index >= solids_.size() || solids_[index].body || !solids_[index].draggable || !solids_[index].path.empty()) return false;
    solids_[index].dragTarget = glm::clamp(target, domain_.min, domain_.max);  // its centre stays in the tank
    return true;
}

void Solver::releaseObstacle(std::size_t index) {
    if (index < solids_.size()) solids_[index].dragTarget.reset();
}

void Solver::runSources(double seconds) {
    if (emitters_.empty() && drains_.empty()) return;
    ScopedTimer timer(timerOf(Stage::Sources));
    const std::size_t before = state_.size();
    if (!drains_.empty()) {
        std::size_t keep = 0;
        for (std::size_t i = 0; i < state_.size(); ++i) {
            const glm::vec3 x = state_.position[i];
            const bool out = std::any_of(drains_.begin(), drains_.end(), [&](const DrainSpec& d) { return d.box.contains(x); });
            if (out) continue;
            state_.position[keep] = x;
            state_.velocity[keep] = state_.velocity[i];
            state_.id[keep] = state_.id[i];
            ++keep;
        }
        drained_ += state_.size() - keep;
        state_.position.resize(keep);
        state_.velocity.resize(keep);
        state_.id.resize(keep);
    }
    const double end = time_ + seconds;
    for (std::size_t k = 0; k < emitters_.size(); ++k) {
        const EmitterSpec& e = emitters_[k];
        const std::vector<glm::vec3> disc = nozzleDisc(e, params_.spacing);
        const double interval = emitInterval(e, disc.size(), params_.spacing);
        const glm::vec3 dir = glm::normalize(e.direction);
        while (nextEmit_[k] < end && nextEmit_[k] < e.stop_s) {
            if (state_.size() + disc.size() > maxParticles_) {
                ++budgetStops_;
                nextEmit_[k] += interval;
                continue;
            }
            // a disc due later in the frame starts upstream, where it would be had it left the nozzle
            // on time: the spacing between discs stays one spacing
            const float early = static_cast<float>(std::max(0.0, nextEmit_[k] - time_));
            const glm::vec3 origin = e.position - dir * (e.speed * early);
            for (const glm::vec3& o : disc) {
                state_.position.push_back(origin + o);
                state_.velocity.push_back(dir * e.speed);
                state_.id.push_back(nextId_++);
            }
            emitted_ += disc.size();
            nextEmit_[k] += interval;
        }
    }
    if (state_.size() != before) {
        sizeArrays();
        derivedFresh_ = false;
        if (pressure_) pressure_->forget();
    }
}

}  // namespace sph
