// sphdemo's entry point: parse the command line, then run what it asks for.
#include <csignal>
#include <iostream>

#include <omp.h>

#include "app/batch/bench.hpp"
#include "app/batch/compare.hpp"
#include "app/batch/headless.hpp"
#include "app/batch/study.hpp"
#include "app/batch/validation.hpp"
#include "app/cli/command_line.hpp"
#include "app/runtime/allocator.hpp"
#include "app/runtime/assets.hpp"
#include "app/window/window.hpp"
#include "sim/scene/scene.hpp"

namespace {

/// `sphdemo [SCENE] ...`: --check, the window, or a headless run.
int runScene(const sph::app::Options& o) {
    using namespace sph;
    Scene scene;
    try {
        scene = loadScene(app::resolveScene(o.scene.empty() ? app::kDefaultScene : o.scene), o.sets);
    } catch (const SceneError& e) {
        std::cerr << "sphdemo: " << e.what() << "\n";
        return 2;
    }
    if (const std::string w = scene.setupWarning(); !w.empty()) std::cerr << "sphdemo: warning: " << scene.name << ": " << w << "\n";
    if (o.inspect && *o.inspect >= scene.particleCount()) {
        std::cerr << "sphdemo: --inspect " << *o.inspect << ": " << scene.name << " starts with " << scene.particleCount()
                  << " fluid particles; allowed: an id from 0 to " << scene.particleCount() - 1 << "\n";
        return 2;
    }
    if (o.check) {
        std::cout << scene.describe();
        return 0;
    }
    std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg shows up as a failed write, not a killed demo
    std::signal(SIGXFSZ, SIG_IGN);  // so does a file-size limit: a message, not a kill
    return o.headless ? app::runHeadless(o, scene) : app::runWindow(o, scene);
}

}  // namespace

int main(int argc, char** argv) {
    using namespace sph::app;
    configureAllocator();
    int exitCode = 0;
    const std::optional<Command> cmd = parseCommandLine(argc, argv, exitCode);
    if (!cmd) return exitCode;
    switch (cmd->kind) {
        case Command::Kind::Compare:
            if (cmd->compare.threads > 0) omp_set_num_threads(cmd->compare.threads);
            return runCompare(cmd->compare);
        case Command::Kind::Study:
            if (cmd->study.threads > 0) omp_set_num_threads(cmd->study.threads);
            return cmd->study.study == "validation" ? runValidationStudy(cmd->study) : runStudy(cmd->study);
        case Command::Kind::Bench:
            if (cmd->bench.threads > 0) omp_set_num_threads(cmd->bench.threads);
            return runBench(cmd->bench);
        case Command::Kind::Run: break;
    }
    if (cmd->run.threads > 0) omp_set_num_threads(cmd->run.threads);
    return runScene(cmd->run);
}
