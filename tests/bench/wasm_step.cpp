// The WASM build's step cost beside the native one (docs/web.md): Step/Block64k's scene and settings
// (sphbench.cpp: the lecture's 40^3 block at h = spacing, WCSPH, fixed dt), and the same block with
// DFSPH and PBF, timed over K steps after 3 warm-up steps. The web build compiles it for node
// (build-web/sphstep.js, with `scripts/web --bench`; run it with `node --no-experimental-fetch
// build-web/sphstep.js assets 10`); natively, sphbench's Step/Block64k*/threads:1
// times the same steps. Prints one line per solver: ms a step and the ms of its stages.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

int main(int argc, char** argv) {
    using namespace sph;
    const std::string assets = argc > 1 ? argv[1] : "assets";
    const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
    const std::vector<std::string> base{"h=0.018", "B=50000", "mu=0.01", "dt=0.001", "boundary=particles", "solver.adaptive_dt=false"};
    for (const char* method : {"wcsph", "dfsph", "pbf"}) {
        std::vector<std::string> sets = base;
        sets.push_back(std::string("method=") + method);
        const Scene scene = loadScene(assets + "/scenes/lecture.toml", sets);
        Solver solver(scene.setup());
        const float dt = scene.params.dt;
        for (int k = 0; k < 3; ++k) solver.step(dt);
        solver.resetTimers();
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < steps; ++k) solver.step(dt);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / steps;
        std::printf("Step/Block64k %-6s %zu particles: %.1f ms a step;", method, solver.state().size(), ms);
        const double n = std::max(1, solver.timedSteps());
        for (Stage s : solver.stages()) std::printf(" %s %.1f", std::string(stageName(s)).c_str(), solver.stageMs(s) / n);
        std::printf("\n");
        std::fflush(stdout);
    }
}
