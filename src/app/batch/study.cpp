#include "app/batch/study.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "app/cli/cli_failure.hpp"
#include <omp.h>

#include "app/runtime/assets.hpp"
#include "app/record/frame_recorder.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/validation/dam_break_reference.hpp"
#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"
#include "surface/color_field.hpp"
#include "surface/mesh.hpp"

namespace fs = std::filesystem;


namespace sph::app {

using namespace sph::surface;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// CPU time of the whole process (all its threads), ms.
double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// Wall time and the process's CPU time since it was made: the study reports both; the CPU time
/// does not count what another program on the machine takes of the cores (wall time does).
struct Stopwatch {
    Clock::time_point wall0 = Clock::now();
    double cpu0 = processCpuMs();
    [[nodiscard]] double wallMs() const { return msSince(wall0); }
    [[nodiscard]] double cpuMs() const { return processCpuMs() - cpu0; }
};

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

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
    return p;
}

std::vector<StudyRow> runAccuracyStudy(const StudyPlan& plan, const fs::path& assets,
                                       const std::function<void(const StudyRow&)>& progress) {
    std::vector<StudyRow> rows;
    const int threads = omp_get_max_threads();
    const auto add = [&](StudyRow row) {
        row.threads = threads;
        rows.push_back(row);
        if (progress) progress(rows.back());
    };
    // Stiffness with the step it implies: B buys density accuracy (compression ~ rho0 g H / (gamma B)),
    // the CFL limit lambda h / c with c = sqrt(gamma B / rho0) charges for it.
    for (double B : plan.stiffness)
        add(tankRow("stiffness", "solver.B", num(B), runTank(plan, assets, {"B=" + num(B), "dt=0.01", "solver.adaptive_dt=true"}), false));
    // Fixed dt at the scene's B: below the stability limit a shorter step buys nothing.
    for (double dt : plan.dts)
        add(tankRow("dt", "solver.dt", num(dt), runTank(plan, assets, {"dt=" + num(dt), "solver.adaptive_dt=false"}), false));
    // Kernel at equal h (the Mueller set reaches h, the cubic spline 2h: an eighth of the neighbours).
    if (plan.kernels)
        for (const char* k : {"cubic_spline", "muller"})
            add(tankRow("kernel", "solver.kernel", k, runTank(plan, assets, {std::string("kernel=") + k}), true));
    // Boundary: the lecture's clamp against wall particles (Akinci mass + Adami pressure).
    if (plan.boundaries)
        for (const char* b : {"clamp", "particles"})
            add(tankRow("boundary", "boundary.method", b, runTank(plan, assets, {std::string("boundary=") + b}), true));
    // Resolution on the dam break against Martin & Moyce.
    if (!plan.spacings.empty()) {
        const std::vector<SurgePoint> measured = readSurgeFront(assets / "reference" / "martin_moyce_1952_surge_front.csv");
        for (double sp : plan.spacings) {
            const Scene scene = loadScene(assets / "scenes" / "dam_break.toml", {"spacing=" + num(sp), "h=" + num(1.2 * sp)});
            Solver s(scene.setup());
            const Stopwatch t;
            const SurgeComparison c = compareSurgeFront(s, measured, 0.2, plan.damBreakTMax);
            const double ms = t.wallMs(), cpu = t.cpuMs();
            StudyRow row;
            row.study = "spacing";
            row.scene = "dam_break";
            row.parameter = "particles.spacing";
            row.value = num(sp);
            row.errorName = "surge-front error";
            row.error = 100.0 * c.rmsRelError;
            row.msPerSimS = s.time() > 0.0 ? ms / s.time() : 0.0;
            row.cpuMsPerSimS = s.time() > 0.0 ? cpu / s.time() : 0.0;
            row.steps = static_cast<long long>(s.stepCount());
            row.particles = s.state().size();
            row.stable = !s.failed() && s.retryCount() == 0;
            row.retries = s.retryCount();
            add(row);
        }
    }
    // The pressure solvers: each method's accuracy knob, on the tank (at rest: compression against
    // time) and on the dam break (compression and the surge front against Martin & Moyce).
    {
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
        const std::vector<SurgePoint> measured =
            knobs.empty() ? std::vector<SurgePoint>{} : readSurgeFront(assets / "reference" / "martin_moyce_1952_surge_front.csv");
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
            const double ms = t.wallMs(), cpu = t.cpuMs();
            StudyRow row;
            row.study = "pressure_solver";
            row.scene = "dam_break";
            row.parameter = k.parameter;
            row.value = k.value;
            row.method = k.method;
            row.errorName = "average compression";
            row.compressionPct = frames ? compression / frames : 0.0;
            row.error = row.compressionPct;
            row.surgeErrPct = 100.0 * c.rmsRelError;
            row.msPerSimS = s.time() > 0.0 ? ms / s.time() : 0.0;
            row.cpuMsPerSimS = s.time() > 0.0 ? cpu / s.time() : 0.0;
            row.steps = static_cast<long long>(s.stepCount());
            row.particles = s.state().size();
            row.stable = !s.failed() && s.retryCount() == 0;
            row.retries = s.retryCount();
            add(row);
        }
    }
    // Marching-cubes step on a lattice ball: volume against N s^3 (the surface issue's measure).
    if (!plan.surfaceSteps.empty()) {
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
    return rows;
}

