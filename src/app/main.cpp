// sphdemo's entry point: parse the command line, load the scene, run the requested mode.
#include <iostream>

#include <omp.h>

#include "app/assets.hpp"
#include "app/cli.hpp"
#include "app/headless.hpp"
#include "sim/scene.hpp"

int main(int argc, char** argv) {
    using namespace sph;
    int exitCode = 0;
    const auto options = app::parseCommandLine(argc, argv, exitCode);
    if (!options) return exitCode;
    if (options->threads > 0) omp_set_num_threads(options->threads);

    Scene scene;
    try {
        scene = loadScene(app::resolveScene(options->scene.empty() ? app::kDefaultScene : options->scene), options->sets);
    } catch (const SceneError& e) {
        std::cerr << "sphdemo: " << e.what() << "\n";
        return 2;
    }
    if (options->check) {
        std::cout << scene.describe();
        return 0;
    }
    if (!options->headless) {
        std::cerr << "sphdemo: this build has no window yet; add --headless to simulate without one (see --help)\n";
        return 1;
    }
    return app::runHeadless(*options, scene);
}
