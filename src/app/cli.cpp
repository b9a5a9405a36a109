#include "app/cli.hpp"

#include <iostream>

#include <CLI/CLI.hpp>

#include "sim/scene.hpp"

namespace sph::app {

std::optional<Options> parseCommandLine(int argc, char** argv, int& exitCode) {
    Options o;
    CLI::App app{"sphdemo: a real-time weakly compressible SPH fluid demo.\n"
                 "  sphdemo --headless [SCENE] [--render none] [--frames N] [--fps F] [--out DIR]\n"
                 "                  [--export-every K] [--threads T] [--set KEY=VALUE]...\n"
                 "  sphdemo --check SCENE\n"
                 "SCENE is a file or the name of a shipped scene (assets/scenes/NAME.toml).",
                 "sphdemo"};
    app.set_version_flag("--version", std::string("sphdemo ") + SPHDEMO_VERSION);
    app.add_option("scene", o.scene, "Scene file or shipped scene name (default: the demo's default scene)");
    app.add_flag("--headless", o.headless, "Run without a window and write the results to --out");
    app.add_flag("--check", o.check, "Validate the scene, print the resolved parameters and the stages that run");
    app.add_option("--render", o.render, "Headless drawing mode")->check(CLI::IsMember({"none"}))->capture_default_str();
    app.add_option("--frames", o.frames, "Frames to simulate")->check(CLI::Range(0, 10'000'000))->capture_default_str();
    app.add_option("--fps", o.fps, "Frames per simulated second: each frame advances exactly 1/F s")
        ->check(CLI::Range(1.0, 1000.0))->capture_default_str();
    app.add_option("--out", o.out, "Output folder (default: out/<scene name>)");
    app.add_option("--export-every", o.exportEvery, "Write DIR/particles_NNNNN.ply every K frames (0: never)")
        ->check(CLI::Range(0, 10'000'000));
    app.add_option("--threads", o.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")
        ->check(CLI::Range(1, 256));
    app.add_option("--set", o.sets, "Override a scene key: a dotted name (solver.dt=0.0005) or an alias: " + aliasHelp())
        ->type_name("KEY=VALUE")->allow_extra_args(false);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        exitCode = rc == 0 ? 0 : 2;
        return std::nullopt;
    }
    return o;
}

}  // namespace sph::app
