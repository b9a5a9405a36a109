// What the window's inputs do (demo.hpp): pinning and the walk, the mouse force and drags, scenes and
// spacings, recording and screenshots, the keys, and the scripted events.
#include "app/window/demo.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>

#include <glm/geometric.hpp>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "app/ui/inspector.hpp"

namespace sph::app {

namespace fs = std::filesystem;

namespace {

/// "20261212-171530-042": for file and folder names that sort by time.
std::string timestamp() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    std::tm tm{};
    localtime_r(&t, &tm);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    char b[64];
    std::snprintf(b, sizeof b, "%04d%02d%02d-%02d%02d%02d-%03d", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                  static_cast<int>(ms));
    return b;
}

}  // namespace

void Demo::pin(std::optional<std::uint32_t> id) {
    pinned = id;
    if (!id) view.walkShown = -1;
    runner->play([id](Solver& s) { s.inspect(id); });
}

void Demo::clickAt(double x, double y) {
    const float radius = view.radiusSpacings * scene.params.spacing;
    const std::optional<std::size_t> k = pickParticle(cursorRay(x, y), snap.positions, radius);
    if (k && *k < snap.ids.size()) {
        pin(snap.ids[*k]);
        say("inspecting particle " + std::to_string(snap.ids[*k]) + " (click empty space to stop; N steps stage by stage while paused)");
    } else if (pinned) {
        pin(std::nullopt);
    }
}

void Demo::sayStage() {
    const std::vector<Stage> walk = walkStages(snap.stages);
    if (!snap.inspection || view.walkShown < 1 || view.walkShown > static_cast<int>(walk.size())) return;
    say("stage " + std::to_string(view.walkShown) + "/" + std::to_string(walk.size()) + ": " +
        walkLine(walk[static_cast<std::size_t>(view.walkShown - 1)], *snap.inspection));
}

void Demo::nextStage() {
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

Ray Demo::cursorRay(double x, double y) const {
    int ww = 0, wh = 0;
    glfwGetWindowSize(window, &ww, &wh);
    const int left = showPanel ? static_cast<int>(panelRight) : 0;
    return pickRay(camera, snap, ww, wh, left, x, y);
}

void Demo::pointerAt(double x, double y) {
    const PointerForce p = pointerFor(cursorRay(x, y), drag == Drag::Pull, play);
    runner->play([p](Solver& s) { s.setPointer(p); });
}

void Demo::releasePointer() {
    runner->play([](Solver& s) { s.setPointer(std::nullopt); });
}

void Demo::dragTo(double x, double y) {
    const glm::vec3 forward = glm::normalize(camera.target() - camera.eye());
    const glm::vec3 target = dragPoint(cursorRay(x, y), grabPoint, forward) - grabOffset;
    const std::size_t k = static_cast<std::size_t>(draggedObstacle);
    runner->play([k, target](Solver& s) { s.dragObstacle(k, target); });
}

fs::path Demo::outDir() const {
    return options.out.empty() ? fs::path("out") / scene.folderName() : fs::path(options.out);
}

void Demo::say(const std::string& text) {
    message = text;
    std::cout << "sphdemo: " << text << std::endl;
}

void Demo::applyScene(Scene s) {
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

void Demo::changeSpacing(float spacing) {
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

void Demo::setDraggable(const Scene& s) {
    draggable.clear();
    for (const ObstacleSpec& o : s.obstacles) draggable.push_back(o.draggable && o.path.empty());
    for (std::size_t k = 0; k < s.bodies.size(); ++k) draggable.push_back(false);
}

std::string Demo::stableStart(Scene& s) {
    std::string notice = keepStiffnessAboveEffects(s.params, s.effects);
    if (!s.params.adaptiveDt)
        if (std::string dt = keepDtStable(s.params, s.effects); !dt.empty()) notice += (notice.empty() ? "" : "; ") + dt;
    return notice;
}

void Demo::toggleRecording() {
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
    runner->setLockstep(true);
    say("recording every simulated frame into " + recorder->target().string() + " (V stops)");
}

void Demo::handle(Key k) {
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
            if (!compare) playKeyPressed(std::string(keyName(k)));  // compare: the two runs see the same input: none
            break;
    }
}

void Demo::playKeyPressed(const std::string& name) {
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

void Demo::takeScreenshot(int w, int h) {
    std::vector<std::uint8_t> rgb;
    render::readPixelsUpright(w, h, rgb);
    std::error_code ec;
    fs::create_directories(outDir(), ec);
    const fs::path file = outDir() / ("screenshot_" + timestamp() + ".png");
    const std::string err = writePng(file, w, h, rgb);
    say(err.empty() ? "screenshot " + file.string() : err);
}

Ray Demo::screenRay(glm::vec2 screen) {
    int ww = 0, wh = 0;
    glfwGetWindowSize(window, &ww, &wh);
    const int left = showPanel ? static_cast<int>(panelRight) : 0;
    return pickRay(camera, snap, ww, wh, left, left + screen.x * (ww - left), screen.y * wh);
}

void Demo::key(const std::string& name) {
    if (auto k = keyFromName(name)) keys.push_back(*k);
}

void Demo::set(const SolverParams& p, const std::vector<Effect>& e) {
    params = p;
    runner->setParams(params);
    if (e != effects) {
        effects = e;
        runner->setEffects(effects);
    }
}

void Demo::inspect(std::optional<std::uint32_t> particle) {
    if (!compare) pin(particle);
}

/// The demo's first state: the scene, the view from the options, the renderer and the solver thread
/// (two of each with --compare). "" or the reason it cannot start.
std::string setUpDemo(Demo& d, const Options& o, const Scene& startScene, const CompareView* compare) {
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
    try {
        d.renderer = std::make_unique<render::Renderer>(startScene.domain.min, startScene.domain.max, startScene.particleCount());
        if (compare) d.renderer2 = std::make_unique<render::Renderer>(compare->right.domain.min, compare->right.domain.max, compare->right.particleCount());
    } catch (const render::GlError& e) {
        return e.what();
    }
    const bool software = render::isSoftwareRenderer();
    d.view.water.divisor = waterDivisor(o.waterQuality, software);
    if (software && o.waterQuality.empty() && d.view.mode == RenderMode::Water) {
        // measured: the default scene at 1280x720 under Xvfb keeps 0.94x real time with the water at half
        // resolution (18 fps drawn; full: 9 fps; spheres: 43 fps)
        const std::string name = render::rendererName();
        d.say("software renderer (" + name.substr(0, name.find(" (")) +
              "): the water's passes at half resolution ('water quality' in the panel, spheres in 'draw')");
        std::fprintf(stderr, "sphdemo: %s\n", d.message.c_str());
    }
    // the safety net: a blow-up goes back to a stable state (a comparison shows its blow-up as it is)
    d.runner = std::make_unique<SimRunner>(first, 1.0 / o.fps, d.view.quantity, o.paused, d.view.surface, compare == nullptr);
    if (compare) {
        // the two runs in step: each solver waits until its frame is drawn, and frames are taken in pairs
        d.compare = compare;
        d.showPanel = false;
        Scene right = compare->right;
        const std::string loweredRight = Demo::stableStart(right);
        if (!loweredRight.empty()) d.say("right: " + loweredRight);
        d.runner2 = std::make_unique<SimRunner>(right, 1.0 / o.fps, d.view.quantity, o.paused, d.view.surface);
        d.runner->setLockstep(true);
        d.runner2->setLockstep(true);
    }
    if (!lowered.empty()) d.say(lowered);
    if (!o.notice.empty()) d.say(o.notice);
    return "";
}

}  // namespace sph::app
