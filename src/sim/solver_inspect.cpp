// The inspector's records (Solver::inspect): the followed particle's state and neighbours at the start
// of a step, each force term from the step's own passes, and its state after the step. Nothing runs
// while no particle is followed.
#include <algorithm>
#include <cmath>

#include "sim/pressure/pressure_solver.hpp"
#include "sim/solver.hpp"
#include "sim/stages/context.hpp"

namespace sph {

std::size_t Solver::indexOfId(std::uint32_t id) const {
    const auto it = std::find(state_.id.begin(), state_.id.end(), id);
    return static_cast<std::size_t>(it - state_.id.begin());
}

void Solver::inspect(std::optional<std::uint32_t> id) {
    inspectId_ = id;
    inspection_.reset();
    if (!id) return;
    // its state and neighbours now, before a step has been taken with it followed
    probeStart();
    if (probing_) {
        probe_.time_s = time_;
        inspection_ = probe_;
    }
    probing_ = false;
}

void Solver::probeStart() {
    probing_ = false;
    if (!inspectId_) return;
    const std::size_t i = indexOfId(*inspectId_);
    if (i >= state_.size()) {
        inspection_.reset();  // drained
        return;
    }
    probing_ = true;
    probeSolveDv_ = glm::vec3(0.0f);
    Inspection& p = probe_;
    p = Inspection{};
    p.id = *inspectId_;
    p.time_s = stepStart_;
    p.position = state_.position[i];
    p.velocity = state_.velocity[i];
    p.positionAfter = p.position;
    p.velocityAfter = p.velocity;
    if (!state_.density.empty() && derivedFresh_) p.density = state_.density[i];
    if (!state_.pressure.empty() && derivedFresh_ && params_.method == PressureMethod::Wcsph) p.pressure = state_.pressure[i];
    p.pressureFromSolve = pressure_ && has(Effect::Pressure) && params_.method != PressureMethod::Wcsph;
    if (!runs(Stage::Neighbors) || !derivedFresh_) return;
    // the neighbours as the passes see them: the sorted coordinates, within the support
    const float* x = grid_.sortedX().data();
    const float* y = grid_.sortedY().data();
    const float* z = grid_.sortedZ().data();
    const float s2 = support_ * support_;
    std::vector<std::pair<float, std::uint32_t>> found;
    fluidNb_.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
        for (std::uint32_t n = b; n < e; ++n) {
            const auto j = static_cast<std::uint32_t>(spanIndex<decltype(exact)>(idx, n));
            const float dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
            const float r2 = dx * dx + dy * dy + dz * dz;
            if (j != i && r2 < s2) found.emplace_back(std::sqrt(r2), state_.id[j]);
        }
    });
    std::sort(found.begin(), found.end());
    for (const auto& [r, id] : found) {
        p.neighbors.push_back(id);
        p.distances.push_back(r);
    }
    if (boundary_) {
        const float* wx = boundary_->grid.sortedX().data();
        const float* wy = boundary_->grid.sortedY().data();
        const float* wz = boundary_->grid.sortedZ().data();
        wallNb_.visit(i, [&](auto exact, const std::uint32_t* idx, std::uint32_t b, std::uint32_t e) {
            for (std::uint32_t n = b; n < e; ++n) {
                const auto j = static_cast<std::uint32_t>(spanIndex<decltype(exact)>(idx, n));
                const float dx = x[i] - wx[j], dy = y[i] - wy[j], dz = z[i] - wz[j];
                if (dx * dx + dy * dy + dz * dz < s2) ++p.wallNeighbors;
            }
        });
    }
}

void Solver::probeForces() {
    if (!probing_) return;
    const std::size_t i = indexOfId(probe_.id);
    stages::Context c = context();
    ForceTerms& t = probe_.terms;
    t.effects.assign(effectCount(), glm::vec3(0.0f));
    glm::vec3 fluid(0.0f), walls(0.0f);
    if (pressure_ && has(Effect::Pressure) && pressure_->pressureTerms(c, i, fluid, walls)) {
        t.pressure = fluid;
        t.walls = walls;
    }
    for (std::size_t k = 0; k < forces_.size(); ++k)
        if (forces_[k]) t.effects[k] = forces_[k]->termOf(c, i);
    probe_.acceleration = state_.acceleration[i];
}

void Solver::probeAfterStep(float dt) {
    if (!probing_) return;
    const std::size_t i = indexOfId(probe_.id);
    probing_ = false;
    if (i >= state_.size()) return;
    probe_.dt = dt;
    probe_.positionAfter = state_.position[i];
    probe_.velocityAfter = state_.velocity[i];
    if (probe_.pressureFromSolve) {
        // the solves act on v: their change of v over the step is the pressure's acceleration, and the
        // solver's own acceleration is the particle's whole change of v
        probe_.terms.pressure = probeSolveDv_ / dt;
        probe_.acceleration = (probe_.velocityAfter - probe_.velocity) / dt;
    }
    inspection_ = probe_;
}

}  // namespace sph
