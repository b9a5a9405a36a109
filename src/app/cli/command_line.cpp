#include "app/cli/options.hpp"

#include <filesystem>

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/cli/cli_failure.hpp"

#include "sim/scene/scene.hpp"

namespace sph::app {

std::optional<Options> parseCommandLine(int argc, char** argv, int& exitCode) {
    Options o;
    CLI::App app{"sphdemo: a real-time weakly compressible SPH fluid demo.\n"
                 "  sphdemo [SCENE] [--set KEY=VALUE]... [--size WxH] [--video FILE.mp4] [--quit-after N]\n"
                 "  sphdemo --headless [SCENE] [--render none|points] [--frames N] [--fps F] [--out DIR]\n"
                 "                  [--size WxH] [--ui] [--video FILE.mp4] [--color Q]\n"
                 "                  [--export-every K] [--threads T] [--set KEY=VALUE]...\n"
                 "  sphdemo --check SCENE\n"
                 "SCENE is a file or the name of a shipped scene (assets/scenes/NAME.toml).",
                 "sphdemo"};
    sayFailuresInOneLine(app, "sphdemo");
    // A later option wins over an earlier one (scripts/run passes defaults the user may override).
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.set_version_flag("--version", std::string("sphdemo ") + SPHDEMO_VERSION);
    app.add_option("scene", o.scene, "Scene file or shipped scene name (default: the demo's default scene)");
    app.add_flag("--headless", o.headless, "Run without a window and write the results to --out");
    app.add_flag("--check", o.check, "Validate the scene, print the resolved parameters and the stages that run");
    auto* render = app.add_option("--render", o.render,
                                  "What is drawn: none (headless: stats and PLY only), points, surface (marching cubes) or "
                                  "points+surface; headless default none (points when --size, --ui or --video is given), "
                                  "window default points")
                       ->check(CLI::IsMember({"none", "points", "surface", "points+surface"}));
    app.add_option("--frames", o.frames, "Frames to simulate")->check(CLI::Range(0, 10'000'000))->capture_default_str();
    app.add_option("--fps", o.fps, "Frames per simulated second: each frame advances exactly 1/F s")
        ->check(CLI::Range(1.0, 1000.0))->capture_default_str();
    app.add_option("--out", o.out, "Output folder (default: out/<scene name>)");
    app.add_option("--export-every", o.exportEvery, "Write DIR/particles_NNNNN.ply every K frames (0: never)")
        ->check(CLI::Range(0, 10'000'000));
    app.add_option("--threads", o.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")
        ->check(CLI::Range(1, 256));
    app.add_option("--set", o.sets, "Override a scene key: a dotted name (solver.dt=0.0005) or an alias: " + aliasHelp())
        ->type_name("KEY=VALUE")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    std::string size;
    auto* sizeOpt = app.add_option("--size", size, "Frame size in pixels, WxH (default 1280x720)")->type_name("WxH");
    app.add_flag("--ui", o.ui, "Headless: draw the control panel into the frames (documentation screenshots)");
    app.add_option("--video", o.video, "Also write the frames as an H.264 MP4 through ffmpeg")->type_name("FILE.mp4");
    app.add_option("--color", o.color, "Colour the particles by: water, speed, density or pressure")
        ->check(CLI::IsMember({"water", "speed", "density", "pressure"}))->capture_default_str();
    app.add_flag("--half-positions", o.halfPositions, "Send positions to the GPU as half floats (8 bytes, not 12)");
    app.add_option("--quit-after", o.quitAfter, "Window: quit after drawing N frames (0: run until closed)")
        ->check(CLI::Range(0, 100'000'000));
    app.add_option("--press", o.press, "Window: press KEY at drawn frame N (tests, demos), e.g. P@30 or space@10")
        ->type_name("KEY@N")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_flag("--paused", o.paused, "Window: start paused");
    app.add_option("--script", o.script, "Timed input events (mouse force, keys, live settings, obstacle drags) from a TOML "
                                         "file, in the window and headless (README, \"Scripted input\")")->type_name("FILE");
    app.add_option("--surface-step", o.surfaceStep, "Marching-cubes grid step in metres (default h/2)")
        ->check(CLI::Range(1e-4f, 1.0f));
    app.add_option("--iso", o.iso, "Iso-level of the colour field (0..1, default 0.5: halfway between fluid and air)")
        ->check(CLI::Range(0.01f, 0.99f))->capture_default_str();
    app.add_option("--surface-smoothing", o.surfaceSmoothing, "Colour-field smoothing length in metres (default one spacing)")
        ->check(CLI::Range(1e-4f, 1.0f));
    app.add_option("--export-mesh-every", o.exportMeshEvery,
                   "Headless: write DIR/surface_NNNNN.ply (the marching-cubes mesh) every K frames (0: never)")
        ->check(CLI::Range(0, 10'000'000));
    app.add_option("--soak", o.soak, "Window: the soak test, a seeded random walk of inputs for N drawn frames, then quit "
                                     "(exit 1 if an invariant broke; README \"Reliability\")")
        ->type_name("FRAMES")->check(CLI::Range(1, 100'000'000));
    app.add_option("--soak-seed", o.soakSeed, "Window: the soak test's seed")->capture_default_str();
    std::int64_t inspect = -1;
    auto* inspectOpt = app.add_option("--inspect", inspect, "Inspect fluid particle ID (0-based, the scene's initial order): its "
                                                            "neighbours, density, pressure and force terms, drawn into the frames "
                                                            "and, headless, written to DIR/inspect.csv")
                           ->type_name("ID");
    try {
        app.parse(argc, argv);
        if (inspectOpt->count() > 0) {
            // the scene's own count is checked once it has loaded (main.cpp)
            if (inspect < 0 || inspect >= kParticleLimit)
                throw CLI::ValidationError("--inspect", std::to_string(inspect) + " is not a particle id; allowed: an id from 0 to the scene's count - 1");
            o.inspect = static_cast<std::uint32_t>(inspect);
        }
        o.renderGiven = render->count() > 0;
        if (sizeOpt->count() > 0) {
            int w = 0, h = 0;
            char tail = 0;
            if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192) {
                throw CLI::ValidationError("--size", "'" + size + "' is not WxH with 16 <= W, H <= 8192 (e.g. 1280x720)");
            }
            o.width = w;
            o.height = h;
            o.sizeGiven = true;
        }
        for (const std::string& k : o.press) {
            const auto at = k.rfind('@');
            const std::string key = k.substr(0, at);
            static const char* const keys[] = {"P", "S", "R", "V", "space", "Tab", "Esc", "Left", "Right", "Up", "Down", "G", "X", "N"};
            const bool known = std::any_of(std::begin(keys), std::end(keys), [&](const char* x) { return key == x; });
            if (at == std::string::npos || !known || at + 1 >= k.size() ||
                k.find_first_not_of("0123456789", at + 1) != std::string::npos) {
                throw CLI::ValidationError("--press", "'" + k + "' is not KEY@FRAME with KEY one of P, S, R, V, space, Tab, Esc, Left, Right, Up, Down, G, X, N");
            }
        }
        if (!o.out.empty()) {
            // An existing file where the output folder should be is bad input, found before any work.
            std::error_code ec;
            const auto st = std::filesystem::status(o.out, ec);
            if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st))
                throw CLI::ValidationError("--out", "'" + o.out + "' exists and is not a folder; allowed: a folder, or a path to create one at");
        }
        if (!o.renderGiven && (o.ui || o.sizeGiven || !o.video.empty())) o.render = "points";
        if (!o.headless && o.render == "none") o.render = "points";  // the window always draws something
        if (o.ui && o.render == "none") throw CLI::ValidationError("--ui", "needs --render points (it draws the panel into the frames)");
        if (!o.video.empty() && o.render == "none" && o.headless) {
            throw CLI::ValidationError("--video", "needs --render points (there is nothing to film with --render none)");
        }
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        exitCode = rc == 0 ? 0 : 2;
        return std::nullopt;
    }
    return o;
}

}  // namespace sph::app
