// The interactive demo's frame loop, in the order Dear ImGui's GLFW + OpenGL3 example reads: poll
// events (and the script's and --press's) -> take the newest simulated frame -> draw the scene (and
// record it) -> the panel -> render -> swap -> apply what the panel asked for. The solver runs on its
// own thread (SimRunner); the state and what inputs do are demo.cpp's, the callbacks input.cpp's.
#include "app/window/window.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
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
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "app/record/frame_rows.hpp"
#include "app/runtime/assets.hpp"
#include "app/ui/style.hpp"
#include "app/window/demo.hpp"
#include "app/window/input.hpp"
#include "app/window/platform.hpp"
#include "app/window/soak.hpp"
#include "app/window/soak_run.hpp"

namespace sph::app {

namespace {

constexpr double kMaxDrawFps = 60.0;
/// Where the solver runs inline (the single-thread page), the wall time it may take between two
/// drawn frames: the page stays above 15 fps while the solver gets most of the time.
constexpr double kInlineSolverSeconds = 0.05;
std::string glfwLastError;
void onGlfwError(int, const char* text) { glfwLastError = text ? text : "unknown GLFW error"; }

/// A GLFW window with a current GL context (platform.hpp: OpenGL 3.3 core, or WebGL2) and its
/// functions loaded; GLFW ends with it.
class GlfwWindow {
public:
    /// "" on success, else the one-line reason.
    std::string open(const Options& o, const std::string& title) {
        glfwSetErrorCallback(onGlfwError);
        if (!glfwInit()) return "cannot open a window: " + glfwLastError + " (try --headless)";
        initialised_ = true;
        platform::contextHints();
        glfwWindowHint(GLFW_RESIZABLE, o.video.empty() ? GLFW_TRUE : GLFW_FALSE);  // a video keeps one size
        window_ = glfwCreateWindow(o.width, o.height, title.c_str(), nullptr, nullptr);
        const std::string context = platform::contextName();
        if (!window_) return "cannot open an " + context + " window: " + glfwLastError + " (try --headless)";
        glfwMakeContextCurrent(window_);
        if (!platform::loadGl()) return "cannot load " + context + " functions (try --headless)";
        return "";
    }
    ~GlfwWindow() {
        if (window_) glfwDestroyWindow(window_);
        if (initialised_) glfwTerminate();
    }
    [[nodiscard]] GLFWwindow* get() const { return window_; }

private:
    GLFWwindow* window_ = nullptr;
    bool initialised_ = false;
};

/// Dear ImGui on the window: our callbacks first (ImGui's GLFW backend chains to those installed
/// before it), then its backends; shut down before the renderers go.
class WindowImGui {
public:
    explicit WindowImGui(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        countImGuiMemory();  // the soak's memory sample tells ImGui's share apart
        ImGui::CreateContext();
        setupImGuiStyle(std::max(1.0f, platform::contentScale(window)));
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init(platform::imguiGlsl());
    }
    ~WindowImGui() {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
};

/// The frame loop and what it needs between frames.
class WindowLoop {
public:
    WindowLoop(const Options& o, Demo& d, std::vector<ScriptEvent> script) : o_(o), d_(d), script_(std::move(script)) {
        if (o.soak > 0) soak_ = std::make_unique<SoakRun>(o, d.scene);
        for (const std::string& p : o.press) {
            const auto at = p.rfind('@');
            if (auto k = keyFromName(p.substr(0, at))) pressed_.emplace_back(std::stoi(p.substr(at + 1)), *k);
        }
        scenes_ = shippedScenes();
    }

    /// Before the first frame: the video, the pinned particle, the clock.
    void start() {
        startVideo();
        if (o_.stopAt > 0) d_.runner->setLockstep(true);  // every frame up to it is taken, none skipped
        if (o_.inspect) {
            d_.pin(*o_.inspect);
            d_.say("inspecting particle " + std::to_string(*o_.inspect) + " (N, while paused: its step stage by stage)");
        }
        lastTime_ = startTime_ = glfwGetTime();
    }

    /// One frame; false once the window should close.
    bool frame() {
        if (glfwWindowShouldClose(d_.window)) return false;
        glfwPollEvents();
        takeInputs();
        // the single-thread page's solver: its frames between two drawn ones (else nothing)
        for (SimRunner* r : {d_.runner.get(), d_.runner2.get()})
            if (r) r->pump(kInlineSolverSeconds);
        const bool fresh = takeFrames();
        int fw = 0, fh = 0, ww = 0, wh = 0;
        glfwGetFramebufferSize(d_.window, &fw, &fh);
        glfwGetWindowSize(d_.window, &ww, &wh);
        if (fw > 0 && fh > 0) {
            const auto drawStart = std::chrono::steady_clock::now();
            drawScene(fw, fh, ww);
            glFinish();  // the panel's "drawing: X ms" (llvmpipe draws on the CPU; the swap would wait anyway)
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - drawStart).count();
            d_.drawMs = d_.drawMs > 0.0 ? 0.9 * d_.drawMs + 0.1 * ms : ms;
            record(fresh, fw, fh);
        }
        const PanelActions actions = drawUi(ww);
        if (d_.screenshotPending && fw > 0 && fh > 0) {
            d_.takeScreenshot(fw, fh);  // what the player sees, panel included
            d_.screenshotPending = false;
        }
        glfwSwapBuffers(d_.window);
        apply(actions);
        if (soak_) soak_->frame(d_, drawn_);
        pace();
        return true;
    }

