#pragma once
// The Dear ImGui control panel: live solver parameters with units and stable ranges, effects, scene,
// view settings, and the measurements of the frame on screen. Immediate mode: the panel edits plain
// values and reports what changed; the frame loop (window or headless) applies the changes.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "app/frame_snapshot.hpp"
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
};

/// The last few hundred frames of the panel's plots.
class PanelHistory {
public:
    static constexpr std::size_t kLength = 300;
    void push(const Snapshot& s);
    void clear();
    [[nodiscard]] const std::vector<float>& densityErrorPct() const { return densityErr_; }
    [[nodiscard]] const std::vector<float>& msPerStep() const { return msPerStep_; }

private:
    std::vector<float> densityErr_, msPerStep_;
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
};

/// What the user asked for in this frame.
struct PanelActions {
    bool paramsChanged = false;   ///< `params` edited: apply at the next step
    bool effectsChanged = false;
    bool togglePause = false, step = false, reset = false, screenshot = false, toggleRecording = false;
    std::optional<std::string> scene;     ///< load this shipped scene
    std::optional<float> spacing_m;       ///< a new particle set at this spacing (resets)
    std::string notice;                   ///< e.g. "dt lowered to 0.21 ms to keep c dt / h <= 0.4"
    float panelRight_px = 0.0f;           ///< right edge of the controls window
};

/// Where the controls window will end before it has been drawn once (font scale 1 = 15 px).
[[nodiscard]] float panelRightEstimate(float fontScale);

/// Draws the panel (between ImGui::NewFrame and ImGui::Render). `params`/`effects` are the user's
/// working copy, edited in place.
void drawPanel(const PanelInput& in, SolverParams& params, std::vector<Effect>& effects, ViewSettings& view,
               PanelActions& out);

/// Lowers dt to the stability limits of the other parameters. Returns the notice ("" if unchanged).
[[nodiscard]] std::string keepDtStable(SolverParams& p);

/// The ImGui style and font the demo uses (DejaVu Sans from Debian's fonts-dejavu-core when present).
void setupImGuiStyle(float scale);

}  // namespace sph::app
