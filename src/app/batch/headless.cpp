// A headless run: the scene simulated frame by frame, each frame's row in stats.csv, and what the
// options ask for beside it: PNG frames or a video (drawn through EGL), PLY exports, surface meshes,
// inspect.csv. Every output file is written as NAME.part and renamed when the run ends, so a failed or
// killed run never leaves a truncated file under its final name.
#include "app/batch/headless.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <unistd.h>

#include <glm/geometric.hpp>

#include "app/record/frame_recorder.hpp"
#include "app/record/inspect_csv.hpp"
#include "app/record/stats_csv.hpp"
#include "app/runtime/assets.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "app/runtime/offscreen.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/runtime/script.hpp"
#include "app/ui/panel.hpp"
#include "render/renderer.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/particle_ply.hpp"

namespace sph::app {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string numbered(const char* stem, int frame) {
    char b[48];
    std::snprintf(b, sizeof b, "%s_%05d.ply", stem, frame);
    return b;
}

/// Everything headless drawing needs: the offscreen session, the renderer, a framebuffer and, with
/// --ui, the panel (or, with --inspect, the inspector's numbers).
struct HeadlessGraphics {
    OffscreenSession session;
    std::unique_ptr<render::Renderer> renderer;
    std::unique_ptr<render::OffscreenTarget> target;
    render::OrbitCamera camera;
    ViewSettings view;
    bool ui = false;
    float panelRight = 0.0f;
    double uploadMs = 0.0;
    std::vector<std::string> scenes;  // for the panel's picker, listed once
    PanelHistory history;
    PlaySettings play;  // shown in the panel (the script edits the solver's copy)
    std::vector<std::uint8_t> rgb;

    std::string init(const Options& o, const Scene& scene) {
        if (std::string err = session.start(o.ui || o.inspect, std::max(1.0f, o.height / 720.0f)); !err.empty()) return err;
        try {
            renderer = std::make_unique<render::Renderer>(scene.domain.min, scene.domain.max, scene.particleCount());
            target = std::make_unique<render::OffscreenTarget>(o.width, o.height);
        } catch (const render::GlError& e) {
            return e.what();
        }
        camera = sceneCamera(scene);
        view.quantity = colorQuantityFromName(o.color).value_or(ColorQuantity::Speed);
        view.positions = o.halfPositions ? render::PositionFormat::Half16 : render::PositionFormat::Float32;
        view.mode = renderModeFromName(o.render).value_or(RenderMode::Points);
        // headless frames are the same on every machine unless asked: the water's passes at full resolution
        view.water.divisor = waterDivisor(o.waterQuality.empty() ? "full" : o.waterQuality, false);
        ui = o.ui;
        if (ui) scenes = shippedScenes();
        return "";
    }

    /// Where the 3D view starts: right of the panel when it is drawn.
    [[nodiscard]] int sceneLeft(const Options& o) const {
        return ui ? static_cast<int>(panelRight > 0.0f ? panelRight : panelRightEstimate(std::max(1.0f, o.height / 720.0f))) : 0;
    }

    void drawPanel(const Options& o, const Scene& scene, const Snapshot& s, double wallFps) {
        history.push(s, scene.name, 1.0 / o.fps);
        PanelInput in;
        in.snapshot = &s;
        in.history = &history;
        in.sceneName = scene.name;
        in.sceneSpacing_m = scene.params.spacing;
        in.maxParticles = scene.maxParticles;
        in.scenes = scenes;
        in.fps = wallFps;
        in.frameSeconds = 1.0 / o.fps;
        in.realTimeRatio = wallFps / o.fps;
        in.surfaceUploadMs = uploadMs;
        in.play = &play;
        in.description = scene.description;
        in.notes = scene.notes;
        SolverParams params = s.params;
        std::vector<Effect> effects = s.effects;
        ViewSettings edited = view;
        PanelActions actions;
        session.imguiFrame(o.width, o.height, 1.0 / o.fps, s.frame == 0, [&] { app::drawPanel(in, params, effects, edited, actions); });
        panelRight = actions.panelRight_px;
    }

