#include "app/record/inspect_csv.hpp"

#include <string>
#include <vector>

namespace sph::app {

namespace {

/// The force effects in registry order: inspect.csv's effect columns.
std::vector<Effect> forceEffects() {
    std::vector<Effect> v;
    for (std::size_t k = 0; k < effectCount(); ++k)
        if (effectInfo(effectAt(k)).kind == EffectKind::Force) v.push_back(effectAt(k));
    return v;
}
/// The force effects inspect.csv began with (viscosity, gravity, external) stand before a_sum; effects
/// registered after them are appended after pressure_from_solve, so every earlier column keeps its place.
constexpr std::size_t kEffectsBeforeSum = 3;

}  // namespace

/// DIR/inspect.csv (--inspect): one row per frame with the inspected particle of the frame's last step.
void writeInspectHeader(std::FILE* f) {
    std::fprintf(f, "frame,time_s,id,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,density,pressure_pa,neighbors,wall_neighbors");
    const auto term = [f](std::string_view t) {
        const std::string n(t);
        std::fprintf(f, ",a_%s_x,a_%s_y,a_%s_z", n.c_str(), n.c_str(), n.c_str());
    };
    const std::vector<Effect> effects = forceEffects();
    term("pressure");
    term("walls");
    for (std::size_t k = 0; k < effects.size() && k < kEffectsBeforeSum; ++k) term(effectName(effects[k]));
    term("sum");
    term("solver");
    std::fprintf(f, ",pressure_from_solve");
    for (std::size_t k = kEffectsBeforeSum; k < effects.size(); ++k) term(effectName(effects[k]));
    std::fprintf(f, "\n");
}

bool writeInspectRow(std::FILE* f, int frame, const Solver& solver) {
    const std::optional<Inspection>& in = solver.inspection();
    const std::vector<Effect> effects = forceEffects();
    if (!in) {
        // gone (drained): the frame, its time and empty cells
        const std::size_t columns = 13 + 3 * (effects.size() + 4) + 1;
        std::fprintf(f, "%d,%.6f%s\n", frame, solver.time(), std::string(columns - 2, ',').c_str());
        return std::fflush(f) == 0 && !std::ferror(f);
    }
    std::fprintf(f, "%d,%.6f,%u,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.7g,%.7g,%zu,%zu", frame, in->time_s, in->id, in->position.x, in->position.y,
                 in->position.z, in->velocity.x, in->velocity.y, in->velocity.z, in->density, in->pressure, in->neighbors.size(),
                 in->wallNeighbors);
    const auto term = [f](glm::vec3 a) { std::fprintf(f, ",%.6g,%.6g,%.6g", a.x, a.y, a.z); };
    const ForceTerms& t = in->terms;
    term(t.pressure);
    term(t.walls);
    for (std::size_t k = 0; k < effects.size() && k < kEffectsBeforeSum; ++k) term(t.effect(effects[k]));
    term(t.sum());
    term(in->acceleration);
    std::fprintf(f, ",%d", in->pressureFromSolve ? 1 : 0);
    for (std::size_t k = kEffectsBeforeSum; k < effects.size(); ++k) term(t.effect(effects[k]));
    std::fprintf(f, "\n");
    return std::fflush(f) == 0 && !std::ferror(f);
}

}  // namespace sph::app