std::string studyCsv(const std::vector<StudyRow>& rows) {
    std::ostringstream o;
    o << "study,scene,parameter,value,error_measure,error_pct,wall_ms_per_sim_s,steps,particles,threads,stable,retries,max_speed_mps,"
         "method,compression_avg_pct,surge_err_pct,cpu_ms_per_sim_s\n";
    char b[128], v[32];
    for (const StudyRow& r : rows) {
        std::snprintf(b, sizeof b, "%.6g,%.6g,", r.error, r.msPerSimS);
        v[0] = '\0';  // empty where the sweep does not measure it
        if (std::isfinite(r.maxSpeedMps)) std::snprintf(v, sizeof v, "%.4g", r.maxSpeedMps);
        o << r.study << ",\"" << r.scene << "\"," << r.parameter << "," << r.value << ",\"" << r.errorName << "\"," << b << r.steps << ","
          << r.particles << "," << r.threads << "," << (r.stable ? 1 : 0) << "," << r.retries << "," << v << "," << r.method << ",";
        if (std::isfinite(r.compressionPct)) o << num(r.compressionPct);
        o << ",";
        if (std::isfinite(r.surgeErrPct)) o << num(r.surgeErrPct);
        std::snprintf(b, sizeof b, ",%.6g\n", r.cpuMsPerSimS);
        o << b;
    }
    return o.str();
}

