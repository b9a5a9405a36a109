#pragma once
// The Dear ImGui control panel: live solver parameters with units and stable ranges, the effects and
// their parameters (from the registry), scene, play, view settings, and the measurements of the frame
// on screen. Immediate mode: the panel edits plain values and reports what changed; the frame loop
// (window or headless) applies the changes. One function per section (panel.cpp, as imgui_demo.cpp);
// the rules it keeps are panel_rules.hpp's, the teaching views' content inspector.hpp's.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "app/runtime/frame_snapshot.hpp"
#include "app/ui/panel_rules.hpp"
#include "render/renderer.hpp"
#include "sim/solver_params.hpp"

namespace sph::app {

/// How the particles are drawn (not physics: never resets anything).
struct ViewSettings {
    ColorQuantity quantity = ColorQuantity::Speed;
    float radiusSpacings = 0.5f;  ///< sphere radius in particle spacings (0.5: neighbours just touch)
    render::PositionFormat positions = render::PositionFormat::Float32;
    RenderMode mode = RenderMode::Points;
    SurfaceSettings surface;  ///< enabled follows the mode
    render::WaterLook water;  ///< the water mode's look and quality (its spacing is the scene's)
    // teach (inspector.hpp)
    bool inspectorArrows = true;  ///< the inspected particle's force terms as arrows
    int walkShown = -1;           ///< stage-by-stage: how many of the step's stages are revealed (-1: all)
};

/// What the panel shows and does not edit.
struct PanelInput {
    const Snapshot* snapshot = nullptr;
    const PanelHistory* history = nullptr;
    std::string sceneName;
    float sceneSpacing_m = 0.0f;      ///< spacing of the running particle set
    std::size_t maxParticles = 0;     ///< the scene's particles.max_count
    std::vector<std::string> scenes;  ///< shipped scene names for the picker
    double fps = 0.0;                 ///< frames drawn per wall second
    double frameSeconds = 1.0 / 60;   ///< simulated seconds per frame
    double realTimeRatio = 0.0;       ///< simulated seconds per wall second
    bool paused = false;
    std::string recording;            ///< "" or what is being recorded, where
    std::string message;              ///< last notice (screenshot saved, error, ...)
    double surfaceUploadMs = 0.0;     ///< last mesh upload to the GPU
    double drawMs = 0.0;              ///< the last frame's drawing (the 3D view and the panel), wall ms
    PlaySettings* play = nullptr;     ///< edited in place
    // teach
    std::string description;          ///< the scene's description
    std::vector<std::string> notes;   ///< the scene's "try this" lines
};

/// What the user asked for in this frame.
struct PanelActions {
    bool paramsChanged = false;   ///< `params` edited: apply at the next step
    bool effectsChanged = false;
    bool togglePause = false, step = false, reset = false, screenshot = false, toggleRecording = false;
    std::optional<std::string> scene;     ///< load this shipped scene
    std::optional<float> spacing_m;       ///< a new particle set at this spacing (resets)
    bool shake = false;                   ///< shake the tank (X)
    bool unpin = false;                   ///< stop inspecting
    bool walkNext = false;                ///< stage-by-stage: reveal the next stage (N)
    std::string notice;                   ///< e.g. "dt lowered to 0.21 ms to keep c dt / h <= 0.4"
    float panelRight_px = 0.0f;           ///< right edge of the controls window
};

/// Where the controls window will end before it has been drawn once (font scale 1 = 15 px).
[[nodiscard]] float panelRightEstimate(float fontScale);

/// Draws the panel (between ImGui::NewFrame and ImGui::Render). `params`/`effects` are the user's
/// working copy, edited in place.
void drawPanel(const PanelInput& in, SolverParams& params, std::vector<Effect>& effects, ViewSettings& view,
               PanelActions& out);

/// The inspector (the pinned particle's numbers, the stage-by-stage walk) and the kernel view, as
/// panel sections; `window` draws the inspector alone in a small window (headless --inspect).
void drawInspectorSection(const Snapshot& s, ViewSettings& view, PanelActions& out, bool paused);
void drawKernelSection(const Snapshot& s);
void drawInspectorWindow(const Snapshot& s, float x, float y);


}  // namespace sph::app
