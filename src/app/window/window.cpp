#include "app/window/window.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <glad/gl.h>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "app/runtime/assets.hpp"
#include "app/record/frame_recorder.hpp"
#include "app/ui/panel.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/runtime/script.hpp"
#include "app/batch/compare.hpp"
#include "app/ui/inspector.hpp"
#include "app/runtime/sim_runner.hpp"
#include "app/window/soak.hpp"

namespace sph::app {

namespace fs = std::filesystem;

namespace {

constexpr double kMaxDrawFps = 60.0;
std::string glfwLastError;
void onGlfwError(int, const char* text) { glfwLastError = text ? text : "unknown GLFW error"; }

/// "20261212-171530-042": for file and folder names that sort by time.
std::string timestamp() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    std::tm tm{};
    localtime_r(&t, &tm);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    char b[64];
    std::snprintf(b, sizeof b, "%04d%02d%02d-%02d%02d%02d-%03d", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                  tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
    return b;
}

enum class Key { Pause, Step, Reset, Screenshot, Record, Panel, Quit, TiltLeft, TiltRight, TiltUp, TiltDown, Level, Shake, NextStage };

/// The play keys by the names scripts use (script.hpp: playKey).
const char* playKeyName(Key k) {
    switch (k) {
        case Key::TiltLeft: return "Left";
        case Key::TiltRight: return "Right";
        case Key::TiltUp: return "Up";
        case Key::TiltDown: return "Down";
        case Key::Level: return "G";
        case Key::Shake: return "X";
        default: return "";
    }
}

struct Demo {
    explicit Demo(const Options& o) : options(o) {}
    const Options& options;
    GLFWwindow* window = nullptr;
    std::unique_ptr<SimRunner> runner;
    std::unique_ptr<render::Renderer> renderer;
    render::OrbitCamera camera;
    Scene scene;                 // the running particle set's scene (its spacing, domain, name)
    SolverParams params;         // the user's working copy (what the panel edits)
    std::vector<Effect> effects;
    ViewSettings view;
    ViewSettings uploadedView;
    Snapshot snap;
    PanelHistory history;
    std::uint64_t generation = 0;
    bool showPanel = true;
    double surfaceUploadMs = 0.0;
    float panelRight = panelRightEstimate(1.0f);  // window coordinates
    std::vector<Key> keys;       // pressed this frame, handled in the loop
    PlaySettings play;
    std::vector<bool> draggable;  // per solid of the running scene
    std::string message;
    std::string solverError;  // the runner's last failure, said once on the terminal too
    // recording (V) and --video
    std::unique_ptr<FrameRecorder> recorder;
    std::unique_ptr<FrameRecorder> video;
    int lastRecordedFrame = -1;
    std::uint64_t recordedGeneration = 0;
    // mouse
    enum class Drag { None, Orbit, Pan, Push, Pull, Obstacle } drag = Drag::None;
    double lastX = 0.0, lastY = 0.0;
    double pressX = 0.0, pressY = 0.0;  // where the left button went down: a click without a drag pins a particle
    // teach: the inspected particle (by id) and the stage-by-stage walk (view.walkShown)
    std::optional<std::uint32_t> pinned;
    bool walkPending = false;
    // compare (--compare): the second view, its solver thread and its label
    const CompareView* compare = nullptr;
    std::unique_ptr<SimRunner> runner2;
    std::unique_ptr<render::Renderer> renderer2;
    Snapshot snap2;
    StepCost cost1, cost2;  // a walk step was asked for; its snapshot has not arrived

    void pin(std::optional<std::uint32_t> id) {
        pinned = id;
        if (!id) view.walkShown = -1;
        runner->play([id](Solver& s) { s.inspect(id); });
    }
    /// A click at (x, y): the particle under the cursor is inspected; a click on nothing unpins.
    void clickAt(double x, double y) {
        const float radius = view.radiusSpacings * scene.params.spacing;
        const std::optional<std::size_t> k = pickParticle(cursorRay(x, y), snap.positions, radius);
        if (k && *k < snap.ids.size()) {
            pin(snap.ids[*k]);
            say("inspecting particle " + std::to_string(snap.ids[*k]) + " (click empty space to stop; N steps stage by stage while paused)");
        } else if (pinned) {
            pin(std::nullopt);
        }
    }
    /// The stage just revealed, on the terminal too (a log of the walk).
    void sayStage() {
        const std::vector<Stage> walk = walkStages(snap.stages);
        if (!snap.inspection || view.walkShown < 1 || view.walkShown > static_cast<int>(walk.size())) return;
        say("stage " + std::to_string(view.walkShown) + "/" + std::to_string(walk.size()) + ": " +
            walkLine(walk[static_cast<std::size_t>(view.walkShown - 1)], *snap.inspection));
    }
    /// N: while paused, reveal the next stage of the step; after the last one (or first), take one step.
    void nextStage() {
        if (!pinned) {
            say("click a particle first: the stage-by-stage walk shows what each stage does to it");
            return;
        }
        runner->setPaused(true);
        if (walkPending) return;  // the step is being taken: its first stage shows when it arrives
        const int stages = static_cast<int>(walkStages(snap.stages).size());
        if (view.walkShown >= 1 && view.walkShown < stages) {
            ++view.walkShown;
            uploadSnapshot(*renderer, snap, view);
            sayStage();
            return;
        }
        walkPending = true;
        view.walkShown = 0;
        runner->play([](Solver& s) {
            s.resetTimers();
            s.advance(s.report().dtMax > 0.0f ? s.report().dtMax : s.params().dt);  // one step
        });
    }
    int draggedObstacle = -1;
    glm::vec3 grabPoint{0.0f}, grabOffset{0.0f};