namespace {

/// The rows of one sweep, in plan order.
std::vector<const StudyRow*> sweep(const std::vector<StudyRow>& rows, const std::string& study) {
    std::vector<const StudyRow*> out;
    for (const StudyRow& r : rows)
        if (r.study == study) out.push_back(&r);
    return out;
}

std::string pct(double v) {
    char b[32];
    std::snprintf(b, sizeof b, v >= 10.0 ? "%.0f %%" : (v >= 1.0 ? "%.1f %%" : "%.2g %%"), v);
    return b;
}

std::string times(double v) {
    char b[32];
    std::snprintf(b, sizeof b, v >= 10.0 ? "x%.0f" : "x%.1f", v);
    return b;
}

std::string cost(double msPerSimS) {
    char b[48];
    if (msPerSimS >= 1000.0) std::snprintf(b, sizeof b, "%.3g s", msPerSimS / 1000.0);
    else std::snprintf(b, sizeof b, "%.3g ms", msPerSimS);
    return b;
}

/// "from A to B the error falls E1 -> E2 and the time rises xC: halving the error costs xK in time".
std::string tradeSentence(const StudyRow& a, const StudyRow& b, const std::string& knob) {
    std::ostringstream o;
    const double costRatio = b.msPerSimS / std::max(a.msPerSimS, 1e-9);
    o << knob << " " << a.value << " -> " << b.value << ": " << a.errorName << " " << pct(a.error) << " -> " << pct(b.error)
      << ", time per simulated second " << cost(a.msPerSimS) << " -> " << cost(b.msPerSimS) << " (" << times(costRatio) << ")";
    if (!a.stable && b.stable) {
        o << ": the extra time buys a stable run (" << a.value << " blew up).";
    } else if (b.error < 0.75 * a.error && b.error > 0.0) {
        const double k = std::log(costRatio) / std::log(a.error / b.error);
        o << ": halving the error costs " << times(std::pow(2.0, k)) << " in time.";
    } else {
        o << (b.error < a.error ? ": the extra time buys little accuracy." : ": the extra time buys no accuracy.");
    }
    return o.str();
}

/// A method's wall time per simulated second at average compression c, interpolated log-log between
/// its two runs that bracket c; NaN when c is outside what its runs reached.
double costAtCompression(const std::vector<const StudyRow*>& runs, double c) {
    std::vector<std::pair<double, double>> pts;  // (compression, cost)
    for (const StudyRow* r : runs)
        if (r->stable && r->compressionPct > 0.0 && r->msPerSimS > 0.0) pts.emplace_back(r->compressionPct, r->msPerSimS);
    std::sort(pts.begin(), pts.end());
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        const auto [c0, t0] = pts[k];
        const auto [c1, t1] = pts[k + 1];
        if (c < c0 || c > c1) continue;
        if (c1 == c0) return std::min(t0, t1);
        const double w = std::log(c / c0) / std::log(c1 / c0);
        return std::exp(std::log(t0) + w * (std::log(t1) - std::log(t0)));
    }
    if (pts.size() == 1 && std::abs(pts[0].first - c) <= 1e-12) return pts[0].second;
    return std::numeric_limits<double>::quiet_NaN();
}

/// "at 0.1 % average compression DFSPH costs x12 less time than WCSPH (...)" for the runs of one scene.
std::string solverComparison(const std::vector<const StudyRow*>& runs, const std::string& method, const std::string& against) {
    std::vector<const StudyRow*> a, b;
    for (const StudyRow* r : runs) {
        if (r->method == method) a.push_back(r);
        if (r->method == against) b.push_back(r);
    }
    const auto range = [](const std::vector<const StudyRow*>& v, double& lo, double& hi) {
        lo = 1e300;
        hi = 0.0;
        for (const StudyRow* r : v)
            if (r->stable && r->compressionPct > 0.0) {
                lo = std::min(lo, r->compressionPct);
                hi = std::max(hi, r->compressionPct);
            }
        return hi > 0.0;
    };
    double alo, ahi, blo, bhi;
    if (!range(a, alo, ahi) || !range(b, blo, bhi)) return "";
    const double lo = std::max(alo, blo), hi = std::min(ahi, bhi);
    if (lo > hi) {
        char t[256];
        std::snprintf(t, sizeof t, "%s and %s reach no common compression (%s: %s .. %s, %s: %s .. %s)", method.c_str(), against.c_str(),
                      method.c_str(), pct(alo).c_str(), pct(ahi).c_str(), against.c_str(), pct(blo).c_str(), pct(bhi).c_str());
        return t;
    }
    // the most accurate level both reach, or 0.1 % when both span it
    const double c = (lo <= 0.1 && 0.1 <= hi) ? 0.1 : lo;
    const double ta = costAtCompression(a, c), tb = costAtCompression(b, c);
    if (!std::isfinite(ta) || !std::isfinite(tb)) return "";
    std::string up = method;
    for (char& ch : up) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::string upb = against;
    for (char& ch : upb) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::ostringstream o;
    o << "at " << pct(c) << " average compression " << up << " costs " << (ta <= tb ? times(tb / ta) + " less" : times(ta / tb) + " more")
      << " time than " << upb << " (" << cost(ta) << " against " << cost(tb) << " per simulated second, interpolated between runs)";
    return o.str();
}

}  // namespace

