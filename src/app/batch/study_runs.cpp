// The accuracy study's runs: one sweep per knob on its reference scene, each run measuring an error
// against an analytic or published value and what it cost in wall and CPU time (study.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numeric>
#include <stdexcept>

#include <omp.h>

#include "app/batch/study.hpp"
#include "app/batch/study_internal.hpp"
#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "sim/validation/dam_break_reference.hpp"
#include "surface/color_field.hpp"
#include "surface/mesh.hpp"

namespace fs = std::filesystem;

namespace sph::app {

using namespace sph::surface;

namespace {

std::string num(double v) { return studyNumber(v); }

/// What one run of the (narrowed) hydrostatic tank measured, averaged over its last frames.
struct TankResult {
    double bottomErrPct = 0.0;    ///< mean density of the deepest 10 % of the particles, % above rho0
    double pressureErrPct = 0.0;  ///< RMS of layer pressure - rho0 g (H - z), % of rho0 g H
    double msPerSimS = 0.0, cpuMsPerSimS = 0.0;
    long long steps = 0;
    std::size_t particles = 0;
    unsigned long long retries = 0;
    bool failed = false;
    double maxSpeed = 0.0;  ///< m/s, over every frame of the run
    double compressionPct = 0.0;  ///< average compression over the averaged frames, %
};

TankResult runTank(const StudyPlan& plan, const fs::path& assets, const std::vector<std::string>& sets) {
    std::vector<std::string> all = plan.tankOverrides;
    all.insert(all.end(), sets.begin(), sets.end());
    const Scene scene = loadScene(assets / "scenes" / "hydrostatic.toml", all);
    Solver s(scene.setup());
    const int frames = std::max(1, static_cast<int>(std::lround(plan.settleS * 60.0)));
    const int averaged = std::clamp(static_cast<int>(std::lround(plan.averageS * 60.0)), 1, frames);
    const double rho0 = s.params().rho0, g = std::abs(s.params().gravity.z), H = plan.tankDepthM;
    TankResult r;
    r.particles = s.state().size();
    double wallMs = 0.0, cpuMs = 0.0;
    int sampled = 0;
    for (int f = 1; f <= frames && !s.failed(); ++f) {
        const Stopwatch t;
        s.advance(1.0 / 60.0);
        wallMs += t.wallMs();
        cpuMs += t.cpuMs();
        const FrameStats fs = measure(s);
        r.maxSpeed = std::max(r.maxSpeed, fs.maxSpeedMps);
        if (f <= frames - averaged) continue;
        r.compressionPct += fs.compressionAvgPct.value_or(0.0);
        const ParticleState& st = s.state();
        const std::size_t n = st.size();
        std::vector<std::size_t> byZ(n);
        std::iota(byZ.begin(), byZ.end(), std::size_t{0});
        std::sort(byZ.begin(), byZ.end(), [&](std::size_t a, std::size_t b) {
            return st.position[a].z < st.position[b].z || (st.position[a].z == st.position[b].z && st.id[a] < st.id[b]);
        });
        const std::size_t deepest = std::max<std::size_t>(1, n / 10);
        double rho = 0.0;
        for (std::size_t k = 0; k < deepest; ++k) rho += st.density[byZ[k]];
        r.bottomErrPct += 100.0 * std::abs(rho / static_cast<double>(deepest) / rho0 - 1.0);
        // Ten layers of equal particle count; the top one (the free surface's kernel deficit) is left out.
        const int layers = 10;
        const std::size_t per = n / layers;
        double sum2 = 0.0;
        for (int L = 0; L + 1 < layers; ++L) {
            double z = 0.0, p = 0.0;
            for (std::size_t k = L * per; k < (L + 1) * per; ++k) {
                z += st.position[byZ[k]].z;
                p += st.pressure[byZ[k]];
            }
            z /= static_cast<double>(per);
            p /= static_cast<double>(per);
            const double e = (p - rho0 * g * (H - z)) / (rho0 * g * H);
            sum2 += e * e;
        }
        r.pressureErrPct += 100.0 * std::sqrt(sum2 / (layers - 1));
        ++sampled;
    }
    if (sampled > 0) {
        r.compressionPct /= sampled;
        r.bottomErrPct /= sampled;
        r.pressureErrPct /= sampled;
    }
    r.failed = s.failed();
    r.retries = s.retryCount();
    r.steps = static_cast<long long>(s.stepCount());
    r.msPerSimS = s.time() > 0.0 ? wallMs / s.time() : 0.0;
    r.cpuMsPerSimS = s.time() > 0.0 ? cpuMs / s.time() : 0.0;
    return r;
}

StudyRow tankRow(const std::string& study, const std::string& parameter, const std::string& value, const TankResult& t,
                 bool pressureError) {
    StudyRow row;
    row.study = study;
    row.scene = "hydrostatic (narrowed tank)";
    row.parameter = parameter;
    row.value = value;
    row.errorName = pressureError ? "pressure error" : "bottom density error";
    row.error = pressureError ? t.pressureErrPct : t.bottomErrPct;
    row.msPerSimS = t.msPerSimS;
    row.cpuMsPerSimS = t.cpuMsPerSimS;
    row.steps = t.steps;
    row.particles = t.particles;
    row.stable = !t.failed && t.retries == 0;
    row.retries = t.retries;
    row.maxSpeedMps = t.maxSpeed;
    return row;
}

/// A ball of lattice particles (radius R, spacing s) around the origin.
std::vector<glm::vec3> latticeBall(float R, float s) {
    std::vector<glm::vec3> p;
    const int n = static_cast<int>(std::ceil(R / s));
    for (int k = -n; k <= n; ++k)
        for (int j = -n; j <= n; ++j)
            for (int i = -n; i <= n; ++i) {
                const glm::vec3 x(i * s, j * s, k * s);
                if (x.x * x.x + x.y * x.y + x.z * x.z <= R * R) p.push_back(x);
            }
    return p;
}


/// Adds each row of a sweep to the study's list (with the thread count) and reports it.

/// Stiffness with the step it implies: B buys density accuracy (compression ~ rho0 g H / (gamma B)),
/// the CFL limit lambda h / c with c = sqrt(gamma B / rho0) charges for it. Then a fixed dt at the scene's
/// B: below the stability limit a shorter step buys nothing. Then the kernel at equal h (the Mueller set
/// reaches h, the cubic spline 2h: an eighth of the neighbours) and the boundary: the lecture's clamp
/// against wall particles (Akinci mass + Adami pressure).
void tankSweeps(const StudyPlan& plan, const fs::path& assets, const RowSink& add) {
    for (double B : plan.stiffness)
        add(tankRow("stiffness", "solver.B", num(B), runTank(plan, assets, {"B=" + num(B), "dt=0.01", "solver.adaptive_dt=true"}), false));
    for (double dt : plan.dts)
        add(tankRow("dt", "solver.dt", num(dt), runTank(plan, assets, {"dt=" + num(dt), "solver.adaptive_dt=false"}), false));
    if (plan.kernels)
        for (const char* k : {"cubic_spline", "muller"})
            add(tankRow("kernel", "solver.kernel", k, runTank(plan, assets, {std::string("kernel=") + k}), true));
    if (plan.boundaries)
        for (const char* b : {"clamp", "particles"})
            add(tankRow("boundary", "boundary.method", b, runTank(plan, assets, {std::string("boundary=") + b}), true));
}

/// A dam-break run's row: its cost and stability (the caller fills in what it measured).
StudyRow damBreakRow(const Solver& s, const Stopwatch& t) {
    const double ms = t.wallMs(), cpu = t.cpuMs();
    StudyRow row;
    row.scene = "dam_break";
    row.msPerSimS = s.time() > 0.0 ? ms / s.time() : 0.0;
    row.cpuMsPerSimS = s.time() > 0.0 ? cpu / s.time() : 0.0;
    row.steps = static_cast<long long>(s.stepCount());
    row.particles = s.state().size();
    row.stable = !s.failed() && s.retryCount() == 0;
    row.retries = s.retryCount();
    return row;
}

/// Resolution on the dam break against Martin & Moyce.
void spacingSweep(const StudyPlan& plan, const fs::path& assets, const RowSink& add) {
    if (plan.spacings.empty()) return;
    const std::vector<SurgePoint> measured = readSurgeFront(assets / "reference" / "martin_moyce_1952_surge_front.csv");
    for (double sp : plan.spacings) {
        const Scene scene = loadScene(assets / "scenes" / "dam_break.toml", {"spacing=" + num(sp), "h=" + num(1.2 * sp)});
        Solver s(scene.setup());
        const Stopwatch t;
        const SurgeComparison c = compareSurgeFront(s, measured, 0.2, plan.damBreakTMax);
        StudyRow row = damBreakRow(s, t);
        row.study = "spacing";
        row.parameter = "particles.spacing";
        row.value = num(sp);
        row.errorName = "surge-front error";
        row.error = 100.0 * c.rmsRelError;
        add(row);
    }
}

/// The pressure solvers: each method's accuracy knob, on the tank (at rest: compression against time)
/// and on the dam break (compression and the surge front against Martin & Moyce).
void solverSweep(const StudyPlan& plan, const fs::path& assets, const RowSink& add) {
    struct Knob {
        std::string method, parameter, value;
        std::vector<std::string> sets;
    };
    std::vector<Knob> knobs;
    for (double B : plan.wcsphStiffness)
        knobs.push_back({"wcsph", "solver.B", num(B), {"method=wcsph", "B=" + num(B), "dt=0.01", "solver.adaptive_dt=true"}});
    for (double t : plan.dfsphTolerancePct)
        knobs.push_back({"dfsph", "dfsph.tolerance_pct", num(t), {"method=dfsph", "dfsph.tolerance_pct=" + num(t)}});
    for (int it : plan.pbfIterations)
        knobs.push_back({"pbf", "pbf.iterations", std::to_string(it), {"method=pbf", "pbf.iterations=" + std::to_string(it)}});
    if (knobs.empty()) return;
    const std::vector<SurgePoint> measured = readSurgeFront(assets / "reference" / "martin_moyce_1952_surge_front.csv");
    for (const Knob& k : knobs) {
        const TankResult t = runTank(plan, assets, k.sets);
        StudyRow row = tankRow("pressure_solver", k.parameter, k.value, t, false);
        row.method = k.method;
        row.errorName = "average compression";
        row.error = t.compressionPct;
        row.compressionPct = t.compressionPct;
        add(row);
    }
    for (const Knob& k : knobs) {
        std::vector<std::string> sets = k.sets;
        sets.push_back("spacing=" + num(plan.solverDamBreakSpacing));
        sets.push_back("h=" + num(1.2 * plan.solverDamBreakSpacing));
        const Scene scene = loadScene(assets / "scenes" / "dam_break.toml", sets);
        Solver s(scene.setup());
        const Stopwatch t;
        double compression = 0.0;
        int frames = 0;
        // frames of 1/120 s: no method's own step is cut by the sampling
        const SurgeComparison c = compareSurgeFront(s, measured, 0.2, plan.damBreakTMax, 0.175, 1.0 / 120.0, [&] {
            compression += measure(s).compressionAvgPct.value_or(0.0);
            ++frames;
        });
        StudyRow row = damBreakRow(s, t);
        row.study = "pressure_solver";
        row.parameter = k.parameter;
        row.value = k.value;
        row.method = k.method;
        row.errorName = "average compression";
        row.compressionPct = frames ? compression / frames : 0.0;
        row.error = row.compressionPct;
        row.surgeErrPct = 100.0 * c.rmsRelError;
        add(row);
    }
}

/// Marching-cubes step on a lattice ball: volume against N s^3 (the surface issue's measure).
void surfaceSweep(const StudyPlan& plan, const RowSink& add) {
    if (plan.surfaceSteps.empty()) return;
    const float spacing = 0.01f, h = 1.3f * spacing;
    const std::vector<glm::vec3> ball = latticeBall(plan.ballRadiusM, spacing);
    const double exact = static_cast<double>(ball.size()) * spacing * spacing * spacing;
    for (double f : plan.surfaceSteps) {
        SurfaceParams sp;
        sp.step_m = static_cast<float>(f * h);
        sp.smoothing_m = spacing;
        sp.particleVolume_m3 = spacing * spacing * spacing;
        ScalarGrid grid;
        Mesh mesh;
        std::vector<double> ms, cpu;
        for (int rep = 0; rep < 5; ++rep) {  // median of 5
            const Stopwatch t;
            reconstructSurface(ball, sp, grid, mesh);
            ms.push_back(t.wallMs());
            cpu.push_back(t.cpuMs());
        }
        std::sort(ms.begin(), ms.end());
        std::sort(cpu.begin(), cpu.end());
        StudyRow row;
        row.study = "surface_step";
        row.scene = "lattice ball, R = " + num(plan.ballRadiusM) + " m";
        row.parameter = "surface step / h";
        row.value = num(f);
        row.errorName = "volume error";
        row.error = 100.0 * std::abs(enclosedVolume(mesh) / exact - 1.0);
        row.msPerSimS = 60.0 * ms[ms.size() / 2];
        row.cpuMsPerSimS = 60.0 * cpu[cpu.size() / 2];
        row.steps = 5;
        row.particles = ball.size();
        add(row);
    }
}

}  // namespace

StudyPlan studyPlan(const std::string& size) {
    StudyPlan p;
    if (size == "tiny") {
        // Seconds: a 6 x 6 x 10 tank, short runs, two values per knob.
        p.settleS = 0.2;
        p.averageS = 0.05;
        p.tankOverrides = {"domain.max=[0.06, 0.06, 0.15]", "fluid.0.max=[0.06, 0.06, 0.1]"};
        p.tankDepthM = 0.1;
        p.stiffness = {1e3, 1e5};
        p.dts = {1.6e-3, 2e-4, 5e-5};
        p.spacings = {0.02, 0.014};
        p.damBreakTMax = 1.0;
        p.surfaceSteps = {1.0, 0.25};
        p.ballRadiusM = 0.05f;
        p.wcsphStiffness = {1e3, 1e5};
        p.dfsphTolerancePct = {1.0, 0.01};
        p.pbfIterations = {2, 16};
        p.solverDamBreakSpacing = 0.02;
        p.rayleighSpacings = {0.025, 0.0167};
        p.rayleighS = 1.3;
        p.viscosityMus = {10.0, 100.0};
        return p;
    }
    // The shipped tank narrowed to 0.1 x 0.1 m (10 x 10 x 20 = 2,000 particles), depth 0.2 m.
    p.tankOverrides = {"domain.max=[0.1, 0.1, 0.3]", "fluid.0.max=[0.1, 0.1, 0.2]"};
    p.tankDepthM = 0.2;
    p.surfaceSteps = {1.0, 0.5, 0.25, 0.125};
    if (size == "quick") {
        p.settleS = 0.5;
        p.averageS = 0.1;
        p.stiffness = {1e3, 1e4, 1e5, 1e6};
        p.dts = {1.6e-3, 8e-4, 4e-4, 2e-4, 1e-4, 5e-5};
        p.spacings = {0.02, 0.014, 0.01};
        p.wcsphStiffness = {1e3, 1e4, 1e5, 1e6};
        p.dfsphTolerancePct = {1.0, 0.1, 0.01};
        p.pbfIterations = {2, 4, 8, 16};
        p.rayleighSpacings = {0.02, 0.0143, 0.01};
        p.viscosityMus = {1.0, 10.0, 100.0};
        return p;
    }
    if (size != "full") throw std::invalid_argument("unknown study size " + size + "; allowed: tiny, quick, full");
    p.settleS = 1.0;
    p.averageS = 0.2;
    p.stiffness = {1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6};
    p.dts = {3.2e-3, 1.6e-3, 8e-4, 4e-4, 2e-4, 1e-4, 5e-5, 2.5e-5};
    p.spacings = {0.02, 0.014, 0.01, 0.007};
    p.surfaceSteps = {2.0, 1.0, 0.5, 0.25, 0.125};
    p.wcsphStiffness = {1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6};
    p.dfsphTolerancePct = {1.0, 0.3, 0.1, 0.03, 0.01};
    p.pbfIterations = {2, 4, 8, 16, 32};
    p.solverDamBreakSpacing = 0.01;
    p.rayleighSpacings = {0.02, 0.0143, 0.01, 0.0077};
    p.rayleighS = 3.0;
    p.viscosityMus = {0.3, 1.0, 3.0, 10.0, 30.0, 100.0};
    return p;
}

std::string studyNumber(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

std::vector<StudyRow> runAccuracyStudy(const StudyPlan& plan, const fs::path& assets, const std::function<void(const StudyRow&)>& progress) {
    std::vector<StudyRow> rows;
    const RowSink add{rows, progress, omp_get_max_threads()};
    tankSweeps(plan, assets, add);
    spacingSweep(plan, assets, add);
    solverSweep(plan, assets, add);
    surfaceSweep(plan, add);
    effectSweeps(plan, add);
    return rows;
}

}  // namespace sph::app