    /// Ends the recordings and the soak, stops the solver threads and says how the run went.
    int finish() {
        Demo& d = d_;
        if (d.recorder) d.toggleRecording();
        if (soak_ && soak_->finish(d) != 0) rc_ = 1;
        if (d.video) {
            const std::string err = d.video->finish();
            if (!err.empty()) {
                std::cerr << "sphdemo: " << err << "\n";
                rc_ = 1;
            } else {
                d.say("video " + o_.video + " (" + std::to_string(d.video->framesWritten()) + " frames)");
            }
        }
        d.runner.reset();
        d.runner2.reset();
        const double wall = glfwGetTime() - startTime_;
        char line[160];
        std::snprintf(line, sizeof line, "%d frames drawn in %.2f s (%.1f fps), %d simulated frames", drawn_, wall, wall > 0 ? drawn_ / wall : 0.0,
                      d.snap.frame);
        std::cout << "sphdemo: " << line << std::endl;
        return rc_;
    }

    /// The page's commands (FrameLoop::command).
    void command(const std::string& name) {
        if (name == "screenshot") {
            d_.screenshotPending = true;  // after the next frame, panel included (as the P key)
        } else if (name == "stats") {
            const std::filesystem::path file = d_.outDir() / "stats.csv";
            const std::string err = rows_.write(file);
            d_.say(err.empty() ? "stats " + file.string() : err);
        } else {
            d_.say("unknown command '" + name + "'; allowed: screenshot, stats");
        }
    }

private:
    void startVideo() {
        if (o_.video.empty()) return;
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(d_.window, &fw, &fh);
        std::string err;
        d_.video = FrameRecorder::video(o_.video, fw, fh, o_.fps, err);
        if (!d_.video) {
            std::cerr << "sphdemo: " << err << "\n";
            rc_ = 1;
            glfwSetWindowShouldClose(d_.window, GLFW_TRUE);
        } else {
            d_.runner->setLockstep(true);
            d_.say("recording " + o_.video);
        }
    }

    /// --press keys, the script's events (at the first drawn frame whose simulated time has reached
    /// them), the keys pressed, and a solver that stopped (said once on the terminal).
    void takeInputs() {
        for (const auto& [frame, key] : pressed_)
            if (frame == drawn_) d_.keys.push_back(key);
        next_ = runDueEvents(script_, next_, d_.snap.time_s, d_);
        for (Key k : std::exchange(d_.keys, {})) d_.handle(k);
        if (std::optional<SimRunner::Restored> r = d_.runner->takeRestored()) {
            // the panel shows the settings the run went back to
            d_.params = r->params;
            d_.effects = r->effects;
            d_.say(r->notice);
        }
        if (std::string err = d_.runner->error(); err != d_.solverError) {
            if (!err.empty()) std::cout << "sphdemo: solver stopped: " << err << std::endl;
            d_.solverError = std::move(err);
        }
    }

    /// The newest simulated frame; while recording only when the recorder can take it, so the solver
    /// (in lockstep) waits rather than a frame being dropped. True when a new one arrived.
    bool takeFrames() {
        Demo& d = d_;
        if (stopped_) return false;  // --stop-at: the frame it stopped at stays on screen
        const bool room = (!d.recorder || d.recorder->hasRoom()) && (!d.video || d.video->hasRoom());
        // compare: frames are taken in pairs, so the halves always show the same simulated time
        const bool pair = !d.compare || (d.runner->hasNew() && d.runner2->hasNew());
        if (d.compare && room && pair && d.runner2->take(d.snap2)) d.cost2.push(d.snap2);
        if (!(room && pair && d.runner->take(d.snap))) {
            if (d.view.positions != d.uploadedView.positions) {
                uploadSnapshot(*d.renderer, d.snap, d.view);
                d.uploadedView = d.view;
            }
            return false;
        }
        d.cost1.push(d.snap);
        if (d.compare) {
            if (o_.sameScale) shareColorRange(d.snap, d.snap2);
            uploadSnapshot(*d.renderer2, d.snap2, d.view);
        }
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
        d.history.push(d.snap, d.scene.name, 1.0 / o_.fps);
        if (platform::keepsFrameRows() && d.snap.steps > 0) rows_.keep(d.snap);
        if (o_.stopAt > 0 && d.snap.frame >= o_.stopAt) stopAtThisFrame();
        d.surfaceUploadMs = uploadSnapshot(*d.renderer, d.snap, d.view);
        d.uploadedView = d.view;
        return true;
    }