    /// The ray under the cursor (window coordinates), in the tank's frame.
    [[nodiscard]] Ray cursorRay(double x, double y) const {
        int ww = 0, wh = 0;
        glfwGetWindowSize(window, &ww, &wh);
        const int left = showPanel ? static_cast<int>(panelRight) : 0;
        return pickRay(camera, snap, ww, wh, left, x, y);
    }
    void pointerAt(double x, double y) {
        const PointerForce p = pointerFor(cursorRay(x, y), drag == Drag::Pull, play);
        runner->play([p](Solver& s) { s.setPointer(p); });
    }
    void releasePointer() {
        runner->play([](Solver& s) { s.setPointer(std::nullopt); });
    }
    void dragTo(double x, double y) {
        const glm::vec3 forward = glm::normalize(camera.target() - camera.eye());
        const glm::vec3 target = dragPoint(cursorRay(x, y), grabPoint, forward) - grabOffset;
        const std::size_t k = static_cast<std::size_t>(draggedObstacle);
        runner->play([k, target](Solver& s) { s.dragObstacle(k, target); });
    }

    [[nodiscard]] fs::path outDir() const { return options.out.empty() ? fs::path("out") / scene.folderName() : fs::path(options.out); }

    void say(const std::string& text) {
        message = text;
        std::cout << "sphdemo: " << text << std::endl;
    }

    void applyScene(Scene s) {
        const std::string lowered = stableStart(s);
        scene = s;
        params = s.params;
        effects = s.effects;
        renderer->setDomain(s.domain.min, s.domain.max);
        renderer->reserve(s.particleCount());
        camera = sceneCamera(s);
        setDraggable(s);
        play.gravity = glm::length(s.params.gravity);
        play.tiltX_deg = play.tiltY_deg = 0.0f;
        history.clear();
        runner->loadScene(std::move(s));
        if (!lowered.empty()) say(lowered);
    }

    /// A new particle set at `spacing` (the panel's spacing slider): h keeps its ratio to the spacing.
    void changeSpacing(float spacing) {
        Scene s = scene;
        s.params = params;
        s.effects = effects;
        s.params.h = params.h / scene.params.spacing * spacing;
        s.params.spacing = spacing;
        if (s.particleCount() > s.maxParticles) {
            say("spacing " + std::to_string(spacing * 1e3f) + " mm would make " + std::to_string(s.particleCount()) +
                " particles, above this scene's particles.max_count " + std::to_string(s.maxParticles));
        } else {
            applyScene(std::move(s));
        }
    }

    void setDraggable(const Scene& s) {
        draggable.clear();
        for (const ObstacleSpec& o : s.obstacles) draggable.push_back(o.draggable && o.path.empty());
        for (std::size_t k = 0; k < s.bodies.size(); ++k) draggable.push_back(false);
    }

    /// The panel never runs a fixed dt past the stability limit (keepDtStable); a scene that asks for one
    /// starts at the limit instead of blowing up in its first frames. Returns the notice, or "".
    static std::string stableStart(Scene& s) { return s.params.adaptiveDt ? "" : keepDtStable(s.params, s.effects); }

    void toggleRecording() {
        if (recorder) {
            const std::string err = recorder->finish();
            const int n = recorder->framesWritten();
            say(err.empty() ? "recorded " + std::to_string(n) + " frames into " + recorder->target().string() : err);
            recorder.reset();
            runner->setLockstep(video != nullptr);
            return;
        }
        std::string err;
        recorder = FrameRecorder::pngSequence(outDir() / timestamp(), 0, err);
        if (!recorder) {
            say("cannot record: " + err);
            return;
        }
        lastRecordedFrame = -1;
        recordedGeneration = generation;
        runner->setLockstep(true);
        say("recording every simulated frame into " + recorder->target().string() + " (V stops)");
    }

    void handle(Key k) {
        switch (k) {
            case Key::Pause:
                if (runner2) runner2->setPaused(!runner->paused());
                runner->setPaused(!runner->paused());
                view.walkShown = -1;
                break;
            case Key::Step:
                for (SimRunner* r : {runner.get(), runner2.get()}) {
                    if (!r) continue;
                    r->setPaused(true);
                    r->requestStep();
                }
                break;
            case Key::Reset:
                history.clear();
                runner->reset();
                if (runner2) runner2->reset();
                break;
            case Key::Screenshot: screenshotPending = true; break;
            case Key::Record: toggleRecording(); break;
            case Key::Panel:
                if (!compare) showPanel = !showPanel;
                break;
            case Key::Quit: glfwSetWindowShouldClose(window, GLFW_TRUE); break;
            case Key::NextStage:
                if (!compare) nextStage();
                break;
            default:
                if (!compare) playKeyPressed(playKeyName(k));  // compare: the two runs see the same input: none
                break;
        }
    }

