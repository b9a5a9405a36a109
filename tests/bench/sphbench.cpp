// sphbench: neighbour search structures and full solver steps on the lecture's particle set.
//
//   NeighborSearch/<method>/<set>/r:<radius>/threads:<T>   build the structure for the set, then visit
//       every pair within the radius once from each particle's side (the work one solver pass needs).
//       SpatialHash visits the candidate ranges, SpatialHashLists builds the exact lists and visits them.
//       Sets: the lecture lattice (40^3 at 0.018 m) and a copy jittered by +-0.3 spacing.
//   Step/Lecture, Step/LectureMuller   one full solver step of the lecture preset (cubic spline,
//       ~800 neighbours in 2h; Mueller kernels, ~110 in h), with per-stage times as counters.
//   Step/Block64k   the lecture's 40^3 block at a working resolution: cubic spline with h = spacing
//   Step/Block64kDfsph, Step/Block64kPbf   the same block and dt with DFSPH and PBF (counter iterations)
//       (support 2 spacings, 26 fluid neighbours), wall particles, B = 5e4, mu = 0.01, fixed dt 1 ms.
//   Step/Block64k<SurfaceTension|Vorticity|ImplicitViscosity|WallFriction>   the WCSPH block with one
//       of issue 23's effects listed (sigma 1 N/m + adhesion 1, epsilon 0.05 m/s, mu = 1 Pa s implicit,
//       wall friction 1): each effect's price is its ms_<stage> counter and the step's growth.
//   Step/Form/<lists|ranges>/support:<S>   the lecture block (cubic spline, B = 5e4, fixed dt) with the
//       support at S spacings (26 to ~800 neighbours), each neighbour form forced: the measurement behind
//       kListNeighborLimit, the neighbour count where ranges start to win.
//   Scale/<Pbf|Dfsph>/n:<N>   the lecture's 0.72 m block at the spacing that gives N = 8k, 32k, 128k,
//       512k and 1M particles (h = spacing, wall particles, dt 1 ms x spacing / 0.018 m: the same step in
//       spacings), for the cost per particle-step as the scene grows (issue 24: within 1.3x of 32k at
//       1M) and the memory: ns_per_particle_step (wall x threads / N), bytes_per_particle (the peak
//       resident set over the resident set before the scene, per particle) and peak_rss_mb.
//   Every Step/ benchmark reports ns_per_pair_step = wall time x threads / (fluid particles x average
//   fluid neighbours): the core time one fluid pair costs in one whole step.
// Run: build/sphbench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <omp.h>

#include <malloc.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include "sim/frame_stats.hpp"
#include "sim/scene/scene.hpp"
#include "surface/color_field.hpp"
#include "sim/neighbors/neighbor_lists.hpp"
#include "sim/neighbors/spatial_hash.hpp"

using namespace sph;

namespace {

constexpr float kSpacing = 0.018f;
const glm::vec3 kLo(-0.5f, -0.5f, 0.0f), kHi(0.5f, 0.5f, 1.0f);

std::vector<glm::vec3> lectureSet(bool jitter, int n = 40) {
    std::vector<glm::vec3> pts;
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-0.3f * kSpacing, 0.3f * kSpacing);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                glm::vec3 p = kLo + kSpacing * (glm::vec3(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)) + 0.5f);
                if (jitter) p += glm::vec3(u(rng), u(rng), u(rng));
                pts.push_back(p);
            }
    return pts;
}

/// The timing loop the neighbour benchmarks share: `rebuildAndVisit()` rebuilds the structure, visits
/// every pair within the radius and returns how many it found (reported as the `pairs` counter, so the
/// methods can be checked against each other).
template <class F>
void timePairs(benchmark::State& state, int threads, F&& rebuildAndVisit) {
    omp_set_num_threads(threads);
    long pairs = 0;
    for (auto _ : state) {
        pairs = rebuildAndVisit();
        benchmark::DoNotOptimize(pairs);
    }
    state.counters["pairs"] = static_cast<double>(pairs);
}

