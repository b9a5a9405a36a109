// The command line, parsed by one CLI11 app: the run's options on the app itself, `compare` and
// `study` as its subcommands. Every refusal is one line, exit 2, before anything is written.
#include "app/cli/command_line.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string_view>

#include <CLI/CLI.hpp>

#include "app/cli/cli_failure.hpp"
#include "app/runtime/keys.hpp"
#include "sim/scene/scene.hpp"

namespace sph::app {

namespace {

constexpr const char* kRunHelp =
    "sphdemo: a real-time SPH fluid demo (WCSPH, DFSPH, PBF).\n"
    "  sphdemo [SCENE] [--set KEY=VALUE]... [--size WxH] [--video FILE.mp4] [--quit-after N]\n"
    "  sphdemo --headless [SCENE] [--render none|points] [--frames N] [--fps F] [--out DIR]\n"
    "                  [--size WxH] [--ui] [--video FILE.mp4] [--color Q]\n"
    "                  [--export-every K] [--threads T] [--set KEY=VALUE]...\n"
    "  sphdemo --check SCENE\n"
    "  sphdemo compare SCENE --left KEY=VALUE... --right KEY=VALUE...   (sphdemo compare --help)\n"
    "  sphdemo study accuracy|validation [--quick|--full]                 (sphdemo study --help)\n"
    "  sphdemo bench SCENE [--seconds S] [--threads T] [--set KEY=VALUE]...  (how many particles play at real time)\n"
    "SCENE is a file or the name of a shipped scene (assets/scenes/NAME.toml).";

/// "WxH" within the bounds, or a ValidationError naming the option.
void parseSize(const std::string& text, int minW, int& width, int& height) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < minW || h < 16 || w > 8192 || h > 8192) {
        const std::string bounds = minW == 16 ? "16 <= W, H <= 8192" : std::to_string(minW) + " <= W <= 8192, 16 <= H <= 8192";
        throw CLI::ValidationError("--size", "'" + text + "' is not WxH with " + bounds + " (e.g. 1280x720)");
    }
    width = w;
    height = h;
}

/// Each --press is KEY@FRAME with KEY among `keys` (all when empty).
void checkPress(const std::vector<std::string>& press, const std::vector<Key>& keys) {
    for (const std::string& k : press) {
        const auto at = k.rfind('@');
        const std::optional<Key> key = at == std::string::npos ? std::nullopt : keyFromName(k.substr(0, at));
        const bool allowed = key && (keys.empty() || std::find(keys.begin(), keys.end(), *key) != keys.end());
        if (!allowed || at + 1 >= k.size() || k.find_first_not_of("0123456789", at + 1) != std::string::npos)
            throw CLI::ValidationError("--press", "'" + k + "' is not KEY@FRAME with KEY one of " + keyNameList(keys));
    }
}

/// An existing file where the output folder should be is bad input, found before any work.
void checkOut(const std::string& out) {
    if (out.empty()) return;
    std::error_code ec;
    const auto st = std::filesystem::status(out, ec);
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st))
        throw CLI::ValidationError("--out", "'" + out + "' exists and is not a folder; allowed: a folder, or a path to create one at");
}

