#include "app/batch/headless.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <memory>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

#include <glm/geometric.hpp>

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include "app/runtime/assets.hpp"
#include "app/runtime/egl_context.hpp"
#include "app/record/frame_recorder.hpp"
#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/panel.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/runtime/script.hpp"
#include "render/renderer.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/frame_stats.hpp"
#include "sim/io/particle_ply.hpp"

namespace sph::app {

namespace {

std::string optional(const std::optional<double>& v) {
    if (!v) return "";  // not computed by this scene's stages
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", *v);
    return b;
}

std::string plyName(int frame) {
    char b[32];
    std::snprintf(b, sizeof b, "particles_%05d.ply", frame);
    return b;
}

class StatsCsv {
public:
    /// `color`: frames are drawn, so each row also names the colour quantity and the legend's range.
    StatsCsv(std::FILE* f, const Solver& solver, bool color, bool surface)
        : f_(f), color_(color), surface_(surface), stages_(solver.stages()), bodies_(0) {
        std::fprintf(f_, "frame,time_s,steps,dt_s,particles,neighbors_avg,density_err_avg_pct,density_err_max_pct,"
                         "kinetic_energy_J,max_speed_mps,mean_height_m,clamps,ms_step");
        for (Stage s : solver.stages()) std::fprintf(f_, ",ms_%s", std::string(stageName(s)).c_str());
        std::fprintf(f_, ",dt_limit,dt_min_s,sound_speed_mps,cfl_number,retries");
        if (color_) std::fprintf(f_, ",color,color_min,color_max");
        if (surface_) std::fprintf(f_, ",triangles,ms_surface_field,ms_surface_mesh");
        // appended with the pressure solvers (the columns above keep their places)
        std::fprintf(f_, ",compression_avg_pct,compression_max_pct,method,solver_iterations,divergence_iterations,"
                         "divergence_err_pct,solver_capped_steps");
        // appended with play (the columns above keep their places): totals since the start, the mouse
        // force of the frame, and each body's centre
        std::fprintf(f_, ",emitted,drained,solid_contacts,pointer");
        for (const Solid& b : solver.solids())
            if (b.body) std::fprintf(f_, ",body%zu_x_m,body%zu_y_m,body%zu_z_m", bodies_, bodies_, bodies_), ++bodies_;
        std::fprintf(f_, "\n");
    }
    void setSurface(const Snapshot& s) {
        char b[96];
        std::snprintf(b, sizeof b, ",%zu,%.4f,%.4f", s.mesh.triangleCount(), s.surfaceTimings.fieldMs, s.surfaceTimings.meshMs);
        surfaceCells_ = b;
    }
    void setColor(const Snapshot& s) {
        char b[96];
        std::snprintf(b, sizeof b, ",%s,%.6g,%.6g", std::string(colorQuantityName(s.quantity)).c_str(), s.rangeMin,
                      s.rangeMax);
        colorCells_ = b;
    }
    /// Returns false when the write failed (e.g. a full disk).
    /// `known`: the frame's measurements if they were taken already (for the drawn frame).
    bool row(int frame, double time, int steps, const Solver& solver, const FrameStats* known = nullptr) {
        const FrameStats st = known ? *known : measure(solver);
        const int n = std::max(1, solver.timedSteps());
        const double dt = steps > 0 ? (time - lastTime_) / steps : 0.0;
        std::fprintf(f_, "%d,%.6f,%d,%.6g,%zu,%s,%s,%s,%.6g,%.6g,%.6g,%llu,%.4f", frame, time, steps, dt, st.particles,
                     optional(st.neighborsAvg).c_str(), optional(st.densityErrAvgPct).c_str(),
                     optional(st.densityErrMaxPct).c_str(), st.kineticEnergyJ, st.maxSpeedMps, st.meanHeightM,
                     static_cast<unsigned long long>(solver.clampCount()), steps > 0 ? solver.stepMs() / n : 0.0);
        // the header's stages (the mouse force's external stage comes and goes; its time is in ms_step)
        for (Stage s : stages_) std::fprintf(f_, ",%.4f", steps > 0 ? solver.stageMs(s) / n : 0.0);
        const StepReport& r = solver.report();
        std::fprintf(f_, ",%s,%.6g,%.6g,%.4f,%llu", steps > 0 ? std::string(r.limit).c_str() : "",
                     steps > 0 ? r.dtMin : 0.0, soundSpeed(solver.params()), steps > 0 ? r.cflNumber : 0.0,
                     static_cast<unsigned long long>(solver.retryCount()));
        if (color_) std::fputs(colorCells_.c_str(), f_);
        if (surface_) std::fputs(surfaceCells_.c_str(), f_);
        const Solver::SolveTotals& t = solver.solveTotals();
        const bool dfsph = solver.params().method == PressureMethod::Dfsph && solver.has(Effect::Pressure);
        std::fprintf(f_, ",%s,%s,%s,%.4g,%.4g,%s,%d", optional(st.compressionAvgPct).c_str(), optional(st.compressionMaxPct).c_str(),
                     std::string(methodName(solver.params().method)).c_str(), steps > 0 ? static_cast<double>(t.iterations) / n : 0.0,
                     steps > 0 ? static_cast<double>(t.divergenceIterations) / n : 0.0,
                     dfsph && steps > 0 ? optional(static_cast<double>(t.divergenceErrPct)).c_str() : "", t.cappedSteps);
        const auto& ptr = solver.pointer();
        std::fprintf(f_, ",%llu,%llu,%llu,%s", static_cast<unsigned long long>(solver.emittedCount()),
                     static_cast<unsigned long long>(solver.drainedCount()), static_cast<unsigned long long>(solver.solidContacts()),
                     !ptr ? "" : ptr->strength >= 0.0f ? "push" : "pull");
        std::size_t k = 0;
        for (const Solid& b : solver.solids())
            if (b.body && k++ < bodies_) std::fprintf(f_, ",%.5f,%.5f,%.5f", b.position.x, b.position.y, b.position.z);
        std::fprintf(f_, "\n");
        lastTime_ = time;
        return std::fflush(f_) == 0 && !std::ferror(f_);
    }

private:
    std::FILE* f_;
    bool color_, surface_;
    std::string colorCells_, surfaceCells_;
    double lastTime_ = 0.0;
    std::vector<Stage> stages_;
    std::size_t bodies_;
};

/// The force effects in registry order: inspect.csv's effect columns.
std::vector<Effect> forceEffects() {
    std::vector<Effect> v;
    for (std::size_t k = 0; k < effectCount(); ++k)
        if (effectInfo(effectAt(k)).kind == EffectKind::Force) v.push_back(effectAt(k));
    return v;
}
/// The force effects inspect.csv began with (viscosity, gravity, external) stand before a_sum; effects
/// registered after them are appended after pressure_from_solve, so every earlier column keeps its place.
constexpr std::size_t kEffectsBeforeSum = 3;

/// DIR/inspect.csv (--inspect): one row per frame with the inspected particle of the frame's last step.
void writeInspectHeader(std::FILE* f) {
    std::fprintf(f, "frame,time_s,id,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,density,pressure_pa,neighbors,wall_neighbors");
    const auto term = [f](std::string_view t) {
        const std::string n(t);
        std::fprintf(f, ",a_%s_x,a_%s_y,a_%s_z", n.c_str(), n.c_str(), n.c_str());
    };
    const std::vector<Effect> effects = forceEffects();
    term("pressure");
    term("walls");
    for (std::size_t k = 0; k < effects.size() && k < kEffectsBeforeSum; ++k) term(effectName(effects[k]));
    term("sum");
    term("solver");
    std::fprintf(f, ",pressure_from_solve");
    for (std::size_t k = kEffectsBeforeSum; k < effects.size(); ++k) term(effectName(effects[k]));
    std::fprintf(f, "\n");
}

bool writeInspectRow(std::FILE* f, int frame, const Solver& solver) {
    const std::optional<Inspection>& in = solver.inspection();
    const std::vector<Effect> effects = forceEffects();
    if (!in) {
        // gone (drained): the frame, its time and empty cells
        const std::size_t columns = 13 + 3 * (effects.size() + 4) + 1;
        std::fprintf(f, "%d,%.6f%s\n", frame, solver.time(), std::string(columns - 2, ',').c_str());
        return std::fflush(f) == 0 && !std::ferror(f);
    }
    std::fprintf(f, "%d,%.6f,%u,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.7g,%.7g,%zu,%zu", frame, in->time_s, in->id, in->position.x, in->position.y,
                 in->position.z, in->velocity.x, in->velocity.y, in->velocity.z, in->density, in->pressure, in->neighbors.size(),
                 in->wallNeighbors);
    const auto term = [f](glm::vec3 a) { std::fprintf(f, ",%.6g,%.6g,%.6g", a.x, a.y, a.z); };
    const ForceTerms& t = in->terms;
    term(t.pressure);
    term(t.walls);
    for (std::size_t k = 0; k < effects.size() && k < kEffectsBeforeSum; ++k) term(t.effect(effects[k]));
    term(t.sum());
    term(in->acceleration);
    std::fprintf(f, ",%d", in->pressureFromSolve ? 1 : 0);
    for (std::size_t k = kEffectsBeforeSum; k < effects.size(); ++k) term(t.effect(effects[k]));
    std::fprintf(f, "\n");
    return std::fflush(f) == 0 && !std::ferror(f);
}

/// Everything headless drawing needs: the EGL context, the renderer, an offscreen framebuffer and, with
/// --ui, the panel. Built before any file is written, so a machine without EGL leaves nothing behind.
struct HeadlessGraphics {
    std::unique_ptr<EglContext> egl;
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
    bool imgui = false;  // the panel (--ui) or the inspector's numbers (--inspect)