std::string studySummary(const std::vector<StudyRow>& rows) {
    std::ostringstream o;
    const auto numeric = [&](const std::string& study, const std::string& title, const std::string& knob) {
        const auto r = sweep(rows, study);
        if (r.size() < 2) return;
        o << title << ":\n";
        for (std::size_t k = 0; k + 1 < r.size(); ++k) o << "  " << tradeSentence(*r[k], *r[k + 1], knob) << "\n";
        for (const StudyRow* x : r)
            if (!x->stable) {
                o << "  " << knob << " = " << x->value << " was not stable: the blow-up guard retried " << x->retries << " step(s)";
                if (std::isfinite(x->maxSpeedMps)) {
                    char b[64];
                    std::snprintf(b, sizeof b, "; the fastest particle reached %.3g m/s", x->maxSpeedMps);
                    o << b;
                }
                o << ".\n";
            }
    };
    const auto pair = [&](const std::string& study, const std::string& title) {
        const auto r = sweep(rows, study);
        if (r.size() < 2) return;
        o << title << ":\n";
        for (const StudyRow* x : r)
            o << "  " << x->value << ": " << x->errorName << " " << pct(x->error) << " at " << cost(x->msPerSimS) << " per simulated second\n";
        const bool cheaperFirst = r[0]->msPerSimS <= r[1]->msPerSimS;
        o << "  " << tradeSentence(cheaperFirst ? *r[0] : *r[1], cheaperFirst ? *r[1] : *r[0], r[0]->parameter) << "\n";
    };
    o << "Errors, in %: bottom density error = mean density of the deepest tenth of the tank's particles above rho0;\n"
         "pressure error = RMS over nine layers of (p - rho0 g (H - z)) / (rho0 g H); surge-front error = RMS of\n"
         "(Z_sim - Z) / Z over Martin & Moyce's points; volume error = |V_mesh / (N s^3) - 1|. Time: wall ms per\n"
         "simulated second (surface: 60 reconstructions).\n\n";
    numeric("stiffness", "Stiffness B, hydrostatic tank, adaptive dt", "B (Pa)");
    numeric("dt", "Fixed time step at B = 1e5 Pa, hydrostatic tank", "dt (s)");
    numeric("spacing", "Particle spacing, dam break against Martin & Moyce (1952)", "spacing (m)");
    pair("kernel", "Kernel at equal h, hydrostatic tank");
    pair("boundary", "Boundary method, hydrostatic tank");
    numeric("surface_step", "Marching-cubes grid step (fractions of h), lattice ball", "step/h");
    const auto solvers = sweep(rows, "pressure_solver");
    for (const char* scene : {"hydrostatic (narrowed tank)", "dam_break"}) {
        std::vector<const StudyRow*> runs;
        for (const StudyRow* r : solvers)
            if (r->scene == scene) runs.push_back(r);
        if (runs.empty()) continue;
        o << "Pressure solver, " << scene << " (average compression against time; each method's accuracy knob):\n";
        for (const StudyRow* r : runs) {
            o << "  " << r->method << " " << r->parameter << " = " << r->value << ": compression " << pct(r->compressionPct) << " at "
              << cost(r->msPerSimS) << " per simulated second";
            if (std::isfinite(r->surgeErrPct)) o << ", surge-front error " << pct(r->surgeErrPct);
            if (!r->stable) o << " (not stable: " << r->retries << " retries)";
            o << "\n";
        }
        for (const char* m : {"dfsph", "pbf"}) {
            const std::string line = solverComparison(runs, m, "wcsph");
            if (!line.empty()) o << "  " << line << ".\n";
        }
    }
    return o.str();
}