    void playKeyPressed(const std::string& name) {
        PlayKeyResult r;
        if (!playKey(name, play, params, r)) return;
        if (r.tilted) {
            runner->setParams(params);
            char b[96];
            std::snprintf(b, sizeof b, "tank tilted %.0f deg about x, %.0f deg about y", play.tiltX_deg, play.tiltY_deg);
            say(b);
        }
        if (r.shake) runner->play([](Solver& s) { s.shake(Shake{}); });
    }

    bool screenshotPending = false;

    void takeScreenshot(int w, int h) {
        std::vector<std::uint8_t> rgb;
        render::readPixelsUpright(w, h, rgb);
        std::error_code ec;
        fs::create_directories(outDir(), ec);
        const fs::path file = outDir() / ("screenshot_" + timestamp() + ".png");
        const std::string err = writePng(file, w, h, rgb);
        say(err.empty() ? "screenshot " + file.string() : err);
    }
};

Demo* demoOf(GLFWwindow* w) { return static_cast<Demo*>(glfwGetWindowUserPointer(w)); }

/// The soak test in the window (--soak FRAMES): applies SoakPlan's actions through the same paths the
/// panel, the keys and the mouse use, checks every new frame (finite, inside the domain, the solver
/// running) and samples the resident memory after each return home.
class SoakRun {
public:
    SoakRun(const Options& o, const Scene& home) : plan_(o.soakSeed, soakScenes()), home_(home), frames_(o.soak) {
        baseSpacing_ = home.params.spacing;
    }

    void frame(Demo& d, int drawn) {
        check(d);
        if (pushUntil_ >= 0 && drawn >= pushUntil_) {
            d.releasePointer();
            pushUntil_ = -1;
        }
        // A visit's figure is the least of kSamples samples kSampleEvery frames apart: what is in
        // flight (a snapshot, the solver's scratch of a step) comes and goes, a leak raises the floor.
        if (sampleAt_ >= 0 && drawn >= sampleAt_) {
            const std::size_t r = residentBytes(), heap = heapInUseBytes();
            visitRss_ = samples_ == 0 ? r : std::min(visitRss_, r);
            visitHeap_ = samples_ == 0 ? heap : std::min(visitHeap_, heap);
            sampleAt_ = ++samples_ < kSamples ? drawn + kSampleEvery : -1;
            if (sampleAt_ < 0) {
                homeRss_.push_back(visitRss_);
                std::printf("soak: frame %d home visit %zu: resident %.1f MB, heap in use %.1f MB (least of %d samples)\n", drawn,
                            homeRss_.size(), homeRss_.back() / 1048576.0, visitHeap_ / 1048576.0, kSamples);
            }
        }
        for (const SoakAction& a : plan_.at(drawn)) {
            ++actions_;
            apply(d, a, drawn);
        }
        if (drawn + 1 >= frames_) glfwSetWindowShouldClose(d.window, GLFW_TRUE);
    }

    /// Prints the summary; returns the exit code (0, or 1 if an invariant broke).
    int finish(Demo& d) {
        check(d);
        double growth = 0.0;
        // after warm-up: the second visit home is the reference (the first still fills allocator pools)
        if (homeRss_.size() >= 3)
            for (std::size_t k = 2; k < homeRss_.size(); ++k) growth = std::max(growth, static_cast<double>(homeRss_[k]) / homeRss_[1] - 1.0);
        std::printf("soak: %d frames checked, %d actions, %zu home visits, resident at home %.1f -> %.1f MB (max growth after warm-up "
                    "%+.1f %%), %d non-finite, %d outside the domain, %d solver stops\n",
                    checked_, actions_, homeRss_.size(), homeRss_.empty() ? 0.0 : homeRss_.front() / 1048576.0,
                    homeRss_.empty() ? 0.0 : homeRss_.back() / 1048576.0, 100.0 * growth, nonFinite_, outside_, stops_);
        const bool ok = nonFinite_ == 0 && outside_ == 0 && stops_ == 0 && growth <= 0.05;
        if (!ok) std::printf("soak: FAILED\n");
        return ok ? 0 : 1;
    }

private:
    static std::vector<std::string> soakScenes() {
        // the shipped scenes that play near real time (the lecture's 64,000 particles would slow the walk)
        return {"splash", "dam_break", "hydrostatic", "free_fall", "droplet", "fountain", "ball_drop", "obstacle_dam", "slosh"};
    }

    void check(Demo& d) {
        if (d.snap.generation == lastGeneration_ && d.snap.frame == lastFrame_) return;
        lastGeneration_ = d.snap.generation;
        lastFrame_ = d.snap.frame;
        ++checked_;
        const Box& box = d.snap.domain;  // the solver's that made the frame (a new scene may be on its way)
        const float slack = 1e-4f;
        int bad = 0, out = 0;
        for (const glm::vec3& x : d.snap.positions) {
            if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) ++bad;
            else if (glm::any(glm::lessThan(x, box.min - slack)) || glm::any(glm::greaterThan(x, box.max + slack))) ++out;
        }
        if (!std::isfinite(d.snap.stats.kineticEnergyJ) || !std::isfinite(d.snap.stats.maxSpeedMps)) ++bad;
        if (bad || out) std::printf("soak: frame %d (generation %llu): %d non-finite, %d outside\n", d.snap.frame,
                                    static_cast<unsigned long long>(d.snap.generation), bad, out);
        nonFinite_ += bad;
        outside_ += out;
        const std::string err = d.runner->error();
        if (!err.empty() && err != lastError_) {
            ++stops_;
            std::printf("soak: the solver stopped: %s\n", err.c_str());
        }
        lastError_ = err;
    }