    /// Draws `s` and reads it back into rgb (upright).
    void frame(const Options& o, const Scene& scene, const Snapshot& s, double wallFps) {
        target->bind();
        uploadMs = uploadSnapshot(*renderer, s, view);
        drawSnapshot(*renderer, camera, s, view, scene.params.spacing, o.width, o.height, sceneLeft(o));
        if (ui) drawPanel(o, scene, s, wallFps);
        // --inspect without the panel: the inspector's numbers in a corner of the frame
        else if (session.hasImGui()) session.imguiFrame(o.width, o.height, 1.0 / o.fps, s.frame == 0, [&] { drawInspectorWindow(s, 8.0f, 8.0f); });
        render::readPixelsUpright(o.width, o.height, rgb);
    }
};

/// One headless run: its output files, the solver, the script and the frame loop.
class HeadlessRun final : public ScriptTarget {
public:
    HeadlessRun(const Options& o, const Scene& scene)
        : o_(o), scene_(scene), drawing_(o.render != "none"),
          dir_(o.out.empty() ? fs::path("out") / scene.folderName() : fs::path(o.out)) {
        const RenderMode mode = renderModeFromName(o.render).value_or(RenderMode::Points);
        // the surface is computed only when it is drawn or exported
        surface_ = {(drawing_ && showsSurface(mode)) || o.exportMeshEvery > 0, o.surfaceStep, o.iso, o.surfaceSmoothing};
        play_.gravity = glm::length(scene.params.gravity);
    }

    /// The run; returns the exit code.
    int run() {
        if (const int rc = prepare(); rc != 0) return rc;
        solver_ = std::make_unique<Solver>(scene_.setup());
        solver_->prime();
        if (const int rc = openInspect(); rc != 0) return rc;
        stats_ = std::make_unique<StatsCsv>(csvFile_.get(), *solver_, drawing_, surface_.enabled);
        start_ = Clock::now();
        if (!writeFrame(0, 0)) return fail(error_);
        const auto loopStart = Clock::now();  // the real-time factor leaves out the start-up
        for (int frame = 1; frame <= o_.frames; ++frame) {
            next_ = runDueEvents(script_, next_, solver_->time(), *this);
            solver_->resetTimers();
            const int steps = solver_->advance(1.0 / o_.fps);
            if (solver_->failed()) return blewUp(frame, steps);
            if (!writeFrame(frame, steps)) return fail(error_);
            progress(frame, steps);
        }
        return finish(std::chrono::duration<double>(Clock::now() - loopStart).count());
    }

    // ScriptTarget: the events act on the solver directly, as the window's act on its solver thread
    Ray screenRay(glm::vec2 screen) override {
        Snapshot at;
        at.tankOffset = solver_->tankOffset();
        // fractions of the 3D view: right of the panel when it is drawn (--ui)
        const int left = drawing_ ? gfx_.sceneLeft(o_) : 0;
        return pickRay(drawing_ ? gfx_.camera : sceneCamera(scene_), at, o_.width, o_.height, left, left + screen.x * (o_.width - left),
                       screen.y * o_.height);
    }
    void runCommand(std::function<void(Solver&)> command) override { command(*solver_); }
    void key(const std::string& name) override {
        SolverParams p = solver_->params();
        PlayKeyResult r;
        if (playKey(name, play_, p, r)) {
            if (r.tilted) solver_->setParams(p);
            if (r.shake) solver_->shake(Shake{});
        } else if (name == "R") {
            Scene again = scene_;
            again.params = solver_->params();
            again.effects = solver_->effects();
            *solver_ = Solver(again.setup());
            solver_->prime();
            if (following_) solver_->inspect(following_);  // the same id in the new run
        }  // the window's other keys (pause, step, panel, record, screenshot, quit): every frame is written here
    }
    void set(const SolverParams& params, const std::vector<Effect>& effects) override {
        solver_->setParams(params);
        if (effects != solver_->effects()) solver_->setEffects(effects);
    }
    void inspect(std::optional<std::uint32_t> particle) override {
        following_ = particle;
        solver_->inspect(following_);
    }
    PlaySettings& playSettings() override { return play_; }

private:
    /// The script, the drawing, the folder, stats.csv and the recorders, in that order; 0 or an exit code.
    int prepare() {
        if (!o_.script.empty()) {
            try {
                script_ = loadScript(o_.script, scene_, o_.sets);
            } catch (const SceneError& e) {
                std::cerr << "sphdemo: " << e.what() << "\n";
                return 2;
            }
        }
        if (drawing_) {
            if (const std::string err = gfx_.init(o_, scene_); !err.empty()) {
                std::cerr << "sphdemo: cannot render headless: " << err << " (no usable EGL/OpenGL 3.3; --render none still simulates)\n";
                return 1;
            }
        }
        if (!o_.video.empty() && !ffmpegAvailable()) return say(ffmpegMissingMessage());
        std::error_code ec;
        fs::create_directories(dir_, ec);
        if (ec || !fs::is_directory(dir_))
            return say("cannot create the output folder " + dir_.string() + ": " + (ec ? ec.message() : "a file of that name exists"));
        if (const std::string e = csvFile_.open(dir_ / "stats.csv"); !e.empty()) return say(e);
        std::string err;
        if (drawing_ && (o_.renderGiven || o_.video.empty())) pngs_ = FrameRecorder::pngSequence(dir_, 0, err);  // PNG frames unless only a video
        if (err.empty() && !o_.video.empty()) video_ = FrameRecorder::video(o_.video, o_.width, o_.height, o_.fps, err);
        return err.empty() ? 0 : say(err);
    }