std::string studyGnuplot(const std::vector<StudyRow>& rows) {
    struct Panel {
        const char* study;
        const char* title;
        bool logError;
    };
    const Panel panels[] = {
        {"stiffness", "Stiffness B (labels: Pa), hydrostatic tank", true},
        {"dt", "Fixed dt at B = 1e5 Pa (labels: s; x = unstable)", true},
        {"spacing", "Spacing on the dam break (labels: m)", false},
        {"kernel", "Kernel at equal h, hydrostatic tank", false},
        {"boundary", "Boundary method, hydrostatic tank", false},
        {"surface_step", "Marching-cubes step (labels: fraction of h)", true},
    };
    std::ostringstream o;
    o << "# Drawn by sphdemo study accuracy from study.csv (gnuplot " << "5)\n"
      << "set datafile separator ','\nset grid\nset logscale x\nset key off\nset xlabel 'wall time per simulated second (ms)'\n"
      << "set style line 1 lc rgb '#1f77b4' lw 2 pt 7 ps 1.2\nset style line 2 lc rgb '#d62728' pt 2 ps 2 lw 2\n";
    const auto plot = [&](const Panel& p) {
        const auto r = sweep(rows, p.study);
        if (r.empty()) return;
        o << "set title '" << p.title << "'\nset ylabel '" << r[0]->errorName << " (%)'\n" << (p.logError ? "set logscale y\nset yrange [*:*]\n" : "unset logscale y\nset yrange [0:*]\n");
        const std::string sel = "(strcol(1) eq '" + std::string(p.study) + "' ? $7 : 1/0)";
        o << "plot 'study.csv' every ::1 using " << sel << ":6 with linespoints ls 1, "
          << "'' every ::1 using " << sel << ":6:4 with labels offset char 1,1 font ',9', "
          << "'' every ::1 using (strcol(1) eq '" << p.study << "' && $11 == 0 ? $7 : 1/0):6 with points ls 2\n";
    };
    for (const Panel& p : panels) {
        if (sweep(rows, p.study).empty()) continue;
        o << "set terminal pngcairo noenhanced size 640,420 font 'DejaVu Sans,10'\nset output 'study_" << p.study << ".png'\n";
        plot(p);
        o << "unset output\n";
    }
    // The pressure solvers: one curve per method and scene, compression against time (log-log).
    if (!sweep(rows, "pressure_solver").empty()) {
        o << "set terminal pngcairo noenhanced size 760,480 font 'DejaVu Sans,10'\nset output 'study_pressure_solver.png'\n"
          << "set title 'Pressure solvers: average compression against time (tank: solid, dam break: dashed)'\n"
          << "set logscale xy\nset xlabel 'wall ms per simulated second'\nset ylabel 'average compression (%)'\nset key outside right\n"
          << "plot ";
        const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c"};
        const char* methods[] = {"wcsph", "dfsph", "pbf"};
        bool first = true;
        for (int m = 0; m < 3; ++m) {
            for (const char* scene : {"hydrostatic (narrowed tank)", "dam_break"}) {
                const bool tank = scene[0] == 'h';
                o << (first ? "" : ", ") << "'study.csv' every ::1 using (strcol(1) eq 'pressure_solver' && strcol(14) eq '" << methods[m]
                  << "' && strcol(2) eq '" << scene << "' ? $7 : 1/0):15 with linespoints lw 2 pt 7 dt " << (tank ? 1 : 2)
                  << " lc rgb '" << colours[m] << "' title '" << methods[m] << (tank ? ", tank" : ", dam break") << "'";
                first = false;
            }
        }
        o << "\nunset logscale\nunset key\n";
    }
    o << "set terminal pngcairo noenhanced size 1500,900 font 'DejaVu Sans,10'\nset output 'study.png'\nset multiplot layout 2,3 title 'What accuracy costs in time (sphdemo study accuracy)'\n";
    for (const Panel& p : panels) plot(p);
    o << "unset multiplot\nunset output\n";
    return o.str();
}