    ~HeadlessGraphics() {
        if (imgui) {
            ImGui_ImplOpenGL3_Shutdown();
            ImGui::DestroyContext();
        }
        target.reset();
        renderer.reset();
    }

    std::string init(const Options& o, const Scene& scene) {
        std::string err;
        egl = EglContext::create(err);
        if (!egl) return err;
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
        if (o.ui || o.inspect) {
            IMGUI_CHECKVERSION();
            ImGui::CreateContext();
            setupImGuiStyle(std::max(1.0f, o.height / 720.0f));
            imgui = true;
            if (!ImGui_ImplOpenGL3_Init("#version 330")) return "the ImGui OpenGL3 backend did not start";
            scenes = shippedScenes();
            ui = o.ui;
        }
        return "";
    }

    /// One ImGui frame of what `draw` draws, over the frame in the framebuffer.
    template <class F>
    static void imguiFrame(const Options& o, const Snapshot& s, F draw) {
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(o.width), static_cast<float>(o.height));
        io.DeltaTime = static_cast<float>(1.0 / o.fps);
        // Twice on the first frame: ImGui sizes a new window's contents in the frame before it draws it.
        for (int pass = s.frame == 0 ? 0 : 1; pass < 2; ++pass) {
            ImGui_ImplOpenGL3_NewFrame();
            ImGui::NewFrame();
            draw();
            ImGui::Render();
        }
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }

    /// Draws `s` and reads it back into rgb (upright).
    void frame(const Options& o, const Scene& scene, const Snapshot& s, double wallFps) {
        target->bind();
        uploadMs = uploadSnapshot(*renderer, s, view);
        const float fontScale = std::max(1.0f, o.height / 720.0f);
        // With the panel, the scene centres in the part of the frame the panel leaves free.
        // With the panel, the 3D view takes the part of the frame right of it.
        const float left = ui ? (panelRight > 0.0f ? panelRight : panelRightEstimate(fontScale)) : 0.0f;
        drawSnapshot(*renderer, camera, s, view, scene.params.spacing, o.width, o.height, static_cast<int>(left));
        if (ui) {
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
            ViewSettings view2 = view;
            PanelActions actions;
            imguiFrame(o, s, [&] { drawPanel(in, params, effects, view2, actions); });
            panelRight = actions.panelRight_px;
        } else if (imgui) {
            // --inspect without the panel: the inspector's numbers in a corner of the frame
            imguiFrame(o, s, [&] { drawInspectorWindow(s, 8.0f, 8.0f); });
        }
        render::readPixelsUpright(o.width, o.height, rgb);
    }
};

}  // namespace

int runHeadless(const Options& o, const Scene& scene) {
    namespace fs = std::filesystem;
    const bool drawing = o.render != "none";
    const RenderMode mode = renderModeFromName(o.render).value_or(RenderMode::Points);
    // The surface is computed only when it is drawn or exported.
    SurfaceSettings surfaceSettings{(drawing && showsSurface(mode)) || o.exportMeshEvery > 0, o.surfaceStep, o.iso,
                                    o.surfaceSmoothing};
    std::vector<ScriptEvent> script;
    if (!o.script.empty()) {
        try {
            script = loadScript(o.script, scene, o.sets);
        } catch (const SceneError& e) {
            std::cerr << "sphdemo: " << e.what() << "\n";
            return 2;
        }
    }
    HeadlessGraphics gfx;
    if (drawing) {
        const std::string err = gfx.init(o, scene);
        if (!err.empty()) {
            std::cerr << "sphdemo: cannot render headless: " << err
                      << " (no usable EGL/OpenGL 3.3; --render none still simulates)\n";
            return 1;
        }
    }
    if (!o.video.empty() && !ffmpegAvailable()) {
        std::cerr << "sphdemo: " << ffmpegMissingMessage() << "\n";
        return 1;
    }
    const fs::path dir = o.out.empty() ? fs::path("out") / scene.folderName() : fs::path(o.out);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        std::cerr << "sphdemo: cannot create the output folder " << dir.string() << ": "
                  << (ec ? ec.message() : "a file of that name exists") << "\n";
        return 1;
    }
    // stats.csv (and inspect.csv) are written as NAME.part and renamed when the run ends (a run that
    // fails to write, or is killed, never leaves a truncated NAME)
    const fs::path csvPath = dir / "stats.csv";
    PartFile csvFile;
    if (const std::string e = csvFile.open(csvPath); !e.empty()) {
        std::cerr << "sphdemo: " << e << "\n";
        return 1;
    }
    std::FILE* csv = csvFile.get();
    // PNG frames unless only a video was asked for.
    std::unique_ptr<FrameRecorder> pngs, video;
    std::string recErr;
    if (drawing && (o.renderGiven || o.video.empty())) {
        pngs = FrameRecorder::pngSequence(dir, 0, recErr);
    }
    if (recErr.empty() && !o.video.empty()) video = FrameRecorder::video(o.video, o.width, o.height, o.fps, recErr);
    if (!recErr.empty()) {
        std::cerr << "sphdemo: " << recErr << "\n";
        return 1;
    }

    Solver solver(scene.setup());
    solver.prime();
    PartFile inspectFile;
    std::FILE* inspectCsv = nullptr;
    const fs::path inspectPath = dir / "inspect.csv";
    std::optional<std::uint32_t> following = o.inspect;  // --inspect, then the script's inspect events
    const bool scriptInspects =
        std::any_of(script.begin(), script.end(), [](const ScriptEvent& e) { return e.kind == ScriptEvent::Kind::Inspect; });
    if (o.inspect || scriptInspects) {
        if (o.inspect) solver.inspect(*o.inspect);
        if (const std::string e = inspectFile.open(inspectPath); !e.empty()) {
            std::cerr << "sphdemo: " << e << "\n";
            return 1;
        }
        inspectCsv = inspectFile.get();
        writeInspectHeader(inspectCsv);
    }
    PlaySettings play;
    play.gravity = glm::length(scene.params.gravity);
    std::size_t nextEvent = 0;
    const render::OrbitCamera scriptCamera = sceneCamera(scene);
    // The script's events due by the start of this frame, applied as the window applies the player's.
    const auto runScript = [&] {
        for (; nextEvent < script.size() && script[nextEvent].time_s <= solver.time() + 1e-9; ++nextEvent) {
            const ScriptEvent& e = script[nextEvent];
            switch (e.kind) {
                case ScriptEvent::Kind::Pointer:
                case ScriptEvent::Kind::Drag: {
                    Ray ray = e.ray.value_or(Ray{});
                    if (e.screen) {
                        Snapshot at;
                        at.tankOffset = solver.tankOffset();
                        // fractions of the 3D view: right of the panel when it is drawn (--ui)
                        const int left = drawing && gfx.ui ? static_cast<int>(gfx.panelRight > 0.0f ? gfx.panelRight : panelRightEstimate(std::max(1.0f, o.height / 720.0f))) : 0;
                        ray = pickRay(drawing ? gfx.camera : scriptCamera, at, o.width, o.height, left,
                                      left + e.screen->x * (o.width - left), e.screen->y * o.height);
                    }
                    playCommand(e, ray, play)(solver);
                    break;
                }
                case ScriptEvent::Kind::Key: {
                    SolverParams p = solver.params();
                    PlayKeyResult r;
                    if (playKey(e.key, play, p, r)) {
                        if (r.tilted) solver.setParams(p);
                        if (r.shake) solver.shake(Shake{});
                    } else if (e.key == "R") {
                        Scene again = scene;
                        again.params = solver.params();
                        again.effects = solver.effects();
                        solver = Solver(again.setup());
                        solver.prime();
                        if (following) solver.inspect(following);  // the same id in the new run
                    }  // the window's other keys (pause, step, panel, record, screenshot, quit): every frame is written here
                    break;
                }
                case ScriptEvent::Kind::Set:
                    solver.setParams(paramsForSet(e, play));
                    if (e.effects != solver.effects()) solver.setEffects(e.effects);
                    break;
                case ScriptEvent::Kind::Inspect:
                    following = e.particle;
                    solver.inspect(following);
                    break;
            }
        }
    };
    StatsCsv stats(csv, solver, drawing, surfaceSettings.enabled);
    surface::ScalarGrid surfaceGrid;
    const bool tty = isatty(STDOUT_FILENO) != 0;
    int exportCount = 0;
    const auto exportFrame = [&](int frame) {
        if (o.exportEvery <= 0 || frame % o.exportEvery != 0) return true;
        const std::string err = writeParticlesPly(dir / plyName(frame), solver);
        if (!err.empty()) {
            std::cerr << "\nsphdemo: " << err << "\n";
            return false;
        }
        ++exportCount;
        return true;
    };
    const auto fail = [&](const std::string& what) {
        csvFile.discard();
        inspectFile.discard();
        if (pngs) pngs->finish();
        if (video) video->finish();
        if (!what.empty()) std::cerr << "\nsphdemo: " << what << "\n";
        return 1;
    };
    Snapshot snap;
    std::string meshError;
    int meshCount = 0;
    const auto start = std::chrono::steady_clock::now();
    // Draws frame `frame` and queues it (and exports its surface); false once a write has failed.
    const auto drawFrame = [&](int frame, int steps) {
        if (surfaceSettings.enabled) {
            computeSurface(solver, surfaceSettings, surfaceGrid, snap);
            stats.setSurface(snap);
            if (o.exportMeshEvery > 0 && frame % o.exportMeshEvery == 0) {
                char name[32];
                std::snprintf(name, sizeof name, "surface_%05d.ply", frame);
                const std::string err = surface::writeMeshPly(dir / name, snap.mesh, solver.time());
                if (!err.empty()) {
                    meshError = err;
                    return false;
                }
                ++meshCount;
            }
        }
        if (!drawing) return true;
        fillSnapshot(solver, gfx.view.quantity, frame, steps, 1, snap);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        gfx.frame(o, scene, snap, frame > 0 && wall > 0 ? frame / wall : 0.0);
        stats.setColor(snap);
        if (pngs) {
            if (pngs->failed()) return false;
            pngs->push(video ? gfx.rgb : std::move(gfx.rgb), o.width, o.height);
        }
        if (video) {
            if (video->failed()) return false;
            video->push(std::move(gfx.rgb), o.width, o.height);
        }
        return true;
    };
    const auto recorderError = [&] {
        if (!meshError.empty()) return meshError;
        if (pngs && pngs->failed()) return pngs->error();
        if (video && video->failed()) return video->error();
        return std::string();
    };

    if (!drawFrame(0, 0)) return fail(recorderError());
    if (!stats.row(0, 0.0, 0, solver, drawing ? &snap.stats : nullptr)) return fail("cannot write " + csvPath.string() + ": " + std::strerror(errno));
    if (!exportFrame(0)) return fail("");
    if (inspectCsv && !writeInspectRow(inspectCsv, 0, solver)) return fail("cannot write " + inspectPath.string() + ": " + std::strerror(errno));
    const double frameSeconds = 1.0 / o.fps;
    // The real-time factor leaves out the start-up (scene, wall particles, GL context, frame 0).
    const auto loopStart = std::chrono::steady_clock::now();
    for (int frame = 1; frame <= o.frames; ++frame) {
        runScript();
        solver.resetTimers();
        const int steps = solver.advance(frameSeconds);
        if (solver.failed()) {
            // The blow-up guard gave up: the last good state is kept; say why and leave with code 3.
            // the record up to the failure is complete: it keeps its name
            const bool written = stats.row(frame, solver.time(), steps, solver);
            std::string e = written ? csvFile.commit() : "cannot write " + csvPath.string();
            if (inspectCsv) {
                const std::string ie = writeInspectRow(inspectCsv, frame, solver) ? inspectFile.commit() : "cannot write " + inspectPath.string();
                if (e.empty()) e = ie;
            }
            if (pngs) pngs->finish();
            if (video) video->finish();
            if (!e.empty()) std::cerr << "\nsphdemo: " << e << "\n";
            std::fprintf(stderr, "%ssphdemo: the simulation blew up in frame %d (t = %.4f s): %s. Try a smaller solver.dt, a lower B or "
                         "solver.adaptive_dt = true.\n", tty ? "\n" : "", frame, solver.time(), solver.failure().c_str());
            return 3;
        }
        const double t = frame / o.fps;
        if (!drawFrame(frame, steps)) return fail(recorderError());
        if (!stats.row(frame, t, steps, solver, drawing ? &snap.stats : nullptr)) return fail("cannot write " + csvPath.string() + ": " + std::strerror(errno));
        if (!exportFrame(frame)) return fail("");
        if (inspectCsv && !writeInspectRow(inspectCsv, frame, solver)) return fail("cannot write " + inspectPath.string() + ": " + std::strerror(errno));
        if (tty) {
            std::printf("\rframe %d/%d  t = %.3f s  %d steps/frame  %.2f ms/step   ", frame, o.frames, t, steps,
                        solver.stepMs() / std::max(1, solver.timedSteps()));
            std::fflush(stdout);
        }
    }
    std::string err;
    if (pngs) err = pngs->finish();
    if (video) {
        const std::string verr = video->finish();
        if (err.empty()) err = verr;
    }
    if (!err.empty()) return fail(err);
    const double loopSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loopStart).count();
    if (inspectCsv) {
        if (const std::string e = inspectFile.commit(); !e.empty()) return fail(e);
    }
    if (const std::string e = csvFile.commit(); !e.empty()) return fail(e);
    if (tty) std::printf("\n");
    std::printf("sphdemo: %s: %d frames (%.3f s simulated, %zu particles) -> %s", scene.name.c_str(), o.frames,
                o.frames / o.fps, solver.state().size(), csvPath.string().c_str());
    if (exportCount) std::printf(" and %d PLY file(s)", exportCount);
    if (meshCount) std::printf(", %d surface mesh(es)", meshCount);
    if (pngs) std::printf(", %d PNG frame(s) %dx%d", pngs->framesWritten(), o.width, o.height);
    if (video) std::printf(", video %s", o.video.c_str());
    const double simulated = o.frames / o.fps;
    std::printf("; %.2f s simulated in %.2f s: %.3gx real time\n", simulated, loopSeconds,
                loopSeconds > 0.0 ? simulated / loopSeconds : 0.0);
    return 0;
}

}  // namespace sph::app