/// Visits every pair within `radius` from each particle's side, as a solver pass does; returns the count.
long visitPairs(const SpatialHash& grid, const NeighborRanges& ranges, float radius) {
    const float* x = grid.sortedX().data();
    const float* y = grid.sortedY().data();
    const float* z = grid.sortedZ().data();
    const float r2max = radius * radius;
    const std::size_t n = grid.sortedX().size();
    long total = 0;
#pragma omp parallel for schedule(static) reduction(+ : total)
    for (std::size_t i = 0; i < n; ++i) {
        const float xi = x[i], yi = y[i], zi = z[i];
        long c = 0;
        for (int r = 0; r < ranges.count(i); ++r) {
            const std::size_t b = ranges.begin(i)[r], e = ranges.end(i)[r];
            int cr = 0;
#pragma omp simd reduction(+ : cr)
            for (std::size_t j = b; j < e; ++j) {
                const float dx = xi - x[j], dy = yi - y[j], dz = zi - z[j];
                cr += (dx * dx + dy * dy + dz * dz < r2max) ? 1 : 0;
            }
            c += cr;
        }
        total += c;
    }
    return total;
}

void spatialHash(benchmark::State& state, bool jitter, float radius, int threads) {
    const std::vector<glm::vec3> pts = lectureSet(jitter);
    // Built every iteration into the same objects, as the solver rebuilds them every step.
    SpatialHash grid(kLo, kHi, radius);
    NeighborRanges ranges;
    timePairs(state, threads, [&] {
        grid.build(pts);
        ranges.buildSelf(grid, radius);
        return visitPairs(grid, ranges, radius);
    });
}

/// The same visit over exact neighbour lists (what the solver's passes read).
long visitLists(const SpatialHash& grid, const NeighborLists& lists) {
    const float* x = grid.sortedX().data();
    const std::size_t n = lists.size();
    long total = 0;
#pragma omp parallel for schedule(static) reduction(+ : total)
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t* idx = lists.data(i);
        float acc = 0.0f;  // touch each neighbour's data, as a pass does
#pragma omp simd reduction(+ : acc)
        for (std::size_t k = lists.begin(i); k < lists.end(i); ++k) acc += x[idx[k]];
        benchmark::DoNotOptimize(acc);
        total += lists.count(i) + 1;  // + the particle itself, as the other methods count it
    }
    return total;
}

void spatialHashLists(benchmark::State& state, bool jitter, float radius, int threads) {
    const std::vector<glm::vec3> pts = lectureSet(jitter);
    SpatialHash grid(kLo, kHi, radius);
    NeighborLists lists;
    timePairs(state, threads, [&] {
        grid.build(pts);
        lists.build(grid, grid.sortedX().data(), grid.sortedY().data(), grid.sortedZ().data(), pts.size(), radius, true);
        return visitLists(grid, lists);
    });
}

struct Cloud {
    const std::vector<glm::vec3>* pts;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
    [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
    template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>, Cloud, 3>;

long kdVisit(const KdTree& tree, const std::vector<glm::vec3>& pts, float radius) {
    long total = 0;
#pragma omp parallel reduction(+ : total)
    {
        std::vector<std::pair<unsigned int, float>> matches;
        nanoflann::SearchParams params;
        params.sorted = false;
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const float q[3] = {pts[i].x, pts[i].y, pts[i].z};
            tree.radiusSearch(q, radius * radius, matches, params);
            long c = 0;
            for (const auto& m : matches) c += m.second < radius * radius ? 1 : 0;  // visit each pair
            total += c;
        }
    }
    return total;
}

void kdTree(benchmark::State& state, bool jitter, float radius, int threads) {
    const std::vector<glm::vec3> pts = lectureSet(jitter);
    Cloud cloud{&pts};
    KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));  // leaf size 10, as in the lecture
    timePairs(state, threads, [&] {
        tree.buildIndex();  // rebuilt every iteration, as a moving particle set needs
        return kdVisit(tree, pts, radius);
    });
}