    /// --stop-at: pauses, and prints the frame's figures under stats.csv's column names and formats, so
    /// that the page's frame compares with a headless run's row.
    void stopAtThisFrame() {
        stopped_ = true;
        d_.runner->setPaused(true);
        const std::string line = "stopped at frame " + std::to_string(d_.snap.frame) + ": " + frameFigures(d_.snap);
        d_.say(line);  // on the terminal (the page's console and its message line) and in the panel
    }

    /// The scene's views; where the water mode's float render targets are missing (a browser without
    /// EXT_color_buffer_float, a driver without float colour buffers) it falls back to the spheres and
    /// says why, instead of stopping.
    void drawScene(int fw, int fh, int ww) {
        try {
            drawViews(fw, fh, ww);
        } catch (const render::GlError& e) {
            if (d_.view.mode != RenderMode::Water) throw;
            while (glGetError() != GL_NO_ERROR) {
            }
            d_.view.mode = RenderMode::Points;
            d_.say(std::string("the water mode cannot draw here (") + e.what() + "): drawing spheres instead");
            drawViews(fw, fh, ww);
        }
    }

    void drawViews(int fw, int fh, int ww) {
        Demo& d = d_;
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        const int left = d.showPanel ? static_cast<int>(d.panelRight * static_cast<float>(fw) / std::max(1, ww)) : 0;
        if (d.compare) {
            const int half = fw / 2;
            drawSnapshot(*d.renderer, d.camera, d.snap, d.view, d.scene.params.spacing, half, fh, 0, 0);
            drawSnapshot(*d.renderer2, d.camera, d.snap2, d.view, d.compare->right.params.spacing, fw - half, fh, 0, half);
        } else {
            drawSnapshot(*d.renderer, d.camera, d.snap, d.view, d.scene.params.spacing, fw, fh, left);
        }
    }

    /// Recordings hold the 3D view without the panel, one image per simulated frame.
    void record(bool fresh, int fw, int fh) {
        Demo& d = d_;
        const bool newFrame = fresh && d.snap.steps > 0 && d.snap.frame != d.lastRecordedFrame;
        if (newFrame && (d.recorder || d.video)) {
            std::vector<std::uint8_t> rgb;
            render::readPixelsUpright(fw, fh, rgb);
            if (d.recorder && d.video) {
                d.recorder->push(rgb, fw, fh);
                d.video->push(std::move(rgb), fw, fh);
            } else {
                (d.recorder ? d.recorder : d.video)->push(std::move(rgb), fw, fh);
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
            rc_ = 1;
        }
    }

    PanelInput panelInput() {
        Demo& d = d_;
        PanelInput in;
        in.snapshot = &d.snap;
        in.history = &d.history;
        in.sceneName = d.scene.name;
        in.sceneSpacing_m = d.scene.params.spacing;
        in.maxParticles = d.scene.maxParticles;
        in.scenes = scenes_;
        in.fps = fps_;
        in.frameSeconds = 1.0 / o_.fps;
        in.realTimeRatio = d.runner->realTimeRatio();
        in.paused = d.runner->paused();
        if (d.recorder) in.recording = d.recorder->target().string() + " (" + std::to_string(d.recorder->framesWritten()) + ")";
        if (d.video) in.recording += (in.recording.empty() ? "" : ", ") + o_.video;
        in.message = d.runner->error().empty() ? d.message : "solver stopped: " + d.runner->error();
        in.surfaceUploadMs = d.surfaceUploadMs;
        in.drawMs = d.drawMs;
        in.play = &d.play;
        in.description = d.scene.description;
        in.notes = d.scene.notes;
        return in;
    }

    /// The compare labels or the panel, rendered over the scene.
    PanelActions drawUi(int ww) {
        Demo& d = d_;
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        PanelActions actions;
        if (d.compare) {
            drawCompareLabel(compareLabel(d.compare->leftSettings, d.snap, d.cost1.msPerStep()), 8.0f, 8.0f, "left");
            drawCompareLabel(compareLabel(d.compare->rightSettings, d.snap2, d.cost2.msPerStep()), 0.5f * static_cast<float>(ww) + 8.0f, 8.0f, "right");
        }
        if (d.showPanel) {
            const ViewSettings before = d.view;
            drawPanel(panelInput(), d.params, d.effects, d.view, actions);
            if (d.view.quantity != before.quantity) d.runner->setQuantity(d.view.quantity);
            const SurfaceSettings &a = d.view.surface, &b = before.surface;
            if (a.enabled != b.enabled || a.step_m != b.step_m || a.iso != b.iso || a.smoothing_m != b.smoothing_m) d.runner->setSurface(a);
        }
        ImGui::Render();
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (d.showPanel) d.panelRight = actions.panelRight_px;
        return actions;
    }

    /// Panel actions, applied after the frame that showed them.
    void apply(const PanelActions& actions) {
        Demo& d = d_;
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
                titledAt_ = -1.0;  // the title names the new scene at the next pace()
            } catch (const SceneError& e) {
                d.say(e.what());
            }
        }
        if (actions.spacing_m) d.changeSpacing(*actions.spacing_m);
    }