    /// A live change as the panel makes it: its rules for h's support and a fixed dt apply.
    void live(Demo& d) {
        if (const std::string n = keepSupportValid(d.params, d.scene.params.spacing); !n.empty()) d.say(n);
        if (d.params.method == PressureMethod::Wcsph && !d.params.adaptiveDt) {
            if (const std::string n = keepDtStable(d.params, d.effects); !n.empty()) d.say(n);
        }
        d.runner->setParams(d.params);
    }

    void apply(Demo& d, const SoakAction& a, int drawn) {
        using K = SoakAction::Kind;
        std::printf("soak: frame %d: %s\n", drawn, describe(a).c_str());
        switch (a.kind) {
            case K::H: d.params.h = static_cast<float>(a.value) * d.scene.params.spacing; live(d); break;
            case K::B: d.params.B = static_cast<float>(a.value); live(d); break;
            case K::Mu: d.params.mu = static_cast<float>(a.value); live(d); break;
            case K::Dt: d.params.dt = static_cast<float>(a.value); live(d); break;
            case K::Kernel: d.params.kernel = static_cast<KernelKind>(a.index); live(d); break;
            case K::Method: d.params.method = static_cast<PressureMethod>(a.index); live(d); break;
            case K::Walls: d.params.boundary = static_cast<BoundaryMethod>(a.index); live(d); break;
            case K::Effect: {
                const Effect e = listableEffects()[static_cast<std::size_t>(a.index)];
                const auto it = std::find(d.effects.begin(), d.effects.end(), e);
                if (it != d.effects.end()) d.effects.erase(it);
                else d.effects.push_back(e);
                d.runner->setEffects(d.effects);
                break;
            }
            case K::Reset: d.handle(Key::Reset); break;
            case K::Spacing: d.changeSpacing(static_cast<float>(a.value) * baseSpacing_); break;
            case K::Scene: {
                Scene s = loadScene(resolveScene(a.name));
                baseSpacing_ = s.params.spacing;
                d.applyScene(std::move(s));
                break;
            }
            case K::Record: d.handle(Key::Record); break;
            case K::Screenshot: d.handle(Key::Screenshot); break;
            case K::Pause: d.handle(Key::Pause); break;
            case K::Push: {
                int ww = 0, wh = 0;
                glfwGetWindowSize(d.window, &ww, &wh);
                d.drag = Demo::Drag::Push;
                d.pointerAt(0.5 * ww, 0.5 * wh);
                d.drag = Demo::Drag::None;
                pushUntil_ = drawn + static_cast<int>(a.value * 60.0);
                break;
            }
            case K::Pin: d.pin(static_cast<std::uint32_t>(a.index % std::max<std::size_t>(1, d.scene.particleCount()))); break;
            case K::Home:
                // home is the same state every visit: running, not recording (a recorder's queue of
                // frames in flight is not memory kept), nothing pinned, the first scene
                if (d.runner->paused()) d.handle(Key::Pause);
                if (d.recorder) d.toggleRecording();
                d.pin(std::nullopt);
                baseSpacing_ = home_.params.spacing;
                d.applyScene(home_);
                sampleAt_ = drawn + 2 * SoakPlan::kActionEvery;
                samples_ = 0;
                break;
        }
    }