long bruteVisit(const std::vector<glm::vec3>& pts, float radius) {
    long total = 0;
#pragma omp parallel for schedule(static) reduction(+ : total)
    for (std::size_t i = 0; i < pts.size(); ++i) {
        long c = 0;
        for (std::size_t j = 0; j < pts.size(); ++j) {
            const glm::vec3 d = pts[i] - pts[j];
            c += (d.x * d.x + d.y * d.y + d.z * d.z < radius * radius) ? 1 : 0;
        }
        total += c;
    }
    return total;
}

void bruteForce(benchmark::State& state, bool jitter, float radius, int threads) {
    const std::vector<glm::vec3> pts = lectureSet(jitter, 16);  // 4096 particles: O(N^2)
    timePairs(state, threads, [&] { return bruteVisit(pts, radius); });
}

/// Average number of fluid neighbours (self excluded) of the fluid particles, counted independently
/// of the solver with a grid query.
double averageFluidNeighbors(const std::vector<glm::vec3>& x, const Box& domain, float support) {
    SpatialHash grid(domain.min, domain.max, support);
    grid.build(x);
    std::vector<glm::vec3> sorted(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) sorted[k] = x[grid.order()[k]];
    double pairs = 0.0;
    for (const glm::vec3& p : sorted) grid.forEachNeighbor(sorted, p, support, [&](std::uint32_t, float) { pairs += 1.0; });
    return x.empty() ? 0.0 : pairs / static_cast<double>(x.size()) - 1.0;
}

/// The lecture scene with `overrides`, stepped at its dt: three warm-up steps (first sort, page
/// faults), then the benchmark's; each stage's ms a step and the iterations a step as counters.
/// Returns the wall ns of one step.
double timeLectureSteps(benchmark::State& state, const std::vector<std::string>& overrides, std::optional<Solver>& solver) {
    const Scene scene = loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/lecture.toml", overrides);
    solver.emplace(scene.setup());
    const float dt = scene.params.dt;
    for (int k = 0; k < 3; ++k) solver->step(dt);
    solver->resetTimers();
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) solver->step(dt);
    const double wallNs = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    const double n = std::max(1, solver->timedSteps());
    for (Stage s : solver->stages()) state.counters["ms_" + std::string(stageName(s))] = solver->stageMs(s) / n;
    state.counters["iterations"] = static_cast<double>(solver->solveTotals().iterations) / n;
    state.counters["neighbor_bytes_per_particle"] = static_cast<double>(solver->neighborBytes()) / static_cast<double>(solver->state().size());
    return wallNs / n;
}

void step(benchmark::State& state, const std::vector<std::string>& overrides, int threads) {
    omp_set_num_threads(threads);
    std::optional<Solver> s;
    const double stepNs = timeLectureSteps(state, overrides, s);
    const Solver& solver = *s;
    const double n = std::max(1, solver.timedSteps());
    const double particles = static_cast<double>(solver.state().size());
    const double neighbors = averageFluidNeighbors(solver.state().position, solver.domain(), solver.support());
    state.counters["particles"] = particles;
    state.counters["fluid_neighbors"] = neighbors;
    state.counters["ns_per_pair_step"] = stepNs * threads / (particles * neighbors);
    // what the step's neighbourhoods hold (fluid, wall and wall-fluid lists, or the candidate ranges)
    state.counters["lists"] = solver.neighborForm() == NeighborForm::Lists ? 1.0 : 0.0;
    // the iterative pressure solvers: iterations a step takes (above), and what they buy
    state.counters["divergence_iterations"] = static_cast<double>(solver.solveTotals().divergenceIterations) / n;
    state.counters["compression_avg_pct"] = measure(solver).compressionAvgPct.value_or(0.0);
}

/// A field of /proc/self/status in kB ("VmRSS", "VmHWM"); 0 if absent.
double procStatusKb(const char* field) {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0.0;
    char line[256];
    double kb = 0.0;
    const std::size_t n = std::strlen(field);
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, field, n) == 0 && line[n] == ':') kb = std::atof(line + n + 1);
    std::fclose(f);
    return kb;
}

/// Resets the peak resident set (VmHWM) to the current one (Linux's clear_refs, "5").
void resetPeakRss() {
    if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
        std::fputs("5", f);
        std::fclose(f);
    }
}

