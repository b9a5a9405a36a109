#pragma once
// The window's state and what the player's inputs do to it: the solver thread (and, for --compare, a
// second one), the renderer, the camera, the panel's working copy of the parameters, recording, the
// inspector's pin and the stage-by-stage walk. The frame loop (window.cpp) and the input callbacks
// (input.cpp) call these; scripted events reach it through ScriptTarget, as headless runs' do.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/batch/compare.hpp"
#include "app/cli/options.hpp"
#include "app/record/frame_recorder.hpp"
#include "app/runtime/keys.hpp"
#include "app/runtime/scene_drawing.hpp"
#include "app/runtime/script.hpp"
#include "app/runtime/sim_runner.hpp"
#include "app/ui/panel.hpp"
#include "app/window/window.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

struct GLFWwindow;

namespace sph::app {

struct Demo final : ScriptTarget {
    explicit Demo(const Options& o) : options(o) {}
    const Options& options;
    GLFWwindow* window = nullptr;
    std::unique_ptr<SimRunner> runner;
    std::unique_ptr<render::Renderer> renderer;
    render::OrbitCamera camera;
    Scene scene;          // the running particle set's scene (its spacing, domain, name)
    SolverParams params;  // the user's working copy (what the panel edits)
    std::vector<Effect> effects;
    ViewSettings view;
    ViewSettings uploadedView;
    Snapshot snap;
    PanelHistory history;
    std::uint64_t generation = 0;
    bool showPanel = true;
    double surfaceUploadMs = 0.0;
    double drawMs = 0.0;  ///< the 3D view's drawing, wall ms, smoothed
    float panelRight = panelRightEstimate(1.0f);  // window coordinates
    std::vector<Key> keys;                        // pressed this frame, handled in the loop
    PlaySettings play;
    std::vector<bool> draggable;  // per solid of the running scene
    std::string message;
    std::string solverError;  // the runner's last failure, said once on the terminal too
    // recording (V) and --video
    std::unique_ptr<FrameRecorder> recorder;
    std::unique_ptr<FrameRecorder> video;
    int lastRecordedFrame = -1;
    bool screenshotPending = false;
    // mouse
    enum class Drag { None, Orbit, Pan, Push, Pull, Obstacle } drag = Drag::None;
    double lastX = 0.0, lastY = 0.0;
    double pressX = 0.0, pressY = 0.0;  // where the left button went down: a click without a drag pins a particle
    int draggedObstacle = -1;
    glm::vec3 grabPoint{0.0f}, grabOffset{0.0f};
    // teach: the inspected particle (by id) and the stage-by-stage walk (view.walkShown)
    std::optional<std::uint32_t> pinned;
    bool walkPending = false;  // a walk step was asked for; its snapshot has not arrived
    // compare (--compare): the second view, its solver thread and its label
    const CompareView* compare = nullptr;
    std::unique_ptr<SimRunner> runner2;
    std::unique_ptr<render::Renderer> renderer2;
    Snapshot snap2;
    StepCost cost1, cost2;

    /// The panel never runs a fixed dt past the stability limit (keepDtStable) nor WCSPH below its
    /// effects' stiffness floor (keepStiffnessAboveEffects); a scene that asks for either starts at the
    /// limit instead of blowing up or collapsing in its first frames. Returns the notice, or "".
    static std::string stableStart(Scene& s);

    void pin(std::optional<std::uint32_t> id);
    /// A click at (x, y): the particle under the cursor is inspected; a click on nothing unpins.
    void clickAt(double x, double y);
    /// The stage just revealed, on the terminal too (a log of the walk).
    void sayStage();
    /// N: while paused, reveal the next stage of the step; after the last one (or first), take one step.
    void nextStage();
    /// The ray under the cursor (window coordinates), in the tank's frame.
    [[nodiscard]] Ray cursorRay(double x, double y) const;
    void pointerAt(double x, double y);
    void releasePointer();
    void dragTo(double x, double y);
    [[nodiscard]] std::filesystem::path outDir() const;
    void say(const std::string& text);
    void applyScene(Scene s);
    /// A new particle set at `spacing` (the panel's spacing slider): h keeps its ratio to the spacing.
    void changeSpacing(float spacing);
    void setDraggable(const Scene& s);
    void toggleRecording();
    void handle(Key k);
    void playKeyPressed(const std::string& name);
    void takeScreenshot(int w, int h);

    // ScriptTarget: a script's events act as the player's gestures, keys and panel edits do
    Ray screenRay(glm::vec2 screen) override;
    void runCommand(std::function<void(Solver&)> command) override { runner->play(std::move(command)); }
    void key(const std::string& name) override;
    void set(const SolverParams& p, const std::vector<Effect>& e) override;
    void inspect(std::optional<std::uint32_t> particle) override;
    PlaySettings& playSettings() override { return play; }
};

/// The demo's first state: the scene, the view from the options, the renderer and the solver thread
/// (two of each with --compare). "" or the reason it cannot start.
[[nodiscard]] std::string setUpDemo(Demo& d, const Options& o, const Scene& startScene, const CompareView* compare);

}  // namespace sph::app