    /// At most kMaxDrawFps: without vsync (Xvfb, some drivers) the loop would otherwise spin and take
    /// the cores the solver needs.
    void pace() {
        const double due = lastTime_ + 1.0 / kMaxDrawFps;
        if (platform::pacesItself() && glfwGetTime() < due) std::this_thread::sleep_for(std::chrono::duration<double>(due - glfwGetTime()));
        const double now = glfwGetTime();
        const double inst = now > lastTime_ ? 1.0 / (now - lastTime_) : 0.0;
        fps_ = fps_ == 0.0 ? inst : 0.9 * fps_ + 0.1 * inst;
        lastTime_ = now;
        ++drawn_;
        // the title: the scene and its real-time factor, once a second (the page shows it above the canvas)
        if (titledAt_ < 0.0 || now - titledAt_ >= 1.0) {
            char title[160];
            std::snprintf(title, sizeof title, "sphdemo - %s - %.2fx real time", d_.scene.name.c_str(), d_.runner->realTimeRatio());
            glfwSetWindowTitle(d_.window, title);
            titledAt_ = now;
        }
        if (o_.quitAfter > 0 && drawn_ >= o_.quitAfter) glfwSetWindowShouldClose(d_.window, GLFW_TRUE);
    }

    const Options& o_;
    Demo& d_;
    std::vector<ScriptEvent> script_;
    std::size_t next_ = 0;
    std::vector<std::pair<int, Key>> pressed_;  // --press: (drawn frame, key)
    std::unique_ptr<SoakRun> soak_;
    std::vector<std::string> scenes_;
    double fps_ = 0.0, lastTime_ = 0.0, startTime_ = 0.0;
    int drawn_ = 0;
    int rc_ = 0;
    bool stopped_ = false;  // --stop-at reached
    FrameRows rows_;  // the page's stats.csv (platform::keepsFrameRows)
    double titledAt_ = -1.0;  // when the title was last set (< 0: at the next frame)
};

/// The window and everything that lives with it, on the heap: in the browser the frame loop outlives
/// runWindow's stack. Destroyed in the order the frame loop needs (its loop, ImGui, the renderers,
/// the demo, then the window).
class WindowSession final : public FrameLoop {
public:
    explicit WindowSession(const Options& o) : demo(o) {}
    ~WindowSession() override {
        loop.reset();
        imgui.reset();
        demo.renderer.reset();
        demo.renderer2.reset();
    }
    bool frame() override { return loop->frame(); }
    int finish() override { return loop->finish(); }
    void command(const std::string& name) override { loop->command(name); }

    GlfwWindow window;
    Demo demo;
    std::optional<WindowImGui> imgui;
    std::optional<WindowLoop> loop;
};

}  // namespace

int runWindow(const Options& o, const Scene& startScene, const CompareView* compare) {
    if (const std::string why = platform::noDisplayReason(); !why.empty()) {
        std::cerr << "sphdemo: " << why << "\n";
        return 1;
    }
    auto session = std::make_unique<WindowSession>(o);
    if (const std::string err = session->window.open(o, "sphdemo - " + startScene.name); !err.empty()) {
        std::cerr << "sphdemo: " << err << "\n";
        return 1;
    }
    std::vector<ScriptEvent> script;
    if (!o.script.empty()) {
        try {
            script = loadScript(o.script, startScene, o.sets);
        } catch (const SceneError& e) {
            std::cerr << "sphdemo: " << e.what() << "\n";
            return 2;
        }
    }
    Demo& d = session->demo;
    d.window = session->window.get();
    if (const std::string err = setUpDemo(d, o, startScene, compare); !err.empty()) {
        std::cerr << "sphdemo: " << err << "\n";
        return 1;
    }
    installInput(session->window.get(), d);
    session->imgui.emplace(session->window.get());
    session->loop.emplace(o, d, std::move(script));
    session->loop->start();
    return platform::runFrameLoop(std::move(session));
}

}  // namespace sph::app