CLI::Option* addSets(CLI::App& app, std::vector<std::string>& sets, const std::string& help) {
    return app.add_option("--set", sets, help)->type_name("KEY=VALUE")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

/// The run's options and what the parser needs to check them afterwards.
struct RunParse {
    Options& o;
    CLI::Option *render = nullptr, *size = nullptr, *inspect = nullptr, *color = nullptr;
    std::string sizeText{};
    std::int64_t inspectId = -1;
};

void addDisplayOptions(CLI::App& app, RunParse& r) {
    Options& o = r.o;
    r.render = app.add_option("--render", o.render,
                              "What is drawn: none (headless: stats and PLY only), points, surface (marching cubes), "
                              "points+surface or water (screen-space water); headless default none (points when --size, --ui or --video is given), "
                              "window default water")
                   ->check(CLI::IsMember({"none", "points", "surface", "points+surface", "water"}));
    r.size = app.add_option("--size", r.sizeText, "Frame size in pixels, WxH (default 1280x720)")->type_name("WxH");
    app.add_flag("--ui", o.ui, "Headless: draw the control panel into the frames (documentation screenshots)");
    app.add_option("--video", o.video, "Also write the frames as an H.264 MP4 through ffmpeg")->type_name("FILE.mp4");
    r.color = app.add_option("--color", o.color, "Colour the particles by: water, speed, density or pressure "
                                                 "(default speed; in the water mode, water)")
                  ->check(CLI::IsMember({"water", "speed", "density", "pressure"}))
                  ->capture_default_str();
    app.add_flag("--half-positions", o.halfPositions, "Send positions to the GPU as half floats (8 bytes, not 12)");
    app.add_option("--water-quality", o.waterQuality,
                   "The water mode's depth, thickness and filter passes at full, half or quarter resolution "
                   "(default: full on a GPU, half on a software renderer)")
        ->check(CLI::IsMember({"full", "half", "quarter"}));
    app.add_option("--surface-step", o.surfaceStep, "Marching-cubes grid step in metres (default h/2)")->check(CLI::Range(1e-4f, 1.0f));
    app.add_option("--iso", o.iso, "Iso-level of the colour field (0..1, default 0.5: halfway between fluid and air)")
        ->check(CLI::Range(0.01f, 0.99f))
        ->capture_default_str();
    app.add_option("--surface-smoothing", o.surfaceSmoothing, "Colour-field smoothing length in metres (default one spacing)")
        ->check(CLI::Range(1e-4f, 1.0f));
}

void addWindowOptions(CLI::App& app, Options& o) {
    app.add_option("--quit-after", o.quitAfter, "Window: quit after drawing N frames (0: run until closed)")->check(CLI::Range(0, 100'000'000));
    app.add_option("--stop-at", o.stopAt,
                   "Window: pause at simulated frame N, every frame up to it taken once, and print its stats in one line "
                   "(the browser test's and the headless run's frame N compare)")
        ->check(CLI::Range(1, 100'000'000));
    app.add_option("--press", o.press, "Window: press KEY at drawn frame N (tests, demos), e.g. P@30 or space@10")
        ->type_name("KEY@N")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_flag("--paused", o.paused, "Window: start paused");
    app.add_option("--soak", o.soak,
                   "Window: the soak test, a seeded random walk of inputs for N drawn frames, then quit "
                   "(exit 1 if an invariant broke; docs/testing.md)")
        ->type_name("FRAMES")
        ->check(CLI::Range(1, 100'000'000));
    app.add_option("--soak-seed", o.soakSeed, "Window: the soak test's seed")->capture_default_str();
}

void addRunOptions(CLI::App& app, RunParse& r) {
    Options& o = r.o;
    app.add_option("scene", o.scene, "Scene file or shipped scene name (default: the demo's default scene)");
    app.add_flag("--headless", o.headless, "Run without a window and write the results to --out");
    app.add_flag("--check", o.check, "Validate the scene, print the resolved parameters and the stages that run");
    app.add_option("--frames", o.frames, "Frames to simulate")->check(CLI::Range(0, 10'000'000))->capture_default_str();
    app.add_option("--fps", o.fps, "Frames per simulated second: each frame advances exactly 1/F s")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
    app.add_option("--out", o.out, "Output folder (default: out/<scene name>)");
    app.add_option("--export-every", o.exportEvery, "Write DIR/particles_NNNNN.ply every K frames (0: never)")->check(CLI::Range(0, 10'000'000));
    app.add_option("--threads", o.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")->check(CLI::Range(1, 256));
    addSets(app, o.sets, "Override a scene key: a dotted name (solver.dt=0.0005) or an alias: " + aliasHelp());
    addDisplayOptions(app, r);
    addWindowOptions(app, o);
    app.add_option("--script", o.script,
                   "Timed input events (mouse force, keys, live settings, obstacle drags) from a TOML "
                   "file, in the window and headless (docs/play.md, \"Scripted input\")")
        ->type_name("FILE");
    app.add_option("--export-mesh-every", o.exportMeshEvery,
                   "Headless: write DIR/surface_NNNNN.ply (the marching-cubes mesh) every K frames (0: never)")
        ->check(CLI::Range(0, 10'000'000));
    r.inspect = app.add_option("--inspect", r.inspectId,
                               "Inspect fluid particle ID (0-based, the scene's initial order): its neighbours, density, pressure and "
                               "force terms, drawn into the frames and, headless, written to DIR/inspect.csv")
                    ->type_name("ID");
}

/// What CLI11 cannot check itself, after the parse.
void checkRun(RunParse& r) {
    Options& o = r.o;
    if (r.inspect->count() > 0) {
        // the scene's own count is checked once it has loaded (main.cpp)
        if (r.inspectId < 0 || r.inspectId >= kParticleLimit)
            throw CLI::ValidationError("--inspect", std::to_string(r.inspectId) + " is not a particle id; allowed: an id from 0 to the scene's count - 1");
        o.inspect = static_cast<std::uint32_t>(r.inspectId);
    }
    o.renderGiven = r.render->count() > 0;
    if (r.size->count() > 0) {
        parseSize(r.sizeText, 16, o.width, o.height);
        o.sizeGiven = true;
    }
    checkPress(o.press, {});
    checkOut(o.out);
    if (!o.renderGiven && (o.ui || o.sizeGiven || !o.video.empty())) o.render = "points";
    if (!o.headless && o.render == "none") o.render = "points";  // the window always draws something
    if (!o.headless && !o.renderGiven) o.render = "water";       // the window shows water unless asked otherwise
    // the water mode is untinted unless --color asks (headless as in the window: the speed tint read as
    // purple water in a calm tank)
    if (o.render == "water" && r.color->count() == 0) o.color = "water";
    if (o.ui && o.render == "none") throw CLI::ValidationError("--ui", "needs --render points (it draws the panel into the frames)");
    if (!o.video.empty() && o.render == "none" && o.headless)
        throw CLI::ValidationError("--video", "needs --render points (there is nothing to film with --render none)");
}

struct CompareParse {
    CompareOptions& o;
    CLI::Option* size = nullptr;
    std::string sizeText{};
};

void addCompareOptions(CLI::App& app, CompareParse& c) {
    CompareOptions& o = c.o;
    app.add_option("scene", o.scene, "Scene file or shipped scene name (default: the demo's default scene)");
    app.add_option("--left", o.left, "A setting of the left half (repeat for more)")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--right", o.right, "A setting of the right half (repeat for more)")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    addSets(app, o.sets, "A setting of both halves");
    app.add_option("--frames", o.frames, "Frames to simulate (headless)")->check(CLI::Range(0, 10'000'000))->capture_default_str();
    app.add_option("--fps", o.fps, "Frames per simulated second")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
    c.size = app.add_option("--size", c.sizeText, "The whole frame in pixels, WxH (default 1280x720; each half W/2 x H)")->type_name("WxH");
    app.add_option("--video", o.video, "Also write the frames as an H.264 MP4 through ffmpeg")->type_name("FILE.mp4");
    app.add_option("--out", o.out, "Output folder (default: out/<scene name>-compare)");
    app.add_option("--color", o.color, "Colour the particles by: water, speed, density or pressure")
        ->check(CLI::IsMember({"water", "speed", "density", "pressure"}))
        ->capture_default_str();
    app.add_option("--render", o.render, "What is drawn: points, surface, points+surface or water")
        ->check(CLI::IsMember({"points", "surface", "points+surface", "water"}))
        ->capture_default_str();
    app.add_option("--threads", o.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")->check(CLI::Range(1, 256));
    app.add_flag("--same-scale", o.sameScale, "One colour scale for both halves (default: each its own, as its single run draws it)");
    app.add_flag("--window", o.window, "Show the two views live in a window instead of writing frames");
    app.add_option("--quit-after", o.quitAfter, "Window: quit after drawing N frames (0: run until closed)")->check(CLI::Range(0, 100'000'000));
    app.add_flag("--paused", o.paused, "Window: start paused");
    app.add_option("--press", o.press, "Window: press KEY at drawn frame N (" + keyNameList(compareKeys()) + "), e.g. P@30")
        ->type_name("KEY@N")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void checkCompare(CompareParse& c) {
    CompareOptions& o = c.o;
    if (c.size->count() > 0) parseSize(c.sizeText, 32, o.width, o.height);
    checkPress(o.press, compareKeys());
    if (o.left.empty() && o.right.empty())
        throw CLI::ValidationError("--left/--right", "give at least one setting to compare, e.g. --left kernel=cubic_spline --right kernel=muller");
    for (const auto* list : {&o.left, &o.right, &o.sets})
        for (const std::string& kv : *list)
            if (kv.find('=') == std::string::npos || kv.front() == '=')
                throw CLI::ValidationError("--left/--right/--set", "'" + kv + "' is not KEY=VALUE (e.g. solver.B=3000)");
    // render=MODE on a side is its drawing, not a scene key: "mesh vs screen space" side by side
    const auto takeRender = [&](std::vector<std::string>& side, std::string& into, const char* name) {
        for (auto it = side.begin(); it != side.end();) {
            if (it->rfind("render=", 0) != 0) {
                ++it;
                continue;
            }
            into = it->substr(7);
            if (into != "points" && into != "surface" && into != "points+surface" && into != "water")
                throw CLI::ValidationError(name, "render=" + into + ": allowed: points, surface, points+surface, water");
            if (o.window) throw CLI::ValidationError(name, "render=" + into + ": a drawing per side is for the headless compare (the window draws both alike)");
            it = side.erase(it);
        }
    };
    takeRender(o.left, o.leftRender, "--left");
    takeRender(o.right, o.rightRender, "--right");
    checkOut(o.out);
}

struct StudyParse {
    StudyOptions& o;
    bool quick = false, full = false, tiny = false;
};

void addStudyOptions(CLI::App& app, StudyParse& s) {
    app.add_option("study", s.o.study, "Which study: accuracy (what accuracy costs in time) or validation (the physical claims, checked)")
        ->required()
        ->check(CLI::IsMember({"accuracy", "validation"}));
    app.add_option("--only", s.o.only, "validation: only the checks whose id starts with this (hydrostatic, martin_moyce, archimedes, ...)");
    app.add_flag("--quick", s.quick, "The docs' sweeps: fewer values, shorter runs (under 10 minutes on 2 cores)");
    app.add_flag("--full", s.full, "More values and longer settling (the default; takes longer)");
    app.add_flag("--tiny", s.tiny, "A seconds-long smoke run of every sweep (for tests)");
    app.add_option("--out", s.o.out, "Output folder (default out/study)");
    app.add_option("--threads", s.o.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")->check(CLI::Range(1, 256));
    app.add_flag("--no-plots", s.o.noPlots, "Write study.csv and summary.txt only (no gnuplot needed)");
}

void checkStudy(StudyParse& s) {
    if (s.quick + s.full + s.tiny > 1) throw CLI::ValidationError("--quick/--full/--tiny", "choose one of --quick, --full and --tiny");
    s.o.size = s.tiny ? "tiny" : (s.quick ? "quick" : "full");
    if (!s.o.only.empty() && s.o.study != "validation") throw CLI::ValidationError("--only", "applies to sphdemo study validation only");
    if (s.tiny && s.o.study == "validation") throw CLI::ValidationError("--tiny", "sphdemo study validation has --quick and --full");
}

void addBenchOptions(CLI::App& app, BenchOptions& b) {
    app.add_option("scene", b.scene, "Scene file or shipped scene name (default: the demo's default scene)");
    app.add_option("--seconds", b.seconds, "Simulated seconds timed at each resolution, from the scene's start")->check(CLI::Range(0.05, 60.0));
    app.add_option("--threads", b.threads, "Solver threads (default: OMP_NUM_THREADS, else all cores)")->check(CLI::Range(1, 256));
    addSets(app, b.sets, "Override a scene key before the resolutions are scaled (as for a run)");
}

/// `sphdemo ... --compare ...` is `sphdemo compare --window ...`: the flag anywhere, the rest compare's.
std::vector<std::string> arguments(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    const auto flag = std::find(args.begin(), args.end(), "--compare");
    if (flag != args.end()) {
        args.erase(flag);
        args.insert(args.begin(), {"compare", "--window"});
    }
    return args;
}

}  // namespace

std::optional<Command> parseCommandLine(int argc, char** argv, int& exitCode) {
    Command cmd;
    CLI::App app{kRunHelp, "sphdemo"};
    RunParse run{cmd.run};
    CompareParse compare{cmd.compare};
    StudyParse study{cmd.study};
    // A later option wins over an earlier one (scripts/run passes defaults the user may override).
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.set_version_flag("--version", std::string("sphdemo ") + SPHDEMO_VERSION);
    addRunOptions(app, run);
    CLI::App* compareCmd = app.add_subcommand("compare",
                                              "One scene run twice with different settings, drawn side by side.\n"
                                              "  sphdemo compare SCENE --left KEY=VALUE... --right KEY=VALUE... [--frames N] [--size WxH]\n"
                                              "                  [--video FILE.mp4] [--out DIR] [--window]\n"
                                              "  sphdemo --compare SCENE --left ... --right ...   (the same, in the window)\n"
                                              "KEY=VALUE are --set keys (docs/scene-format.md), e.g. kernel=muller, solver.B=3000, method=dfsph.");
    compareCmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    addCompareOptions(*compareCmd, compare);
    CLI::App* studyCmd = app.add_subcommand("study",
                                            "Measured trade-offs between accuracy and time.\n"
                                            "  sphdemo study accuracy [--quick|--full] [--out DIR] [--threads T] [--no-plots]\n"
                                            "  sphdemo study validation [--quick|--full] [--only ID] [--out DIR] [--threads T] [--no-plots]");
    addStudyOptions(*studyCmd, study);
    CLI::App* benchCmd = app.add_subcommand("bench",
                                            "How many particles of a scene this machine plays at real time: the scene's opening\n"
                                            "timed at its own spacing and at 2^(1/3) coarser and finer (half and twice the particles),\n"
                                            "the cost fitted as a power of the particle count (solver only, no drawing).\n"
                                            "  sphdemo bench SCENE [--seconds S] [--threads T] [--set KEY=VALUE]...");
    benchCmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    addBenchOptions(*benchCmd, cmd.bench);
    // one line naming the program (and the subcommand) for every refusal
    const auto program = [&] {
        return compareCmd->parsed() ? std::string("sphdemo compare")
               : studyCmd->parsed() ? std::string("sphdemo study")
               : benchCmd->parsed() ? std::string("sphdemo bench")
                                    : std::string("sphdemo");
    };
    app.failure_message([program](const CLI::App*, const CLI::Error& e) { return failureLine(program(), e.what()); });
    std::vector<std::string> args = arguments(argc, argv);
    std::reverse(args.begin(), args.end());  // CLI11 takes them last-first
    try {
        app.parse(args);
        if (compareCmd->parsed()) {
            checkCompare(compare);
            cmd.kind = Command::Kind::Compare;
        } else if (studyCmd->parsed()) {
            checkStudy(study);
            cmd.kind = Command::Kind::Study;
        } else if (benchCmd->parsed()) {
            cmd.kind = Command::Kind::Bench;
        } else {
            checkRun(run);
        }
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        exitCode = rc == 0 ? 0 : 2;
        return std::nullopt;
    }
    return cmd;
}

}  // namespace sph::app