    SoakPlan plan_;
    Scene home_;
    int frames_;
    float baseSpacing_ = 0.0f;
    int pushUntil_ = -1, sampleAt_ = -1;
    static constexpr int kSamples = 4, kSampleEvery = 8;  // at home + 30 .. 54 frames: no action before + 60
    int samples_ = 0;
    std::size_t visitRss_ = 0, visitHeap_ = 0;
    std::vector<std::size_t> homeRss_;
    int actions_ = 0, checked_ = 0, nonFinite_ = 0, outside_ = 0, stops_ = 0;
    std::uint64_t lastGeneration_ = ~std::uint64_t{0};
    int lastFrame_ = -1;
    std::string lastError_;
};

void onKey(GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
    Demo* d = demoOf(w);
    switch (key) {
        case GLFW_KEY_SPACE: d->keys.push_back(Key::Pause); break;
        case GLFW_KEY_S: d->keys.push_back(Key::Step); break;
        case GLFW_KEY_R: d->keys.push_back(Key::Reset); break;
        case GLFW_KEY_P: d->keys.push_back(Key::Screenshot); break;
        case GLFW_KEY_V: d->keys.push_back(Key::Record); break;
        case GLFW_KEY_TAB: d->keys.push_back(Key::Panel); break;
        case GLFW_KEY_ESCAPE: d->keys.push_back(Key::Quit); break;
        case GLFW_KEY_LEFT: d->keys.push_back(Key::TiltLeft); break;
        case GLFW_KEY_RIGHT: d->keys.push_back(Key::TiltRight); break;
        case GLFW_KEY_UP: d->keys.push_back(Key::TiltUp); break;
        case GLFW_KEY_DOWN: d->keys.push_back(Key::TiltDown); break;
        case GLFW_KEY_G: d->keys.push_back(Key::Level); break;
        case GLFW_KEY_X: d->keys.push_back(Key::Shake); break;
        case GLFW_KEY_N: d->keys.push_back(Key::NextStage); break;
        default: break;
    }
}

void onMouseButton(GLFWwindow* w, int button, int action, int mods) {
    Demo* d = demoOf(w);
    if (action == GLFW_RELEASE) {
        if (d->drag == Demo::Drag::Push || d->drag == Demo::Drag::Pull) d->releasePointer();
        if (d->drag == Demo::Drag::Obstacle && d->draggedObstacle >= 0) {
            const std::size_t k = static_cast<std::size_t>(d->draggedObstacle);
            d->runner->play([k](Solver& s) { s.releaseObstacle(k); });
            d->draggedObstacle = -1;
        }
        if (d->drag == Demo::Drag::Orbit && button == GLFW_MOUSE_BUTTON_LEFT) {
            double x = 0.0, y = 0.0;
            glfwGetCursorPos(w, &x, &y);
            if (!d->compare && std::abs(x - d->pressX) + std::abs(y - d->pressY) < 4.0) d->clickAt(x, y);
        }
        d->drag = Demo::Drag::None;
        return;
    }
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
    glfwGetCursorPos(w, &d->lastX, &d->lastY);
    if (d->compare) mods = 0;  // compare: the camera only (both runs see the same input: none)
    // Ctrl + drag: the mouse force (left pushes, right pulls); Shift + left drag: move an obstacle
    if (mods & GLFW_MOD_CONTROL) {
        d->drag = button == GLFW_MOUSE_BUTTON_LEFT ? Demo::Drag::Push : Demo::Drag::Pull;
        d->pointerAt(d->lastX, d->lastY);
        return;
    }
    if ((mods & GLFW_MOD_SHIFT) && button == GLFW_MOUSE_BUTTON_LEFT) {
        glm::vec3 hit(0.0f);
        const int k = pickObstacle(d->snap, d->cursorRay(d->lastX, d->lastY), d->draggable, hit);
        if (k >= 0) {
            d->drag = Demo::Drag::Obstacle;
            d->draggedObstacle = k;
            d->grabPoint = hit;
            d->grabOffset = hit - d->snap.solids[static_cast<std::size_t>(k)].position;
            return;
        }
    }
    d->drag = button == GLFW_MOUSE_BUTTON_LEFT ? Demo::Drag::Orbit : Demo::Drag::Pan;
    d->pressX = d->lastX;
    d->pressY = d->lastY;
}

void onCursor(GLFWwindow* w, double x, double y) {
    Demo* d = demoOf(w);
    const auto dx = static_cast<float>(x - d->lastX), dy = static_cast<float>(y - d->lastY);
    d->lastX = x;
    d->lastY = y;
    if (d->drag == Demo::Drag::Push || d->drag == Demo::Drag::Pull) d->pointerAt(x, y);
    if (d->drag == Demo::Drag::Obstacle) d->dragTo(x, y);
    if (d->drag == Demo::Drag::Orbit) d->camera.orbit(dx, dy);
    if (d->drag == Demo::Drag::Pan) {
        int fw = 0, fh = 0;
        glfwGetWindowSize(w, &fw, &fh);
        d->camera.pan(dx, dy, static_cast<float>(fh));
    }
}

void onScroll(GLFWwindow* w, double, double dy) {
    if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
    demoOf(w)->camera.zoom(static_cast<float>(dy));
}

std::optional<Key> keyFromName(const std::string& name) {
    if (name == "space") return Key::Pause;
    if (name == "S") return Key::Step;
    if (name == "R") return Key::Reset;
    if (name == "P") return Key::Screenshot;
    if (name == "V") return Key::Record;
    if (name == "Tab") return Key::Panel;
    if (name == "Esc") return Key::Quit;
    if (name == "Left") return Key::TiltLeft;
    if (name == "Right") return Key::TiltRight;
    if (name == "Up") return Key::TiltUp;
    if (name == "Down") return Key::TiltDown;
    if (name == "G") return Key::Level;
    if (name == "X") return Key::Shake;
    if (name == "N") return Key::NextStage;
    return std::nullopt;
}

}  // namespace

