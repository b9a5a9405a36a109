// sphdemo's entry point: parse the command line, load the scene, run the requested mode.
#include <csignal>
#include <iostream>
#include <string_view>
#include <vector>

#include <omp.h>

#include "app/runtime/assets.hpp"
#include "app/cli/options.hpp"
#include "app/batch/compare.hpp"
#include "app/batch/headless.hpp"
#include "app/batch/study.hpp"
#include "app/window/window.hpp"
#include "sim/scene/scene.hpp"

int main(int argc, char** argv) {
    using namespace sph;
    if (argc >= 2 && std::string_view(argv[1]) == "study") return app::runStudyCommand(argc - 1, argv + 1);
    if (argc >= 2 && std::string_view(argv[1]) == "compare") return app::runCompareCommand(argc - 1, argv + 1, false);
    // `sphdemo --compare ...`: the compare command in the window
    for (int k = 1; k < argc; ++k) {
        if (std::string_view(argv[k]) != "--compare") continue;
        std::vector<char*> rest{argv[0]};
        for (int j = 1; j < argc; ++j)
            if (j != k) rest.push_back(argv[j]);
        return app::runCompareCommand(static_cast<int>(rest.size()), rest.data(), true);
    }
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
    if (const std::string w = scene.setupWarning(); !w.empty()) std::cerr << "sphdemo: warning: " << scene.name << ": " << w << "\n";
    if (options->inspect && *options->inspect >= scene.particleCount()) {
        std::cerr << "sphdemo: --inspect " << *options->inspect << ": " << scene.name << " starts with " << scene.particleCount()
                  << " fluid particles; allowed: an id from 0 to " << scene.particleCount() - 1 << "\n";
        return 2;
    }
    if (options->check) {
        std::cout << scene.describe();
        return 0;
    }
    std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg shows up as a failed write, not a killed demo
    std::signal(SIGXFSZ, SIG_IGN);  // so does a file-size limit: a message, not a kill
    if (!options->headless) return app::runWindow(*options, scene);
    return app::runHeadless(*options, scene);
}
