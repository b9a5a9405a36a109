#include "scene_input.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/boundary/wall_samples.hpp"
#include "sim/kernels.hpp"
#include "sim/scene/scene.hpp"
#include "sim/solver.hpp"

namespace sph::fuzz {

void runSceneInput(std::string_view input) {
    std::vector<std::string> sets;
    for (std::size_t b = 0; b < input.size();) {
        std::size_t e = input.find('\n', b);
        if (e == std::string_view::npos) e = input.size();
        const std::string_view line = input.substr(b, e - b);
        if (line.starts_with("#set ")) sets.emplace_back(line.substr(5));
        b = e + 1;
    }
    try {
        const Scene s = parseScene(input, "fuzz.toml", sets);
        (void)s.describe();
        // what the run does next, within a budget that keeps each input fast: the fluid's particles,
        // and the wall samples (the set-up weighs each against its neighbours): a 40 m tank at 2 cm
        // has 300,000, a legitimate 3 s set-up that the sanitizers make longer than the fuzzer's 10 s
        // hang limit. Counted with their layers: an empty 4 m tank's 7 sheets, 116,000 samples, took
        // 50 s under ASan on a loaded machine when one sheet was counted and the set-up was not guarded.
        const glm::vec3 e = (s.domain.max - s.domain.min) / s.params.spacing;
        const int layers = s.params.boundaryLayers > 0 ? s.params.boundaryLayers : defaultWallLayers(s.params.kernel, s.params.h, s.params.spacing);
        const double wallSamples = s.params.boundary == BoundaryMethod::Particles
                                       ? 2.0 * layers * (static_cast<double>(e.x) * e.y + static_cast<double>(e.y) * e.z + static_cast<double>(e.z) * e.x)
                                       : 0.0;
        // and the pairs: a support of 10 spacings (allowed) gives each particle and sample ~4,200
        // neighbours, 10^8 kernel terms for 2,000 particles and their walls (56 s under ASan)
        const double neighbours = 4.18879 * std::pow(kernelSupport(s.params.kernel, s.params.h) / s.params.spacing, 3.0);
        const double pairs = (static_cast<double>(s.particleCount()) + wallSamples) * neighbours;
        if (s.particleCount() <= 20000 && wallSamples <= 50000.0 && pairs <= 2e7) {
            (void)s.setupWarning();
            SolverSetup su = s.setup();
            if (su.positions.size() <= 2000 && su.solids.empty()) {
                Solver solver(std::move(su));
                solver.advance(1.0 / 600.0);
            }
        }
    } catch (const SceneError& e) {
        const std::string m = e.what();
        if (m.empty() || m.find('\n') != std::string::npos) {
            std::fprintf(stderr, "refused without a one-line message: [%s]\n", m.c_str());
            std::abort();
        }
    }
}

}  // namespace sph::fuzz