int runStudyCommand(int argc, char** argv) {
    CLI::App app{"sphdemo study: measured trade-offs between accuracy and time.\n"
                 "  sphdemo study accuracy [--quick|--full] [--out DIR] [--threads T] [--no-plots]", "sphdemo study"};
    sayFailuresInOneLine(app, "sphdemo study");
    std::string what;
    bool quick = false, full = false, tiny = false, noPlots = false;
    std::string out = "out/study";
    int threads = 0;
    app.add_option("study", what, "Which study: accuracy")->required()->check(CLI::IsMember({"accuracy"}));
    app.add_flag("--quick", quick, "The README's sweeps: fewer values, shorter runs (under 10 minutes on 2 cores)");
    app.add_flag("--full", full, "More values and longer settling (the default; takes longer)");
    app.add_flag("--tiny", tiny, "A seconds-long smoke run of every sweep (for tests)");
    app.add_option("--out", out, "Output folder (default out/study)");
    app.add_option("--threads", threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")->check(CLI::Range(1, 256));
    app.add_flag("--no-plots", noPlots, "Write study.csv and summary.txt only (no gnuplot needed)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;  // --help: 0; a bad command line: 2, as for the demo
    }
    if (quick + full + tiny > 1) {
        std::cerr << "sphdemo study: choose one of --quick, --full and --tiny\n";
        return 2;
    }
    if (!noPlots && !programOnPath("gnuplot")) {
        std::cerr << "sphdemo study: the plots need gnuplot, which is not installed: `apt-get install gnuplot-nox` (Debian), "
                     "or pass --no-plots for study.csv and summary.txt alone\n";
        return 1;
    }
    if (threads > 0) omp_set_num_threads(threads);
    const fs::path dir(out);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        std::cerr << "sphdemo study: cannot create the output folder " << dir.string() << ": " << (ec ? ec.message() : "not a folder") << "\n";
        return 1;
    }
    // Fail before an hour of sweeps, not after: the folder must take a file.
    if (const std::string err = writeFileAtomically(dir / ".write_test", [](std::FILE*) { return true; }); !err.empty()) {
        std::cerr << "sphdemo study: " << err << "\n";
        return 1;
    }
    fs::remove(dir / ".write_test", ec);

    const std::string size = tiny ? "tiny" : (quick ? "quick" : "full");
    const StudyPlan plan = studyPlan(size);
    std::cout << "sphdemo study accuracy (" << size << ", " << omp_get_max_threads() << " thread(s)) -> " << dir.string() << "\n";
    const auto t0 = Clock::now();
    std::vector<StudyRow> rows;
    try {
        rows = runAccuracyStudy(plan, assetDir(), [](const StudyRow& r) {
            std::printf("  %-12s %-18s %-12s error %9.4g %%  %10.4g ms per simulated s  %8lld steps%s\n", r.study.c_str(), r.parameter.c_str(),
                        r.value.c_str(), r.error, r.msPerSimS, r.steps, r.stable ? "" : "  (unstable)");
            std::fflush(stdout);
        });
    } catch (const std::exception& e) {
        std::cerr << "sphdemo study: " << e.what() << "\n";
        return 1;
    }
    const std::string summary = studySummary(rows);
    std::vector<std::pair<std::string, std::string>> files = {{"study.csv", studyCsv(rows)}, {"summary.txt", summary}};
    if (!noPlots) files.emplace_back("study.gp", studyGnuplot(rows));
    for (const auto& [name, text] : files) {
        const std::string err =
            writeFileAtomically(dir / name, [&](std::FILE* f) { return std::fwrite(text.data(), 1, text.size(), f) == text.size(); });
        if (!err.empty()) {
            std::cerr << "sphdemo study: " << err << "\n";
            return 1;
        }
    }
    std::cout << "\n" << summary;
    if (!noPlots) {
        const std::string cmd = "cd '" + fs::absolute(dir).string() + "' && gnuplot study.gp 2>&1";
        if (std::system(cmd.c_str()) != 0) {
            std::cerr << "sphdemo study: gnuplot failed on " << (dir / "study.gp").string() << " (study.csv and summary.txt are written)\n";
            return 1;
        }
    }
    std::printf("\nsphdemo study: %zu runs in %.0f s -> %s/study.csv, summary.txt%s\n", rows.size(), msSince(t0) / 1000.0, dir.string().c_str(),
                noPlots ? "" : ", study.png and study_<sweep>.png");
    return 0;
}

}  // namespace sph::app