void scale(benchmark::State& state, const std::string& method, int count, int threads) {
    omp_set_num_threads(threads);
    malloc_trim(0);  // what the last benchmark freed goes back before this one is measured
    const double before = procStatusKb("VmRSS");
    resetPeakRss();
    const double spacing = 0.72 / std::cbrt(static_cast<double>(count));
    char sp[64], hs[64], dts[64];
    std::snprintf(sp, sizeof sp, "spacing=%.9g", spacing);
    std::snprintf(hs, sizeof hs, "h=%.9g", spacing);
    std::snprintf(dts, sizeof dts, "dt=%.9g", 0.001 * spacing / 0.018);
    std::optional<Solver> solver;
    const double stepNs = timeLectureSteps(state,
                                           {sp, hs, dts, "B=50000", "mu=0.01", "boundary=particles", "solver.adaptive_dt=false", "method=" + method,
                                            "particles.max_count=2000000"},
                                           solver);
    const double particles = static_cast<double>(solver->state().size());
    state.counters["particles"] = particles;
    state.counters["ns_per_particle_step"] = stepNs * threads / particles;
    const double peak = procStatusKb("VmHWM");
    state.counters["peak_rss_mb"] = peak / 1024.0;
    state.counters["bytes_per_particle"] = (peak - before) * 1024.0 / particles;
}

// The lecture's 64,000 particles at rest (its initial lattice), surface at grid step h / divisor.
void marchingCubes(benchmark::State& state, float divisor, int threads) {
    omp_set_num_threads(threads);
    const Scene scene = loadScene(std::string(SPHDEMO_ASSET_DIR) + "/scenes/lecture.toml");
    const SolverSetup setup = scene.setup();
    surface::SurfaceParams sp;
    sp.step_m = scene.params.h / divisor;
    sp.smoothing_m = scene.params.spacing;
    const float s = scene.params.spacing;
    sp.particleVolume_m3 = s * s * s;
    surface::ScalarGrid grid;
    surface::Mesh mesh;
    surface::SurfaceTimings t;
    surface::reconstructSurface(setup.positions, sp, grid, mesh, &t);  // warm: buffers at size
    double field = 0.0, tri = 0.0;
    for (auto _ : state) {
        surface::reconstructSurface(setup.positions, sp, grid, mesh, &t);
        field += t.fieldMs;
        tri += t.meshMs;
    }
    const double n = static_cast<double>(state.iterations());
    const double fluid = static_cast<double>(setup.positions.size()) * s * s * s;
    state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
    state.counters["volume_err_pct"] = 100.0 * (surface::enclosedVolume(mesh) - fluid) / fluid;
    state.counters["ms_field"] = field / n;
    state.counters["ms_mesh"] = tri / n;
    state.counters["step_mm"] = 1e3 * sp.step_m;
}

