#include "scene_input.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/boundary_particles.hpp"
#include "sim/scene.hpp"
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
        // what the run does next, within a budget that keeps each input fast
        if (s.particleCount() <= 20000) {
            (void)s.setupWarning();
            SolverSetup su = s.setup();
            // and the walls within a budget too: a 40 m tank at 2 cm has 300,000 wall samples, a
            // legitimate 3 s set-up that the sanitizers make longer than the fuzzer's 10 s hang limit
            // (counted with their layers: a 5.4 m tank's 6 sheets, 134,000 samples, took 36 s on a
            // loaded machine when one sheet was counted)
            const glm::vec3 e = (s.domain.max - s.domain.min) / s.params.spacing;
            const int layers = s.params.boundaryLayers > 0 ? s.params.boundaryLayers : defaultWallLayers(s.params.kernel, s.params.h, s.params.spacing);
            const double wallSamples = 2.0 * layers *
                                       (static_cast<double>(e.x) * e.y + static_cast<double>(e.y) * e.z + static_cast<double>(e.z) * e.x);
            if (su.positions.size() <= 2000 && su.solids.empty() && wallSamples <= 50000.0) {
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
