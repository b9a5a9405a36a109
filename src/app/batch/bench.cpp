#include "app/batch/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <omp.h>

#include "app/runtime/assets.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

namespace sph::app {

namespace {

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

/// The scene at `factor` times its spacing, h and (WCSPH) dt; particles.max_count scaled with the volume.
Scene scaledScene(const std::filesystem::path& file, const Scene& base, const std::vector<std::string>& sets, double factor) {
    std::vector<std::string> s = sets;
    const double cap = std::min(static_cast<double>(kParticleLimit), std::ceil(static_cast<double>(base.maxParticles) / (factor * factor * factor)));
    s.push_back("spacing=" + num(base.params.spacing * factor));
    s.push_back("h=" + num(base.params.h * factor));
    s.push_back("dt=" + num(base.params.dt * factor));
    s.push_back("particles.max_count=" + num(cap));
    return loadScene(file, s);
}

/// Times `seconds` of the scene's opening in frames of 1/60 s. Empty if the solver gave up.
std::optional<BenchPoint> timeScene(const Scene& scene, double seconds) {
    Solver solver(scene.setup());
    solver.prime();
    const int frames = std::max(1, static_cast<int>(std::lround(seconds * 60.0)));
    double particleSum = 0.0;
    const std::uint64_t steps0 = solver.stepCount();
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < frames; ++f) {
        solver.advance(1.0 / 60.0);
        if (solver.failed()) return std::nullopt;
        particleSum += static_cast<double>(solver.state().size());
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    BenchPoint p;
    p.spacing = scene.params.spacing;
    p.particles = particleSum / frames;
    p.wallPerSimS = wall / (frames / 60.0);
    const double steps = static_cast<double>(solver.stepCount() - steps0);
    p.stepsPerFrame = steps / frames;
    p.msPerStep = steps > 0.0 ? 1e3 * wall / steps : 0.0;
    return p;
}

}  // namespace

std::optional<RealTimeFit> fitRealTime(const std::vector<BenchPoint>& points) {
    if (points.size() < 2) return std::nullopt;
    double mx = 0.0, my = 0.0;
    for (const BenchPoint& p : points) {
        mx += std::log(p.particles);
        my += std::log(p.wallPerSimS);
    }
    mx /= static_cast<double>(points.size());
    my /= static_cast<double>(points.size());
    double sxy = 0.0, sxx = 0.0;
    for (const BenchPoint& p : points) {
        const double dx = std::log(p.particles) - mx;
        sxy += dx * (std::log(p.wallPerSimS) - my);
        sxx += dx * dx;
    }
    if (!(sxx > 0.0)) return std::nullopt;
    const double b = sxy / sxx;
    if (!(b > 0.3)) return std::nullopt;
    // log 1 = 0 = my + b (log N - mx)
    return RealTimeFit{b, std::exp(mx - my / b)};
}

int runBench(const BenchOptions& o) {
    std::filesystem::path file;
    Scene base;
    try {
        file = resolveScene(o.scene.empty() ? kDefaultScene : o.scene);
        base = loadScene(file, o.sets);
    } catch (const SceneError& e) {
        std::cerr << "sphdemo bench: " << e.what() << "\n";
        return 2;
    }
    std::printf("sphdemo bench: %s, %d thread(s), the first %.3g s timed at three resolutions (solver only, no drawing)\n", base.name.c_str(),
                omp_get_max_threads(), o.seconds);
    std::printf("  %10s  %10s  %12s  %9s  %10s\n", "particles", "spacing", "steps/frame", "ms/step", "real time");
    std::vector<BenchPoint> points;
    for (const double factor : {std::cbrt(2.0), 1.0, 1.0 / std::cbrt(2.0)}) {
        Scene scene;
        try {
            scene = scaledScene(file, base, o.sets, factor);
        } catch (const SceneError& e) {
            std::printf("  (at %.3g times the spacing the scene is refused: %s)\n", factor, e.what());
            continue;
        }
        const std::optional<BenchPoint> p = timeScene(scene, o.seconds);
        if (!p) {
            std::printf("  %10zu  %7.2f mm  (the solver gave up: not counted)\n", scene.particleCount(), 1e3 * scene.params.spacing);
            continue;
        }
        std::printf("  %10.0f  %7.2f mm  %12.2f  %9.3g  %9.3gx%s\n", p->particles, 1e3 * p->spacing, p->stepsPerFrame, p->msPerStep,
                    1.0 / p->wallPerSimS, factor == 1.0 ? "   (the scene's own)" : "");
        points.push_back(*p);
    }
    if (points.empty()) {
        std::printf("sphdemo bench: no resolution ran to the end\n");
        return 1;
    }
    if (const std::optional<RealTimeFit> fit = fitRealTime(points)) {
        std::printf("cost grows as N^%.2f: about %.0f particles of %s play at real time on this machine (headless; the window's drawing "
                    "shares the cores: the panel shows which one holds the frame)\n",
                    fit->exponent, fit->particles, base.name.c_str());
    } else {
        std::printf("the cost does not grow with the particle count over these runs (too short or too small to tell): try --seconds 3\n");
    }
    return 0;
}

}  // namespace sph::app
