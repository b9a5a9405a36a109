#pragma once
// What the command line asks for (the contract in docs/command-line.md): a run of a scene (the window
// or headless), `sphdemo compare` and `sphdemo study`. Parsed by cli/command_line.cpp.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sph::app {

struct Options {
    std::string scene;             ///< name or path; empty = the default scene
    bool headless = false;
    bool check = false;
    std::string render = "none";   ///< headless drawing mode
    int frames = 300;
    double fps = 60.0;
    std::string out;               ///< empty = out/<scene name>
    int exportEvery = 0;           ///< 0 = no particle export
    int threads = 0;               ///< 0 = OpenMP's default (OMP_NUM_THREADS or all cores)
    std::vector<std::string> sets; ///< --set KEY=VALUE, in order
    // Drawing (window and headless)
    bool renderGiven = false;      ///< --render was on the command line
    int width = 1280, height = 720;  ///< --size WxH
    bool sizeGiven = false;
    bool ui = false;               ///< headless: draw the panel into the frames
    std::string video;             ///< --video FILE.mp4
    std::string color = "speed";   ///< colour quantity: water, speed, density, pressure
    bool halfPositions = false;    ///< --half-positions: GL_HALF_FLOAT vertex positions
    int quitAfter = 0;             ///< window: quit after this many drawn frames (0: never)
    int stopAt = 0;                ///< window: pause at this simulated frame and print its stats (0: never)
    std::vector<std::string> press;  ///< window: KEY@FRAME, a key pressed by the program at that frame
    bool paused = false;           ///< window: start paused
    float surfaceStep = 0.0f;      ///< marching-cubes grid step, m (0: h/2)
    float iso = 0.5f;              ///< colour-field iso-level
    float surfaceSmoothing = 0.0f; ///< colour-field smoothing length, m (0: one spacing)
    std::string waterQuality;      ///< the water mode's passes: "full", "half", "quarter" ("": the machine's default)
    int exportMeshEvery = 0;       ///< headless: DIR/surface_NNNNN.ply every K frames
    std::string script;            ///< --script FILE: timed input events (app/script.hpp)
    int soak = 0;                  ///< window: the soak test's random walk for this many drawn frames (app/soak.hpp)
    std::string notice;            ///< window: a line shown from its first frame (the page's bad URL parameter); not a flag
    std::uint64_t soakSeed = 1;
    bool sameScale = false;        ///< --compare window: one colour scale for both views
    std::optional<std::uint32_t> inspect;  ///< --inspect ID: follow this particle (inspector overlay, inspect.csv)
};

/// `sphdemo compare` (and `sphdemo --compare`, its window form).
struct CompareOptions {
    std::string scene;
    std::vector<std::string> sets;         ///< --set: both sides
    std::vector<std::string> left, right;  ///< --left, --right: one side each (after --set)
    /// `render=MODE` in --left or --right (taken out of those lists): that side's drawing, "" for --render's
    std::string leftRender, rightRender;
    int frames = 300;
    double fps = 60.0;
    int width = 1280, height = 720;        ///< the whole frame; each half is width/2 x height
    std::string video, out, color = "speed", render = "points";
    int threads = 0;
    bool window = false;
    int quitAfter = 0;                     ///< window: quit after this many drawn frames
    bool paused = false;
    std::vector<std::string> press;        ///< window: KEY@N (space, S, R, P, V, Esc)
    bool sameScale = false;                ///< one colour scale for both halves (else each its own, as a single run)
};

/// `sphdemo study STUDY`.
struct StudyOptions {
    std::string study = "accuracy";
    std::string size = "full";  ///< tiny, quick or full
    std::string out = "out/study";
    int threads = 0;
    bool noPlots = false;
    std::string only;  ///< validation: the checks whose id starts with this ("" = all)
};

/// `sphdemo bench SCENE`: how many particles of a scene this machine plays at real time.
struct BenchOptions {
    std::string scene;
    std::vector<std::string> sets;  ///< --set, applied before the resolutions are scaled
    double seconds = 1.0;           ///< simulated seconds timed at each resolution (the scene's opening)
    int threads = 0;
};

}  // namespace sph::app