int runWindow(const Options& o, const Scene& startScene, const CompareView* compare) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland)) {
        std::cerr << "sphdemo: no display (DISPLAY and WAYLAND_DISPLAY are not set): run with --headless to render "
                     "frames into a folder instead\n";
        return 1;
    }
    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) {
        std::cerr << "sphdemo: cannot open a window: " << glfwLastError << " (try --headless)\n";
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, o.video.empty() ? GLFW_TRUE : GLFW_FALSE);  // a video keeps one size
    const std::string title = "sphdemo - " + startScene.name;
    GLFWwindow* window = glfwCreateWindow(o.width, o.height, title.c_str(), nullptr, nullptr);
    if (!window) {
        std::cerr << "sphdemo: cannot open an OpenGL 3.3 core window: " << glfwLastError << " (try --headless)\n";
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    if (!gladLoadGL(glfwGetProcAddress)) {
        std::cerr << "sphdemo: cannot load OpenGL 3.3 functions (try --headless)\n";
        glfwDestroyWindow(window);
        glfwTerminate();
        return 1;
    }
    glfwSwapInterval(1);

    int rc = 0;
    {
        Demo d(o);
        d.window = window;
        Scene first = startScene;
        const std::string lowered = Demo::stableStart(first);
        d.scene = first;
        d.params = first.params;
        d.effects = first.effects;
        d.view.quantity = colorQuantityFromName(o.color).value_or(ColorQuantity::Speed);
        d.view.positions = o.halfPositions ? render::PositionFormat::Half16 : render::PositionFormat::Float32;
        d.view.mode = renderModeFromName(o.render).value_or(RenderMode::Points);
        d.view.surface = {showsSurface(d.view.mode), o.surfaceStep, o.iso, o.surfaceSmoothing};
        d.camera = sceneCamera(startScene);
        d.setDraggable(startScene);
        d.play.gravity = glm::length(startScene.params.gravity);
        std::vector<ScriptEvent> script;
        if (!o.script.empty()) {
            try {
                script = loadScript(o.script, startScene, o.sets);
            } catch (const SceneError& e) {
                std::cerr << "sphdemo: " << e.what() << "\n";
                glfwDestroyWindow(window);
                glfwTerminate();
                return 2;
            }
        }
        std::size_t nextEvent = 0;
        try {
            d.renderer = std::make_unique<render::Renderer>(startScene.domain.min, startScene.domain.max,
                                                            startScene.particleCount());
        } catch (const render::GlError& e) {
            std::cerr << "sphdemo: " << e.what() << "\n";
            glfwDestroyWindow(window);
            glfwTerminate();
            return 1;
        }
        d.runner = std::make_unique<SimRunner>(first, 1.0 / o.fps, d.view.quantity, o.paused, d.view.surface);
        if (compare) {
            // the two runs in step: each solver waits until its frame is drawn, and frames are taken in pairs
            d.compare = compare;
            d.showPanel = false;
            Scene right = compare->right;
            const std::string loweredRight = Demo::stableStart(right);
            if (!loweredRight.empty()) d.say("right: " + loweredRight);
            try {
                d.renderer2 = std::make_unique<render::Renderer>(right.domain.min, right.domain.max, right.particleCount());
            } catch (const render::GlError& e) {
                std::cerr << "sphdemo: " << e.what() << "\n";
                d.runner.reset();
                d.renderer.reset();
                glfwDestroyWindow(window);
                glfwTerminate();
                return 1;
            }
            d.runner2 = std::make_unique<SimRunner>(right, 1.0 / o.fps, d.view.quantity, o.paused, d.view.surface);
            d.runner->setLockstep(true);
            d.runner2->setLockstep(true);
        }
        if (!lowered.empty()) d.say(lowered);
        glfwSetWindowUserPointer(window, &d);
        // Ours first: ImGui's GLFW backend chains to the callbacks installed before it.
        glfwSetKeyCallback(window, onKey);
        glfwSetMouseButtonCallback(window, onMouseButton);
        glfwSetCursorPosCallback(window, onCursor);
        glfwSetScrollCallback(window, onScroll);
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        float xs = 1.0f, ys = 1.0f;
        glfwGetWindowContentScale(window, &xs, &ys);
        setupImGuiStyle(std::max(1.0f, ys));
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 330");

        if (!o.video.empty()) {
            int fw = 0, fh = 0;
            glfwGetFramebufferSize(window, &fw, &fh);
            std::string err;
            d.video = FrameRecorder::video(o.video, fw, fh, o.fps, err);
            if (!d.video) {
                std::cerr << "sphdemo: " << err << "\n";
                rc = 1;
                glfwSetWindowShouldClose(window, GLFW_TRUE);
            } else {
                d.runner->setLockstep(true);
                d.say("recording " + o.video);
            }
        }

        std::unique_ptr<SoakRun> soak;
        if (o.soak > 0) soak = std::make_unique<SoakRun>(o, first);
        if (o.inspect) {
            d.pin(*o.inspect);
            d.say("inspecting particle " + std::to_string(*o.inspect) + " (N, while paused: its step stage by stage)");
        }
        std::vector<std::pair<int, Key>> scripted;
        for (const std::string& p : o.press) {
            const auto at = p.rfind('@');
            if (auto k = keyFromName(p.substr(0, at))) scripted.emplace_back(std::stoi(p.substr(at + 1)), *k);
        }

        std::vector<std::string> scenes = shippedScenes();
        double fps = 0.0, lastTime = glfwGetTime();
        const double startTime = lastTime;
        int drawn = 0;
        while (!glfwWindowShouldClose(window)) {
            glfwPollEvents();
            for (const auto& [frame, key] : scripted) {
                if (frame == drawn) d.keys.push_back(key);
            }
            // Scripted input: an event runs at the first drawn frame whose simulated time has reached it.
            for (; nextEvent < script.size() && script[nextEvent].time_s <= d.snap.time_s + 1e-9; ++nextEvent) {
                const ScriptEvent& e = script[nextEvent];
                switch (e.kind) {
                    case ScriptEvent::Kind::Pointer:
                    case ScriptEvent::Kind::Drag: {
                        Ray ray = e.ray.value_or(Ray{});
                        if (e.screen) {
                            int ww = 0, wh = 0;
                            glfwGetWindowSize(window, &ww, &wh);
                            const int left = d.showPanel ? static_cast<int>(d.panelRight) : 0;
                            ray = pickRay(d.camera, d.snap, ww, wh, left, left + e.screen->x * (ww - left), e.screen->y * wh);
                        }
                        d.runner->play(playCommand(e, ray, d.play));
                        break;
                    }
                    case ScriptEvent::Kind::Key:
                        if (auto k = keyFromName(e.key)) d.keys.push_back(*k);
                        break;
                    case ScriptEvent::Kind::Inspect:
                        if (!d.compare) d.pin(e.particle);
                        break;
                    case ScriptEvent::Kind::Set:
                        d.params = paramsForSet(e, d.play);
                        d.runner->setParams(d.params);
                        if (e.effects != d.effects) {
                            d.effects = e.effects;
                            d.runner->setEffects(d.effects);
                        }
                        break;
                }
            }
            for (Key k : std::exchange(d.keys, {})) d.handle(k);
            if (std::string err = d.runner->error(); err != d.solverError) {
                if (!err.empty()) std::cout << "sphdemo: solver stopped: " << err << std::endl;
                d.solverError = std::move(err);
            }

            // The newest simulated frame; while recording only when the recorder can take it, so the
            // solver (in lockstep) waits rather than a frame being dropped.
            const bool room = (!d.recorder || d.recorder->hasRoom()) && (!d.video || d.video->hasRoom());
            bool fresh = false;
            // compare: frames are taken in pairs, so the halves always show the same simulated time
            const bool pair = !d.compare || (d.runner->hasNew() && d.runner2->hasNew());
            if (d.compare && room && pair && d.runner2->take(d.snap2)) d.cost2.push(d.snap2);
            if (room && pair && d.runner->take(d.snap)) {
                d.cost1.push(d.snap);
                if (d.compare) {
                    if (o.sameScale) shareColorRange(d.snap, d.snap2);
                    uploadSnapshot(*d.renderer2, d.snap2, d.view);
                }
                fresh = true;
                if (d.snap.generation != d.generation) {
                    d.generation = d.snap.generation;
                    d.history.clear();
                    if (d.pinned) d.pin(d.pinned);  // a reset or a new scene: follow the same id again
                }
                if (d.walkPending) {
                    d.walkPending = false;
                    d.view.walkShown = 1;  // the new step: its first stage
                    d.sayStage();
                }
                d.history.push(d.snap, d.scene.name, 1.0 / o.fps);
                d.surfaceUploadMs = uploadSnapshot(*d.renderer, d.snap, d.view);
                d.uploadedView = d.view;
            } else if (d.view.positions != d.uploadedView.positions) {
                uploadSnapshot(*d.renderer, d.snap, d.view);
                d.uploadedView = d.view;
            }

            int fw = 0, fh = 0, ww = 0, wh = 0;
            glfwGetFramebufferSize(window, &fw, &fh);
            glfwGetWindowSize(window, &ww, &wh);
            if (fw > 0 && fh > 0) {
                glBindFramebuffer(GL_FRAMEBUFFER, 0);
                const int left = d.showPanel ? static_cast<int>(d.panelRight * static_cast<float>(fw) / std::max(1, ww)) : 0;
                if (d.compare) {
                    const int half = fw / 2;
                    drawSnapshot(*d.renderer, d.camera, d.snap, d.view, d.scene.params.spacing, half, fh, 0, 0);
                    drawSnapshot(*d.renderer2, d.camera, d.snap2, d.view, d.compare->right.params.spacing, fw - half, fh, 0, half);
                } else {
                    drawSnapshot(*d.renderer, d.camera, d.snap, d.view, d.scene.params.spacing, fw, fh, left);
                }
                // Recordings hold the 3D view without the panel, one image per simulated frame.
                const bool newFrame = fresh && d.snap.steps > 0 && d.snap.frame != d.lastRecordedFrame;
                if (newFrame && (d.recorder || d.video)) {
                    std::vector<std::uint8_t> rgb;
                    render::readPixelsUpright(fw, fh, rgb);
                    if (d.recorder && d.video) {
                        d.recorder->push(rgb, fw, fh);
                        d.video->push(std::move(rgb), fw, fh);
                    } else if (d.recorder) {
                        d.recorder->push(std::move(rgb), fw, fh);
                    } else {
                        d.video->push(std::move(rgb), fw, fh);
                    }
                    d.lastRecordedFrame = d.snap.frame;
                }
                if (d.recorder && d.recorder->failed()) {
                    d.say("recording stopped: " + d.recorder->error());
                    d.recorder.reset();
                    d.runner->setLockstep(d.video != nullptr);
                }
                if (d.video && d.video->failed()) {
                    d.say("video stopped: " + d.video->error());
                    d.video.reset();
                    d.runner->setLockstep(d.recorder != nullptr);
                    rc = 1;
                }
            }

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            PanelActions actions;
            if (d.compare) {
                drawCompareLabel(compareLabel(d.compare->leftSettings, d.snap, d.cost1.msPerStep()), 8.0f, 8.0f, "left");
                drawCompareLabel(compareLabel(d.compare->rightSettings, d.snap2, d.cost2.msPerStep()), 0.5f * static_cast<float>(ww) + 8.0f, 8.0f,
                                 "right");
            }
            if (d.showPanel) {
                PanelInput in;
                in.snapshot = &d.snap;
                in.history = &d.history;
                in.sceneName = d.scene.name;
                in.sceneSpacing_m = d.scene.params.spacing;
                in.maxParticles = d.scene.maxParticles;
                in.scenes = scenes;
                in.fps = fps;
                in.frameSeconds = 1.0 / o.fps;
                in.realTimeRatio = d.runner->realTimeRatio();
                in.paused = d.runner->paused();
                if (d.recorder) in.recording = d.recorder->target().string() + " (" + std::to_string(d.recorder->framesWritten()) + ")";
                if (d.video) in.recording += (in.recording.empty() ? "" : ", ") + o.video;
                in.message = d.runner->error().empty() ? d.message : "solver stopped: " + d.runner->error();
                in.surfaceUploadMs = d.surfaceUploadMs;
                in.play = &d.play;
                in.description = d.scene.description;
                in.notes = d.scene.notes;
                const ViewSettings before = d.view;
                drawPanel(in, d.params, d.effects, d.view, actions);
                if (d.view.quantity != before.quantity) d.runner->setQuantity(d.view.quantity);
                const SurfaceSettings &a = d.view.surface, &b = before.surface;
                if (a.enabled != b.enabled || a.step_m != b.step_m || a.iso != b.iso || a.smoothing_m != b.smoothing_m) {
                    d.runner->setSurface(a);
                }
            }
            ImGui::Render();
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
            if (d.showPanel) d.panelRight = actions.panelRight_px;
            if (d.screenshotPending && fw > 0 && fh > 0) {
                d.takeScreenshot(fw, fh);  // what the player sees, panel included
                d.screenshotPending = false;
            }
            glfwSwapBuffers(window);

            // Panel actions, applied after the frame that showed them.
            if (!actions.notice.empty()) d.say(actions.notice);
            if (actions.paramsChanged) d.runner->setParams(d.params);
            if (actions.effectsChanged) d.runner->setEffects(d.effects);
            if (actions.shake) d.handle(Key::Shake);
            if (actions.unpin) d.pin(std::nullopt);
            if (actions.walkNext) d.handle(Key::NextStage);
            if (d.view.inspectorArrows != d.uploadedView.inspectorArrows) {
                uploadSnapshot(*d.renderer, d.snap, d.view);
                d.uploadedView = d.view;
            }
            if (actions.togglePause) d.handle(Key::Pause);
            if (actions.step) d.handle(Key::Step);
            if (actions.reset) d.handle(Key::Reset);
            if (actions.screenshot) d.handle(Key::Screenshot);
            if (actions.toggleRecording) d.handle(Key::Record);
            if (actions.scene) {
                try {
                    d.applyScene(loadScene(resolveScene(*actions.scene)));
                    glfwSetWindowTitle(window, ("sphdemo - " + *actions.scene).c_str());
                } catch (const SceneError& e) {
                    d.say(e.what());
                }
            }
            if (actions.spacing_m) d.changeSpacing(*actions.spacing_m);
            if (soak) soak->frame(d, drawn);

            // At most kMaxDrawFps: without vsync (Xvfb, some drivers) the loop would otherwise spin and take
            // the cores the solver needs.
            const double due = lastTime + 1.0 / kMaxDrawFps;
            if (glfwGetTime() < due) std::this_thread::sleep_for(std::chrono::duration<double>(due - glfwGetTime()));
            const double now = glfwGetTime();
            const double inst = now > lastTime ? 1.0 / (now - lastTime) : 0.0;
            fps = fps == 0.0 ? inst : 0.9 * fps + 0.1 * inst;
            lastTime = now;
            ++drawn;
            if (o.quitAfter > 0 && drawn >= o.quitAfter) glfwSetWindowShouldClose(window, GLFW_TRUE);
        }
        if (d.recorder) d.toggleRecording();
        if (soak && soak->finish(d) != 0) rc = 1;
        if (d.video) {
            const std::string err = d.video->finish();
            if (!err.empty()) {
                std::cerr << "sphdemo: " << err << "\n";
                rc = 1;
            } else {
                d.say("video " + o.video + " (" + std::to_string(d.video->framesWritten()) + " frames)");
            }
        }
        d.runner.reset();
        d.runner2.reset();
        const double wall = glfwGetTime() - startTime;
        char line[160];
        std::snprintf(line, sizeof line, "%d frames drawn in %.2f s (%.1f fps), %d simulated frames", drawn, wall,
                      wall > 0 ? drawn / wall : 0.0, d.snap.frame);
        std::cout << "sphdemo: " << line << std::endl;
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
        d.renderer.reset();
        d.renderer2.reset();
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return rc;
}

}  // namespace sph::app