    /// inspect.csv with --inspect or a script's inspect events.
    int openInspect() {
        following_ = o_.inspect;
        const bool scripted = std::any_of(script_.begin(), script_.end(), [](const ScriptEvent& e) { return e.kind == ScriptEvent::Kind::Inspect; });
        if (!o_.inspect && !scripted) return 0;
        if (o_.inspect) solver_->inspect(*o_.inspect);
        if (const std::string e = inspectFile_.open(dir_ / "inspect.csv"); !e.empty()) return say(e);
        writeInspectHeader(inspectFile_.get());
        return 0;
    }

    int say(const std::string& what) const {
        std::cerr << "sphdemo: " << what << "\n";
        return 1;
    }

    /// Draws frame `frame` and writes its rows and exports; false (error_ set) once a write failed.
    bool writeFrame(int frame, int steps) {
        if (!drawFrame(frame, steps)) return false;
        const fs::path csvPath = dir_ / "stats.csv";
        if (!stats_->row(frame, frame == 0 ? 0.0 : frame / o_.fps, steps, *solver_, drawing_ ? &snap_.stats : nullptr)) {
            error_ = "cannot write " + csvPath.string() + ": " + std::strerror(errno);
            return false;
        }
        if (o_.exportEvery > 0 && frame % o_.exportEvery == 0) {
            if (const std::string err = writeParticlesPly(dir_ / numbered("particles", frame), *solver_); !err.empty()) {
                error_ = err;
                return false;
            }
            // the foam's diffuse particles in their own file, while the effect runs
            if (solver_->observer(Effect::Foam)) {
                if (const std::string err = writeDiffusePly(dir_ / numbered("diffuse", frame), *solver_); !err.empty()) {
                    error_ = err;
                    return false;
                }
            }
            ++exports_;
        }
        if (inspectFile_.get() && !writeInspectRow(inspectFile_.get(), frame, *solver_)) {
            error_ = "cannot write " + (dir_ / "inspect.csv").string() + ": " + std::strerror(errno);
            return false;
        }
        return true;
    }

    /// The surface (and its mesh export) and the picture of frame `frame`, queued to the recorders.
    bool drawFrame(int frame, int steps) {
        if (surface_.enabled) {
            computeSurface(*solver_, surface_, surfaceGrid_, snap_);
            stats_->setSurface(snap_);
            if (o_.exportMeshEvery > 0 && frame % o_.exportMeshEvery == 0) {
                if (const std::string err = surface::writeMeshPly(dir_ / numbered("surface", frame), snap_.mesh, solver_->time()); !err.empty()) {
                    error_ = err;
                    return false;
                }
                ++meshes_;
            }
        }
        if (!drawing_) return true;
        fillSnapshot(*solver_, gfx_.view.quantity, frame, steps, 1, snap_);
        const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
        gfx_.frame(o_, scene_, snap_, frame > 0 && wall > 0 ? frame / wall : 0.0);
        stats_->setColor(snap_);
        for (FrameRecorder* r : {pngs_.get(), video_.get()}) {
            if (!r) continue;
            if (r->failed()) {
                error_ = r->error();
                return false;
            }
            // the last recorder takes the frame, the first a copy
            r->push(r == video_.get() || !video_ ? std::move(gfx_.rgb) : gfx_.rgb, o_.width, o_.height);
        }
        return true;
    }

