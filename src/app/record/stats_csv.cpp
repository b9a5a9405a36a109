#include "app/record/stats_csv.hpp"

#include <algorithm>

#include "sim/effects/foam.hpp"

namespace sph::app {

namespace {

std::string optional(const std::optional<double>& v) {
    if (!v) return "";  // not computed by this scene's stages
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", *v);
    return b;
}

}  // namespace

StatsCsv::StatsCsv(std::FILE* f, const Solver& solver, bool color, bool surface)
    : f_(f), color_(color), surface_(surface), stages_(solver.stages()), bodies_(0) {
    std::fprintf(f_,
                 "frame,time_s,steps,dt_s,particles,neighbors_avg,density_err_avg_pct,density_err_max_pct,"
                 "kinetic_energy_J,max_speed_mps,mean_height_m,clamps,ms_step");
    for (Stage s : solver.stages()) std::fprintf(f_, ",ms_%s", std::string(stageName(s)).c_str());
    std::fprintf(f_, ",dt_limit,dt_min_s,sound_speed_mps,cfl_number,retries");
    if (color_) std::fprintf(f_, ",color,color_min,color_max");
    if (surface_) std::fprintf(f_, ",triangles,ms_surface_field,ms_surface_mesh");
    // appended with the pressure solvers (the columns above keep their places)
    std::fprintf(f_,
                 ",compression_avg_pct,compression_max_pct,method,solver_iterations,divergence_iterations,"
                 "divergence_err_pct,solver_capped_steps");
    // appended with play (the columns above keep their places): totals since the start, the mouse
    // force of the frame, and each body's centre
    std::fprintf(f_, ",emitted,drained,solid_contacts,pointer");
    for (const Solid& b : solver.solids())
        if (b.body) std::fprintf(f_, ",body%zu_x_m,body%zu_y_m,body%zu_z_m", bodies_, bodies_, bodies_), ++bodies_;
    // appended with the foam effect: its diffuse particles at the frame's end, by kind (0 without it)
    std::fprintf(f_, ",spray,foam,bubbles");
    // appended with viscosity.method = "implicit": its solve in the frame's last step (0 for the explicit method)
    std::fprintf(f_, ",visc_iterations,visc_residual");
    std::fprintf(f_, "\n");
}
void StatsCsv::setSurface(const Snapshot& s) {
    char b[96];
    std::snprintf(b, sizeof b, ",%zu,%.4f,%.4f", s.mesh.triangleCount(), s.surfaceTimings.fieldMs, s.surfaceTimings.meshMs);
    surfaceCells_ = b;
}
void StatsCsv::setColor(const Snapshot& s) {
    char b[96];
    std::snprintf(b, sizeof b, ",%s,%.6g,%.6g", std::string(colorQuantityName(s.quantity)).c_str(), s.rangeMin, s.rangeMax);
    colorCells_ = b;
}
bool StatsCsv::row(int frame, double time, int steps, const Solver& solver, const FrameStats* known) {
    const FrameStats st = known ? *known : measure(solver);
    const int n = std::max(1, solver.timedSteps());
    const double dt = steps > 0 ? (time - lastTime_) / steps : 0.0;
    std::fprintf(f_, "%d,%.6f,%d,%.6g,%zu,%s,%s,%s,%.6g,%.6g,%.6g,%llu,%.4f", frame, time, steps, dt, st.particles,
                 optional(st.neighborsAvg).c_str(), optional(st.densityErrAvgPct).c_str(), optional(st.densityErrMaxPct).c_str(),
                 st.kineticEnergyJ, st.maxSpeedMps, st.meanHeightM, static_cast<unsigned long long>(solver.clampCount()),
                 steps > 0 ? solver.stepMs() / n : 0.0);
    // the header's stages (the mouse force's external stage comes and goes; its time is in ms_step)
    for (Stage s : stages_) std::fprintf(f_, ",%.4f", steps > 0 ? solver.stageMs(s) / n : 0.0);
    const StepReport& r = solver.report();
    std::fprintf(f_, ",%s,%.6g,%.6g,%.4f,%llu", steps > 0 ? std::string(r.limit).c_str() : "", steps > 0 ? r.dtMin : 0.0,
                 soundSpeed(solver.params()), steps > 0 ? r.cflNumber : 0.0, static_cast<unsigned long long>(solver.retryCount()));
    if (color_) std::fputs(colorCells_.c_str(), f_);
    if (surface_) std::fputs(surfaceCells_.c_str(), f_);
    const Solver::SolveTotals& t = solver.solveTotals();
    const bool dfsph = solver.params().method == PressureMethod::Dfsph && solver.has(Effect::Pressure);
    std::fprintf(f_, ",%s,%s,%s,%.4g,%.4g,%s,%d", optional(st.compressionAvgPct).c_str(), optional(st.compressionMaxPct).c_str(),
                 std::string(methodName(solver.params().method)).c_str(), steps > 0 ? static_cast<double>(t.iterations) / n : 0.0,
                 steps > 0 ? static_cast<double>(t.divergenceIterations) / n : 0.0,
                 dfsph && steps > 0 ? optional(static_cast<double>(t.divergenceErrPct)).c_str() : "", t.cappedSteps);
    const auto& ptr = solver.pointer();
    std::fprintf(f_, ",%llu,%llu,%llu,%s", static_cast<unsigned long long>(solver.emittedCount()),
                 static_cast<unsigned long long>(solver.drainedCount()), static_cast<unsigned long long>(solver.solidContacts()),
                 !ptr                    ? ""
                 : ptr->strength >= 0.0f ? "push"
                                         : "pull");
    std::size_t k = 0;
    for (const Solid& b : solver.solids())
        if (b.body && k++ < bodies_) std::fprintf(f_, ",%.5f,%.5f,%.5f", b.position.x, b.position.y, b.position.z);
    const auto* foam = dynamic_cast<const FoamEffect*>(solver.observer(Effect::Foam));
    std::fprintf(f_, ",%zu,%zu,%zu", foam ? foam->system().count(DiffuseKind::Spray) : 0u,
                 foam ? foam->system().count(DiffuseKind::Foam) : 0u, foam ? foam->system().count(DiffuseKind::Bubble) : 0u);
    const ForceEffect* viscosity = solver.forceEffect(Effect::Viscosity);
    const ForceEffect::SolveReport visc = viscosity && viscosity->implicit(solver.params()) ? viscosity->lastSolve() : ForceEffect::SolveReport{};
    std::fprintf(f_, ",%d,%.3g", visc.iterations, static_cast<double>(visc.residual));
    std::fprintf(f_, "\n");
    lastTime_ = time;
    return std::fflush(f_) == 0 && !std::ferror(f_);
}

}  // namespace sph::app