void registerAll() {
    const float h = 0.055f;
    for (int threads : {1, 2}) {
        const std::string t = "/threads:" + std::to_string(threads);
        for (bool jitter : {false, true}) {
            const std::string set = jitter ? "/jittered" : "/lattice";
            for (float r : {h, 2 * h}) {
                const std::string rs = r == h ? "/r:0.055" : "/r:0.110";
                benchmark::RegisterBenchmark(("NeighborSearch/SpatialHash" + set + rs + t).c_str(), spatialHash, jitter, r, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
                benchmark::RegisterBenchmark(("NeighborSearch/SpatialHashLists" + set + rs + t).c_str(), spatialHashLists, jitter, r, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
                benchmark::RegisterBenchmark(("NeighborSearch/KdTree" + set + rs + t).c_str(), kdTree, jitter, r, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
                benchmark::RegisterBenchmark(("NeighborSearch/BruteForce" + set + rs + t + "/n:4096").c_str(), bruteForce, jitter, r, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
            }
        }
        benchmark::RegisterBenchmark(("Step/Lecture" + t).c_str(), step, std::vector<std::string>{}, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark(("Step/LectureMuller" + t).c_str(), step, std::vector<std::string>{"kernel=muller"}, threads)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark(("Step/Block64k" + t).c_str(), step,
                                     std::vector<std::string>{"h=0.018", "B=50000", "mu=0.01", "dt=0.001", "boundary=particles",
                                                              "solver.adaptive_dt=false"},
                                     threads)->Unit(benchmark::kMillisecond)->UseRealTime();
        // the same block and step with the two iterative pressure solvers (their own CFL step would be
        // longer: the README compares them per simulated second too)
        for (const char* method : {"dfsph", "pbf"}) {
            const std::string name = std::string("Step/Block64k") + (method[0] == 'd' ? "Dfsph" : "Pbf") + t;
            benchmark::RegisterBenchmark(name.c_str(), step,
                                         std::vector<std::string>{"h=0.018", "B=50000", "mu=0.01", "dt=0.001", "boundary=particles",
                                                                  "solver.adaptive_dt=false", std::string("method=") + method},
                                         threads)->Unit(benchmark::kMillisecond)->UseRealTime();
        }
        // issue 23's effects on the same block, each beside the WCSPH step above: the price of listing it
        // (ms_<effect> is its own stage; viscosity's implicit solve shows in ms_viscosity and iterations)
        const std::vector<std::string> block{"h=0.018", "B=50000", "mu=0.01", "dt=0.001", "boundary=particles", "solver.adaptive_dt=false"};
        const std::vector<std::pair<const char*, std::vector<std::string>>> effects{
            {"SurfaceTension", {"effects=[\"gravity\",\"pressure\",\"viscosity\",\"surface_tension\"]", "surface_tension.sigma=1",
                                "surface_tension.adhesion=1"}},
            {"Vorticity", {"effects=[\"gravity\",\"pressure\",\"viscosity\",\"vorticity\"]", "vorticity.epsilon=0.05"}},
            {"ImplicitViscosity", {"mu=1", "viscosity.method=implicit"}},
            {"WallFriction", {"viscosity.wall_friction=1"}},
        };
        for (const auto& [name, extra] : effects) {
            std::vector<std::string> o = block;
            o.insert(o.end(), extra.begin(), extra.end());
            benchmark::RegisterBenchmark(("Step/Block64k" + std::string(name) + t).c_str(), step, o, threads)
                ->Unit(benchmark::kMillisecond)->UseRealTime();
        }
        for (const char* form : {"lists", "ranges"})
            for (float support : {2.0f, 2.6f, 3.2f, 4.0f, 5.0f, 6.1f}) {
                char hs[32], label[96];
                std::snprintf(hs, sizeof hs, "h=%.5f", 0.5 * support * 0.018);
                std::snprintf(label, sizeof label, "Step/Form/%s/support:%.1f%s", form, support, t.c_str());
                benchmark::RegisterBenchmark(label, step,
                                             std::vector<std::string>{hs, "B=50000", "mu=0.01", "dt=0.0002", "solver.adaptive_dt=false",
                                                                      std::string("solver.neighbor_form=") + form},
                                             threads)->Unit(benchmark::kMillisecond)->UseRealTime();
            }
        for (const auto& [name, divisor] : {std::pair<const char*, float>{"h", 1.0f}, {"h/2", 2.0f}, {"h/4", 4.0f}, {"h/8", 8.0f}}) {
            benchmark::RegisterBenchmark(("Surface/MarchingCubes/step:" + std::string(name) + t).c_str(), marchingCubes, divisor, threads)
                ->Unit(benchmark::kMillisecond)->UseRealTime();
        }
    }
    // the growth sweep, smallest first per method (each measures its own peak); 2 threads, the machine's
    for (const char* method : {"pbf", "dfsph"})
        for (const int n : {8000, 32768, 125000, 512000, 1000000}) {
            const std::string name = std::string("Scale/") + (method[0] == 'p' ? "Pbf" : "Dfsph") + "/n:" + std::to_string(n) + "/threads:2";
            benchmark::RegisterBenchmark(name.c_str(), scale, std::string(method), n, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
        }
}

}  // namespace

int main(int argc, char** argv) {
    registerAll();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