    void progress(int frame, int steps) const {
        if (!tty_) return;
        std::printf("\rframe %d/%d  t = %.3f s  %d steps/frame  %.2f ms/step   ", frame, o_.frames, frame / o_.fps, steps,
                    solver_->stepMs() / std::max(1, solver_->timedSteps()));
        std::fflush(stdout);
    }

    /// Drops the part files, closes the recorders, says why; exit 1.
    int fail(const std::string& what) {
        csvFile_.discard();
        inspectFile_.discard();
        if (pngs_) pngs_->finish();
        if (video_) video_->finish();
        if (!what.empty()) std::cerr << "\nsphdemo: " << what << "\n";
        return 1;
    }

    /// The blow-up guard gave up: the last good state is kept, the record up to it is complete (it keeps
    /// its name); says why and leaves with code 3.
    int blewUp(int frame, int steps) {
        const fs::path csvPath = dir_ / "stats.csv";
        std::string e = stats_->row(frame, solver_->time(), steps, *solver_) ? csvFile_.commit() : "cannot write " + csvPath.string();
        if (inspectFile_.get()) {
            const std::string ie = writeInspectRow(inspectFile_.get(), frame, *solver_) ? inspectFile_.commit()
                                                                                         : "cannot write " + (dir_ / "inspect.csv").string();
            if (e.empty()) e = ie;
        }
        if (pngs_) pngs_->finish();
        if (video_) video_->finish();
        if (!e.empty()) std::cerr << "\nsphdemo: " << e << "\n";
        std::fprintf(stderr,
                     "%ssphdemo: the simulation blew up in frame %d (t = %.4f s): %s. Try a smaller solver.dt, a lower B or "
                     "solver.adaptive_dt = true.\n",
                     tty_ ? "\n" : "", frame, solver_->time(), solver_->failure().c_str());
        return 3;
    }

    /// Closes the recorders, commits the files and prints the summary; 0 or 1.
    int finish(double loopSeconds) {
        std::string err;
        if (pngs_) err = pngs_->finish();
        if (video_) {
            const std::string verr = video_->finish();
            if (err.empty()) err = verr;
        }
        if (!err.empty()) return fail(err);
        if (inspectFile_.get()) {
            if (const std::string e = inspectFile_.commit(); !e.empty()) return fail(e);
        }
        const fs::path csvPath = dir_ / "stats.csv";
        if (const std::string e = csvFile_.commit(); !e.empty()) return fail(e);
        if (tty_) std::printf("\n");
        std::printf("sphdemo: %s: %d frames (%.3f s simulated, %zu particles) -> %s", scene_.name.c_str(), o_.frames, o_.frames / o_.fps,
                    solver_->state().size(), csvPath.string().c_str());
        if (exports_) std::printf(" and %d PLY file(s)", exports_);
        if (meshes_) std::printf(", %d surface mesh(es)", meshes_);
        if (pngs_) std::printf(", %d PNG frame(s) %dx%d", pngs_->framesWritten(), o_.width, o_.height);
        if (video_) std::printf(", video %s", o_.video.c_str());
        const double simulated = o_.frames / o_.fps;
        std::printf("; %.2f s simulated in %.2f s: %.3gx real time\n", simulated, loopSeconds, loopSeconds > 0.0 ? simulated / loopSeconds : 0.0);
        return 0;
    }

    const Options& o_;
    const Scene& scene_;
    const bool drawing_;
    const fs::path dir_;
    const bool tty_ = isatty(STDOUT_FILENO) != 0;
    SurfaceSettings surface_;
    std::vector<ScriptEvent> script_;
    std::size_t next_ = 0;
    HeadlessGraphics gfx_;
    PartFile csvFile_, inspectFile_;
    std::unique_ptr<FrameRecorder> pngs_, video_;
    std::unique_ptr<Solver> solver_;
    std::unique_ptr<StatsCsv> stats_;
    std::optional<std::uint32_t> following_;  // --inspect, then the script's inspect events
    PlaySettings play_;
    Snapshot snap_;
    surface::ScalarGrid surfaceGrid_;
    Clock::time_point start_;
    std::string error_;
    int exports_ = 0, meshes_ = 0;
};

}  // namespace

int runHeadless(const Options& options, const Scene& scene) { return HeadlessRun(options, scene).run(); }

}  // namespace sph::app
